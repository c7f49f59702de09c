(ns raycaster.render.pixels-test
  "The framebuffer's pixel primitives: colour packing, rectangles and lines,
  clipped."
  (:require [cljs.test :refer-macros [deftest is testing]]
            [raycaster.render.pixels :as pixels]))

(defn- lit
  "The [x y] of every pixel of `fb` whose value is `colour`."
  [^pixels/Framebuffer fb colour]
  (let [w (.-width fb) px (.-pixels fb)]
    (set (for [i (range (.-length px)) :when (== colour (aget px i))] [(mod i w) (quot i w)]))))

(deftest rgb-packs-channels-little-endian
  (is (= [1 2 3 255] (pixels/channels (pixels/rgb 1 2 3))))
  (is (= [255 255 255 255] (pixels/channels (pixels/rgb 255 255 255))))
  (testing "edge case: channels are floored and clamped into 0..255"
    (is (= [0 255 7 255] (pixels/channels (pixels/rgb -3 300 7.9))))
    (is (= [0 0 0 255] (pixels/channels (pixels/rgb ##NaN -0.5 0)))))
  (testing "the bytes view reads the channels in RGBA order"
    (let [fb (pixels/framebuffer 1 1)]
      (aset (.-pixels fb) 0 (pixels/rgb 10 20 30))
      (is (= [10 20 30 255] (vec (js/Array.from (.-bytes fb))))))))

(deftest fill-rect-clips-to-the-framebuffer
  (let [fb (pixels/framebuffer 4 3) c (pixels/rgb 9 9 9)]
    (pixels/fill-rect! fb -2 1 2 10 c)
    (is (= #{[0 1] [1 1] [0 2] [1 2]} (lit fb c)))
    (testing "edge case: an empty or inverted rectangle draws nothing"
      (let [fb (pixels/framebuffer 4 3)]
        (pixels/fill-rect! fb 3 0 3 3 c)
        (pixels/fill-rect! fb 3 0 1 3 c)
        (is (= #{} (lit fb c)))))))

(deftest draw-line-stays-in-its-box
  (let [fb (pixels/framebuffer 8 8) c (pixels/rgb 200 0 0)]
    (pixels/draw-line! fb 0 0 7 0 c 0 0 8 8)
    (is (= (set (for [x (range 8)] [x 0])) (lit fb c)) "a horizontal line, both ends drawn"))
  (testing "edge case: a line to a point far outside is clipped to the box"
    (let [fb (pixels/framebuffer 8 8) c (pixels/rgb 0 200 0)]
      (pixels/draw-line! fb 1 1 1e12 1 c 0 0 4 4)
      (is (= #{[1 1] [2 1] [3 1]} (lit fb c))))))
