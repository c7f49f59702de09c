(ns raycaster.page.failing
  "The explain mode's failing-ray search: the rays of the stability
  families (raycaster.families) where the current method disagrees with the
  exact reference, found once per method in slices across frames, then
  shown one after another at the step where the walk parts from the exact
  one."
  (:require [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.explain :as explain]
            [raycaster.families :as fam]
            [raycaster.page.core :refer [app timed!]]
            [raycaster.page.explain :as page-explain]
            [raycaster.page.tasks :as tasks]
            [raycaster.state.explain :as explain-state]))

;; the failing-ray search: the stability families once built, the failures
;; found per method label, the next one to show, the label being searched
(defonce failing-search (atom {:families nil :failures {} :fail-next {} :searching nil}))

(defn stability-families
  "The stability families (raycaster.families/families), made once (all at
  once: for an old link naming a case; the failing-ray search builds them
  across frames, `build-families!`)."
  []
  (or (:families @failing-search)
      (let [f (fam/families)] (swap! failing-search assoc :families f) f)))

(defn- cases-in
  "How many cases `families` (a vector of families) hold."
  [families]
  (reduce + 0 (map (comp count :cases) families)))

(defn- build-families!
  "Calls `(done families)` with the stability families: at once when they
  are made, else built a family (or a piece of one) per task
  (raycaster.families/family-steps), the browser drawing frames between
  them, the explain mode's note saying how far it is."
  [done]
  (if-let [f (:families @failing-search)]
    (done f)
    (let [steps (fam/family-steps 400)
          n (count steps)
          note! (fn [k] (swap! app assoc-in [:explain :note]
                               (str "Working: building the stability families (" k " of " n ")")))]
      (note! 0)
      (tasks/slices! {:init [0 []]
                      :step (fn [[k acc]] [(inc k) (fam/add-piece acc (timed! :family #((nth steps k))))])
                      ;; the cases a slice built
                      :work [:family-cases (fn [[_ a] [_ b]] (- (cases-in b) (cases-in a)))]
                      :done? (fn [[k]] (>= k n))
                      :progress (fn [[k]] (note! k))
                      :later? true
                      :finish (fn [[_ acc]]
                                (swap! failing-search assoc :families acc)
                                (done acc))}))))

(def ^:private search-slice
  "Cases of a family judged in one piece of the failing-ray search (20
  took up to 37 ms on the far family's map, a frame and more)."
  5)

(def ^:private search-pieces
  "The most pieces of `search-slice` cases one task of the search judges
  (fewer when 8 ms are up first): a bound on a task's work that does not
  depend on the machine's speed."
  4)

(defn- search-failures!
  "Finds the rays of `families` (the stability families) where `opts` disagree with the
  exact reference (raycaster.explain/failures, the same judgement) in
  slices across frames: pieces of `search-slice` cases, as many as fit in
  8 ms and at most `search-pieces`, then the browser draws a frame. The explain mode's note says how
  far it is. Calls `(done failures)` at the end."
  [families opts done]
  (let [jobs (vec (for [{:keys [cases] :as f} families
                        a (range 0 (count cases) search-slice)]
                    [f a (min (count cases) (+ a search-slice))]))
        n (count jobs)
        piece (fn [[f a b]]
                (mapv #(update % :index + a)
                      (explain/failures [(assoc f :cases (subvec (:cases f) a b))] opts)))]
    (tasks/slices! {:init [0 []]
                    :step (fn [[k acc]] [(inc k) (into acc (timed! :search-piece #(piece (nth jobs k))))])
                    :done? (fn [[k]] (>= k n))
                    :budget-ms 8
                    :max-steps search-pieces
                    ;; the cases a slice judged
                    :work [:search-cases (fn [[k0] [k1]] (reduce (fn [m [_ a b]] (+ m (- b a))) 0 (subvec jobs k0 k1)))]
                    :progress (fn [[k]]
                                (swap! app assoc-in [:explain :note]
                                       (str "Working: searching the stability families for a failing ray ("
                                            (js/Math.round (/ (* 100 k) n)) "%)")))
                    :finish (fn [[_ acc]] (done acc))})))

(defn- show-failure!
  "Sets up failing ray number `i` (mod their count) of `fails`, the
  failures of the method `label` names with options `opts`."
  [label opts fails]
  (if (empty? fails)
    (swap! app assoc-in [:explain :note]
           (str "No failing ray: " label " agrees with the exact reference on every ray of the stability families."))
    (let [i (get-in @failing-search [:fail-next label] 0)
          {:keys [family index case]} (nth fails (mod i (count fails)))
          w (explain/walk (:grid case) case opts (page-explain/recorder))
          k (explain/parting-step w)
          per (frequencies (map :family fails))
          counts (str/join ", " (for [f (distinct (map :family fails))] (str f " " (per f))))]
      (swap! failing-search assoc-in [:fail-next label] (inc i))
      (swap! app explain-state/show-case
             {:grid (:grid case) :origin (:origin case) :dir (:dir case)
              :label (str family " #" index) :step k
              :note (str "Failing ray " (inc (mod i (count fails))) " of " (count fails) " for " label
                         " in the stability families (" counts "): " family " #" index ", "
                         (if k (str "parts from the exact walk at step " k) "same walk, different end"))}))))

(defn show-failing-ray!
  "Sets up the next ray of the stability families (raycaster.families)
  where the current method disagrees with the exact reference: its map and
  pose, shown at the step where its walk parts from the exact walk. The
  failures of a method are found once, in slices across frames
  (`search-failures!`); a press while searching does nothing."
  []
  (let [s @app
        opts (cast/check-options {:method (:method s) :step (:step s)})
        label (str (name (:method s)) (when (registry/param? (:method s) :step) (str " " (:step s))))]
    (if-let [fails (get-in @failing-search [:failures label])]
      (show-failure! label opts fails)
      (when-not (:searching @failing-search)
        (swap! failing-search assoc :searching label)
        (build-families!
         (fn [families]
           (search-failures! families opts
                             (fn [fails]
                               (swap! failing-search #(-> % (assoc-in [:failures label] fails) (dissoc :searching)))
                               (show-failure! label opts fails)))))))))
