(ns raycaster.render.texture-test
  "Procedural textures (deterministic, distinct per wall character, not
  flat) and the wall texture coordinate u (in [0, 1) on every face, never
  mirrored)."
  (:require [cljs.test :refer-macros [deftest is testing]]
            [raycaster.cast :as cast]
            [raycaster.camera :as camera]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.view :as view]
            [raycaster.test-util :as tu :refer [each]]
            [raycaster.render.texture :as tex]))

(def ^:private printable (range 33 127))

(defn- slice-hash
  "FNV-1a over the texels of wall texture `code` (plus the dark offset)."
  [^js atlas code]
  (let [base (* code tex/texels)]
    (loop [i 0, h 2166136261]
      (if (< i tex/texels)
        (recur (inc i) (unsigned-bit-shift-right (js/Math.imul (bit-xor h (aget atlas (+ base i))) 16777619) 0))
        h))))

(deftest the-renderer's-set-is-the-atlas-of-every-tile
  (is (= (.-length (.-atlas ^js @view/textures)) (* 256 tex/texels))))

(deftest each-character-its-own-texture
  (let [^js ts @view/textures
        atlas (.-atlas ts)
        hashes (map #(slice-hash atlas %) printable)]
    (is (= (count printable) (count (set hashes)))
        "every printable wall character has a texture of its own")
    (testing "a texture is not one flat colour"
      (each [code (map #(.charCodeAt % 0) ["#" "1" "2" "3" "4" "x"])]
        (let [vals (set (for [u (range 0 64 3) v (range 0 64 3)] (tex/wall-texel ts code u v false)))]
          (is (< 40 (count vals)) (str (js/String.fromCharCode code) ": " (count vals) " colours")))))
    (testing "every texel is opaque"
      (is (.every atlas (fn [v] (== 255 (unsigned-bit-shift-right v 24))))))
    (testing "the y-side copy is darker, texel by texel"
      (let [code (.charCodeAt "1" 0)]
        (each [u [0 17 40 63] v [0 9 33 63]]
          (let [[r g b] (pixels/channels (tex/wall-texel ts code u v false))
                [dr dg db] (pixels/channels (tex/wall-texel ts code u v true))]
            (is (and (<= dr r) (<= dg g) (<= db b) (< (+ dr dg db) (+ r g b 1))))))))
    (testing "the same pattern for the same character, of four kinds"
      (is (= (tex/tile-pattern 35) (tex/tile-pattern 35)))
      (is (= #{:brick :stone :wood :metal} (set (map tex/tile-pattern printable)))))))

;; --- texture coordinate ------------------------------------------------------------

(def ^:private pillar
  ;; one wall cell, tile P at (3, 3), in an open room
  (tu/grid "#######"
           "#.....#"
           "#.....#"
           "#..P..#"
           "#.....#"
           "#.....#"
           "#######"))

(defn- face-us
  "Casts `n` plane rays at the pillar from `pos` looking at `angle`; the u
  of every column that hits it, left to right, with the face (side, sign)."
  [pos angle n]
  (let [b (cast/ray-buffer n)]
    (camera/cast-view! b pillar {:pos pos :angle angle :fov 40} :plane
                       (cast/check-options {:method :dda}))
    (vec (for [i (range n)
               :when (= (.charCodeAt "P" 0) (aget (.-tile b) i))]
           (tex/face-u (aget (.-side b) i) (aget (.-dir-x b) i) (aget (.-dir-y b) i)
                       (aget (.-hit-x b) i) (aget (.-hit-y b) i)
                       (aget (.-cell-x b) i) (aget (.-cell-y b) i))))))

(deftest u-on-all-four-faces
  (each [[face pos angle] [["west face, looking +x" [1.5 3.5] 0]
                            ["east face, looking -x" [5.5 3.5] 180]
                            ["north face, looking +y" [3.5 1.5] 90]
                            ["south face, looking -y" [3.5 5.5] 270]]]
    (testing face
      (let [us (face-us pos angle 101)]
        (is (< 20 (count us)) (str (count us) " columns hit the pillar"))
        (is (every? #(and (<= 0 %) (< % 1)) us) "u in [0, 1)")
        (is (apply < us) "u grows left to right: the texture reads the same way on every face")
        (is (< (first us) 0.05) (str "starts at the face's left edge: " (first us)))
        (is (> (peek us) 0.95) (str "ends at its right edge: " (peek us)))))))

(deftest east-and-west-faces-in-reading-order
  ;; both hit the pillar at y = 3.25, a quarter of the way down the cell: seen
  ;; from the west (looking +x, +y to the right) that is a quarter of the way
  ;; across; from the east (looking -x, +y to the left) three quarters
  (let [west (tex/face-u cast/side-x 1 0 3 3.25 3 3)
        east (tex/face-u cast/side-x -1 0 4 3.25 3 3)]
    (is (= 0.25 west))
    (is (= 0.75 east)))
  (testing "north and south: from the north (looking +y) +x is to the left"
    (is (= 0.75 (tex/face-u cast/side-y 0 1 3.25 3 3 3)))
    (is (= 0.25 (tex/face-u cast/side-y 0 -1 3.25 4 3 3)))))

(deftest u-edge-cases
  (testing "a point on the cell's far corner or rounded just outside it reads the edge texel"
    (is (< (tex/face-u cast/side-x 1 0 3 4 3 3) 1) "y = cell + 1 exactly")
    (is (= 63 (js/Math.floor (* 64 (tex/face-u cast/side-x 1 0 3 4 3 3)))))
    (is (= 63 (js/Math.floor (* 64 (tex/face-u cast/side-x -1 0 4 3 3 3))))
        "the east face's right end, y = cell exactly")
    (is (= 0 (tex/face-u cast/side-x 1 0 3 (- 3 1e-15) 3 3)) "rounded below the cell"))
  (testing "a ray that starts inside a wall (no side) still gets a u in [0, 1)"
    (let [u (tex/face-u cast/side-none 1 0 3.5 3.5 3 3)]
      (is (and (<= 0 u) (< u 1))))))
