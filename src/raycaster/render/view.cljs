(ns raycaster.render.view
  "The 3D view: floor, ceiling and wall passes into a framebuffer
  (`raycaster.render.pixels`).

  The view only consumes a cast `RayBuffer`: screen column x shows ray
  floor(x * rays / width), a wall column `height / distance` pixels tall
  centred on the horizon (the seed's projection). Walls are flat colours
  or textures (`raycaster.render.texture`); floor and ceiling flat gradients or
  textures cast per pixel. Nothing here reads the map: a framebuffer and
  the ray data are all a pass needs.

  Every pass runs over rows, top and bottom half together: a wall column
  covers rows [top, height - top), symmetric about the centre, so the
  row pair (y, height - 1 - y) is covered by the same columns and sees the
  same floor distance. Writing whole rows keeps the memory access sequential
  (a column of a 1920-pixel-wide frame touches a new cache line per pixel)."
  (:require [raycaster.cast :as cast]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels :refer [rgb]]
            [raycaster.render.rows :as rows]
            [raycaster.render.texture :as tex])
  (:require-macros [raycaster.render.view :refer [fill-column! put-pair!]]))

;; deliberate mutation: the set, once generated here or adopted from the page
(defonce ^:private texture-box (atom nil))

(def textures
  "The wall, floor and ceiling textures of the tile colours
  (`raycaster.render.palette/tile-rgb`), a `raycaster.render.texture/TextureSet`
  (deref it): generated on first use, unless `adopt-textures!` gave it."
  (reify IDeref
    (-deref [_] (or @texture-box (reset! texture-box (tex/texture-set palette/tile-rgb))))))

(defn adopt-textures!
  "Uses TextureSet `ts` as `textures` (a drawing worker takes the page's,
  the same texels, rather than generating its own). Returns `ts`."
  [ts]
  (reset! texture-box ts))

(def default-style
  "Colours and fog of the 3D view: `:ceiling` and `:floor` as [r g b] pairs
  (horizon, edge), `:fog` [r g b], `:fog-distance` in map units (nil for
  none); `:textured-walls?` for textured walls (else flat colours);
  `:textured-floor?` to cast textured floor and ceiling (else the flat
  gradients; needs `:origin`, the camera position [x y] in map units);
  `:textures` the TextureSet to use (default `textures`); `:columns` an
  optional RayBuffer aimed once per screen column, whose directions the
  floor uses (default: the rays of the view)."
  {:ceiling [[52 56 72] [24 26 36]]
   :floor [[70 62 54] [112 100 86]]
   :fog [40 42 52]
   :fog-distance 24
   :textures nil
   :textured-walls? false
   :textured-floor? false
   :origin nil
   :columns nil})

(defn full-style
  "`style` over `default-style`, with the TextureSet filled in."
  [style]
  (let [s (merge default-style style)]
    (if (and (nil? (:textures s)) (or (:textured-walls? s) (:textured-floor? s)))
      (assoc s :textures @textures)
      s)))

(defn- lerp [a b f] (+ a (* (- b a) f)))

(defn fog-alpha
  "The fog's weight, 0..256, at distance `d` for the fog factor `k` (1 /
  fog distance, 0 for none)."
  [d k]
  (js/Math.min 256 (js/Math.round (* 256 (js/Math.min 1 (* d k))))))

(defn blend
  "Pixel `p` blended towards the fog, `a` of 256; `fog-rb`, `fog-g` the fog
  colour's red-blue and green channels premultiplied by `a`. Returns the
  pixel as a signed 32-bit integer (the same bits)."
  [p a fog-rb fog-g]
  ;; red and blue move together in one 32-bit lane (0x00bb00rr), green alone
  (let [na (- 256 a)]
    (bit-or (bit-and (unsigned-bit-shift-right (+ (* (bit-and p 0xff00ff) na) fog-rb) 8) 0xff00ff)
            (bit-and (unsigned-bit-shift-right (+ (* (bit-and p 0xff00) na) fog-g) 8) 0xff00)
            -16777216)))

