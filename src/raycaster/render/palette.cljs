(ns raycaster.render.palette
  "The wall characters' looks, defined once: the named characters (the map
  editor's choices) with their colour and texture pattern, the hashed
  colour of every other character, and the pixel value of each tile's
  x-facing and darker y-facing side, as the 3D view and the minimap draw
  them."
  (:require [raycaster.render.pixels :refer [rgb]]))

(def named
  "The wall characters with a name, in the map editor's order: each
  `[character [r g b] pattern]`, the colour 0-255, the pattern a keyword of
  `raycaster.render.texture/patterns`."
  [["#" [150 150 156] :stone]
   ["1" [196 64 56] :brick]
   ["2" [64 160 80] :wood]
   ["3" [64 96 200] :metal]
   ["4" [216 184 64] :wood]
   ["5" [160 88 192] :brick]
   ["6" [64 176 176] :metal]
   ["B" [168 96 64] :brick]
   ["W" [220 220 210] :stone]
   ["G" [96 120 72] :wood]])

(def characters
  "The named wall characters (strings), in `named`'s order."
  (mapv first named))

(def ^:private named-colours (into {} (map (fn [[c rgb _]] [c rgb])) named))

(def named-patterns
  "The texture pattern keyword of each named character (string)."
  (into {} (map (fn [[c _ pattern]] [c pattern])) named))

(defn- hue->rgb
  "A saturated colour for hue `h` in [0, 1), as [r g b] 0-255."
  [h]
  (let [f (fn [n] (let [k (mod (+ n (* h 6)) 6)]
                    (js/Math.round (* 255 (- 0.85 (* 0.6 (max 0 (min k (- 4 k) 1))))))))]
    [(f 5) (f 3) (f 1)]))

(defn tile-rgb
  "The base [r g b] colour (0-255) of tile code `code` (a char code): a few
  characters have named colours, the others a hue hashed from the code."
  [code]
  (or (named-colours (js/String.fromCharCode code))
      (hue->rgb (mod (* code 0.618033988749895) 1))))

(def wall-pixels
  "Pixel values by tile code: index 2*code for a wall facing x, 2*code + 1
  for the darker y-facing side."
  (let [p (js/Uint32Array. 256)]
    (doseq [code (range 128)
            :let [[r g b] (tile-rgb code)]]
      (aset p (* 2 code) (rgb r g b))
      (aset p (inc (* 2 code)) (rgb (* r 0.7) (* g 0.7) (* b 0.7))))
    p))

(defn wall-colour
  "The pixel value of tile code `code` (1-127) as the minimap draws it: the
  x-facing side's colour."
  [code]
  (aget wall-pixels (* 2 code)))

