(ns raycaster.page.bench
  "The benchmark's whole frames in the built page (bench/run.js calls
  `bench-frames`, exported as raycaster.parallel.bench_frames, the name
  the bench has always called): frames planned and drawn by the page's own
  plan and executor (raycaster.render.plan, raycaster.render.execute), on
  the main thread alone or through a fresh worker pool."
  (:require [raycaster.cast.registry :as registry]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.parallel :as parallel]
            [raycaster.render.execute :as execute]
            [raycaster.render.plan :as plan]))

(def ^:private bench-settings
  "The settings of each bench mode (raycaster.settings keys): no fog."
  {"textured" {:fog? false :textures? true :floor :textured}
   "flat" {:fog? false :textures? false :floor :flat}})

(defn ^:export bench-frames
  "Times `frames` whole frames of `w` x `h` pixels drawn with `threads`
  threads (1: on the main thread alone, as the page's fallback draws;
  more: a fresh pool, `blit` \"transfer\" or \"shared\"): the courtyard
  map, the default method (DDA), plane projection, a ray per column, turning 3 degrees a frame,
  `mode` \"textured\" (walls, floor, ceiling) or \"flat\", no fog. A frame
  is timed from the start of its cast to its image being put (a 1-pixel
  `getImageData` waits for the put). Resolves to `#js {:ms [...] :main
  [...] :draw [...] :threads :blit}`: per frame the whole frame, the main
  thread's share of it and the slowest strip's drawing (inside its worker;
  with one thread, the drawing), ms, after `warm` frames not counted."
  [w h threads frames warm mode blit]
  (js/Promise.
   (fn [resolve reject]
     (let [g (grid/parse (maps/text "courtyard") "courtyard")
           ^js canvas (js/document.createElement "canvas")
           _ (set! (.-width canvas) w)
           _ (set! (.-height canvas) h)
           _ (set! (.-cssText (.-style canvas)) "position:absolute;left:0;top:0;width:64px;height:32px;")
           _ (.append js/document.body canvas)
           ^js ctx (.getContext canvas "2d")
           settings (or (bench-settings mode) (get bench-settings "textured"))
           plan-of (fn [k] (plan/plan {:grid g :camera {:pos [3.5 2.5] :angle (* 3 k) :fov 66}
                                       :projection :plane :width w :height h :rays w
                                       :method registry/default-method
                                       :step (registry/param-default (registry/method :march) :step)
                                       :settings settings}))
           bufs (execute/buffers (plan-of 0) nil true)
           image (:image bufs)
           total (+ warm frames)
           ms #js [] main #js [] draw #js []
           finish (fn [info]
                    (.remove canvas)
                    (resolve (clj->js (merge {:ms ms :main main :draw draw :threads threads :width w :height h :mode mode}
                                             info))))]
       (if (<= threads 1)
         (do (dotimes [k total]
               (let [t0 (js/performance.now)
                     p (plan-of k)
                     _ (execute/cast! p bufs)
                     td (js/performance.now)]
                 (execute/draw! p bufs {})
                 (let [te (js/performance.now)]
                   (.putImageData ctx image 0 0)
                   (.getImageData ctx 0 0 1 1)
                   (let [t1 (js/performance.now)]
                     (when (>= k warm) (.push ms (- t1 t0)) (.push main (- t1 t0)) (.push draw (- te td)))))))
             (finish {:blit "none"}))
         (let [state (atom {:k 0 :t0 0 :posted 0})
               p (atom nil)
               next! (fn []
                       (let [{:keys [k]} @state]
                         (if (>= k total)
                           (let [b (name (:blit @@p))] (parallel/stop! @p) (finish {:blit b}))
                           (let [t0 (js/performance.now)
                                 pl (plan-of k)]
                             (execute/cast! pl bufs)
                             (execute/draw! pl bufs {:pool @p :started t0})
                             (swap! state assoc :t0 t0 :posted (- (js/performance.now) t0))))))
               on-frame (fn [pool strips _ _]
                          (let [t1 (js/performance.now)]
                            (parallel/put! pool ctx strips)
                            (.getImageData ctx 0 0 1 1)
                            (let [t2 (js/performance.now)
                                  {:keys [k t0 posted]} @state]
                              (when (>= k warm)
                                (.push ms (- t2 t0))
                                (.push main (+ posted (- t2 t1)))
                                (.push draw (parallel/draw-ms strips)))
                              (swap! state update :k inc)
                              ;; the next frame from a fresh task, as a page's next frame would be
                              (js/setTimeout next! 0))))
               wait (fn wait [tries]
                      (cond
                        (:broken @@p) (do (.remove canvas) (reject (js/Error. (str "pool: " (:broken @@p)))))
                        (parallel/ready? @p (js/performance.now)) (next!)
                        (> tries 500) (do (.remove canvas) (reject (js/Error. "pool: workers did not start")))
                        :else (js/setTimeout #(wait (inc tries)) 10)))]
           (reset! p (parallel/start! threads {:blit (keyword blit) :on-frame on-frame}))
           (wait 0)))))))

;; the name bench/run.js calls (the function lived in raycaster.parallel)
(goog/exportSymbol "raycaster.parallel.bench_frames" bench-frames)
