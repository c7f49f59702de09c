(ns raycaster.render.sprites-test
  "The sprite pass: things drawn after the walls, far to near, clipped per
  column against the walls' depth, under every projection; the same
  picture strip by strip (the workers') as whole; the work bounded."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer-macros [deftest is testing]]
            [clojure.string :as str]
            [clojure.test.check :as tc]
            [clojure.test.check.generators :as gen]
            [clojure.test.check.properties :as prop]
            [raycaster.camera :as camera]
            [raycaster.grid :as grid]
            [raycaster.render.execute :as execute]
            [raycaster.render.frame :as frame]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.plan :as plan]
            [raycaster.render.sprites :as sprites]
            [raycaster.things :as things]))

(def seed 20261221)

(defn- without-things
  "Map text `text` with every thing's letter an empty cell."
  [text]
  (str/replace text #"[a-z]" "."))

(defn- render
  "Renders `grid` through the frame plan and its executor (the page's,
  the CLI's and the bench's path): `{:px pixels-vector :bufs :plan}`."
  ([grid camera projection w h] (render grid camera projection w h {}))
  ([grid camera projection w h {:keys [rays settings] :or {rays w}}]
   (let [p (plan/plan {:grid grid :camera camera :projection projection :width w :height h
                       :rays rays :method :dda :settings (merge {:fog? false :textures? true :floor :flat} settings)})
         bufs (execute/buffers p nil)]
     (execute/cast! p bufs)
     (execute/draw! p bufs {})
     {:px (vec (.-pixels ^pixels/Framebuffer (:fb bufs))) :bufs bufs :plan p})))

(defn- changed-columns
  "The columns where pixel vectors `a` and `b` of a `w`-wide frame differ."
  [a b w]
  (into (sorted-set) (keep (fn [i] (when (not= (a i) (b i)) (mod i w)))) (range (count a))))

(defn- column-angle
  "Frame column `x`'s view offset under `projection`, radians, as the walls
  cast it (raycaster.camera/column-offset: not the sprite pass's code)."
  [projection fov x w]
  (camera/column-offset projection fov x w))

(defn- independent-depth
  "The depth at which column `x` of a `w`-column frame from `camera`
  meets the billboard of a thing of kind `kind` at the centre of cell
  (cx, cy), derived here apart from the sprite pass: the point P = O + t d
  on the plane through the thing's centre T normal to T - O, t = |T - O|^2
  / (d . (T - O)), its lateral offset |P - T| under half the kind's width,
  the depth t times the walls' correction (cos offset; 1 for fisheye).
  nil when the column misses it."
  [{[ox oy] :pos :keys [angle fov]} projection x w cx cy kind]
  (let [off (column-angle projection fov x w)
        a (+ (camera/deg->rad angle) off)
        dx (js/Math.cos a) dy (js/Math.sin a)
        tx (- (+ cx 0.5) ox) ty (- (+ cy 0.5) oy)
        dot (+ (* dx tx) (* dy ty))]
    (when (> dot 1e-9)
      (let [t (/ (+ (* tx tx) (* ty ty)) dot)
            lat (js/Math.hypot (- (* t dx) tx) (- (* t dy) ty))]
        (when (< lat (* 0.5 (:width (nth things/kinds kind)) (+ 1 1e-9)))
          (* t (if (= projection :fisheye) 1 (js/Math.cos off))))))))

(defn- wall-depth
  "The walls' depth in column `x` (the ray the walls pass shows there), or
  infinity for a miss."
  [{:keys [bufs]} x w]
  (let [^js rays (:rays bufs)
        r (js/Math.floor (/ (* x (.-n rays)) w))
        t (aget (.-tile rays) r)]
    (if (and (>= t 0) (< t 128)) (aget (.-dist rays) r) js/Infinity)))

(defn- clipping-violations
  "The columns of a `w` x `h` view of `grid` from `camera` under
  `projection` where the picture with things differs from the picture
  without while no thing is nearer than that column's wall (a thing pixel
  in front of a nearer wall, or drawn where no thing is), as computed by
  `independent-depth`; a tolerance of 1e-9 relative for the edges."
  [text camera projection w h]
  (let [g (grid/parse text "things") g0 (grid/parse (without-things text) "none")
        with (render g camera projection w h) without (render g0 camera projection w h)
        changed (changed-columns (:px with) (:px without) w)
        ts (let [acc (atom [])]
             (grid/each-thing! g (fn [_ cx cy code] (swap! acc conj [cx cy (things/kind-of code)])))
             @acc)]
    (vec (remove (fn [x]
                   (let [wd (wall-depth with x w)]
                     (some (fn [[cx cy kind]]
                             (when-let [d (independent-depth camera projection x w cx cy kind)]
                               (< d (* wd (+ 1 1e-9)))))
                           ts)))
                 changed))))

(def gen-view
  "A random map of walls and things (8 to 14 cells a side, walled round)
  and a camera in one of its empty cells at any angle and field of view."
  (gen/let [w (gen/choose 8 14) h (gen/choose 8 14)
            cells (gen/vector (gen/frequency [[6 (gen/return ".")] [1 (gen/elements ["#" "1" "3"])]
                                              [2 (gen/elements ["p" "b" "l" "t" "a" "z"])]])
                              (* w h))
            pick gen/nat
            fx (gen/double* {:min 0.05 :max 0.95 :NaN? false})
            fy (gen/double* {:min 0.05 :max 0.95 :NaN? false})
            angle (gen/double* {:min 0 :max 360 :NaN? false})
            fov (gen/elements [30 66 90 120 170])
            projection (gen/elements camera/projections)]
    (let [rows (vec (for [y (range h)]
                      (apply str (for [x (range w)]
                                   (if (or (= x 0) (= y 0) (= x (dec w)) (= y (dec h)))
                                     "#"
                                     (nth cells (+ (* y w) x)))))))
          empties (vec (for [y (range 1 (dec h)) x (range 1 (dec w))
                             :when (= "." (subs (rows y) x (inc x)))]
                         [x y]))
          [ex ey] (if (seq empties) (nth empties (mod pick (count empties))) [1 1])
          rows (update rows ey #(str (subs % 0 ex) "." (subs % (inc ex))))]
      {:text (str/join "\n" rows)
       :camera {:pos [(+ ex fx) (+ ey fy)] :angle angle :fov fov}
       :projection projection})))

(deftest no-thing-pixel-in-front-of-a-nearer-wall
  ;; per column: wherever the things change the picture, a thing is
  ;; nearer than the wall there (depths derived apart from the pass)
  (let [r (tc/quick-check 60 (prop/for-all [{:keys [text camera projection]} gen-view]
                               (empty? (clipping-violations text camera projection 96 60)))
                          :seed seed)]
    (is (:pass? r) (pr-str (select-keys r [:seed :fail :shrunk])))))

(def behind-pillar
  ;; the camera at (2.5, 2.5) looking along +x; a wall pillar at cell (4, 2)
  ;; hides the lamp at (7, 2) (its half-width 0.15 subtends 1.9 degrees at
  ;; 4.5, the pillar 11 degrees or more)
  (str "##########\n"
       "#........#\n"
       "#.@.#..l.#\n"
       "#........#\n"
       "##########\n"))

(def in-the-open (str/replace behind-pillar "#.@.#..l.#" "#.@....l.#"))

(deftest a-thing-behind-a-pillar-is-not-drawn-in-the-open-it-is
  (each [projection camera/projections
          fog? [false true]]
    (testing (str (name projection) " fog " fog?)
      (let [cam {:pos [2.5 2.5] :angle 0 :fov 66}
            w 120 h 80
            opts {:settings {:fog? fog?}}
            px #(:px (render (grid/parse % "t") cam projection w h opts))]
        (is (= (px behind-pillar) (px (without-things behind-pillar)))
            "behind the pillar: the picture is the same as without the lamp")
        (let [changed (changed-columns (px in-the-open) (px (without-things in-the-open)) w)]
          (is (seq changed) "in the open: the lamp changes the picture")
          (is (contains? changed (quot w 2)) "the lamp straight ahead shows in the centre columns")
          (is (< (count changed) 12) "and only in a few columns (it is thin)"))))))

(deftest records-are-far-to-near-and-culled
  (let [text (str "############\n"
                  "#..........#\n"
                  "#.p.b.l.t.p#\n"
                  "#..........#\n"
                  "#....@.....#\n"
                  "#..........#\n"
                  "#.p.b.l.t.p#\n"
                  "############\n")
        g (grid/parse text "t")]
    (each [projection camera/projections]
      (let [sp (sprites/sprites)
            cam {:pos [5.5 4.5] :angle 270 :fov 150}
            n (sprites/prepare! sp g cam (:code (camera/projection projection)) 200 js/Infinity)
            ^js recs (.-records sp)
            ls (mapv #(aget recs (+ 2 (* % sprites/fields))) (range n))]
        (testing (name projection)
          (is (= ls (sort > ls)) "farthest first")
          ;; looking north (-y): the row y = 2 is ahead, the row y = 6 behind
          (is (every? #(< (aget recs (+ 1 (* % sprites/fields))) 0) (range n)) "only things ahead")
          (is (= 5 n) (str n " things in a 150-degree view of the five ahead")))))))

(deftest far-to-near-a-nearer-thing-covers-a-farther-one
  ;; a barrel (0.6 tall) at 2 in front of a pillar (1 tall) at 5 on the
  ;; view's axis: the pillar's top shows above the barrel, the barrel,
  ;; drawn last, covers the rest of it
  (let [text (str "##########\n"
                  "#........#\n"
                  "#.@.b..p.#\n"
                  "#........#\n"
                  "##########\n")
        near-text (str/replace text "#.@.b..p.#" "#.@.b....#")
        cam {:pos [2.5 2.5] :angle 0 :fov 66}
        w 120 h 80 x (quot w 2)]
    (each [projection camera/projections]
      (testing (name projection)
        (let [both (:px (render (grid/parse text "t") cam projection w h))
              near-only (:px (render (grid/parse near-text "t") cam projection w h))
              far-only (:px (render (grid/parse (str/replace text "#.@.b..p.#" "#.@....p.#") "t") cam projection w h))
              at #(%1 (+ (* %2 w) x))]
          ;; the barrel spans rows 36-59 of the centre column, the pillar 32-47
          (is (every? #(= (at both %) (at near-only %)) (range 37 59)) "the barrel over the pillar")
          (is (every? #(= (at both %) (at far-only %)) (range 32 35)) "the pillar's top above the barrel")
          (is (not= (at near-only 33) (at far-only 33))))))))

(deftest scaled-by-distance-every-projection
  ;; the same lamp at twice the distance covers about half the rows
  (each [projection camera/projections]
    (let [cam {:pos [1.5 2.5] :angle 0 :fov 66}
          w 160 h 120
          rows-at (fn [text]
                    (let [a (:px (render (grid/parse text "t") cam projection w h))
                          b (:px (render (grid/parse (without-things text) "t") cam projection w h))
                          x (quot w 2)]
                      (count (filter #(not= (a (+ (* % w) x)) (b (+ (* % w) x))) (range h)))))
          near (rows-at (str "############\n" "#..........#\n" "#@.p.......#\n" "#..........#\n" "############\n"))
          far (rows-at (str "############\n" "#..........#\n" "#@.....p...#\n" "#..........#\n" "############\n"))]
      (testing (name projection)
        ;; the pillar (opaque down its centre) at 2 and at 6 map units: a third of the height, give or take a row and its transparent texels
        (is (< 2.4 (/ near (max far 1)) 3.6) (str near " rows near, " far " far"))))))

(defn- assembled
  "The pixels of a frame drawn strip by strip from a worker's messages
  (raycaster.render.frame's ray and style messages), put side by side."
  [{:keys [bufs plan]} w h k]
  (let [^sprites/Sprites sp (:sprites bufs)
        rays (:rays bufs)
        cols (if (== w (.-n ^js rays)) rays (camera/aim! (:cols bufs) (:camera plan) (:projection plan)))
        style (assoc (:style plan) :things {:records (.-records sp) :n (.-n sp)})
        out (js/Uint32Array. (* w h))
        m (frame/ray-message rays (when-not (identical? rays cols) cols))
        sm (frame/style-message style)]
    (each [[x0 sw] (frame/split w k)]
      (let [[r c] (frame/message-rays m)
            fb (pixels/strip w x0 sw h)
            px (.-pixels ^pixels/Framebuffer (frame/draw! fb r (frame/message-style sm (or c r)) {}))]
        (dotimes [y h]
          (.set out (.subarray px (* y sw) (* (inc y) sw)) (+ (* y w) x0)))))
    (vec out)))

(deftest strips-draw-the-things-as-the-whole-frame-does
  (let [text (str "############\n"
                  "#..........#\n"
                  "#.p.b.l.t.p#\n"
                  "#..........#\n"
                  "#....@.....#\n"
                  "#..#.......#\n"
                  "#.p.b.l.t.p#\n"
                  "############\n")
        g (grid/parse text "t")]
    (each [projection camera/projections
            [w h rays] [[101 67 101] [101 67 37]]
            fog? [false true]]
      (let [r (render g {:pos [5.5 4.5] :angle 250 :fov 100} projection w h {:rays rays :settings {:fog? fog?}})]
        (is (pos? (.-n ^sprites/Sprites (:sprites (:bufs r)))) "things in view")
        (each [k [2 3 4]]
          (is (= (:px r) (assembled r w h k))
              (str (name projection) " " rays " rays, fog " fog? ", " k " strips")))))))

(deftest the-work-is-bounded
  (testing "a grid past the scan limit is looked at only around the camera"
    (let [n 300
          ;; a 300 x 300 field with a thing in every other cell: 22,500 things
          rows (for [y (range n)]
                 (apply str (for [x (range n)] (if (and (even? x) (even? y) (not (and (= x 150) (= y 150)))) "l" "."))))
          g (grid/parse (str/join "\n" (assoc (vec rows) 151 (str (subs (nth rows 151) 0 151) "@" (subs (nth rows 151) 152)))) "field")
          sp (sprites/sprites)
          cnt (sprites/prepare! sp g {:pos [151.5 151.5] :angle 0 :fov 170} 0 320 js/Infinity)
          ^js recs (.-records sp)]
      (is (< sprites/scan-all-limit (grid/thing-count g)))
      (is (= sprites/max-drawn cnt) "the view holds more than the cap: the cap")
      (is (every? #(<= (aget recs (+ 2 (* % sprites/fields))) (* sprites/window-radius 1.5))
                  (range cnt))
          "every kept thing within the window")))
  (testing "with fog, nothing past the rays' reach"
    (let [row (fn [& cells] (apply str (for [x (range 40)] (get (apply hash-map cells) x "."))))
          g (grid/parse (str (row 38 "l") "\n" (row 1 "@" 8 "l") "\n" (row)) "long")
          sp (sprites/sprites)
          cnt (sprites/prepare! sp g {:pos [1.5 1.5] :angle 0 :fov 66} 0 100 20)]
      (is (= 1 cnt) "the lamp 7 cells away, not the one 37 away"))))
