(ns raycaster.world-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.player :as player]
            [raycaster.state :as state]
            [raycaster.test-util :as u :refer [delta= each]]
            [raycaster.world :as world]))

(def two-rooms
  "Two rooms joined by a `|` door in cell (3, 2): its leaf is x = 3.5,
  y in [2, 3]; its jambs (3, 1) and (3, 3) are walls."
  (u/grid "#######"
          "#..#..#"
          "#..|..#"
          "#..#..#"
          "#######"))

(def tick-s
  "A time step that adds up exactly: 8 make the opening's second, 32 the
  close delay's four."
  0.125)

(defn- ticks
  "`w` after `n` ticks of `tick-s` with the player at `pos`."
  [w n pos]
  (reduce (fn [w _] (world/tick w tick-s pos)) w (range n)))

(defn- door0 [w] (nth (:doors w) 0))

(def west [2.5 2.5])
(def east [4.5 2.5])

(deftest a-fresh-world-is-closed-and-still
  (let [w (world/fresh two-rooms)]
    (is (= [{:f 0 :phase :closed :wait 0}] (:doors w)))
    (is (empty? (:active w)))
    (is (identical? two-rooms (world/cast-grid w two-rooms)) "every door closed: the grid itself")
    (is (identical? w (world/tick w tick-s west)) "nothing moves: the same world, nothing made")
    (is (identical? w (world/align w two-rooms)))
    (is (identical? two-rooms (world/cast-grid nil two-rooms)))
    (is (identical? u/room (world/cast-grid w u/room)) "a world of another grid is not used")))

(deftest facing-and-reach
  (testing "the centre ray enters the door cell first, the leaf within reach"
    (is (= 0 (world/facing-door two-rooms west 0)) "axis-aligned, 1 unit from the leaf")
    (is (= 0 (world/facing-door two-rooms east 180)) "from the other side")
    (is (= 0 (world/facing-door two-rooms west 30)) "slanted: enters the door cell at y = 2.79")
    (is (= 0 (world/facing-door two-rooms [2.5 2.999] 0)) "edge: along the door cell's south side, inside it"))
  (testing "not facing it"
    (is (nil? (world/facing-door two-rooms west 180)) "turned away: a wall")
    (is (nil? (world/facing-door two-rooms [2.5 1.9] 0)) "the jamb is hit first")
    (is (nil? (world/facing-door two-rooms [2.5 1.5] 90)) "looking along the wall, south"))
  (testing "out of reach"
    (is (delta= 2.3 (world/leaf-distance grid/door-x-code 3 2 [1.2 2.5])))
    (is (nil? (world/facing-door two-rooms [1.2 2.5] 0)) "2.3 units from the leaf")
    (is (= 0 (world/facing-door two-rooms [2.0 2.5] 0)) "edge: exactly 1.5 units is within reach"))
  (testing "standing in the door cell: whatever the angle"
    (each [a [0 90 180 270]]
      (is (= 0 (world/facing-door two-rooms [3.2 2.5] a)) a)))
  (testing "a `-` door: the leaf is y = j + 0.5"
    (let [g (u/grid "#####" "#...#" "##-##" "#...#" "#####")]
      (is (delta= 1 (world/leaf-distance grid/door-y-code 2 2 [2.5 1.5])))
      (is (= 0 (world/facing-door g [2.5 1.5] 90)) "facing south (y grows down)")
      (is (nil? (world/facing-door g [2.5 1.5] 0))))))

