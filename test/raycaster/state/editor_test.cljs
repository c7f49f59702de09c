(ns raycaster.state.editor-test
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.player :as player]
            [raycaster.state :as state]
            [raycaster.state.editor :as editor]
            [raycaster.test-util :as u :refer [delta= each]]))

(def s0 (state/initial-state))

(def room u/room)

(defn- in-room [x y] (assoc s0 :grid room :map-text (grid/to-text room) :player {:pos [x y] :angle 0}))

(deftest the-editor-toggles-and-paints-cells
  (let [s (editor/toggle-cell (in-room 1.5 1.5) 3 2)]
    (is (grid/solid? (:grid s) 3 2))
    (is (= "#" (grid/tile-char (grid/tile (:grid s) 3 2))) "the palette's default tile")
    (is (:edited? s))
    (is (= 35 (:paint s)) "the drag goes on walling")
    (let [s (-> s (editor/paint-cell 2 2) (editor/paint-cell 3 1) editor/end-paint)]
      (is (= "#####\n#..##\n#.###\n#####" (editor/map-text s)))
      (is (nil? (:paint s)))
      (is (= s (editor/paint-cell s 2 1)) "no drag, no paint")
      (testing "a click on a wall empties it and the drag goes on emptying"
        (let [s (-> s (editor/toggle-cell 3 2) (editor/paint-cell 2 2) editor/end-paint)]
          (is (= "#####\n#..##\n#...#\n#####" (editor/map-text s))))))))

(deftest the-editor-uses-the-chosen-tile
  (let [s (-> (in-room 1.5 1.5) (editor/set-edit-tile "2") (editor/toggle-cell 3 1))]
    (is (= "2" (grid/tile-char (grid/tile (:grid s) 3 1)))))
  (is (= "#" (:edit-tile (editor/set-edit-tile s0 "@"))) "not a palette tile: unchanged"))

