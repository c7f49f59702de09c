(ns raycaster.parallel
  "The page's drawing workers, main-thread side: a pool of Web Workers
  (`raycaster.worker`), each drawing one strip of columns of every frame
  (`raycaster.render.frame/split`) with the renderer the page uses alone.

  A frame: the main thread casts, `post!` sends each worker the ray data
  and its buffer, the workers draw, and when the last strip is back the
  pool's `:on-frame` callback gets the strips; `put!` puts them on the
  canvas. The strips travel in one of two ways (`:blit`):
  - `:transfer` (default, works on any host): each strip is its own
    ArrayBuffer, transferred to the worker and back, put with
    `putImageData` straight from it (no copy);
  - `:shared` (only where the page is cross-origin isolated): all strips in
    one SharedArrayBuffer both sides hold; `putImageData` takes no shared
    memory, so each strip is copied into an ImageData first.
  A pool that fails (a worker's error, a strip not back within `timeout-ms`)
  is `:broken`: the page draws alone from then on, as it does with one
  thread or without `Worker`."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.render.frame :as frame]
            [raycaster.render.pixels :as pixels]))

(goog-define ^{:doc "The worker script's URL, relative to the page (the
  shadow-cljs build sets its own; empty: no workers, as in `npm run dev`,
  which builds none)."} worker-url "js/worker.js")

(def max-threads "The most workers a pool starts." 8)

(def timeout-ms "How long a frame's strips may take before the pool is given up, ms." 2000)

(defn auto-threads
  "The workers for `cores` (navigator.hardwareConcurrency, nil when
  unknown): one per core, at least 2 where there are 2 cores, at most
  `max-threads`; 1 (draw alone) on one core or when unknown."
  [cores]
  (if (and (number? cores) (>= cores 2)) (min max-threads (js/Math.floor cores)) 1))

(defn threads-for
  "The workers to draw with for setting `t` (`:auto` or a count) on
  `cores` cores: `auto-threads` for `:auto`, else `t` clamped to 1 ..
  `max-threads`."
  [t cores]
  (if (= :auto t) (auto-threads cores) (max 1 (min max-threads t))))

(defn available?
  "True when this page can run workers at all (and its build has a worker
  script)."
  []
  (and (exists? js/Worker) (not= "" worker-url)))

(defn shared-possible?
  "True when the page may share memory with its workers (cross-origin
  isolated, SharedArrayBuffer defined)."
  []
  (and (exists? js/SharedArrayBuffer) (true? js/self.crossOriginIsolated)))

(defn- fail!
  "Marks the pool in atom `p` broken for `reason`, ends its workers."
  [p reason]
  (let [{:keys [workers broken]} @p]
    (when-not broken
      (doseq [^js w workers] (.terminate w))
      (swap! p assoc :broken reason :busy nil))))

(defn- on-reply!
  "Worker `i` of pool atom `p` answered with `^js r`."
  [p i ^js r]
  (let [{:keys [busy on-frame]} @p]
    (cond
      (.-ready r) (swap! p update :ready inc)
      (.-error r) (fail! p (str "worker " i ": " (.-error r)))
      (and busy (== (.-id r) (:id busy)))
      (let [strips (:strips busy)]
        (aset strips i r)
        (when (.-buf r) (swap! p assoc-in [:bufs i] (.-buf r)))
        (if (== 1 (:left busy))
          (do (swap! p assoc :busy nil :frames (inc (:frames @p)))
              (when on-frame (on-frame p strips (:started busy) (:info busy))))
          (swap! p update-in [:busy :left] dec))))))

