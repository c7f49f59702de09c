(ns raycaster.stability
  "Where each casting method breaks: the named families of rays of
  `raycaster.families`, each ray cast by every method and by the exact
  reference. `raycaster.stability-test` asserts what each method guarantees
  and pins its known failures; `raycaster.stability-report` writes the table
  in docs/stability.md from the same data."
  (:refer-clojure :exclude [methods])
  (:require [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.families :as fam]))

;; --- running them ----------------------------------------------------------

(def methods
  "The methods the suite tries, as [label cast-options]: every entry of the
  registry (raycaster.cast.registry/stability-variants: the march at a
  coarse and a fine step)."
  (vec (mapcat registry/stability-variants registry/methods)))

(def repair-variants
  "The seed's walk with one repair at a time (raycaster.cast/repairs), all
  of them but one, then all of them, for the report: [label cast-options]."
  (let [ks [:parent :zero :side :step :origin]]
    (concat [["subcell" {:method :subcell}]]
            (for [k ks] [(str "+" (name k)) {:method :subcell :repairs #{k}}])
            (for [k ks] [(str "all but " (name k)) {:method :subcell :repairs (disj (set ks) k)}])
            [["subcell-fixed" {:method :subcell-fixed}]])))

(defn grazing?
  "True when the ray from `origin` along `dir` runs within rounding of a grid
  line: a unit direction component below 1e-9 in size while the origin's
  coordinate on that axis is within 1e-9 of an integer. The walks with
  floating-point positions (subcell, march) are not exact there; see the
  near-edge family."
  [origin dir]
  (let [[ux uy] (cast/unit dir)
        near-int? #(< (js/Math.abs (- % (js/Math.round %))) 1e-9)]
    (boolean (or (and (< (js/Math.abs ux) 1e-9) (near-int? (first origin)))
                 (and (< (js/Math.abs uy) 1e-9) (near-int? (second origin)))))))

(defn march-prediction
  "What the march must report for a ray whose exact first hit is at length
  `l-exact`: the first sample at or past it, k = ceil(l / step), computed in
  floats exactly as the march computes its samples. Returns `{:k k :cell [x
  y]}`; the march hits there when that cell is a wall, else it has jumped
  the wall."
  [{:keys [origin dir]} step l-exact]
  (let [[ux uy] (cast/unit dir)
        k (max 1 (js/Math.ceil (/ l-exact step)))
        ;; rounding may put sample k a hair before the exact hit: step past it
        k (if (< (* k step) l-exact) (inc k) k)
        t (* k step)]
    {:k k :cell [(js/Math.floor (+ (first origin) (* ux t)))
                 (js/Math.floor (+ (second origin) (* uy t)))]}))

(defn length-within?
  "True when `got` (a cast-ray result of casting options `opts` for case
  `c`) has a length within what its method's registry entry declares
  against `exact` (both hits in the same cell): `:rel-length` relative,
  `:length-error` absolute, or, for a march (`:length-beyond :step`), from
  the exact length to one step past it. True when the entry declares no
  bound (the faithful subcell: its errors are pinned instead)."
  [opts c exact got]
  (let [{:keys [rel-length length-error length-beyond]} (:expect (registry/method (:method opts)))
        l (:length exact) g (:length got) err (js/Math.abs (- g l))]
    (cond rel-length (<= err (* rel-length l))
          length-error (<= err (length-error c exact got))
          (= :step length-beyond) (<= (- l 1e-9) g (+ l (:step opts) 1e-9))
          :else true)))

(defn summarize
  "Statistics of a family's outcomes for one method: `:rays`, `:ties` (rays
  through a lattice corner before the hit or hitting next to one), `:wrong` (wrong hit/miss or cell,
  ties not counted), `:wrong-ties`, `:max-error` and `:mean-error` (map units,
  over rays both hit, ties included), `:max-rel-error` (error over the exact
  length; infinite for a non-zero error on a zero-length hit)."
  [outcomes]
  (let [errs (keep :error outcomes)
        rels (keep (fn [{:keys [error exact]}]
                     (when error
                       (let [l (:length exact)]
                         (cond (pos? l) (/ error l) (zero? error) 0 :else js/Infinity))))
                   outcomes)]
    {:rays (count outcomes)
     :ties (count (filter :tie? outcomes))
     :wrong (count (filter #(and (:wrong? %) (not (:tie? %))) outcomes))
     :wrong-ties (count (filter #(and (:wrong? %) (:tie? %)) outcomes))
     :max-error (if (seq errs) (apply max errs) 0)
     :mean-error (if (seq errs) (/ (reduce + errs) (count errs)) 0)
     :max-rel-error (if (seq rels) (apply max rels) 0)}))

(defn run
  "Every family (of `raycaster.families/families`) against every method (of
  `methods`, or `ms`): a vector of `{:family :method :outcomes :summary}`."
  ([] (run (fam/families)))
  ([fams] (run fams methods))
  ([fams ms]
   (vec (for [{:keys [name cases]} fams
              ;; the exact reference once per case and corner convention
              ;; (raycaster.families/exact-options), not once per method
              :let [exacts (memoize (fn [xo] (mapv #(fam/exact % xo) cases)))]
              [label opts] ms]
          (let [es (exacts (fam/exact-options (:method opts)))
                outs (mapv #(fam/outcome %1 opts %2) cases es)]
            {:family name :method label :opts opts :outcomes outs :summary (summarize outs)})))))
