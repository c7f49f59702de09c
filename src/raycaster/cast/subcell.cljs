(ns raycaster.cast.subcell
  "The seed article's sub-cell walk (parent cell, sub cell, diagonal test,
  scale to the crossed side), two registry entries from one walk:
  `:subcell`, kept faithful, angle comparisons included, and
  `:subcell-fixed`, the same walk with each of its weak spots repaired (see
  `repairs`): exact cell decisions, lengths within a few roundings."
  (:require [raycaster.cast.core :as core :refer [side-x side-none dir-scale scale-lossy?
                                                   keep-nonzero exact-into!]]
            [raycaster.cast.words :as words :refer [fmt pt cell-str deg cell-words colours]]
            [raycaster.cell :as cell]
            [raycaster.exact :as exact])
  (:require-macros [raycaster.cast :refer [hit! miss! limit-miss! defwalk cell-ends? cell-hit!]]))

(defn budget
  "The most sub-cell steps a ray may take on a `w` x `h` map: a faithful walk
  crosses one grid line per step, so this leaves room for the extra tiny
  steps its rounding can cause and still bounds the loop."
  [w h]
  (+ 16 (* 4 (+ w h))))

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

(def ^:const repairs-all
  "Every repair bit of `repairs`: the walk of `:subcell-fixed`."
  31)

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

(defwalk cast-subcell! cast-subcell-rec! step-layout
  ;; a step's fields: where it starts (x, y), its parent cell and signed sub
  ;; cell, the side crossed (0 x, 1 y, 2 the seed's unit step, 3 the corner),
  ;; the seed's angles and the repaired cross product terms; the point it
  ;; reaches (new-x, new-y at ray parameter new-t, in cell new-parent) is
  ;; written at the start of the next iteration
  [:new-x :new-y :new-t :new-parent-x :new-parent-y :x :y :parent-x :parent-y
   :sub-w :sub-h :crossed :ray-angle :diagonal-angle :cross-w :cross-h]
  [^raycaster.cast/RayBuffer b i tiles w h dc dop ox oy max-dist rep]
  (let [gx (aget (.-dir-x b) i) gy (aget (.-dir-y b) i)
        k (dir-scale gx gy)
        dx (* gx k) dy (* gy k)]
    (if (and (== rep repairs-all) (scale-lossy? gx gy k))
      (exact-into! b i tiles w h dc dop ox oy gx gy max-dist :diagonal)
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
            budget (budget w h)
            max2 (* max-dist max-dist)
            cx0 (parent-at ox ux zero-dir? parent?)
            cy0 (parent-at oy uy zero-dir? parent?)]
        ;; pidx: the index of the cell the last step left (-1 at the start)
        (loop [px ox, py oy, cx cx0, cy cy0, t 0, side side-none, steps 0, pidx -1]
          (let [cx (if parent? cx (parent-at px ux zero-dir? parent?))
                cy (if parent? cy (parent-at py uy zero-dir? parent?))
                ex (- px ox)
                ey (- py oy)
                l2 (+ (* ex ex) (* ey ey))
                l (if origin? (* t norm) (js/Math.sqrt l2))]
            ;; the point the last step reached: see `read-step`
            (rec! rec steps :new-x px :new-y py :new-t t :new-parent-x cx :new-parent-y cy)
            (cond
              (if origin? (> l max-dist) (> l2 max2))
              (limit-miss! b i ox oy ux uy max-dist steps)

              ;; a miss may lie absurdly far away (see the near-edge stability
              ;; family), where the squared length overflows: hypot does not
              (not (and (>= cx 0) (< cx w) (>= cy 0) (< cy h)))
              (miss! b i (if origin? l (js/Math.hypot ex ey)) px py steps)

              ;; a wall, or a door cell whose leaf the ray meets: tested from the
              ;; origin (the repaired points) or from the point reached (the seed's)
              (if origin?
                (cell-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy w) cx)
                             :cx cx :cy cy :ox ox :oy oy :dx dx :dy dy :norm norm :n steps
                             :mode :exact :max-dist max-dist})
                (cell-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy w) cx)
                             :cx cx :cy cy :ox px :oy py :dx ux :dy uy :norm 1 :l0 l :n steps
                             :mode :exact :max-dist max-dist}))
              (cell-hit! {:tiles tiles :idx (+ (* cy w) cx) :prev pidx}
                [tl] (hit! b i l px py cx cy tl side steps))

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
                (rec! rec (inc steps) :x px :y py :parent-x cx :parent-y cy :sub-w sw :sub-h sh
                      :crossed crossed
                      :ray-angle (js/Math.abs (js/Math.asin uy))
                      :diagonal-angle (js/Math.abs (js/Math.asin (/ sh (js/Math.sqrt (+ (* sw sw) (* sh sh))))))
                      :cross-w (* (js/Math.abs sw) ady) :cross-h (* (js/Math.abs sh) adx))
                (if origin?
                  (case crossed
                    0 (let [nt (/ (- fx ox) dx)]
                        (recur fx (+ oy (* dy nt)) ncx ncy nt nside (inc steps) (+ (* cy w) cx)))
                    1 (let [nt (/ (- fy oy) dy)]
                        (recur (+ ox (* dx nt)) fy ncx ncy nt nside (inc steps) (+ (* cy w) cx)))
                    3 (recur fx fy ncx ncy (/ (- fx ox) dx) nside (inc steps) (+ (* cy w) cx))
                    (let [nt (+ t (/ 1 norm))
                          nx (+ ox (* dx nt)) ny (+ oy (* dy nt))]
                      (recur nx ny (parent-at nx ux zero-dir? parent?) (parent-at ny uy zero-dir? parent?) nt nside (inc steps) (+ (* cy w) cx))))
                  (let [s (case crossed 0 (/ sw ux) 1 (/ sh uy) 3 (/ sw ux) 1)
                        nx (+ px (* ux s)) ny (+ py (* uy s))]
                    (if (== crossed 2)
                      (recur nx ny (parent-at nx ux zero-dir? parent?) (parent-at ny uy zero-dir? parent?) t nside (inc steps) (+ (* cy w) cx))
                      (recur nx ny ncx ncy t nside (inc steps) (+ (* cy w) cx)))))))))))))

