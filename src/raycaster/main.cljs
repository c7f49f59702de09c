(ns raycaster.main
  "The page's entry: starts it (state from the link, controls, input, the
  frame loop) and exports what the end-to-end checks, the benchmark, the
  Lab and scripts call. The wiring only: each concern has its namespace
  under raycaster.page (the frame loop, the link, input, files, the
  explain view, the failing-ray search, long jobs' slices), the pure
  namespaces they feed do the work."
  (:require [raycaster.explain :as explain]
            [raycaster.input :as input]
            [raycaster.lab.loader :as lab]
            [raycaster.page.bench]
            [raycaster.page.core :as core :refer [app]]
            [raycaster.page.explain :as page-explain]
            [raycaster.page.failing :as failing]
            [raycaster.page.files :as files]
            [raycaster.page.frame :as frame]
            [raycaster.page.input :as page-input]
            [raycaster.page.link :as link]
            [raycaster.parallel :as parallel]
            [raycaster.player]
            [raycaster.scale :as scale]
            [raycaster.state :as state]
            [raycaster.state.editor :as editor]
            [raycaster.state.explain :as explain-state]
            [raycaster.ui :as ui]
            [raycaster.world :as world]))

;; calls of `init`, and how many of them started the page (the guard keeps it at 1)
(defonce ^:private inits (atom 0))
(defonce ^:private starts (atom 0))

