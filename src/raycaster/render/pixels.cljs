(ns raycaster.render.pixels
  "The framebuffer and its pixel primitives: a `Uint32Array` of RGBA pixels
  that the page wraps in an `ImageData` and the CLI encodes as PNG. Nothing
  here touches a canvas, so frames render under Node and in tests. The 3D
  view (`raycaster.render.view`), the overlays, the minimap and the explain
  mode's top-down view all draw through these.")

(deftype Framebuffer [width height pixels bytes all
                      ;; the columns [x0, x0 + width) of a frame frame-width wide
                      ;; that this buffer holds (0 and width for a whole frame)
                      x0 frame-width
                      ;; per-frame scratch of the 3D view, written by
                      ;; raycaster.render.view/prepare-columns! (one slot per screen column or row): deliberate mutation, reused every frame
                      top v0 vstep texel alpha colour kxy line
                      head next row-bg row-dist
                      ;; fogged texels of the textured passes: 64 per column
                      ;; (a wall's texel column), a floor and a ceiling texture
                      ;; (4096 each)
                      wall-fog floor-fog ceiling-fog
                      ;; the textured floor's skip links over the columns a
                      ;; wall covers (raycaster.render.view/next-floor-column):
                      ;; one per column and one past the last
                      floor-skip])

(defn- image-arrays
  "[pixels bytes all] over `n` pixels and `spare` more of `buf` from byte `offset`."
  [buf offset n spare]
  [(js/Uint32Array. buf offset n) (js/Uint8ClampedArray. buf offset (* 4 n))
   (js/Int32Array. buf offset (+ n spare))])

(defn ^Framebuffer strip
  "A framebuffer for the columns [`x0`, `x0` + `width`) of a frame
  `frame-width` x `height` pixels, all pixels transparent black: the 3D
  view's passes draw into it exactly the pixels they draw there in the
  whole frame (`raycaster.parallel` gives each worker one). `pixels` is a
  Uint32Array, `bytes` a Uint8ClampedArray over the same memory (RGBA
  order, as `ImageData` wants); the rest is scratch the passes reuse (two
  spare rows after the image, per-column and per-row arrays; the floor
  directions `kxy` span the whole frame). The passes write pixels
  through `all`, an Int32Array over the image and the spare rows: an
  opaque pixel read as a signed 32-bit integer is a small negative number,
  which V8 keeps unboxed (a Uint32 above 2^31 is a double). `buf`, when
  given, is the ArrayBuffer (or SharedArrayBuffer) to use, `(strip-bytes
  width height)` bytes from byte `offset` (a multiple of 4)."
  ([frame-width x0 width height] (strip frame-width x0 width height nil 0))
  ([frame-width x0 width height buf offset]
   (let [n (* width height)
         buf (or buf (js/ArrayBuffer. (* 4 (+ n (* 2 width)))))
         [px bytes all] (image-arrays buf offset n (* 2 width))
         row-dist (js/Float64Array. height)]
     ;; the floor distance of each row below the horizon (raycaster.render.rows/row-distance)
     (dotimes [y height] (aset row-dist y (/ height (- (+ (* 2 y) 1) height))))
     (Framebuffer. width height px bytes all
                   x0 frame-width
                   (js/Int32Array. width) (js/Float64Array. width) (js/Float64Array. width)
                   (js/Int32Array. width) (js/Int32Array. width) (js/Int32Array. width)
                   (js/Float64Array. (* 2 frame-width)) (js/Float64Array. 5)
                   (js/Int32Array. (inc height)) (js/Int32Array. width)
                   (js/Int32Array. height) row-dist
                   (js/Int32Array. (* 64 width)) (js/Int32Array. 4096) (js/Int32Array. 4096)
                   (js/Int32Array. (inc width))))))

(defn with-buffer
  "Framebuffer `fb` drawing its image into `buf` from byte `offset` instead
  (`strip-bytes` of its size), its scratch shared with `fb`: a worker's
  strip after its last buffer was handed to the page."
  [^Framebuffer fb buf offset]
  (let [w (.-width fb) h (.-height fb)
        [px bytes all] (image-arrays buf offset (* w h) (* 2 w))]
    (Framebuffer. w h px bytes all (.-x0 fb) (.-frame-width fb)
                  (.-top fb) (.-v0 fb) (.-vstep fb) (.-texel fb) (.-alpha fb) (.-colour fb)
                  (.-kxy fb) (.-line fb) (.-head fb) (.-next fb) (.-row-bg fb) (.-row-dist fb)
                  (.-wall-fog fb) (.-floor-fog fb) (.-ceiling-fog fb) (.-floor-skip fb))))

(defn strip-bytes
  "The bytes of the buffer behind a `strip` `width` x `height` pixels
  (the image and two spare rows)."
  [width height]
  (* 4 (+ (* width height) (* 2 width))))

(defn ^Framebuffer framebuffer
  "A `width` x `height` pixel framebuffer for a whole frame, all pixels
  transparent black: a `strip` of all its columns."
  [width height]
  (strip width 0 width height))

(defn upscale
  "A new `width` x `height` framebuffer showing framebuffer `fb` enlarged by
  nearest neighbour, as a pixelated canvas shows a smaller backing store:
  pixel (x, y) is `fb`'s pixel (floor(x w / width), floor(y h / height))."
  [^Framebuffer fb width height]
  (let [^Framebuffer out (framebuffer width height)
        sw (.-width fb) sh (.-height fb) src (.-pixels fb) dst (.-pixels out)]
    ;; deliberate mutation: the new image
    (dotimes [y height]
      (let [sy (* (js/Math.floor (/ (* y sh) height)) sw) o (* y width)]
        (dotimes [x width]
          (aset dst (+ o x) (aget src (+ sy (js/Math.floor (/ (* x sw) width))))))))
    out))

(defn- ^number channel
  "Channel value `v` floored and clamped into 0..255."
  [v]
  (js/Math.max 0 (js/Math.min 255 (js/Math.floor v))))

(defn rgb
  "An opaque pixel value (a Uint32 number) from channels `r` `g` `b`, each
  floored and clamped into 0..255, for a little-endian Uint32Array over
  RGBA bytes (every platform this runs on). The one definition: the
  textures, the 3D view, the minimap and the top-down view all pack
  colours with it."
  [r g b]
  (unsigned-bit-shift-right
   (bit-or (bit-shift-left 255 24) (bit-shift-left (channel b) 16)
           (bit-shift-left (channel g) 8) (channel r))
   0))

(defn channels
  "The [r g b a] channels (0-255) of pixel value `p`."
  [p]
  [(bit-and p 255) (bit-and (unsigned-bit-shift-right p 8) 255)
   (bit-and (unsigned-bit-shift-right p 16) 255) (unsigned-bit-shift-right p 24)])

(defn fill-rect!
  "Fills the pixels [x0, x1) x [y0, y1) (integers, clipped to the
  framebuffer) with `colour`. Returns nil."
  [^Framebuffer fb x0 y0 x1 y1 colour]
  (let [w (.-width fb) px (.-pixels fb)
        x0 (max 0 x0) y0 (max 0 y0) x1 (min w x1) y1 (min (.-height fb) y1)]
    (when (< x0 x1)
      (loop [y y0]
        (when (< y y1)
          (.fill px colour (+ (* y w) x0) (+ (* y w) x1))
          (recur (inc y)))))))

(defn draw-line!
  "A one-pixel line from (x0, y0) to (x1, y1), pixels, clipped to the box
  [bx0, bx1) x [by0, by1)."
  [^Framebuffer fb x0 y0 x1 y1 colour bx0 by0 bx1 by1]
  (let [w (.-width fb) px (.-pixels fb)
        ;; a line from inside the box is outside it after box-width +
        ;; box-height pixels: shorten longer ones (a missed ray's end point can
        ;; be very far away) so the loop stays bounded by the box
        far (+ (- bx1 bx0) (- by1 by0))
        len (js/Math.max (js/Math.abs (- x1 x0)) (js/Math.abs (- y1 y0)))
        k (if (> len far) (/ far len) 1)
        x1 (+ x0 (* k (- x1 x0))) y1 (+ y0 (* k (- y1 y0)))
        n (js/Math.ceil (js/Math.max (js/Math.abs (- x1 x0)) (js/Math.abs (- y1 y0)) 1))
        sx (/ (- x1 x0) n) sy (/ (- y1 y0) n)]
    (loop [k 0]
      (when (<= k n)
        (let [x (js/Math.floor (+ x0 (* k sx))) y (js/Math.floor (+ y0 (* k sy)))]
          (when (and (>= x bx0) (< x bx1) (>= y by0) (< y by1))
            (aset px (+ (* y w) x) colour))
          (recur (inc k)))))))

