(ns raycaster.lab.panel
  "The Lab panel: the benchmark's measurement (raycaster.lab.measure, the
  code `npm run bench` runs) in the visitor's browser, a slice per
  animation frame so the game keeps running; the speed-against-accuracy
  charts drawn by Vega-Lite from the bench's own chart definition
  (js/lab/chart-specs.js, a copy of bench/chart-specs.js, run as a Web
  Worker so drawing never holds a frame back), beside the
  repo's reference run (js/lab/reference.json, reduced from
  bench/results/latest.json by the build); a table per method; download
  and load of results. Its own advanced build (js/lab/lab.js), loaded by
  raycaster.lab.loader when the Lab is first opened, so the page's first
  load does not carry it. The page's state is read through
  `raycaster.main.debug_state()` (map text and pose), never written."
  (:require [clojure.string :as str]
            [raycaster.grid :as grid]
            [raycaster.lab.measure :as measure]
            [raycaster.lab.plan :as plan]
            [raycaster.lab.run :as run]))

(def slice-ms
  "Measurement time per animation frame, ms."
  10)

(def hold-ms
  "How long after its last slice a run still holds the page's drawing, ms:
  a run that stopped slicing (an error) lets the game draw again."
  500)

;; The panel's effects-side scratch (the page's state atom stays in
;; raycaster.main): the run under way, the last results, what is shown.
(defonce lab (atom {:run nil :results nil :shown nil :reference nil :worker nil :pending {}
                    :status "Idle" :fraction 0 :svg nil :gap 0 :cancelled false}))

(defn- by-id ^js [id] (js/document.getElementById id))

(defn- el
  "A new element `tag` with attributes `attrs` (a map; :text sets the text)
  and children."
  ^js [tag attrs & children]
  (let [^js e (js/document.createElement tag)]
    (doseq [[k v] attrs]
      (case k
        :text (set! (.-textContent e) v)
        :class (set! (.-className e) v)
        (.setAttribute e (name k) v)))
    (doseq [c children :when c] (.append e c))
    e))

(defn- show-error! [msg]
  (let [^js e (by-id "lab-error")]
    (set! (.-textContent e) (or msg ""))
    (set! (.-hidden e) (nil? msg))))

(defn- worker
  "The chart worker (js/lab/chart-specs.js run as a Web Worker: Vega-Lite
  and the bench's chart definitions off the page's thread), started once."
  ^js []
  (or (:worker @lab)
      (let [^js w (js/Worker. "js/lab/chart-specs.js")]
        (set! (.-onmessage w)
              (fn [^js e]
                (let [^js d (.-data e)
                      [ok fail] (get-in @lab [:pending (.-id d)])]
                  (swap! lab update :pending dissoc (.-id d))
                  (when ok
                    (if (.-error d) (fail (js/Error. (.-error d))) (ok (.-svg d)))))))
        (set! (.-onerror w)
              (fn [^js e]
                (.preventDefault e)
                (doseq [[_ [_ fail]] (:pending @lab)]
                  (fail (js/Error. (str "the chart worker failed: " (or (.-message e) "js/lab/chart-specs.js")))))
                (swap! lab assoc :pending {})))
        (swap! lab assoc :worker w)
        w)))

