(ns raycaster.cli
  "The command line (build/cli.edn, run through script/cli.js):

      cast   --map FILE [camera options] [casting options]   one JSON object
      cast   --map FILE --rays-from FILE|- [casting options]  NDJSON, a line a ray
      render --map FILE [camera options] [casting options] --out FILE.png

  The same pure namespaces as the page (grid, cast, camera, render) plus the
  PNG encoder; everything that touches Node (files, streams, zlib, the exit
  code) lives here. Bad input exits with code 2 and one line on stderr,
  nothing on stdout."
  (:require [clojure.string :as str]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.png :as png]
            [raycaster.render :as render]))

(def ^js fs (js/require "fs"))
(def ^js zlib (js/require "zlib"))

;; ---------------------------------------------------------------------------
;; Usage

(def ^:private builtin-names (str/join ", " (map first maps/builtin)))

(def ^:private camera-usage
  "  --map FILE|NAME      map file, or a built-in map name (required)
  --pos X,Y            camera position in map units (default: the map's start)
  --angle DEG          view direction, 0 = +x, 90 = +y (default 0)
  --fov DEG            horizontal field of view, 0 < DEG < 180 (default 66)
  --projection P       fan | plane | fisheye (default fan)
  --method M           subcell | subcell-fixed | dda | march (default dda)
  --step S             march step in map units, >= 1e-6 (default 0.01)
  --max-distance D     rays longer than D map units miss (default: none)")

(def ^:private usages
  {"cast" (str "usage: cast --map FILE [options]
       cast --map FILE --rays-from FILE|- [--method M] [--step S] [--max-distance D]

Casts one ray per column of the camera and prints one JSON object:
{\"map\":{\"width\",\"height\"},\"camera\":{\"pos\",\"angle\",\"fov\"},\"method\",\"projection\",
 \"rays\":[{\"column\",\"dir\",\"hit\",\"length\",\"distance\",\"point\",\"cell\",\"tile\",\"side\",\"steps\"}]}
With --rays-from, reads one ray per line, \"x y dx dy\" (blank lines and lines
starting with # skipped; - is stdin) and prints one JSON object per ray (NDJSON).

options:
" camera-usage "
  --rays N             number of rays, 1 to 100000 (default 64)
  --rays-from FILE|-   rays to cast instead of the camera's
  --help               this text

built-in maps: " builtin-names "
Bad input exits with code 2 and one line on stderr.\n")
   "render" (str "usage: render --map FILE [options] --out FILE.png

Renders the 3D view as the page does and writes it as a PNG (- for stdout).

options:
" camera-usage "
  --width W            image width in pixels, 1 to 16384 (default 640)
  --height H           image height in pixels, 1 to 16384 (default 400)
  --rays N             rays, 1 to W (default W: one per column)
  --minimap            draw the top-down map with the rays in the corner
  --out FILE           the PNG file to write, - for stdout (required)
  --help               this text

built-in maps: " builtin-names "
Bad input exits with code 2 and one line on stderr.\n")})

(def ^:private general-usage
  (str "usage: cast|render [options]   (cast --help, render --help for details)\n"))

;; ---------------------------------------------------------------------------
;; Errors

(defn- fail
  "Throws a bad-input error: the CLI prints `command: msg` and exits 2."
  [msg]
  (throw (ex-info msg {::bad-input true})))

(defn- quoted [s] (js/JSON.stringify (str s)))

(defn- one-line [s] (str/replace (str s) #"\s*[\r\n]+\s*" " "))

;; ---------------------------------------------------------------------------
;; Arguments

(def ^:private camera-options #{"pos" "angle" "fov" "rays" "projection"})
(def ^:private casting-options #{"map" "method" "step" "max-distance"})

(def ^:private specs
  "Per command: options that take a value, and flags."
  {"cast" {:options (into (conj casting-options "rays-from") camera-options)
           :flags #{"help"}}
   "render" {:options (into casting-options (conj camera-options "width" "height" "out"))
             :flags #{"help" "minimap"}}})

(defn- option-like?
  "True for an argument that looks like an option name rather than a value
  (so `--angle -90` and `--rays-from -` still take their values)."
  [s]
  (or (str/starts-with? s "--") (= s "-h")))

(defn parse-args
  "The options of `args` for `command` as a map of option name (no dashes) to
  string value, flags to true. Throws a bad-input error on an unknown
  option, a missing value, an option given twice or a stray argument."
  [command args]
  (let [{:keys [options flags]} (specs command)]
    (loop [args (seq args), out {}]
      (if-not args
        out
        (let [a (first args)
              [_ nm inline] (re-matches #"--([^=]+)(?:=(.*))?" a)
              nm (if (= a "-h") "help" nm)]
          (cond
            (nil? nm)
            (fail (str "unexpected argument " (quoted a) " (options start with --)"))

            (contains? out nm)
            (fail (str "--" nm ": given twice"))

            (contains? flags nm)
            (if inline
              (fail (str "--" nm ": takes no value"))
              (recur (next args) (assoc out nm true)))

            (contains? options nm)
            (if (some? inline)
              (recur (next args) (assoc out nm inline))
              (let [v (second args)]
                (when (or (nil? v) (option-like? v))
                  (fail (str "--" nm ": missing value")))
                (recur (nnext args) (assoc out nm v))))

            :else
            (fail (str "unknown option " (quoted a) "; see " command " --help"))))))))

(def ^:private number-re #"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")

(defn parse-number
  "The finite number `s` spells (decimal, optional exponent), else nil."
  [s]
  (let [s (str/trim s)]
    (when (re-matches number-re s)
      (let [n (js/Number s)]
        (when (js/isFinite n) n)))))

(defn- number-option
  "The number of option `nm` of `opts`, `default` when absent; the value
  must satisfy `ok?` (described by `what`)."
  ([opts nm default] (number-option opts nm default (constantly true) nil))
  ([opts nm default ok? what]
   (if-let [s (get opts nm)]
     (let [n (parse-number s)]
       (cond (nil? n) (fail (str "--" nm ": expected a number, got " (quoted s)))
             (not (ok? n)) (fail (str "--" nm ": " s " is not " what))
             :else n))
     default)))

(defn- ^number int-option
  "The integer of option `nm` in [lo, hi], `default` when absent."
  [opts nm default lo hi]
  (if-let [s (get opts nm)]
    (let [n (if (re-matches #"\s*\+?\d+\s*" s) (js/parseInt s 10) js/NaN)]
      (cond (js/isNaN n) (fail (str "--" nm ": expected a whole number, got " (quoted s)))
            (< n lo) (fail (str "--" nm ": " n " is too small (at least " lo ")"))
            (> n hi) (fail (str "--" nm ": " n " is too large (at most " hi ")"))
            :else n))
    default))

(defn- choice-option
  "The keyword of option `nm`, one of `choices` (keywords), `default` when
  absent."
  [opts nm default choices]
  (if-let [s (get opts nm)]
    (let [k (keyword s)]
      (if (some #{k} choices)
        k
        (fail (str "--" nm ": unknown " nm " " (quoted s) "; expected one of "
                   (str/join ", " (map name choices))))))
    default))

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
  (let [o {:method (choice-option opts "method" :dda cast/methods)
           :step (number-option opts "step" 0.01)
           :max-distance (number-option opts "max-distance" js/Infinity)}]
    (try (cast/check-options o)
         (catch ExceptionInfo e
           (fail (str "--" (name (:option (ex-data e) "option")) ": " (ex-message e)))))))

(defn- position
  "The camera position of `opts` on `grid`: --pos, else the map's start."
  [opts grid]
  (let [[x y :as p]
        (if-let [s (get opts "pos")]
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
            :angle (number-option opts "angle" 0)
            :fov (number-option opts "fov" 66 #(< 0 % 180) "between 0 and 180 (exclusive)")}
   :projection (choice-option opts "projection" :fan camera/projections)})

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

(defn- cast-camera!
  [opts grid]
  (let [{:keys [camera projection]} (view opts grid)
        n (int-option opts "rays" 64 1 100000)
        copts (casting opts)
        rays (camera/cast-view grid camera n (assoc copts :projection projection))]
    (out! (str (js/JSON.stringify
                #js {"map" #js {"width" (:width grid) "height" (:height grid)}
                     "camera" #js {"pos" (pair (:pos camera))
                                   "angle" (:angle camera) "fov" (:fov camera)}
                     "method" (name (:method copts))
                     "projection" (name projection)
                     "rays" (into-array (map-indexed (fn [i r] (ray-json r i)) rays))})
               "\n"))))

(defn parse-rays
  "The rays of `text` (one `x y dx dy` a line; blank lines and # comments
  skipped) on `grid`, as {:n :ox :oy :dx :dy} with Float64Arrays of
  origins and directions (as given). Checks every line before returning; throws a
  bad-input error `source:line: problem` on the first bad one."
  [text source grid]
  (let [lines (.split text #"\r?\n")
        n-lines (.-length lines)
        ox (js/Float64Array. n-lines) oy (js/Float64Array. n-lines)
        dx (js/Float64Array. n-lines) dy (js/Float64Array. n-lines)
        bad (fn [i msg] (fail (str source ":" (inc i) ": " msg)))]
    (loop [i 0, n 0]
      (if (< i n-lines)
        (let [line (.trim (aget lines i))]
          (if (or (= "" line) (str/starts-with? line "#"))
            (recur (inc i) n)
            (let [fields (.split line #"\s+")
                  _ (when-not (= 4 (.-length fields))
                      (bad i (str "expected 4 numbers \"x y dx dy\", got "
                                  (.-length fields) " field" (when (not= 1 (.-length fields)) "s")
                                  " in " (quoted line))))
                  nums (mapv (fn [f] (or (parse-number f)
                                         (bad i (str "expected a number, got " (quoted f)))))
                             fields)
                  [x y ddx ddy] nums
                  _ (when-let [p (grid/position-problem grid x y)] (bad i p))
                  [ux uy] (try (cast/check-direction [ddx ddy])
                               (catch ExceptionInfo e (bad i (ex-message e))))]
              (aset ox n x) (aset oy n y) (aset dx n ux) (aset dy n uy)
              (recur (inc i) (inc n)))))
        {:n n :ox ox :oy oy :dx dx :dy dy}))))

(defn- cast-rays!
  "Casts the rays of `text` and streams one JSON line per ray."
  [text source grid copts]
  (let [{:keys [n ox oy dx dy]} (parse-rays text source grid)
        {:keys [method step max-distance]} copts
        ^cast/RayBuffer b (cast/ray-buffer n)
        chunk 2048]
    (.set (.-dir-x b) (.subarray dx 0 n))
    (.set (.-dir-y b) (.subarray dy 0 n))
    (loop [start 0]
      (when (< start n)
        (let [end (min n (+ start chunk))
              lines (array)]
          (loop [i start]
            (when (< i end)
              (cast/cast-into! b i grid (aget ox i) (aget oy i) method step max-distance)
              (aset (.-dist b) i (aget (.-len b) i))
              (.push lines (js/JSON.stringify (ray-json (cast/read-ray b i) nil)))
              (recur (inc i))))
          (out! (str (.join lines "\n") "\n"))
          (recur end))))))

(defn- read-stdin
  "Calls `k` with the whole of stdin as a string (read until EOF)."
  [k on-error]
  (let [^js in js/process.stdin
        acc (array)]
    (.setEncoding in "utf8")
    (.on in "data" (fn [s] (.push acc s)))
    (.on in "error" on-error)
    (.on in "end" (fn [] (k (.join acc ""))))))

(defn- run-cast
  "Runs `cast`; calls `k` with nothing when done (maybe asynchronously, when
  reading stdin) or with the error that stopped it."
  [opts k]
  (let [grid (load-map (or (get opts "map") (fail (str "--map: missing (a map file or a built-in map: "
                                                       builtin-names ")"))))]
    (if-let [from (get opts "rays-from")]
      (do (when-let [o (first (filter #(contains? opts %) (sort camera-options)))]
            (fail (str "--rays-from: cannot be combined with --" o
                       " (each line gives a ray's origin and direction)")))
          (let [copts (casting opts)]
            (if (= from "-")
              (read-stdin (fn [text]
                            (k (try (cast-rays! text "<stdin>" grid copts) nil
                                    (catch :default e e))))
                          (fn [e] (k (ex-info (str "--rays-from: cannot read stdin ("
                                                   (one-line (.-message ^js e)) ")")
                                              {::bad-input true}))))
              (let [text (try (.readFileSync fs from "utf8")
                              (catch :default e
                                (fail (str "--rays-from: cannot read " (quoted from) " ("
                                           (one-line (.-message ^js e)) ")"))))]
                (cast-rays! text from grid copts)
                (k nil)))))
      (do (cast-camera! opts grid)
          (k nil)))))

;; ---------------------------------------------------------------------------
;; render

(def max-pixels
  "Largest image the renderer accepts, in pixels (256 MiB of RGBA)."
  (* 8192 8192))

(defn- run-render
  [opts k]
  (let [grid (load-map (or (get opts "map") (fail (str "--map: missing (a map file or a built-in map: "
                                                       builtin-names ")"))))
        out (or (get opts "out") (fail "--out: missing (the PNG file to write, - for stdout)"))
        {:keys [camera projection]} (view opts grid)
        copts (casting opts)
        w (int-option opts "width" 640 1 16384)
        h (int-option opts "height" 400 1 16384)
        _ (when (> (* w h) max-pixels)
            (fail (str "--width, --height: " w "x" h " is " (* w h) " pixels, more than "
                       max-pixels)))
        n (if (get opts "rays")
            (let [n (int-option opts "rays" 0 1 16384)]
              (when (> n w) (fail (str "--rays: " n " is more than --width " w)))
              n)
            w)
        fb (render/framebuffer w h)
        rays (cast/ray-buffer n)]
    (camera/cast-view! rays grid camera projection copts)
    (render/draw-view! fb rays)
    (when (get opts "minimap")
      (render/draw-minimap! fb grid rays (:pos camera)))
    (let [bytes (png/encode w h (.-bytes ^render/Framebuffer fb) #(.deflateSync zlib %))]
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
      (out! (str general-usage "\n" (usages "cast") "\n" (usages "render")))

      (contains? specs command)
      (let [done (fn [e] (finish! command e))]
        (try
          (let [opts (parse-args command args)]
            (if (get opts "help")
              (out! (usages command))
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
