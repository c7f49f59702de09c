(ns raycaster.render.frame-test
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer-macros [deftest is testing]]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.render.frame :as frame]
            [raycaster.render.frames :refer [room]]
            [raycaster.render.pixels :as pixels]
            [raycaster.state :as state]))

(deftest split-covers-every-column-once
  (each [[w k] [[101 2] [101 3] [101 4] [7 4] [3 4] [1 4] [1920 4] [640 1] [10 0]]]
    (let [parts (frame/split w k)]
      (testing (str w " columns, " k " strips")
        (is (= (range w) (mapcat (fn [[x0 n]] (range x0 (+ x0 n))) parts)))
        (is (every? pos? (map second parts)))
        (is (<= (- (apply max (map second parts)) (apply min (map second parts))) 1))
        (is (= (min (max 1 k) w) (count parts)))))))

(defn- cast-frame
  "[rays columns] for a `w`-column view of `n` rays from the room's start
  under `projection`: the method's rays and, when they are not one per
  column, a RayBuffer aimed per column (the page's floor directions)."
  [n w projection]
  (let [cam {:pos [1.5 2.5] :angle 20 :fov 75}
        rays (cast/ray-buffer n)
        cols (cast/ray-buffer w)]
    (camera/cast-view! rays room cam projection (cast/check-options {:method :dda}))
    (camera/aim! cols cam projection)
    [rays (if (= n w) rays cols)]))

(defn- whole
  "The pixels (a vector) of the whole frame drawn at once."
  [w h rays style marks]
  (vec (.-pixels ^pixels/Framebuffer (frame/draw! (pixels/framebuffer w h) rays style marks))))

(defn- assembled
  "The pixels of the frame drawn strip by strip, each strip from the
  arrays of a `ray-message` as a worker gets them, then put side by side."
  [w h k rays cols style marks]
  (let [out (js/Uint32Array. (* w h))
        m (frame/ray-message rays (when-not (identical? rays cols) cols))
        sm (frame/style-message style)]
    (each [[x0 sw] (frame/split w k)]
      (let [[r c] (frame/message-rays m)
            fb (pixels/strip w x0 sw h)
            px (.-pixels ^pixels/Framebuffer (frame/draw! fb r (frame/message-style sm (or c r)) marks))]
        (dotimes [y h]
          (.set out (.subarray px (* y sw) (* (inc y) sw)) (+ (* y w) x0)))))
    (vec out)))

(defn- first-difference [a b w]
  (some (fn [i] (when (not= (a i) (b i)) [(mod i w) (quot i w)])) (range (count a))))

(deftest strips-equal-the-whole-frame
  ;; odd sizes that no strip count divides, every projection, every
  ;; switch; rays fewer than columns, and one per column
  ;; the cases built by `for`, walked by one `doseq`: a `doseq` over six
  ;; bindings copies its body twice per binding (its chunked and its plain
  ;; path), 2^6 copies of the assertion, 30 s of compiling
  (each [[w h n projection textures? floor fog?]
          (for [[w h] [[101 67] [64 33]]
                n [37 w]
                projection camera/projections
                textures? [true false]
                floor [:textured :flat]
                fog? [true false]]
            [w h n projection textures? floor fog?])]
    ;; a fog colour of its own: the workers must get it with the style
    (let [s (-> (state/initial-state) (assoc :fog? fog? :textures? textures? :floor floor)
                (state/set-fog-colour [200 10 90]))
          [rays cols] (cast-frame n w projection)
          style (assoc (state/view-style s [1.5 2.5]) :columns cols)
          marks {}
          ref (whole w h rays style marks)]
      (each [k [2 3 4]]
        (let [got (assembled w h k rays cols style marks)]
          (is (nil? (first-difference ref got w))
              (str w "x" h " " n " rays " (name projection) " textures " textures? " floor " (name floor)
                   " fog " fog? ", " k " strips: first different pixel "
                   (pr-str (first-difference ref got w)))))))))

(deftest strips-equal-the-whole-frame-at-power-of-two-widths
  ;; the textured walls pass draws bands of fewer rows when the rows' stride
  ;; is a multiple of 2048 bytes (raycaster.render.view/band-rows: 8 rows at
  ;; 1024 columns, 16 at 512); the strips, of other widths, draw bands of 32:
  ;; the band is a matter of speed, never of the picture
  (each [[w h] [[1024 40] [512 37]]
         projection [:plane :fan]]
    (let [s (-> (state/initial-state) (assoc :fog? true :textures? true :floor :textured))
          [rays cols] (cast-frame w w projection)
          style (assoc (state/view-style s [1.5 2.5]) :columns cols)
          ref (whole w h rays style {})
          got (assembled w h 3 rays cols style {})]
      (is (nil? (first-difference ref got w))
          (str w "x" h " " (name projection) ": first different pixel " (pr-str (first-difference ref got w)))))))

(deftest strips-equal-the-whole-frame-with-overlays
  (let [w 101 h 41 n 37
        [rays cols] (cast-frame n w :plane)
        s (state/initial-state)
        style (assoc (state/view-style s [1.5 2.5]) :columns cols)
        wrong (js/Uint8Array. n)]
    (each [i [0 5 6 18 36]] (aset wrong i 1))
    (each [marks [{:wrong wrong} {:mark 0} {:mark 18} {:mark 36} {:wrong wrong :mark 17}]
            k [2 3 4]]
      (testing (str (pr-str (update marks :wrong some?)) ", " k " strips")
        (let [ref (whole w h rays style marks)]
          (is (nil? (first-difference ref (assembled w h k rays cols style marks) w))))))))
