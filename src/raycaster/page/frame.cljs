(ns raycaster.page.frame
  "The page's frame loop: each requestAnimationFrame callback reads the
  input, advances the state, makes the frame's plan (raycaster.render.plan)
  and has raycaster.render.execute carry it out, alone or through the
  drawing workers (raycaster.parallel), then brings the controls, the HUD,
  the link and the page's marks up to date. The frames' times are kept
  for the benchmark and the HUD."
  (:require [raycaster.hud :as hud]
            [raycaster.input :as input]
            [raycaster.lab.loader :as lab]
            [raycaster.page.core :as core :refer [app]]
            [raycaster.page.explain :as page-explain]
            [raycaster.page.input :as page-input]
            [raycaster.page.link :as link]
            [raycaster.parallel :as parallel]
            [raycaster.render.execute :as execute]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.plan :as plan]
            [raycaster.scale :as scale]
            [raycaster.state :as state]
            [raycaster.state.explain :as explain-state]
            [raycaster.ui :as ui]))

;; the rings of recent frame times, ms (for the benchmark): the main
;; thread's share, and from cast to image put
(defonce frame-log (js/Float64Array. 240))
(defonce latency-log (js/Float64Array. 240))

(defonce ^{:doc "The frame loop's holder: `:count` frames drawn since the page loaded,
  `:still` frames not drawn because the view was still (see `frame!`),
  `:drawn-key` what the picture on the canvas was drawn from,
  `:last-ts` the last callback's time and `:prev-ms` its duration, `:hud` the
  HUD's statistics (raycaster.hud), `:buffers` the plan's reused buffers
  (raycaster.render.execute/buffers)."}
  frames
  (atom {:count 0 :still 0 :drawn-key nil :last-ts nil :prev-ms 0 :hud hud/empty-stats :buffers nil}))

;; the drawing workers (raycaster.parallel) and the render scale (raycaster.scale):
;; the pool, how strips reach the canvas, the auto scale's controller, the scale
;; the canvas has now, what the last callback drew, the posting callback's time,
;; how many threads drew the last frame
(defonce render-pool (atom {:pool nil :blit :transfer :auto (scale/controller) :canvas-scale nil
                            :drawn nil :posting-ms 0 :drew-threads 1}))

(def ^:private finger-css-px
  "The least size, CSS pixels, of a minimap cell in the Edit walls mode:
  about a fingertip."
  28)

(defn minimap-cell
  "The least size of a minimap cell, backing-store pixels, for state `s`:
  `finger-css-px` on the screen in the Edit walls mode (the backing store
  has devicePixelRatio times the render scale pixels a CSS pixel), else 1
  (the map fits its box)."
  [s]
  (if (:edit-walls? s)
    (js/Math.ceil (* finger-css-px (or js/window.devicePixelRatio 1)
                     (/ (or (:canvas-scale @render-pool) 100) 100)))
    1))

(defn minimap-view
  "The minimap's view (raycaster.render.minimap/minimap-view) on the 3D canvas now."
  [^js canvas s]
  (minimap/minimap-view (.-width canvas) (.-height canvas) (:grid s) (get-in s [:player :pos]) (minimap-cell s)))

(defn box-on-page
  "A map view `v` (`raycaster.render.minimap/minimap-view`'s shape, in backing-store
  pixels of `canvas`) as CSS pixels of the page's viewport: `{:x :y :width
  :height :cell :scrollX :scrollY}`; map point (mx, my) is at
  (x + mx*cell - scrollX, y + my*cell - scrollY)."
  [^js canvas {:keys [x y w h scale ox oy]}]
  (let [r (.getBoundingClientRect canvas)
        k (/ (.-width r) (max 1 (.-width canvas)))]
    {:x (+ (.-left r) (* k x)) :y (+ (.-top r) (* k y)) :width (* k w) :height (* k h)
     :cell (* k scale) :scrollX (* k ox) :scrollY (* k oy)}))

(defn- show-editing!
  "Marks the stage while the Edit walls mode is on (the HUD then keeps to
  the right half, clear of the zoomed minimap)."
  [on?]
  (let [^js stage (js/document.querySelector ".stage")]
    (when (not= on? (.contains (.-classList stage) "editing"))
      (.toggle (.-classList stage) "editing" on?))))

(defn- log-frame!
  "Records a drawn frame: `main-ms` of main-thread work, `latency-ms` from
  the start of its cast to its image put, `pixel-ms` the work that grows
  with its pixels (drawing and putting: the longest strip's drawing plus
  the put, with workers), which the auto scale learns from (waiting for a
  busy core does not shrink with the scale)."
  [main-ms latency-ms pixel-ms]
  (let [c (:count @frames)]
    ;; deliberate mutation: the rings of recent frame times
    (aset frame-log (mod c (.-length frame-log)) main-ms)
    (aset latency-log (mod c (.-length latency-log)) latency-ms)
    (swap! frames update :count inc)
    (swap! render-pool update :auto scale/update-auto pixel-ms (:scale-options @render-pool))))

(defn- strips-done!
  "A frame's strips are back from the workers (raycaster.parallel): puts
  them and the plan's minimap (drawn here, into the page's own
  framebuffer: only the pixels it drew are put), records the frame."
  [pool ^js ctx strips started {:keys [plan bufs sample]}]
  ;; the callback that posted the frame has returned: its time is known
  (let [t0 (js/performance.now)
        main-ms (:posting-ms @render-pool 0)]
    (parallel/put! pool ctx strips)
    (doseq [[x y w h] (execute/minimap! plan bufs)]
      (.putImageData ctx (:image bufs) 0 0 x y w h))
    (let [t1 (js/performance.now)
          main (+ main-ms (- t1 t0))]
      (swap! render-pool assoc :drew-threads (:n @pool))
      (log-frame! main (- t1 started) (+ (parallel/draw-ms strips) (- t1 t0)))
      (swap! frames update :hud hud/add-frame t1
             (-> sample (dissoc :posted)
                 (assoc :ms (- t1 started) :main-ms main :draw-ms (- t1 (:posted sample))
                        :threads (:n @pool)))))))

(defn- pool-for!
  "The worker pool that draws state `s`'s frames on `ctx`, started, kept or
  stopped to follow the threads setting; nil when the page draws alone
  (one thread, no Worker, or a pool that failed: it is kept, so that it is
  not retried every frame)."
  [s ctx]
  (let [n (if (parallel/available?) (parallel/threads-for (:threads s) js/navigator.hardwareConcurrency) 1)
        p (:pool @render-pool)]
    (cond
      (== n 1) (do (when p (parallel/stop! p) (swap! render-pool assoc :pool nil)) nil)
      (and p (== n (:n @p))) (when-not (:broken @p) p)
      ;; a new pool draws once its workers are up; until then the page does
      :else (do (parallel/stop! p)
                (swap! render-pool assoc :pool
                       (parallel/start! n {:blit (:blit @render-pool)
                                           :on-frame (fn [pool strips started info]
                                                       (try (strips-done! pool ctx strips started info)
                                                            (catch :default e
                                                              (core/show-error! (str "The renderer stopped: " (ex-message e)))
                                                              (js/console.error e))))}))
                nil))))

(defn- draw-frame!
  "Draws plan `p` of state `s` on `ctx`, `w` x `h` at scale `pct`, through
  `pool` when one is ready: the plan cast, the explained walk and the
  top-down view in the explain mode, the plan drawn here or posted."
  [^js ctx s p w h pct pool ts]
  (let [bufs (:buffers (swap! frames update :buffers #(execute/buffers p % true)))
        tc (js/performance.now)
        {:keys [cast-ms error-px error-texels thing-px]} (execute/cast! p bufs)
        t2 (js/performance.now)
        ;; the frame's work in counts: rays cast (the meter's reference too), pixels drawn
        _ (core/counted! :frame-rays (* (.-n ^js (:rays bufs)) (if (:meter p) 2 1)))
        _ (core/counted! :frame-pixels (* w h))
        walk (when (:explain? s) (page-explain/explained-walk s (:rays bufs)))
        sample (cond-> {:cast-ms cast-ms :error-px error-px :error-texels error-texels :scale pct}
                 ;; the meter's thing pixels, on a map with things
                 (:things p) (assoc :thing-px thing-px))]
    (when walk
      (swap! app explain-state/sync-trace (:count walk))
      (page-explain/draw-topdown! @app walk))
    (if (= :posted (execute/draw! p bufs {:mark (get-in walk [:ray :column]) :pool pool :started tc
                                          :info {:plan p :bufs bufs
                                                 :sample (assoc sample :posted (js/performance.now))}}))
      (swap! render-pool assoc :drawn {:posted true})
      (do (.putImageData ctx (:image bufs) 0 0)
          (let [t3 (js/performance.now)]
            (swap! render-pool assoc :drawn {:latency (- t3 tc) :pixel-ms (- t3 t2)} :drew-threads 1)
            ;; the main thread's time is the whole previous callback (known only at its end)
            (swap! frames update :hud hud/add-frame ts
                   (assoc sample :ms (- t3 tc) :main-ms (:prev-ms @frames 0) :draw-ms (- t3 t2)
                          :threads 1)))))))

(defn- frame! [^js canvas ^js ctx ts]
  (let [{:keys [last-ts]} @frames
        dt (if last-ts (/ (- ts last-ts) 1000) 0)
        t0 (js/performance.now)
        pct (scale/current (:scale @app) (:auto @render-pool))
        [w h] (core/fit-canvas! canvas (/ pct 100))
        _ (swap! render-pool assoc :canvas-scale pct)
        ;; take the pointers' pending turn and clear it in one step
        [in _] (swap-vals! page-input/pointers input/consume)
        s (swap! app #(-> % (state/set-max-rays w)
                          (state/tick (merge {:dt dt :keys @page-input/held}
                                             (input/intents in (:sensitivity %))))))
        pool (pool-for! s ctx)
        ;; a frame still with the workers: this callback only moves the player
        ;; (nor while the Lab times a method: raycaster.lab.loader/holding?)
        draw? (and (or (nil? pool) (not (parallel/busy? pool t0))) (not (lab/holding?)))
        pool (when (and pool (parallel/ready? pool t0)) pool)
        p (when draw? (plan/page-plan s w h (minimap-cell s)))
        ;; a still view: the plan (what is cast and drawn, pure data), the
        ;; scale and the threads that would draw it, and in the explain mode
        ;; what its ray and top-down view follow, are those of the pictures
        ;; shown, so this frame would draw the same pixels again; it draws
        ;; nothing.
        k (when draw? [p pct (when pool (:n @pool)) (when (:explain? s) (page-explain/view-key s))])
        still? (and draw? (= k (:drawn-key @frames)))]
    (cond
      still? (do (swap! frames #(-> % (update :still inc) (update :hud hud/add-still ts)))
                 (when (:explain? s) (page-explain/show-still! s)))
      draw? (do (draw-frame! ctx s p w h pct pool ts)
                (swap! frames assoc :drawn-key k)))
    (swap! frames assoc :last-ts ts)
    (ui/sync! s)
    (link/write-url! s ts)
    (page-explain/show-explain! (:explain? s))
    (show-editing! (:edit-walls? s))
    (core/show-error! (:error s))
    (let [^js hud (js/document.getElementById "hud")
          text (ui/hud-text s (:shown (:hud @frames)))]
      ;; the text changes twice a second (the stats), not every frame
      (when (not= text (.-textContent hud)) (set! (.-textContent hud) text)))
    (let [full (- (js/performance.now) t0)
          {:keys [posted latency pixel-ms]} (:drawn @render-pool)]
      (swap! render-pool assoc :drawn nil)
      (cond
        posted (swap! render-pool assoc :posting-ms full)
        latency (do (log-frame! full latency pixel-ms) (swap! frames assoc :prev-ms full))))))

(defn loop!
  "Runs the frame loop on `canvas` and its 2D context `ctx`: a frame per
  requestAnimationFrame callback, until one throws (then the error line says
  the renderer stopped)."
  [canvas ctx]
  (js/requestAnimationFrame
   (fn [ts]
     (try
       (frame! canvas ctx ts)
       (loop! canvas ctx)
       (catch :default e
         (core/show-error! (str "The renderer stopped: " (ex-message e)))
         (js/console.error e))))))

(defn ring
  "The last frames' entries of `log` (`frame-log` or `latency-log`), up to
  its length, oldest first, as a JS array."
  [^js log]
  (let [n (.-length log) c (:count @frames)]
    (into-array (for [k (range (max 0 (- c n)) c)] (aget log (mod k n))))))

(defn restart-stats!
  "Counts the HUD's statistics again from now (a hidden tab's frames are
  not the page's speed)."
  []
  (swap! frames #(-> % (update :hud hud/restart (js/performance.now)) (assoc :last-ts nil))))
