(ns raycaster.cast.registry-test
  "The contract every casting method of raycaster.cast.registry meets, by
  registering: its results against the exact reference within what its
  entry declares (`:expect`) on every stability family and on named edge
  cases; its traced steps are its walk and end at its result; its
  renderer's walk holds no recording code; its entry has what the rest of
  the program reads. A new method gets all of it with its registry line."
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.stability :as st]
            [raycaster.test-util :as u :refer [each]]))

(def ^:private edge-cases
  "Named edge cases, beyond the families."
  [{:name "axis +x" :grid u/box :origin [2.5 2.5] :dir [1 0]}
   {:name "axis -y, -0.0" :grid u/box :origin [2.5 2.5] :dir [u/neg-zero -1]}
   {:name "45 degrees from a cell centre" :grid u/box :origin [2.5 2.5] :dir [1 1]}
   {:name "45 degrees from a lattice point" :grid u/box :origin [2 2] :dir [-1 1]}
   {:name "origin on a vertical edge, facing -x" :grid u/box :origin [2 2.5] :dir [-1 0.3]}
   {:name "origin on a corner, along the edge" :grid u/box :origin [2 2] :dir [0 1]}
   {:name "starts in a wall" :grid u/box :origin [0.5 0.5] :dir [1 0]}
   {:name "starts off the map" :grid u/box :origin [7 7] :dir [1 0]}
   {:name "leaves the map" :grid u/open-field :origin [1.5 1.5] :dir [-1 -0.2]}
   {:name "on the map's edge, outward" :grid u/open-field :origin [0 1.5] :dir [-1 0]}
   {:name "subnormal component" :grid u/box :origin [2.5 2.2] :dir [5e-324 1]}
   {:name "huge components" :grid u/box :origin [2.5 2.2] :dir [1e308 -1.7e308]}])

(def ^:private fams (delay (fam/families 40)))

(defn- all-cases
  "[name case] of every edge case and of the first `per-family` cases (all
  when not given) of every stability family."
  ([] (all-cases js/Infinity))
  ([per-family]
   (concat (for [c edge-cases] [(:name c) c])
           (for [{:keys [name cases]} @fams, [i c] (map-indexed vector (take per-family cases))]
             [(str name " " i) c]))))

