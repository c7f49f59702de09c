(ns raycaster.camera-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.test-util :as u :refer [delta= each]]))

(def wide-room
  "A 21x7 room; the east wall (x = 20) is a long flat wall to look at."
  (apply u/grid (concat ["#####################"]
                        (repeat 5 "#...................#")
                        ["#####################"])))

(deftest column-offsets
  (testing "two columns: centres at u = -1/2 and +1/2"
    (is (delta= (camera/deg->rad -22.5) (camera/column-offset :fan 90 0 2)))
    (is (delta= (camera/deg->rad 22.5) (camera/column-offset :fan 90 1 2)))
    (is (delta= (js/Math.atan -0.5) (camera/column-offset :plane 90 0 2)))
    (is (delta= (js/Math.atan 0.5) (camera/column-offset :plane 90 1 2))))
  (testing "one column looks straight ahead"
    (each [p camera/projections]
      (is (= 0 (camera/column-offset p 60 0 1)))))
  (testing "the fan's angles are equal steps, the plane's are not"
    (let [fan (map #(camera/column-offset :fan 120 % 8) (range 8))
          plane (map #(camera/column-offset :plane 120 % 8) (range 8))
          steps (fn [xs] (map - (rest xs) xs))]
      (is (every? #(delta= (first (steps fan)) %) (steps fan)))
      (is (not (every? #(delta= (first (steps plane)) %) (steps plane)))))))

(deftest aim-follows-column-offset
  (each [p camera/projections
          fov [20 66 120 170]
          angle [0 37.5 -90 200]]
    (let [n 7
          b (camera/aim! (cast/ray-buffer n) {:angle angle :fov fov} p)]
      (each [c (range n)
              :let [off (camera/column-offset p fov c n)
                    a (+ (camera/deg->rad angle) off)]]
        (is (delta= (js/Math.cos a) (aget (.-dir-x b) c) 1e-12) (str p " " fov " " angle " " c))
        (is (delta= (js/Math.sin a) (aget (.-dir-y b) c) 1e-12) (str p " " fov " " angle " " c))
        (is (delta= (if (= p :fisheye) 1 (js/Math.cos off)) (aget (.-corr b) c) 1e-12))))))

(deftest corrected-distances-to-a-flat-wall-are-equal
  (each [p [:fan :plane]
          m [:dda :subcell]]
    ;; 3.5 cells from the wall, a 60 degree view spans 2 * 3.5 tan 30 = 4 cells of it
    (let [rays (camera/cast-view wide-room {:pos [16.5 3.5] :angle 0 :fov 60} 32 {:method m :projection p})]
      (testing (str p " " m)
        (is (= [20] (distinct (map (comp first :cell) rays))) "every ray hits the east wall")
        (is (= [] (remove #(delta= 3.5 % 1e-9) (map :distance rays)))
            "length times cos of the offset is the perpendicular distance")))))

(deftest fisheye-keeps-raw-lengths
  (let [rays (camera/cast-view wide-room {:pos [16.5 3.5] :angle 0 :fov 60} 32 {:projection :fisheye})]
    (is (every? #(= (:length %) (:distance %)) rays))
    (is (> (:distance (first rays)) (:distance (nth rays 16))) "edges look further away")))

(deftest rays-go-left-to-right-around-the-view
  (let [rays (camera/cast-view wide-room {:pos [10.5 3.5] :angle 0 :fov 90} 4 {})
        ys (map (comp second :dir) rays)]
    (testing "angle 0 looks along +x; with y down, the left of the view is -y"
      (is (apply < ys))
      (is (every? #(pos? (first (:dir %))) rays)))))

(deftest unknown-projection-is-an-error
  (is (thrown-with-msg? js/Error #"unknown projection :orthographic"
                        (camera/cast-view wide-room {:pos [10.5 3.5] :angle 0 :fov 60} 4
                                          {:projection :orthographic}))))
