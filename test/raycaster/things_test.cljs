(ns raycaster.things-test
  "The kinds of things: every letter a thing of some kind, the four named
  kinds' letters and blocking, their textures (deterministic, opaque
  shapes in transparent texels)."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer-macros [deftest is testing]]
            [raycaster.render.texture :as tex]
            [raycaster.things :as things]))

(defn- code [s] (.charCodeAt s 0))

(deftest four-named-kinds
  (is (<= 4 things/kind-count))
  (is (= ["pillar" "barrel" "lamp" "plant"] (mapv #(:name (nth things/kinds (things/kind-of (code %)))) ["p" "b" "l" "t"])))
  (is (= [true true false false] (mapv #(things/blocks? (code %)) ["p" "b" "l" "t"])))
  (each [{:keys [width height]} things/kinds]
    (is (< 0 width 1) "a thing fits in its cell")
    (is (< 0 height 1.01))))

(deftest every-letter-is-a-thing-of-a-kind
  (each [c (range 97 123)]
    (let [k (things/kind-of c)]
      (is (< -1 k things/kind-count))
      (is (== k (aget things/kind-codes c)))
      (is (= (things/blocks? c) (:blocks? (nth things/kinds k))))
      (when-not (#{"p" "b" "l" "t"} (js/String.fromCharCode c))
        (is (== k (mod c things/kind-count)) "an unnamed letter: its code mod the kinds")))))

(deftest textures-are-shapes-in-transparent-texels
  (let [^js all @things/textures]
    (is (= (* things/kind-count tex/texels) (.-length all)))
    (dotimes [k things/kind-count]
      (let [t (.subarray all (* k tex/texels) (* (inc k) tex/texels))
            opaque (count (filter #(not (== things/transparent %)) (array-seq t)))]
        (testing (:name (nth things/kinds k))
          (is (< 200 opaque (- tex/texels 200)) (str opaque " opaque texels: a shape, not a square"))
          (is (every? #(or (== % things/transparent) (== 255 (bit-and 255 (unsigned-bit-shift-right % 24)))) (array-seq t))
              "every texel transparent or opaque")
          (is (< 8 (count (set (array-seq t)))) "not one flat colour")
          (is (= (vec (js/Int32Array. (.-buffer (things/generate k)))) (vec t)) "generated the same again"))))))
