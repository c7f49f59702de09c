(ns raycaster.cli
  "The command line (build/cli.edn, run through script/cli.js):

      cast   --map FILE [camera options] [casting options]   one JSON object
      cast   --map FILE --rays-from FILE|- [casting options]  NDJSON, a line a ray
      render --map FILE [camera options] [casting options] --out FILE.png

  The same pure namespaces as the page (grid, cast, camera, and the frame
  plan and its executor, raycaster.render.plan and .execute, for `render`);
  options are declared and parsed in raycaster.cli.options (clojure.tools.cli,
  the settings' from the settings schema), PNGs written by pngjs. Everything that
  touches Node (files, streams, the exit code) lives here. Bad input exits
  with code 2 and one line on stderr, nothing on stdout (for --rays-from,
  which streams, nothing after the chunk before the bad line)."
  (:require [clojure.string :as str]
            [clojure.tools.cli :as cli]
            [raycaster.camera :as camera]
            [raycaster.cli.options :as options :refer [fail quoted one-line builtin-names parse-number
                                                        option-specs parse-args settings-of]]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.render.execute :as execute]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.plan :as plan]))

(def ^js fs (js/require "fs"))
(def ^js PNG
  "pngjs's PNG class (the npm package pngjs): the PNG encoder."
  (.-PNG (js/require "pngjs")))

;; ---------------------------------------------------------------------------
;; Usage

