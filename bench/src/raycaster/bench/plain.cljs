(ns raycaster.bench.plain
  "The bench page's comparisons with plain JavaScript: the cljs DDA against
  bench/page/plain-dda.js on the same aimed rays (`plain-compare`), and
  where the gap goes, plain-JS variants that each add one piece of the cljs
  walk's work (`plain-probe`, bench/page/plain-variants.js). Called from
  bench/run.js and bench/plain_probe.js as raycaster.bench.plain.*."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.core :as core]
            [raycaster.cast.registry :as registry]
            [raycaster.exact :as exact]
            [raycaster.lab.measure :as measure])
  (:require-macros [raycaster.cast :refer [cast-loop!]]))

(def ^:private rays-per-view measure/rays-per-view)
(def ^:private views measure/views)
(def ^:private stats measure/stats)
(def ^:private calibrate measure/calibrate)
(def ^:private sample measure/sample)
;; the frame's method, as raycaster.bench times it
(def ^:private frame-opts (measure/method-opts "dda" 0))

;; --- plain JavaScript DDA ------------------------------------------------------------

(defn aimed-views
  "Every fixed view aimed under the plane projection: [view buffer] pairs."
  []
  (mapv (fn [v] [v (camera/aim! (cast/ray-buffer rays-per-view) (:cam v) :plane)]) @views))

(defn cljs-cast-only!
  "cast-view! without the aim: `raycaster.cast/cast-all!` on aimed rays."
  [buf grid x y {:keys [method step max-distance]}]
  (cast/cast-all! buf grid x y method step max-distance))

(defn ^:export plain-compare
  "The cljs DDA against bench/page/plain-dda.js on the same directions and
  tiles (plane projection, every fixed view). Checks that both return the
  same lengths (to 1e-12) and cells, then times, interleaved: cljs cast loop
  (`raycaster.cast/cast-all!`, `cast-view!` without aiming), plain JS,
  and cljs `cast-view!` (aim included), each warmed up first
  (`raycaster.lab.measure/calibrate`: `:warm-up` per timed function).
  The ratios are cljs's speed over plain JS's (JS's time over cljs's),
  each the median of the samples' own (paired) ratios."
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
        nsr (fn [k] (stats (mapv #(/ (* (nth % k) 1e6) rays) ts)))
        ;; each ratio is the median of the samples' own ratios: the two
        ;; sides of a sample run back to back, so a host slower for a
        ;; second (or a collector's pause in one side) moves one ratio, not
        ;; the median of one side against the other's
        paired (fn [k] (mapv #(/ (nth % 1) (nth % k)) ts))]
    (clj->js {:rays rays :check check
              :cljs-cast-ns-per-ray (nsr 0) :js-ns-per-ray (nsr 1) :cljs-view-ns-per-ray (nsr 2)
              :ratio-cast (:median (stats (paired 0)))
              :ratio-view (:median (stats (paired 2)))
              :warm-up {:cljs-cast (:warm-up c-cljs) :js (:warm-up c-js) :cljs-view (:warm-up c-view)}
              ;; per-sample ratios, for their spread
              :ratio-cast-samples (paired 0)})))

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
