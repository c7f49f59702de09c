(ns raycaster.render.overlay
  "Marks drawn over a finished 3D view: the accuracy overlay's tinted
  columns, the explain mode's chosen column and, for a method that fills
  columns without walking them (`faces`), which rays were walked."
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

(def walked-rgb "The colour of a walked ray's column line and tab." [255 196 40])
(def filled-rgb "The colour of the band over columns filled without a walk." [40 200 170])
(def ^:const band-rows "Rows of the band (and the tab) at the top of the view." 6)

(defn walked-columns!
  "Marks, for the rays of `flags` (a Uint8Array of `n` rays: 1 walked, 2
  filled, as raycaster.cast.faces/walked-columns gives them), each walked
  ray's columns with a full-height line and a tab at the top, and each
  filled ray's columns with a band along the top; a strip framebuffer
  marks the part in its columns. Returns `fb`."
  [^pixels/Framebuffer fb flags n]
  (let [w (.-width fb) h (.-height fb) px (.-pixels fb) x0 (.-x0 fb) fw (.-frame-width fb)
        walked (apply rgb walked-rgb) filled (apply rgb filled-rgb)
        rows (js/Math.min h band-rows)]
    (loop [x 0]
      (when (< x w)
        (let [sx (+ x0 x)
              i (js/Math.floor (/ (* sx n) fw))
              f (aget flags i)
              ;; a walked ray's line on its first screen column only
              line? (and (== f 1) (or (zero? sx) (not= i (js/Math.floor (/ (* (dec sx) n) fw)))))]
          (cond
            line? (loop [y 0] (when (< y h) (aset px (+ (* y w) x) walked) (recur (inc y))))
            (== f 1) (loop [y 0] (when (< y rows) (aset px (+ (* y w) x) walked) (recur (inc y))))
            (== f 2) (loop [y 0] (when (< y rows) (aset px (+ (* y w) x) filled) (recur (inc y))))))
        (recur (inc x))))
    fb))
