(ns raycaster.render.minimap
  "The minimap in the top left corner of the 3D view: where it goes, which
  map cell a pixel of it shows (the page's map editor), and drawing it."
  (:require [raycaster.cast :as cast]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels :refer [rgb fill-rect! draw-line!]]))

(defn minimap-layout
  "Where the minimap goes on a `width` x `height` framebuffer for `grid`:
  `{:x :y :w :h :scale}` in pixels (scale = pixels per map cell), 8 px from
  the top left. Normally at most a quarter of the width and a third of the
  height; with `min-cell` above 1 (the page's Edit walls mode: cells big
  enough for a finger) a cell is at least `min-cell` pixels and the box
  takes up to half the width and three quarters of the height (the map
  scrolls with the player in it, see `minimap-view`)."
  ([width height grid] (minimap-layout width height grid 1))
  ([width height grid min-cell]
   (let [gw (:width grid) gh (:height grid)
         zoom? (> min-cell 1)
         fw (if zoom? 0.5 0.25) fh (if zoom? 0.75 0.34)
         scale (max 1 min-cell (js/Math.floor (min (/ (* width fw) gw) (/ (* height fh) gh))))]
     {:x 8 :y 8 :scale scale
      :w (min (* scale gw) (js/Math.floor (* width fw)))
      :h (min (* scale gh) (js/Math.floor (* height fh)))})))

(defn minimap-view
  "The minimap's `minimap-layout` on a `width` x `height` framebuffer for
  `grid` with the player at `[px py]` (map units) and cells at least
  `min-cell` pixels (default 1), plus `:ox` `:oy`, the whole pixels the map
  is scrolled by (a map bigger than the box scrolls with the player): map
  point (mx, my) is drawn at (x + mx*scale - ox, y + my*scale - oy)."
  ([width height grid pos] (minimap-view width height grid pos 1))
  ([width height grid [px py] min-cell]
   (let [{:keys [w h scale] :as l} (minimap-layout width height grid min-cell)]
     ;; whole pixels: the cells' rectangles are pixel indices (a fraction
     ;; there drew them as stripes across the view)
     (assoc l
            :ox (js/Math.round (max 0 (min (- (* (:width grid) scale) w) (- (* px scale) (/ w 2)))))
            :oy (js/Math.round (max 0 (min (- (* (:height grid) scale) h) (- (* py scale) (/ h 2)))))))))

(defn view-cell
  "The map cell `[x y]` (integers) under pixel (sx, sy) of a view `v` of
  `minimap-view`'s shape, or nil outside its box."
  [{:keys [x y w h scale ox oy]} sx sy]
  (when (and (>= sx x) (< sx (+ x w)) (>= sy y) (< sy (+ y h)))
    [(js/Math.floor (/ (+ (- sx x) ox) scale)) (js/Math.floor (/ (+ (- sy y) oy) scale))]))

(defn leaf-segment
  "The leaf of the door with tile code `t` in cell (cx, cy) at open fraction
  `f`, as its end points `[x0 y0 x1 y1]` in map units (raycaster.door's
  geometry: from the cell's north (`|`) or west (`-`) side to the open
  edge)."
  [t cx cy f]
  (let [end (door/leaf-end f)]
    (if (== t grid/door-x-code)
      [(+ cx 0.5) cy (+ cx 0.5) (+ cy end)]
      [cx (+ cy 0.5) (+ cx end) (+ cy 0.5)])))

(defn thing-rgb
  "The [r g b] colour (0-255) a map view draws a thing of kind `code` (its
  letter's char code) in: the hue its letter hashes to
  (raycaster.render.palette/tile-rgb)."
  [code]
  (palette/tile-rgb code))

(defn each-door-and-thing!
  "Calls `(door! t cx cy f)` for every door of `grid` in columns [`c0`,
  `c1`) and rows [`r0`, `r1`) (tile code, cell, open fraction) and
  `(thing! cx cy code)` for every thing there, in cell order. One pass
  over the doors and one over the things. Returns nil."
  [grid c0 c1 r0 r1 door! thing!]
  (let [^js cells (grid/door-cells grid)
        ^js open (:open (:doors grid))
        w (:width grid) tiles (:tiles grid)]
    (loop [k 0]
      (when (< k (.-length cells))
        (let [c (aget cells k) cx (mod c w) cy (quot c w)]
          (when (and (>= cx c0) (< cx c1) (>= cy r0) (< cy r1))
            (door! (aget tiles c) cx cy (if open (aget open k) 0))))
        (recur (inc k))))
    (grid/each-thing! grid (fn [_ cx cy code]
                             (when (and (>= cx c0) (< cx c1) (>= cy r0) (< cy r1))
                               (thing! cx cy code))))))

