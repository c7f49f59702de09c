(ns raycaster.lab.loader
  "The page's side of the Lab: loads the Lab's own bundle (`bundle-url`,
  build/lab.edn: raycaster.lab.panel and the measurement) the first time the
  Lab is opened, so the page's first load carries only this; then hands
  it the toggles. The bundle is found through the names it exports
  (`raycaster.lab.panel.*`).")

(goog-define ^{:doc "The Lab bundle's URL, relative to the page: cljs.main's
  build/lab.edn writes js/lab/lab.js; shadow-cljs's :app build makes the Lab
  a module of its own (js/lab.js, sharing the page's cljs.core) and sets
  this."} bundle-url "js/lab/lab.js")

(defonce ^:private loading (atom false))

(defn- api
  "The loaded bundle's exports, or nil."
  []
  (some-> js/window (unchecked-get "raycaster") (unchecked-get "lab") (unchecked-get "panel")))

(defn- call [^js a f] (.call (unchecked-get a f) a))

(defn- fail! [msg]
  (reset! loading false)
  (let [^js root (js/document.getElementById "lab")]
    (set! (.-textContent root) msg)
    (set! (.-hidden root) false)))

(defn toggle!
  "Opens or closes the Lab panel, loading its bundle first when needed; a
  bundle that cannot be loaded is named in the panel."
  []
  (if-let [a (api)]
    (call a "toggle")
    (when-not @loading
      (reset! loading true)
      (let [^js s (js/document.createElement "script")]
        (set! (.-src s) bundle-url)
        (set! (.-onload s) (fn [_] (if-let [a (api)]
                                     (call a "toggle")
                                     (fail! (str "The Lab did not start: " bundle-url " defines no raycaster.lab.panel.")))))
        (set! (.-onerror s) (fn [_] (fail! (str "The Lab could not be loaded: " bundle-url " is missing (npm run build makes it)."))))
        (.append (.-head js/document) s)))))

(defn results
  "The Lab's last results as plain JS data, or nil before a run is done
  (or before the Lab was opened)."
  []
  (when-let [a (api)] (call a "results")))

(defn holding?
  "True while the Lab times a method and asks the page not to draw (its
  frames and its workers would share the processor with the timing); false
  when the Lab is not loaded. Read once a frame by raycaster.main."
  []
  (if-let [a (api)] (true? (call a "holding")) false))
