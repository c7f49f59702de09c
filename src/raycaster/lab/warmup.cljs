(ns raycaster.lab.warmup
  "The warm-up rule of every timed measurement (raycaster.lab.measure, the
  bench's frames and comparisons): before its samples, a timed function
  runs untimed in rounds until its time per unit of work settles, so that
  no sample times code the engine is still compiling. A round is whole
  units of work (a pass over the views, a frame, a call) lasting at least
  `:round-ms`; the code has settled when two consecutive rounds' times per
  unit agree within `:tolerance` (relative to the smaller), after at least
  `:min-rounds` rounds; the warm-up ends there, or after `:max-rounds`
  rounds however the times go (then `:settled` is false). The quick and
  full forms share the rule: the quick one times fewer samples, it does
  not warm up less.

  Pure: `add-round` folds one round's time into a warm-up value; `warm-up!`
  drives a function with a clock passed in (the tests pass a fake one).")

(def rule
  "The warm-up rule of every measurement: rounds of at least `:round-ms` ms,
  at least `:min-rounds` and at most `:max-rounds` of them, settled when
  two consecutive rounds' times per unit agree within `:tolerance`
  (relative)."
  {:tolerance 0.1 :min-rounds 2 :max-rounds 40 :round-ms 4})

(defn agree?
  "True when the positive times `a` and `b` are within `tolerance` of each
  other, relative to the smaller."
  [a b tolerance]
  (<= (js/Math.abs (- a b)) (* tolerance (js/Math.min a b))))

(defn start
  "A warm-up with no round run yet."
  []
  {:rounds 0 :per-unit [] :settled false :ms 0})

(defn add-round
  "Warm-up `w` after one more round of `units` units (positive) lasting
  `ms` (ms; a round too quick for the clock, 0 ms, counts as 1 us):
  `:rounds` counts the rounds, `:per-unit` holds every round's ms per unit
  (the first ones cold), `:ms` their sum, `:settled` whether this round
  and the previous one agree under `r` (a rule like `rule`)."
  [w units ms r]
  (let [t (/ (js/Math.max ms 0.001) units)
        prev (peek (:per-unit w))
        n (inc (:rounds w))]
    (-> w
        (assoc :rounds n :ms (+ (:ms w) ms))
        (update :per-unit conj t)
        (assoc :settled (boolean (and prev (>= n (:min-rounds r)) (agree? prev t (:tolerance r))))))))

(defn done?
  "True when warm-up `w` is over under rule `r`: settled, or out of rounds."
  [w r]
  (or (:settled w) (>= (:rounds w) (:max-rounds r))))

(defn warm-up!
  "Warms `f` (a thunk, one unit of work a call) up under rule `r` with the
  clock `now` (a thunk of ms): rounds of calls lasting at least
  `:round-ms`, until `done?`. Returns the warm-up (`add-round`'s value);
  its last `:per-unit` is the settled ms per call."
  ([f now] (warm-up! f now rule))
  ([f now r]
   (loop [w (start)]
     (if (done? w r)
       w
       (let [t0 (now)
             ;; calls until the round has lasted round-ms (bounded: a clock
             ;; that does not move ends the round after 1e6 calls)
             [k dt] (loop [k 1]
                      (f)
                      (let [dt (- (now) t0)]
                        (if (or (>= dt (:round-ms r)) (>= k 1000000))
                          [k dt]
                          (recur (inc k)))))]
         (recur (add-round w k dt r)))))))

(defn summary
  "Warm-up `w` as results data: `{:rounds :settled :ms :per-unit-ms}`, the
  ms per unit of every round."
  [w]
  {:rounds (:rounds w) :settled (:settled w) :ms (:ms w) :per-unit-ms (:per-unit w)})
