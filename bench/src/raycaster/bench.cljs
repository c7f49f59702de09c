(ns raycaster.bench
  "The benchmark page: fixed scenes and camera poses, and one exported
  function per measurement. bench/run.js drives these from headless
  Chromium and turns their JSON into bench/results, docs/bench.md and the
  charts. Every timed loop runs the library's real hot paths
  (`raycaster.camera/cast-view!`, `raycaster.render.view/draw-*!`) on buffers
  allocated once, outside the timing."
  (:require [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]
            [raycaster.bench.plain :as plain]
            [raycaster.bench.precision]
            [raycaster.grid :as grid]
            [raycaster.lab.measure :as measure]
            [raycaster.lab.warmup :as warmup]
            [raycaster.maps :as maps]
            [raycaster.render.meter :as meter]
            [raycaster.render.execute :as execute]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.plan :as plan]
            [raycaster.render.view :as view]
            [raycaster.settings :as settings]
            [raycaster.state :as state]
            [clojure.string :as str]))

;; --- the scenes and the measurement: raycaster.lab.measure ---------------------

(def fov measure/fov)
(def rays-per-view measure/rays-per-view)
(def poses-per-scene measure/poses-per-scene)
(def view-height measure/view-height)
(def ^:private views measure/views)
(def ^:private now measure/now)
(def ^:private stats measure/stats)
(def ^:private calibrate measure/calibrate)
(def ^:private sample measure/sample)
(def ^:private method-opts measure/method-opts)
(def ^:private stepped? measure/stepped?)

(defn- sum-steps [^cast/RayBuffer buf]
  (let [s (.-steps buf)] (areduce s i acc 0 (+ acc (aget s i)))))

;; --- cost ----------------------------------------------------------------------

