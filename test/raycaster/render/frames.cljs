(ns raycaster.render.frames
  "Fixtures shared by the render tests: a small room, a frame cast and
  drawn into a framebuffer, and pixel readers."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.render.palette :as palette]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.view :as view]))

(def room
  ;; @ at cell (1, 2): the player stands at (1.5, 2.5). Looking along +x the
  ;; centre ray meets tile 3 at x = 5 (distance 3.5, an x side); looking
  ;; along +y it meets tile 3 at y = 4 (distance 1.5, a y side).
  (grid/parse (str "#######\n"
                   "#.....#\n"
                   "#@...3#\n"
                   "#.....#\n"
                   "#3#####\n")
              "room"))

(def open-field
  (grid/parse (str ".....\n" "..@..\n" ".....\n") "open"))

(def no-fog {:fog-distance nil})

(defn frame
  "Casts `n` rays from `camera` on `g` and draws them into a `w` x `h`
  framebuffer (`:fb`, one drawn before, or a fresh one); returns
  [framebuffer rays]."
  ([g camera n w h] (frame g camera n w h {}))
  ([g camera n w h {:keys [method projection style fb] :or {method :dda projection :fan style no-fog}}]
   (let [rays (cast/ray-buffer n)
         fb (or fb (pixels/framebuffer w h))]
     (camera/cast-view! rays g camera projection (cast/check-options {:method method}))
     (view/draw-view! fb rays style)
     [fb rays])))

(defn pixel [^pixels/Framebuffer fb x y]
  (pixels/channels (aget (.-pixels fb) (+ (* y (.-width fb)) x))))

(defn column [^pixels/Framebuffer fb x]
  (mapv #(pixel fb x %) (range (.-height fb))))

(defn opaque [[r g b]] [r g b 255])

(defn wall-rows
  "The rows of column `x` whose pixel is `rgba`."
  [^pixels/Framebuffer fb x rgba]
  (filterv #(= rgba (pixel fb x %)) (range (.-height fb))))

(defn ceiling? [[r _ b a]] (and (= 255 a) (> b r)))
(defn floor? [[r _ b a]] (and (= 255 a) (> r b)))

(defn code [^string c] (.charCodeAt c 0))

(defn wall-colour
  "The unfogged pixel of tile `t` on side `side` (0 x, 1 y: 70%, truncated)."
  [t side]
  (let [[r g b] (palette/tile-rgb t)
        k (if (= 1 side) 0.7 1)]
    [(js/Math.trunc (* k r)) (js/Math.trunc (* k g)) (js/Math.trunc (* k b)) 255]))

(def tile-3 (opaque (palette/tile-rgb (code "3"))))
