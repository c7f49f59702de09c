(ns raycaster.explain
  "The explain mode's pure half: which ray is explained, its walk, and the
  shapes the top-down view draws for it (map units), computed from the
  state and the frame's cast rays; `raycaster.topdown` only rasterises them."
  (:require [raycaster.cast :as cast]))

(defn- column-ray
  "Ray index of view fraction `u` among `n` rays."
  [u n]
  (min (dec n) (max 0 (js/Math.floor (* u n)))))

(defn- nearest-column
  "The index of the ray of `rays` whose unit direction is closest to `[dx
  dy]` (largest dot product), or nil when none is within half a degree."
  [^cast/RayBuffer rays [dx dy]]
  (let [l (js/Math.hypot dx dy) ux (/ dx l) uy (/ dy l)
        n (.-n rays) xs (.-dir-x rays) ys (.-dir-y rays)]
    (loop [i 0 best -1 best-dot -2]
      (if (< i n)
        (let [d (+ (* ux (aget xs i)) (* uy (aget ys i)))]
          (if (> d best-dot) (recur (inc i) i d) (recur (inc i) best best-dot)))
        (when (and (>= best 0) (> best-dot (js/Math.cos (/ js/Math.PI 360)))) best)))))

(defn ray-of
  "The explained ray of `state` for this frame's aimed RayBuffer `rays`:
  `{:origin [x y] :dir [dx dy] :column i}`, map units, `:column` the ray
  index the 3D view marks (nil when the ray is not one the view shows). A
  column ray starts at the player along that column's direction; a free ray
  (dragged on the top-down view, or a stability case) is marked on the
  column nearest its direction when it starts at the player."
  [state ^cast/RayBuffer rays]
  (let [{:keys [column origin dir]} (get-in state [:explain :ray])
        pos (get-in state [:player :pos])
        n (.-n rays)]
    (if column
      (let [i (column-ray column n)]
        {:origin pos :dir [(aget (.-dir-x rays) i) (aget (.-dir-y rays) i)] :column i})
      {:origin origin :dir dir
       :column (when (and (= origin pos) (pos? n)) (nearest-column rays dir))})))

(defn end-point
  "Where a cast result `r` (a map of `raycaster.cast/read-ray`) ends: its
  hit point, or for a miss the point `:length` along its direction from
  `origin`."
  [origin r]
  (or (:point r)
      (let [[ox oy] origin [dx dy] (:dir r) l (js/Math.hypot dx dy) t (/ (:length r) l)]
        [(+ ox (* dx t)) (+ oy (* dy t))])))

(defn walk
  "The explained ray `ray` (of `ray-of`) cast on `grid` with the state's
  method: `{:ray ray :result r}`, `r` the map of `raycaster.cast/cast-ray`."
  [grid {:keys [origin dir] :as ray} {:keys [method step]}]
  {:ray ray
   :result (cast/cast-ray grid origin dir {:method method :step step})})

(def colours
  "The top-down view's colours, [r g b]."
  {:player [255 80 80] :view [120 110 70] :ray [250 230 120] :hit [255 255 255]})

(defn scene
  "The shapes the top-down view draws for `state` and the walk `w` (of
  `walk`, or nil outside the explain mode): the player's view edges, the
  explained ray from its origin to its end, its end point, the player."
  [state w]
  (let [[px py :as pos] (get-in state [:player :pos])
        a (* (get-in state [:player :angle]) (/ js/Math.PI 180))
        half (* (:fov state) (/ js/Math.PI 360))
        edge (fn [off] {:from pos :to [(+ px (* 2 (js/Math.cos (+ a off)))) (+ py (* 2 (js/Math.sin (+ a off))))]
                        :rgb (:view colours)})
        {:keys [ray result]} w
        end (when w (end-point (:origin ray) result))]
    {:rects []
     :lines (cond-> [(edge (- half)) (edge half)]
              w (conj {:from (:origin ray) :to end :rgb (:ray colours) :width 2}))
     :points (cond-> [{:at pos :rgb (:player colours) :size 7}]
               w (conj {:at end :rgb (:hit colours) :size 5}))}))

(defn focus
  "The point the top-down view keeps in sight for walk `w`: the ray's end."
  [state w]
  (if w (end-point (get-in w [:ray :origin]) (:result w)) (get-in state [:player :pos])))

(defn- fmt
  "A number for the step text: up to 6 significant digits, tiny and huge
  values in exponent form."
  [x]
  (cond (not (number? x)) (str x)
        (zero? x) (if (neg? (/ 1 x)) "-0" "0")
        (not (js/isFinite x)) (if (pos? x) "∞" "-∞")
        (or (< (js/Math.abs x) 1e-4) (>= (js/Math.abs x) 1e7)) (.toExponential x 3)
        :else (str (js/parseFloat (.toPrecision x 6)))))

(defn- pt [[x y]] (str "(" (fmt x) ", " (fmt y) ")"))

(defn step-text
  "The explain panel's text for `state` and walk `w`: the ray, then the
  result."
  [state {:keys [ray result]}]
  (str "ray from " (pt (:origin ray)) " along " (pt (:dir ray))
       (when-let [c (:column ray)] (str ", column " c))
       "\nmethod " (name (:method state)) ": "
       (if (:hit? result)
         (str "hits cell " (pt (:cell result)) " at " (pt (:point result))
              ", length " (fmt (:length result)) ", " (:steps result) " steps")
         (str "misses after " (:steps result) " steps, length " (fmt (:length result))))))

(defn- result-data
  "A cast result (`raycaster.cast/read-ray`) with JS-friendly keys."
  [{:keys [hit? length point cell tile side steps]}]
  {:hit hit? :length length :point point :cell cell :tile tile
   :side (some-> side name) :steps steps})

(defn trace-data
  "Walk `w` as plain data for `raycaster.main/trace`: `:origin`, `:dir`,
  `:column`, `:result` (hit, length, point, cell, tile, side, steps) and
  `:steps`."
  [{:keys [ray result]}]
  {:origin (:origin ray) :dir (:dir ray) :column (:column ray)
   :result (result-data result)
   :steps []})
