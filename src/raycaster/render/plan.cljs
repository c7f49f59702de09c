(ns raycaster.render.plan
  "The frame plan: what one frame casts and draws, as data, from the
  settings and the view's size. Pure. The page (`page-plan`, from its
  state), the CLI's `render` and the bench's frames make one with `plan`;
  raycaster.render.execute carries it out (cast, meter, draw, overlays,
  minimap), alone or through the drawing workers, whose messages carry the
  plan's `:style` (raycaster.render.frame/style-message).

  A plan: `{:grid :camera :projection :width :height :cast :meter :floor
  :style :overlays :minimap}`:
  - `:cast` the method's rays: `{:rays n :method :step :max-distance}`;
  - `:meter` the meter's reference `{:method id}` (the method its rays are
    compared with, raycaster.render.meter), or nil when none is measured (no
    meter asked for, or the method is the reference itself);
  - `:floor` where a textured floor takes its directions: `:rays` (a ray
    per column already), `:columns` (a RayBuffer aimed once per column),
    nil for a flat floor;
  - `:style` the view style (raycaster.render.view/default-style's keys);
  - `:overlays` `{:wrong? :mark? :walked?}`: tint the columns the meter
    finds wrong, outline the explained ray's columns, mark which rays the
    method walked (a method with a registry `:walked-columns`: `faces`);
  - `:things` true when the grid has things: the sprite pass
    (raycaster.render.sprites) draws them after the walls, and the meter
    counts the thing pixels its reference would draw differently;
  - `:minimap` `{:max-lines :min-cell}` or nil.
  A new render pass is its code in the renderer and its key here."
  (:require [raycaster.camera :as camera]
            [raycaster.cast.registry :as registry]
            [raycaster.grid :as grid]
            [raycaster.settings :as settings]
            [raycaster.world :as world]))

(def fog-distance
  "Where the fog is complete, map units: nothing further away is visible."
  24)

(defn style
  "The view style (raycaster.render.view/default-style's keys) of the
  settings in `s` (raycaster.settings keys: `:fog?` `:fog-colour`
  `:textures?` `:floor`) for a camera at `origin` [x y]."
  [s origin]
  {:fog-distance (when (:fog? s) fog-distance)
   :fog (:fog-colour s)
   :textured-walls? (boolean (:textures? s))
   :textured-floor? (= :textured (:floor s))
   :origin origin})

(defn max-distance
  "The longest ray worth casting with settings `s`, map units: with fog
  on, the length at which even the most corrected ray (the view's edge,
  where the drawn distance is length times cos(FOV/2); fisheye: no
  correction) is fully fogged; infinite without fog."
  [s]
  (if (:fog? s)
    (/ fog-distance ((:edge-correction (camera/projection (:projection s))) (:fov s)))
    js/Infinity))

(defn plan
  "The plan of one `width` x `height` frame of `grid` seen by `camera`
  (`{:pos :angle :fov}`) through `projection`: `rays` rays cast with
  `method`, `step`, `max-distance` (infinite when nil); the settings `s`
  (raycaster.settings keys, missing ones at their defaults) give the style
  and the overlays; `meter?` measures the rays against the meter's
  reference, `mark?` outlines an explained ray, `minimap` `{:max-lines
  :min-cell}` draws the minimap (nil: none)."
  [{:keys [grid camera projection width height rays method step max-distance meter? mark? minimap settings]}]
  (let [s (merge settings/defaults settings)
        st (style s (:pos camera))
        meter? (and meter? (not= method registry/meter-reference))]
    {:grid grid :camera camera :projection projection :width width :height height
     :cast {:rays rays :method method :step step :max-distance (or max-distance js/Infinity)}
     :meter (when meter? {:method registry/meter-reference})
     :floor (when (:textured-floor? st) (if (== rays width) :rays :columns))
     :style st
     ;; with the explained ray marked, a method that fills columns without
     ;; walking them (its registry `:walked-columns`) shows which it walked
     :overlays {:wrong? (boolean (and meter? (:overlay? s))) :mark? (boolean mark?)
                :walked? (boolean (and mark? (:walked-columns (registry/method method))))}
     :things (pos? (grid/thing-count grid))
     :minimap minimap}))

(defn page-plan
  "The plan of the page's frame for state `state` (raycaster.state) in a
  `width` x `height` view: the rays the state casts (at most a column
  each), the march step raised for speed (raycaster.settings/
  page-march-step), rays cut at the fog, the meter on, in the explain
  mode the explained ray marked and no minimap; otherwise a minimap of
  128 rays with cells of at least `min-cell` pixels. The grid cast is the
  state's with its doors at the world's open fractions
  (raycaster.world/cast-grid)."
  [state width height min-cell]
  (plan {:grid (world/cast-grid (:world state) (:grid state))
         :camera {:pos (get-in state [:player :pos]) :angle (get-in state [:player :angle]) :fov (:fov state)}
         :projection (:projection state) :width width :height height
         :rays (min (:rays state) (:max-rays state))
         :method (:method state) :step (settings/page-march-step state) :max-distance (max-distance state)
         :meter? true :mark? (:explain? state)
         :minimap (when-not (:explain? state) {:max-lines 128 :min-cell min-cell})
         :settings state}))
