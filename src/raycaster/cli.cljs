(ns raycaster.cli
  "The command line (build/cli.edn, run through script/cli.js):

      cast   --map FILE [camera options] [casting options]   one JSON object
      cast   --map FILE --rays-from FILE|- [casting options]  NDJSON, a line a ray
      render --map FILE [camera options] [casting options] --out FILE.png

  The same pure namespaces as the page (grid, cast, camera, render); options
  are parsed by clojure.tools.cli, PNGs written by pngjs. Everything that
  touches Node (files, streams, the exit code) lives here. Bad input exits
  with code 2 and one line on stderr, nothing on stdout (for --rays-from,
  which streams, nothing after the chunk before the bad line)."
  (:require [clojure.string :as str]
            [clojure.tools.cli :as cli]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.view :as view]))

(def ^js fs (js/require "fs"))
(def ^js PNG
  "pngjs's PNG class (the npm package pngjs): the PNG encoder."
  (.-PNG (js/require "pngjs")))

;; ---------------------------------------------------------------------------
;; Errors

(defn- fail
  "Throws a bad-input error: the CLI prints `command: msg` and exits 2."
  [msg]
  (throw (ex-info msg {::bad-input true})))

(def ^:private quote-limit
  "The most characters of a rejected input an error message quotes."
  40)

(defn- quoted
  "`s` as a JSON string for a message, cut to its first `quote-limit`
  characters (and its length said) when longer: an error stays one short
  line whatever the input."
  [s]
  (let [s (str s) n (count s)]
    (if (> n quote-limit)
      (str (js/JSON.stringify (subs s 0 quote-limit)) "... (" n " characters)")
      (js/JSON.stringify s))))

