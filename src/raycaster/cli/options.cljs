(ns raycaster.cli.options
  "The command line's options, declared for clojure.tools.cli and parsed
  and checked here, pure (no Node): each spec parses and checks its own
  value; the settings' options (--fov, --method, --step, --projection,
  --fog, --fog-colour, --textures, --floor, --scale) are made from the
  settings schema (raycaster.settings), the rest are the command line's
  own. A bad option throws a one-line error naming it
  (`:raycaster.cli/bad-input` in its data)."
  (:require [clojure.string :as str]
            [clojure.tools.cli :as cli]
            [raycaster.maps :as maps]
            [raycaster.settings :as settings]))

;; ---------------------------------------------------------------------------
;; Errors

(defn fail
  "Throws a bad-input error: the CLI prints `command: msg` and exits 2."
  [msg]
  (throw (ex-info msg {:raycaster.cli/bad-input true})))

(def ^:private quote-limit
  "The most characters of a rejected input an error message quotes."
  40)

(defn quoted
  "`s` as a JSON string for a message, cut to its first `quote-limit`
  characters (and its length said) when longer: an error stays one short
  line whatever the input."
  [s]
  (let [s (str s) n (count s)]
    (if (> n quote-limit)
      (str (js/JSON.stringify (subs s 0 quote-limit)) "... (" n " characters)")
      (js/JSON.stringify s))))

(defn one-line
  "`s` on one line: each line break and the blanks around it become a space."
  [s]
  (str/replace (str s) #"\s*[\r\n]+\s*" " "))

(def builtin-names
  "The built-in maps' names, for messages."
  (str/join ", " (map first maps/builtin)))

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
   (opt nil "--angle DEG" "view direction, 0 = +x, 90 = +y (default 0)" :parse-fn a-number)])

(def ^:private casting-specs
  [(opt nil "--max-distance D" "rays longer than D map units miss (default: none)" :parse-fn a-number)
   (opt nil "--doors F" "every door's open fraction, 0 closed to 1 open (default 0)"
        :parse-fn a-number
        :validate [#(<= 0 % 1) #(str % " is not between 0 (closed) and 1 (open)")])])

;; The settings' options, made from the settings schema (raycaster.settings:
;; an entry's `:cli`)

(defn cli-key
  "The option keyword clojure.tools.cli gives the value of `flag` (\"--fog-colour RRGGBB\" -> :fog-colour)."
  [flag]
  (keyword (subs (first (str/split flag #" ")) 2)))

(defn- setting-parse
  "The `:parse-fn` and `:validate` of a setting's option: its kind's
  spelling on the command line (on|off for a switch, a name for a choice,
  six hex digits for a colour), the entry's `:cli` `:limits` checked
  (rejected, not clamped: a command says what is wrong)."
  [{:keys [kind choices cli limits]}]
  (let [nm (name (cli-key (:flag cli)))
        [lo hi] (or (:limits cli) limits)]
    (case kind
      :number (cond-> [:parse-fn a-number]
                (:limits cli) (into [:validate (if (:open? cli)
                                                 [#(< lo % hi) #(str % " is not between " lo " and " hi " (exclusive)")]
                                                 (in-range lo hi))]))
      :int [:parse-fn a-whole-number :validate (in-range lo hi)]
      ;; a command has no auto scale: a whole number in the limits
      :auto-int [:parse-fn a-whole-number :validate (in-range lo hi)]
      :choice [:parse-fn (one-of nm choices)]
      :bool [:parse-fn (comp #(= :on %) (one-of nm [:on :off]))]
      :colour [:parse-fn (value #(or (settings/parse-colour %)
                                     (bad-value (str "expected six hex digits RRGGBB, got " (quoted %)))))])))

(defn- setting-specs
  "The option specs of the settings `command` takes (their `:cli`
  `:commands`), in the schema's order."
  [command]
  (vec (for [{:keys [cli] :as e} settings/settings
             :when (contains? (:commands cli) command)]
         (apply opt nil (:flag cli) (:doc cli)
                (setting-parse e)))))

(defn settings-of
  "The settings `opts` (parsed options of `command`) give, by state key:
  each option given, else the entry's `:cli` `:default` (where the command
  line deliberately differs from the page, raycaster.settings says why),
  else its default."
  [command opts]
  (into {} (for [{k :key :keys [cli default]} settings/settings
                 :when (contains? (:commands cli) command)]
             [k (get opts (cli-key (:flag cli)) (if (contains? cli :default) (:default cli) default))])))

(def ^:private help-spec (opt "-h" "--help" "this text"))

(def option-specs
  "Per command, the clojure.tools.cli option specs."
  {"cast" (-> [map-spec]
              (into camera-specs)
              (into (setting-specs "cast"))
              (into casting-specs)
              (into [(opt nil "--rays N" "number of rays, 1 to 100000 (default 64)"
                          :parse-fn a-whole-number :validate (in-range 1 100000))
                     (opt nil "--rays-from FILE|-" "rays to cast instead of the camera's"
                          :parse-fn (value identity))
                     help-spec]))
   "render" (-> [map-spec]
                (into camera-specs)
                (into (setting-specs "render"))
                (into casting-specs)
                (into [(opt nil "--width W" "image width in pixels, 1 to 16384 (default 640)"
                            :parse-fn a-whole-number :validate (in-range 1 16384))
                       (opt nil "--height H" "image height in pixels, 1 to 16384 (default 400)"
                            :parse-fn a-whole-number :validate (in-range 1 16384))
                       (opt nil "--rays N" "rays, 1 to W (default W: one per column)"
                            :parse-fn a-whole-number :validate (in-range 1 16384))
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
