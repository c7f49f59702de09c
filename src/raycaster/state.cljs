(ns raycaster.state
  "The application state and the pure updaters that change it. Controls,
  keys and time come in as data; every updater clamps what it is given."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.player :as player]
            [raycaster.render.palette :as wall-palette]))

(def limits
  "Ranges of the numeric settings: FOV in degrees, rays per frame, march step
  in map units, mouse and touch turning in degrees per pixel."
  {:fov [20 170] :rays [16 4096] :step [0.001 1] :zoom [1 8] :sensitivity [0.05 1]})

(defn clamp [lo hi x] (max lo (min hi x)))

(defn- fresh-player [g]
  {:pos (grid/start-position g) :angle 0})

(def fresh-explain
  "The explained ray before the user picks one: the middle column of the
  view. `:ray` is `{:column u}` (u in [0, 1), the fraction of the view's
  width) or `{:origin [x y] :dir [dx dy]}` (map units, any non-zero
  length); `:step` the shown step, 1-based, nil for the last; `:count` the
  trace's step count, kept by `sync-trace`; `:pinned?` true when a click
  fixed the column, so hovering no longer moves it; `:note` a line shown
  above the step's words (which failing ray this is)."
  {:ray {:column 0.5} :step nil :count 0 :playing? false :play-acc 0 :pinned? false :note nil})

(defn initial-state
  "The state the page starts with: the first built-in map (or `map-name`),
  the player at its start, a 66 degree fan of 256 DDA rays, turning 0.2
  degrees per pixel of mouse or touch movement."
  ([] (initial-state (ffirst maps/builtin)))
  ([map-name]
   (let [g (grid/parse (maps/text map-name) map-name)]
     {:grid g :map-name map-name :map-text (maps/text map-name) :edited? false
      :player (fresh-player g)
      :fov 66 :rays 256 :max-rays 4096
      :method :dda :step 0.05 :projection :fan :fog? true :overlay? false
      :textures? true :floor :textured
      :edit-tile "#" :paint nil
      :explain? false :tool :ray :zoom 1 :explain fresh-explain
      :sensitivity 0.2 :error nil
      ;; the render scale (raycaster.scale) and the drawing workers (raycaster.parallel)
      :scale :auto :threads :auto})))

(defn set-fov
  "State with the FOV set to `fov` degrees, clamped to the limits."
  [state fov]
  (let [[lo hi] (:fov limits)]
    (if (js/isFinite fov) (assoc state :fov (clamp lo hi fov)) state)))

(defn set-rays
  "State with the ray count the user asks for set to `n`, rounded and
  clamped to 16 .. the number of screen columns (`:max-rays`) at the time."
  [state n]
  (let [[lo hi] (:rays limits)]
    (if (js/isFinite n)
      (assoc state :rays (clamp lo (min hi (:max-rays state)) (js/Math.round n)))
      state)))

(defn set-max-rays
  "State for a view `columns` pixels wide. Only the cast count follows the
  view (`ray-count`); the count asked for in `:rays` stays, so narrowing
  the window and widening it again loses nothing."
  [state columns]
  (assoc state :max-rays (max 16 (js/Math.floor columns))))

(defn ray-count
  "The number of rays to cast: the count asked for (`:rays`), at most the
  view's column count (`:max-rays`)."
  [state]
  (min (:rays state) (:max-rays state)))

(defn march-step
  "The march step, map units, the page casts `state` with: its `:step`,
  raised when needed so one frame's rays stay within
  raycaster.cast/page-march-budget samples (a tiny step on a big map slows
  the page down, it never freezes it)."
  [state]
  (js/Math.max (:step state)
               (cast/march-step-floor (:rays state) (:grid state) js/Infinity cast/page-march-budget)))

(defn set-step
  "State with the march step set to `s` map units, clamped to the limits."
  [state s]
  (let [[lo hi] (:step limits)]
    (if (js/isFinite s) (assoc state :step (clamp lo hi s)) state)))

(defn set-sensitivity
  "State turning `s` degrees per pixel of mouse or touch movement, clamped to
  the limits."
  [state s]
  (let [[lo hi] (:sensitivity limits)]
    (if (js/isFinite s) (assoc state :sensitivity (clamp lo hi s)) state)))