(deftest a-door-opens-in-a-second-and-closes-after-four
  (let [w0 (world/use-door (world/fresh two-rooms) west 0)]
    (is (= :opening (:phase (door0 w0))))
    (is (= #{0} (:active w0)))
    (testing "opening: the fraction grows linearly over one second"
      (let [w (ticks w0 4 west)]
        (is (= 0.5 (:f (door0 w))))
        (is (= 0.5 (door/open-fraction (world/cast-grid w two-rooms) 3 2)) "the cast grid carries it")
        (is (= :opening (:phase (door0 w)))))
      (is (= {:f 1 :phase :open :wait 4} (door0 (ticks w0 8 west))) "open after 8 x 0.125 s"))
    (testing "open for four seconds, the cast grid not remade meanwhile"
      (let [w8 (ticks w0 8 west)
            w (ticks w8 31 west)]
        (is (= :open (:phase (door0 w))))
        (is (identical? (:grid w8) (:grid w)) "no fraction changed: the same cast grid")
        (is (= :closing (:phase (door0 (ticks w 1 west)))))))
    (testing "closing takes a second too, then the world is still again"
      (let [w (ticks w0 (+ 8 32 4) west)]
        (is (= :closing (:phase (door0 w))))
        (is (= 0.5 (:f (door0 w)))))
      (let [w (ticks w0 (+ 8 32 8) west)]
        (is (= {:f 0 :phase :closed :wait 0} (door0 w)))
        (is (empty? (:active w)))
        (is (identical? w (world/tick w tick-s west)))))))

(deftest a-door-waits-while-its-cell-is-occupied
  (let [open (ticks (world/use-door (world/fresh two-rooms) west 0) 8 west)]
    (testing "the player in the cell: it stays open however long"
      (let [w (ticks open 200 [3.5 2.5])]
        (is (= :open (:phase (door0 w))))
        (is (= 1 (:f (door0 w)))))
      (testing "edge: a footprint reaching 0.1 into the cell counts"
        (is (world/occupied? two-rooms [2.9 2.5] 3 2))
        (is (not (world/occupied? two-rooms [2.8 2.5] 3 2)) "touching its side does not")
        (is (= :open (:phase (door0 (ticks open 200 [2.9 2.5])))))))
    (testing "it closes once the cell is free"
      (let [w (-> open (ticks 200 [3.5 2.5]) (ticks 1 east))]
        (is (= :closing (:phase (door0 w))))))
    (testing "a closing door opens again when the player steps in"
      (let [w (ticks open (+ 32 4) east)]
        (is (= [:closing 0.5] ((juxt :phase :f) (door0 w))))
        (let [w (ticks w 1 [3.5 2.5])]
          (is (= :opening (:phase (door0 w))))
          (is (= 1 (:f (door0 (ticks w 8 [3.5 2.5]))))))))
    (testing "a thing in a cell occupies it"
      (let [g (u/grid "####" "#.p#" "####")]
        (is (world/occupied? g [10 10] 2 1))
        (is (not (world/occupied? g [10 10] 1 1)))))))

(deftest using-a-door
  (let [w (world/fresh two-rooms)]
    (is (identical? w (world/use-door w west 180)) "facing a wall: nothing")
    (is (identical? w (world/use-door w [1.2 2.5] 0)) "out of reach: nothing")
    (testing "an open door's wait starts again"
      (let [w (-> (world/use-door w west 0) (ticks 8 west) (ticks 20 west))]
        (is (= 1.5 (:wait (door0 w))))
        (is (= 4 (:wait (door0 (world/use-door w west 0)))))))
    (testing "using an opening door changes nothing"
      (let [w (ticks (world/use-door w west 0) 2 west)]
        (is (= (door0 w) (door0 (world/use-door w west 0))))))))

(deftest the-world-follows-the-editor
  (let [w (ticks (world/use-door (world/fresh two-rooms) west 0) 4 west)]
    (testing "an edit elsewhere keeps every door as it was"
      (let [g (grid/with-tile two-rooms 1 1 35)
            w' (world/align w g)]
        (is (= (:doors w) (:doors w')))
        (is (= 0.5 (door/open-fraction (world/cast-grid w' g) 3 2)))))
    (testing "a new door comes closed, the old one keeps its state by cell"
      (let [g (grid/with-tile two-rooms 1 2 grid/door-y-code)
            w' (world/align w g)]
        (is (= [{:f 0 :phase :closed :wait 0} (door0 w)] (:doors w')))
        (is (= #{1} (:active w')))
        (is (= 0.5 (door/open-fraction (world/cast-grid w' g) 3 2)))
        (is (= 0 (door/open-fraction (world/cast-grid w' g) 1 2)))))
    (testing "the door removed: the world is closed and still"
      (let [g (grid/with-tile two-rooms 3 2 grid/empty-code)
            w' (world/align w g)]
        (is (= [] (:doors w')))
        (is (empty? (:active w')))))))

(deftest the-state-opens-a-door-and-walks-through-it
  (let [s (-> (state/initial-state) (state/load-grid "two" (grid/to-text two-rooms) two-rooms)
              (assoc :player {:pos west :angle 0}))]
    (is (= "E / Space / tap: open the door" (state/door-hint (state/tick s {:dt 0}))) "the hint while facing it")
    (testing "without opening it, walking east stops at the leaf"
      (let [s (reduce (fn [s _] (state/tick s {:dt 0.05 :keys #{:forward}})) s (range 40))]
        (is (delta= (- 3.5 player/radius) (first (get-in s [:player :pos])) 0.051))
        (is (= :closed (:phase (door0 (:world s)))))))
    (testing "E opens it (state/press :use) and walking east goes through"
      (let [s (reduce (fn [s _] (state/tick s {:dt 0.05 :keys #{:forward}}))
                      (state/press s :use) (range 40))
            [x] (get-in s [:player :pos])]
        (is (> x 4.5) "in the east room after 2 s")
        (is (= [:open 1] ((juxt :phase :f) (door0 (:world s)))))
        (is (nil? (state/door-hint s)) "no hint: the door is open")))
    (testing "a tap (tick's :use?) opens it too"
      (let [s (state/tick s {:dt 0.05 :use? true})]
        (is (= :opening (:phase (door0 (:world s)))))))
    (testing "loading a map closes the world again"
      (let [s (-> s (state/press :use) (state/tick {:dt 0.5})
                  (state/load-map "two" (grid/to-text two-rooms)))]
        (is (= :closed (:phase (door0 (:world s)))))))))

(defn- walk-through
  "The player's x (`|`) or y (`-`) after standing a unit before the leaf of
  door (cx, cy) of `g` on the side `sign` (-1 west/north, 1 east/south),
  facing it, pressing E and walking forward 2 s; nil when that side's cell
  is not free."
  [g t cx cy sign]
  (let [x? (== t grid/door-x-code)
        pos (if x? [(+ cx 0.5 sign) (+ cy 0.5)] [(+ cx 0.5) (+ cy 0.5 sign)])
        angle (if x? (if (neg? sign) 0 180) (if (neg? sign) 90 270))]
    (when-not (player/blocked? g (first pos) (second pos))
      (let [s (-> (state/initial-state) (state/load-grid "halls" "" g)
                  (assoc :player {:pos pos :angle angle}) (state/press :use))
            s (reduce (fn [s _] (state/tick s {:dt 0.05 :keys #{:forward}})) s (range 40))]
        ((if x? first second) (get-in s [:player :pos]))))))

(deftest every-door-of-the-halls-opens-and-lets-the-player-through
  (let [g (grid/parse (maps/text "halls") "halls")
        cells (grid/door-cells g) w (:width g)]
    (is (= 9 (.-length cells)))
    (is (= 24 (grid/thing-count g)))
    (each [c (array-seq cells)
            :let [cx (mod c w) cy (quot c w) t (grid/tile g cx cy)]]
      (let [from-west (walk-through g t cx cy -1)
            from-east (walk-through g t cx cy 1)
            mid (+ (if (== t grid/door-x-code) cx cy) 0.5)]
        (is (or from-west from-east) (str "door " cx "," cy " can be reached"))
        (when from-west (is (> from-west (+ mid 0.5)) (str "door " cx "," cy " from the west/north")))
        (when from-east (is (< from-east (- mid 0.5)) (str "door " cx "," cy " from the east/south")))))))
