(ns raycaster.render.minimap-test
  "The minimap: its walls, rays and player marker, and which map cell a
  pixel of it shows."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer-macros [deftest is testing]]
            [raycaster.cast :as cast]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.render.frames :as f :refer [room open-field no-fog frame pixel column opaque wall-rows ceiling? floor? code wall-colour tile-3]]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels]))

(deftest minimap-draws-walls-and-player
  (let [w 256, h 128, pos [1.5 2.5]
        [fb ^cast/RayBuffer rays] (frame room {:pos pos :angle 0 :fov 66} 33 w h)
        _ (minimap/draw-minimap! fb room rays pos)
        {:keys [x y scale] :as layout} (minimap/minimap-layout w h room)
        px (js/Math.round (+ x (* 1.5 scale)))
        py (js/Math.round (+ y (* 2.5 scale)))
        marker [255 80 80 255]]
    (is (= 8 scale) (str layout))
    (testing "the player marker, a small red square at the player's cell"
      (is (= marker (pixel fb px py)))
      (is (= marker (pixel fb (- px 2) (- py 2))))
      (is (not= marker (pixel fb (+ px 3) py)))
      (is (= 16 (count (for [xx (range w) yy (range (quot h 2)) :when (= marker (pixel fb xx yy))] 1)))))
    (testing "wall cells in their tile colours, empty cells dark"
      (is (= (opaque (palette/tile-rgb (code "#"))) (pixel fb (+ x 2) (+ y 2))))
      (is (= tile-3 (pixel fb (+ x (* 5 scale) 3) (+ y (* 2 scale) 3))))
      (is (= [20 20 26 255] (pixel fb (+ x (* 3 scale) 1) (+ y (* 1 scale) 1)))))
    (testing "rays are drawn from the player"
      (is (= [250 230 120 255] (pixel fb (+ px 6) py)) "the centre ray, along +x"))))

(deftest minimap-view-maps-pixels-to-cells
  (let [v (minimap/minimap-view 256 128 room [1.5 2.5])
        {:keys [x y scale]} v]
    (is (= [0 0] [(:ox v) (:oy v)]) "a small map does not scroll")
    (is (= [1 2] (minimap/view-cell v (+ x (* 1.5 scale)) (+ y (* 2.5 scale)))))
    (is (= [0 0] (minimap/view-cell v x y)))
    (is (nil? (minimap/view-cell v (dec x) y)) "edge case: just outside the box")
    (is (nil? (minimap/view-cell v (+ x (:w v)) y))))
  (testing "a map bigger than the box scrolls with the player, and cells follow"
    (let [big (grid/parse (apply str (interpose "\n" (repeat 40 (apply str (repeat 200 ".")))) ) "big")
          v (minimap/minimap-view 256 128 big [150.5 30.5])
          {:keys [x y scale ox oy]} v]
      (is (pos? ox))
      (is (= [150 30] (minimap/view-cell v (- (+ x (* 150.5 scale)) ox) (- (+ y (* 30.5 scale)) oy)))))))

(deftest minimap-on-a-map-that-scrolls-stays-in-its-box
  ;; a 400x400 map of vertical stripes (walls on even columns) with the
  ;; player in the middle at a position that makes the scroll a fraction
  ;; (scale 1: 200.5 - w/2); before the fix its walls were drawn across the
  ;; whole view, shifted by half a row
  (let [w 1024 h 512
        row (apply str (for [x (range 400)] (if (and (even? x) (not= x 200)) "#" ".")))
        big (grid/parse (apply str (interpose "\n" (repeat 400 row))) "stripes")
        pos [200.5 200.5]
        fb (pixels/framebuffer w h)
        sentinel (pixels/rgb 1 2 3)
        _ (.fill (.-pixels fb) sentinel)
        rays (cast/ray-buffer 0)
        v (minimap/minimap-view w h big pos)
        {:keys [x y] bw :w bh :h} v]
    (is (not (js/Number.isInteger (- (* 200.5 (:scale v)) (/ bw 2)))) "the raw scroll is a fraction")
    (is (and (js/Number.isInteger (:ox v)) (js/Number.isInteger (:oy v))) "the view scrolls by whole pixels")
    (minimap/draw-minimap! fb big rays pos)
    (let [px (.-pixels fb)
          outside (count (for [yy (range h) xx (range w)
                               :when (and (not (and (<= x xx) (< xx (+ x bw)) (<= y yy) (< yy (+ y bh))))
                                          (not= sentinel (aget px (+ (* yy w) xx))))]
                           1))
          wall (opaque (palette/tile-rgb (code "#")))
          walls-inside (count (for [yy (range y (+ y bh)) xx (range x (+ x bw))
                                    :when (= wall (pixel fb xx yy))]
                                1))]
      (is (= 0 outside) "no minimap pixel outside its box")
      (is (< (* 0.3 bw bh) walls-inside) "the box shows the stripes' wall colour"))))

