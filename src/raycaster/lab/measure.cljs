(ns raycaster.lab.measure
  "The benchmark's speed and accuracy measurement, one implementation for
  its two drivers: `npm run bench` (bench/src/raycaster/bench.cljs, which
  runs each task to the end in one call) and the page's Lab panel
  (raycaster.lab.panel, which runs the same tasks a slice per frame so the
  game keeps running).

  A task is a map of functions over its own scratch (deliberately mutable:
  the timing loops must not allocate): `:advance!` `(fn [deadline])` does
  work until `deadline` (a `performance.now` time, ms; `##Inf` runs it to
  the end) and returns true once the task is done; `:fraction` `(fn [])`
  how far it is, 0 to 1; `:result` `(fn [])` its figures (a map) once
  done; `:work` `(fn [])` a JS array of the rays it has cast so far and the
  rays of its last step (the work between two looks at the clock: the work
  a slice can do past its deadline). Work is done in units (one camera view cast, or a chunk of exact
  rays), never cut: a slice ends at the first unit boundary past its
  deadline, so the longest unit bounds a slice's overrun.

  Every timed loop runs the library's real hot path
  (`raycaster.camera/cast-view!`) on buffers allocated once, outside the
  timing."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.lab.warmup :as warmup]
            [raycaster.maps :as maps]
            [raycaster.render.meter :as meter]
            [raycaster.render.texture :as tex]))

;; --- fixed scenes ------------------------------------------------------------

(def fov
  "Field of view of the cost and accuracy scenes and of the frames (the
  page's default), degrees."
  66)
(def rays-per-view "Rays per camera pose in the bench's cost and accuracy runs." 640)
(def poses-per-scene "Camera poses per map of the fixed scenes." 4)
(def view-height "Rows of the screen the accuracy figures assume." 1080)
(def pose-seed 20240601)
(def map-seed 32)

(defn now
  "The high-resolution clock, ms."
  []
  (js/performance.now))

(defn- random-pose
  "A camera in an empty cell (away from its edges) of `g`, random angle."
  [r g]
  (loop [k 0]
    (let [x (js/Math.floor (* (r) (:width g))) y (js/Math.floor (* (r) (:height g)))]
      (if (or (grid/solid? g x y) (> k 100000))
        (recur (inc k))
        {:pos [(+ x 0.1 (* 0.8 (r))) (+ y 0.1 (* 0.8 (r)))]
         :angle (* 360 (r)) :fov fov}))))

