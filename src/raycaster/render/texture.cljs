(ns raycaster.render.texture
  "Procedural textures, generated deterministically (fixed seeds, no image
  files), and the texture coordinate of a wall hit.

  A texture is `size` x `size` texels (64, a power of two, so a coordinate
  wraps with a mask) of opaque RGBA pixel values in a `Uint32Array` (the
  framebuffer's format: little-endian RGBA). Four patterns (brick, stone,
  wood planks, metal panels), each wall character tinted by its own colour,
  so the same character always gets the same texture and different
  characters differ. Pure: nothing here touches the DOM."
  (:require [raycaster.render.palette :as palette]
            [raycaster.render.pixels :refer [rgb]]))

(def ^:const size "Texels along each side of a texture." 64)
(def ^:const bits "log2 of `size`." 6)
(def ^:const mask "`size` - 1, for wrapping a texel coordinate." 63)
(def ^:const texels "Texels in one texture." 4096)

(def seed "The seed every texture is generated from." 0x5eed7)

;; ---------------------------------------------------------------------------
;; Deterministic noise

(defn hash2
  "A pseudo-random number in [0, 1) for integer lattice point (x, y) and
  `salt`: a 32-bit integer hash (multiply-xorshift, as in Wang's and
  Jenkins' integer hashes)."
  [x y salt]
  (let [h (bit-xor (js/Math.imul (bit-or x 0) 0x27d4eb2d)
                   (js/Math.imul (bit-or y 0) 0x165667b1)
                   (js/Math.imul (bit-or salt 0) 0x9e3779b9))
        h (js/Math.imul (bit-xor h (unsigned-bit-shift-right h 15)) 0x85ebca6b)
        h (js/Math.imul (bit-xor h (unsigned-bit-shift-right h 13)) 0xc2b2ae35)
        h (bit-xor h (unsigned-bit-shift-right h 16))]
    (/ (unsigned-bit-shift-right h 0) 4294967296)))

(defn- smooth [t] (* t t (- 3 (* 2 t))))

(defn- wrap
  "Integer `a` modulo positive integer `n`, in [0, n): `mod`'s answer
  without its generic sign test (the noise calls it four times a texel)."
  [a n]
  (let [m (js-mod a n)] (if (< m 0) (+ m n) m)))

(defn- value-noise
  "Smoothly interpolated lattice noise in [0, 1) at (x, y) texels, lattice
  spacing `cell` texels, wrapping every `size` texels so the texture tiles."
  [x y cell salt]
  (let [n (quot size cell)
        gx (/ x cell) gy (/ y cell)
        ix (js/Math.floor gx) iy (js/Math.floor gy)
        fx (smooth (- gx ix)) fy (smooth (- gy iy))
        x0 (wrap ix n) x1 (wrap (inc ix) n) y0 (wrap iy n) y1 (wrap (inc iy) n)
        a (hash2 x0 y0 salt) b (hash2 x1 y0 salt)
        c (hash2 x0 y1 salt) d (hash2 x1 y1 salt)]
    (+ (* (- 1 fy) (+ a (* fx (- b a)))) (* fy (+ c (* fx (- d c)))))))

(defn fractal
  "Three octaves of `value-noise`, in [0, 1)."
  [x y salt]
  (/ (+ (* 4 (value-noise x y 16 salt)) (* 2 (value-noise x y 8 (+ salt 1)))
        (value-noise x y 4 (+ salt 2)))
     7))

;; ---------------------------------------------------------------------------
;; Patterns: per texel a brightness (about 0.2 .. 1.2) and whether it is
;; mortar / gap (drawn in a neutral colour rather than the tint).

(defn- brick
  [x y salt]
  (let [row (quot y 16)
        bx (+ x (if (odd? row) 16 0))
        col (quot (mod bx size) 32)
        mortar? (or (< (mod y 16) 2) (< (mod bx 32) 2))
        shade (+ 0.72 (* 0.3 (hash2 col row salt)))
        grain (* 0.25 (fractal x y salt))]
    [(if mortar? (+ 0.55 grain) (+ shade grain -0.12)) mortar?]))

(def ^:private stone-points
  "Per salt, the 6 x 6 jittered feature points `stone` compares a texel
  with (lattice cells -1..4 on each axis, wrapped every 4): a Float64Array
  of x, y and the point's id (wx + 4 wy) per point, in the order `stone`
  visits them. Computed once per salt; the same doubles the texel loop
  would compute."
  (let [cache (js/Map.)]
    (fn [salt]
      (or (.get cache salt)
          (let [a (js/Float64Array. (* 3 36))]
            (dotimes [k 36]
              (let [gy (dec (quot k 6)) gx (dec (mod k 6))
                    wx (mod gx 4) wy (mod gy 4)]
                (aset a (* 3 k) (* 16 (+ gx 0.15 (* 0.7 (hash2 wx wy salt)))))
                (aset a (+ (* 3 k) 1) (* 16 (+ gy 0.15 (* 0.7 (hash2 wx wy (+ salt 7))))))
                (aset a (+ (* 3 k) 2) (+ wx (* 4 wy)))))
            (.set cache salt a)
            a)))))

(defn- stone
  ;; irregular blocks: cellular noise (Worley 1996) on a wrapped 4x4 jittered
  ;; grid; a texel near the border between its two nearest points is a crack
  [x y salt]
  (let [^js pts (stone-points salt)
        ;; the nearest and second nearest point, rows then columns
        [d1 d2 id] (loop [k 0, b 1e9, s 1e9, i 0]
                     (if (== k 36)
                       [b s i]
                       (let [d (js/Math.hypot (- x (aget pts (* 3 k))) (- y (aget pts (+ (* 3 k) 1))))]
                         (cond (< d b) (recur (inc k) d b (aget pts (+ (* 3 k) 2)))
                               (< d s) (recur (inc k) b d i)
                               :else (recur (inc k) b s i)))))
        crack? (< (- d2 d1) 1.6)
        shade (+ 0.62 (* 0.3 (hash2 id 0 (+ salt 3))))]
    [(if crack? 0.32 (+ shade (* 0.3 (fractal x y salt)) (* -0.004 d1))) false]))

(defn- wood
  [x y salt]
  (let [plank (quot x 16)
        gap? (< (mod x 16) 1)
        ;; planks end at staggered heights
        cut (* 16 (js/Math.floor (* 4 (hash2 plank 0 salt))))
        end? (< (mod (+ y cut) size) 1)
        grain (js/Math.sin (+ (* 0.9 (+ (mod x 16) (* 5 (value-noise x y 16 salt))))
                              (* 0.08 y)))
        shade (+ 0.7 (* 0.22 (hash2 plank 1 salt)))]
    [(if (or gap? end?) 0.3 (+ shade (* 0.1 grain) (* 0.18 (fractal x y (+ salt 5))))) false]))

(defn- metal
  [x y salt]
  (let [px (mod x 32) py (mod y 32)
        edge (cond (or (< px 1) (< py 1)) 1.25     ; lit top and left edges
                   (or (> px 30) (> py 30)) 0.45   ; shadowed bottom and right
                   :else nil)
        rivet? (and (#{3 28} px) (#{3 28} py))
        brushed (* 0.12 (value-noise x (* 8 y) 4 salt))]
    [(cond edge edge
           rivet? 1.3
           :else (+ 0.78 brushed (* 0.1 (hash2 (quot x 32) (quot y 32) salt))))
     false]))

(defn- door
  ;; a door's leaf: vertical planks in a metal frame, a handle plate near
  ;; the open edge (u = 1: the leaf's end at s = 1 - f, raycaster.door)
  [x y salt]
  (let [frame? (or (< x 3) (> x 60) (< y 3) (> y 60))
        rail? (< (js/Math.abs (- y 32)) 2)
        plate? (and (> x 50) (< x 58) (> y 26) (< y 38))
        gap? (< (mod (- x 3) 12) 1)
        grain (* 0.15 (fractal x (* 3 y) salt))]
    [(cond frame? (if (or (< x 1) (< y 1)) 1.2 0.55)
           plate? (if (< (js/Math.hypot (- x 54) (- y 32)) 2) 0.3 1.25)
           rail? 0.6
           gap? 0.3
           :else (+ 0.75 grain (* 0.12 (hash2 (quot (- x 3) 12) 0 salt))))
     false]))

(defn- jamb
  ;; a door's jamb, the wall face beside the leaf: a steel channel, its
  ;; middle slot the groove the leaf slides into
  [x y salt]
  (let [slot? (< (js/Math.abs (- x 31.5)) 3)
        lip? (or (< x 2) (> x 61))]
    [(cond slot? 0.25
           lip? 1.2
           :else (+ 0.7 (* 0.15 (value-noise x (* 6 y) 4 salt)) (if (zero? (mod y 16)) -0.25 0)))
     false]))

(def patterns
  "The pattern names, in the order `tile-pattern` cycles through them."
  [:brick :stone :wood :metal])

(def ^:private pattern-fns {:brick brick :stone stone :wood wood :metal metal :door door :jamb jamb})

(def door-rgb "The tint of a door's leaf texture." [150 104 62])
(def jamb-rgb "The tint of a door's jamb texture." [120 128 140])

(def ^:const jamb-slot
  "The atlas slot of the jamb texture: code 0's (an empty cell, never a
  wall hit). The door codes' slots (`|` 124, `-` 45) hold the door texture."
  0)

(defn tile-pattern
  "The pattern keyword of wall tile code `code` (a char code): a few
  characters are named (`raycaster.render.palette/named`), the others
  cycle through `patterns` by code."
  [code]
  (or (palette/named-patterns (js/String.fromCharCode code))
      (nth patterns (mod code (count patterns)))))

(defn generate
  "A texture of `pattern` (a keyword of `patterns`) tinted [r g b] (0-255),
  from salt `salt`: a fresh Uint32Array of `texels`, row-major (texel (u, v)
  at v * size + u, u across, v down)."
  [pattern [r g b] salt]
  (let [f (pattern-fns pattern)
        out (js/Uint32Array. texels)]
    (dotimes [y size]
      (dotimes [x size]
        (let [[k mortar?] (f x y salt)]
          (aset out (+ (* y size) x)
                (if mortar?
                  (rgb (* k 150) (* k 146) (* k 138))
                  (rgb (* k r) (* k g) (* k b)))))))
    out))

;; ---------------------------------------------------------------------------
;; Texture sets

(deftype TextureSet [atlas floor ceiling
                     ;; the same texels as Int32Arrays, for the renderer's loops
                     signed-atlas signed-floor signed-ceiling])

(def ^:const dark-offset
  "Where the y-side (darker) wall textures start in a TextureSet's atlas."
  (* 128 texels))

(defn- darken [p k]
  (rgb (* k (bit-and p 255)) (* k (bit-and (unsigned-bit-shift-right p 8) 255))
       (* k (bit-and (unsigned-bit-shift-right p 16) 255))))

(def ^:private grey-level
  "The grey a pattern's brightness 1 is stored as (brighter texels up to
  255 / grey-level keep their highlight)."
  196)

(defn texture-set
  "Every texture the renderer uses, for tile colours `tile-rgb` (a function
  of a char code to [r g b]): a `TextureSet` of

  - `atlas`: a Uint32Array of 256 wall textures: one per char code, texture
    `code` at offset code * texels, stored column by column (texel (u, v)
    at code * texels + u * size + v, the order a wall column reads them),
    then the same 128 shaded to 70 % for y-facing sides from `dark-offset`;
    the door codes (`|`, `-`) hold the door's leaf texture and code 0 (an
    empty cell, never hit) the jamb's (`jamb-slot`);
  - `floor`, `ceiling`: one row-major texture each (texel (u, v) at
    v * size + u);
  - `signed-atlas`, `signed-floor`, `signed-ceiling`: Int32Array views of
    the same three (see `raycaster.render.pixels/framebuffer` for why).

  Deterministic: the same `tile-rgb` gives the same texels."
  [tile-rgb]
  (let [atlas (js/Uint32Array. (* 256 texels))
        ;; scratch: a code's lit and dark pixel per grey level (rgb is opaque, never 0)
        lit-of (js/Uint32Array. 256) dark-of (js/Uint32Array. 256)
        ;; one grey texture per pattern and salt, tinted per character below
        greys (atom {})
        grey (fn [pattern salt]
               (or (@greys [pattern salt])
                   (let [t (generate pattern [grey-level grey-level grey-level] salt)]
                     (swap! greys assoc [pattern salt] t)
                     t)))]
    (dotimes [code 128]
      (let [door? (or (== code 124) (== code 45))
            jamb? (== code jamb-slot)
            pattern (cond door? :door jamb? :jamb :else (tile-pattern code))
            ^js g (grey pattern (+ seed (mod code 3)))
            [r gr b] (cond door? door-rgb jamb? jamb-rgb :else (tile-rgb code))
            base (* code texels)]
        ;; a grey texel's lit and dark values depend on its grey level only:
        ;; one table of each per code (filled on first use, 0 = not yet)
        (.fill lit-of 0) (.fill dark-of 0)
        (dotimes [u size]
          (dotimes [v size]
            (let [p (aget g (+ (* v size) u))
                  ;; grey brightness (grey-level = 1) times the tile colour;
                  ;; mortar (the one non-grey colour) keeps its own hue
                  pr (bit-and p 255) pg (bit-and (unsigned-bit-shift-right p 8) 255)
                  pb (bit-and (unsigned-bit-shift-right p 16) 255)
                  i (+ base (* u size) v)]
              (if (and (== pr pg) (== pg pb))
                (do (when (zero? (aget lit-of pr))
                      (let [lit (rgb (/ (* pr r) grey-level) (/ (* pr gr) grey-level) (/ (* pr b) grey-level))]
                        (aset lit-of pr lit)
                        (aset dark-of pr (darken lit 0.7))))
                    (aset atlas i (aget lit-of pr))
                    (aset atlas (+ dark-offset i) (aget dark-of pr)))
                (let [lit (rgb (+ (* 0.5 pr) (* 0.25 r)) (+ (* 0.5 pg) (* 0.25 gr))
                               (+ (* 0.5 pb) (* 0.25 b)))]
                  (aset atlas i lit)
                  (aset atlas (+ dark-offset i) (darken lit 0.7)))))))))
    (let [floor (generate :stone [150 132 112] (+ seed 11))
          ceiling (generate :wood [100 94 88] (+ seed 12))
          signed (fn [^js a] (js/Int32Array. (.-buffer a)))]
      (TextureSet. atlas floor ceiling (signed atlas) (signed floor) (signed ceiling)))))

