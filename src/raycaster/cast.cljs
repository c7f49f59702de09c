(ns raycaster.cast
  "Casting rays on a grid, three ways, behind one contract.

  - `:subcell` the seed article's walk (parent cell, sub cell, diagonal test,
    scale to the crossed side), kept faithful, angle comparisons included;
  - `:dda` the grid traversal of Amanatides and Woo (1987);
  - `:march` fixed-step ray marching, the article's \"ray-miss\" problem made
    measurable.

  Results go into a `RayBuffer`, a structure of typed arrays reused across
  frames, so the per-ray loops create no objects and call no functions
  (docs/bench.md measures what V8 still boxes). `cast-ray` wraps one ray in
  and out of persistent data for the API surface and tests.

  Lengths and points are in map units; a ray's origin cell is the one it
  faces, and the hit is where it first enters a wall. A ray that leaves the
  map, or goes further than the maximum distance, misses."
  (:refer-clojure :exclude [methods])
  (:require [raycaster.cell :as cell])
  (:require-macros [raycaster.cast :refer [hit! miss! limit-miss!]]))

(def methods
  "The casting methods, in the order the UI and the benchmark list them."
  [:subcell :dda :march])

(def ^:const side-x 0)    ; crossed a vertical grid line x = k
(def ^:const side-y 1)    ; crossed a horizontal grid line y = k
(def ^:const side-none 2) ; started inside a wall, or the seed's fallback step

(deftype RayBuffer [n
                    ;; inputs, written by raycaster.camera: unit direction and the
                    ;; factor that turns a ray's length into the drawn distance
                    dir-x dir-y corr
                    ;; outputs, one slot per ray
                    len dist hit-x hit-y cell-x cell-y tile side steps])

(defn ray-buffer
  "A `RayBuffer` for `n` rays, all slots zero."
  [n]
  (RayBuffer. n
              (js/Float64Array. n) (js/Float64Array. n) (js/Float64Array. n)
              (js/Float64Array. n) (js/Float64Array. n)
              (js/Float64Array. n) (js/Float64Array. n)
              (js/Int32Array. n) (js/Int32Array. n)
              (js/Int32Array. n) (js/Int8Array. n) (js/Int32Array. n)))

;; The walks below write their results with the macros hit!, miss! and
;; limit-miss! (raycaster/cast.clj): in-place writes into slot i of the reused
;; buffer, the point of the buffer (no allocation per ray).

(defn subcell-budget
  "The most sub-cell steps a ray may take on a `w` x `h` map: a faithful walk
  crosses one grid line per step, so this leaves room for the extra tiny
  steps its rounding can cause and still bounds the loop."
  [w h]
  (+ 16 (* 4 (+ w h))))

(defn- cast-subcell!
  [^RayBuffer b i tiles w h ox oy max-dist]
  (let [dx (aget (.-dir-x b) i) dy (aget (.-dir-y b) i)
        budget (subcell-budget w h)
        max2 (* max-dist max-dist)]
    (loop [px ox, py oy, side side-none, steps 0]
      (let [cx (cell/parent-coord px dx)
            cy (cell/parent-coord py dy)
            ex (- px ox)
            ey (- py oy)
            l2 (+ (* ex ex) (* ey ey))]
        (cond
          (> l2 max2)
          (limit-miss! b i ox oy dx dy max-dist steps)

          ;; a miss may lie absurdly far away (see the near-edge stability
          ;; family), where the squared length overflows: hypot does not
          (not (and (>= cx 0) (< cx w) (>= cy 0) (< cy h)))
          (miss! b i (js/Math.hypot ex ey) px py steps)

          (not (zero? (aget tiles (+ (* cy w) cx))))
          (hit! b i (js/Math.sqrt l2) px py cx cy (aget tiles (+ (* cy w) cx)) side steps)

          (>= steps budget)
          (miss! b i (js/Math.hypot ex ey) px py steps)

          :else
          (let [sw (cell/sub-extent cx px dx)
                sh (cell/sub-extent cy py dy)
                crossed (cell/crossing-side sw sh dx dy)
                s (case crossed 0 (/ sw dx) 1 (/ sh dy) 1)]
            (recur (+ px (* dx s)) (+ py (* dy s)) crossed (inc steps))))))))

