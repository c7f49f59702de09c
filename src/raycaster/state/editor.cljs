(ns raycaster.state.editor
  "The map editor's pure updaters on the application state (raycaster.state):
  the wall character, a click and a drag on cells, the touch editor mode,
  Reset, and the map as text."
  (:require [raycaster.grid :as grid]
            [raycaster.player :as player]
            [raycaster.render.palette :as wall-palette]
            [raycaster.state :as state]))

(def door-tiles
  "The doors the map editor places (raycaster.grid): `|` a leaf on the
  cell's plane x = i + 0.5, `-` on y = j + 0.5, each with its name."
  [["|" "door, leaf north-south"] ["-" "door, leaf west-east"]])

(def thing-tiles
  "The things the map editor places (raycaster.grid: a letter in an empty
  cell), each with its name; p and b block the player
  (raycaster.things/blocks?)."
  [["p" "pillar"] ["l" "lamp"] ["b" "barrel"] ["t" "plant"]])

(def palette
  "The tiles the map editor offers (strings): the wall characters the
  renderer gives a named colour (raycaster.render.palette), then the
  doors and the things."
  (into wall-palette/characters (map first) (concat door-tiles thing-tiles)))

(def ^:private tile-names (into {} (concat door-tiles thing-tiles)))

(defn tile-text
  "The editor's words for tile `ch` of `palette`: the character and, for a
  door or a thing, its name (a wall is named by its character)."
  [ch]
  (if-let [n (tile-names ch)] (str ch " " n) (str ch " wall")))

(defn set-edit-tile
  "State with `ch` (a string of `palette`) as the editor's tile; other
  values leave the state as it is."
  [state ch]
  (if (some #{ch} palette) (assoc state :edit-tile ch) state))

(defn- cell-code
  "The char code cell (x, y) of `g` shows in the map text: its thing's
  letter, else its tile (0 when empty)."
  [g x y]
  (or (grid/thing-at g x y) (grid/tile g x y)))

(defn player-cells
  "The cells `[x y]` the player's footprint overlaps (one to four): the
  editor never walls them, so the player is never stuck inside a wall."
  [state]
  (let [[x y] (get-in state [:player :pos])
        r player/radius]
    (distinct (for [cx [(js/Math.floor (- x r)) (js/Math.floor (+ x r))]
                    cy [(js/Math.floor (- y r)) (js/Math.floor (+ y r))]]
                [cx cy]))))

(defn- put-tile
  "State with cell (x, y) set to tile `code`, unless the cell is off the
  map or under the player. The first edit after a load or Reset copies the
  tiles (`:edit-tiles` keeps that copy); the edits after it write that copy
  in place (raycaster.grid/with-tile!), so a drag over a 4096x4096 map does
  constant work a cell, not 16 MB of copying. The grids of earlier states
  of the same edit share the copy; the loaded grid (`:loaded-grid`, for
  Reset) never does."
  [state x y code]
  (let [g (:grid state)]
    (if (or (not (grid/in-bounds? g x y))
            (some #{[x y]} (player-cells state))
            (= code (cell-code g x y)))
      state
      (if (identical? (:tiles g) (:edit-tiles state))
        (assoc state :grid (grid/with-tile! g x y code) :edited? true)
        (let [g' (grid/with-tile g x y code)]
          (if (identical? g' g)
            state
            (assoc state :grid g' :edit-tiles (:tiles g') :edited? true)))))))

(defn toggle-cell
  "State after a click on cell (x, y), integers: an empty cell gets the
  editor's tile (a wall, a door or a thing), a wall, a door or a thing
  becomes empty. What the click did is
  kept in `:paint` so a drag (`paint-cell`) goes on doing it. A click off
  the map or on the player's cells changes nothing (and starts no drag)."
  [state x y]
  (let [g (:grid state)]
    (if (or (not (grid/in-bounds? g x y)) (some #{[x y]} (player-cells state)))
      state
      (let [code (if (pos? (cell-code g x y)) grid/empty-code (.charCodeAt (:edit-tile state) 0))]
        (assoc (put-tile state x y code) :paint code)))))

(defn paint-cell
  "State after dragging over cell (x, y) while painting: the cell gets what
  the click that started the drag did (see `toggle-cell`). Without a drag,
  nothing changes."
  [state x y]
  (if-let [code (:paint state)]
    (put-tile state x y code)
    state))

(defn toggle-edit-walls
  "State with the touch editor on or off: while it is on, a touch on the
  minimap draws walls; while it is off, a touch there walks or turns like
  the rest of its half of the view (a mouse click on the minimap always
  edits)."
  [state]
  (update state :edit-walls? not))

(defn end-paint
  "State after the button that painted is released."
  [state]
  (assoc state :paint nil))

(defn reset-map
  "State with the map restored to the text it was loaded from (the grid
  parsed then, `:loaded-grid`, when there is one: the editor never writes
  into it, so it is still that map, and a big map needs no second parse).
  The player stays where they are when that is free in the restored map,
  else goes to its start."
  [state]
  (if-let [text (:map-text state)]
    (let [g (or (:loaded-grid state) (grid/parse text (:map-name state)))
          [x y] (get-in state [:player :pos])]
      (cond-> (assoc state :grid g :edited? false :edit-tiles nil :paint nil :error nil)
        (player/blocked? g x y) (assoc :player (state/fresh-player g))))
    state))

(defn map-text
  "The current map (edits included) as map text, see `raycaster.grid/to-text`."
  [state]
  (grid/to-text (:grid state)))

(defn text-to-share
  "Map text that loads as the current map: the text it was loaded from
  while it is unedited (no work on a big map), else `map-text`."
  [state]
  (if (or (:edited? state) (nil? (:map-text state))) (map-text state) (:map-text state)))
