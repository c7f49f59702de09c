(ns raycaster.player
  "Player movement with collision: pure functions of a player `{:pos [x y]
  :angle a}` (map units, degrees) and the grid. Walls block whole cells;
  a door cell blocks only where its leaf is, at the grid's open fraction
  (raycaster.door's geometry); a blocking thing (raycaster.things/blocks?)
  blocks a square around its cell's centre."
  (:require [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.things :as things]))

(def radius
  "Half the side of the player's square footprint, in map units."
  0.2)

(def thing-radius
  "Half the side of a blocking thing's square footprint, centred in its
  cell, in map units."
  0.25)

(defn leaf-blocks?
  "True when the player's footprint centred at (x, y), map units, overlaps
  the leaf of the door with tile code `t` in cell (cx, cy) at open fraction
  `f`: for `|` the segment x = cx + 0.5, y in [cy, cy + leaf-end], for `-`
  the segment y = cy + 0.5, x in [cx, cx + leaf-end] (raycaster.door). The
  footprint is open (touching the leaf is not overlapping it); a fully open
  leaf (length 0) blocks nothing."
  [t cx cy f x y]
  (let [end (door/leaf-end f)]
    (and (> end 0)
         (if (== t grid/door-x-code)
           (let [px (+ cx 0.5)]
             (and (< (- x radius) px) (> (+ x radius) px)
                  (< (- y radius) (+ cy end)) (> (+ y radius) cy)))
           (let [py (+ cy 0.5)]
             (and (< (- y radius) py) (> (+ y radius) py)
                  (< (- x radius) (+ cx end)) (> (+ x radius) cx)))))))

(defn thing-blocks?
  "True when the player's footprint centred at (x, y) overlaps the footprint
  of a blocking thing standing in cell (cx, cy) (none there: false)."
  [g cx cy x y]
  (let [code (grid/thing-at g cx cy)
        reach (+ radius thing-radius)]
    (boolean (and code (things/blocks? code)
                  (< (js/Math.abs (- x (+ cx 0.5))) reach)
                  (< (js/Math.abs (- y (+ cy 0.5))) reach)))))

(defn- cell-blocks?
  "True when cell (cx, cy) blocks the footprint centred at (x, y): a wall,
  a door's leaf, a blocking thing."
  [g cx cy x y]
  (let [t (grid/tile g cx cy)]
    (cond
      (nil? t) false
      (grid/door-code? t) (leaf-blocks? t cx cy (door/open-fraction g cx cy) x y)
      (not= t grid/empty-code) true
      :else (thing-blocks? g cx cy x y))))

(defn blocked?
  "True when the player's footprint centred at (x, y), map units, overlaps
  a wall, a door's leaf at its open fraction, a blocking thing, or reaches
  off the map."
  [g x y]
  (let [x0 (js/Math.floor (- x radius)) x1 (js/Math.floor (+ x radius))
        y0 (js/Math.floor (- y radius)) y1 (js/Math.floor (+ y radius))]
    (or (< (- x radius) 0) (< (- y radius) 0)
        (> (+ x radius) (:width g)) (> (+ y radius) (:height g))
        ;; at most 2 x 2 cells: the footprint is smaller than a cell, and a
        ;; leaf or a thing lies inside its own cell
        (cell-blocks? g x0 y0 x y) (cell-blocks? g x1 y0 x y)
        (cell-blocks? g x0 y1 x y) (cell-blocks? g x1 y1 x y))))

(defn move
  "The player after trying to move by (dx, dy) map units: each axis is tried
  on its own, so a blocked move slides along the wall (or the leaf, or the
  thing) instead of stopping. Moves longer than `radius` are split so the
  footprint (twice as wide) cannot skip a leaf, which has no thickness."
  [g {[x y] :pos :as player} dx dy]
  (let [parts (max 1 (js/Math.ceil (/ (max (js/Math.abs dx) (js/Math.abs dy)) radius)))
        sx (/ dx parts) sy (/ dy parts)]
    (loop [k 0, x x, y y]
      (if (< k parts)
        (let [x (if (blocked? g (+ x sx) y) x (+ x sx))
              y (if (blocked? g x (+ y sy)) y (+ y sy))]
          (recur (inc k) x y))
        (assoc player :pos [x y])))))

(defn heading
  "The unit vector [x y] of `angle` degrees."
  [angle]
  (let [a (* angle (/ js/Math.PI 180))]
    [(js/Math.cos a) (js/Math.sin a)]))

(defn walk
  "The player after `dt` seconds of walking with `forward` and `strafe` in
  [-1, 1], fractions of `speed` (strafe 1 = to the right) and turning with `turn` in {-1, 0, 1}
  (1 = clockwise on the map, i.e. to the right), at `speed` map units per
  second and `turn-speed` degrees per second."
  [g player {:keys [forward strafe turn dt speed turn-speed]}]
  (let [angle (mod (+ (:angle player) (* turn turn-speed dt)) 360)
        [hx hy] (heading angle)
        ;; right of the view, with y growing down, is the heading turned +90
        dx (* speed dt (- (* forward hx) (* strafe hy)))
        dy (* speed dt (+ (* forward hy) (* strafe hx)))]
    (move g (assoc player :angle angle) dx dy)))
