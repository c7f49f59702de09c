(ns raycaster.world
  "The world's moving parts: every door's open fraction and motion, as pure
  updaters. Time comes in as data (seconds), the player's use of a door as
  a call (`use-door`, from a key press or a tap).

  A world is `{:cells c :doors v :active s :base g :grid cg}`: `c` the door
  cells (raycaster.grid/door-cells) it is aligned with; `v` a vector, one
  entry per door in that order, `{:f :phase :wait}` (open fraction 0 to 1;
  phase `:closed`, `:opening`, `:open` or `:closing`; seconds left before an
  open door starts closing); `s` the sorted set of the positions of the
  doors not closed (the only ones a tick looks at); `g` the grid the world
  was last aligned with and `cg` that grid with the doors' open fractions
  (raycaster.door/with-open-fractions), what the walks, the renderer and
  the collision see: rebuilt only when a fraction changes, `g` itself while
  every door is closed.

  A door opens in `(:open-seconds timing)`, stays open `(:close-delay
  timing)` seconds, then closes as fast, unless the player's footprint or
  a thing is in its cell: then it waits open, and a closing door opens
  again (the leaf never closes onto the player)."
  (:require [raycaster.cast :as cast]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.player :as player]))

(def timing
  "Seconds a door takes to open (and to close), seconds it stays open, and
  the reach, map units: how near the player must be to a leaf to open it."
  {:open-seconds 1 :close-delay 4 :reach 1.5})

(def ^:private closed {:f 0 :phase :closed :wait 0})

(defn fresh
  "The world of `grid` with every door closed."
  [grid]
  (let [cells (grid/door-cells grid)]
    {:cells cells :doors (vec (repeat (.-length cells) closed)) :active (sorted-set)
     :base grid :grid grid}))

(defn- fractions-grid
  "`grid` with the open fractions of `doors` (its cast grid): `grid` itself
  when every door is closed."
  [grid doors active]
  (if (empty? active)
    grid
    (door/with-open-fractions grid (fn [k] (:f (nth doors k))))))

(defn align
  "`world` for `grid`: the same world when it was aligned with `grid`
  already; else its doors kept by cell where `grid` still has a door there
  (an edit elsewhere leaves every door as it was), new doors closed, and
  the cast grid remade. A nil world is `fresh`."
  [world grid]
  (cond
    (nil? world) (fresh grid)
    (identical? grid (:base world)) world
    :else
    (let [cells (grid/door-cells grid)
          old-cells (:cells world)
          doors (if (identical? cells old-cells)
                  (:doors world)
                  (let [w (:width grid) old-w (:width (:base world))]
                    (mapv (fn [c]
                            (let [k (grid/door-index (:base world) (mod c w) (quot c w))]
                              (if (and (>= k 0) (== w old-w)) (nth (:doors world) k) closed)))
                          (array-seq cells))))
          active (into (sorted-set) (keep-indexed (fn [k d] (when (not= :closed (:phase d)) k))) doors)]
      {:cells cells :doors doors :active active :base grid
       :grid (fractions-grid grid doors active)})))

(defn cast-grid
  "The grid the walks, the renderer and the collision see for `grid`: with
  `world`'s open fractions when the world is aligned with `grid`, else
  `grid` itself (every door closed)."
  [world grid]
  (if (and world (identical? grid (:base world))) (:grid world) grid))

(defn occupied?
  "True when door cell (cx, cy) holds the player's footprint (centred at
  `pos`, map units) or a thing: a door waits open then."
  [grid [x y] cx cy]
  (let [r player/radius]
    (or (and (< (- x r) (inc cx)) (> (+ x r) cx) (< (- y r) (inc cy)) (> (+ y r) cy))
        (some? (grid/thing-at grid cx cy)))))

(defn- step-door
  "Door `d` in cell (cx, cy) after `dt` seconds, `busy?` true when its cell
  is occupied."
  [{:keys [f phase wait] :as d} dt busy?]
  (let [{:keys [open-seconds close-delay]} timing
        speed (/ dt open-seconds)]
    (case phase
      :opening (let [f (min 1 (+ f speed))]
                 (if (>= f 1) {:f 1 :phase :open :wait close-delay} (assoc d :f f)))
      :open (let [wait (max 0 (- wait dt))]
              (if (and (<= wait 0) (not busy?)) (assoc d :phase :closing :wait 0) (assoc d :wait wait)))
      :closing (if busy?
                 (assoc d :phase :opening)
                 (let [f (max 0 (- f speed))]
                   (if (<= f 0) closed (assoc d :f f))))
      d)))

