(ns raycaster.cast.faces
  "Registry entry `:faces`: the picture `:dda` gives, from as few walks as
  the frame needs. For a frame's rays (a fan: directions turning one way,
  column after column) it walks one ray with dda's walk, learns the face it
  hits (a grid line, the side it is crossed from, the run of wall cells
  behind it, or the map's edge a ray leaves by), and fills the following
  columns from that line with dda's own last step: t = (line - o)/d, length
  t |d|, point o + t d, the cell behind the line at the crossing, the step
  count |cell - start cell| on each axis (a dda walk is monotone: one cell
  per step). Every filled column's answer is bit for bit the one dda's walk
  writes, once the span is proven.

  The proof (why nothing nearer hides in a filled span). Let ray a (walked,
  or filled earlier) and ray b reach the face's line L at P_a and P_b. The
  frame's rays turn one way, column after column (checked once per frame
  with floating cross products whose sign is certain: a margin of 2^-48 of
  their terms), and every ray of the span crosses L the way ray a does, so
  all lie in an open half-plane of directions, where turning one way is
  monotone: each ray between a and b turns strictly between them. Each such ray
  reaches L strictly between P_a and P_b, and its path from the origin O lies
  in the closed triangle O P_a P_b. Every cell dda visits on that path
  contains a point of the path in its closed square (a crossing's cell, and
  at an exact lattice corner the cell dda's y-first rule enters, both touch
  the path), and before the crossing of L all of them lie on the near side
  of L. So the scan checks every cell on L's near side whose closed square
  comes within 2^-20 of the triangle (row by row, the triangle's extent in
  each row found by clipping its three edges; 2^-20 covers the rounding of
  the vertices, about 2^-38 on a 4096-cell map): when each is on the map and
  empty, every ray of the span crosses L first at its computed point, into
  the cell behind L in that row, whose wall (or, for the map's edge, whose
  absence) was checked when the run was followed along L. The row is the
  floor of the crossing's coordinate, taken only when that coordinate lies
  more than 2^-44 of its terms from an integer (its rounding is below 5
  ulps of them): a ray through a lattice corner on L, or within rounding of
  one, is walked instead, and so is a ray whose length exceeds the maximum
  distance. When the scan meets walls or the map's edge, the span is cut
  before the blocking corner that comes first in the turn: every blocking
  cell then lies, corners and all, strictly beyond the last filled ray's
  line (a margin of 2^-30), so the smaller triangle is clear by the same
  scan. The next column is walked.

  Work. Each column is walked at most once (walks <= rays). A span starts
  at 4 columns and doubles while its proofs succeed. Its proof (the cells
  followed along L and the scan) gives up, and the next column is walked,
  once the cells checked in the frame would exceed the credit: the dda
  steps of the columns filled so far (the walks they saved) plus 16 for
  each column answered, the span's included. So the cells checked never
  exceed the steps saved plus 16 a column (and 2 for the last check), and
  a frame's work, steps walked plus cells checked, is at most dda's steps
  plus 16 a column, whatever the map and the rays
  (raycaster.cast.faces-test checks it on every frame it casts).

  Rays that are not such a fan (the CLI's --rays-from, a buffer of a few
  rays, a direction outside [2^-500, 2^500]) are walked one by one, as dda
  walks them, and the one-ray entry points (`:cast-into!`, `:cast-traced!`)
  are dda's: the explain mode's trace of a column is dda's walk.
  `frame-stats` reads what the last frame walked and filled."
  (:require [raycaster.cast.core :refer [side-x side-y jamb]]
            [raycaster.cast.dda :as dda]))

;; --- what the last frame did ---------------------------------------------------

;; deliberate mutation: counters of the last `cast-all!`, read by frame-stats
(def ^:private counts
  "Slots: 0 rays, 1 walked, 2 filled, 3 cells scanned or followed (the
  proofs' work), 4 steps walked, 5 1 when the rays were a fan."
  (js/Float64Array. 6))

