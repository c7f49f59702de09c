(ns raycaster.lab.run-test
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [raycaster.cast.registry :as registry]
            [raycaster.lab.measure :as measure]
            [raycaster.lab.faces :as faces]
            [raycaster.lab.plan :as plan]
            [raycaster.lab.run :as run]))

(defn- counting-task
  "A task done after `n` calls of :advance!, whatever the deadline."
  [n label]
  (let [k (atom 0)]
    {:advance! (fn [_] (>= (swap! k inc) n))
     :fraction (fn [] (/ @k n))
     :result (fn [] {:label label :calls @k})}))

(defn- fake-stages [ns]
  (vec (for [[i n] (map-indexed vector ns)]
         {:name (str "stage " i) :label (str i) :scene :bench :kind :cost
          :make #(counting-task n (str i))})))

(deftest slices-progress-with-past-deadlines
  (let [r0 (run/start (fake-stages [3 1 2]))]
    (is (= 0 (run/fraction r0)))
    (is (= "stage 0" (run/stage-name r0)))
    (let [rs (take-while some? (iterate #(when-not (run/finished? %) (run/slice % 0)) r0))
          end (last rs)]
      (is (run/finished? end))
      (is (= 6 (dec (count rs))) "one task call a slice when no time is left")
      (is (= (sort (map run/fraction rs)) (map run/fraction rs)) "fraction monotone")
      (is (= 1 (run/fraction end)))
      (is (nil? (run/stage-name end)))
      (is (= [{:label "0" :calls 3} {:label "1" :calls 1} {:label "2" :calls 2}] (map second (:done end)))))))

(deftest no-stages
  (is (run/finished? (run/start [])))
  (is (= 1 (run/fraction (run/start [])))))

(deftest a-small-quick-run
  (let [c (assoc (plan/form-config :quick 16) :min-ms 1 :samples 2 :warm (assoc (:warm (plan/form-config :quick 16)) :round-ms 1 :max-rounds 6)
                 ;; batches of reps frames (their sizing by min-ms: batch-frames, below)
                 :faces {:reps 3 :rounds 3})
        bench-views (vec (take 2 @measure/views))
        cur (plan/current-scene (:grid (peek @measure/views)) {:pos [2.5 2.5] :angle 30 :fov 66})
        stages (plan/stages c bench-views cur "current test")
        end (loop [r (run/start stages) k 0]
              (if (or (run/finished? r) (> k 100000)) r (recur (run/slice r (+ (measure/now) 2)) (inc k))))
        res (plan/result c (:done end) {:date "d"} {:map "random-32"})
        labels (set (map :label (measure/variants (:steps c))))]
    (is (run/finished? end))
    (is (= 16 (:rays c)) "the rays asked for")
    (testing "the run counts its work: rays cast, the most a slice cast past its deadline"
      (is (pos? (:slices end)))
      (is (pos? (:rays end)))
      (is (<= (:max-overrun-rays end) (:max-slice-rays end) (:rays end)))
      (is (<= (:max-overrun-rays end) (max measure/default-chunk-rays (plan/faces-step-rays 1)))))
    (testing "the current view's faces beside dda: a row per column count, faces's answer dda's"
      (let [{:keys [rows reps rounds poses]} (:faces res)]
        (is (= plan/faces-columns (mapv :columns rows)))
        (is (= [3 3 1] [reps rounds poses]))
        (is (= 1 (run/fraction end)) "a finished run is all done")
        (each [{:keys [columns walks walks-max differing-frames dda-ms faces-ms batch-frames]} rows]
          (is (= 0 differing-frames) (str columns " columns"))
          (is (<= 1 walks walks-max columns) (str columns " columns: walks within the columns"))
          ;; a figure per method (its value is the clock's: not asserted)
          (is (every? number? [dda-ms faces-ms]) (str columns " columns"))
          (is (= {:dda 3 :faces 3} batch-frames) (str columns " columns: batches of reps frames")))))
    (testing "a batch lasts min-ms by its warm-up, bounded when the clock cannot see a frame"
      (is (= 3 (faces/batch-frames 3 nil 0)) "no min-ms: reps")
      (is (= 3 (faces/batch-frames 3 5 30)) "a warm-up batch of 30 ms: reps already last 5 ms")
      (is (= 20 (faces/batch-frames 3 5 0.75)) "0.25 ms a frame: 20 frames last 5 ms")
      (is (= 3000 (faces/batch-frames 3 5 0)) "a clock that saw nothing: the bound"))
    (testing "every cost figure says how its warm-up went and how far its samples spread"
      (each [x (concat (:cost res) (get-in res [:current :cost]))]
        (is (<= 2 (get-in x [:warm-up :rounds]) 6) (:label x))
        (is (number? (:spread x)) (:label x))))
    (testing "every registry method on both scenes, cost and accuracy"
      (is (= (set (map name registry/ids)) (set (map :method (:cost res)))))
      (each [k [:cost :accuracy]]
        (is (= labels (set (map :label (k res)))) (str "bench " k))
        (is (= labels (set (map :label (get-in res [:current k])))) (str "current " k))))
    (testing "finite figures"
      (is (every? #(js/isFinite (get-in % [:ns-per-ray :median])) (:cost res)))
      (is (every? #(js/isFinite (:max-error %)) (:accuracy res))))
    (testing "the bench's schema, keys snake_case"
      (let [^js j (plan/->js res)]
        (is (number? (.. j -cost (at 0) -ns_per_ray -median)))
        (is (number? (.. j -accuracy (at 0) -max_error_right_cell)))
        (is (= "plane" (.. j -cost (at 0) -projection)))
        (is (= "random-32" (.. j -current -map)))))))

(deftest form-config-names-bad-forms
  (is (thrown-with-msg? js/Error #"unknown Lab form :medium" (plan/form-config :medium nil)))
  (is (= 640 (:rays (plan/form-config :full nil))))
  (is (= 64 (:rays (plan/form-config :full 64)))))
