(ns raycaster.png
  "A minimal PNG encoder: 8-bit RGBA, no interlacing, filter type 0 (None) on
  every row. Pure: the caller passes the zlib `deflate` function (Node's
  `zlib.deflateSync` in the CLI, a stored-block one in the tests), so this
  namespace runs anywhere.

  Layout written: the 8-byte signature, then the chunks IHDR, one IDAT and
  IEND, each as length (4 bytes, big-endian), type, data and the CRC-32 of
  type + data.")

(def signature
  "The 8 bytes every PNG file starts with."
  [137 80 78 71 13 10 26 10])

(def max-size
  "Largest width or height PNG allows (2^31 - 1)."
  2147483647)

(def ^:private crc-table
  "CRC-32 (ISO 3309, polynomial 0xEDB88320 reflected) of every byte value."
  (let [t (js/Uint32Array. 256)]
    (dotimes [n 256]
      (aset t n (loop [c n, k 0]
                  (if (< k 8)
                    (recur (if (zero? (bit-and c 1))
                             (unsigned-bit-shift-right c 1)
                             (bit-xor 0xEDB88320 (unsigned-bit-shift-right c 1)))
                           (inc k))
                    c))))
    t))

(defn crc32-update
  "Continues CRC-32 register value `crc` (start with 0xFFFFFFFF) over
  bytes `start` (inclusive) to `end` (exclusive) of the byte array `bytes`;
  returns the new register value. `crc32` finishes it."
  [crc bytes start end]
  (loop [c crc, i start]
    (if (< i end)
      (recur (bit-xor (aget crc-table (bit-and (bit-xor c (aget bytes i)) 0xFF))
                      (unsigned-bit-shift-right c 8))
             (inc i))
      c)))

(defn crc32
  "The CRC-32 of bytes `start` to `end` (default: all) of `bytes` (a typed
  array, or a string of character codes below 256), as an unsigned number."
  ([bytes]
   (crc32 bytes 0 (if (string? bytes) (count bytes) (.-length bytes))))
  ([bytes start end]
   (let [bytes (if (string? bytes)
                 (let [a (js/Uint8Array. (count bytes))]
                   (dotimes [i (count bytes)] (aset a i (bit-and 0xFF (.charCodeAt bytes i))))
                   a)
                 bytes)]
     (unsigned-bit-shift-right
      (bit-xor (crc32-update 0xFFFFFFFF bytes start end) 0xFFFFFFFF) 0))))

(defn- put-u32!
  "Writes `n` big-endian at offset `at` of Uint8Array `a`."
  [a at n]
  (aset a at (bit-and 0xFF (unsigned-bit-shift-right n 24)))
  (aset a (+ at 1) (bit-and 0xFF (unsigned-bit-shift-right n 16)))
  (aset a (+ at 2) (bit-and 0xFF (unsigned-bit-shift-right n 8)))
  (aset a (+ at 3) (bit-and 0xFF n)))

(defn- put-chunk!
  "Writes the chunk of 4-letter `type` and Uint8Array `data` at offset `at`
  of `out`; returns the offset after it."
  [out at type data]
  (let [n (.-length data)]
    (put-u32! out at n)
    (dotimes [k 4] (aset out (+ at 4 k) (.charCodeAt type k)))
    (.set out data (+ at 8))
    (put-u32! out (+ at 8 n) (crc32 out (+ at 4) (+ at 8 n)))
    (+ at 12 n)))

(defn ihdr
  "The 13 data bytes of the IHDR chunk for an 8-bit RGBA image."
  [width height]
  (let [d (js/Uint8Array. 13)]
    (put-u32! d 0 width)
    (put-u32! d 4 height)
    (aset d 8 8)  ; bit depth
    (aset d 9 6)  ; colour type: truecolour with alpha
    (aset d 10 0) ; compression: deflate
    (aset d 11 0) ; filter method 0
    (aset d 12 0) ; no interlace
    d))

(defn scanlines
  "The uncompressed image data: each row of `rgba` (4 bytes a pixel, row
  after row) preceded by its filter-type byte 0."
  [width height rgba]
  (let [row (* 4 width)
        raw (js/Uint8Array. (* height (inc row)))]
    (dotimes [y height]
      ;; raw[y * (row + 1)] stays 0: filter type None
      (.set raw (.subarray rgba (* y row) (* (inc y) row)) (inc (* y (inc row)))))
    raw))

(defn encode
  "The PNG file, a Uint8Array, of the `width` x `height` image whose pixels
  are the RGBA bytes `rgba` (a Uint8Array or Uint8ClampedArray of
  4 * width * height bytes, rows top to bottom). `deflate` takes a
  Uint8Array and returns its zlib stream (RFC 1950) as a Uint8Array. Throws a
  one-line error on a bad size or byte count."
  [width height rgba deflate]
  (when-not (and (integer? width) (integer? height)
                 (<= 1 width max-size) (<= 1 height max-size))
    (throw (ex-info (str "png: image size " width "x" height
                         " must be positive integers")
                    {:width width :height height})))
  (when-not (and (some? rgba) (= (.-length rgba) (* 4 width height)))
    (throw (ex-info (str "png: expected " (* 4 width height) " RGBA bytes for "
                         width "x" height ", got " (when rgba (.-length rgba)))
                    {:width width :height height})))
  (let [idat (deflate (scanlines width height rgba))
        out (js/Uint8Array. (+ 8 (+ 12 13) (+ 12 (.-length idat)) 12))]
    (.set out (clj->js signature) 0)
    (-> (put-chunk! out 8 "IHDR" (ihdr width height))
        (as-> at (put-chunk! out at "IDAT" idat))
        (as-> at (put-chunk! out at "IEND" (js/Uint8Array. 0))))
    out))
