(ns raycaster.settings
  "The settings schema: one entry per setting of the view, from which the
  rest of the program is made. raycaster.state takes its defaults and its
  clamping setters from it (`defaults`, `put`), raycaster.url its fragment
  fields, raycaster.ui its controls and the HUD's words, raycaster.cli its
  options. Adding a setting is one entry here plus the code that uses its
  value (the frame plan, raycaster.render.plan, for one that changes the
  picture).

  An entry:
  - `:key` the state's key, `:kind` (a key of `kinds`: how the value is
    clamped and spelled), `:default`, `:limits` [lo hi] for numbers, or
    `:choices` (keywords) for a `:choice`; `:hi-key` a state key whose value
    lowers the upper limit (the rays: never more than the view's columns);
  - `:picture?` true when the value changes the frame drawn (the frame plan
    reads it), false for how the page runs (turning speed, threads);
  - `:url` `{:name :digits}`, the fragment's name and decimals;
  - `:control` `{:id :label :kind ...}` the page's input (`:range` with
    `:step` and `:show`, `:select` with `:options`, `:checkbox`, `:colour`),
    `:value` (state -> the shown value) when that is not the setting itself;
  - `:cli` `{:flag :doc :commands ...}` the command line's option, with
    `:default` and `:why` where the command line deliberately differs from
    the page, `:limits` (`:open?` for an open interval) when it rejects
    out-of-range values instead of clamping them;
  - `:hud` `(fn [state stats])` the HUD's word, or nil for none.
  Pure data and pure functions: no DOM, no Node."
  (:require [clojure.string :as str]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.scale :as scale]))

(defn clamp
  "`x` within [lo, hi]."
  [lo hi x]
  (max lo (min hi x)))

(def march-steps
  "The march steps the page offers, map units."
  [1 0.5 0.25 0.1 0.05 0.01 0.001])

(def threads-limits
  "The drawing threads a setting may ask for (1: the page draws alone);
  raycaster.parallel/max-threads is the upper one."
  [1 8])

(defn page-march-step
  "The march step, map units, the page casts `state` with: its `:step`,
  raised when needed so one frame's rays stay within
  raycaster.cast/page-march-budget samples (a tiny step on a big map slows
  the page down, it never freezes it)."
  [state]
  (js/Math.max (:step state)
               (cast/march-step-floor (:rays state) (:grid state) js/Infinity cast/page-march-budget)))

(defn- hex2 [n] (let [s (.toString n 16)] (if (< (count s) 2) (str "0" s) s)))

(defn colour-hex
  "Colour `[r g b]` (0-255 each) as six hex digits, \"rrggbb\"."
  [[r g b]]
  (str (hex2 r) (hex2 g) (hex2 b)))

