(ns raycaster.cast
  "Casting rays on a grid, several ways, behind one contract. The methods
  live one namespace each (raycaster.cast.*), listed in
  raycaster.cast.registry, in UI order:

  - `:subcell` the seed article's walk (parent cell, sub cell, diagonal test,
    scale to the crossed side), kept faithful, angle comparisons included;
  - `:subcell-fixed` the same walk with each of its weak spots repaired
    (see `repairs`): exact cell decisions, lengths within a few roundings;
  - `:dda` the grid traversal of Amanatides and Woo (1987), with every
    \"which line first\" decision exact for the given doubles;
  - `:march` fixed-step ray marching, the article's \"ray-miss\" problem made
    measurable;
  - and whatever else the registry lists (each entry's `:doc` says what it is).

  This namespace is their common surface: the buffers, the checked entry
  point `cast-ray`, and `cast-all!` / `cast-into!` / `cast-traced!` /
  `read-step`, which look the method up in the registry once per call (a
  frame, a batch) and run its walk. Results go into a `RayBuffer`, a
  structure of typed arrays reused across frames, so the per-ray loops
  create no objects and call no functions but the walk (docs/bench.md
  measures what V8 still boxes). `cast-ray` wraps one ray in and out of
  persistent data for the API surface and tests.

  Lengths and points are in map units; a ray's origin cell is the one it
  faces, and the hit is where it first enters a wall. A ray that leaves the
  map, or goes further than the maximum distance, misses. Directions are
  walked as given (any finite non-zero components), and a length is the
  Euclidean distance from the origin."
  (:refer-clojure :exclude [methods])
  (:require [clojure.string :as str]
            [raycaster.cast.core :as core]
            [raycaster.cast.march :as march]
            [raycaster.cast.registry :as registry]
            [raycaster.cast.subcell :as subcell]))

(def methods
  "The casting methods' ids, in the order the UI and the benchmark list
  them (raycaster.cast.registry)."
  registry/ids)

(def side-x "Side code: crossed a vertical grid line x = k." core/side-x)
(def side-y "Side code: crossed a horizontal grid line y = k." core/side-y)
(def side-none "Side code: started inside a wall, or the seed's fallback step." core/side-none)

(deftype RayBuffer [n
                    ;; inputs, written by raycaster.camera: direction (any length) and the
                    ;; factor that turns a ray's length into the drawn distance
                    dir-x dir-y corr
                    ;; outputs, one slot per ray; `tile` is the hit cell's code, plus
                    ;; `jamb-flag` for a wall hit from inside a door cell; `door-u`
                    ;; is written by leaf hits only (the door texture's u: read it
                    ;; only where `tile` is a door's)
                    len dist hit-x hit-y cell-x cell-y tile side steps door-u])

(defn ray-buffer
  "A `RayBuffer` for `n` rays, all slots zero."
  [n]
  (RayBuffer. n
              (js/Float64Array. n) (js/Float64Array. n) (js/Float64Array. n)
              (js/Float64Array. n) (js/Float64Array. n)
              (js/Float64Array. n) (js/Float64Array. n)
              (js/Int32Array. n) (js/Int32Array. n)
              (js/Int32Array. n) (js/Int8Array. n) (js/Int32Array. n)
              (js/Float64Array. n)))

(def jamb-flag
  "Added to a wall's tile code in a RayBuffer's `tile` slot when the ray
  hit it from inside a door cell: the face is the door's jamb (tile codes
  are ASCII, below it)."
  core/jamb)

(defn tile-code
  "The tile code of a RayBuffer `tile` slot value `t` without its jamb flag."
  [t]
  (if (>= t jamb-flag) (- t jamb-flag) t))

;; The walks below write their results with the macros hit!, miss! and
;; limit-miss! (raycaster/cast.clj): in-place writes into slot i of the reused
;; buffer, the point of the buffer (no allocation per ray).

(def subcell-budget
  "The most sub-cell steps a ray may take on a `w` x `h` map
  (raycaster.cast.subcell/budget)."
  subcell/budget)

(def repairs
  "The repair bits of the seed's walk (raycaster.cast.subcell/repairs)."
  subcell/repairs)

(def march-budget "See raycaster.cast.march/march-budget." march/march-budget)
(def page-march-budget "See raycaster.cast.march/page-march-budget." march/page-march-budget)
(def march-reach "See raycaster.cast.march/march-reach." march/march-reach)
(def march-samples "See raycaster.cast.march/march-samples." march/march-samples)
(def march-step-floor "See raycaster.cast.march/march-step-floor." march/march-step-floor)
(def check-march-work "See raycaster.cast.march/check-march-work." march/check-march-work)

