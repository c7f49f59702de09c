(ns raycaster.worker
  "A drawing worker's entry (build/worker.edn: js/worker.js). The page
  (`raycaster.parallel`) posts it one message per frame: the frame's size,
  this worker's strip of columns, the ray data (`raycaster.render.frame/
  ray-message`), the style and the overlays, and the buffer to draw into.
  It draws its strip with `raycaster.render.frame/draw!`, the function
  the frame plan's executor (raycaster.render.execute) draws whole frames
  with for the page, the CLI and the bench, its textures generated here
  from the same seed, and posts the strip back: the buffer itself (transferred,
  no copy) or, when the buffer is a SharedArrayBuffer the page holds too,
  only that it is done. A failure is posted back as a message, never
  thrown past the handler."
  (:require [raycaster.render.frame :as frame]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.view :as view]
            [raycaster.things :as things]))

;; The strip framebuffer, reused while the geometry stays (its scratch
;; arrays; its image is rewrapped around each frame's buffer).
(defonce ^:private strip (atom nil))

(defn- framebuffer-for
  "The strip framebuffer for message `m`, over its buffer (a fresh
  ArrayBuffer when it brings none)."
  [^js m]
  (let [fw (.-fw m) h (.-h m) x0 (.-x0 m) w (.-w m)
        buf (or (.-buf m) (js/ArrayBuffer. (pixels/strip-bytes w h)))
        off (or (.-off m) 0)
        ^pixels/Framebuffer fb @strip
        fb (if (and fb (== fw (.-frame-width fb)) (== h (.-height fb)) (== x0 (.-x0 fb)) (== w (.-width fb)))
             (pixels/with-buffer fb buf off)
             (pixels/strip fw x0 w h buf off))]
    (reset! strip fb)
    [fb buf]))

(defn draw-message!
  "Draws the strip message `m` asks for; returns the reply: `#js {:id :x0
  :w :h :ms :buf}`, `:buf` the ArrayBuffer drawn into (nil for a shared
  one), `:ms` the drawing time in milliseconds."
  [^js m]
  (let [t0 (js/performance.now)
        [fb buf] (framebuffer-for m)
        [rays cols] (frame/message-rays (.-rays m))
        style (frame/message-style (.-style m) (or cols rays))
        mark (.-mark m)]
    (frame/draw! fb rays style {:wrong (.-wrong m) :mark (when (>= mark 0) mark) :walked (.-walked m)})
    #js {:id (.-id m) :x0 (.-x0 m) :w (.-w m) :h (.-h m)
         :ms (- (js/performance.now) t0)
         :buf (when (instance? js/ArrayBuffer buf) buf)}))

(defn- on-message [^js e]
  (let [^js m (.-data e)]
    (try
      (let [^js r (draw-message! m)]
        (if-let [b (.-buf r)]
          (js/postMessage r #js [b])
          (js/postMessage r)))
      (catch :default err
        (js/postMessage #js {:id (.-id m) :error (str (or (ex-message err) err))})))))

(defonce ^:private started (atom false))

(defn ^:export start
  "Listens for frames (once, however often it is called: shadow-cljs's
  `:init-fn` and the load below may both call it); generates the textures
  (the walls' and the things') at once, so that the first frame does not
  wait for them. Posts
  `#js {:ready true}`."
  []
  (when (compare-and-set! started false true)
    (.addEventListener js/self "message" on-message)
    @view/textures
    @things/textures
    (js/postMessage #js {:ready true})))

;; cljs.main's :webworker build runs this file's top level: start when it
;; is a worker (not under Node or a test page that only requires it)
(when (and (exists? js/WorkerGlobalScope) (instance? js/WorkerGlobalScope js/self))
  (start))
