(ns raycaster.cast
  "Casting rays on a grid, four ways, behind one contract.

  - `:subcell` the seed article's walk (parent cell, sub cell, diagonal test,
    scale to the crossed side), kept faithful, angle comparisons included;
  - `:subcell-fixed` the same walk with each of its weak spots repaired
    (see `repairs`): exact cell decisions, lengths within a few roundings;
  - `:dda` the grid traversal of Amanatides and Woo (1987), with every
    \"which line first\" decision exact for the given doubles;
  - `:march` fixed-step ray marching, the article's \"ray-miss\" problem made
    measurable.

  Results go into a `RayBuffer`, a structure of typed arrays reused across
  frames, so the per-ray loops create no objects and call no functions
  (docs/bench.md measures what V8 still boxes). `cast-ray` wraps one ray in
  and out of persistent data for the API surface and tests.

  Lengths and points are in map units; a ray's origin cell is the one it
  faces, and the hit is where it first enters a wall. A ray that leaves the
  map, or goes further than the maximum distance, misses. Directions are
  walked as given (any finite non-zero components; see `dir-scale`), and a
  length is the Euclidean distance from the origin."
  (:refer-clojure :exclude [methods])
  (:require [raycaster.cell :as cell]
            [raycaster.exact :as exact])
  (:require-macros [raycaster.cast :refer [hit! miss! limit-miss! defwalk rec!]]))

(def methods
  "The casting methods, in the order the UI and the benchmark list them."
  [:subcell :subcell-fixed :dda :march])

(def ^:const side-x 0)    ; crossed a vertical grid line x = k
(def ^:const side-y 1)    ; crossed a horizontal grid line y = k
(def ^:const side-none 2) ; started inside a wall, or the seed's fallback step