(defn set-arrays
  "TextureSet `ts`'s three textures, `#js [atlas floor ceiling]`, to post
  to a worker (raycaster.parallel): `from-arrays` makes the set again."
  [^TextureSet ts]
  #js [(.-atlas ts) (.-floor ts) (.-ceiling ts)])

(defn from-arrays
  "The TextureSet of `set-arrays`'s `#js [atlas floor ceiling]` (Uint32Arrays)."
  [^js a]
  (let [atlas (aget a 0) floor (aget a 1) ceiling (aget a 2)
        signed (fn [^js x] (js/Int32Array. (.-buffer x) (.-byteOffset x) (.-length x)))]
    (TextureSet. atlas floor ceiling (signed atlas) (signed floor) (signed ceiling))))

(defn wall-texel
  "Texel (u, v), texel coordinates 0..63, of the wall texture of char code
  `code` in TextureSet `ts`; the y-side shade when `dark?`."
  [^TextureSet ts code u v dark?]
  (aget (.-atlas ts) (+ (if dark? dark-offset 0) (* code texels) (* u size) v)))

;; ---------------------------------------------------------------------------
;; Texture coordinates

(def ^:private below-one
  "The largest double below 1."
  (- 1 (js/Math.pow 2 -53)))

(defn leaf-u
  "The door texture's u in [0, 1) of a leaf hit whose RayBuffer `door-u`
  is `u` (raycaster.door/leaf-u: s + f, 1 at the leaf's open edge),
  clamped like `face-u`."
  [u]
  (js/Math.min below-one (js/Math.max 0 u)))

(defn face-u
  "The texture coordinate u in [0, 1) of a wall hit: the hit point's position
  along the face it entered, left to right as seen from outside the wall,
  so no face shows its texture mirrored. `side` is the cast's side code (0:
  crossed a vertical line x = k, 1: a horizontal line y = k, 2: none);
  (dx, dy) the ray's direction, (hx, hy) the hit point, (cx, cy) the hit
  cell, map units.

  On an x side u follows y, on a y side x, measured from the cell's own
  edge and clamped into [0, 1), so a point rounded just outside its cell, or
  exactly on its far corner, reads the nearest edge texel. A ray going +x
  sees y grow to its right (y grows down), one going -x sees it shrink: the
  -x (east) face and the +y-going (north) face count from the other end."
  [side dx dy hx hy cx cy]
  (let [x-side (== side 0)
        f (if x-side (- hy cy) (- hx cx))
        mirrored (if x-side (< dx 0) (and (== side 1) (> dy 0)))
        u (if mirrored (- 1 f) f)]
    (js/Math.min below-one (js/Math.max 0 u))))

(defn hit-u
  "The texture coordinate u in [0, 1) of a hit on tile `tile` (its code,
  the jamb flag left off): a door's leaf (`|` 124, `-` 45) reads the u its
  hit wrote (`door-u`, `leaf-u`), any other face `face-u` of the other
  arguments. What the 3D view draws and the meter measures."
  [tile side dx dy hx hy cx cy door-u]
  (if (or (== tile 124) (== tile 45))
    (leaf-u door-u)
    (face-u side dx dy hx hy cx cy)))
