(ns raycaster.cast.dda-fixed
  "The grid walk in 16.16 fixed point, as Wolfenstein 3D did it (id
  Software's released source, WL_DRAW.C, AsmRefresh): registry entry
  `:dda-fixed`. Every quantity after the set-up is a signed 32-bit integer
  (JS int32 arithmetic: `|0`, `>>`, and products that are exact in a
  double), so the results equal a C implementation's.

  Set-up, as id's: the origin in 16.16 (viewx, viewy: floor(o 2^16)), the
  tile it is in (focaltx = viewx >> 16), the partial distances to the next
  lines (xpartialup = 2^16 - (viewx & 0xffff), xpartialdown = viewx &
  0xffff), the steps xstep (x per unit of y) and ystep (y per unit of x),
  and the first intercepts yintercept = viewy + FixedMul(ystep, xpartial)
  (the ray's y at the first vertical line) and xintercept likewise. id read
  the steps from a table of tangents (finetangent[], filled with tan() in
  floating point once at start-up, one entry per 0.1 degree); here they come
  from the direction itself: trunc(2^16 |dy| / |dx|) with the signs of the
  direction, one double division and a truncation per ray, clamped to
  `step-limit` (so a zero component, an infinite tangent, is the limit).
  FixedMul(a, b) = (a b + 2^15) >> 16 as id's (rounded); |a b| < 2^47 here,
  exact in a double.

  The walk (id's vertcheck / vertentry / horizcheck / horizentry): at a
  vertical line, if yintercept's row is already at or past the next
  horizontal line (`(yintercept >> 16) >= ytile` moving +y, `<= ytile`
  moving -y), the horizontal line comes first; else the ray enters cell
  (xtile, yintercept >> 16), and yintercept += ystep. Symmetrically at a
  horizontal line. The intercepts are running sums: each step adds the
  truncated tangent, so the error grows by up to 2^-16 map units a cell.

  Overflow: a 16.16 int32 holds coordinates below 32768, and an intercept
  may be one clamped step beyond the map; `max-side` (16382 cells) keeps
  every intercept within int32 (see `step-limit`); larger maps are refused
  up front (`check`)."
  (:require [raycaster.cast.core :as core :refer [side-x side-y side-none]]
            [raycaster.cast.dda :as dda]
            [raycaster.cast.words :as words :refer [fmt pt cell-str cell-words colours]])
  (:require-macros [raycaster.cast :refer [grid-walk-fns hit! miss! limit-miss! defwalk cell-ends? cell-hit!]]))

(def ^:const one
  "1.0 in 16.16 fixed point."
  65536)

(def max-side
  "The largest map width or height `:dda-fixed` accepts, in cells: 16382.
  An intercept is at most a map side plus one cell plus one step away from
  0, and the steps are clamped to S = 2^31 - 1 - (N + 1) 2^16 (`step-limit`)
  for a map of side N; S must reach beyond the map, S >= (N + 1) 2^16, for
  a clamped step to take the same decisions as the true one after a
  crossing, so 2 (N + 1) 2^16 <= 2^31 - 1: N <= 16382."
  16382)

(defn step-limit
  "The largest xstep or ystep, in 16.16, on a map whose larger side is `n`
  cells: 2^31 - 1 - (n + 1) 2^16, so that an intercept (within the map)
  plus a step stays within int32."
  [n]
  (- 2147483647 (* (inc n) one)))

(def check
  "Throws a one-line error naming the method when a map is too large for
  16.16 fixed point (`max-side`); returns nil (raycaster.cast.core/max-side-check)."
  (core/max-side-check "dda-fixed" max-side "16.16 fixed point holds"))

(defwalk cast-fixed! cast-fixed-rec! step-layout
  ;; a step's fields: which line (0 vertical, 1 horizontal), the cell left
  ;; and the cell entered, both intercepts and tiles after the check, the
  ;; crossing point (map units) and its length
  [:winner :cell-x :cell-y :next-cell-x :next-cell-y :xintercept :yintercept :xtile :ytile
   :new-x :new-y :length]
  [^raycaster.cast/RayBuffer b i tiles w h dc dop ox oy max-dist]
  (let [gx (aget (.-dir-x b) i) gy (aget (.-dir-y b) i)
        ;; the faced cell, as every walk: on an edge, moving negative, the one before
        vx (bit-or (js/Math.floor (* ox one)) 0)
        vy (bit-or (js/Math.floor (* oy one)) 0)]
    (if (not (and (>= ox 0) (<= ox w) (>= oy 0) (<= oy h)))
      (miss! b i 0 ox oy 0)
      (let [fx (bit-and vx 0xffff) fy (bit-and vy 0xffff)
            xts (if (< gx 0) -1 1)
            yts (if (< gy 0) -1 1)
            cx0 (if (and (< gx 0) (zero? fx)) (dec (bit-shift-right vx 16)) (bit-shift-right vx 16))
            cy0 (if (and (< gy 0) (zero? fy)) (dec (bit-shift-right vy 16)) (bit-shift-right vy 16))
            ;; written inline, not as function calls, so no float is boxed per ray:
            ;; the steps |dy| / |dx| and |dx| / |dy| in 16.16, truncated (floor of a
            ;; non-negative q), at most step-limit (an infinite tangent for a zero
            ;; component), with the direction's signs; q cannot be NaN (a direction
            ;; is never zero in both components)
            limit (- 2147483647 (* (inc (max w h)) one))
            ystep (* (if (< gy 0) -1 1)
                     (js/Math.min limit (js/Math.floor (* (/ (js/Math.abs gy) (js/Math.abs gx)) one))))
            xstep (* (if (< gx 0) -1 1)
                     (js/Math.min limit (js/Math.floor (* (/ (js/Math.abs gx) (js/Math.abs gy)) one))))
            xpartial (if (< gx 0) fx (- one fx))
            ypartial (if (< gy 0) fy (- one fy))
            ;; id's FixedMul(a, b) = (a b + 2^15) >> 16, rounded; |a b| < 2^47, so the
            ;; double product is exact and floor of the quotient is the shift
            yi0 (bit-or (+ vy (js/Math.floor (/ (+ (* ystep xpartial) 32768) one))) 0)
            xi0 (bit-or (+ vx (js/Math.floor (/ (+ (* xstep ypartial) 32768) one))) 0)
            ;; the column entered at the first vertical line, the row at the first horizontal one
            xt0 (+ (bit-shift-right vx 16) xts)
            yt0 (+ (bit-shift-right vy 16) yts)
            ox' (/ vx one) oy' (/ vy one)
            ;; a door's leaf is met in doubles from the fixed-point origin along the
            ;; direction (Wolfenstein 3D stepped half an intercept; the leaf test is
            ;; the one every walk makes, raycaster/cast.clj's cell-ends?)
            gnorm (js/Math.hypot gx gy)
            budget (+ w h 4)]
        (if (not (and (>= cx0 0) (< cx0 w) (>= cy0 0) (< cy0 h)))
          (miss! b i 0 ox oy 0)
          (if (cell-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy0 w) cx0) :prev -1
                            :cx cx0 :cy cy0 :ox ox' :oy oy' :dx gx :dy gy :norm gnorm :n 0
                            :mode :float :max-dist max-dist})
              (cell-hit! {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy0 w) cx0) :prev -1
                            :cx cx0 :cy cy0 :ox ox' :oy oy' :dx gx :dy gy :norm gnorm :n 0
                            :mode :float :max-dist max-dist}
                [t] (hit! b i 0 ox oy cx0 cy0 t side-none 0))
            ;; vert?: the last entry was at a vertical line (id starts at vertcheck)
            (loop [xtile xt0, ytile yt0, xi xi0, yi yi0, vert? true, pcx cx0, pcy cy0, steps 1]
              (let [yrow (bit-shift-right yi 16)
                    xcol (bit-shift-right xi 16)
                    ;; id's checks: is the other line's intercept already at or past the next line?
                    horiz-first (if vert?
                                  (if (== yts -1) (<= yrow ytile) (>= yrow ytile))
                                  (not (if (== xts -1) (<= xcol xtile) (>= xcol xtile))))
                    ncx (if horiz-first xcol xtile)
                    ncy (if horiz-first ytile yrow)
                    ;; the crossing, in map units: on line x = xtile (or xtile + 1 moving -x)
                    px (if horiz-first (/ xi one) (if (== xts 1) xtile (inc xtile)))
                    py (if horiz-first (if (== yts 1) ytile (inc ytile)) (/ yi one))
                    ex (- px ox') ey (- py oy')
                    l (js/Math.sqrt (+ (* ex ex) (* ey ey)))]
                (rec! rec steps :winner (if horiz-first 1 0) :cell-x pcx :cell-y pcy
                      :next-cell-x ncx :next-cell-y ncy :xintercept xi :yintercept yi
                      :xtile xtile :ytile ytile :new-x px :new-y py :length l)
                (cond
                  (> l max-dist)
                  (let [n (js/Math.hypot gx gy)]
                    (limit-miss! b i ox' oy' (/ gx n) (/ gy n) max-dist steps))

                  (not (and (>= ncx 0) (< ncx w) (>= ncy 0) (< ncy h)))
                  (miss! b i l px py steps)

                  (cell-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* ncy w) ncx)
                                :prev (+ (* pcy w) pcx) :cx ncx :cy ncy :ox ox' :oy oy' :dx gx :dy gy
                                :norm gnorm :n steps :mode :float :max-dist max-dist})
                  (cell-hit! {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* ncy w) ncx)
                                :prev (+ (* pcy w) pcx) :cx ncx :cy ncy :ox ox' :oy oy' :dx gx :dy gy
                                :norm gnorm :n steps :mode :float :max-dist max-dist}
                    [tl] (hit! b i l px py ncx ncy tl (if horiz-first side-y side-x) steps))

                  (>= steps budget)
                  (miss! b i l px py steps)

                  ;; deliberate int32 wrap-around (|0), as C's: `max-side` keeps it from happening
                  horiz-first
                  (recur xtile (+ ytile yts) (bit-or (+ xi xstep) 0) yi false ncx ncy (inc steps))

                  :else
                  (recur (+ xtile xts) ytile xi (bit-or (+ yi ystep) 0) true ncx ncy (inc steps)))))))))))

