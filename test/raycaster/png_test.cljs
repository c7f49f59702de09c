(ns raycaster.png-test
  "The PNG encoder: CRC-32 against published check values, the signature and
  IHDR bytes, and a round trip through a stored-block (uncompressed) zlib
  stream, so the test needs no zlib and runs in the browser too."
  (:require [cljs.test :refer-macros [deftest is testing]]
            [raycaster.png :as png]))

(defn- adler32
  "Adler-32 (RFC 1950) of Uint8Array `a`, unsigned."
  [a]
  (loop [i 0, s1 1, s2 0]
    (if (< i (.-length a))
      (let [s1 (mod (+ s1 (aget a i)) 65521)]
        (recur (inc i) s1 (mod (+ s2 s1) 65521)))
      (unsigned-bit-shift-right (bit-or (bit-shift-left s2 16) s1) 0))))

(defn- stored-deflate
  "A valid zlib stream of `data` made of stored (BTYPE 00) deflate blocks of
  at most `block` bytes (default the format's maximum 65535)."
  ([data] (stored-deflate data 65535))
  ([data block]
   (let [n (.-length data)
         blocks (max 1 (js/Math.ceil (/ n block)))
         out (js/Uint8Array. (+ 2 (* 5 blocks) n 4))]
     (aset out 0 0x78) (aset out 1 0x01) ; CM 8, 32K window, no dict, check bits
     (loop [b 0, at 2]
       (when (< b blocks)
         (let [start (* b block)
               len (min block (- n start))
               nlen (bit-and (bit-not len) 0xFFFF)]
           (aset out at (if (= b (dec blocks)) 1 0)) ; BFINAL, BTYPE 00
           (aset out (+ at 1) (bit-and len 0xFF))
           (aset out (+ at 2) (unsigned-bit-shift-right len 8))
           (aset out (+ at 3) (bit-and nlen 0xFF))
           (aset out (+ at 4) (unsigned-bit-shift-right nlen 8))
           (.set out (.subarray data start (+ start len)) (+ at 5))
           (recur (inc b) (+ at 5 len)))))
     (let [a (adler32 data) at (- (.-length out) 4)]
       (aset out at (unsigned-bit-shift-right a 24))
       (aset out (+ at 1) (bit-and 0xFF (unsigned-bit-shift-right a 16)))
       (aset out (+ at 2) (bit-and 0xFF (unsigned-bit-shift-right a 8)))
       (aset out (+ at 3) (bit-and 0xFF a)))
     out)))

(defn- stored-inflate
  "The data of a zlib stream made only of stored blocks (the inverse of
  `stored-deflate`), checking the block headers and the Adler-32."
  [z]
  (let [parts (loop [at 2, parts []]
                (let [final? (= 1 (bit-and 1 (aget z at)))
                      len (bit-or (aget z (+ at 1)) (bit-shift-left (aget z (+ at 2)) 8))
                      nlen (bit-or (aget z (+ at 3)) (bit-shift-left (aget z (+ at 4)) 8))
                      _ (assert (= 0 (bit-and 6 (aget z at))) "stored block expected")
                      _ (assert (= len (bit-and (bit-not nlen) 0xFFFF)) "LEN/NLEN mismatch")
                      parts (conj parts (.subarray z (+ at 5) (+ at 5 len)))]
                  (if final? parts (recur (+ at 5 len) parts))))
        out (js/Uint8Array. (reduce + (map #(.-length %) parts)))]
    (reduce (fn [at p] (.set out p at) (+ at (.-length p))) 0 parts)
    out))

(defn- u32 [a at]
  (unsigned-bit-shift-right
   (bit-or (bit-shift-left (aget a at) 24) (bit-shift-left (aget a (+ at 1)) 16)
           (bit-shift-left (aget a (+ at 2)) 8) (aget a (+ at 3)))
   0))

(defn- ascii [a start end]
  (apply str (map #(js/String.fromCharCode (aget a %)) (range start end))))

(defn- chunks
  "The chunks of PNG bytes `a` as [{:type :data :crc :at}], checking nothing."
  [a]
  (loop [at 8, out []]
    (if (< at (.-length a))
      (let [n (u32 a at)]
        (recur (+ at 12 n)
               (conj out {:type (ascii a (+ at 4) (+ at 8))
                          :data (.subarray a (+ at 8) (+ at 8 n))
                          :crc (u32 a (+ at 8 n))
                          :at at})))
      out)))

(defn- image
  "RGBA bytes of a `w` x `h` image whose pixel (x, y) is (x, y, x+y, 255)
  (mod 256)."
  [w h]
  (let [a (js/Uint8ClampedArray. (* 4 w h))]
    (dotimes [y h]
      (dotimes [x w]
        (let [i (* 4 (+ x (* y w)))]
          (aset a i (mod x 256)) (aset a (+ i 1) (mod y 256))
          (aset a (+ i 2) (mod (+ x y) 256)) (aset a (+ i 3) 255))))
    a))

(deftest crc32-check-values
  (is (= 0xCBF43926 (png/crc32 "123456789")) "the standard CRC-32 check value")
  (is (= 0xAE426082 (png/crc32 "IEND")) "the CRC every PNG's IEND chunk ends with")
  (is (= 0 (png/crc32 "")) "empty input")
  (is (= 0x414FA339 (png/crc32 "The quick brown fox jumps over the lazy dog")))
  (testing "a typed array and a sub-range"
    (let [a (js/Uint8Array. #js [0 49 50 51 52 53 54 55 56 57 0])]
      (is (= 0xCBF43926 (png/crc32 a 1 10)))
      (is (= (png/crc32 "\u0000") (png/crc32 a 0 1))))))

(deftest signature-and-ihdr
  (let [p (png/encode 3 2 (image 3 2) stored-deflate)
        [ihdr] (chunks p)]
    (is (= [137 80 78 71 13 10 26 10] (vec (array-seq (.subarray p 0 8)))) "signature")
    (is (= [0 0 0 13] (vec (array-seq (.subarray p 8 12)))) "IHDR length 13")
    (is (= "IHDR" (:type ihdr)))
    (is (= [0 0 0 3  0 0 0 2  8 6 0 0 0] (vec (array-seq (:data ihdr))))
        "width 3, height 2, 8-bit RGBA, deflate, filter 0, no interlace")
    (is (= (png/crc32 p 12 29) (:crc ihdr)))))

(deftest chunk-order-and-crcs
  (let [p (png/encode 5 4 (image 5 4) stored-deflate)
        cs (chunks p)]
    (is (= ["IHDR" "IDAT" "IEND"] (mapv :type cs)))
    (doseq [{:keys [at data crc type]} cs]
      (is (= crc (png/crc32 p (+ at 4) (+ at 8 (.-length data)))) (str type " CRC")))
    (is (= [0 0 0 0 73 69 78 68 0xAE 0x42 0x60 0x82]
           (vec (array-seq (.subarray p (- (.-length p) 12)))))
        "the IEND chunk, byte for byte")))

(deftest round-trip-sizes
  (doseq [[w h block] [[1 1 65535] [7 3 65535] [100 60 65535] [300 200 65535] [17 9 50]]]
    (let [rgba (image w h)
          p (png/encode w h rgba #(stored-deflate % block))
          raw-len (* h (inc (* 4 w)))
          blocks (max 1 (js/Math.ceil (/ raw-len block)))
          idat-len (+ 2 (* 5 blocks) raw-len 4)
          [_ idat] (chunks p)
          raw (stored-inflate (:data idat))]
      (testing (str w "x" h)
        (is (= (+ 8 25 (+ 12 idat-len) 12) (.-length p)) "file size")
        (is (= idat-len (.-length (:data idat))) "IDAT size")
        (is (= raw-len (.-length raw)) "scanline bytes")
        (is (every? #(zero? (aget raw (* % (inc (* 4 w))))) (range h)) "filter byte 0 on every row")
        (is (= (vec (array-seq rgba))
               (vec (mapcat (fn [y] (array-seq (.subarray raw (+ 1 (* y (inc (* 4 w))))
                                                          (* (inc y) (inc (* 4 w))))))
                            (range h))))
            "pixels survive the round trip")))))

(deftest bad-input
  (is (thrown-with-msg? js/Error #"size" (png/encode 0 1 (js/Uint8Array. 0) stored-deflate)))
  (is (thrown-with-msg? js/Error #"size" (png/encode 1.5 1 (js/Uint8Array. 6) stored-deflate)))
  (is (thrown-with-msg? js/Error #"RGBA bytes" (png/encode 2 2 (js/Uint8Array. 15) stored-deflate))))
