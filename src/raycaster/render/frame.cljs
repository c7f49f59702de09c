(ns raycaster.render.frame
  "A frame's pixel work, whole or one strip of columns at a time: the 3D
  view and the overlays drawn over it (the accuracy tint, the explain
  mode's marked column). The page's main thread draws a whole frame with
  `draw!` when it draws alone; each worker (`raycaster.worker`) draws its
  strip with the same `draw!` from the frame's ray data, which travels as
  a few typed arrays (`ray-message`, `message-rays`). Pure apart from the
  framebuffer it writes: no DOM, no worker API."
  (:require [raycaster.cast :as cast]
            [raycaster.render.overlay :as overlay]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.sprites :as sprites]
            [raycaster.render.view :as view]))

(defn split
  "The strips of a frame `width` columns wide for `k` workers: a vector of
  `[x0 w]`, columns [x0, x0 + w), left to right, covering every column
  once; widths differ by at most one; no empty strip (fewer strips than
  `k` when the frame is narrower than `k`)."
  [width k]
  (let [k (max 1 (min k width))]
    (mapv (fn [i]
            (let [a (js/Math.floor (/ (* i width) k))
                  b (js/Math.floor (/ (* (inc i) width) k))]
              [a (- b a)]))
          (range k))))

(defn draw!
  "Draws into `fb` (a whole frame or a strip, `raycaster.render.pixels`) the
  3D view of the cast RayBuffer `rays` with `style`
  (`raycaster.render.view/draw-view!`), the things of its `:things`
  (`{:records :n}`, raycaster.render.sprites/prepare!'s, drawn along the
  directions of its `:columns`, or of `rays` when nil) over it, then the
  overlays of `marks`:
  `:wrong` (ray flags, a Uint8Array of the ray count) tints those columns,
  `:mark` (a ray index) outlines that ray's columns, `:walked` (per ray 1
  walked, 2 filled: raycaster.cast.faces/walked-columns) marks which rays
  were walked. Returns `fb`."
  [fb ^cast/RayBuffer rays style {:keys [wrong mark walked]}]
  (view/draw-view! fb rays style)
  (when-let [{:keys [records n]} (:things style)]
    (when (pos? n) (sprites/draw! fb rays (or (:columns style) rays) records n style)))
  (when wrong (overlay/tint-columns! fb wrong (.-n rays)))
  (when walked (overlay/walked-columns! fb walked (.-n rays)))
  (when mark (overlay/mark-column! fb mark (.-n rays)))
  fb)

(defn ray-message
  "The ray data a strip needs of RayBuffer `rays` (and `columns`, the
  RayBuffer aimed per screen column for a textured floor, or nil), as a JS
  object of the typed arrays themselves (posting it copies them)."
  [^cast/RayBuffer rays ^cast/RayBuffer columns]
  #js {:n (.-n rays)
       :dirX (.-dir-x rays) :dirY (.-dir-y rays) :corr (.-corr rays) :dist (.-dist rays)
       :hitX (.-hit-x rays) :hitY (.-hit-y rays) :cellX (.-cell-x rays) :cellY (.-cell-y rays)
       :tile (.-tile rays) :side (.-side rays) :doorU (.-door-u rays)
       :cn (if columns (.-n columns) 0)
       :cdirX (when columns (.-dir-x columns)) :cdirY (when columns (.-dir-y columns))
       :ccorr (when columns (.-corr columns))})

(defn message-rays
  "The [rays columns] RayBuffers of a `ray-message` object `m` (columns nil
  when it had none), over its arrays: only the slots the view reads."
  [^js m]
  (let [rays (cast/RayBuffer. (.-n m) (.-dirX m) (.-dirY m) (.-corr m) nil (.-dist m)
                              (.-hitX m) (.-hitY m) (.-cellX m) (.-cellY m) (.-tile m) (.-side m) nil
                              (.-doorU m))
        cols (when (pos? (.-cn m))
               (cast/RayBuffer. (.-cn m) (.-cdirX m) (.-cdirY m) (.-ccorr m)
                                nil nil nil nil nil nil nil nil nil nil))]
    [rays cols]))

(def style-fields
  "The view style's keys a worker gets (those raycaster.render.plan/style
  gives), each `[key js-name to-js from-js]`: how it travels in a strip
  message; a nil value arrives as nil (fog off), except a nil colour,
  which is left out (the view's default colour). `style-message` and `message-style` only walk this list; a new
  style key of the plan is one line here."
  [[:fog-distance "fog" #(if % % -1) #(when (>= % 0) %)]
   [:fog "fogRgb" #(when % (into-array %)) #(when % (vec %))]
   [:textured-walls? "walls" boolean boolean]
   [:textured-floor? "floor" boolean boolean]
   [:origin "origin" #(into-array (or % [0 0])) vec]
   ;; the frame's things: a copy of the records in use (the scratch is reused)
   [:things "things" #(when (and % (pos? (:n %))) (let [^js r (:records %)] (.slice r 0 (* (:n %) sprites/fields))))
    (fn [^js a] (when a {:records a :n (/ (.-length a) sprites/fields)}))]])

(defn style-message
  "The parts of a view `style` (the frame plan's `:style`,
  raycaster.render.plan/style) a worker needs, as a JS object: the keys of
  `style-fields`."
  [style]
  (let [m #js {}]
    (doseq [[k js-name to-js] style-fields]
      (aset m js-name (to-js (get style k))))
    m))

(defn message-style
  "The view style of a `style-message` object `m`, its floor directions
  from RayBuffer `columns` (nil: the rays')."
  [^js m columns]
  (into {:columns columns}
        (for [[k js-name _ from-js] style-fields
              :let [v (from-js (aget m js-name))]
              :when (or (some? v) (not= k :fog))]
          [k v])))
