(ns raycaster.walk-compare
  "The walks of two trees in one process: `raycaster.before.cast` (the
  casting namespace of an earlier commit, one `case` on a method code per
  ray, copied under that name by bench/walk_compare.js) and the working
  tree's registry walks (`raycaster.cast/cast-all!`, the method looked up
  once per batch). The same rays go through both: their results must be
  identical (length, cell, side, steps), and each method is timed in
  alternating rounds (old first, then new first) so that a change of
  machine load hits both alike."
  (:require [raycaster.before.cast :as before]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.lab.measure :as measure]))

(def ^:private clock
  "The clock the walks are timed with: :cpu, this process's CPU time (user
  + system, `process.cpuUsage`: time spent waiting for a core while other
  processes run is not counted), or :wall (`performance.now`)."
  (atom :cpu))

(defn- now []
  (if (= :cpu @clock)
    (let [^js u (js/process.cpuUsage)] (/ (+ (.-user u) (.-system u)) 1000))
    (js/performance.now)))

(def ^:private variants
  "The methods both trees have, as [label method step]: the march at the
  bench's coarse and fine steps."
  [["subcell" :subcell 0.01] ["subcell-fixed" :subcell-fixed 0.01] ["dda" :dda 0.01]
   ["march 0.1" :march 0.1] ["march 0.01" :march 0.01]])

(defn- aimed
  "For each view of `vs` ({:grid :cam}), a new-tree RayBuffer aimed with
  the fan projection (`rays` rays) and an old-tree one holding the same
  directions and correction factors."
  [vs rays]
  (mapv (fn [v]
          (let [^cast/RayBuffer nb (cast/ray-buffer rays)
                ob (before/ray-buffer rays)]
            (camera/aim! nb (:cam v) :fan)
            ;; deliberate mutation: the old buffer gets the same rays
            (.set (.-dir-x ob) (.-dir-x nb))
            (.set (.-dir-y ob) (.-dir-y nb))
            (.set (.-corr ob) (.-corr nb))
            {:view v :new nb :old ob}))
        vs))

(defn- cast-side!
  "Casts every view of `bs` `reps` times with side `k` (:old or :new) and
  method `m` at `step`, rays no longer than `max-dist`; returns the clock
  time taken, ms."
  [bs k m step max-dist reps]
  (let [t0 (now)]
    (dotimes [_ reps]
      (doseq [{:keys [view] :as b} bs]
        (let [[x y] (:pos (:cam view))]
          (if (= k :old)
            (before/cast-all! (:old b) (:grid view) x y m step max-dist)
            (cast/cast-all! (:new b) (:grid view) x y m step max-dist)))))
    (- (now) t0)))

(defn- cast-one!
  "Casts ray 0 of every view of `bs` again with each side's `cast-into!`:
  both trees keep the one-ray entry point the page and the CLI have (so the
  compiler treats both walks as the app does: called from more than one
  place, never specialised to this driver's arguments)."
  [bs m step max-dist]
  (doseq [{:keys [view old] nb :new} bs]
    (let [[x y] (:pos (:cam view))]
      (before/cast-into! old 0 (:grid view) x y m step max-dist)
      (cast/cast-into! nb 0 (:grid view) x y m step max-dist))))

(defn- differing
  "How many rays of the views of `bs` the two trees' last casts disagree on
  (length, cell, side or step count)."
  [bs]
  (reduce + (for [{:keys [old] ^cast/RayBuffer nb :new} bs
                  i (range (.-n nb))
                  :when (not (and (== (aget (.-len old) i) (aget (.-len nb) i))
                                  (== (aget (.-cell-x old) i) (aget (.-cell-x nb) i))
                                  (== (aget (.-cell-y old) i) (aget (.-cell-y nb) i))
                                  (== (aget (.-side old) i) (aget (.-side nb) i))
                                  (== (aget (.-steps old) i) (aget (.-steps nb) i))))]
              1)))

(defn- median [xs]
  (let [s (vec (sort xs)) n (count s)]
    (if (odd? n) (nth s (quot n 2)) (/ (+ (nth s (dec (quot n 2))) (nth s (quot n 2))) 2))))

(defn ^:export run
  "Times both trees' walks on the bench's scenes (raycaster.lab.measure/
  views, `measure/rays-per-view` rays each, fan projection) with the clock
  `clock-name` (\"cpu\" or \"wall\"): per method, `rounds` rounds, each
  casting every view `reps` times with each tree, the order alternating
  between rounds, rays no longer than `max-dist` (map units; a run-time
  argument, so the compiler cannot fold it into either walk). Returns a JS object: per method the rays that differ
  between the trees, the median over rounds of ns per ray for old and new,
  and the median of the per-round ratios new / old."
  [reps rounds clock-name max-dist]
  (reset! clock (keyword clock-name))
  (let [vs @measure/views
        rays measure/rays-per-view
        bs (aimed vs rays)
        per-ray (fn [ms] (/ (* ms 1e6) (* reps (count bs) rays)))]
    (clj->js
     {:views (count bs) :rays rays :reps reps :rounds rounds :clock clock-name
      :methods
      (vec (for [[label m step] variants]
             (let [_ (cast-side! bs :old m step max-dist 1)
                   _ (cast-side! bs :new m step max-dist 1)
                   _ (cast-one! bs m step max-dist)
                   diff (differing bs)
                   ;; warm both up before the timed rounds
                   _ (cast-side! bs :old m step max-dist reps)
                   _ (cast-side! bs :new m step max-dist reps)
                   rs (vec (for [r (range rounds)]
                             (let [order (if (even? r) [:old :new] [:new :old])
                                   t (into {} (for [k order] [k (cast-side! bs k m step max-dist reps)]))]
                               {:old (per-ray (:old t)) :new (per-ray (:new t))})))]
               {:method label :differing-rays diff
                :old-ns (median (map :old rs)) :new-ns (median (map :new rs))
                :ratio (median (map #(/ (:new %) (:old %)) rs))})))})))

(set! (.-exports js/module) #js {:run run})

(set! (.-exports js/module) #js {:run run})
