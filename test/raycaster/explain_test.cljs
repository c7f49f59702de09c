(ns raycaster.explain-test
  "The explain mode's pure half: which ray is explained."
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.explain :as explain]
            [raycaster.state :as state]
            [raycaster.test-util :as u :refer [delta=]]))

(def s0 (assoc (state/initial-state) :grid u/box :player {:pos [2.5 2.5] :angle 0}))

(defn- aimed [n] (camera/aim! (cast/ray-buffer n) (state/camera s0) :fan))

(deftest a-column-ray-starts-at-the-player-along-its-column
  (let [rays (aimed 8)
        r (explain/ray-of (state/explain-column s0 0.3 true) rays)]
    (is (= 2 (:column r)) "0.3 of 8 rays: ray 2")
    (is (= [2.5 2.5] (:origin r)))
    (is (= [(aget (.-dir-x rays) 2) (aget (.-dir-y rays) 2)] (:dir r))))
  (testing "edge case: the right edge is the last ray"
    (is (= 7 (:column (explain/ray-of (state/explain-column s0 1 true) (aimed 8)))))))

(deftest a-free-ray-is-marked-on-the-nearest-column-from-the-player
  (let [rays (aimed 9)]
    (is (= 4 (:column (explain/ray-of (state/explain-ray s0 [2.5 2.5] [2 0]) rays))) "straight ahead")
    (is (nil? (:column (explain/ray-of (state/explain-ray s0 [2.5 2.5] [-1 0]) rays))) "behind: no column")
    (is (nil? (:column (explain/ray-of (state/explain-ray s0 [1.5 2.5] [1 0]) rays))) "not from the player")))

(deftest end-point-of-hits-and-misses
  (let [hit (cast/cast-ray u/box [2.5 2.5] [1 0])
        miss (cast/cast-ray u/open-field [0.5 0.5] [-1 0])]
    (is (= [4 2.5] (explain/end-point [2.5 2.5] hit)))
    (let [[x y] (explain/end-point [0.5 0.5] miss)]
      (is (delta= 0 x))
      (is (delta= 0.5 y)))))
