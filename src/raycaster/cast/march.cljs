(ns raycaster.cast.march
  "Fixed-step ray marching, the article's \"ray-miss\" problem made
  measurable: registry entry `:march`, its one parameter the step."
  (:require [raycaster.cast.core :as core :refer [side-x side-y dir-scale keep-nonzero]]
            [raycaster.cast.words :as words :refer [fmt pt cell-str cell-words colours solid-at?]]
            [raycaster.exact :as exact])
  (:require-macros [raycaster.cast :refer [hit! miss! limit-miss! defwalk sample-ends? cell-hit!]]))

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

(def leaf-thickness
  "How deep, in map units, a door's leaf is to the march's point test: a
  sample meets the leaf when it lies at most this far past the leaf's
  plane along the ray, on the leaf's covered part (raycaster/cast.clj,
  `leaf-sample?`). A leaf has no thickness to the other walks; 1/16 of a
  cell, so a step above it can land past the slab and walk through a
  closed door."
  0.0625)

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

(defwalk cast-march! cast-march-rec! step-layout
  ;; a sample's fields: its distance t, its point and its cell
  [:t :new-x :new-y :cell-x :cell-y]
  [^raycaster.cast/RayBuffer b i tiles w h dc dop ox oy max-dist step]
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
        (rec! rec k :t t :new-x x :new-y y :cell-x cx :cell-y cy)
        (cond
          (> t max-dist)
          (limit-miss! b i ox oy dx dy max-dist k)

          (or (not (and (>= cx 0) (< cx w) (>= cy 0) (< cy h))) (> k budget))
          (miss! b i t x y k)

          ;; a wall, or a door cell whose leaf (a slab to this point test) holds the sample
          (sample-ends? {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy w) cx)
                          :prev (if (and (>= pcx 0) (< pcx w) (>= pcy 0) (< pcy h)) (+ (* pcy w) pcx) -1)
                          :cx cx :cy cy :x x :y y :dx dx :dy dy :t t :n k :thickness leaf-thickness})
          (cell-hit! {:b b :i i :tiles tiles :dc dc :dop dop :idx (+ (* cy w) cx)
                          :prev (if (and (>= pcx 0) (< pcx w) (>= pcy 0) (< pcy h)) (+ (* pcy w) pcx) -1)
                          :cx cx :cy cy :x x :y y :dx dx :dy dy :t t :n k :thickness leaf-thickness}
            [tl] (hit! b i t x y cx cy tl
                               (cond (== cy pcy) side-x
                                     (== cx pcx) side-y
                                     ;; both changed within one step: the later crossing
                                     ;; is the one that entered this cell
                                     (> (/ (- (if (> dx 0) cx (+ cx 1)) ox) dx)
                                        (/ (- (if (> dy 0) cy (+ cy 1)) oy) dy)) side-x
                                     :else side-y)
                               k))

          :else (recur (inc k) cx cy))))))

;; --- the registry entry --------------------------------------------------------

(defn read-step
  "Sample `k` of a march from `f`, a function of a field name (of
  `step-layout`): `:k`, `:t` (distance), `:new-point` (the sample),
  `:cell`; map units."
  [f k]
  {:k k :t (f :t) :new-point (core/pair f :new-x :new-y) :cell (core/pair f :cell-x :cell-y)})

(defn march-jump
  "The wall cell the march jumps between sample `k - 1` (the origin for
  k = 1) and sample `k` of walk `w`, or nil: the exact ray from the earlier
  sample, cast no further than one step, hits a wall the later sample is not
  in. Only samples in cells that are not the same or edge neighbours are
  checked (a step between those cannot pass through a third cell).
  `step-of` reads a step of `w` by number."
  [{:keys [grid ray] march-step :step} k step-of]
  (when-let [s (step-of k)]
    (let [p (if (= k 1) (:origin ray) (:new-point (step-of (dec k))))
          c0 [(js/Math.floor (first p)) (js/Math.floor (second p))]
          c1 (:cell s)]
      (when (and (> (+ (js/Math.abs (- (first c1) (first c0))) (js/Math.abs (- (second c1) (second c0)))) 1)
                 (not (solid-at? grid c1)))
        (let [e (exact/cast-exact grid p (:dir ray) {:max-distance march-step})]
          (when (and (:hit? e) (not= (:cell e) c1)) (:cell e)))))))

(defn- words [{:keys [grid] march-step :step :as w} {:keys [k t new-point cell]} {:keys [step-of]}]
  (let [jump (march-jump w k step-of)]
    (cond-> [(str "sample " k ": t = " k " × " (fmt march-step) " = " (fmt t))
             (str "at " (pt new-point) " in cell " (cell-str cell) ", " (cell-words grid cell))]
      jump (conj (str "jumps the wall at cell " (cell-str jump)
                      " between the last sample and this one")))))

(defn- shapes [w {:keys [k cell]} {:keys [step-of]}]
  (let [[cx cy] cell jump (march-jump w k step-of)]
    {:rects (cond-> [{:x cx :y cy :w 1 :h 1 :rgb (:parent colours) :alpha 0.3}]
              jump (conj {:x (first jump) :y (second jump) :w 1 :h 1 :rgb (:wall-jump colours) :alpha 0.6}))}))

(def march
  "Registry entry: the fixed-step march."
  {:id :march :label "march"
   :doc "fixed-step ray marching: samples o + k step u until one is in a wall"
   :params {:step {:label "March step" :default 0.01 :min 1e-6 :unit "map units"}}
   :corner :diagonal
   ;; never before the first wall; at most one step past it, unless it
   ;; jumped the wall (raycaster.stability-test predicts which)
   :expect {:cells :pinned :length-beyond :step}
   :walk cast-march! :walk-traced cast-march-rec!
   :cast-all! (fn [b grid ox oy step max-dist]
                (let [tiles (:tiles grid) w (:width grid) h (:height grid)
                      ;; a step too small for the budget over all the rays is raised
                      step (js/Math.max step (march-step-floor (.-n ^raycaster.cast/RayBuffer b) grid max-dist march-budget))]
                  (cast-march-all! b tiles w h (:cells (:doors grid)) (:open (:doors grid)) ox oy max-dist step)))
   :cast-into! (fn [b i grid ox oy step max-dist _rep]
                 (cast-march! b i (:tiles grid) (:width grid) (:height grid)
                              (:cells (:doors grid)) (:open (:doors grid)) ox oy max-dist step))
   :cast-traced! (fn [b i grid ox oy step max-dist rec]
                   (cast-march-rec! b i (:tiles grid) (:width grid) (:height grid)
                                    (:cells (:doors grid)) (:open (:doors grid)) ox oy max-dist step rec))
   :check (fn [n grid {:keys [step max-distance]}] (check-march-work n grid step max-distance))
   :exact-fallback? false
   :max-steps (fn [w h step] (+ 2 (js/Math.ceil (/ (+ 2 (js/Math.hypot w h)) step))))
   :step-layout step-layout
   :read-step read-step
   :start-cell (constantly nil)
   :after-cell :cell
   :trail 200
   :words words
   :shapes shapes})