(defn fog-parts
  "The fog colour of `style` as [red-blue green] lanes (see `blend`)."
  [{[fr fg fb] :fog}]
  [(bit-or fr (bit-shift-left fb 16)) (bit-shift-left fg 8)])

(defn- prepare-wall-columns!
  "Per screen column x of `fb`, from ray floor(x * n / w) of `rays`: the
  first row `top` its wall covers (h for a miss), the texture row `v0` at
  row 0 and `vstep` per row (`raycaster.render.rows/wall-span`), the fog weight `alpha`, the
  fogged flat colour, with `textured-walls?` the atlas offset of its
  texel column; and the columns linked by `top` (`head`, `next`) for the
  flat walls pass. A strip framebuffer (`pixels/strip`) gets its own
  columns of the frame. `fog-k` is 1 / fog distance (0: none), `frb` `fgg` the
  fog's lanes (`fog-parts`)."
  [^pixels/Framebuffer fb ^cast/RayBuffer rays fog-k frb fgg textured-walls?]
  (let [w (.-width fb) h (.-height fb) x0 (.-x0 fb) fw (.-frame-width fb)
        n (.-n rays) dist (.-dist rays) tile (.-tile rays) side (.-side rays)
        hit-x (.-hit-x rays) hit-y (.-hit-y rays) cell-x (.-cell-x rays) cell-y (.-cell-y rays)
        dir-x (.-dir-x rays) dir-y (.-dir-y rays) door-u (.-door-u rays)
        top (.-top fb) v0 (.-v0 fb) vstep (.-vstep fb) texel (.-texel fb)
        alpha (.-alpha fb) colour (.-colour fb) head (.-head fb) nxt (.-next fb)]
    (.fill head -1)
    ;; deliberate mutation: the scratch arrays are reused every frame
    (loop [x 0]
      (when (< x w)
        (let [r (js/Math.floor (/ (* (+ x0 x) n) fw))
              t0 (aget tile r)
              ;; a jamb hit carries a flag on its wall's code (raycaster.cast/jamb-flag)
              jamb? (>= t0 cast/jamb-flag)
              t (if jamb? (- t0 cast/jamb-flag) t0)]
          (if (and (>= t 0) (< t 128))
            (let [d (aget dist r)
                  ;; wall-span, inlined: no vector per column
                  col-h (/ h d)
                  yt (/ (- h col-h) 2)
                  tp (js/Math.max 0 (js/Math.floor yt))
                  step (/ tex/size col-h)
                  s (aget side r)
                  a (fog-alpha d fog-k)
                  base (aget palette/wall-pixels (+ (* 2 t) (if (== 1 s) 1 0)))]
              (aset top x tp)
              (aset v0 x (* (- 0.5 yt) step))
              (aset vstep x step)
              (aset alpha x a)
              (aset colour x (if (> a 0) (blend base a (* a frb) (* a fgg)) base))
              (when textured-walls?
                ;; a door's leaf: the u its hit wrote (the texture moves with the
                ;; leaf); a jamb: the jamb texture's slot
                (let [u (tex/hit-u t s (aget dir-x r) (aget dir-y r) (aget hit-x r) (aget hit-y r)
                                   (aget cell-x r) (aget cell-y r) (aget door-u r))]
                  (aset texel x (+ (if (== 1 s) tex/dark-offset 0)
                                   (* (if jamb? tex/jamb-slot t) tex/texels)
                                   (* tex/size (js/Math.floor (* u tex/size)))))))
              ;; columns by their first uncovered row outward from the centre
              (when (< tp h)
                (aset nxt x (aget head tp))
                (aset head tp x)))
            (aset top x h))
          (recur (inc x)))))))

