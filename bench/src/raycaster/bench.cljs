(ns raycaster.bench
  "The benchmark page: fixed scenes and camera poses, and one exported
  function per measurement. bench/run.js drives these from headless
  Chromium and turns their JSON into bench/results, docs/bench.md and the
  charts. Every timed loop runs the library's real hot paths
  (`raycaster.camera/cast-view!`, `raycaster.render.view/draw-*!`) on buffers
  allocated once, outside the timing."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.core :as core]
            [raycaster.cast.registry :as registry]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.lab.measure :as measure]
            [raycaster.lab.warmup :as warmup]
            [raycaster.maps :as maps]
            [raycaster.meter :as meter]
            [raycaster.render.execute :as execute]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.plan :as plan]
            [raycaster.render.sprites :as sprites]
            [raycaster.render.view :as view]
            [raycaster.settings :as settings]
            [raycaster.state :as state]
            [raycaster.texture :as tex]
            [clojure.string :as str])
  (:require-macros [raycaster.cast :refer [cast-loop!]]))

;; --- the scenes and the measurement: raycaster.lab.measure ---------------------

(def fov measure/fov)
(def rays-per-view measure/rays-per-view)
(def poses-per-scene measure/poses-per-scene)
(def view-height measure/view-height)
(def ^:private views measure/views)
(def ^:private now measure/now)
(def ^:private stats measure/stats)
(def ^:private calibrate measure/calibrate)
(def ^:private sample measure/sample)
(def ^:private method-opts measure/method-opts)
(def ^:private stepped? measure/stepped?)

(defn- sum-steps [^cast/RayBuffer buf]
  (let [s (.-steps buf)] (areduce s i acc 0 (+ acc (aget s i)))))

;; --- cost ----------------------------------------------------------------------

