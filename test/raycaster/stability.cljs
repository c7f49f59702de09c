(ns raycaster.stability
  "Where each casting method breaks: the named families of rays of
  `raycaster.families`, each ray cast by every method and by the exact
  reference. `raycaster.stability-test` asserts what each method guarantees
  and pins its known failures; `raycaster.stability-report` writes the table
  in docs/stability.md from the same data."
  (:refer-clojure :exclude [methods])
  (:require [raycaster.cast :as cast]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]))

;; --- running them ----------------------------------------------------------

(def methods
  "The methods the suite tries, as [label cast-options]."
  [["subcell" {:method :subcell}]
   ["subcell-fixed" {:method :subcell-fixed}]
   ["dda" {:method :dda}]
   ["march 0.1" {:method :march :step 0.1}]
   ["march 0.01" {:method :march :step 0.01}]])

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

(defn near-corner?
  "True when a ray along `dir`, not axis-aligned, hits at `[x y]` within 1e-9
  of a lattice corner in both coordinates: in floating point that is a
  corner tie. (A ray along a grid line meets lattice points without any tie:
  its row or column is fixed.)"
  [[x y] dir]
  (let [[ux uy] (cast/unit dir)]
    (boolean (and x (> (js/Math.abs ux) 1e-9) (> (js/Math.abs uy) 1e-9)
                  (< (js/Math.abs (- x (js/Math.round x))) 1e-9)
                  (< (js/Math.abs (- y (js/Math.round y))) 1e-9)))))

(defn outcome
  "One case cast by the method with `opts` and by the exact reference:
  `{:case c :exact e :got g :tie? :wrong? :error}`, where `:tie?` means the
  exact ray passed exactly through a lattice corner or hits within 1e-9 of
  one, `:wrong?` means a different
  hit or miss or a different wall cell, and `:error` is the absolute length
  difference in map units when both hit (nil otherwise)."
  [{:keys [grid origin dir] :as c} opts]
  (let [e (exact/cast-exact grid origin dir
                           {:corner (if (= :dda (:method opts)) :y-first :diagonal)})
        g (cast/cast-ray grid origin dir opts)
        both (and (:hit? e) (:hit? g))]
    {:case c :exact e :got g :tie? (or (boolean (:corner-tie? e)) (near-corner? (:point e) dir))
     :wrong? (or (not= (:hit? e) (:hit? g)) (and both (not= (:cell e) (:cell g))))
     :error (when both (js/Math.abs (- (:length g) (:length e))))}))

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
              [label opts] ms]
          (let [outs (mapv #(outcome % opts) cases)]
            {:family name :method label :opts opts :outcomes outs :summary (summarize outs)})))))
