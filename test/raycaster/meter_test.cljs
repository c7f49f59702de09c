(ns raycaster.meter-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.meter :as meter]
            [raycaster.test-util :as u :refer [delta=]]))

(def room
  (u/grid "##########"
          "#........#"
          "#........#"
          "#...##...#"
          "#........#"
          "##########"))

(def cam {:pos [1.5 2.5] :angle 10 :fov 70})

(defn- ^cast/RayBuffer cast-with [method step]
  (camera/cast-view! (cast/ray-buffer 48) room cam :fan {:method method :step step :max-distance js/Infinity}))

(deftest column-height-is-the-seeds-projection
  (is (= 540 (meter/column-height 1080 2)))
  (is (= 1080000 (meter/column-height 1080 0)) "a zero distance stays finite"))

(deftest dda-against-itself-is-exact
  (let [wrong (js/Uint8Array. 48)]
    (is (= 0 (meter/measure! (cast-with :dda 0.01) (cast-with :dda 0.01) wrong 1080)))
    (is (every? zero? (array-seq wrong)))))

(deftest a-coarse-march-is-flagged
  (let [wrong (js/Uint8Array. 48)
        ref (cast-with :dda 0.01)
        coarse (cast-with :march 0.5)
        worst (meter/measure! coarse ref wrong 1080)]
    (testing "the worst error is the largest column-height difference"
      (is (delta= worst
                  (apply max (for [i (range 48)
                                   :when (and (>= (aget (.-tile coarse) i) 0) (>= (aget (.-tile ref) i) 0))]
                               (js/Math.abs (- (meter/column-height 1080 (aget (.-dist coarse) i))
                                               (meter/column-height 1080 (aget (.-dist ref) i))))))
                  1e-9))
      (is (> worst 1)))
    (testing "a column is wrong when its height is off by a pixel or more, or its cell differs"
      (doseq [i (range 48)]
        (let [err (js/Math.abs (- (meter/column-height 1080 (aget (.-dist coarse) i))
                                  (meter/column-height 1080 (aget (.-dist ref) i))))
              other-cell? (or (not= (aget (.-cell-x coarse) i) (aget (.-cell-x ref) i))
                              (not= (aget (.-cell-y coarse) i) (aget (.-cell-y ref) i)))]
          (is (= (if (or (>= err 1) other-cell?) 1 0) (aget wrong i)) (str "ray " i)))))))

(deftest texel-error-against-dda
  (let [ref (cast-with :dda 0.01)]
    (is (= 0 (meter/texel-error (cast-with :dda 0.01) ref)) "DDA against itself")
    (let [coarse (cast-with :march 0.5)
          fine (cast-with :march 0.01)
          worst (meter/texel-error coarse ref)]
      (is (> worst 1) (str "a march stopping up to half a cell inside the wall misreads texels: " worst))
      (is (< (meter/texel-error fine ref) worst) "a finer step reads fewer texels wrong")
      (is (<= worst 64) "at most a whole texture")))
  (testing "rays that hit a different cell are left out"
    (let [ref (cast-with :dda 0.01)
          other (cast-with :dda 0.01)]
      (aset (.-cell-x other) 0 99)
      (aset (.-hit-y other) 0 -50)
      (is (= 0 (meter/texel-error other ref))))))
