(ns raycaster.test-util
  "Helpers shared by the tests: float comparison, small fixed maps and
  `each` (doseq with its body compiled once)."
  (:require [clojure.string :as str]
            [raycaster.grid :as grid])
  (:require-macros [raycaster.test-util]))

(defn delta=
  "True when numbers `a` and `b` differ by at most `eps` (default 1e-9)."
  ([a b] (delta= a b 1e-9))
  ([a b eps] (<= (js/Math.abs (- a b)) eps)))

(defn rel=
  "True when `a` and `b` agree to `rel` relative error (absolute below 1)."
  [a b rel]
  (<= (js/Math.abs (- a b)) (* rel (max 1 (js/Math.abs a) (js/Math.abs b)))))

(defn grid
  "A grid from rows of map text, e.g. (grid \"###\" \"#.#\" \"###\")."
  [& rows]
  (grid/parse (str/join "\n" rows) "fixture"))

(def box
  "A 5x5 room: walls all round, empty 3x3 inside, tiles 1 (west), 2 (east),
  3 (north), 4 (south)."
  (grid "33333"
        "1...2"
        "1...2"
        "1...2"
        "44444"))

(def room
  "A 5x4 room: walls all round (tile #), empty 3x2 inside, no start cell."
  (grid "#####"
        "#...#"
        "#...#"
        "#####"))

(def open-field
  "A 6x4 map with no border walls and a single wall tile at (3, 1)."
  (grid "......"
        "...#.."
        "......"
        "......"))

(def neg-zero
  "IEEE negative zero (the reader reads the literal -0 as integer 0)."
  (/ -1 js/Infinity))
