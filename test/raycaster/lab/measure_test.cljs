(ns raycaster.lab.measure-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.cast.registry :as registry]
            [raycaster.lab.measure :as m]
            [raycaster.lab.warmup :as warmup]))

(defn- finite? [x] (and (number? x) (js/isFinite x)))

(def ^:private few-views
  "Two of the bench's fixed views (a built-in map and the random one)."
  (delay [(first @m/views) (peek @m/views)]))

(defn- sliced
  "Runs `task` with deadlines already past (the worst a frame can give):
  `[result calls fractions]`; throws past 100000 calls."
  [task]
  (loop [calls 1 fs []]
    (let [done? ((:advance! task) (- (m/now) 1))
          fs (conj fs ((:fraction task)))]
      (cond done? [((:result task)) calls fs]
            (> calls 100000) (throw (ex-info "task does not finish" {}))
            :else (recur (inc calls) fs)))))

(deftest statistics
  (testing "one value: every statistic is it"
    (is (= {:median 7 :q1 7 :q3 7 :min 7 :max 7 :n 1} (m/stats [7]))))
  (testing "even count: the median between the middle two; quartiles linear between ranks"
    (is (= 2.5 (:median (m/stats [4 1 3 2]))))
    (is (= 2 (:q1 (m/stats [5 4 3 2 1]))))
    (is (= 4 (:q3 (m/stats [5 4 3 2 1]))))))