(defn- usage
  "The --help text of `command`; the option lines come from its specs."
  [command]
  (let [summary (:summary (cli/parse-opts [] (option-specs command)))
        tail (str "\n\nbuilt-in maps: " builtin-names
                  "\nBad input exits with code 2 and one line on stderr.\n")]
    (case command
      "cast" (str "usage: cast --map FILE [options]
       cast --map FILE --rays-from FILE|- [--method M] [--step S] [--max-distance D] [--doors F]

Casts one ray per column of the camera and prints one JSON object:
{\"map\":{\"width\",\"height\"},\"camera\":{\"pos\",\"angle\",\"fov\"},\"method\",\"projection\",
 \"rays\":[{\"column\",\"dir\",\"hit\",\"length\",\"distance\",\"point\",\"cell\",\"tile\",\"side\",\"steps\"}]}
With --rays-from, reads one ray per line, \"x y dx dy\" (blank lines and lines
starting with # skipped; - is stdin) and prints one JSON object per ray (NDJSON),
as a stream: memory does not grow with the batch, and each march ray is bounded
alone. A bad line stops the batch (rays of earlier lines may already be out).

options:
" summary tail)
      "render" (str "usage: render --map FILE [options] --out FILE.png

Renders the 3D view as the page does and writes it as a PNG (- for stdout).

options:
" summary tail))))

(def ^:private general-usage
  (str "usage: cast|render [options]   (cast --help, render --help for details)\n"))

(def ^:private camera-options
  "The options that place the camera (not allowed with --rays-from)."
  [:pos :angle :fov :rays :projection])

;; ---------------------------------------------------------------------------
;; Maps

(def ^:private read-chunk
  "Bytes of a map file read at a time."
  (* 64 1024))

(defn- read-bounded
  "The bytes (a Buffer) of the file at `path`, but at most `limit` + 1 of
  them: read `read-chunk` bytes at a time through a file descriptor, so a
  file longer than `limit` bytes gives `limit` + 1 bytes, whatever its
  size, and is never read whole. Throws as fs does (ENOENT, EISDIR, ...)."
  [path limit]
  (let [fd (.openSync fs path "r")]
    (try
      (loop [parts #js [] total 0]
        (let [want (min read-chunk (- (inc limit) total))
              ^js buf (when (pos? want) (js/Buffer.allocUnsafe want))
              k (if buf (.readSync fs fd buf 0 want nil) 0)]
          (if (zero? k)
            (js/Buffer.concat parts total)
            ;; deliberate mutation: collecting the chunks read
            (do (.push parts (.subarray buf 0 k))
                (recur parts (+ total k))))))
      (finally (.closeSync fs fd)))))

(defn load-map
  "The grid of `--map` value `spec`: a file path, else a built-in map name.
  A file longer than the largest map's text (grid/max-text-bytes) is
  refused once that many bytes and one more are read."
  [spec]
  (let [^js bs (try (read-bounded spec grid/max-text-bytes)
                    (catch :default e
                      (or (when (= "ENOENT" (.-code ^js e)) (some-> (maps/text spec) js/Buffer.from))
                          (fail (str "--map: cannot read " (quoted spec) " ("
                                     (one-line (.-message ^js e)) "); built-in maps: "
                                     builtin-names)))))
        n (.-length bs)]
    (when (> n grid/max-text-bytes)
      ;; named as a parse error names it (`FILE:LINE:COLUMN: problem`)
      (fail (str spec ": larger than the largest map (" grid/max-size "x" grid/max-size
                 " cells: at most " grid/max-text-bytes " bytes); refused after reading " n " bytes")))
    (try (grid/parse (.toString bs "utf8") spec)
         (catch ExceptionInfo e (fail (one-line (ex-message e)))))))

;; ---------------------------------------------------------------------------
;; Options

(defn- casting
  "The checked casting options of `opts`, parsed options of `command`
  ({:method :step :max-distance})."
  [command opts]
  (let [st (settings-of command opts)
        o {:method (:method st)
           :step (:step st)
           :max-distance (:max-distance opts js/Infinity)}]
    (try (cast/check-options o)
         (catch ExceptionInfo e
           (fail (str "--" (name (:option (ex-data e) "option")) ": " (ex-message e)))))))

(defn- position
  "The camera position of `opts` on `grid`: --pos, else the map's start."
  [opts grid]
  (let [[x y :as p]
        (if-let [s (:pos opts)]
          (let [parts (str/split s #"," -1)
                xy (when (= 2 (count parts)) (mapv parse-number parts))]
            (if (and xy (every? some? xy))
              xy
              (fail (str "--pos: expected X,Y numbers, got " (quoted s)))))
          (grid/start-position grid))]
    (when-let [problem (grid/position-problem grid x y)]
      (fail (str "--pos: " problem)))
    p))

(defn- view
  "The camera and projection of `opts` (parsed options of `command`) on `grid`."
  [command opts grid]
  (let [st (settings-of command opts)]
    {:camera {:pos (position opts grid)
              :angle (:angle opts 0)
              :fov (:fov st)}
     :projection (:projection st)}))

;; ---------------------------------------------------------------------------
;; Output

(defn- out! [s] (.write js/process.stdout s))

(defn- num
  "A number for JSON; never NaN or infinite (those become null)."
  [x]
  (when (and (number? x) (js/isFinite x)) x))

(defn- pair [[a b]] (when (some? a) #js [(num a) (num b)]))

(defn- ray-json
  "The JSON object of a ray map of `raycaster.cast/read-ray`; with a
  `column` when one is given."
  [{:keys [hit? length distance dir point cell tile side steps]} column]
  (let [o #js {}]
    (when column (aset o "column" column))
    (doto o
      (aset "dir" (pair dir))
      (aset "hit" (boolean hit?))
      (aset "length" (num length))
      (aset "distance" (num distance))
      (aset "point" (pair point))
      (aset "cell" (pair cell))
      (aset "tile" (when hit? (grid/tile-char tile)))
      (aset "side" (when side (name side)))
      (aset "steps" steps))))

;; ---------------------------------------------------------------------------
;; cast

(defn- check-march!
  "Fails with a one-line error naming the option when `n` rays of `copts`
  exceed their method's limits on `grid` (raycaster.cast/check-work): a
  march of more than raycaster.cast/march-budget samples (--step), a map
  too large for fixed point (--method)."
  [n grid copts]
  (try (cast/check-work n grid copts)
       (catch ExceptionInfo e
         (fail (str "--" (name (:option (ex-data e) "method")) ": " (ex-message e))))))

(defn- cast-camera!
  [opts grid]
  (let [{:keys [camera projection]} (view "cast" opts grid)
        n (:rays opts 64)
        copts (casting "cast" opts)
        _ (check-march! n grid copts)
        rays (camera/cast-view grid camera n (assoc copts :projection projection))
        ;; a method that walks fewer rays than it answers says how many
        stats (when-let [f (:frame-stats (registry/method (:method copts)))] (f))
        j #js {"map" #js {"width" (:width grid) "height" (:height grid)}
               "camera" #js {"pos" (pair (:pos camera))
                             "angle" (:angle camera) "fov" (:fov camera)}
               "method" (name (:method copts))
               "projection" (name projection)
               "rays" (into-array (map-indexed (fn [i r] (ray-json r i)) rays))}]
    (when stats
      (unchecked-set j "walked" (:walked stats))
      (unchecked-set j "filled" (:filled stats)))
    (out! (str (js/JSON.stringify j) "\n"))))

(defn- parse-ray-line
  "The ray of line `raw` (its 1-based number `line`) of `source` on `grid`:
  a JS array [x y dx dy] (the direction as given), or nil for a blank line
  or a # comment. Throws a bad-input error `source:line: problem`."
  [raw source line grid]
  (let [bad (fn [msg] (fail (str source ":" line ": " msg)))
        _ (when (str/includes? raw "\uFEFF")
            (bad (str "byte-order mark U+FEFF at column " (inc (.indexOf raw "\uFEFF"))
                      " (one is allowed only at the start of the stream)")))
        trimmed (.trim raw)]
    (when-not (or (= "" trimmed) (str/starts-with? trimmed "#"))
      (let [fields (.split trimmed #"\s+")
            _ (when-not (= 4 (.-length fields))
                (bad (str "expected 4 numbers \"x y dx dy\", got "
                          (.-length fields) " field" (when (not= 1 (.-length fields)) "s")
                          " in " (quoted trimmed))))
            [x y ddx ddy] (mapv (fn [f] (or (parse-number f)
                                            (bad (str "expected a number, got " (quoted f)))))
                                fields)
            _ (when-let [p (grid/position-problem grid x y)] (bad p))
            [ux uy] (try (cast/check-direction [ddx ddy])
                         (catch ExceptionInfo e (bad (ex-message e))))]
        #js [x y ux uy]))))

(def ^:private ray-chunk
  "Rays of a --rays-from batch read, checked, cast and written together:
  the memory a batch holds, whatever its length."
  4096)

(defn- ray-caster
  "A --rays-from batch on `grid` with checked casting options `copts`, one
  chunk of `ray-chunk` rays at a time: returns {:add! :flush!}. `add!`
  takes a ray (a JS array [x y dx dy]) and, when the chunk is full, casts
  it and returns its NDJSON text (a line a ray); `flush!` does the same
  for the rays left (nil when none)."
  [grid {:keys [method step max-distance]}]
  (let [^cast/RayBuffer b (cast/ray-buffer ray-chunk)
        ox (js/Float64Array. ray-chunk) oy (js/Float64Array. ray-chunk)
        n (volatile! 0)
        flush! (fn []
                 (let [k @n lines (array)]
                   (when (pos? k)
                     ;; deliberate mutation: the chunk's buffers, reused
                     (dotimes [i k]
                       (cast/cast-into! b i grid (aget ox i) (aget oy i) method step max-distance)
                       (aset (.-dist b) i (aget (.-len b) i))
                       (.push lines (js/JSON.stringify (ray-json (cast/read-ray b i) nil))))
                     (vreset! n 0)
                     (str (.join lines "\n") "\n"))))]
    {:add! (fn [^js ray]
             (let [i @n]
               (aset ox i (aget ray 0)) (aset oy i (aget ray 1))
               (aset (.-dir-x b) i (aget ray 2)) (aset (.-dir-y b) i (aget ray 3))
               (vreset! n (inc i))
               (when (== (inc i) ray-chunk) (flush!))))
     :flush! flush!}))

(defn- stream-rays!
  "Casts the rays read from the readable stream `in` (text; named `source`
  in errors) on `grid` and writes one NDJSON line per ray to stdout, as a
  stream: lines are checked as they come, cast and written a chunk
  (`ray-chunk` rays) at a time, and reading pauses while stdout is
  backed up, so a batch takes time in proportion to its length and memory
  that does not grow with it. Each march ray is bounded alone (a batch is
  not one request). A bad line stops the batch with `source:line: problem`
  (rays of earlier chunks are already out). Calls `k` once: with nil at the
  end, else with the error."
  [^js in source grid copts k]
  (check-march! 1 grid copts)
  (let [{:keys [add! flush!]} (ray-caster grid copts)
        ^js stdout js/process.stdout
        line (volatile! 0)
        parts (array)                  ; the pieces of the line not yet ended
        start? (volatile! true)
        done? (volatile! false)
        finish (fn [e]
                 (when-not @done?
                   (vreset! done? true)
                   (when e (.destroy in))
                   (k e)))
        emit! (fn [text]
                (when (and text (not (.write stdout text)))
                  ;; stdout is backed up: read on when it has drained
                  (.pause in)
                  (.once stdout "drain" #(when-not @done? (.resume in)))))
        take-line! (fn [raw]
                     (when-let [ray (parse-ray-line raw source (vswap! line inc) grid)]
                       (emit! (add! ray))))]
    (.setEncoding in "utf8")
    (.on in "data"
         (fn [^string piece]
           (when-not @done?
             (try
               (let [;; a byte-order mark is skipped at the very start, as
                     ;; raycaster.grid/parse does for a map; anywhere else it is an error
                     piece (if (and @start? (str/starts-with? piece "\uFEFF")) (subs piece 1) piece)]
                 (vreset! start? false)
                 (if (neg? (.indexOf piece "\n"))
                   (.push parts piece)
                   (let [lines (.split piece "\n")
                         last-i (dec (.-length lines))]
                     (.push parts (aget lines 0))
                     (take-line! (.join parts ""))
                     (set! (.-length parts) 0)
                     (loop [i 1]
                       (when (< i last-i)
                         (take-line! (aget lines i))
                         (recur (inc i))))
                     (when (pos? last-i) (.push parts (aget lines last-i))))))
               (catch :default e (finish e))))))
    (.on in "error"
         (fn [^js e]
           (finish (ex-info (str "--rays-from: cannot read " (if (= source "<stdin>") "stdin" (quoted source))
                                 " (" (one-line (.-message e)) ")")
                            {::bad-input true}))))
    (.on in "end"
         (fn []
           (when-not @done?
             (try
               (take-line! (.join parts ""))
               (emit! (flush!))
               (finish nil)
               (catch :default e (finish e))))))))

(defn- with-doors
  "`grid` with every door's open fraction set to `--doors` (0 closed to 1
  open) when given, else as loaded (closed)."
  [grid opts]
  (if-let [f (:doors opts)]
    (door/with-open-fractions grid (constantly f))
    grid))

(defn- run-cast
  "Runs `cast`; calls `k` with nothing when done (maybe asynchronously, when
  reading rays) or with the error that stopped it."
  [opts k]
  (let [grid (with-doors (load-map (or (:map opts) (fail (str "--map: missing (a map file or a built-in map: "
                                                                   builtin-names ")"))))
               opts)]
    (if-let [from (:rays-from opts)]
      (do (when-let [o (first (filter #(contains? opts %) (sort camera-options)))]
            (fail (str "--rays-from: cannot be combined with --" (name o)
                       " (each line gives a ray's origin and direction)")))
          (let [copts (casting "cast" opts)]
            (if (= from "-")
              (stream-rays! js/process.stdin "<stdin>" grid copts k)
              (stream-rays! (.createReadStream fs from) from grid copts k))))
      (do (cast-camera! opts grid)
          (k nil)))))

;; ---------------------------------------------------------------------------
;; render

(def ^:private png-options
  "pngjs options: 8-bit RGBA, filter type 0 (None) on every row and zlib's
  default level and strategy. Our flat-shaded frames then take a fraction of
  the time pngjs's defaults (adaptive filters, level 9, RLE) take, for a
  file up to twice as large; `npm run bench:png` measures every variant."
  #js {:colorType 6 :inputColorType 6 :bitDepth 8 :filterType 0
       :deflateLevel 6 :deflateStrategy 0})

(def max-pixels
  "Largest image the renderer accepts, in pixels (256 MiB of RGBA)."
  (* 8192 8192))

(defn- run-render
  [opts k]
  (let [grid (with-doors (load-map (or (:map opts) (fail (str "--map: missing (a map file or a built-in map: "
                                                                   builtin-names ")"))))
               opts)
        out (or (:out opts) (fail "--out: missing (the PNG file to write, - for stdout)"))
        {:keys [camera projection]} (view "render" opts grid)
        copts (casting "render" opts)
        st (settings-of "render" opts)
        w (:width opts 640)
        h (:height opts 400)
        _ (when (> (* w h) max-pixels)
            (fail (str "--width, --height: " w "x" h " is " (* w h) " pixels, more than "
                       max-pixels)))
        ;; the render scale: the frame is drawn at sw x sh and upscaled, as
        ;; the page's canvas does
        pct (:scale st)
        sw (max 1 (js/Math.round (/ (* w pct) 100)))
        sh (max 1 (js/Math.round (/ (* h pct) 100)))
        n (if-let [n (:rays opts)]
            (cond (> n w) (fail (str "--rays: " n " is more than --width " w))
                  (> n sw) (fail (str "--rays: " n " is more than the " sw " columns drawn at --scale " pct))
                  :else n)
            sw)
        _ (check-march! n grid copts)
        ;; the frame plan the page's frames are drawn from (raycaster.render.plan):
        ;; no meter, no overlays; the minimap when asked
        p (plan/plan (assoc copts :grid grid :camera camera :projection projection :width sw :height sh
                            :rays n :settings st
                            :minimap (when (:minimap opts) {:max-lines 128 :min-cell 1})))
        {:keys [fb] :as bufs} (execute/buffers p nil)]
    (execute/cast! p bufs)
    (execute/draw! p bufs {})
    (let [^js img (PNG. #js {:width w :height h})
          ^pixels/Framebuffer fb (if (= [sw sh] [w h]) fb (pixels/upscale fb w h))
          _ (.set (.-data img) (.-bytes fb))
          bytes (.write (.-sync PNG) img png-options)]
      (if (= out "-")
        (.write js/process.stdout bytes)
        (try (.writeFileSync fs out bytes)
             (catch :default e
               (fail (str "--out: cannot write " (quoted out) " ("
                          (one-line (.-message ^js e)) ")"))))))
    (k nil)))

;; ---------------------------------------------------------------------------
;; Entry point

(defn- finish!
  "Reports `e` (nil on success) for `command`: bad input exits 2, anything
  else is a bug and exits 1. Either way one line on stderr."
  [command e]
  (when e
    (let [bad? (::bad-input (ex-data e))]
      (.write js/process.stderr
              (str command ": " (when-not bad? "internal error: ")
                   (one-line (or (ex-message e) (str e))) "\n"))
      (set! (.-exitCode js/process) (if bad? 2 1)))))

(defn run
  "Runs the CLI on `args` (strings, the command first)."
  [args]
  (let [[command & args] args]
    (cond
      (contains? #{"help" "--help" "-h"} command)
      (out! (str general-usage "\n" (usage "cast") "\n" (usage "render")))

      (contains? option-specs command)
      (let [done (fn [e] (finish! command e))]
        (try
          (let [opts (parse-args command args)]
            (if (:help opts)
              (out! (usage command))
              ((if (= command "cast") run-cast run-render) opts done)))
          (catch :default e (done e))))

      :else
      (do (.write js/process.stderr
                  (if command
                    (str "raycaster: unknown command " (quoted command) "; expected cast or render\n")
                    general-usage))
          (set! (.-exitCode js/process) 2)))))

(defn -main [& args]
  ;; `cast ... | head` closes the pipe early: stop quietly
  (.on js/process.stdout "error"
       (fn [^js e]
         (if (= "EPIPE" (.-code e))
           (.exit js/process 0)
           (do (.write js/process.stderr (str "raycaster: stdout: " (.-message e) "\n"))
               (.exit js/process 1)))))
  (run (vec args)))

(set! *main-cli-fn* -main)
