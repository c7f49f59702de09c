(ns raycaster.player-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.player :as player]
            [raycaster.things :as things]
            [raycaster.test-util :as u :refer [delta= each]]))

(def two-rooms
  "A `|` door in cell (3, 2): leaf x = 3.5, y in [2, 3 - f]."
  (u/grid "#######"
          "#..#..#"
          "#..|..#"
          "#..#..#"
          "#######"))

(def two-rooms-y
  "The same transposed: a `-` door in cell (2, 3), leaf y = 3.5, x in [2, 3 - f]."
  (u/grid "#####"
          "#...#"
          "#...#"
          "##-##"
          "#...#"
          "#...#"
          "#####"))

(defn- at [g f] (door/with-open-fractions g (constantly f)))

(defn- moved [g [x y] dx dy] (:pos (player/move g {:pos [x y] :angle 0} dx dy)))

(defn- near?
  "True when points or numbers `a` and `b` agree to 1e-9 (the moves' sub-steps
  are not exact in binary)."
  [a b]
  (if (number? a) (delta= a b 1e-9) (every? true? (map #(delta= %1 %2 1e-9) a b))))

(defn- stopped-at?
  "True when `x` is at most `stop` and short of it by less than a sub-step
  of `move` (the collision rejects a whole sub-step, as for walls)."
  [x stop]
  (and (<= x (+ stop 1e-9)) (> x (- stop player/radius 1e-9))))

(deftest a-closed-leaf-blocks
  (testing "walking east into the closed leaf stops at it"
    (let [[x y] (moved two-rooms [2.5 2.5] 2 0)]
      (is (stopped-at? x (- 3.5 player/radius)) x)
      (is (= 2.5 y))))
  (testing "from the east too"
    (is (stopped-at? (- (first (moved two-rooms [4.5 2.5] -2 0))) (- (+ 3.5 player/radius)))))
  (testing "the door cell is not a wall: the player may stand in it, west of the leaf"
    (is (not (player/blocked? two-rooms 3.2 2.5)))
    (is (player/blocked? two-rooms 3.4 2.5) "the footprint across the leaf")
    (is (not (player/blocked? two-rooms (- 3.5 player/radius) 2.5)) "edge: touching the leaf is not overlapping it"))
  (testing "a `-` leaf blocks walking south"
    (is (stopped-at? (second (moved two-rooms-y [2.5 2.5] 0 2)) (- 3.5 player/radius)))))

(deftest an-open-leaf-lets-the-player-through
  (is (near? [5.5 2.5] (moved (at two-rooms 1) [2.5 2.5] 3 0)) "fully open")
  (is (near? [2.5 5.5] (moved (at two-rooms-y 1) [2.5 2.5] 0 3)))
  (testing "closed again, the open fractions come from the grid"
    (is (stopped-at? (first (moved (at two-rooms 0) [2.5 2.5] 3 0)) (- 3.5 player/radius)))))

(deftest a-half-open-leaf-lets-the-player-through-its-open-half-only
  (let [g (at two-rooms 0.5)]
    ;; the leaf covers y in [2, 2.5]; the open half is y in [2.5, 3]
    (testing "through the open half"
      (is (near? [5.5 2.75] (moved g [2.5 2.75] 3 0)))
      (is (near? 5.5 (first (moved g [2.5 (+ 2.5 player/radius)] 3 0))) "edge: the footprint touching the open edge"))
    (testing "not through the leaf's half"
      (is (stopped-at? (first (moved g [2.5 2.3] 3 0)) (- 3.5 player/radius)))
      (is (stopped-at? (first (moved g [2.5 2.69] 3 0)) (- 3.5 player/radius)) "edge: 0.01 over the open edge"))
    (testing "sliding along the leaf: a slanted walk stops in x at the leaf, goes on in y, and passes the open edge"
      (let [[x y] (moved g [2.5 2.45] 2 0.4)]
        (is (< (+ 2.5 player/radius) y (- 3 player/radius -1e-9)) "slid past the open edge, short of the jamb's wall")
        (is (>= x (+ 3.5 player/radius -1e-9)) "past the leaf once the footprint clears its open edge")
        (is (< x 4.5) "but later than an unblocked walk")))
    (testing "sliding along a closed leaf: x stops, y goes on"
      (let [[x y] (moved two-rooms [2.5 2.45] 2 0.4)]
        (is (stopped-at? x (- 3.5 player/radius)))
        (is (< 2.7 y (- 3 player/radius -1e-9)) "until the footprint meets the jamb's wall")))
    (testing "a `-` door half open: x in [2.5, 3] is open"
      (let [g (at two-rooms-y 0.5)]
        (is (near? [2.75 5.5] (moved g [2.75 2.5] 0 3)))
        (is (stopped-at? (second (moved g [2.3 2.5] 0 3)) (- 3.5 player/radius)))))
    (testing "edge: a long move is split, so it cannot jump the leaf"
      (is (stopped-at? (first (moved two-rooms [2.5 2.5] 40 0)) (- 3.5 player/radius))))))

(deftest leaf-geometry-is-the-doors
  (testing "a leaf of length 0 (fully open) blocks nothing, even on its line"
    (is (not (player/leaf-blocks? grid/door-x-code 3 2 1 3.5 2.0))))
  (testing "the leaf at f covers [0, 1 - f] along its plane"
    (each [f [0 0.25 0.5 0.75 0.9]]
      (let [end (door/leaf-end f)]
        (is (player/leaf-blocks? grid/door-x-code 3 2 f 3.5 (+ 2 end (- player/radius) -0.01)) f)
        (is (not (player/leaf-blocks? grid/door-x-code 3 2 f 3.5 (+ 2 end player/radius 0.01))) f)
        (is (player/leaf-blocks? grid/door-y-code 3 2 f (+ 3 end (- player/radius) -0.01) 2.5) f)
        (is (not (player/leaf-blocks? grid/door-y-code 3 2 f (+ 3 end player/radius 0.01) 2.5)) f)))))

(deftest blocking-things
  (is (every? things/blocks? (map #(.charCodeAt % 0) ["p" "b"])))
  (is (not-any? things/blocks? (map #(.charCodeAt % 0) ["l" "t"])))
  (testing "another letter blocks as the kind it draws as (raycaster.things/kind-of)"
    (is (things/blocks? (.charCodeAt "a" 0)) "a, 97: a barrel")
    (is (not (things/blocks? (.charCodeAt "c" 0))) "c, 99: a plant"))
  (each [[letter blocks?] [["p" true] ["b" true] ["l" false] ["t" false]]]
    (let [g (u/grid "#######" "#.....#" (str "#.." letter "..#") "#.....#" "#######")
          [x y] (moved g [1.5 2.5] 3 0)]
      (if blocks?
        (do (is (stopped-at? x (- 3.5 player/thing-radius player/radius)) letter)
            (testing "sliding along it: a slanted walk is held in x, goes on in y"
              (let [[x y] (moved g [1.5 2.5] 3 -0.5)]
                (is (near? 2 y) letter)
                (is (< x 4.5) letter))))
        (is (near? 4.5 x) letter))
      (is (= 2.5 y) letter)))
  (testing "a thing blocks a square around its cell's centre, not its whole cell"
    (let [g (u/grid "#####" "#.p.#" "#####")]
      (is (player/blocked? g 2.5 1.5))
      (is (not (player/blocked? g (- 2.5 player/thing-radius player/radius) 1.5)) "edge: touching")
      (is (player/blocked? g (- 2.5 player/thing-radius player/radius -0.001) 1.5)))))
