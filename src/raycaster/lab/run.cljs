(ns raycaster.lab.run
  "A Lab run as a value: the stages of raycaster.lab.plan, the one being
  measured (its task) and the figures of those done. `slice` advances it by
  one time slice; the panel calls it once a frame, the tests in a loop."
  (:require [raycaster.lab.measure :as measure]))

(defn start
  "A run of `stages` (raycaster.lab.plan/stages), nothing measured yet.
  Besides the stages, a run counts its work: `:slices`, `:rays` (cast by
  every task so far), `:max-slice-rays` (the most one slice cast) and
  `:max-overrun-rays` (the most a slice cast in the step that took it past
  its deadline)."
  [stages]
  {:stages stages :i 0 :task nil :done [] :slices 0
   :rays 0 :max-slice-rays 0 :max-overrun-rays 0})

(defn- work
  "A task's [rays cast so far, rays of its last step] (0 0 for a task
  that does not count them)."
  [task]
  (if-let [w (:work task)] (let [^js a (w)] [(aget a 0) (aget a 1)]) [0 0]))

(defn finished?
  "True when every stage of `run` is measured."
  [run]
  (>= (:i run) (count (:stages run))))

(defn slice
  "`run` advanced until `deadline` (a `performance.now` time, ms): the
  current stage's task goes on (made when the stage starts); a stage whose
  task finishes adds [stage figures] to `:done` and the next one starts, as
  long as time is left; one task call at least, even past the deadline. Tasks keep their own scratch (see
  raycaster.lab.measure), so the old value of a run must not be reused."
  [run deadline]
  (let [end (fn [r rays last]
              ;; the slice's work: its rays, and its last step's when it ended late
              (-> r (update :rays + rays) (update :max-slice-rays max rays)
                  (update :max-overrun-rays max (if (>= (measure/now) deadline) last 0))))]
    (loop [r (update run :slices inc) first? true rays 0 last 0]
      ;; one task call at least, however late: every slice progresses
      (if (or (finished? r) (and (not first?) (>= (measure/now) deadline)))
        (end r rays last)
        (let [stage (nth (:stages r) (:i r))
              task (or (:task r) ((:make stage)))
              [before] (work task)
              done? ((:advance! task) deadline)
              [after step] (work task)
              rays (+ rays (- after before))]
          (if done?
            (recur (-> r (update :done conj [stage ((:result task))])
                       (update :i inc) (assoc :task nil))
                   false rays step)
            (end (assoc r :task task) rays step)))))))

(defn fraction
  "How much of `run` is done, 0 to 1 (stages count alike)."
  [run]
  (let [n (count (:stages run))]
    (if (zero? n)
      1
      (min 1 (/ (+ (:i run) (if-let [t (:task run)] ((:fraction t)) 0)) n)))))

(defn stage-name
  "The name of the stage being measured, or nil when finished."
  [run]
  (when-not (finished? run) (:name (nth (:stages run) (:i run)))))