(defn ^:export costs
  "Times `cast-view!` of every fixed view with each configuration of
  `configs` (a JS array of `{method, step, projection}`: a registry name,
  the march's step, a projection name), their samples interleaved
  (`raycaster.lab.measure/costs-task` run to the end, the Lab's
  measurement): each configuration warmed up first under
  `raycaster.lab.warmup/rule` (its result's `:warm-up` says how many
  rounds), then `samples` rounds of one sample of each, a sample casting
  all the views `reps` times for at least `min-ms`. Returns a JS array of
  results in `configs`' order."
  [configs min-ms samples]
  (clj->js (measure/run-to-end!
            (measure/costs-task @views (vec (for [^js c configs]
                                              {:method (.-method c) :step (or (.-step c) 0)
                                               :projection (keyword (.-projection c))
                                               :rays rays-per-view :min-ms min-ms
                                               :samples samples}))))))

;; --- accuracy ------------------------------------------------------------------

(defn ^:export prepare-exact
  "Computes (and caches) the exact reference for `projection`; returns the ms taken."
  [projection]
  (:ms (measure/run-to-end! (measure/exact-task @views :bench (keyword projection) rays-per-view))))

(defn ^:export accuracy
  "Every fixed view cast with `method` under `projection`, against the exact
  reference (`raycaster.lab.measure/accuracy-task` run to the end, the
  Lab's measurement)."
  [method step projection]
  (clj->js (measure/run-to-end! (measure/accuracy-task @views :bench {:method method :step step
                                                               :projection (keyword projection)
                                                               :rays rays-per-view}))))

;; --- error against length --------------------------------------------------------

(def long-map-size 600)

(def ^:private long-map
  (delay
    (let [n long-map-size]
      (grid/parse
       (str/join
        "\n" (for [y (range n)]
               (apply str (for [x (range n)]
                            (if (or (= x 0) (= y 0) (= x (dec n)) (= y (dec n))) "#" ".")))))
       "open-600"))))

(defn- long-rays
  "`n` rays in the empty 600x600 walled map, each aimed at a point of the west
  wall's inner face from a length drawn log-uniformly in [1, 560]."
  [n]
  (let [r (fam/rng 600)
        hi (dec long-map-size)]
    (loop [acc [] k 0]
      (if (or (>= (count acc) n) (> k (* 1000 n)))
        acc
        (let [l (js/Math.pow 10 (* (r) (js/Math.log10 560)))
              a (* (/ js/Math.PI 180) (+ 120 (* 120 (r))))
              dx (js/Math.cos a) dy (js/Math.sin a)
              ty (+ 1.5 (* (r) (- hi 3)))
              ox (- 1 (* l dx)) oy (- ty (* l dy))]
          (if (and (< 1.01 ox (- hi 0.01)) (< 1.01 oy (- hi 0.01)))
            (recur (conj acc [ox oy dx dy]) (inc k))
            (recur acc (inc k))))))))

(def ^:private long-exact (atom nil))

(defn ^:export error-vs-length
  "Rays of every length in a big open map: per ray [exact length, error,
  wrong-cell 0/1] for `method`, as a JS array of arrays."
  [method step n]
  (let [g @long-map
        rays (long-rays n)
        ex (or (and @long-exact (= (count @long-exact) (count rays)) @long-exact)
               (reset! long-exact (mapv (fn [[ox oy dx dy]] (exact/cast-exact g [ox oy] [dx dy])) rays)))
        {m :method s :step} (method-opts method step)
        b (cast/ray-buffer 1)]
    (clj->js
     (mapv (fn [[ox oy dx dy] e]
             (aset (.-dir-x b) 0 dx) (aset (.-dir-y b) 0 dy) (aset (.-corr b) 0 1)
             (cast/cast-into! b 0 g ox oy m s js/Infinity)
             (let [hit (>= (aget (.-tile b) 0) 0)]
               [(:length e) (js/Math.abs (- (aget (.-len b) 0) (:length e)))
                (if (or (not= hit (:hit? e))
                        (and hit (not= (:cell e) [(aget (.-cell-x b) 0) (aget (.-cell-y b) 0)])))
                  1 0)]))
           rays ex))))

;; --- projection geometry ---------------------------------------------------------

(def straight-angle "Degrees between the view direction and the wall's normal." 25)
(def straight-depth "Camera's distance from the wall face, map units." 3.25)

(def ^:private wall-map
  (delay
    (let [w grid/max-size]
      (grid/parse
       (str/join
        "\n" (concat [(apply str (repeat w "1"))]
                     (repeat 6 (str "#" (apply str (repeat (- w 2) ".")) "#"))
                     [(apply str (repeat w "#"))]))
       "long-wall"))))

(defn- line-deviation
  "Max perpendicular distance of points (xs[i], ys[i]) from the line through
  the first and last point (chord) and from their least-squares line."
  [xs ys]
  (let [n (count xs)]
    (if (< n 3)
      {:chord 0 :fit 0}
      (let [mx (/ (reduce + xs) n) my (/ (reduce + ys) n)
            sxx (reduce + (map #(let [d (- % mx)] (* d d)) xs))
            sxy (reduce + (map #(* (- %1 mx) (- %2 my)) xs ys))
            k (/ sxy sxx)
            fit (/ (reduce max (map #(js/Math.abs (- %2 (+ my (* k (- %1 mx))))) xs ys))
                   (js/Math.sqrt (+ 1 (* k k))))
            x0 (first xs) y0 (first ys) x1 (peek xs) y1 (peek ys)
            len (js/Math.hypot (- x1 x0) (- y1 y0))
            chord (reduce max (map #(/ (js/Math.abs (- (* (- x1 x0) (- y0 %2)) (* (- x0 %1) (- y1 y0))))
                                       len)
                                   xs ys))]
        {:chord chord :fit fit}))))

(defn ^:export straightness
  "A camera `straight-depth` from a 4094-cell straight wall, turned
  `straight-angle` degrees from its normal, 1920 columns under `projection`
  at `fov-deg`: how far the wall's top edge, y = (1080 - 1080/d)/2 per column
  hitting it, departs from a straight line, in pixels (DDA)."
  [projection fov-deg]
  (let [g @wall-map
        buf (cast/ray-buffer 1920)
        ;; the wall is row 0, the camera below it looks towards -y (270 degrees)
        cam {:pos [(/ (:width g) 2) (+ 1 straight-depth)] :angle (+ 270 straight-angle) :fov fov-deg}
        wall (.charCodeAt "1" 0)]
    (camera/cast-view! buf g cam (keyword projection) (method-opts "dda" 0))
    (let [cols (filterv #(= wall (aget (.-tile buf) %)) (range 1920))
          xs (mapv #(+ % 0.5) cols)
          ys (mapv #(/ (- view-height (meter/column-height view-height (aget (.-dist buf) %))) 2) cols)
          dev (line-deviation xs ys)]
      (clj->js {:projection projection :fov fov-deg :columns (count cols)
                :chord-px (:chord dev) :fit-px (:fit dev)
                :top-min (when (seq ys) (reduce min ys)) :top-max (when (seq ys) (reduce max ys))}))))

;; --- frame time --------------------------------------------------------------------

(def frame-height
  "The bench frames' default height, pixels."
  1080)
(def ^:private flat {:fog-distance nil})
(def ^:private frame-opts (method-opts "dda" 0))

(defn- frame-setup [w h]
  (let [fb (pixels/framebuffer w h)
        ^js canvas (.createElement js/document "canvas")]
    (set! (.-width canvas) w)
    (set! (.-height canvas) h)
    (.appendChild (.-body js/document) canvas)
    {:fb fb :rays (cast/ray-buffer w) :canvas canvas
     :ctx (.getContext canvas "2d")
     :image (js/ImageData. (.-bytes ^pixels/Framebuffer fb) w h)}))

(defn- frame-teardown [{:keys [^js canvas]}]
  (.remove canvas))

(def ^:private frame-modes
  "The frames' settings (raycaster.settings keys over its defaults; the
  view style is raycaster.render.plan/style's of them, the projection
  theirs): `flat` the seed's picture (flat walls, flat floor and ceiling,
  no fog), `textured` walls, floor and ceiling textured, plane projection,
  no fog, `textured-fog` the same fogged, `fan-textured` and
  `fisheye-textured` the other projections without fog, `page` the page's
  default settings as they are (today: fan, textured, fogged)."
  {"flat" {:projection :plane :fog? false :textures? false :floor :flat}
   "textured" {:projection :plane :fog? false}
   "textured-fog" {:projection :plane :fog? true}
   "fan-textured" {:projection :fan :fog? false}
   "fisheye-textured" {:projection :fisheye :fog? false}
   "page" {}})

(defn- frame-mode
  "The settings of frame mode `mode` (a key of `frame-modes`) over the
  page's defaults; throws naming the mode when there is none."
  [mode]
  (merge settings/defaults
         (or (frame-modes mode)
             (throw (ex-info (str "unknown frame mode " (pr-str mode) " (known: "
                                  (str/join ", " (keys frame-modes)) ")") {:mode mode})))))

(def frame-stage-keys
  "The stages `frame-stages` times, in order."
  [:cast :columns :floor :walls :minimap :blit :total])

(defn ^:export frame-stages
  "Whole frames at `w` x `h` (1080 when nil), one ray per column, DDA, in
  `mode` (a key of `frame-modes`: its projection and view style), each
  stage timed: cast
  (`cast-view!`), columns (`prepare-columns!`: per column the wall's rows,
  texture column and fog, per row the flat background), floor and ceiling
  (`draw-floor!`; empty for flat walls over a flat floor, whose walls pass
  paints whole rows), walls (`draw-walls!`), minimap (`draw-minimap!`),
  blit (`putImageData` then a 1-pixel `getImageData`, which waits for the
  put to complete). First a warm-up of `raycaster.lab.warmup/rule`, in
  rounds of whole passes over the fixed views, until a pass's time settles;
  then each sample draws every fixed view once (or more frames, to last
  `min-ms`). Returns per sample {frames, cast, columns, floor, walls,
  minimap, blit, total} in ms per frame, the pixels a frame's floor and
  ceiling pass writes (`floor-px`: rows no wall covers) and its walls
  pass (`wall-px`: the rest), averaged over the sample's frames, and the warm-up (`:warm-up`,
  `raycaster.lab.warmup/summary`, ms per pass)."
  [w h mode samples min-ms]
  (let [h (or h frame-height)
        {:keys [fb rays ^js ctx image] :as s} (frame-setup w h)
        vs @views
        nv (count vs)
        settings (frame-mode mode)
        projection (:projection settings)
        ;; the styles are built outside the timing (one per view: the origin)
        styles (mapv #(view/full-style (assoc (plan/style settings (:pos (:cam %))) :columns rays)) vs)
        acc (js/Float64Array. 7)
        ;; the pixels the floor and ceiling pass and the walls pass write, per
        ;; frame, summed over a sample (counted after the timing)
        px (js/Float64Array. 2)
        half (js/Math.floor (/ h 2))
        one! (fn [k]
               (let [v (nth vs k) style (nth styles k)
                     t0 (now)
                     _ (camera/cast-view! rays (:grid v) (:cam v) projection frame-opts)
                     t1 (now)
                     _ (view/prepare-columns! fb rays style)
                     t2 (now)
                     _ (view/draw-floor! fb style)
                     t3 (now)
                     _ (view/draw-walls! fb style)
                     t4 (now)
                     _ (minimap/draw-minimap! fb (:grid v) rays (:pos (:cam v)))
                     t5 (now)
                     _ (.putImageData ctx image 0 0)
                     _ (.getImageData ctx 0 0 1 1)
                     t6 (now)]
                 (aset acc 0 (+ (aget acc 0) (- t1 t0)))
                 (aset acc 1 (+ (aget acc 1) (- t2 t1)))
                 (aset acc 2 (+ (aget acc 2) (- t3 t2)))
                 (aset acc 3 (+ (aget acc 3) (- t4 t3)))
                 (aset acc 4 (+ (aget acc 4) (- t5 t4)))
                 (aset acc 5 (+ (aget acc 5) (- t6 t5)))
                 (aset acc 6 (+ (aget acc 6) (- t6 t0)))
                 ;; row pair (y, h - 1 - y) of column x is floor and ceiling while y < top
                 (let [top (.-top ^pixels/Framebuffer fb)
                       bg (loop [x 0 acc 0] (if (< x w) (recur (inc x) (+ acc (* 2 (js/Math.min half (aget top x))))) acc))]
                   (aset px 0 (+ (aget px 0) bg))
                   (aset px 1 (+ (aget px 1) (- (* w h) bg))))))]
    (let [wu (warmup/warm-up! #(dotimes [k nv] (one! k)) now)
          res (vec (for [_ (range samples)]
                     (do (.fill acc 0)
                         (.fill px 0)
                         (let [t0 (now)
                               frames (loop [k 0]
                                        (one! (mod k nv))
                                        (if (or (< (inc k) nv) (< (- (now) t0) min-ms))
                                          (recur (inc k))
                                          (inc k)))]
                           (into {:frames frames
                                  :floor-px (/ (aget px 0) frames) :wall-px (/ (aget px 1) frames)}
                                 (map (fn [key i] [key (/ (aget acc i) frames)])
                                      frame-stage-keys (range 7)))))))]
      (frame-teardown s)
      (clj->js {:width w :height h :rays w :mode mode :projection (name projection)
                :fog (boolean (:fog? settings)) :samples res
                :warm-up (warmup/summary wu)}))))

;; --- things and doors ----------------------------------------------------------------

(def things-pose
  "The camera of `things-cost` on the built-in map halls: at the great
  hall's east end looking west across its things (how many show is
  measured, not assumed)."
  {:pos [28.9 5.5] :angle 180 :fov 120})

(defn- bare-text
  "Map text `text` with the characters matching `re` (things, doors)
  replaced by empty cells."
  [text re]
  (str/replace text re "."))

(defn ^:export things-cost
  "The cost of things and doors in a frame: the built-in map halls at
  `w` x `h`, one ray per column, DDA, plane projection, the page's
  settings with textured walls, floor and ceiling, no meter, against the
  same view of the map with its things and doors replaced by empty cells
  (`bare`), and of the map with only its things removed (`doors`: what
  the sprite pass alone costs), each frame cast and drawn through the
  frame plan and its executor on the main thread
  (raycaster.render.execute). All three warmed up
  (`raycaster.lab.warmup/rule`), then `samples` rounds, each a sample of
  every frame in turn (a sample lasts at least `min-ms`). Returns ms per
  frame of each, the ratio of each round (things and doors / bare) and
  their median, the same against the doors-only map, the things drawn
  (`:things-in-view`, raycaster.render.sprites/prepare!'s count) and the
  door cells whose leaves the view's rays end on."
  [w h samples min-ms]
  (let [text (maps/text "halls")
        g (grid/parse text "halls")
        plan-of (fn [grid] (plan/plan {:grid grid :camera things-pose :projection :plane :width w :height h
                                       :rays w :method :dda
                                       :max-distance (plan/max-distance (assoc settings/defaults :fov (:fov things-pose) :projection :plane))
                                       :settings {:textures? true :floor :textured}}))
        frame-of (fn [grid]
                   (let [p (plan-of grid) b (execute/buffers p nil)]
                     [b (fn [] (execute/cast! p b) (execute/draw! p b {}))]))
        [b1 f1] (frame-of g)
        [_ f0] (frame-of (grid/parse (bare-text text #"[a-z|-]") "halls-bare"))
        [_ fd] (frame-of (grid/parse (bare-text text #"[a-z]") "halls-doors"))
        _ (f1)
        n (.-n ^sprites/Sprites (:sprites b1))
        ^js rays (:rays b1)
        doors (count (into #{} (keep (fn [i] (let [t (aget (.-tile rays) i)]
                                               (when (grid/door-code? t)
                                                 [(aget (.-cell-x rays) i) (aget (.-cell-y rays) i)]))))
                           (range (.-n rays))))
        cs (mapv #(calibrate % min-ms) [f1 f0 fd])
        reps (apply max (map :reps cs))
        rounds (vec (for [_ (range samples)]
                      (let [a (sample f0 reps) d (sample fd reps) b (sample f1 reps)] [a b d])))
        ratios (mapv (fn [[a b _]] (/ b a)) rounds)
        door-ratios (mapv (fn [[_ b d]] (/ b d)) rounds)]
    (clj->js {:width w :height h :map "halls" :pose things-pose :projection "plane"
              :things-in-view n :doors-in-view doors :things-on-map (grid/thing-count g)
              :doors-on-map (.-length (grid/door-cells g))
              :bare-ms (stats (mapv first rounds)) :things-ms (stats (mapv second rounds))
              :doors-ms (stats (mapv peek rounds))
              :ratios ratios :ratio (:median (stats ratios)) :target 1.15
              :sprite-ratios door-ratios :sprite-ratio (:median (stats door-ratios))
              :warm-up (zipmap [:things :bare :doors] (map :warm-up cs)) :reps reps})))

;; --- big open maps -----------------------------------------------------------------

(defn- open-room
  "An empty `n` x `n` map with walls all round (map text)."
  [n]
  (let [wall (apply str (repeat n "#"))
        row (str "#" (apply str (repeat (- n 2) ".")) "#")]
    (str/join "\n" (concat [wall] (repeat (- n 2) row) [wall]))))

(def big-rays "Rays per frame on the big maps (the issue's 520)." 520)

(defn ^:export big-map
  "The cast on an empty `n` x `n` room (walls all round), camera in the
  middle, `big-rays` fan rays, DDA: with fog off (every ray walks to the
  far wall) and with fog on (rays stop where the page's fog is complete,
  `raycaster.state/max-distance`). Per mode: ms per frame (median of
  `samples`), steps (cells crossed) per ray, ns per crossed cell."
  [n samples min-ms]
  (let [t0 (now)
        g (grid/parse (open-room n) (str "open-" n))
        parse-ms (- (now) t0)
        buf (cast/ray-buffer big-rays)
        cam {:pos [(+ 0.37 (quot n 2)) (+ 0.61 (quot n 2))] :angle 23 :fov fov}
        page (state/initial-state)
        run (fn [fog?]
              (let [opts {:method :dda :step 0.01
                          :max-distance (state/max-distance (assoc page :fog? fog? :fov fov :projection :fan))}
                    f #(camera/cast-view! buf g cam :fan opts)
                    _ (f)
                    steps (sum-steps buf)
                    {:keys [reps warm-up]} (calibrate f min-ms)
                    ms (vec (repeatedly samples #(sample f reps)))
                    med (:median (stats ms))]
                {:fog fog? :max-distance (:max-distance opts) :ms-per-frame (stats ms) :warm-up warm-up
                 :steps-per-ray (/ steps big-rays) :ns-per-step (/ (* med 1e6) steps)}))]
    (clj->js {:size n :rays big-rays :parse-ms parse-ms :fog-off (run false) :fog-on (run true)})))

;; --- the step recorder ---------------------------------------------------------------

(defn ^:export recorder-cost
  "What the explain mode's step recorder costs, per method (`methods`, JS
  array of names; `step` for march), plane projection, every fixed view:
  ns per ray, sampled interleaved, of the renderer's path
  (`raycaster.cast/cast-all!`), the same walks ray by ray through
  `cast-into!` (recorder off: the walk `defwalk` compiles without its
  `rec!` forms) and through `cast-traced!` into one reused StepBuffer
  (recorder on). Also checks that the traced walks return the same lengths,
  cells and step counts as the renderer's. Each timed function is warmed up
  first (`raycaster.lab.measure/calibrate`)."
  [methods step min-ms samples]
  (let [avs (plain/aimed-views)
        rec (cast/step-buffer 65536)
        rays (* rays-per-view (count avs))
        one (cast/ray-buffer rays-per-view)]
    (clj->js
     (vec
      (for [m (js->clj methods)
            :let [method (keyword m)
                  opts (assoc frame-opts :method method :step step)
                  {:keys [max-distance]} opts
                  per-ray! (fn [traced?]
                             (doseq [[v ^cast/RayBuffer b] avs]
                               (let [g (:grid v) [x y] (:pos (:cam v))]
                                 (.set (.-dir-x one) (.-dir-x b))
                                 (.set (.-dir-y one) (.-dir-y b))
                                 (dotimes [i rays-per-view]
                                   (if traced?
                                     (cast/cast-traced! one i g x y method step max-distance rec)
                                     (cast/cast-into! one i g x y method step max-distance))))))
                  mismatch (reduce
                            (fn [acc [v ^cast/RayBuffer b]]
                              (let [g (:grid v) [x y] (:pos (:cam v))]
                                (plain/cljs-cast-only! b g x y opts)
                                (.set (.-dir-x one) (.-dir-x b))
                                (.set (.-dir-y one) (.-dir-y b))
                                (+ acc (count (for [i (range rays-per-view)
                                                    :let [_ (cast/cast-traced! one i g x y method step max-distance rec)]
                                                    :when (not (and (= (aget (.-len b) i) (aget (.-len one) i))
                                                                    (= (aget (.-cell-x b) i) (aget (.-cell-x one) i))
                                                                    (= (aget (.-steps b) i) (aget (.-steps one) i)
                                                                       (cast/step-count rec))))]
                                                i)))))
                            0 avs)
                  f-all #(doseq [[v b] avs]
                           (let [[x y] (:pos (:cam v))] (plain/cljs-cast-only! b (:grid v) x y opts)))
                  f-off #(per-ray! false)
                  f-on #(per-ray! true)
                  c-all (calibrate f-all min-ms)
                  c-off (calibrate f-off min-ms)
                  c-on (calibrate f-on min-ms)
                  r-all (:reps c-all) r-off (:reps c-off) r-on (:reps c-on)
                  ts (vec (for [_ (range samples)]
                            [(sample f-all r-all) (sample f-off r-off) (sample f-on r-on)]))
                  nsr (fn [k] (stats (mapv #(/ (* (nth % k) 1e6) rays) ts)))]]
        {:method m :step (when (stepped? m) step) :rays rays :mismatched-rays mismatch
         :renderer-ns-per-ray (nsr 0) :off-ns-per-ray (nsr 1) :on-ns-per-ray (nsr 2)
         :off-over-renderer (/ (:median (nsr 1)) (:median (nsr 0)))
         :on-over-off (/ (:median (nsr 2)) (:median (nsr 1)))
         :warm-up {:renderer (:warm-up c-all) :off (:warm-up c-off) :on (:warm-up c-on)}})))))

;; --- allocation ----------------------------------------------------------------------

(def ^:private alloc-state (atom nil))

(def ^:private tex-style (plan/style (frame-mode "textured") nil))

(defn ^:export alloc-run
  "Runs `frames` frames of one stage (\"none\" for the empty harness, \"cast\",
  \"background\" (columns and floor), \"walls\", \"textured\" (columns,
  floor and walls textured), \"minimap\", \"frame\" = the flat four, \"js\" = the
  plain JS DDA on 640-ray views) on the prepared buffers; returns the rays cast."
  [stage frames]
  (let [{:keys [fb rays avs]} @alloc-state
        vs @views nv (count vs)
        out-len (js/Float64Array. rays-per-view)
        out-cell (js/Int32Array. rays-per-view)]
    (dotimes [k frames]
      (let [v (nth vs (mod k nv))]
        (case stage
          "none" nil
          "cast" (camera/cast-view! rays (:grid v) (:cam v) :plane frame-opts)
          "background" (do (view/prepare-columns! fb rays flat) (view/draw-floor! fb flat))
          "walls" (view/draw-walls! fb flat)
          "textured" (let [st (assoc tex-style :origin (:pos (:cam v)) :columns rays)]
                       (view/prepare-columns! fb rays st)
                       (view/draw-floor! fb st)
                       (view/draw-walls! fb st))
          "minimap" (minimap/draw-minimap! fb (:grid v) rays (:pos (:cam v)))
          "frame" (do (camera/cast-view! rays (:grid v) (:cam v) :plane frame-opts)
                      (do (view/prepare-columns! fb rays flat) (view/draw-floor! fb flat))
                      (view/draw-walls! fb flat)
                      (minimap/draw-minimap! fb (:grid v) rays (:pos (:cam v))))
          "js" (let [[av ^cast/RayBuffer b] (nth avs (mod k nv)) g (:grid av) [x y] (:pos (:cam av))]
                 (js/plainDda (:tiles g) (:width g) (:height g) x y (.-dir-x b) (.-dir-y b)
                              rays-per-view js/Infinity out-len out-cell)))))
    (* frames (case stage "js" rays-per-view (.-n ^cast/RayBuffer rays)))))

(defn ^:export alloc-prepare
  "Allocates the buffers of a 1920 x 1080 frame and warms every stage up, so
  that `alloc-run` allocates only what the stages themselves allocate."
  [w]
  (let [s (frame-setup w frame-height)
        avs (plain/aimed-views)]
    (reset! alloc-state (assoc s :w w :avs avs))
    (dotimes [_ 3] (doseq [k ["none" "cast" "background" "walls" "textured" "minimap" "frame" "js"]]
                     (alloc-run k 20)))
    w))

;; --- page info ---------------------------------------------------------------------

(defn ^:export info
  "The fixed scenes and the timer's observed resolution."
  []
  (let [res (reduce min (for [_ (range 50)]
                          (let [t0 (now)] (loop [] (let [t (now)] (if (= t t0) (recur) (- t t0)))))))]
    (clj->js {:fov fov :rays-per-view rays-per-view :poses-per-scene poses-per-scene
              ;; the registries, for bench/run.js and bench/report.js
              :methods (mapv (fn [m] {:id (name (:id m)) :label (:label m) :stepped (contains? (:params m) :step)})
                             registry/methods)
              :projections (mapv #(name (:id %)) camera/projection-registry)
              :views (mapv (fn [{:keys [grid cam]}]
                             {:map (:name grid) :width (:width grid) :height (:height grid)
                              :pos (:pos cam) :angle (:angle cam)})
                           @views)
              :timer-resolution-ms res
              ;; the warm-up every timed figure runs first
              :warm-up-rule warmup/rule
              :cross-origin-isolated (boolean (.-crossOriginIsolated js/window))
              :user-agent (.-userAgent js/navigator)})))
