(ns raycaster.state.explain
  "The explain mode's pure updaters on the application state
  (raycaster.state): the explained ray, the shown step, playing the trace,
  the top-down view's zoom and tool, a stability case shown."
  (:require [raycaster.grid :as grid]
            [raycaster.player :as player]))

(def zoom-limits
  "The top-down view's zoom range."
  [1 8])

(defn- clamp [lo hi x] (max lo (min hi x)))

(def fresh-explain
  "The explained ray before the user picks one: the middle column of the
  view. `:ray` is `{:column u}` (u in [0, 1), the fraction of the view's
  width) or `{:origin [x y] :dir [dx dy]}` (map units, any non-zero
  length); `:step` the shown step, 1-based, nil for the last; `:count` the
  trace's step count, kept by `sync-trace`; `:pinned?` true when a click
  fixed the column, so hovering no longer moves it; `:note` a line shown
  above the step's words (which failing ray this is)."
  {:ray {:column 0.5} :step nil :count 0 :playing? false :play-acc 0 :pinned? false :note nil})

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
  (let [[lo hi] zoom-limits]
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

(defn play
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
        (assoc :grid grid :loaded-grid grid :map-name label :map-text (grid/to-text grid) :edited? false :edit-tiles nil
               :player {:pos pos :angle angle} :error nil :explain? true)
        (explain-ray origin dir step)
        (assoc-in [:explain :note] note))))