(deftype RayBuffer [n
                    ;; inputs, written by raycaster.camera: direction (any length) and the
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

;; --- directions as given -----------------------------------------------------
;;
;; A direction is walked as given, any finite non-zero components. The walks
;; first scale it by a power of two (exact, signs kept) when its larger
;; component lies outside [2^-500, 2^500]; inside that range every ray
;; parameter they form (a distance below 2^32 over a component) and every
;; square in the norm stays a normal double, so nothing overflows and the
;; norm sqrt(dx^2 + dy^2) is accurate. Only a ratio of components beyond
;; about 2^1000 cannot survive the scaling (the smaller component would lose
;; bits); `scale-lossy?` detects it and the exact walks then cast that ray
;; with the rational reference (raycaster.exact).

(def ^:private ^:const two-500 3.273390607896142e+150)
(def ^:private ^:const two-m500 3.054936363499605e-151)
(def ^:private ^:const two-600 4.149515568880993e+180)
(def ^:private ^:const two-m600 2.409919865102884e-181)

(defn- dir-scale
  "The power of two the walks multiply direction (gx, gy) by: 1 when its
  larger component is within [2^-500, 2^500], else 2^-600 or 2^600."
  [gx gy]
  (let [m (js/Math.max (js/Math.abs gx) (js/Math.abs gy))]
    (cond (> m two-500) two-m600
          (< m two-m500) two-600
          :else 1)))

(defn- ^boolean scale-lossy?
  "True when scaling (gx, gy) by `k` (from `dir-scale`) rounded a component
  (only scaling down can, into the subnormal range)."
  [gx gy k]
  (and (< k 1)
       (or (not (== (* (* gx k) two-600) gx)) (not (== (* (* gy k) two-600) gy)))))

(defn exact-fallback?
  "True when direction `[dx dy]` is one the exact walks (`:dda`,
  `:subcell-fixed`) hand whole to the rational reference: its components
  differ by a factor beyond about 2^1000, so no power-of-two scaling keeps
  both. Such a walk records no steps (see `cast-traced!`)."
  [[dx dy]]
  (scale-lossy? dx dy (dir-scale dx dy)))

(defn- keep-nonzero
  "`u` (a component of a unit vector) or, when it rounded to zero although
  the given component `g` is not zero, the smallest double with g's sign."
  [u g]
  (if (and (zero? u) (not (zero? g))) (if (< g 0) -5e-324 5e-324) u))

(defn- exact-into!
  "Casts ray `i` of `b` with the exact reference and writes its result
  (the fallback for directions `scale-lossy?` flags). `corner` is the tie
  convention, :y-first (DDA) or :diagonal."
  [^RayBuffer b i tiles w h ox oy gx gy max-dist corner]
  (let [e (exact/cast-exact {:width w :height h :tiles tiles} [ox oy] [gx gy]
                            {:max-distance max-dist :corner corner})
        [px py] (:point e)]
    (if (:hit? e)
      (let [[cx cy] (:cell e)]
        (hit! b i (:length e) px py cx cy (:tile e)
              (case (:side e) :x side-x :y side-y :corner side-x side-none) (:steps e)))
      (miss! b i (:length e) px py (:steps e)))))

;; --- the seed's walk, faithful or repaired -----------------------------------

(def repairs
  "The repairs of the seed's sub-cell walk, as bits of the `:repairs` option
  (method `:subcell` takes 0, `:subcell-fixed` all of them):
  - `:parent` the parent cell is tracked as integers, stepped by each
    crossing and first found as floor(o) or ceil(o) - 1, instead of
    ceil(o - 1) of a rounded point;
  - `:zero` a zero component (or -0.0) is the direction it is: its parent
    coordinate is floor(o), not the one a negative component takes;
  - `:side` the side the ray leaves a sub cell by comes from the sign of the
    cross product |w| |dy| - |h| |dx|, in floats where a bound proves the
    sign, else exactly (raycaster.exact/compare-crossings), instead of asin
    angles; an exact tie is the corner, crossed diagonally;
  - `:step` no unit-step fallback: when the side test asks for a component
    that is zero, the ray leaves by the other side;
  - `:origin` each new point is computed from the origin, o + t d with t
    from the crossed line, and lies exactly on that line, instead of adding
    one rounded step to the last point; the length is t |d|."
  {:parent 1 :zero 2 :side 4 :step 8 :origin 16})

(def ^:private ^:const repairs-all 31)

;; 2^-49: at least twice the error of |w| |dy| - |h| |dx| as computed (2u on
;; each product, 4u (|p| + |d| t) on each coordinate of a point o + t d, u =
;; 2^-53), so a difference larger than the margin has the sign of the exact one
(def ^:private ^:const side-eps 1.7763568394002505e-15)
;; the absolute error of a product that underflows, with room
(def ^:private ^:const tiny-abs 8.095e-320)

(defn- parent-at
  "The parent coordinate of point coordinate `o` for direction component
  `d`: floor(o) when d > 0 (or d is zero and `zero-dir?`), else the cell
  before: ceil(o) - 1 when `exact?`, the seed's ceil(o - 1) otherwise (which
  rounds o - 1 first, so o = 1e-17 gives -1, not 0)."
  [o d zero-dir? exact?]
  (if (or (> d 0) (and zero-dir? (zero? d)))
    (js/Math.floor o)
    (if exact? (- (js/Math.ceil o) 1) (js/Math.ceil (- o 1)))))