(defn ^:export cost
  "Times `cast-view!` of every fixed view with `method` (a registry name;
  `step` for march) under `projection` (`raycaster.lab.measure/cost-task`
  run to the end, the Lab's measurement). Each sample casts all the views
  `reps` times and lasts at least `min-ms`, after the warm-up of
  `raycaster.lab.warmup/rule` (the result's `:warm-up` says how many rounds)."
  [method step projection min-ms samples]
  (clj->js (measure/run-to-end! (measure/cost-task @views {:method method :step step
                                                    :projection (keyword projection)
                                                    :rays rays-per-view :min-ms min-ms
                                                    :samples samples}))))

;; --- accuracy ------------------------------------------------------------------

(defn ^:export prepare-exact
  "Computes (and caches) the exact reference for `projection`; returns the ms taken."
  [projection]
  (:ms (measure/run-to-end! (measure/exact-task @views :bench (keyword projection) rays-per-view))))

(defn ^:export accuracy
  "Every fixed view cast with `method` under `projection`, against the exact
  reference (`raycaster.lab.measure/accuracy-task` run to the end, the
  Lab's measurement)."
  [method step projection]
  (clj->js (measure/run-to-end! (measure/accuracy-task @views :bench {:method method :step step
                                                               :projection (keyword projection)
                                                               :rays rays-per-view}))))

;; --- error against length --------------------------------------------------------

(def long-map-size 600)

(def ^:private long-map
  (delay
    (let [n long-map-size]
      (grid/parse
       (str/join
        "\n" (for [y (range n)]
               (apply str (for [x (range n)]
                            (if (or (= x 0) (= y 0) (= x (dec n)) (= y (dec n))) "#" ".")))))
       "open-600"))))

(defn- long-rays
  "`n` rays in the empty 600x600 walled map, each aimed at a point of the west
  wall's inner face from a length drawn log-uniformly in [1, 560]."
  [n]
  (let [r (fam/rng 600)
        hi (dec long-map-size)]
    (loop [acc [] k 0]
      (if (or (>= (count acc) n) (> k (* 1000 n)))
        acc
        (let [l (js/Math.pow 10 (* (r) (js/Math.log10 560)))
              a (* (/ js/Math.PI 180) (+ 120 (* 120 (r))))
              dx (js/Math.cos a) dy (js/Math.sin a)
              ty (+ 1.5 (* (r) (- hi 3)))
              ox (- 1 (* l dx)) oy (- ty (* l dy))]
          (if (and (< 1.01 ox (- hi 0.01)) (< 1.01 oy (- hi 0.01)))
            (recur (conj acc [ox oy dx dy]) (inc k))
            (recur acc (inc k))))))))

(def ^:private long-exact (atom nil))

(defn ^:export error-vs-length
  "Rays of every length in a big open map: per ray [exact length, error,
  wrong-cell 0/1] for `method`, as a JS array of arrays."
  [method step n]
  (let [g @long-map
        rays (long-rays n)
        ex (or (and @long-exact (= (count @long-exact) (count rays)) @long-exact)
               (reset! long-exact (mapv (fn [[ox oy dx dy]] (exact/cast-exact g [ox oy] [dx dy])) rays)))
        {m :method s :step} (method-opts method step)
        b (cast/ray-buffer 1)]
    (clj->js
     (mapv (fn [[ox oy dx dy] e]
             (aset (.-dir-x b) 0 dx) (aset (.-dir-y b) 0 dy) (aset (.-corr b) 0 1)
             (cast/cast-into! b 0 g ox oy m s js/Infinity)
             (let [hit (>= (aget (.-tile b) 0) 0)]
               [(:length e) (js/Math.abs (- (aget (.-len b) 0) (:length e)))
                (if (or (not= hit (:hit? e))
                        (and hit (not= (:cell e) [(aget (.-cell-x b) 0) (aget (.-cell-y b) 0)])))
                  1 0)]))
           rays ex))))

;; --- projection geometry ---------------------------------------------------------

(def straight-angle "Degrees between the view direction and the wall's normal." 25)
(def straight-depth "Camera's distance from the wall face, map units." 3.25)

(def ^:private wall-map
  (delay
    (let [w grid/max-size]
      (grid/parse
       (str/join
        "\n" (concat [(apply str (repeat w "1"))]
                     (repeat 6 (str "#" (apply str (repeat (- w 2) ".")) "#"))
                     [(apply str (repeat w "#"))]))
       "long-wall"))))

(defn- line-deviation
  "Max perpendicular distance of points (xs[i], ys[i]) from the line through
  the first and last point (chord) and from their least-squares line."
  [xs ys]
  (let [n (count xs)]
    (if (< n 3)
      {:chord 0 :fit 0}
      (let [mx (/ (reduce + xs) n) my (/ (reduce + ys) n)
            sxx (reduce + (map #(let [d (- % mx)] (* d d)) xs))
            sxy (reduce + (map #(* (- %1 mx) (- %2 my)) xs ys))
            k (/ sxy sxx)
            fit (/ (reduce max (map #(js/Math.abs (- %2 (+ my (* k (- %1 mx))))) xs ys))
                   (js/Math.sqrt (+ 1 (* k k))))
            x0 (first xs) y0 (first ys) x1 (peek xs) y1 (peek ys)
            len (js/Math.hypot (- x1 x0) (- y1 y0))
            chord (reduce max (map #(/ (js/Math.abs (- (* (- x1 x0) (- y0 %2)) (* (- x0 %1) (- y1 y0))))
                                       len)
                                   xs ys))]
        {:chord chord :fit fit}))))

(defn ^:export straightness
  "A camera `straight-depth` from a 4094-cell straight wall, turned
  `straight-angle` degrees from its normal, 1920 columns under `projection`
  at `fov-deg`: how far the wall's top edge, y = (1080 - 1080/d)/2 per column
  hitting it, departs from a straight line, in pixels (DDA)."
  [projection fov-deg]
  (let [g @wall-map
        buf (cast/ray-buffer 1920)
        ;; the wall is row 0, the camera below it looks towards -y (270 degrees)
        cam {:pos [(/ (:width g) 2) (+ 1 straight-depth)] :angle (+ 270 straight-angle) :fov fov-deg}
        wall (.charCodeAt "1" 0)]
    (camera/cast-view! buf g cam (keyword projection) (method-opts "dda" 0))
    (let [cols (filterv #(= wall (aget (.-tile buf) %)) (range 1920))
          xs (mapv #(+ % 0.5) cols)
          ys (mapv #(/ (- view-height (meter/column-height view-height (aget (.-dist buf) %))) 2) cols)
          dev (line-deviation xs ys)]
      (clj->js {:projection projection :fov fov-deg :columns (count cols)
                :chord-px (:chord dev) :fit-px (:fit dev)
                :top-min (when (seq ys) (reduce min ys)) :top-max (when (seq ys) (reduce max ys))}))))

;; --- frame time --------------------------------------------------------------------

(def frame-height 1080)
(def ^:private flat {:fog-distance nil})
(def ^:private frame-opts (method-opts "dda" 0))

(defn- frame-setup [w]
  (let [fb (pixels/framebuffer w frame-height)
        ^js canvas (.createElement js/document "canvas")]
    (set! (.-width canvas) w)
    (set! (.-height canvas) frame-height)
    (.appendChild (.-body js/document) canvas)
    {:fb fb :rays (cast/ray-buffer w) :canvas canvas
     :ctx (.getContext canvas "2d")
     :image (js/ImageData. (.-bytes ^pixels/Framebuffer fb) w frame-height)}))

(defn- frame-teardown [{:keys [^js canvas]}]
  (.remove canvas))

(def ^:private frame-styles
  "The frames' render styles: `flat` today's picture (flat walls, flat
  floor and ceiling), `textured` walls, floor and ceiling textured. No fog."
  {"flat" {:fog-distance nil}
   "textured" {:fog-distance nil :textured-walls? true :textured-floor? true}})

(def frame-stage-keys
  "The stages `frame-stages` times, in order."
  [:cast :columns :floor :walls :minimap :blit :total])

(defn ^:export frame-stages
  "Whole frames at `w` x 1080, one ray per column, DDA, plane projection, no
  fog, in `mode` (a key of `frame-styles`), each stage timed: cast
  (`cast-view!`), columns (`prepare-columns!`: per column the wall's rows,
  texture column and fog, per row the flat background), floor and ceiling
  (`draw-floor!`; empty for flat walls over a flat floor, whose walls pass
  paints whole rows), walls (`draw-walls!`), minimap (`draw-minimap!`),
  blit (`putImageData` then a 1-pixel `getImageData`, which waits for the
  put to complete). First a warm-up of `raycaster.lab.warmup/rule`, in
  rounds of whole passes over the fixed views, until a pass's time settles;
  then each sample draws every fixed view once (or more frames, to last
  `min-ms`). Returns per sample {frames, cast, columns, floor, walls,
  minimap, blit, total} in ms per frame, and the warm-up (`:warm-up`,
  `raycaster.lab.warmup/summary`, ms per pass)."
  [w mode samples min-ms]
  (let [{:keys [fb rays ^js ctx image] :as s} (frame-setup w)
        vs @views
        nv (count vs)
        base-style (or (frame-styles mode) (throw (ex-info (str "unknown frame mode " mode) {})))
        ;; the styles are built outside the timing (one per view: the origin)
        styles (mapv #(view/full-style (assoc base-style :origin (:pos (:cam %)) :columns rays)) vs)
        acc (js/Float64Array. 7)
        one! (fn [k]
               (let [v (nth vs k) style (nth styles k)
                     t0 (now)
                     _ (camera/cast-view! rays (:grid v) (:cam v) :plane frame-opts)
                     t1 (now)
                     _ (view/prepare-columns! fb rays style)
                     t2 (now)
                     _ (view/draw-floor! fb style)
                     t3 (now)
                     _ (view/draw-walls! fb style)
                     t4 (now)
                     _ (minimap/draw-minimap! fb (:grid v) rays (:pos (:cam v)))
                     t5 (now)
                     _ (.putImageData ctx image 0 0)
                     _ (.getImageData ctx 0 0 1 1)
                     t6 (now)]
                 (aset acc 0 (+ (aget acc 0) (- t1 t0)))
                 (aset acc 1 (+ (aget acc 1) (- t2 t1)))
                 (aset acc 2 (+ (aget acc 2) (- t3 t2)))
                 (aset acc 3 (+ (aget acc 3) (- t4 t3)))
                 (aset acc 4 (+ (aget acc 4) (- t5 t4)))
                 (aset acc 5 (+ (aget acc 5) (- t6 t5)))
                 (aset acc 6 (+ (aget acc 6) (- t6 t0)))))]
    (let [wu (warmup/warm-up! #(dotimes [k nv] (one! k)) now)
          res (vec (for [_ (range samples)]
                     (do (.fill acc 0)
                         (let [t0 (now)
                               frames (loop [k 0]
                                        (one! (mod k nv))
                                        (if (or (< (inc k) nv) (< (- (now) t0) min-ms))
                                          (recur (inc k))
                                          (inc k)))]
                           (into {:frames frames}
                                 (map (fn [key i] [key (/ (aget acc i) frames)])
                                      frame-stage-keys (range 7)))))))]
      (frame-teardown s)
      (clj->js {:width w :height frame-height :rays w :mode mode :samples res
                :warm-up (warmup/summary wu)}))))

;; --- things and doors ----------------------------------------------------------------

(def things-pose
  "The camera of `things-cost` on the built-in map halls: at the great
  hall's east end looking west across its things (how many show is
  measured, not assumed)."
  {:pos [28.9 5.5] :angle 180 :fov 120})

(defn- bare-text
  "Map text `text` with the characters matching `re` (things, doors)
  replaced by empty cells."
  [text re]
  (str/replace text re "."))

(defn ^:export things-cost
  "The cost of things and doors in a frame: the built-in map halls at
  `w` x `h`, one ray per column, DDA, plane projection, the page's
  settings with textured walls, floor and ceiling, no meter, against the
  same view of the map with its things and doors replaced by empty cells
  (`bare`), and of the map with only its things removed (`doors`: what
  the sprite pass alone costs), each frame cast and drawn through the
  frame plan and its executor on the main thread
  (raycaster.render.execute). All three warmed up
  (`raycaster.lab.warmup/rule`), then `samples` rounds, each a sample of
  every frame in turn (a sample lasts at least `min-ms`). Returns ms per
  frame of each, the ratio of each round (things and doors / bare) and
  their median, the same against the doors-only map, the things drawn
  (`:things-in-view`, raycaster.render.sprites/prepare!'s count) and the
  door cells whose leaves the view's rays end on."
  [w h samples min-ms]
  (let [text (maps/text "halls")
        g (grid/parse text "halls")
        plan-of (fn [grid] (plan/plan {:grid grid :camera things-pose :projection :plane :width w :height h
                                       :rays w :method :dda
                                       :max-distance (plan/max-distance (assoc settings/defaults :fov (:fov things-pose) :projection :plane))
                                       :settings {:textures? true :floor :textured}}))
        frame-of (fn [grid]
                   (let [p (plan-of grid) b (execute/buffers p nil)]
                     [b (fn [] (execute/cast! p b) (execute/draw! p b {}))]))
        [b1 f1] (frame-of g)
        [_ f0] (frame-of (grid/parse (bare-text text #"[a-z|-]") "halls-bare"))
        [_ fd] (frame-of (grid/parse (bare-text text #"[a-z]") "halls-doors"))
        _ (f1)
        n (.-n ^sprites/Sprites (:sprites b1))
        ^js rays (:rays b1)
        doors (count (into #{} (keep (fn [i] (let [t (aget (.-tile rays) i)]
                                               (when (grid/door-code? t)
                                                 [(aget (.-cell-x rays) i) (aget (.-cell-y rays) i)]))))
                           (range (.-n rays))))
        cs (mapv #(calibrate % min-ms) [f1 f0 fd])
        reps (apply max (map :reps cs))
        rounds (vec (for [_ (range samples)]
                      (let [a (sample f0 reps) d (sample fd reps) b (sample f1 reps)] [a b d])))
        ratios (mapv (fn [[a b _]] (/ b a)) rounds)
        door-ratios (mapv (fn [[_ b d]] (/ b d)) rounds)]
    (clj->js {:width w :height h :map "halls" :pose things-pose :projection "plane"
              :things-in-view n :doors-in-view doors :things-on-map (grid/thing-count g)
              :doors-on-map (.-length (grid/door-cells g))
              :bare-ms (stats (mapv first rounds)) :things-ms (stats (mapv second rounds))
              :doors-ms (stats (mapv peek rounds))
              :ratios ratios :ratio (:median (stats ratios)) :target 1.15
              :sprite-ratios door-ratios :sprite-ratio (:median (stats door-ratios))
              :warm-up (zipmap [:things :bare :doors] (map :warm-up cs)) :reps reps})))

;; --- big open maps -----------------------------------------------------------------

(defn- open-room
  "An empty `n` x `n` map with walls all round (map text)."
  [n]
  (let [wall (apply str (repeat n "#"))
        row (str "#" (apply str (repeat (- n 2) ".")) "#")]
    (str/join "\n" (concat [wall] (repeat (- n 2) row) [wall]))))

(def big-rays "Rays per frame on the big maps (the issue's 520)." 520)

(defn ^:export big-map
  "The cast on an empty `n` x `n` room (walls all round), camera in the
  middle, `big-rays` fan rays, DDA: with fog off (every ray walks to the
  far wall) and with fog on (rays stop where the page's fog is complete,
  `raycaster.state/max-distance`). Per mode: ms per frame (median of
  `samples`), steps (cells crossed) per ray, ns per crossed cell."
  [n samples min-ms]
  (let [t0 (now)
        g (grid/parse (open-room n) (str "open-" n))
        parse-ms (- (now) t0)
        buf (cast/ray-buffer big-rays)
        cam {:pos [(+ 0.37 (quot n 2)) (+ 0.61 (quot n 2))] :angle 23 :fov fov}
        page (state/initial-state)
        run (fn [fog?]
              (let [opts {:method :dda :step 0.01
                          :max-distance (state/max-distance (assoc page :fog? fog? :fov fov :projection :fan))}
                    f #(camera/cast-view! buf g cam :fan opts)
                    _ (f)
                    steps (sum-steps buf)
                    {:keys [reps warm-up]} (calibrate f min-ms)
                    ms (vec (repeatedly samples #(sample f reps)))
                    med (:median (stats ms))]
                {:fog fog? :max-distance (:max-distance opts) :ms-per-frame (stats ms) :warm-up warm-up
                 :steps-per-ray (/ steps big-rays) :ns-per-step (/ (* med 1e6) steps)}))]
    (clj->js {:size n :rays big-rays :parse-ms parse-ms :fog-off (run false) :fog-on (run true)})))

;; --- plain JavaScript DDA ------------------------------------------------------------

(defn- aimed-views
  "Every fixed view aimed under the plane projection: [view buffer] pairs."
  []
  (mapv (fn [v] [v (camera/aim! (cast/ray-buffer rays-per-view) (:cam v) :plane)]) @views))

(defn- cljs-cast-only!
  "cast-view! without the aim: `raycaster.cast/cast-all!` on aimed rays."
  [buf grid x y {:keys [method step max-distance]}]
  (cast/cast-all! buf grid x y method step max-distance))

(defn ^:export plain-compare
  "The cljs DDA against bench/page/plain-dda.js on the same directions and
  tiles (plane projection, every fixed view). Checks that both return the
  same lengths (to 1e-12) and cells, then times, interleaved: cljs cast loop
  (`raycaster.cast/cast-all!`, `cast-view!` without aiming), plain JS,
  and cljs `cast-view!` (aim included), each warmed up first
  (`raycaster.lab.measure/calibrate`: `:warm-up` per timed function)."
  [min-ms samples]
  (let [avs (aimed-views)
        out-len (js/Float64Array. rays-per-view)
        out-cell (js/Int32Array. rays-per-view)
        view-buf (cast/ray-buffer rays-per-view)
        rays (* rays-per-view (count avs))
        check (reduce
               (fn [acc [v ^cast/RayBuffer b]]
                 (let [{:keys [grid cam]} v [x y] (:pos cam) w (:width grid)]
                   (cljs-cast-only! b grid x y frame-opts)
                   (js/plainDda (:tiles grid) w (:height grid) x y (.-dir-x b) (.-dir-y b)
                                rays-per-view js/Infinity out-len out-cell)
                   (reduce (fn [acc i]
                             (let [cell (if (>= (aget (.-tile b) i) 0)
                                          (+ (* (aget (.-cell-y b) i) w) (aget (.-cell-x b) i))
                                          -1)
                                   d (js/Math.abs (- (aget (.-len b) i) (aget out-len i)))]
                               (-> acc (update :max-diff max d)
                                   (update :cell-mismatch + (if (= cell (aget out-cell i)) 0 1)))))
                           acc (range rays-per-view))))
               {:max-diff 0 :cell-mismatch 0} avs)
        f-cljs #(doseq [[v b] avs]
                  (let [[x y] (:pos (:cam v))] (cljs-cast-only! b (:grid v) x y frame-opts)))
        f-js #(doseq [[v ^cast/RayBuffer b] avs]
                (let [g (:grid v) [x y] (:pos (:cam v))]
                  (js/plainDda (:tiles g) (:width g) (:height g) x y (.-dir-x b) (.-dir-y b)
                               rays-per-view js/Infinity out-len out-cell)))
        f-view #(doseq [[v _] avs]
                  (camera/cast-view! view-buf (:grid v) (:cam v) :plane frame-opts))
        c-cljs (calibrate f-cljs min-ms)
        c-js (calibrate f-js min-ms)
        c-view (calibrate f-view min-ms)
        ts (vec (for [_ (range samples)]
                  [(sample f-cljs (:reps c-cljs)) (sample f-js (:reps c-js)) (sample f-view (:reps c-view))]))
        nsr (fn [k] (stats (mapv #(/ (* (nth % k) 1e6) rays) ts)))]
    (clj->js {:rays rays :check check
              :cljs-cast-ns-per-ray (nsr 0) :js-ns-per-ray (nsr 1) :cljs-view-ns-per-ray (nsr 2)
              :ratio-cast (/ (:median (nsr 1)) (:median (nsr 0)))
              :ratio-view (/ (:median (nsr 1)) (:median (nsr 2)))
              :warm-up {:cljs-cast (:warm-up c-cljs) :js (:warm-up c-js) :cljs-view (:warm-up c-view)}
              ;; per-sample ratios, for their spread
              :ratio-cast-samples (mapv #(/ (nth % 1) (nth % 0)) ts)})))

;; --- plain JavaScript variants: where the cljs/JS gap goes ----------------------------

(defn- js-buffer
  "A plain object of typed arrays shaped like RayBuffer `b` (its direction
  and corr arrays shared, outputs of its own, plus `cell`, the 2-output
  variants' cell index): what bench/page/plain-variants.js writes."
  [^cast/RayBuffer b]
  (let [n (.-n b)]
    #js {:n n :dirX (.-dir-x b) :dirY (.-dir-y b) :corr (.-corr b)
         :len (js/Float64Array. n) :dist (js/Float64Array. n)
         :hitX (js/Float64Array. n) :hitY (js/Float64Array. n)
         :cellX (js/Int32Array. n) :cellY (js/Int32Array. n) :tile (js/Int32Array. n)
         :side (js/Int8Array. n) :steps (js/Int32Array. n) :cell (js/Int32Array. n)}))

(defn- js-exact-into!
  "The variants' slow path for a direction `scale-lossy?` flags (never on
  the bench's unit rays): raycaster.cast.core/exact-into! into a one-ray
  RayBuffer, copied into slot `i` of js-buffer `jb`."
  [^js jb i tiles w h ox oy gx gy max-dist]
  (let [^cast/RayBuffer r (cast/ray-buffer 1)]
    ;; the variants know no doors: every door closed (no open fractions)
    (core/exact-into! r 0 tiles w h (js/Int32Array. 0) nil ox oy gx gy max-dist :y-first)
    (aset (.-len jb) i (aget (.-len r) 0)) (aset (.-hitX jb) i (aget (.-hit-x r) 0))
    (aset (.-hitY jb) i (aget (.-hit-y r) 0)) (aset (.-cellX jb) i (aget (.-cell-x r) 0))
    (aset (.-cellY jb) i (aget (.-cell-y r) 0)) (aset (.-tile jb) i (aget (.-tile r) 0))
    (aset (.-side jb) i (aget (.-side r) 0)) (aset (.-steps jb) i (aget (.-steps r) 0))
    nil))

(defn- copy-buffer
  "A fresh RayBuffer holding RayBuffer `b`'s outputs (a snapshot)."
  [^cast/RayBuffer b]
  (let [^cast/RayBuffer c (cast/ray-buffer (.-n b))]
    (doseq [k [#(.-len ^cast/RayBuffer %) #(.-dist ^cast/RayBuffer %) #(.-hit-x ^cast/RayBuffer %)
               #(.-hit-y ^cast/RayBuffer %) #(.-cell-x ^cast/RayBuffer %) #(.-cell-y ^cast/RayBuffer %)
               #(.-tile ^cast/RayBuffer %) #(.-side ^cast/RayBuffer %) #(.-steps ^cast/RayBuffer %)]]
      (.set ^js (k c) (k b)))
    c))

(defn- js-view
  "RayBuffer `b`'s outputs under js-buffer's field names (the same arrays)."
  [^cast/RayBuffer b]
  #js {:len (.-len b) :dist (.-dist b) :hitX (.-hit-x b) :hitY (.-hit-y b)
       :cellX (.-cell-x b) :cellY (.-cell-y b) :tile (.-tile b) :side (.-side b) :steps (.-steps b)})

(defn- variant-check
  "Ray by ray, js-buffer `jb` (written by a variant with `outs` outputs, 2 or
  8) against RayBuffer `b` (the cljs walk's) on grid width `w`: lengths to
  1e-12, the cell, and for 8 outputs the hit point (1e-12), tile, side and
  steps. Adds the mismatches to `acc`."
  [acc ^js jb ^cast/RayBuffer b w outs]
  (reduce
   (fn [acc i]
     (let [cell (if (>= (aget (.-tile b) i) 0)
                  (+ (* (aget (.-cell-y b) i) w) (aget (.-cell-x b) i))
                  -1)
           jcell (if (== outs 2)
                   (aget (.-cell jb) i)
                   (if (>= (aget (.-tile jb) i) 0)
                     (+ (* (aget (.-cellY jb) i) w) (aget (.-cellX jb) i))
                     -1))
           d (js/Math.abs (- (aget (.-len b) i) (aget (.-len jb) i)))
           other (and (== outs 8)
                      (or (not (<= (js/Math.abs (- (aget (.-hit-x b) i) (aget (.-hitX jb) i))) 1e-12))
                          (not (<= (js/Math.abs (- (aget (.-hit-y b) i) (aget (.-hitY jb) i))) 1e-12))
                          (not (<= (js/Math.abs (- (aget (.-dist b) i) (aget (.-dist jb) i))) 1e-12))
                          (not= (aget (.-tile b) i) (aget (.-tile jb) i))
                          (not= (aget (.-side b) i) (aget (.-side jb) i))
                          (not= (aget (.-steps b) i) (aget (.-steps jb) i))))]
       (-> acc
           (update :max-diff max d)
           (update :len-mismatch + (if (<= d 1e-12) 0 1))
           (update :cell-mismatch + (if (= cell jcell) 0 1))
           (update :other-mismatch + (if other 1 0)))))
   acc (range (.-n b))))

(defn- cljs-per-ray!
  "The :dda cast loop with the walk called once per ray, as `cast-all!` ran
  it before `defwalk` inlined the walk in the loop: `cast-loop!` over the
  registry entry's `:walk` (raycaster.cast.dda/cast-dda!), same arguments."
  [b grid x y max-dist]
  (let [^js walk (:walk (registry/method :dda))
        tiles (:tiles grid) w (:width grid) h (:height grid)]
    (cast-loop! b i (.call walk nil b i tiles w h x y max-dist))))

(defn ^:export plain-probe
  "Where the cljs DDA's time goes against plain JS (`node bench/plain_probe.js`):
  plainDda, each variant of bench/page/plain-variants.js (plainDda plus one
  piece of cast-dda!'s work, or all of it) and the cljs walk
  (`raycaster.cast/cast-all!` with :dda, as `plain-compare` times it), on the
  same aimed rays (every fixed view, plane projection). Checks every
  variant against the cljs walk first (mismatch counts), then times them
  interleaved, the order rotated each round: `samples` samples of at least
  `min-ms` each. Returns per variant ns per ray (median and spread) and the
  median over rounds of plainDda's time over the variant's (1 = as fast as
  plainDda). Each is warmed up first (`raycaster.lab.measure/calibrate`)."
  [min-ms samples]
  (let [^js pv js/plainVariants
        _ (set! (.. pv -hooks -compareCrossingsBig) exact/compare-crossings-big)
        _ (set! (.. pv -hooks -exactInto) js-exact-into!)
        ^js vs (.-variants pv)
        avs (aimed-views)
        jbs (mapv (fn [[_ b]] (js-buffer b)) avs)
        vjs (map vector avs jbs)
        rays (* rays-per-view (count avs))
        run-plain #(doseq [[[v ^cast/RayBuffer b] ^js jb] vjs]
                     (let [g (:grid v) [x y] (:pos (:cam v))]
                       (js/plainDda (:tiles g) (:width g) (:height g) x y (.-dir-x b) (.-dir-y b)
                                    rays-per-view js/Infinity (.-len jb) (.-cell jb))))
        run-variant (fn [f] #(doseq [[[v _] ^js jb] vjs]
                               (let [g (:grid v) [x y] (:pos (:cam v))]
                                 (f (:tiles g) (:width g) (:height g) x y jb js/Infinity))))
        run-cljs #(doseq [[v b] avs]
                    (let [[x y] (:pos (:cam v))] (cljs-cast-only! b (:grid v) x y frame-opts)))
        run-per-ray #(doseq [[v b] avs]
                       (let [[x y] (:pos (:cam v))] (cljs-per-ray! b (:grid v) x y js/Infinity)))
        entries (into [{:name "plainDda" :outs 2 :adds "plain-dda.js as it is" :f run-plain}]
                      (concat
                       (for [k (js/Object.keys vs)
                             :let [^js e (unchecked-get vs k)]]
                         {:name k :outs (aget e 1) :adds (aget e 2) :f (run-variant (aget e 0))})
                       [{:name "cljsPerRay" :outs 8 :f run-per-ray
                         :adds "cast-dda! called per ray from cast-loop! (cast-all! before the walk was inlined)"}
                        {:name "cljs" :outs 8 :adds "raycaster.cast/cast-all! :dda (cast-dda-all!)" :f run-cljs}]))
        ;; the cljs walk's results, then every variant against them
        _ (run-cljs)
        ;; (cljsPerRay writes into the cljs walk's own buffers: checked
        ;; against a snapshot of them)
        snaps (mapv (fn [[_ b]] (copy-buffer b)) avs)
        zero {:max-diff 0 :len-mismatch 0 :cell-mismatch 0 :other-mismatch 0}
        checks (mapv (fn [{:keys [name outs f]}]
                       (case name
                         "cljs" nil
                         "cljsPerRay" (do (f)
                                          (reduce (fn [acc [[v b] snap]]
                                                    (variant-check acc (js-view b) snap (:width (:grid v)) outs))
                                                  zero (map vector avs snaps)))
                         (do (f)
                             (reduce (fn [acc [[v b] jb]] (variant-check acc jb b (:width (:grid v)) outs))
                                     zero vjs))))
                     entries)
        cals (mapv #(calibrate (:f %) min-ms) entries)
        reps (mapv :reps cals)
        ne (count entries)
        ;; ms per call, [round][entry]; the order rotated by round
        ts (vec (for [r (range samples)]
                  (let [row (make-array ne)]
                    (doseq [j (range ne)
                            :let [k (mod (+ j r) ne)]]
                      (aset row k (sample (:f (nth entries k)) (nth reps k))))
                    (vec row))))
        nsr (fn [k] (stats (mapv #(/ (* (nth % k) 1e6) rays) ts)))]
    (clj->js {:rays rays :views (count avs) :samples samples :min-ms min-ms
              :variants (vec (for [[k {:keys [name outs adds]}] (map-indexed vector entries)]
                               {:name name :outputs outs :adds adds :check (nth checks k)
                                :warm-up (:warm-up (nth cals k))
                                :ns-per-ray (nsr k)
                                :speed-vs-plain (:median (stats (mapv #(/ (nth % 0) (nth % k)) ts)))}))})))

;; --- the step recorder ---------------------------------------------------------------

(defn ^:export recorder-cost
  "What the explain mode's step recorder costs, per method (`methods`, JS
  array of names; `step` for march), plane projection, every fixed view:
  ns per ray, sampled interleaved, of the renderer's path
  (`raycaster.cast/cast-all!`), the same walks ray by ray through
  `cast-into!` (recorder off: the walk `defwalk` compiles without its
  `rec!` forms) and through `cast-traced!` into one reused StepBuffer
  (recorder on). Also checks that the traced walks return the same lengths,
  cells and step counts as the renderer's. Each timed function is warmed up
  first (`raycaster.lab.measure/calibrate`)."
  [methods step min-ms samples]
  (let [avs (aimed-views)
        rec (cast/step-buffer 65536)
        rays (* rays-per-view (count avs))
        one (cast/ray-buffer rays-per-view)]
    (clj->js
     (vec
      (for [m (js->clj methods)
            :let [method (keyword m)
                  opts (assoc frame-opts :method method :step step)
                  {:keys [max-distance]} opts
                  per-ray! (fn [traced?]
                             (doseq [[v ^cast/RayBuffer b] avs]
                               (let [g (:grid v) [x y] (:pos (:cam v))]
                                 (.set (.-dir-x one) (.-dir-x b))
                                 (.set (.-dir-y one) (.-dir-y b))
                                 (dotimes [i rays-per-view]
                                   (if traced?
                                     (cast/cast-traced! one i g x y method step max-distance rec)
                                     (cast/cast-into! one i g x y method step max-distance))))))
                  mismatch (reduce
                            (fn [acc [v ^cast/RayBuffer b]]
                              (let [g (:grid v) [x y] (:pos (:cam v))]
                                (cljs-cast-only! b g x y opts)
                                (.set (.-dir-x one) (.-dir-x b))
                                (.set (.-dir-y one) (.-dir-y b))
                                (+ acc (count (for [i (range rays-per-view)
                                                    :let [_ (cast/cast-traced! one i g x y method step max-distance rec)]
                                                    :when (not (and (= (aget (.-len b) i) (aget (.-len one) i))
                                                                    (= (aget (.-cell-x b) i) (aget (.-cell-x one) i))
                                                                    (= (aget (.-steps b) i) (aget (.-steps one) i)
                                                                       (cast/step-count rec))))]
                                                i)))))
                            0 avs)
                  f-all #(doseq [[v b] avs]
                           (let [[x y] (:pos (:cam v))] (cljs-cast-only! b (:grid v) x y opts)))
                  f-off #(per-ray! false)
                  f-on #(per-ray! true)
                  c-all (calibrate f-all min-ms)
                  c-off (calibrate f-off min-ms)
                  c-on (calibrate f-on min-ms)
                  r-all (:reps c-all) r-off (:reps c-off) r-on (:reps c-on)
                  ts (vec (for [_ (range samples)]
                            [(sample f-all r-all) (sample f-off r-off) (sample f-on r-on)]))
                  nsr (fn [k] (stats (mapv #(/ (* (nth % k) 1e6) rays) ts)))]]
        {:method m :step (when (stepped? m) step) :rays rays :mismatched-rays mismatch
         :renderer-ns-per-ray (nsr 0) :off-ns-per-ray (nsr 1) :on-ns-per-ray (nsr 2)
         :off-over-renderer (/ (:median (nsr 1)) (:median (nsr 0)))
         :on-over-off (/ (:median (nsr 2)) (:median (nsr 1)))
         :warm-up {:renderer (:warm-up c-all) :off (:warm-up c-off) :on (:warm-up c-on)}})))))

;; --- allocation ----------------------------------------------------------------------

(def ^:private alloc-state (atom nil))

(def ^:private tex-style (frame-styles "textured"))

(defn ^:export alloc-run
  "Runs `frames` frames of one stage (\"none\" for the empty harness, \"cast\",
  \"background\" (columns and floor), \"walls\", \"textured\" (columns,
  floor and walls textured), \"minimap\", \"frame\" = the flat four, \"js\" = the
  plain JS DDA on 640-ray views) on the prepared buffers; returns the rays cast."
  [stage frames]
  (let [{:keys [fb rays avs]} @alloc-state
        vs @views nv (count vs)
        out-len (js/Float64Array. rays-per-view)
        out-cell (js/Int32Array. rays-per-view)]
    (dotimes [k frames]
      (let [v (nth vs (mod k nv))]
        (case stage
          "none" nil
          "cast" (camera/cast-view! rays (:grid v) (:cam v) :plane frame-opts)
          "background" (do (view/prepare-columns! fb rays flat) (view/draw-floor! fb flat))
          "walls" (view/draw-walls! fb flat)
          "textured" (let [st (assoc tex-style :origin (:pos (:cam v)) :columns rays)]
                       (view/prepare-columns! fb rays st)
                       (view/draw-floor! fb st)
                       (view/draw-walls! fb st))
          "minimap" (minimap/draw-minimap! fb (:grid v) rays (:pos (:cam v)))
          "frame" (do (camera/cast-view! rays (:grid v) (:cam v) :plane frame-opts)
                      (do (view/prepare-columns! fb rays flat) (view/draw-floor! fb flat))
                      (view/draw-walls! fb flat)
                      (minimap/draw-minimap! fb (:grid v) rays (:pos (:cam v))))
          "js" (let [[av ^cast/RayBuffer b] (nth avs (mod k nv)) g (:grid av) [x y] (:pos (:cam av))]
                 (js/plainDda (:tiles g) (:width g) (:height g) x y (.-dir-x b) (.-dir-y b)
                              rays-per-view js/Infinity out-len out-cell)))))
    (* frames (case stage "js" rays-per-view (.-n ^cast/RayBuffer rays)))))

(defn ^:export alloc-prepare
  "Allocates the buffers of a 1920 x 1080 frame and warms every stage up, so
  that `alloc-run` allocates only what the stages themselves allocate."
  [w]
  (let [s (frame-setup w)
        avs (aimed-views)]
    (reset! alloc-state (assoc s :w w :avs avs))
    (dotimes [_ 3] (doseq [k ["none" "cast" "background" "walls" "textured" "minimap" "frame" "js"]]
                     (alloc-run k 20)))
    w))

;; --- precision: how much a scene needs --------------------------------------------

(def precision-sizes
  "Map sizes of the precision runs, cells across."
  [16 64 256 1024 4096 16384 65536])

(def ^:private precision-rays 1000)

(defn- precision-scene
  "Scene `kind` (\"room\" or \"corridor\") `n` cells across: `{:grid :origin
  :dirs}`, the camera near the far corner (coordinates near n) looking back
  across the map. A room is n x min(n, 256) cells, walls all round and 1 %
  pillars (none next to the camera), rays spread over the quarter towards
  the origin; a corridor is n x 3, rays at slopes 10^-k (k up to log10 n + 1)
  along it."
  [kind n]
  (let [r (fam/rng (+ 1000 n (if (= kind "room") 0 1)))]
    (if (= kind "room")
      (let [h (min n 256)
            g (fam/generated-grid n h (str "room-" n)
                                  (fn [x y] (cond (or (= x 0) (= y 0) (= x (dec n)) (= y (dec h))) 35
                                                  (and (< x (- n 4)) (< y (- h 4)) (< (r) 0.01)) 49
                                                  :else 0)))]
        {:grid g :origin [(- n 1.3) (- h 1.7)]
         :dirs (vec (for [_ (range precision-rays)]
                      (let [a (* js/Math.PI (+ 1 (* 0.5 (+ 0.001 (* 0.998 (r))))))] [(js/Math.cos a) (js/Math.sin a)])))})
      (let [g (fam/generated-grid n 3 (str "corridor-" n)
                                  (fn [x y] (if (or (= x 0) (= y 0) (= x (dec n)) (= y 2)) 35 0)))
            kmax (+ 1 (js/Math.log10 n))]
        {:grid g :origin [(- n 1.2) 1.37]
         :dirs (vec (for [_ (range precision-rays)]
                      [-1 (* (if (< (r) 0.5) -1 1) (js/Math.pow 10 (- (* kmax (r)))))]))}))))

(defn- precision-variants
  "[label method step] for the precision runs: every registry method, the
  march at a step of 0.1."
  []
  (vec (for [m registry/methods]
         (if (contains? (:params m) :step)
           [(str (:label m) " 0.1") (name (:id m)) 0.1]
           [(:label m) (name (:id m)) 0.01]))))

(defn ^:export precision
  "For each map size of `precision-sizes` and scene kind, every method's
  rays against the DDA's (exact cell decisions, lengths within 1e-15
  relative: the stability suite's reference there, far cheaper than the
  rational walk over 65,536 cells): share of rays in a wrong cell (a
  different hit, miss or cell), max length error (map units) and max texel
  error (|u - u_dda| x 64, rays in the right cell), the worst wall
  column height error in pixels at 1080 rows (right cell), the max texel error per
  decade of ray length, and ns per ray (`cast-all!`, best of
  `samples` samples of at least `min-ms`). A method whose limits refuse the
  scene (fixed point's map size, the march's budget) reports `:refused`."
  [kinds sizes min-ms samples]
  (clj->js
   (vec
    (for [kind kinds, n sizes
          :let [{:keys [grid origin dirs]} (precision-scene kind n)
                [ox oy] origin
                k (count dirs)
                aim (fn [^cast/RayBuffer b]
                      (dotimes [i k]
                        (let [[dx dy] (nth dirs i)]
                          (aset (.-dir-x b) i dx) (aset (.-dir-y b) i dy) (aset (.-corr b) i 1)))
                      b)
                ^cast/RayBuffer ref (cast/cast-all! (aim (cast/ray-buffer k)) grid ox oy :dda 0.01 js/Infinity)]
          [label method step] (precision-variants)]
      (let [opts (cast/check-options {:method (keyword method) :step step})
            refused (try (cast/check-work k grid opts) nil (catch :default e (ex-message e)))]
        (if refused
          {:kind kind :size n :label label :method method :refused refused}
          (let [^cast/RayBuffer b (aim (cast/ray-buffer k))
                f #(cast/cast-all! b grid ox oy (keyword method) step js/Infinity)
                _ (f)
                reps (:reps (calibrate f min-ms))
                ms (reduce min (for [_ (range samples)] (sample f reps)))
                acc (volatile! {:wrong 0 :len 0 :texel 0 :col 0 :by-length {}})]
            (dotimes [i k]
              (let [hit (>= (aget (.-tile b) i) 0) rhit (>= (aget (.-tile ref) i) 0)
                    same (and (= hit rhit)
                              (or (not hit) (and (== (aget (.-cell-x b) i) (aget (.-cell-x ref) i))
                                                 (== (aget (.-cell-y b) i) (aget (.-cell-y ref) i)))))
                    l (aget (.-len ref) i)
                    err (js/Math.abs (- (aget (.-len b) i) l))
                    dx (aget (.-dir-x b) i) dy (aget (.-dir-y b) i)
                    texel (if (and same hit)
                            (* tex/size
                               (js/Math.abs
                                (- (tex/face-u (aget (.-side b) i) dx dy (aget (.-hit-x b) i) (aget (.-hit-y b) i)
                                               (aget (.-cell-x b) i) (aget (.-cell-y b) i))
                                   (tex/face-u (aget (.-side ref) i) dx dy (aget (.-hit-x ref) i) (aget (.-hit-y ref) i)
                                               (aget (.-cell-x ref) i) (aget (.-cell-y ref) i)))))
                            0)
                    decade (str (js/Math.pow 10 (js/Math.max 0 (js/Math.floor (js/Math.log10 (js/Math.max l 1))))))]
                (vswap! acc (fn [a] (cond-> a
                                      (not same) (update :wrong inc)
                                      same (update :len max err)
                                      same (update :texel max texel)
                                      (and same hit) (update :col max (js/Math.abs (- (meter/column-height view-height (aget (.-len b) i))
                                                                                      (meter/column-height view-height l))))
                                      (and same hit) (update-in [:by-length decade] (fnil max 0) texel))))))
            (let [{:keys [wrong len texel col by-length]} @acc]
              {:kind kind :size n :label label :method method :rays k
               :wrong-cell-share (/ wrong k) :max-length-error len :max-texel-error texel
               :max-column-px col
               :texel-by-length by-length
               :ns-per-ray (/ (* ms 1e6) k)}))))))))

;; --- page info ---------------------------------------------------------------------

(defn ^:export info
  "The fixed scenes and the timer's observed resolution."
  []
  (let [res (reduce min (for [_ (range 50)]
                          (let [t0 (now)] (loop [] (let [t (now)] (if (= t t0) (recur) (- t t0)))))))]
    (clj->js {:fov fov :rays-per-view rays-per-view :poses-per-scene poses-per-scene
              ;; the registries, for bench/run.js and bench/report.js
              :methods (mapv (fn [m] {:id (name (:id m)) :label (:label m) :stepped (contains? (:params m) :step)})
                             registry/methods)
              :projections (mapv #(name (:id %)) camera/projection-registry)
              :views (mapv (fn [{:keys [grid cam]}]
                             {:map (:name grid) :width (:width grid) :height (:height grid)
                              :pos (:pos cam) :angle (:angle cam)})
                           @views)
              :timer-resolution-ms res
              ;; the warm-up every timed figure runs first
              :warm-up-rule warmup/rule
              :cross-origin-isolated (boolean (.-crossOriginIsolated js/window))
              :user-agent (.-userAgent js/navigator)})))