(defn read-step
  "Step `k` of a fixed-point walk from `f`, a function of a field name (of
  `step-layout`): `:winner` (`:x` the vertical line, `:y` the horizontal
  one), `:cell` (left), `:next-cell` (entered), `:xintercept`
  `:yintercept` (16.16 integers) and `:xtile` `:ytile` at the check,
  `:new-point` (the crossing, map units), `:length` from the fixed-point
  origin."
  [f k]
  {:k k :winner (if (zero? (f :winner)) :x :y) :cell (core/pair f :cell-x :cell-y)
   :next-cell (core/pair f :next-cell-x :next-cell-y)
   :xintercept (f :xintercept) :yintercept (f :yintercept) :xtile (f :xtile) :ytile (f :ytile)
   :new-point (core/pair f :new-x :new-y) :length (f :length)})

(defn- words [{:keys [grid ray]} {:keys [winner cell next-cell xintercept yintercept xtile ytile new-point length]} _ctx]
  (cond-> [(str "in cell " (cell-str cell) ", next lines: column " xtile ", row " ytile)
   (str "yintercept = " yintercept " (16.16: " (fmt (/ yintercept one)) ", row " (bit-shift-right yintercept 16)
        "), xintercept = " xintercept " (" (fmt (/ xintercept one)) ", column " (bit-shift-right xintercept 16) ")")
   (str "first: the " (if (= winner :x) "vertical" "horizontal") " line (id's "
        (if (= winner :x) "vertentry" "horizentry") "), crossing at " (pt new-point) ", length " (fmt length))
   (str "next cell: " (cell-str next-cell) ", " (cell-words grid next-cell))]
    (words/leaf-line grid next-cell) (conj (words/leaf-words grid ray next-cell))))

