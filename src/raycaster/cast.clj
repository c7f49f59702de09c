(ns raycaster.cast
  "Macros for raycaster.cast: writing a ray's results inline, so the walks
  call no function per ray (a call would box its float arguments)."
  (:refer-clojure :exclude [cast methods]))

(defmacro hit!
  "Writes a hit into slot `i` of RayBuffer `b`: length `l`, point (hx, hy),
  cell (cx, cy), tile `t`, side `s`, `n` steps. `b` and `i` must be locals
  (symbols), so that nothing is rebound: fresh locals here would give the
  optimiser new variables to share with the walk's floats."
  [b i l hx hy cx cy t s n]
  (assert (and (symbol? b) (symbol? i)) "hit!: b and i must be symbols")
  (let [b (with-meta b {:tag 'raycaster.cast/RayBuffer})]
    `(do
       (aset (.-len ~b) ~i ~l) (aset (.-hit-x ~b) ~i ~hx) (aset (.-hit-y ~b) ~i ~hy)
       (aset (.-cell-x ~b) ~i ~cx) (aset (.-cell-y ~b) ~i ~cy) (aset (.-tile ~b) ~i ~t)
       (aset (.-side ~b) ~i ~s) (aset (.-steps ~b) ~i ~n)
       nil)))

(defmacro miss!
  "Writes a miss into slot `i` of RayBuffer `b`: length `l` and point
  (hx, hy) where the ray left the map or reached the maximum distance."
  [b i l hx hy n]
  `(hit! ~b ~i ~l ~hx ~hy -1 -1 -1 2 ~n))

(defmacro limit-miss!
  "Writes a miss at exactly the maximum distance `m` along unit (dx, dy)."
  [b i ox oy dx dy m n]
  `(miss! ~b ~i ~m (+ ~ox (* ~dx ~m)) (+ ~oy (* ~dy ~m)) ~n))
