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
  (is (= 120 (state/ray-count (state/set-max-rays (state/set-rays s0 400) 120))) "a narrower view casts fewer")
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
  (testing "time alone changes neither FOV nor rays (those are key presses)"
    (let [s (state/tick s0 {:dt 0.1 :keys #{}})]
      (is (= (:fov s0) (:fov s)))
      (is (= (:rays s0) (:rays s))))))

(deftest the-seed's-keys
  (let [s (state/set-max-rays s0 1024)]
    (testing "I widens the FOV by 1 degree a press, O narrows it"
      (is (= 67 (:fov (state/press s :fov-wider))))
      (is (= 65 (:fov (state/press s :fov-narrower))))
      (is (= 76 (:fov (nth (iterate #(state/press % :fov-wider) s) 10))) "a held key repeats")
      (is (= 170 (:fov (state/press (state/set-fov s 170) :fov-wider))) "clamped at the top")
      (is (= 20 (:fov (state/press (state/set-fov s 20) :fov-narrower))) "and at the bottom"))
    (testing "K doubles the rays, L halves them, 16 .. the column count"
      (is (= 512 (:rays (state/press s :rays-double))))
      (is (= 128 (:rays (state/press s :rays-halve))))
      (is (= 1024 (:rays (nth (iterate #(state/press % :rays-double) s) 5))) "at most the columns")
      (is (= 16 (:rays (nth (iterate #(state/press % :rays-halve) s) 9))) "at least 16")
      (is (= 16 (:rays (state/press (state/set-rays s 20) :rays-halve))) "10 is below 16"))
    (testing "K and L start from the count cast, not a larger one asked for"
      (let [narrow (state/set-max-rays (state/set-rays s 1000) 100)]
        (is (= 100 (state/ray-count narrow)))
        (is (= 50 (state/ray-count (state/press narrow :rays-halve))))))
    (is (= s (state/press s :warp)) "an unknown action changes nothing")))

(deftest settings-survive-a-transient-resize
  (testing "the issue's case: a 26-column view, then a wide one again"
    (let [s (-> s0 (state/set-max-rays 1024) (state/set-rays 512))
          narrow (state/set-max-rays s 26)
          wide (state/set-max-rays narrow 1024)]
      (is (= 26 (state/ray-count narrow)) "cast min(asked, columns)")
      (is (= 512 (:rays narrow)) "the count asked for is kept")
      (is (= 512 (state/ray-count wide)) "widening brings it back")))
  (testing "a view narrower than 16 columns still casts 16"
    (is (= 16 (state/ray-count (state/set-max-rays s0 3))))))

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

(deftest textures-and-floor-switches
  (is (and (:textures? s0) (= :textured (:floor s0))) "textured by default")
  (is (false? (:textures? (state/toggle-textures s0))))
  (is (true? (:textures? (state/set-textures s0 "yes"))) "any truthy value is on")
  (is (= :flat (:floor (state/set-floor s0 :flat))))
  (is (= :textured (:floor (state/set-floor s0 :carpet))) "edge case: an unknown floor mode changes nothing")
  (is (= :textured (:floor (state/toggle-floor (state/toggle-floor s0))))))

(deftest rays-stop-at-the-fog
  (testing "with fog on, the longest ray worth casting is fully fogged even at the view's edge"
    (let [s (assoc s0 :fov 90 :projection :fan)]
      (is (delta= (/ state/fog-distance (js/Math.cos (/ js/Math.PI 4))) (state/max-distance s) 1e-12))
      (is (delta= (/ state/fog-distance (js/Math.cos (/ js/Math.PI 4)))
                  (state/max-distance (assoc s :projection :plane)) 1e-12))
      (is (= state/fog-distance (state/max-distance (assoc s :projection :fisheye)))
          "fisheye: no correction, the length is the drawn distance")))
  (testing "a corrected ray at that length is drawn at the fog distance or further"
    (let [s (assoc s0 :fov 120 :projection :plane)]
      (is (<= state/fog-distance (+ 1e-9 (* (state/max-distance s) (js/Math.cos (/ js/Math.PI 3))))))))
  (is (= js/Infinity (state/max-distance (assoc s0 :fog? false))) "no fog: no limit"))

(deftest scale-and-threads-are-clamped
  (let [s (state/initial-state)]
    (is (= :auto (:scale s)))
    (is (= :auto (:threads s)))
    (is (= 25 (:scale (state/set-scale s 3))))
    (is (= 100 (:scale (state/set-scale s 250))))
    (is (= 67 (:scale (state/set-scale s 66.6))))
    (is (= :auto (:scale (state/set-scale (state/set-scale s 50) :auto))))
    (is (= s (state/set-scale s js/NaN)) "not a number: unchanged")
    (is (= s (state/set-scale s :half)))
    (is (= 1 (:threads (state/set-threads s 0))))
    (is (= 8 (:threads (state/set-threads s 64))))
    (is (= s (state/set-threads s js/Infinity)))))
