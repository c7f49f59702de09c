(ns raycaster.grid-test
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]))

(defn- parse-message [text]
  (try (grid/parse text "m.txt") nil
       (catch :default e (ex-message e))))

(deftest parses-tiles-start-and-size
  (let [g (grid/parse "#####\n#@.1#\n#####\n" "t.txt")]
    (is (= 5 (:width g)))
    (is (= 3 (:height g)))
    (is (= [1 1] (:start g)))
    (is (= [1.5 1.5] (grid/start-position g)))
    (is (grid/solid? g 0 0))
    (is (not (grid/solid? g 1 1)) "the start cell is empty")
    (is (not (grid/solid? g 2 1)))
    (is (= "1" (grid/tile-char (grid/tile g 3 1))))
    (is (nil? (grid/tile g 5 0)) "off the map")
    (is (not (grid/solid? g -1 0)) "off the map is not solid")))

(deftest zero-and-dot-are-empty-and-crlf-is-accepted
  (let [g (grid/parse "101\r\n1.1\r\n111" "t")]
    (is (not (grid/solid? g 1 0)))
    (is (not (grid/solid? g 1 1)))
    (is (= [1.5 0.5] (grid/start-position g)) "first empty cell when there is no @")))

(deftest errors-name-line-and-column
  (testing "ragged row"
    (is (= "m.txt:2:3: ragged row: 2 columns, expected 3 like line 1"
           (parse-message "###\n#.\n###"))))
  (testing "longer row points at the first extra column"
    (is (= "m.txt:2:4: ragged row: 4 columns, expected 3 like line 1"
           (parse-message "###\n#..#\n###"))))
  (testing "control character"
    (is (= "m.txt:2:2: control character U+0009 is not a tile"
           (parse-message "###\n#\t#\n###"))))
  (testing "space"
    (is (= "m.txt:1:2: a space is not a tile (use . for an empty cell)"
           (parse-message "# #\n#.#"))))
  (testing "non-ASCII"
    (is (re-find #"^m.txt:1:1: character U\+00E9 is not a tile" (parse-message "é.#"))))
  (testing "empty map"
    (is (= "m.txt:1:1: the map is empty" (parse-message "")))
    (is (= "m.txt:1:1: the map is empty" (parse-message "\n"))))
  (testing "empty row in the middle"
    (is (= "m.txt:2:1: empty row; every row must have 3 columns like line 1"
           (parse-message "#.#\n\n#.#"))))
  (testing "empty row in the middle, even with blank lines after it"
    (is (= "m.txt:2:1: empty row; every row must have 3 columns like line 1"
           (parse-message "#.#\n\n#.#\n\n\n"))))
  (testing "no empty cell"
    (is (= "m.txt:1:1: the map has no empty cell" (parse-message "##\n##"))))
  (testing "a binary file (a NUL byte, or bytes that are not UTF-8) is not a text map"
    (is (= "m.txt:2:3: not a text map (binary data: a NUL byte)"
           (parse-message "#.#\n#.\u0000\n###")))
    (is (= "m.txt:1:1: not a text map (bytes that are not UTF-8 text)"
           (parse-message "\uFFFD\uFFFDPNG\n#.#"))))
  (testing "two starts"
    (is (= "m.txt:2:3: second start @ (the first is at line 1, column 2)"
           (parse-message "#@#\n#.@\n###")))))

(deftest trailing-blank-lines-are-accepted
  (each [text ["#.#\n#.#\n" "#.#\n#.#\n\n" "#.#\n#.#\n\n\n\n" "#.#\r\n#.#\r\n\r\n"]]
    (let [g (grid/parse text "t")]
      (is (= [3 2] [(:width g) (:height g)]) (pr-str text)))))

(deftest position-problems
  (let [g (grid/parse "###\n#.#\n###" "t")]
    (is (nil? (grid/position-problem g 1.5 1.5)))
    (is (nil? (grid/position-problem g 1 1)) "a cell corner next to walls is a place to stand")
    (is (= "position 0.5,0.5 is inside a wall" (grid/position-problem g 0.5 0.5)))
    (is (re-find #"off the map" (grid/position-problem g 4 1)))
    (is (re-find #"off the map" (grid/position-problem g 3 1.5)) "x = width has no cell")
    (is (= "position 0,1.5 is inside a wall" (grid/position-problem g 0 1.5)))
    (is (re-find #"not a finite" (grid/position-problem g js/NaN 1)))))

(deftest built-in-maps-parse
  (is (<= 3 (count maps/builtin)))
  (each [[name text] maps/builtin]
    (let [g (grid/parse text name)]
      (is (pos? (:width g)) name)
      (is (nil? (apply grid/position-problem g (grid/start-position g))) name)))
  (testing "one built-in map is open: no wall anywhere on its border"
    (is (some (fn [[name text]]
                (let [g (grid/parse text name) w (:width g) h (:height g)]
                  (not-any? (fn [[x y]] (grid/solid? g x y))
                            (concat (for [x (range w)] [x 0]) (for [x (range w)] [x (dec h)])
                                    (for [y (range h)] [0 y]) (for [y (range h)] [(dec w) y])))))
              maps/builtin))))

(deftest a-leading-byte-order-mark-is-skipped
  ;; refused before ("character U+FEFF is not a tile") while a --rays-from
  ;; stream accepted one: now both skip it at the very start
  (let [g (grid/parse "\uFEFF###\n#.#\n###" "bom.txt")]
    (is (= 3 (:width g)))
    (is (grid/solid? g 0 0)))
  (is (thrown-with-msg? js/Error #"bom.txt:2:2: character U\+FEFF is not a tile"
                        (grid/parse "###\n#\uFEFF#\n###" "bom.txt"))))

(deftest to-text-round-trips
  (each [[name text] (conj maps/builtin ["zeros" "101\n1@1\n111"] ["no start" "###\n#.#\n###"])]
    (let [g (grid/parse text name)
          t (grid/to-text g)
          g2 (grid/parse t name)]
      (testing name
        (is (= (vec (:tiles g)) (vec (:tiles g2))))
        (is (= (:start g) (:start g2)))
        (is (= t (grid/to-text g2)) "the text of the text is the same text"))))
  (is (= "1.1\n1@1\n111" (grid/to-text (grid/parse "101\n1@1\n111"))) "0 is written as ."))

(deftest with-tile-returns-a-new-grid
  (let [g (grid/parse "#####\n#@..#\n#####" "t")
        g2 (grid/with-tile g 2 1 (.charCodeAt "3" 0))]
    (is (grid/solid? g2 2 1))
    (is (not (grid/solid? g 2 1)) "the original is unchanged")
    (is (= "#####\n#@3.#\n#####" (grid/to-text g2)))
    (is (= "#####\n#@..#\n#####" (grid/to-text (grid/with-tile g2 2 1 grid/empty-code))))
    (testing "walling the start cell drops the start"
      (let [g3 (grid/with-tile g 1 1 35)]
        (is (nil? (:start g3)))
        (is (= "#####\n##..#\n#####" (grid/to-text g3)))))
    (testing "edge cases: off the map, or a code that is not a wall character"
      (is (identical? g (grid/with-tile g 5 1 35)))
      (is (identical? g (grid/with-tile g -1 0 35)))
      (is (identical? g (grid/with-tile g 2 1 46)) ". is not a wall")
      (is (identical? g (grid/with-tile g 2 1 64)) "@ is not a wall")
      (is (identical? g (grid/with-tile g 2 1 32)) "space is not a tile"))))

(deftest each-wall!-visits-the-walls-of-a-window
  (let [g (grid/parse "####\n#@.#\n#.3#\n####" "t")
        seen (fn [c0 c1 r0 r1] (let [acc (atom [])]
                                 (grid/each-wall! g c0 c1 r0 r1 #(swap! acc conj [%1 %2 (grid/tile-char %3)]))
                                 @acc))]
    (is (= [[2 2 "3"] [3 2 "#"]] (seen 1 4 2 3)) "empty cells skipped")
    (is (= [[3 1 "#"] [2 2 "3"] [3 2 "#"]] (seen 2 4 1 3)) "row by row")
    (is (= [[0 1 "#"] [0 2 "#"]] (seen 0 1 1 3)))
    (testing "edge cases: a window past the map is clamped, an empty one visits nothing"
      (is (= 13 (count (seen -5 99 -5 99))))
      (is (empty? (seen 2 2 0 4))))))

(deftest rows-bytes-are-the-map-text-in-pieces
  (let [g (grid/parse "####\n#@.#\n#.3#\n####" "t")
        text (fn [bs] (.decode (js/TextDecoder.) bs))]
    (is (= "####\n#@.#\n" (text (grid/rows-bytes g 0 2))) "a newline after each row")
    (is (= "#.3#\n####" (text (grid/rows-bytes g 2 9))) "but the map's last; the end clamped")
    (is (= (grid/to-text g) (apply str (map #(text (grid/rows-bytes g % (inc %))) (range 4)))))
    (testing "edge cases: empty and off-map ranges"
      (is (zero? (.-length (grid/rows-bytes g 4 8))))
      (is (zero? (.-length (grid/rows-bytes g 2 2))))
      (is (= "####\n" (text (grid/rows-bytes g -3 1)))))))

(deftest with-tile!-writes-in-place
  (let [g (grid/with-tile (grid/parse "#####\n#@..#\n#####" "t") 3 1 grid/empty-code)
        g2 (grid/with-tile! g 2 1 (.charCodeAt "3" 0))]
    (is (not (identical? g g2)) "a new grid value")
    (is (identical? (:tiles g) (:tiles g2)) "sharing the written tiles")
    (is (= "#####\n#@3.#\n#####" (grid/to-text g2) (grid/to-text g)))
    (testing "walling the start cell drops the start"
      (is (nil? (:start (grid/with-tile! g 1 1 35)))))
    (testing "edge cases: off the map, or a code that is not a wall character"
      (is (identical? g (grid/with-tile! g 5 1 35)))
      (is (identical? g (grid/with-tile! g 2 1 46)) ". is not a wall")
      (is (identical? g (grid/with-tile! g 2 1 32)) "space is not a tile"))))

(deftest a-parse-in-steps-gives-the-same-grid-and-errors
  (let [text "#####\n#@.|#\n#.1.#\n#a.b#\n#####\n"
        whole (grid/parse text "t")
        stepped (loop [job (grid/parser text "t") k 0]
                  (if (grid/parse-done? job)
                    (do (is (= 5 k) "one row a step") (grid/parse-result job))
                    (recur (grid/parse-rows job 1) (inc k))))]
    (is (= (dissoc whole :tiles :doors :things) (dissoc stepped :tiles :doors :things)))
    (is (= (vec (array-seq (:tiles whole))) (vec (array-seq (:tiles stepped)))))
    (is (= [8] (vec (grid/door-cells whole)) (vec (grid/door-cells stepped))))
    (is (= (grid/to-text whole) (grid/to-text stepped) "#####\n#@.|#\n#.1.#\n#a.b#\n#####")))
  (testing "progress"
    (let [job (grid/parser "#.#\n#.#\n#.#\n#.#" "t")]
      (is (= 0 (grid/parse-progress job)))
      (is (= 0.5 (grid/parse-progress (grid/parse-rows job 2))))))
  (testing "an error in a later step names its line"
    (let [job (grid/parse-rows (grid/parser "#.#\n#.#\n#.\n#.#" "t") 2)]
      (is (= "t:3:3: ragged row: 2 columns, expected 3 like line 1"
             (try (grid/parse-rows job 1) nil (catch :default e (ex-message e))))))))

(deftest doors-and-things-parse-into-their-lists
  (let [g (grid/parse "#####\n#@|a#\n#-.b#\n#####" "t")]
    (testing "a door keeps its character as its tile and joins the door cells in cell order"
      (is (= grid/door-x-code (grid/tile g 2 1)))
      (is (= grid/door-y-code (grid/tile g 1 2)))
      (is (grid/solid? g 2 1) "a door's cell is the walks' business, not empty")
      (is (= [7 11] (vec (grid/door-cells g))))
      (is (= 0 (grid/door-index g 2 1)))
      (is (= 1 (grid/door-index g 1 2)))
      (is (= -1 (grid/door-index g 2 2)))
      (is (= -1 (grid/door-index g 9 9)) "off the map"))
    (testing "a thing's cell is empty to the walks; its letter is in the things"
      (is (= 0 (grid/tile g 3 1)))
      (is (not (grid/solid? g 3 1)))
      (is (nil? (grid/position-problem g 3.5 1.5)))
      (is (= 2 (grid/thing-count g)))
      (is (= (.charCodeAt "a" 0) (grid/thing-at g 3 1)))
      (is (= (.charCodeAt "b" 0) (grid/thing-at g 3 2)))
      (is (nil? (grid/thing-at g 2 2)))
      (let [seen (atom [])]
        (grid/each-thing! g (fn [k x y c] (swap! seen conj [k x y (js/String.fromCharCode c)])))
        (is (= [[0 3 1 "a"] [1 3 2 "b"]] @seen))))
    (testing "the text round-trips doors and things"
      (is (= "#####\n#@|a#\n#-.b#\n#####" (grid/to-text g)))
      (is (= "#@|a#\n" (.decode (js/TextDecoder.) (grid/rows-bytes g 1 2)))))
    (testing "a map of only things and doors has its things as its empty cells"
      (is (= 1 (grid/thing-count (grid/parse "|a" "t"))))
      (is (= "t:1:1: the map has no empty cell" (ex-message (try (grid/parse "|-" "t") (catch :default e e))))))))

(deftest with-tile-places-and-removes-doors-and-things
  (let [g (grid/parse "#####\n#@..#\n#...#\n#####" "t")
        code #(.charCodeAt % 0)
        g1 (-> g (grid/with-tile 2 1 (code "|")) (grid/with-tile 3 2 (code "p")) (grid/with-tile 1 2 (code "-")))]
    (is (= "#####\n#@|.#\n#-.p#\n#####" (grid/to-text g1)))
    (is (= [7 11] (vec (grid/door-cells g1))) "in cell order whatever the order of the edits")
    (is (= 0 (.-length (grid/door-cells g))) "the original grid has no doors")
    (let [g2 (-> g1 (grid/with-tile 2 1 grid/empty-code) (grid/with-tile 3 2 (code "#")))]
      (is (= "#####\n#@..#\n#-.##\n#####" (grid/to-text g2)))
      (is (= [11] (vec (grid/door-cells g2))))
      (is (= 0 (grid/thing-count g2))))
    (testing "a thing on the start cell takes its place; the start is gone"
      (is (nil? (:start (grid/with-tile g 1 1 (code "a"))))))
    (testing "in place, as the editor writes"
      (let [e (grid/with-tile! (grid/with-tile g 2 2 grid/empty-code) 2 2 (code "l"))]
        (is (= (code "l") (grid/thing-at e 2 2)))
        (is (= 0 (grid/tile e 2 2)))
        (is (= 1 (:edits e)))))))
