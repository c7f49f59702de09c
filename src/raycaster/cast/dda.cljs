(ns raycaster.cast.dda
  "The grid traversal of Amanatides and Woo (1987), with every \"which line
  first\" decision exact for the given doubles: registry entry `:dda`."
  (:require [raycaster.cast.core :as core :refer [side-x side-y side-none dir-scale scale-lossy?
                                                   exact-into!]]
            [raycaster.cast.words :as words :refer [fmt pt cell-str cell-words colours along]]
            [raycaster.exact :as exact])
  (:require-macros [raycaster.cast :refer [grid-walk-fns hit! miss! defwalk cell-ends? cell-hit!]]))

(defn budget
  "The most cells a DDA ray visits on a `w` x `h` map (its loop bound)."
  [w h]
  (+ w h 4))

;; ;; Amanatides and Woo (1987), with each "which line first" decision exact for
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

(defwalk cast-dda! cast-dda-rec! step-layout
  ;; a step's fields: the two candidates, the winner (0 x, 1 y), the next
  ;; cell, the crossing's parameter, length and point, whether floats could
  ;; not prove the winner (exact 1: decided exactly), the cell left, |d|
  [:t-max-x :t-max-y :winner :next-cell-x :next-cell-y :t :length :new-x :new-y
   :exact :cell-x :cell-y :norm]
  [^raycaster.cast/RayBuffer b i tiles w h dc dop ox oy max-dist]
  (let [gx (aget (.-dir-x b) i) gy (aget (.-dir-y b) i)
        k (dir-scale gx gy)]
    (if (scale-lossy? gx gy k)
      (exact-into! b i tiles w h dc dop ox oy gx gy max-dist :y-first)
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
            budget (budget w h)]
        (if (not (and (>= cx0 0) (< cx0 w) (>= cy0 0) (< cy0 h)))
          (miss! b i 0 ox oy 0)
          ;; a start in a wall: a hit at 0; in a door cell: its leaf ahead, else on
          (if (cell-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy0 w) cx0) :prev -1
                            :cx cx0 :cy cy0 :ox ox :oy oy :dx dx :dy dy :norm norm :n 0
                            :mode :exact :max-dist max-dist})
              (cell-hit! {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy0 w) cx0) :prev -1
                            :cx cx0 :cy cy0 :ox ox :oy oy :dx dx :dy dy :norm norm :n 0
                            :mode :exact :max-dist max-dist}
                [t] (hit! b i 0 ox oy cx0 cy0 t side-none 0))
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
                (rec! rec steps :t-max-x tx :t-max-y ty :winner (if vertical 0 1)
                      :next-cell-x ncx :next-cell-y ncy :t t :length l
                      :new-x (if vertical lx (+ ox (* dx t))) :new-y (if vertical (+ oy (* dy t)) ly)
                      :exact (if (or (< tx (* ty safe)) (< ty (* tx safe))) 0 1)
                      :cell-x cx :cell-y cy :norm norm)
                (cond
                  (> l max-dist)
                  (let [s (/ max-dist norm)]
                    (miss! b i max-dist (+ ox (* dx s)) (+ oy (* dy s)) steps))

                  (not (and (>= ncx 0) (< ncx w) (>= ncy 0) (< ncy h)))
                  (if vertical
                    (miss! b i l lx (+ oy (* dy t)) steps)
                    (miss! b i l (+ ox (* dx t)) ly steps))

                  ;; a wall, or a door cell whose leaf the ray meets
                  (cell-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* ncy w) ncx)
                                :prev (+ (* cy w) cx) :cx ncx :cy ncy :ox ox :oy oy :dx dx :dy dy
                                :norm norm :n steps :mode :exact :max-dist max-dist})
                  (cell-hit! {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* ncy w) ncx)
                                :prev (+ (* cy w) cx) :cx ncx :cy ncy :ox ox :oy oy :dx dx :dy dy
                                :norm norm :n steps :mode :exact :max-dist max-dist}
                    [tl] (if vertical
                                      (hit! b i l lx (+ oy (* dy t)) ncx ncy tl side-x steps)
                                      (hit! b i l (+ ox (* dx t)) ly ncx ncy tl side-y steps)))

                  (>= steps budget)
                  (miss! b i l (+ ox (* dx t)) (+ oy (* dy t)) steps)

                  :else
                  (if vertical
                    (let [nlx (+ lx sx)]
                      (recur ncx ncy nlx ly (/ (- nlx ox) dx) ty (inc steps)))
                    (let [nly (+ ly sy)]
                      (recur ncx ncy lx nly tx (/ (- nly oy) dy) (inc steps)))))))))))))

