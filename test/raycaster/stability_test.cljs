(ns raycaster.stability-test
  "What each method guarantees against the exact reference, family by
  family, and the known failures pinned as counts so a change in behaviour
  shows. The same data makes docs/stability.md (npm run stability)."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [raycaster.cast.core :as core]
            [raycaster.cast.march :as march]
            [raycaster.cast.registry :as registry]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.families :as fam]
            [raycaster.stability :as st])
  (:require-macros [raycaster.cast :refer [leaf-sample?]]))

(defonce results (delay (st/run)))

(defn- summary
  "The summary of `method` (a label of st/methods) on `family`."
  [method family]
  (:summary (first (filter #(and (= family (:family %)) (= method (:method %))) @results))))

(defn- failures [method family]
  (select-keys (summary method family) [:wrong :wrong-ties]))

(deftest each-method-keeps-its-declaration
  ;; the registry's :expect: exact methods (dda, subcell-fixed) get every
  ;; cell right, ties included (each judged by its own corner convention);
  ;; every declared length bound holds on right-cell hits
  (each [{:keys [family method opts outcomes]} @results
          :let [exact? (= :exact (get-in (registry/method (:method opts)) [:expect :cells]))]
          {:keys [case exact got wrong? error]} outcomes]
    (testing (str method " " family)
      ;; each message is built only when its assertion fails (thousands pass)
      (when exact? (is (not wrong?) (when wrong? (pr-str exact got))))
      (when (and error (not wrong?))
        (let [ok (st/length-within? opts case exact got)]
          (is ok (when-not ok (pr-str (:origin case) (:dir case) (:length exact) (:length got)))))))))

(deftest march-error-is-below-its-step-and-its-misses-are-predicted
  (each [{:keys [family method opts outcomes]} @results
          :when (= :march (:method opts))
          :let [step (:step opts)]
          {:keys [case exact got tie?]} outcomes
          ;; a march sample cannot leave a grid line by a tiny component
          ;; (2 + 5e-324 t rounds to 2): pinned, not predicted; rays on maps
          ;; with doors: see march-meets-a-leaf-as-a-slab
          :when (not (or tie? (st/grazing? (:origin case) (:dir case))
                         (pos? (.-length ^js (grid/door-cells (:grid case))))))]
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

(defn- march-unit
  "The unit direction the march walks `[dx dy]` along, rounded as
  raycaster.cast.march's walk rounds it."
  [[dx dy]]
  (let [k (core/dir-scale dx dy) sx (* dx k) sy (* dy k)
        n (js/Math.sqrt (+ (* sx sx) (* sy sy)))]
    [(core/keep-nonzero (/ sx n) dx) (core/keep-nonzero (/ sy n) dy)]))

(defn- in-slab?
  "Whether the march's sample at length `t` along unit `[ux uy]` from the
  case's origin meets the leaf of door cell `[cx cy]` (the march's own test,
  raycaster/cast.clj's leaf-sample?, at its thickness)."
  [{:keys [grid origin]} [ux uy] t [cx cy]]
  (let [x (+ (first origin) (* ux t)) y (+ (second origin) (* uy t))
        tile (grid/tile grid cx cy) f (door/open-fraction grid cx cy)]
    (and (== cx (js/Math.floor x)) (== cy (js/Math.floor y))
         (leaf-sample? tile cx cy x y ux uy f march/leaf-thickness))))

(deftest march-meets-a-leaf-as-a-slab
  ;; to the march a leaf is a slab march/leaf-thickness deep behind its
  ;; plane: the first sample past the exact leaf hit meets it when it lies
  ;; in the slab, else the march steps over the leaf (a step above the
  ;; thickness can); either way it never stops before the leaf
  (each [{:keys [family method opts outcomes]} @results
          :when (= :march (:method opts))
          :let [step (:step opts)]
          {:keys [case exact got]} outcomes
          :when (and (:hit? exact) (grid/door-code? (:tile exact)))
          :let [u (march-unit (:dir case))
                {:keys [k]} (st/march-prediction case step (:length exact))]]
    (testing (str family " " method " " (pr-str (:origin case) (:dir case)))
      (if (= (:cell exact) (:cell got))
        (do (is (in-slab? case u (* (:steps got) step) (:cell exact)) "it stops at a sample in the slab")
            (is (<= (- (:length exact) 1e-9) (:length got) (+ (:length exact) step 1e-9))
                "never before the leaf, at most a step past it"))
        (is (not (in-slab? case u (* k step) (:cell exact)))
            "stepped over the leaf: its first sample past the leaf is not in the slab")))))

(def family-order
  ["axis" "corner-45" "edge-origin" "tiny" "near-edge" "near-corner" "long" "open" "map-edge" "random"
   "ulp-diagonal" "extreme" "staircase" "far"
   "door-edge" "door-plane" "door-jamb" "door-inside" "door-open"])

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
    ;; doors: it tests a leaf from its rounded points and passes the jamb
    ;; corners by its asin test (door-edge, door-jamb)
    (is (= [[0 0] [0 0] [63 0] [0 0] [54 0] [0 28] [0 0] [0 0] [21 0] [0 0] [0 76] [27 0] [0 35] [0 0]
            [45 8] [0 0] [116 15] [0 0] [0 0]] (table "subcell"))))
  (testing "dda: exact against the reference with its own corner convention (y
            first at an exact tie), ties included; its near-corner decisions no
            longer depend on rounding"
    (is (= (vec (repeat 19 [0 0])) (table "dda"))))
  (testing "subcell-fixed: every repair applied, nothing left to pin"
    (is (= (vec (repeat 19 [0 0])) (table "subcell-fixed"))))
  (testing "march: the walls it jumps over, more with the longer step; near
            corners it misses the slivers a ray clips"
    ;; (extreme: on a grid line a tiny component cannot move a sample off it)
    ;; doors: to its point test a leaf is a slab march/leaf-thickness deep
    ;; behind the plane; a sample past the plane has moved along it, so near
    ;; the open edge, and for rays along the plane, it meets the slab where
    ;; the ray passes the edge or misses it where the ray hits (all door
    ;; families); at 0.1 it also steps over the slab (door-open)
    (is (= [[0 0] [0 0] [3 0] [0 0] [0 0] [0 188] [0 0] [2 0] [1 0] [12 0] [0 90] [28 0] [0 35] [2 0]
            [61 17] [57 0] [45 28] [55 0] [39 0]] (table "march 0.1")))
    (is (= [[0 0] [0 0] [0 0] [0 0] [0 0] [0 188] [0 0] [0 0] [0 0] [2 0] [0 90] [26 0] [0 35] [0 0]
            [85 21] [43 0] [20 20] [9 0] [0 0]] (table "march 0.01")))))

(deftest the-narrow-walks-failures-are-pinned
  ;; [wrong, wrong-at-a-tie] per family, in family-order (see docs/stability.md)
  (testing "dda-f32: the origin rounded to float32 moves an origin within 1e-15 of
            a grid line onto it or across (near-edge); a component over 2^149 times
            smaller than the other rounds to zero and the ray walks axis-aligned
            (extreme); near a corner float32 parameters cannot tell the lines apart
            (near-corner, ulp-diagonal, staircase, far: counted at ties)"
    ;; doors: the leaf test in float32 misjudges rays grazing the open edge
    ;; (door-edge) and the jamb corners (door-jamb); an across component
    ;; rounded to zero puts a ray on the leaf's plane, where it never meets
    ;; the leaf it starts on (door-plane)
    (is (= [[0 0] [0 0] [0 0] [0 0] [165 0] [0 134] [0 0] [0 0] [0 0] [0 0] [0 70] [23 0] [0 28] [0 1]
            [55 5] [30 0] [11 10] [0 0] [0 0]]
           (table "dda-f32"))))
  (testing "dda-fixed: the origin truncated to 2^-16 (near-edge), tangents truncated or
            clamped for components far apart (extreme), and id's tie rule at an exact
            16.16 corner (diagonal moving +y, the vertical line first moving -y; the
            reference crosses diagonally: corner-45, near-corner, ulp-diagonal, ...)"
    ;; doors: the leaf is met from the truncated origin, off by up to 2^-16
    ;; at the open edge (door-edge) and at the jamb corners, where id's
    ;; corner rule enters a different cell too (door-jamb)
    (is (= [[0 0] [0 176] [0 5] [0 0] [19 0] [0 114] [0 0] [0 0] [0 4] [0 0] [0 92] [22 0] [0 7] [0 1]
            [78 15] [0 0] [7 43] [0 0] [0 0]]
           (table "dda-fixed")))))

(deftest subcell-error-grows-along-long-rays
  (let [long-err (:max-error (summary "subcell" "long"))
        dda-err (:max-error (summary "dda" "long"))]
    (testing "each sub-cell step rounds the new point, so error accumulates with
              the cells crossed; DDA recomputes the length from the crossed line"
      (is (> long-err (* 10 dda-err)))
      (is (< long-err 1e-9)))))
