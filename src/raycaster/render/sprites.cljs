(ns raycaster.render.sprites
  "The sprite pass: the map's things (raycaster.things) drawn after the
  walls, each a billboard facing the camera, far to near, clipped per
  screen column against the walls' depth.

  In two steps, so that the drawing workers draw exactly what the main
  thread would:
  - `prepare!` (main thread, once a frame): the things that may show,
    culled and sorted, as records in a reused Float64Array (`fields`
    numbers each, farthest first);
  - `draw!` (any strip of columns, raycaster.render.frame/draw!): each
    record's columns in the strip, from the records and the per-column
    directions only.

  Geometry. A thing at distance L from the camera in unit direction n is
  a plane through its centre, normal to n (it faces the camera),
  `:width` x `:height` map units, standing on the floor. Screen column x
  looks along the direction its wall ray would take (raycaster.camera/
  aim! with one ray per column: the walls' own column <-> angle mapping
  under every projection); at angle phi off n it meets the plane at
  length l = L / cos phi, lateral offset s = l sin phi (texture u = s /
  width + 1/2, left to right as seen), and its drawn depth is l times the
  column's correction, as a wall's (`corr`: cos offset for fan and plane,
  1 for fisheye). The column shows the thing where 0 <= u < 1, the depth
  is under the fog distance, and it is nearer than the wall the walls
  pass draws in that column (ray floor(x n / width), tile 0..127, its
  `dist`). It is drawn h / depth pixels per map unit tall, its foot on the
  floor line of that depth (the bottom of a wall column there), fogged by
  the depth as a wall is.

  Bounds: a grid of at most `scan-all-limit` things is scanned whole each
  frame; a larger one only in the rows within `window-radius` cells of the
  camera (nearest rows first, each found by binary search in the things'
  cell list), at most (2 window-radius + 1)^2 things looked at. At most
  `max-drawn` things are kept a frame (the first found; the window's
  nearer rows come first). Things nearer than `near` are skipped.
  Effects only on the scratch records and the framebuffer."
  (:require [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.view :as view]
            [raycaster.render.texture :as tex]
            [raycaster.things :as things])
  (:require-macros [raycaster.render.view :refer [fill-column!]]))

(def fields
  "Numbers per record: [nx ny L kind x-lo x-hi k spare], the unit direction
  (nx, ny) from the camera to the thing, its distance L (map units), its
  kind index (raycaster.things/kinds), the first and last frame columns it
  may cover, its position k in the grid's things."
  8)

(def max-drawn "The most things kept (and drawn) a frame." 1024)
(def scan-all-limit "Grids with more things than this are scanned only around the camera." 8192)
(def window-radius "Cells around the camera scanned on a grid past `scan-all-limit`." 64)
(def near "Things nearer the camera than this (map units) are not drawn." 0.25)

(deftype Sprites [records tmp keys ^:mutable n])

(defn sprites
  "Fresh scratch for `prepare!`: `records` (Float64Array, `max-drawn`
  records, farthest first after a frame), `n` how many hold a thing."
  []
  (Sprites. (js/Float64Array. (* max-drawn fields)) (js/Float64Array. (* max-drawn fields))
            (js/Float64Array. max-drawn) 0))

(defn- ^number offset->column
  "The frame column coordinate (column c's centre at c) of view offset
  `theta` radians, `w` columns: the inverse of raycaster.camera's mapping,
  screen coordinate u = theta / half (fan, fisheye; projection code 0, 2)
  or tan theta / tan half (plane, code 1; theta in (-pi/2, pi/2)), and u =
  (2c + 1) / w - 1."
  [code theta half tan-half w]
  (let [u (if (== code 1) (/ (js/Math.tan theta) tan-half) (/ theta half))]
    (/ (- (* (+ u 1) w) 1) 2)))

(defn- lower-bound
  "The first index of increasing Int32Array `a` whose value is >= `v`."
  [^js a v]
  (loop [lo 0 hi (.-length a)]
    (if (< lo hi)
      (let [mid (bit-shift-right (+ lo hi) 1)]
        (if (< (aget a mid) v) (recur (inc mid) hi) (recur lo mid)))
      lo)))