(defwalk cast-subcell! cast-subcell-rec!
  [^RayBuffer b i tiles w h ox oy max-dist rep]
  (let [gx (aget (.-dir-x b) i) gy (aget (.-dir-y b) i)
        k (dir-scale gx gy)
        dx (* gx k) dy (* gy k)]
    (if (and (== rep repairs-all) (scale-lossy? gx gy k))
      (exact-into! b i tiles w h ox oy gx gy max-dist :diagonal)
      (let [parent? (not (zero? (bit-and rep 1)))
            zero-dir? (not (zero? (bit-and rep 2)))
            side? (not (zero? (bit-and rep 4)))
            step? (not (zero? (bit-and rep 8)))
            origin? (not (zero? (bit-and rep 16)))
            norm (js/Math.hypot dx dy)
            ;; the seed walks a unit vector; a component rounded to zero by the
            ;; division keeps its sign
            ux (keep-nonzero (/ dx norm) gx)
            uy (keep-nonzero (/ dy norm) gy)
            adx (js/Math.abs dx) ady (js/Math.abs dy)
            budget (subcell-budget w h)
            max2 (* max-dist max-dist)
            cx0 (parent-at ox ux zero-dir? parent?)
            cy0 (parent-at oy uy zero-dir? parent?)]
        (loop [px ox, py oy, cx cx0, cy cy0, t 0, side side-none, steps 0]
          (let [cx (if parent? cx (parent-at px ux zero-dir? parent?))
                cy (if parent? cy (parent-at py uy zero-dir? parent?))
                ex (- px ox)
                ey (- py oy)
                l2 (+ (* ex ex) (* ey ey))
                l (if origin? (* t norm) (js/Math.sqrt l2))]
            ;; the point the last step reached: see `read-step`
            (rec! rec steps 0 px py t cx cy)
            (cond
              (if origin? (> l max-dist) (> l2 max2))
              (limit-miss! b i ox oy ux uy max-dist steps)

              ;; a miss may lie absurdly far away (see the near-edge stability
              ;; family), where the squared length overflows: hypot does not
              (not (and (>= cx 0) (< cx w) (>= cy 0) (< cy h)))
              (miss! b i (if origin? l (js/Math.hypot ex ey)) px py steps)

              (not (zero? (aget tiles (+ (* cy w) cx))))
              (hit! b i l px py cx cy (aget tiles (+ (* cy w) cx)) side steps)

              (>= steps budget)
              (miss! b i (if origin? l (js/Math.hypot ex ey)) px py steps)

              :else
              (let [fx (if (< ux 0) cx (+ cx 1))
                    fy (if (< uy 0) cy (+ cy 1))
                    sw (- fx px)
                    sh (- fy py)
                    ;; 0: the vertical side, 1: the horizontal one, 2: the
                    ;; seed's unit step, 3: the corner
                    crossed
                    (if side?
                      ;; x first iff |sw|/|dx| < |sh|/|dy|
                      (let [a (* (js/Math.abs sw) ady)
                            c (* (js/Math.abs sh) adx)
                            err (+ (* side-eps
                                      (+ a c (if origin?
                                               (+ (* ady (+ (js/Math.abs px) (* adx t)))
                                                  (* adx (+ (js/Math.abs py) (* ady t))))
                                               0)))
                                   tiny-abs)]
                        (cond (< (+ a err) c) 0
                              (< (+ c err) a) 1
                              :else (case (if origin?
                                            (exact/compare-crossings ox oy dx dy fx fy)
                                            (exact/compare-crossings px py dx dy fx fy))
                                      -1 0 1 1 3)))
                      (let [s (cell/crossing-side sw sh ux uy)]
                        (if (and step? (== s 2)) (if (zero? ux) 1 0) s)))
                    ncx (if (or (== crossed 0) (== crossed 3)) (+ cx (if (< ux 0) -1 1)) cx)
                    ncy (if (or (== crossed 1) (== crossed 3)) (+ cy (if (< uy 0) -1 1)) cy)
                    nside (if (== crossed 3) side-x crossed)]
                ;; the step's sub cell and its side test, both the seed's
                ;; angles and the repaired cross product terms
                (rec! rec (inc steps) 5 px py cx cy sw sh crossed
                      (js/Math.abs (js/Math.asin uy))
                      (js/Math.abs (js/Math.asin (/ sh (js/Math.sqrt (+ (* sw sw) (* sh sh))))))
                      (* (js/Math.abs sw) ady) (* (js/Math.abs sh) adx))
                (if origin?
                  (case crossed
                    0 (let [nt (/ (- fx ox) dx)]
                        (recur fx (+ oy (* dy nt)) ncx ncy nt nside (inc steps)))
                    1 (let [nt (/ (- fy oy) dy)]
                        (recur (+ ox (* dx nt)) fy ncx ncy nt nside (inc steps)))
                    3 (recur fx fy ncx ncy (/ (- fx ox) dx) nside (inc steps))
                    (let [nt (+ t (/ 1 norm))
                          nx (+ ox (* dx nt)) ny (+ oy (* dy nt))]
                      (recur nx ny (parent-at nx ux zero-dir? parent?) (parent-at ny uy zero-dir? parent?) nt nside (inc steps))))
                  (let [s (case crossed 0 (/ sw ux) 1 (/ sh uy) 3 (/ sw ux) 1)
                        nx (+ px (* ux s)) ny (+ py (* uy s))]
                    (if (== crossed 2)
                      (recur nx ny (parent-at nx ux zero-dir? parent?) (parent-at ny uy zero-dir? parent?) t nside (inc steps))
                      (recur nx ny ncx ncy t nside (inc steps)))))))))))))