(defn- make-views []
  (let [r (fam/rng pose-seed)
        ;; maps with doors are left out: the plain-JS walks the bench
        ;; compares with know no doors, and the doors' cost has a stage of
        ;; its own (raycaster.bench/things-cost)
        grids (conj (into [] (comp (map (fn [[n t]] (grid/parse t n)))
                                   (filter #(zero? (.-length (grid/door-cells %)))))
                          maps/builtin)
                    (grid/parse (fam/random-map (fam/rng map-seed) 32 32 0.2 true) "random-32"))]
    (vec (for [g grids, _ (range poses-per-scene)]
           {:grid g :cam (random-pose r g)}))))

(def views
  "The bench's fixed scenes (a delay): every built-in map without doors
  and a random 32x32 one, `poses-per-scene` seeded poses each, as
  `{:grid :cam}`."
  (delay (make-views)))

(defn view-summary
  "The scenes `vs` as plain data: map name, size, pose."
  [vs]
  (mapv (fn [{:keys [grid cam]}]
          {:map (:name grid) :width (:width grid) :height (:height grid)
           :pos (:pos cam) :angle (:angle cam) :fov (:fov cam)})
        vs))

;; --- methods -------------------------------------------------------------------

(defn stepped?
  "True when method `method` (a name or keyword) takes a step parameter (the march)."
  [method]
  (contains? (:params (registry/method (keyword method))) :step))

(defn method-opts
  "Cast options of `method` (a name) at `step` (used by stepped methods
  only), no distance limit."
  [method step]
  {:method (keyword method) :step (if (stepped? method) step 0.01) :max-distance js/Infinity})

(defn variants
  "Every registry method, in registry order, as `{:label :method :step}`
  (method a name, step nil when it takes none); a stepped one (the march)
  once per step of `steps`, labelled \"march 0.1\" as the bench labels it."
  [steps]
  (vec (mapcat (fn [m]
                 (if (contains? (:params m) :step)
                   (for [s steps] {:label (str (:label m) " " s) :method (name (:id m)) :step s})
                   [{:label (:label m) :method (name (:id m)) :step nil}]))
               registry/methods)))

;; --- statistics ----------------------------------------------------------------

(defn quantile
  "Quantile `q` (0..1) of the sorted vector `sorted`, linear between ranks;
  a one-element vector gives its element."
  [sorted q]
  (let [n (count sorted) p (* q (dec n)) lo (js/Math.floor p) hi (js/Math.ceil p)]
    (+ (nth sorted lo) (* (- p lo) (- (nth sorted hi) (nth sorted lo))))))

(defn stats
  "Median, quartiles, min and max of a non-empty collection of numbers,
  and their count `:n`."
  [xs]
  (let [s (vec (sort xs))]
    {:median (quantile s 0.5) :q1 (quantile s 0.25) :q3 (quantile s 0.75)
     :min (first s) :max (peek s) :n (count s)}))

(defn- reps-for
  "Calls of a `per-call-ms` function that make a sample of at least `min-ms`
  (`calibrate`'s rule)."
  [per-call-ms min-ms]
  (max 1 (js/Math.ceil (/ (* 1.1 min-ms) per-call-ms))))

(defn calibrate
  "Warms `f` (a thunk) up under `raycaster.lab.warmup/rule` (rounds of calls
  until the ms per call settles), then sizes a sample: `{:reps :warm-up}`,
  reps the calls that make one sample of at least `min-ms` by the settled
  (last round's) ms per call, warm-up `raycaster.lab.warmup/summary`.
  `clock` (a thunk of ms) is `now` unless given."
  ([f min-ms] (calibrate f min-ms now))
  ([f min-ms clock]
   (let [w (warmup/warm-up! f clock)]
     {:reps (reps-for (peek (:per-unit w)) min-ms) :warm-up (warmup/summary w)})))

(defn sample
  "ms per call of `f`, one sample of `reps` calls (`clock` as in `calibrate`)."
  ([f reps] (sample f reps now))
  ([f reps clock]
   (let [t0 (clock)]
     (dotimes [_ reps] (f))
     (/ (- (clock) t0) reps))))

;; --- tasks -----------------------------------------------------------------------

(defn run-to-end!
  "Runs `task` to the end in this call; returns its result."
  [task]
  ((:advance! task) ##Inf)
  ((:result task)))

(defn- sum-steps [^cast/RayBuffer buf]
  (let [s (.-steps buf)] (areduce s i acc 0 (+ acc (aget s i)))))

(defn- part-buffers
  "`buf` cut into `parts` RayBuffers over consecutive ranges of its rays,
  sharing its arrays (subarray views): casting them one after the other is
  casting `buf`."
  [^cast/RayBuffer buf parts]
  (let [n (.-n buf) size (js/Math.ceil (/ n (max 1 parts)))]
    (vec (for [j (range parts)
               :let [a (* j size) b (min n (* (inc j) size))]
               :when (< a b)]
           (let [sub (fn [^js arr] (.subarray arr a b))]
             (cast/RayBuffer. (- b a) (sub (.-dir-x buf)) (sub (.-dir-y buf)) (sub (.-corr buf))
                              (sub (.-len buf)) (sub (.-dist buf)) (sub (.-hit-x buf)) (sub (.-hit-y buf))
                              (sub (.-cell-x buf)) (sub (.-cell-y buf)) (sub (.-tile buf))
                              (sub (.-side buf)) (sub (.-steps buf)) (sub (.-door-u buf))))))))

(defn- view-caster
  "A function `(fn [v j])` casting part `j` of view `v` ({:grid :cam}) into
  `buf` with `opts` under `projection`, the view's rays cut into parts of
  at most `ray-chunk` rays (nil: one part, `camera/cast-view!` itself);
  part 0 aims the whole view. Returns [the function, the part count, the
  part buffers]."
  [^cast/RayBuffer buf ray-chunk projection {:keys [method step max-distance] :as opts}]
  (let [subs (if ray-chunk (part-buffers buf (js/Math.ceil (/ (.-n buf) ray-chunk))) [buf])
        np (count subs)]
    [(if (== np 1)
       (fn [v _] (camera/cast-view! buf (:grid v) (:cam v) projection opts))
       (fn [v j]
         (let [cam (:cam v) [x y] (:pos cam)]
           (when (zero? j) (camera/aim! buf cam projection))
           (cast/cast-all! (nth subs j) (:grid v) x y method step max-distance))))
     np subs]))

(defn relative-spread
  "The relative spread of `stats` (a `stats` value): (max - min) / median,
  0 for one sample."
  [{:keys [median min max]}]
  (if (pos? median) (/ (- max min) median) 0))

(def wide-spread
  "A figure whose samples spread wider than this share of their median
  (`relative-spread`) is flagged: the Lab says so beside its table, the chart draws
  its min-max."
  0.2)

(def default-chunk-rays
  "Rays a sliced cost task casts at most between two looks at the clock:
  a slice's work past its deadline is at most this many rays (a whole view
  when a view has more)."
  2048)

(defn cost-task
  "A task timing `cast-view!` of every view of `vs` ({:grid :cam}) with
  `method` (a name; `step` for the march) under `projection` (keyword),
  `rays` rays a view: a count pass (steps), a warm-up under `warm`
  (`raycaster.lab.warmup/rule` unless given; rounds of whole passes, until
  the ms per pass settles), then `samples` samples of the passes that make
  at least `min-ms` by the settled time (`calibrate`'s rule). A slice may
  cut a pass or a sample between views, or within a view cut into parts
  of `ray-chunk` rays (optional; the parts share one aim and one buffer,
  so they cast what `cast-view!` casts); a round's or a sample's time is
  the sum of its timed chunks (one chunk when run to the end, as the bench
  does). Result: `{:method :step :projection :rays :steps :reps
  :ms-per-pass :ns-per-ray :ns-per-step :rays-per-s :spread :warm-up}`, ms
  and ns, the `ns-` figures `stats` of the samples, `:spread` the
  ns-per-ray's `relative-spread`, `:warm-up` `raycaster.lab.warmup/summary` (its
  per-unit figures ms per pass) with each round's `:ns-per-ray`.

  With `:turns` true, `:advance!` also returns at the end of a turn (the
  warm-up, or one sample, just ended), and `:turned?` `(fn [])` says
  whether the last call did: `costs-task` interleaves tasks by their
  turns."
  [vs {:keys [method step projection rays min-ms samples ray-chunk warm chunk-rays turns]}]
  (let [nv (count vs)
        rule (or warm warmup/rule)
        opts (method-opts method step)
        buf (cast/ray-buffer rays)
        [cast-part! np subs] (view-caster buf ray-chunk projection opts)
        ;; units: parts of views, `nu` a pass
        nu (* nv np)
        total-rays (* rays nv)
        ;; rays a unit casts (at most), and the units a sliced chunk may hold
        unit-rays (.-n ^cast/RayBuffer (first subs))
        max-units (max 1 (js/Math.floor (/ (or chunk-rays default-chunk-rays) unit-rays)))
        ;; the scratch, mutated as the task goes (see the ns doc)
        ;; (keys as the fields `.-round-ms` etc. are munged: round_ms)
        ^js st #js {:phase 0 :k 0 :steps 0 :round_ms 0 :round_k 0 :reps 0
                :sample_k 0 :sample_ms 0 :done false :rays 0 :last_rays 0 :turn false}
        warm-up (volatile! (warmup/start))
        ms-per-pass #js []
        ;; each view's time, ms, as last seen: views differ by orders of
        ;; magnitude (a fine march down a long corridor), so a slice is
        ;; sized by the views it will cast, not by an average
        est (js/Float64Array. nu)
        unit! (fn [k]
                (let [u (mod k nu)]
                  (cast-part! (nth vs (quot u np)) (mod u np))))
        ;; n views from the current one, timed as one chunk; ms
        chunk! (fn [n]
                 (let [k0 (.-k st) t0 (now)]
                   (loop [j 0] (when (< j n) (unit! (+ k0 j)) (recur (inc j))))
                   (set! (.-last-rays st) (* n unit-rays))
                   (set! (.-rays st) (+ (.-rays st) (* n unit-rays)))
                   (let [dt (- (now) t0)
                         ;; the chunk's views scaled to its time (a chunk too quick
                         ;; for the clock, 0 ms, counts as 5 us)
                         sum (loop [j 0 acc 0] (if (< j n) (recur (inc j) (+ acc (aget est (mod (+ k0 j) nu)))) acc))
                         f (if (pos? sum) (/ (max dt 0.005) sum) 1)]
                     (loop [j 0] (when (< j n) (let [i (mod (+ k0 j) nu)] (aset est i (* f (aget est i)))) (recur (inc j))))
                     (set! (.-k st) (+ k0 n))
                     dt)))
        ;; views to cast now: up to `left` (the phase's next boundary), as
        ;; many as fit before `deadline` by their last times (one at least),
        ;; at most `max-units` of them when sliced: a slice's work past its
        ;; deadline is one chunk at most, however wrong the times
        fit (fn [left deadline]
              (if (== deadline ##Inf)
                left
                (let [room (- deadline (now)) k0 (.-k st) cap (min left max-units)]
                  (loop [n 1 acc (aget est (mod k0 nu))]
                    (if (and (< n cap) (<= (+ acc (aget est (mod (+ k0 n) nu))) room))
                      (recur (inc n) (+ acc (aget est (mod (+ k0 n) nu))))
                      n)))))
        pass-left (fn [] (- nu (mod (.-k st) nu)))
        step! (fn [deadline]
                (case (.-phase st)
                  ;; 0: one pass counting the steps
                  0 (let [t0 (now)]
                        (unit! (.-k st))
                        (set! (.-last-rays st) unit-rays)
                        (set! (.-rays st) (+ (.-rays st) unit-rays))
                        (aset est (.-k st) (max 0.005 (- (now) t0)))
                        (set! (.-steps st) (+ (.-steps st) (sum-steps (nth subs (mod (.-k st) np)))))
                        (set! (.-k st) (inc (.-k st)))
                        (when (== (.-k st) nu) (set! (.-k st) 0) (set! (.-phase st) 1)))
                  ;; 1: warm-up rounds of whole passes lasting round-ms, until
                  ;; the ms per pass settles (or the rounds run out)
                  1 (let [n (fit (pass-left) deadline)]
                      (set! (.-round-ms st) (+ (.-round-ms st) (chunk! n)))
                      (set! (.-round-k st) (+ (.-round-k st) n))
                      (when (and (zero? (mod (.-k st) nu)) (>= (.-round-ms st) (:round-ms rule)))
                        (vswap! warm-up warmup/add-round (/ (.-round-k st) nu) (.-round-ms st) rule)
                        (set! (.-round-ms st) 0) (set! (.-round-k st) 0)
                        (when (warmup/done? @warm-up rule)
                          (set! (.-reps st) (reps-for (peek (:per-unit @warm-up)) min-ms))
                          (set! (.-k st) 0) (set! (.-phase st) 2) (set! (.-turn st) true))))
                  ;; 2: samples of reps passes each
                  2 (let [len (* (.-reps st) nu)
                          left (- len (.-sample-k st))
                          n (fit left deadline)
                          dt (chunk! n)]
                      (set! (.-sample-ms st) (+ (.-sample-ms st) dt))
                      (set! (.-sample-k st) (+ (.-sample-k st) n))
                      (when (== (.-sample-k st) len)
                        (.push ms-per-pass (/ (.-sample-ms st) (.-reps st)))
                        (set! (.-sample-k st) 0) (set! (.-sample-ms st) 0) (set! (.-turn st) true)
                        (when (>= (.-length ms-per-pass) samples)
                          (set! (.-done st) true))))))]
    {:advance! (fn [deadline]
                 ;; at least one step a call, however late: every slice
                 ;; progresses; a call ends at its deadline or a turn's end
                 (set! (.-turn st) false)
                 (loop []
                   (when-not (.-done st)
                     (step! deadline)
                     (when (and (not (and turns (.-turn st))) (< (now) deadline)) (recur))))
                 (.-done st))
     :turned? (fn [] (.-turn st))
     :done? (fn [] (.-done st))
     :work (fn [] #js [(.-rays st) (.-last-rays st)])
     :fraction (fn []
                 (if (.-done st)
                   1
                   (case (.-phase st)
                     0 (* 0.1 (/ (.-k st) nu))
                     1 (+ 0.1 (* 0.35 (min 1 (/ (:rounds @warm-up) (max 1 (:max-rounds rule))))))
                     2 (+ 0.45 (* 0.55 (/ (+ (.-length ms-per-pass)
                                              (/ (.-sample-k st) (max 1 (* (.-reps st) nu))))
                                           samples))))))
     :result (fn []
               (let [ms (vec ms-per-pass)
                     steps (.-steps st)
                     ns-ray (stats (mapv #(/ (* % 1e6) total-rays) ms))]
                 {:method method :step (when (stepped? method) step) :projection (name projection)
                  :rays total-rays :steps steps :reps (.-reps st) :ms-per-pass ms
                  :ns-per-ray ns-ray
                  :ns-per-step (stats (mapv #(/ (* % 1e6) steps) ms))
                  :rays-per-s (/ 1e9 (:median ns-ray))
                  :spread (relative-spread ns-ray)
                  :warm-up (assoc (warmup/summary @warm-up)
                                  :ns-per-ray (mapv #(/ (* % 1e6) total-rays) (:per-unit @warm-up)))}))}))

(defn costs-task
  "A task timing every configuration of `opts-list` (each the options of
  `cost-task`) over the views `vs`, their samples interleaved: each
  configuration's count pass and warm-up first, one after the other (so
  that no sample is timed before every configuration has run warm), then
  rounds of one sample of each in turn until each has its `:samples`. A
  host whose speed drifts for a second or two (a busy neighbour, a
  browser still starting) then slows a sample of each configuration, not
  every sample of one. Result: a vector, a `cost-task` result per entry of
  `opts-list` in its order. `:turns` `(fn [])` is the index of the
  configuration of each turn so far (a warm-up or a sample), in order."
  [vs opts-list]
  (let [tasks (mapv #(cost-task vs (assoc % :turns true)) opts-list)
        n (count tasks)
        ;; the scratch, mutated as the task goes (see the ns doc)
        ^js st #js {:j 0 :left n :rays 0 :last_rays 0}
        turns #js []
        ;; the next configuration after j not yet done (j itself when it is the last)
        next-j (fn [j]
                 (loop [k 1]
                   (let [i (mod (+ j k) n)]
                     (if (or (not ((:done? (nth tasks i)))) (>= k n)) i (recur (inc k))))))
        done? (fn [] (zero? (.-left st)))]
    {:advance! (fn [deadline]
                 (loop [first? true]
                   (when (and (not (done?)) (or first? (< (now) deadline)))
                     (let [j (.-j st)
                           t (nth tasks j)
                           ^js w0 ((:work t))
                           finished ((:advance! t) deadline)
                           turned ((:turned? t))
                           ^js w1 ((:work t))]
                       (set! (.-rays st) (+ (.-rays st) (- (aget w1 0) (aget w0 0))))
                       (set! (.-last-rays st) (aget w1 1))
                       (when turned (.push turns j))
                       (when finished (set! (.-left st) (dec (.-left st))))
                       (when (or finished turned)
                         (set! (.-j st) (next-j j)))
                       (recur false))))
                 (done?))
     :turns (fn [] (vec turns))
     :work (fn [] #js [(.-rays st) (.-last-rays st)])
     :fraction (fn [] (if (zero? n) 1 (/ (reduce + (map #((:fraction %)) tasks)) n)))
     :result (fn [] (mapv #((:result %)) tasks))}))

;; --- the exact reference ---------------------------------------------------------

(def exact-chunk "Exact rays per unit of work of `exact-task`." 32)

(defonce ^:private exact-cache
  ;; scene key -> the reference of `exact-task`; the bench's scenes are kept,
  ;; of other scenes only the latest
  (atom {}))

(defn exact-task
  "A task computing (and caching under `scene-key` with `projection` and
  `rays`) the exact reference (`raycaster.exact/cast-exact`) of every ray
  of every view of `vs`: per view a vector, per ray, of `{:length :cell
  :hit? :point :side}` (a corner entry counts as an x side, as the casts
  do). Result: `{:ms, :reference}`; ms spent computing (0 when cached).
  Also `:done?` `(fn [])`, true once the reference is there."
  [vs scene-key projection rays]
  (let [k [scene-key projection rays]
        cached (get @exact-cache k)
        nv (count vs)
        per-view (js/Math.ceil (/ rays exact-chunk))
        buf (cast/ray-buffer rays)
        out (volatile! [])
        cur (volatile! [])
        ^js st #js {:u 0 :ms 0 :done (some? cached) :rays 0 :last_rays 0}]
    {:advance! (fn [deadline]
                 (loop []
                   (when-not (.-done st)
                     (let [t0 (now)
                           u (.-u st)
                           vi (quot u per-view)
                           c (mod u per-view)
                           {:keys [grid cam]} (nth vs vi)
                           o (:pos cam)]
                       (when (zero? c) (camera/aim! buf cam projection) (vreset! cur []))
                       (let [dx (.-dir-x buf) dy (.-dir-y buf)
                             n (- (min rays (* (inc c) exact-chunk)) (* c exact-chunk))]
                         (set! (.-last-rays st) n)
                         (set! (.-rays st) (+ (.-rays st) n))
                         (doseq [i (range (* c exact-chunk) (min rays (* (inc c) exact-chunk)))]
                           (let [e (exact/cast-exact grid o [(aget dx i) (aget dy i)])]
                             (vswap! cur conj {:length (:length e) :cell (:cell e) :hit? (:hit? e)
                                               :point (:point e)
                                               :side (case (:side e) :x cast/side-x :y cast/side-y
                                                           :corner cast/side-x cast/side-none)}))))
                       (when (== c (dec per-view)) (vswap! out conj @cur))
                       (set! (.-u st) (inc u))
                       (set! (.-ms st) (+ (.-ms st) (- (now) t0)))
                       (when (== (.-u st) (* nv per-view))
                         (set! (.-done st) true)
                         (swap! exact-cache (fn [c] (assoc (if (= scene-key :bench)
                                                             c
                                                             (into {} (filter #(= :bench (ffirst %))) c))
                                                           k @out)))))
                     (when (< (now) deadline) (recur))))
                 (.-done st))
     :done? (fn [] (.-done st))
     :work (fn [] #js [(.-rays st) (.-last-rays st)])
     :fraction (fn [] (if (.-done st) 1 (/ (.-u st) (* nv per-view))))
     :result (fn [] {:ms (.-ms st) :reference (get @exact-cache k)})}))

;; --- accuracy ----------------------------------------------------------------------

(defn- view-accuracy!
  "Adds to the sums `acc` (a volatile map) every ray of `buf` (cast) against
  its exact reference `es`."
  [acc ^cast/RayBuffer buf es rays]
  (dotimes [i rays]
    (let [e (nth es i)
          corr (aget (.-corr buf) i)
          d (aget (.-dist buf) i)
          de (* (:length e) corr)
          err (js/Math.abs (- d de))
          hit (>= (aget (.-tile buf) i) 0)
          wrong (or (not= hit (:hit? e))
                    (and hit (not= (:cell e) [(aget (.-cell-x buf) i) (aget (.-cell-y buf) i)])))
          col (if (and hit (:hit? e))
                (js/Math.abs (- (meter/column-height view-height d)
                                (meter/column-height view-height de)))
                0)
          right (and hit (not wrong))
          dx (aget (.-dir-x buf) i) dy (aget (.-dir-y buf) i)
          texel (if right
                  (let [[px py] (:point e) [cx cy] (:cell e)]
                    (* tex/size
                       (js/Math.abs
                        (- (tex/face-u (aget (.-side buf) i) dx dy (aget (.-hit-x buf) i)
                                       (aget (.-hit-y buf) i) (aget (.-cell-x buf) i)
                                       (aget (.-cell-y buf) i))
                           (tex/face-u (:side e) dx dy px py cx cy)))))
                  0)]
      (vswap! acc (fn [a] (-> a (update :n inc) (update :sum + err) (update :max max err)
                              (update :max-same max (if wrong 0 err))
                              (update :wrong + (if wrong 1 0))
                              (update :col max col) (update :sum-col + col)
                              (update :both + (if (and hit (:hit? e)) 1 0))
                              (update :texel max texel) (update :sum-texel + texel)
                              (update :right + (if right 1 0))))))))

(defn accuracy-task
  "A task casting every view of `vs` with `method` (`step` for the march)
  under `projection`, `rays` rays a view, against the exact reference on
  the same directions (computed first unless cached under `scene-key`),
  a view per unit: distance error (corrected, map units), share of rays in
  the wrong cell (a different hit, miss or cell), the worst column-height
  error in pixels at 1080 rows (rays both hit), and the texture-coordinate
  error |u - u_exact| x 64 in texels (`raycaster.render.texture/face-u`, over the
  rays that hit the right cell). Result: `{:method :step :projection :rays
  :max-error :mean-error :max-error-right-cell :wrong-cell-share
  :wrong-cell-rays :max-column-px :mean-column-px :max-texel-error
  :mean-texel-error}`."
  [vs scene-key {:keys [method step projection rays ray-chunk]}]
  (let [ex (exact-task vs scene-key projection rays)
        opts (method-opts method step)
        buf (cast/ray-buffer rays)
        [cast-part! np subs] (view-caster buf ray-chunk projection opts)
        nv (count vs)
        nu (* nv np)
        acc (volatile! {:n 0 :sum 0 :max 0 :max-same 0 :wrong 0 :col 0 :sum-col 0 :both 0
                        :texel 0 :sum-texel 0 :right 0})
        ;; rays of this task's own casts; the last step's rays (own or the reference's)
        ^js st #js {:k 0 :done false :rays 0 :last_rays 0}]
    {:advance! (fn [deadline]
                 (let [had-ref? ((:done? ex))]
                   ;; the reference first (a unit at least); then views, one at least
                   ;; when the reference was already there
                   (when (or had-ref?
                             (let [done? ((:advance! ex) deadline)]
                               (set! (.-last-rays st) (aget ((:work ex)) 1))
                               done?))
                     (let [reference (:reference ((:result ex)))]
                       (loop [first? had-ref?]
                         (when (and (not (.-done st)) (or first? (< (now) deadline)))
                           (let [k (.-k st) vi (quot k np) j (mod k np)
                                 n (.-n ^cast/RayBuffer (nth subs j))]
                             (cast-part! (nth vs vi) j)
                             (set! (.-last-rays st) n)
                             (set! (.-rays st) (+ (.-rays st) n))
                             (when (== j (dec np))
                               (view-accuracy! acc buf (nth reference vi) rays))
                             (set! (.-k st) (inc k))
                             (when (== (inc k) nu) (set! (.-done st) true)))
                           (recur false))))))
                 (.-done st))
     :work (fn [] #js [(+ (.-rays st) (aget ((:work ex)) 0)) (.-last-rays st)])
     :fraction (fn [] (if (.-done st) 1 (+ (* 0.8 ((:fraction ex))) (* 0.2 (/ (.-k st) nu)))))
     :result (fn []
               (let [{:keys [n sum max max-same wrong col sum-col both texel sum-texel right]} @acc]
                 {:method method :step (when (stepped? method) step) :projection (name projection)
                  :rays n :max-error max :mean-error (/ sum n) :max-error-right-cell max-same
                  :wrong-cell-share (/ wrong n) :wrong-cell-rays wrong
                  :max-column-px col :mean-column-px (/ sum-col (js/Math.max 1 both))
                  :max-texel-error texel :mean-texel-error (/ sum-texel (js/Math.max 1 right))}))}))
