(ns raycaster.main
  "The page: the one state atom, the requestAnimationFrame loop, keyboard,
  mouse and touch input and the canvas. All effects live here; everything they feed is pure."
  (:require [clojure.string :as str]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.explain :as explain]
            [raycaster.families :as fam]
            [raycaster.input :as input]
            [raycaster.meter :as meter]
            [raycaster.parallel :as parallel]
            [raycaster.player]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.frame :as frame]
            [raycaster.render.pixels :as pixels]
            [raycaster.scale :as scale]
            [raycaster.state :as state]
            [raycaster.topdown :as topdown]
            [raycaster.ui :as ui]
            [raycaster.url :as url]))

(defonce app (atom nil))

;; Effects-side scratch: held keys, pointers on the view (raycaster.input),
;; reused buffers, frame timing.
(defonce held (atom #{}))
(defonce frame-log (js/Float64Array. 240))
(defonce latency-log (js/Float64Array. 240))
(defonce frame-count (atom 0))
(defonce pointers (atom input/empty-input))
(defonce scratch (atom {:rays nil :ref nil :wrong nil :cols nil :fb nil :image nil :last-ts nil
                        :tfb nil :timage nil :topdown nil :walk nil :walk-key nil :press nil
                        :rec nil :text-key nil :failures {} :fail-next {}
                        :frames 0 :stats-ts 0 :acc {}
                        :pool nil :blit :transfer :auto (scale/controller)
                        :stats {:fps 0 :ms 0 :cast-ms 0 :draw-ms 0 :error-px 0 :error-texels 0}}))

(def key-actions
  "KeyboardEvent.code to the action it holds down."
  {"KeyW" :forward "ArrowUp" :forward "KeyS" :back "ArrowDown" :back
   "KeyA" :left "ArrowLeft" :left "KeyD" :right "ArrowRight" :right
   "KeyQ" :strafe-left "KeyE" :strafe-right})

(def key-presses
  "KeyboardEvent.code to the action of `raycaster.state/press` each keydown
  (the keyboard's own repeat repeats it while the key is held)."
  {"KeyI" :fov-wider "KeyO" :fov-narrower "KeyK" :rays-double "KeyL" :rays-halve})

(def key-commands
  "KeyboardEvent.code to the updater a key press applies once (the explain
  mode's keys); `:repeat?` when holding the key repeats it."
  (merge
   ;; the view's switches, declared with the controls
   (update-vals ui/key-toggles (fn [f] {:update f}))
   {"KeyX" {:update state/toggle-explain}
   "Comma" {:update #(state/explain-step % :prev) :repeat? true :explain? true}
   "Period" {:update #(state/explain-step % :next) :repeat? true :explain? true}
   "Home" {:update #(state/explain-step % :first) :explain? true}
   "End" {:update #(state/explain-step % :last) :explain? true}
   "KeyP" {:update state/toggle-play :explain? true}}))

(defn- show-error! [msg]
  (let [^js e (js/document.getElementById "error")
        text (or msg "")]
    ;; called every frame: touch the DOM only when something changed
    (when (not= text (.-textContent e)) (set! (.-textContent e) text))
    (when (not= (nil? msg) (.-hidden e)) (set! (.-hidden e) (nil? msg)))))

(defn- fit-canvas!
  "Gives the canvas a backing store of its CSS size times devicePixelRatio
  (times the render scale `k`, 0..1, default 1: the canvas upscales it);
  returns [width height] in backing-store pixels."
  [^js canvas & [k]]
  (let [dpr (* (or js/window.devicePixelRatio 1) (or k 1))
        w (max 1 (js/Math.round (* dpr (.-clientWidth canvas))))
        h (max 1 (js/Math.round (* dpr (.-clientHeight canvas))))]
    (when (or (not= w (.-width canvas)) (not= h (.-height canvas)))
      (set! (.-width canvas) w)
      (set! (.-height canvas) h))
    [w h]))

(defn- buffers-for
  "Reused ray buffers (the method's, DDA's for the meter, the wrong-column
  flags, one aimed per screen column for the floor) and framebuffer,
  reallocated only when sizes change."
  [n w h]
  (let [{:keys [^cast/RayBuffer rays ^cast/RayBuffer cols ^pixels/Framebuffer fb] :as s} @scratch
        fresh-rays? (not (and rays (= n (.-n rays))))
        fresh-cols? (not (and cols (= w (.-n cols))))
        fresh-fb? (not (and fb (= w (.-width fb)) (= h (.-height fb))))
        s' (cond-> s
             fresh-rays? (assoc :rays (cast/ray-buffer n) :ref (cast/ray-buffer n)
                                :wrong (js/Uint8Array. n))
             fresh-cols? (assoc :cols (cast/ray-buffer w))
             fresh-fb? (as-> s (let [fb (pixels/framebuffer w h)]
                                 (assoc s :fb fb :image (js/ImageData. (.-bytes fb) w h)))))]
    (when (or fresh-rays? fresh-cols? fresh-fb?) (reset! scratch s'))
    s'))

(defn- accumulate!
  "Adds this frame's timings to the running sums; every 500 ms turns them
  into the averages the HUD shows."
  [ts sample]
  (let [{:keys [frames stats-ts acc]} @scratch
        acc (merge-with + acc sample)
        n (inc frames)]
    (if (>= (- ts stats-ts) 500)
      (swap! scratch assoc :frames 0 :stats-ts ts :acc {}
             :stats (-> (update-vals acc #(/ % n))
                        (assoc :fps (/ (* 1000 n) (max 1 (- ts stats-ts)))
                               :scale (:scale sample) :threads (:threads sample)
                               :error-px (:error-px sample)
                               :error-texels (:error-texels sample))))
      (swap! scratch assoc :frames n :acc acc))))

(defonce ^:private inits (atom 0))

(defn- from-url!
  "Sets the state to the view the URL fragment names, over the defaults; a
  bad part of it keeps its default and is named in the error line."
  []
  (let [{s :state :keys [problems]} (url/restore (state/initial-state) js/location.hash)]
    (reset! app (cond-> s (seq problems) (assoc :error (url/message problems))))
    (swap! scratch assoc :fragment (url/fragment s))))

(defn- write-url!
  "Keeps the URL fragment showing the view of `s` (at most every 250 ms of
  frame time `ts`, only when it changed, replacing the history entry), so a
  reload comes back to it and the address bar shares it."
  [s ts]
  (let [{:keys [fragment url-ts]} @scratch]
    (when (>= (- ts (or url-ts 0)) 250)
      (let [f (url/fragment s)]
        (swap! scratch assoc :url-ts ts :fragment f)
        (when (not= f fragment)
          (js/history.replaceState nil "" (str "#" f)))))))

(defn- show-explain!
  "Shows or hides the explain panel (and widens the page for it)."
  [on?]
  (let [^js panel (js/document.getElementById "explain")]
    (when (= on? (.-hidden panel))
      (set! (.-hidden panel) (not on?))
      (.toggle (.-classList (js/document.querySelector "main")) "explaining" on?))))

(defn- recorder
  "The explain mode's step recorder, made once: room for 32768 steps (a
  march with a fine step on a big map may take more; those are counted,
  not stored)."
  []
  (or (:rec @scratch)
      (let [r (cast/step-buffer 32768)] (swap! scratch assoc :rec r) r)))

(defn- explained-walk
  "The walk of the explained ray of state `s` for this frame's `rays`,
  recast only when the map, the ray, the method or the step changed."
  [s rays]
  (let [ray (explain/ray-of s rays)
        k [(:grid s) (:origin ray) (:dir ray) (:column ray) (:method s) (:step s)]]
    (if (= k (:walk-key @scratch))
      (:walk @scratch)
      (let [w (explain/walk (:grid s) ray s (recorder))]
        (swap! scratch assoc :walk w :walk-key k)
        w))))

(defn- draw-topdown!
  "Draws the top-down view of state `s` and walk `w` (raycaster.explain)
  at the shown step into its canvas, and keeps its layout for the pointer
  handlers; the step's words go into #step-text."
  [s w]
  (let [^js canvas (js/document.getElementById "topdown")
        [tw th] (fit-canvas! canvas)
        {:keys [^pixels/Framebuffer tfb timage]} @scratch
        [tfb timage] (if (and tfb (= tw (.-width tfb)) (= th (.-height tfb)))
                       [tfb timage]
                       (let [fb (pixels/framebuffer tw th)] [fb (js/ImageData. (.-bytes fb) tw th)]))
        k (state/shown-step s)
        note (get-in s [:explain :note])
        l (topdown/layout tw th (:grid s) (explain/focus s w k) (:zoom s))]
    (topdown/draw! tfb l (:grid s) (explain/scene s w k))
    (.putImageData (.getContext canvas "2d") timage 0 0)
    (swap! scratch assoc :tfb tfb :timage timage :topdown l)
    (when (not= [w k note] (:text-key @scratch))
      (swap! scratch assoc :text-key [w k note])
      (set! (.-textContent (js/document.getElementById "step-text")) (explain/step-text w k note)))))

(defn- log-frame!
  "Records a drawn frame: `main-ms` of main-thread work, `latency-ms` from
  the start of its cast to its image put, `pixel-ms` the work that grows
  with its pixels (drawing and putting: the longest strip's drawing plus
  the put, with workers), which the auto scale learns from (waiting for a
  busy core does not shrink with the scale)."
  [main-ms latency-ms pixel-ms]
  ;; deliberate mutation: the rings of recent frame times
  (aset frame-log (mod @frame-count (.-length frame-log)) main-ms)
  (aset latency-log (mod @frame-count (.-length latency-log)) latency-ms)
  (swap! frame-count inc)
  (swap! scratch update :auto scale/update-auto pixel-ms))

(defn- put-minimap!
  "Draws the minimap into the page's own framebuffer `fb` and puts only the
  pixels it drew (the workers drew the rest of the canvas)."
  [^js ctx s rays ^pixels/Framebuffer fb image]
  (minimap/draw-minimap! fb (:grid s) rays (get-in s [:player :pos]))
  (doseq [[x y w h] (minimap/drawn-rects (.-width fb) (.-height fb) (:grid s) (get-in s [:player :pos]))]
    (.putImageData ctx image 0 0 x y w h)))

(defn- strips-done!
  "A frame's strips are back from the workers (raycaster.parallel): puts
  them and the minimap, records the frame."
  [pool ctx strips started {:keys [s rays fb image sample]}]
  ;; the callback that posted the frame has returned: its time is known
  (let [t0 (js/performance.now)
        main-ms (:posting-ms @scratch 0)]
    (parallel/put! pool ctx strips)
    (when-not (:explain? s) (put-minimap! ctx s rays fb image))
    (let [t1 (js/performance.now)
          main (+ main-ms (- t1 t0))]
      (swap! scratch assoc :drew-threads (:n @pool))
      (log-frame! main (- t1 started) (+ (parallel/draw-ms strips) (- t1 t0)))
      (accumulate! t1 (-> sample (dissoc :posted)
                          (assoc :ms (- t1 started) :main-ms main :draw-ms (- t1 (:posted sample))
                                 :threads (:n @pool)))))))

(defn- pool-for!
  "The worker pool that draws state `s`'s frames on `ctx`, started, kept or
  stopped to follow the threads setting; nil when the page draws alone
  (one thread, no Worker, or a pool that failed: it is kept, so that it is
  not retried every frame)."
  [s ctx]
  (let [n (if (parallel/available?) (parallel/threads-for (:threads s) js/navigator.hardwareConcurrency) 1)
        p (:pool @scratch)]
    (cond
      (== n 1) (do (when p (parallel/stop! p) (swap! scratch assoc :pool nil)) nil)
      (and p (== n (:n @p))) (when-not (:broken @p) p)
      ;; a new pool draws once its workers are up; until then the page does
      :else (do (parallel/stop! p)
                (swap! scratch assoc :pool
                       (parallel/start! n {:blit (:blit @scratch)
                                           :on-frame (fn [pool strips started info]
                                                       (try (strips-done! pool ctx strips started info)
                                                            (catch :default e
                                                              (show-error! (str "The renderer stopped: " (ex-message e)))
                                                              (js/console.error e))))}))
                nil))))

(defn- frame! [^js canvas ^js ctx ts]
  (let [{:keys [last-ts]} @scratch
        dt (if last-ts (/ (- ts last-ts) 1000) 0)
        t0 (js/performance.now)
        pct (scale/current (:scale @app) (:auto @scratch))
        [w h] (fit-canvas! canvas (/ pct 100))
        _ (swap! scratch assoc :canvas-scale pct)
        ;; take the pointers' pending turn and clear it in one step
        [in _] (swap-vals! pointers input/consume)
        s (swap! app #(-> % (state/set-max-rays w)
                          (state/tick (merge {:dt dt :keys @held}
                                             (input/intents in (:sensitivity %))))))
        pool (pool-for! s ctx)
        ;; a frame still with the workers: this callback only moves the player
        draw? (or (nil? pool) (not (parallel/busy? pool t0)))
        pool (when (and pool (parallel/ready? pool t0)) pool)]
    (when draw?
      (let [{:keys [rays ref wrong cols fb image]} (buffers-for (state/ray-count s) w h)
            cam (state/camera s)
            ;; with fog on, nothing past the fog is visible: rays stop there
            opts {:method (:method s) :step (state/march-step s) :max-distance (state/max-distance s)}
            style (state/view-style s (:pos cam))
            tc (js/performance.now)]
        (camera/cast-view! rays (:grid s) cam (:projection s) opts)
        (let [t1 (js/performance.now)
              dda? (= :dda (:method s))
              ;; DDA against itself needs no second cast
              _ (if dda?
                  (.fill wrong 0)
                  (camera/cast-view! ref (:grid s) cam (:projection s) (assoc opts :method :dda)))
              error-px (if dda? 0 (meter/measure! rays ref wrong h))
              error-texels (if dda? 0 (meter/texel-error rays ref))
              t2 (js/performance.now)
              floor-cols (when (:textured-floor? style)
                           (if (= (.-n ^cast/RayBuffer rays) w) rays (camera/aim! cols cam (:projection s))))
              walk (when (:explain? s) (explained-walk s rays))
              marks {:wrong (when (:overlay? s) wrong) :mark (get-in walk [:ray :column])}
              sample {:cast-ms (- t1 tc) :error-px error-px :error-texels error-texels :scale pct}]
          (when walk
            (swap! app state/sync-trace (:count walk))
            (draw-topdown! @app walk))
          (if (and pool
                   (parallel/post! pool w h rays floor-cols style marks tc
                                   {:s s :rays rays :fb fb :image image
                                    :sample (assoc sample :posted (js/performance.now))}))
            (swap! scratch assoc :drawn {:posted true})
            (do (frame/draw! fb rays (assoc style :columns floor-cols) marks)
                (when-not walk (minimap/draw-minimap! fb (:grid s) rays (get-in s [:player :pos])))
                (.putImageData ctx image 0 0)
                (let [t3 (js/performance.now)]
                  (swap! scratch assoc :drawn {:latency (- t3 tc) :pixel-ms (- t3 t2)} :drew-threads 1)
                  ;; the main thread's time is the whole previous callback (known only at its end)
                  (accumulate! ts (assoc sample :ms (- t3 tc) :main-ms (:prev-ms @scratch 0) :draw-ms (- t3 t2)
                                         :threads 1))))))))
    (swap! scratch assoc :last-ts ts)
    (ui/sync! s)
    (write-url! s ts)
    (show-explain! (:explain? s))
    (show-error! (:error s))
    (let [^js hud (js/document.getElementById "hud")
          text (ui/hud-text s (:stats @scratch))]
      ;; the text changes twice a second (the stats), not every frame
      (when (not= text (.-textContent hud)) (set! (.-textContent hud) text)))
    (let [full (- (js/performance.now) t0)
          {:keys [posted latency pixel-ms]} (:drawn @scratch)]
      (swap! scratch assoc :drawn nil)
      (cond
        posted (swap! scratch assoc :posting-ms full)
        latency (do (log-frame! full latency pixel-ms) (swap! scratch assoc :prev-ms full))))))

(defn ^:export frames-drawn
  "How many frames the page has drawn since it loaded; for the benchmark."
  []
  @frame-count)

(defn- ring [^js log]
  (let [n (.-length log) c @frame-count]
    (into-array (for [k (range (max 0 (- c n)) c)] (aget log (mod k n))))))

(defn ^:export frame-times
  "The main thread's time, in ms, for each of the page's last drawn frames
  (up to 240, oldest first): drawing alone, the whole requestAnimationFrame
  callback, from reading the input to the HUD text; with workers, the
  callback that cast and posted the frame plus putting its strips and the
  minimap. For the benchmark."
  []
  (ring frame-log))

(defn ^:export frame-latencies
  "For each of the page's last drawn frames (up to 240, oldest first), the
  ms from the start of its cast to its finished image being put; for the
  benchmark."
  []
  (ring latency-log))

(defn ^:export set-blit
  "How the workers' strips reach the canvas: \"transfer\" or \"shared\"
  (raycaster.parallel; shared only where the page is cross-origin
  isolated). Restarts the pool; for the benchmark."
  [mode]
  (parallel/stop! (:pool @scratch))
  (swap! scratch assoc :pool nil :blit (keyword mode)))

(defn- loop! [canvas ctx]
  (js/requestAnimationFrame
   (fn [ts]
     (try
       (frame! canvas ctx ts)
       (loop! canvas ctx)
       (catch :default e
         (show-error! (str "The renderer stopped: " (ex-message e)))
         (js/console.error e))))))

(defn- box-on-page
  "A map view `v` (`raycaster.render.minimap/minimap-view`'s shape, in backing-store
  pixels of `canvas`) as CSS pixels of the page's viewport: `{:x :y :width
  :height :cell :scrollX :scrollY}`; map point (mx, my) is at
  (x + mx*cell - scrollX, y + my*cell - scrollY)."
  [^js canvas {:keys [x y w h scale ox oy]}]
  (let [r (.getBoundingClientRect canvas)
        k (/ (.-width r) (max 1 (.-width canvas)))]
    {:x (+ (.-left r) (* k x)) :y (+ (.-top r) (* k y)) :width (* k w) :height (* k h)
     :cell (* k scale) :scrollX (* k ox) :scrollY (* k oy)}))

(defn- minimap-view
  "The minimap's view (raycaster.render.minimap/minimap-view) on the 3D canvas now."
  [^js canvas s]
  (minimap/minimap-view (.-width canvas) (.-height canvas) (:grid s) (get-in s [:player :pos])))

(defn ^:export debug-state
  "A JS snapshot of the state, for end-to-end tests: pos, angle, fov, rays
  (cast), rays_asked, method, projection, map, error, textures (boolean),
  floor (textured or flat); inits (how many times `init` was called), frames
  (drawn since the page loaded); `mapText` (the current map as text),
  `edited`, `minimap` (its box on the page in CSS pixels and the size of a
  cell, see `box-on-page`; null in the explain mode, which hides it),
  `topdown` (the same for the explain mode's top-down view, else null),
  `explain` (on, the shown step, the step count, the marked column, the
  tool)."
  []
  (let [s @app
        ^js view (js/document.getElementById "view")
        ex (:explain s)
        l (:topdown @scratch)]
    (clj->js {:pos (get-in s [:player :pos]) :angle (get-in s [:player :angle])
              :fov (:fov s) :rays (state/ray-count s) :rays_asked (:rays s) :method (name (:method s))
              :projection (name (:projection s)) :map (:map-name s) :error (:error s)
              :textures (:textures? s) :floor (name (:floor s))
              :inits @inits :frames @frame-count
              :mapText (state/map-text s) :edited (:edited? s)
              :minimap (when (and view (not (:explain? s))) (box-on-page view (minimap-view view s)))
              :topdown (when (and (:explain? s) l)
                         (box-on-page (js/document.getElementById "topdown") l))
              :explain {:on (:explain? s) :step (state/shown-step s) :count (:count ex)
                        :column (get-in @scratch [:walk :ray :column]) :tool (name (:tool s))
                        :pinned (:pinned? ex)}
              :render (let [p (:pool @scratch)]
                        ;; the scale the canvas has now (the auto controller may
                        ;; already have chosen the next frame's)
                        {:scale (:canvas-scale @scratch (scale/current (:scale s) (:auto @scratch)))
                         :scaleSetting (scale/setting-text (:scale s))
                         :threads (:drew-threads @scratch 1)
                         :broken (some-> p deref :broken)
                         :blit (some-> p deref :blit name)
                         :canvas (when view [(.-width view) (.-height view)])})})))

(defn ^:export trace
  "The explained ray's walk as plain data (JS): origin, direction, method,
  the result, and one object per step with the numbers the page shows
  (raycaster.explain/trace-data); null outside the explain mode."
  []
  (when-let [w (:walk @scratch)]
    (when (:explain? @app)
      (explain/trace-data w))))

(defn ^:export set-pose
  "Puts the player at (x, y), map units, facing `angle` degrees; for scripts
  (the screenshot, the benchmark). Ignored when the position is not free."
  [x y angle]
  (swap! app (fn [s] (if (raycaster.player/blocked? (:grid s) x y)
                       s
                       (assoc s :player {:pos [x y] :angle angle})))))

(defn- file-name
  "A download name for the map called `map-name`: letters, digits, `.`, `_`
  and `-` kept, the rest turned to `-`, ending in .txt."
  [map-name]
  (let [base (-> (str map-name) (.replace #"\.txt$" "") (.replace #"[^A-Za-z0-9._-]+" "-"))]
    (str (if (seq base) base "map") ".txt")))

(defn- download-map!
  "Saves the current map, edits included, as a text file (exactly
  `mapText` of `debug-state`)."
  []
  (let [s @app
        blob (js/Blob. #js [(state/map-text s)] #js {:type "text/plain"})
        url (js/URL.createObjectURL blob)
        ^js a (js/document.createElement "a")]
    (set! (.-href a) url)
    (set! (.-download a) (file-name (:map-name s)))
    (.append js/document.body a)
    (.click a)
    (.remove a)
    (js/setTimeout #(js/URL.revokeObjectURL url) 10000)))

(defn- show-failing-ray!
  "Sets up the next ray of the stability families (raycaster.families)
  where the current method disagrees with the exact reference: its map and
  pose, shown at the step where its walk parts from the exact walk. The
  failures of a method are found once (the first press takes a moment)."
  []
  (let [s @app
        opts (cast/check-options {:method (:method s) :step (:step s)})
        label (str (name (:method s)) (when (= :march (:method s)) (str " " (:step s))))
        fails (or (get-in @scratch [:failures label])
                  (let [f (explain/failures (fam/families) opts)]
                    (swap! scratch assoc-in [:failures label] f)
                    f))
        i (get-in @scratch [:fail-next label] 0)]
    (if (empty? fails)
      (swap! app assoc-in [:explain :note]
             (str "No failing ray: " label " agrees with the exact reference on every ray of the stability families."))
      (let [{:keys [family index case]} (nth fails (mod i (count fails)))
            w (explain/walk (:grid case) case opts (recorder))
            k (explain/parting-step w)
            per (frequencies (map :family fails))
            counts (str/join ", " (for [f (distinct (map :family fails))] (str f " " (per f))))]
        (swap! scratch assoc-in [:fail-next label] (inc i))
        (swap! app state/show-case
               {:grid (:grid case) :origin (:origin case) :dir (:dir case)
                :label (str family " #" index) :step k
                :note (str "Failing ray " (inc (mod i (count fails))) " of " (count fails) " for " label
                           " in the stability families (" counts "): " family " #" index ", "
                           (if k (str "parts from the exact walk at step " k) "same walk, different end"))})))))

(defn- pixel-at
  "The position of pointer event `e` on `canvas` in backing-store pixels."
  [^js canvas ^js e]
  (let [r (.getBoundingClientRect canvas)
        k (/ (.-width canvas) (max 1 (.-width r)))]
    [(* k (- (.-clientX e) (.-left r))) (* k (- (.-clientY e) (.-top r)))]))

(defn- capture! [^js el ^js e]
  (when (.-setPointerCapture el)
    (try (.setPointerCapture el (.-pointerId e)) (catch :default _ nil))))

(defn- listen-editor!
  "Pointer input of the explain mode and the map editor. On the 3D view: in
  the explain mode hovering picks the explained column and a click pins it;
  otherwise a press on the minimap toggles a cell and dragging paints. On
  the top-down view: the `:ray` tool drags an origin and a direction, the
  `:walls` tool toggles and paints cells. Added before `listen-pointers!`:
  a press on the 3D view that this uses goes no further (no mouse look)."
  [^js view ^js top]
  (let [u-of (fn [^js e] (let [[x] (pixel-at view e)] (/ x (max 1 (.-width view)))))
        map-point (fn [^js e]
                    (when-let [{:keys [scale ox oy]} (:topdown @scratch)]
                      (let [[x y] (pixel-at top e)] [(/ (+ x ox) scale) (/ (+ y oy) scale)])))
        release (fn [_] (swap! scratch assoc :press nil) (swap! app state/end-paint))]
    (.addEventListener view "pointerdown"
                       (fn [^js e]
                         (let [s @app]
                           (if (:explain? s)
                             ;; a mouse click picks the column (not mouse look);
                             ;; touches still walk and turn
                             (when (= "mouse" (.-pointerType e))
                               (.stopImmediatePropagation e)
                               (swap! app state/click-column (u-of e)))
                             (let [[x y] (pixel-at view e)]
                               (when-let [[cx cy] (minimap/view-cell (minimap-view view s) x y)]
                                 (.stopImmediatePropagation e)
                                 (capture! view e)
                                 (swap! scratch assoc :press :minimap)
                                 (swap! app state/toggle-cell cx cy)))))))
    (.addEventListener view "pointermove"
                       (fn [^js e]
                         (let [s @app]
                           (cond
                             (= :minimap (:press @scratch))
                             (let [[x y] (pixel-at view e)]
                               (when-let [[cx cy] (minimap/view-cell (minimap-view view s) x y)]
                                 (swap! app state/paint-cell cx cy)))
                             (:explain? s) (swap! app state/explain-column (u-of e) false)))))
    (.addEventListener top "pointerdown"
                       (fn [^js e]
                         (when-let [[mx my :as p] (map-point e)]
                           (capture! top e)
                           (let [s @app]
                             (if (= :walls (:tool s))
                               (do (swap! scratch assoc :press :walls)
                                   (swap! app state/toggle-cell (js/Math.floor mx) (js/Math.floor my)))
                               (let [d (or (get-in @scratch [:walk :ray :dir]) [1 0])]
                                 (swap! scratch assoc :press {:origin p})
                                 (swap! app state/explain-ray p d)))))))
    (.addEventListener top "pointermove"
                       (fn [^js e]
                         (let [press (:press @scratch)]
                           (when-let [[mx my] (and press (map-point e))]
                             (if (= :walls press)
                               (swap! app state/paint-cell (js/Math.floor mx) (js/Math.floor my))
                               (let [[ox oy :as o] (:origin press)
                                     d [(- mx ox) (- my oy)]]
                                 ;; a drag shorter than a tenth of a cell keeps the direction
                                 (when (> (js/Math.hypot (first d) (second d)) 0.1)
                                   (swap! app state/explain-ray o d))))))))
    (doseq [el [view top] t ["pointerup" "pointercancel"]]
      (.addEventListener el t release))))
(defn- locked? [^js canvas] (identical? canvas (.-pointerLockElement js/document)))

(defn- listen-pointers!
  "Mouse and touch on the canvas, fed to the `pointers` model: a click asks
  for pointer lock (mouse look; Esc gives it back); while it is not granted,
  dragging with a held button turns. Touches are captured so a finger that
  leaves the view keeps steering until it lifts."
  [^js canvas]
  (let [local (fn [^js e]
                (let [^js r (.getBoundingClientRect canvas)]
                  [(- (.-clientX e) (.-left r)) (- (.-clientY e) (.-top r)) (.-width r)]))
        lift (fn [^js e] (swap! pointers input/release (.-pointerId e)))]
    (.addEventListener canvas "pointerdown"
                       (fn [^js e]
                         (let [[x y w] (local e)
                               kind (if (= "mouse" (.-pointerType e)) :mouse :touch)]
                           (when (and (= kind :mouse) (not (locked? canvas)) (.-requestPointerLock canvas))
                             ;; newer browsers return a promise that rejects when refused
                             (let [^js p (.requestPointerLock canvas)]
                               (when (and p (.-catch p)) (.catch p (fn [_] nil)))))
                           (when (.-setPointerCapture canvas)
                             (try (.setPointerCapture canvas (.-pointerId e)) (catch :default _ nil)))
                           (swap! pointers input/press (.-pointerId e) kind x y w))))
    (.addEventListener canvas "pointermove"
                       (fn [^js e]
                         (if (and (= "mouse" (.-pointerType e)) (locked? canvas))
                           ;; under the lock only movementX counts: drop the drag, so
                           ;; leaving the lock mid-drag does not jump by a stale position
                           (swap! pointers #(-> % (input/look (.-movementX e))
                                                (input/release (.-pointerId e))))
                           (let [[x y] (local e)]
                             (swap! pointers input/drag (.-pointerId e) x y)))))
    (doseq [t ["pointerup" "pointercancel" "lostpointercapture"]]
      (.addEventListener canvas t lift))
    (js/addEventListener "blur" (fn [_] (swap! pointers input/release-all)))))

(defn- mount-controls! []
  (let [^js root (js/document.getElementById "controls")
        ^js explain-root (js/document.getElementById "explain-controls")]
    (.replaceChildren root)
    (.replaceChildren explain-root)
    (ui/mount! root #(swap! app %) {:download download-map!})
    (ui/mount-group! explain-root ui/explain-controls #(swap! app %) {:failing-ray show-failing-ray!})))

(defn ^:export init
  "Starts the page: state from the URL fragment, controls, keys, pointers,
  the frame loop. Runs once: index.html calls it, and so does shadow-cljs's
  `:init-fn`; later calls do nothing."
  []
  (when (= 1 (swap! inits inc))
    (let [^js canvas (js/document.getElementById "view")
          ctx (.getContext canvas "2d")]
      (when (nil? @app) (from-url!))
      (mount-controls!)
      (listen-editor! canvas (js/document.getElementById "topdown"))
      (js/addEventListener "hashchange"
                           (fn [_] (when (not= (subs js/location.hash 1) (:fragment @scratch))
                                     (from-url!))))
      (js/addEventListener "keydown"
                           (fn [^js e]
                             (let [in-input? (= "INPUT" (some-> js/document.activeElement .-tagName))
                                   typing? (#{"INPUT" "SELECT" "TEXTAREA"}
                                            (some-> js/document.activeElement .-tagName))]
                               (when-let [a (key-actions (.-code e))]
                                 (when-not in-input? (.preventDefault e))
                                 (swap! held conj a))
                               (when-let [a (key-presses (.-code e))]
                                 (when-not in-input? (.preventDefault e))
                                 (swap! app state/press a))
                               (when-let [{:keys [update repeat? explain?]} (key-commands (.-code e))]
                                 (when (and (not typing?) (or repeat? (not (.-repeat e)))
                                            (or (not explain?) (:explain? @app)))
                                   (.preventDefault e)
                                   (swap! app update))))))
      (js/addEventListener "keyup" (fn [^js e] (when-let [a (key-actions (.-code e))] (swap! held disj a))))
      (js/addEventListener "blur" (fn [_] (reset! held #{})))
      (listen-pointers! canvas)
      (loop! canvas ctx))))

(defn ^:dev/after-load remount!
  "Called by shadow-cljs after a hot reload: rebuilds the controls from the
  new code. The state atom and the frame loop are kept, so the player stays
  where they were."
  []
  (mount-controls!))