;; --- DDA ---------------------------------------------------------------------
;;
;; Amanatides and Woo (1987), with each "which line first" decision exact for
;; the given doubles. t-x = (lx - ox)/dx is the ray parameter at the next
;; vertical line lx, computed afresh from the line at each step (not a
;; running sum, which drifts one rounding per cell): a subtraction and a
;; division, each correct to u = 2^-53 relative, so |fl(t-x) - t-x| <= 2.01u
;; t-x, likewise t-y (the parameters are normal doubles: see dir-scale, and
;; `careful` below for the one exception). Hence fl(t-x) < fl(t-y) (1 - 2^-50)
;; (8u, covering both errors and the rounding of the product) proves t-x <
;; t-y; symmetrically for y; in between the decision is exact
;; (raycaster.exact/compare-crossings). An exact tie steps y first (today's
;; convention: `tx < ty` is false on equality).

(def ^:private ^:const dda-safe 0.9999999999999991) ; 1 - 2^-50
(def ^:private ^:const tiny-t 1.1830521861667747e-271) ; 2^-900

(defwalk cast-dda! cast-dda-rec!
  [^RayBuffer b i tiles w h ox oy max-dist]
  (let [gx (aget (.-dir-x b) i) gy (aget (.-dir-y b) i)
        k (dir-scale gx gy)]
    (if (scale-lossy? gx gy k)
      (exact-into! b i tiles w h ox oy gx gy max-dist :y-first)
      (let [dx (* gx k) dy (* gy k)
            ;; both squares are normal or negligible (see dir-scale)
            norm (js/Math.sqrt (+ (* dx dx) (* dy dy)))
            sx (cond (> dx 0) 1 (< dx 0) -1 :else 0)
            sy (cond (> dy 0) 1 (< dy 0) -1 :else 0)
            ;; the cell the ray faces: on an edge, moving negative, the one before
            cx0 (if (< dx 0) (- (js/Math.ceil ox) 1) (js/Math.floor ox))
            cy0 (if (< dy 0) (- (js/Math.ceil oy) 1) (js/Math.floor oy))
            ;; the next vertical / horizontal line ahead
            lx0 (if (> sx 0) (+ cx0 1) cx0)
            ly0 (if (> sy 0) (+ cy0 1) cy0)
            ;; a zero component never reaches a line on its axis
            tx0 (if (zero? sx) js/Infinity (/ (- lx0 ox) dx))
            ty0 (if (zero? sy) js/Infinity (/ (- ly0 oy) dy))
            ;; an origin within 2^-900 of a line (only near coordinate 0) may
            ;; give a subnormal parameter, whose error is not relative: then
            ;; every decision of this ray is made exactly (factor 0)
            safe (if (< (js/Math.min tx0 ty0) tiny-t) 0 dda-safe)
            budget (+ w h 4)]
        (if (not (and (>= cx0 0) (< cx0 w) (>= cy0 0) (< cy0 h)))
          (miss! b i 0 ox oy 0)
          (if (not (zero? (aget tiles (+ (* cy0 w) cx0))))
            (hit! b i 0 ox oy cx0 cy0 (aget tiles (+ (* cy0 w) cx0)) side-none 0)
            (loop [cx cx0, cy cy0, lx lx0, ly ly0, tx tx0, ty ty0, steps 1]
              (let [vertical (cond (< tx (* ty safe)) true
                                   (< ty (* tx safe)) false
                                   :else (neg? (exact/compare-crossings ox oy dx dy lx ly)))
                    ncx (if vertical (+ cx sx) cx)
                    ncy (if vertical cy (+ cy sy))
                    ;; the crossed line's own parameter: one rounding each for
                    ;; the parameter and the norm, not one per cell
                    t (if vertical tx ty)
                    l (* t norm)]
                ;; the candidates, the winner (and whether floats proved it),
                ;; the next cell and the crossing: see `read-step`
                (rec! rec steps 0 tx ty (if vertical 0 1) ncx ncy t l
                      (if vertical lx (+ ox (* dx t))) (if vertical (+ oy (* dy t)) ly)
                      (if (or (< tx (* ty safe)) (< ty (* tx safe))) 0 1) cx cy norm)
                (cond
                  (> l max-dist)
                  (let [s (/ max-dist norm)]
                    (miss! b i max-dist (+ ox (* dx s)) (+ oy (* dy s)) steps))

                  (not (and (>= ncx 0) (< ncx w) (>= ncy 0) (< ncy h)))
                  (if vertical
                    (miss! b i l lx (+ oy (* dy t)) steps)
                    (miss! b i l (+ ox (* dx t)) ly steps))

                  (not (zero? (aget tiles (+ (* ncy w) ncx))))
                  (if vertical
                    (hit! b i l lx (+ oy (* dy t)) ncx ncy
                          (aget tiles (+ (* ncy w) ncx)) side-x steps)
                    (hit! b i l (+ ox (* dx t)) ly ncx ncy
                          (aget tiles (+ (* ncy w) ncx)) side-y steps))

                  (>= steps budget)
                  (miss! b i l (+ ox (* dx t)) (+ oy (* dy t)) steps)

                  :else
                  (if vertical
                    (let [nlx (+ lx sx)]
                      (recur ncx ncy nlx ly (/ (- nlx ox) dx) ty (inc steps)))
                    (let [nly (+ ly sy)]
                      (recur ncx ncy lx nly tx (/ (- nly oy) dy) (inc steps)))))))))))))

