(ns raycaster.share
  "A map in a link: map text compressed with raw DEFLATE (the browser's
  CompressionStream, RFC 1951) and written in base64url (RFC 4648 section
  5, no padding), so an uploaded or edited map travels in the URL
  fragment. Both directions are asynchronous (they return promises) and
  run off the frame: the page asks for an encoding and writes the link
  once it is there (raycaster.main/write-url!).

  A link is untrusted: `decode` refuses a text longer than the page ever
  writes before inflating it, and stops inflating once the bytes pass the
  largest map the page accepts, so no link makes the page hold more."
  (:require [raycaster.grid :as grid]))

(def max-link-chars
  "The longest encoded map a link carries, characters of base64url (about
  24 KiB of compressed map: a few hundred thousand cells of a typical
  map). Past it the link keeps the settings and not the map, and the page
  says so."
  32768)

(defn bytes->base64url
  "The base64url text (no padding) of the bytes of Uint8Array `bs`."
  [^js bs]
  (let [n (.-length bs)
        ;; String.fromCharCode in chunks: one call per byte would be slow,
        ;; one call for all of them overflows the argument stack
        chunk 8192
        parts (loop [i 0 acc #js []]
                (if (< i n)
                  (do (.push acc (.apply js/String.fromCharCode nil (.subarray bs i (min n (+ i chunk)))))
                      (recur (+ i chunk) acc))
                  acc))]
    (-> (js/btoa (.join parts ""))
        (.replace (js/RegExp. "\\+" "g") "-")
        (.replace (js/RegExp. "/" "g") "_")
        (.replace (js/RegExp. "=+$") ""))))

(defn base64url->bytes
  "The bytes (Uint8Array) base64url text `s` spells (padding optional), or
  nil when it is not base64url."
  [s]
  (when (and (string? s) (re-matches #"[A-Za-z0-9_-]*" s) (not= 1 (mod (count s) 4)))
    (let [b (-> s (.replace (js/RegExp. "-" "g") "+") (.replace (js/RegExp. "_" "g") "/"))
          bin (js/atob (str b (subs "===" 0 (mod (- 4 (mod (count b) 4)) 4))))
          out (js/Uint8Array. (.-length bin))]
      ;; deliberate mutation: filling the fresh array
      (dotimes [i (.-length bin)] (aset out i (.charCodeAt bin i)))
      out)))

(defn supported?
  "True when this browser (or Node) has CompressionStream with raw DEFLATE."
  []
  (and (exists? js/CompressionStream) (exists? js/DecompressionStream)))

(def ^:private encode-chunk
  "Bytes of map text handed to the compressor at a time: compressing is
  synchronous in the browser, so a whole big map at once stalls the page
  (a 4096x4096 map is 16 MB); 64 KiB, as the page's map pieces
  (raycaster.main/piece-bytes)."
  (* 64 1024))

(defn encode-pieces
  "A promise of the bytes that `(piece i)` gives, read in order, as
  base64url of their raw-DEFLATE bytes; or of nil once the compressed bytes
  pass `limit` characters of base64url, the rest then neither asked for
  nor compressed. `(piece i)` is a Uint8Array and the index of the next
  piece, or nil past the end (the first piece is `(piece 0)`); one piece
  goes to the compressor a task (setTimeout between them), so no frame
  waits for all of them, and a producer that writes its pieces on demand
  never holds the whole text."
  [piece limit]
  (let [^js cs (js/CompressionStream. "deflate-raw")
        ^js w (.getWriter (.-writable cs))
        ^js r (.getReader (.-readable cs))
        max-bytes (* 3 (js/Math.ceil (/ limit 4)))
        parts #js []
        size (volatile! 0)
        over? (volatile! false)
        ignore (fn [_] nil)]
    (letfn [(feed [i]
              (if @over?
                nil
                (if-let [[bs next-i] (piece i)]
                  (-> (.write w bs)
                      (.then #(js/setTimeout (fn [] (feed next-i)) 0) ignore))
                  (.catch (.close w) ignore))))
            (drain []
              (-> (.read r)
                  (.then (fn [^js res]
                           (if (.-done res)
                             (let [out (js/Uint8Array. @size)]
                               ;; deliberate mutation: joining the compressed parts
                               (reduce (fn [at ^js p] (.set out p at) (+ at (.-length p))) 0 parts)
                               (bytes->base64url out))
                             (do (.push parts (.-value res))
                                 (vswap! size + (.-length (.-value res)))
                                 (if (> @size max-bytes)
                                   (do (vreset! over? true)
                                       (.catch (.cancel r) ignore)
                                       (.catch (.abort w) ignore)
                                       nil)
                                   (drain))))))))]
      (feed 0)
      (drain))))

(defn encode
  "A promise of map text `text` (a string, or its UTF-8 bytes as a
  Uint8Array) as base64url of its raw-DEFLATE bytes; or of nil once the
  compressed bytes pass `limit` characters of base64url (default: no
  limit), the rest then not compressed. The text goes to the compressor
  `encode-chunk` bytes a task (see `encode-pieces`)."
  ([text] (encode text js/Infinity))
  ([text limit]
   (let [str? (string? text)
         ^js enc (js/TextEncoder.)
         n (.-length text)]
     ;; the piece [i, end) of the text as bytes: a string is encoded a piece
     ;; at a time, never splitting a surrogate pair
     (encode-pieces
      (fn [i]
        (when (< i n)
          (let [end (min n (+ i encode-chunk))]
            (if str?
              (let [end (if (and (< end n) (<= 0xD800 (.charCodeAt text (dec end)) 0xDBFF)) (inc end) end)]
                [(.encode enc (.substring text i end)) end])
              [(.subarray text i end) end]))))
      limit))))

(def max-map-bytes
  "The most bytes `decode` inflates before it gives up: the largest map
  text the page accepts (raycaster.grid/max-text-bytes)."
  grid/max-text-bytes)

(def ^:private inflate-piece
  "Compressed bytes handed to the decompressor at a time. The decompressor
  runs a piece when the reader asks for more, so at most one piece's output
  is inflated past what `decode` has read: DEFLATE inflates at most about
  1032:1 (a 258-byte match in two bits, RFC 1951 section 3.2.5), so about
  1 MiB a piece."
  1024)

(def max-inflate-overshoot
  "An upper bound on the bytes `decode` reads past `max-map-bytes` before
  it stops (one read of the decompressor's output, itself at most one
  piece's inflation): 1032 bytes per compressed byte of `inflate-piece`."
  (* 1032 inflate-piece))

(def ^:private yield-bytes
  "Inflated bytes `decode` reads between two tasks (a setTimeout between
  them), so the page draws frames while a big map decompresses."
  (* 512 1024))

(defonce ^:private last-stats
  ;; what the last `decode` did, for `last-decode` (tests read it)
  (atom nil))

(defn ^:export last-decode
  "What the last `decode` did, as JS {chars, inflated, outcome}: the
  characters of its text, the inflated bytes it read from the
  decompressor, and how it ended (\"ok\", \"too-long\", \"empty\",
  \"not-base64url\", \"not-deflate\", \"cut\", \"not-utf8\", \"too-big\"),
  or null before the first; `outcome` is \"reading\" while it runs."
  []
  (clj->js @last-stats))

(defn- base64url-problem
  "Why text `s` is not base64url, or nil when it is: its first character
  that is not one (quoted, with its place) or a length no base64 text has."
  [s]
  (let [i (.search s #"[^A-Za-z0-9_-]")]
    (cond
      (>= i 0) (str "not base64url: " (js/JSON.stringify (.charAt s i)) " at character " (inc i)
                    " (the link is altered)")
      (= 1 (mod (count s) 4)) (str "not base64url: no base64 text is " (count s)
                                   " characters long (the link is cut or altered)"))))

(defn decode
  "A promise of the map text encoded by `encode` in `s`. It rejects, with
  an `ex-info` whose message says what is wrong in a line and whose data
  has `:problem` (a string, as `last-decode`'s outcome) and `:inflated`,
  when `s` is longer than `max-chars` characters (default
  `max-link-chars`; then nothing is decoded), empty, not base64url, not
  raw DEFLATE, cut short, not UTF-8 text, or when it inflates past
  `max-bytes` bytes (default `max-map-bytes`): the decompressor is then
  cancelled, having inflated at most `max-inflate-overshoot` bytes more.
  The compressed bytes go to the decompressor `inflate-piece` at a time
  and are inflated only as they are read; the reader yields a task every
  `yield-bytes`, so frames go on."
  ([s] (decode s {}))
  ([s {:keys [max-chars max-bytes] :or {max-chars max-link-chars max-bytes max-map-bytes}}]
   (let [n (count s)
         stats! (fn [outcome inflated] (reset! last-stats {:chars n :inflated inflated :outcome outcome}))
         fail (fn [problem inflated msg]
                (stats! problem inflated)
                (js/Promise.reject (ex-info msg {:problem problem :inflated inflated})))
         ignore (fn [_] nil)]
     (stats! "reading" 0)
     (cond
       (not (string? s)) (fail "not-base64url" 0 "not base64url: no text")
       (> n max-chars) (fail "too-long" 0 (str n " characters, longer than any link the page writes ("
                                               max-chars "): not decompressed"))
       (zero? n) (fail "empty" 0 "empty: no map in it (the link is cut)")
       :else
       (if-let [p (base64url-problem s)]
         (fail "not-base64url" 0 p)
         (let [^js bs (base64url->bytes s)
               ^js ds (js/DecompressionStream. "deflate-raw")
               ^js w (.getWriter (.-writable ds))
               ^js r (.getReader (.-readable ds))
               ;; every piece is queued at once (they are at most
               ;; `max-chars` of text); the stream transforms one only when
               ;; the reader below has taken the output of the one before.
               ;; Each write's promise says whether its piece inflated: a
               ;; failure after all did is a stream that ends early
               writes (loop [i 0 acc #js []]
                        (if (< i (.-length bs))
                          (do (.push acc (.then (.write w (.subarray bs i (+ i inflate-piece)))
                                                (constantly true) (constantly false)))
                              (recur (+ i inflate-piece) acc))
                          acc))
               _ (.catch (.close w) ignore)
               ^js text-decoder (js/TextDecoder. "utf-8" #js {:fatal true})
               parts #js []
               stop! (fn [] (.catch (.cancel r) ignore))
               not-utf8 "the map in it is not UTF-8 text (the link is altered)"]
           (letfn [(step [inflated since]
                     (-> (.read r)
                         (.then
                          (fn [^js res]
                            (if (.-done res)
                              (if-let [tail (try (.decode text-decoder) (catch :default _ nil))]
                                (do (stats! "ok" inflated)
                                    (.push parts tail)
                                    (.join parts ""))
                                (fail "not-utf8" inflated not-utf8))
                              (let [^js v (.-value res)
                                    k (.-length v)
                                    inflated (+ inflated k)]
                                (if (> inflated max-bytes)
                                  (do (stop!)
                                      (fail "too-big" inflated
                                            (str "the link's map is larger than " grid/max-size "x" grid/max-size
                                                 " cells (more than " max-bytes " bytes once decompressed)")))
                                  (if-let [t (try (.decode text-decoder v #js {:stream true})
                                                  (catch :default _ nil))]
                                    (do (.push parts t)
                                        (if (>= (+ since k) yield-bytes)
                                          (js/Promise. (fn [resolve] (js/setTimeout #(resolve (step inflated 0)) 0)))
                                          (step inflated (+ since k))))
                                    (do (stop!) (fail "not-utf8" inflated not-utf8)))))))
                          ;; the stream failed: bad data in a piece, or none
                          ;; left where the compressed map goes on. In the
                          ;; browsers a piece's write fails when its data is
                          ;; bad, and only the close when the data ends early
                          ;; (the Streams standard's transform and flush);
                          ;; Node's writes succeed once queued, but its error
                          ;; is zlib's, whose code says which (Z_BUF_ERROR:
                          ;; more input was needed)
                          (fn [^js e]
                            (-> (js/Promise.all writes)
                                (.then (fn [oks]
                                         (if (if-let [code (when (some? e) (.-code e))]
                                               (= "Z_BUF_ERROR" code)
                                               (.every oks #(true? %)))
                                           (fail "cut" inflated "the compressed map ends early (the link is cut)")
                                           (fail "not-deflate" inflated
                                                 "not DEFLATE-compressed data (the link is altered)")))))))))]
             (step 0 0))))))))