(defn- prepare-background-rows!
  "Per row of `fb`, its flat background colour `row-bg`: the ceiling
  gradient (pairs of [r g b], horizon then edge) over the top half, the
  floor's over the bottom half, fogged by the row's floor distance."
  [^pixels/Framebuffer fb ceiling floor fog-k frb fgg]
  (let [h (.-height fb) row-bg (.-row-bg fb) row-dist (.-row-dist fb)
        half (js/Math.floor (/ h 2))
        [[cr0 cg0 cb0] [cr1 cg1 cb1]] ceiling
        [[lr0 lg0 lb0] [lr1 lg1 lb1]] floor]
    ;; deliberate mutation: the scratch row array
    (loop [y 0]
      (when (< y h)
        (let [floor? (>= y half)
              ;; as the gradients always were: edge to horizon over the top
              ;; half, horizon to edge over the bottom half
              c (if floor?
                  (let [f (/ (- y half) (js/Math.max 1 (- h half)))]
                    (rgb (lerp lr0 lr1 f) (lerp lg0 lg1 f) (lerp lb0 lb1 f)))
                  (let [f (/ y (js/Math.max 1 half))]
                    (rgb (lerp cr1 cr0 f) (lerp cg1 cg0 f) (lerp cb1 cb0 f))))
              a (if (> fog-k 0) (fog-alpha (aget row-dist (if floor? y (- h 1 y))) fog-k) 0)]
          (aset row-bg y (if (> a 0) (blend c a (* a frb) (* a fgg)) c))
          (recur (inc y)))))))

(defn- prepare-floor-directions!
  "Per screen column x of the whole frame `fb` is part of (a strip's
  directions span the frame, so that each strip decides the plane's
  stepping as the whole frame does), the floor direction (kx, ky) of
  column ray floor(x * n / w) of RayBuffer `cb`: a floor point at drawn
  distance D lies at origin + D (kx, ky). They go into `kxy` interleaved,
  kx at 2x and ky at 2x + 1: the floor pass reads both per pixel, from one
  array (from two, the fan and fisheye floor passes took about 7 % longer:
  new/old 0.84-1.19, median 0.93, over six bench/frame_compare.js runs at
  1024x512 and 1920x1080)."
  [^pixels/Framebuffer fb ^cast/RayBuffer cb]
  (let [w (.-frame-width fb)
        cn (.-n cb) cdx (.-dir-x cb) cdy (.-dir-y cb) corr (.-corr cb)
        kxy (.-kxy fb)]
    ;; a floor point at drawn distance D along column x's ray lies at
    ;; length D / corr: the same correction that turned its wall's length
    ;; into the distance its height is drawn from
    (loop [x 0]
      (when (< x w)
        (let [r (js/Math.floor (/ (* x cn) w))
              dx (aget cdx r) dy (aget cdy r)
              ;; the direction may have any length: per unit of length
              c (* (aget corr r) (js/Math.hypot dx dy))]
          ;; deliberate mutation: the scratch column directions
          (aset kxy (* 2 x) (/ dx c))
          (aset kxy (inc (* 2 x)) (/ dy c))
          (recur (inc x)))))))

(defn- prepare-floor-line!
  "Whether the columns' floor directions lie on a line (the plane
  projection), so that the floor pass can step along it instead of
  multiplying per pixel: `line` = [1 or 0, kx0, dkx, ky0, dky], the
  direction of column x being (kx0 + x dkx, ky0 + x dky) within 1e-9."
  [^pixels/Framebuffer fb]
  (let [w (.-frame-width fb) kxy (.-kxy fb) line (.-line fb)
        kx0 (aget kxy 0) ky0 (aget kxy 1)
        dkx (if (> w 1) (/ (- (aget kxy (* 2 (dec w))) kx0) (dec w)) 0)
        dky (if (> w 1) (/ (- (aget kxy (inc (* 2 (dec w)))) ky0) (dec w)) 0)
        linear (loop [x 0]
                 (cond (>= x w) true
                       (or (> (js/Math.abs (- (aget kxy (* 2 x)) (+ kx0 (* x dkx)))) 1e-9)
                           (> (js/Math.abs (- (aget kxy (inc (* 2 x))) (+ ky0 (* x dky)))) 1e-9)) false
                       :else (recur (inc x))))]
    ;; deliberate mutation: the scratch line
    (aset line 0 (if linear 1 0))
    (aset line 1 kx0) (aset line 2 dkx) (aset line 3 ky0) (aset line 4 dky)))