;; --- march: bounded work ----------------------------------------------------------

(def march-budget
  "The most samples one march request may take, rays x samples per ray
  (`march-samples`): 2e8, a second or two of work. `check-march-work`
  refuses more up front; `cast-all!` caps the step so a frame stays within
  it; `page-march-budget` is the page's smaller per-frame share."
  2e8)

(def page-march-budget
  "The most march samples the page spends on one frame (its cast and its
  meter's reference are separate): 2e7, so a tiny step slows the page to a
  few frames a second at worst instead of freezing it."
  2e7)

(def ^:private ^:const max-samples-per-ray 2147483647) ; fits the Int32Array step slot

(defn march-reach
  "How far, in map units, a march ray may sample on a `w` x `h` map: the
  map's diagonal plus 2, or `max-dist` when shorter."
  [w h max-dist]
  (js/Math.min max-dist (+ 2 (js/Math.sqrt (+ (* w w) (* h h))))))

(defn march-samples
  "The most samples one march ray of `step` takes on a `w` x `h` map: 1 +
  ceil(reach / step), at most 2^31 - 1 (the walk stops there, a miss)."
  [w h step max-dist]
  (js/Math.min max-samples-per-ray
               (+ 1 (js/Math.ceil (/ (march-reach w h max-dist) step)))))