(defn prepare!
  "Fills scratch `sp` (`sprites`) with the things of `grid` that may show
  in a `width`-column frame from `camera` (`{:pos :angle :fov}`, degrees)
  under projection code `code` (raycaster.camera's `:code`: 0 fan, 1
  plane, 2 fisheye), within `max-distance` map units (the walls' ray
  length: infinite without fog): culled by distance, by `near`, and by the
  view's columns, then sorted farthest first (by L; ties by cell order).
  Returns the count."
  [^Sprites sp grid {[ox oy] :pos :keys [angle fov]} code width max-distance]
  (let [tmp (.-tmp sp) keys (.-keys sp) records (.-records sp)
        {:keys [^js cells ^js kinds]} (:things grid)
        total (if cells (.-length cells) 0)
        gw (:width grid) gh (:height grid)
        a (* angle (/ js/Math.PI 180))
        half (* fov (/ js/Math.PI 360))
        tan-half (js/Math.tan half)
        lim (- (/ js/Math.PI 2) 1e-9)
        widths things/widths kind-codes things/kind-codes
        ;; deliberate mutation: the scratch records; returns the new count
        consider! (fn [cnt k]
                    (if (>= cnt max-drawn)
                      cnt
                      (let [c (aget cells k)
                            kind (aget kind-codes (aget kinds k))
                            wt (aget widths kind)
                            dx (- (+ (mod c gw) 0.5) ox) dy (- (+ (quot c gw) 0.5) oy)
                            l (js/Math.hypot dx dy)]
                        (if (or (< l near) (> (- l wt) max-distance))
                          cnt
                          (let [theta (let [t (- (js/Math.atan2 dy dx) a)]
                                        ;; into [-pi, pi]: the offset from the view
                                        (- t (* 2 js/Math.PI (js/Math.round (/ t (* 2 js/Math.PI))))))
                                ;; the billboard's half-width subtends atan(w/2 / L)
                                al (js/Math.atan (/ (* 0.5 wt) l))
                                lo (- theta al) hi (+ theta al)
                                skip? (if (== code 1) (or (<= hi (- lim)) (>= lo lim)) false)
                                xlo (if skip? 1
                                      (js/Math.max 0 (js/Math.floor (offset->column code (if (== code 1) (js/Math.max lo (- lim)) lo) half tan-half width))))
                                xhi (if skip? 0
                                      (js/Math.min (dec width) (js/Math.ceil (offset->column code (if (== code 1) (js/Math.min hi lim) hi) half tan-half width))))]
                            (if (> xlo xhi)
                              cnt
                              (let [o (* cnt fields)]
                                (aset tmp o (/ dx l)) (aset tmp (+ o 1) (/ dy l)) (aset tmp (+ o 2) l)
                                (aset tmp (+ o 3) kind) (aset tmp (+ o 4) xlo) (aset tmp (+ o 5) xhi)
                                (aset tmp (+ o 6) k) (aset tmp (+ o 7) 0)
                                ;; the sort key: L in 2^-20 steps, then the slot (< 1024)
                                (aset keys cnt (+ (* (js/Math.floor (* l 1048576)) max-drawn) cnt))
                                (inc cnt))))))))
        cnt (if (<= total scan-all-limit)
              (loop [k 0 cnt 0]
                (if (< k total) (recur (inc k) (consider! cnt k)) cnt))
              ;; the window's rows, the camera's first, then outward
              (let [cx (js/Math.floor ox) cy (js/Math.floor oy)
                    x0 (js/Math.max 0 (- cx window-radius)) x1 (js/Math.min (dec gw) (+ cx window-radius))
                    row! (fn [cnt j]
                           (if (or (< j 0) (>= j gh))
                             cnt
                             (let [end (+ (* j gw) x1)]
                               (loop [k (lower-bound cells (+ (* j gw) x0)) cnt cnt]
                                 (if (and (< k total) (<= (aget cells k) end))
                                   (recur (inc k) (consider! cnt k))
                                   cnt)))))]
                (loop [d 0 cnt 0]
                  (if (<= d window-radius)
                    (recur (inc d) (if (zero? d) (row! cnt cy) (row! (row! cnt (- cy d)) (+ cy d))))
                    cnt))))]
    (.sort (.subarray keys 0 cnt))
    ;; farthest first: the largest key's record to slot 0
    (loop [j 0]
      (when (< j cnt)
        (let [slot (mod (aget keys (- cnt 1 j)) max-drawn)]
          (dotimes [f fields]
            (aset records (+ (* j fields) f) (aget tmp (+ (* slot fields) f))))
          (recur (inc j)))))
    (set! (.-n sp) cnt)
    cnt))