(defn parse-colour
  "The colour [r g b] six hex digits spell (an optional leading `#`), or nil."
  [s]
  (when-let [[_ h] (re-matches #"#?([0-9a-fA-F]{6})" (str s))]
    (mapv #(js/parseInt (subs h % (+ % 2)) 16) [0 2 4])))

(def settings
  "The schema, in the order the controls show and the HUD speaks."
  [{:key :fov :kind :number :default 66 :limits [20 170] :picture? true
    :doc "horizontal field of view, degrees"
    :url {:name "fov" :digits 2}
    :control {:id "fov" :label "FOV" :kind :range :step 1 :show #(str (js/Math.round %) "°")}
    ;; the command line measures: any field a projection can draw; the
    ;; page's slider keeps to the range where walking around is usable
    :cli {:flag "--fov DEG" :commands #{"cast" "render"} :limits [0 180] :open? true
          :doc "horizontal field of view, 0 < DEG < 180 (default 66)"
          :why "the command line draws any field of view a projection can; the page keeps to 20-170"}
    :hud (fn [s _] (str "FOV " (js/Math.round (:fov s)) "°"))}
   {:key :rays :kind :int :default 256 :limits [16 4096] :hi-key :max-rays :picture? true
    :doc "rays asked for per frame (at most the view's columns)"
    :url {:name "rays"}
    :control {:id "rays" :label "Rays" :kind :range :step 1 :show str
              :value #(min (:rays %) (:max-rays %))}
    :hud (fn [s _] (str (min (:rays s) (:max-rays s)) " rays"))}
   {:key :sensitivity :kind :number :default 0.2 :limits [0.05 1] :picture? false
    :doc "mouse and touch turning, degrees per pixel"
    :url {:name "sensitivity" :digits 3}
    :control {:id "sensitivity" :label "Mouse/touch turn" :kind :range :step 0.05
              :show #(str (.toFixed % 2) "°/px")}}
   {:key :method :kind :choice :choices cast/methods :default registry/default-method :picture? true
    :doc "the casting method (raycaster.cast.registry)"
    :url {:name "method"}
    :control {:id "method" :label "Method" :kind :select}
    :cli {:flag "--method M" :commands #{"cast" "render"}
          :doc (str (str/join " | " (map name cast/methods)) " (default " (name registry/default-method) ")")}
    :hud (fn [s _] (name (:method s)))}
   {:key :step :kind :number :default 0.05 :limits [0.001 1] :picture? true
    :doc "the march step, map units"
    :url {:name "step"}
    :control {:id "step" :label "March step" :kind :select :options march-steps}
    ;; the command line and the cast API take the registry's default; the
    ;; page starts coarser, so that a march of the default rays keeps the
    ;; frame rate while one walks, and clamps to a range a frame can afford
    :cli {:flag "--step S" :commands #{"cast" "render"}
          :default (get-in registry/by-id [:march :params :step :default])
          :why (str "the command line measures with the march's own default step (the registry's); "
                    "the page starts at 0.05, five times coarser, to keep the frame rate while walking, "
                    "and clamps to 0.001-1 where the command line accepts down to the registry's minimum")
          :doc (str "march step in map units, >= " (get-in registry/by-id [:march :params :step :min])
                    " (default " (get-in registry/by-id [:march :params :step :default]) ")")}
    :hud (fn [s _]
           (when (registry/param? (:method s) :step)
             (let [used (page-march-step s)]
               (str "step " (:step s)
                    (when (> used (:step s)) (str " (" (.toPrecision used 2) " for speed)"))))))}
   {:key :projection :kind :choice :choices camera/projections :default :fan :picture? true
    :doc "how screen columns map to ray directions (raycaster.camera)"
    :url {:name "projection"}
    :control {:id "projection" :label "Projection" :kind :select}
    :cli {:flag "--projection P" :commands #{"cast" "render"}
          :doc (str (str/join " | " (map name camera/projections)) " (default fan)")}
    :hud (fn [s _] (name (:projection s)))}
   {:key :fog? :kind :bool :default true :picture? true
    :doc "fog: walls fade out to the fog colour by the fog distance"
    :url {:name "fog"}
    :control {:id "fog" :label "Fog" :kind :checkbox}
    :cli {:flag "--fog on|off" :commands #{"render"} :doc "fog (default on)"}}
   {:key :fog-colour :kind :colour :default [40 42 52] :picture? true
    :doc "the fog's colour, [r g b]"
    :url {:name "fogcolour"}
    :control {:id "fog-colour" :label "Fog colour" :kind :colour}
    :cli {:flag "--fog-colour RRGGBB" :commands #{"render"}
          :doc "the fog's colour, six hex digits (default 282a34)"}}
   {:key :textures? :kind :bool :default true :picture? true
    :doc "textured walls (else flat colours)"
    :url {:name "textures"}
    :control {:id "textures" :label "Textures (T)" :kind :checkbox}
    :cli {:flag "--textures on|off" :commands #{"render"} :doc "textured walls, or flat colours (default on)"}
    :hud (fn [s _] (if (:textures? s) "textured" "flat"))}
   {:key :floor :kind :choice :choices [:textured :flat] :default :textured :picture? true
    :doc "floor and ceiling: cast textures or flat gradients"
    :url {:name "floor"}
    :control {:id "floor" :label "Floor (G)" :kind :select}
    :cli {:flag "--floor F" :commands #{"render"} :doc "textured | flat floor and ceiling (default textured)"}
    :hud (fn [s _] (str "floor " (name (:floor s))))}
   {:key :overlay? :kind :bool :default false :picture? true
    :doc "tint the columns the method draws differently from the meter's reference"
    :url {:name "overlay"}
    :control {:id "overlay" :label "Tint wrong columns" :kind :checkbox}}
   {:key :scale :kind :auto-int :default :auto :limits scale/limits :picture? true
    :doc "render scale: percent of the device pixels, or auto (held to the frame budget)"
    :url {:name "scale"}
    :control {:id "scale" :label "Render scale" :kind :select
              :options (cons :auto (range (second scale/limits) (dec (first scale/limits)) -5))}
    ;; a command has no frame budget to hold: it draws at the scale asked
    :cli {:flag "--scale P" :commands #{"render"} :default 100 :auto? false
          :why "a command has no frame budget to hold: no auto, full scale unless asked"
          :doc (str "render scale, percent, " (first scale/limits) " to " (second scale/limits)
                    ": draw at P % of W x H, upscaled (default 100)")}
    :hud (fn [s {:keys [scale]}]
           (when scale (str "scale " (js/Math.round scale) "%" (when (= :auto (:scale s)) " auto"))))}
   {:key :threads :kind :auto-int :default :auto :limits threads-limits :picture? false
    :doc "drawing threads: a count, or auto (a worker per core but the main thread's; alone on two cores)"
    :url {:name "threads"}
    :control {:id "threads" :label "Threads" :kind :select
              :options (cons :auto (range (first threads-limits) (inc (second threads-limits))))}
    :hud (fn [_ {:keys [threads]}]
           (when threads (str threads (if (== 1 threads) " thread" " threads"))))}])

(def by-key
  "The schema's entries by state key."
  (into {} (map (juxt :key identity)) settings))

(defn entry
  "The schema entry of setting `k`; throws when there is none."
  [k]
  (or (by-key k) (throw (ex-info (str "no setting " (pr-str k)) {:key k}))))

(def defaults
  "Every setting's default, by state key."
  (into {} (map (juxt :key :default)) settings))

(def kinds
  "Per kind, `:put` `(fn [entry state v])`: the value `v` clamped to the
  entry's limits (or nil when `v` is not one of the kind's values: the
  setting then stays)."
  {:number {:put (fn [{[lo hi] :limits} _ v]
                   (when (and (number? v) (js/isFinite v)) (clamp lo hi v)))}
   :int {:put (fn [{[lo hi] :limits :keys [hi-key]} s v]
                (when (and (number? v) (js/isFinite v))
                  (clamp lo (cond-> hi hi-key (min (get s hi-key hi))) (js/Math.round v))))}
   :choice {:put (fn [{:keys [choices]} _ v] (some #{v} choices))}
   :bool {:put (fn [_ _ v] (boolean v))}
   :auto-int {:put (fn [{[lo hi] :limits} _ v]
                     (cond (= :auto v) :auto
                           (and (number? v) (js/isFinite v)) (clamp lo hi (js/Math.round v))))}
   :colour {:put (fn [_ _ v]
                   (when (and (sequential? v) (= 3 (count v)) (every? #(and (number? %) (js/isFinite %)) v))
                     (mapv #(clamp 0 255 (js/Math.round %)) v)))}})

(defn put
  "State `state` with setting `k` set to `v` through its kind's clamp; a
  value the kind does not take (NaN, an unknown choice) leaves the state as
  it is."
  [state k v]
  (let [e (entry k)
        x ((:put (kinds (:kind e))) e state v)]
    (if (nil? x) state (assoc state k x))))

(defn picture
  "The settings of `state` that change the picture (`:picture?`), by key:
  what two frames of the same pose and view size must agree on to look
  the same."
  [state]
  (into {} (for [e settings :when (:picture? e)] [(:key e) (get state (:key e))])))

;; ---------------------------------------------------------------------------
;; The page's controls: an input's text (or checked state) to a value

(defn control-value
  "The value of setting entry `e` that its control's input `v` spells (a
  string, or a boolean for a checkbox), or nil (then `put` leaves the state)."
  [{:keys [kind] :as e} v]
  (case kind
    :number (js/parseFloat v)
    :int (js/parseFloat v)
    :choice (keyword v)
    :bool (boolean v)
    :auto-int (if (= "auto" v) :auto (js/parseInt v 10))
    :colour (parse-colour v)))

(defn control-text
  "Setting value `x` as its control's input shows it (a checkbox: a boolean)."
  [{:keys [kind]} x]
  (case kind
    :bool (boolean x)
    :choice (name x)
    :auto-int (if (= :auto x) "auto" (str x))
    :colour (str "#" (colour-hex x))
    (str x)))
