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
  `(walk b i tiles w h dc dop ox oy max-dist)` (dc dop: the grid's door
  cells and open fractions, see `open-at`), its traced twin `walk-rec` (see
  `defwalk`) with the StepBuffer last, and `:cast-all!` runs the walk
  inlined in the loop over the rays (`defwalk`'s `-all!` function). Each
  function calls the walk directly (a macro, so no dispatch per ray)."
  [walk walk-rec]
  `{:walk ~walk :walk-traced ~walk-rec
    :cast-all! (fn [b# grid# ox# oy# _step# max-dist#]
                 (~(all-name walk) b# (:tiles grid#) (:width grid#) (:height grid#)
                  (:cells (:doors grid#)) (:open (:doors grid#)) ox# oy# max-dist#))
    :cast-into! (fn [b# i# grid# ox# oy# _step# max-dist# _rep#]
                  (~walk b# i# (:tiles grid#) (:width grid#) (:height grid#)
                         (:cells (:doors grid#)) (:open (:doors grid#)) ox# oy# max-dist#))
    :cast-traced! (fn [b# i# grid# ox# oy# _step# max-dist# rec#]
                    (~walk-rec b# i# (:tiles grid#) (:width grid#) (:height grid#)
                             (:cells (:doors grid#)) (:open (:doors grid#)) ox# oy# max-dist# rec#))})

;; --- doors: the leaf test every walk makes -------------------------------------
;;
;; The one place the walks decide a door's leaf (raycaster.door is the
;; geometry: the leaf of `|` in cell (i, j) is the segment x = i + 1/2,
;; s = y - j in [0, 1 - f) at open fraction f; of `-`, y = j + 1/2, s =
;; x - i). Tie convention, shared with the exact reference
;; (raycaster.exact/leaf-t-exact): the leaf is half open, so a ray through
;; the closed end (s = 0) hits it and a ray through the open edge (s = 1 -
;; f) passes; a ray in the leaf's plane (its across component zero) never
;; meets it (the leaf has no thickness); a ray starting on the leaf hits it
;; at length 0. Tile codes are raycaster.grid's: 124 `|`, 45 `-`.

(def ^:private jamb
  "Added to a wall's tile code in a RayBuffer's `tile` slot when the ray
  hit that wall from inside a door cell (its face is a door's jamb); tile
  codes are ASCII, below it (raycaster.cast/jamb-flag reads it)."
  256)

(defmacro jamb-flag
  "The tile flag of a jamb hit, as a literal."
  []
  jamb)

(defmacro door-tile?
  "True when tile code `t` (a local) is a door's."
  [t]
  `(or (== ~t 124) (== ~t 45)))

