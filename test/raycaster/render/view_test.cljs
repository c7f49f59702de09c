(ns raycaster.render.view-test
  "Frames of the 3D view drawn into a framebuffer, checked pixel by pixel:
  wall slice height and colour, ceiling and floor, side shading, fog,
  misses, rays shared by neighbouring columns, textured walls and floor.
  Runs under Node and in the browser."
  (:require [cljs.test :refer-macros [deftest is testing]]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.render.frames :as f :refer [room open-field no-fog frame pixel column opaque wall-rows ceiling? floor? code wall-colour tile-3]]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.rows :as rr]
            [raycaster.render.view :as view]
            [raycaster.test-util :as tu :refer [each]]
            [raycaster.render.texture :as tex]))

(deftest centre-column-wall-slice
  (each [method [:dda :subcell :march]]
    (testing (str method)
      (let [h 120, n 33, centre 16                 ; odd n: ray 16 looks straight ahead
            [fb ^cast/RayBuffer rays] (frame room {:pos [1.5 2.5] :angle 0 :fov 66} n n h {:method method})
            d (aget (.-dist rays) centre)
            rows (wall-rows fb centre tile-3)]
        (is (< (js/Math.abs (- d 3.5)) 0.02) "the centre ray meets the wall 3.5 units ahead")
        (is (= (code "3") (aget (.-tile rays) centre)))
        (is (= 0 (aget (.-side rays) centre)) "an x side")
        (testing "slice height is H / d, contiguous, centred on the horizon"
          (is (<= (js/Math.abs (- (count rows) (/ h 3.5))) 2) (str "rows " (count rows)))
          (is (= (range (first rows) (inc (peek rows))) rows))
          (is (<= (js/Math.abs (- (+ (first rows) (peek rows) 1) h)) 2)))
        (testing "ceiling above the slice, floor below it"
          (is (every? ceiling? (map #(pixel fb centre %) (range 0 (first rows)))))
          (is (every? floor? (map #(pixel fb centre %) (range (inc (peek rows)) h))))
          (is (= (opaque (second (:ceiling view/default-style))) (pixel fb centre 0))
              "the top row has the ceiling's edge colour"))))))

(deftest closer-walls-are-taller
  (let [h 120
        [fb ^cast/RayBuffer rays] (frame room {:pos [2.5 2.5] :angle 0 :fov 66} 33 33 h)
        rows (wall-rows fb 16 tile-3)]
    (is (= 2.5 (aget (.-dist rays) 16)))
    (is (= 48 (count rows)) "120 / 2.5 rows")
    (is (= [36 83] [(first rows) (peek rows)]))))

(deftest y-sides-are-darker
  (let [h 120
        [fbx] (frame room {:pos [1.5 2.5] :angle 0 :fov 66} 33 33 h)
        [fby ^cast/RayBuffer raysy] (frame room {:pos [1.5 2.5] :angle 90 :fov 66} 33 33 h)
        [xr xg xb] (pixel fbx 16 60)
        [yr yg yb ya :as y-px] (pixel fby 16 60)]
    (is (= (code "3") (aget (.-tile raysy) 16)))
    (is (= 1 (aget (.-side raysy) 16)) "the +y view meets a y side")
    (is (= tile-3 (pixel fbx 16 60)) "x side: the tile colour itself")
    (is (and (< yr xr) (< yg xg) (< yb xb) (= 255 ya)) (str "y side " y-px " vs x side " [xr xg xb]))
    (is (every? #(<= (js/Math.abs (- (* 0.7 (first %)) (second %))) 1)
                [[xr yr] [xg yg] [xb yb]])
        "y sides are shaded to 70%")
    (is (= 80 (count (wall-rows fby 16 [yr yg yb 255]))) "120 / 1.5 rows")))

(deftest fog-blends-towards-the-fog-colour
  (let [[fb] (frame room {:pos [1.5 2.5] :angle 0 :fov 66} 33 33 120 {:style {}})
        [r g b] (pixel fb 16 60)
        [fr fg fbl] (:fog view/default-style)
        [tr tg tb] tile-3]
    (testing "with the default fog the wall colour lies between the tile and fog colours"
      (is (not= tile-3 (pixel fb 16 60)))
      (is (every? (fn [[c t f]] (<= (min t f) c (max t f))) [[r tr fr] [g tg fg] [b tb fbl]])))))

(deftest miss-columns-have-no-wall
  (let [h 64, w 40
        [fb ^cast/RayBuffer rays] (frame open-field {:pos [2.5 1.5] :angle 30 :fov 90} 40 w h)]
    (is (every? #(= -1 (aget (.-tile rays) %)) (range 40)) "every ray leaves the open map")
    (each [x [0 13 20 39]]
      (let [col (column fb x)]
        (is (every? ceiling? (subvec col 0 (/ h 2))) (str "column " x " ceiling"))
        (is (every? floor? (subvec col (/ h 2))) (str "column " x " floor"))))))

(deftest fewer-rays-than-columns
  (let [n 8, w 64, h 80
        [fb ^cast/RayBuffer rays] (frame room {:pos [1.5 1.5] :angle 20 :fov 90} n w h)
        groups (partition (/ w n) (map #(column fb %) (range w)))]
    (testing "column x shows ray floor(x * rays / width)"
      (is (every? #(apply = %) groups) "the 8 columns of each ray are identical"))
    (testing "neighbouring rays differ here, so the check above is not vacuous"
      (is (< 1 (count (distinct (map first groups))))))
    (testing "each group's wall height follows its own ray's distance"
      (each [r (range n)]
        (let [d (aget (.-dist rays) r)
              x (* r (/ w n))
              walls (count (wall-rows fb x (wall-colour (aget (.-tile rays) r) (aget (.-side rays) r))))]
          (is (<= 0 (aget (.-tile rays) r)) (str "ray " r " hits a wall"))
          (is (<= (js/Math.abs (- walls (min h (/ h d)))) 2)
              (str "ray " r " distance " d ": " walls " wall rows")))))))

;; --- textures ------------------------------------------------------------------

(def ^:private textured {:fog-distance nil :textured-walls? true :textured-floor? true})

(defn- textured-frame
  "Like `frame`, textured walls and floor, no fog, the camera's position as
  the floor's origin."
  [g cam n w h projection]
  (frame g cam n w h {:projection projection
                      :style (assoc textured :origin (:pos cam))}))

(deftest v-clipping-at-columns-taller-than-the-screen
  (testing "a wall at d = 1/4 is 4 screens tall: the screen shows its middle half"
    (let [h 80
          [top bottom v0 vstep] (rr/wall-span h 0.25)
          rows (rr/column-texels h 0.25)]
      (is (= [0 80 24.1 0.2] [top bottom v0 vstep]) "the top edge is 120 px above the screen: (0.5 + 120) x 0.2")
      (is (= 80 (count rows)))
      (is (= 24 (first rows)) "row 0's centre is 120.5 px below the top edge: 24.1 texels")
      (is (= 39 (peek rows)) "the last row mirrors the first: 64 - 24.1")
      (is (= [31 32] [(nth rows 39) (nth rows 40)]) "the centre reaches texel 32")
      (is (apply <= rows) "v only grows down the column")))
  (testing "an unclipped column starts at texel 0 and ends at 63"
    (let [rows (rr/column-texels 80 2)]
      (is (= 40 (count rows)))
      (is (= [0 63] [(first rows) (peek rows)]))
      (is (every? #{1 2} (map - (rest rows) rows))
          "40 rows over 64 texels step 1.6 texels a row: by 1 or 2, never back, never 3")))
  (testing "the rendered column shows exactly those texels"
    (let [h 80, n 33, c 16
          ;; 0.25 from the wall 3 at x = 5, looking +x: the centre column is 4 screens tall
          cam {:pos [4.75 2.5] :angle 0 :fov 66}
          [fb rays] (textured-frame room cam n n h :plane)
          d (aget (.-dist rays) c)
          u (js/Math.floor (* 64 (- (aget (.-hit-y rays) c) 2)))
          want (mapv #(tex/wall-texel @view/textures (.charCodeAt "3" 0) u % false)
                     (rr/column-texels h d))]
      (is (= 0.25 d))
      (is (= want (mapv #(aget (.-pixels fb) (+ (* % n) c)) (range h)))))))

(deftest wall-columns-show-column-texels
  ;; tall columns (a quarter texel a row or less) are drawn a run of one
  ;; texel row at a time, fogged ones from texels fogged once per column;
  ;; every row must still show exactly the texel `column-texels` gives, at
  ;; distances whose texel rows fall on whole rows (d = 1, 2, 2.5 at h = 80)
  ;; and at others, tall and short columns, odd and even heights
  (let [n 33, c 16, fog 6
        [frb fgg] (view/fog-parts (assoc view/default-style :fog [40 42 52]))]
    (each [h [80 81 480 1080]
            d [0.25 0.3 0.5 0.75 1 1.25 1.6 2 2.5 3.2]
            fogged? [false true]]
      ;; y = 2 + 10.5 / 64: the centre ray meets texel column 10, whose
      ;; texels differ row to row (column 32, the middle, is mortar)
      (let [cam {:pos [(- 5 d) (+ 2 (/ 10.5 64))] :angle 0 :fov 66}
            [fb rays] (frame room cam n n h {:projection :plane
                                             :style (assoc textured :origin (:pos cam) :fog [40 42 52]
                                                           :fog-distance (when fogged? fog))})
            dist (aget (.-dist rays) c)
            [top] (rr/wall-span h dist)
            u (js/Math.floor (* 64 (- (aget (.-hit-y rays) c) 2)))
            a (if fogged? (view/fog-alpha dist (/ 1 fog)) 0)
            want (mapv (fn [v]
                         (let [p (tex/wall-texel @view/textures (.charCodeAt "3" 0) u v false)]
                           (if (> a 0) (unsigned-bit-shift-right (view/blend p a (* a frb) (* a fgg)) 0) p)))
                       (rr/column-texels h dist))]
        (is (= 10 u))
        (is (< 10 (count (dedupe want))) "rows of differing colours")
        (is (= want (mapv #(aget (.-pixels fb) (+ (* % n) c)) (range top (+ top (count want)))))
            (str "h " h ", d " dist (when fogged? ", fogged")))))))

(deftest floor-distance-per-row
  (testing "row y of a view h tall sees the floor at h / (2y + 1 - h)"
    (each [[h y d] [[80 40 80] [80 79 (/ 80 79)] [80 60 (/ 80 41)] [81 40 js/Infinity] [81 41 (/ 81 2)]]]
      (is (= d (rr/row-distance h y)) (str "h " h " row " y))))
  (testing "the floor pixel at (x, y) is the floor texel under origin + D dir / corr"
    ;; (the plane's rows are stepped in fixed point, a few hundredths of a
    ;; texel off at most: near a texel's edge either neighbour may show)
    (each [projection [:fan :plane :fisheye]
            [w h] [[64 48] [301 97]]]
      (let [cam {:pos [2.25 1.75] :angle 40 :fov 70}
            [fb rays] (textured-frame room cam w w h projection)
            ^js ts @view/textures
            texels (fn [c] (let [t (* 64 c) f (js/Math.floor t)]
                             (set (map #(bit-and % 63)
                                       (cond (< (- t f) 0.05) [f (dec f)]
                                             (> (- t f) 0.95) [f (inc f)]
                                             :else [f])))))
            checked (atom 0)]
        (each [x (distinct [0 7 31 50 (dec w) (quot w 3)]) y (distinct [(dec h) (- h 4) (- h 8) (quot (* 2 h) 3)])
                :let [r x
                      dd (rr/row-distance h y)
                      k (/ dd (aget (.-corr rays) r))
                      fx (+ 2.25 (* k (aget (.-dir-x rays) r)))
                      fy (+ 1.75 (* k (aget (.-dir-y rays) r)))
                      covered (<= (aget (.-top fb) x) (- h 1 y))]
                :when (not covered)]
          (swap! checked inc)
          (is (contains? (set (for [tx (texels fx) ty (texels fy)] (aget (.-floor ts) (+ (* 64 ty) tx))))
                         (aget (.-pixels fb) (+ (* y w) x)))
              (str projection " " w "x" h " floor at column " x " row " y))
          (is (contains? (set (for [tx (texels fx) ty (texels fy)] (aget (.-ceiling ts) (+ (* 64 ty) tx))))
                         (aget (.-pixels fb) (+ (* (- h 1 y) w) x)))
              (str projection " ceiling mirrors it at row " (- h 1 y))))
        (is (< 8 @checked) (str projection ": " @checked " floor pixels checked")))))
  (testing "the plane's floor is stepped along a line; the fan's and fisheye's are not"
    (each [[projection linear] [[:plane 1] [:fan 0] [:fisheye 0]]]
      (let [[fb] (textured-frame room {:pos [2.25 1.75] :angle 40 :fov 70} 64 64 48 projection)]
        (is (= linear (aget (.-line fb) 0)) (str projection))))))

(deftest fogged-floor-rows-are-their-texels-blended-by-the-rows-weight
  ;; whether the floor pass blends a row pixel by pixel or reads textures
  ;; fogged once for a run of rows, a pixel is the unfogged one blended by
  ;; its row's weight; a framebuffer drawn again, in another fog colour or
  ;; with other textures, shows what a fresh one shows
  (let [w 97 h 61 fog 5
        cam {:pos [2.25 1.75] :angle 40 :fov 70}
        ^js ts @view/textures
        swapped (tex/->TextureSet (.-atlas ts) (.-ceiling ts) (.-floor ts)
                                  (.-signed-atlas ts) (.-signed-ceiling ts) (.-signed-floor ts))
        style (fn [colour textures]
                (assoc textured :origin (:pos cam) :fog colour :fog-distance fog :textures textures))
        ;; the pixels (a copy) of the view drawn in `st` into `fb` (nil: a fresh framebuffer)
        drawn (fn [projection st fb]
                (vec (.-pixels ^js (first (frame room cam w w h {:projection projection :style st :fb fb})))))]
    (each [projection [:fan :plane :fisheye]]
      (let [plain-fb (first (frame room cam w w h {:projection projection :style (assoc textured :origin (:pos cam))}))
            plain (.-pixels plain-fb)
            fb (pixels/framebuffer w h)
            a-colour [40 42 52] b-colour [200 30 90]
            first-frame (drawn projection (style a-colour ts) fb)
            [frb fgg] (view/fog-parts {:fog a-colour})
            checked (atom 0)]
        (testing (str projection ": a floor or ceiling pixel is its unfogged texel blended by its row's weight")
          (each [y (range (quot h 2)) x (range w)
                 :when (> (aget (.-top plain-fb) x) y)
                 :let [a (view/fog-alpha (rr/row-distance h (- h 1 y)) (/ 1 fog))]
                 :when (< 0 a 256)
                 i [(+ (* y w) x) (+ (* (- h 1 y) w) x)]]
            (swap! checked inc)
            (is (= (bit-or (view/blend (aget plain i) a (* a frb) (* a fgg)) 0) (bit-or (nth first-frame i) 0))
                (str projection " pixel " i)))
          (is (< 500 @checked) (str @checked " pixels checked")))
        (testing (str projection ": the same view again is the same picture")
          (is (= first-frame (drawn projection (style a-colour ts) fb))))
        (testing (str projection ": another fog colour or other textures, in the same framebuffer")
          (is (= (drawn projection (style b-colour ts) nil) (drawn projection (style b-colour ts) fb)))
          (is (= (drawn projection (style b-colour swapped) nil) (drawn projection (style b-colour swapped) fb)))
          (is (not= first-frame (drawn projection (style b-colour ts) nil))
              "the colours do change the picture"))))))

(deftest plane-floor-rows-are-straight
  ;; the floor stays still while turning exactly when each screen row sees a
  ;; straight line of floor at one depth along the view: then turning only
  ;; turns that line. Under `plane` the per-column floor directions lie on the
  ;; camera plane (depth 1, equal steps); the fan's do not.
  (let [w 96, h 40
        depth (fn [projection angle]
                (let [[fb] (textured-frame room {:pos [2.5 2.5] :angle angle :fov 80} w w h projection)
                      a (camera/deg->rad angle)
                      kxy (.-kxy fb)
                      kx #(aget kxy (* 2 %)) ky #(aget kxy (inc (* 2 %)))]
                  {:depths (mapv #(+ (* (kx %) (js/Math.cos a)) (* (ky %) (js/Math.sin a))) (range w))
                   :steps (mapv #(js/Math.hypot (- (kx (inc %)) (kx %)) (- (ky (inc %)) (ky %)))
                                (range (dec w)))}))]
    (each [angle [0 33 90 211]]
      (let [{:keys [depths steps]} (depth :plane angle)]
        (is (every? #(tu/delta= 1 % 1e-12) depths) (str "plane at " angle "°: every column at depth 1"))
        (is (every? #(tu/delta= (first steps) % 1e-12) steps) "equally spaced along the row")))
    (let [{:keys [depths steps]} (depth :fan 33)]
      (is (every? #(tu/delta= 1 % 1e-12) depths) "the fan's too are at depth 1 (its rays are corrected)")
      (is (not-every? #(tu/delta= (first steps) % 1e-6) steps)
          "but unequally spaced: equal angles, not equal steps (so the check above can fail)"))))

(deftest every-pixel-is-painted
  (each [style [no-fog {} textured (dissoc textured :fog-distance)
                 {:textured-walls? true :fog-distance nil} {:textured-floor? true :fog-distance nil}]
          projection [:fan :plane :fisheye]
          [w h] [[40 30] [41 31] [7 1]]]
    (let [[fb] (frame room {:pos [1.5 2.5] :angle 30 :fov 90} (min w 16) w h
                      {:projection projection :style (assoc style :origin [1.5 2.5])})]
      (is (.every (.-pixels fb) #(== 255 (unsigned-bit-shift-right % 24)))
          (str "opaque everywhere: " style " " projection " " w "x" h)))))

(deftest textured-walls-have-many-colours-and-keep-shading-and-fog
  (let [cam {:pos [1.5 2.5] :angle 0 :fov 66}
        [fb rays] (textured-frame room cam 64 64 64 :plane)
        wall-px (for [x (range 20 44) y (range 26 38)] (aget (.-pixels fb) (+ (* y 64) x)))]
    (is (= (.charCodeAt "3" 0) (aget (.-tile rays) 32)))
    (is (< 30 (count (set wall-px))) (str (count (set wall-px)) " colours on the wall")))
  (testing "a y side shows the dark copy; fog pulls textured pixels towards the fog colour"
    (let [cam {:pos [1.5 2.5] :angle 90 :fov 66}
          [fb rays] (textured-frame room cam 33 33 60 :plane)
          [fogged] (frame room cam 33 33 60 {:projection :plane
                                             :style (assoc textured :fog-distance 3 :origin [1.5 2.5])})
          d (aget (.-dist rays) 16)
          u (js/Math.floor (* 64 (tex/face-u 1 (aget (.-dir-x rays) 16) (aget (.-dir-y rays) 16)
                                             (aget (.-hit-x rays) 16) (aget (.-hit-y rays) 16)
                                             (aget (.-cell-x rays) 16) (aget (.-cell-y rays) 16))))
          v (nth (rr/column-texels 60 d) (- 30 (first (rr/wall-span 60 d))))
          p (aget (.-pixels fb) (+ (* 30 33) 16))
          q (aget (.-pixels fogged) (+ (* 30 33) 16))
          [fr fg fbl] (:fog view/default-style)]
      (is (= 1 (aget (.-side rays) 16)))
      (is (= (tex/wall-texel @view/textures (.charCodeAt "3" 0) u v true) p))
      (is (not= p q))
      (is (every? (fn [[c t f]] (<= (min t f) c (max t f)))
                  (map vector (pixels/channels q) (pixels/channels p) [fr fg fbl]))))))

(deftest flat-is-the-default-and-textures-change-the-picture
  (let [cam {:pos [1.5 2.5] :angle 20 :fov 66}
        [flat] (frame room cam 40 40 30)
        [tex] (textured-frame room cam 40 40 30 :fan)]
    (is (not= (vec (js/Array.from (.-pixels flat))) (vec (js/Array.from (.-pixels tex)))))
    (is (< (count (set (js/Array.from (.-pixels flat)))) (count (set (js/Array.from (.-pixels tex))))))))