(defn prepare-columns!
  "Per screen column of `fb`, from the cast RayBuffer `rays` and `style`
  (merged into `default-style`): the rows its wall covers, its flat colour
  or texture column, texture step and fog; per row the flat background
  colour; and, for a textured floor, the floor direction of each column
  and whether they lie on a line. The passes below read these. Returns
  `fb`."
  [fb rays style]
  (let [{:keys [fog-distance ceiling floor textured-walls? textured-floor? columns] :as style}
        (full-style style)
        [frb fgg] (fog-parts style)
        fog-k (if fog-distance (/ 1 fog-distance) 0)]
    (prepare-wall-columns! fb rays fog-k frb fgg textured-walls?)
    (prepare-background-rows! fb ceiling floor fog-k frb fgg)
    (when textured-floor?
      (prepare-floor-directions! fb (or columns rays))
      (prepare-floor-line! fb))
    fb))

(defn- draw-flat-rows!
  "Flat walls over the flat background, a whole row at a time: two spare
  rows of the buffer hold the top and bottom row of the current pair,
  updated as the pairs move outward from the centre (a column drops out
  at its top row, the background changes colour every few rows), and are
  copied into place with `copyWithin`."
  [^pixels/Framebuffer fb]
  (let [w (.-width fb) h (.-height fb) all (.-all fb)
        top (.-top fb) colour (.-colour fb) head (.-head fb) nxt (.-next fb) row-bg (.-row-bg fb)
        half (js/Math.floor (/ h 2))
        up (* w h) down (+ up w)]
    ;; deliberate mutation: the framebuffer and its spare rows
    (when (odd? h)
      (let [o (* half w) c (aget row-bg half)]
        (loop [x 0]
          (when (< x w)
            (aset all (+ o x) (if (<= (aget top x) half) (aget colour x) c))
            (recur (inc x))))))
    (when (> half 0)
      (let [y0 (dec half)
            cu (aget row-bg y0) cd (aget row-bg (- h 1 y0))]
        (loop [x 0]
          (when (< x w)
            (let [covered (<= (aget top x) y0)]
              (aset all (+ up x) (if covered (aget colour x) cu))
              (aset all (+ down x) (if covered (aget colour x) cd)))
            (recur (inc x))))
        (.copyWithin all (* y0 w) up down)
        (.copyWithin all (* (- h 1 y0) w) down (+ down w))
        (loop [y (dec y0)]
          (when (>= y 0)
            (let [yd (- h 1 y)
                  cu (aget row-bg y) cd (aget row-bg yd)]
              (if (or (not (== cu (aget row-bg (inc y)))) (not (== cd (aget row-bg (dec yd)))))
                ;; a new background colour: every uncovered column takes it
                (loop [x 0]
                  (when (< x w)
                    (when (> (aget top x) y)
                      (aset all (+ up x) cu)
                      (aset all (+ down x) cd))
                    (recur (inc x))))
                ;; the same colours: only the columns whose top was row y + 1
                (loop [x (aget head (inc y))]
                  (when (>= x 0)
                    (aset all (+ up x) cu)
                    (aset all (+ down x) cd)
                    (recur (aget nxt x)))))
              (.copyWithin all (* y w) up down)
              (.copyWithin all (* yd w) down (+ down w))
              (recur (dec y)))))))
    fb))

(defn- fill-background-rows!
  "Every row filled with its flat background colour."
  [^pixels/Framebuffer fb]
  (let [w (.-width fb) px (.-pixels fb) row-bg (.-row-bg fb)]
    (dotimes [y (.-height fb)]
      (.fill px (aget row-bg y) (* y w) (* (inc y) w)))
    fb))

(def ^:private texel-offset
  "Added to a texel coordinate before truncating it with `| 0`, so that
  coordinates down to -2^26 texels truncate like `floor` (a multiple of
  the texture size: the texel read is unchanged)."
  67108864)

(def ^:private fixed-one
  "1 in the 16.16 fixed point of the floor's stepped texel coordinates."
  65536)