(defn march-step-floor
  "The smallest march step that keeps `n` rays on `grid` within `budget`
  samples (rays x reach / step): a step in map units (0 when any step
  fits; never below what the budget allows)."
  [n grid max-dist budget]
  (let [reach (march-reach (:width grid) (:height grid) max-dist)]
    ;; n (2 + reach / step) <= budget, with a hair of room for rounding
    (if (js/isFinite reach) (* 1.000000001 (/ (* n reach) (- budget (* 2 n)))) js/Infinity)))

(defn check-march-work
  "Throws a one-line error naming the limit when `n` march rays of `step`
  on `grid` could take more than `march-budget` samples; returns nil."
  [n grid step max-dist]
  (let [w (:width grid) h (:height grid)
        per (+ 1 (js/Math.ceil (/ (march-reach w h max-dist) step)))
        total (* n per)]
    (when (> total march-budget)
      (throw (ex-info (str "march step " step " on a " w "x" h " map: " n " ray" (when (not= 1 n) "s")
                           " x " (.toPrecision per 2) " samples exceed the budget of "
                           march-budget " samples; use a step of at least "
                           (.toPrecision (* 1.01 (march-step-floor n grid max-dist march-budget)) 2)
                           (when (< 1 n) " or fewer rays"))
                      {:option :step :samples total :budget march-budget})))))