(deftest the-players-cells-cannot-be-walled
  (testing "the player's own cell"
    (let [s (in-room 1.5 1.5)]
      (is (= s (editor/toggle-cell s 1 1)))))
  (testing "edge case: a footprint over a cell corner covers four cells"
    (let [s (in-room 2.1 1.9)]
      (is (= #{[1 1] [2 1] [1 2] [2 2]} (set (editor/player-cells s))))
      (each [[x y] [[1 1] [2 1] [1 2] [2 2]]]
        (is (= s (editor/toggle-cell s x y)) (str [x y])))
      (is (not= s (editor/toggle-cell s 3 1)))))
  (testing "a drag that starts elsewhere skips them"
    (let [s (-> (in-room 1.5 1.5) (editor/toggle-cell 2 1) (editor/paint-cell 1 1))]
      (is (not (grid/solid? (:grid s) 1 1)))))
  (testing "off the map nothing happens"
    (let [s (in-room 1.5 1.5)]
      (is (= s (editor/toggle-cell s 9 9))))))

(deftest reset-restores-the-loaded-map
  (let [s (state/load-map s0 "r.txt" "#####\n#@..#\n#...#\n#####")
        edited (-> s (editor/toggle-cell 3 2) editor/end-paint)
        back (editor/reset-map edited)]
    (is (not= (editor/map-text s) (editor/map-text edited)))
    (is (= (editor/map-text s) (editor/map-text back)))
    (is (false? (:edited? back)))
    (is (= [1.5 1.5] (get-in back [:player :pos])) "the player stays where they stand"))
  (testing "a player standing where the restored map has a wall goes to the start"
    (let [s (state/load-map s0 "r.txt" "#####\n#@.##\n#####")
          s (-> s (editor/toggle-cell 3 1) editor/end-paint (assoc :player {:pos [3.5 1.5] :angle 0}))]
      (is (= [1.5 1.5] (get-in (editor/reset-map s) [:player :pos]))))))

(deftest reset-and-share-need-no-work-on-a-big-map
  (let [text "#####\n#@..#\n#...#\n#####\n\n"
        s (state/load-map (state/initial-state) "m.txt" text)
        e (editor/toggle-cell s 3 2)]
    (is (:edited? e))
    (testing "Reset gives back the grid parsed at load (grids are never changed in place)"
      (is (identical? (:grid s) (:grid (editor/reset-map e))))
      (is (= (editor/map-text s) (editor/map-text (editor/reset-map e)))))
    (testing "the text to share (link, Download): the loaded text until edited, then the grid's"
      (is (identical? text (editor/text-to-share s)))
      (is (= (editor/map-text e) (editor/text-to-share e))))))

(deftest a-drag-copies-the-tiles-once
  (let [s (state/load-map s0 "r.txt" "######\n#@...#\n#....#\n######")
        loaded (:tiles (:grid s))
        e1 (editor/toggle-cell s 3 1)
        e2 (editor/paint-cell e1 4 1)
        e3 (editor/paint-cell e2 4 2)]
    (testing "the first edit copies the loaded tiles, the next ones write that copy"
      (is (not (identical? loaded (:tiles (:grid e1)))))
      (is (identical? (:tiles (:grid e1)) (:tiles (:grid e2)) (:tiles (:grid e3)) (:edit-tiles e3))))
    (testing "each edit still gives a new grid value (caches keyed on it see the change)"
      (is (not (identical? (:grid e1) (:grid e2))))
      (is (not (identical? (:grid e2) (:grid e3)))))
    (is (= "######\n#@.###\n#...##\n######" (editor/map-text e3)))
    (testing "the loaded map is never written: Reset gives it back, and the next edit copies again"
      (is (= "######\n#@...#\n#....#\n######" (grid/to-text (:loaded-grid e3))))
      (let [back (editor/reset-map e3)
            again (editor/toggle-cell back 2 2)]
        (is (identical? loaded (:tiles (:grid back))))
        (is (nil? (:edit-tiles back)))
        (is (not (identical? loaded (:tiles (:grid again)))))
        (is (= "######\n#@...#\n#....#\n######" (editor/map-text back)))))
    (testing "a load drops the copy"
      (is (nil? (:edit-tiles (state/load-map e3 "q.txt" "###\n#@#\n###")))))))

(deftest edit-walls-is-an-explicit-mode
  (let [s (state/initial-state)]
    (is (false? (:edit-walls? s)) "off by default: a touch on the minimap walks")
    (is (true? (:edit-walls? (editor/toggle-edit-walls s))))
    (is (false? (:edit-walls? (editor/toggle-edit-walls (editor/toggle-edit-walls s)))))))

(deftest the-editor-places-doors-and-things
  (let [s (in-room 1.5 1.5)]
    (testing "a door and a thing placed where the tile select says"
      (let [s (-> s (editor/set-edit-tile "|") (editor/toggle-cell 2 1) editor/end-paint
                  (editor/set-edit-tile "p") (editor/toggle-cell 3 2) editor/end-paint
                  (editor/set-edit-tile "-") (editor/toggle-cell 3 1) editor/end-paint)]
        (is (= "#####\n#.|-#\n#..p#\n#####" (editor/map-text s)))
        (is (= [(+ 5 2) (+ 5 3)] (array-seq (grid/door-cells (:grid s)))) "the grid's door list follows")
        (is (= 112 (grid/thing-at (:grid s) 3 2)))
        (is (not (grid/solid? (:grid s) 3 2)) "a thing's cell stays empty to the walks")
        (testing "the map text parses back to the same doors and things"
          (let [g (grid/parse (editor/map-text s) "back")]
            (is (= (array-seq (grid/door-cells (:grid s))) (array-seq (grid/door-cells g))))
            (is (= (array-seq (:kinds (:things (:grid s)))) (array-seq (:kinds (:things g)))))))
        ;; the edits below write the editor's copy of the tiles in place: last
        (testing "a drag paints things too"
          (let [s (-> s (editor/set-edit-tile "l") (editor/toggle-cell 2 2) (editor/paint-cell 1 2) editor/end-paint)]
            (is (= "#####\n#.|-#\n#llp#\n#####" (editor/map-text s)))
            (testing "a click on a door or a thing empties it"
              (let [s (-> s (editor/toggle-cell 2 1) editor/end-paint (editor/toggle-cell 3 2) editor/end-paint)]
                (is (= "#####\n#..-#\n#ll.#\n#####" (editor/map-text s)))
                (is (= 2 (grid/thing-count (:grid s))))))))))
    (testing "every tile of the palette is offered with words"
      (is (= "| door, leaf north-south" (editor/tile-text "|")))
      (is (= "p pillar" (editor/tile-text "p")))
      (is (= "# wall" (editor/tile-text "#")))
      (each [ch editor/palette]
        (is (= ch (:edit-tile (editor/set-edit-tile s0 ch))) ch)))))
