(ns raycaster.lab.warmup-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.lab.measure :as m]
            [raycaster.lab.warmup :as w]))

(defn- fake
  "A fake clock and a function of one unit of work that moves it on by the
  next of `durations` (ms; the last one repeats): `[f clock calls]`, calls
  an atom counting f's calls."
  [durations]
  (let [t (atom 0) calls (atom 0) ds (vec durations)]
    [(fn [] (swap! t + (nth ds (min @calls (dec (count ds))))) (swap! calls inc))
     (fn [] @t)
     calls]))

(def ^:private r (assoc w/rule :round-ms 4 :tolerance 0.1 :min-rounds 2 :max-rounds 40))

(deftest agreement-is-relative-to-the-smaller
  (is (w/agree? 10 11 0.1))
  (is (w/agree? 11 10 0.1) "symmetric")
  (is (not (w/agree? 10 11.5 0.1)))
  (is (w/agree? 5 5 0)))

(deftest cold-rounds-then-settled
  (testing "a call takes 30, 20, then 5 ms: the 5 ms rounds settle the warm-up at the second of them"
    (let [[f clock calls] (fake [30 20 5])
          res (w/warm-up! f clock r)]
      (is (:settled res))
      (is (= 4 (:rounds res)) "30 | 20 | 5 | 5")
      (is (= [30 20 5 5] (:per-unit res)) "ms per call of each round")
      (is (= 4 @calls) "a round of one call each (every call lasts round-ms)")
      (is (= 60 (:ms res)))))
  (testing "calls under round-ms: a round groups them; ms per call, not per round"
    (let [[f clock calls] (fake [9 3 1])
          res (w/warm-up! f clock r)]
      ;; rounds: [9] [3 1] (4 ms, 2 calls) [1 1 1 1] [1 1 1 1]
      (is (= [9 2 1 1] (:per-unit res)))
      (is (= 11 @calls))
      (is (:settled res))))
  (testing "settled from the start: min-rounds rounds"
    (let [[f clock] (fake [5])]
      (is (= 2 (:rounds (w/warm-up! f clock r))))
      (is (= 3 (:rounds (w/warm-up! f clock (assoc r :min-rounds 3))))))))

(deftest the-bound-on-rounds-holds
  (testing "times that never settle (10, 20, 10, 20 ...): max-rounds rounds, not settled"
    (let [[f clock calls] (fake (take 1000 (cycle [10 20])))
          res (w/warm-up! f clock (assoc r :max-rounds 7))]
      (is (= 7 (:rounds res)))
      (is (false? (:settled res)))
      (is (= 7 @calls))))
  (testing "a clock that never moves: each round ends after a bounded number of calls"
    (let [calls (atom 0)
          res (w/warm-up! #(swap! calls inc) (constantly 0) (assoc r :max-rounds 2))]
      (is (= 2 (:rounds res)))
      (is (= 2000000 @calls)))))

(deftest a-cold-sample-is-dropped
  (testing "calibrate warms up first: no sample holds a cold call, reps sized by the settled time"
    (let [[f clock calls] (fake [40 25 2])
          {:keys [reps warm-up]} (m/calibrate f 10 clock)
          warm-calls @calls
          samples (vec (repeatedly 3 #(m/sample f reps clock)))]
      (is (= 4 (:rounds warm-up)) "40 | 25 | 2 2 | 2 2")
      (is (= [40 25 2 2] (:per-unit-ms warm-up)))
      (is (true? (:settled warm-up)))
      (is (= 6 warm-calls))
      (is (= 6 reps) "1.1 x 10 ms at 2 ms a call")
      (is (= [2 2 2] samples) "the 40 and 25 ms calls are in no sample"))))

(deftest the-cost-task-reports-its-warm-up
  (let [vs [(first @m/views) (peek @m/views)]
        res (m/run-to-end! (m/cost-task vs {:method "dda" :step 0 :projection :plane :rays 16
                                            :min-ms 1 :samples 3 :warm (assoc r :max-rounds 6)}))
        wu (:warm-up res)]
    (is (<= 2 (:rounds wu) 6) "between min-rounds and max-rounds")
    (is (= (:rounds wu) (count (:ns-per-ray wu)) (count (:per-unit-ms wu))) "a figure per round")
    (is (boolean? (:settled wu)))
    (is (= 3 (count (:ms-per-pass res))) "the samples are the timed ones only")
    (is (<= 0 (:spread res)))
    (is (= (m/relative-spread (:ns-per-ray res)) (:spread res)))))
