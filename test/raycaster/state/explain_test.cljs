(ns raycaster.state.explain-test
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.player :as player]
            [raycaster.state :as state]
            [raycaster.state.explain :as explain-state]
            [raycaster.test-util :as u :refer [delta=]]))

(def s0 (state/initial-state))

(def room u/room)

(deftest explain-steps-stay-within-the-trace
  (let [s (-> s0 explain-state/toggle-explain (explain-state/sync-trace 5))]
    (is (:explain? s))
    (is (= 5 (explain-state/shown-step s)) "a new ray shows its last step")
    (is (= 4 (explain-state/shown-step (explain-state/explain-step s :prev))))
    (is (= 1 (explain-state/shown-step (explain-state/explain-step s :first))))
    (is (= 2 (explain-state/shown-step (-> s (explain-state/explain-step :first) (explain-state/explain-step :next)))))
    (is (= 5 (explain-state/shown-step (explain-state/explain-step s :next))) "next at the last stays")
    (is (= 1 (explain-state/shown-step (-> s (explain-state/explain-step :first) (explain-state/explain-step :prev)))))
    (is (= 3 (explain-state/shown-step (-> s (explain-state/explain-step :first) (explain-state/sync-trace 3) (explain-state/explain-step :last)))))
    (testing "a shorter trace pulls the step in"
      (is (= 2 (explain-state/shown-step (-> s (explain-state/explain-step :prev) (explain-state/sync-trace 2))))))
    (testing "edge case: a trace without steps shows step 0"
      (is (= 0 (explain-state/shown-step (explain-state/sync-trace s 0))))
      (is (= 0 (explain-state/shown-step (-> s (explain-state/sync-trace 0) (explain-state/explain-step :next))))))))

(deftest playing-advances-one-step-per-period
  (let [s (-> s0 explain-state/toggle-explain (explain-state/sync-trace 4) explain-state/toggle-play)]
    (is (= 1 (explain-state/shown-step s)) "playing from the last step starts at the first")
    (is (get-in s [:explain :playing?]))
    ;; ticks of 1/16 s (exact in binary), never longer than state/max-dt
    (let [ticks #(nth (iterate (fn [s] (state/tick s {:dt (/ 1 16) :keys #{}})) %1) %2)
          per (* 16 explain-state/play-period)]
      (is (= 1 (explain-state/shown-step (ticks s (dec per)))))
      (is (= 2 (explain-state/shown-step (ticks s per))))
      (is (= 3 (explain-state/shown-step (ticks s (* 2 per))))))
    (let [s (nth (iterate #(explain-state/sync-trace (state/tick % {:dt 0.1 :keys #{}}) 4) s) 40)]
      (is (= 4 (explain-state/shown-step s)))
      (is (not (get-in s [:explain :playing?])) "stops at the last step"))
    (is (not (get-in (explain-state/toggle-play s) [:explain :playing?])) "pause")))

(deftest picking-the-explained-ray
  (let [s (explain-state/explain-column s0 0.25 false)]
    (is (= {:column 0.25} (get-in s [:explain :ray])))
    (let [pinned (explain-state/click-column s 0.75)]
      (is (get-in pinned [:explain :pinned?]))
      (is (= pinned (explain-state/explain-column pinned 0.1 false)) "hovering leaves a pinned column")
      (is (= {:column 0.3} (get-in (explain-state/click-column pinned 0.3) [:explain :ray])) "a second click unpins")
      (is (not (get-in (explain-state/click-column pinned 0.3) [:explain :pinned?])))))
  (is (= 0.999999 (get-in (explain-state/explain-column s0 7 true) [:explain :ray :column])) "clamped")
  (is (= {:origin [1 2] :dir [0 1]} (get-in (explain-state/explain-ray s0 [1 2] [0 1]) [:explain :ray])))
  (is (= s0 (explain-state/explain-ray s0 [1 2] [0 0])) "edge case: a zero direction is refused")
  (is (= s0 (explain-state/explain-ray s0 [1 2] [js/NaN 1]))))

(deftest show-case-sets-up-map-pose-and-ray
  (let [s (explain-state/show-case s0 {:grid room :origin [2 1.5] :dir [0 -1] :label "axis #3" :step 2})]
    (is (= "axis #3" (:map-name s)))
    (is (= [2 1.5] (get-in s [:player :pos])))
    (is (delta= 270 (get-in s [:player :angle])))
    (is (= {:origin [2 1.5] :dir [0 -1]} (get-in s [:explain :ray])))
    (is (:explain? s))
    (is (= (grid/to-text room) (:map-text s)) "reset restores the case's map"))
  (testing "edge case: an origin where the player cannot stand puts the player at the start"
    (let [s (explain-state/show-case s0 {:grid room :origin [0 1.5] :dir [1 0] :label "edge"})]
      (is (= (grid/start-position room) (get-in s [:player :pos])))
      (is (= [0 1.5] (get-in s [:explain :ray :origin]))))))

(deftest zoom-is-clamped
  (is (= 1 (:zoom s0)))
  (is (= 3 (:zoom (explain-state/set-zoom s0 3))))
  (is (= 8 (:zoom (explain-state/set-zoom s0 100))))
  (is (= 1 (:zoom (explain-state/set-zoom s0 0))))
  (is (= 1 (:zoom (explain-state/set-zoom s0 js/NaN))) "NaN leaves the value"))
