(ns raycaster.cast.dda-f32
  "The DDA of raycaster.cast.dda in float32: every operation rounded with
  `Math.fround`, what a GPU shader computes. Registry entry `:dda-f32`.

  The same walk as `:dda` (each line's parameter computed afresh from the
  line, t = (line - o) / d, not a running sum) but with no exact fallback:
  floats decide, t-x < t-y, a tie (equal floats) steps y first. The origin
  and the direction are rounded to float32 first, the direction divided by
  its larger component (which becomes +-1), so a component more than about
  2^-149 times smaller rounds to zero and the ray walks axis-aligned. A float32 has a 24-bit
  significand: at coordinate 2^k its spacing is 2^(k-23), a texel (1/64 of
  a cell) from k = 17 and a whole cell from k = 23; `max-side` and
  docs/stability.md say what follows."
  (:require [raycaster.cast.core :as core :refer [side-x side-y side-none]]
            [raycaster.cast.dda :as dda])
  (:require-macros [raycaster.cast :refer [grid-walk-fns hit! miss! defwalk cell-ends? cell-hit!]]))

(def max-side
  "The largest map width or height `:dda-f32` accepts, in cells: 2^24, the
  last integer up to which float32 holds every integer, so every grid line
  (and cell index) is exact; beyond it lines 2 apart would merge."
  16777216)

(def check
  "Throws a one-line error naming the method when a map is too large for
  float32 cell indices (`max-side`); returns nil (raycaster.cast.core/max-side-check)."
  (core/max-side-check "dda-f32" max-side "float32 indexes exactly"))

