(ns raycaster.render.topdown-test
  "The explain mode's top-down view: its layout, segment clipping, and the
  pixels it draws."
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels]
            [raycaster.test-util :as u :refer [delta=]]
            [raycaster.render.topdown :as topdown]))

(deftest layout-fits-small-maps-and-scrolls-big-ones
  (let [l (topdown/layout 200 100 u/box [2.5 2.5])]
    (is (= 20 (:scale l)) "5x5 in 200x100: 20 px cells")
    (is (delta= -50 (:ox l)) "centred across")
    (is (delta= 0 (:oy l))))
  (let [long (u/grid (apply str (repeat 100 ".")))
        l (topdown/layout 140 140 long [50 0.5])]
    (is (= topdown/min-cell (:scale l)) "never smaller than min-cell")
    (is (delta= (- (* 50 topdown/min-cell) 70) (:ox l)) "the focus in the middle")
    (testing "edge case: a focus at the map's end stops the scroll at the edge"
      (is (delta= (- (* 100 topdown/min-cell) 140) (:ox (topdown/layout 140 140 long [100 0.5]))))
      (is (delta= 0 (:ox (topdown/layout 140 140 long [-5 0.5])))))))

(deftest zoom-enlarges-cells-and-keeps-the-focus-central
  (let [l (topdown/layout 200 200 u/box [1.5 3.5] 4)]
    (is (= 160 (:scale l)) "5x5 fits at 40 px; zoomed 4 times")
    (is (delta= (- (* 1.5 160) 100) (:ox l)))
    (is (delta= (- (* 3.5 160) 100) (:oy l))))
  (testing "edge case: a zoom below 1 is 1"
    (is (= 40 (:scale (topdown/layout 200 200 u/box [2.5 2.5] 0.2))))))

(deftest clip-segment-keeps-the-visible-part
  (is (= [10 10 20 20] (topdown/clip-segment 10 10 20 20 100 100)) "inside: unchanged")
  (is (nil? (topdown/clip-segment -50 -50 -20 -20 100 100)) "outside")
  (let [[x0 y0 x1 y1] (topdown/clip-segment -100 50 1e300 50 100 100)]
    (is (delta= -1 x0))
    (is (delta= 101 x1))
    (is (= 50 y0 y1)))
  (testing "edge case: a vertical segment on the box's edge line"
    (is (= [0 -1 0 101] (topdown/clip-segment 0 -10 0 200 100 100)))))

(defn- pixel [^js fb x y]
  (pixels/channels (aget (.-pixels fb) (+ (* y (.-width fb)) x))))

(deftest draw-shows-walls-grid-and-scene
  (let [fb (pixels/framebuffer 100 100)
        l (topdown/layout 100 100 u/box [2.5 2.5])
        scene {:rects [{:x 1 :y 1 :w 1 :h 1 :rgb [255 0 0] :alpha 1}]
               :lines [{:from [1.5 3.5] :to [3.5 3.5] :rgb [0 255 0]}]
               :points [{:at [3 2] :rgb [0 0 255] :size 3}]}]
    (topdown/draw! fb l u/box scene)
    (is (= 20 (:scale l)))
    (is (= (pixels/channels (palette/wall-colour (.charCodeAt "3" 0))) (pixel fb 50 10)) "north wall, tile 3")
    (is (= [24 24 30 255] (pixel fb 50 50)) "an empty cell's floor")
    (is (= [52 54 64 255] (pixel fb 40 50)) "a grid line at x = 2")
    (is (= [255 0 0 255] (pixel fb 30 30)) "the opaque rect over cell (1, 1)")
    (is (= [0 255 0 255] (pixel fb 50 70)) "the line along y = 3.5")
    (is (= [0 0 255 255] (pixel fb 61 41)) "the point at (3, 2)")))

(deftest the-top-down-view-draws-leaves-and-things
  ;; 20 px cells: a `-` door in cell (2, 1), leaf y = 1.5 from x = 2 to
  ;; x = 3 - f; a barrel in cell (1, 2)
  (let [g (u/grid "#####" "#.-.#" "#b..#" "#####")
        l (topdown/layout 100 80 g [2.5 2])
        draw (fn [f] (topdown/draw! (pixels/framebuffer 100 80) l (door/with-open-fractions g (constantly f)) {}))
        at (fn [^pixels/Framebuffer fb mx my]
             (aget (.-pixels fb) (+ (* (js/Math.floor (- (* my (:scale l)) (:oy l))) 100)
                                    (js/Math.floor (- (* mx (:scale l)) (:ox l))))))
        door-c (palette/wall-colour grid/door-y-code)]
    (is (= 20 (:scale l)))
    (testing "closed: the leaf across the cell, the cell itself floor"
      (let [fb (draw 0)]
        (is (= door-c (at fb 2.1 1.5)))
        (is (= door-c (at fb 2.9 1.5)))
        (is (not= door-c (at fb 2.5 1.2)) "off the leaf: not the wall colour")))
    (testing "half open: the leaf's west half only"
      (let [fb (draw 0.5)]
        (is (= door-c (at fb 2.2 1.5)))
        (is (not= door-c (at fb 2.8 1.5)))))
    (testing "the barrel: a dot in its colour"
      (let [[r gg b] (minimap/thing-rgb 98)]
        (is (= (pixels/rgb r gg b) (at (draw 0) 1.5 2.5)))))))
