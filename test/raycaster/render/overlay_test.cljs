(ns raycaster.render.overlay-test
  "The marks drawn over the 3D view: tinted columns, the chosen column."
  (:require [cljs.test :refer-macros [deftest is testing]]
            [raycaster.render.frames :refer [pixel]]
            [raycaster.render.overlay :as overlay]
            [raycaster.render.pixels :as pixels]))

(deftest mark-column-outlines-the-ray's-columns
  (let [fb (pixels/framebuffer 64 8)
        mark [80 240 255 255]]
    (overlay/mark-column! fb 2 8)
    ;; ray 2 of 8 covers columns 16..23: lines at 15 and 24
    (is (= mark (pixel fb 15 0)))
    (is (= mark (pixel fb 24 7)))
    (is (= 16 (count (for [x (range 64) y (range 8) :when (= mark (pixel fb x y))] 1))))
    (testing "edge case: one ray per column still leaves a gap between the lines"
      (let [fb (pixels/framebuffer 64 8)]
        (overlay/mark-column! fb 10 64)
        (is (= mark (pixel fb 8 0)))
        (is (= mark (pixel fb 12 0)))
        (is (not= mark (pixel fb 10 0)))))))


(deftest tint-columns-reddens-the-flagged-rays
  (let [fb (pixels/framebuffer 8 2)
        grey (pixels/rgb 100 100 100)
        flags (js/Uint8Array. #js [0 1 0 0])]
    (.fill (.-pixels fb) grey)
    (overlay/tint-columns! fb flags 4)
    (testing "ray 1 of 4 covers columns 2 and 3: red 128 + r/2, green and blue halved"
      (is (= [178 50 50 255] (pixel fb 2 0)))
      (is (= [178 50 50 255] (pixel fb 3 1))))
    (is (= [100 100 100 255] (pixel fb 1 0)))
    (is (= [100 100 100 255] (pixel fb 4 1)))))

(deftest walked-columns-marks-walked-and-filled-rays
  (let [fb (pixels/framebuffer 16 10)
        grey (pixels/rgb 100 100 100)
        walked (conj overlay/walked-rgb 255)
        filled (conj overlay/filled-rgb 255)
        ;; 8 rays on 16 columns: ray 0 walked, 1-2 filled, 3 walked, 4-7 untouched (0)
        flags (js/Uint8Array. #js [1 2 2 1 0 0 0 0])]
    (.fill (.-pixels fb) grey)
    (overlay/walked-columns! fb flags 8)
    (testing "a walked ray: a full-height line on its first column, a tab on the rest"
      (is (every? #(= walked (pixel fb 0 %)) (range 10)))
      (is (every? #(= walked (pixel fb 6 %)) (range 10)))
      (is (= walked (pixel fb 7 0)))
      (is (= walked (pixel fb 7 (dec overlay/band-rows))) "the tab is the band's rows")
      (is (= [100 100 100 255] (pixel fb 7 overlay/band-rows)))
      (is (= [100 100 100 255] (pixel fb 1 9))))
    (testing "filled rays: the band along the top, nothing below"
      (is (every? #(= filled (pixel fb % 0)) [2 3 4 5]))
      (is (= [100 100 100 255] (pixel fb 3 overlay/band-rows))))
    (testing "rays neither walked nor filled are left alone"
      (is (every? #(= [100 100 100 255] (pixel fb % 0)) (range 8 16))))
    (testing "a strip marks its own columns of the frame"
      (let [strip (pixels/strip 16 6 4 10)]
        (.fill (.-pixels strip) grey)
        (overlay/walked-columns! strip flags 8)
        ;; frame columns 6..9: ray 3's line at 6, its tab at 7, rays 4 untouched
        (is (= walked (pixel strip 0 9)))
        (is (= walked (pixel strip 1 0)))
        (is (= [100 100 100 255] (pixel strip 1 9)))
        (is (= [100 100 100 255] (pixel strip 2 0)))))))
