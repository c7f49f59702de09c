(ns raycaster.explain-test
  "The explain mode's pure half: which ray is explained, its recorded walk,
  where it parts from the exact walk, the failing rays of the families."
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.march :as march]
            [raycaster.cast.registry :as registry]
            [raycaster.door :as door]
            [raycaster.grid :as grid]
            [raycaster.explain :as explain]
            [raycaster.families :as fam]
            [raycaster.state :as state]
            [raycaster.state.explain :as explain-state]
            [raycaster.test-util :as u :refer [delta= each]]))

(def s0 (assoc (state/initial-state) :grid u/box :player {:pos [2.5 2.5] :angle 0}))

(defn- aimed [n] (camera/aim! (cast/ray-buffer n) (state/camera s0) :fan))

(deftest a-column-ray-starts-at-the-player-along-its-column
  (let [rays (aimed 8)
        r (explain/ray-of (explain-state/explain-column s0 0.3 true) rays)]
    (is (= 2 (:column r)) "0.3 of 8 rays: ray 2")
    (is (= [2.5 2.5] (:origin r)))
    (is (= [(aget (.-dir-x rays) 2) (aget (.-dir-y rays) 2)] (:dir r))))
  (testing "edge case: the right edge is the last ray"
    (is (= 7 (:column (explain/ray-of (explain-state/explain-column s0 1 true) (aimed 8)))))))

(deftest a-free-ray-is-marked-on-the-nearest-column-from-the-player
  (let [rays (aimed 9)]
    (is (= 4 (:column (explain/ray-of (explain-state/explain-ray s0 [2.5 2.5] [2 0]) rays))) "straight ahead")
    (is (nil? (:column (explain/ray-of (explain-state/explain-ray s0 [2.5 2.5] [-1 0]) rays))) "behind: no column")
    (is (nil? (:column (explain/ray-of (explain-state/explain-ray s0 [1.5 2.5] [1 0]) rays))) "not from the player")))

(deftest end-point-of-hits-and-misses
  (let [hit (cast/cast-ray u/box [2.5 2.5] [1 0])
        miss (cast/cast-ray u/open-field [0.5 0.5] [-1 0])]
    (is (= [4 2.5] (explain/end-point [2.5 2.5] hit)))
    (let [[x y] (explain/end-point [0.5 0.5] miss)]
      (is (delta= 0 x))
      (is (delta= 0.5 y)))))

(defn- walk [g o d method & [step]]
  (explain/walk g {:origin o :dir d} {:method method :step (or step 0.05)} (cast/step-buffer 4096)))

(deftest the-walk-is-the-renderers-walk-with-its-steps
  (each [method cast/methods]
    (let [w (walk u/box [1.5 2.5] [1 0.25] method)
          r (cast/cast-ray u/box [1.5 2.5] [1 0.25] {:method method :step 0.05})]
      (testing (name method)
        (is (= (dissoc r :distance) (dissoc (:result w) :distance)))
        (is (= (:steps r) (:count w)))
        (is (= [4 3] (:cell (:exact w))) "the exact reference's hit for comparison")
        (is (some? (explain/step w (:count w))))
        (is (nil? (explain/step w (inc (:count w)))))
        (let [text (explain/step-text w 1)]
          (is (str/includes? text (str (name method) ": step 1 of " (:count w))))
          (is (str/includes? text "exact hits cell (4, 3)")))))))

(deftest step-text-says-the-articles-numbers
  (let [text (explain/step-text (walk u/box [1.5 2.5] [1 0.25] :subcell) 1)]
    (is (str/includes? text "in parent cell (1, 2)"))
    (is (str/includes? text "sub cell: width 0.5, height 0.5"))
    (is (str/includes? text "diagonal angle"))
    (is (str/includes? text "side chosen: the vertical side x = 2"))
    (is (str/includes? text "new point: (2, 2.625)")))
  (let [text (explain/step-text (walk u/box [1.5 2.5] [1 0.25] :subcell-fixed) 1)]
    (is (str/includes? text "side test |w|·|dy| = ")))
  (let [text (explain/step-text (walk u/box [1.5 2.5] [1 0.25] :dda) 1)]
    (is (str/includes? text "t-max-x = 0.5"))
    (is (str/includes? text "t-max-y = 2"))
    (is (str/includes? text "winner: t-max-x"))
    (is (str/includes? text "next cell: (2, 2), empty")))
  (let [text (explain/step-text (walk u/box [1.5 2.5] [1 0] :march 0.5) 3)]
    (is (str/includes? text "sample 3: t = 3 × 0.5 = 1.5"))
    (is (str/includes? text "in cell (3, 2), empty")))
  (testing "edge case: a ray that starts in a wall has no steps"
    (is (str/includes? (explain/step-text (walk u/box [0.5 0.5] [1 0] :dda) 0) "no steps"))))

