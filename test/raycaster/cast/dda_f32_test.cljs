(ns raycaster.cast.dda-f32-test
  "The float32 DDA's limits: the largest map it accepts, how its spacing
  grows with the coordinate, components that flush to zero, and what it
  does at a corner tie."
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.cast :as cast]
            [raycaster.cast.dda-f32 :as f32]
            [raycaster.families :as fam]
            [raycaster.test-util :as u :refer [delta=]]))

(defn- ray [g o d] (cast/cast-ray g o d {:method :dda-f32}))

(deftest the-largest-map-is-2-24-cells
  (testing "2^24 is the last integer float32 holds with all below it"
    (is (= 16777216 f32/max-side))
    (is (= 16777216 (js/Math.fround 16777216)))
    (is (= 16777216 (js/Math.fround 16777217)) "2^24 + 1 is not a float32"))
  (testing "edge case: a 2^24-cell map passes the check, the next is refused in one line"
    (is (nil? (cast/check-work 1 {:width f32/max-side :height 3} {:method :dda-f32})))
    (let [msg (try (cast/check-work 1 {:width (inc f32/max-side) :height 3} {:method :dda-f32}) nil
                   (catch :default e (ex-message e)))]
      (is (re-find #"^method dda-f32: a 16777217x3 map exceeds what float32 indexes exactly" msg)))))

(deftest the-spacing-grows-with-the-coordinate
  (let [n 70000
        g (fam/generated-grid n 3 "corridor" (fn [x y] (if (or (= x 0) (= y 0) (= x (dec n)) (= y 2)) 35 0)))]
    (testing "edge case: near 65,536 float32 is 2^-7 apart: an origin 0.3 into a cell moves by up to 2^-8"
      (let [o [65536.3 1.5]
            r (ray g o [-1 0])
            d (cast/cast-ray g o [-1 0] {:method :dda})]
        (is (= [0 1] (:cell r)))
        (is (not= (:length d) (:length r)))
        (is (<= (js/Math.abs (- (:length d) (:length r))) (/ 1 256)))
        (is (<= (js/Math.abs (- (:length d) (:length r))) (f32/length-bound o (:length d))))))
    (testing "near the origin the same ray is exact to float32's 2^-24"
      (let [r (ray g [3.25 1.5] [-1 0])]
        (is (= 2.25 (:length r)))))))

(deftest a-tiny-component-flushes-to-zero
  (testing "edge case: 1e-50 against 1 is below float32's range: the ray walks axis-aligned"
    (is (= (:cell (ray u/box [2.5 2.5] [0 1])) (:cell (ray u/box [2.5 2.5] [1e-50 1]))))
    (is (= 1.5 (:length (ray u/box [2.5 2.5] [1e-50 1]))))))

(deftest the-corner-tie-steps-y-first
  (testing "equal float32 parameters: t-x < t-y is false, so y first, as the DDA"
    (let [g (u/grid "......"
                    "..#..."
                    ".#...."
                    "......")]
      (is (= [1 2] (:cell (ray g [1.5 1.5] [1 1]))))
      (is (= [1 2] (:cell (cast/cast-ray g [1.5 1.5] [1 1] {:method :dda})))))))
