(ns raycaster.cell
  "The seed's sub-cell traversal, one piece at a time.

  A ray at point o with unit direction d lies in a parent cell (the cell it
  faces). Splitting the parent at o gives four sub cells; the one d points
  into has o as a vertex and a signed width and height. Comparing the ray's
  angle with the sub cell's diagonal tells which side it leaves by, and
  scaling d to that side gives the next point.

  The per-axis functions return plain numbers; the sub-cell walk
  (raycaster.cast.subcell) calls `crossing-side` in its loop, without
  allocating. The map-returning functions below them are the same maths in
  the article's shape, for the tests and the REPL.
  All quantities are in map units (cells) and radians.")

(defn parent-coord
  "The parent cell's index along one axis, for coordinate `o` and direction
  component `d`: a point on a cell edge belongs to the cell it faces, so a
  ray moving towards negative coordinates (or not moving, `d` = 0) from an
  edge takes the cell before the edge."
  [o d]
  (if (> d 0)
    (js/Math.floor o)
    (js/Math.ceil (- o 1))))

(defn sub-extent
  "The signed size of the sub cell along one axis: from `o` to the parent's
  far side in the direction of `d` (negative when `d` < 0)."
  [parent o d]
  (if (< d 0)
    (- parent o)
    (- (+ parent 1) o)))

(defn below-diagonal?
  "True when the unit direction's angle |asin dy| is at or below the angle
  |asin (h / sqrt(w^2 + h^2))| of the diagonal of a sub cell with signed width
  `w` and height `h`: the ray then reaches the vertical side first. This is
  the article's test, angles and all (not an exact comparison near the
  diagonal)."
  [w h dy]
  (<= (js/Math.abs (js/Math.asin dy))
      (js/Math.abs (js/Math.asin (/ h (js/Math.sqrt (+ (* w w) (* h h))))))))

(defn crossing-side
  "Which side of a sub cell with signed width `w` and height `h` the unit
  direction (dx, dy) reaches from its vertex: 0 for the vertical side (a grid
  line x = k; at or below the diagonal), 1 for the horizontal side, 2 when
  the component it needs is zero (the article then steps by a scale of 1).
  The codes are raycaster.cast's side codes."
  [w h dx dy]
  (let [below (below-diagonal? w h dy)]
    (cond
      (and below (not (zero? dx))) 0
      (and (not below) (not (zero? dy))) 1
      :else 2)))

(defn crossing-scale
  "How far, in map units, to scale the unit direction (dx, dy) from the sub
  cell's vertex to reach its side, given the sub cell's signed width `w` and
  height `h`: w/dx for the vertical side, h/dy for the horizontal side, and 1
  when the component it needs is zero (see `crossing-side`)."
  [w h dx dy]
  (case (crossing-side w h dx dy)
    0 (/ w dx)
    1 (/ h dy)
    1))

(defn parent-cell
  "The cell `[x y]` (map units) with unit direction `[dx dy]` is in, as
  `{:x :y :w 1 :h 1}` with integer corner."
  [[x y] [dx dy]]
  {:x (parent-coord x dx) :y (parent-coord y dy) :w 1 :h 1})

(defn sub-cell
  "The sub cell of `parent` that the ray from `[x y]` along `[dx dy]` travels
  through: `{:x :y :w :h}` with the ray's origin as vertex and signed extent."
  [parent [x y] [dx dy]]
  {:x x :y y
   :w (sub-extent (:x parent) x dx)
   :h (sub-extent (:y parent) y dy)})

(defn traverse-cell
  "The point `[x y]` where the ray along unit `[dx dy]` leaves `sub`."
  [sub [dx dy]]
  (let [s (crossing-scale (:w sub) (:h sub) dx dy)]
    [(+ (:x sub) (* dx s)) (+ (:y sub) (* dy s))]))
