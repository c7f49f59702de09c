(ns raycaster.cast.dda-fixed-test
  "The 16.16 fixed-point walk's limits: the largest map it accepts and the
  first it refuses, intercepts that stay within int32 there, origins at
  and beyond the map's edge, and what it does at an exact corner tie."
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.cast :as cast]
            [raycaster.cast.dda-fixed :as fixed]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.test-util :as u :refer [delta= each]]))

(defn- ray [g o d] (cast/cast-ray g o d {:method :dda-fixed}))

(defn- corridor
  "An `n` x 3 corridor, walled all round."
  [n]
  (fam/generated-grid n 3 "corridor" (fn [x y] (if (or (= x 0) (= y 0) (= x (dec n)) (= y 2)) 35 0))))

(deftest the-largest-map-is-16382-cells
  (testing "16382 = (2^31 - 1) / 2^17 - 1, rounded down: two map sides of intercept fit int32"
    (is (= 16382 fixed/max-side))
    (is (<= (* 2 (inc fixed/max-side) fixed/one) 2147483647))
    (is (> (* 2 (+ 2 fixed/max-side) fixed/one) 2147483647)))
  (testing "edge case: a 16382-cell corridor is cast, end to end"
    (let [g (corridor 16382)
          r (ray g [16380.5 1.5] [-1 0])]
      (is (= [0 1] (:cell r)))
      (is (delta= 16379.5 (:length r) 1e-4))))
  (testing "edge case: a steep ray at the far end, the clamped step, stays within int32"
    (let [g (corridor 16382)
          r (ray g [16380.5 1.5] [-1e-9 1])
          d (cast/cast-ray g [16380.5 1.5] [-1e-9 1] {:method :dda})]
      (is (= (:cell d) (:cell r)))
      (is (delta= (:length d) (:length r) 1e-4))))
  (testing "the next size is refused up front, one line naming the method and the limit"
    (let [msg (try (ray (corridor 16383) [2.5 1.5] [1 0]) nil (catch :default e (ex-message e)))]
      (is (re-find #"^method dda-fixed: a 16383x3 map exceeds what 16\.16 fixed point holds \(16382 cells a side\)" msg))
      (is (< (count msg) 160))
      (is (= :method (:option (ex-data (try (cast/check-work 1 {:width 3 :height 20000} {:method :dda-fixed})
                                            (catch :default e e))))))))
  (testing "the page and the CLI parse maps of at most grid/max-size cells: never refused there"
    (is (<= grid/max-size fixed/max-side))))

(deftest origins-at-and-beyond-the-edge
  (testing "edge case: the largest coordinate is the map's side, a ray from it facing inward"
    (is (= [3 1] (:cell (ray u/open-field [6 1.5] [-1 0]))))
    (is (= 2 (:length (ray u/open-field [6 1.5] [-1 0]))))
    (is (= [4 2] (:cell (ray u/box [5 2.5] [-1 0]))) "starting in the border wall: a hit at length 0")
    (is (= 0 (:length (ray u/box [5 2.5] [-1 0])))))
  (testing "beyond it, or below 0, the ray misses at once, as the DDA's"
    (each [o [[5.5 2.5] [-0.5 2.5] [2.5 1e300]]]
      (is (= {:hit? false :length 0 :steps 0} (select-keys (ray u/box o [1 0]) [:hit? :length :steps])) (pr-str o)))))

(deftest the-corner-tie-follows-ids-checks
  ;; walls at (2, 1) and (1, 2) around the corner (2, 2) of cell (1, 1)
  (let [g (u/grid "......"
                  "..#..."
                  ".#...."
                  "......"
                  "......")]
    (testing "moving +y, an intercept exactly on the next line goes horizontal first
              ((yintercept >> 16) >= ytile), then the column's check goes vertical:
              the ray passes the corner diagonally, between the two walls"
      (is (false? (:hit? (ray g [1.5 1.5] [1 1]))) "through (2, 2), (3, 3), (4, 4), off the map")
      (is (= [1 2] (:cell (cast/cast-ray g [1.5 1.5] [1 1] {:method :dda}))) "the DDA steps y first"))
    (testing "moving -y the row check is <=: the vertical line comes first, into (2, 3),
              where the DDA steps y first, into (1, 2)"
      (let [g2 (u/grid "......"
                       "......"
                       ".#...."
                       "..#..."
                       "......")]
        (is (= [2 3] (:cell (ray g2 [1.5 3.5] [1 -1]))))
        (is (= [1 2] (:cell (cast/cast-ray g2 [1.5 3.5] [1 -1] {:method :dda}))))))))

(deftest fixed-point-rounding-is-visible-and-bounded
  (testing "the origin is truncated to 2^-16: 1/3 of a cell is not representable"
    (let [r (ray u/box [(/ 4 3) 2.5] [1 0])]
      (is (not= (- 4 (/ 4 3)) (:length r)))
      (is (delta= (- 4 (/ 4 3)) (:length r) (/ 2 65536)))))
  (testing "a running sum of truncated tangents: the error grows with the cells crossed,
            within length-bound"
    (let [g (corridor 1200)
          o [1.5 1.2] d [1 6e-4]
          e (cast/cast-ray g o d {:method :dda})
          r (ray g o d)]
      (is (= (:cell e) (:cell r)))
      (is (<= (js/Math.abs (- (:length e) (:length r)))
              (fixed/length-bound (:steps r) (:side r) (cast/unit d)))))))
