(ns raycaster.parallel-test
  (:require [cljs.test :refer-macros [deftest is testing]]
            [raycaster.parallel :as parallel]))

(deftest threads-follow-the-cores
  (testing "auto: a worker a core but the main thread's, alone on 2 cores or fewer, capped"
    (is (= 1 (parallel/auto-threads 2)) "two cores: the page draws alone (two workers and the main thread would contend for them)")
    (is (= 2 (parallel/auto-threads 3)) "one core for the main thread")
    (is (= 3 (parallel/auto-threads 4)))
    (is (= parallel/max-threads (parallel/auto-threads 64)))
    (is (= 1 (parallel/auto-threads 1)) "one core: the page draws alone")
    (is (= 1 (parallel/auto-threads nil)) "unknown: alone")
    (is (= 1 (parallel/auto-threads js/NaN))))
  (testing "a count is clamped"
    (is (= 1 (parallel/threads-for 1 8)))
    (is (= 3 (parallel/threads-for 3 2)) "more workers than cores when asked")
    (is (= 1 (parallel/threads-for 0 8)))
    (is (= parallel/max-threads (parallel/threads-for 100 8)))
    (is (= 1 (parallel/threads-for :auto 2)))
    (is (= 3 (parallel/threads-for :auto 4)))))
