(ns raycaster.faces-compare
  "`:faces` beside `:dda`, frame by frame, in one process: on each built-in
  map and on generated open, dense and pillar-forest maps, for 256 to 3,840
  columns, the cast time of a frame (`raycaster.cast/cast-all!` on rays
  aimed once under the plane projection) by each method in alternating
  rounds, the walks per frame `:faces` needed, and whether every column of
  its frames equals dda's (length, point, cell, tile, side, steps, to the
  bit). Driven by bench/faces_compare.js."
  (:require [clojure.string :as str]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.faces :as faces]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]))

(def columns "The column counts compared." [256 1024 1920 3840])
(def poses "Camera poses per map." 8)
(def fov "The field of view of every pose, degrees." 66)

(def ^:private clock (atom :cpu))

(defn- now []
  (if (= :cpu @clock)
    (let [^js u (js/process.cpuUsage)] (/ (+ (.-user u) (.-system u)) 1000))
    (js/performance.now)))

(defn- walled [w h f]
  (str/join "\n" (for [y (range h)]
                   (apply str (for [x (range w)]
                                (if (or (= x 0) (= y 0) (= x (dec w)) (= y (dec h))) "#" (f x y)))))))

(defn- generated
  "The generated maps: [kind grid]."
  []
  (let [r (fam/rng 25)]
    [["open" (grid/parse (walled 96 96 (fn [_ _] (if (< (r) 0.005) "1" "."))) "open-96")]
     ["dense" (grid/parse (walled 41 41 (fn [x y] (cond (and (even? x) (even? y)) "3"
                                                         (and (or (even? x) (even? y)) (< (r) 0.45)) "4"
                                                         :else ".")))
                          "dense-41")]
     ["pillars" (grid/parse (walled 64 64 (fn [x y] (if (and (zero? (mod x 3)) (zero? (mod y 3))) "2" ".")))
                            "pillars-64")]]))

(defn- scenes
  "Every map to compare as {:kind :grid :cams}: the built-in maps, then
  the generated ones, `poses` seeded poses each (an empty cell, a random
  point in it, a random angle)."
  []
  (let [r (fam/rng 20261221)
        pose (fn [g]
               (loop []
                 (let [x (js/Math.floor (* (r) (:width g))) y (js/Math.floor (* (r) (:height g)))]
                   (if (grid/solid? g x y)
                     (recur)
                     {:pos [(+ x (r)) (+ y (r))] :angle (* 360 (r)) :fov fov}))))]
    (vec (for [[kind g] (concat (map (fn [[n t]] ["built-in" (grid/parse t n)]) maps/builtin) (generated))]
           {:kind kind :grid g :cams (vec (repeatedly poses #(pose g)))}))))

(defn- cast-frames!
  "Casts every pose's buffer of `bs` with `method` `reps` times; returns
  the clock time per frame, ms."
  [bs g method reps]
  (let [t0 (now)]
    (dotimes [_ reps]
      (doseq [{:keys [cam buf]} bs]
        (let [[x y] (:pos cam)]
          (cast/cast-all! buf g x y method 0.01 js/Infinity))))
    (/ (- (now) t0) (* reps (count bs)))))

(defn- same? [^cast/RayBuffer a ^cast/RayBuffer b]
  (every? (fn [i] (and (== (aget (.-len a) i) (aget (.-len b) i)) (== (aget (.-dist a) i) (aget (.-dist b) i))
                       (== (aget (.-hit-x a) i) (aget (.-hit-x b) i)) (== (aget (.-hit-y a) i) (aget (.-hit-y b) i))
                       (== (aget (.-cell-x a) i) (aget (.-cell-x b) i)) (== (aget (.-cell-y a) i) (aget (.-cell-y b) i))
                       (== (aget (.-tile a) i) (aget (.-tile b) i)) (== (aget (.-side a) i) (aget (.-side b) i))
                       (== (aget (.-steps a) i) (aget (.-steps b) i))))
          (range (.-n a))))

(defn- median [xs]
  (let [s (vec (sort xs)) n (count s)]
    (if (odd? n) (nth s (quot n 2)) (/ (+ (nth s (dec (quot n 2))) (nth s (quot n 2))) 2))))

(defn ^:export run
  "Compares the methods on every scene and column count: `rounds` rounds
  (the order alternating), each casting every pose `reps` times by each
  method, timed with `clock-name` (\"cpu\" or \"wall\"). Returns a JS
  object: per map and column count the median ms per frame of each, their
  ratio (the median of per-round faces/dda), walks per frame (mean and
  most over the poses), dda's steps per frame, and the frames that differ."
  [reps rounds clock-name]
  (reset! clock (keyword clock-name))
  (clj->js
   {:reps reps :rounds rounds :clock clock-name :poses poses :fov fov :projection "plane"
    :rows
    (vec (for [{:keys [kind grid cams]} (scenes)
               n columns]
           (let [bs (mapv (fn [cam] {:cam cam :buf (camera/aim! (cast/ray-buffer n) cam :plane)}) cams)
                 ref (mapv (fn [{:keys [cam]}] (camera/aim! (cast/ray-buffer n) cam :plane)) bs)
                 _ (doseq [[{:keys [cam]} rb] (map vector bs ref)]
                     (let [[x y] (:pos cam)] (cast/cast-all! rb grid x y :dda 0.01 js/Infinity)))
                 walks (mapv (fn [{:keys [cam buf]}]
                               (let [[x y] (:pos cam)]
                                 (cast/cast-all! buf grid x y :faces 0.01 js/Infinity)
                                 (faces/frame-stats)))
                             bs)
                 differing (count (remove true? (map #(same? (:buf %1) %2) bs ref)))
                 dda-steps (/ (reduce + (for [^cast/RayBuffer rb ref] (areduce (.-steps rb) i acc 0 (+ acc (aget (.-steps rb) i)))))
                              (count ref))
                 ;; warm up both
                 _ (cast-frames! bs grid :dda reps)
                 _ (cast-frames! bs grid :faces reps)
                 rs (vec (for [k (range rounds)]
                           (let [order (if (even? k) [:dda :faces] [:faces :dda])
                                 t (into {} (for [m order] [m (cast-frames! bs grid m reps)]))]
                             t)))]
             {:map (:name grid) :kind kind :width (:width grid) :height (:height grid) :columns n
              :dda-ms (median (map :dda rs)) :faces-ms (median (map :faces rs))
              :ratio (median (map #(/ (:faces %) (:dda %)) rs))
              :walks (/ (reduce + (map :walked walks)) (count walks))
              :walks-max (apply max (map :walked walks))
              :scanned (/ (reduce + (map :scanned walks)) (count walks))
              :dda-steps dda-steps
              :differing-frames differing})))}))

(set! (.-exports js/module) #js {:run run})
