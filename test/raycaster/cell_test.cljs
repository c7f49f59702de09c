(ns raycaster.cell-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.cell :as cell]
            [raycaster.test-util :as u :refer [delta=]]))

(deftest parent-coord-faces-the-direction
  (testing "inside a cell the parent is the cell, whatever the direction"
    (is (= 2 (cell/parent-coord 2.5 1)))
    (is (= 2 (cell/parent-coord 2.5 -1)))
    (is (= 2 (cell/parent-coord 2.5 0))))
  (testing "on an edge the point belongs to the cell it faces"
    (is (= 2 (cell/parent-coord 2 1)))
    (is (= 1 (cell/parent-coord 2 -1))))
  (testing "zero and negative-zero components count as not positive (the seed's rule)"
    (is (= 1 (cell/parent-coord 2 0)))
    (is (= 1 (cell/parent-coord 2 u/neg-zero)))))

(deftest sub-extent-is-signed
  (is (delta= 0.75 (cell/sub-extent 2 2.25 1)))
  (is (delta= -0.25 (cell/sub-extent 2 2.25 -1)))
  (testing "from an edge the sub cell is the whole parent"
    (is (= 1 (cell/sub-extent 2 2 1)))
    (is (= -1 (cell/sub-extent 1 2 -1)))))

(deftest diagonal-test-picks-the-side
  (testing "shallow rays reach the vertical side, steep ones the horizontal"
    (is (cell/below-diagonal? 1 1 0.3))
    (is (not (cell/below-diagonal? 1 1 0.9)))
    (is (cell/below-diagonal? -0.5 -1 -0.8) "mirrored quadrant, same test on absolute angles")
    (is (not (cell/below-diagonal? 1 0.2 0.5)) "a flat sub cell has a low diagonal")))

(deftest traverse-cell-follows-the-article
  (let [trav (fn [o d] (let [p (cell/parent-cell o d)]
                         (cell/traverse-cell (cell/sub-cell p o d) d)))]
    (testing "axis-aligned rays from a cell centre"
      (is (= [3 2.5] (trav [2.5 2.5] [1 0])))
      (is (= [2 2.5] (trav [2.5 2.5] [-1 0])))
      (is (= [2.5 3] (trav [2.5 2.5] [0 1])))
      (is (= [2.5 2] (trav [2.5 2.5] [0 -1]))))
    (testing "a 3-4-5 ray from a corner leaves by the horizontal side"
      (let [[x y] (trav [0 0] [0.6 0.8])]
        (is (delta= 0.75 x))
        (is (delta= 1 y))))
    (testing "a shallow ray from a corner leaves by the vertical side"
      (let [[x y] (trav [0 0] [0.8 0.6])]
        (is (delta= 1 x))
        (is (delta= 0.75 y))))
    (testing "known seed behaviour: a vertical ray on a vertical grid line has a
              zero-width sub cell and falls back to a step of length 1"
      (is (= [2 3.5] (trav [2 2.5] [0 1]))))))

(deftest map-shaped-pieces
  (is (= {:x 2 :y 1 :w 1 :h 1} (cell/parent-cell [2.5 2] [1 -1])))
  (is (= {:x 2.5 :y 2 :w 0.5 :h -1} (cell/sub-cell {:x 2 :y 1 :w 1 :h 1} [2.5 2] [1 -1]))))
