(ns raycaster.cast-property-test
  "Property tests (test.check): every method against the exact reference on
  random maps and poses. Seeded, so a run is repeatable; the seed is printed
  on failure."
  (:require [cljs.test :refer [deftest is]]
            [clojure.string :as str]
            [clojure.test.check :as tc]
            [clojure.test.check.generators :as gen]
            [clojure.test.check.properties :as prop]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.stability :as st]))

(def seed 20261212)
(def runs 300)

(defn- check [property]
  (let [r (tc/quick-check runs property :seed seed)]
    (is (:pass? r) (pr-str (select-keys r [:seed :fail :shrunk])))))

(def gen-map
  "A random map, 2 to 20 cells a side, with or without border walls."
  (gen/let [w (gen/choose 2 20)
            h (gen/choose 2 20)
            border? gen/boolean
            cells (gen/vector (gen/frequency [[3 (gen/return ".")] [1 (gen/elements ["1" "2" "#"])]])
                              (* w h))]
    (let [rows (for [y (range h)]
                 (apply str (for [x (range w)]
                              (if (and border? (or (= x 0) (= y 0) (= x (dec w)) (= y (dec h))))
                                "#"
                                (nth cells (+ (* y w) x))))))
          ;; keep one empty cell so the map is valid
          rows (update (vec rows) (quot h 2) #(str (subs % 0 (quot w 2)) "." (subs % (inc (quot w 2)))))]
      (grid/parse (str/join "\n" rows) "generated"))))

(def gen-coordinate-offset
  "Where in a cell a coordinate falls: inside, on the low edge, or a tiny bit off it."
  (gen/one-of [(gen/double* {:min 0.001 :max 0.999 :NaN? false})
               (gen/return 0)
               (gen/return 0.5)
               (gen/elements [1e-15 (- 1 1e-15)])]))

(def gen-component
  (gen/one-of [(gen/double* {:min -1 :max 1 :NaN? false :infinite? false})
               (gen/elements [0 fam/neg-zero 1 -1 1e-300 -1e-300 5e-324 1e-17])]))

(def gen-ray
  "A map with an origin in an empty cell (or on its edges) and a non-zero
  direction."
  (gen/let [g gen-map
            i gen/nat
            fx gen-coordinate-offset
            fy gen-coordinate-offset
            d (gen/such-that (fn [[dx dy]] (or (not= 0 dx) (not= 0 dy)))
                             (gen/tuple gen-component gen-component) 100)]
    (let [empties (vec (grid/empty-cells g))
          [cx cy] (nth empties (mod i (count empties)))]
      {:grid g :origin [(+ cx fx) (+ cy fy)] :dir d})))

(deftest dda-matches-the-exact-walk
  (check (prop/for-all [{:keys [grid origin dir]} gen-ray]
           (let [e (exact/cast-exact grid origin dir)
                 g (cast/cast-ray grid origin dir {:method :dda})]
             (or (:corner-tie? e)
                 (and (= (:hit? e) (:hit? g))
                      (= (:cell e) (:cell g))
                      (<= (js/Math.abs (- (:length e) (:length g))) (* 1e-12 (:length e)))))))))

(deftest subcell-matches-on-rays-off-the-grid-lines
  ;; the seed's walk treats a zero component like a negative one, falls back to
  ;; a unit step on a zero-width sub cell, and its asin test cannot tell a
  ;; near-vertical ray from the diagonal of a sub cell 1e-15 wide (see
  ;; raycaster.stability-test), nor tell the side a ray leaves a sliver-thin
  ;; sub cell by near its corner; so it is held exact only for origins at least
  ;; 1e-9 from the grid lines and no zero components
  (check (prop/for-all [{:keys [grid origin dir]} gen-ray]
           (let [e (exact/cast-exact grid origin dir)
                 g (cast/cast-ray grid origin dir {:method :subcell})
                 on-line? (some #(< (js/Math.abs (- % (js/Math.round %))) 1e-9) origin)
                 zero? (some zero? dir)]
             (or on-line? zero? (:corner-tie? e) (st/grazing? origin dir)
                 (and (= (:hit? e) (:hit? g))
                      (= (:cell e) (:cell g))
                      (<= (js/Math.abs (- (:length e) (:length g))) (* 1e-9 (max 1 (:length e))))))))))

(deftest march-is-within-one-step-or-predictably-past-the-wall
  (check (prop/for-all [{:keys [grid origin dir] :as c} gen-ray
                        step (gen/elements [1 0.5 0.25 0.1 0.05])]
           (let [e (exact/cast-exact grid origin dir)
                 g (cast/cast-ray grid origin dir {:method :march :step step})]
             ;; within rounding of a grid line a sample can round onto the line
             ;; and into the cell beside it: pinned in the near-edge family
             (or (:corner-tie? e) (st/grazing? origin dir)
                 (if-not (:hit? e)
                   (not (:hit? g))
                   (let [{:keys [k cell]} (st/march-prediction c step (:length e))]
                     (if (apply grid/solid? grid cell)
                       (and (= cell (:cell g)) (= k (:steps g))
                            (<= (- (:length e) 1e-9) (:length g) (+ (:length e) step 1e-9)))
                       (or (not (:hit? g)) (> (:steps g) k))))))))))

(deftest every-method-terminates-with-finite-results
  ;; every method of the registry: a new method gets this test by registering
  (check (prop/for-all [{:keys [grid origin dir]} gen-ray
                        method (gen/elements registry/ids)]
           (let [g (cast/cast-ray grid origin dir {:method method :step 0.05})
                 w (:width grid) h (:height grid)
                 bound (if-let [f (:max-steps (registry/method method))]
                         (f w h 0.05)
                         (max (cast/subcell-budget w h) (+ 2 (/ (js/Math.hypot w h) 0.05) 2)))]
             (and (js/isFinite (:length g)) (>= (:length g) 0)
                  (<= (:steps g) bound))))))

(deftest parsed-maps-keep-their-shape
  (check (prop/for-all [rows (gen/let [w (gen/choose 1 12) h (gen/choose 1 12)]
                               (gen/vector (gen/fmap #(apply str %)
                                                     (gen/vector (gen/elements ["." "0" "1" "#" "A" "z" "|" "-"]) w))
                                           h))]
           (let [text (str/join "\n" (update rows 0 #(str "." (subs % 1))))
                 g (grid/parse text "p")
                 at (fn [x y] (subs (nth (str/split-lines text) y) x (inc x)))]
             (and (= (count rows) (:height g)) (= (count (first rows)) (:width g))
                  ;; a thing (z) stands in an empty cell; doors are solid to the grid
                  (every? (fn [[x y]] (= (grid/solid? g x y) (not (#{"." "0" "z"} (at x y)))))
                          (for [y (range (:height g)) x (range (:width g))] [x y]))
                  (= (grid/to-text g) (str/replace text "0" ".")))))))

(deftest ragged-rows-are-reported-where-they-are
  (check (prop/for-all [w (gen/choose 2 10) h (gen/choose 2 10) bad gen/nat]
           (let [bad-line (inc (mod bad (dec h)))
                 rows (for [y (range h)] (apply str (repeat (if (= y bad-line) (dec w) w) ".")))
                 msg (try (grid/parse (str/join "\n" rows) "r.txt") nil
                          (catch :default e (ex-message e)))]
             (and msg (str/starts-with? msg (str "r.txt:" (inc bad-line) ":" w ": ragged row")))))))
