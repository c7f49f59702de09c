(ns raycaster.door-test
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [raycaster.door :as door]
            [raycaster.grid :as grid]))

(def ^:private halls (grid/parse "#####\n#.|.#\n#-..#\n#####" "t"))

(deftest open-fractions-are-the-worlds-not-the-grids
  (testing "a parsed grid's doors are closed"
    (is (= 0 (door/open-fraction halls 2 1)))
    (is (= 0 (door/open-fraction halls 1 2))))
  (let [g (door/with-open-fractions halls [0.25 7])]
    (testing "one fraction per door, in door-cell order, clamped to [0, 1]"
      (is (= 0.25 (door/open-fraction g 2 1)))
      (is (= 1 (door/open-fraction g 1 2)))
      (is (= 0 (door/open-fraction g 3 1)) "not a door"))
    (testing "the original grid keeps its closed doors"
      (is (= 0 (door/open-fraction halls 2 1))))
    (testing "an edit that adds a door closes every door; one that moves a thing does not"
      (is (= 0 (door/open-fraction (grid/with-tile g 3 2 (.charCodeAt "|" 0)) 2 1)))
      (is (= 0.25 (door/open-fraction (grid/with-tile g 3 2 (.charCodeAt "a" 0)) 2 1))))))

(deftest the-leaf-slides-along-its-plane
  (is (= 1 (door/leaf-end 0)) "closed: the leaf covers its whole plane")
  (is (= 0.25 (door/leaf-end 0.75)))
  (is (= 0 (door/leaf-end 1)) "open: nothing of the leaf is left in its cell")
  (testing "the texture moves with the leaf: its open edge always shows u = 1"
    (each [f [0 0.3 0.5 1]]
      (is (= 1 (door/leaf-u (door/leaf-end f) f))))))