(defmacro open-at
  "The open fraction of the door in cell index `idx`: a binary search of
  `dc` (the door cells, increasing, an Int32Array) read from `dop` (the
  fractions, aligned with dc; nil: every door closed). 0 for a cell not
  in dc. Bounded: at most 32 halvings."
  [dc dop idx]
  (let [lo (gensym "lo") hi (gensym "hi") mid (gensym "mid") m (gensym "m")
        dc' (with-meta (gensym "dc") {:tag 'js}) dop' (with-meta (gensym "dop") {:tag 'js})]
    `(let [~dc' ~dc ~dop' ~dop]
       (if (nil? ~dop')
         0
         (loop [~lo 0 ~hi (- (.-length ~dc') 1)]
           (if (> ~lo ~hi)
             0
             (let [~mid (bit-shift-right (+ ~lo ~hi) 1) ~m (aget ~dc' ~mid)]
               (cond (< ~m ~idx) (recur (+ ~mid 1) ~hi)
                     (> ~m ~idx) (recur ~lo (- ~mid 1))
                     :else (aget ~dop' ~mid)))))))))

(defmacro leaf-t
  "The ray parameter t >= 0 at which the ray o + t d meets the leaf of door
  tile `tile` in cell (cx, cy) at open fraction `f`, or -1 when it does not
  (see the convention above). All arguments are locals or numbers. `mode`:
  `:exact` decides the leaf's two ends exactly for the given doubles (a
  float comparison proven by its error bound, else
  raycaster.exact/leaf-t-exact), `:float` in doubles alone, `:f32` with
  every operation rounded to float32."
  [tile cx cy ox oy dx dy f mode]
  (let [r (if (= mode :f32) (fn [e] `(js/Math.fround ~e)) identity)
        [x? pa oa da ob db cb t q v e ve] (map gensym ["x" "pa" "oa" "da" "ob" "db" "cb" "t" "q" "v" "e" "ve"])]
    `(let [~x? (== ~tile 124)
           ;; across the leaf (its plane pa) and along it (the leaf's s = v - cb)
           ~pa (+ (if ~x? ~cx ~cy) 0.5)
           ~oa (if ~x? ~ox ~oy) ~da (if ~x? ~dx ~dy)
           ~ob (if ~x? ~oy ~ox) ~db (if ~x? ~dy ~dx)
           ~cb (if ~x? ~cy ~cx)]
       (if (zero? ~da)
         -1
         (let [~t ~(r `(/ ~(r `(- ~pa ~oa)) ~da))]
           (if (< ~t 0)
             -1
             (let [~q ~(r `(* ~db ~t))
                   ~v ~(r `(+ ~ob ~q))
                   ;; the open edge: raycaster.door/leaf-end
                   ~e ~(r `(- 1 ~f))
                   ~ve ~(r `(+ ~cb ~e))]
               ~(if (= mode :exact)
                  ;; |fl(v) - v| <= 4u (|ob| + 2 |q|) (two roundings of t, one
                  ;; each of the product and the sum, u = 2^-53) and |fl(ve) -
                  ;; (cb + 1 - f)| <= 2u (|cb| + 1): 2^-49 (|ob| + |q| + |cb| + 1)
                  ;; bounds both with room; within it the exact reference decides
                  (let [err (gensym "err") lo (gensym "lo") hi (gensym "hi")]
                    `(let [~err (* 1.7763568394002505e-15
                                   (+ (js/Math.abs ~ob) (js/Math.abs ~q) (js/Math.abs ~cb) 1))
                           ~lo (- ~v ~cb) ~hi (- ~ve ~v)]
                       (if (if (and (> (js/Math.abs ~lo) ~err) (> (js/Math.abs ~hi) ~err))
                             (and (> ~lo 0) (> ~hi 0))
                             (some? (raycaster.exact/leaf-t-exact ~ox ~oy ~dx ~dy ~cx ~cy ~tile ~f)))
                         ~t -1)))
                  `(if (and (>= ~v ~cb) (< ~v ~ve)) ~t -1)))))))))

(defmacro leaf-sample?
  "True when point (x, y) in the cell (cx, cy) of door tile `tile` at open
  fraction `f` lies in the leaf as a point test sees it (the march's):
  within `thickness` past the leaf's plane in the ray's direction (dx, dy)
  (a slab behind the plane, so a sample that meets it is never before the
  leaf) and on the leaf's covered part along it, s in [0, 1 - f)."
  [tile cx cy x y dx dy f thickness]
  `(let [x?# (== ~tile 124)
         pa# (+ (if x?# ~cx ~cy) 0.5)
         a# (if x?# ~x ~y) da# (if x?# ~dx ~dy)
         s# (- (if x?# ~y ~x) (if x?# ~cy ~cx))
         past# (if (> da# 0) (- a# pa#) (- pa# a#))]
     (and (not (zero? da#)) (>= past# 0) (< past# ~thickness) (>= s# 0) (< s# (- 1 ~f)))))

(defmacro leaf-hit!
  "Writes the hit on the leaf of door tile `tile` in cell (cx, cy), met at
  ray parameter `t` of o + t d (|d| = `norm`; `l0` the length walked
  before o), into slot `i` of RayBuffer `b`: length l0 + t norm, the point
  on the leaf's plane, the door's cell and tile, side x for `|` and y for
  `-`, `n` steps, and in `door-u` the door texture's u (raycaster.door/
  leaf-u: s + f). A length beyond `max-dist` is a miss there instead."
  [b i tile cx cy ox oy dx dy t norm l0 f n max-dist]
  (assert (and (symbol? b) (symbol? i)) "leaf-hit!: b and i must be symbols")
  (let [bt (with-meta b {:tag 'raycaster.cast/RayBuffer})]
    `(let [l# (+ ~l0 (* ~t ~norm))]
       (if (> l# ~max-dist)
         (let [s# (/ (- ~max-dist ~l0) ~norm)]
           (miss! ~b ~i ~max-dist (+ ~ox (* ~dx s#)) (+ ~oy (* ~dy s#)) ~n))
         (let [x?# (== ~tile 124)
               hx# (if x?# (+ ~cx 0.5) (+ ~ox (* ~dx ~t)))
               hy# (if x?# (+ ~oy (* ~dy ~t)) (+ ~cy 0.5))]
           (aset (.-door-u ~bt) ~i (+ (if x?# (- hy# ~cy) (- hx# ~cx)) ~f))
           (hit! ~b ~i l# hx# hy# ~cx ~cy ~tile (if x?# 0 1) ~n))))))

(def ^:private leaf-fns
  "The leaf test function of each mode (raycaster.cast.core, each made
  by `defleaf-hit` from `leaf-t` and `leaf-hit!`)."
  {:exact 'raycaster.cast.core/leaf-hit-exact!
   :float 'raycaster.cast.core/leaf-hit-float!
   :f32 'raycaster.cast.core/leaf-hit-f32!})

(defmacro defleaf-hit
  "Defines `name`, the leaf test of door cells for `mode` (see `leaf-t`):
  `(name b i tile idx cx cy ox oy dx dy norm l0 n max-dist dc dop)` tests
  the leaf of door tile `tile` in cell (cx, cy) (index idx) for the ray o +
  t d, and when the ray meets it writes the hit (`leaf-hit!`) and returns
  true; else false (the ray passes the open part). A function, called only
  on entering a door cell, so the walks' loops stay plain expressions."
  [name mode]
  `(defn ~(with-meta name {:tag 'boolean})
     [b# i# tile# idx# cx# cy# ox# oy# dx# dy# norm# l0# n# max-dist# dc# dop#]
     (let [f# (open-at dc# dop# idx#)
           t# (leaf-t tile# cx# cy# ox# oy# dx# dy# f# ~mode)]
       (if (< t# 0)
         false
         (do (leaf-hit! b# i# tile# cx# cy# ox# oy# dx# dy# t# norm# l0# f# n# max-dist#) true)))))

(defmacro cell-ends?
  "The cell test of every grid walk, for a cond's (or if's) test: true
  when the ray ends in cell (cx, cy) (index `idx` = cy w + cx, on the map
  of `tiles`). An empty cell: false. A wall: true (its clause's body,
  `cell-hit!`, writes the hit). A door cell: the leaf test of `mode` (see
  `leaf-t`; `dc` `dop` the doors, see `open-at`) from o along d, which
  writes a leaf hit itself (length l0 + t norm, `n` steps; beyond
  `max-dist` a miss there) and is true, else false: the ray passes the
  open part and walks on. Plain boolean expressions (no closure, nothing
  allocated): the leaf test is a call made only on entering a door cell."
  [{:keys [b i tiles dc dop idx cx cy ox oy dx dy norm l0 n mode max-dist]}]
  (assert (and (symbol? b) (symbol? i)) "cell-ends?: b and i must be symbols")
  ;; if, not and / or: a call among their operands would make them bind a
  ;; local, a closure in a test's position
  `(if (zero? (aget ~tiles ~idx))
     false
     (if (door-tile? (aget ~tiles ~idx))
       (~(leaf-fns mode) ~b ~i (aget ~tiles ~idx) ~idx ~cx ~cy ~ox ~oy ~dx ~dy ~norm ~(or l0 0)
        ~n ~max-dist ~dc ~dop)
       true)))

(defmacro cell-hit!
  "The body of the clause whose test is `cell-ends?`: for a wall,
  `wall-form` evaluated with `tsym` bound to the wall's tile code plus
  `jamb-flag` when the cell the ray was in before (index `prev`, -1: none)
  is a door cell (the face is the door's jamb); for a door, nothing (its
  leaf's hit is written)."
  [{:keys [tiles idx prev]} [tsym] wall-form]
  `(when-not (door-tile? (aget ~tiles ~idx))
     (let [prev# ~prev
           ~tsym (if (and (>= prev# 0) (door-tile? (aget ~tiles prev#)))
                   (+ (aget ~tiles ~idx) ~jamb)
                   (aget ~tiles ~idx))]
       ~wall-form)))

(defmacro defleaf-sample
  "Defines `name`, the march's leaf test of a sample in a door cell:
  `(name b i tile idx cx cy x y dx dy t n thickness dc dop)` is true, the
  hit written at the sample (the door's cell and tile, side x for `|`, y
  for `-`, `door-u` the texture's u there), when the sample (x, y) at
  length t meets the leaf as `leaf-sample?` sees it (a slab `thickness`
  deep behind the plane along the unit direction (dx, dy)); else false."
  [name]
  (let [b (with-meta 'b {:tag 'raycaster.cast/RayBuffer})]
    `(defn ~(with-meta name {:tag 'boolean})
       [~b ~'i ~'tile ~'idx ~'cx ~'cy ~'x ~'y ~'dx ~'dy ~'t ~'n ~'thickness ~'dc ~'dop]
       (let [~'f (open-at ~'dc ~'dop ~'idx)]
         (if (leaf-sample? ~'tile ~'cx ~'cy ~'x ~'y ~'dx ~'dy ~'f ~'thickness)
           (let [~'x? (== ~'tile 124)]
             (aset (.-door-u ~b) ~'i (+ (if ~'x? (- ~'y ~'cy) (- ~'x ~'cx)) ~'f))
             (hit! ~'b ~'i ~'t ~'x ~'y ~'cx ~'cy ~'tile (if ~'x? 0 1) ~'n)
             true)
           false)))))

(defmacro sample-ends?
  "The march's sample test, for a cond's test: true when the sample (x, y)
  at length `t` in cell (cx, cy) (index `idx`, on the map) ends the ray.
  An empty cell: false. A wall: true (the clause's body, `cell-hit!` with
  the previous sample's cell as `prev`, writes the hit). A door cell: the
  call raycaster.cast.core/leaf-sample-hit! (`defleaf-sample`), which
  writes a hit on the leaf and is true, else false."
  [{:keys [b i tiles dc dop idx cx cy x y dx dy t n thickness]}]
  `(if (zero? (aget ~tiles ~idx))
     false
     (if (door-tile? (aget ~tiles ~idx))
       (raycaster.cast.core/leaf-sample-hit! ~b ~i (aget ~tiles ~idx) ~idx ~cx ~cy ~x ~y ~dx ~dy ~t ~n
                                             ~thickness ~dc ~dop)
       true)))
