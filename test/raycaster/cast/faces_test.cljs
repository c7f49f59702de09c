(ns raycaster.cast.faces-test
  "`:faces` against `:dda`, frame by frame: on random maps (open rooms,
  dense mazes, forests of one-cell pillars, long corridors, big maps) and
  random poses under every projection, every column of a `:faces` frame is
  dda's (hit, cell, side, tile, steps, and length, point and distance to
  the bit), each ray is walked at most once, and the proofs' work stays
  within the bound the namespace states. Named edge cases: a pillar
  between two walked rays that hit the same far wall, rays through
  lattice corners, axis-aligned views, origins on cell edges and corners,
  open map edges, fog-limited rays, rays that are not a fan. The HUD says
  what a frame walked."
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [clojure.test.check :as tc]
            [clojure.test.check.generators :as gen]
            [clojure.test.check.properties :as prop]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.faces :as faces]
            [raycaster.door :as door]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.lab.faces :as lab-faces]
            [raycaster.state :as state]
            [raycaster.test-util :as u :refer [each]]
            [raycaster.ui :as ui]))

(def seed 20261221)

;; --- comparing two frames ---------------------------------------------------------

(defn- first-difference
  "The first column where RayBuffers `a` (faces) and `b` (dda) differ in
  any output slot (raycaster.lab.faces/first-difference, the bench's and
  the Lab's comparison), with whether faces walked it; nil when every
  slot is equal."
  [a b]
  (when-let [d (lab-faces/first-difference a b)]
    (assoc d :walked? (== 1 (aget (faces/walked-columns) (:column d))))))

(defn- frames
  "Casts `n` columns of `camera` on `g` under `proj` with `max-dist` by
  `:faces` and by `:dda`: [faces-buffer dda-buffer (faces/frame-stats)]."
  [g camera n proj max-dist]
  (let [a (cast/ray-buffer n) b (cast/ray-buffer n)
        opts {:method :faces :step 0.01 :max-distance max-dist}]
    (camera/cast-view! b g camera proj (assoc opts :method :dda))
    (camera/cast-view! a g camera proj opts)
    [a b (faces/frame-stats)]))

(defn- dda-steps [^cast/RayBuffer b] (areduce (.-steps b) i acc 0 (+ acc (aget (.-steps b) i))))

(defn- work-bound
  "The bound the namespace docstring states on a frame's work (cells
  walked, scanned and followed): dda's steps plus 16 a column and 2."
  [^cast/RayBuffer dda-buf]
  (+ (dda-steps dda-buf) (* 16 (.-n dda-buf)) 2))

(defn- frame-problem
  "nil when `:faces` gives dda's frame within its bounds, else a description."
  [g camera n proj max-dist]
  (let [[a b st] (frames g camera n proj max-dist)
        diff (first-difference a b)
        work (+ (:scanned st) (:walk-steps st))]
    (cond diff {:differs diff}
          (not (<= (:walked st) n)) {:walked (:walked st)}
          (not (== n (+ (:walked st) (:filled st)))) {:counts st}
          (not (<= work (work-bound b))) {:work work :bound (work-bound b) :stats st}
          :else nil)))

;; --- maps ----------------------------------------------------------------------

(defn- text-of [rows] (str/join "\n" rows))

(defn- pillar-forest
  "A `w` x `h` walled map with one-cell pillars on a lattice of spacing
  `k`, shifted by (dx, dy): pillars at every distance."
  [w h k dx dy]
  (text-of (for [y (range h)]
             (apply str (for [x (range w)]
                          (cond (or (= x 0) (= y 0) (= x (dec w)) (= y (dec h))) "#"
                                (and (zero? (mod (+ x dx) k)) (zero? (mod (+ y dy) k))) "2"
                                :else "."))))))

