(ns raycaster.things
  "The kinds of things (sprites) a map's lowercase letters stand for: what
  each looks like, how big it is, whether it blocks movement. Pure.

  Four kinds, in `kinds` order (a kind is its index there):
  - 0 pillar (`p`): a stone column with a base and a capital, blocks;
  - 1 barrel (`b`): a wooden barrel with iron hoops, blocks;
  - 2 lamp (`l`): a thin iron pole with a glowing head, does not block;
  - 3 plant (`t`): a clay pot of leaves, does not block.
  Every other letter a-z is a thing too: it draws, and blocks, as the kind
  whose index is its char code mod 4 (`a`, 97, is a barrel; `c`, 99, a
  plant; `d`, 100, a pillar; `e`, 101, a barrel ...): `kind-of`.

  A thing is drawn as a billboard facing the camera, standing on the floor
  at its cell's centre, `:width` map units wide and `:height` tall (a wall
  is 1 tall). Its texture is `tex/size` x `tex/size` texels stretched over
  that box, generated procedurally like the walls' (raycaster.render.texture, the
  same seed and noise), with `transparent` texels around its shape."
  (:require [raycaster.render.pixels :refer [rgb]]
            [raycaster.render.texture :as tex]))

(def kinds
  "The kinds of things, by index: `:letter` (the map character naming it),
  `:name`, `:blocks?` (stops the player, and collides as a solid cell
  would), `:width` and `:height` of its billboard in map units."
  [{:letter "p" :name "pillar" :blocks? true :width 0.5 :height 1.0}
   {:letter "b" :name "barrel" :blocks? true :width 0.55 :height 0.6}
   {:letter "l" :name "lamp" :blocks? false :width 0.3 :height 0.9}
   {:letter "t" :name "plant" :blocks? false :width 0.6 :height 0.7}])

(def kind-count "How many kinds there are." (count kinds))

(def ^:private named-kinds
  (into {} (map-indexed (fn [i {:keys [letter]}] [(.charCodeAt letter 0) i])) kinds))

(defn kind-of
  "The kind index (into `kinds`) of thing letter char code `code` (97-122):
  the named letters' own kind, any other letter's code mod `kind-count`."
  [code]
  (or (named-kinds code) (mod code kind-count)))

(defn blocks?
  "True when a thing of letter char code `code` blocks movement (its
  kind's `:blocks?`)."
  [code]
  (:blocks? (nth kinds (kind-of code))))

