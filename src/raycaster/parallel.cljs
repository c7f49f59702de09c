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
  (:require [raycaster.render.frame :as frame]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.texture :as tex]
            [raycaster.render.view :as view]
            [raycaster.settings :as settings]
            [raycaster.things :as things]))

(goog-define ^{:doc "The worker script's URL, relative to the page (the
  shadow-cljs build sets its own; empty: no workers, as in `npm run dev`,
  which builds none)."} worker-url "js/worker.js")

(def max-threads
  "The most workers a pool starts (the threads setting's upper limit,
  raycaster.settings/threads-limits)."
  (second settings/threads-limits))

(def timeout-ms "How long a frame's strips may take before the pool is given up, ms." 2000)

(defn auto-threads
  "The drawing threads for `cores` (navigator.hardwareConcurrency, nil
  when unknown): one worker per core but the one the main thread keeps
  (it casts, blits and composites every frame), at most `max-threads`; 1
  (the page draws alone) on one or two cores or when unknown."
  [cores]
  ;; on two cores, two workers and the main thread contend for them: a
  ;; turning 1024x512 frame then took more time and about 1.6x the CPU of
  ;; the page drawing alone, in Chromium and in Firefox alike
  (if (and (number? cores) (>= cores 3)) (min max-threads (dec (js/Math.floor cores))) 1))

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

(defn textures-message
  "The message each worker gets first: the page's textures (the walls',
  floor's and ceiling's, raycaster.render.view/textures, and the things'),
  copied to the worker, which then need not generate them (a third of a
  second each, measured in Node)."
  []
  #js {:textures (tex/set-arrays @view/textures) :things @things/textures})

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
      (let [textures (textures-message)
            ws (mapv (fn [i]
                       (let [^js w (js/Worker. (or url worker-url))]
                         (set! (.-onmessage w) (fn [^js e] (on-reply! p i (.-data e))))
                         ;; a script that does not load or throws: draw alone, quietly
                         (set! (.-onerror w) (fn [^js e]
                                               (.preventDefault e)
                                               (fail! p (str "worker " i " failed: " (or (.-message e) "no script")))))
                         (set! (.-onmessageerror w) (fn [_] (fail! p (str "worker " i ": a message did not arrive"))))
                         (.postMessage w textures)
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
  overlays' `marks` (raycaster.render.frame/draw!'s, as a JS object: its
  numbers and typed arrays as they are, posting copies them), the buffer
  to draw into (nil: the worker makes one) and its byte offset."
  [id w h [x0 sw] msg-rays msg-style marks buf off]
  #js {:id id :fw w :h h :x0 x0 :w sw :rays msg-rays :style msg-style
       :marks (clj->js marks) :buf buf :off off})

(defn post!
  "Sends a `w` x `h` frame to the workers of pool atom `p` (which must be
  `ready?`): RayBuffer `rays`, `columns` (the per-column RayBuffer of a
  textured floor, or nil), view `style`, overlay `marks` (`:wrong` flags,
  `:mark` ray, `:walked` flags; see `raycaster.render.frame/draw!`); `started` the frame's
  start time (ms) and `info` anything, both handed to `:on-frame`. Returns
  the number of strips, or nil when posting failed (the pool is then
  broken: draw the frame alone)."
  [p w h rays columns style marks started info]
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
            m (strip-message id w h [x0 sw] msg-rays msg-style marks buf (if sab off 0))]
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
