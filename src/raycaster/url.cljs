(ns raycaster.url
  "The view in the URL fragment, so a reload keeps it and a link shares it:

      #map=maze&pos=3.5,1.5&angle=30&fov=90&rays=256&method=march&step=0.1&fog=0

  Pure and driven by data: `fields` lists every field once (its name in
  the fragment, its kind, how to read it from the state and the clamping
  updater that writes it back); `fragment` and `restore` only walk that
  list. The settings' fields are made from the settings schema
  (raycaster.settings: a setting's `:url`); the map, the pose and the
  explain mode's fields are written here. A fragment that does not
  decode never breaks the page: every bad, unknown or clamped field is named
  in the message `restore` returns and the default stays for it."
  (:require [clojure.string :as str]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.player :as player]
            [raycaster.settings :as settings]
            [raycaster.state :as state]
            [raycaster.state.explain :as explain-state]))

;; ---------------------------------------------------------------------------
;; Kinds of values: how each is written into and read from the fragment. A
;; reader returns the value, or nil when the text does not spell one.

(def ^:private number-re #"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")

(defn- read-number [s]
  (when (re-matches number-re s)
    (let [n (js/Number s)] (when (js/isFinite n) n))))

(defn- write-number
  "`x` rounded to `digits` decimals (default 6), shortest spelling."
  [x digits]
  (let [k (js/Math.pow 10 (or digits 6))]
    (str (/ (js/Math.round (* x k)) k))))

(defn- write-exact
  "`x` spelled so that reading it gives back exactly `x` (negative zero
  included: a failing ray may hang on its sign)."
  [x]
  (if (and (zero? x) (neg? (/ 1 x))) "-0" (str x)))

(def quote-limit
  "The most characters of any value a message quotes (as the CLI does)."
  40)

(defn quoted
  "`s` in double quotes for a message, cut to its first `quote-limit`
  characters (and its length said) when longer: a message stays short
  whatever the input."
  [s]
  (let [s (str s) n (count s)]
    (if (> n quote-limit)
      (str (js/JSON.stringify (subs s 0 quote-limit)) "... (" n " characters)")
      (js/JSON.stringify s))))

(defn- clip
  "`s` cut to `quote-limit` characters, with \"...\" when it was longer."
  [s]
  (let [s (str s)] (if (> (count s) quote-limit) (str (subs s 0 quote-limit) "...") s)))

