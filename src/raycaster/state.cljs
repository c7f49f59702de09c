(ns raycaster.state
  "The application state, its settings (view, method, projection, the map
  loaded) and the pure updaters that change them, the clock (`tick`) and the
  camera. The map editor's updaters are in raycaster.state.editor, the
  explain mode's in raycaster.state.explain. Controls, keys and time come
  in as data; every updater clamps what it is given."
  (:require [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.player :as player]
            [raycaster.render.plan :as plan]
            [raycaster.settings :as settings]
            [raycaster.state.explain :as explain]
            [raycaster.world :as world]))

(def limits
  "Ranges of the numeric settings (raycaster.settings's `:limits`): FOV in
  degrees, rays per frame, march step in map units, mouse and touch
  turning in degrees per pixel, render scale in percent, threads; and the
  explain mode's zoom."
  (assoc (into {} (for [e settings/settings :when (:limits e)] [(:key e) (:limits e)]))
         :zoom explain/zoom-limits))

(def clamp
  "`x` within [lo, hi] (raycaster.settings/clamp)."
  settings/clamp)

(defn fresh-player
  "The player at the start of grid `g`: `{:pos [x y] :angle 0}`."
  [g]
  {:pos (grid/start-position g) :angle 0})

(defn initial-state
  "The state the page starts with: the first built-in map (or `map-name`),
  the player at its start, every setting at its default
  (raycaster.settings/defaults: a 66 degree fan of 256 DDA rays, ...)."
  ([] (initial-state (ffirst maps/builtin)))
  ([map-name]
   (let [g (grid/parse (maps/text map-name) map-name)]
     (merge
      {:grid g :map-name map-name :map-text (maps/text map-name) :edited? false :edit-tiles nil
       :player (fresh-player g) :world (world/fresh g)
       :max-rays 4096
       :edit-tile "#" :paint nil :edit-walls? false
       :explain? false :tool :ray :zoom 1 :explain explain/fresh-explain
       :error nil}
      ;; every setting of raycaster.settings at its default (among them the
      ;; render scale, raycaster.scale, and the drawing threads, raycaster.parallel)
      settings/defaults))))

(defn set-fov
  "State with the FOV set to `fov` degrees, clamped to the limits."
  [state fov]
  (settings/put state :fov fov))

(defn set-rays
  "State with the ray count the user asks for set to `n`, rounded and
  clamped to 16 .. the number of screen columns (`:max-rays`) at the time."
  [state n]
  (settings/put state :rays n))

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

(def march-step
  "The march step, map units, the page casts a state with
  (raycaster.settings/page-march-step)."
  settings/page-march-step)

(defn set-step
  "State with the march step set to `s` map units, clamped to the limits."
  [state s]
  (settings/put state :step s))

(defn set-sensitivity
  "State turning `s` degrees per pixel of mouse or touch movement, clamped to
  the limits."
  [state s]
  (settings/put state :sensitivity s))

(defn set-method
  "State with the casting method `m` (a keyword of `raycaster.cast/methods`);
  unknown values leave the state as it is."
  [state m]
  (settings/put state :method m))

(defn set-projection
  "State with projection `p` (a keyword of `raycaster.camera/projections`)."
  [state p]
  (settings/put state :projection p))

(def floor-modes
  "How floor and ceiling are drawn: cast textures or flat gradients."
  (:choices (settings/entry :floor)))

(defn set-textures
  "State with textured walls on (true) or flat colours (false)."
  [state on?]
  (settings/put state :textures? on?))

(defn toggle-textures
  "State with the wall textures switched on or off."
  [state]
  (set-textures state (not (:textures? state))))

(defn set-floor
  "State with floor mode `m` (a keyword of `floor-modes`); unknown values
  leave the state as it is."
  [state m]
  (settings/put state :floor m))

(defn toggle-floor
  "State with the floor switched between textured and flat."
  [state]
  (set-floor state (if (= :textured (:floor state)) :flat :textured)))

(defn set-scale
  "State drawing the view at render scale `v`: `:auto` (held to the frame
  budget by raycaster.scale) or percent of the device pixels, rounded and
  clamped to raycaster.scale/limits."
  [state v]
  (settings/put state :scale v))

(defn set-threads
  "State drawing with `v` threads: `:auto` (as many as the cores suggest,
  raycaster.parallel/auto-threads) or a count, rounded and clamped to
  raycaster.settings/threads-limits (1: the page draws alone)."
  [state v]
  (settings/put state :threads v))

(defn set-fog
  "State with the fog on (true) or off (false)."
  [state on?]
  (settings/put state :fog? on?))

