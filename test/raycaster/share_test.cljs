(ns raycaster.share-test
  (:require [cljs.test :refer [async deftest is testing]]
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
