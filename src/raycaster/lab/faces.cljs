(ns raycaster.lab.faces
  "`:faces` beside `:dda`, frame by frame, on one scene (a map and camera
  poses) at each of several column counts: the walks per frame `:faces`
  needed, each method's cast time per frame (`raycaster.cast/cast-all!` on
  rays aimed once under the plane projection) in rounds of alternating
  order, and whether every column of its frames equals dda's (length,
  point, cell, tile, side, steps, a leaf's u, to the bit:
  `first-difference`, the unit tests' comparison too). One measurement for
  both users: the Lab times the current map and pose with it, sliced
  across frames (a task of raycaster.lab.measure's kind), and
  bench/faces_compare.js every built-in and generated map under Node
  (`row`)."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.faces :as faces]
            [raycaster.lab.measure :as measure]))

(def columns "The column counts compared." [256 1024 1920 3840])

(defn first-difference
  "The first column where RayBuffers `a` (faces's) and `b` (dda's) differ
  in any output slot, as `{:column :field :faces :dda}`; nil when every
  slot is equal (the same doubles, NaN matching NaN, the same integers)."
  [^cast/RayBuffer a ^cast/RayBuffer b]
  (let [fields [["len" #(.-len ^cast/RayBuffer %)] ["dist" #(.-dist ^cast/RayBuffer %)]
                ["hit-x" #(.-hit-x ^cast/RayBuffer %)] ["hit-y" #(.-hit-y ^cast/RayBuffer %)]
                ["cell-x" #(.-cell-x ^cast/RayBuffer %)] ["cell-y" #(.-cell-y ^cast/RayBuffer %)]
                ["tile" #(.-tile ^cast/RayBuffer %)] ["side" #(.-side ^cast/RayBuffer %)]
                ["steps" #(.-steps ^cast/RayBuffer %)] ["door-u" #(.-door-u ^cast/RayBuffer %)]]]
    (first (for [i (range (.-n a))
                 [nm f] fields
                 :let [x (aget (f a) i) y (aget (f b) i)]
                 :when (not (or (== x y) (and (js/isNaN x) (js/isNaN y))))]
             {:column i :field nm :faces x :dda y}))))

(defn- setup
  "The buffers and counts of `grid` seen from `cams` at `n` columns: a
  buffer per pose for the timed frames, dda's answer per pose, the walks
  `:faces` needed and the frames where it differs from dda."
  [grid cams n]
  (let [aim #(camera/aim! (cast/ray-buffer n) % :plane)
        bufs (mapv aim cams)
        refs (mapv aim cams)
        _ (doseq [[cam ^cast/RayBuffer rb] (map vector cams refs)]
            (let [[x y] (:pos cam)] (cast/cast-all! rb grid x y :dda 0.01 js/Infinity)))
        walks (mapv (fn [cam buf]
                      (let [[x y] (:pos cam)]
                        (cast/cast-all! buf grid x y :faces 0.01 js/Infinity)
                        (faces/frame-stats)))
                    cams bufs)]
    {:bufs bufs
     :walks (/ (reduce + (map :walked walks)) (count walks))
     :walks-max (apply max (map :walked walks))
     :scanned (/ (reduce + (map :scanned walks)) (count walks))
     :dda-steps (/ (reduce + (for [^cast/RayBuffer rb refs] (areduce (.-steps rb) i acc 0 (+ acc (aget (.-steps rb) i)))))
                   (count refs))
     :differing-frames (count (keep (fn [[a b]] (first-difference a b)) (map vector bufs refs)))}))

(defn- jobs
  "The jobs of one column count, in order: its setup, a batch of `reps`
  frames a method untimed (warm-up), then `rounds` rounds of one timed
  batch a method, the order alternating."
  [reps rounds]
  (concat [[:setup] [:batch :dda nil] [:batch :faces nil]]
          (for [k (range rounds), m (if (even? k) [:dda :faces] [:faces :dda])]
            [:batch m k])))

(def max-batch-growth
  "The most a batch grows past `reps` frames to last `min-ms`: a bound on
  the work when the clock is too coarse to see a frame."
  1000)

(defn batch-frames
  "Frames a timed batch holds: `reps`, or more so that it lasts `min-ms`
  (nil: `reps`) by the untimed warm-up batch of `reps` frames that took
  `warm-ms` (a clock too coarse to see it counts it as 1 us a frame), at
  most `max-batch-growth` times `reps`."
  [reps min-ms warm-ms]
  (if-not min-ms
    reps
    (let [per-frame (js/Math.max 0.001 (/ warm-ms reps))]
      (js/Math.min (* reps max-batch-growth) (js/Math.max reps (js/Math.ceil (/ min-ms per-frame)))))))

(defn task
  "A task (raycaster.lab.measure's kind: `:advance!` `(fn [deadline])`,
  true when done; `:fraction`; `:result`; `:work`) measuring `grid` from the poses
  `cams` ({:pos :angle :fov}) at each of `cols` column counts (default
  `columns`): `reps` frames a batch (more when `min-ms` is given: a timed
  batch lasts that long, `batch-frames`, sized by each method's warm-up
  batch), `rounds` timed batches a method, timed by `now` (a thunk, ms).
  A step is a setup or as many frames of a batch as `chunk-rays` rays
  allow (one frame at least; the whole batch without `chunk-rays`): a
  batch's time is the sum of its steps'; `:advance!` takes steps until its
  deadline (by `now`), one at least. `:result` gives `{:rows [...]}`, a row per column
  count: `{:map :width :height :columns :dda-ms :faces-ms :ratio :walks
  :walks-max :scanned :dda-steps :differing-frames}`, ms per frame the
  median over the rounds, `:ratio` the median of the rounds' faces/dda."
  [grid cams {:keys [reps rounds now chunk-rays cols min-ms]}]
  (let [cols (vec (or cols columns))
        todo-jobs (vec (jobs reps rounds))
        ;; deliberate mutation: the task's place and its sums (a task is
        ;; stepped by one run at a time)
        ^js st #js {:c 0 :j 0 :frames 0 :ms 0 :rays 0 :last 0 :scene nil :times #js {} :sizes #js {}}
        rows (volatile! [])
        frames-a-step (fn [n] (max 1 (js/Math.floor (/ (or chunk-rays js/Infinity) (* n (count cams))))))
        finish-count! (fn [n]
                        (let [scene (.-scene st)
                              times (.-times st)
                              rs (for [k (range rounds)]
                                   {:dda (aget times (str "dda " k)) :faces (aget times (str "faces " k))})]
                          (vswap! rows conj
                                  (merge {:map (:name grid) :width (:width grid) :height (:height grid) :columns n
                                          :batch-frames {:dda (aget (.-sizes st) "dda") :faces (aget (.-sizes st) "faces")}
                                          :dda-ms (:median (measure/stats (map :dda rs))) :faces-ms (:median (measure/stats (map :faces rs)))
                                          :ratio (:median (measure/stats (map #(/ (:faces %) (:dda %)) rs)))}
                                         (dissoc scene :bufs)))))]
    {:advance!
     (fn [deadline]
      ;; steps until the deadline (`now`'s time, ms), one at least: every slice progresses
      (loop []
       (let [n (nth cols (.-c st))
             [kind m k] (nth todo-jobs (.-j st))
             next-job! (fn []
                         (set! (.-j st) (inc (.-j st)))
                         (when (>= (.-j st) (count todo-jobs))
                           (finish-count! n)
                           (set! (.-c st) (inc (.-c st)))
                           (set! (.-j st) 0)
                           (set! (.-times st) #js {})
                           (set! (.-sizes st) #js {})))]
         (if (= kind :setup)
           (do (set! (.-scene st) (setup grid cams n))
               (set! (.-last st) (* 2 n (count cams)))
               (next-job!))
           (let [;; a warm-up batch is reps frames; it sizes the method's timed ones
                 batch (if k (aget (.-sizes st) (name m)) reps)
                 todo (min (frames-a-step n) (- batch (.-frames st)))
                 bufs (:bufs (.-scene st))
                 t0 (now)]
             (dotimes [_ todo]
               (doseq [[cam buf] (map vector cams bufs)]
                 (let [[x y] (:pos cam)] (cast/cast-all! buf grid x y m 0.01 js/Infinity))))
             (let [dt (- (now) t0)]
               (set! (.-ms st) (+ (.-ms st) dt))
               (set! (.-frames st) (+ (.-frames st) todo))
               (set! (.-last st) (* todo n (count cams))))
             (when (>= (.-frames st) batch)
               (if k
                 (aset (.-times st) (str (name m) " " k) (/ (.-ms st) (* batch (count cams))))
                 (aset (.-sizes st) (name m) (batch-frames reps min-ms (.-ms st))))
               (set! (.-ms st) 0)
               (set! (.-frames st) 0)
               (next-job!))))
         (set! (.-rays st) (+ (.-rays st) (.-last st)))
         (let [done? (>= (.-c st) (count cols))]
           (if (or done? (>= (now) deadline)) done? (recur))))))
     ;; how far the task is, 0 to 1: column counts done and the current one's jobs
     :fraction (fn [] (min 1 (/ (+ (.-c st) (/ (.-j st) (count todo-jobs))) (count cols))))
     :result (fn [] {:rows @rows :reps reps :min-ms min-ms :rounds rounds :columns cols :poses (count cams)
                     :projection "plane" :fov (:fov (first cams))})
     ;; rays cast so far, and by the last step
     :work (fn [] #js [(.-rays st) (.-last st)])}))

(defn row
  "The figures of `grid` from `cams` at `n` columns (a row of `task`'s
  result), measured at once: `opts` as `task`'s."
  [grid cams n opts]
  (let [t (task grid cams (assoc opts :cols [n]))]
    (loop [] (when-not ((:advance! t) 0) (recur)))
    (first (:rows ((:result t))))))
