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

(def tap
  "A tap (a touch that uses the door faced, raycaster.state/use-door): a
  touch lifted within `:ms` milliseconds of its press that never moved
  more than `:slop` CSS pixels from where it was pressed (not a drag)."
  {:ms 300 :slop 8})

(def empty-input
  "No pointer held, no turn waiting, no tap. `:pointers` maps a pointer id
  to `{:role :stick|:turn, :kind :mouse|:touch, :start [x y], :at [x y],
  :t ms, :moved px}` (`:t` the press's time, `:moved` the farthest it went
  from its start); `:turn-px` is the horizontal movement, pixels, not yet
  turned into a tick's turn; `:taps` the taps not yet used by a tick."
  {:pointers {} :turn-px 0 :taps 0})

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
  "`input` with pointer `id` pressed at (x, y) on a view `width` pixels wide,
  at time `t` (ms, the event's; default 0). A touch on the left half is the
  stick, on the right half it turns; a mouse (`kind` :mouse) drag always
  turns."
  ([input id kind x y width] (press input id kind x y width 0))
  ([input id kind x y width t]
   (let [role (if (and (= kind :touch) (< x (/ width 2))) :stick :turn)]
     (assoc-in input [:pointers id] {:role role :kind kind :start [x y] :at [x y]
                                     :t (finite t) :moved 0}))))

(defn drag
  "`input` with pointer `id` moved to (x, y); a turning pointer adds its
  horizontal movement to `:turn-px`. Pointers not pressed are ignored."
  [input id x y]
  (if-let [{:keys [role at start]} (get-in input [:pointers id])]
    (let [[sx sy] start]
      (cond-> (-> (assoc-in input [:pointers id :at] [x y])
                  (update-in [:pointers id :moved] max (js/Math.hypot (finite (- x sx)) (finite (- y sy)))))
        (= role :turn) (update :turn-px + (finite (- x (first at))))))
    input))

(defn look
  "`input` after a mouse movement of `dx` pixels under pointer lock."
  [input dx]
  (update input :turn-px + (finite dx)))

(defn tap?
  "True when pointer `p` (of `:pointers`) lifted at time `t` (ms) is a tap
  (see `tap`): a touch, held less than `(:ms tap)`, never dragged past
  `(:slop tap)` pixels."
  [p t]
  (boolean (and p (= :touch (:kind p)) (number? t) (js/isFinite t)
                (< (- t (:t p)) (:ms tap)) (<= (:moved p) (:slop tap)))))

(defn release
  "`input` without pointer `id`; lifted at time `t` (ms: a pointer lifted,
  not cancelled) a touch that was a tap (`tap?`) counts in `:taps`."
  ([input id] (update input :pointers dissoc id))
  ([input id t]
   (cond-> (update input :pointers dissoc id)
     (tap? (get-in input [:pointers id]) t) (update :taps (fnil inc 0)))))

(defn release-all
  "`input` with no pointer held (the window lost focus); a pending turn stays."
  [input]
  (assoc input :pointers {}))

(defn intents
  "What the held pointers ask of the next tick, at `sensitivity` degrees per
  pixel: `{:turn degrees :move [forward strafe]}`, the move from the first
  stick held (length at most 1), `[0 0]` without one; `:use?` true when a
  tap waits (raycaster.state/tick then uses the door faced)."
  [input sensitivity]
  (let [st (some (fn [[_ p]] (when (= :stick (:role p)) p))
                 (sort-by key (:pointers input)))
        [sx sy] (:start st) [ax ay] (:at st)]
    {:turn (turn-degrees (:turn-px input) sensitivity)
     :move (if st (stick-vector (- ax sx) (- ay sy)) [0 0])
     :use? (pos? (:taps input 0))}))

(defn consume
  "`input` once a tick has taken its intents: the pending turn and taps are
  spent, held pointers stay."
  [input]
  (assoc input :turn-px 0 :taps 0))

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