(def ^:private marks-box
  "A Uint8Array, per column of the last frame: 1 walked, 2 filled; grown
  when a frame has more rays (never per ray)."
  #js [(js/Uint8Array. 0)])

(defn frame-stats
  "What the last `cast-all!` of `:faces` did, a map of counts: `:rays`,
  `:walked` (rays walked with dda's walk), `:filled` (columns filled from a
  face's line, no walk), `:scanned` (cells the proofs checked: triangles
  scanned and faces followed), `:walk-steps` (dda steps of the walked
  rays), `:fan?` (false when the rays were walked one by one)."
  []
  {:rays (aget counts 0) :walked (aget counts 1) :filled (aget counts 2)
   :scanned (aget counts 3) :walk-steps (aget counts 4) :fan? (== 1 (aget counts 5))})

(defn walked-columns
  "A Uint8Array with, for each ray of the last frame cast by `:faces`, 1
  when it was walked and 2 when it was filled (valid for the first
  `(:rays (frame-stats))` entries; shared, overwritten by the next frame)."
  []
  (aget marks-box 0))

;; --- scratch -----------------------------------------------------------------

;; deliberate mutation: the face being filled, and each scan's outcome,
;; reused from span to span (no allocation per ray or per span)
(def ^:private face
  "Slots: 0 axis (0: a vertical line x = L, side x; 1: horizontal), 1 L,
  2 s (the sign of the direction across L), 3 the face cell's coordinate
  across L, 4 1 for a wall, 0 for the map's edge, 5 and 6 the rows (or
  columns) along L checked so far, 7 the along-L extent of the map."
  (js/Float64Array. 8))

(def ^:private scan-out
  "Slots: 0 cells checked, 1 blocking cells, 2 1 when a blocking corner is
  not beyond the span's first ray, 3 4 the first blocking corner in the
  turn (relative to the origin), 5 1 when the scan gave up (budget)."
  (js/Float64Array. 6))

(def ^:private extent (js/Float64Array. 2))

(def ^:private ^:const two-m48 3.552713678800501e-15)
(def ^:private ^:const two-m44 5.684341886080802e-14)
(def ^:private ^:const two-m30 9.313225746154785e-10)
(def ^:private ^:const eps 9.5367431640625e-7) ; 2^-20, map units
(def ^:private ^:const two-500 3.273390607896142e+150)
(def ^:private ^:const two-m500 3.054936363499605e-151)

(defn- fan-orientation
  "1 when every direction of `b` is within dda's unscaled range and each
  turns counterclockwise (x right, y up in the maths) from the one before,
  certainly (the cross product's sign beyond its rounding); -1 for
  clockwise; 0 otherwise (walk every ray)."
  [^raycaster.cast/RayBuffer b n]
  (let [dxs (.-dir-x b) dys (.-dir-y b)]
    (if (< n 3)
      0
      ;; k = 0 checks the first direction's range alone
      (loop [k 0 o 0]
        (if (>= k n)
          o
          (let [bx (aget dxs k) by (aget dys k)
                big (js/Math.max (js/Math.abs bx) (js/Math.abs by))
                s (if (zero? k)
                    2
                    (let [ax (aget dxs (dec k)) ay (aget dys (dec k))
                          p (* ax by) q (* ay bx) cr (- p q) m (* two-m48 (+ (js/Math.abs p) (js/Math.abs q)))]
                      (cond (> cr m) 1 (< cr (- m)) -1 :else 0)))]
            (cond (not (and (<= big two-500) (>= big two-m500))) 0
                  (== s 2) (recur 1 0)
                  (and (not (zero? s)) (or (zero? o) (== s o))) (recur (inc k) s)
                  :else 0)))))))

(defn- classify!
  "Reads the face of walked ray `i` of `b` into `face`; false when its
  answer is no face to fill from (a start in a wall or off the map, a miss
  at the maximum distance, an exit at a map corner or within rounding of a
  row line)."
  [^raycaster.cast/RayBuffer b i w h ox oy max-dist]
  (let [t (aget (.-tile b) i) side (aget (.-side b) i) steps (aget (.-steps b) i)
        gx (aget (.-dir-x b) i) gy (aget (.-dir-y b) i)
        hx (aget (.-hit-x b) i) hy (aget (.-hit-y b) i)
        len (aget (.-len b) i)]
    (cond
      (< steps 1) false
      ;; a door's leaf (not on a grid line) or a jamb (its near cell a door's)
      ;; is no face to fill from: the next column is walked
      (or (>= t jamb) (== t 124) (== t 45)) false
      (>= t 0)
      (cond (== side side-x)
            (do (aset face 0 0) (aset face 1 hx) (aset face 2 (if (> gx 0) 1 -1))
                (aset face 3 (aget (.-cell-x b) i)) (aset face 4 1)
                (aset face 5 (aget (.-cell-y b) i)) (aset face 6 (aget (.-cell-y b) i)) (aset face 7 h)
                true)
            (== side side-y)
            (do (aset face 0 1) (aset face 1 hy) (aset face 2 (if (> gy 0) 1 -1))
                (aset face 3 (aget (.-cell-y b) i)) (aset face 4 1)
                (aset face 5 (aget (.-cell-x b) i)) (aset face 6 (aget (.-cell-x b) i)) (aset face 7 w)
                true)
            :else false)
      (not (< len max-dist)) false
      :else
      (let [xe? (if (> gx 0) (== hx w) (and (< gx 0) (== hx 0)))
            ye? (if (> gy 0) (== hy h) (and (< gy 0) (== hy 0)))]
        (if (= xe? ye?)
          false
          (let [v (if xe? hy hx)
                f (- v (js/Math.floor v))
                ov (if xe? oy ox)
                m (* two-m44 (+ (js/Math.abs ov) (js/Math.abs (- v ov))))
                r (js/Math.floor v)
                top (if xe? h w)]
            (if (or (<= f m) (<= (- 1 f) m) (< r 0) (>= r top))
              false
              (let [s (if xe? (if (> gx 0) 1 -1) (if (> gy 0) 1 -1))]
                (aset face 0 (if xe? 0 1)) (aset face 1 (if xe? hx hy)) (aset face 2 s)
                (aset face 3 (if xe? (if (> s 0) w -1) (if (> s 0) h -1))) (aset face 4 0)
                (aset face 5 r) (aset face 6 r) (aset face 7 top)
                true))))))))