(deftest the-edit-walls-zoom-gives-finger-sized-cells-around-the-player
  ;; a phone's canvas at ratio 3 (390x195 CSS px), 28 CSS px a cell: 84
  (let [big (grid/parse (apply str (interpose "\n" (repeat 64 (apply str (repeat 64 ".")))) ) "big")
        w 1170 h 585
        plain (minimap/minimap-view w h big [40.5 20.5])
        v (minimap/minimap-view w h big [40.5 20.5] 84)
        {:keys [x y scale ox oy]} v]
    (testing "edge case: without the zoom a 64-cell map fits its box at a few pixels a cell"
      (is (< (:scale plain) 10)))
    (is (= 84 scale))
    (is (<= (:w v) (* 0.5 w)) "the box keeps to the left half")
    (is (<= (:h v) (* 0.75 h)))
    (is (>= (:w v) (* 5 scale)) "several cells across")
    (testing "the player's cell is in the box, and pixels map to the cells drawn there"
      (is (= [40 20] (minimap/view-cell v (- (+ x (* 40.5 scale)) ox) (- (+ y (* 20.5 scale)) oy))))
      (is (= [41 20] (minimap/view-cell v (- (+ x (* 41.5 scale)) ox) (- (+ y (* 20.5 scale)) oy)))))
    (testing "the drawing follows the same view: the player's marker is where the view puts it"
      (let [fb (pixels/framebuffer w h)
            rays (cast/ray-buffer 1)]
        (minimap/draw-minimap! fb big rays [40.5 20.5] 128 84)
        (is (= (pixels/rgb 255 80 80)
               (aget (.-pixels fb) (+ (* w (js/Math.round (- (+ y (* 20.5 scale)) oy)))
                                      (js/Math.round (- (+ x (* 40.5 scale)) ox))))))))))


(deftest drawn-rects-hold-every-pixel-the-minimap-changes
  ;; the page's workers draw the view; the main thread puts only these
  ;; rectangles of its own minimap: nothing outside them may differ
  (each [[g pos] [[room [1.5 2.5]] [open-field [0.05 0.05]] [open-field [4.97 2.9]]]]
    (let [w 97 h 61
          [fb ^cast/RayBuffer rays] (frame g {:pos pos :angle 30 :fov 66} 17 w h)
          before (vec (.-pixels fb))
          _ (minimap/draw-minimap! fb g rays pos)
          rects (minimap/drawn-rects w h g pos)
          inside? (fn [xx yy] (some (fn [[x y rw rh]] (and (<= x xx) (< xx (+ x rw)) (<= y yy) (< yy (+ y rh))))
                                    rects))
          changed (for [i (range (* w h)) :when (not= (before i) (aget (.-pixels fb) i))]
                    [(mod i w) (quot i w)])]
      (testing (str (:name g) " at " pos)
        (is (seq changed))
        (is (every? (fn [[xx yy]] (inside? xx yy)) changed)
            (str "changed outside " rects ": " (first (remove (fn [[xx yy]] (inside? xx yy)) changed))))
        (is (every? (fn [[_ _ rw rh]] (and (pos? rw) (pos? rh))) rects))))))

(deftest minimap-draws-doors-at-their-open-fraction-and-things-as-dots
  ;; scale 8: a `|` door in cell (2, 1), its leaf the pixel column x + 2.5 * 8
  ;; from the cell's top; a lamp (not blocking) in cell (3, 2)
  (let [g (grid/parse "#######\n#.|...#\n#..l..#\n#######" "doors")
        w 224 h 96
        draw (fn [f]
               (let [fb (pixels/framebuffer w h)
                     g (door/with-open-fractions g (constantly f))]
                 (minimap/draw-minimap! fb g (cast/ray-buffer 0) [5.5 2.5])
                 fb))
        {:keys [x y scale] :as l} (minimap/minimap-layout w h g)
        door-c (opaque (palette/tile-rgb grid/door-x-code))
        floor-c [20 20 26 255]
        lx (+ x (* 2.5 scale))
        leaf-rows (fn [fb] (count (for [yy (range (+ y scale) (+ y (* 2 scale)))
                                        :when (= door-c (pixel fb lx yy))] yy)))]
    (is (= 8 scale) (str l))
    (testing "closed: the leaf spans the cell; the rest of the door cell is floor, not wall"
      (let [fb (draw 0)]
        (is (= 8 (leaf-rows fb)))
        (is (= floor-c (pixel fb (+ x (* 2 scale) 1) (+ y scale 1))))
        (is (= floor-c (pixel fb (+ x (* 3 scale) -1) (+ y scale 4))))))
    (testing "half open: the leaf covers the cell's north half only"
      (let [fb (draw 0.5)]
        (is (<= 4 (leaf-rows fb) 5))
        (is (= door-c (pixel fb lx (+ y scale 1))))
        (is (= floor-c (pixel fb lx (+ y scale 7))))))
    (testing "open: no leaf"
      (is (zero? (leaf-rows (draw 1)))))
    (testing "the thing: a dot in its colour at its cell's centre"
      (let [fb (draw 0)
            c (opaque (minimap/thing-rgb (code "l")))]
        (is (= c (pixel fb (+ x (* 3.5 scale)) (+ y (* 2.5 scale)))))
        (is (= floor-c (pixel fb (+ x (* 3 scale) 1) (+ y (* 2 scale) 1))) "a dot, not the cell")))))
