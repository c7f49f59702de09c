(ns raycaster.faces-compare
  "`:faces` beside `:dda`, frame by frame, in one process: on each built-in
  map and on generated open, dense and pillar-forest maps, for 256 to 3,840
  columns, the cast time of a frame (`raycaster.cast/cast-all!` on rays
  aimed once under the plane projection) by each method in alternating
  rounds, the walks per frame `:faces` needed, and whether every column of
  its frames equals dda's (length, point, cell, tile, side, steps, a
  leaf's u, to the bit: raycaster.lab.faces/first-difference). Driven by
  bench/faces_compare.js."
  (:require [clojure.string :as str]
            [raycaster.families :as fam]
            [raycaster.lab.faces :as lab-faces]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]))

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

(defn ^:export run
  "Compares the methods on every scene and column count
  (raycaster.lab.faces/row, the Lab's measurement): `rounds` rounds (the
  order alternating), each casting every pose `reps` times by each method,
  timed with `clock-name` (\"cpu\" or \"wall\"). Returns a JS object: per
  map and column count the median ms per frame of each, their ratio (the
  median of per-round faces/dda), walks per frame (mean and most over the
  poses), dda's steps per frame, and the frames that differ."
  [reps rounds clock-name]
  (reset! clock (keyword clock-name))
  (clj->js
   {:reps reps :rounds rounds :clock clock-name :poses poses :fov fov :projection "plane"
    :rows
    (vec (for [{:keys [kind grid cams]} (scenes)
               n lab-faces/columns]
           (assoc (lab-faces/row grid cams n {:reps reps :rounds rounds :now now})
                  :kind kind)))}))

(set! (.-exports js/module) #js {:run run})
