(ns raycaster.cast-test
  "Named cases for every casting method. Property tests against the exact
  reference live in raycaster.cast-property-test."
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.stability :as st]
            [raycaster.test-util :as u :refer [delta= rel= each]]))

(def all-methods registry/ids)

(defn- ray [g o d method & {:as opts}]
  (cast/cast-ray g o d (merge {:method method :step 0.001} opts)))

(defn- close?
  "Length agreement: exact walks to 1e-12, the march within one step."
  [method expected actual]
  (if (= method :march)
    (and (>= actual (- expected 1e-9)) (<= actual (+ expected 0.001 1e-9)))
    (rel= expected actual 1e-12)))

(deftest axis-aligned-rays-hit-the-four-walls
  (each [m all-methods
          [d len cell tile side] [[[1 0] 1.5 [4 2] "2" :x]
                                  [[-1 0] 1.5 [0 2] "1" :x]
                                  [[0 -1] 1.5 [2 0] "3" :y]
                                  [[0 1] 1.5 [2 4] "4" :y]]]
    (let [r (ray u/box [2.5 2.5] d m)]
      (testing (str m " " d)
        (is (:hit? r))
        (is (close? m len (:length r)))
        (is (= (:length r) (:distance r)) "a single ray's distance is its length")
        (is (= cell (:cell r)))
        (is (= tile (js/String.fromCharCode (:tile r))))
        (is (= side (:side r)))))))

(deftest exact-walks-count-one-step-per-cell
  (is (= 2 (:steps (ray u/box [2.5 2.5] [1 0] :dda))))
  (is (= 2 (:steps (ray u/box [2.5 2.5] [1 0] :subcell))))
  (is (= 1500 (:steps (ray u/box [2.5 2.5] [1 0] :march))) "sample 1500 lands on the face x = 4"))

(deftest direction-length-does-not-matter
  (each [m all-methods]
    (is (= (:length (ray u/box [2.5 2.5] [0.5 0.25] m))
           (:length (ray u/box [2.5 2.5] [40 20] m))) (str m))))

(deftest zero-negative-zero-and-tiny-components
  (each [m all-methods
          d [[0 1] [u/neg-zero 1] [1e-300 1] [-1e-300 1] [5e-324 1]]]
    (let [r (ray u/box [2.5 2.5] d m)]
      (testing (str m " " (pr-str d))
        (is (= [2 4] (:cell r)))
        (is (close? m 1.5 (:length r)))))))

(deftest origins-on-cell-edges-and-corners
  (each [m [:subcell :dda]]
    (testing (str m ": on a vertical edge, facing either way")
      (is (rel= 2 (:length (ray u/box [2 2.5] [1 0] m)) 1e-12))
      (is (rel= 1 (:length (ray u/box [2 2.5] [-1 0] m)) 1e-12)))
    (testing (str m ": on a wall's face, facing into it: length 0")
      (let [r (ray u/box [1 2.5] [-1 0] m)]
        (is (= 0 (:length r)))
        (is (= [0 2] (:cell r)))))
    (testing (str m ": on a wall's face, facing away")
      (is (rel= 3 (:length (ray u/box [1 2.5] [1 0] m)) 1e-12)))
    (testing (str m ": from a lattice corner along an axis")
      (is (rel= 2 (:length (ray u/box [2 2] [1 0] m)) 1e-12))
      (is (rel= 1 (:length (ray u/box [2 2] [0 -1] m)) 1e-12)))))

(deftest rays-through-lattice-corners
  (testing "45 degrees from an integer point passes corner (3,3) and stops at (4,4)"
    (each [m [:subcell :dda]]
      (let [r (ray u/box [2 2] [1 1] m)]
        (is (:hit? r) (str m))
        (is (rel= (* 2 js/Math.SQRT2) (:length r) 1e-12) (str m))
        (is (rel= 4 (first (:point r)) 1e-12) (str m))))))

(deftest open-maps-stop-at-the-edge
  (each [m all-methods]
    (testing (str m)
      (let [r (ray u/open-field [0.5 0.5] [1 0] m)]
        (is (not (:hit? r)) "nothing in row 0: the ray leaves the map")
        (is (nil? (:point r)))
        (is (nil? (:cell r)))
        (is (nil? (:tile r)))
        (is (close? m 5.5 (:length r)) "the length where it leaves"))
      (is (= [3 1] (:cell (ray u/open-field [0.5 1.5] [1 0] m))))
      (is (not (:hit? (ray u/open-field [0.5 0.5] [-1 -1] m))) "straight off the corner"))))

