(ns raycaster.render.plan-test
  "The frame plan's overlays, and the executor's marks made from them."
  (:require [cljs.test :refer-macros [deftest is testing]]
            [raycaster.cast :as cast]
            [raycaster.camera :as camera]
            [raycaster.render.execute :as execute]
            [raycaster.render.plan :as plan]
            [raycaster.state :as state]))

(defn- overlays [method explain?]
  (:overlays (plan/page-plan (-> (state/initial-state) (state/set-method method) (assoc :explain? explain?))
                             320 200 1)))

(deftest the-explain-mode-marks-the-rays-a-method-walked
  (testing "faces fills columns without walking them: the explain mode shows which it walked"
    (is (= {:mark? true :walked? true} (select-keys (overlays :faces true) [:mark? :walked?]))))
  (testing "outside the explain mode, and for methods that walk every ray, no such mark"
    (is (false? (:walked? (overlays :faces false))))
    (is (false? (:walked? (overlays :dda true))))
    (is (false? (:walked? (overlays :subcell true))))))

(deftest the-marks-carry-faces-record-of-the-frame
  (let [s (-> (state/initial-state) (state/set-method :faces) (assoc :explain? true))
        p (plan/page-plan s 320 200 1)
        n (get-in p [:cast :rays])
        rays (cast/ray-buffer n)]
    (camera/cast-view! rays (:grid p) (:camera p) (:projection p) (cast/check-options {:method :faces}))
    (let [{:keys [walked mark]} (execute/marks p {:rays rays} 7)
          flags (vec (take n (array-seq walked)))]
      (is (= 7 mark))
      (is (every? #{1 2} flags) "every ray walked (1) or filled (2)")
      (is (< 0 (count (filter #{1} flags)) n) "some walked, not all: the courtyard's start"))))
