(ns raycaster.share
  "A map in a link: map text compressed with raw DEFLATE (the browser's
  CompressionStream, RFC 1951) and written in base64url (RFC 4648 section
  5, no padding), so an uploaded or edited map travels in the URL
  fragment. Both directions are asynchronous (they return promises) and
  run off the frame: the page asks for an encoding and writes the link
  once it is there (raycaster.main/write-url!).")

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

(defn- through
  "A promise of the bytes of Uint8Array `bs` piped through transform
  stream `ts`."
  [^js bs ^js ts]
  (let [^js w (.getWriter (.-writable ts))
        ignore (fn [_] nil)]
    ;; a bad input fails the read side below; the write side's promises
    ;; fail with it and are only caught here (else: unhandled rejections)
    (.catch (.write w bs) ignore)
    (.catch (.close w) ignore)
    (-> (js/Response. (.-readable ts)) (.arrayBuffer) (.then #(js/Uint8Array. %)))))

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

(defn decode
  "A promise of the map text encoded by `encode` in `s`; it rejects with an
  error saying what is wrong when `s` is not base64url or not raw DEFLATE
  of UTF-8 text."
  [s]
  (if-let [bs (base64url->bytes s)]
    (-> (through bs (js/DecompressionStream. "deflate-raw"))
        (.then #(.decode (js/TextDecoder. "utf-8" #js {:fatal true}) %))
        (.catch (fn [_] (js/Promise.reject (js/Error. "not a compressed map (the link is cut or altered)")))))
    (js/Promise.reject (js/Error. "not base64url text (the link is cut or altered)"))))