(defn- ^number texel-index
  "The index in a row-major texture of integer texel coordinates (ix, iy),
  wrapped into the texture."
  [ix iy]
  (bit-or (bit-shift-left (bit-and iy tex/mask) tex/bits) (bit-and ix tex/mask)))

(defn- draw-centre-row!
  "The centre row of an odd-height `fb` (infinitely far): its background
  colour on every column no wall covers."
  [^pixels/Framebuffer fb]
  (let [w (.-width fb) all (.-all fb) top (.-top fb)
        half (js/Math.floor (/ (.-height fb) 2))
        o (* half w) c (aget (.-row-bg fb) half)]
    ;; deliberate mutation: the framebuffer
    (loop [x 0]
      (when (< x w)
        (when (> (aget top x) half) (aset all (+ o x) c))
        (recur (inc x))))))

(defn- fog-run
  "How many rows from row `y` towards the horizon (below `half`) of a view
  `h` pixels tall have fog weight `a` (`fog-alpha` of their floor distance
  in `row-dist` for fog factor `fog-k`)."
  [row-dist h half y a fog-k]
  (loop [y1 y]
    (if (and (< y1 half) (== a (fog-alpha (aget row-dist (- h 1 y1)) fog-k)))
      (recur (inc y1))
      (- y1 y))))

(def ^:private fog-table-pixels
  "The fewest pixels of a run of rows with one fog weight for which the
  floor pass fogs its two textures first (2 x 4096 blends) instead of each
  pixel (two per column per row)."
  8192)

(defn- ^number next-floor-column
  "The first column at or after `x` that the floor row being drawn still
  shows, by the skip links `skip` (a column a wall covers links to the
  next; `w`, one past the last, links to itself): a disjoint-set find,
  halving the path as it goes (Tarjan 1975), so that a row's loop jumps
  over the walls' columns instead of testing each."
  [^js skip x]
  ;; deliberate mutation: the links shortened as they are followed
  (loop [x x]
    (let [p (aget skip x)]
      (if (== p x)
        x
        (let [g (aget skip p)]
          (aset skip x g)
          (recur g))))))

