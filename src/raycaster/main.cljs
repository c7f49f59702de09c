(ns raycaster.main
  "The page: the one state atom, the requestAnimationFrame loop, keyboard,
  mouse and touch input and the canvas. All effects live here; everything they feed is pure."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.input :as input]
            [raycaster.meter :as meter]
            [raycaster.player]
            [raycaster.render :as render]
            [raycaster.state :as state]
            [raycaster.ui :as ui]))

(defonce app (atom nil))

;; Effects-side scratch: held keys, pointers on the view (raycaster.input),
;; reused buffers, frame timing.
(defonce held (atom #{}))
(defonce pointers (atom input/empty-input))
(defonce scratch (atom {:rays nil :ref nil :wrong nil :fb nil :image nil :last-ts nil
                        :frames 0 :stats-ts 0 :acc {}
                        :stats {:fps 0 :ms 0 :cast-ms 0 :draw-ms 0 :error-px 0}}))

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
  "Reused ray buffers (the method's, DDA's for the meter, the wrong-column
  flags) and framebuffer, reallocated only when sizes change."
  [n w h]
  (let [{:keys [^cast/RayBuffer rays ^render/Framebuffer fb] :as s} @scratch
        fresh-rays? (not (and rays (= n (.-n rays))))
        fresh-fb? (not (and fb (= w (.-width fb)) (= h (.-height fb))))
        s' (cond-> s
             fresh-rays? (assoc :rays (cast/ray-buffer n) :ref (cast/ray-buffer n)
                                :wrong (js/Uint8Array. n))
             fresh-fb? (as-> s (let [fb (render/framebuffer w h)]
                                 (assoc s :fb fb :image (js/ImageData. (.-bytes fb) w h)))))]
    (when (or fresh-rays? fresh-fb?) (reset! scratch s'))
    s'))

(defn- accumulate!
  "Adds this frame's timings to the running sums; every 500 ms turns them
  into the averages the HUD shows."
  [ts sample]
  (let [{:keys [frames stats-ts acc]} @scratch
        acc (merge-with + acc sample)
        n (inc frames)]
    (if (>= (- ts stats-ts) 500)
      (swap! scratch assoc :frames 0 :stats-ts ts :acc {}
             :stats (-> (update-vals acc #(/ % n))
                        (assoc :fps (/ (* 1000 n) (max 1 (- ts stats-ts)))
                               :error-px (:error-px sample))))
      (swap! scratch assoc :frames n :acc acc))))

(defn- frame! [^js canvas ^js ctx ts]
  (let [{:keys [last-ts]} @scratch
        dt (if last-ts (/ (- ts last-ts) 1000) 0)
        t0 (js/performance.now)
        [w h] (fit-canvas! canvas)
        ;; take the pointers' pending turn and clear it in one step
        [in _] (swap-vals! pointers input/consume)
        s (swap! app #(-> % (state/set-max-rays w)
                          (state/tick (merge {:dt dt :keys @held}
                                             (input/intents in (:sensitivity %))))))
        {:keys [rays ref wrong fb image]} (buffers-for (:rays s) w h)
        cam (state/camera s)
        opts {:method (:method s) :step (state/march-step s) :max-distance js/Infinity}
        tc (js/performance.now)]
    (camera/cast-view! rays (:grid s) cam (:projection s) opts)
    (let [t1 (js/performance.now)
          _ (camera/cast-view! ref (:grid s) cam (:projection s) (assoc opts :method :dda))
          error-px (meter/measure! rays ref wrong h)
          t2 (js/performance.now)]
      (render/draw-view! fb rays {:fog-distance (when (:fog? s) 24)})
      (when (:overlay? s) (render/tint-columns! fb wrong (:rays s)))
      (render/draw-minimap! fb (:grid s) rays (get-in s [:player :pos]))
      (.putImageData ctx image 0 0)
      (let [t3 (js/performance.now)]
        (swap! scratch assoc :last-ts ts)
        (accumulate! ts {:ms (- t3 t0) :cast-ms (- t1 tc) :draw-ms (- t3 t2)
                         :error-px error-px})))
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

(defn ^:export set-pose
  "Puts the player at (x, y), map units, facing `angle` degrees; for scripts
  (the screenshot, the benchmark). Ignored when the position is not free."
  [x y angle]
  (swap! app (fn [s] (if (raycaster.player/blocked? (:grid s) x y)
                       s
                       (assoc s :player {:pos [x y] :angle angle})))))

(defn- locked? [^js canvas] (identical? canvas (.-pointerLockElement js/document)))

(defn- listen-pointers!
  "Mouse and touch on the canvas, fed to the `pointers` model: a click asks
  for pointer lock (mouse look; Esc gives it back); while it is not granted,
  dragging with a held button turns. Touches are captured so a finger that
  leaves the view keeps steering until it lifts."
  [^js canvas]
  (let [local (fn [^js e]
                (let [r (.getBoundingClientRect canvas)]
                  [(- (.-clientX e) (.-left r)) (- (.-clientY e) (.-top r)) (.-width r)]))
        lift (fn [^js e] (swap! pointers input/release (.-pointerId e)))]
    (.addEventListener canvas "pointerdown"
                       (fn [^js e]
                         (let [[x y w] (local e)
                               kind (if (= "mouse" (.-pointerType e)) :mouse :touch)]
                           (when (and (= kind :mouse) (not (locked? canvas)) (.-requestPointerLock canvas))
                             ;; newer browsers return a promise that rejects when refused
                             (let [^js p (.requestPointerLock canvas)]
                               (when (and p (.-catch p)) (.catch p (fn [_] nil)))))
                           (when (.-setPointerCapture canvas)
                             (try (.setPointerCapture canvas (.-pointerId e)) (catch :default _ nil)))
                           (swap! pointers input/press (.-pointerId e) kind x y w))))
    (.addEventListener canvas "pointermove"
                       (fn [^js e]
                         (if (and (= "mouse" (.-pointerType e)) (locked? canvas))
                           ;; under the lock only movementX counts: drop the drag, so
                           ;; leaving the lock mid-drag does not jump by a stale position
                           (swap! pointers #(-> % (input/look (.-movementX e))
                                                (input/release (.-pointerId e))))
                           (let [[x y] (local e)]
                             (swap! pointers input/drag (.-pointerId e) x y)))))
    (doseq [t ["pointerup" "pointercancel" "lostpointercapture"]]
      (.addEventListener canvas t lift))
    (js/addEventListener "blur" (fn [_] (swap! pointers input/release-all)))))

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
    (listen-pointers! canvas)
    (loop! canvas ctx)))
