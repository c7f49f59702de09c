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

(def projections
  "The projections, in the order the UI and the benchmark list them."
  [:fan :plane :fisheye])

(defn deg->rad
  "Degrees to radians."
  [d]
  (* d (/ js/Math.PI 180)))

(defn column-offset
  "The angle offset, in radians, of column `c` of `n` from the view direction
  under `projection`, for a field of view of `fov` degrees."
  [projection fov c n]
  (let [u (- (/ (+ (* 2 c) 1) n) 1)
        half (deg->rad (/ fov 2))]
    (case projection
      (:fan :fisheye) (* u half)
      :plane (js/Math.atan (* u (js/Math.tan half))))))

(defn aim!
  "Writes, for every ray of RayBuffer `b`, its unit direction and the factor
  that turns length into distance, for `camera` under `projection`. Mutates
  `b` in place and returns it. The directions are those of `column-offset`;
  the plane's are built from the camera plane itself, without trigonometry
  per column."
  [^cast/RayBuffer b {:keys [angle fov]} projection]
  (let [code (case projection
               :fan 0 :plane 1 :fisheye 2
               (throw (ex-info (str "unknown projection " (pr-str projection)
                                    "; expected one of fan, plane, fisheye")
                               {:option :projection})))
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