(defn- cast-dda!
  [^RayBuffer b i tiles w h ox oy max-dist]
  ;; Amanatides and Woo (1987): t-max-* is the ray parameter (= length, the
  ;; direction being a unit vector) at the next vertical / horizontal grid
  ;; line, t-delta-* the parameter between two such lines. A zero component
  ;; never reaches a line on its axis: its t-max stays infinite, no division.
  (let [dx (aget (.-dir-x b) i) dy (aget (.-dir-y b) i)
        sx (cond (> dx 0) 1 (< dx 0) -1 :else 0)
        sy (cond (> dy 0) 1 (< dy 0) -1 :else 0)
        ;; the cell the ray faces: on an edge, moving negative, the one before
        cx0 (if (< dx 0) (- (js/Math.ceil ox) 1) (js/Math.floor ox))
        cy0 (if (< dy 0) (- (js/Math.ceil oy) 1) (js/Math.floor oy))
        t-delta-x (if (zero? sx) js/Infinity (/ sx dx))
        t-delta-y (if (zero? sy) js/Infinity (/ sy dy))
        t-max-x (cond (> sx 0) (/ (- (+ cx0 1) ox) dx)
                      (< sx 0) (/ (- cx0 ox) dx)
                      :else js/Infinity)
        t-max-y (cond (> sy 0) (/ (- (+ cy0 1) oy) dy)
                      (< sy 0) (/ (- cy0 oy) dy)
                      :else js/Infinity)
        budget (+ w h 4)]
    (if (not (and (>= cx0 0) (< cx0 w) (>= cy0 0) (< cy0 h)))
      (miss! b i 0 ox oy 0)
      (if (not (zero? (aget tiles (+ (* cy0 w) cx0))))
        (hit! b i 0 ox oy cx0 cy0 (aget tiles (+ (* cy0 w) cx0)) side-none 0)
        (loop [cx cx0, cy cy0, tx t-max-x, ty t-max-y, steps 1]
          (let [vertical (< tx ty)
                ncx (if vertical (+ cx sx) cx)
                ncy (if vertical cy (+ cy sy))
                ;; The length is recomputed from the crossed line itself rather
                ;; than taken from the running sum, so it carries one rounding,
                ;; not one per cell.
                t (if vertical
                    (/ (- (if (> sx 0) ncx cx) ox) dx)
                    (/ (- (if (> sy 0) ncy cy) oy) dy))]
            (cond
              (> t max-dist)
              (limit-miss! b i ox oy dx dy max-dist steps)

              (not (and (>= ncx 0) (< ncx w) (>= ncy 0) (< ncy h)))
              (miss! b i t (+ ox (* dx t)) (+ oy (* dy t)) steps)

              (not (zero? (aget tiles (+ (* ncy w) ncx))))
              (if vertical
                (hit! b i t (if (> sx 0) ncx cx) (+ oy (* dy t)) ncx ncy
                      (aget tiles (+ (* ncy w) ncx)) side-x steps)
                (hit! b i t (+ ox (* dx t)) (if (> sy 0) ncy cy) ncx ncy
                      (aget tiles (+ (* ncy w) ncx)) side-y steps))

              (>= steps budget)
              (miss! b i t (+ ox (* dx t)) (+ oy (* dy t)) steps)

              :else
              (if vertical
                (recur ncx ncy (+ tx t-delta-x) ty (inc steps))
                (recur ncx ncy tx (+ ty t-delta-y) (inc steps))))))))))

