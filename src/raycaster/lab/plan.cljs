(ns raycaster.lab.plan
  "What a Lab run measures, as data: its forms (quick and full) and the
  stages of a run, each a thunk making a `raycaster.lab.measure` task; and
  how the stages' figures become one result, in the bench's schema
  (bench/results/latest.json: `cost` and `accuracy` entries with a
  `label`) plus the current map and pose's figures under `current`."
  (:require [clojure.string :as str]
            [raycaster.cast.registry :as registry]
            [raycaster.lab.faces :as faces]
            [raycaster.lab.measure :as measure]
            [raycaster.lab.warmup :as warmup]))

(def forms
  "The Lab's forms: march steps, rays a view, samples, ms a sample (the full
  form is `npm run bench`'s configuration; both cast the bench's rays a
  view, since a method's cost per ray may depend on them: `faces` walks a
  view's edges whatever their count), the warm-up rule (the same in
  both: `raycaster.lab.warmup/rule`; the quick form is quick by its fewer
  and shorter samples, not by a shorter warm-up), and the rays a unit of
  work of a stepped method casts (its view is cast in parts of `:ray-chunk`
  rays, so that a fine march's long view does not hold a frame back; the
  other methods' views are cast whole)."
  {:quick {:steps [1 0.1 0.01] :rays measure/rays-per-view :samples 5 :min-ms 5 :warm warmup/rule :ray-chunk 64
           ;; faces beside dda: timed batches of reps frames or min-ms
           :faces {:reps 3 :rounds 3 :min-ms 5}}
   :full {:steps [1 0.5 0.25 0.1 0.05 0.01 0.001] :rays measure/rays-per-view
          :samples 9 :min-ms 20 :warm warmup/rule :ray-chunk 64
          ;; bench/faces_compare.js's reps and rounds
          :faces {:reps 25 :rounds 9 :min-ms 20}}})

(def faces-columns
  "The column counts of the Lab's `faces` stage (raycaster.lab.faces)."
  faces/columns)

(defn faces-step-rays
  "The most rays one step of the `faces` stage casts with `cams` poses: its
  setup, dda's frame and faces's at the most columns (a timed step casts
  one frame a pose at least: a frame cannot be cut)."
  [cams]
  (* 2 cams (apply max faces-columns)))

(def projection
  "The projection of every Lab measurement (the chart's)."
  :plane)

(defn form-config
  "The configuration of form `form` (:quick or :full) with `rays` rays a view
  when given (a positive integer), else the form's own."
  [form rays]
  (let [c (or (forms form) (throw (ex-info (str "unknown Lab form " (pr-str form)) {})))]
    (cond-> (assoc c :form form)
      (and (number? rays) (pos? rays)) (assoc :rays (js/Math.round rays)))))

(defn current-scene
  "The current map `grid` and camera `cam` ({:pos :angle :fov}) as a scene
  of one view."
  [grid cam]
  [{:grid grid :cam cam}])

(defn stages
  "The stages of a run of config `c` over the bench's `bench-views` and the
  `current` scene (one view, or nil to leave it out), in order: per
  scene, the cost of every variant (one stage: their samples interleaved,
  `raycaster.lab.measure/costs-task`), then every variant's accuracy (a
  stage each); last, with a current view, `faces` beside `dda` on it at
  each column count (raycaster.lab.faces). Each is `{:scene (:bench or
  :current) :kind (:cost, :accuracy or :faces) :label :name :make}`, a
  cost stage's `:labels` its variants' (its figures in that order);
  `:make` a thunk giving the task."
  [c bench-views current current-key]
  (let [vs (measure/variants (:steps c))
        ;; only a stepped method's view is cast in parts: the others' whole
        ;; views are short, and cast whole as the bench casts them (a part
        ;; changes what `faces` walks: it walks each part's edges)
        opts (fn [v] (assoc (select-keys c (if (:step v) [:rays :samples :min-ms :warm :ray-chunk] [:rays :samples :min-ms :warm]))
                            :method (:method v) :step (or (:step v) 0) :projection projection))]
    (into (vec (for [[scene views k] (cond-> [[:bench bench-views :bench]]
                                       current (conj [:current current current-key]))
                     :let [where (if (= scene :bench) "bench scenes" "current view")]
                     stage (cons {:scene scene :kind :cost :labels (mapv :label vs)
                                  :name (str where ": cost of every method, samples in turn")
                                  :make #(measure/costs-task views (mapv opts vs))}
                                 (for [v vs]
                                   {:scene scene :kind :accuracy :label (:label v)
                                    :name (str where ": accuracy of " (:label v))
                                    :make #(measure/accuracy-task views k (opts v))}))]
                 stage))
          ;; the current view's picture from the fewest rays: faces beside dda
          ;; at each column count (the bench's faces chart, for this map)
          (when-let [{:keys [grid cam]} (first current)]
            [{:scene :current :kind :faces :label "faces"
              :name "current view: faces beside dda"
              :make #(faces/task grid [cam] (assoc (:faces c) :now measure/now
                                                   :chunk-rays measure/default-chunk-rays))}]))))

(defn- labelled
  "A stage's figures as entries with their `:label`: a cost stage's one
  each of its `:labels`, another stage's one."
  [stage result]
  (if-let [ls (:labels stage)]
    (mapv #(assoc %1 :label %2) result ls)
    [(assoc result :label (:label stage))]))

(defn result
  "The results of a run: `done` the [stage figures] pairs in stage order,
  `c` its config, `info` a map merged in (machine, date, page, lab). The
  bench scenes' figures go to `:cost` and `:accuracy`, the current view's
  to `:current` (with `current-info`), its faces stage's to `:faces` (the
  bench's schema: bench/faces_compare.js's rows, for one map and pose)."
  [c done info current-info]
  (let [pick (fn [scene kind] (vec (for [[s r] done :when (and (= scene (:scene s)) (= kind (:kind s)))
                                         x (labelled s r)]
                                     x)))]
    (merge info
           {:config (select-keys c [:form :steps :rays :samples :min-ms :warm :ray-chunk :faces])
            :cost (pick :bench :cost)
            :accuracy (pick :bench :accuracy)}
           (when-let [f (first (pick :current :faces))]
             {:faces (assoc (dissoc f :label) :clock "wall")})
           (when current-info
             {:current (assoc current-info :cost (pick :current :cost)
                              :accuracy (pick :current :accuracy))}))))

(defn- snake [k] (str/replace (name k) "-" "_"))

(defn ->js
  "`x` as plain JS data, keys snake_case as in bench/results/latest.json."
  [x]
  (clj->js x :keyword-fn snake))

(defn method-names
  "The registry's methods as plain data, for the results' `page`."
  []
  (mapv (fn [m] {:id (name (:id m)) :label (:label m) :stepped (contains? (:params m) :step)})
        registry/methods))