(defwalk cast-f32! cast-f32-rec! step-layout
  ;; the same fields as the DDA's (raycaster.cast.dda/read-step reads them)
  [:t-max-x :t-max-y :winner :next-cell-x :next-cell-y :t :length :new-x :new-y
   :exact :cell-x :cell-y :norm]
  [^raycaster.cast/RayBuffer b i tiles w h dc dop ox64 oy64 max-dist]
  (let [gx (aget (.-dir-x b) i) gy (aget (.-dir-y b) i)
        k (core/dir-scale gx gy)
        m (js/Math.max (js/Math.abs (* gx k)) (js/Math.abs (* gy k)))
        ;; the larger component becomes exactly +-1
        dx (js/Math.fround (/ (* gx k) m))
        dy (js/Math.fround (/ (* gy k) m))
        ox (js/Math.fround ox64)
        oy (js/Math.fround oy64)
        norm (js/Math.fround (js/Math.sqrt (js/Math.fround (+ (js/Math.fround (* dx dx))
                                                              (js/Math.fround (* dy dy))))))
        sx (cond (> dx 0) 1 (< dx 0) -1 :else 0)
        sy (cond (> dy 0) 1 (< dy 0) -1 :else 0)
        cx0 (if (< dx 0) (- (js/Math.ceil ox) 1) (js/Math.floor ox))
        cy0 (if (< dy 0) (- (js/Math.ceil oy) 1) (js/Math.floor oy))
        lx0 (if (> sx 0) (+ cx0 1) cx0)
        ly0 (if (> sy 0) (+ cy0 1) cy0)
        tx0 (if (zero? sx) js/Infinity (js/Math.fround (/ (js/Math.fround (- lx0 ox)) dx)))
        ty0 (if (zero? sy) js/Infinity (js/Math.fround (/ (js/Math.fround (- ly0 oy)) dy)))
        budget (+ w h 4)] ; raycaster.cast.dda/budget, inline
    (if (not (and (>= cx0 0) (< cx0 w) (>= cy0 0) (< cy0 h)))
      (miss! b i 0 ox oy 0)
      (if (cell-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy0 w) cx0) :prev -1
                        :cx cx0 :cy cy0 :ox ox :oy oy :dx dx :dy dy :norm norm :n 0
                        :mode :f32 :max-dist max-dist})
          (cell-hit! {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy0 w) cx0) :prev -1
                        :cx cx0 :cy cy0 :ox ox :oy oy :dx dx :dy dy :norm norm :n 0
                        :mode :f32 :max-dist max-dist}
            [t] (hit! b i 0 ox oy cx0 cy0 t side-none 0))
        (loop [cx cx0, cy cy0, lx lx0, ly ly0, tx tx0, ty ty0, steps 1]
          (let [vertical (< tx ty)
                ncx (if vertical (+ cx sx) cx)
                ncy (if vertical cy (+ cy sy))
                t (if vertical tx ty)
                l (js/Math.fround (* t norm))
                px (if vertical lx (js/Math.fround (+ ox (js/Math.fround (* dx t)))))
                py (if vertical (js/Math.fround (+ oy (js/Math.fround (* dy t)))) ly)]
            (rec! rec steps :t-max-x tx :t-max-y ty :winner (if vertical 0 1)
                  :next-cell-x ncx :next-cell-y ncy :t t :length l :new-x px :new-y py
                  :exact 0 :cell-x cx :cell-y cy :norm norm)
            (cond
              (> l max-dist)
              (let [s (js/Math.fround (/ max-dist norm))]
                (miss! b i max-dist (js/Math.fround (+ ox (js/Math.fround (* dx s))))
                       (js/Math.fround (+ oy (js/Math.fround (* dy s)))) steps))

              (not (and (>= ncx 0) (< ncx w) (>= ncy 0) (< ncy h)))
              (miss! b i l px py steps)

              (cell-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* ncy w) ncx)
                            :prev (+ (* cy w) cx) :cx ncx :cy ncy :ox ox :oy oy :dx dx :dy dy
                            :norm norm :n steps :mode :f32 :max-dist max-dist})
              (cell-hit! {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* ncy w) ncx)
                            :prev (+ (* cy w) cx) :cx ncx :cy ncy :ox ox :oy oy :dx dx :dy dy
                            :norm norm :n steps :mode :f32 :max-dist max-dist}
                [tl] (hit! b i l px py ncx ncy tl (if vertical side-x side-y) steps))

              (>= steps budget)
              (miss! b i l px py steps)

              :else
              (if vertical
                (let [nlx (+ lx sx)]
                  (recur ncx ncy nlx ly (js/Math.fround (/ (js/Math.fround (- nlx ox)) dx)) ty (inc steps)))
                (let [nly (+ ly sy)]
                  (recur ncx ncy lx nly tx (js/Math.fround (/ (js/Math.fround (- nly oy)) dy)) (inc steps)))))))))))

(def ^:private ^:const u32 5.960464477539063e-08) ; 2^-24, float32's unit roundoff

(defn length-bound
  "The largest length error, in map units, a right-cell `:dda-f32` hit may
  have for a ray from `[ox oy]` whose exact length is `l`: the origin's
  rounding (at most u |o| per coordinate, u = 2^-24) moves every point by
  that much, and each parameter t = (line - o) / d and each length t |d|
  carries a few more roundings of size u (|o| + l); 8 u (|ox| + |oy| + l)
  covers both with room."
  [[ox oy] l]
  (* 8 u32 (+ (js/Math.abs ox) (js/Math.abs oy) l 1)))

(def dda-f32
  "Registry entry: the DDA in float32."
  (merge
   (grid-walk-fns cast-f32! cast-f32-rec!)
   {:id :dda-f32 :label "dda-f32"
    :doc "the DDA with every operation rounded to float32 (Math.fround): a GPU shader's walk"
    :corner :y-first
    :expect {:cells :pinned :length-error (fn [c e _got] (length-bound (:origin c) (:length e)))}
    :limits {:max-side max-side}
    :check check
    :exact-fallback? false
    :max-steps (fn [w h _step] (dda/budget w h))
    :step-layout step-layout
    :read-step dda/read-step
    :start-cell :cell
    :after-cell :next-cell
    :words dda/words
    :shapes dda/shapes}))
