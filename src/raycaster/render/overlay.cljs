(ns raycaster.render.overlay
  "Marks drawn over a finished 3D view: the accuracy overlay's tinted
  columns and the explain mode's chosen column."
  (:require [raycaster.render.pixels :as pixels :refer [rgb fill-rect!]]))

(defn tint-columns!
  "Tints red the screen columns of every ray `i` with `(aget flags i)` = 1,
  for the accuracy overlay; `n` is the ray count. A strip framebuffer
  tints its own columns of the frame. Returns `fb`."
  [^pixels/Framebuffer fb flags n]
  (let [w (.-width fb) h (.-height fb) px (.-pixels fb) x0 (.-x0 fb) fw (.-frame-width fb)]
    (loop [x 0]
      (when (< x w)
        (when (= 1 (aget flags (js/Math.floor (/ (* (+ x0 x) n) fw))))
          (loop [y 0]
            (when (< y h)
              (let [i (+ (* y w) x) p (aget px i)]
                ;; halfway to pure red: red channel (r + 255) / 2, green and blue halved
                (aset px i (unsigned-bit-shift-right
                            (bit-or (bit-shift-left 255 24)
                                    (bit-shift-left (bit-shift-right (bit-and p 0xff0000) 17) 16)
                                    (bit-shift-left (bit-shift-right (bit-and p 0xff00) 9) 8)
                                    (+ 128 (bit-shift-right (bit-and p 0xff) 1)))
                            0)))
              (recur (inc y)))))
        (recur (inc x))))
    fb))
(defn mark-column!
  "Outlines the screen columns of ray `i` of `n` (the chosen ray of the
  explain mode) with two bright vertical lines, at least 3 pixels apart;
  a strip framebuffer draws the part in its columns. Returns `fb`."
  [^pixels/Framebuffer fb i n]
  (let [w (.-frame-width fb) h (.-height fb) sx (.-x0 fb)
        x0 (js/Math.ceil (/ (* i w) n)) x1 (js/Math.ceil (/ (* (inc i) w) n))
        x0 (js/Math.min x0 (- x1 1)) c (js/Math.floor (/ (+ x0 x1) 2))
        l (js/Math.min (- x0 1) (- c 2)) r (js/Math.max x1 (+ c 2))
        colour (rgb 80 240 255)]
    (fill-rect! fb (- l sx) 0 (- (inc l) sx) h colour)
    (fill-rect! fb (- r sx) 0 (- (inc r) sx) h colour)
    fb))

