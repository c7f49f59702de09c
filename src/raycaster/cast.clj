(ns raycaster.cast
  "Macros for the casting walks (raycaster.cast and the method namespaces
  raycaster.cast.*): writing a ray's results inline, so the walks call no
  function per ray (a call would box its float arguments), and `defwalk`,
  which compiles a walk three times from one source: with and without its
  step recorder, and inlined in the loop over every ray."
  (:refer-clojure :exclude [cast methods])
  (:require [clojure.string :as str]
            [clojure.walk :as walk]))

(defmacro hit!
  "Writes a hit into slot `i` of RayBuffer `b`: length `l`, point (hx, hy),
  cell (cx, cy), tile `t`, side `s`, `n` steps. `b` and `i` must be locals
  (symbols), so that nothing is rebound: fresh locals here would give the
  optimiser new variables to share with the walk's floats."
  [b i l hx hy cx cy t s n]
  (assert (and (symbol? b) (symbol? i)) "hit!: b and i must be symbols")
  (let [b (with-meta b {:tag 'raycaster.cast/RayBuffer})]
    `(do
       (aset (.-len ~b) ~i ~l) (aset (.-hit-x ~b) ~i ~hx) (aset (.-hit-y ~b) ~i ~hy)
       (aset (.-cell-x ~b) ~i ~cx) (aset (.-cell-y ~b) ~i ~cy) (aset (.-tile ~b) ~i ~t)
       (aset (.-side ~b) ~i ~s) (aset (.-steps ~b) ~i ~n)
       nil)))

(defmacro miss!
  "Writes a miss into slot `i` of RayBuffer `b`: length `l` and point
  (hx, hy) where the ray left the map or reached the maximum distance."
  [b i l hx hy n]
  `(hit! ~b ~i ~l ~hx ~hy -1 -1 -1 2 ~n))

(defmacro limit-miss!
  "Writes a miss at exactly the maximum distance `m` along unit (dx, dy)."
  [b i ox oy dx dy m n]
  `(miss! ~b ~i ~m (+ ~ox (* ~dx ~m)) (+ ~oy (* ~dy ~m)) ~n))

;; --- the step recorder ---------------------------------------------------------

(def ^:private stride
  "Doubles per recorded step in a StepBuffer: the one definition
  (raycaster.cast/step-stride reads it through `step-stride`)."
  16)

(defmacro step-stride
  "The number of doubles per recorded step in a StepBuffer, as a literal."
  []
  stride)

(defmacro rec-slots!
  "Writes value `v` into slot `j` of step `n` (1-based) of StepBuffer `rec`
  for each pair `j v` of `slot-vals`, and counts the step. Steps beyond the
  buffer's capacity are counted, not stored. Written by `defwalk` from the
  body's `rec!` forms; not for direct use."
  [rec n & slot-vals]
  (let [r (with-meta (gensym "rec") {:tag 'raycaster.cast/StepBuffer})
        k (gensym "n") base (gensym "base") d (gensym "data")]
    `(let [~r ~rec ~k ~n]
       (when (and (>= ~k 1) (<= ~k (.-capacity ~r)))
         (let [~base (* (- ~k 1) ~stride) ~d (.-data ~r)]
           ~@(for [[j v] (partition 2 slot-vals)] `(aset ~d (+ ~base ~j) ~v))))
       (when (> ~k (aget (.-count ~r) 0)) (aset (.-count ~r) 0 ~k))
       nil)))

(defn- rec-form?
  [f]
  (and (seq? f) (= 'rec! (first f))))

(defn- named-slots
  "The `(rec! rec n :field v ...)` form `f` as a `rec-slots!` form, each
  field replaced by its slot in `fields`; throws at compile time on a field
  the layout does not name."
  [walk-name fields f]
  (let [[_ rec n & kvs] f
        slot (zipmap fields (range))]
    (when (odd? (count kvs))
      (throw (ex-info (str walk-name ": rec! takes field value pairs") {:form f})))
    `(rec-slots! ~rec ~n
                 ~@(mapcat (fn [[field v]]
                             (if-let [j (slot field)]
                               [j v]
                               (throw (ex-info (str walk-name ": rec! names " field
                                                    ", not a field of " fields) {:form f}))))
                           (partition 2 kvs)))))

(defn- all-name
  "The name of the every-ray function `defwalk` defines for walk `walk`:
  cast-dda! -> cast-dda-all!."
  [walk]
  (symbol (str (str/replace (name walk) #"!$" "") "-all!")))

(defmacro defwalk
  "Defines a walk three times from one source: `name`, taking `args`, with
  every `(rec! rec n :field value ...)` form of `body` removed at compile
  time (the renderer's walk: not one instruction of recording); `rec-name`,
  taking `args` and one more, a StepBuffer `rec` into whose step `n`
  (1-based) the body's `rec!` forms write each named field (the explain
  mode's trace); and `name` without its `!` plus `-all!` (cast-dda! ->
  cast-dda-all!), taking `args` but the ray index (the second), which runs
  the renderer's walk inlined in `cast-loop!` over every ray of the buffer:
  no call per ray (the method's `cast-all!`). One implementation, so the
  trace is the walk the renderer runs. `layout-name` is def'd to `fields`,
  the recorded step's layout: a vector of keywords, field j in slot j of the
  step (at most `step-stride`); read back by name with
  raycaster.cast.core/step-fields."
  [name rec-name layout-name fields args & body]
  (when (> (count fields) stride)
    (throw (ex-info (str name ": " (count fields) " step fields exceed the stride " stride) {})))
  (let [plain (walk/postwalk #(if (rec-form? %) nil %) body)
        [b i & more] args]
    `(do (def ~layout-name ~fields)
         (defn- ~name ~args ~@plain)
         (defn- ~rec-name ~(conj args 'rec)
           ~@(walk/postwalk #(if (rec-form? %) (named-slots name fields %) %) body))
         ;; the body in statement position of the ray loop: its own loop and
         ;; exits stay inline (no function per ray, no closure)
         (defn- ~(all-name name) ~(into [b] more)
           (cast-loop! ~b ~i (do ~@plain))))))

(defmacro cast-loop!
  "The loop over every ray of RayBuffer `b` that each method's `cast-all!`
  runs: binds `i` to each ray index in turn, evaluates `walk-form` (the
  method's walk for ray i, called directly: no dispatch per ray), then sets
  ray i's distance to its length times its `corr` factor. Returns `b`."
  [b i walk-form]
  (let [b' (with-meta (gensym "b") {:tag 'raycaster.cast/RayBuffer})
        n (gensym "n") len (gensym "len") dist (gensym "dist") corr (gensym "corr")]
    `(let [~b' ~b ~n (.-n ~b') ~len (.-len ~b') ~dist (.-dist ~b') ~corr (.-corr ~b')]
       (loop [~i 0]
         (when (< ~i ~n)
           ~walk-form
           ;; deliberate mutation: the buffer is reused frame after frame
           (aset ~dist ~i (* (aget ~len ~i) (aget ~corr ~i)))
           (recur (inc ~i))))
       ~b')))

(defmacro grid-walk-fns
  "The `:walk`, `:walk-traced`, `:cast-all!`, `:cast-into!` and
  `:cast-traced!` of a registry entry
  (raycaster.cast.registry) whose walk takes no parameter: `walk` is called
  `(walk b i tiles w h ox oy max-dist)`, its traced twin `walk-rec` (see
  `defwalk`) with the StepBuffer last, and `:cast-all!` runs the walk
  inlined in the loop over the rays (`defwalk`'s `-all!` function). Each
  function calls the walk directly (a macro, so no dispatch per ray)."
  [walk walk-rec]
  `{:walk ~walk :walk-traced ~walk-rec
    :cast-all! (fn [b# grid# ox# oy# _step# max-dist#]
                 (~(all-name walk) b# (:tiles grid#) (:width grid#) (:height grid#) ox# oy# max-dist#))
    :cast-into! (fn [b# i# grid# ox# oy# _step# max-dist# _rep#]
                  (~walk b# i# (:tiles grid#) (:width grid#) (:height grid#) ox# oy# max-dist#))
    :cast-traced! (fn [b# i# grid# ox# oy# _step# max-dist# rec#]
                    (~walk-rec b# i# (:tiles grid#) (:width grid#) (:height grid#) ox# oy# max-dist# rec#))})