(deftest variants-cover-the-registry
  (let [vs (m/variants [1 0.1])]
    (is (= (set (map name registry/ids)) (set (map :method vs))) "every registry method")
    (is (= ["march 1" "march 0.1"] (mapv :label (filter #(= "march" (:method %)) vs))) "the march once per step")
    (is (every? #(nil? (:step %)) (remove #(= "march" (:method %)) vs)) "no step for the others")
    (is (= (count (set (map :label vs))) (count vs)) "labels unique")))

(def ^:private cost-opts
  ;; a short warm-up (rounds of 1 ms, at most 6): the tests count, they do not time
  {:method "dda" :step 0 :projection :plane :rays 16 :min-ms 1 :samples 3
   :warm (assoc warmup/rule :round-ms 1 :max-rounds 6)})

(deftest cost-run-to-the-end
  (let [r (m/run-to-end! (m/cost-task @few-views cost-opts))]
    (is (= 32 (:rays r)) "rays a view times views")
    (is (pos? (:steps r)))
    (is (= 3 (count (:ms-per-pass r))) "one figure per sample")
    (is (pos? (:reps r)))
    (is (every? finite? (vals (:ns-per-ray r))))
    (is (nil? (:step r)) "no step for the DDA")
    (is (= "plane" (:projection r)))))

(deftest cost-in-slices
  (testing "deadlines already past: every call still progresses, the fraction never goes back, the task ends"
    (let [[r calls fs] (sliced (m/cost-task @few-views cost-opts))
          whole (m/run-to-end! (m/cost-task @few-views cost-opts))]
      (is (> calls 4) "cut into many slices")
      (is (= fs (sort fs)) "fraction monotone")
      (is (= 1 (peek fs)))
      (is (= (:steps whole) (:steps r)) "the same work as run to the end")
      (is (= (:rays whole) (:rays r)))
      (is (= 3 (count (:ms-per-pass r))))
      (is (every? finite? (vals (:ns-per-ray r)))))))

(deftest sliced-work-is-counted
  (testing "every step of a slice casts at most chunk-rays rays; all rays counted"
    (let [t (m/cost-task @few-views (assoc cost-opts :rays 64 :ray-chunk 8 :chunk-rays 24))
          steps (loop [acc [] calls 0]
                  ;; deadlines 20 ms ahead: chunks as big as the cap allows
                  (let [done? ((:advance! t) (+ (m/now) 20))
                        ^js w ((:work t))
                        acc (conj acc (aget w 1))]
                    (if (or done? (> calls 100000)) acc (recur acc (inc calls)))))
          ^js w ((:work t))
          r ((:result t))]
      ;; (how far a chunk grows towards the cap depends on how fast the
      ;; views cast here: only the cap is the task's, the rest the machine's)
      (is (every? #(<= % 24) steps) "a step: at most 3 parts of 8 rays")
      (is (= 0 (mod (aget w 0) 8)) "whole parts")
      (is (>= (aget w 0) (* 128 (+ 1 (:rounds (:warm-up r)) (* 3 (:reps r))))) "the count pass, warm-up rounds and samples"))))

(deftest costs-interleave-their-samples
  (let [opts [cost-opts (assoc cost-opts :method "march" :step 0.25) (assoc cost-opts :method "subcell")]
        t (m/costs-task @few-views opts)
        r (m/run-to-end! t)
        alone (mapv #(m/run-to-end! (m/cost-task @few-views %)) opts)]
    (testing "a result per configuration, in their order, each a whole cost-task result"
      (is (= ["dda" "march" "subcell"] (mapv :method r)))
      (is (= 0.25 (:step (second r))))
      (is (every? #(= 3 (count (:ms-per-pass %))) r) "each its own samples")
      (is (= (mapv :steps alone) (mapv :steps r)) "the same work as each task alone")
      (is (every? #(<= 2 (get-in % [:warm-up :rounds]) 6) r) "each its own warm-up"))
    (testing "every warm-up before any sample, then a sample of each in turn"
      (is (= [0 1 2, 0 1 2, 0 1 2, 0 1 2] ((:turns t)))))
    (testing "sliced with deadlines already past: the same turns, every call progresses"
      (let [t2 (m/costs-task @few-views opts)
            [r2 calls fs] (sliced t2)]
        (is (> calls 12))
        (is (= fs (sort fs)) "fraction monotone")
        (is (= 1 (peek fs)))
        (is (= (mapv :steps r) (mapv :steps r2)))
        (is (= [0 1 2, 0 1 2, 0 1 2, 0 1 2] ((:turns t2))))
        (is (>= (aget ((:work t2)) 0) (reduce + (map #(* (:rays %) (+ 1 (* 3 (:reps %)))) r2)))
            "the rays of every task counted: a count pass and three samples of each at least"))))
  (testing "nothing to time: done at once, no figures"
    (is (= [] (m/run-to-end! (m/costs-task @few-views []))))))

(deftest march-step-is-kept
  (let [r (m/run-to-end! (m/cost-task @few-views (assoc cost-opts :method "march" :step 0.25 :samples 1)))]
    (is (= 0.25 (:step r)))))

(deftest accuracy-of-dda-and-march
  (let [opts {:method "dda" :step 0 :projection :plane :rays 16}
        whole (m/run-to-end! (m/accuracy-task @few-views :test-a opts))]
    (testing "DDA against the exact walk: no wrong cell, tiny length errors"
      (is (= 32 (:rays whole)))
      (is (zero? (:wrong-cell-rays whole)))
      (is (< (:max-error whole) 1e-9)))
    (testing "sliced from scratch (a new scene key: the reference too): the same figures"
      (let [[r calls] (sliced (m/accuracy-task @few-views :test-b opts))]
        (is (> calls 2))
        (is (= whole r))))
    (testing "a coarse march: rays in wrong cells, errors up to a step"
      (let [r (m/run-to-end! (m/accuracy-task @few-views :test-b (assoc opts :method "march" :step 1)))]
        (is (= 1 (:step r)))
        (is (< 0 (:max-error-right-cell r) 1.0001))
        (is (every? finite? (vals (dissoc r :method :projection))))))))

(deftest exact-reference-is-cached
  (let [vs @few-views
        a (m/run-to-end! (m/exact-task vs :test-c :plane 16))
        t (m/exact-task vs :test-c :plane 16)]
    (is ((:done? t)) "the second task finds it done")
    (is (= 1 ((:fraction t))))
    (is (= (:reference a) (:reference ((:result t)))))
    (is (= 2 (count (:reference a))) "one vector per view")
    (is (= 16 (count (first (:reference a)))) "one entry per ray")
    (testing "the exact chunk (32 rays) does not divide the ray count: every ray still there"
      (is (= 40 (count (first (:reference (m/run-to-end! (m/exact-task vs :test-d :plane 40)))))))))
)

(deftest views-in-parts-cast-what-whole-views-cast
  (testing "16 rays in parts of 5 (the last part short): the same steps, the same accuracy figures"
    (let [c (m/run-to-end! (m/cost-task @few-views (assoc cost-opts :ray-chunk 5)))
          whole (m/run-to-end! (m/cost-task @few-views cost-opts))
          [sliced-c] (sliced (m/cost-task @few-views (assoc cost-opts :ray-chunk 5)))
          opts {:method "march" :step 0.25 :projection :plane :rays 16}
          a (m/run-to-end! (m/accuracy-task @few-views :test-a opts))
          [ap] (sliced (m/accuracy-task @few-views :test-a (assoc opts :ray-chunk 5)))]
      (is (= (:steps whole) (:steps c) (:steps sliced-c)))
      (is (= 3 (count (:ms-per-pass sliced-c))))
      (is (= a ap)))))