(defn- maze
  "A `w` x `h` dense maze-like map from generator `r`: walls on odd-odd
  lattice points and a share `p` of the cells between them."
  [r w h p]
  (text-of (for [y (range h)]
             (apply str (for [x (range w)]
                          (cond (or (= x 0) (= y 0) (= x (dec w)) (= y (dec h))) "1"
                                (and (even? x) (even? y)) "3"
                                (and (or (even? x) (even? y)) (< (r) p)) "4"
                                :else "."))))))

(defn- door-rooms
  "A `w` x `h` map of rooms `k` cells apart from generator `r`: each wall
  between two rooms has a door (`|` in a vertical wall, `-` in a
  horizontal one, its jambs the wall either side), a gap or nothing, and
  a few pillars."
  [r w h k]
  (text-of (for [y (range h)]
             (apply str (for [x (range w)]
                          (let [vx? (zero? (mod x k)) hy? (zero? (mod y k))
                                mid (quot k 2)
                                ;; one draw per wall segment, the same for its cells
                                seg (fn [a b] (mod (+ (* 7 a) (* 13 b) (* 31 k)) 5))]
                            (cond (or (= x 0) (= y 0) (= x (dec w)) (= y (dec h))) "#"
                                  (and vx? hy?) "#"
                                  (and vx? (= (mod y k) mid))
                                  (case (seg (quot x k) (quot y k)) 0 "." 4 "#" "|")
                                  (and hy? (= (mod x k) mid))
                                  (case (seg (quot y k) (+ 100 (quot x k))) 0 "." 4 "#" "-")
                                  (or vx? hy?) "#"
                                  (< (r) 0.03) "2"
                                  :else ".")))))))

(defn- make-map
  "A map of kind `kind` from generator `r` (door maps: each door at a
  random open fraction, a third of them closed and a sixth open)."
  [r kind]
  (let [between (fn [lo hi] (+ lo (js/Math.floor (* (r) (- (inc hi) lo)))))]
    (if (= kind :doors)
      (door/with-open-fractions
        (grid/parse (door-rooms r (between 8 40) (between 8 40) (between 3 7)) "doors")
        (fn [_] (let [x (r)] (cond (< x 0.33) 0 (< x 0.5) 1 :else (r)))))
    (grid/parse
     (case kind
       :open (fam/random-map r (between 6 40) (between 6 40) 0.02 (< (r) 0.7))
       :room (fam/random-map r (between 4 30) (between 4 30) (* 0.3 (r)) (< (r) 0.8))
       :maze (maze r (between 7 41) (between 7 41) (* 0.6 (r)))
       :forest (pillar-forest (between 12 60) (between 12 60) (between 2 6) (between 0 5) (between 0 5))
       :corridor (let [text (fam/corridor-map (between 50 400))]
                   (if (< (r) 0.5) text (text-of (apply map str (str/split-lines text)))))
       :big (fam/random-map r (between 200 600) (between 150 500) (* 0.01 (r)) (< (r) 0.5)))
     (name kind)))))

(defn- pose
  "A camera on `g` from generator `r`: an empty cell, a point in it or on
  its edges or corners, any angle (some axis-aligned or 45 degrees)."
  [r g]
  (let [w (:width g) h (:height g)
        ;; a random empty cell: a few draws, then the first empty one
        [cx cy] (or (some (fn [_] (let [x (js/Math.floor (* (r) w)) y (js/Math.floor (* (r) h))]
                                    (when-not (grid/solid? g x y) [x y])))
                          (range 64))
                    (first (grid/empty-cells g)))
        off #(let [x (r)] (cond (< x 0.15) 0 (< x 0.25) 0.5 :else (r)))
        a (let [x (r)] (if (< x 0.3) (* 45 (js/Math.floor (* 8 (r)))) (* 360 (r))))]
    {:pos [(+ cx (off)) (+ cy (off))] :angle a :fov (+ 20 (* 150 (r)))}))

(def ^:private kinds [:open :room :maze :forest :corridor :big :doors :doors])

