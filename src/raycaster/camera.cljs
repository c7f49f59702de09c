(ns raycaster.camera
  "The camera and its projections: which ray each screen column casts, and
  how a ray's length becomes the distance the renderer divides by.

  A camera is `{:pos [x y] :angle a :fov f}`, position in map units, view
  angle and horizontal field of view in degrees (angle 0 looks along +x, 90
  along +y). Column c of n has the screen coordinate u = (2c + 1)/n - 1 in
  (-1, 1), its centre, and a ray at angle offset `off` from the view:

  - `:fan`     off = u * fov/2 (the seed's equal angles), distance = length * cos off
  - `:plane`   tan off = u * tan(fov/2) (equal steps on a camera plane),
               distance = length * cos off, the perpendicular distance
  - `:fisheye` the fan's angles, distance = length (no correction)"
  (:require [raycaster.cast :as cast]))

(defn deg->rad
  "Degrees to radians."
  [d]
  (* d (/ js/Math.PI 180)))

(def projection-registry
  "The projections, in the order the UI, the CLI and the benchmark list
  them: `:id`, `:label`, `:doc`, `:offset` (fn [u half] the angle offset
  in radians of screen coordinate u in (-1, 1) for half the field of view
  `half`, radians), `:correct?` (whether a ray's length is corrected to the
  distance drawn: times cos offset), `:code` (`aim!`'s loop variant) and
  `:edge-correction` (fn [fov-deg] the smallest length-to-distance factor
  over the view, at its edges: what a fog distance needs)."
  [{:id :fan :label "fan" :doc "equal angles (the seed's), distance = length cos offset"
    :offset (fn [u half] (* u half)) :correct? true :code 0
    :edge-correction (fn [fov] (js/Math.cos (deg->rad (/ fov 2))))}
   {:id :plane :label "plane" :doc "equal steps on a camera plane, distance = perpendicular distance"
    :offset (fn [u half] (js/Math.atan (* u (js/Math.tan half)))) :correct? true :code 1
    :edge-correction (fn [fov] (js/Math.cos (deg->rad (/ fov 2))))}
   {:id :fisheye :label "fisheye" :doc "the fan's angles, distance = length (no correction)"
    :offset (fn [u half] (* u half)) :correct? false :code 2
    :edge-correction (constantly 1)}])

(def projections
  "The projections' ids, in registry order."
  (mapv :id projection-registry))

(defn projection
  "The registry entry of projection `id`; throws a one-line error naming
  the known ones when there is none."
  [id]
  (or (first (filter #(= id (:id %)) projection-registry))
      (throw (ex-info (str "unknown projection " (pr-str id) "; expected one of "
                           (apply str (interpose ", " (map :label projection-registry))))
                      {:option :projection}))))

(defn column-offset
  "The angle offset, in radians, of column `c` of `n` from the view direction
  under projection `proj` (an id of `projections`), for a field of view of
  `fov` degrees."
  [proj fov c n]
  (let [u (- (/ (+ (* 2 c) 1) n) 1)
        half (deg->rad (/ fov 2))]
    ((:offset (projection proj)) u half)))

(defn aim!
  "Writes, for every ray of RayBuffer `b`, its unit direction and the factor
  that turns length into distance, for `camera` under projection `proj`. Mutates
  `b` in place and returns it. The directions are those of `column-offset`;
  the plane's are built from the camera plane itself, without trigonometry
  per column."
  [^cast/RayBuffer b {:keys [angle fov]} proj]
  (let [code (:code (projection proj))
        n (.-n b)
        a (deg->rad angle)
        half (deg->rad (/ fov 2))
        tan-half (js/Math.tan half)
        fx (js/Math.cos a) fy (js/Math.sin a)
        dir-x (.-dir-x b) dir-y (.-dir-y b) corr (.-corr b)]
    (loop [c 0]
      (when (< c n)
        (let [u (- (/ (+ (* 2 c) 1) n) 1)]
          ;; deliberate mutation: the buffer is reused frame after frame
          (if (== code 1)
            ;; the point u * tan(fov/2) along the plane's right vector (-fy, fx)
            ;; (y grows down), normalised; its cosine to the view is the same 1/r
            (let [k (* u tan-half)
                  r (/ 1 (js/Math.sqrt (+ 1 (* k k))))]
              (aset dir-x c (* r (- fx (* k fy))))
              (aset dir-y c (* r (+ fy (* k fx))))
              (aset corr c r))
            (let [off (* u half)]
              (aset dir-x c (js/Math.cos (+ a off)))
              (aset dir-y c (js/Math.sin (+ a off)))
              (aset corr c (if (== code 2) 1 (js/Math.cos off)))))
          (recur (inc c)))))
    b))

(defn cast-view!
  "Casts every ray of RayBuffer `b` from `camera` on `grid` with the casting
  `opts` of `raycaster.cast/cast-ray` (already checked), after aiming it with
  `projection`, and fills in each ray's distance. Returns `b`."
  [b grid {[x y] :pos :as camera} projection {:keys [method step max-distance]}]
  (aim! b camera projection)
  (cast/cast-all! b grid x y method step max-distance))

(defn cast-view
  "Casts `n` rays for `camera` on `grid` and returns them as a vector of maps
  (see `raycaster.cast/read-ray`), columns left to right. Options: the
  casting options of `raycaster.cast/cast-ray` plus `:projection` (default
  `:fan`)."
  [grid camera n opts]
  (let [opts (cast/check-options opts)
        b (cast/ray-buffer n)]
    (cast-view! b grid camera (:projection opts :fan) opts)
    (mapv #(cast/read-ray b %) (range n))))