(defn- shapes [{:keys [grid]} {[cx cy] :cell [nx ny] :next-cell} _ctx]
  {:rects [{:x cx :y cy :w 1 :h 1 :rgb (:parent colours) :alpha 0.25}
           {:x nx :y ny :w 1 :h 1 :rgb (:sub colours) :alpha 0.3}]
   :lines (if-let [l (words/leaf-line grid [nx ny])] [l] [])})

(defn length-bound
  "The largest length error, in map units, a right-cell `:dda-fixed` hit
  may have after `steps` steps on side `side` (`:x` a vertical line, `:y` a
  horizontal one) along unit direction `[ux uy]`: the length is measured
  from the truncated origin (up to 2^-16 sqrt 2 away), the crossing lies on
  the right line and along it the intercept is off by the origin's
  truncation on that axis (2^-16), by the other axis' truncation stretched
  by the ray's slope against the line (2^-16 |uy / ux| on a vertical line),
  by the first FixedMul's rounding (2^-16) and by one truncated tangent
  per line crossed (at most 2^-16 each, fewer than `steps`):
  2^-16 (steps + 4 + slope)."
  [steps side [ux uy]]
  (let [slope (if (= side :x) (/ (js/Math.abs uy) (js/Math.abs ux)) (/ (js/Math.abs ux) (js/Math.abs uy)))]
    (/ (+ steps 4 slope) one)))

(def dda-fixed
  "Registry entry: the 16.16 fixed-point walk of Wolfenstein 3D."
  (merge
   (grid-walk-fns cast-fixed! cast-fixed-rec!)
   {:id :dda-fixed :label "dda-fixed"
    :doc "Wolfenstein 3D's walk in 16.16 fixed point: int32 intercepts stepped by truncated tangents"
    :corner :diagonal
    :expect {:cells :pinned
             :length-error (fn [c _e g] (length-bound (:steps g) (:side g) (core/unit-of (:dir c))))}
    :limits {:max-side max-side}
    :check check
    :exact-fallback? false
    :max-steps (fn [w h _step] (dda/budget w h))
    :step-layout step-layout
    :read-step read-step
    :start-cell :cell
    :after-cell :next-cell
    :words words
    :shapes shapes}))