(def ^:private pillar
  "A pillar at (2, 2) whose corner a ray from (1.2, 2.9) along [1 -1] clips:
  a march of step 1 samples (1, 2), then (2, 1), never the pillar."
  (u/grid "#####" "#...#" "#.#.#" "#...#" "#####"))

(deftest march-jump-finds-the-wall-between-samples
  (let [w (walk pillar [1.2 2.9] [1 -1] :march 1)]
    (is (= [2 2] (:cell (:exact w))))
    (is (= [(:cell (explain/step w 1)) (:cell (explain/step w 2))] [[1 2] [2 1]]))
    (is (nil? (march/march-jump w 1 #(explain/step w %))))
    (is (= [2 2] (march/march-jump w 2 #(explain/step w %))))
    (is (str/includes? (explain/step-text w 2) "jumps the wall at cell (2, 2)"))))

(deftest parting-step-finds-where-the-walks-part
  (testing "a right walk never parts"
    (each [method cast/methods]
      (is (nil? (explain/parting-step (walk u/box [1.5 2.5] [1 0.25] method))) (name method))))
  (testing "the faithful subcell on a grid line takes the cell before it"
    ;; moving up along x = 2 exactly: the exact ray is in column 2, the seed
    ;; walks column 1 (zero counts as negative)
    (let [g (u/grid "#####" "#.1.#" "#...#" "#####")
          w (walk g [2 2.5] [0 -1] :subcell)]
      (is (not= (:cell (:result w)) (:cell (:exact w))) (pr-str (:result w) (:exact w)))
      (is (= 1 (explain/parting-step w)))))
  (testing "a coarse march that jumps a wall corner parts at the sample after it"
    (is (= 2 (explain/parting-step (walk pillar [1.2 2.9] [1 -1] :march 1))))))

(deftest failures-match-the-stability-suite
  (let [fams (fam/families 40)
        fails (explain/failures fams {:method :subcell :step 0.01})]
    (is (seq fails))
    (each [{:keys [family index case outcome]} fails]
      (is (:wrong? outcome))
      (is (= case (nth (:cases (first (filter #(= family (:name %)) fams))) index))))
    (testing "each failing ray parts from the exact walk somewhere"
      (each [{:keys [case]} (take 10 fails)]
        (let [w (explain/walk (:grid case) case {:method :subcell :step 0.01} (cast/step-buffer 4096))]
          (is (not= [(:hit? (:result w)) (:cell (:result w))] [(:hit? (:exact w)) (:cell (:exact w))]))
          (is (some? (explain/parting-step w)) (pr-str case)))))))

(deftest the-step-that-enters-a-door-cell-tests-its-leaf
  ;; the door families' map: the `|` door in cell (6, 2), its leaf on x = 6.5
  (let [g (grid/parse fam/door-map "doors")]
    (each [method [:dda :dda-fixed :faces :subcell-fixed]
            [f verdict] [[0 "hits the leaf"] [0.5 "hits the leaf"] [1 "passes the open part"]]]
      (let [w (walk (door/with-open-fractions g (constantly f)) [4.5 2.25] [1 0] method)
            ;; the step entering (6, 2): the second from (4, 2)
            text (explain/step-text w 2)]
        (testing (str (name method) " " f)
          (is (str/includes? text "a door | (its leaf on x = 6.5") text)
          (is (str/includes? text (str "tests its leaf: meets its plane at (6.5, 2.25), s = 0.25")) text)
          (is (str/includes? text verdict) text)
          (is (some #(= [6.5 2] (:from %)) (:lines ((:shapes (registry/method method)) w (explain/step w 2)
                                                     (explain/step-context w))))
              "the top-down view draws the leaf the step tests"))))))