(defn- draw-textured-floor!
  "The floor and ceiling textures on every pixel no wall covers: row pair
  (y, h - 1 - y) at floor distance D (`raycaster.render.rows/row-distance`) shows, in column x,
  the point origin + D (kx, ky) of the floor and of the ceiling, fogged by
  D. A strip starts its row where the whole frame's row is at its first
  column. Per row pair one of three loops: where the fog is total, the fog
  colour (no texel read); when the columns' (kx, ky) lie on a line (the
  plane projection, `prepare-floor-line!`), the point stepped along the row
  in 16.16 fixed point, wrapping modulo 2^32 like the texture (at most
  0.03 texel off at 3840 columns); otherwise the point computed per pixel.
  Each loop visits only the columns the row shows: it jumps over a wall's
  columns by the skip links (`next-floor-column`), which drop a column at
  the row its wall starts. (The loops stay in this one function: split into a function per row
  they ran up to 10 % slower, bench/frame_compare.js.)"
  [^pixels/Framebuffer fb ^tex/TextureSet ts [ox oy] style]
  (let [w (.-width fb) h (.-height fb) all (.-all fb) x0 (.-x0 fb)
        top (.-top fb) kxy (.-kxy fb) line (.-line fb)
        head (.-head fb) nxt (.-next fb) skip (.-floor-skip fb)
        row-dist (.-row-dist fb)
        floor-t (.-signed-floor ts) ceil-t (.-signed-ceiling ts)
        floor-fog (.-floor-fog fb) ceil-fog (.-ceiling-fog fb)
        {:keys [fog-distance]} style
        [frb fgg] (fog-parts style)
        fog-k (if fog-distance (/ 1 fog-distance) 0)
        fog-c (bit-or (rgb (bit-and frb 255) (bit-shift-right fgg 8) (bit-shift-right frb 16)) 0)
        half (js/Math.floor (/ h 2))
        linear (== 1 (aget line 0))
        kx0 (aget line 1) dkx (aget line 2) ky0 (aget line 3) dky (aget line 4)
        ;; origin in texels, offset so truncation floors
        tox (+ texel-offset (* ox tex/size)) toy (+ texel-offset (* oy tex/size))]
    (when (odd? h) (draw-centre-row! fb))
    ;; deliberate mutation: the framebuffer, the fogged textures floor-fog
    ;; ceil-fog, which hold the textures fogged by weight `ta` (-1: none
    ;; yet), and the skip links: every column shown, until the row where
    ;; its wall starts (prepare-wall-columns! lists the columns by that row
    ;; in head and next) links it to the next
    (loop [x 0] (when (<= x w) (aset skip x x) (recur (inc x))))
    (loop [y 0, ta -1]
      (when (< y half)
        (loop [c (aget head y)] (when (>= c 0) (aset skip c (inc c)) (recur (aget nxt c))))
        (let [yd (- h 1 y)
              d (aget row-dist yd)
              a0 (if (> fog-k 0) (fog-alpha d fog-k) 0)
              ;; the fog weight rises with the distance, so the rows of one
              ;; weight are adjacent: a run long enough reads textures fogged
              ;; once for it (the same blend, per texel instead of per pixel)
              tabled (and (> a0 0) (< a0 256)
                          (or (== a0 ta)
                              (>= (* w (fog-run row-dist h half y a0 fog-k)) fog-table-pixels)))]
          (when (and tabled (not (== a0 ta)))
            (let [arb (* a0 frb) ag (* a0 fgg)]
              (loop [k 0]
                (when (< k tex/texels)
                  (aset floor-fog k (blend (aget floor-t k) a0 arb ag))
                  (aset ceil-fog k (blend (aget ceil-t k) a0 arb ag))
                  (recur (inc k))))))
          (let [;; the textures this row reads, and the fog left to blend per pixel
                ft (if tabled floor-fog floor-t)
                ct (if tabled ceil-fog ceil-t)
                a (if tabled 0 a0)
                ou (* y w) od (* yd w)
                scale (* d tex/size)
                arb (* a frb) ag (* a fgg)]
            (cond
              ;; each loop goes along a run of shown columns, and from a
              ;; wall's column to the next shown one (next-floor-column)
              (>= a 256)
              (loop [x (next-floor-column skip 0)]
                (when (< x w)
                  (if (> (aget top x) y)
                    (do (put-pair! all (+ od x) (+ ou x) fog-c fog-c 0 0 0)
                        (recur (inc x)))
                    (recur (next-floor-column skip x)))))

              linear
              (let [sx (bit-or (js/Math.round (* scale dkx fixed-one)) 0)
                    sy (bit-or (js/Math.round (* scale dky fixed-one)) 0)
                    fx0 (bit-or (* (+ tox (* scale kx0)) fixed-one) 0)
                    fy0 (bit-or (* (+ toy (* scale ky0)) fixed-one) 0)
                    ;; a strip starts x0 steps into the whole frame's row,
                    ;; wrapping as they would (|x0 sx| < 2^44: the sum is exact
                    ;; before the wrap); a whole frame skips the product (in
                    ;; the loop's start values it cost the loop 19 % in V8,
                    ;; bench/frame_compare.js)
                    fx1 (if (zero? x0) fx0 (bit-or (+ fx0 (* x0 sx)) 0))
                    fy1 (if (zero? x0) fy0 (bit-or (+ fy0 (* x0 sy)) 0))]
                (loop [x 0 fx fx1 fy fy1]
                  (when (< x w)
                    (if (> (aget top x) y)
                      (let [i (texel-index (bit-shift-right fx 16) (bit-shift-right fy 16))
                            pf (aget ft i) pc (aget ct i)]
                        (put-pair! all (+ od x) (+ ou x) pf pc a arb ag)
                        (recur (inc x) (bit-or (+ fx sx) 0) (bit-or (+ fy sy) 0)))
                      ;; past a wall: the point where the steps would have
                      ;; taken it (|x sx| < 2^44: exact before the wrap)
                      (let [xn (next-floor-column skip x)]
                        (recur xn (bit-or (+ fx1 (* xn sx)) 0) (bit-or (+ fy1 (* xn sy)) 0)))))))

              :else
              (loop [x (next-floor-column skip 0)]
                (when (< x w)
                  (if (> (aget top x) y)
                    (let [j (* 2 (+ x0 x))
                          i (texel-index (bit-or (+ tox (* scale (aget kxy j))) 0)
                                         (bit-or (+ toy (* scale (aget kxy (inc j)))) 0))
                          pf (aget ft i) pc (aget ct i)]
                      (put-pair! all (+ od x) (+ ou x) pf pc a arb ag)
                      (recur (inc x)))
                    (recur (next-floor-column skip x)))))))
          (recur (inc y) (if tabled a0 ta)))))
    fb))