(def gen-frame
  "A frame to compare: a seed for the map and pose, a map kind, a column
  count, a projection and whether fog limits the rays."
  (gen/tuple (gen/choose 1 2147483646) (gen/elements kinds)
             (gen/elements [3 4 17 64 256 640 1024 1920])
             (gen/elements camera/projections) (gen/frequency [[4 (gen/return false)] [1 (gen/return true)]])))

(defn- frame-case
  "The map, camera and options of generated frame `t`."
  [[s kind n proj fog?]]
  (let [r (fam/rng s) g (make-map r kind) cam (pose r g)]
    {:grid g :camera cam :n n :proj proj :max-dist (if fog? (+ 2 (* 20 (r))) js/Infinity)}))

(deftest faces-frames-equal-ddas
  (let [res (tc/quick-check 150
                            (prop/for-all [t gen-frame]
                              (let [{:keys [grid camera n proj max-dist]} (frame-case t)]
                                (nil? (frame-problem grid camera n proj max-dist))))
                            :seed seed)]
    (is (:pass? res)
        (when-not (:pass? res)
          (let [t (first (:smallest (:shrunk res)))
                {:keys [grid camera n proj max-dist]} (frame-case t)]
            (pr-str {:seed (:seed res) :frame t :camera camera :map [(:width grid) (:height grid)]
                     :problem (frame-problem grid camera n proj max-dist)}))))))

(deftest faces-saves-walks-on-the-built-in-maps
  ;; the saving itself: a frame of the courtyard at 1024 columns needs far
  ;; fewer walks than columns, and every column is still dda's
  (each [[g cam] [[(u/grid "################" "#......#.......#" "#......#...2...#" "#......#.......#"
                            "#...1.....22...#" "#..............#" "################")
                    {:pos [3.5 2.5] :angle 20 :fov 66}]
                   [(grid/parse (pillar-forest 40 40 3 1 1) "forest") {:pos [1.5 1.5] :angle 40 :fov 90}]]
          proj camera/projections]
    (let [[a b st] (frames g cam 1024 proj js/Infinity)]
      (testing (str (:name g) " " proj)
        (is (nil? (first-difference a b)))
        (is (< (:walked st) 300) (pr-str st))
        (is (= 1024 (+ (:walked st) (:filled st))))
        (is (:fan? st))))))

;; --- named edge cases -------------------------------------------------------------

(defn- same-frame [g cam n proj & [max-dist]]
  (frame-problem g cam n proj (or max-dist js/Infinity)))

(deftest a-pillar-between-two-walked-rays
  ;; one pillar in front of a far wall: the rays either side of it hit the
  ;; same wall, the pillar shows in a few columns only
  (let [g (u/grid "##############################"
                  "#............................#"
                  "#............................#"
                  "#..............2.............#"
                  "#............................#"
                  "#............................#"
                  "##############################")]
    (each [n [16 64 256 1024 3840] proj camera/projections]
      (testing (str n " " proj)
        (is (nil? (same-frame g {:pos [1.5 3.5] :angle 0 :fov 60} n proj)))
        (let [[_ b st] (frames g {:pos [1.5 3.5] :angle 0 :fov 60} n proj js/Infinity)
              pillar (count (filter #(= [15 3] %) (map #(vector (aget (.-cell-x ^cast/RayBuffer b) %)
                                                                   (aget (.-cell-y ^cast/RayBuffer b) %))
                                                       (range n))))]
          (is (pos? pillar) "the pillar is in the picture")
          (is (< (:walked st) n)))))))