(defn- chart-svg
  "A promise of the SVG text of chart `kind` (\"speedAccuracy\",
  \"texelError\" or \"faces\") of `results` (JS, the bench's schema), drawn by the
  chart worker."
  [kind ^js results]
  (let [id (:next-id (swap! lab update :next-id (fnil inc 0)))]
    (js/Promise.
     (fn [ok fail]
       (swap! lab assoc-in [:pending id] [ok fail])
       (.postMessage (worker) #js {:id id :kind kind :results results})))))

;; --- the table and the machines ---------------------------------------------

(defn- fmt [x digits]
  (cond (not (number? x)) "–"
        (zero? x) "0"
        (< (js/Math.abs x) 1e-3) (.toExponential x 1)
        :else (.toFixed x digits)))

(defn- spread-of
  "The relative spread of cost entry `c` (JS): its `spread`, or (max - min)
  / median of its ns/ray for results saved without one."
  [^js c]
  (let [^js s (.-ns_per_ray c)]
    (cond (number? (.-spread c)) (.-spread c)
          (and s (pos? (.-median s))) (/ (- (.-max s) (.-min s)) (.-median s))
          :else 0)))

(defn- wide? [^js c] (> (spread-of c) measure/wide-spread))

(defn- cost-text
  "A cost entry's ns/ray as the table shows it: median (min–max), a ⚠ when
  the spread is wide."
  [^js c]
  (let [^js s (.-ns_per_ray c)]
    (str (fmt (.-median s) 1) " (" (fmt (.-min s) 1) "–" (fmt (.-max s) 1) ")"
         (when (wide? c) " ⚠"))))

(defn- warm-text
  "A cost entry's warm-up rounds, * when they ran out before the time
  settled; – for results without a warm-up."
  [^js c]
  (if-let [^js w (.-warm_up c)]
    (str (.-rounds w) (when-not (.-settled w) "*"))
    "–"))

(defn- trust-note
  "The words beside the table of `r` (JS results): which figures spread
  too wide to trust (or whose warm-up did not settle), or that none does."
  [^js r]
  (let [^js cur (.-current r)
        ;; [where, entry]: the bench scenes' figures, then the current view's
        costs (filter #(= "plane" (.-projection ^js (second %)))
                      (concat (map #(vector "" %) (array-seq (.-cost r)))
                              (when cur (map #(vector "current view " %) (array-seq (.-cost cur))))))
        wide (filter #(wide? (second %)) costs)
        cold (filter (fn [[_ ^js c]] (let [^js w (.-warm_up c)] (and w (not (.-settled w))))) costs)
        label (fn [[where ^js c]] (str where (.-label c)))
        names (fn [cs] (str/join ", " (map (fn [[_ ^js c :as x]] (str (label x) " ("
                                                                   (fmt (* 100 (spread-of c)) 0) " %)"))
                                           cs)))]
    (el "p" {:id "lab-trust" :class "lab-note" :data-wide (str (count wide)) :data-unsettled (str (count cold))
             :text (str (if (seq wide)
                          (str "⚠ Too wide to trust: " (count wide) " figure" (when (> (count wide) 1) "s")
                               " spread over more than " (fmt (* 100 measure/wide-spread) 0)
                               " % of the median between samples: " (names wide)
                               ". Another program took the processor while they were measured; run again, "
                               "or use the full form (more and longer samples).")
                          (str "Every figure's samples lie within " (fmt (* 100 measure/wide-spread) 0)
                               " % of its median."))
                        (when (seq cold)
                          (str " The warm-up of " (str/join ", " (map label cold))
                               " ran out of rounds before its time settled (marked *).")))})))

(defn- find-by [^js arr label]
  (when arr (.find arr (fn [^js x] (and (= label (.-label x)) (= "plane" (.-projection x)))))))

(defn- table
  "The table of `r` (JS results): a row per method with its cost and
  accuracy on the bench scenes, the reference's cost (`ref`), and the
  current view's figures when measured."
  [^js r ^js ref]
  (let [^js cur (.-current r)
        cell (fn [t] (el "td" {:text t}))]
    (el "table" {:class "lab-table" :id "lab-results-table"}
        (el "thead" {}
            (el "tr" {}
                (el "th" {:text "method"})
                (el "th" {:text "ns/ray (yours): median (min–max)"})
                (el "th" {:text "warm-up rounds"})
                (el "th" {:text "ns/ray (reference)"})
                (el "th" {:text "max error, right cell"})
                (el "th" {:text "wrong cell"})
                (el "th" {:text "max texel error"})
                (when cur (el "th" {:text "current view: ns/ray, median (min–max)"}))
                (when cur (el "th" {:text "current view: max error"}))
                (when cur (el "th" {:text "current view: wrong cell"}))))
        (apply el "tbody" {}
               (for [^js c (array-seq (.-cost r)) :when (= "plane" (.-projection c))
                     :let [l (.-label c)
                           ^js a (find-by (.-accuracy r) l)
                           ^js rc (when ref (find-by (.-cost ref) l))
                           ^js cc (when cur (find-by (.-cost cur) l))
                           ^js ca (when cur (find-by (.-accuracy cur) l))]]
                 (el "tr" (cond-> {:data-method l :data-warm-up (warm-text c)}
                            (wide? c) (assoc :class "lab-wide"))
                     (cell l)
                     (cell (cost-text c))
                     (cell (warm-text c))
                     (cell (if rc (fmt (.. rc -ns_per_ray -median) 1) "–"))
                     (cell (fmt (some-> a .-max_error_right_cell) 2))
                     (cell (if a (str (fmt (* 100 (.-wrong_cell_share a)) 1) " %") "–"))
                     (cell (fmt (some-> a .-max_texel_error) 2))
                     (when cur (cell (if cc (cost-text cc) "–")))
                     (when cur (cell (fmt (some-> ca .-max_error_right_cell) 2)))
                     (when cur (cell (if ca (str (fmt (* 100 (.-wrong_cell_share ca)) 1) " %") "–")))))))))

(defn- machine-text
  "One paragraph on the machine of results `r` (JS)."
  [title ^js r]
  (let [^js m (.-machine r)
        ^js lab-info (.-lab r)]
    (el "div" {:class "lab-machine"}
        (el "h3" {:text title})
        (el "p" {:text (if m
                         (str/join " · " (remove nil?
                                                 [(or (.-user_agent m) (.-chromium m))
                                                  (when (.-cpu m) (.-cpu m))
                                                  (str (.-cores m) " cores")
                                                  (when (.-os m) (.-os m))
                                                  (when (.-date r) (str "run " (.-date r)))
                                                  (when lab-info
                                                    (str (.-form lab-info) " form in "
                                                         (fmt (/ (.-duration_ms lab-info) 1000) 1)
                                                         " s, largest frame gap "
                                                         (fmt (.-max_frame_gap_ms lab-info) 0) " ms"))]))
                         "–")}))))

;; --- showing results -----------------------------------------------------------

(defn- draw-into!
  "Draws the charts of `r` (JS results) into the element `id`: speed
  against accuracy, the texel error and, when `r` has them, faces's walks
  and cast time per frame beside dda's; resolves to the
  speed-against-accuracy SVG text."
  [id ^js r]
  (let [^js box (by-id id)]
    (set! (.-textContent box) "Drawing the chart …")
    (-> (js/Promise.all (cond-> #js [(chart-svg "speedAccuracy" r) (chart-svg "texelError" r)]
                          (some-> (.-faces r) .-rows .-length pos?) (doto (.push (chart-svg "faces" r)))))
        (.then (fn [^js svgs]
                 (set! (.-innerHTML box) (.join svgs ""))
                 (aget svgs 0)))
        (.catch (fn [e]
                  (set! (.-textContent box) "")
                  (show-error! (str "The chart could not be drawn: " (ex-message e)))
                  nil)))))

(defn- show!
  "Shows results `r` (JS): machine, charts, table. `source` says where
  they come from."
  [^js r source]
  (swap! lab assoc :shown r :source source :svg nil)
  (let [^js ref (:reference @lab)]
    (.replaceChildren (by-id "lab-machines")
                      (machine-text source r)
                      (if ref (machine-text "Reference run (bench/results/latest.json)" ref)
                          (el "div" {:class "lab-machine" :text "Reference run: loading …"})))
    (.replaceChildren (by-id "lab-table-box") (trust-note r) (table r ref))
    (set! (.-disabled (by-id "lab-svg")) true)
    (-> (draw-into! "lab-chart-yours" r)
        (.then (fn [svg]
                 (when (identical? r (:shown @lab))
                   (swap! lab assoc :svg svg)
                   (set! (.-disabled (by-id "lab-svg")) (nil? svg))))))))

(defn- show-reference!
  "Loads the reference run once and draws its charts."
  []
  (when-not (:reference @lab)
    (-> (js/fetch "js/lab/reference.json")
        (.then (fn [^js res] (if (.-ok res) (.json res)
                                 (throw (js/Error. (str "js/lab/reference.json: HTTP " (.-status res)))))))
        (.then (fn [^js ref]
                 (swap! lab assoc :reference ref)
                 (draw-into! "lab-chart-ref" ref)
                 (if-let [r (:shown @lab)]
                   (show! r (:source @lab))
                   (.append (by-id "lab-machines")
                            (machine-text "Reference run (bench/results/latest.json)" ref)))))
        (.catch (fn [e] (show-error! (str "The reference run could not be loaded: " (ex-message e))))))))

;; --- running -------------------------------------------------------------------

(defn- set-progress!
  "Shows a run's progress: the bar at `fraction` (0 to 1) and the stage
  line `text`. The bar moves in steps of half a percent (and to 0 and 1):
  a repaint every frame would give the browser work beside the timing."
  [fraction text]
  (let [^js p (by-id "lab-progress")]
    (when (or (zero? fraction) (== 1 fraction) (>= (js/Math.abs (- fraction (.-value p))) 0.005))
      (set! (.-value p) fraction))
    (let [^js s (by-id "lab-stage")]
      (when (not= text (.-textContent s)) (set! (.-textContent s) text)))))

(defn- set-running! [on?]
  (set! (.-disabled (by-id "lab-quick")) on?)
  (set! (.-disabled (by-id "lab-full")) on?)
  (set! (.-disabled (by-id "lab-cancel")) (not on?)))

(defn- page-view
  "The current map and pose from the page (`raycaster.main.debug_state()`):
  `{:grid :cam :info}`, or nil when the page does not answer."
  []
  (when-let [^js m (some-> js/window (unchecked-get "raycaster") (unchecked-get "main"))]
    (let [^js s (.debug_state m)
          g (grid/parse (.-mapText s) (str (.-map s)))
          pos (vec (array-seq (.-pos s)))]
      {:grid g :cam {:pos pos :angle (.-angle s) :fov (.-fov s)}
       :info {:map (.-map s) :edited (.-edited s) :pos pos :angle (.-angle s) :fov (.-fov s)
              :projection (name plan/projection)}})))

(defn- finish!
  "Turns the finished run into the results and shows them."
  []
  (let [{:keys [run config started current gap frames gap-stage slice slice-stage held-frames]} (:run @lab)
        info {:machine {:user-agent (.-userAgent js/navigator)
                        :cores (.-hardwareConcurrency js/navigator)
                        :device-pixel-ratio (.-devicePixelRatio js/window)}
              :date (.toISOString (js/Date.))
              :lab {:form (name (:form config)) :duration-ms (- (measure/now) started)
                    :max-frame-gap-ms gap :max-frame-gap-stage gap-stage
                    :longest-slice-ms slice :longest-slice-stage slice-stage
                    :frames frames :slice-ms slice-ms
                    ;; the frames the page did not draw: the Lab timed a method
                    :held-frames held-frames
                    ;; the run's work in counts: slices, rays cast, the most
                    ;; one slice cast and cast past its deadline (at most
                    ;; one step: chunk-rays for a cost, a view part or an
                    ;; exact chunk for an accuracy)
                    :slices (:slices run) :rays (:rays run)
                    :max-slice-rays (:max-slice-rays run) :max-overrun-rays (:max-overrun-rays run)
                    :chunk-rays measure/default-chunk-rays :ray-chunk (:ray-chunk config)
                    :exact-chunk measure/exact-chunk
                    ;; the faces stage's step: a frame cannot be cut
                    :faces-step-rays (plan/faces-step-rays 1)}
              :page {:fov measure/fov :rays-per-view (:rays config)
                     :poses-per-scene measure/poses-per-scene
                     :views (measure/view-summary @measure/views)
                     :methods (plan/method-names)
                     :projections [(name plan/projection)]
                     :cross-origin-isolated (boolean (.-crossOriginIsolated js/window))
                     :user-agent (.-userAgent js/navigator)}}
        ^js r (plan/->js (plan/result config (:done run) info (:info current)))]
    (swap! lab assoc :run nil :results r)
    (set-running! false)
    (set-progress! 1 (str "Done: " (name (:form config)) " form in "
                          (fmt (/ (.. r -lab -duration_ms) 1000) 1) " s, largest frame gap "
                          (fmt gap 0) " ms"))
    (set! (.-disabled (by-id "lab-json")) false)
    (show! r "Your browser")))

(defn- timing?
  "True when the stage `run` is at times a method (a cost stage): the page
  holds its drawing meanwhile (`holding`)."
  [run]
  (and (not (run/finished? run)) (#{:cost :faces} (:kind (nth (:stages run) (:i run))))))

(defn- frame!
  "One animation frame of a run: notes the gap since the last, measures
  for `slice-ms`, shows the progress; asks for the next frame. While the
  chart worker draws (the reference run's charts, just after the Lab
  opens), the run waits: the worker's work would share the processor with
  the timing."
  [ts]
  (when-let [{:keys [run last-ts]} (:run @lab)]
    (if (and (zero? (:slices run)) (seq (:pending @lab)))
      (do (set-progress! 0 "Waiting for the charts to be drawn before timing …")
          (js/requestAnimationFrame frame!))
      (let [gap (if last-ts (- ts last-ts) 0)
            stage (run/stage-name run)
            t0 (measure/now)
            r (run/slice run (+ t0 slice-ms))
            took (- (measure/now) t0)]
        ;; a run's runs are values whose tasks carry scratch: keep only the new one
        (swap! lab update :run
               #(cond-> (-> % (assoc :run r :last-ts ts :sliced-at (measure/now)) (update :frames inc)
                            (update :held-frames + (if (timing? r) 1 0)))
                  (> gap (:gap %)) (assoc :gap gap :gap-stage stage)
                  (> took (:slice %)) (assoc :slice took :slice-stage stage)))
        (if (run/finished? r)
          (finish!)
          (do (set-progress! (run/fraction r) (str "Measuring " (run/stage-name r) " ("
                                                   (inc (:i r)) " of " (count (:stages r)) ")"
                                                   (when (timing? r) "; the view holds still while a method is timed")))
              (js/requestAnimationFrame frame!)))))))

(defn- start!
  "Starts a run of form `form` (:quick or :full)."
  [form]
  (when-not (:run @lab)
    (show-error! nil)
    (let [rays (js/parseInt (.-value (by-id "lab-rays")) 10)
          config (plan/form-config form (when-not (js/isNaN rays) (max 16 (min 4096 rays))))
          cur (page-view)
          k (when cur (str "current " (hash (:grid cur)) " " (:cam cur)))
          stages (plan/stages config @measure/views
                              (when cur (plan/current-scene (:grid cur) (:cam cur))) k)]
      (swap! lab assoc :cancelled false
             :run {:run (run/start stages) :config config :started (measure/now) :current cur
                   :gap 0 :slice 0 :frames 0 :held-frames 0 :last-ts nil})
      (set-running! true)
      (set-progress! 0 "Starting …")
      (js/requestAnimationFrame frame!))))

(defn- cancel! []
  (when-let [{:keys [run]} (:run @lab)]
    (swap! lab assoc :run nil :cancelled true)
    (set-running! false)
    (set-progress! (run/fraction run) (str "Cancelled during " (or (run/stage-name run) "the last stage")))))

;; --- files -----------------------------------------------------------------------

(defn- download! [text type file-name]
  (let [blob (js/Blob. #js [text] #js {:type type})
        url (js/URL.createObjectURL blob)
        ^js a (el "a" {:href url :download file-name})]
    (.append (.-body js/document) a)
    (.click a)
    (.remove a)
    (js/setTimeout #(js/URL.revokeObjectURL url) 10000)))

(defn- stamp [] (-> (.toISOString (js/Date.)) (subs 0 19) (str/replace #"[:T]" "-")))

(defn- load-file!
  "Reads a results file chosen in the file input and shows its chart; a
  file that is not results says so in the panel."
  [^js input]
  (when-let [^js f (aget (.-files input) 0)]
    (-> (.text f)
        (.then (fn [text]
                 (let [^js r (try (js/JSON.parse text)
                                  (catch :default e
                                    (throw (js/Error. (str (.-name f) ": not JSON (" (ex-message e) ")")))))]
                   (when-not (and r (js/Array.isArray (.-cost r)) (js/Array.isArray (.-accuracy r)))
                     (throw (js/Error. (str (.-name f) ": not a results file (no cost and accuracy lists)"))))
                   (show-error! nil)
                   (show! r (str "Loaded: " (.-name f))))))
        (.catch (fn [e] (show-error! (ex-message e))))
        (.finally (fn [] (set! (.-value input) ""))))))

;; --- the panel ---------------------------------------------------------------------

(defn- button [id text f]
  (let [^js b (el "button" {:id id :type "button" :text text})]
    (.addEventListener b "click" (fn [_] (f)))
    b))

(defn- build!
  "Fills the #lab container once."
  [^js root]
  (let [^js load (el "input" {:id "lab-load" :type "file" :accept ".json,application/json"})]
    (.addEventListener load "change" (fn [_] (load-file! load)))
    (.replaceChildren
     root
     (el "h2" {:text "Lab: speed against accuracy, measured in this browser"})
     (el "p" {:class "lab-help"
              :text (str "Runs the benchmark's measurement (npm run bench's own code) here, every casting method "
                         "on the bench's fixed scenes and on your current map and pose, a slice per frame: "
                         "the game keeps running (its view holds still while a method is timed, so that "
                         "drawing it does not share the processor with the timing). Quick: a few seconds; "
                         "full: the bench's configuration.")})
     (el "div" {:class "lab-actions"}
         (button "lab-quick" "Quick run" #(start! :quick))
         (button "lab-full" "Full run" #(start! :full))
         (button "lab-cancel" "Cancel" cancel!)
         (el "label" {:class "lab-rays"} "Rays a view "
             (el "input" {:id "lab-rays" :type "number" :min "16" :max "4096" :step "16"
                          :placeholder "160 / 640"}))
         (button "lab-json" "Download results (JSON)"
                 #(when-let [r (:results @lab)]
                    (download! (js/JSON.stringify r nil 1) "application/json"
                               (str "raycaster-lab-" (stamp) ".json"))))
         (button "lab-svg" "Download chart (SVG)"
                 #(when-let [svg (:svg @lab)]
                    (download! svg "image/svg+xml" (str "raycaster-lab-speed-accuracy-" (stamp) ".svg"))))
         (el "label" {:class "lab-file"} "Load results " load)
         (button "lab-close" "Close (B)" #(set! (.-hidden root) true)))
     (el "div" {:class "lab-progress"}
         (el "progress" {:id "lab-progress" :max "1" :value "0"})
         (el "span" {:id "lab-stage" :aria-live "polite" :text "Idle"}))
     (el "p" {:id "lab-error" :role "alert" :hidden ""})
     (el "div" {:id "lab-machines" :class "lab-machines"})
     (el "div" {:class "lab-charts"}
         (el "figure" {:id "lab-chart-yours" :class "lab-chart" :text "Your chart appears here after a run."})
         (el "figure" {:id "lab-chart-ref" :class "lab-chart" :text "Loading the reference run …"}))
     (el "div" {:id "lab-table-box"}))
    (set-running! false)
    (set! (.-disabled (by-id "lab-json")) true)
    (set! (.-disabled (by-id "lab-svg")) true)
    (.replaceChildren (by-id "lab-machines")
                      (machine-text "Your browser" (plan/->js {:machine {:user-agent (.-userAgent js/navigator)
                                                                         :cores (.-hardwareConcurrency js/navigator)}})))
    (.setAttribute root "data-built" "1")))

(defn ^:export toggle
  "Opens the Lab panel (building it the first time, then loading the chart
  libraries and the reference run), or closes it."
  []
  (let [^js root (by-id "lab")]
    (when-not (.getAttribute root "data-built") (build! root))
    (set! (.-hidden root) (not (.-hidden root)))
    (when-not (.-hidden root)
      (show-reference!)
      (.scrollIntoView root #js {:block "nearest"}))))

(defn ^:export results
  "The last finished run's results as plain JS data (the downloaded JSON's
  content), or null before one finishes."
  []
  (some-> (:results @lab) js/JSON.stringify js/JSON.parse))

(defn ^:export holding
  "True while a run times a method (a cost stage) and has sliced within the
  last `hold-ms`: the page does not draw meanwhile (raycaster.main asks
  through raycaster.lab.loader/holding?), so that its frames and workers do
  not share the processor with the timing. Accuracy stages let it draw."
  []
  (let [{:keys [run sliced-at]} (:run @lab)]
    (boolean (and run sliced-at (< (- (measure/now) sliced-at) hold-ms) (timing? run)))))

(defn ^:export status
  "The run's state for scripts: running, cancelled, the stage, the
  fraction done, the largest frame gap so far (ms)."
  []
  (let [{:keys [run cancelled]} @lab]
    #js {:running (some? run) :cancelled cancelled
         :stage (.-textContent (by-id "lab-stage"))
         :fraction (if run (run/fraction (:run run)) (.-value (by-id "lab-progress")))
         :max_frame_gap_ms (:gap run 0)}))