(def ^:private ^:const per-column
  "Cells of proof each answered column may take beyond the dda steps the
  filled ones save (see the namespace docstring)."
  16)

(defn- ^boolean wall-code?
  "True when tile code `t` is a wall's: not empty, not a door's (124 `|`,
  45 `-`, raycaster.grid)."
  [t]
  (and (not (zero? t)) (not (== t 124)) (not (== t 45))))

(defn- run-ok?
  "True when row (along L) `r` of the face continues it: on the map, the
  cell behind L a wall but not a door (a door cell's leaf lies within it,
  not on L; the map's edge: off the map by construction), the cell before
  L empty. Extends the checked range; counts the cell."
  [tiles w r]
  (let [axis (aget face 0) s (aget face 2) fc (aget face 3) wall? (== 1 (aget face 4))
        near (- fc s)]
    (aset counts 3 (+ (aget counts 3) 2))
    (and (>= r 0) (< r (aget face 7))
         (if (== axis 0)
           (and (or (not wall?) (wall-code? (aget tiles (+ (* r w) fc))))
                (zero? (aget tiles (+ (* r w) near))))
           (and (or (not wall?) (wall-code? (aget tiles (+ (* fc w) r))))
                (zero? (aget tiles (+ (* near w) r))))))))

(defn- extend-run!
  "Checks the rows of the face between the range checked so far and `r`
  (`run-ok?` each) while the frame's cells checked stay below `limit`;
  true when they all continue it (the range then covers r)."
  [tiles w r limit]
  (let [lo (aget face 5) hi (aget face 6)]
    (cond
      (and (>= r lo) (<= r hi)) true
      (> r hi) (loop [q (inc hi)]
                 (cond (> q r) true
                       (and (< (aget counts 3) limit) (run-ok? tiles w q)) (do (aset face 6 q) (recur (inc q)))
                       :else false))
      :else (loop [q (dec lo)]
              (cond (< q r) true
                    (and (< (aget counts 3) limit) (run-ok? tiles w q)) (do (aset face 5 q) (recur (dec q)))
                    :else false)))))

(defn- advance!
  "Writes into slots `a`+1 .. `kmax` of `b` (a fan: see fan-orientation),
  while each ray crosses the face's line L (`face`) the way ray `a` does,
  away from a lattice corner, within the face's run (followed while the
  frame's cells checked stay below `credit` plus `per-column` a column)
  and the maximum distance, the answer dda's walk gives when nothing
  nearer stands in front: the crossing of L, its cell, tile, side,
  length, distance and steps. Returns the last slot written (a when
  none), its sign negated when it stopped before `kmax` because the next
  ray leaves the face; the span's credit (`per-column` a column) in
  `budget-box`. Deliberate mutation: the writes are tentative until the
  span's scan proves them (a column left unproven is answered again)."
  [^raycaster.cast/RayBuffer b tiles w ox oy max-dist a kmax credit budget-box]
  (let [ax0 (== 0 (aget face 0)) l-line (aget face 1) s (aget face 2) fc (aget face 3) wall? (== 1 (aget face 4))
        dxs (.-dir-x b) dys (.-dir-y b) corr (.-corr b) dist (.-dist b)
        lens (.-len b) hxs (.-hit-x b) hys (.-hit-y b) cxs (.-cell-x b) cys (.-cell-y b)
        tls (.-tile b) sds (.-side b) sts (.-steps b)
        ;; the coordinates across and along L, and L's distance across
        ou (if ax0 ox oy) ov (if ax0 oy ox) du (- l-line ou) aov (js/Math.abs ov)
        side (if ax0 side-x side-y)
        ;; dda's start cell per sign of the direction
        cxp (js/Math.floor ox) cxn (- (js/Math.ceil ox) 1)
        cyp (js/Math.floor oy) cyn (- (js/Math.ceil oy) 1)]
    (loop [k (inc a) budget 0]
      (if (> k kmax)
        (do (aset budget-box 0 budget) kmax)
        (let [gx (aget dxs k) gy (aget dys k)
              gu (if ax0 gx gy) gv (if ax0 gy gx)
              ;; dda's last step: the crossed line's own parameter
              t (/ du gu)
              gvt (* gv t)
              v (+ ov gvt)
              r (js/Math.floor v)
              f (- v r)
              m (* two-m44 (+ aov (js/Math.abs gvt)))]
          ;; the fan turns one way (fan-orientation) and each of these rays
          ;; crosses L the way ray a does, so they lie in an open half-plane
          ;; and each turns strictly between ray a and the span's last
          (if (and (if (> s 0) (> gu 0) (< gu 0))
                   (> f m) (> (- 1 f) m)
                   (or (and (>= r (aget face 5)) (<= r (aget face 6)))
                       ;; following the face is paid from the same credit as the scan
                       (extend-run! tiles w r (+ credit budget per-column))))
            (let [norm (js/Math.sqrt (+ (* gx gx) (* gy gy)))
                  l (* t norm)]
              (if (<= l max-dist)
                (let [cx (if ax0 fc r) cy (if ax0 r fc)
                      ;; dda's steps: one a cell, from its start cell to the hit's
                      steps (+ (js/Math.abs (- cx (if (< gx 0) cxn cxp)))
                               (js/Math.abs (- cy (if (< gy 0) cyn cyp))))
                      hx (if ax0 l-line v) hy (if ax0 v l-line)]
                  ;; what hit! / miss! write, into the arrays bound once
                  (aset lens k l) (aset hxs k hx) (aset hys k hy)
                  (if wall?
                    (do (aset cxs k cx) (aset cys k cy) (aset tls k (aget tiles (+ (* cy w) cx))) (aset sds k side))
                    (do (aset cxs k -1) (aset cys k -1) (aset tls k -1) (aset sds k 2)))
                  (aset sts k steps)
                  (aset dist k (* l (aget corr k)))
                  (recur (inc k) (+ budget per-column)))
                (do (aset budget-box 0 budget) (- (dec k)))))
            (do (aset budget-box 0 budget) (- (dec k)))))))))

(defn- edge-extent!
  "Widens `extent` (x min, x max) by the part of edge (px, py)-(qx, qy)
  within rows lo <= y <= hi."
  [px py qx qy lo hi]
  (let [y0 (js/Math.min py qy) y1 (js/Math.max py qy)]
    (when (and (<= y0 hi) (>= y1 lo))
      (let [x0 (js/Math.min px qx) x1 (js/Math.max px qx)]
        (if (== py qy)
          (do (aset extent 0 (js/Math.min (aget extent 0) x0))
              (aset extent 1 (js/Math.max (aget extent 1) x1)))
          (let [k (/ (- qx px) (- qy py))
                ya (js/Math.max lo y0) yb (js/Math.min hi y1)
                ;; clamped to the edge's own x range: a steep slope's rounding stays inside
                xa (js/Math.min x1 (js/Math.max x0 (+ px (* (- ya py) k))))
                xb (js/Math.min x1 (js/Math.max x0 (+ px (* (- yb py) k))))]
            (aset extent 0 (js/Math.min (aget extent 0) xa xb))
            (aset extent 1 (js/Math.max (aget extent 1) xa xb))))))))

(defn- blocker!
  "Records blocking cell (cx, cy) in `scan-out`: whether a corner of it is
  not beyond ray (ax, ay) in turn `orient`, else the first corner in the
  turn so far."
  [cx cy ox oy ax ay orient]
  (aset scan-out 1 (inc (aget scan-out 1)))
  (loop [j 0]
    (when (< j 4)
      (let [ex (- (+ cx (bit-and j 1)) ox) ey (- (+ cy (bit-shift-right j 1)) oy)
            p (* ax ey) q (* ay ex)]
        (if (<= (* orient (- p q)) (* two-m30 (+ (js/Math.abs p) (js/Math.abs q))))
          (aset scan-out 2 1)
          (let [bx (aget scan-out 3) by (aget scan-out 4)]
            (when (or (js/isNaN bx) (> (* orient (- (* ex by) (* ey bx))) 0))
              (aset scan-out 3 ex) (aset scan-out 4 ey))))
        (recur (inc j))))))

(defn- scan!
  "Checks every cell on the near side of the face's line L whose closed
  square comes within `eps` of triangle O (ox, oy), A, B: on the map and
  empty, else a blocker (`blocker!`). Gives up after `budget` cells.
  Results in `scan-out`."
  [tiles w h ox oy ax ay bx by dax day orient budget]
  (let [axis (aget face 0) l-line (aget face 1) s (aget face 2)
        ;; the near side of L: columns (axis 0) or rows (axis 1) before it
        near-lo (if (> s 0) -1 l-line) near-hi (if (> s 0) (dec l-line) w)
        near-lo-y (if (> s 0) -1 l-line) near-hi-y (if (> s 0) (dec l-line) h)
        r0 (js/Math.max -1 (js/Math.floor (- (js/Math.min oy ay by) eps)))
        r1 (js/Math.min h (js/Math.floor (+ (js/Math.max oy ay by) eps)))]
    (aset scan-out 0 0) (aset scan-out 1 0) (aset scan-out 2 0)
    (aset scan-out 3 js/NaN) (aset scan-out 4 js/NaN) (aset scan-out 5 0)
    (loop [r r0 n 0]
      (if (> r r1)
        (aset scan-out 0 n)
        (if (and (== axis 1) (or (< r near-lo-y) (> r near-hi-y)))
          (recur (inc r) n)
          (let [lo (- r eps) hi (+ r 1 eps)]
            (aset extent 0 js/Infinity) (aset extent 1 js/-Infinity)
            (edge-extent! ox oy ax ay lo hi)
            (edge-extent! ax ay bx by lo hi)
            (edge-extent! bx by ox oy lo hi)
            (let [c0 (js/Math.max -1 (js/Math.floor (- (aget extent 0) eps)))
                  c1 (js/Math.min w (js/Math.floor (+ (aget extent 1) eps)))
                  c0 (if (== axis 0) (js/Math.max c0 near-lo) c0)
                  c1 (if (== axis 0) (js/Math.min c1 near-hi) c1)
                  n (loop [c c0 n n]
                      (if (or (> c c1) (> n budget))
                        n
                        (do (when (or (< c 0) (>= c w) (< r 0) (>= r h)
                                      (not (zero? (aget tiles (+ (* r w) c)))))
                              (blocker! c r ox oy dax day orient))
                            (recur (inc c) (inc n)))))]
              (if (> n budget)
                (do (aset scan-out 0 n) (aset scan-out 5 1))
                (recur (inc r) n)))))))))

(defn- cut
  "The last ray of `a`+1 .. `c` of `b` strictly before the first blocking
  corner of `scan-out` (a margin of 2^-30), `a` when none."
  [^raycaster.cast/RayBuffer b a c orient]
  (let [ex (aget scan-out 3) ey (aget scan-out 4) dxs (.-dir-x b) dys (.-dir-y b)]
    (loop [k (inc a)]
      (if (> k c)
        c
        (let [p (* (aget dxs k) ey) q (* (aget dys k) ex)]
          (if (> (* orient (- p q)) (* two-m30 (+ (js/Math.abs p) (js/Math.abs q))))
            (recur (inc k))
            (dec k)))))))

(def ^:private walk! (:walk dda/dda))

(def ^:private budget-box (js/Float64Array. 1))

(defn cast-faces-all!
  "Casts every ray of RayBuffer `b` from (ox, oy) on `grid` with maximum
  distance `max-dist` (map units), writing for each ray exactly what
  `:dda`'s walk writes (length, point, cell, tile, side, steps) and its
  distance (length times `corr`): walked where the namespace docstring's
  proof needs a walk, filled from a face's line elsewhere. Counts in
  `frame-stats`, per column in `walked-columns`. Returns `b`."
  [^raycaster.cast/RayBuffer b grid ox oy _step max-dist]
  (let [n (.-n b) tiles (:tiles grid) w (:width grid) h (:height grid)
        orient (fan-orientation b n)
        _ (when (< (.-length ^js (aget marks-box 0)) n) (aset marks-box 0 (js/Uint8Array. n)))
        ^js marks (aget marks-box 0)
        lens (.-len b) dist (.-dist b) corr (.-corr b) steps-arr (.-steps b)
        dc (:cells (:doors grid)) dop (:open (:doors grid))
        ;; walks ray i as dda does; returns nil
        walk-one (fn [i]
                   (walk! b i tiles w h dc dop ox oy max-dist)
                   (aset dist i (* (aget lens i) (aget corr i)))
                   (aset marks i 1)
                   (aset counts 1 (inc (aget counts 1)))
                   (aset counts 4 (+ (aget counts 4) (aget steps-arr i))))]
    (aset counts 0 n) (aset counts 1 0) (aset counts 2 0) (aset counts 3 0) (aset counts 4 0)
    (aset counts 5 (if (zero? orient) 0 1))
    (if (zero? orient)
      (loop [i 0] (when (< i n) (walk-one i) (recur (inc i))))
      (do
        (walk-one 0)
        ;; a: the last column answered (walked or proven); g: the next span's size
        (loop [a 0 g 4 fresh true saved 0]
          (when (< a (dec n))
            (if (and fresh (not (classify! b a w h ox oy max-dist)))
              (do (walk-one (inc a)) (recur (inc a) 4 true saved))
              (let [kmax (js/Math.min (dec n) (+ a g))
                    e (advance! b tiles w ox oy max-dist a kmax
                                (+ saved (* per-column (inc a))) budget-box)
                    c (js/Math.abs e)
                    ended? (neg? e)]
                (if (== c a)
                  (do (walk-one (inc a)) (recur (inc a) 4 true saved))
                  (let [dax (aget (.-dir-x b) a) day (aget (.-dir-y b) a)
                        ;; the credit: the dda steps the filled columns saved
                        ;; and `per-column` for each column answered, this
                        ;; span's included, less the cells checked so far
                        budget (- (+ saved (* per-column (inc a)) (aget budget-box 0)) (aget counts 3))]
                    (scan! tiles w h ox oy (aget (.-hit-x b) a) (aget (.-hit-y b) a)
                           (aget (.-hit-x b) c) (aget (.-hit-y b) c) dax day orient budget)
                    (aset counts 3 (+ (aget counts 3) (aget scan-out 0)))
                    (let [gave-up? (== 1 (aget scan-out 5))
                          c' (cond gave-up? a
                                   (zero? (aget scan-out 1)) c
                                   (== 1 (aget scan-out 2)) a
                                   :else (cut b a c orient))]
                      (aset counts 2 (+ (aget counts 2) (- c' a)))
                      (let [saved (loop [k (inc a) saved saved]
                                    (if (<= k c')
                                      (do (aset marks k 2) (recur (inc k) (+ saved (aget steps-arr k))))
                                      saved))]
                        (cond
                          (>= c' (dec n)) nil
                          (and (== c' c) (not ended?)) (recur c (* 2 g) false saved)
                          :else (do (walk-one (inc c')) (recur (inc c') 4 true saved)))))))))))))
    b))

(def faces
  "Registry entry: dda's answers, most columns filled from the faces the
  walked ones found (see the namespace docstring)."
  (merge dda/dda
         {:id :faces :label "faces"
          :doc "dda's picture from few walks: each span between walked rays filled from the face's line once no wall can hide in it"
          :cast-all! cast-faces-all!
          :frame-stats frame-stats
          ;; per ray of the last frame: 1 walked, 2 filled (the explain mode marks them)
          :walked-columns walked-columns}))
