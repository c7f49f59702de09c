(ns raycaster.cast
  "Macros for raycaster.cast: writing a ray's results inline, so the walks
  call no function per ray (a call would box its float arguments)."
  (:refer-clojure :exclude [cast methods])
  (:require [clojure.walk :as walk]))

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
  "Doubles per recorded step in a StepBuffer (raycaster.cast/step-stride)."
  16)

(defmacro rec!
  "Inside a `defwalk` body: writes the values `vs` into step `n` (1-based)
  of StepBuffer `rec`, from slot `offset` of that step, and counts the step.
  Steps beyond the buffer's capacity are counted, not stored. In the walk
  without a recorder the form is removed at compile time."
  [rec n offset & vs]
  (let [r (with-meta (gensym "rec") {:tag 'raycaster.cast/StepBuffer})
        k (gensym "n") base (gensym "base") d (gensym "data")]
    `(let [~r ~rec ~k ~n]
       (when (and (>= ~k 1) (<= ~k (.-capacity ~r)))
         (let [~base (+ (* (- ~k 1) ~stride) ~offset) ~d (.-data ~r)]
           ~@(map-indexed (fn [j v] `(aset ~d (+ ~base ~j) ~v)) vs)))
       (when (> ~k (aget (.-count ~r) 0)) (aset (.-count ~r) 0 ~k))
       nil)))

(defn- strip-rec
  "`form` with every `(rec! ...)` form removed (replaced by nil)."
  [form]
  (walk/postwalk
   (fn [f] (if (and (seq? f) (= 'rec! (first f))) nil f))
   form))

(defmacro defwalk
  "Defines a walk twice from one source: `name`, taking `args`, with every
  `(rec! rec ...)` form of `body` removed at compile time (the renderer's
  walk: not one instruction of recording), and `rec-name`, taking `args`
  and one more, a StepBuffer `rec` the body's `rec!` forms write each step
  into (the explain mode's trace). One implementation, so the trace is the
  walk the renderer runs."
  [name rec-name args & body]
  `(do (defn- ~name ~args ~@(strip-rec body))
       (defn- ~rec-name ~(conj args 'rec) ~@body)))
