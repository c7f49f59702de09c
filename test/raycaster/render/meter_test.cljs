(ns raycaster.render.meter-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.grid]
            [raycaster.render.meter :as meter]
            [raycaster.render.sprites]
            [raycaster.test-util :as u :refer [delta= each]]))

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
      (each [i (range 48)]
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

(deftest texel-error-on-a-door-leaf-reads-the-leafs-u
  ;; a closed door `|` ahead: its leaf's texture u is the hit's door-u, not
  ;; the wall formula's, as the 3D view draws it
  (let [g (u/grid "#######" "#..|..#" "#######")
        cast1 #(camera/cast-view! (cast/ray-buffer 8) g {:pos [1.5 1.5] :angle 0 :fov 20} :plane
                                  {:method :dda :step 0.01 :max-distance js/Infinity})
        ^cast/RayBuffer ref (cast1)
        ^cast/RayBuffer other (cast1)]
    (is (every? #(= 124 (aget (.-tile ref) %)) (range 8)) "every ray ends on the leaf")
    (is (= 0 (meter/texel-error other ref)))
    ;; one texel further along the leaf, the hit point left alone
    (aset (.-door-u other) 3 (+ (aget (.-door-u other) 3) (/ 1 64)))
    (is (delta= 1 (meter/texel-error other ref) 1e-9) "a texel's difference in door-u is a texel")))

(deftest thing-pixels-count-what-a-wrong-wall-distance-shows-or-hides
  ;; a lamp 5 units ahead, a wall at 6: the reference shows the lamp; a
  ;; method whose walls are at 4 in the lamp's columns hides it
  (let [g (raycaster.grid/parse (str "#########\n" "#@....l.#\n" "#########") "lamp")
        cam {:pos [1.5 1.5] :angle 0 :fov 66}
        w 64 h 240
        rays (raycaster.cast/ray-buffer w) ref (raycaster.cast/ray-buffer w)
        opts (raycaster.cast/check-options {:method :dda})
        sp (raycaster.render.sprites/sprites)]
    (raycaster.camera/cast-view! rays g cam :fan opts)
    (raycaster.camera/cast-view! ref g cam :fan opts)
    (let [n (raycaster.render.sprites/prepare! sp g cam 0 w js/Infinity)
          wrong (js/Uint8Array. w)]
      (is (= 1 n))
      (is (zero? (meter/thing-pixels! (.-records sp) n rays rays ref wrong w h nil)) "the same walls: nothing wrong")
      (is (every? zero? (array-seq wrong)))
      (dotimes [i w] (aset (.-dist rays) i 4))
      (let [px (meter/thing-pixels! (.-records sp) n rays rays ref wrong w h nil)
            flagged (filterv #(== 1 (aget wrong %)) (range w))]
        (is (< 10 px) (str px " lamp pixels hidden wrongly"))
        (is (seq flagged))
        (is (every? #(< 26 % 38) flagged) (str "only the lamp's columns: " flagged)))
      (testing "fogged out: nothing counts"
        (is (zero? (meter/thing-pixels! (.-records sp) n rays rays ref (js/Uint8Array. w) w h 3)))))))
