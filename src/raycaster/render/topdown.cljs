(ns raycaster.render.topdown
  "The explain mode's large top-down view, drawn into its own framebuffer:
  the map with its cell grid, the player, and the shapes of a scene (shaded
  rectangles, lines and points in map units) that `raycaster.explain`
  computes, their colours named by role (`palette`). Only rasterising
  happens here."
  (:require [raycaster.grid :as grid]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels]))

(def min-cell
  "The smallest size of a cell on the top-down view, pixels: a map too big to
  fit at that size scrolls to keep the scene's focus in the middle."
  14)

(defn layout
  "Where the map goes on a `width` x `height` pixel view: `{:x 0 :y 0 :w :h
  :scale :ox :oy}` in the shape of `raycaster.render.minimap/minimap-view` (map
  point (mx, my) at pixel (mx*scale - ox, my*scale - oy)). The whole map
  when it fits with cells of at least `min-cell` pixels (centred), else
  cells of `min-cell` pixels scrolled so `[fx fy]` (map units) is central
  where the map allows; `zoom` (default 1) enlarges the cells that many
  times, scrolling the same way."
  ([width height grid focus] (layout width height grid focus 1))
  ([width height grid [fx fy] zoom]
   (let [gw (:width grid) gh (:height grid)
         scale (* (max 1 zoom) (max min-cell (min (/ width gw) (/ height gh))))
         off (fn [size cells f]
               (let [span (* cells scale)]
                 (if (<= span size)
                   (/ (- span size) 2)
                   (max 0 (min (- span size) (- (* f scale) (/ size 2)))))))]
     {:x 0 :y 0 :w width :h height :scale scale
      :ox (off width gw (if (js/isFinite fx) fx 0))
      :oy (off height gh (if (js/isFinite fy) fy 0))})))

(defn- px [{:keys [scale ox]} mx] (- (* mx scale) ox))
(defn- py [{:keys [scale oy]} my] (- (* my scale) oy))

(def palette
  "The top-down view's colours, [r g b], by the role a scene's shape names
  in its `:rgb` (raycaster.cast.words/colours: the casting methods name
  roles, this view picks the colours)."
  {:player [255 80 80] :view [120 110 70] :ray [250 230 120] :rest [110 100 60]
   :parent [90 140 255] :sub [80 240 255] :diagonal [80 240 255] :step [255 255 255]
   :cand-x [255 120 220] :cand-y [120 255 140] :exact [60 255 60] :end [255 255 255]
   :wall-jump [255 60 60]})

(defn- rgb-of
  "A shape's `:rgb`: a role of `palette` or [r g b] itself."
  [c]
  (if (keyword? c) (palette c [255 255 255]) c))

(defn- colour [c] (let [[r g b] (rgb-of c)] (pixels/rgb r g b)))

(defn- blend-rect!
  "Mixes `[r g b]` into the pixels [x0, x1) x [y0, y1) at opacity `a`."
  [^pixels/Framebuffer fb x0 y0 x1 y1 c a]
  (let [[r g b] (rgb-of c)
        w (.-width fb) px (.-pixels fb)
        x0 (max 0 (js/Math.floor x0)) y0 (max 0 (js/Math.floor y0))
        x1 (min w (js/Math.ceil x1)) y1 (min (.-height fb) (js/Math.ceil y1))
        k (- 1 a)]
    (loop [y y0]
      (when (< y y1)
        (loop [x x0]
          (when (< x x1)
            (let [i (+ (* y w) x) p (aget px i)]
              ;; deliberate mutation: the reused framebuffer
              (aset px i (pixels/rgb (+ (* k (bit-and p 255)) (* a r))
                                     (+ (* k (bit-and (unsigned-bit-shift-right p 8) 255)) (* a g))
                                     (+ (* k (bit-and (unsigned-bit-shift-right p 16) 255)) (* a b)))))
            (recur (inc x))))
        (recur (inc y))))))

(defn clip-segment
  "The part `[x0 y0 x1 y1]` of the segment from (x0, y0) to (x1, y1) inside
  the box [-1, w+1] x [-1, h+1] (pixels), or nil when none is
  (Liang and Barsky, 1984). A far end point (a missed ray's may be absurdly
  far) becomes a point on the box."
  [x0 y0 x1 y1 w h]
  (let [dx (- x1 x0) dy (- y1 y0)]
    (loop [[[p q] & more] [[(- dx) (- x0 -1)] [dx (- (+ w 1) x0)]
                           [(- dy) (- y0 -1)] [dy (- (+ h 1) y0)]]
           t0 0 t1 1]
      (cond
        (> t0 t1) nil
        (nil? p) [(+ x0 (* t0 dx)) (+ y0 (* t0 dy)) (+ x0 (* t1 dx)) (+ y0 (* t1 dy))]
        (zero? p) (if (neg? q) nil (recur more t0 t1))
        :else (let [r (/ q p)]
                (if (neg? p)
                  (recur more (max t0 r) t1)
                  (recur more t0 (min t1 r))))))))

(defn- thick-line!
  "A line `width` pixels thick (1 or more) from pixel (x0, y0) to (x1, y1),
  clipped to the `bw` x `bh` view."
  [fb x0 y0 x1 y1 c width bw bh]
  (when (every? js/isFinite [x0 y0 x1 y1])
    (when-let [[x0 y0 x1 y1] (clip-segment x0 y0 x1 y1 bw bh)]
      (let [d (js/Math.floor (/ width 2))]
        (doseq [k (range (- d) (inc (- width d 1)))]
          (if (>= (js/Math.abs (- x1 x0)) (js/Math.abs (- y1 y0)))
            (pixels/draw-line! fb x0 (+ y0 k) x1 (+ y1 k) c 0 0 bw bh)
            (pixels/draw-line! fb (+ x0 k) y0 (+ x1 k) y1 c 0 0 bw bh)))))))

(defn draw!
  "Draws the top-down view of `grid` into framebuffer `fb` with layout `l`
  (see `layout`): floor, walls in their colours, grid lines, doors' leaves
  at their open fractions and things as dots (as the minimap), then the
  `scene`'s `:rects` ({:x :y :w :h :rgb :alpha a}, map units; `:rgb` a
  role of `palette` or [r g b]),
  `:lines` ({:from [x y] :to [x y] :rgb :width}) and `:points` ({:at [x y]
  :rgb :size}, size in pixels), in that order. Returns `fb`."
  [^pixels/Framebuffer fb l grid scene]
  (let [w (.-width fb) h (.-height fb)
        gw (:width grid) gh (:height grid)
        scale (:scale l)
        c0 (max 0 (js/Math.floor (/ (:ox l) scale))) c1 (min gw (js/Math.ceil (/ (+ (:ox l) w) scale)))
        r0 (max 0 (js/Math.floor (/ (:oy l) scale))) r1 (min gh (js/Math.ceil (/ (+ (:oy l) h) scale)))
        line-c (pixels/rgb 52 54 64)]
    (pixels/fill-rect! fb 0 0 w h (pixels/rgb 10 10 14))
    (pixels/fill-rect! fb (js/Math.floor (px l 0)) (js/Math.floor (py l 0))
                       (js/Math.floor (px l gw)) (js/Math.floor (py l gh)) (pixels/rgb 24 24 30))
    ;; walls, within the visible cells only (a door cell is floor: its
    ;; leaf is drawn over the grid lines)
    (grid/each-wall! grid c0 c1 r0 r1
                     (fn [cx cy t]
                       (when-not (grid/door-code? t)
                         (pixels/fill-rect! fb (js/Math.floor (px l cx)) (js/Math.floor (py l cy))
                                            (js/Math.floor (px l (inc cx))) (js/Math.floor (py l (inc cy)))
                                            (palette/wall-colour t)))))
    ;; grid lines
    (let [top (max 0 (py l 0)) bottom (min h (py l gh))
          left (max 0 (px l 0)) right (min w (px l gw))]
      (loop [cx c0]
        (when (<= cx c1)
          (let [x (js/Math.floor (px l cx))]
            (pixels/fill-rect! fb x (js/Math.floor top) (inc x) (js/Math.ceil bottom) line-c))
          (recur (inc cx))))
      (loop [cy r0]
        (when (<= cy r1)
          (let [y (js/Math.floor (py l cy))]
            (pixels/fill-rect! fb (js/Math.floor left) y (js/Math.ceil right) (inc y) line-c))
          (recur (inc cy)))))
    ;; doors' leaves at their open fractions, things as dots in their colour
    (let [lw (max 2 (js/Math.round (/ scale 8))) dot (max 3 (js/Math.round (/ scale 3)))]
      (minimap/each-door-and-thing!
       grid c0 c1 r0 r1
       (fn [t cx cy f]
         (when (< f 1)
           (let [[ax ay bx by] (minimap/leaf-segment t cx cy f)]
             (thick-line! fb (px l ax) (py l ay) (px l bx) (py l by) (palette/wall-colour t) lw w h))))
       (fn [cx cy code]
         (let [sx (js/Math.round (- (px l (+ cx 0.5)) (/ dot 2))) sy (js/Math.round (- (py l (+ cy 0.5)) (/ dot 2)))]
           (pixels/fill-rect! fb sx sy (+ sx dot) (+ sy dot) (colour (minimap/thing-rgb code)))))))
    (doseq [{:keys [x y rgb alpha] rw :w rh :h} (:rects scene)]
      (let [xa (px l x) xb (px l (+ x rw)) ya (py l y) yb (py l (+ y rh))]
        (blend-rect! fb (min xa xb) (min ya yb) (max xa xb) (max ya yb) rgb (or alpha 0.35))))
    (doseq [{[x0 y0] :from [x1 y1] :to :keys [rgb width]} (:lines scene)]
      (thick-line! fb (px l x0) (py l y0) (px l x1) (py l y1) (colour rgb) (or width 1) w h))
    (doseq [{[x y] :at :keys [rgb size]} (:points scene)]
      (let [sx (js/Math.round (px l x)) sy (js/Math.round (py l y)) r (js/Math.floor (/ (or size 5) 2))]
        (pixels/fill-rect! fb (- sx r) (- sy r) (+ sx r 1) (+ sy r 1) (colour rgb))))
    fb))
