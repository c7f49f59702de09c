(ns raycaster.fuzz-test
  "The small fuzz run CI does (npm run fuzz runs big ones): every method
  terminates with finite results and a wall at each hit; dda and
  subcell-fixed agree with the exact reference on every ray."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [raycaster.fuzz :as fuzz]))

(defonce result (delay (fuzz/run 400 20261213)))

(deftest every-method-terminates-finite-on-a-wall
  (each [[label] fuzz/methods
          :let [c (get-in @result [:per-method label])]]
    (testing label
      (is (= 400 (:rays c)))
      (is (zero? (:hangs c)))
      (is (zero? (:non-finite c)))
      (is (zero? (:no-wall c))))))

(deftest exact-methods-agree-with-the-reference
  (each [label ["dda" "subcell-fixed"]
          :let [c (get-in @result [:per-method label])]]
    (testing label
      (is (= 400 (:checked c)))
      (is (zero? (:wrong c)) (pr-str (:examples @result)))
      (is (<= (get-in @result [:max-rel label]) 1e-15)))))
