(ns raycaster.main
  "The page: the one state atom, the requestAnimationFrame loop, keyboard,
  mouse and touch input and the canvas. All effects live here; everything they feed is pure."
  (:require [clojure.string :as str]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.explain :as explain]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.hud :as hud]
            [raycaster.input :as input]
            [raycaster.maps :as maps]
            [raycaster.lab.loader :as lab]
            [raycaster.meter :as meter]
            [raycaster.parallel :as parallel]
            [raycaster.player]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.frame :as frame]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.view :as view]
            [raycaster.share :as share]
            [raycaster.scale :as scale]
            [raycaster.state :as state]
            [raycaster.state.editor :as editor]
            [raycaster.state.explain :as explain-state]
            [raycaster.topdown :as topdown]
            [raycaster.ui :as ui]
            [raycaster.url :as url]))

(defonce app (atom nil))

;; Effects-side state, one small atom per concern (the app state itself is
;; `app`, pure data changed by raycaster.state's updaters).
;; input: held keys, pointers on the view (raycaster.input), the map
;; editor's press on a canvas (nil, :minimap, :walls or {:origin p}), what
;; focused the last control (raycaster.input/key-goes-to)
(defonce held (atom #{}))
(defonce pointers (atom input/empty-input))
(defonce editor-press (atom nil))
(defonce focus-by (atom :keyboard))
;; frames: the ring of frame times and their count (for the benchmark), the
;; last frame's timestamp and duration, the HUD's statistics (raycaster.hud)
(defonce frame-log (js/Float64Array. 240))
(defonce latency-log (js/Float64Array. 240))
(defonce frame-count (atom 0))
(defonce frame-clock (atom {:last-ts nil :prev-ms 0}))
(defonce hud-stats (atom hud/empty-stats))
;; the 3D view's reused buffers (`buffers-for`): the method's rays, the
;; meter's reference rays and wrong-column flags, the floor's columns, the
;; framebuffer and its ImageData
(defonce frame-buffers (atom {:rays nil :ref nil :wrong nil :cols nil :fb nil :image nil}))
;; the explain view: the step recorder, the explained walk and its key, the
;; top-down framebuffer, ImageData and layout, the step text's key
(defonce explain-view (atom {:rec nil :walk nil :walk-key nil :tfb nil :timage nil :topdown nil :text-key nil}))
;; the URL writer (`write-url!`): the fragment written, when, whether a map
;; link is still being restored, a link message, the map's encoding
(defonce url-writer (atom {:fragment nil :url-ts nil :restoring? false :link-msg nil :map-enc nil}))
;; the failing-ray search: the stability families once built, the failures
;; found per method label, the next one to show, the label being searched
(defonce failing-search (atom {:families nil :failures {} :fail-next {} :searching nil}))

(defonce work-log
  ;; the last duration, ms, of each named piece of main-thread work (see
  ;; `timed!`), for the end-to-end checks of frame gaps
  (atom {}))

(defn- timed!
  "Calls `f` and returns what it returns; its duration in ms goes into
  `work-log` under `k` (the largest since the page loaded)."
  [k f]
  (let [t0 (js/performance.now)
        v (f)]
    (swap! work-log update k #(max (or % 0) (- (js/performance.now) t0)))
    v))
;; the drawing workers (raycaster.parallel) and the render scale (raycaster.scale):
;; the pool, how strips reach the canvas, the auto scale's controller, the scale
;; the canvas has now, what the last callback drew, the posting callback's time,
;; how many threads drew the last frame
(defonce render-pool (atom {:pool nil :blit :transfer :auto (scale/controller) :canvas-scale nil
                            :drawn nil :posting-ms 0 :drew-threads 1}))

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
   {"KeyX" {:update explain-state/toggle-explain}
   "Comma" {:update #(explain-state/explain-step % :prev) :repeat? true :explain? true}
   "Period" {:update #(explain-state/explain-step % :next) :repeat? true :explain? true}
   "Home" {:update #(explain-state/explain-step % :first) :explain? true}
   "End" {:update #(explain-state/explain-step % :last) :explain? true}
   "KeyP" {:update explain-state/toggle-play :explain? true}}))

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
  (let [{:keys [^cast/RayBuffer rays ^cast/RayBuffer cols ^pixels/Framebuffer fb] :as s} @frame-buffers
        fresh-rays? (not (and rays (= n (.-n rays))))
        fresh-cols? (not (and cols (= w (.-n cols))))
        fresh-fb? (not (and fb (= w (.-width fb)) (= h (.-height fb))))
        s' (cond-> s
             fresh-rays? (assoc :rays (cast/ray-buffer n) :ref (cast/ray-buffer n)
                                :wrong (js/Uint8Array. n))
             fresh-cols? (assoc :cols (cast/ray-buffer w))
             fresh-fb? (as-> s (let [fb (pixels/framebuffer w h)]
                                 (assoc s :fb fb :image (js/ImageData. (.-bytes fb) w h)))))]
    (when (or fresh-rays? fresh-cols? fresh-fb?) (reset! frame-buffers s'))
    s'))

;; calls of `init`, and how many of them started the page (the guard keeps it at 1)
(defonce ^:private inits (atom 0))
(defonce ^:private starts (atom 0))

(defn- stability-families
  "The stability families (raycaster.families/families), made once (all at
  once: for an old link naming a case; the failing-ray search builds them
  across frames, `build-families!`)."
  []
  (or (:families @failing-search)
      (let [f (fam/families)] (swap! failing-search assoc :families f) f)))

(defn- build-families!
  "Calls `(done families)` with the stability families: at once when they
  are made, else built a family (or a piece of one) per task
  (raycaster.families/family-steps),
  the browser drawing frames between them, the explain mode's note saying
  how far it is."
  [done]
  (if-let [f (:families @failing-search)]
    (done f)
    (let [steps (fam/family-steps 400)
          n (count steps)]
      (letfn [(run [k acc]
                (if (< k n)
                  (let [acc (fam/add-piece acc (timed! :family #((nth steps k))))]
                    (swap! app assoc-in [:explain :note]
                           (str "Working: building the stability families (" (inc k) " of " n ")"))
                    (js/setTimeout #(run (inc k) acc) 0))
                  (do (swap! failing-search assoc :families acc)
                      (done acc))))]
        (swap! app assoc-in [:explain :note] (str "Working: building the stability families (0 of " n ")"))
        (js/setTimeout #(run 0 []) 0)))))

(defn- family-map-text
  "The map text of a stability family's case called `label` (\"edge-origin
  #8\", as the failing-ray search names them), or nil: links written before
  maps travelled in the fragment name the case, not the map."
  [label]
  ;; bounded quantifiers: on a long label an unbounded `\S+` backtracks once per
  ;; character, and Firefox's regexp engine gives up ("too much recursion")
  (when-let [[_ family i] (re-matches #"([A-Za-z0-9-]{1,40}) #(\d{1,9})" (str label))]
    (when-let [f (some #(when (= family (:name %)) %) (stability-families))]
      (when-let [c (get (:cases f) (js/parseInt i 10))]
        (grid/to-text (:grid c))))))

(defn- link-key
  "What a link message is about: the view as the fragment spells it and the
  map; once it changes, the message is stale."
  [s]
  [(url/fragment s) (:grid s)])

(defn- apply-url!
  "Sets the state to the view fragment `hash` names, over the defaults
  (`opts` as for raycaster.url/restore); a bad part of it keeps its default
  and is named in the error line until the view changes."
  [hash opts]
  (let [{s :state :keys [problems]} (url/restore (state/initial-state) hash url/fields
                                                 (assoc opts :resolve-map family-map-text))
        msg (url/message problems)]
    (reset! app (cond-> s msg (assoc :error msg)))
    (swap! url-writer assoc :fragment (subs hash 1) :restoring? false
           :link-msg (when msg {:msg msg :key (link-key s)}))))

(defn- from-url!
  "Sets the state to the view URL fragment `hash` (with its #) names. A map
  carried in the fragment (raycaster.share) decodes asynchronously: until
  it is there the page draws the defaults and writes no link (it would
  overwrite this one)."
  [hash]
  (let [data (url/map-data hash)]
    (cond
      (nil? data) (apply-url! hash {})
      (not (share/supported?))
      (apply-url! hash {:map-problem "this browser cannot decompress a map (no CompressionStream)"})
      :else
      (do (when (nil? @app) (reset! app (state/initial-state)))
          (swap! url-writer assoc :restoring? true)
          (-> (share/decode data)
              (.then (fn [text] (apply-url! hash {:map-text text}))
                     (fn [e] (apply-url! hash {:map-problem (ex-message e)}))))))))

(defn- needs-map-data?
  "True when the map of `s` is not a built-in one as it stands (uploaded,
  edited, a stability family's): a link must carry it."
  [s]
  (or (:edited? s) (nil? (maps/text (:map-name s)))))

(def ^:private piece-bytes
  "Bytes of map text a task writes or compresses while a big map is
  downloaded or put in a link: 16 rows of a 4096-wide map, a small part
  of a frame (`work-log`'s `:map-rows` keeps the longest piece)."
  65536)

(defn- piece-rows
  "Rows of grid `g` to a piece of `piece-bytes` (at least one)."
  [g]
  (max 1 (js/Math.floor (/ piece-bytes (inc (:width g))))))

(defn- map-bytes!
  "Calls `(done bytes)` with the map text of grid `g` as bytes
  (raycaster.grid/write-rows!), written `piece-rows` rows a task so a
  4096-row map never holds a frame up; `(progress share)` after each
  piece, 0 to 1."
  [g progress done]
  (let [out (grid/text-bytes g)
        h (:height g)
        n (piece-rows g)]
    (letfn [(run [y]
              (if (< y h)
                (do (timed! :map-rows #(grid/write-rows! out g y (+ y n)))
                    (progress (/ y h))
                    (js/setTimeout #(run (+ y n)) 0))
                (done out)))]
      (run 0))))

(defn- encode-map!
  "Starts encoding the map of `s` for a link (raycaster.share, off the
  frame); when done, `:map-enc` of `url-writer` holds it for that grid, or
  `:too-big` and the page says so. An edited map goes to the compressor
  `piece-rows` rows a task as they are written (raycaster.grid/rows-bytes):
  no whole copy of its text, and nothing past the link's limit."
  [s]
  (let [g (:grid s)
        h (:height g)
        n (piece-rows g)]
    (swap! url-writer assoc :map-enc {:grid g :data :pending})
    (-> (if (or (:edited? s) (nil? (:map-text s)))
          (share/encode-pieces (fn [y] (when (< y h) [(timed! :map-rows #(grid/rows-bytes g y (+ y n))) (+ y n)]))
                               share/max-link-chars)
          (share/encode (:map-text s) share/max-link-chars))
        (.then (fn [data]
                 (let [too-big? (or (nil? data) (> (count data) share/max-link-chars))]
                   (swap! url-writer assoc :map-enc {:grid g :data (if too-big? :too-big data)})
                   (when (and too-big? (identical? g (:grid @app)))
                     (swap! app assoc :error
                            (str "This map is too big for a link (more than " share/max-link-chars
                                 " characters compressed, all a link carries): the link keeps the settings, not"
                                 " the map. Use Download map to share it."))))))
        (.catch (fn [e]
                  (swap! url-writer assoc :map-enc {:grid g :data :too-big})
                  (js/console.error e))))))

(defn- map-data-for
  "The map data the link of `s` carries: nil for a built-in map, the
  encoded text, `:too-big`, or `:pending` while it is being encoded (the
  link is then written on a later frame)."
  [s]
  (let [{:keys [grid data]} (:map-enc @url-writer)]
    (cond
      (not (needs-map-data? s)) nil
      (not (share/supported?)) :too-big
      (identical? grid (:grid s)) data
      (= :pending data) :pending
      :else (do (encode-map! s) :pending))))

(defn- write-url!
  "Keeps the URL fragment showing the view of `s` (at most every 250 ms of
  frame time `ts`, only when it changed, replacing the history entry), so a
  reload comes back to it and the address bar shares it; a map that is not
  built in goes with it (compressed, see `map-data-for`). A link message
  clears once the view it was about has changed."
  [s ts]
  (let [{:keys [fragment url-ts restoring? link-msg]} @url-writer]
    (when (and (not restoring?) (>= (- ts (or url-ts 0)) 250))
      (swap! url-writer assoc :url-ts ts)
      (when link-msg
        (when (or (not= (:msg link-msg) (:error s)) (not= (:key link-msg) (link-key s)))
          (when (= (:msg link-msg) (:error s)) (swap! app state/clear-error))
          (swap! url-writer dissoc :link-msg)))
      (let [data (map-data-for s)]
        (when-not (= :pending data)
          (let [f (url/fragment s url/fields {:map-data data})]
            (when (not= f fragment)
              (swap! url-writer assoc :fragment f)
              (js/history.replaceState nil "" (str "#" f)))))))))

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
  (or (:rec @explain-view)
      (let [r (cast/step-buffer 32768)] (swap! explain-view assoc :rec r) r)))

(defn- explained-walk
  "The walk of the explained ray of state `s` for this frame's `rays`,
  recast only when the map, the ray, the method or the step changed."
  [s rays]
  (let [ray (explain/ray-of s rays)
        k [(:grid s) (:origin ray) (:dir ray) (:column ray) (:method s) (:step s)]]
    (if (= k (:walk-key @explain-view))
      (:walk @explain-view)
      (let [w (explain/walk (:grid s) ray s (recorder))]
        (swap! explain-view assoc :walk w :walk-key k)
        w))))

(defn- draw-topdown!
  "Draws the top-down view of state `s` and walk `w` (raycaster.explain)
  at the shown step into its canvas, and keeps its layout for the pointer
  handlers; the step's words go into #step-text."
  [s w]
  (let [^js canvas (js/document.getElementById "topdown")
        [tw th] (fit-canvas! canvas)
        {:keys [^pixels/Framebuffer tfb timage]} @explain-view
        [tfb timage] (if (and tfb (= tw (.-width tfb)) (= th (.-height tfb)))
                       [tfb timage]
                       (let [fb (pixels/framebuffer tw th)] [fb (js/ImageData. (.-bytes fb) tw th)]))
        k (explain-state/shown-step s)
        note (get-in s [:explain :note])
        l (topdown/layout tw th (:grid s) (explain/focus s w k) (:zoom s))]
    (topdown/draw! tfb l (:grid s) (explain/scene s w k))
    (.putImageData (.getContext canvas "2d") timage 0 0)
    (swap! explain-view assoc :tfb tfb :timage timage :topdown l)
    (when (not= [w k note] (:text-key @explain-view))
      (swap! explain-view assoc :text-key [w k note])
      (set! (.-textContent (js/document.getElementById "step-text")) (explain/step-text w k note)))))

(def ^:private finger-css-px
  "The least size, CSS pixels, of a minimap cell in the Edit walls mode:
  about a fingertip."
  28)

(defn- minimap-cell
  "The least size of a minimap cell, backing-store pixels, for state `s`:
  `finger-css-px` on the screen in the Edit walls mode (the backing store
  has devicePixelRatio times the render scale pixels a CSS pixel), else 1
  (the map fits its box)."
  [s]
  (if (:edit-walls? s)
    (js/Math.ceil (* finger-css-px (or js/window.devicePixelRatio 1)
                     (/ (or (:canvas-scale @render-pool) 100) 100)))
    1))

(defn- show-editing!
  "Marks the stage while the Edit walls mode is on (the HUD then keeps to
  the right half, clear of the zoomed minimap)."
  [on?]
  (let [^js stage (js/document.querySelector ".stage")]
    (when (not= on? (.contains (.-classList stage) "editing"))
      (.toggle (.-classList stage) "editing" on?))))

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
  (swap! render-pool update :auto scale/update-auto pixel-ms))

(defn- put-minimap!
  "Draws the minimap into the page's own framebuffer `fb` and puts only the
  pixels it drew (the workers drew the rest of the canvas)."
  [^js ctx s rays ^pixels/Framebuffer fb image]
  (minimap/draw-minimap! fb (:grid s) rays (get-in s [:player :pos]) 128 (minimap-cell s))
  (doseq [[x y w h] (minimap/drawn-rects (.-width fb) (.-height fb) (:grid s) (get-in s [:player :pos])
                                         (minimap-cell s))]
    (.putImageData ctx image 0 0 x y w h)))

(defn- strips-done!
  "A frame's strips are back from the workers (raycaster.parallel): puts
  them and the minimap, records the frame."
  [pool ctx strips started {:keys [s rays fb image sample]}]
  ;; the callback that posted the frame has returned: its time is known
  (let [t0 (js/performance.now)
        main-ms (:posting-ms @render-pool 0)]
    (parallel/put! pool ctx strips)
    (when-not (:explain? s) (put-minimap! ctx s rays fb image))
    (let [t1 (js/performance.now)
          main (+ main-ms (- t1 t0))]
      (swap! render-pool assoc :drew-threads (:n @pool))
      (log-frame! main (- t1 started) (+ (parallel/draw-ms strips) (- t1 t0)))
      (swap! hud-stats hud/add-frame t1 (-> sample (dissoc :posted)
                          (assoc :ms (- t1 started) :main-ms main :draw-ms (- t1 (:posted sample))
                                 :threads (:n @pool)))))))

(defn- pool-for!
  "The worker pool that draws state `s`'s frames on `ctx`, started, kept or
  stopped to follow the threads setting; nil when the page draws alone
  (one thread, no Worker, or a pool that failed: it is kept, so that it is
  not retried every frame)."
  [s ctx]
  (let [n (if (parallel/available?) (parallel/threads-for (:threads s) js/navigator.hardwareConcurrency) 1)
        p (:pool @render-pool)]
    (cond
      (== n 1) (do (when p (parallel/stop! p) (swap! render-pool assoc :pool nil)) nil)
      (and p (== n (:n @p))) (when-not (:broken @p) p)
      ;; a new pool draws once its workers are up; until then the page does
      :else (do (parallel/stop! p)
                (swap! render-pool assoc :pool
                       (parallel/start! n {:blit (:blit @render-pool)
                                           :on-frame (fn [pool strips started info]
                                                       (try (strips-done! pool ctx strips started info)
                                                            (catch :default e
                                                              (show-error! (str "The renderer stopped: " (ex-message e)))
                                                              (js/console.error e))))}))
                nil))))

(defn- frame! [^js canvas ^js ctx ts]
  (let [{:keys [last-ts]} @frame-clock
        dt (if last-ts (/ (- ts last-ts) 1000) 0)
        t0 (js/performance.now)
        pct (scale/current (:scale @app) (:auto @render-pool))
        [w h] (fit-canvas! canvas (/ pct 100))
        _ (swap! render-pool assoc :canvas-scale pct)
        ;; take the pointers' pending turn and clear it in one step
        [in _] (swap-vals! pointers input/consume)
        s (swap! app #(-> % (state/set-max-rays w)
                          (state/tick (merge {:dt dt :keys @held}
                                             (input/intents in (:sensitivity %))))))
        pool (pool-for! s ctx)
        ;; a frame still with the workers: this callback only moves the player
        ;; (nor while the Lab times a method: raycaster.lab.loader/holding?)
        draw? (and (or (nil? pool) (not (parallel/busy? pool t0))) (not (lab/holding?)))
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
              dda? (= registry/meter-reference (:method s))
              ;; the meter's reference against itself needs no second cast
              _ (if dda?
                  (.fill wrong 0)
                  (camera/cast-view! ref (:grid s) cam (:projection s) (assoc opts :method registry/meter-reference)))
              error-px (if dda? 0 (meter/measure! rays ref wrong h))
              error-texels (if dda? 0 (meter/texel-error rays ref))
              t2 (js/performance.now)
              floor-cols (when (:textured-floor? style)
                           (if (= (.-n ^cast/RayBuffer rays) w) rays (camera/aim! cols cam (:projection s))))
              walk (when (:explain? s) (explained-walk s rays))
              marks {:wrong (when (:overlay? s) wrong) :mark (get-in walk [:ray :column])}
              sample {:cast-ms (- t1 tc) :error-px error-px :error-texels error-texels :scale pct}]
          (when walk
            (swap! app explain-state/sync-trace (:count walk))
            (draw-topdown! @app walk))
          (if (and pool
                   (parallel/post! pool w h rays floor-cols style marks tc
                                   {:s s :rays rays :fb fb :image image
                                    :sample (assoc sample :posted (js/performance.now))}))
            (swap! render-pool assoc :drawn {:posted true})
            (do (frame/draw! fb rays (assoc style :columns floor-cols) marks)
                (when-not walk (minimap/draw-minimap! fb (:grid s) rays (get-in s [:player :pos]) 128 (minimap-cell s)))
                (.putImageData ctx image 0 0)
                (let [t3 (js/performance.now)]
                  (swap! render-pool assoc :drawn {:latency (- t3 tc) :pixel-ms (- t3 t2)} :drew-threads 1)
                  ;; the main thread's time is the whole previous callback (known only at its end)
                  (swap! hud-stats hud/add-frame ts
                         (assoc sample :ms (- t3 tc) :main-ms (:prev-ms @frame-clock 0) :draw-ms (- t3 t2)
                                :threads 1))))))))
    (swap! frame-clock assoc :last-ts ts)
    (ui/sync! s)
    (write-url! s ts)
    (show-explain! (:explain? s))
    (show-editing! (:edit-walls? s))
    (show-error! (:error s))
    (let [^js hud (js/document.getElementById "hud")
          text (ui/hud-text s (:shown @hud-stats))]
      ;; the text changes twice a second (the stats), not every frame
      (when (not= text (.-textContent hud)) (set! (.-textContent hud) text)))
    (let [full (- (js/performance.now) t0)
          {:keys [posted latency pixel-ms]} (:drawn @render-pool)]
      (swap! render-pool assoc :drawn nil)
      (cond
        posted (swap! render-pool assoc :posting-ms full)
        latency (do (log-frame! full latency pixel-ms) (swap! frame-clock assoc :prev-ms full))))))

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
  (parallel/stop! (:pool @render-pool))
  (swap! render-pool assoc :pool nil :blit (keyword mode)))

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
  (minimap/minimap-view (.-width canvas) (.-height canvas) (:grid s) (get-in s [:player :pos]) (minimap-cell s)))

(defn ^:export debug-state
  "A JS snapshot of the state, for end-to-end tests: pos, angle, fov, rays
  (cast), rays_asked, method, projection, map, error, textures (boolean),
  floor (textured or flat); inits (how many times `init` was called: 1 by
  index.html, 2 when shadow-cljs's `:init-fn` called it first), starts (how
  many of those calls started the page: 1), frames
  (drawn since the page loaded); `mapText` (the current map as text: a
  getter, made only when read, since a big map takes a while), `edited`,
  `work` (raycaster.main/work-log: the longest of each named piece of work, ms), `minimap` (its box on the page in CSS pixels and the size of a
  cell, see `box-on-page`; null in the explain mode, which hides it),
  `topdown` (the same for the explain mode's top-down view, else null),
  `explain` (on, the shown step, the step count, the marked column, the
  tool)."
  []
  (let [s @app
        ^js view (js/document.getElementById "view")
        ex (:explain s)
        l (:topdown @explain-view)]
    (doto (clj->js {:pos (get-in s [:player :pos]) :angle (get-in s [:player :angle])
              :fov (:fov s) :rays (state/ray-count s) :rays_asked (:rays s) :method (name (:method s))
              :projection (name (:projection s)) :map (:map-name s) :error (:error s)
              :textures (:textures? s) :floor (name (:floor s))
              :inits @inits :starts @starts :frames @frame-count
              :edited (:edited? s) :work @work-log
              :minimap (when (and view (not (:explain? s))) (box-on-page view (minimap-view view s)))
              :topdown (when (and (:explain? s) l)
                         (box-on-page (js/document.getElementById "topdown") l))
              :explain {:on (:explain? s) :step (explain-state/shown-step s) :count (:count ex)
                        :column (get-in @explain-view [:walk :ray :column]) :tool (name (:tool s))
                        :pinned (:pinned? ex)}
              :render (let [p (:pool @render-pool)]
                        ;; the scale the canvas has now (the auto controller may
                        ;; already have chosen the next frame's)
                        {:scale (:canvas-scale @render-pool (scale/current (:scale s) (:auto @render-pool)))
                         :scaleSetting (scale/setting-text (:scale s))
                         :threads (:drew-threads @render-pool 1)
                         :broken (some-> p deref :broken)
                         :blit (some-> p deref :blit name)
                         :canvas (when view [(.-width view) (.-height view)])})})
      (js/Object.defineProperty "mapText" #js {:get #(editor/map-text s) :enumerable true}))))

(defn ^:export trace
  "The explained ray's walk as plain data (JS): origin, direction, method,
  the result, and one object per step with the numbers the page shows
  (raycaster.explain/trace-data); null outside the explain mode."
  []
  (when-let [w (:walk @explain-view)]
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
  (swap! app (fn [s] (if (raycaster.player/blocked? (:grid s) x y)
                       s
                       (assoc s :player {:pos [x y] :angle angle})))))

(defn- file-name
  "A download name for the map called `map-name`: letters, digits, `.`, `_`
  and `-` kept, the rest turned to `-`, ending in .txt."
  [map-name]
  (let [base (-> (str map-name) (.replace #"\.txt$" "") (.replace #"[^A-Za-z0-9._-]+" "-"))]
    (str (if (seq base) base "map") ".txt")))

(defn- show-status!
  "Shows `text` in the working line under the view, or hides it (nil).
  The element is written only when that changes (a slice of a big job
  calls this often; each write would lay the page out again)."
  [text]
  (let [^js e (js/document.getElementById "status")
        t (or text "")]
    (when (not= t (.-textContent e)) (set! (.-textContent e) t))
    (when (not= (nil? text) (.-hidden e)) (set! (.-hidden e) (nil? text)))))

(defn- save-file!
  "Hands `data` (a string or bytes) to the browser as a download called `file`."
  [data file]
  (let [blob (js/Blob. #js [data] #js {:type "text/plain"})
        url (js/URL.createObjectURL blob)
        ^js a (js/document.createElement "a")]
    (set! (.-href a) url)
    (set! (.-download a) file)
    (.append js/document.body a)
    (.click a)
    (.remove a)
    (js/setTimeout #(js/URL.revokeObjectURL url) 10000)))

(defn- download-map!
  "Saves the current map, edits included, as a text file: the text it was
  loaded from while unedited (no work on a big map; it loads as the same
  map), else `mapText` of `debug-state`, written as bytes across tasks
  (`map-bytes!`), with the working line meanwhile."
  []
  (let [s @app
        file (file-name (:map-name s))
        g (:grid s)]
    (if-not (or (:edited? s) (nil? (:map-text s)))
      (save-file! (:map-text s) file)
      (map-bytes! g
                  (fn [p] (when (> (:height g) (piece-rows g))
                            (show-status! (str "Working: writing " (url/quoted file) " (" (js/Math.round (* 100 p)) "%)"))))
                  (fn [out] (show-status! nil) (save-file! out file))))))

(def ^:private search-slice
  "Cases of a family judged in one piece of the failing-ray search (20
  took up to 37 ms on the far family's map, a frame and more)."
  5)

(defn- search-failures!
  "Finds the rays of `families` (the stability families) where `opts` disagree with the
  exact reference (raycaster.explain/failures, the same judgement) in
  slices across frames: pieces of `search-slice` cases, as many as fit in
  8 ms, then the browser draws a frame. The explain mode's note says how
  far it is. Calls `(done failures)` at the end."
  [families opts done]
  (let [jobs (vec (for [{:keys [cases] :as f} families
                        a (range 0 (count cases) search-slice)]
                    [f a (min (count cases) (+ a search-slice))]))
        n (count jobs)
        piece (fn [[f a b]]
                (mapv #(update % :index + a)
                      (explain/failures [(assoc f :cases (subvec (:cases f) a b))] opts)))]
    (letfn [(run [k acc]
              (if (< k n)
                (let [t0 (js/performance.now)
                      [k acc] (loop [k k acc acc]
                                (if (and (< k n) (< (- (js/performance.now) t0) 8))
                                  (recur (inc k) (into acc (timed! :search-piece #(piece (nth jobs k)))))
                                  [k acc]))]
                  (swap! app assoc-in [:explain :note]
                         (str "Working: searching the stability families for a failing ray ("
                              (js/Math.round (/ (* 100 k) n)) "%)"))
                  (js/setTimeout #(run k acc) 0))
                (done acc)))]
      (run 0 []))))

(defn- show-failure!
  "Sets up failing ray number `i` (mod their count) of `fails`, the
  failures of the method `label` names with options `opts`."
  [label opts fails]
  (if (empty? fails)
    (swap! app assoc-in [:explain :note]
           (str "No failing ray: " label " agrees with the exact reference on every ray of the stability families."))
    (let [i (get-in @failing-search [:fail-next label] 0)
          {:keys [family index case]} (nth fails (mod i (count fails)))
          w (explain/walk (:grid case) case opts (recorder))
          k (explain/parting-step w)
          per (frequencies (map :family fails))
          counts (str/join ", " (for [f (distinct (map :family fails))] (str f " " (per f))))]
      (swap! failing-search assoc-in [:fail-next label] (inc i))
      (swap! app explain-state/show-case
             {:grid (:grid case) :origin (:origin case) :dir (:dir case)
              :label (str family " #" index) :step k
              :note (str "Failing ray " (inc (mod i (count fails))) " of " (count fails) " for " label
                         " in the stability families (" counts "): " family " #" index ", "
                         (if k (str "parts from the exact walk at step " k) "same walk, different end"))}))))

(defn- show-failing-ray!
  "Sets up the next ray of the stability families (raycaster.families)
  where the current method disagrees with the exact reference: its map and
  pose, shown at the step where its walk parts from the exact walk. The
  failures of a method are found once, in slices across frames
  (`search-failures!`); a press while searching does nothing."
  []
  (let [s @app
        opts (cast/check-options {:method (:method s) :step (:step s)})
        label (str (name (:method s)) (when (registry/param? (:method s) :step) (str " " (:step s))))]
    (if-let [fails (get-in @failing-search [:failures label])]
      (show-failure! label opts fails)
      (when-not (:searching @failing-search)
        (swap! failing-search assoc :searching label)
        (build-families!
         (fn [families]
           (search-failures! families opts
                             (fn [fails]
                               (swap! failing-search #(-> % (assoc-in [:failures label] fails) (dissoc :searching)))
                               (show-failure! label opts fails)))))))))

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
                    (when-let [{:keys [scale ox oy]} (:topdown @explain-view)]
                      (let [[x y] (pixel-at top e)] [(/ (+ x ox) scale) (/ (+ y oy) scale)])))
        release (fn [_] (reset! editor-press nil) (swap! app editor/end-paint))]
    (.addEventListener view "pointerdown"
                       (fn [^js e]
                         (let [s @app]
                           (if (:explain? s)
                             ;; a mouse click picks the column (not mouse look);
                             ;; touches still walk and turn
                             (when (= "mouse" (.-pointerType e))
                               (.stopImmediatePropagation e)
                               (swap! app explain-state/click-column (u-of e)))
                             (let [[x y] (pixel-at view e)]
                               ;; a touch edits only in the explicit editor mode
                               ;; (Edit walls): else it walks like the rest of its half
                               (when-let [[cx cy] (and (or (not= "touch" (.-pointerType e)) (:edit-walls? s))
                                                       (minimap/view-cell (minimap-view view s) x y))]
                                 (.stopImmediatePropagation e)
                                 (capture! view e)
                                 (reset! editor-press :minimap)
                                 (swap! app editor/toggle-cell cx cy)))))))
    (.addEventListener view "pointermove"
                       (fn [^js e]
                         (let [s @app]
                           (cond
                             (= :minimap @editor-press)
                             (let [[x y] (pixel-at view e)]
                               ;; a touch edits only in the explicit editor mode
                               ;; (Edit walls): else it walks like the rest of its half
                               (when-let [[cx cy] (and (or (not= "touch" (.-pointerType e)) (:edit-walls? s))
                                                       (minimap/view-cell (minimap-view view s) x y))]
                                 (swap! app editor/paint-cell cx cy)))
                             (:explain? s) (swap! app explain-state/explain-column (u-of e) false)))))
    (.addEventListener top "pointerdown"
                       (fn [^js e]
                         (when-let [[mx my :as p] (map-point e)]
                           (capture! top e)
                           (let [s @app]
                             (if (= :walls (:tool s))
                               (do (reset! editor-press :walls)
                                   (swap! app editor/toggle-cell (js/Math.floor mx) (js/Math.floor my)))
                               (let [d (or (get-in @explain-view [:walk :ray :dir]) [1 0])]
                                 (reset! editor-press {:origin p})
                                 (swap! app explain-state/explain-ray p d)))))))
    (.addEventListener top "pointermove"
                       (fn [^js e]
                         (let [press @editor-press]
                           (when-let [[mx my] (and press (map-point e))]
                             (if (= :walls press)
                               (swap! app editor/paint-cell (js/Math.floor mx) (js/Math.floor my))
                               (let [[ox oy :as o] (:origin press)
                                     d [(- mx ox) (- my oy)]]
                                 ;; a drag shorter than a tenth of a cell keeps the direction
                                 (when (> (js/Math.hypot (first d) (second d)) 0.1)
                                   (swap! app explain-state/explain-ray o d))))))))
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

(defonce ^:private last-input (atom :keyboard))

(defn- focus-kind
  "What has the keyboard focus, for raycaster.input/key-goes-to: nil (the
  page or the view), `:text` (a field one types into), `:pointer` (a control
  focused by a click or touch), `:keyboard` (reached with Tab)."
  []
  (let [^js el js/document.activeElement
        tag (some-> el .-tagName)]
    (cond
      (not (#{"INPUT" "SELECT" "TEXTAREA" "BUTTON"} tag)) nil
      (or (= tag "TEXTAREA")
          (and (= tag "INPUT") (#{"text" "search" "number" "email" "url" "password" "tel"} (.-type el))))
      :text
      :else @focus-by)))

(defn- give-keys-back!
  "Moves the focus from a control to the view (Esc): the game keys act again."
  []
  (when-let [^js el js/document.activeElement]
    (when (not= el js/document.body) (.blur el)))
  (.focus (js/document.getElementById "view") #js {:preventScroll true}))

(defn- toggle-fullscreen!
  "Puts the view (the stage: canvas, HUD, minimap) full screen, or leaves."
  []
  (if js/document.fullscreenElement
    (.catch (js/document.exitFullscreen) (fn [_] nil))
    (let [^js stage (js/document.querySelector ".stage")]
      (when (.-requestFullscreen stage)
        (.catch (.requestFullscreen stage) (fn [e] (swap! app assoc :error (str "Fullscreen refused: " (ex-message e)))))))))

(defn- listen-keys!
  "The keyboard. A key goes to the page or to the focused control as
  raycaster.input/key-goes-to decides: after a click on a control the game
  keys act at once (and arrows do not move it); a control reached with Tab
  keeps its own keys; Esc gives the keys back to the view."
  []
  (js/addEventListener "pointerdown" (fn [_] (reset! last-input :pointer)) true)
  (js/addEventListener "focusin"
                       (fn [_] (reset! focus-by @last-input)) true)
  (js/addEventListener "keydown"
                       (fn [^js e]
                         (let [code (.-code e)
                               focus (focus-kind)]
                           (when-not (#{"ShiftLeft" "ShiftRight" "ControlLeft" "ControlRight" "AltLeft" "AltRight"
                                        "MetaLeft" "MetaRight"} code)
                             (reset! last-input :keyboard))
                           (when (= :page (input/key-goes-to code focus))
                             (when (and (= code "Escape") focus) (give-keys-back!))
                             (when-not (or (.-ctrlKey e) (.-metaKey e) (.-altKey e))
                               (when-let [a (key-actions code)]
                                 (.preventDefault e)
                                 (swap! held conj a))
                               (when-let [a (key-presses code)]
                                 (.preventDefault e)
                                 (swap! app state/press a))
                               (when (and (= code "KeyF") (not (.-repeat e)))
                                 (.preventDefault e)
                                 (toggle-fullscreen!))
                               ;; B opens and closes the Lab (raycaster.lab.loader)
                               (when (and (= code "KeyB") (not (.-repeat e)))
                                 (.preventDefault e)
                                 (lab/toggle!))
                               (when-let [{:keys [update repeat? explain?]} (key-commands code)]
                                 (when (and (or repeat? (not (.-repeat e)))
                                            (or (not explain?) (:explain? @app)))
                                   (.preventDefault e)
                                   (swap! app update))))))))
  (js/addEventListener "keyup" (fn [^js e] (when-let [a (key-actions (.-code e))] (swap! held disj a))))
  (js/addEventListener "visibilitychange"
                       (fn [_]
                         ;; the frames of a hidden tab are not the page's speed: start counting again
                         (when (= "visible" js/document.visibilityState)
                           (swap! hud-stats hud/restart (js/performance.now))
                           (swap! frame-clock assoc :last-ts nil)))))

(defn- load-file!
  "Loads map text `text` of the file called `name`: parsed in slices across
  frames (16 rows at a time, as many as fit in 8 ms, then the browser draws
  a frame), with a working line where it takes longer than a slice, then
  loaded as raycaster.state/load-grid; a parse error goes to the error line
  and the current map stays."
  [name text]
  (let [fail (fn [e] (show-status! nil) (swap! app assoc :error (ex-message e)))]
    (try
      (letfn [(run [job]
                (try
                  (let [t0 (js/performance.now)
                        job (loop [job job]
                              (if (and (not (grid/parse-done? job)) (< (- (js/performance.now) t0) 8))
                                (recur (grid/parse-rows job 16))
                                job))]
                    (if (grid/parse-done? job)
                      (let [g (grid/parse-result job)]
                        (show-status! nil)
                        (timed! :load-grid #(swap! app state/load-grid name text g)))
                      (do (show-status! (str "Working: reading " (url/quoted name) " ("
                                             (js/Math.round (* 100 (grid/parse-progress job))) "%)"))
                          (js/setTimeout #(run job) 0))))
                  (catch :default e (fail e))))]
        (run (timed! :parse-start #(grid/parser text name))))
      (catch :default e (fail e)))))

(defn- mount-controls! []
  (let [^js root (js/document.getElementById "controls")
        ^js explain-root (js/document.getElementById "explain-controls")]
    (.replaceChildren root)
    (.replaceChildren explain-root)
    (ui/mount! root #(swap! app %) {:download download-map! :fullscreen toggle-fullscreen! :load-file load-file!})
    (ui/mount-group! explain-root ui/explain-controls #(swap! app %) {:failing-ray show-failing-ray!})))

(defn ^:export init
  "Starts the page: state from the URL fragment, controls, keys, pointers,
  the frame loop. Runs once: index.html calls it, and so does shadow-cljs's
  `:init-fn`; later calls do nothing."
  []
  (when (= 1 (swap! inits inc))
    (swap! starts inc)
    (let [^js canvas (js/document.getElementById "view")
          ctx (.getContext canvas "2d")]
      (when (nil? @app) (from-url! (str js/location.hash)))
      (mount-controls!)
      (listen-editor! canvas (js/document.getElementById "topdown"))
      ;; the fragment navigated to is the event's, not location.hash: the
      ;; page's own writer (`write-url!`, from a frame) may have replaced it
      ;; between the navigation and this event
      (js/addEventListener "hashchange"
                           (fn [^js e]
                             (let [hash (.-hash (js/URL. (.-newURL e)))]
                               (when (not= (subs hash 1) (:fragment @url-writer))
                                 (from-url! hash)))))
      (listen-keys!)
      (js/addEventListener "blur" (fn [_] (reset! held #{})))
      (listen-pointers! canvas)
      (some-> (js/document.getElementById "lab-button") (.addEventListener "click" (fn [_] (lab/toggle!))))
      (loop! canvas ctx))))

(defn ^:dev/after-load remount!
  "Called by shadow-cljs after a hot reload: rebuilds the controls from the
  new code. The state atom and the frame loop are kept, so the player stays
  where they were."
  []
  (mount-controls!))
