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
            [raycaster.ui :as ui]
            [raycaster.url :as url]))

(defonce app (atom nil))

;; Effects-side scratch: held keys, pointers on the view (raycaster.input),
;; reused buffers, frame timing.
(defonce held (atom #{}))
(defonce pointers (atom input/empty-input))
(defonce scratch (atom {:rays nil :ref nil :wrong nil :fb nil :image nil :last-ts nil
                        :frames 0 :frame-count 0 :stats-ts 0 :acc {}
                        :stats {:fps 0 :ms 0 :cast-ms 0 :draw-ms 0 :error-px 0}}))

(def key-actions
  "KeyboardEvent.code to the action it holds down."
  {"KeyW" :forward "ArrowUp" :forward "KeyS" :back "ArrowDown" :back
   "KeyA" :left "ArrowLeft" :left "KeyD" :right "ArrowRight" :right
   "KeyQ" :strafe-left "KeyE" :strafe-right})

(def key-presses
  "KeyboardEvent.code to the action of `raycaster.state/press` each keydown
  (the keyboard's own repeat repeats it while the key is held)."
  {"KeyI" :fov-wider "KeyO" :fov-narrower "KeyK" :rays-double "KeyL" :rays-halve})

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

(defonce ^:private inits (atom 0))

(defn- from-url!
  "Sets the state to the view the URL fragment names, over the defaults; a
  bad part of it keeps its default and is named in the error line."
  []
  (let [{s :state :keys [problems]} (url/restore (state/initial-state) js/location.hash)]
    (reset! app (cond-> s (seq problems) (assoc :error (url/message problems))))
    (swap! scratch assoc :fragment (url/fragment s))))

(defn- write-url!
  "Keeps the URL fragment showing the view of `s` (at most every 250 ms of
  frame time `ts`, only when it changed, replacing the history entry), so a
  reload comes back to it and the address bar shares it."
  [s ts]
  (let [{:keys [fragment url-ts]} @scratch]
    (when (>= (- ts (or url-ts 0)) 250)
      (let [f (url/fragment s)]
        (swap! scratch assoc :url-ts ts :fragment f)
        (when (not= f fragment)
          (js/history.replaceState nil "" (str "#" f)))))))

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
        {:keys [rays ref wrong fb image]} (buffers-for (state/ray-count s) w h)
        cam (state/camera s)
        opts {:method (:method s) :step (:step s) :max-distance js/Infinity}
        tc (js/performance.now)]
    (camera/cast-view! rays (:grid s) cam (:projection s) opts)
    (let [t1 (js/performance.now)
          _ (camera/cast-view! ref (:grid s) cam (:projection s) (assoc opts :method :dda))
          error-px (meter/measure! rays ref wrong h)
          t2 (js/performance.now)]
      (render/draw-view! fb rays {:fog-distance (when (:fog? s) 24)})
      (when (:overlay? s) (render/tint-columns! fb wrong (state/ray-count s)))
      (render/draw-minimap! fb (:grid s) rays (get-in s [:player :pos]))
      (.putImageData ctx image 0 0)
      (let [t3 (js/performance.now)]
        (swap! scratch #(-> % (assoc :last-ts ts) (update :frame-count inc)))
        (accumulate! ts {:ms (- t3 t0) :cast-ms (- t1 tc) :draw-ms (- t3 t2)
                         :error-px error-px})))
    (ui/sync! s)
    (write-url! s ts)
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
  "A JS snapshot of the state, for end-to-end tests: pos, angle, fov, rays
  (cast), rays_asked, method, projection, map, error, inits (how many times
  `init` was called), frames (drawn since the page loaded)."
  []
  (let [s @app]
    (clj->js {:pos (get-in s [:player :pos]) :angle (get-in s [:player :angle])
              :fov (:fov s) :rays (state/ray-count s) :rays_asked (:rays s) :method (name (:method s))
              :projection (name (:projection s)) :map (:map-name s) :error (:error s)
              :inits @inits :frames (:frame-count @scratch)})))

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
                (let [^js r (.getBoundingClientRect canvas)]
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

(defn- mount-controls! []
  (let [^js root (js/document.getElementById "controls")]
    (.replaceChildren root)
    (ui/mount! root #(swap! app %))))

(defn ^:export init
  "Starts the page: state from the URL fragment, controls, keys, the frame
  loop. Runs once: index.html calls it, and so does shadow-cljs's
  `:init-fn`; later calls do nothing."
  []
  (when (= 1 (swap! inits inc))
    (let [^js canvas (js/document.getElementById "view")
          ctx (.getContext canvas "2d")]
      (when (nil? @app) (from-url!))
      (mount-controls!)
      (js/addEventListener "hashchange"
                           (fn [_] (when (not= (subs js/location.hash 1) (:fragment @scratch))
                                     (from-url!))))
      (js/addEventListener "keydown"
                           (fn [^js e]
                             (let [in-input? (= "INPUT" (some-> js/document.activeElement .-tagName))]
                               (when-let [a (key-actions (.-code e))]
                                 (when-not in-input? (.preventDefault e))
                                 (swap! held conj a))
                               (when-let [a (key-presses (.-code e))]
                                 (when-not in-input? (.preventDefault e))
                                 (swap! app state/press a)))))
      (js/addEventListener "keyup" (fn [^js e] (when-let [a (key-actions (.-code e))] (swap! held disj a))))
      (js/addEventListener "blur" (fn [_] (reset! held #{})))
      (listen-pointers! canvas)
      (loop! canvas ctx))))

(defn ^:dev/after-load remount!
  "Called by shadow-cljs after a hot reload: rebuilds the controls from the
  new code. The state atom and the frame loop are kept, so the player stays
  where they were."
  []
  (mount-controls!))
