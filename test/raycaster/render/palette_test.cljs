(ns raycaster.render.palette-test
  "The wall characters' colours and patterns, defined once and read by the
  3D view, the minimap, the textures and the map editor."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer-macros [deftest is testing]]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels]
            [raycaster.state :as state]
            [raycaster.state.editor :as editor]
            [raycaster.render.texture :as tex]))

(defn- code [^string c] (.charCodeAt c 0))

(deftest named-characters-have-their-colour-and-pattern
  (each [[c rgb pattern] palette/named]
    (is (= rgb (palette/tile-rgb (code c))) c)
    (is (= pattern (tex/tile-pattern (code c))) c)
    (is (some #{pattern} tex/patterns) c))
  (is (= palette/characters (take (count palette/characters) editor/palette))
      "the map editor offers the named characters, then doors and things")
  (is (= ["|" "-" "p" "l" "b" "t"] (drop (count palette/characters) editor/palette)))
  (is (apply distinct? palette/characters)))

(deftest other-characters-get-a-hashed-hue
  (testing "edge case: codes without a name still get an opaque colour, each channel 0-255"
    (each [c (range 33 127)
            :let [rgb (palette/tile-rgb c)]]
      (is (= 3 (count rgb)))
      (is (every? #(<= 0 % 255) rgb) (str c)))))

(deftest y-sides-are-seventy-percent
  (each [c (map code palette/characters)
          :let [[r g b] (palette/tile-rgb c)]]
    (is (= (pixels/rgb r g b) (aget palette/wall-pixels (* 2 c)) (palette/wall-colour c)))
    (is (= [(js/Math.floor (* 0.7 r)) (js/Math.floor (* 0.7 g)) (js/Math.floor (* 0.7 b)) 255]
           (pixels/channels (aget palette/wall-pixels (inc (* 2 c))))))))
