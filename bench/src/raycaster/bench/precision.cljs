(ns raycaster.bench.precision
  "The bench page's precision runs: how much precision a scene needs, every
  method against the DDA on rooms and corridors from 16 to 65,536 cells
  across. Called from bench/run.js as raycaster.bench.precision.*."
  (:require [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.families :as fam]
            [raycaster.lab.measure :as measure]
            [raycaster.render.meter :as meter]
            [raycaster.render.texture :as tex]))

(def ^:private view-height measure/view-height)
(def ^:private calibrate measure/calibrate)
(def ^:private sample measure/sample)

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
