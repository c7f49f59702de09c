(ns raycaster.main
  "The page: the one state atom, the requestAnimationFrame loop, keyboard
  input and the canvas. All effects live here; everything they feed is pure."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.render :as render]
            [raycaster.state :as state]
            [raycaster.ui :as ui]))

(defonce app (atom nil))

;; Effects-side scratch: held keys, reused buffers, frame timing.
(defonce held (atom #{}))
(defonce scratch (atom {:rays nil :fb nil :image nil :last-ts nil
                        :frames 0 :stats {:fps 0 :ms 0} :stats-ts 0 :ms-acc 0}))

(def key-actions
  "KeyboardEvent.code to the action it holds down."
  {"KeyW" :forward "ArrowUp" :forward "KeyS" :back "ArrowDown" :back
   "KeyA" :left "ArrowLeft" :left "KeyD" :right "ArrowRight" :right
   "KeyQ" :strafe-left "KeyE" :strafe-right
   "KeyI" :fov-down "KeyO" :fov-up "KeyK" :rays-down "KeyL" :rays-up})

(defn- show-error! [msg]
  (let [^js e (js/document.getElementById "error")]
    (set! (.-textContent e) (or msg ""))
    (set! (.-hidden e) (nil? msg))))

(defn- fit-canvas!
  "Gives the canvas a backing store of its CSS size times devicePixelRatio;
  returns [width height] in device pixels."
  [^js canvas]
  (let [dpr (or js/window.devicePixelRatio 1)
        w (max 1 (js/Math.round (* dpr (.-clientWidth canvas))))
        h (max 1 (js/Math.round (* dpr (.-clientHeight canvas))))]
    (when (or (not= w (.-width canvas)) (not= h (.-height canvas)))
      (set! (.-width canvas) w)
      (set! (.-height canvas) h))
    [w h]))

(defn- buffers-for
  "Reused ray buffer and framebuffer, reallocated only when sizes change."
  [^js ctx n w h]
  (let [{:keys [^cast/RayBuffer rays ^render/Framebuffer fb] :as s} @scratch
        rays (if (and rays (= n (.-n rays))) rays (cast/ray-buffer n))
        fresh-fb? (not (and fb (= w (.-width fb)) (= h (.-height fb))))
        fb (if fresh-fb? (render/framebuffer w h) fb)
        image (if fresh-fb? (js/ImageData. (.-bytes fb) w h) (:image s))]
    (swap! scratch assoc :rays rays :fb fb :image image)
    [rays fb image]))

(defn- frame! [^js canvas ^js ctx ts]
  (let [{:keys [last-ts]} @scratch
        dt (if last-ts (/ (- ts last-ts) 1000) 0)
        t0 (js/performance.now)
        [w h] (fit-canvas! canvas)
        s (swap! app #(-> % (state/set-max-rays w) (state/tick {:dt dt :keys @held})))
        [rays fb image] (buffers-for ctx (:rays s) w h)
        opts {:method (:method s) :step (:step s) :max-distance js/Infinity}]
    (camera/cast-view! rays (:grid s) (state/camera s) (:projection s) opts)
    (render/draw-view! fb rays {:fog-distance (when (:fog? s) 24)})
    (render/draw-minimap! fb (:grid s) rays (get-in s [:player :pos]))
    (.putImageData ctx image 0 0)
    (let [ms (- (js/performance.now) t0)
          {:keys [frames stats-ts ms-acc]} @scratch]
      (swap! scratch assoc :last-ts ts :frames (inc frames) :ms-acc (+ ms-acc ms))
      (when (>= (- ts stats-ts) 500)
        (let [n (inc frames)]
          (swap! scratch assoc :stats {:fps (/ (* 1000 n) (max 1 (- ts stats-ts))) :ms (/ (+ ms-acc ms) n)}
                 :stats-ts ts :frames 0 :ms-acc 0))))
    (ui/sync! s)
    (show-error! (:error s))
    (set! (.-textContent (js/document.getElementById "hud")) (ui/hud-text s (:stats @scratch)))))

(defn- loop! [canvas ctx]
  (js/requestAnimationFrame
   (fn [ts]
     (try
       (frame! canvas ctx ts)
       (loop! canvas ctx)
       (catch :default e
         (show-error! (str "The renderer stopped: " (ex-message e)))
         (js/console.error e))))))

(defn ^:export debug-state
  "A JS snapshot of the state, for end-to-end tests: pos, angle, fov, rays,
  method, projection, map, error."
  []
  (let [s @app]
    (clj->js {:pos (get-in s [:player :pos]) :angle (get-in s [:player :angle])
              :fov (:fov s) :rays (:rays s) :method (name (:method s))
              :projection (name (:projection s)) :map (:map-name s) :error (:error s)})))

(defn ^:export init []
  (let [^js canvas (js/document.getElementById "view")
        ctx (.getContext canvas "2d")]
    (when (nil? @app) (reset! app (state/initial-state)))
    (ui/mount! (js/document.getElementById "controls") #(swap! app %))
    (js/addEventListener "keydown"
                         (fn [^js e]
                           (when-let [a (key-actions (.-code e))]
                             (when-not (= "INPUT" (some-> js/document.activeElement .-tagName))
                               (.preventDefault e))
                             (swap! held conj a))))
    (js/addEventListener "keyup" (fn [^js e] (when-let [a (key-actions (.-code e))] (swap! held disj a))))
    (js/addEventListener "blur" (fn [_] (reset! held #{})))
    (loop! canvas ctx)))