;; --- the registry entries ------------------------------------------------------

(def ^:private crossed-name {0 :x 1 :y 2 :unit-step 3 :corner})

(defn read-step
  "Step `k` of a sub-cell walk from `f`, a function of a field name (of
  `step-layout`): `:point` where the step starts (the sub cell's vertex),
  `:parent` cell, `:sub` [w h] (signed), `:side` crossed (`:x` the vertical
  side, `:y` the horizontal one, `:unit-step` the seed's fallback,
  `:corner`), `:ray-angle` |asin dy| and `:diagonal-angle` |asin (h /
  sqrt(w^2 + h^2))| (radians, the seed's test), `:cross` [|w| |dy|, |h|
  |dx|] (the repaired test: x first when the first is smaller),
  `:new-point`, `:new-parent` (the cell the new point is in, for the next
  step), `:t` and `:scale` (the distance stepped); map units."
  [f k]
  (let [p (core/pair f :x :y) np (core/pair f :new-x :new-y)]
    {:k k :point p :parent (core/pair f :parent-x :parent-y) :sub (core/pair f :sub-w :sub-h)
     :side (crossed-name (f :crossed))
     :ray-angle (f :ray-angle) :diagonal-angle (f :diagonal-angle) :cross (core/pair f :cross-w :cross-h)
     :new-point np :new-parent (core/pair f :new-parent-x :new-parent-y) :t (f :new-t)
     :scale (js/Math.hypot (- (first np) (first p)) (- (second np) (second p)))}))

(defn- side-words [side s]
  (let [[px py] (:point s) [sw sh] (:sub s)]
    (case side
      :x (str "the vertical side x = " (fmt (+ px sw)))
      :y (str "the horizontal side y = " (fmt (+ py sh)))
      :corner (str "the corner (" (fmt (+ px sw)) ", " (fmt (+ py sh)) "), both sides at once")
      :unit-step "neither: the component it needs is zero, so the seed steps by a scale of 1"
      (str side))))

