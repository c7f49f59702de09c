(ns raycaster.share-test
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [async deftest is testing]]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.share :as share]))

(deftest base64url-round-trips-every-byte
  (let [bs (js/Uint8Array. (clj->js (concat (range 256) (range 255 -1 -1) [0 0 251 255])))
        s (share/bytes->base64url bs)]
    (is (re-matches #"[A-Za-z0-9_-]+" s) "no +, / or = padding")
    (is (= (vec (array-seq bs)) (vec (array-seq (share/base64url->bytes s))))))
  (testing "every length modulo 3 (padding dropped and restored)"
    (each [n [0 1 2 3 4 5]]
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
            (.then (fn [t]
                     (is (= text t))
                     (let [^js st (share/last-decode)]
                       (is (= "ok" (.-outcome st)))
                       (is (= (count text) (.-inflated st)) "the bytes inflated are counted (the maze is ASCII)"))))
            (.catch (fn [e] (is false (str e))))
            (.finally done))))))

(defn- refusal
  "A promise of [problem message inflated] of `(share/decode s opts)`'s
  rejection, or of [:decoded text] when it decodes."
  ([s] (refusal s {}))
  ([s opts]
   (-> (share/decode s opts)
       (.then (fn [t] [:decoded t])
              (fn [e] [(:problem (ex-data e)) (ex-message e) (:inflated (ex-data e))])))))

(deftest each-bad-link-says-what-is-wrong
  (if-not (share/supported?)
    (is false "CompressionStream with deflate-raw is missing")
    (async done
      (-> (js/Promise.all
           #js [(refusal (.repeat "A" (inc share/max-link-chars)))
                (refusal "")
                (refusal "not!base64")
                (refusal "AAAAA")
                ;; the compressed map less its last 3 bytes: the stream
                ;; ends early
                (-> (share/encode "#@.#\n#..#\n####") (.then #(refusal (subs % 0 (- (count %) 4)))))
                ;; the first block's type set to 3, which RFC 1951 reserves
                (-> (share/encode "#@.#\n#..#\n####")
                    (.then (fn [s] (let [bs (share/base64url->bytes s)]
                                     (aset bs 0 (bit-or (aget bs 0) 6))
                                     (refusal (share/bytes->base64url bs))))))
                ;; "#@" then 0xFF 0xFE: no UTF-8 text has those bytes
                (-> (share/encode (js/Uint8Array. #js [35 64 255 254 10])) (.then refusal))
                ;; a multi-byte sequence cut at the end
                (-> (share/encode (js/Uint8Array. #js [35 64 46 0xE2 0x82])) (.then refusal))])
          (.then (fn [results]
                   (let [[too-long empty bad-char bad-length cut altered not-utf8 cut-utf8] (vec results)]
                     (is (= ["too-long" (str (inc share/max-link-chars) " characters, longer than any link the page writes ("
                                             share/max-link-chars "): not decompressed") 0]
                            too-long))
                     (is (= ["empty" "empty: no map in it (the link is cut)" 0] empty))
                     (is (= ["not-base64url" "not base64url: \"!\" at character 4 (the link is altered)" 0] bad-char))
                     (is (= ["not-base64url" "not base64url: no base64 text is 5 characters long (the link is cut or altered)" 0]
                            bad-length))
                     (is (= ["cut" "the compressed map ends early (the link is cut)"] (take 2 cut)) (pr-str cut))
                     (is (= ["not-deflate" "not DEFLATE-compressed data (the link is altered)"] (take 2 altered))
                         (pr-str altered))
                     (is (= ["not-utf8" "the map in it is not UTF-8 text (the link is altered)"] (take 2 not-utf8))
                         (pr-str not-utf8))
                     (is (= "not-utf8" (first cut-utf8)) (pr-str cut-utf8))
                     (each [[_ m] results]
                       (is (not (re-find #"[\r\n]" m)) "one line")
                       (is (< (count m) 160) m)))))
          (.catch (fn [e] (is false (str e))))
          (.finally done)))))

(deftest decoding-stops-past-the-largest-map
  (if-not (share/supported?)
    (is false "CompressionStream with deflate-raw is missing")
    (async done
      (let [;; the largest map's text: a byte-order mark (one character,
            ;; three bytes of UTF-8), then 4096 rows of 4096 cells ended by
            ;; \r\n; and one byte more
            row (str (.repeat "." grid/max-size) "\r\n")
            one-more (str "\uFEFF" (.repeat row grid/max-size) ".")
            no-link-limit {:max-chars js/Infinity}
            ;; the same edge at a small bound: 100,000 bytes of rows
            small (.repeat (str (.repeat "." 999) "\n") 100)]
        (is (= grid/max-text-bytes share/max-map-bytes (+ 2 (dec (count one-more)))))
        (-> (share/encode small)
            (.then #(refusal % (assoc no-link-limit :max-bytes 100000)))
            (.then (fn [[what text]]
                     (is (= [:decoded small] [what text]) "exactly the bound decodes")
                     (is (= 100000 (.-inflated ^js (share/last-decode))))
                     (share/encode (str small "."))))
            (.then #(refusal % (assoc no-link-limit :max-bytes 100000)))
            (.then (fn [[problem _ inflated]]
                     (is (= "too-big" problem) "one byte more is refused")
                     (is (= 100001 inflated))
                     ;; the default bound: the largest map's text and a byte
                     (share/encode one-more)))
            (.then #(refusal % no-link-limit))
            (.then (fn [[problem msg inflated]]
                     (is (= "too-big" problem) "one byte more than the largest map is refused")
                     (is (= (str "the link's map is larger than 4096x4096 cells (more than "
                                 grid/max-text-bytes " bytes once decompressed)")
                            msg))
                     (is (< grid/max-text-bytes inflated (+ grid/max-text-bytes share/max-inflate-overshoot 1)))
                     (is (= {:outcome "too-big" :inflated inflated}
                            {:outcome (.-outcome ^js (share/last-decode)) :inflated (.-inflated ^js (share/last-decode))}))
                     ;; 1 MB of rows 5,000 cells wide, and a bound of
                     ;; 100,000 bytes: the decompressor stops past it
                     (share/encode (.repeat (str (.repeat "." 5000) "\n") 200))))
            (.then #(refusal % (assoc no-link-limit :max-bytes 100000)))
            (.then (fn [[problem _ inflated]]
                     (is (= "too-big" problem))
                     (is (< 100000 inflated (+ 100000 share/max-inflate-overshoot 1))
                         (str inflated " bytes inflated for a 100,000-byte bound"))))
            (.catch (fn [e] (is false (str e))))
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
