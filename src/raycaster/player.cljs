(ns raycaster.player
  "Player movement with wall collision: pure functions of a player
  `{:pos [x y] :angle a}` (map units, degrees) and the grid."
  (:require [raycaster.grid :as grid]))

(def radius
  "Half the side of the player's square footprint, in map units."
  0.2)

(defn blocked?
  "True when the player's footprint centred at (x, y), map units, overlaps a
  wall or reaches off the map."
  [g x y]
  (let [x0 (js/Math.floor (- x radius)) x1 (js/Math.floor (+ x radius))
        y0 (js/Math.floor (- y radius)) y1 (js/Math.floor (+ y radius))]
    (or (< (- x radius) 0) (< (- y radius) 0)
        (> (+ x radius) (:width g)) (> (+ y radius) (:height g))
        ;; at most 2 x 2 cells: the footprint is smaller than a cell
        (some true? (for [cx [x0 x1] cy [y0 y1]] (grid/solid? g cx cy))))))

(defn move
  "The player after trying to move by (dx, dy) map units: each axis is tried
  on its own, so a blocked move slides along the wall instead of stopping.
  Moves longer than half a cell are split so the footprint cannot skip a
  wall."
  [g {[x y] :pos :as player} dx dy]
  (let [parts (max 1 (js/Math.ceil (/ (max (js/Math.abs dx) (js/Math.abs dy)) 0.5)))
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