(defwalk cast-march! cast-march-rec!
  [^RayBuffer b i tiles w h ox oy max-dist step]
  ;; Samples p_k = o + k*step*u for k = 1, 2, ... (u the unit direction) and
  ;; stops at the first one in a wall, so the reported point lies up to one
  ;; step inside it, and a wall whose chord along the ray is shorter than the
  ;; step can be jumped over. The sample count is bounded by the map's
  ;; diagonal as well as max-dist, and by 2^31 - 1 (march-samples).
  (let [gx (aget (.-dir-x b) i) gy (aget (.-dir-y b) i)
        ks (dir-scale gx gy)
        sdx (* gx ks) sdy (* gy ks)
        norm (js/Math.sqrt (+ (* sdx sdx) (* sdy sdy)))
        dx (keep-nonzero (/ sdx norm) gx)
        dy (keep-nonzero (/ sdy norm) gy)
        budget (march-samples w h step max-dist)]
    (loop [k 1, pcx (js/Math.floor ox), pcy (js/Math.floor oy)]
      (let [t (* k step)
            x (+ ox (* dx t))
            y (+ oy (* dy t))
            cx (js/Math.floor x)
            cy (js/Math.floor y)]
        (rec! rec k 0 t x y cx cy)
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

(def ^:private method-code {:subcell 0 :dda 1 :march 2 :subcell-fixed 3})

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
   (let [tiles (:tiles grid) w (:width grid) h (:height grid)]
     (case (method-code method)
       0 (cast-subcell! b i tiles w h ox oy max-dist rep)
       1 (cast-dda! b i tiles w h ox oy max-dist)
       2 (cast-march! b i tiles w h ox oy max-dist step)
       3 (cast-subcell! b i tiles w h ox oy max-dist repairs-all))
     nil)))

(defn cast-all!
  "Casts every ray of RayBuffer `b` as `cast-into!` does, then sets each
  ray's distance to its length times its `corr` factor. The grid and the
  method are looked up once, not per ray. A march step too small for
  `march-budget` samples over all the rays is raised to the smallest that
  fits (`march-step-floor`; the page shows it). Returns `b`."
  [^RayBuffer b grid ox oy method step max-dist]
  (let [tiles (:tiles grid) w (:width grid) h (:height grid)
        code (method-code method)
        n (.-n b) len (.-len b) dist (.-dist b) corr (.-corr b)
        step (if (== code 2) (js/Math.max step (march-step-floor n grid max-dist march-budget)) step)]
    (loop [i 0]
      (when (< i n)
        (case code
          0 (cast-subcell! b i tiles w h ox oy max-dist 0)
          1 (cast-dda! b i tiles w h ox oy max-dist)
          2 (cast-march! b i tiles w h ox oy max-dist step)
          3 (cast-subcell! b i tiles w h ox oy max-dist repairs-all))
        ;; deliberate mutation: the buffer is reused frame after frame
        (aset dist i (* (aget len i) (aget corr i)))
        (recur (inc i))))
    b))

(deftype StepBuffer [capacity data count])

(def step-stride
  "Doubles per recorded step in a StepBuffer's `data`."
  16)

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
  `exact-fallback?` under `:dda` or `:subcell-fixed`, cast by the rational
  reference, which records no steps. Returns nil."
  [b i grid ox oy method step max-dist ^StepBuffer rec]
  (let [tiles (:tiles grid) w (:width grid) h (:height grid)]
    ;; deliberate mutation: the recorder is reused from ray to ray
    (aset (.-count rec) 0 0)
    (case (method-code method)
      0 (cast-subcell-rec! b i tiles w h ox oy max-dist 0 rec)
      1 (cast-dda-rec! b i tiles w h ox oy max-dist rec)
      2 (cast-march-rec! b i tiles w h ox oy max-dist step rec)
      3 (cast-subcell-rec! b i tiles w h ox oy max-dist repairs-all rec))
    nil))

(def ^:private crossed-name {0 :x 1 :y 2 :unit-step 3 :corner})

(defn read-step
  "Step `k` (1-based, at most the capacity) of the walk last recorded into
  StepBuffer `rec` by `method`, as a map; positions in map units.
  - `:subcell`, `:subcell-fixed`: `:point` where the step starts (the sub
    cell's vertex), `:parent` cell, `:sub` [w h] (signed), `:side` crossed
    (`:x` the vertical side, `:y` the horizontal one, `:unit-step` the
    seed's fallback, `:corner`), `:ray-angle` |asin dy| and
    `:diagonal-angle` |asin (h / sqrt(w^2 + h^2))| (radians, the seed's
    test), `:cross` [|w| |dy|, |h| |dx|] (the repaired test: x first when
    the first is smaller), `:new-point`, `:new-parent` (the cell the new
    point is in, for the next step), `:scale` (the distance stepped);
  - `:dda`: `:t-max-x` `:t-max-y` (ray parameters of the next vertical and
    horizontal lines), `:winner` (`:x` or `:y`), `:exact?` (decided by the
    exact fallback), `:cell`, `:next-cell`, `:t`, `:length`, `:new-point`
    (the crossing), `:norm` (|d|, parameter to length);
  - `:march`: `:k`, `:t` (distance), `:new-point` (the sample), `:cell`."
  [^StepBuffer rec method k]
  (let [d (.-data rec) b (* (dec k) step-stride) at #(aget d (+ b %))
        ;; the new point of step k is written at the start of the next
        ;; iteration, into step k's first slots
        pt #(vector (at %1) (at %2))]
    (case method
      (:subcell :subcell-fixed)
      (let [p (pt 5 6) np (pt 0 1)]
        {:k k :point p :parent (pt 7 8) :sub (pt 9 10) :side (crossed-name (at 11))
         :ray-angle (at 12) :diagonal-angle (at 13) :cross (pt 14 15)
         :new-point np :new-parent (pt 3 4) :t (at 2)
         :scale (js/Math.hypot (- (first np) (first p)) (- (second np) (second p)))})
      :dda
      {:k k :t-max-x (at 0) :t-max-y (at 1) :winner (if (zero? (at 2)) :x :y)
       :exact? (== 1 (at 9)) :cell (pt 10 11) :next-cell (pt 3 4) :t (at 5) :length (at 6)
       :new-point (pt 7 8) :norm (at 12)}
      :march
      {:k k :t (at 0) :new-point (pt 1 2) :cell (pt 3 4)})))

(defn check-options
  "Throws a one-line error when `method`, `step`, `max-distance` or
  `repairs` of a casting options map is unusable; returns the options with
  defaults filled in (`:method :dda`, `:step 0.01`, `:max-distance`
  infinite, `:repairs` none)."
  [{:keys [method step max-distance repairs] :or {method :dda step 0.01 max-distance js/Infinity}
    :as opts}]
  (when-not (contains? method-code method)
    (throw (ex-info (str "unknown method " (pr-str method)
                         "; expected one of subcell, subcell-fixed, dda, march")
                    {:option :method})))
  (when-not (and (number? step) (js/isFinite step) (>= step 1e-6))
    (throw (ex-info (str "march step " step " must be a number of at least 1e-6 map units")
                    {:option :step})))
  (when-not (and (number? max-distance) (> max-distance 0))
    (throw (ex-info (str "max distance " max-distance " must be a positive number")
                    {:option :max-distance})))
  (when-not (every? #(contains? raycaster.cast/repairs %) repairs)
    (throw (ex-info (str "unknown repairs " (pr-str (remove #(contains? raycaster.cast/repairs %) repairs))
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
  (let [k (dir-scale dx dy)
        sx (* dx k) sy (* dy k)
        l (js/Math.hypot sx sy)]
    [(keep-nonzero (/ sx l) dx) (keep-nonzero (/ sy l) dy)]))

(def side-name
  "Side codes to the names the API uses: `:x` for a vertical grid line, `:y`
  for a horizontal one."
  {0 :x 1 :y 2 nil})

(defn read-ray
  "Slot `i` of RayBuffer `b` as a map: `:hit?`, `:length` (map units),
  `:distance` (length times the projection factor), `:point` and `:cell`
  (nil for a miss), `:tile` (char code or nil), `:side` (`:x`, `:y` or nil),
  `:steps`, `:dir` (the direction as cast, not normalised)."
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
  "Casts one ray on `grid` from `origin` `[x y]` along `direction` `[dx dy]`,
  walked as given: any finite components, not both zero, from subnormal to
  the largest double. Options: `:method` (`:subcell`, `:subcell-fixed`,
  `:dda`, `:march`; default `:dda`), `:step` (march step, map units, default
  0.01), `:max-distance` (map units, default infinite), `:repairs` (for the
  lab: a set of keys of `repairs` applied to `:subcell`). Returns the map of
  `read-ray`, with `:length` the Euclidean length from the origin to the hit
  (or exit) in map units (`:distance` equals it). Throws a one-line error on
  a non-finite origin, a zero or non-finite direction, a bad option, or a
  march whose samples would exceed `march-budget`."
  ([grid origin direction] (cast-ray grid origin direction {}))
  ([grid [ox oy :as origin] direction opts]
   (when-not (and (number? ox) (number? oy) (js/isFinite ox) (js/isFinite oy))
     (throw (ex-info (str "origin " (show-pair origin) " is not a pair of finite numbers")
                     {:option :origin})))
   (let [{:keys [method step max-distance repairs]} (check-options opts)
         [dx dy] (check-direction direction)
         _ (when (= method :march) (check-march-work 1 grid step max-distance))
         b (ray-buffer 1)]
     (aset (.-dir-x b) 0 dx)
     (aset (.-dir-y b) 0 dy)
     (aset (.-corr b) 0 1)
     (cast-into! b 0 grid ox oy method step max-distance
                 (reduce + 0 (map raycaster.cast/repairs repairs)))
     (aset (.-dist b) 0 (aget (.-len b) 0))
     (read-ray b 0))))
