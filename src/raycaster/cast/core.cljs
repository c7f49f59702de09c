(ns raycaster.cast.core
  "What every casting method's namespace (raycaster.cast.*) shares: the side
  codes, the direction scaling that keeps the walks' floats normal, the
  exact fallback, and reading a recorded step by its named fields. The
  buffers themselves (RayBuffer, StepBuffer) are raycaster.cast's; a method
  namespace only reads and writes their fields."
  (:require [raycaster.door :as door]
            [raycaster.exact :as exact])
  (:require-macros [raycaster.cast :as m :refer [hit! miss! step-stride defleaf-hit defleaf-sample]]))

(def ^:const side-x 0)    ; crossed a vertical grid line x = k
(def ^:const side-y 1)    ; crossed a horizontal grid line y = k
(def ^:const side-none 2) ; started inside a wall, or the seed's fallback step

(def jamb
  "The flag a RayBuffer's `tile` slot adds to a wall's code hit from inside
  a door cell (raycaster/cast.clj's `cell-hit!`)."
  (m/jamb-flag))

;; --- doors: the leaf tests the walks call on entering a door cell ----------------
;; (raycaster/cast.clj: `cell-ends?` and `sample-ends?` call them; the leaf's
;; geometry is `leaf-t`, `leaf-sample?` and `leaf-hit!` there)

(defleaf-hit leaf-hit-exact! :exact)
(defleaf-hit leaf-hit-float! :float)
(defleaf-hit leaf-hit-f32! :f32)
(defleaf-sample leaf-sample-hit!)

(def stride
  "Doubles per recorded step in a StepBuffer's `data` (defined once, in
  raycaster/cast.clj)."
  (step-stride))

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

(defn dir-scale
  "The power of two the walks multiply direction (gx, gy) by: 1 when its
  larger component is within [2^-500, 2^500], else 2^-600 or 2^600."
  [gx gy]
  (let [m (js/Math.max (js/Math.abs gx) (js/Math.abs gy))]
    (cond (> m two-500) two-m600
          (< m two-m500) two-600
          :else 1)))

(defn ^boolean scale-lossy?
  "True when scaling (gx, gy) by `k` (from `dir-scale`) rounded a component
  (only scaling down can, into the subnormal range)."
  [gx gy k]
  (and (< k 1)
       (or (not (== (* (* gx k) two-600) gx)) (not (== (* (* gy k) two-600) gy)))))

(defn keep-nonzero
  "`u` (a component of a unit vector) or, when it rounded to zero although
  the given component `g` is not zero, the smallest double with g's sign."
  [u g]
  (if (and (zero? u) (not (zero? g))) (if (< g 0) -5e-324 5e-324) u))

(defn exact-into!
  "Casts ray `i` of `b` with the exact reference and writes its result
  (the fallback for directions `scale-lossy?` flags), doors included (`dc`
  `dop`: the door cells and their open fractions, nil for closed): a leaf
  hit's `door-u`, a jamb hit's tile flag. `corner` is the tie convention,
  :y-first (DDA) or :diagonal."
  [^raycaster.cast/RayBuffer b i tiles w h dc dop ox oy gx gy max-dist corner]
  (let [g {:width w :height h :tiles tiles :doors {:cells dc :open dop}}
        e (exact/cast-exact g [ox oy] [gx gy] {:max-distance max-dist :corner corner})
        [px py] (:point e)]
    (if (:hit? e)
      (let [[cx cy] (:cell e) t (:tile e)
            door? (or (== t 124) (== t 45))]
        (when door?
          (aset (.-door-u b) i (+ (if (== t 124) (- py cy) (- px cx)) (door/open-fraction g cx cy))))
        (hit! b i (:length e) px py cx cy (if (:jamb? e) (+ t jamb) t)
              (case (:side e) :x side-x :y side-y :corner side-x side-none) (:steps e)))
      (miss! b i (:length e) px py (:steps e)))))

(defn unit-of
  "The unit vector along finite non-zero `[gx gy]`, scaled first (see
  `dir-scale`) so nothing overflows or underflows."
  [[gx gy]]
  (let [k (dir-scale gx gy) sx (* gx k) sy (* gy k) l (js/Math.hypot sx sy)]
    [(keep-nonzero (/ sx l) gx) (keep-nonzero (/ sy l) gy)]))

;; --- recorded steps --------------------------------------------------------------

(defn step-fields
  "A function of a field name giving that field of step `k` (1-based) of
  StepBuffer `rec`, laid out as `layout` (the vector a `defwalk` defines:
  field j in slot j)."
  [^raycaster.cast/StepBuffer rec layout k]
  (let [d (.-data rec) base (* (dec k) stride)
        slot (zipmap layout (range))]
    (fn [field]
      (let [j (get slot field)]
        (assert j (str "no step field " field " in " layout))
        (aget d (+ base j))))))

(defn pair
  "`[(f a) (f b)]`: a point or cell from two named fields of a step."
  [f a b]
  [(f a) (f b)])

(defn max-side-check
  "A registry entry's `:check` (`(fn [n grid opts])`) refusing a map wider
  or taller than `max-side` cells with a one-line error naming method
  `label` and `holds`, what its numbers cannot represent past that side;
  returns nil for a map it accepts."
  [label max-side holds]
  (fn [_n grid _opts]
    (let [w (:width grid) h (:height grid)]
      (when (> (max w h) max-side)
        (throw (ex-info (str "method " label ": a " w "x" h " map exceeds what " holds " ("
                             max-side " cells a side); use a smaller map or another method")
                        {:option :method :max-side max-side}))))))
