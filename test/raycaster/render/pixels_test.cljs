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

(deftest upscale-repeats-each-pixel
  (let [fb (pixels/framebuffer 3 2)]
    (dotimes [i 6] (aset (.-pixels fb) i (pixels/rgb i 0 0)))
    (testing "twice the size: 2x2 blocks"
      (let [^pixels/Framebuffer big (pixels/upscale fb 6 4)
            red (fn [x y] (first (pixels/channels (aget (.-pixels big) (+ (* y 6) x)))))]
        (is (= [6 4] [(.-width big) (.-height big)]))
        (is (= [0 0 1 1 2 2] (mapv #(red % 0) (range 6))))
        (is (= [3 3 4 4 5 5] (mapv #(red % 3) (range 6))))))
    (testing "edge case: a size that is not a multiple keeps the nearest pixel, the same size copies"
      (let [^pixels/Framebuffer odd (pixels/upscale fb 7 3)]
        (is (= [0 0 0 1 1 2 2] (mapv #(first (pixels/channels (aget (.-pixels odd) %))) (range 7)))))
      (is (= (vec (.-pixels fb)) (vec (.-pixels ^pixels/Framebuffer (pixels/upscale fb 3 2))))))))

(deftest strips-hold-their-columns
  (let [^pixels/Framebuffer s (pixels/strip 100 40 17 9)]
    (is (= [17 9 40 100] [(.-width s) (.-height s) (.-x0 s) (.-frame-width s)]))
    (is (= (* 17 9) (.-length (.-pixels s))))
    (is (= 200 (.-length (.-kxy s))) "the floor directions (kx, ky per column) span the frame")
    (testing "a strip over a given buffer at an offset, and rewrapped"
      (let [buf (js/ArrayBuffer. (+ 64 (pixels/strip-bytes 17 9)))
            ^pixels/Framebuffer t (pixels/strip 100 40 17 9 buf 64)
            ^pixels/Framebuffer u (pixels/with-buffer t (js/ArrayBuffer. (pixels/strip-bytes 17 9)) 0)]
        (is (identical? buf (.-buffer (.-pixels t))))
        (is (= 64 (.-byteOffset (.-pixels t))))
        (is (identical? (.-top t) (.-top u)) "the scratch is shared")
        (is (not (identical? (.-buffer (.-pixels t)) (.-buffer (.-pixels u)))))))))
