(ns raycaster.frame-compare
  "Frame stages of two renderers in one process: `raycaster.before` (the
  renderer of an earlier commit, copied under that name by
  bench/frame_compare.js) and the working tree's `raycaster.render.*`. The
  same rays and styles go through both; their pictures must be identical,
  and each stage is timed in alternating rounds (old first, then new first)
  so that a change of machine load hits both alike."
  (:require [raycaster.before :as before]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.view :as view]))

(def ^:private modes
  "The frame styles timed, as in the bench's frame stages (no fog), and
  textured with fog; the textured ones under each projection (plane unless
  the name says fan or fisheye)."
  {"flat" {:fog-distance nil}
   "textured" {:fog-distance nil :textured-walls? true :textured-floor? true}
   "textured-fog" {:fog-distance 12 :textured-walls? true :textured-floor? true}
   "fan-textured" {:fog-distance nil :textured-walls? true :textured-floor? true}
   "fisheye-textured" {:fog-distance nil :textured-walls? true :textured-floor? true}
   ;; the page's default view's style: fan, textured, the default fog
   "fan-fog" {:fog-distance (:fog-distance view/default-style) :textured-walls? true :textured-floor? true}})

(def stage-keys [:columns :floor :walls :minimap :total])

(def ^:private clock
  "The clock stages are timed with: :cpu, this process's CPU time (user +
  system, from `process.cpuUsage`, so time spent waiting for a core while
  other processes run is not counted), or :wall (`performance.now`)."
  (atom :cpu))

(defn- now []
  (if (= :cpu @clock)
    (let [^js u (js/process.cpuUsage)] (/ (+ (.-user u) (.-system u)) 1000))
    (js/performance.now)))

(defn- lcg
  "Doubles in [0, 1) from `seed` (a 32-bit LCG, Numerical Recipes' constants)."
  [seed]
  (let [s (atom seed)]
    (fn [] (swap! s #(bit-or (+ (js/Math.imul % 1664525) 1013904223) 0))
      (/ (unsigned-bit-shift-right @s 0) 4294967296))))

(defn- views
  "Four fixed cameras in empty cells of each built-in map."
  []
  (let [r (lcg 20240601)]
    (vec (for [[n t] maps/builtin
               :let [g (grid/parse t n)]
               _ (range 4)]
           (loop [k 0]
             (let [x (js/Math.floor (* (r) (:width g))) y (js/Math.floor (* (r) (:height g)))]
               (if (and (grid/solid? g x y) (< k 100000))
                 (recur (inc k))
                 {:grid g :cam {:pos [(+ x 0.5) (+ y 0.5)] :angle (* 360 (r)) :fov 66}})))))))

(defn- renderers
  "The two renderers as maps of their stage functions."
  []
  {:old {:framebuffer before/framebuffer :pixels before/pixels :full-style before/full-style
         :columns before/prepare-columns! :floor before/draw-floor! :walls before/draw-walls!
         :minimap before/draw-minimap!}
   :new {:framebuffer pixels/framebuffer :pixels #(.-pixels ^pixels/Framebuffer %)
         :full-style view/full-style
         :columns view/prepare-columns! :floor view/draw-floor! :walls view/draw-walls!
         :minimap minimap/draw-minimap!}})

(defn- draw!
  "Draws one frame with renderer `r`, adding each stage's time to `acc`."
  [r fb rays style v ^js acc]
  (let [t0 (now)
        _ ((:columns r) fb rays style)
        t1 (now)
        _ ((:floor r) fb style)
        t2 (now)
        _ ((:walls r) fb style)
        t3 (now)
        _ ((:minimap r) fb (:grid v) rays (:pos (:cam v)))
        t4 (now)]
    (aset acc 0 (+ (aget acc 0) (- t1 t0)))
    (aset acc 1 (+ (aget acc 1) (- t2 t1)))
    (aset acc 2 (+ (aget acc 2) (- t3 t2)))
    (aset acc 3 (+ (aget acc 3) (- t4 t3)))
    (aset acc 4 (+ (aget acc 4) (- t4 t0)))))

(defn- differing
  "How many pixels of typed arrays `a` and `b` differ."
  [^js a ^js b]
  (loop [i 0 n 0]
    (if (< i (.-length a))
      (recur (inc i) (if (== (aget a i) (aget b i)) n (inc n)))
      n)))

(defn- median [xs]
  (let [s (vec (sort xs)) n (count s)]
    (if (odd? n) (nth s (quot n 2)) (/ (+ (nth s (dec (quot n 2))) (nth s (quot n 2))) 2))))

(defn ^:export run
  "Times both renderers on `w` x `h` frames (one ray per column, DDA) of
  every view in every mode, timed by `clock-name` (\"cpu\" or \"wall\",
  see `clock`): `rounds` rounds, each drawing every view
  `reps` times with each renderer. Returns a JS object: per mode, the
  pixels that differ between the two pictures (summed over the views) and,
  per stage, the median over rounds of ms per frame for old and new and the
  median of the per-round ratios new / old."
  [w h reps rounds clock-name]
  (reset! clock (keyword clock-name))
  (let [vs (views)
        rs (renderers)
        bufs (mapv (fn [_] (cast/ray-buffer w)) vs)
        opts (cast/check-options {:method :dda})]
    (clj->js
     {:width w :height h :views (count vs) :reps reps :rounds rounds :clock clock-name
      :modes
      (into {}
            (for [[mode base] modes
                  :let [projection (case mode ("fan-textured" "fan-fog") :fan "fisheye-textured" :fisheye :plane)
                        _ (doseq [[v b] (map vector vs bufs)]
                            (camera/cast-view! b (:grid v) (:cam v) projection opts))
                        fbs {:old ((:framebuffer (:old rs)) w h) :new ((:framebuffer (:new rs)) w h)}
                        styles (into {} (for [k [:old :new]]
                                          [k (mapv #((:full-style (k rs))
                                                     (assoc base :origin (:pos (:cam %)) :columns %2))
                                                   vs bufs)]))
                        diff (reduce + (for [i (range (count vs))]
                                         (let [out (into {} (for [k [:old :new]]
                                                              (let [fb (k fbs) r (k rs)]
                                                                (draw! r fb (nth bufs i) (nth (k styles) i) (nth vs i)
                                                                       (js/Float64Array. 5))
                                                                [k ((:pixels r) fb)])))]
                                           (differing (:old out) (:new out)))))
                        side (fn [k acc]
                               (.fill acc 0)
                               (dotimes [_ reps]
                                 (dotimes [i (count vs)]
                                   (draw! (k rs) (k fbs) (nth bufs i) (nth (k styles) i) (nth vs i) acc)))
                               (mapv #(/ % (* reps (count vs))) (js/Array.from acc)))
                        ;; warm both up before the timed rounds
                        _ (side :old (js/Float64Array. 5))
                        _ (side :new (js/Float64Array. 5))
                        per-round (vec (for [k (range rounds)]
                                         (let [order (if (even? k) [:old :new] [:new :old])
                                               got (into {} (for [s order] [s (side s (js/Float64Array. 5))]))]
                                           got)))]]
              [mode
               {:differing-pixels diff
                :stages
                (into {}
                      (for [[i key] (map-indexed vector stage-keys)]
                        [key {:old-ms (median (map #(nth (:old %) i) per-round))
                              :new-ms (median (map #(nth (:new %) i) per-round))
                              :ratio (median (map #(let [o (nth (:old %) i)]
                                                     (if (pos? o) (/ (nth (:new %) i) o) 1))
                                                  per-round))}]))}]))})))

(set! (.-exports js/module) #js {:run run})
