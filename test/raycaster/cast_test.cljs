(ns raycaster.cast-test
  "Named cases for every casting method. Property tests against the exact
  reference live in raycaster.cast-property-test."
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.test-util :as u :refer [delta= rel=]]))

(def all-methods [:subcell :dda :march])

(defn- ray [g o d method & {:as opts}]
  (cast/cast-ray g o d (merge {:method method :step 0.001} opts)))

(defn- close?
  "Length agreement: exact walks to 1e-12, the march within one step."
  [method expected actual]
  (if (= method :march)
    (and (>= actual (- expected 1e-9)) (<= actual (+ expected 0.001 1e-9)))
    (rel= expected actual 1e-12)))

(deftest axis-aligned-rays-hit-the-four-walls
  (doseq [m all-methods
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
  (doseq [m all-methods]
    (is (= (:length (ray u/box [2.5 2.5] [0.5 0.25] m))
           (:length (ray u/box [2.5 2.5] [40 20] m))) (str m))))

(deftest zero-negative-zero-and-tiny-components
  (doseq [m all-methods
          d [[0 1] [u/neg-zero 1] [1e-300 1] [-1e-300 1] [5e-324 1]]]
    (let [r (ray u/box [2.5 2.5] d m)]
      (testing (str m " " (pr-str d))
        (is (= [2 4] (:cell r)))
        (is (close? m 1.5 (:length r)))))))

(deftest origins-on-cell-edges-and-corners
  (doseq [m [:subcell :dda]]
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
    (doseq [m [:subcell :dda]]
      (let [r (ray u/box [2 2] [1 1] m)]
        (is (:hit? r) (str m))
        (is (rel= (* 2 js/Math.SQRT2) (:length r) 1e-12) (str m))
        (is (rel= 4 (first (:point r)) 1e-12) (str m))))))

(deftest open-maps-stop-at-the-edge
  (doseq [m all-methods]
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
    (doseq [m all-methods]
      (let [r (ray g [1.5 1.5] [1 0] m :step 0.01)]
        (is (= [(inc n) 1] (:cell r)) (str m))
        (if (= m :march)
          (is (<= 1199.5 (:length r) 1199.52) (str m))
          (is (rel= 1199.5 (:length r) 1e-12) (str m)))))
    (testing "slightly off-axis: the walk still ends on the far wall"
      (let [r (ray g [1.5 1.5] [1 1e-5] :dda)]
        (is (= [(inc n) 1] (:cell r)))))))

(deftest max-distance-turns-hits-into-misses
  (doseq [m all-methods]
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
      (doseq [m all-methods
              d [[1 1e-17] [1e-17 -1] [1 1] [-1 0.999999999999]]]
        (is (not (:hit? (ray g [32.000000000000001 31.999999999999996] d m :step 0.01)))
            (str m " " d))))))
