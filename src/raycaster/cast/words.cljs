(ns raycaster.cast.words
  "What the explain mode's text and shapes are made of, shared by the
  casting methods' namespaces (each tells its own steps: its `:words` and
  `:shapes`) and raycaster.explain: numbers and points in words, what a cell
  holds, and the roles of the top-down view's colours."
  (:require [raycaster.grid :as grid]))

(defn fmt
  "A number for the step text: up to 6 significant digits, tiny and huge
  values in exponent form, -0 and infinities spelled out."
  [x]
  (cond (not (number? x)) (str x)
        (zero? x) (if (neg? (/ 1 x)) "-0" "0")
        (not (js/isFinite x)) (if (pos? x) "∞" "-∞")
        (or (< (js/Math.abs x) 1e-4) (>= (js/Math.abs x) 1e7)) (.toExponential x 3)
        :else (str (js/parseFloat (.toPrecision x 6)))))

(defn pt "A point as text: (x, y)." [[x y]] (str "(" (fmt x) ", " (fmt y) ")"))
(defn cell-str "A cell as text: (x, y)." [[x y]] (str "(" x ", " y ")"))
(defn deg "An angle in radians as text, with degrees." [r] (str (fmt r) " rad (" (fmt (* r (/ 180 js/Math.PI))) "°)"))

(defn solid-at?
  "True when cell `[x y]` is on `grid` and a wall."
  [grid [x y]]
  (grid/solid? grid x y))

(defn cell-words
  "What cell `c` of `grid` is: \"off the map\", \"a wall\" or \"empty\"."
  [grid c]
  (cond (not (and (>= (first c) 0) (< (first c) (:width grid))
                  (>= (second c) 0) (< (second c) (:height grid)))) "off the map"
        (solid-at? grid c) "a wall"
        :else "empty"))

(def colours
  "The roles a step's shapes give as their `:rgb` (`(:parent colours)` is
  `:parent`): the cast layer names what a shape is, the top-down view
  (raycaster.render.topdown/palette) chooses its colour."
  (into {} (map (juxt identity identity))
        [:player :view :ray :rest :parent :sub :diagonal :step :cand-x :cand-y :exact :end :wall-jump]))

(defn along
  "The point at length `l` along unit `[ux uy]` from `origin`."
  [[ox oy] [ux uy] l]
  [(+ ox (* ux l)) (+ oy (* uy l))])