(defn- cast-march!
  [^RayBuffer b i tiles w h ox oy max-dist step]
  ;; Samples p_k = o + k*step*d for k = 1, 2, ... and stops at the first one in
  ;; a wall, so the reported point lies up to one step inside it, and a wall
  ;; whose chord along the ray is shorter than the step can be jumped over.
  ;; The sample count is bounded by the map's diagonal as well as max-dist.
  (let [dx (aget (.-dir-x b) i) dy (aget (.-dir-y b) i)
        reach (js/Math.min max-dist (+ 2 (js/Math.sqrt (+ (* w w) (* h h)))))
        budget (+ 1 (js/Math.ceil (/ reach step)))]
    (loop [k 1, pcx (js/Math.floor ox), pcy (js/Math.floor oy)]
      (let [t (* k step)
            x (+ ox (* dx t))
            y (+ oy (* dy t))
            cx (js/Math.floor x)
            cy (js/Math.floor y)]
        (cond
          (> t max-dist)
          (limit-miss! b i ox oy dx dy max-dist k)

          (or (not (and (>= cx 0) (< cx w) (>= cy 0) (< cy h))) (> k budget))
          (miss! b i t x y k)

          (not (zero? (aget tiles (+ (* cy w) cx))))
          (hit! b i t x y cx cy (aget tiles (+ (* cy w) cx))
                (cond (== cy pcy) side-x
                      (== cx pcx) side-y
                      ;; both changed within one step: the later crossing
                      ;; is the one that entered this cell
                      (> (/ (- (if (> dx 0) cx (+ cx 1)) ox) dx)
                         (/ (- (if (> dy 0) cy (+ cy 1)) oy) dy)) side-x
                      :else side-y)
                k)

          :else (recur (inc k) cx cy))))))

(def ^:private method-code {:subcell 0 :dda 1 :march 2})

(defn cast-into!
  "Casts ray `i` of RayBuffer `b` (its unit direction already in `dir-x`,
  `dir-y`) from (ox, oy) on `grid`, writing length, hit point, cell, tile
  (-1 for a miss), side and step count into slot `i`. `method` is a keyword of
  `methods`; `step` is the march step in map units; `max-dist` in map units.
  Returns nil. Inputs are trusted: `cast-ray` is the checked entry point."
  [b i grid ox oy method step max-dist]
  (let [tiles (:tiles grid) w (:width grid) h (:height grid)]
    (case (method-code method)
      0 (cast-subcell! b i tiles w h ox oy max-dist)
      1 (cast-dda! b i tiles w h ox oy max-dist)
      2 (cast-march! b i tiles w h ox oy max-dist step))
    nil))

(defn cast-all!
  "Casts every ray of RayBuffer `b` as `cast-into!` does, then sets each
  ray's distance to its length times its `corr` factor. The grid and the
  method are looked up once, not per ray. Returns `b`."
  [^RayBuffer b grid ox oy method step max-dist]
  (let [tiles (:tiles grid) w (:width grid) h (:height grid)
        code (method-code method)
        n (.-n b) len (.-len b) dist (.-dist b) corr (.-corr b)]
    (loop [i 0]
      (when (< i n)
        (case code
          0 (cast-subcell! b i tiles w h ox oy max-dist)
          1 (cast-dda! b i tiles w h ox oy max-dist)
          2 (cast-march! b i tiles w h ox oy max-dist step))
        ;; deliberate mutation: the buffer is reused frame after frame
        (aset dist i (* (aget len i) (aget corr i)))
        (recur (inc i))))
    b))

