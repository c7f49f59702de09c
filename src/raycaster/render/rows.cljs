(ns raycaster.render.rows
  "Where a wall column and a floor row land in a view `h` pixels tall and
  which texture rows they show: the projection's arithmetic (column height
  = h / distance, the seed's), pure, shared by the passes of
  raycaster.render.view and by the tests, which check the pixels against
  it."
  (:require [raycaster.render.texture :as tex]))

(defn row-distance
  "The floor (and ceiling) distance, in map units, seen at row `y` of a view
  `h` pixels tall: the distance d whose wall column, h / d tall and centred
  on the horizon, has its bottom edge at row y's centre y + 1/2, i.e.
  h / (2y + 1 - h). Rows above the centre give the mirrored ceiling row's
  distance negated; the centre row of an odd height is infinitely far."
  [h y]
  (/ h (- (+ (* 2 y) 1) h)))

(defn wall-span
  "Where a wall column at distance `d` lands in a view `h` pixels tall, and
  how its texture maps onto it: `[top bottom v0 vstep]`, the drawn rows
  [top, bottom) clipped to the screen, the texture row at the centre of
  screen row 0, (1/2 - yt) vstep, from the unclipped top edge
  yt = (h - h/d) / 2 pixels (negative when the column is taller than the
  screen), and the texels per pixel vstep = 64 d / h. See `wall-v`."
  [h d]
  (let [col-h (/ h d)
        yt (/ (- h col-h) 2)
        top (js/Math.max 0 (js/Math.floor yt))
        vstep (/ tex/size col-h)]
    [top (- h top) (* (- 0.5 yt) vstep) vstep]))

(defn wall-v
  "The texture row, in texels (0 .. 64, not yet clamped), at the centre of
  screen row `y` of a wall column with `v0` and `vstep` of `wall-span`:
  counted from the wall's own top edge, so a column clipped by the
  screen's top starts part-way down its texture. (The walls pass inlines
  this sum, so that no double is boxed per pixel.)"
  [y v0 vstep]
  (+ v0 (* y vstep)))

(defn- ^number clamp-texel [v]
  (js/Math.min tex/mask (js/Math.max 0 (js/Math.floor v))))

(defn column-texels
  "The texture rows (0..63) drawn at each row of [top, bottom) for a wall at
  distance `d` in a view `h` pixels tall, as the renderer draws them:
  `wall-v` of each row, truncated and clamped into the texture."
  [h d]
  (let [[top bottom v0 vstep] (wall-span h d)]
    (mapv (fn [y] (clamp-texel (wall-v y v0 vstep))) (range top bottom))))

(def run-step
  "The largest texels per row (`wall-span`'s vstep) at which the textured
  walls pass draws a column's rows a run of one texel row at a time."
  0.25)

(defn ^number next-texel-row
  "The first row after `y` (at most `y1`) of a wall column with `v0x` and
  `vstep` `step` (`wall-span`; `inv` = 1 / step) whose texture row `wall-v`
  reaches `t` + 1: where the rows after texel row `t`, the row `y` shows,
  begin. The guess (t + 1 - v0x) / step is moved to the exact row by
  the same sum the rows are drawn by, v0x + y step: that sum never falls
  as y grows (for step > 0 the product and the sum each round
  monotonically), so every row
  before the result shows texel row t, truncated and clamped, exactly as
  drawn row by row."
  [v0x step inv y y1 t]
  (let [lim (inc t)
        g (js/Math.ceil (* (- lim v0x) inv))
        g (cond (not (< g y1)) y1 (<= g y) (inc y) :else g)
        ;; down while the row before also reaches t + 1, then up while row g
        ;; does not (both bounded by the run's rows)
        g (loop [g g] (if (and (> g (inc y)) (>= (+ v0x (* (dec g) step)) lim)) (recur (dec g)) g))]
    (loop [g g] (if (and (< g y1) (< (+ v0x (* g step)) lim)) (recur (inc g)) g))))
