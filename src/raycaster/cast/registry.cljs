(ns raycaster.cast.registry
  "The casting methods, one namespace each (raycaster.cast.*), listed once,
  in the order the page, the CLI, the stability suite, the fuzz and the
  benchmark show them. Adding a method is one namespace and one line here.

  Each entry is a map, data for the rest of the program:
  - `:id` (keyword), `:label` (string), `:doc` (one line);
  - `:params`, the method's parameters (march's `:step`), each with a
    default and a minimum;
  - `:cast-all!` `(fn [b grid ox oy step max-dist])`, every ray of a
    RayBuffer, the method's walk called directly in one loop (dispatch once
    per batch, not per ray); `:cast-into!` `(fn [b i grid ox oy step
    max-dist rep])` one ray; `:cast-traced!` `(fn [b i grid ox oy step
    max-dist rec])` one ray into a StepBuffer; `:walk` and `:walk-traced`,
    the two functions one `defwalk` makes (the renderer's, the recorder's);
  - `:step-layout` the recorded step's named fields and `:read-step` `(fn
    [field-fn k])` the step as a map (every method gives `:k` and
    `:new-point`), `:start-cell` and `:after-cell` (functions of a step: the
    cell the walk starts in, nil if it does not say, and the cell it is in
    after the step), `:trail` (how many earlier points the explain view
    dots, when not all), `:words` `(fn [walk step ctx])` the explain text
    lines and `:shapes` `(fn [walk step ctx])` the step's own rects, lines
    and points (map units);
  - `:corner` the exact reference's corner convention to compare with
    (`:y-first` or `:diagonal`);
  - `:expect`, what the stability suite may expect: `:cells` `:exact` (no
    wrong cell, ties included, and lengths within `:rel-length` relative)
    or `:pinned` (wrong cells counted and pinned by
    raycaster.stability-test); `:length-error` `(fn [case exact got])` the
    bound, map units, on a right-cell hit's length error; `:length-beyond
    :step` (a march: never before the exact hit, at most a step past it);
  - `:check` `(fn [n grid opts])`, optional: throws a one-line error when
    `n` rays on `grid` exceed the method's limits (march's sample budget,
    fixed point's map size); `:limits`, those limits as data;
  - `:exact-fallback?` true when directions of
    raycaster.cast/exact-fallback? are handed to the rational reference
    (nothing recorded); `:max-steps` `(fn [w h step])` the most steps a
    ray may report; `:frame-stats` `(fn [])`, optional: what the last
    `:cast-all!` walked and filled (`:walked`, `:filled`, ...), for a method
    that answers more rays than it walks."
  (:refer-clojure :exclude [methods])
  (:require [clojure.string :as str]
            [raycaster.cast.dda :as dda]
            [raycaster.cast.dda-f32 :as dda-f32]
            [raycaster.cast.dda-fixed :as dda-fixed]
            [raycaster.cast.faces :as faces]
            [raycaster.cast.march :as march]
            [raycaster.cast.subcell :as subcell]))

(def methods
  "The registry: the casting methods' entries, in UI order."
  [subcell/subcell
   subcell/subcell-fixed
   dda/dda
   march/march
   dda-f32/dda-f32
   dda-fixed/dda-fixed
   faces/faces])

(def ids
  "The methods' ids, in registry order."
  (mapv :id methods))

(def by-id
  "The registry entries by id."
  (into {} (map (juxt :id identity)) methods))

(defn method
  "The registry entry of method `id`; throws a one-line error naming the
  known ones when there is none."
  [id]
  (or (by-id id)
      (throw (ex-info (str "unknown method " (pr-str id) "; expected one of "
                           (str/join ", " (map :label methods)))
                      {:option :method}))))

(defn param-default
  "The default of parameter `k` of `m` (an entry), or nil."
  [m k]
  (get-in m [:params k :default]))

(defn param?
  "True when method `id` (a keyword) takes parameter `k` (its entry's
  `:params` has it); false for an unknown id."
  [id k]
  (contains? (:params (by-id id)) k))

(def default-method
  "The id of the method the page, the CLI and the cast API use when none is
  named: the exact DDA."
  (:id dda/dda))

(def meter-reference
  "The id of the method the page's meter compares every other one with
  (column heights and texels against it), and whose HUD line says \"error
  vs\" it."
  (:id dda/dda))

(defn stability-variants
  "The suite's variants of entry `m`, as [label cast-options]: one per
  method, march at a coarse and a fine step."
  [m]
  (if (contains? (:params m) :step)
    [[(str (:label m) " 0.1") {:method (:id m) :step 0.1}]
     [(str (:label m) " 0.01") {:method (:id m) :step 0.01}]]
    [[(:label m) {:method (:id m)}]]))