(defn start!
  "A pool of `n` workers, as an atom: `{:n :workers :ready :busy :broken
  :bufs :blit :frames :on-frame}`. `opts`: `:blit` (`:transfer` or
  `:shared`; `:shared` only where `shared-possible?`), `:on-frame`
  (pool, strips, start time, info -> anything), called when a frame's
  strips are all back, `:url` the worker script. A worker that cannot start leaves
  the pool broken, never throws."
  [n {:keys [blit on-frame url]}]
  (let [blit (if (and (= :shared blit) (shared-possible?)) :shared :transfer)
        p (atom {:n n :workers [] :ready 0 :busy nil :broken nil :bufs (vec (repeat n nil))
                 :blit blit :frames 0 :on-frame on-frame :geometry nil})]
    (try
      (let [ws (mapv (fn [i]
                       (let [^js w (js/Worker. (or url worker-url))]
                         (set! (.-onmessage w) (fn [^js e] (on-reply! p i (.-data e))))
                         ;; a script that does not load or throws: draw alone, quietly
                         (set! (.-onerror w) (fn [^js e]
                                               (.preventDefault e)
                                               (fail! p (str "worker " i " failed: " (or (.-message e) "no script")))))
                         (set! (.-onmessageerror w) (fn [_] (fail! p (str "worker " i ": a message did not arrive"))))
                         w))
                     (range n))]
        (swap! p assoc :workers ws))
      (catch :default e (fail! p (str "no workers: " (ex-message e)))))
    p))

(defn stop!
  "Ends the workers of pool atom `p` (nil: nothing)."
  [p]
  (when p
    (doseq [^js w (:workers @p)] (.terminate w))
    (swap! p assoc :broken "stopped" :busy nil)))

(defn busy?
  "True when pool atom `p` has a frame in flight at time `now` (ms); one in
  flight longer than `timeout-ms` breaks the pool instead."
  [p now]
  (let [{:keys [busy]} @p]
    (when (and busy (> (- now (:started busy)) timeout-ms))
      (fail! p (str "a frame took over " timeout-ms " ms")))
    (some? (:busy @p))))

(defn ready?
  "True when pool atom `p` can take a frame at time `now` (ms): every
  worker started, none failed, no frame in flight (see `busy?`)."
  [p now]
  (and (not (busy? p now))
       (let [{:keys [n ready broken]} @p]
         (and (nil? broken) (== n ready)))))

(defn- geometry!
  "The strips of a `w` x `h` frame in pool atom `p`: `[[x0 sw off] ...]`,
  off the byte offset in the shared buffer (`:shared`), made anew when the
  size changes (dropping buffers of the old size)."
  [p w h]
  (let [{:keys [n geometry blit]} @p]
    (if (= [w h] (:size geometry))
      geometry
      (let [parts (frame/split w n)
            offs (reductions + 0 (map (fn [[_ sw]] (pixels/strip-bytes sw h)) parts))
            g {:size [w h]
               :strips (mapv (fn [[x0 sw] off] [x0 sw off]) parts offs)
               :sab (when (= :shared blit) (js/SharedArrayBuffer. (last offs)))
               :images (when (= :shared blit)
                         (mapv (fn [[_ sw]] (js/ImageData. sw h)) parts))}]
        (swap! p assoc :geometry g :bufs (vec (repeat n nil)))
        g))))

(defn strip-message
  "The message asking a worker for columns [x0, x0 + sw) of frame `id`, `w`
  x `h`: `msg-rays` and `msg-style` of `raycaster.render.frame`, the
  overlays (`wrong` flags or nil, `mark` ray or nil), the buffer to draw
  into (nil: the worker makes one) and its byte offset."
  [id w h [x0 sw] msg-rays msg-style wrong mark buf off]
  #js {:id id :fw w :h h :x0 x0 :w sw :rays msg-rays :style msg-style
       :wrong wrong :mark (if mark mark -1) :buf buf :off off})

(defn post!
  "Sends a `w` x `h` frame to the workers of pool atom `p` (which must be
  `ready?`): RayBuffer `rays`, `columns` (the per-column RayBuffer of a
  textured floor, or nil), view `style`, overlay `marks` (`:wrong` flags,
  `:mark` ray; see `raycaster.render.frame/draw!`); `started` the frame's
  start time (ms) and `info` anything, both handed to `:on-frame`. Returns
  the number of strips, or nil when posting failed (the pool is then
  broken: draw the frame alone)."
  [p w h rays columns style {:keys [wrong mark]} started info]
  (let [{:keys [strips sab]} (geometry! p w h)
        {:keys [workers bufs]} @p
        id (inc (:frames @p))
        k (count strips)
        msg-rays (frame/ray-message rays (when-not (identical? rays columns) columns))
        msg-style (frame/style-message style)]
    (swap! p assoc :busy {:id id :left k :started started :info info :strips (make-array k)})
    (try
     (dotimes [i k]
      (let [[x0 sw off] (nth strips i)
            ^js worker (nth workers i)
            buf (or sab (nth bufs i))
            m (strip-message id w h [x0 sw] msg-rays msg-style wrong mark buf (if sab off 0))]
        (if (and buf (not sab))
          (do (swap! p assoc-in [:bufs i] nil)
              (.postMessage worker m #js [buf]))
          (.postMessage worker m))))
     k
     (catch :default e
       (fail! p (str "posting a frame failed: " (ex-message e)))
       nil))))

(defn put!
  "Puts the strips `strips` (the replies of a frame, see `post!`) of pool
  atom `p` on 2D context `ctx`, each at its column: from its own buffer
  (`:transfer`) or copied out of the shared one (`:shared`). Returns nil."
  [p ^js ctx strips]
  (let [{:keys [geometry]} @p
        {:keys [sab images]} geometry]
    (dotimes [i (alength strips)]
      (let [^js r (aget strips i)
            sw (.-w r) h (.-h r)]
        (if sab
          (let [[_ _ off] (nth (:strips geometry) i)
                ^js img (nth images i)]
            (.set (.-data img) (js/Uint8ClampedArray. sab off (* 4 sw h)))
            (.putImageData ctx img (.-x0 r) 0))
          (.putImageData ctx (js/ImageData. (js/Uint8ClampedArray. (.-buf r) 0 (* 4 sw h)) sw h)
                         (.-x0 r) 0))))))

(defn draw-ms
  "The longest worker drawing time of a frame's `strips`, ms."
  [strips]
  (reduce (fn [m ^js r] (max m (.-ms r))) 0 strips))

;; ---------------------------------------------------------------------------
;; For the benchmark (bench/run.js drives it in the built page)

(def ^:private bench-styles
  {"textured" {:fog-distance nil :textured-walls? true :textured-floor? true}
   "flat" {:fog-distance nil :textured-walls? false :textured-floor? false}})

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
           rays (cast/ray-buffer w)
           fb (pixels/framebuffer w h)
           image (js/ImageData. (.-bytes ^pixels/Framebuffer fb) w h)
           base (or (bench-styles mode) (get bench-styles "textured"))
           opts (cast/check-options {:method registry/default-method})
           total (+ warm frames)
           ms #js [] main #js [] draw #js []
           cam (fn [k] {:pos [3.5 2.5] :angle (* 3 k) :fov 66})
           cast! (fn [k] (camera/cast-view! rays g (cam k) :plane opts)
                   (assoc base :origin [3.5 2.5] :columns rays))
           finish (fn [info]
                    (.remove canvas)
                    (resolve (clj->js (merge {:ms ms :main main :draw draw :threads threads :width w :height h :mode mode}
                                             info))))]
       (if (<= threads 1)
         (do (dotimes [k total]
               (let [t0 (js/performance.now)
                     style (cast! k)
                     td (js/performance.now)]
                 (frame/draw! fb rays style {})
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
                           (let [b (name (:blit @@p))] (stop! @p) (finish {:blit b}))
                           (let [t0 (js/performance.now)
                                 style (cast! k)]
                             (post! @p w h rays rays style {} t0 nil)
                             (swap! state assoc :t0 t0 :posted (- (js/performance.now) t0))))))
               on-frame (fn [pool strips _ _]
                          (let [t1 (js/performance.now)]
                            (put! pool ctx strips)
                            (.getImageData ctx 0 0 1 1)
                            (let [t2 (js/performance.now)
                                  {:keys [k t0 posted]} @state]
                              (when (>= k warm)
                                (.push ms (- t2 t0))
                                (.push main (+ posted (- t2 t1)))
                                (.push draw (draw-ms strips)))
                              (swap! state update :k inc)
                              ;; the next frame from a fresh task, as a page's next frame would be
                              (js/setTimeout next! 0))))
               wait (fn wait [tries]
                      (cond
                        (:broken @@p) (do (.remove canvas) (reject (js/Error. (str "pool: " (:broken @@p)))))
                        (ready? @p (js/performance.now)) (next!)
                        (> tries 500) (do (.remove canvas) (reject (js/Error. "pool: workers did not start")))
                        :else (js/setTimeout #(wait (inc tries)) 10)))]
           (reset! p (start! threads {:blit (keyword blit) :on-frame on-frame}))
           (wait 0)))))))