(deftest long-rays-down-a-corridor
  (let [n 1200
        g (u/grid (str/join (repeat (+ n 2) "#"))
                  (str "#" (str/join (repeat n ".")) "#")
                  (str/join (repeat (+ n 2) "#")))]
    (each [m all-methods]
      (let [r (ray g [1.5 1.5] [1 0] m :step 0.01)]
        (is (= [(inc n) 1] (:cell r)) (str m))
        (if (= m :march)
          (is (<= 1199.5 (:length r) 1199.52) (str m))
          (is (rel= 1199.5 (:length r) 1e-12) (str m)))))
    (testing "slightly off-axis: the walk still ends on the far wall"
      (let [r (ray g [1.5 1.5] [1 1e-5] :dda)]
        (is (= [(inc n) 1] (:cell r)))))))

(deftest max-distance-turns-hits-into-misses
  (each [m all-methods]
    (let [r (ray u/box [2.5 2.5] [1 0] m :max-distance 1)]
      (is (not (:hit? r)) (str m))
      (is (delta= 1 (:length r)) (str m)))
    (is (:hit? (ray u/box [2.5 2.5] [1 0] m :max-distance 2)) (str m))))

(deftest known-failures-are-pinned
  (testing "subcell: a vertical ray on a vertical grid line overshoots by the
            seed's fallback step of 1 (the exact length is 2.5, cell [2 4])"
    (let [r (ray u/box [2 1.5] [0 1] :subcell)]
      (is (= 3 (:length r)))
      (is (= [1 4] (:cell r)))))
  (testing "subcell: a horizontal ray along the map's top edge is off the map
            at once (its parent row is -1)"
    (is (not (:hit? (ray u/open-field [0.5 0] [1 0] :subcell))))
    (is (:hit? (ray u/open-field [0.5 1] [1 0] :dda))))
  (testing "march: a step longer than a wall's chord jumps over the wall"
    (let [g (u/grid "......" "..#..." "......")]
      (is (not (:hit? (ray g [0.4 1.5] [1 0] :march :step 1.5))) "samples at x = 1.9, 3.4")
      (is (:hit? (ray g [0.4 1.5] [1 0] :march :step 0.5))))))

