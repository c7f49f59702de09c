(ns raycaster.grid
  "The grid map: parsing the plain-text format, and looking up tiles.

  Format: one row per line. `.` or `0` is an empty cell, `@` an empty cell
  where the player starts, `|` a door whose leaf is the plane x = i + 0.5 of
  its cell (it separates the cell's west from its east), `-` a door whose
  leaf is y = j + 0.5, a lowercase letter `a`-`z` a thing (a sprite standing
  at the centre of an otherwise empty cell), any other printable ASCII
  character a wall whose character picks its colour. Conventions used
  across the project: x grows to the right (columns), y grows down (rows),
  cell (i, j) covers [i, i+1) x [j, j+1) in map units.

  A grid is a map `{:width W :height H :tiles t :start [x y] :name s
  :doors d :things th}` where `t` is a row-major `Uint8Array` of char codes
  (tiles are ASCII), 0 for an empty cell and for a thing's cell, a door's
  code for a door cell; `d` is `{:cells c}`, `c` an `Int32Array` of the
  door cells' indices (y * W + x) in increasing order; `th` is `{:cells c
  :kinds k}`, the things' cell indices in increasing order and their
  letters' char codes (a `Uint8Array`). A thing's cell is empty to the
  walks; doors and things are looked up by binary search (`door-index`,
  `thing-at`)."
  (:require [clojure.string :as str]))

(def max-size
  "Largest width or height a map may have, in cells."
  4096)

(def max-text-bytes
  "The most bytes of text a map of at most `max-size` x `max-size` cells
  can take: a UTF-8 byte-order mark (3 bytes) and `max-size` rows of
  `max-size` cells, each ended by \\r\\n (2 bytes). Readers of untrusted
  text (a link's map, a map file) stop past it: whatever follows cannot
  make a map the parser accepts, bar empty lines at the end."
  (+ 3 (* max-size (+ max-size 2))))

(def empty-code 0)

(def door-x-code
  "Tile code of `|`, a door whose leaf is the plane x = i + 0.5 of its cell."
  124)

(def door-y-code
  "Tile code of `-`, a door whose leaf is the plane y = j + 0.5 of its cell."
  45)

(defn door-code?
  "True when tile code `t` is a door's (`|` or `-`)."
  [t]
  (or (== t door-x-code) (== t door-y-code)))

(defn thing-code?
  "True when char code `c` is a thing's letter, `a` to `z`."
  [c]
  (and (>= c 97) (<= c 122)))

(defn- parse-error
  "Throws a one-line error naming the map source, line and column (1-based)."
  [source line column msg]
  (throw (ex-info (str source ":" line ":" column ": " msg)
                  {:type :map-parse :source source :line line :column column})))

(defn- char-problem
  "Returns nil for an acceptable map character, else a description."
  [c]
  (let [code (.charCodeAt c 0)]
    (cond
      (= c " ") "a space is not a tile (use . for an empty cell)"
      (< code 32) (str "control character U+" (.padStart (.toString code 16) 4 "0")
                       " is not a tile")
      (> code 126) (str "character U+" (.padStart (.toUpperCase (.toString code 16)) 4 "0")
                        " is not a tile (use printable ASCII)")
      :else nil)))

(defn- rows-end
  "The index in `text` where its rows end: before the empty lines at the
  end (most editors end a file with one; a line holding only \\r is empty
  too). Lines are split on \\n; an empty line between rows stays, and is an
  error. Bounded: one step per trailing line."
  [^string text]
  (loop [end (.-length text)]
    (if (zero? end)
      0
      (let [nl (.lastIndexOf text "\n" (dec end))
            start (inc nl)
            empty-line? (or (== start end) (and (== (inc start) end) (= "\r" (.charAt text start))))]
        (if (and empty-line? (>= nl 0)) (recur nl) end)))))

(defn- line-at
  "The line of `text` starting at index `pos`, ending at the next \\n or at
  `end`, one \\r before it stripped: `[line next-pos]`."
  [^string text pos end]
  (let [nl (.indexOf text "\n" pos)
        stop (if (or (neg? nl) (> nl end)) end nl)
        line (.substring text pos stop)]
    [(if (str/ends-with? line "\r") (.substring line 0 (dec (.-length line))) line) (inc stop)]))

(defn- binary-problem
  "Nil for a line of text, else `[column problem]` (1-based) at the first
  NUL byte or U+FFFD (what a decoder puts for bytes that are not UTF-8) of
  `line`: the text is not a map file at all, so that is what the message
  says."
  [^string line]
  (let [i (.search line #"[\u0000\uFFFD]")]
    (when (>= i 0)
      [(inc i)
       (if (= "\u0000" (.charAt line i))
         "not a text map (binary data: a NUL byte)"
         "not a text map (bytes that are not UTF-8 text)")])))

(defn parser
  "The start of a parse of map text `text` (called `source` in messages) in
  steps, so a big map can be read across frames: checks what concerns the
  whole text (a string, not empty, not larger than `max-size`; the first
  row not binary) without reading its rows, and returns the job for
  `parse-rows`, `parse-done?` and `parse-result`. Throws as `parse` does."
  [text source]
  (when-not (string? text)
    (throw (ex-info (str source ": map text must be a string") {:type :map-parse})))
  (let [;; a UTF-8 byte-order mark at the very start is not part of the map
        ;; (as for a --rays-from stream); anywhere else it is not a tile
        ^string text (if (str/starts-with? text "\uFEFF") (subs text 1) text)
        end (rows-end text)
        [first-line] (line-at text 0 end)
        _ (when-let [[c p] (binary-problem first-line)] (parse-error source 1 c p))
        ;; rows: one more than the newlines before `end`, counted no further
        ;; than one past the limit
        height (loop [pos 0 rows 1]
                 (let [nl (.indexOf text "\n" pos)]
                   (if (and (>= nl 0) (< nl end) (<= rows max-size))
                     (recur (inc nl) (inc rows))
                     rows)))
        width (count first-line)]
    (when (or (zero? width) (and (= 1 height) (str/blank? first-line)))
      (parse-error source 1 1 "the map is empty"))
    (when (> height max-size)
      (parse-error source (inc max-size) 1 (str "the map has more than " max-size " rows")))
    (when (> width max-size)
      (parse-error source 1 (inc max-size) (str "the map has more than " max-size " columns")))
    {:source source :text text :end end :pos 0 :width width :height height
     :tiles (js/Uint8Array. (* width height)) :y 0 :start nil :empties 0
     ;; the job's own growing lists (deliberate mutation, as the tiles),
     ;; in reading order, so already sorted by cell index
     :door-cells #js [] :thing-cells #js [] :thing-kinds #js []}))

(defn parse-rows
  "The parse `job` (of `parser`) after up to `n` more rows (js/Infinity:
  all): their cells are written into the job's tile array (deliberate
  mutation: the array is the job's own until `parse-result`). Throws
  `source:line:column: problem` as `parse` does."
  [{:keys [source text end pos width height tiles y start empties door-cells thing-cells thing-kinds]
    :as job} n]
  (let [last-row (min height (+ y n))]
    (loop [y y, pos pos, start start, empties empties]
      (if (< y last-row)
        (let [[line next-pos] (line-at text pos end)
              n (count line)]
          (when-let [[c p] (binary-problem line)] (parse-error source (inc y) c p))
          (when (zero? n)
            (parse-error source (inc y) 1 (str "empty row; every row must have "
                                               width " columns like line 1")))
          (let [[start empties]
                (loop [x 0, start start, empties empties]
                  (if (< x (min n width))
                    (let [c (.charAt line x)]
                      (when-let [p (char-problem c)]
                        (parse-error source (inc y) (inc x) p))
                      (case c
                        ("." "0") (recur (inc x) start (inc empties))
                        "@" (do (when start
                                  (parse-error source (inc y) (inc x)
                                               (str "second start @ (the first is at line "
                                                    (inc (second start)) ", column "
                                                    (inc (first start)) ")")))
                                (recur (inc x) [x y] (inc empties)))
                        (let [code (.charCodeAt c 0) at (+ (* y width) x)]
                          (if (thing-code? code)
                            ;; a thing stands in an empty cell
                            (do (.push thing-cells at) (.push thing-kinds code)
                                (recur (inc x) start (inc empties)))
                            (do (aset tiles at code)
                                (when (door-code? code) (.push door-cells at))
                                (recur (inc x) start empties))))))
                    [start empties]))]
            (when (not= n width)
              (parse-error source (inc y) (inc (min n width))
                           (str "ragged row: " n " columns, expected " width
                                " like line 1")))
            (recur (inc y) next-pos start empties)))
        (assoc job :y y :pos pos :start start :empties empties)))))

(defn parse-done?
  "True when every row of parse `job` has been read."
  [job]
  (>= (:y job) (:height job)))

(defn parse-progress
  "The share of parse `job`'s rows read, 0 to 1."
  [job]
  (/ (:y job) (max 1 (:height job))))

(defn parse-result
  "The grid of a finished parse `job`; throws when the map has no empty cell."
  [{:keys [source width height tiles start empties door-cells thing-cells thing-kinds]}]
  (when (zero? empties)
    (parse-error source 1 1 "the map has no empty cell"))
  {:width width :height height :tiles tiles :start start :name source
   :doors {:cells (js/Int32Array.from door-cells)}
   :things {:cells (js/Int32Array.from thing-cells) :kinds (js/Uint8Array.from thing-kinds)}})

(defn parse
  "Parses map text into a grid (see the namespace docstring). `source` names
  the text in error messages (a file name, say). Throws `ex-info` with a
  message `source:line:column: problem` (a leading byte-order mark is
  skipped) on: an empty map, a ragged row, a character that is not a tile,
  a binary file, more than one `@`, a map larger than `max-size`, or a map
  without an empty cell. The same steps as `parser` / `parse-rows` /
  `parse-result`, all at once."
  ([text] (parse text "map"))
  ([text source]
   (-> (parser text source) (parse-rows js/Infinity) parse-result)))

(defn in-bounds?
  "True when cell (x, y), integers, lies on the map."
  [grid x y]
  (and (>= x 0) (>= y 0) (< x (:width grid)) (< y (:height grid))))

(defn tile
  "The tile code (a char code, 0 when empty) of cell (x, y), integers; nil off
  the map."
  [grid x y]
  (when (in-bounds? grid x y)
    (aget (:tiles grid) (+ (* y (:width grid)) x))))

(defn solid?
  "True when cell (x, y) is a wall or a door (whatever its leaf's state: a
  door's cell is the walks' business). Cells off the map are not solid:
  rays leave the map instead of hitting them. A thing's cell is not solid."
  [grid x y]
  (let [t (tile grid x y)]
    (and (some? t) (not= t empty-code))))

(defn- sorted-index
  "The index of `v` in `arr`, a typed array in increasing order, or -1;
  a binary search (at most 32 steps)."
  [^js arr v]
  (loop [lo 0, hi (dec (.-length arr))]
    (if (> lo hi)
      -1
      (let [mid (bit-shift-right (+ lo hi) 1)
            m (aget arr mid)]
        (cond (< m v) (recur (inc mid) hi)
              (> m v) (recur lo (dec mid))
              :else mid)))))

(defn- lower-bound
  "The first index of `arr` (increasing) whose value is at least `v`."
  [^js arr v]
  (loop [lo 0, hi (.-length arr)]
    (if (< lo hi)
      (let [mid (bit-shift-right (+ lo hi) 1)]
        (if (< (aget arr mid) v) (recur (inc mid) hi) (recur lo mid)))
      lo)))

(def ^:private no-cells (js/Int32Array. 0))

(defn door-cells
  "The door cells' indices (y * width + x) of `grid`, an `Int32Array` in
  increasing order (empty for a grid made without doors)."
  [grid]
  (or (:cells (:doors grid)) no-cells))

(defn door-index
  "The position of cell (x, y)'s door in `(door-cells grid)`, or -1 when
  the cell holds no door (or lies off the map)."
  [grid x y]
  (if (in-bounds? grid x y)
    (sorted-index (door-cells grid) (+ (* y (:width grid)) x))
    -1))

(defn thing-count
  "The number of things on `grid`."
  [grid]
  (if-let [c (:cells (:things grid))] (.-length c) 0))

(defn thing-at
  "The char code of the thing's letter standing in cell (x, y), or nil."
  [grid x y]
  (when (in-bounds? grid x y)
    (let [{:keys [cells kinds]} (:things grid)]
      (when cells
        (let [k (sorted-index cells (+ (* y (:width grid)) x))]
          (when (>= k 0) (aget kinds k)))))))

(defn each-thing!
  "Calls `(f k cx cy code)` for every thing of `grid` in cell order: its
  position k in the things' arrays, its cell, its letter's char code.
  Returns nil."
  [grid f]
  (let [{:keys [cells kinds]} (:things grid) w (:width grid)]
    (when cells
      (loop [k 0]
        (when (< k (.-length cells))
          (let [c (aget cells k)]
            (f k (mod c w) (quot c w) (aget kinds k)))
          (recur (inc k)))))))

(defn each-wall!
  "Calls `(f cx cy t)` for every wall cell (tile code t, 0 < t < 128) of
  `grid` in columns [`c0`, `c1`) and rows [`r0`, `r1`), clamped to the map,
  row by row: the cells a top-down view shows. Returns nil."
  [grid c0 c1 r0 r1 f]
  (let [gw (:width grid) tiles (:tiles grid)
        c0 (max 0 c0) c1 (min gw c1) r1 (min (:height grid) r1)]
    (loop [cy (max 0 r0)]
      (when (< cy r1)
        (loop [cx c0]
          (when (< cx c1)
            (let [t (aget tiles (+ (* cy gw) cx))]
              (when (and (pos? t) (< t 128)) (f cx cy t)))
            (recur (inc cx))))
        (recur (inc cy))))))

(defn tile-char
  "The map character of a tile code, e.g. \"1\"; nil for an empty cell."
  [code]
  (when (and code (pos? code)) (js/String.fromCharCode code)))

(defn empty-cells
  "All empty cells as [x y] vectors, row by row."
  [grid]
  (for [y (range (:height grid)) x (range (:width grid))
        :when (not (solid? grid x y))]
    [x y]))

(defn start-position
  "The player's start in map units: the centre of the `@` cell, else of the
  first empty cell in reading order."
  [grid]
  (let [[x y] (or (:start grid) (first (empty-cells grid)))]
    [(+ x 0.5) (+ y 0.5)]))

(defn position-problem
  "nil when (x, y), in map units, is a valid place to stand, i.e. in an empty
  cell of the map (0 <= x < width, 0 <= y < height); else a short
  description of what is wrong with it."
  [grid x y]
  (cond
    (not (and (js/isFinite x) (js/isFinite y))) "position is not a finite number"
    ;; the cell a point is in is floor of its coordinates, so x = width is
    ;; as far off the map as x = -1 is
    (not (and (>= x 0) (>= y 0) (< x (:width grid)) (< y (:height grid))))
    (str "position " x "," y " is off the map (" (:width grid) "x" (:height grid) ")")
    (solid? grid (js/Math.floor x) (js/Math.floor y))
    (str "position " x "," y " is inside a wall")
    :else nil))

(defn text-bytes
  "A Uint8Array the size of `grid`'s map text ((width + 1) * height - 1
  bytes), to be filled by `write-rows!`."
  [grid]
  (js/Uint8Array. (dec (* (inc (:width grid)) (:height grid)))))

(defn- write-rows-at!
  "Writes rows `y0` to `y1` (exclusive) of `grid`'s map text into `out`, the
  byte at text offset k going to index k - `base`; returns `out`."
  [^js out grid y0 y1 base]
  (let [w (:width grid) h (:height grid) tiles (:tiles grid)
        [sx sy] (:start grid)
        sx (if (some? sx) sx -1) sy (if (some? sy) sy -1)
        y1 (min h y1)
        y0 (max 0 y0)
        {:keys [^js cells ^js kinds]} (:things grid)
        cells (or cells no-cells)
        nthings (.-length cells)]
    ;; deliberate mutation: filling the caller's byte array. The things are
    ;; in cell order, so one index k follows the cells as they are written.
    (loop [y y0, k (lower-bound cells (* y0 w))]
      (when (< y y1)
        (let [row (* y w) at (- (* y (inc w)) base)
              k (loop [x 0, k k]
                  (if (< x w)
                    (let [t (aget tiles (+ row x))
                          thing? (and (< k nthings) (== (aget cells k) (+ row x)))]
                      (aset out (+ at x) (cond thing? (aget kinds k)
                                               (pos? t) t
                                               (and (== x sx) (== y sy)) 64 ; @
                                               :else 46)) ; .
                      (recur (inc x) (if thing? (inc k) k)))
                    k))]
          (when (< (inc y) h) (aset out (+ at w) 10))
          (recur (inc y) k))))
    out))

(defn write-rows!
  "Writes rows `y0` to `y1` (exclusive) of `grid`'s map text (see `to-text`)
  into `out` (of `text-bytes`) as ASCII, each with the newline after it but
  the last; returns `out`. Rows at a time, so a big map can be written
  across frames."
  [^js out grid y0 y1]
  (write-rows-at! out grid y0 y1 0))

(defn rows-bytes
  "Rows `y0` to `y1` (exclusive, clamped to the map) of `grid`'s map text
  as a fresh Uint8Array of ASCII, each row with the newline after it but
  the map's last: the map text a piece at a time, for a consumer that
  takes pieces (a compressor) and needs no whole copy."
  [grid y0 y1]
  (let [h (:height grid) w1 (inc (:width grid))
        y0 (max 0 (min h y0)) y1 (max y0 (min h y1))
        n (- (* (- y1 y0) w1) (if (and (== y1 h) (> y1 y0)) 1 0))]
    (write-rows-at! (js/Uint8Array. n) grid y0 y1 (* y0 w1))))

(defn to-bytes
  "The map text of `grid` (see `to-text`) as ASCII bytes, a Uint8Array of
  (width + 1) * height - 1 bytes: one pass over the tiles, no string per
  cell (a 4096x4096 map is 16 M cells)."
  [grid]
  (write-rows! (text-bytes grid) grid 0 (:height grid)))

(defn to-text
  "The map text of `grid` in the format `parse` reads: `.` for an empty
  cell, `@` for the start cell (when the grid has one and it is empty), the
  tile character of every wall and door, the letter of every thing; rows joined by newlines, no final newline.
  `(parse (to-text g))` gives back the same tiles and start. Made from
  `to-bytes` (every tile is printable ASCII)."
  [grid]
  (.decode (js/TextDecoder.) (to-bytes grid)))

(defn- settable?
  "True when cell (x, y) is on `grid` and `code` is a tile (a char code of a
  printable non-space ASCII wall, door or thing character, or
  `empty-code`)."
  [grid x y code]
  (and (in-bounds? grid x y)
       (or (= code empty-code)
           (and (> code 32) (< code 127) (not (#{46 48 64} code)))))) ; not . 0 @

(defn- without-at
  "A copy of typed array `arr` without its element at `k` (a new array of
  the same type)."
  [^js arr k]
  (let [out (new (.-constructor arr) (dec (.-length arr)))]
    (.set out (.subarray arr 0 k))
    (.set out (.subarray arr (inc k)) k)
    out))

(defn- with-at
  "A copy of typed array `arr` with `v` inserted at `k`."
  [^js arr k v]
  (let [out (new (.-constructor arr) (inc (.-length arr)))]
    (.set out (.subarray arr 0 k))
    (aset out k v)
    (.set out (.subarray arr k) (inc k))
    out))

(defn- with-cell-lists
  "`grid`'s door and thing lists after cell index `at` takes char code
  `code`: the cell leaves both lists, then joins the doors when `code` is
  a door's, the things when it is a thing's. Work linear in the lists'
  lengths, and only when the cell was or becomes a door or a thing."
  [grid at code]
  (let [dc (door-cells grid)
        {:keys [cells kinds]} (:things grid)
        tc (or cells no-cells)
        tk (or kinds (js/Uint8Array. 0))
        di (sorted-index dc at)
        ti (sorted-index tc at)]
    (if (and (neg? di) (neg? ti) (not (door-code? code)) (not (thing-code? code)))
      grid
      (let [doors? (or (>= di 0) (door-code? code))
            things? (or (>= ti 0) (thing-code? code))
            dc (if (neg? di) dc (without-at dc di))
            [tc tk] (if (neg? ti) [tc tk] [(without-at tc ti) (without-at tk ti)])
            dc (if (door-code? code) (with-at dc (lower-bound dc at) at) dc)
            [tc tk] (if (thing-code? code)
                      (let [k (lower-bound tc at)] [(with-at tc k at) (with-at tk k code)])
                      [tc tk])]
        ;; a changed door list drops the doors' open fractions
        ;; (raycaster.door): every door is closed until the world sets them
        (cond-> grid
          doors? (assoc :doors {:cells dc})
          things? (assoc :things {:cells tc :kinds tk}))))))

(defn- put-into
  "`grid` with `tiles` as its tiles, cell (x, y) of them set to `code`
  (deliberate mutation of `tiles`; a thing's letter leaves the tile empty
  and joins the things), its door and thing lists following; a start cell
  that becomes a wall, a door or a thing is no longer the start."
  [grid ^js tiles x y code]
  (let [at (+ (* y (:width grid)) x)]
    (aset tiles at (if (thing-code? code) empty-code code))
    (cond-> (with-cell-lists (assoc grid :tiles tiles) at code)
      (and (pos? code) (= [x y] (:start grid))) (assoc :start nil))))

(defn with-tile
  "A new grid like `grid` with cell (x, y) set to `code` (a char code of a
  printable non-space ASCII wall, door or thing character, or
  `empty-code`); `grid` itself is not changed (its tiles are copied: width
  * height work). A start cell that becomes a wall, a door or a thing is
  no longer the start. Cells off the map, or codes that are not tiles,
  leave the grid as it is."
  [grid x y code]
  (if (settable? grid x y code)
    (put-into grid (js/Uint8Array. (:tiles grid)) x y code)
    grid))

(defn with-tile!
  "Like `with-tile`, but writes the cell into the tiles of `grid` in place
  (constant work for a wall or an empty cell; linear in the number of doors
  or things when a door or a thing comes or goes) and returns a new grid
  map sharing them (`:edits`, the count of such writes, one more), so
  caches keyed on the grid see a new grid. Every grid that shares those
  tiles changes with it: only for tiles the caller made and owns (the map
  editor's copy, raycaster.state.editor)."
  [grid x y code]
  (if (settable? grid x y code)
    ;; `:edits` counts the writes: the grid map must differ from `grid`
    ;; even though its tiles are the same object
    (update (put-into grid (:tiles grid) x y code) :edits (fnil inc 0))
    grid))
