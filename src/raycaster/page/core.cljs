(ns raycaster.page.core
  "What every part of the page shares: the one state atom (`app`, pure
  data changed by raycaster.state's updaters), the log of main-thread work
  and its counts the end-to-end checks read, and the small DOM effects (the error and
  working lines, a canvas's backing store, a pointer's pixel).")

(defonce ^{:doc "The page's state (raycaster.state), nil until the page starts."} app (atom nil))

(defonce work-log
  ;; the longest duration, ms, of each named piece of main-thread work (see
  ;; `timed!`), printed by the end-to-end checks beside the counts
  (atom {}))

(defonce work-counts
  ;; the work of each named kind of task, counted in its own units (cells
  ;; parsed, bytes written, rays cast, cases judged, pixels drawn) since the
  ;; last reset: `{k {:max n :total n :tasks n}}`, the most one task did,
  ;; the sum and how many tasks; what the end-to-end checks bound (a count
  ;; does not move with the machine's speed, a duration does)
  (atom {}))

(defn counted!
  "Records a task of kind `k` that did `n` units of work in `work-counts`."
  [k n]
  (swap! work-counts update k (fn [{:keys [max total tasks] :or {max 0 total 0 tasks 0}}]
                                {:max (js/Math.max max n) :total (+ total n) :tasks (inc tasks)})))

(defn reset-work!
  "Forgets the work recorded so far (`work-log` and `work-counts`)."
  []
  (reset! work-log {})
  (reset! work-counts {}))

(defn timed!
  "Calls `f` and returns what it returns; its duration in ms goes into
  `work-log` under `k` (the largest since the page loaded)."
  [k f]
  (let [t0 (js/performance.now)
        v (f)]
    (swap! work-log update k #(max (or % 0) (- (js/performance.now) t0)))
    v))

(defn show-error!
  "Shows `msg` in the error line above the controls, or hides it (nil)."
  [msg]
  (let [^js e (js/document.getElementById "error")
        text (or msg "")]
    ;; called every frame: touch the DOM only when something changed
    (when (not= text (.-textContent e)) (set! (.-textContent e) text))
    (when (not= (nil? msg) (.-hidden e)) (set! (.-hidden e) (nil? msg)))))

(defn show-status!
  "Shows `text` in the working line under the view, or hides it (nil).
  The element is written only when that changes (a slice of a big job
  calls this often; each write would lay the page out again)."
  [text]
  (let [^js e (js/document.getElementById "status")
        t (or text "")]
    (when (not= t (.-textContent e)) (set! (.-textContent e) t))
    (when (not= (nil? text) (.-hidden e)) (set! (.-hidden e) (nil? text)))))

(defn fit-canvas!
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

(defn pixel-at
  "The position of pointer event `e` on `canvas` in backing-store pixels."
  [^js canvas ^js e]
  (let [r (.getBoundingClientRect canvas)
        k (/ (.-width canvas) (max 1 (.-width r)))]
    [(* k (- (.-clientX e) (.-left r))) (* k (- (.-clientY e) (.-top r)))]))

(defn capture!
  "Captures pointer event `e`'s pointer on element `el` (where it can)."
  [^js el ^js e]
  (when (.-setPointerCapture el)
    (try (.setPointerCapture el (.-pointerId e)) (catch :default _ nil))))
