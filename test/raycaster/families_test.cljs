(ns raycaster.families-test
  "The family generators: deterministic, and each case a usable ray."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]))

(deftest rng-is-deterministic
  (let [a (fam/rng 7) b (fam/rng 7) c (fam/rng 8)
        xs (repeatedly 5 a)]
    (is (= xs (repeatedly 5 b)))
    (is (not= xs (repeatedly 5 c)))
    (is (every? #(and (>= % 0) (< % 1)) xs))))

(deftest families-are-repeatable-and-well-formed
  (let [f1 (fam/families 12) f2 (fam/families 12)]
    (is (= (mapv :name f1) (mapv :name f2)))
    (each [[a b] (map vector f1 f2)]
      (testing (:name a)
        (is (seq (:doc a)))
        (is (= (mapv (juxt :origin :dir) (:cases a)) (mapv (juxt :origin :dir) (:cases b))))
        (each [{g :grid [ox oy] :origin [dx dy] :dir} (:cases a)]
          (is (and (js/isFinite ox) (js/isFinite oy)))
          (is (<= 0 ox (:width g)))
          (is (<= 0 oy (:height g)))
          (is (not (and (zero? dx) (zero? dy))) "a zero direction"))))))

(deftest family-steps-build-the-same-families-one-at-a-time
  (let [whole (fam/families 120)
        steps (fam/family-steps 120)
        ;; one call at a time, as the page does across frames
        built (reduce (fn [acc step] (fam/add-piece acc (step))) [] steps)]
    (is (< (count whole) (count steps)) "the random family comes in pieces")
    (is (= (mapv :name whole) (mapv :name built)))
    (is (= (mapv #(mapv (juxt :origin :dir) (:cases %)) whole)
           (mapv #(mapv (juxt :origin :dir) (:cases %)) built)))))

(deftest corridor-of-one-cell-edge-case
  (is (= "###\n#.#\n###" (fam/corridor-map 1)))
  (is (= [3 3] ((juxt :width :height) (grid/parse (fam/corridor-map 1))))))