(defn- ^number band-rows
  "Rows per band of the textured walls pass (see `draw-textured-walls!`)
  for a frame `w` pixels wide: 32, fewer when the rows' stride would put
  more than 8 of a band's rows in one set of a 64-set L1 cache (the usual
  x86 32 or 48 KB data cache, 8 or 12 ways). Rows w x 4 bytes apart fall
  in one set every 4096 / gcd(4096, 4 w) rows: every row at w = 1024 (a
  band then thrashes one set: a 1024x512 frame's walls took as long as a
  1920x1080 frame's, four times the pixels, bench/frame_compare.js),
  every other row at 512; at 1920 every eighth."
  [w]
  (let [stride (* 4 w)
        g (loop [a 4096 b stride] (if (zero? b) a (recur b (mod a b))))
        period (/ 4096 g)]
    (js/Math.min 32 (* 8 period))))

(defn- draw-textured-walls!
  "The wall textures on every pixel a wall covers: row y of column x shows
  texture row `raycaster.render.rows/wall-v` of the column's texel column, fogged by the
  column's fog weight. Column by column, as Lode Vandevenne's tutorial
  draws them (the atlas stores each texture's columns contiguously), but a
  band of `band-rows` rows at a time: a whole column of a wide frame
  touches over a thousand cache lines, a band's columns share a few, so
  the cost per pixel does not grow with the width."
  [^pixels/Framebuffer fb ^tex/TextureSet ts style]
  (let [w (.-width fb) h (.-height fb) all (.-all fb) atlas (.-signed-atlas ts)
        top (.-top fb) v0 (.-v0 fb) vstep (.-vstep fb) texel (.-texel fb)
        alpha (.-alpha fb) wall-fog (.-wall-fog fb)
        [frb fgg] (fog-parts style)
        band (band-rows w)
        first-row (loop [x 0, m h] (if (< x w) (recur (inc x) (js/Math.min m (aget top x))) m))]
    ;; deliberate mutation: the scratch fogged texel columns, then the framebuffer
    (loop [x 0]
      (when (< x w)
        (let [a (aget alpha x)]
          ;; a fogged column drawing at least as many rows as its texel column
          ;; has texels: its 64 texels fogged once, into wall-fog
          (when (and (> a 0) (>= (- h (* 2 (aget top x))) tex/size))
            (let [base (aget texel x) o (* x tex/size) arb (* a frb) ag (* a fgg)]
              (loop [k 0]
                (when (< k tex/size)
                  (aset wall-fog (+ o k) (blend (aget atlas (+ base k)) a arb ag))
                  (recur (inc k)))))))
        (recur (inc x))))
    (loop [b0 first-row]
      (when (< b0 (- h first-row))
        (let [b1 (js/Math.min (+ b0 band) (- h first-row))]
          (loop [x 0]
            (when (< x w)
              (let [tp (aget top x)
                    y0 (js/Math.max tp b0)
                    y1 (js/Math.min (- h tp) b1)]
                (when (< y0 y1)
                  (let [end (+ (* y1 w) x)
                        step (aget vstep x)
                        v0x (aget v0 x)
                        a (aget alpha x)
                        ;; the column's texels: fogged in wall-fog (above), or
                        ;; the atlas's, fogged per pixel when `a` > 0 (a column
                        ;; shorter than its texture)
                        tabled (and (> a 0) (>= (- h (* 2 tp)) tex/size))
                        src (if tabled wall-fog atlas)
                        base (if tabled (* x tex/size) (aget texel x))]
                    (if (and (> a 0) (not tabled))
                      (let [arb (* a frb) ag (* a fgg)]
                        (loop [i (+ (* y0 w) x), y y0]
                          (when (< i end)
                            (let [v (+ v0x (* y step))] ; wall-v, inlined
                              (aset all i (blend (aget atlas (+ base (js/Math.min tex/mask (js/Math.max 0 (bit-or v 0)))))
                                                 a arb ag)))
                            (recur (+ i w) (inc y)))))
                      (if (and (> step 0) (<= step rows/run-step))
                        ;; texel rows at least 1 / run-step rows tall: a run of
                        ;; rows at a time, all showing the texel of its first
                        (let [inv (/ 1 step)]
                          (loop [y y0]
                            (when (< y y1)
                              (let [t (js/Math.min tex/mask (js/Math.max 0 (bit-or (+ v0x (* y step)) 0)))
                                    yn (if (< t tex/mask) (rows/next-texel-row v0x step inv y y1 t) y1)]
                                (fill-column! all (+ (* y w) x) (+ (* yn w) x) w (aget src (+ base t)))
                                (recur yn)))))
                        (loop [i (+ (* y0 w) x), y y0]
                          (when (< i end)
                            (let [v (+ v0x (* y step))] ; wall-v, inlined
                              (aset all i (aget src (+ base (js/Math.min tex/mask (js/Math.max 0 (bit-or v 0)))))))
                            (recur (+ i w) (inc y)))))))))
              (recur (inc x))))
          (recur b1))))
    fb))