(deftest bad-input-is-a-clear-error
  (let [msg (fn [f] (try (f) nil (catch :default e (ex-message e))))]
    (is (= "direction [0, 0] is zero" (msg #(cast/cast-ray u/box [2.5 2.5] [0 0]))))
    (is (= "direction [0, -0] is zero" (msg #(cast/cast-ray u/box [2.5 2.5] [0 u/neg-zero]))))
    (is (= "direction [NaN, 1] is not a pair of finite numbers"
           (msg #(cast/cast-ray u/box [2.5 2.5] [js/NaN 1]))))
    (is (= "direction [Infinity, 0] is not a pair of finite numbers"
           (msg #(cast/cast-ray u/box [2.5 2.5] [js/Infinity 0]))))
    (is (= "origin [-Infinity, 1] is not a pair of finite numbers"
           (msg #(cast/cast-ray u/box [js/-Infinity 1] [1 0]))))
    (is (re-find #"unknown method :foo" (msg #(cast/cast-ray u/box [2.5 2.5] [1 0] {:method :foo}))))
    (is (re-find #"march step 0 must be" (msg #(cast/cast-ray u/box [2.5 2.5] [1 0] {:method :march :step 0}))))
    (is (re-find #"max distance -1 must be" (msg #(cast/cast-ray u/box [2.5 2.5] [1 0] {:max-distance -1}))))))

(deftest every-walk-is-bounded
  (testing "huge origins and nearly parallel rays on a big open map terminate"
    (let [g (u/grid (str/join "\n" (repeat 64 (str/join (repeat 64 ".")))))]
      (each [m all-methods
              d [[1 1e-17] [1e-17 -1] [1 1] [-1 0.999999999999]]]
        (is (not (:hit? (ray g [32.000000000000001 31.999999999999996] d m :step 0.01)))
            (str m " " d))))))

;; --- directions as given, exact decisions, the repaired seed walk ---

(def exact-methods [:subcell-fixed :dda])

(defn- exact-ref
  "The exact reference for `method`'s corner convention (DDA steps y first
  at an exact corner tie, the sub-cell walks cross it diagonally)."
  [g o d method]
  (exact/cast-exact g o d (fam/exact-options method)))

(defn- agrees-with-exact? [g o d method]
  (let [e (exact-ref g o d method)
        r (ray g o d method)]
    (and (= (:hit? e) (:hit? r)) (= (:cell e) (:cell r))
         (rel= (:length e) (:length r) 1e-15))))

(deftest huge-components-do-not-overflow-into-a-miss
  ;; hypot(1.797e308, 1e308) overflows: a normalised direction became [0 0]
  (each [m all-methods
          d [[1.7976931348623157e308 1e308] [-1.7976931348623157e308 -1.7976931348623157e308]
             [1e308 -3e307]]]
    (let [r (ray u/box [2.5 2.2] d m)]
      (testing (str m " " d)
        (is (:hit? r))
        (is (= (:cell (exact-ref u/box [2.5 2.2] d m)) (:cell r)))
        (is (js/isFinite (:length r)))))))

(deftest subnormal-directions-keep-their-length
  ;; [5e-324 5e-324] "normalised" to [1 1]: lengths 41 % (sqrt 2) too long
  (each [m all-methods
          d [[5e-324 5e-324] [5e-324 1e-323] [-2.5e-323 5e-324]]]
    (let [e (exact-ref u/box [2.5 2.2] d m)
          r (ray u/box [2.5 2.2] d m)]
      (testing (str m " " d)
        (is (= (:cell e) (:cell r)))
        (if (= m :subcell)
          (is (rel= (:length e) (:length r) 1e-15))
          (is (st/length-within? {:method m :step 0.001} {:grid u/box :origin [2.5 2.2] :dir d} e r)
              "within what the method declares"))))))

(deftest a-tiny-component-keeps-its-sign
  ;; -5e-324 / 3 rounds to -0: the ray from the grid line x = 2 then faced
  ;; column 2 instead of column 1
  ;; (the march cannot: 2 + 5e-324 t rounds to 2 for any t below 2^1021)
  (each [m [:subcell :subcell-fixed :dda]]
    (let [r (ray u/box [2 2.5] [-5e-324 -3.0] m)]
      (is (= [1 0] (:cell r)) (str m))
      (is (= [1 0] (:cell (exact-ref u/box [2 2.5] [-5e-324 -3.0] m)))))))

(deftest exact-methods-match-the-reference-on-extreme-directions
  (each [m exact-methods
          o [[2.5 2.2] [2 2] [2 2.5] [1.5 3] [3.999999999999999 1.0000000000000002]]
          d [[1.7976931348623157e308 5e-324] [5e-324 -1.7976931348623157e308]
             [1e-310 1e300] [-3 5e-324] [1 1] [1 0.9999999999999999] [u/neg-zero 1]
             [1e-200 1e-200]]]
    (is (agrees-with-exact? u/box o d m) (str m " " o " " d))))

(defn- staircase
  "An `n` x `n` walled map with a wall on every cell just above the main
  diagonal (x, x + 1): a ray one ulp below 45 degrees from (1.5, 1.5) passes
  next to every lattice corner (k, k) and must never enter one of them."
  [n]
  (apply u/grid (for [y (range n)]
                  (apply str (for [x (range n)]
                               (if (or (= x 0) (= y 0) (= x (dec n)) (= y (dec n)) (= y (inc x)))
                                 "#" "."))))))

(deftest dda-decisions-do-not-drift-near-45-degrees
  ;; the running sums tx + t-delta-x drifted: the old DDA hit (7, 8), a cell
  ;; the ray never enters, 54 cells before the far wall
  (let [g (staircase 64)]
    (each [m exact-methods]
      (let [r (ray g [1.5 1.5] [1.0 0.9999999999999999] m)]
        (is (= [63 62] (:cell r)) (str m))
        (is (agrees-with-exact? g [1.5 1.5] [1.0 0.9999999999999999] m) (str m))))))

(deftest exact-corner-ties-keep-the-conventions
  (testing "dda steps y first at an exact corner: from (1, 1) at 45 degrees it
            enters (1, 2) before (2, 2), and (2, 3), a wall, before (3, 3)"
    (let [g (u/grid "#####" "#...#" "#...#" "#.#.#" "#####")]
      (is (= [2 3] (:cell (ray g [1 1] [1 1] :dda))))
      (is (= [2 3] (:cell (exact/cast-exact g [1 1] [1 1] {:corner :y-first}))))
      (testing "subcell-fixed crosses the corner diagonally, as the reference"
        (is (= [4 4] (:cell (ray g [1 1] [1 1] :subcell-fixed))))
        (is (= [4 4] (:cell (exact/cast-exact g [1 1] [1 1]))))))))

(deftest subcell-fixed-repairs-the-pinned-failures
  (testing "a vertical ray on a vertical grid line: no unit step, no overshoot"
    (let [r (ray u/box [2 1.5] [0 1] :subcell-fixed)]
      (is (= 2.5 (:length r)))
      (is (= [2 4] (:cell r)))))
  (testing "a horizontal ray along the map's top edge walks the top row (and
            leaves the map at x = 6), one along y = 1 walks row 1"
    (let [r (ray u/open-field [0.5 0] [1 0] :subcell-fixed)]
      (is (not (:hit? r)))
      (is (= 5.5 (:length r))))
    (is (= [3 1] (:cell (ray u/open-field [0.5 1] [1 0] :subcell-fixed)))))
  (testing "the parent cell of o = 1e-17 moving left is column 0, not -1"
    (is (= (:cell (exact/cast-exact u/open-field [1e-17 1.5] [-1 1e-3]))
           (:cell (ray u/open-field [1e-17 1.5] [-1 1e-3] :subcell-fixed)))))
  (testing "each repair alone is selectable for the lab"
    (each [rep (keys cast/repairs)]
      (is (:hit? (ray u/box [2.5 2.5] [1 0.3] :subcell :repairs #{rep})) (str rep)))))

;; --- the step recorder ---------------------------------------------------------

(def ^:private recorder
  "The one step recorder of `traced`, reused from ray to ray as the page
  reuses its own (a fresh 32768-step buffer per ray is megabytes of
  allocation and collection per case)."
  (delay (cast/step-buffer 32768)))

(defn- traced
  "Casts one ray with `cast-traced!` and with `cast-into!`: [traced-result
  plain-result steps], the steps read from the recorder."
  [g [ox oy] [dx dy] method step]
  (let [b (cast/ray-buffer 1) b2 (cast/ray-buffer 1) rec @recorder]
    (each [^js x [b b2]] (aset (.-dir-x x) 0 dx) (aset (.-dir-y x) 0 dy))
    (cast/cast-traced! b 0 g ox oy method step js/Infinity rec)
    (cast/cast-into! b2 0 g ox oy method step js/Infinity)
    [(cast/read-ray b 0) (cast/read-ray b2 0)
     (mapv #(cast/read-step rec method %) (range 1 (inc (min 32768 (cast/step-count rec)))))
     (cast/step-count rec)]))

(def ^:private trace-cases
  "Rays for the recorder: a few named ones and 12 of every stability family
  but the 1200-cell corridor (3 of those)."
  (concat [{:grid u/box :origin [2.5 2.5] :dir [1 0]}
           {:grid u/box :origin [2.5 2.5] :dir [1 1]}
           {:grid u/box :origin [2 2.5] :dir [-1 0.3]}
           {:grid u/box :origin [0.5 0.5] :dir [1 0]}          ; starts in a wall
           {:grid u/open-field :origin [1.5 1.5] :dir [-1 -0.2]}  ; leaves the map
           {:grid u/box :origin [7 7] :dir [1 0]}]              ; starts off the map
          (mapcat (fn [{:keys [name cases]}] (take (if (= name "long") 3 12) cases))
                  (fam/families 12))))

(deftest recorded-steps-are-the-walk
  (each [method all-methods
          {:keys [grid origin dir]} trace-cases
          ;; the rational reference walks these: nothing to record
          :when (not (and (:exact-fallback? (registry/method method)) (cast/exact-fallback? dir)))
          :let [step (if (= method :march) 0.2 0.01)
                [r plain steps n] (traced grid origin dir method step)
                last-step (peek steps)]]
    (testing (str (name method) " " (pr-str origin) " " (pr-str dir))
      (is (= plain r) "the traced walk returns what the renderer's walk returns")
      (is (= (:steps r) n (count steps)) "one recorded step per step")
      (when last-step
        (if (and (:hit? r) (grid/door-code? (:tile r)) (not= method :march))
          ;; a leaf lies inside its cell: the walk's last step enters the door cell
          (is (= (:cell r) ((:after-cell (registry/method method)) last-step)) "the last step enters the door cell")
          (is (= (if (:hit? r) (:point r) (:new-point last-step)) (:new-point last-step))
              "the last step ends exactly at the result's point"))
        (when (and (:hit? r) (not= method :march))
          (is (= (:cell r) ((:after-cell (registry/method method)) last-step))
              "and in its cell"))
        (when (= method :march)
          (is (= (:cell last-step) (or (:cell r) (:cell last-step))))))
      (when (#{:subcell :subcell-fixed} method)
        (each [[a b] (partition 2 1 steps)]
          (is (= (:new-point a) (:point b)) "each step starts where the last one ended"))))))

(deftest subcell-steps-satisfy-the-articles-relations
  (each [method [:subcell :subcell-fixed]
          {:keys [grid origin dir]} trace-cases
          :let [[_ _ steps] (traced grid origin dir method 0.01)
                [ux uy] (cast/unit dir)
                ray-name (str (name method) " " (pr-str origin) " " (pr-str dir))]
          {:keys [point sub side new-point ray-angle diagonal-angle cross] :as s} steps
          :let [[px py] point [sw sh] sub [nx ny] new-point]]
    ;; the context names the ray and the step (a failure's report gives the
    ;; values compared): no message printed per passing assertion
    (testing (str ray-name " step " (:k s))
      (let [[cx cy] (:parent s)
            far-x (if (< ux 0) cx (inc cx))
            far-y (if (< uy 0) cy (inc cy))
            near? #(delta= %1 %2 1e-9)]
        (testing "the sub cell has the point as a vertex and reaches the parent's far sides"
          (is (near? (+ px sw) far-x))
          (is (near? (+ py sh) far-y)))
        (testing "the new point lies on the side chosen (exactly, once repaired)"
          (let [on? (if (= method :subcell-fixed) = near?)]
            (case side
              :x (is (on? far-x nx))
              :y (is (on? far-y ny))
              :corner (is (and (on? far-x nx) (on? far-y ny)))
              :unit-step (is (delta= 1 (:scale s) 1e-9) "the seed's fallback steps by 1")))))
      (testing "the side chosen is the one the test picks"
        (if (= method :subcell)
          ;; the article: at or below the diagonal's angle -> the vertical side
          (cond
            (and (<= ray-angle diagonal-angle) (not (zero? ux))) (is (= :x side))
            (and (> ray-angle diagonal-angle) (not (zero? uy))) (is (= :y side))
            :else (is (= :unit-step side)))
          ;; repaired: |w| |dy| < |h| |dx| -> the vertical side first
          (let [[a c] cross]
            (cond (< a (* c (- 1 1e-12))) (is (= :x side) (pr-str s))
                  (> a (* c (+ 1 1e-12))) (is (= :y side) (pr-str s))
                  :else (is (#{:x :y :corner} side)))))))))

(deftest the-recorder-counts-steps-beyond-its-capacity
  (let [b (cast/ray-buffer 1) rec (cast/step-buffer 4)
        g (u/grid "##########" "#........#" "##########")]
    (aset (.-dir-x b) 0 1) (aset (.-dir-y b) 0 0)
    (cast/cast-traced! b 0 g 1.5 1.5 :march 0.5 js/Infinity rec)
    (is (= 15 (cast/step-count rec) (:steps (cast/read-ray b 0))) "edge case: 15 samples, 4 stored")
    (is (= [3.5 1.5] (:new-point (cast/read-step rec :march 4))))
    (testing "a second ray resets the count"
      (cast/cast-traced! b 0 g 8.5 1.5 :march 0.5 js/Infinity rec)
      (is (= 1 (cast/step-count rec))))))

(deftest march-work-is-bounded-up-front
  (testing "a 1e-6 step on a 4096x4096 map is refused, naming the budget
            (64 rays took about 48 s each and the Int32 step counter overflowed)"
    (let [big {:width 4096 :height 4096}
          msg (try (cast/check-march-work 64 big 1e-6 js/Infinity) nil
                   (catch :default e (ex-message e)))]
      (is (some? msg))
      (is (re-find #"exceed the budget of 200000000 samples" msg))
      (is (re-find #"use a step of at least" msg))
      (is (< (count msg) 200) "one short line")))
  (testing "cast-ray refuses a single ray over the budget, allows one under it"
    (let [g (apply u/grid (repeat 150 (apply str (repeat 150 "."))))]
      (is (thrown-with-msg? js/Error #"budget" (cast/cast-ray g [0.5 0.5] [1 1] {:method :march :step 1e-6})))
      (is (cast/cast-ray u/box [2.5 2.5] [1 0] {:method :march :step 1e-6}))))
  (testing "no ray's step count can overflow the Int32 slot"
    (is (<= (cast/march-samples 4096 4096 1e-6 js/Infinity) 2147483647)))
  (testing "the step floor keeps n rays within the budget"
    (let [g {:width 4096 :height 4096}]
      (each [n [1 64 640 4096]]
        (let [s (cast/march-step-floor n g js/Infinity cast/march-budget)]
          (is (<= (* n (cast/march-samples 4096 4096 s js/Infinity)) cast/march-budget) (str n))
          (is (nil? (cast/check-march-work n g s js/Infinity)) (str n)))))))
