(ns raycaster.input
  "Mouse and touch as data: a pure model of the pointers held on the view,
  and the intents they make for `raycaster.state/tick` (a turn in degrees, a
  move vector). The page's listeners (main.cljs) only feed events in; every
  distance here is in CSS pixels of the view.")

(def stick
  "The virtual stick of a touch on the left half of the view, CSS pixels:
  drags shorter than `:dead-zone` do not move, drags of `:radius` or longer
  move at full walking speed."
  {:dead-zone 8 :radius 60})

(def empty-input
  "No pointer held, no turn waiting. `:pointers` maps a pointer id to
  `{:role :stick|:turn, :start [x y], :at [x y]}`; `:turn-px` is the
  horizontal movement, pixels, not yet turned into a tick's turn."
  {:pointers {} :turn-px 0})

(defn- finite [x] (if (and (number? x) (js/isFinite x)) x 0))

(defn stick-vector
  "The move vector `[forward strafe]` of a stick dragged by (dx, dy) CSS
  pixels (y grows down, so dragging up walks forward; strafe 1 = to the
  right). Its length is 0 inside the dead zone, then grows linearly to 1 at
  the stick's radius and stays 1 beyond: it never exceeds 1."
  ([dx dy] (stick-vector dx dy stick))
  ([dx dy {:keys [dead-zone radius]}]
   (let [dx (finite dx) dy (finite dy)
         len (js/Math.hypot dx dy)]
     (if (<= len dead-zone)
       [0 0]
       (let [m (/ (min 1 (/ (- len dead-zone) (- radius dead-zone))) len)]
         [(* m (- dy)) (* m dx)])))))

(defn turn-degrees
  "The turn, degrees (positive = to the right), of a horizontal movement of
  `dx` pixels at `sensitivity` degrees per pixel; 0 for non-finite input."
  [dx sensitivity]
  (* (finite dx) (finite sensitivity)))

(defn press
  "`input` with pointer `id` pressed at (x, y) on a view `width` pixels wide.
  A touch on the left half is the stick, on the right half it turns; a mouse
  (`kind` :mouse) drag always turns."
  [input id kind x y width]
  (let [role (if (and (= kind :touch) (< x (/ width 2))) :stick :turn)]
    (assoc-in input [:pointers id] {:role role :start [x y] :at [x y]})))

(defn drag
  "`input` with pointer `id` moved to (x, y); a turning pointer adds its
  horizontal movement to `:turn-px`. Pointers not pressed are ignored."
  [input id x y]
  (if-let [{:keys [role at]} (get-in input [:pointers id])]
    (cond-> (assoc-in input [:pointers id :at] [x y])
      (= role :turn) (update :turn-px + (finite (- x (first at)))))
    input))

(defn look
  "`input` after a mouse movement of `dx` pixels under pointer lock."
  [input dx]
  (update input :turn-px + (finite dx)))

(defn release
  "`input` without pointer `id`."
  [input id]
  (update input :pointers dissoc id))

(defn release-all
  "`input` with no pointer held (the window lost focus); a pending turn stays."
  [input]
  (assoc input :pointers {}))

(defn intents
  "What the held pointers ask of the next tick, at `sensitivity` degrees per
  pixel: `{:turn degrees :move [forward strafe]}`, the move from the first
  stick held (length at most 1), `[0 0]` without one."
  [input sensitivity]
  (let [st (some (fn [[_ p]] (when (= :stick (:role p)) p))
                 (sort-by key (:pointers input)))
        [sx sy] (:start st) [ax ay] (:at st)]
    {:turn (turn-degrees (:turn-px input) sensitivity)
     :move (if st (stick-vector (- ax sx) (- ay sy)) [0 0])}))

(defn consume
  "`input` once a tick has taken its intents: the pending turn is spent, held
  pointers stay."
  [input]
  (assoc input :turn-px 0))

;; --- keys --------------------------------------------------------------------

(def control-keys
  "KeyboardEvent.code of the keys a focused control uses itself (a slider's
  arrows, a dropdown's arrows, a button's Space and Enter)."
  #{"ArrowUp" "ArrowDown" "ArrowLeft" "ArrowRight" "Home" "End" "PageUp" "PageDown"
    "Space" "Enter" "NumpadEnter" "Tab"})

(defn key-goes-to
  "Who takes key `code` (a KeyboardEvent.code): `:page` (its keys act and
  the control's own use of the key is prevented) or `:control`. `focus`
  says what has the keyboard focus: nil (nothing, or the view), `:pointer`
  (a control focused by a click or touch: its use was a pointer's, so every
  game key acts at once), `:keyboard` (a control reached with Tab: it keeps
  the keys it uses, `control-keys`; the page's letters still act) or
  `:text` (a field one types into: it keeps every key but Escape)."
  [code focus]
  (case focus
    :keyboard (if (control-keys code) :control :page)
    :text (if (= code "Escape") :page :control)
    :page))