(defn- draw-flat-walls!
  "Flat wall colours on every pixel a wall covers (over a textured floor)."
  [^pixels/Framebuffer fb]
  (let [w (.-width fb) h (.-height fb) all (.-all fb) top (.-top fb) colour (.-colour fb)]
    ;; deliberate mutation: the framebuffer
    (loop [y 0]
      (when (< (+ y y) h)
        (let [ou (* y w) od (* (- h 1 y) w)]
          (loop [x 0]
            (when (< x w)
              (when (<= (aget top x) y)
                (aset all (+ ou x) (aget colour x))
                (aset all (+ od x) (aget colour x)))
              (recur (inc x)))))
        (recur (inc y))))
    fb))

(defn draw-floor!
  "Draws floor and ceiling for the columns `prepare-columns!` set up: the
  floor and ceiling textures cast per pixel when `:textured-floor?`, else the
  flat gradients; with flat walls and a flat floor this pass is empty
  (`draw-walls!` paints whole rows, background included). Returns `fb`."
  [fb style]
  (let [{:keys [textures textured-walls? textured-floor? origin] :as style} (full-style style)]
    (cond
      textured-floor? (draw-textured-floor! fb textures origin style)
      textured-walls? (fill-background-rows! fb)
      :else fb)))

(defn draw-walls!
  "Draws the wall columns `prepare-columns!` set up, textured when
  `:textured-walls?`, else flat (then, over a flat floor, whole rows with
  the background). Columns whose ray missed show the floor and ceiling.
  Returns `fb`."
  [fb style]
  (let [{:keys [textures textured-walls? textured-floor?] :as style} (full-style style)]
    (cond
      textured-walls? (draw-textured-walls! fb textures style)
      textured-floor? (draw-flat-walls! fb)
      :else (draw-flat-rows! fb))))

(defn draw-view!
  "Draws the 3D view of the cast RayBuffer `rays` over the whole framebuffer:
  `prepare-columns!`, `draw-floor!`, `draw-walls!`. `style` overrides keys
  of `default-style`. Returns `fb`."
  ([fb rays] (draw-view! fb rays nil))
  ([fb rays style]
   (let [style (full-style style)]
     (prepare-columns! fb rays style)
     (draw-floor! fb style)
     (draw-walls! fb style))))