(defn ^number column-depth
  "The drawn depth, map units, at which frame column `x` (its direction
  `dir-x` `dir-y` and correction `corr`, Float64Arrays per frame column)
  meets the billboard of the record at offset `o` of `records`, writing
  its texture u (0 <= u < 1) into `out`[0]; -1 when the column misses it
  (|u - 1/2| >= 1/2, or the plane behind)."
  [records o dir-x dir-y corr x out]
  (let [nx (aget records o) ny (aget records (+ o 1)) l (aget records (+ o 2))
        wt (aget things/widths (aget records (+ o 3)))
        dx (aget dir-x x) dy (aget dir-y x)
        c (+ (* dx nx) (* dy ny))]
    (if (<= c 1e-9)
      -1
      (let [len (/ l c)
            ;; the lateral offset along the plane's right vector (-ny, nx)
            ;; (y grows down: the screen's right, as in raycaster.camera/aim!)
            s (* len (- (* dy nx) (* dx ny)))
            u (+ 0.5 (/ s wt))]
        (if (and (>= u 0) (< u 1))
          (do (aset out 0 u) (* len (aget corr x)))
          -1)))))

(defn ^boolean wall-nearer?
  "True when the wall drawn in frame column `x` of a `fw`-column frame
  (ray floor(x n / fw) of RayBuffer `rays`, as the walls pass maps it) is
  at `depth` map units or nearer: that column of a thing at `depth` is
  hidden."
  [^cast/RayBuffer rays x fw depth]
  (let [r (js/Math.floor (/ (* x (.-n rays)) fw))
        t (aget (.-tile rays) r)]
    (and (>= t 0) (< t 128) (<= (aget (.-dist rays) r) depth))))

(defn span
  "The rows a thing column at `depth` covers in a view `h` pixels tall,
  for a thing `height` map units tall: `[y0 y1 yt vstep]`, rows [y0, y1)
  clipped to the screen (row y drawn when its centre y + 1/2 lies in [yt,
  yb)), yt the unclipped top edge, vstep texels per pixel. Its foot yb is
  (h + h / depth) / 2, a wall column's bottom edge at that depth."
  [h depth height]
  (let [col-h (/ h depth)
        yb (/ (+ h col-h) 2)
        sh (* height col-h)
        yt (- yb sh)]
    [(js/Math.max 0 (js/Math.ceil (- yt 0.5))) (js/Math.min h (js/Math.ceil (- yb 0.5))) yt (/ tex/size sh)]))

(def ^:private u-out
  "Scratch for `column-depth`'s texture u (deliberate mutation, reused)."
  (js/Float64Array. 1))

(def ^:private fixed-one
  "1 in the 16.16 fixed point a thing column's texture row steps in."
  65536)

(defn ^number fixed-v
  "The texture row at the centre of screen row `y` of a thing column whose
  unclipped top edge is `yt` and texels per pixel `vstep`, in 16.16 fixed
  point (at least 0): where the column's stepping starts. Each further row
  adds `fixed-step`; the texel row is the integer part, at most 63 (at
  most 0.005 texel off per 1000 rows)."
  [y yt vstep]
  (js/Math.max 0 (js/Math.floor (* (- (+ y 0.5) yt) vstep fixed-one))))

(defn ^number fixed-step
  "`vstep` texels per pixel in 16.16 fixed point (see `fixed-v`)."
  [vstep]
  (js/Math.round (* vstep fixed-one)))