(def kinds
  "Per kind of field: `:write` (value, field -> text), `:read` (text, field
  -> value or nil) and `:expected` (what the text should be, for messages)."
  {:number {:write #(write-number %1 (:digits %2))
            :read (fn [s _] (read-number s))
            :expected "a number"}
   :int {:write (fn [x _] (str x))
         :read (fn [s _] (when (re-matches #"\d+" s) (js/parseInt s 10)))
         :expected "a whole number"}
   :pair {:write (fn [[x y] f] (str (write-number x (:digits f)) "," (write-number y (:digits f))))
          :read (fn [s _] (let [[a b :as parts] (str/split s #"," -1)]
                            (when (= 2 (count parts))
                              (let [x (read-number a) y (read-number b)]
                                (when (and x y) [x y])))))
          :expected "two numbers X,Y"}
   :bool {:write (fn [b _] (if b "1" "0"))
          :read (fn [s _] ({"1" true "0" false "true" true "false" false "on" true "off" false} s))
          :expected "1 or 0"}
   :choice {:write (fn [k _] (name k))
            :read (fn [s f] (some #(when (= s (name %)) %) (:choices f)))
            :expected nil}
   :ray {:write (fn [xs _] (str/join "," (map write-exact xs)))
         :read (fn [s _] (let [parts (str/split s #"," -1)]
                           (when (= 4 (count parts))
                             (let [xs (mapv read-number parts)]
                               (when (every? some? xs) xs)))))
         :expected "four numbers X,Y,DX,DY"}
   :auto-int {:write (fn [v _] (if (= :auto v) "auto" (str v)))
              :read (fn [s _] (cond (= "auto" s) :auto
                                    (re-matches #"\d+" s) (js/parseInt s 10)))
              :expected "auto or a whole number"}
   :text {:write (fn [s _] (str s))
          :read (fn [s _] s)
          :expected "text"}
   :colour {:write (fn [rgb _] (settings/colour-hex rgb))
            :read (fn [s _] (when (re-matches #"[0-9a-fA-F]{6}" s) (settings/parse-colour s)))
            :expected "six hex digits RRGGBB"}})

(defn- expected [f]
  (or (:expected (kinds (:kind f)))
      (str "one of " (str/join ", " (map name (:choices f))))))

;; ---------------------------------------------------------------------------
;; The fields, in the order they are applied (the map before the pose).
;; Each: `:name` in the fragment, `:kind` (a key of `kinds`), `:get` the
;; value from the state, `:set` (state, value -> state, through a clamping
;; updater), optional `:check` (state, value -> a problem or nil, before
;; `:set`), `:choices` for a :choice, `:digits` for numbers.

(defn- pose-problem
  "Why `[x y]` is no place for the player on `s`'s map, or nil. A door's
  cell is a place to stand (the player walks through it) as long as the
  footprint is clear of its leaf, closed as every door is when a link opens."
  [s [x y]]
  (let [g (:grid s)
        door? (and (js/isFinite x) (js/isFinite y)
                   (some-> (grid/tile g (js/Math.floor x) (js/Math.floor y)) grid/door-code?))]
    (or (when-not door? (grid/position-problem g x y))
        (when (player/blocked? g x y)
          (str "position " x "," y " is too close to a wall, a door's leaf or a thing")))))

(defn- builtin-problem [_ v]
  (when-not (maps/text v)
    (str "no built-in map called " (quoted v) " (built-in: "
         (str/join ", " (map first maps/builtin)) ")")))

(defn- explained [s f] (when (:explain? s) (f s)))

(defn setting-field
  "The fragment field of settings schema entry `e` (raycaster.settings):
  its `:url` name and digits, read with its kind, set through
  raycaster.settings/put."
  [{k :key :keys [kind choices url]}]
  (cond-> {:name (:name url) :kind kind :get k :set #(settings/put %1 k %2)}
    choices (assoc :choices choices)
    (:digits url) (assoc :digits (:digits url))))

(def ^:private place-fields
  "The map and the pose, applied first (the pose is checked on the map)."
  [{:name "map" :kind :text :get :map-name
    :check builtin-problem
    :set (fn [s v] (state/load-map s v (maps/text v)))}
   {:name "pos" :kind :pair :digits 4 :get #(get-in % [:player :pos]) :check pose-problem
    :set #(assoc-in %1 [:player :pos] %2)}
   {:name "angle" :kind :number :digits 2 :get #(get-in % [:player :angle])
    :set #(assoc-in %1 [:player :angle] %2)}])

(def ^:private explain-fields
  [;; the explain mode: on, the explained ray (an exact origin and
   ;; direction, or a pinned column), the shown step, the zoom
   {:name "explain" :kind :bool :get #(when (:explain? %) true) :set #(assoc %1 :explain? %2)}
   {:name "ray" :kind :ray
    :get (fn [s] (explained s #(let [{:keys [origin dir]} (get-in % [:explain :ray])]
                                 (when origin (into origin dir)))))
    :set (fn [s [ox oy dx dy]] (explain-state/explain-ray s [ox oy] [dx dy]))}
   {:name "column" :kind :number :digits 6
    :get (fn [s] (explained s #(when (get-in % [:explain :pinned?]) (get-in % [:explain :ray :column]))))
    :set #(explain-state/explain-column %1 %2 true)}
   {:name "at" :kind :int :get (fn [s] (explained s #(get-in % [:explain :step])))
    :set (fn [s k] (if (pos? k) (assoc-in s [:explain :step] k) s))}
   {:name "zoom" :kind :number :digits 2 :get (fn [s] (explained s :zoom)) :set explain-state/set-zoom}])

(def fields
  "Every field the fragment carries, in the order they are applied: the
  map and the pose, every setting of the schema that has a `:url`, the
  explain mode's. Those whose `:get` gives nil (the explain mode's, while
  it is off) are not written."
  (-> place-fields
      (into (map setting-field) (filter :url settings/settings))
      (into explain-fields)))


(def map-data-name
  "The fragment's name for the map itself (raycaster.share's encoding of
  its text), written after `map` when the map is not a built-in one as it
  stands (uploaded, edited, a stability family's)."
  "mapz")

;; ---------------------------------------------------------------------------

(defn- write-field [s f]
  (when-some [v ((:get f) s)]
    ;; commas are fine in a fragment and keep "pos=3.5,2.5" readable
    (str (:name f) "=" (str/replace (js/encodeURIComponent ((:write (kinds (:kind f))) v f))
                                    "%2C" ","))))

(defn fragment
  "The URL fragment (without `#`) of `state`: every field of `fields`, in
  order, `name=value` joined by `&`. `opts`: `:map-data` the map's text as
  raycaster.share/encode gives it, written after `map` (as `mapz`); or
  `:map-data :too-big`, when the map cannot travel in a link: then the map
  and the pose are left out, so the link loads the default map with the
  other settings."
  ([state] (fragment state fields {}))
  ([state fields] (fragment state fields {}))
  ([state fields {:keys [map-data]}]
   (let [too-big? (= :too-big map-data)
         parts (for [f fields
                     :when (not (and too-big? (#{"map" "pos" "angle"} (:name f))))
                     :let [p (write-field state f)]
                     :when p]
                 (if (and (string? map-data) (= "map" (:name f)))
                   (str p "&" map-data-name "=" map-data)
                   p))]
     (str/join "&" parts))))

(defn parse-fragment
  "The `name=value` pairs of fragment text `s` (a leading `#` is dropped) as
  {:pairs [[name text] ...] :problems [...]}: URL escapes decoded, empty
  parts skipped; a part without `=` or with a broken escape is a problem."
  [s]
  (let [s (cond-> (or s "") (str/starts-with? (or s "") "#") (subs 1))]
    (reduce (fn [acc ^string part]
              (let [i (.indexOf part "=")
                    decoded (fn [t] (try (js/decodeURIComponent (str/replace t "+" " "))
                                         (catch :default _ nil)))]
                (cond
                  (neg? i) (update acc :problems conj (str (quoted part) " is not name=value"))
                  :else (let [k (decoded (subs part 0 i)) v (decoded (subs part (inc i)))]
                          (if (and k v)
                            (update acc :pairs conj [k v])
                            (update acc :problems conj (str (quoted part) " has a broken %-escape")))))))
            {:pairs [] :problems []}
            (remove str/blank? (str/split s #"&")))))

(defn- without-source
  "Error text `e` of a field whose value `v` named the source (a map's
  parse error, `v:line:column: problem`) said once: the problem's label
  already names the value, so its place reads `line L, column C: problem`;
  other mentions of `v` are cut to `quote-limit` characters."
  [e v]
  (let [e (str e) v (str v) prefix (str v ":")]
    (if (str/starts-with? e prefix)
      (let [rest (subs e (count prefix))]
        (if-let [[_ line column problem] (re-matches #"(\d+):(\d+): ([^\n]*)" rest)]
          (str "line " line ", column " column ": " problem)
          (str/trim rest)))
      (str/replace e v (clip v)))))

(defn- apply-field
  "[state problems] after applying text `v` of field `f`."
  [[s problems] f v]
  (let [{:keys [read write]} (kinds (:kind f))
        x (read v f)
        label (str (:name f) "=" (clip v))]
    (if (nil? x)
      [s (conj problems (str label ": expected " (expected f)))]
      (if-let [p (when-let [check (:check f)] (check s x))]
        [s (conj problems (str label ": " p))]
        (let [s' ((:set f) s x)
              got ((:get f) s')]
          (cond
            (:error s') [s (conj problems (str label ": " (without-source (:error s') v)))]
            (and (some? got) (not= (write got f) (write x f)))
            [s' (conj problems (str label ": out of range, using " (clip (write got f))))]
            :else [s' problems]))))))

(defn- map-field
  "The `map` field when the fragment carries the map's own text (`text`,
  decoded from `mapz`) or `resolve-map` (a name -> map text or nil, for
  names that are not built in but known, like a stability family's): a
  built-in name with a text is that map edited (Reset goes back to the
  built-in one); another name loads the text as that name."
  [f text resolve-map]
  (assoc f
         :check (fn [s v] (when-not (or text (and resolve-map (resolve-map v))) (builtin-problem s v)))
         :set (fn [s v]
                (let [builtin (maps/text v)
                      t (or text builtin (resolve-map v))
                      s' (state/load-map s v t)]
                  (if (and text builtin (not (:error s')))
                    ;; Reset goes back to the built-in map: parse its text then
                    (assoc s' :map-text builtin :loaded-grid nil :edited? (not= text builtin))
                    s')))))

(defn restore
  "The state `base` (normally the defaults) with the settings of fragment
  text `s` applied field by field through their updaters, as
  {:state :problems}: `:problems` lists, one string each, the parts that
  were bad (not decodable, unknown, given twice, out of range, a position
  in a wall); those keep `base`'s value. An empty fragment gives `base`.
  `opts`: `:map-text`, the text the fragment's `mapz` decoded to (the
  caller decodes it, raycaster.share/decode is asynchronous), or
  `:map-problem`, why it did not decode: then that is the one problem
  said of the map, and `map`, `pos` and `angle` (which belong to the map
  that did not come) are not applied; `:resolve-map`, see `map-field`."
  ([base s] (restore base s fields {}))
  ([base s fields] (restore base s fields {}))
  ([base s fields {:keys [map-text map-problem resolve-map]}]
   (let [{:keys [pairs problems]} (parse-fragment s)
         pairs (if (and map-text (not-any? #(= "map" (first %)) pairs))
                 (into [["map" "shared map"]] pairs)
                 pairs)
         fields (if (or map-text resolve-map)
                  (mapv #(if (= "map" (:name %)) (map-field % map-text resolve-map) %) fields)
                  fields)
         known (conj (set (map :name fields)) map-data-name)
         by-name (group-by first pairs)
         problems (-> problems
                      (into (for [[k _] pairs :when (not (known k))] (str "unknown setting " (quoted k))))
                      (into (for [[k vs] by-name :when (and (known k) (> (count vs) 1))]
                              (str (clip k) " is given " (count vs) " times; using the last")))
                      (cond-> map-problem
                        (conj (str map-data-name "=" (clip (second (last (by-name map-data-name))))
                                   ": " map-problem))))]
     (let [skipped (if map-problem #{"map" "pos" "angle"} #{})
           [s problems] (reduce (fn [acc f]
                                  (if-let [[_ v] (when-not (skipped (:name f)) (last (by-name (:name f))))]
                                    (apply-field acc f v)
                                    acc))
                                [base problems] fields)]
       {:state s :problems problems}))))

(def ^:private max-problems
  "The most problems a message names; the rest are counted."
  5)

(defn message
  "The one-line message for `problems` of `restore`, or nil when none: at
  most `max-problems` of them named, each value quoted to at most
  `quote-limit` characters."
  [problems]
  (when (seq problems)
    (let [n (count problems)]
      (str "Link: " (str/join "; " (take max-problems problems))
           (when (> n max-problems) (str "; and " (- n max-problems) " more"))
           " (defaults used for those)"))))

(defn map-data
  "The `mapz` text of fragment text `s`, or nil when it has none."
  [s]
  (second (last (filter #(= map-data-name (first %)) (:pairs (parse-fragment s))))))