(defn exact-fallback?
  "True when direction `[dx dy]` is one the exact walks (`:dda`,
  `:subcell-fixed`: entries with `:exact-fallback?`) hand whole to the
  rational reference: its components differ by a factor beyond about
  2^1000, so no power-of-two scaling keeps both. Such a walk records no
  steps (see `cast-traced!`)."
  [[dx dy]]
  (core/scale-lossy? dx dy (core/dir-scale dx dy)))

(defn cast-into!
  "Casts ray `i` of RayBuffer `b` (its direction already in `dir-x`, `dir-y`,
  any finite non-zero length) from (ox, oy) on `grid`, writing length, hit
  point, cell, tile (-1 for a miss), side and step count into slot `i`.
  `method` is a keyword of `methods`; `step` is the march step in map units;
  `max-dist` in map units. `rep`, for the lab, overrides the repair bits of
  the sub-cell walk (see `repairs`) for `:subcell`. Returns nil. Inputs are
  trusted: `cast-ray` is the checked entry point."
  ([b i grid ox oy method step max-dist] (cast-into! b i grid ox oy method step max-dist 0))
  ([b i grid ox oy method step max-dist rep]
   ((:cast-into! (registry/method method)) b i grid ox oy step max-dist rep)
   nil))

(defn cast-all!
  "Casts every ray of RayBuffer `b` as `cast-into!` does, then sets each
  ray's distance to its length times its `corr` factor. The method is
  looked up once, and its `:cast-all!` loops over the rays calling its walk
  directly. A march step too small for `march-budget` samples over all the
  rays is raised to the smallest that fits (`march-step-floor`; the page
  shows it). Returns `b`."
  [b grid ox oy method step max-dist]
  ((:cast-all! (registry/method method)) b grid ox oy step max-dist)
  b)

(deftype StepBuffer [capacity data count])

(def step-stride
  "Doubles per recorded step in a StepBuffer's `data` (raycaster.cast.core/stride)."
  core/stride)

(defn step-buffer
  "A StepBuffer for the walk of one ray: room for `capacity` steps, reused
  from ray to ray (`cast-traced!` resets it)."
  [capacity]
  (StepBuffer. capacity (js/Float64Array. (* capacity step-stride)) (js/Int32Array. 1)))

(defn step-count
  "The number of steps the last walk recorded into StepBuffer `rec` took
  (it may exceed the capacity: only the first `capacity` are stored)."
  [^StepBuffer rec]
  (aget (.-count rec) 0))

(defn cast-traced!
  "Casts ray `i` of RayBuffer `b` as `cast-into!` does, through the same
  walk (see `defwalk` in raycaster/cast.clj), writing each step into
  StepBuffer `rec` (reset first). Afterwards `(step-count rec)` equals the
  ray's `steps`, and `read-step` reads step k; except for a direction of
  `exact-fallback?` under a method with `:exact-fallback?` (`:dda`,
  `:subcell-fixed`), cast by the rational reference, which records no
  steps. Returns nil."
  [b i grid ox oy method step max-dist ^StepBuffer rec]
  ;; deliberate mutation: the recorder is reused from ray to ray
  (aset (.-count rec) 0 0)
  ((:cast-traced! (registry/method method)) b i grid ox oy step max-dist rec)
  nil)

(defn read-step
  "Step `k` (1-based, at most the capacity) of the walk last recorded into
  StepBuffer `rec` by `method`, as a map (the entry's `:read-step`, reading
  its `:step-layout` by name); positions in map units. Every method's step
  has `:k` and `:new-point`; see each method namespace's `read-step` for
  the rest."
  [rec method k]
  (let [m (registry/method method)]
    ((:read-step m) (core/step-fields rec (:step-layout m) k) k)))

(defn check-work
  "Throws a one-line error when `n` rays of casting options `opts` (checked)
  on `grid` exceed the method's limits (its registry entry's `:check`: the
  march's sample budget, fixed point's map size); returns nil."
  [n grid {:keys [method] :as opts}]
  (when-let [check (:check (registry/method method))]
    (check n grid opts))
  nil)

