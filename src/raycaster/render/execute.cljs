(ns raycaster.render.execute
  "Carries out a frame plan (raycaster.render.plan): the one place a frame
  is put together, for the page, the CLI's `render` and the bench. In two
  steps, so that the page can compute what it marks between them:
  `cast!` (the method's rays, the meter's reference and its measure) and
  `draw!` (the floor's directions, the view, the overlays, the minimap),
  alone into a framebuffer or posted to the drawing workers
  (raycaster.parallel). The buffers come from `buffers`, reused while the
  sizes stay. Effects only on the buffers (and the workers' messages)."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.render.meter :as meter]
            [raycaster.parallel :as parallel]
            [raycaster.render.frame :as frame]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.sprites :as sprites]))

(defn buffers
  "The buffers a `plan` needs, those of `old` (a value of this function,
  or nil) kept where their sizes fit: `{:rays :ref :wrong :cols :sprites
  :fb}`, the method's RayBuffer, the meter's reference RayBuffer and
  wrong-column flags (Uint8Array), a RayBuffer aimed per screen column for
  the floor and the things, the things' scratch (raycaster.render.sprites),
  the framebuffer. With `image?` also `:image`, an ImageData over the
  framebuffer's bytes (the page's, the bench's)."
  ([plan old] (buffers plan old false))
  ([{:keys [width height] {n :rays} :cast} old image?]
   (let [{:keys [^cast/RayBuffer rays ^cast/RayBuffer cols ^pixels/Framebuffer fb]} old
         fresh-rays? (not (and rays (== n (.-n rays))))
         fresh-cols? (not (and cols (== width (.-n cols))))
         fresh-fb? (not (and fb (== width (.-width fb)) (== height (.-height fb))))]
     (cond-> (or old {})
       (nil? (:sprites old)) (assoc :sprites (sprites/sprites))
       fresh-rays? (assoc :rays (cast/ray-buffer n) :ref (cast/ray-buffer n) :wrong (js/Uint8Array. n))
       fresh-cols? (assoc :cols (cast/ray-buffer width))
       fresh-fb? (as-> b (let [fb (pixels/framebuffer width height)]
                           (cond-> (assoc b :fb fb)
                             image? (assoc :image (js/ImageData. (.-bytes fb) width height)))))))))

(defn- sprite-columns
  "The RayBuffer aimed once per screen column that `plan`'s things are
  drawn along: the rays when there is one per column, else `:cols` aimed."
  [{:keys [width camera projection]} {:keys [^cast/RayBuffer rays cols]}]
  (if (== width (.-n rays)) rays (camera/aim! cols camera projection)))

(defn cast!
  "Casts the rays of `plan` into `bufs` (`buffers`): the method's, and when
  the plan meters them the reference's on the same directions, comparing
  the two (raycaster.render.meter: the wrong-column flags, the worst errors); with
  things, which may show (raycaster.render.sprites/prepare!) and, metered,
  the thing pixels the method's wall depths draw differently from the
  reference's (raycaster.render.meter/thing-pixels!, their rays flagged wrong).
  Returns `{:error-px :error-texels :thing-px :cast-ms}`: the worst
  column-height error in pixels, texture error in texels, thing pixels
  wrong (0 without a meter), and the method's cast time, ms."
  [{:keys [grid camera projection width height meter things] copts :cast :as plan}
   {:keys [rays ref wrong ^sprites/Sprites sprites] :as bufs}]
  (let [t0 (js/performance.now)]
    (camera/cast-view! rays grid camera projection copts)
    (let [t1 (js/performance.now)
          n (if things
              (sprites/prepare! sprites grid camera (:code (camera/projection projection)) width
                                (:max-distance copts))
              (do (set! (.-n sprites) 0) 0))]
      (if meter
        (do (camera/cast-view! ref grid camera projection (assoc copts :method (:method meter)))
            {:error-px (meter/measure! rays ref wrong height)
             :error-texels (meter/texel-error rays ref)
             :thing-px (if (pos? n)
                         (meter/thing-pixels! (.-records sprites) n (sprite-columns plan bufs) rays ref wrong
                                              width height (get-in plan [:style :fog-distance]))
                         0)
             :cast-ms (- t1 t0)})
        (do (.fill wrong 0)
            {:error-px 0 :error-texels 0 :thing-px 0 :cast-ms (- t1 t0)})))))

(defn floor-columns
  "The RayBuffer whose directions `plan`'s textured floor follows: the
  rays when there is one per column, else `:cols` aimed per column; nil
  for a flat floor."
  [{:keys [floor camera projection]} {:keys [rays cols]}]
  (case floor
    :rays rays
    :columns (camera/aim! cols camera projection)
    nil))

(defn marks
  "The overlays of `plan` for raycaster.render.frame/draw!: `:wrong` the
  meter's flags when the plan tints, `:mark` the ray `mark` (the explained
  ray's index, or nil) when it marks one, `:walked` the method's record of
  which rays it walked (its registry `:walked-columns`, after `cast!`)
  when the plan marks them."
  [{{:keys [wrong? mark? walked?]} :overlays {:keys [method]} :cast} {:keys [wrong]} mark]
  {:wrong (when wrong? wrong) :mark (when mark? mark)
   :walked (when walked? (when-let [f (:walked-columns (registry/method method))] (f)))})

(defn minimap!
  "Draws `plan`'s minimap (when it has one) of the rays in `bufs` into `fb`
  (default the plan's framebuffer); returns its rectangles `[x y w h]`,
  the pixels it drew (none without a minimap)."
  ([plan bufs] (minimap! plan bufs (:fb bufs)))
  ([{:keys [grid camera minimap]} {:keys [rays]} ^pixels/Framebuffer fb]
   (when-let [{:keys [max-lines min-cell]} minimap]
     (minimap/draw-minimap! fb grid rays (:pos camera) max-lines min-cell)
     (minimap/drawn-rects (.-width fb) (.-height fb) grid (:pos camera) min-cell))))

(defn draw!
  "Draws `plan` cast into `bufs` (after `cast!`), with ray `mark` outlined
  when the plan marks one: the view and its overlays, then the minimap,
  into the framebuffer; or, given a ready `pool` (raycaster.parallel), the
  view and overlays posted to its workers with `started` and `info` for
  its `:on-frame` (the minimap is then the caller's, `minimap!`, once the
  strips are back). Returns `:posted`, or `:drawn` when it drew here (no
  pool, or posting failed)."
  [plan bufs {:keys [mark pool started info]}]
  (let [^sprites/Sprites sp (:sprites bufs)
        n (if sp (.-n sp) 0)
        cols (or (floor-columns plan bufs) (when (pos? n) (sprite-columns plan bufs)))
        m (marks plan bufs mark)
        {:keys [width height]} plan
        style (assoc (:style plan) :things (when (pos? n) {:records (.-records sp) :n n}))]
    (if (and pool (parallel/post! pool width height (:rays bufs) cols style m started info))
      :posted
      (do (frame/draw! (:fb bufs) (:rays bufs) (assoc style :columns cols) m)
          (minimap! plan bufs)
          :drawn))))