(defn- mount-controls! []
  (let [^js root (js/document.getElementById "controls")
        ^js explain-root (js/document.getElementById "explain-controls")]
    (.replaceChildren root)
    (.replaceChildren explain-root)
    (ui/mount! root #(swap! app %) {:download files/download-map! :fullscreen page-input/toggle-fullscreen!
                                    :load-file files/load-file!})
    (ui/mount-group! explain-root ui/explain-controls #(swap! app %) {:failing-ray failing/show-failing-ray!})))

(defn ^:export init
  "Starts the page: state from the URL fragment, controls, keys, pointers,
  the frame loop. Runs once: index.html calls it, and so does shadow-cljs's
  `:init-fn`; later calls do nothing."
  []
  (when (= 1 (swap! inits inc))
    (swap! starts inc)
    (let [^js canvas (js/document.getElementById "view")
          ctx (.getContext canvas "2d")]
      (when (nil? @app) (link/from-url! (str js/location.hash)))
      (mount-controls!)
      (page-input/listen-editor! canvas (js/document.getElementById "topdown") frame/minimap-view)
      ;; the fragment navigated to is the event's, not location.hash: the
      ;; page's own writer (raycaster.page.link/write-url!, from a frame) may
      ;; have replaced it between the navigation and this event
      (js/addEventListener "hashchange"
                           (fn [^js e]
                             (let [hash (.-hash (js/URL. (.-newURL e)))]
                               (when (not= (subs hash 1) (:fragment @link/url-writer))
                                 (link/from-url! hash)))))
      (page-input/listen-keys! frame/restart-stats!)
      (js/addEventListener "blur" (fn [_] (reset! page-input/held #{})))
      (page-input/listen-pointers! canvas)
      (some-> (js/document.getElementById "lab-button") (.addEventListener "click" (fn [_] (lab/toggle!))))
      (frame/loop! canvas ctx))))

(defn ^:dev/after-load remount!
  "Called by shadow-cljs after a hot reload: rebuilds the controls from the
  new code. The state atom and the frame loop are kept, so the player stays
  where they were."
  []
  (mount-controls!))

;; ---------------------------------------------------------------------------
;; Exports for the end-to-end checks, the benchmark, the Lab and scripts

(defn ^:export frames-drawn
  "How many frames the page has drawn since it loaded (cast and drawn, not
  the still frames that drew nothing); for the benchmark."
  []
  (:count @frame/frames))

(defn ^:export frames-shown
  "How many frame callbacks since the page loaded left the canvas showing
  their state: frames drawn and still frames (the view unchanged since the
  last one drawn); what a check waits on to see a state on the canvas."
  []
  (let [{:keys [count still]} @frame/frames] (+ count still)))

(defn ^:export frame-times
  "The main thread's time, in ms, for each of the page's last drawn frames
  (up to 240, oldest first): drawing alone, the whole requestAnimationFrame
  callback, from reading the input to the HUD text; with workers, the
  callback that cast and posted the frame plus putting its strips and the
  minimap. For the benchmark."
  []
  (frame/ring frame/frame-log))

(defn ^:export frame-latencies
  "For each of the page's last drawn frames (up to 240, oldest first), the
  ms from the start of its cast to its finished image being put; for the
  benchmark."
  []
  (frame/ring frame/latency-log))

(defn ^:export set-blit
  "How the workers' strips reach the canvas: \"transfer\" or \"shared\"
  (raycaster.parallel; shared only where the page is cross-origin
  isolated). Restarts the pool; for the benchmark."
  [mode]
  (parallel/stop! (:pool @frame/render-pool))
  (swap! frame/render-pool assoc :pool nil :blit (keyword mode)))

(defn ^:export debug-state
  "A JS snapshot of the page, for the end-to-end checks, the Lab (the map
  text and the pose it measures) and scripts: pos, angle, fov, rays
  (cast), rays_asked, method, projection, map, error, textures (boolean),
  floor (textured or flat); inits (how many times `init` was called: 1 by
  index.html, 2 when shadow-cljs's `:init-fn` called it first), starts (how
  many of those calls started the page: 1), frames
  (shown since the page loaded, drawn or still: `frames-shown`),
  framesDrawn (of them, the frames cast and drawn: `frames-drawn`); `mapText` (the current map as text: a
  getter, made only when read, since a big map takes a while), `edited`,
  `work` (raycaster.page.core/work-log: the longest of each named piece of work, ms),
  `workCounts` (raycaster.page.core/work-counts: per kind of task, the most
  units one task did, their total and the tasks), `hudWindows` (how many
  times the HUD's figures were renewed), `link` (the current map's encoding
  for the link: \"pending\", \"too-big\", \"written\", or null when
  none was started for it: a built-in map, or not yet), `minimap` (its box on the page in CSS pixels and the size of a
  cell, see raycaster.page.frame/box-on-page; null in the explain mode, which hides it),
  `topdown` (the same for the explain mode's top-down view, else null),
  `explain` (on, the shown step, the step count, the marked column, the
  tool), `doors` (every door of the map in cell order: its cell `x`, `y`,
  its open fraction `open` 0 to 1 and its `phase`, raycaster.world),
  `facingDoor` (the position in `doors` of the door the player faces
  within reach, or null) and `hint` (raycaster.state/door-hint)."
  []
  (let [s @app
        ^js view (js/document.getElementById "view")
        ex (:explain s)
        l (:topdown @page-explain/explain-view)]
    (doto (clj->js {:pos (get-in s [:player :pos]) :angle (get-in s [:player :angle])
              :fov (:fov s) :rays (state/ray-count s) :rays_asked (:rays s) :method (name (:method s))
              :projection (name (:projection s)) :map (:map-name s) :error (:error s)
              :textures (:textures? s) :floor (name (:floor s))
              :inits @inits :starts @starts :frames (frames-shown) :framesDrawn (frames-drawn)
              :edited (:edited? s) :work @core/work-log :workCounts @core/work-counts
              :hudWindows (:windows (:hud @frame/frames))
              :link (let [{:keys [grid data]} (:map-enc @link/url-writer)]
                      (when (identical? grid (:grid s))
                        (cond (= :pending data) "pending" (= :too-big data) "too-big" :else "written")))
              :minimap (when (and view (not (:explain? s))) (frame/box-on-page view (frame/minimap-view view s)))
              :topdown (when (and (:explain? s) l)
                         (frame/box-on-page (js/document.getElementById "topdown") l))
              :doors (map (fn [{[x y] :cell :keys [open phase]}] {:x x :y y :open open :phase (name phase)})
                          (world/door-states (world/align (:world s) (:grid s))))
              :facingDoor (peek (:facing s))
              :hint (state/door-hint s)
              :explain {:on (:explain? s) :step (explain-state/shown-step s) :count (:count ex)
                        :column (get-in @page-explain/explain-view [:walk :ray :column]) :tool (name (:tool s))
                        :pinned (:pinned? ex)}
              :render (let [p (:pool @frame/render-pool)]
                        ;; the scale the canvas has now (the auto controller may
                        ;; already have chosen the next frame's)
                        {:scale (:canvas-scale @frame/render-pool (scale/current (:scale s) (:auto @frame/render-pool)))
                         :scaleSetting (scale/setting-text (:scale s))
                         :threads (:drew-threads @frame/render-pool 1)
                         :broken (some-> p deref :broken)
                         :blit (some-> p deref :blit name)
                         :canvas (when view [(.-width view) (.-height view)])})})
      (js/Object.defineProperty "mapText" #js {:get #(editor/map-text s) :enumerable true}))))

(defn ^:export reset-work
  "Forgets the work recorded so far (`work` and `workCounts` of
  `debug-state`), so a script can count the work of what it does next."
  []
  (core/reset-work!))

(defn ^:export set-scale-budget
  "Sets the auto render scale's frame budget to `ms` (raycaster.scale's
  `:budget`; default 10): a script that needs the controller to act
  whatever the machine's speed sets it far below any frame's time."
  [ms]
  (swap! frame/render-pool assoc :scale-options {:budget ms}))

(defn ^:export open-view
  "Sets the whole view to what URL fragment `fragment` (without its #)
  names, as opening a link to it does (settings, pose, map, explain mode;
  the rest at its defaults), and lets go of held keys and pointers; for
  scripts and tests that need a stated starting point."
  [fragment]
  (reset! page-input/held #{})
  (reset! page-input/pointers input/empty-input)
  (reset! page-input/editor-press nil)
  (js/history.replaceState nil "" (str "#" fragment))
  (link/from-url! (str "#" fragment)))

(defn ^:export trace
  "The explained ray's walk as plain data (JS): origin, direction, method,
  the result, and one object per step with the numbers the page shows
  (raycaster.explain/trace-data); null outside the explain mode."
  []
  (when-let [w (:walk @page-explain/explain-view)]
    (when (:explain? @app)
      (explain/trace-data w))))

(defn ^:export lab-results
  "The Lab's last finished run as plain data (the bench's schema, as its
  Download JSON gives it), or null until a run is done."
  []
  (lab/results))

(defn ^:export set-pose
  "Puts the player at (x, y), map units, facing `angle` degrees; for scripts
  (the screenshot, the benchmark). Ignored when the position is not free."
  [x y angle]
  (swap! app (fn [s] (if (raycaster.player/blocked? (state/cast-grid s) x y)
                       s
                       (assoc s :player {:pos [x y] :angle angle})))))
