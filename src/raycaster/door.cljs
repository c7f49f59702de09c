(ns raycaster.door
  "Where a door's leaf is: the one definition of its geometry, read by every
  walk, the exact reference, the collision and the renderer.

  A door cell (i, j) holds one leaf, a segment of zero thickness on the
  cell's mid-plane: for `|` the plane x = i + 0.5 (the leaf separates the
  cell's west from its east), for `-` the plane y = j + 0.5. Opening slides
  the leaf along its plane into the wall before it, as Wolfenstein 3D's
  doors do: at open fraction f (0 closed, 1 open) the leaf covers, along
  its plane, the cell coordinate s in [0, 1 - f] (s = y - j for `|`,
  x - i for `-`), so its open edge is at s = 1 - f and moves toward the
  cell's north (`|`) or west (`-`) side. The texture moves with the leaf:
  a point at s on the leaf shows the door texture's u = s + f.

  The open fractions are the world's state: a grid carries them as
  `(:open (:doors grid))`, a `Float64Array` aligned with
  `(raycaster.grid/door-cells grid)` (absent: every door closed), made
  by `with-open-fractions`."
  (:require [raycaster.grid :as grid]))

(defn leaf-end
  "The leaf's open edge, in cell coordinates along its plane (0 to 1), at
  open fraction `f`: the leaf covers [0, leaf-end]."
  [f]
  (- 1 f))

(defn leaf-u
  "The door texture's u (0 to 1) at cell coordinate `s` along the leaf's
  plane, at open fraction `f`."
  [s f]
  (+ s f))

(defn open-fraction
  "The open fraction (0 to 1) of the door in cell (x, y) of `grid`; 0 for a
  cell without a door or a grid without fractions."
  [grid x y]
  (let [k (grid/door-index grid x y)
        ^js open (:open (:doors grid))]
    (if (and (>= k 0) open) (aget open k) 0)))

(defn with-open-fractions
  "`grid` with its doors' open fractions taken from `f`, a function of a
  door's position k in `(grid/door-cells grid)` giving its fraction (a
  number, clamped to [0, 1]); a fresh `Float64Array` (the old one is not
  changed). `(with-open-fractions g (constantly 1))` opens every door."
  [grid f]
  (let [cells (grid/door-cells grid)
        n (.-length cells)
        open (js/Float64Array. n)]
    ;; deliberate mutation: filling the fresh array
    (loop [k 0]
      (when (< k n)
        (aset open k (max 0 (min 1 (f k))))
        (recur (inc k))))
    (assoc grid :doors (assoc (:doors grid) :cells cells :open open))))