(defn check-options
  "Throws a one-line error when `method`, `step`, `max-distance` or
  `repairs` of a casting options map is unusable; returns the options with
  defaults filled in (`:method` raycaster.cast.registry/default-method,
  `:step 0.01`, `:max-distance` infinite, `:repairs` none)."
  [{:keys [method step max-distance repairs] :or {method registry/default-method step 0.01 max-distance js/Infinity}
    :as opts}]
  (registry/method method)
  (when-not (and (number? step) (js/isFinite step) (>= step 1e-6))
    (throw (ex-info (str "march step " step " must be a number of at least 1e-6 map units")
                    {:option :step})))
  (when-not (and (number? max-distance) (> max-distance 0))
    (throw (ex-info (str "max distance " max-distance " must be a positive number")
                    {:option :max-distance})))
  (when-not (every? #(contains? subcell/repairs %) repairs)
    (throw (ex-info (str "unknown repairs " (pr-str (remove #(contains? subcell/repairs %) repairs))
                         "; expected some of parent, zero, side, step, origin")
                    {:option :repairs})))
  (assoc opts :method method :step step :max-distance max-distance))

(defn- show-pair
  "A pair of numbers as `[x, y]` for messages (NaN, Infinity, -0 spelled out)."
  [[x y]]
  (let [f #(if (and (number? %) (zero? %) (neg? (/ 1 %))) "-0" (str %))]
    (str "[" (f x) ", " (f y) "]")))

(defn check-direction
  "`[dx dy]` itself when it is a usable direction (finite, not both zero;
  -0.0 counts as zero; any magnitudes); throws a one-line error otherwise."
  [[dx dy :as d]]
  (when-not (and (number? dx) (number? dy) (js/isFinite dx) (js/isFinite dy))
    (throw (ex-info (str "direction " (show-pair d) " is not a pair of finite numbers")
                    {:option :direction})))
  (when (and (zero? dx) (zero? dy))
    (throw (ex-info (str "direction " (show-pair d) " is zero") {:option :direction})))
  d)

(defn unit
  "The unit vector `[x y]` along `[dx dy]`, scaled by a power of two before
  the norm is taken (no overflow, no underflow; a component that the
  division rounds to zero keeps its sign as the smallest subnormal); throws
  a one-line error when the direction is zero, NaN or infinite."
  [[dx dy :as d]]
  (check-direction d)
  (let [k (core/dir-scale dx dy)
        sx (* dx k) sy (* dy k)
        l (js/Math.hypot sx sy)]
    [(core/keep-nonzero (/ sx l) dx) (core/keep-nonzero (/ sy l) dy)]))

(def side-name
  "Side codes to the names the API uses: `:x` for a vertical grid line, `:y`
  for a horizontal one."
  {0 :x 1 :y 2 nil})

(defn read-ray
  "Slot `i` of RayBuffer `b` as a map: `:hit?`, `:length` (map units),
  `:distance` (length times the projection factor), `:point` and `:cell`
  (nil for a miss), `:tile` (char code or nil: a door's `|` or `-` for a
  hit on its leaf), `:jamb?` (a wall hit from inside a door cell), `:door-u`
  (a leaf hit's door texture u, else nil), `:side` (`:x`, `:y` or nil),
  `:steps`, `:dir` (the direction as cast, not normalised)."
  [^RayBuffer b i]
  (let [t0 (aget (.-tile b) i)
        hit? (>= t0 0)
        t (tile-code t0)]
    {:hit? hit?
     :length (aget (.-len b) i)
     :distance (aget (.-dist b) i)
     :dir [(aget (.-dir-x b) i) (aget (.-dir-y b) i)]
     :point (when hit? [(aget (.-hit-x b) i) (aget (.-hit-y b) i)])
     :cell (when hit? [(aget (.-cell-x b) i) (aget (.-cell-y b) i)])
     :tile (when hit? t)
     :jamb? (>= t0 jamb-flag)
     :door-u (when (and hit? (or (== t 124) (== t 45))) (aget (.-door-u b) i))
     :side (when hit? (side-name (aget (.-side b) i)))
     :steps (aget (.-steps b) i)}))

(defn cast-ray
  "Casts one ray on `grid` from `origin` `[x y]` along `direction` `[dx dy]`,
  walked as given: any finite components, not both zero, from subnormal to
  the largest double. Options: `:method` (a keyword of `methods`; default
  `:dda`), `:step` (march step, map units, default
  0.01), `:max-distance` (map units, default infinite), `:repairs` (for the
  lab: a set of keys of `repairs` applied to `:subcell`). Returns the map of
  `read-ray`, with `:length` the Euclidean length from the origin to the hit
  (or exit) in map units (`:distance` equals it). Throws a one-line error on
  a non-finite origin, a zero or non-finite direction, a bad option, or a
  method's limit (`check-work`: a march whose samples would exceed
  `march-budget`, a map too large for fixed point)."
  ([grid origin direction] (cast-ray grid origin direction {}))
  ([grid [ox oy :as origin] direction opts]
   (when-not (and (number? ox) (number? oy) (js/isFinite ox) (js/isFinite oy))
     (throw (ex-info (str "origin " (show-pair origin) " is not a pair of finite numbers")
                     {:option :origin})))
   (let [{:keys [method step max-distance repairs]} (check-options opts)
         [dx dy] (check-direction direction)
         _ (check-work 1 grid {:method method :step step :max-distance max-distance})
         b (ray-buffer 1)]
     (aset (.-dir-x b) 0 dx)
     (aset (.-dir-y b) 0 dy)
     (aset (.-corr b) 0 1)
     (cast-into! b 0 grid ox oy method step max-distance
                 (reduce + 0 (map subcell/repairs repairs)))
     (aset (.-dist b) 0 (aget (.-len b) 0))
     (read-ray b 0))))

