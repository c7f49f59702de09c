(ns raycaster.stability-test
  "What each method guarantees against the exact reference, family by
  family, and the known failures pinned as counts so a change in behaviour
  shows. The same data makes docs/stability.md (npm run stability)."
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.grid :as grid]
            [raycaster.families :as fam]
            [raycaster.stability :as st]))

(defonce results (delay (st/run)))

(defn- summary
  "The summary of `method` (a label of st/methods) on `family`."
  [method family]
  (:summary (first (filter #(and (= family (:family %)) (= method (:method %))) @results))))

(defn- failures [method family]
  (select-keys (summary method family) [:wrong :wrong-ties]))

(deftest dda-and-subcell-fixed-are-exact
  ;; ties included: each is judged by its own corner convention
  (doseq [{:keys [family method outcomes]} @results
          :when (#{"dda" "subcell-fixed"} method)
          {:keys [exact got wrong? error]} outcomes]
    (testing (str method " " family)
      (is (not wrong?) (pr-str exact got))
      (when error
        (is (<= error (* 1e-15 (:length exact))) (pr-str exact got))))))

(deftest march-error-is-below-its-step-and-its-misses-are-predicted
  (doseq [{:keys [family method opts outcomes]} @results
          :when (= :march (:method opts))
          :let [step (:step opts)]
          {:keys [case exact got tie?]} outcomes
          ;; a march sample cannot leave a grid line by a tiny component
          ;; (2 + 5e-324 t rounds to 2): pinned, not predicted
          :when (not (or tie? (st/grazing? (:origin case) (:dir case))))]
    (testing (str family " " method)
      (when (:hit? got)
        (is (>= (:length got) (- (:length exact) 1e-9))
            "the march never stops before the first wall"))
      (if-not (:hit? exact)
        (is (not (:hit? got)) "nothing to hit, nothing hit")
        (let [{:keys [k cell]} (st/march-prediction case step (:length exact))]
          (if (apply grid/solid? (:grid case) cell)
            (do (is (= cell (:cell got)) "stops at the first sample past the hit")
                (is (= k (:steps got)))
                (is (<= (:length got) (+ (:length exact) step 1e-9)) "error no larger than the step"))
            (is (or (not (:hit? got)) (> (:steps got) k))
                "the first sample past the hit is outside the wall: jumped over it")))))))

(def family-order
  ["axis" "corner-45" "edge-origin" "tiny" "near-edge" "near-corner" "long" "open" "map-edge" "random"
   "ulp-diagonal" "extreme" "staircase"])

(defn- table [method]
  (mapv #(let [{:keys [wrong wrong-ties]} (failures method %)] [wrong wrong-ties]) family-order))

(deftest known-failures-are-pinned
  ;; [wrong, wrong-at-a-tie] per family, in family-order. A change here is a
  ;; change in behaviour: update the pin only with an explanation.
  (is (= family-order (mapv :name (fam/families 1))))
  (testing "subcell: zero components count as negative, so axis-aligned rays on a
            grid line take the cell before it and the zero-width sub cell's
            fallback step of 1 overshoots (edge-origin, map-edge, extreme); its asin test
            cannot tell a near-vertical ray from a sliver's diagonal (near-edge)
            nor which side of a sliver near a corner it leaves by (near-corner,
            ulp-diagonal, staircase)"
    (is (= [[0 0] [0 0] [63 0] [0 0] [54 0] [0 28] [0 0] [0 0] [21 0] [0 0] [0 76] [27 0] [0 35]] (table "subcell"))))
  (testing "dda: exact against the reference with its own corner convention (y
            first at an exact tie), ties included; its near-corner decisions no
            longer depend on rounding"
    (is (= (vec (repeat 13 [0 0])) (table "dda"))))
  (testing "subcell-fixed: every repair applied, nothing left to pin"
    (is (= (vec (repeat 13 [0 0])) (table "subcell-fixed"))))
  (testing "march: the walls it jumps over, more with the longer step; near
            corners it misses the slivers a ray clips"
    ;; (extreme: on a grid line a tiny component cannot move a sample off it)
    (is (= [[0 0] [0 0] [3 0] [0 0] [0 0] [0 188] [0 0] [2 0] [1 0] [12 0] [0 90] [28 0] [0 35]] (table "march 0.1")))
    (is (= [[0 0] [0 0] [0 0] [0 0] [0 0] [0 188] [0 0] [0 0] [0 0] [2 0] [0 90] [26 0] [0 35]] (table "march 0.01")))))

(deftest subcell-error-grows-along-long-rays
  (let [long-err (:max-error (summary "subcell" "long"))
        dda-err (:max-error (summary "dda" "long"))]
    (testing "each sub-cell step rounds the new point, so error accumulates with
              the cells crossed; DDA recomputes the length from the crossed line"
      (is (> long-err (* 10 dda-err)))
      (is (< long-err 1e-9)))))