(defn- dot-box
  "[x0 y0 x1 y1], pixels, of the player's dot at screen point (sx, sy)."
  [sx sy]
  [(- (js/Math.round sx) 2) (- (js/Math.round sy) 2) (+ (js/Math.round sx) 2) (+ (js/Math.round sy) 2)])

(defn drawn-rects
  "The rectangles `[x y w h]` (pixels, clipped to the framebuffer, none
  empty) outside which `draw-minimap!` on a `width` x `height` framebuffer
  for `grid` and the player at `pos` changes no pixel: its box and the
  player's dot (which may stick out of the box at the map's edge); cells
  at least `min-cell` pixels, as `draw-minimap!` draws them."
  ([width height grid pos] (drawn-rects width height grid pos 1))
  ([width height grid [px py :as pos] min-cell]
  (let [{:keys [x y w h scale ox oy]} (minimap-view width height grid pos min-cell)
        [a b c d] (dot-box (- (+ x (* px scale)) ox) (- (+ y (* py scale)) oy))
        clip (fn [[x0 y0 x1 y1]]
               (let [x0 (max 0 x0) y0 (max 0 y0) x1 (min width x1) y1 (min height y1)]
                 (when (and (< x0 x1) (< y0 y1)) [x0 y0 (- x1 x0) (- y1 y0)])))]
    (vec (keep clip [[x y (+ x w) (+ y h)] [a b c d]])))))

(defn draw-minimap!
  "Draws a top-down map in the top left corner: walls in their colours,
  doors as their leaf at its open fraction (`leaf-segment`), things as a
  dot in their colour (`thing-rgb`), the rays of `rays` from `pos` (map
  units) to their hit points, and the player.
  Draws at most `max-lines` rays (evenly picked), cells at least `min-cell`
  pixels (`minimap-view`). Returns `fb`."
  ([fb grid rays pos] (draw-minimap! fb grid rays pos 128 1))
  ([fb grid rays pos max-lines] (draw-minimap! fb grid rays pos max-lines 1))
  ([^pixels/Framebuffer fb grid ^cast/RayBuffer rays [px py :as pos] max-lines min-cell]
   (let [{:keys [x y w h scale ox oy]} (minimap-view (.-width fb) (.-height fb) grid pos min-cell)
         floor-c (rgb 20 20 26)
         ray-c (rgb 250 230 120)
         x1 (+ x w) y1 (+ y h)]
     (fill-rect! fb x y x1 y1 floor-c)
     ;; the visible cells (each-wall! clamps them to the map)
     (let [c0 (js/Math.floor (/ ox scale)) c1 (js/Math.ceil (/ (+ ox w) scale))
           r0 (js/Math.floor (/ oy scale)) r1 (js/Math.ceil (/ (+ oy h) scale))]
       (grid/each-wall! grid c0 c1 r0 r1
                        (fn [cx cy t]
                          ;; a door cell is floor with its leaf drawn on it (below)
                          (when-not (grid/door-code? t)
                            (let [sx (- (+ x (* cx scale)) ox) sy (- (+ y (* cy scale)) oy)]
                              (fill-rect! fb (max x sx) (max y sy) (min x1 (+ sx scale)) (min y1 (+ sy scale))
                                          (aget palette/wall-pixels (* 2 t)))))))
       (let [dot (max 1 (js/Math.round (/ scale 3)))]
         (each-door-and-thing!
          grid c0 c1 r0 r1
          (fn [t cx cy f]
            (when (< f 1)
              ;; the leaf as a rectangle `th` pixels thick across its line
              ;; (axis-aligned), at least 1
              (let [[ax ay bx by] (leaf-segment t cx cy f)
                    th (max 1 (js/Math.round (/ scale 8)))
                    x? (== t grid/door-x-code)
                    sx0 (js/Math.round (- (+ x (* ax scale)) ox (if x? (/ th 2) 0)))
                    sy0 (js/Math.round (- (+ y (* ay scale)) oy (if x? 0 (/ th 2))))
                    sx1 (if x? (+ sx0 th) (js/Math.round (- (+ x (* bx scale)) ox)))
                    sy1 (if x? (js/Math.round (- (+ y (* by scale)) oy)) (+ sy0 th))]
                (fill-rect! fb (max x sx0) (max y sy0) (min x1 sx1) (min y1 sy1) (palette/wall-colour t)))))
          (fn [cx cy code]
            (let [[r g b] (thing-rgb code)
                  sx (js/Math.round (- (+ x (* (+ cx 0.5) scale)) ox (/ dot 2)))
                  sy (js/Math.round (- (+ y (* (+ cy 0.5) scale)) oy (/ dot 2)))]
              (fill-rect! fb (max x sx) (max y sy) (min x1 (+ sx dot)) (min y1 (+ sy dot)) (rgb r g b)))))))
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
       (let [[a b c d] (dot-box sx sy)]
         (fill-rect! fb a b c d (rgb 255 80 80))))
     fb)))