(defn opaque-rows
  "How many pixels of frame column `x` the record at offset `o` of
  `records` would paint (opaque texels) in a view `h` pixels tall, given
  its `depth` there and texture `u`: the rows and texels `draw!` uses."
  [records o h depth u]
  (let [kind (aget records (+ o 3))
        atlas @things/textures
        base (+ (* kind tex/texels) (* tex/size (js/Math.min tex/mask (js/Math.floor (* u tex/size)))))
        col-h (/ h depth)
        yb (/ (+ h col-h) 2)
        sh (* (aget things/heights kind) col-h)
        yt (- yb sh)
        vstep (/ tex/size sh)
        st (fixed-step vstep)
        y0 (js/Math.max 0 (js/Math.ceil (- yt 0.5)))
        y1 (js/Math.min h (js/Math.ceil (- yb 0.5)))]
    (loop [y y0 vf (fixed-v y0 yt vstep) cnt 0]
      (if (< y y1)
        (recur (inc y) (+ vf st)
               (if (== 0 (aget atlas (+ base (js/Math.min tex/mask (bit-shift-right vf 16))))) cnt (inc cnt)))
        cnt))))

(defn draw!
  "Draws the first `n` records of `records` (`prepare!`'s, farthest first)
  into `fb` (a whole frame or a strip: its own columns of the frame),
  over the walls drawn from RayBuffer `rays`; `cols` is a RayBuffer aimed
  once per frame column (`raycaster.camera/aim!`: the rays themselves when
  there is one per column), `style` the view style (its fog). Returns
  `fb`."
  [^pixels/Framebuffer fb ^cast/RayBuffer rays ^cast/RayBuffer cols records n style]
  (let [{:keys [fog-distance] :as style} (view/full-style style)
        [frb fgg] (view/fog-parts style)
        fog-k (if fog-distance (/ 1 fog-distance) 0)
        far (if fog-distance (+ fog-distance 0) js/Infinity)
        w (.-width fb) h (.-height fb) x0 (.-x0 fb) fw (.-frame-width fb) all (.-all fb)
        dir-x (.-dir-x cols) dir-y (.-dir-y cols) corr (.-corr cols)
        atlas @things/textures heights things/heights
        out u-out]
    ;; deliberate mutation: the framebuffer
    (loop [i 0]
      (when (< i n)
        (let [o (* i fields)
              kind (aget records (+ o 3))
              ht (aget heights kind)
              kbase (* kind tex/texels)
              xa (js/Math.max x0 (aget records (+ o 4)))
              xb (js/Math.min (+ x0 w -1) (aget records (+ o 5)))]
          (loop [x xa]
            (when (<= x xb)
              (let [depth (column-depth records o dir-x dir-y corr x out)]
                (when (and (> depth 0) (< depth far) (not (wall-nearer? rays x fw depth)))
                  (let [base (+ kbase (* tex/size (js/Math.min tex/mask (js/Math.floor (* (aget out 0) tex/size)))))
                        ;; span, inlined: no vector per column
                        col-h (/ h depth)
                        yb (/ (+ h col-h) 2)
                        sh (* ht col-h)
                        yt (- yb sh)
                        vstep (/ tex/size sh)
                        y1 (js/Math.min h (js/Math.ceil (- yb 0.5)))
                        a (view/fog-alpha depth fog-k)
                        arb (* a frb) ag (* a fgg)
                        y0 (js/Math.max 0 (js/Math.ceil (- yt 0.5)))
                        st (fixed-step vstep)
                        xi (- x x0)]
                    ;; down the column, the texture row stepped in fixed
                    ;; point, a run of screen rows per texel row: one fetch,
                    ;; one transparency test and one fog blend a run (a near
                    ;; thing's texel covers many rows). A run lasts until the
                    ;; stepping reaches the next texel row, k steps of st
                    ;; (integers: k is exact); past the last row (clamped at
                    ;; the texture's mask) it lasts to the column's end.
                    (loop [y y0 vf (fixed-v y0 yt vstep)]
                      (when (< y y1)
                        (let [row (bit-shift-right vf 16)
                              k (if (or (>= row tex/mask) (<= st 0))
                                  (- y1 y)
                                  (js/Math.min (- y1 y) (js/Math.ceil (/ (- (* (inc row) fixed-one) vf) st))))
                              p (aget atlas (+ base (js/Math.min tex/mask row)))]
                          (when-not (== p 0)
                            (fill-column! all (+ (* y w) xi) (+ (* (+ y k) w) xi) w
                                          (if (> a 0) (view/blend p a arb ag) p)))
                          (recur (+ y k) (+ vf (* k st)))))))))
              (recur (inc x))))
          (recur (inc i)))))
    fb))
