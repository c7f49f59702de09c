(ns raycaster.cast.words
  "What the explain mode's text and shapes are made of, shared by the
  casting methods' namespaces (each tells its own steps: its `:words` and
  `:shapes`) and raycaster.explain: numbers and points in words, what a cell
  holds, and the roles of the top-down view's colours."
  (:require [raycaster.door :as door]
            [raycaster.exact :as exact]
            [raycaster.grid :as grid]))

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

(defn door-at
  "The door in cell `[x y]` of `grid` as `{:x? (true for |) :f open
  fraction}`, or nil when the cell holds none."
  [grid [x y]]
  (let [t (grid/tile grid x y)]
    (when (and t (grid/door-code? t))
      {:x? (== t grid/door-x-code) :f (door/open-fraction grid x y)})))

(defn cell-words
  "What cell `c` of `grid` is: \"off the map\", \"a door ...\" (its leaf's
  plane and open fraction), \"a wall\" or \"empty\"."
  [grid c]
  (let [d (door-at grid c)]
    (cond (not (and (>= (first c) 0) (< (first c) (:width grid))
                    (>= (second c) 0) (< (second c) (:height grid)))) "off the map"
          d (str "a door " (if (:x? d) "|" "-") " (its leaf on " (if (:x? d) "x = " "y = ")
                 (fmt (+ 0.5 (if (:x? d) (first c) (second c)))) ", open " (fmt (:f d)) ")")
          (solid-at? grid c) "a wall"
          :else "empty")))

(defn leaf-words
  "When cell `c` of `grid` is a door cell the walk enters, the sentence of
  its leaf test for the ray (`:origin`, `:dir`) (the leaf's geometry,
  raycaster.door; decided as the exact reference does, which the exact
  walks follow): where the ray meets the leaf's plane and whether that is
  on the leaf (s in [0, 1 - f)) or in the open part; nil for any other
  cell."
  [grid {:keys [origin dir]} [cx cy :as c]]
  (when-let [{:keys [x? f]} (door-at grid c)]
    (let [[ox oy] origin [dx dy] dir
          da (if x? dx dy)]
      (if (zero? da)
        "tests its leaf: the ray runs along the leaf's plane and never meets it"
        (let [t (/ (- (+ 0.5 (if x? cx cy)) (if x? ox oy)) da)
              p [(+ ox (* dx t)) (+ oy (* dy t))]
              s (- (if x? (second p) (first p)) (if x? cy cx))
              hit (exact/leaf-t-exact ox oy dx dy cx cy (grid/tile grid cx cy) f)]
          (cond
            (< t 0) "tests its leaf: behind the ray (its plane is crossed before the start)"
            hit (str "tests its leaf: meets its plane at " (pt p) ", s = " (fmt s)
                     " in [0, " (fmt (door/leaf-end f)) "): hits the leaf")
            :else (str "tests its leaf: meets its plane at " (pt p) ", s = " (fmt s)
                       ", outside [0, " (fmt (door/leaf-end f)) "): passes the open part")))))))

(defn leaf-line
  "The top-down view's line of the leaf in cell `c` of `grid` (its covered
  part, s in [0, 1 - f)), or nil for a cell without a door."
  [grid [cx cy :as c]]
  (when-let [{:keys [x? f]} (door-at grid c)]
    (let [e (door/leaf-end f)]
      {:from (if x? [(+ cx 0.5) cy] [cx (+ cy 0.5)])
       :to (if x? [(+ cx 0.5) (+ cy e)] [(+ cx e) (+ cy 0.5)])
       :rgb :end})))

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