;; --- the registry entry --------------------------------------------------------

(defn read-step
  "Step `k` of a DDA walk from `f`, a function of a field name (of
  `step-layout`): `:t-max-x` `:t-max-y` (ray parameters of the next vertical
  and horizontal lines), `:winner` (`:x` or `:y`), `:exact?` (decided by the
  exact fallback), `:cell`, `:next-cell`, `:t`, `:length`, `:new-point` (the
  crossing), `:norm` (|d|, parameter to length); map units."
  [f k]
  {:k k :t-max-x (f :t-max-x) :t-max-y (f :t-max-y) :winner (if (zero? (f :winner)) :x :y)
   :exact? (== 1 (f :exact)) :cell (core/pair f :cell-x :cell-y)
   :next-cell (core/pair f :next-cell-x :next-cell-y) :t (f :t) :length (f :length)
   :new-point (core/pair f :new-x :new-y) :norm (f :norm)})

(defn words
  "The explain text of a DDA-like step `s` (of `read-step`) of walk `w`
  (`ctx`: see raycaster.explain/step-context)."
  [{:keys [grid ray]} {:keys [t-max-x t-max-y winner exact? cell next-cell length new-point norm]} _ctx]
  (cond-> [(str "in cell " (cell-str cell))
   (str "t-max-x = " (fmt t-max-x) " (length " (fmt (* t-max-x norm)) ") to the next vertical line")
   (str "t-max-y = " (fmt t-max-y) " (length " (fmt (* t-max-y norm)) ") to the next horizontal line")
   (str "winner: " (if (= winner :x) "t-max-x" "t-max-y")
        (if exact? " (too close for floats: decided exactly)" " (smaller)")
        ", crossing at " (pt new-point) ", length " (fmt length))
   (str "next cell: " (cell-str next-cell) ", " (cell-words grid next-cell))]
    (words/leaf-line grid next-cell) (conj (words/leaf-words grid ray next-cell))))

(defn shapes
  "A DDA-like step's shapes: the cell left and the next one shaded, the two
  candidate crossings (pink x, green y), along the unit direction `:unit`
  of `ctx`."
  [{:keys [ray] :as w} {[cx cy] :cell [nx ny] :next-cell :keys [t-max-x t-max-y norm]} {unit-dir :unit}]
  (let [cand (fn [t c] (when (js/isFinite t) {:at (along (:origin ray) unit-dir (* t norm)) :rgb c :size 7}))]
    {:rects [{:x cx :y cy :w 1 :h 1 :rgb (:parent colours) :alpha 0.25}
             {:x nx :y ny :w 1 :h 1 :rgb (:sub colours) :alpha 0.3}]
     ;; entering a door cell: its leaf, the segment the step tests
     :lines (if-let [l (words/leaf-line (:grid w) [nx ny])] [l] [])
     :points (vec (remove nil? [(cand t-max-x (:cand-x colours)) (cand t-max-y (:cand-y colours))]))}))

(def dda
  "Registry entry: the exact DDA."
  (merge
   (grid-walk-fns cast-dda! cast-dda-rec!)
   {:id :dda :label "dda"
    :doc "Amanatides and Woo's grid traversal, each decision exact for the given doubles"
    :corner :y-first
    :expect {:cells :exact :rel-length 1e-15}
    :exact-fallback? true
    :max-steps (fn [w h _step] (budget w h))
    :step-layout step-layout
    :read-step read-step
    :start-cell :cell
    :after-cell :next-cell
    :words words
    :shapes shapes}))
