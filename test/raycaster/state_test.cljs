(ns raycaster.state-test
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.player :as player]
            [raycaster.state :as state]
            [raycaster.test-util :as u :refer [delta=]]))

(def s0 (state/initial-state))

(deftest updaters-clamp
  (is (= 20 (:fov (state/set-fov s0 5))))
  (is (= 170 (:fov (state/set-fov s0 500))))
  (is (= 90 (:fov (state/set-fov s0 90))))
  (is (= (:fov s0) (:fov (state/set-fov s0 js/NaN))) "NaN leaves the value")
  (is (= 16 (:rays (state/set-rays s0 1))))
  (is (= 300 (:rays (state/set-rays (state/set-max-rays s0 300) 5000))) "never more rays than columns")
  (is (= 100 (:rays (state/set-rays s0 99.6))) "rounded")
  (is (= 120 (:rays (state/set-max-rays (state/set-rays s0 400) 120))) "a narrower view lowers the count")
  (is (= 0.001 (:step (state/set-step s0 0))))
  (is (= :march (:method (state/set-method s0 :march))))
  (is (= :dda (:method (state/set-method s0 :teleport))))
  (is (= :plane (:projection (state/set-projection s0 :plane)))))

(deftest loading-maps
  (let [s (state/load-map s0 "tiny.txt" "###\n#.#\n###")]
    (is (= "tiny.txt" (:map-name s)))
    (is (= [1.5 1.5] (get-in s [:player :pos])))
    (is (nil? (:error s))))
  (let [s (state/load-map s0 "bad.txt" "###\n#.\n###")]
    (is (= "bad.txt:2:3: ragged row: 2 columns, expected 3 like line 1" (:error s)))
    (is (identical? (:grid s0) (:grid s)) "the current map stays")))

(def corridor
  (u/grid "#######"
          "#.....#"
          "#######"))

(defn- at [x y angle]
  (assoc s0 :grid corridor :player {:pos [x y] :angle angle}))

(deftest tick-walks-and-turns
  (let [s (state/tick (at 2.5 1.5 0) {:dt 0.1 :keys #{:forward}})]
    (is (delta= 2.8 (first (get-in s [:player :pos])))))
  (let [s (state/tick (at 2.5 1.5 0) {:dt 0.1 :keys #{:right}})]
    (is (delta= 11 (get-in s [:player :angle]))))
  (testing "a huge time step is clamped"
    (let [s (state/tick (at 2.5 1.5 0) {:dt 1000 :keys #{:forward}})]
      (is (delta= 2.8 (first (get-in s [:player :pos]))))))
  (testing "I/O and K/L change FOV and rays"
    (is (> (:fov (state/tick s0 {:dt 0.1 :keys #{:fov-up}})) (:fov s0)))
    (is (< (:rays (state/tick s0 {:dt 0.1 :keys #{:rays-down}})) (:rays s0))))
  (testing "L held over many short frames still adds rays: fractions accumulate"
    ;; 1/256 s frames keep the sums exact in binary floating point
    (let [s (nth (iterate #(state/tick % {:dt (/ 1 256) :keys #{:rays-up}}) s0) 128)]
      (is (= (+ (:rays s0) 120) (:rays s)) "0.5 s at 240 rays per second"))))

(deftest walls-block-and-the-player-slides
  (testing "walking into the east wall stops short of it"
    (let [s (nth (iterate #(state/tick % {:dt 0.1 :keys #{:forward}}) (at 2.5 1.5 0)) 50)
          [x y] (get-in s [:player :pos])]
      (is (<= x (- 6 player/radius)))
      (is (> x 5.5))
      (is (delta= 1.5 y))))
  (testing "walking diagonally into a wall slides along it"
    (let [s (nth (iterate #(state/tick % {:dt 0.1 :keys #{:forward}}) (at 2.5 1.5 30)) 10)
          [x y] (get-in s [:player :pos])]
      (is (> x 4))
      (is (<= y (- 2 player/radius)))))
  (testing "the player never leaves an open map"
    (let [open (u/grid "..." "..." "...")
          s (nth (iterate #(state/tick % {:dt 0.1 :keys #{:back}})
                          (assoc s0 :grid open :player {:pos [1.5 1.5] :angle 45})) 40)
          [x y] (get-in s [:player :pos])]
      (is (<= player/radius x (- 3 player/radius)))
      (is (<= player/radius y (- 3 player/radius)))
      (is (not (player/blocked? open x y))))))

(deftest a-tiny-march-step-is-raised-on-big-maps-only
  (let [small (state/set-step (state/set-method s0 :march) 0.001)
        big (assoc small :grid (grid/parse (str/join "\n" (repeat 600 (apply str (repeat 600 "."))))
                                           "big")
                   :rays 512)]
    (is (= 0.001 (state/march-step small)) "the built-in map fits the frame budget")
    (is (> (state/march-step big) 0.001) "600x600 at 512 rays does not")
    (is (<= (* 512 (cast/march-samples 600 600 (state/march-step big) js/Infinity))
            cast/page-march-budget))))