(defn tick
  "`world` (aligned with its grid) after `dt` seconds with the player at
  `pos` (map units): each door not closed moves on (see the namespace
  docstring); the cast grid is remade only when a fraction changed. The
  same world when every door is closed."
  [world dt pos]
  (if (empty? (:active world))
    world
    (let [g (:base world) w (:width g) cells (:cells world)
          [doors active moved?]
          (reduce (fn [[doors active moved?] k]
                    (let [c (aget cells k)
                          d (nth doors k)
                          d' (step-door d dt (occupied? g pos (mod c w) (quot c w)))]
                      [(assoc doors k d')
                       (if (= :closed (:phase d')) (disj active k) active)
                       (or moved? (not= (:f d) (:f d')))]))
                  [(:doors world) (:active world) false]
                  (:active world))]
      (assoc world :doors doors :active active
             :grid (if moved? (fractions-grid g doors active) (:grid world))))))

(defn leaf-distance
  "The distance, map units, from `pos` to the closed leaf of the door in
  cell (cx, cy) with tile code `t` (its whole segment on the mid-plane)."
  [t cx cy [x y]]
  (if (== t grid/door-x-code)
    (js/Math.hypot (- x (+ cx 0.5)) (- y (max cy (min (inc cy) y))))
    (js/Math.hypot (- y (+ cy 0.5)) (- x (max cx (min (inc cx) x))))))

(defn facing-door
  "The position k (in raycaster.grid/door-cells) of the door the player at
  `pos` facing `angle` degrees can use, or nil: the door of the cell they
  stand in, else of the first cell that is not empty along the view's
  centre ray (the cells the DDA walk enters, from its recorded steps, no
  further than the reach and a cell: a door is found whether the ray
  would meet its leaf or pass its open part), when its leaf is within
  `(:reach timing)`."
  [grid [x y :as pos] angle]
  (let [reach (:reach timing)
        in-reach (fn [cx cy]
                   (let [t (grid/tile grid cx cy)]
                     (when (and t (grid/door-code? t) (<= (leaf-distance t cx cy pos) reach))
                       (grid/door-index grid cx cy))))
        cx (js/Math.floor x) cy (js/Math.floor y)]
    (if (and (grid/in-bounds? grid cx cy) (grid/door-code? (grid/tile grid cx cy)))
      (grid/door-index grid cx cy)
      ;; the cells the DDA walk enters, in order (its recorded steps: the
      ;; walk the renderer runs), up to the first that is not empty
      (let [[dx dy] (player/heading angle)
            b (cast/ray-buffer 1)
            cap (+ 4 (* 2 (js/Math.ceil (inc reach))))
            rec (cast/step-buffer cap)]
        (aset (.-dir-x b) 0 dx)
        (aset (.-dir-y b) 0 dy)
        (aset (.-corr b) 0 1)
        (cast/cast-traced! b 0 grid x y :dda 0.01 (inc reach) rec)
        (loop [k 1]
          (when (<= k (min cap (cast/step-count rec)))
            (let [[nx ny] (:next-cell (cast/read-step rec :dda k))
                  t (grid/tile grid nx ny)]
              (cond (nil? t) nil
                    (zero? t) (recur (inc k))
                    :else (in-reach nx ny)))))))))

(defn use-door
  "`world` after the player at `pos` facing `angle` degrees uses what they
  face: the door of `facing-door` (on the world's grid) opens when it is
  closed or closing; an open door stays open `(:close-delay timing)` from
  now. Anything else leaves the world as it is."
  [world pos angle]
  (if-let [k (facing-door (:base world) pos angle)]
    (let [d (nth (:doors world) k)]
      (assoc world
             :doors (assoc (:doors world) k
                           (case (:phase d)
                             (:closed :closing) (assoc d :phase :opening)
                             :open (assoc d :wait (:close-delay timing))
                             d))
             :active (conj (:active world) k)))
    world))

(defn door-states
  "Every door of `world` as `{:cell [x y] :open f :phase p}`, in cell
  order (for the page's debug state)."
  [world]
  (let [w (:width (:base world))]
    (map-indexed (fn [k {:keys [f phase]}]
                   (let [c (aget (:cells world) k)]
                     {:cell [(mod c w) (quot c w)] :open f :phase phase}))
                 (:doors world))))