(defn check-options
  "Throws a one-line error when `method`, `step` or `max-distance` of a
  casting options map is unusable; returns the options with defaults filled
  in (`:method :dda`, `:step 0.01`, `:max-distance` infinite)."
  [{:keys [method step max-distance] :or {method :dda step 0.01 max-distance js/Infinity}
    :as opts}]
  (when-not (contains? method-code method)
    (throw (ex-info (str "unknown method " (pr-str method) "; expected one of subcell, dda, march")
                    {:option :method})))
  (when-not (and (number? step) (js/isFinite step) (>= step 1e-6))
    (throw (ex-info (str "march step " step " must be a number of at least 1e-6 map units")
                    {:option :step})))
  (when-not (and (number? max-distance) (> max-distance 0))
    (throw (ex-info (str "max distance " max-distance " must be a positive number")
                    {:option :max-distance})))
  (assoc opts :method method :step step :max-distance max-distance))

(defn- show-pair
  "A pair of numbers as `[x, y]` for messages (NaN, Infinity, -0 spelled out)."
  [[x y]]
  (let [f #(if (and (number? %) (zero? %) (neg? (/ 1 %))) "-0" (str %))]
    (str "[" (f x) ", " (f y) "]")))

(defn unit
  "The unit vector `[x y]` along `[dx dy]`; throws a one-line error when the
  direction is zero, NaN or infinite."
  [[dx dy :as d]]
  (when-not (and (number? dx) (number? dy) (js/isFinite dx) (js/isFinite dy))
    (throw (ex-info (str "direction " (show-pair d) " is not a pair of finite numbers")
                    {:option :direction})))
  (let [l (js/Math.hypot dx dy)]
    (when (zero? l)
      (throw (ex-info (str "direction " (show-pair d) " is zero") {:option :direction})))
    [(/ dx l) (/ dy l)]))

(def side-name
  "Side codes to the names the API uses: `:x` for a vertical grid line, `:y`
  for a horizontal one."
  {0 :x 1 :y 2 nil})

(defn read-ray
  "Slot `i` of RayBuffer `b` as a map: `:hit?`, `:length` (map units),
  `:distance` (length times the projection factor), `:point` and `:cell`
  (nil for a miss), `:tile` (char code or nil), `:side` (`:x`, `:y` or nil),
  `:steps`, `:dir` (unit vector)."
  [^RayBuffer b i]
  (let [t (aget (.-tile b) i)
        hit? (>= t 0)]
    {:hit? hit?
     :length (aget (.-len b) i)
     :distance (aget (.-dist b) i)
     :dir [(aget (.-dir-x b) i) (aget (.-dir-y b) i)]
     :point (when hit? [(aget (.-hit-x b) i) (aget (.-hit-y b) i)])
     :cell (when hit? [(aget (.-cell-x b) i) (aget (.-cell-y b) i)])
     :tile (when hit? t)
     :side (when hit? (side-name (aget (.-side b) i)))
     :steps (aget (.-steps b) i)}))

(defn cast-ray
  "Casts one ray on `grid` from `origin` `[x y]` along `direction` `[dx dy]`
  (any non-zero finite length). Options: `:method` (`:subcell`, `:dda`,
  `:march`; default `:dda`), `:step` (march step, map units, default 0.01),
  `:max-distance` (map units, default infinite). Returns the map of
  `read-ray`, with `:length` the Euclidean length from the origin in map
  units (`:distance` equals it). Throws a one-line error on a non-finite
  origin, a zero or non-finite direction, or a bad option."
  ([grid origin direction] (cast-ray grid origin direction {}))
  ([grid [ox oy :as origin] direction opts]
   (when-not (and (number? ox) (number? oy) (js/isFinite ox) (js/isFinite oy))
     (throw (ex-info (str "origin " (show-pair origin) " is not a pair of finite numbers")
                     {:option :origin})))
   (let [{:keys [method step max-distance]} (check-options opts)
         [ux uy] (unit direction)
         b (ray-buffer 1)]
     (aset (.-dir-x b) 0 ux)
     (aset (.-dir-y b) 0 uy)
     (aset (.-corr b) 0 1)
     (cast-into! b 0 grid ox oy method step max-distance)
     (aset (.-dist b) 0 (aget (.-len b) 0))
     (read-ray b 0))))