(defn set-method
  "State with the casting method `m` (a keyword of `raycaster.cast/methods`);
  unknown values leave the state as it is."
  [state m]
  (if (some #{m} cast/methods) (assoc state :method m) state))

(defn set-projection
  "State with projection `p` (a keyword of `raycaster.camera/projections`)."
  [state p]
  (if (some #{p} camera/projections) (assoc state :projection p) state))

(def floor-modes
  "How floor and ceiling are drawn: cast textures or flat gradients."
  [:textured :flat])

(defn set-textures
  "State with textured walls on (true) or flat colours (false)."
  [state on?]
  (assoc state :textures? (boolean on?)))

(defn toggle-textures
  "State with the wall textures switched on or off."
  [state]
  (set-textures state (not (:textures? state))))

(defn set-floor
  "State with floor mode `m` (a keyword of `floor-modes`); unknown values
  leave the state as it is."
  [state m]
  (if (some #{m} floor-modes) (assoc state :floor m) state))

(defn toggle-floor
  "State with the floor switched between textured and flat."
  [state]
  (set-floor state (if (= :textured (:floor state)) :flat :textured)))

(defn set-scale
  "State drawing the view at render scale `v`: `:auto` (held to the frame
  budget by raycaster.scale) or percent of the device pixels, rounded and
  clamped to raycaster.scale/limits (25-100)."
  [state v]
  (cond
    (= :auto v) (assoc state :scale :auto)
    (and (number? v) (js/isFinite v)) (assoc state :scale (clamp 25 100 (js/Math.round v)))
    :else state))

(defn set-threads
  "State drawing with `v` threads: `:auto` (as many as the cores suggest,
  raycaster.parallel/auto-threads) or a count, rounded and clamped to 1-8
  (1: the page draws alone)."
  [state v]
  (cond
    (= :auto v) (assoc state :threads :auto)
    (and (number? v) (js/isFinite v)) (assoc state :threads (clamp 1 8 (js/Math.round v)))
    :else state))

(def fog-distance
  "Where the fog is complete, map units: nothing further away is visible."
  24)

(defn view-style
  "The `raycaster.render` style of `state` (fog, textures, floor) for a
  camera at `origin` [x y]."
  [state origin]
  {:fog-distance (when (:fog? state) fog-distance)
   :textured-walls? (boolean (:textures? state))
   :textured-floor? (= :textured (:floor state))
   :origin origin})

(defn max-distance
  "The longest ray worth casting for `state`, map units: with fog on, the
  length at which even the most corrected ray (the view's edge, where the
  drawn distance is length times cos(FOV/2); fisheye: no correction) is
  fully fogged; infinite without fog."
  [state]
  (if (:fog? state)
    (if (= :fisheye (:projection state))
      fog-distance
      (/ fog-distance (js/Math.cos (camera/deg->rad (/ (:fov state) 2)))))
    js/Infinity))

(defn load-map
  "State with the map parsed from `text` (called `name` in messages) and the
  player at its start, the error cleared. A map that does not parse leaves
  the current map and sets `:error` to the parse message."
  [state name text]
  (try
    (let [g (grid/parse text name)]
      (assoc state :grid g :map-name name :map-text text :edited? false
             :player (fresh-player g) :explain fresh-explain :error nil))
    (catch :default e
      (assoc state :error (ex-message e)))))

(defn clear-error [state] (assoc state :error nil))

;; --- the map editor ----------------------------------------------------------

(def palette
  "The wall characters the map editor offers: those the renderer gives a
  named colour (raycaster.render.palette)."
  wall-palette/characters)

(defn set-edit-tile
  "State with `ch` (a string of `palette`) as the editor's wall character;
  other values leave the state as it is."
  [state ch]
  (if (some #{ch} palette) (assoc state :edit-tile ch) state))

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
  map or under the player."
  [state x y code]
  (let [g (:grid state)]
    (if (or (not (grid/in-bounds? g x y))
            (some #{[x y]} (player-cells state))
            (= code (grid/tile g x y)))
      state
      (assoc state :grid (grid/with-tile g x y code) :edited? true))))

(defn toggle-cell
  "State after a click on cell (x, y), integers: an empty cell becomes a
  wall of the editor's tile, a wall becomes empty. What the click did is
  kept in `:paint` so a drag (`paint-cell`) goes on doing it. A click off
  the map or on the player's cells changes nothing (and starts no drag)."
  [state x y]
  (let [g (:grid state)]
    (if (or (not (grid/in-bounds? g x y)) (some #{[x y]} (player-cells state)))
      state
      (let [code (if (grid/solid? g x y) grid/empty-code (.charCodeAt (:edit-tile state) 0))]
        (assoc (put-tile state x y code) :paint code)))))

(defn paint-cell
  "State after dragging over cell (x, y) while painting: the cell gets what
  the click that started the drag did (see `toggle-cell`). Without a drag,
  nothing changes."
  [state x y]
  (if-let [code (:paint state)]
    (put-tile state x y code)
    state))

(defn end-paint
  "State after the button that painted is released."
  [state]
  (assoc state :paint nil))

(defn reset-map
  "State with the map restored to the text it was loaded from. The player
  stays where they are when that is free in the restored map, else goes to
  its start."
  [state]
  (if-let [text (:map-text state)]
    (let [g (grid/parse text (:map-name state))
          [x y] (get-in state [:player :pos])]
      (cond-> (assoc state :grid g :edited? false :paint nil :error nil)
        (player/blocked? g x y) (assoc :player (fresh-player g))))
    state))

(defn map-text
  "The current map (edits included) as map text, see `raycaster.grid/to-text`."
  [state]
  (grid/to-text (:grid state)))

;; --- the explain mode --------------------------------------------------------

(def play-period
  "Seconds between two steps while the trace plays."
  0.5)

(defn toggle-explain
  "State with the explain mode switched on or off."
  [state]
  (update state :explain? not))

(defn set-zoom
  "State with the top-down view's zoom `z` (times the fitted cell size),
  clamped to the limits."
  [state z]
  (let [[lo hi] (:zoom limits)]
    (if (js/isFinite z) (assoc state :zoom (clamp lo hi z)) state)))

(defn set-tool
  "State with what a press on the top-down view does: `:ray` (drag an
  origin and a direction) or `:walls` (the editor)."
  [state tool]
  (if (#{:ray :walls} tool) (assoc state :tool tool) state))

(defn explain-column
  "State explaining the ray of the view column at fraction `u` of the view's
  width (clamped to [0, 1)), shown to its last step. With `pin?` the column
  is fixed (a click) and hovering no longer moves it; a hover (`pin?`
  false) is ignored while a column is pinned."
  [state u pin?]
  (let [u (if (js/isFinite u) (clamp 0 0.999999 u) 0.5)
        ex (:explain state)]
    (if (and (:pinned? ex) (not pin?))
      state
      (update state :explain assoc :ray {:column u} :step nil :playing? false
              :pinned? (boolean pin?) :note nil))))

(defn click-column
  "State after a click on the view column at fraction `u` of its width: pins
  that column (see `explain-column`), or when a column is pinned already,
  unpins it and follows the pointer again from `u`."
  [state u]
  (if (get-in state [:explain :pinned?])
    (explain-column (assoc-in state [:explain :pinned?] false) u false)
    (explain-column state u true)))

(defn explain-ray
  "State explaining the ray from `origin` along `dir` (map units; a zero or
  non-finite direction leaves the state as it is), shown at `step` (1-based;
  nil for the last)."
  ([state origin dir] (explain-ray state origin dir nil))
  ([state [ox oy :as origin] [dx dy :as dir] step]
   (if (and (every? js/isFinite [ox oy dx dy]) (not (and (zero? dx) (zero? dy))))
     (update state :explain assoc :ray {:origin origin :dir dir} :step step
             :playing? false :pinned? true :note nil)
     state)))

(defn shown-step
  "The step of the trace shown, 1-based, within the `:count` last kept by
  `sync-trace`; 0 when the trace has no steps."
  [state]
  (let [{:keys [step count]} (:explain state)]
    (if (nil? step) count (clamp (min 1 count) count step))))

(defn explain-step
  "State with the shown step moved by `action`: `:first`, `:prev`, `:next`
  or `:last`; stops playing."
  [state action]
  (let [k (shown-step state)
        n (get-in state [:explain :count])]
    (update state :explain assoc :playing? false
            :step (case action
                    :first (min 1 n)
                    :prev (max (min 1 n) (dec k))
                    :next (min n (inc k))
                    :last n
                    k))))

(defn toggle-play
  "State with the trace playing (one step every `play-period` seconds) or
  paused; playing from the last step starts again at the first."
  [state]
  (let [ex (:explain state)]
    (if (:playing? ex)
      (assoc-in state [:explain :playing?] false)
      (update state :explain assoc :playing? true :play-acc 0
              :step (if (>= (shown-step state) (:count ex)) (min 1 (:count ex)) (shown-step state))))))

(defn sync-trace
  "State told that the explained ray's trace has `n` steps: the shown step
  is kept within them, and playing stops at the last."
  [state n]
  (let [state (assoc-in state [:explain :count] n)
        k (shown-step state)]
    (cond-> state
      (some? (get-in state [:explain :step])) (assoc-in [:explain :step] k)
      (and (get-in state [:explain :playing?]) (>= k n)) (assoc-in [:explain :playing?] false))))

(defn- play
  "State after `dt` seconds of playing the trace."
  [state dt]
  (let [{:keys [playing? play-acc]} (:explain state)]
    (if-not playing?
      state
      (let [acc (+ play-acc dt)
            k (js/Math.floor (/ acc play-period))
            n (get-in state [:explain :count])]
        (update state :explain assoc :play-acc (- acc (* k play-period))
                :step (min n (+ (shown-step state) k)))))))

(defn show-case
  "State set up to explain one ray of a stability family: `grid` as the
  map (called `label`), the player at the ray's `origin` facing along `dir`
  when they can stand there (else at the map's start), the explained ray
  exactly `origin` and `dir`, shown at `step` (1-based, nil for the last),
  with `note` (which case this is) above the step's words."
  [state {:keys [grid origin dir label step note]}]
  (let [[ox oy] origin [dx dy] dir
        angle (mod (* (js/Math.atan2 dy dx) (/ 180 js/Math.PI)) 360)
        pos (if (player/blocked? grid ox oy) (grid/start-position grid) [ox oy])]
    (-> state
        (assoc :grid grid :map-name label :map-text (grid/to-text grid) :edited? false
               :player {:pos pos :angle angle} :error nil :explain? true)
        (explain-ray origin dir step)
        (assoc-in [:explain :note] note))))

(def speeds
  "Movement rates: map units per second, degrees per second."
  {:move 3 :turn 110})

(def max-dt
  "The longest time step, in seconds, that `tick` takes at once, so a stalled
  tab does not teleport the player."
  0.1)

(defn- axis [keys plus minus]
  (- (if (keys plus) 1 0) (if (keys minus) 1 0)))

(defn- finite [x] (if (and (number? x) (js/isFinite x)) x 0))

(defn- unit-capped
  "[a b] shortened to length 1 when longer; non-finite parts count as 0."
  [[a b]]
  (let [a (finite a) b (finite b)
        len (js/Math.hypot a b)]
    (if (> len 1) [(/ a len) (/ b len)] [a b])))

(defn tick
  "State after `dt` seconds (clamped to `max-dt`) with `keys` held, a set of
  :forward :back :left :right :strafe-left :strafe-right, and the pointer
  intents of `raycaster.input/intents`: `turn` degrees to the right, applied
  at once, and `move` a vector `[forward strafe]` of length at most 1 (longer
  is shortened), a fraction of walking speed added to the keys' (each axis
  capped at full speed). FOV and rays change by key presses (`press`)."
  [state {:keys [dt keys turn move]}]
  (let [dt (clamp 0 max-dt (if (js/isFinite dt) dt 0))
        keys (or keys #{})
        [mf ms] (unit-capped move)
        p (player/walk (:grid state)
                       (update (:player state) :angle #(mod (+ % (finite turn)) 360))
                       {:forward (clamp -1 1 (+ (axis keys :forward :back) mf))
                        :strafe (clamp -1 1 (+ (axis keys :strafe-right :strafe-left) ms))
                        :turn (axis keys :right :left)
                        :dt dt :speed (:move speeds) :turn-speed (:turn speeds)})]
    (-> (assoc state :player p)
        (play dt))))

(def presses
  "What a key press does (the seed demo's keys; a held key repeats as the
  keyboard repeats it): I widens the FOV by 1 degree, O narrows it, K
  doubles the rays cast, L halves them (16 .. the column count)."
  {:fov-wider #(set-fov % (inc (:fov %)))
   :fov-narrower #(set-fov % (dec (:fov %)))
   :rays-double #(set-rays % (* 2 (ray-count %)))
   :rays-halve #(set-rays % (/ (ray-count %) 2))})

(defn press
  "State after one press of `action`, a key of `presses`; other values leave
  the state as it is."
  [state action]
  (if-let [f (presses action)] (f state) state))

(defn camera
  "The camera of `state`: `{:pos :angle :fov}`."
  [state]
  {:pos (get-in state [:player :pos]) :angle (get-in state [:player :angle]) :fov (:fov state)})
