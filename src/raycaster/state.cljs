(ns raycaster.state
  "The application state, its settings (view, method, projection, the map
  loaded) and the pure updaters that change them, the clock (`tick`) and the
  camera. The map editor's updaters are in raycaster.state.editor, the
  explain mode's in raycaster.state.explain. Controls, keys and time come
  in as data; every updater clamps what it is given."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.player :as player]
            [raycaster.state.explain :as explain]))

(def limits
  "Ranges of the numeric settings: FOV in degrees, rays per frame, march step
  in map units, mouse and touch turning in degrees per pixel."
  {:fov [20 170] :rays [16 4096] :step [0.001 1] :zoom explain/zoom-limits :sensitivity [0.05 1]})

(defn clamp [lo hi x] (max lo (min hi x)))

(defn fresh-player
  "The player at the start of grid `g`: `{:pos [x y] :angle 0}`."
  [g]
  {:pos (grid/start-position g) :angle 0})

(defn initial-state
  "The state the page starts with: the first built-in map (or `map-name`),
  the player at its start, a 66 degree fan of 256 DDA rays, turning 0.2
  degrees per pixel of mouse or touch movement."
  ([] (initial-state (ffirst maps/builtin)))
  ([map-name]
   (let [g (grid/parse (maps/text map-name) map-name)]
     {:grid g :map-name map-name :map-text (maps/text map-name) :edited? false :edit-tiles nil
      :player (fresh-player g)
      :fov 66 :rays 256 :max-rays 4096
      :method registry/default-method :step 0.05 :projection :fan :fog? true :overlay? false
      :textures? true :floor :textured
      :edit-tile "#" :paint nil :edit-walls? false
      :explain? false :tool :ray :zoom 1 :explain explain/fresh-explain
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

(defn- auto-or-count
  "State with setting `k` set to `v`: `:auto`, or a finite number rounded
  and clamped to `lo`..`hi`; any other `v` leaves the state as it is."
  [state k lo hi v]
  (cond
    (= :auto v) (assoc state k :auto)
    (and (number? v) (js/isFinite v)) (assoc state k (clamp lo hi (js/Math.round v)))
    :else state))

(defn set-scale
  "State drawing the view at render scale `v`: `:auto` (held to the frame
  budget by raycaster.scale) or percent of the device pixels, rounded and
  clamped to raycaster.scale/limits (25-100)."
  [state v]
  (auto-or-count state :scale 25 100 v))

(defn set-threads
  "State drawing with `v` threads: `:auto` (as many as the cores suggest,
  raycaster.parallel/auto-threads) or a count, rounded and clamped to 1-8
  (1: the page draws alone)."
  [state v]
  (auto-or-count state :threads 1 8 v))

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
    (/ fog-distance ((:edge-correction (camera/projection (:projection state))) (:fov state)))
    js/Infinity))

(defn load-grid
  "State with grid `g`, parsed from `text` (called `name`), as the map and
  the player at its start, the error cleared."
  [state name text g]
  (assoc state :grid g :loaded-grid g :map-name name :map-text text :edited? false :edit-tiles nil
         :player (fresh-player g) :explain explain/fresh-explain :error nil))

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
        (explain/play dt))))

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
