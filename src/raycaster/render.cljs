(ns raycaster.render
  "Drawing into a framebuffer: a `Uint32Array` of RGBA pixels that the page
  wraps in an `ImageData` and the CLI encodes as PNG. Nothing here touches a
  canvas, so frames render under Node and in tests.

  The renderer only consumes a cast `RayBuffer`: screen column x shows ray
  floor(x * rays / width), a wall column `height / distance` pixels tall
  centred on the horizon (the seed's projection)."
  (:require [raycaster.cast :as cast]))

(deftype Framebuffer [width height pixels bytes])

(defn framebuffer
  "A `width` x `height` pixel framebuffer, all pixels transparent black.
  `pixels` is a Uint32Array, `bytes` a Uint8ClampedArray over the same
  memory (RGBA order, as `ImageData` wants)."
  [width height]
  (let [buf (js/ArrayBuffer. (* 4 width height))]
    (Framebuffer. width height (js/Uint32Array. buf) (js/Uint8ClampedArray. buf))))

(defn rgb
  "An opaque pixel value from 0-255 channels, for a little-endian
  Uint32Array over RGBA bytes (every platform this runs on)."
  [r g b]
  (unsigned-bit-shift-right
   (bit-or (bit-shift-left 255 24) (bit-shift-left b 16) (bit-shift-left g 8) r) 0))

(defn channels
  "The [r g b a] channels (0-255) of pixel value `p`."
  [p]
  [(bit-and p 255) (bit-and (unsigned-bit-shift-right p 8) 255)
   (bit-and (unsigned-bit-shift-right p 16) 255) (unsigned-bit-shift-right p 24)])

(def ^:private named-colours
  {"1" [196 64 56] "2" [64 160 80] "3" [64 96 200] "4" [216 184 64]
   "5" [160 88 192] "6" [64 176 176] "#" [150 150 156] "B" [168 96 64]
   "W" [220 220 210] "G" [96 120 72]})

(defn- hue->rgb
  "A saturated colour for hue `h` in [0, 1), as [r g b] 0-255."
  [h]
  (let [f (fn [n] (let [k (mod (+ n (* h 6)) 6)]
                    (js/Math.round (* 255 (- 0.85 (* 0.6 (max 0 (min k (- 4 k) 1))))))))]
    [(f 5) (f 3) (f 1)]))

(defn tile-rgb
  "The base [r g b] colour (0-255) of tile code `code` (a char code): a few
  characters have named colours, the others a hue hashed from the code."
  [code]
  (or (named-colours (js/String.fromCharCode code))
      (hue->rgb (mod (* code 0.618033988749895) 1))))

(def ^:private palette
  "Pixel values by tile code: index 2*code for a wall facing x, 2*code + 1
  for the darker y-facing side."
  (let [p (js/Uint32Array. 256)]
    (doseq [code (range 128)
            :let [[r g b] (tile-rgb code)]]
      (aset p (* 2 code) (rgb r g b))
      (aset p (inc (* 2 code)) (rgb (* r 0.7) (* g 0.7) (* b 0.7))))
    p))

(defn wall-colour
  "The pixel value of tile code `code` (1-127) as the minimap draws it: the
  x-facing side's colour."
  [code]
  (aget palette (* 2 code)))

(def default-style
  "Colours and fog of the 3D view: `:ceiling` and `:floor` as [r g b] pairs
  (horizon, edge), `:fog` [r g b], `:fog-distance` in map units (nil for
  none)."
  {:ceiling [[52 56 72] [24 26 36]]
   :floor [[70 62 54] [112 100 86]]
   :fog [40 42 52]
   :fog-distance 24})

(defn- lerp [a b f] (+ a (* (- b a) f)))

(defn- fill-rows!
  "Fills rows y0 (inclusive) to y1 (exclusive) with a vertical gradient from
  colour `c0` at row `from` to `c1` at row `to`."
  [^Framebuffer fb y0 y1 [r0 g0 b0] [r1 g1 b1] from to]
  (let [w (.-width fb) px (.-pixels fb)
        span (max 1 (- to from))]
    (loop [y y0]
      (when (< y y1)
        (let [f (/ (js/Math.abs (- y from)) span)]
          (.fill px (rgb (lerp r0 r1 f) (lerp g0 g1 f) (lerp b0 b1 f))
                 (* y w) (* (inc y) w))
          (recur (inc y)))))))

(defn draw-background!
  "Fills the framebuffer with the ceiling (top half) and floor (bottom half)
  gradients of `style` (see `default-style`). Returns `fb`."
  [^Framebuffer fb style]
  (let [{:keys [ceiling floor]} (merge default-style style)
        h (.-height fb)
        half (js/Math.floor (/ h 2))]
    (fill-rows! fb 0 half (second ceiling) (first ceiling) 0 half)
    (fill-rows! fb half h (first floor) (second floor) half h)
    fb))

(defn draw-walls!
  "Draws one wall slice per screen column from the cast RayBuffer `rays`:
  `height / distance` pixels tall, centred on the horizon, shaded darker on
  y-facing sides and fogged with distance per `style`. Columns whose ray
  missed are left as they are. Returns `fb`."
  [^Framebuffer fb ^cast/RayBuffer rays style]
  (let [{:keys [fog fog-distance]} (merge default-style style)
        w (.-width fb) h (.-height fb) px (.-pixels fb)
        n (.-n rays) dist (.-dist rays) tile (.-tile rays) side (.-side rays)
        [fr fg fb'] fog
        fog-k (if fog-distance (/ 1 fog-distance) 0)]
    (loop [x 0]
      (when (< x w)
        (let [r (js/Math.floor (/ (* x n) w))
              t (aget tile r)]
          (when (and (>= t 0) (< t 128))
            (let [d (aget dist r)
                  col-h (/ h d)
                  top (js/Math.max 0 (js/Math.floor (/ (- h col-h) 2)))
                  bottom (js/Math.min h (js/Math.ceil (/ (+ h col-h) 2)))
                  base (aget palette (+ (* 2 t) (if (= 1 (aget side r)) 1 0)))
                  f (js/Math.min 1 (* d fog-k))
                  colour (if (> f 0)
                           (rgb (lerp (bit-and base 255) fr f)
                                (lerp (bit-and (unsigned-bit-shift-right base 8) 255) fg f)
                                (lerp (bit-and (unsigned-bit-shift-right base 16) 255) fb' f))
                           base)]
              ;; deliberate mutation: one column of the reused framebuffer
              (loop [i (+ (* top w) x)]
                (when (< i (* bottom w))
                  (aset px i colour)
                  (recur (+ i w))))))
          (recur (inc x)))))
    fb))

(defn draw-view!
  "Draws the 3D view of the cast RayBuffer `rays` over the whole framebuffer:
  `draw-background!` then `draw-walls!`. `style` overrides keys of
  `default-style`. Returns `fb`."
  ([fb rays] (draw-view! fb rays nil))
  ([fb rays style]
   (draw-background! fb style)
   (draw-walls! fb rays style)))

(defn tint-columns!
  "Tints red the screen columns of every ray `i` with `(aget flags i)` = 1,
  for the accuracy overlay; `n` is the ray count. Returns `fb`."
  [^Framebuffer fb flags n]
  (let [w (.-width fb) h (.-height fb) px (.-pixels fb)]
    (loop [x 0]
      (when (< x w)
        (when (= 1 (aget flags (js/Math.floor (/ (* x n) w))))
          (loop [y 0]
            (when (< y h)
              (let [i (+ (* y w) x) p (aget px i)]
                ;; halfway to pure red: red channel (r + 255) / 2, green and blue halved
                (aset px i (unsigned-bit-shift-right
                            (bit-or (bit-shift-left 255 24)
                                    (bit-shift-left (bit-shift-right (bit-and p 0xff0000) 17) 16)
                                    (bit-shift-left (bit-shift-right (bit-and p 0xff00) 9) 8)
                                    (+ 128 (bit-shift-right (bit-and p 0xff) 1)))
                            0)))
              (recur (inc y)))))
        (recur (inc x))))
    fb))

(defn fill-rect!
  "Fills the pixels [x0, x1) x [y0, y1) (integers, clipped to the
  framebuffer) with `colour`. Returns nil."
  [^Framebuffer fb x0 y0 x1 y1 colour]
  (let [w (.-width fb) px (.-pixels fb)
        x0 (max 0 x0) y0 (max 0 y0) x1 (min w x1) y1 (min (.-height fb) y1)]
    (when (< x0 x1)
      (loop [y y0]
        (when (< y y1)
          (.fill px colour (+ (* y w) x0) (+ (* y w) x1))
          (recur (inc y)))))))

(defn draw-line!
  "A one-pixel line from (x0, y0) to (x1, y1), pixels, clipped to the box
  [bx0, bx1) x [by0, by1)."
  [^Framebuffer fb x0 y0 x1 y1 colour bx0 by0 bx1 by1]
  (let [w (.-width fb) px (.-pixels fb)
        ;; a line from inside the box is outside it after box-width +
        ;; box-height pixels: shorten longer ones (a missed ray's end point can
        ;; be very far away) so the loop stays bounded by the box
        far (+ (- bx1 bx0) (- by1 by0))
        len (js/Math.max (js/Math.abs (- x1 x0)) (js/Math.abs (- y1 y0)))
        k (if (> len far) (/ far len) 1)
        x1 (+ x0 (* k (- x1 x0))) y1 (+ y0 (* k (- y1 y0)))
        n (js/Math.ceil (js/Math.max (js/Math.abs (- x1 x0)) (js/Math.abs (- y1 y0)) 1))
        sx (/ (- x1 x0) n) sy (/ (- y1 y0) n)]
    (loop [k 0]
      (when (<= k n)
        (let [x (js/Math.floor (+ x0 (* k sx))) y (js/Math.floor (+ y0 (* k sy)))]
          (when (and (>= x bx0) (< x bx1) (>= y by0) (< y by1))
            (aset px (+ (* y w) x) colour))
          (recur (inc k)))))))

(defn minimap-layout
  "Where the minimap goes on a `width` x `height` framebuffer for `grid`:
  `{:x :y :w :h :scale}` in pixels (scale = pixels per map cell), at most a
  quarter of the width and a third of the height, 8 px from the top left."
  [width height grid]
  (let [gw (:width grid) gh (:height grid)
        scale (max 1 (js/Math.floor (min (/ (* width 0.25) gw) (/ (* height 0.34) gh))))]
    {:x 8 :y 8 :scale scale
     :w (min (* scale gw) (js/Math.floor (* width 0.25)))
     :h (min (* scale gh) (js/Math.floor (* height 0.34)))}))

(defn minimap-view
  "The minimap's `minimap-layout` on a `width` x `height` framebuffer for
  `grid` with the player at `[px py]` (map units), plus `:ox` `:oy`, the
  pixels the map is scrolled by (a map bigger than the box scrolls with the
  player): map point (mx, my) is drawn at (x + mx*scale - ox, y + my*scale - oy)."
  [width height grid [px py]]
  (let [{:keys [w h scale] :as l} (minimap-layout width height grid)]
    (assoc l
           :ox (max 0 (min (- (* (:width grid) scale) w) (- (* px scale) (/ w 2))))
           :oy (max 0 (min (- (* (:height grid) scale) h) (- (* py scale) (/ h 2)))))))

(defn view-cell
  "The map cell `[x y]` (integers) under pixel (sx, sy) of a view `v` of
  `minimap-view`'s shape, or nil outside its box."
  [{:keys [x y w h scale ox oy]} sx sy]
  (when (and (>= sx x) (< sx (+ x w)) (>= sy y) (< sy (+ y h)))
    [(js/Math.floor (/ (+ (- sx x) ox) scale)) (js/Math.floor (/ (+ (- sy y) oy) scale))]))

(defn mark-column!
  "Outlines the screen columns of ray `i` of `n` (the chosen ray of the
  explain mode) with two bright vertical lines, at least 3 pixels apart.
  Returns `fb`."
  [^Framebuffer fb i n]
  (let [w (.-width fb) h (.-height fb)
        x0 (js/Math.ceil (/ (* i w) n)) x1 (js/Math.ceil (/ (* (inc i) w) n))
        x0 (js/Math.min x0 (- x1 1)) c (js/Math.floor (/ (+ x0 x1) 2))
        l (js/Math.min (- x0 1) (- c 2)) r (js/Math.max x1 (+ c 2))
        colour (rgb 80 240 255)]
    (fill-rect! fb l 0 (inc l) h colour)
    (fill-rect! fb r 0 (inc r) h colour)
    fb))

(defn draw-minimap!
  "Draws a top-down map in the top left corner: walls in their colours, the
  rays of `rays` from `pos` (map units) to their hit points, and the player.
  Draws at most `max-lines` rays (evenly picked). Returns `fb`."
  ([fb grid rays pos] (draw-minimap! fb grid rays pos 128))
  ([^Framebuffer fb grid ^cast/RayBuffer rays [px py :as pos] max-lines]
   (let [{:keys [x y w h scale ox oy]} (minimap-view (.-width fb) (.-height fb) grid pos)
         gw (:width grid) tiles (:tiles grid)
         floor-c (rgb 20 20 26)
         ray-c (rgb 250 230 120)
         x1 (+ x w) y1 (+ y h)]
     (fill-rect! fb x y x1 y1 floor-c)
     (let [c0 (js/Math.floor (/ ox scale)) c1 (min gw (js/Math.ceil (/ (+ ox w) scale)))
           r0 (js/Math.floor (/ oy scale)) r1 (min (:height grid) (js/Math.ceil (/ (+ oy h) scale)))]
       (loop [cy r0]
         (when (< cy r1)
           (loop [cx c0]
             (when (< cx c1)
               (let [t (aget tiles (+ (* cy gw) cx))]
                 (when (and (pos? t) (< t 128))
                   (let [sx (- (+ x (* cx scale)) ox) sy (- (+ y (* cy scale)) oy)]
                     (fill-rect! fb (max x sx) (max y sy) (min x1 (+ sx scale)) (min y1 (+ sy scale))
                                 (aget palette (* 2 t))))))
               (recur (inc cx))))
           (recur (inc cy)))))
     (let [n (.-n rays)
           every (max 1 (js/Math.ceil (/ n max-lines)))
           sx (- (+ x (* px scale)) ox) sy (- (+ y (* py scale)) oy)
           hx (.-hit-x rays) hy (.-hit-y rays)]
       (loop [i 0]
         (when (< i n)
           (draw-line! fb sx sy
                       (- (+ x (* (aget hx i) scale)) ox) (- (+ y (* (aget hy i) scale)) oy)
                       ray-c x y x1 y1)
           (recur (+ i every))))
       (fill-rect! fb (- (js/Math.round sx) 2) (- (js/Math.round sy) 2)
                   (+ (js/Math.round sx) 2) (+ (js/Math.round sy) 2) (rgb 255 80 80)))
     fb)))