(def widths
  "The kinds' billboard widths, map units, a Float64Array by kind index
  (for the sprite pass's loops)."
  (js/Float64Array.from (map :width kinds)))

(def heights
  "The kinds' billboard heights, map units, a Float64Array by kind index."
  (js/Float64Array.from (map :height kinds)))

(def kind-codes
  "The kind index of every char code 0-255 (only 97-122 are things), a
  Uint8Array: `kind-of` for the sprite pass's loops."
  (let [a (js/Uint8Array. 256)]
    (doseq [c (range 97 123)] (aset a c (kind-of c)))
    a))

(def transparent
  "The value of a transparent texel (alpha 0): the sprite pass skips it."
  0)

;; ---------------------------------------------------------------------------
;; Shapes: per texel, at (x, y) map units in the billboard (x across from
;; its centre line, y down from its top), a colour [r g b] times a
;; brightness, or nil where the thing is not (transparent).

(defn- cylinder
  "Brightness of a vertical cylinder of radius `r` seen at offset `x` from
  its axis, lit from the left: Lambert's cosine of the surface normal
  (x / r across) against a light at 35 degrees."
  [x r]
  (let [nx (/ x r)
        nz (js/Math.sqrt (js/Math.max 0 (- 1 (* nx nx))))]
    (+ 0.35 (* 0.75 (js/Math.max 0 (+ (* nz 0.82) (* nx -0.57)))))))

(defn- pillar [x y w h salt]
  (let [half (/ w 2)
        ax (js/Math.abs x)
        band? (or (< y (* 0.1 h)) (> y (* 0.9 h)))
        r (if band? half (* 0.72 half))]
    (when (< ax r)
      (let [flute (if band? 1 (+ 0.85 (* 0.15 (js/Math.cos (* 28 (/ x half))))))
            ring (if (or (< (js/Math.abs (- y (* 0.1 h))) 0.012) (< (js/Math.abs (- y (* 0.9 h))) 0.012)) 0.6 1)
            noise (* 0.25 (tex/fractal (* 64 (/ (+ x half) w)) (* 64 (/ y h)) salt))]
        [[178 172 158] (* (cylinder x r) flute ring (+ 0.85 noise))]))))

(defn- barrel [x y w h salt]
  (let [t (/ y h)
        r (* (/ w 2) (+ 0.84 (* 0.16 (js/Math.sin (* js/Math.PI t)))))
        ax (js/Math.abs x)]
    (when (and (< ax r) (> t 0.02))
      (let [hoop? (some #(< (js/Math.abs (- t %)) 0.045) [0.14 0.5 0.86])
            stave (js/Math.floor (* 7 (/ (+ x r) (* 2 r))))
            seam? (< (mod (* 7 (/ (+ x r) (* 2 r))) 1) 0.08)
            lit (cylinder x r)]
        (if hoop?
          [[120 120 128] (* 1.1 lit)]
          [[156 100 52] (* lit (if seam? 0.55 1)
                           (+ 0.8 (* 0.2 (tex/hash2 stave 3 salt)))
                           (+ 0.85 (* 0.3 (tex/fractal (* 6 (+ x r) 64) (* 2 y 64) salt))))])))))

(defn- lamp [x y w h _salt]
  (let [ax (js/Math.abs x)
        head-y (* 0.17 h) head-r (* 0.46 w)
        dy (- y head-y)
        d (js/Math.hypot x dy)]
    (cond
      ;; the glowing head: white-hot at its centre, yellow at its rim
      (< d head-r) (let [k (/ d head-r)] [[255 (- 236 (* 60 k)) (- 170 (* 130 k))] (- 1.25 (* 0.35 k))])
      ;; its cap and the pole below it
      (and (< ax (* 0.5 head-r)) (< (js/Math.abs (+ dy head-r)) 0.02)) [[70 70 76] 1]
      (and (< ax (* 0.09 w)) (> y head-y)) [[80 80 88] (cylinder x (* 0.09 w))]
      ;; the foot
      (and (> y (* 0.94 h)) (< ax (* 0.4 w))) [[70 70 78] (cylinder x (* 0.4 w))]
      :else nil)))

(defn- plant [x y w h salt]
  (let [pot-top (- h 0.24)
        ax (js/Math.abs x)]
    (if (> y pot-top)
      ;; a clay pot narrowing toward its foot, with a rim
      (let [t (/ (- y pot-top) 0.24)
            r (* (/ w 2) (- 0.62 (* 0.2 t)))]
        (when (< ax r)
          [[176 96 60] (* (cylinder x r) (if (< t 0.15) 1.15 1))]))
      ;; leaves: blades fanning out from the pot's mouth, noise for their veins
      (let [dx x dy (- pot-top y)
            a (js/Math.atan2 dx dy)                 ; 0 straight up
            len (js/Math.hypot dx dy)
            blade (* 9 (/ (+ a 1.6) 3.2))
            k (- blade (js/Math.floor blade))
            reach (* (- h 0.24) (+ 0.55 (* 0.45 (tex/hash2 (js/Math.floor blade) 5 salt))))
            width (* 0.5 (- 1 (/ len reach)))]
        (when (and (< (js/Math.abs a) 1.45) (< len reach) (< (js/Math.abs (- k 0.5)) width))
          [[70 150 60] (+ 0.55 (* 0.5 (- 1 (/ len reach))) (* 0.3 (tex/fractal (* 64 (/ (+ x (/ w 2)) w)) (* 64 (/ y h)) salt)))])))))

(def ^:private shapes [pillar barrel lamp plant])

(defn generate
  "The texture of kind index `k`: a fresh Uint32Array of `tex/texels`,
  stored column by column as the walls' atlas is (texel (u, v) at u *
  size + v, u across, v down), each texel the kind's colour at that point
  of its billboard (texel centres, map units) or `transparent`.
  Deterministic (`tex/seed`)."
  [k]
  (let [shape (nth shapes k)
        {:keys [width height]} (nth kinds k)
        out (js/Uint32Array. tex/texels)]
    (dotimes [u tex/size]
      (dotimes [v tex/size]
        (let [x (* width (- (/ (+ u 0.5) tex/size) 0.5))
              y (* height (/ (+ v 0.5) tex/size))
              [[r g b] lit] (or (shape x y width height (+ tex/seed 31 k)) [nil nil])]
          ;; deliberate mutation: the fresh texture
          (aset out (+ (* u tex/size) v)
                (if r (rgb (* r lit) (* g lit) (* b lit)) transparent)))))
    out))

;; deliberate mutation: the textures, once generated here or adopted from the page
(defonce ^:private texture-box (atom nil))

(def textures
  "Every kind's texture in one Int32Array (the framebuffer's signed
  pixels, raycaster.render.pixels): kind k's texel (u, v) at k * texels +
  u * size + v; `transparent` (0) where the thing is not, every other
  texel opaque (deref it). Generated on first use, unless
  `adopt-textures!` gave them."
  (reify IDeref
    (-deref [_]
      (or @texture-box
          (let [a (js/Int32Array. (* kind-count tex/texels))]
            (dotimes [k kind-count]
              (.set a (js/Int32Array. (.-buffer (generate k))) (* k tex/texels)))
            (reset! texture-box a))))))

(defn adopt-textures!
  "Uses Int32Array `a` (the page's `textures`) as `textures`. Returns `a`."
  [a]
  (reset! texture-box a))
