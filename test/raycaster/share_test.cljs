(ns raycaster.share-test
  (:require [cljs.test :refer [async deftest is testing]]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.share :as share]))

(deftest base64url-round-trips-every-byte
  (let [bs (js/Uint8Array. (clj->js (concat (range 256) (range 255 -1 -1) [0 0 251 255])))
        s (share/bytes->base64url bs)]
    (is (re-matches #"[A-Za-z0-9_-]+" s) "no +, / or = padding")
    (is (= (vec (array-seq bs)) (vec (array-seq (share/base64url->bytes s))))))
  (testing "every length modulo 3 (padding dropped and restored)"
    (doseq [n [0 1 2 3 4 5]]
      (let [bs (js/Uint8Array. (clj->js (range n)))]
        (is (= (range n) (vec (array-seq (share/base64url->bytes (share/bytes->base64url bs))))) n))))
  (testing "a big array (more than one String.fromCharCode chunk)"
    (let [bs (js/Uint8Array. 100000)]
      (dotimes [i 100000] (aset bs i (mod (* i 7) 256)))
      (is (= 100000 (.-length (share/base64url->bytes (share/bytes->base64url bs)))))))
  (testing "not base64url"
    (is (nil? (share/base64url->bytes "ab+c")))
    (is (nil? (share/base64url->bytes "a")) "one character cannot end a base64 text")
    (is (nil? (share/base64url->bytes nil)))))

(deftest a-map-survives-compression
  (if-not (share/supported?)
    (is false "CompressionStream with deflate-raw is missing")
    (async done
      (let [text (maps/text "maze")]
        (-> (share/encode text)
            (.then (fn [s]
                     (is (re-matches #"[A-Za-z0-9_-]+" s))
                     (is (< (count s) (count text)) "compressed is shorter")
                     (share/decode s)))
            (.then (fn [t] (is (= text t))))
            (.then (fn [_] (share/decode "not!base64")))
            (.then (fn [_] (is false "bad text decoded"))
                   (fn [e] (is (re-find #"not base64url" (ex-message e)))))
            (.then (fn [_] (share/decode "AAAA")))
            (.then (fn [_] (is false "bytes that are not deflate decoded"))
                   (fn [e] (is (re-find #"not a compressed map" (ex-message e)))))
            (.finally done))))))

(deftest a-long-text-is-compressed-in-pieces
  (if-not (share/supported?)
    (is false "CompressionStream with deflate-raw is missing")
    (async done
      ;; edge case: more than one piece (128 KiB), with a surrogate pair
      ;; (U+1F600) across the first piece's end
      (let [text (str (apply str (repeat (dec (* 128 1024)) "#")) "\uD83D\uDE00"
                      (apply str (repeat 300000 ".")))
            bytes (.encode (js/TextEncoder.) "#.#\n#@#")]
        (-> (share/encode text)
            (.then share/decode)
            (.then (fn [t] (is (= text t) "the text round-trips")))
            (.then (fn [_] (share/encode bytes)))
            (.then share/decode)
            (.then (fn [t] (is (= "#.#\n#@#" t) "bytes are taken as UTF-8 text")))
            (.then (fn [_] (share/encode text 8)))
            (.then (fn [s] (is (nil? s) "past the limit: nil")))
            (.catch (fn [e] (is false (str e))))
            (.finally done))))))

(deftest a-grid-is-compressed-a-few-rows-at-a-time
  (if-not (share/supported?)
    (is false "CompressionStream with deflate-raw is missing")
    (async done
      (let [g (grid/parse (maps/text "maze") "maze")
            h (:height g)
            asked (atom [])
            piece (fn [y] (swap! asked conj y) (when (< y h) [(grid/rows-bytes g y (+ y 3)) (+ y 3)]))]
        (-> (share/encode-pieces piece js/Infinity)
            (.then share/decode)
            (.then (fn [t]
                     (is (= (grid/to-text g) t) "the pieces make the map text")
                     (is (= (range 0 (+ h 3) 3) (take-while #(<= % h) @asked)))
                     (reset! asked [])
                     (share/encode-pieces piece 8)))
            (.then (fn [s] (is (nil? s) "past the limit: nil")))
            (.catch (fn [e] (is false (str e))))
            (.finally done))))))