(deftest rays-through-lattice-corners-and-axis-views
  ;; from a cell centre at 45 degrees the middle column runs through every
  ;; lattice corner; at 0 and 90 degrees the middle columns are axis-aligned
  (each [g [u/box (grid/parse (pillar-forest 21 21 2 0 0) "forest2") (grid/parse (pillar-forest 24 24 3 1 2) "forest3")]
          pos [[2.5 2.5] [2 2] [2 2.5] [2.5 2] [1.5 1.5] [1 1]]
          :when (not (grid/position-problem g (first pos) (second pos)))
          angle [0 45 90 135 180 225 270 315 30]
          ;; odd counts have a middle column; frames of 1024 columns: see
          ;; faces-saves-walks-on-the-built-in-maps and the property above
          n [3 5 63 64 65 257]
          proj camera/projections
          :let [problem (same-frame g {:pos pos :angle angle :fov 90} n proj)]]
    (is (nil? problem) (when problem (pr-str (:name g) pos angle n proj)))))

(deftest origins-on-edges-and-open-map-edges
  (let [open (u/grid "........" "...#...." "........" "......2." "........")]
    (each [pos [[0 0] [0 2.5] [4 0] [3 3] [8 5] [1.5 0] [0.25 4.75]]
            :when (not (grid/position-problem open (first pos) (second pos)))
            angle (range 0 360 15)
            proj camera/projections]
      (is (nil? (same-frame open {:pos pos :angle angle :fov 80} 200 proj)) (pr-str pos angle proj)))))

(deftest fog-limited-rays
  (let [g (grid/parse (pillar-forest 50 50 4 0 0) "forest4")]
    (each [max-dist [0.5 1 3.7 10 24 1e6] angle [10 100 200] proj camera/projections]
      (is (nil? (same-frame g {:pos [2.5 2.5] :angle angle :fov 66} 512 proj max-dist))
          (pr-str max-dist angle proj)))))

(deftest rays-that-are-not-a-fan-are-walked-like-dda
  (let [g u/box n 50
        a (cast/ray-buffer n) b (cast/ray-buffer n) r (fam/rng 7)]
    (each [i (range n)
            :let [t (* 2 js/Math.PI (r))]
            ^cast/RayBuffer x [a b]]
      (aset (.-dir-x x) i (js/Math.cos t)) (aset (.-dir-y x) i (js/Math.sin t)) (aset (.-corr x) i 1))
    (cast/cast-all! a g 2.5 2.5 :faces 0.01 js/Infinity)
    (cast/cast-all! b g 2.5 2.5 :dda 0.01 js/Infinity)
    (is (nil? (first-difference a b)))
    (is (= {:rays n :walked n :filled 0 :fan? false} (select-keys (faces/frame-stats) [:rays :walked :filled :fan?])))))

(deftest the-hud-says-what-the-frame-walked
  (let [[_ _ st] (frames u/box {:pos [2.5 2.5] :angle 30 :fov 66} 256 :plane js/Infinity)
        s (state/set-method (state/initial-state) :faces)
        line2 (second (str/split-lines (ui/hud-text s {:fps 60 :ms 3 :cast-ms 0.1 :draw-ms 1 :error-px 0})))]
    (is (str/includes? line2 (str "walked " (:walked st) " filled " (:filled st))) line2)
    (is (not (str/includes? (ui/hud-text (state/set-method s :dda) {:fps 60 :ms 3 :cast-ms 0.1 :draw-ms 1 :error-px 0})
                            "walked"))
        "dda walks every ray and says nothing")))

(deftest faces-walks-the-rays-that-meet-doors
  ;; a door cell is no empty cell to the proof: a span whose triangle holds
  ;; one is cut, so each ray through a door is walked ray by ray and the
  ;; frame is dda's, leaves, open parts and jambs included
  (let [g (grid/parse fam/door-map "doors")]
    (each [f [0 0.3 0.5 1]
            pos [[3.5 2.5] [9.5 6.5] [6.5 2.5] [3.5 4.5]]
            angle [0 30 90 180 225 300]
            proj camera/projections]
      (is (nil? (same-frame (door/with-open-fractions g (constantly f)) {:pos pos :angle angle :fov 80} 640 proj))
          (pr-str f pos angle proj)))))
