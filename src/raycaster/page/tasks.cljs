(ns raycaster.page.tasks
  "Long jobs on the page's main thread, cut into slices that run one per
  task, so the browser draws frames between them: reading a map file,
  writing a big map's text, building the stability families, the
  failing-ray search. One helper, `slices!`, runs them all.")

(defn next-task
  "A promise resolved from a fresh task (after the browser has had the
  chance to draw a frame)."
  []
  (js/Promise. (fn [ok _] (js/setTimeout ok 0))))

(defn slices!
  "Runs a job from value `init` one slice per task: a slice calls `(step
  x)` for the job's next value while `(done? x)` is false and `budget-ms`
  lasts (at least one step a slice; without a budget, one), then
  `(progress x)` when given. The first slice runs now (or from the next
  task with `later?`), the next ones each from a fresh task; at the end
  `(finish x)`. A step that throws ends the job: `(fail e)` when given,
  else the error is thrown in its task. Returns nil."
  [{:keys [init step done? budget-ms progress finish fail later?]}]
  (letfn [(slice [x]
            (try
              (let [t0 (js/performance.now)
                    x (loop [x (step x)]
                        (if (and budget-ms (not (done? x)) (< (- (js/performance.now) t0) budget-ms))
                          (recur (step x))
                          x))]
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