(defn- words
  "The explain text of step `s` of walk `w`; `faithful?`: the seed's angle
  test, else the repaired cross product."
  [faithful? {:keys [grid ray]} s _ctx]
  (let [{:keys [point parent sub side ray-angle diagonal-angle cross new-point new-parent scale]} s
        [sw sh] sub [a c] cross]
    (cond-> [(str "at " (pt point) " in parent cell " (cell-str parent))
     (str "sub cell: width " (fmt sw) ", height " (fmt sh)
          " (from the point to the parent's far sides)")
     (str "diagonal: " (pt point) " to " (pt [(+ (first point) sw) (+ (second point) sh)]))
     (if faithful?
       (str "ray angle |asin dy| = " (deg ray-angle) (if (<= ray-angle diagonal-angle) " ≤ " " > ")
            "diagonal angle |asin(h/√(w²+h²))| = " (deg diagonal-angle)
            (if (<= ray-angle diagonal-angle) ": at or below the diagonal" ": above the diagonal"))
       (str "side test |w|·|dy| = " (fmt a) (cond (< a c) " < " (> a c) " > " :else " = ")
            "|h|·|dx| = " (fmt c)
            (when (< (js/Math.abs (- a c)) (* 1e-14 (+ a c))) " (too close for floats: decided exactly)")))
     (str "side chosen: " (side-words side s))
     (str "scale: " (fmt scale) " along the ray")
     (str "new point: " (pt new-point) ", in cell " (cell-str new-parent) ", " (cell-words grid new-parent))]
      (words/leaf-line grid new-parent) (conj (words/leaf-words grid ray new-parent)))))

(defn- shapes
  "The step's own shapes: the parent cell, the sub cell and its diagonal."
  [{:keys [grid]} s _]
  (let [{[px py] :point [cx cy] :parent [sw sh] :sub np :new-parent} s]
    {:rects [{:x cx :y cy :w 1 :h 1 :rgb (:parent colours) :alpha 0.25}
             {:x px :y py :w sw :h sh :rgb (:sub colours) :alpha 0.35}]
     :lines (cond-> [{:from [px py] :to [(+ px sw) (+ py sh)] :rgb (:diagonal colours)}]
              ;; entering a door cell: its leaf, the segment the next test meets
              (words/leaf-line grid np) (conj (words/leaf-line grid np)))}))

(defn- entry
  "The registry entry of the sub-cell walk with repair bits `rep`, whose
  frame loop is `cast-all!` (one function literal per entry, calling the walk
  with its repair bits as a literal, as the loop did before the registry)."
  [id label rep doc expect cast-all!]
  {:id id :label label :doc doc
   :corner :diagonal
   :expect expect
   :walk cast-subcell! :walk-traced cast-subcell-rec!
   :cast-all! cast-all!
   :cast-into! (fn [b i grid ox oy _step max-dist lab-rep]
                 (cast-subcell! b i (:tiles grid) (:width grid) (:height grid)
                                (:cells (:doors grid)) (:open (:doors grid)) ox oy max-dist
                                (if (== rep 0) lab-rep rep)))
   :cast-traced! (fn [b i grid ox oy _step max-dist rec]
                   (cast-subcell-rec! b i (:tiles grid) (:width grid) (:height grid)
                                      (:cells (:doors grid)) (:open (:doors grid)) ox oy max-dist rep rec))
   :exact-fallback? (== rep repairs-all)
   :max-steps (fn [w h _step] (budget w h))
   :step-layout step-layout
   :read-step read-step
   :start-cell :parent
   :after-cell :new-parent
   :words (partial words (== rep 0))
   :shapes shapes})

(def subcell
  "The seed's walk as the article gives it."
  (entry :subcell "subcell" 0
         "the seed article's walk, faithful: its asin angle test, its rounded points"
         {:cells :pinned}
         (fn [b grid ox oy _step max-dist]
           (let [tiles (:tiles grid) w (:width grid) h (:height grid)]
             (cast-subcell-all! b tiles w h (:cells (:doors grid)) (:open (:doors grid)) ox oy max-dist 0)))))

(def subcell-fixed
  "The seed's walk with every repair of `repairs`."
  (entry :subcell-fixed "subcell-fixed" repairs-all
         "the seed's walk with each weak spot repaired: exact cell decisions"
         {:cells :exact :rel-length 1e-15}
         (fn [b grid ox oy _step max-dist]
           (let [tiles (:tiles grid) w (:width grid) h (:height grid)]
             (cast-subcell-all! b tiles w h (:cells (:doors grid)) (:open (:doors grid)) ox oy max-dist repairs-all)))))
