(ns raycaster.worker
  "A drawing worker's entry (build/worker.edn: js/worker.js). The page
  (`raycaster.parallel`) posts it one message per frame: the frame's size,
  this worker's strip of columns, the ray data (`raycaster.render.frame/
  ray-message`), the style and the overlays, and the buffer to draw into.
  It draws its strip with `raycaster.render.frame/draw!`, the function
  the frame plan's executor (raycaster.render.execute) draws whole frames
  with for the page, the CLI and the bench, with the page's textures (its
  first message), and posts the strip back: the buffer itself (transferred,
  no copy) or, when the buffer is a SharedArrayBuffer the page holds too,
  only that it is done. A failure is posted back as a message, never
  thrown past the handler."
  (:require [raycaster.render.frame :as frame]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.texture :as tex]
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
        style (frame/message-style (.-style m) (or cols rays))]
    ;; the marks back as draw!'s map (keys as keywords; typed arrays kept)
    (frame/draw! fb rays style (js->clj (.-marks m) :keywordize-keys true))
    #js {:id (.-id m) :x0 (.-x0 m) :w (.-w m) :h (.-h m)
         :ms (- (js/performance.now) t0)
         :buf (when (instance? js/ArrayBuffer buf) buf)}))

(defn adopt-message!
  "Takes the textures of message `m` (`#js {:textures #js [atlas floor
  ceiling] :things things}`, raycaster.parallel/textures-message): the
  page's own texels, not generated again here. Returns the reply,
  `#js {:ready true}`."
  [^js m]
  (view/adopt-textures! (tex/from-arrays (.-textures m)))
  (things/adopt-textures! (.-things m))
  #js {:ready true})

(defn- on-message [^js e]
  (let [^js m (.-data e)]
    (try
      (if (.-textures m)
        (js/postMessage (adopt-message! m))
        (let [^js r (draw-message! m)]
          (if-let [b (.-buf r)]
            (js/postMessage r #js [b])
            (js/postMessage r))))
      (catch :default err
        (js/postMessage #js {:id (.-id m) :error (str (or (ex-message err) err))})))))

(defonce ^:private started (atom false))

(defn ^:export start
  "Listens for messages (once, however often it is called: shadow-cljs's
  `:init-fn` and the load below may both call it). The page's first is its
  textures (the walls' and the things'), which the worker takes rather
  than generating them again; it answers `#js {:ready true}`, and then
  draws the frames it is sent."
  []
  (when (compare-and-set! started false true)
    (.addEventListener js/self "message" on-message)))

;; cljs.main's :webworker build runs this file's top level: start when it
;; is a worker (not under Node or a test page that only requires it)
(when (and (exists? js/WorkerGlobalScope) (instance? js/WorkerGlobalScope js/self))
  (start))
