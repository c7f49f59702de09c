(ns raycaster.render.meter
  "The live accuracy meter: the rays of one method against DDA on the same
  directions, as column-height error in pixels, and the pixels of things
  the method's wall depths show or hide wrongly."
  (:require [raycaster.cast :as cast]
            [raycaster.render.sprites :as sprites]
            [raycaster.render.texture :as tex]))

(defn column-height
  "The drawn height, in pixels, of a wall at `distance` map units in a view
  `view-height` pixels tall (the seed's projection), capped at 1000 view
  heights so a zero distance stays finite."
  [view-height distance]
  (/ view-height (max distance 0.001)))

(defn measure!
  "Compares every ray of RayBuffer `rays` with the same ray of `reference`
  (cast with DDA on the same directions), writing 1 into `wrong` (a
  Uint8Array, one slot per ray) where the column would be drawn differently:
  a different hit or miss, a different wall cell, or a column height that
  differs by a pixel or more. Returns the worst column-height difference in
  pixels over the rays both hit, for a view `view-height` pixels tall."
  [^cast/RayBuffer rays ^cast/RayBuffer reference wrong view-height]
  (let [n (.-n rays)
        t (.-tile rays) rt (.-tile reference)
        cx (.-cell-x rays) rcx (.-cell-x reference)
        cy (.-cell-y rays) rcy (.-cell-y reference)
        d (.-dist rays) rd (.-dist reference)]
    (loop [i 0, worst 0]
      (if (< i n)
        (let [hit (>= (aget t i) 0)
              rhit (>= (aget rt i) 0)
              err (if (and hit rhit)
                    (js/Math.abs (- (column-height view-height (aget d i))
                                    (column-height view-height (aget rd i))))
                    0)
              bad (or (not= hit rhit) (>= err 1)
                      (and hit (or (not= (aget cx i) (aget rcx i)) (not= (aget cy i) (aget rcy i)))))]
          ;; deliberate mutation: the flags buffer is reused every frame
          (aset wrong i (if bad 1 0))
          (recur (inc i) (js/Math.max worst err)))
        worst))))

(defn- ray-u
  "The texture coordinate u of ray `i` of RayBuffer `b` (a hit), as the 3D
  view draws it: a door's leaf by its `door-u`, a jamb or wall by its face."
  [^cast/RayBuffer b i]
  (let [t (aget (.-tile b) i)]
    (tex/hit-u (cast/tile-code t)
               (aget (.-side b) i) (aget (.-dir-x b) i) (aget (.-dir-y b) i)
               (aget (.-hit-x b) i) (aget (.-hit-y b) i) (aget (.-cell-x b) i) (aget (.-cell-y b) i)
               (aget (.-door-u b) i))))

(defn texel-error
  "The worst texture-coordinate error of RayBuffer `rays` against
  `reference` (DDA on the same directions), in texels at `raycaster.render.texture/size`
  texels per cell: |u - u_ref| x 64 over the rays that hit the same cell in
  both. 0 when no ray does."
  [^cast/RayBuffer rays ^cast/RayBuffer reference]
  (let [n (.-n rays)
        t (.-tile rays) rt (.-tile reference)
        cx (.-cell-x rays) rcx (.-cell-x reference)
        cy (.-cell-y rays) rcy (.-cell-y reference)]
    (loop [i 0, worst 0]
      (if (< i n)
        (if (and (>= (aget t i) 0) (>= (aget rt i) 0)
                 (== (aget cx i) (aget rcx i)) (== (aget cy i) (aget rcy i)))
          (recur (inc i) (js/Math.max worst (* tex/size (js/Math.abs (- (ray-u rays i) (ray-u reference i))))))
          (recur (inc i) worst))
        worst))))

(defn thing-pixels!
  "The thing pixels a method draws wrongly: the first `n` records of
  `records` (raycaster.render.sprites/prepare!'s) drawn, as the sprite
  pass draws them, once over the walls of RayBuffer `rays` (the method's)
  and once over those of `reference`, in a `width` x `height` frame whose
  columns look along RayBuffer `cols` (one ray per column), things at
  `fog-distance` or further (nil: none) hidden. Per column and thing, when
  one wall hides the thing's column and the other does not, its opaque
  pixels there count and the column's ray is flagged in `wrong` (a
  Uint8Array, one slot per ray). Returns the count (a pixel that two
  things both get wrong counts twice)."
  [records n ^cast/RayBuffer cols ^cast/RayBuffer rays ^cast/RayBuffer reference wrong width height fog-distance]
  (let [dir-x (.-dir-x cols) dir-y (.-dir-y cols) corr (.-corr cols)
        nr (.-n rays)
        far (if fog-distance (+ fog-distance 0) js/Infinity)
        out (js/Float64Array. 1)]
    (loop [i 0 total 0]
      (if (< i n)
        (let [o (* i sprites/fields)
              xb (aget records (+ o 5))]
          (recur (inc i)
                 (loop [x (aget records (+ o 4)) total total]
                   (if (<= x xb)
                     (let [depth (sprites/column-depth records o dir-x dir-y corr x out)]
                       (if (and (> depth 0) (< depth far)
                                (not= (sprites/wall-nearer? rays x width depth)
                                      (sprites/wall-nearer? reference x width depth)))
                         (let [px (sprites/opaque-rows records o height depth (aget out 0))]
                           (when (pos? px)
                             ;; deliberate mutation: the flags buffer
                             (aset wrong (js/Math.floor (/ (* x nr) width)) 1))
                           (recur (inc x) (+ total px)))
                         (recur (inc x) total)))
                     total))))
        total))))