(defn- one-line [s] (str/replace (str s) #"\s*[\r\n]+\s*" " "))

(def ^:private builtin-names (str/join ", " (map first maps/builtin)))

;; ---------------------------------------------------------------------------
;; Options, declared for clojure.tools.cli: each spec parses and checks its
;; own value; checks that need the map or another option come after parsing.

(def ^:private number-re #"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")

(defn parse-number
  "The finite number `s` spells (decimal, optional exponent), else nil."
  [s]
  (let [s (str/trim s)]
    (when (re-matches number-re s)
      (let [n (js/Number s)]
        (when (js/isFinite n) n)))))

(defn- bad-value
  "Throws from a `:parse-fn`: tools.cli turns it into that option's error,
  which `error-line` rewrites as `--option: msg`."
  [msg]
  (throw (js/Error. msg)))

(defn- value
  "A `:parse-fn` that rejects an option name where a value should be (so
  `--map --rays 5` says --map lacks its value; `--angle -90` and
  `--rays-from -` still take theirs), then applies `f` to the string."
  [f]
  (fn [s]
    (if (or (str/starts-with? s "--") (= s "-h"))
      (bad-value "missing value")
      (f s))))

(def ^:private a-number
  (value #(or (parse-number %) (bad-value (str "expected a number, got " (quoted %))))))

(def ^:private a-whole-number
  (value #(if (re-matches #"\s*\+?\d+\s*" %)
            (js/parseInt % 10)
            (bad-value (str "expected a whole number, got " (quoted %))))))

(defn- in-range
  "`:validate` pairs for a whole number in [lo, hi]."
  [lo hi]
  [#(>= % lo) #(str % " is too small (at least " lo ")")
   #(<= % hi) #(str % " is too large (at most " hi ")")])

(defn- one-of
  "A `:parse-fn` for option `nm` whose value names one of `choices` (keywords)."
  [nm choices]
  (value #(let [k (keyword %)]
            (if (some #{k} choices)
              k
              (bad-value (str "unknown " nm " " (quoted %) "; expected one of "
                              (str/join ", " (map name choices))))))))

(defn- once
  "`:assoc-fn` of every option: a second occurrence is noted in `::twice`
  (reported after parsing) instead of replacing the first."
  [m k v]
  (if (contains? m k) (update m ::twice #(or % k)) (assoc m k v)))

(defn- opt
  "An option spec vector with `once` as its assoc-fn."
  [& spec]
  (into (vec spec) [:assoc-fn once]))

(def ^:private map-spec
  (opt nil "--map FILE|NAME" "map file, or a built-in map name (required)" :parse-fn (value identity)))

(def ^:private camera-specs
  [(opt nil "--pos X,Y" "camera position in map units (default: the map's start)"
        :parse-fn (value identity))
   (opt nil "--angle DEG" "view direction, 0 = +x, 90 = +y (default 0)" :parse-fn a-number)
   (opt nil "--fov DEG" "horizontal field of view, 0 < DEG < 180 (default 66)" :parse-fn a-number
        :validate [#(< 0 % 180) #(str % " is not between 0 and 180 (exclusive)")])
   (opt nil "--projection P" (str (str/join " | " (map name camera/projections)) " (default fan)")
        :parse-fn (one-of "projection" camera/projections))])

(def ^:private casting-specs
  [(opt nil "--method M" (str (str/join " | " (map name cast/methods)) " (default " (name registry/default-method) ")") :parse-fn (one-of "method" cast/methods))
   (opt nil "--step S" "march step in map units, >= 1e-6 (default 0.01)" :parse-fn a-number)
   (opt nil "--max-distance D" "rays longer than D map units miss (default: none)" :parse-fn a-number)])

(def ^:private help-spec (opt "-h" "--help" "this text"))

(def option-specs
  "Per command, the clojure.tools.cli option specs."
  {"cast" (-> [map-spec]
              (into camera-specs)
              (into casting-specs)
              (into [(opt nil "--rays N" "number of rays, 1 to 100000 (default 64)"
                          :parse-fn a-whole-number :validate (in-range 1 100000))
                     (opt nil "--rays-from FILE|-" "rays to cast instead of the camera's"
                          :parse-fn (value identity))
                     help-spec]))
   "render" (-> [map-spec]
                (into camera-specs)
                (into casting-specs)
                (into [(opt nil "--width W" "image width in pixels, 1 to 16384 (default 640)"
                            :parse-fn a-whole-number :validate (in-range 1 16384))
                       (opt nil "--height H" "image height in pixels, 1 to 16384 (default 400)"
                            :parse-fn a-whole-number :validate (in-range 1 16384))
                       (opt nil "--rays N" "rays, 1 to W (default W: one per column)"
                            :parse-fn a-whole-number :validate (in-range 1 16384))
                       (opt nil "--textures on|off" "textured walls, or flat colours (default on)"
                            :parse-fn (one-of "textures" [:on :off]))
                       (opt nil "--floor F" "textured | flat floor and ceiling (default textured)"
                            :parse-fn (one-of "floor" [:textured :flat]))
                       (opt nil "--scale P" "render scale, percent, 25 to 100: draw at P % of W x H, upscaled (default 100)"
                            :parse-fn a-whole-number :validate (in-range 25 100))
                       (opt nil "--minimap" "draw the top-down map with the rays in the corner")
                       (opt nil "--out FILE" "the PNG file to write, - for stdout (required)"
                            :parse-fn (value identity))
                       help-spec]))})

(defn- error-line
  "Our one-line form of a tools.cli error message `e` for `command`:
  `--option: problem`, or `unknown option \"--x\"; see cast --help`."
  [command e]
  (or (when-let [[_ o] (re-matches #"Unknown option: (\".*\")" e)]
        (str "unknown option " o "; see " command " --help"))
      (when-let [[_ o] (re-matches #"Missing required argument for \"(-[^\s\"]+).*" e)]
        (str o ": missing value"))
      ;; "Failed to validate \"--rays 0\": msg", "Error while parsing option
      ;; \"--rays x\": Error: msg" (the quoted part is pr-str'd: \" inside)
      (when-let [[_ o msg] (re-matches #"(?:Failed to validate|Error while parsing option) \"(-[^\s\"]+)(?:[^\"\\]|\\.)*\": (?:Error: )?(.*)" e)]
        (str o ": " msg))
      e))

(defn parse-args
  "The options of `args` for `command` (a key of `option-specs`) parsed by
  clojure.tools.cli: a map of option keyword to its parsed value, flags to
  true. Throws a bad-input error on an unknown option, a missing or bad
  value, an option given twice or a stray argument."
  [command args]
  (let [specs (option-specs command)
        flags (set (keep #(when-not (str/includes? (second %) " ") (second %)) specs))
        flag= (some #(when-let [[_ f] (re-matches #"(--[^=]+)=.*" %)] (when (flags f) f)) args)
        {:keys [options arguments errors]} (cli/parse-opts args specs)]
    (cond
      flag= (fail (str flag= ": takes no value"))
      (seq errors) (fail (one-line (error-line command (first errors))))
      (::twice options) (fail (str "--" (name (::twice options)) ": given twice"))
      (seq arguments) (fail (str "unexpected argument " (quoted (first arguments))
                                 " (options start with --)"))
      :else options)))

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
       cast --map FILE --rays-from FILE|- [--method M] [--step S] [--max-distance D]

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

(defn load-map
  "The grid of `--map` value `spec`: a file path, else a built-in map name."
  [spec]
  (let [text (try (.readFileSync fs spec "utf8")
                  (catch :default e
                    (or (when (= "ENOENT" (.-code ^js e)) (maps/text spec))
                        (fail (str "--map: cannot read " (quoted spec) " ("
                                   (one-line (.-message ^js e)) "); built-in maps: "
                                   builtin-names)))))]
    (try (grid/parse text spec)
         (catch ExceptionInfo e (fail (one-line (ex-message e)))))))

;; ---------------------------------------------------------------------------
;; Options

(defn- casting
  "The checked casting options of `opts` ({:method :step :max-distance})."
  [opts]
  (let [o {:method (:method opts registry/default-method)
           :step (:step opts 0.01)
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
  "The camera and projection of `opts` on `grid`."
  [opts grid]
  {:camera {:pos (position opts grid)
            :angle (:angle opts 0)
            :fov (:fov opts 66)}
   :projection (:projection opts :fan)})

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
  (let [{:keys [camera projection]} (view opts grid)
        n (:rays opts 64)
        copts (casting opts)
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

(defn- run-cast
  "Runs `cast`; calls `k` with nothing when done (maybe asynchronously, when
  reading rays) or with the error that stopped it."
  [opts k]
  (let [grid (load-map (or (:map opts) (fail (str "--map: missing (a map file or a built-in map: "
                                                       builtin-names ")"))))]
    (if-let [from (:rays-from opts)]
      (do (when-let [o (first (filter #(contains? opts %) (sort camera-options)))]
            (fail (str "--rays-from: cannot be combined with --" (name o)
                       " (each line gives a ray's origin and direction)")))
          (let [copts (casting opts)]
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
  (let [grid (load-map (or (:map opts) (fail (str "--map: missing (a map file or a built-in map: "
                                                       builtin-names ")"))))
        out (or (:out opts) (fail "--out: missing (the PNG file to write, - for stdout)"))
        {:keys [camera projection]} (view opts grid)
        copts (casting opts)
        w (:width opts 640)
        h (:height opts 400)
        _ (when (> (* w h) max-pixels)
            (fail (str "--width, --height: " w "x" h " is " (* w h) " pixels, more than "
                       max-pixels)))
        ;; the render scale: the frame is drawn at sw x sh and upscaled, as
        ;; the page's canvas does
        pct (:scale opts 100)
        sw (max 1 (js/Math.round (/ (* w pct) 100)))
        sh (max 1 (js/Math.round (/ (* h pct) 100)))
        n (if-let [n (:rays opts)]
            (cond (> n w) (fail (str "--rays: " n " is more than --width " w))
                  (> n sw) (fail (str "--rays: " n " is more than the " sw " columns drawn at --scale " pct))
                  :else n)
            sw)
        _ (check-march! n grid copts)
        fb (pixels/framebuffer sw sh)
        rays (cast/ray-buffer n)
        ;; the floor follows one direction per pixel column, as in the page
        cols (if (= n sw) rays (camera/aim! (cast/ray-buffer sw) camera projection))]
    (camera/cast-view! rays grid camera projection copts)
    (view/draw-view! fb rays {:textured-walls? (not= :off (:textures opts))
                                :textured-floor? (not= :flat (:floor opts))
                                :origin (:pos camera) :columns cols})
    (when (:minimap opts)
      (minimap/draw-minimap! fb grid rays (:pos camera)))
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