(deftest every-entry-has-what-the-program-reads
  (is (= registry/ids (distinct registry/ids)) "ids are unique")
  (is (= cast/methods registry/ids) "raycaster.cast/methods is the registry's order")
  (each [m registry/methods]
    (testing (:label m)
      (is (keyword? (:id m)))
      (is (= (name (:id m)) (:label m)) "the label is the id's name (the URL and CLI spell it)")
      (each [k [:cast-all! :cast-into! :cast-traced! :walk :walk-traced :read-step :start-cell
                 :after-cell :words :shapes :max-steps]]
        (is (ifn? (get m k)) (str k)))
      (is (#{:y-first :diagonal} (:corner m)))
      (is (#{:exact :pinned} (get-in m [:expect :cells])))
      (is (vector? (:step-layout m)))
      (is (<= (count (:step-layout m)) cast/step-stride) "the layout fits the stride"))))

(deftest every-method-is-within-its-declaration
  (each [m registry/methods
          [label opts] (registry/stability-variants m)
          [case-name c] (all-cases)
          :let [{:keys [exact got wrong? tie?]} (fam/outcome c opts)
                {:keys [grid]} c]]
    (testing (str label " " case-name " " (pr-str (:origin c)) " " (pr-str (:dir c)))
      (let [bound ((:max-steps m) (:width grid) (:height grid) (:step opts))]
        (is (<= (:steps got) bound) "terminates within its own bound"))
      (is (js/isFinite (:length got)) "a finite length")
      (when (:hit? got)
        (let [wall? (apply grid/solid? grid (:cell got))] (is wall? "a hit is a wall")))
      (when (= :exact (get-in m [:expect :cells]))
        (is (not wrong?) "exact: the reference's cell, ties included"))
      (when (and (:hit? exact) (:hit? got) (not wrong?))
        (let [ok (st/length-within? opts c exact got)]
          (is ok (str "length " (:length got) " vs exact " (:length exact))))))))

(def ^:private recorder
  "The one step recorder of `traced`, reused from ray to ray as the page
  reuses its own."
  (delay (cast/step-buffer 4096)))

(defn- traced
  "Casts case `c` with `cast-traced!` and with `cast-all!` (one ray): [traced
  plain steps count]."
  [{:keys [grid origin dir]} method step]
  (let [[ox oy] origin [dx dy] dir
        b (cast/ray-buffer 1) b2 (cast/ray-buffer 1) rec @recorder]
    (each [^cast/RayBuffer x [b b2]] (aset (.-dir-x x) 0 dx) (aset (.-dir-y x) 0 dy) (aset (.-corr x) 0 1))
    (cast/cast-traced! b 0 grid ox oy method step js/Infinity rec)
    (aset (.-dist b) 0 (aget (.-len b) 0))
    (cast/cast-all! b2 grid ox oy method step js/Infinity)
    [(cast/read-ray b 0) (cast/read-ray b2 0)
     (mapv #(cast/read-step rec method %) (range 1 (inc (min 4096 (cast/step-count rec)))))
     (cast/step-count rec)]))

(deftest traced-steps-end-at-the-walks-result
  ;; 12 rays a family: each step's record is read back into a map, and the
  ;; results themselves are held against the reference on all 40 above
  (each [m registry/methods
          :let [step (if (contains? (:params m) :step) 0.2 0.01)]
          [case-name c] (all-cases 12)
          :when (not (and (:exact-fallback? m) (cast/exact-fallback? (:dir c))))
          :let [[r plain steps n] (traced c (:id m) step)
                last-step (peek steps)]
          :when (< n 4096)]
    (testing (str (:label m) " " case-name)
      (is (= plain r) "the traced walk returns what the renderer's walk returns")
      (is (= (:steps r) n (count steps)) "one recorded step per step")
      (is (= (range 1 (inc (count steps))) (map :k steps)) "steps numbered from 1")
      (when last-step
        (when (:hit? r)
          (if (and (grid/door-code? (:tile r)) (not= :march (:id m)))
            ;; a leaf lies inside its cell: the last step enters the door cell,
            ;; the hit is on the leaf's plane beyond it
            (is (= (+ 0.5 (if (== (:tile r) grid/door-x-code) (first (:cell r)) (second (:cell r))))
                   (if (== (:tile r) grid/door-x-code) (first (:point r)) (second (:point r))))
                "a leaf hit lies on the leaf's plane")
            (is (= (:point r) (:new-point last-step)) "the last step ends exactly at the hit"))
          (is (= (:cell r) ((:after-cell m) last-step)) "and in its cell"))))))

(deftest the-renderers-walk-carries-no-recorder
  ;; defwalk (raycaster/cast.clj) compiles each walk twice: the renderer's
  ;; copy has its rec! forms removed, so not one recording instruction
  (each [{:keys [label walk walk-traced]} registry/methods]
    (testing label
      (is (= (inc (.-length walk)) (.-length walk-traced)) "the recording copy takes the recorder as well")
      (is (str/includes? (str walk-traced) ".capacity"))
      (is (not (str/includes? (str walk) ".capacity")))
      (is (not (str/includes? (str walk) ".count"))))))

(deftest explain-words-and-shapes-for-every-method
  (each [m registry/methods
          :let [c {:grid u/box :origin [1.5 2.5] :dir [1 0.25]}
                [_ _ steps] (traced c (:id m) 0.5)
                w {:grid u/box :ray c :method (:id m) :step 0.5}
                ctx {:step-of #(get steps (dec %)) :unit (cast/unit (:dir c))}]]
    (testing (:label m)
      (is (seq steps))
      (each [s steps]
        (is (every? string? ((:words m) w s ctx)))
        (is (map? ((:shapes m) w s ctx)))))))
