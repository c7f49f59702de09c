(ns raycaster.page.tasks
  "Long jobs on the page's main thread, cut into slices that run one per
  task, so the browser draws frames between them: reading a map file,
  writing a big map's text, building the stability families, the
  failing-ray search. One helper, `slices!`, runs them all, and counts
  each slice's work (raycaster.page.core/work-counts)."
  (:require [raycaster.page.core :as core]))

(defn next-task
  "A promise resolved from a fresh task (after the browser has had the
  chance to draw a frame)."
  []
  (js/Promise. (fn [ok _] (js/setTimeout ok 0))))

(defn slices!
  "Runs a job from value `init` one slice per task: a slice calls `(step
  x)` for the job's next value while `(done? x)` is false, `budget-ms`
  lasts and it has taken fewer than `max-steps` steps (at least one step a
  slice; without a budget, one), then `(progress x)` when given. The first
  slice runs now (or from the next task with `later?`), the next ones each
  from a fresh task; at the end `(finish x)`. A step that throws ends the
  job: `(fail e)` when given, else the error is thrown in its task. With
  `:work [k f]`, each slice's work `(f x-before x-after)` (in the job's own
  units) is counted under `k` (raycaster.page.core/counted!): `max-steps`
  bounds it whatever the machine's speed, the budget only on a slow one.
  Returns nil."
  [{:keys [init step done? budget-ms max-steps progress finish fail later? work]}]
  (letfn [(slice [x0]
            (try
              (let [t0 (js/performance.now)
                    x (loop [x (step x0) k 1]
                        (if (and budget-ms (not (done? x)) (< (- (js/performance.now) t0) budget-ms)
                                 (or (nil? max-steps) (< k max-steps)))
                          (recur (step x) (inc k))
                          x))]
                (when-let [[k f] work] (core/counted! k (f x0 x)))
                (if (done? x)
                  (finish x)
                  (do (when progress (progress x))
                      (js/setTimeout #(slice x) 0))))
              (catch :default e
                (if fail (fail e) (throw e)))))
          (start [x]
            (if (done? x) (finish x) (slice x)))]
    (if later?
      (js/setTimeout #(start init) 0)
      (start init))
    nil))