(defn set-fog-colour
  "State with the fog's colour `rgb` ([r g b], each rounded and clamped to
  0-255); anything else leaves the state as it is."
  [state rgb]
  (settings/put state :fog-colour rgb))

(defn set-overlay
  "State tinting the columns the meter finds wrong (true) or not."
  [state on?]
  (settings/put state :overlay? on?))

(def fog-distance
  "Where the fog is complete, map units (raycaster.render.plan/fog-distance)."
  plan/fog-distance)

(defn view-style
  "The view style of `state` (raycaster.render.plan/style) for a camera at
  `origin` [x y]."
  [state origin]
  (plan/style state origin))

(def max-distance
  "The longest ray worth casting for a state, map units
  (raycaster.render.plan/max-distance: the fog's reach, or infinite)."
  plan/max-distance)

(defn load-grid
  "State with grid `g`, parsed from `text` (called `name`), as the map and
  the player at its start, the error cleared."
  [state name text g]
  (assoc state :grid g :loaded-grid g :map-name name :map-text text :edited? false :edit-tiles nil
         :player (fresh-player g) :world (world/fresh g) :facing nil
         :explain explain/fresh-explain :error nil))

(defn load-map
  "State with the map parsed from `text` (called `name` in messages) and the
  player at its start, the error cleared. A map that does not parse leaves
  the current map and sets `:error` to the parse message."
  [state name text]
  (try
    (load-grid state name text (grid/parse text name))
    (catch :default e
      (assoc state :error (ex-message e)))))

(defn clear-error [state] (assoc state :error nil))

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

(defn cast-grid
  "The grid of `state` as the walks, the renderer and the collision see it:
  its doors at the world's open fractions (raycaster.world/cast-grid)."
  [state]
  (world/cast-grid (:world state) (:grid state)))

(defn use-door
  "State after the player uses what they face: the door they face within
  reach opens (raycaster.world/use-door); anything else changes nothing."
  [state]
  (let [{:keys [pos angle]} (:player state)]
    (update state :world #(world/use-door (world/align % (:grid state)) pos angle))))

(defn- with-facing
  "State with `:facing` `[pos angle grid k]`: k the door the player faces
  within reach (raycaster.world/facing-door) or nil, walked again only when
  the pose or the grid changed."
  [state]
  (let [{:keys [pos angle]} (:player state)
        g (:grid state)
        [fpos fangle fgrid] (:facing state)]
    (if (and (identical? g fgrid) (= pos fpos) (= angle fangle))
      state
      (assoc state :facing [pos angle g (world/facing-door g pos angle)]))))

(defn door-hint
  "A short hint when the player faces a door within reach that is closed or
  closing (the keys that open it), else nil."
  [state]
  (when-let [k (peek (:facing state))]
    (let [w (:world state)]
      (when (and (identical? (:grid state) (:base w))
                 (#{:closed :closing} (:phase (nth (:doors w) k nil))))
        "E / Space / tap: open the door"))))

(defn tick
  "State after `dt` seconds (clamped to `max-dt`) with `keys` held, a set of
  :forward :back :left :right :strafe-left :strafe-right, and the pointer
  intents of `raycaster.input/intents`: `turn` degrees to the right, applied
  at once, `move` a vector `[forward strafe]` of length at most 1 (longer
  is shortened), a fraction of walking speed added to the keys' (each axis
  capped at full speed), and `use?` (a tap: `use-door` first). The doors
  move first (raycaster.world/tick), then the player walks against them.
  FOV and rays change by key presses (`press`)."
  [state {:keys [dt keys turn move use?]}]
  (let [dt (clamp 0 max-dt (if (js/isFinite dt) dt 0))
        keys (or keys #{})
        [mf ms] (unit-capped move)
        state (cond-> (update state :world world/align (:grid state)) use? use-door)
        w (world/tick (:world state) dt (get-in state [:player :pos]))
        p (player/walk (world/cast-grid w (:grid state))
                       (update (:player state) :angle #(mod (+ % (finite turn)) 360))
                       {:forward (clamp -1 1 (+ (axis keys :forward :back) mf))
                        :strafe (clamp -1 1 (+ (axis keys :strafe-right :strafe-left) ms))
                        :turn (axis keys :right :left)
                        :dt dt :speed (:move speeds) :turn-speed (:turn speeds)})]
    (-> (assoc state :player p :world w)
        with-facing
        (explain/play dt))))

(def presses
  "What a key press does (the seed demo's keys; a held key repeats as the
  keyboard repeats it): I widens the FOV by 1 degree, O narrows it, K
  doubles the rays cast, L halves them (16 .. the column count); E and
  Space use the door faced (`use-door`)."
  {:use use-door
   :fov-wider #(set-fov % (inc (:fov %)))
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
