(ns raycaster.scale-test
  (:require [cljs.test :refer-macros [deftest is testing]]
            [raycaster.scale :as scale]))

(defn- run
  "The scales the controller goes through over `frames` frames whose time
  is `(cost scale frame-index)` ms, with `opts`; one entry per frame."
  [c0 frames cost opts]
  (loop [c c0, i 0, out []]
    (if (< i frames)
      (let [c' (scale/update-auto c (cost (:scale c) i) opts)]
        (recur c' (inc i) (conj out (:scale c'))))
      out)))

(defn- quadratic
  "A frame time model: `fixed` ms plus `full` ms at 100 %, growing with the pixels."
  [fixed full]
  (fn [s _] (+ fixed (* full (/ (* s s) 10000)))))

(defn- changes [xs] (count (filter true? (map not= xs (rest xs)))))

(deftest clamp-scale-edges
  (testing "rounded down to the step and clamped to 25..100"
    (is (= 25 (scale/clamp-scale 3)))
    (is (= 25 (scale/clamp-scale -10)))
    (is (= 100 (scale/clamp-scale 400)))
    (is (= 60 (scale/clamp-scale 61.9 5)))
    (is (= 65 (scale/clamp-scale 65 5)))
    (is (= 25 (scale/clamp-scale 26 5)))))

(deftest converges-under-the-budget
  (testing "a frame that takes 20 ms at 100 % settles where it fits the 10 ms budget"
    (let [xs (run (scale/controller) 400 (quadratic 0 20) nil)
          s (last xs)
          t ((quadratic 0 20) s 0)]
      (is (< s 100))
      (is (<= t 10) (str "settled at " s " %, " t " ms"))
      (is (>= t 5) (str "settled too low: " s " %, " t " ms"))))
  (testing "with a fixed cost it still lands inside the band"
    (let [cost (quadratic 4 30)
          s (last (run (scale/controller) 600 cost nil))]
      (is (<= 5 (cost s 0) 10) (str s " %")))))

(deftest raises-when-there-is-room
  (let [cost (quadratic 0 6)
        xs (run (scale/controller 25) 600 cost nil)]
    (testing "a cheap frame climbs back to full scale, never past the budget"
      (is (= 100 (last xs)))
      (is (every? #(<= (cost % 0) 10) xs)))
    (testing "raises wait for patience: nothing moves in the first four windows"
      (is (= 25 (nth xs 30)))))
  (testing "a raise aims at the target: 8 ms at 100 % stops at 95 % (7.2 ms)"
    (is (= 95 (last (run (scale/controller 25) 600 (quadratic 0 8) nil))))))

(deftest steady-load-does-not-oscillate
  (testing "noisy frame times around a steady load: after settling, at most one change"
    (let [cost (quadratic 1 22)
          ;; deterministic noise of +-15 %
          noisy (fn [s i] (* (cost s i) (+ 1 (* 0.15 (js/Math.sin (* i 1.7))))))
          xs (run (scale/controller) 2000 noisy nil)
          tail (drop 200 xs)]
      (is (<= (changes tail) 1) (str "changes after settling: " (changes tail)))
      (is (<= (changes xs) 4))))
  (testing "a load exactly at the band's edges moves nothing"
    (is (= #{80} (set (run (scale/controller 80) 400 (constantly 10) nil))))
    (is (= #{80} (set (run (scale/controller 80) 400 (constantly 5) nil))))))

(deftest clamps-at-the-limits
  (testing "a frame too slow even at 25 % stays at 25 %"
    (is (= 25 (last (run (scale/controller) 200 (constantly 100) nil)))))
  (testing "a free frame stays at 100 %"
    (is (= #{100} (set (run (scale/controller) 200 (constantly 0) nil)))))
  (testing "non-finite and negative times are ignored"
    (let [c (scale/controller 50)]
      (is (= c (scale/update-auto c js/NaN)))
      (is (= c (scale/update-auto c js/Infinity)))
      (is (= c (scale/update-auto c -1)))
      (is (= c (scale/update-auto c nil))))))

(deftest settings
  (is (= :auto (scale/parse-setting "auto")))
  (is (= 50 (scale/parse-setting "50")))
  (is (= 25 (scale/parse-setting "25")))
  (is (= 100 (scale/parse-setting "100")))
  (testing "out of range or not a whole number"
    (is (nil? (scale/parse-setting "24")))
    (is (nil? (scale/parse-setting "101")))
    (is (nil? (scale/parse-setting "50.5")))
    (is (nil? (scale/parse-setting "")))
    (is (nil? (scale/parse-setting nil))))
  (is (= "auto" (scale/setting-text :auto)))
  (is (= "75" (scale/setting-text 75)))
  (is (= 40 (scale/current 40 (scale/controller 70))))
  (is (= 70 (scale/current :auto (scale/controller 70)))))
