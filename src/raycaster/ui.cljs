(ns raycaster.ui
  "The controls, declared as data and rendered as native DOM inputs: the
  settings' made from the settings schema (raycaster.settings), the map's
  and the page's own written here. An input's value goes through the pure
  updater its control names, or a button calls the effect it names (a
  download, full screen, the failing-ray search); nothing here changes
  state directly. The HUD's words come from the schema too."
  (:require [clojure.string :as str]
            [raycaster.cast.registry :as registry]
            [raycaster.maps :as maps]
            [raycaster.page.tasks :as tasks]
            [raycaster.settings :as settings]
            [raycaster.state :as state]
            [raycaster.state.editor :as editor]
            [raycaster.state.explain :as explain-state]))

(defn setting-control
  "The page's control of settings schema entry `e` (raycaster.settings):
  its `:control` with `:value` (what the input shows), `:update` (the
  input's value through raycaster.settings/put, which clamps it like the
  state's setter) and for a range `:min` and `:max` (a function of the
  state: the limits, lowered by the entry's `:hi-key`)."
  [{k :key :keys [limits hi-key choices control] :as e}]
  (let [{:keys [kind options value]} control
        [lo hi] limits]
    (cond-> (assoc control
                   :setting k
                   :value (or value (if (= kind :range) k #(settings/control-text e (get % k))))
                   :update #(settings/put %1 k (settings/control-value e %2)))
      (= kind :range) (assoc :min lo :max (if hi-key #(min hi (get % hi-key hi)) (constantly hi)))
      (= kind :select) (assoc :options (map #(settings/control-text e %) (or options choices))))))

(def controls
  "The page's controls: one per setting of the schema that has a
  `:control`, then the map's and the page's own. `:value` reads the shown
  value from the state, `:update` is the pure updater the input's value
  goes through."
  (into
   (mapv setting-control (filter :control settings/settings))
   [{:id "map" :label "Map" :kind :select :options (map first maps/builtin)
     :value :map-name
     :update #(state/load-map %1 %2 (maps/text %2))}
    {:id "edit-tile" :label "Tile" :kind :select :options editor/palette :option-text editor/tile-text
     :value :edit-tile
     :update #(editor/set-edit-tile %1 %2)}
    {:id "reset-map" :label "Reset map" :kind :button :enabled :edited?
     :update (fn [s _] (editor/reset-map s))}
    {:id "download-map" :label "Download map" :kind :button :effect :download}
    {:id "edit-walls" :label "Edit walls" :title "touch the minimap to draw walls (a mouse click always does)"
     :kind :button :pressed :edit-walls?
     :update (fn [s _] (editor/toggle-edit-walls s))}
    {:id "fullscreen" :label "Fullscreen (F)" :kind :button :effect :fullscreen}
    {:id "explain-mode" :label "Explain (X)" :kind :button :pressed :explain?
     :update (fn [s _] (explain-state/toggle-explain s))}]))

(def explain-controls
  "The explain mode's controls, shown beside the top-down view: step
  through the explained ray's walk, pick what a press on the view does,
  jump to a ray where the method fails."
  [{:id "step-first" :label "« first" :title "first step (Home)" :kind :button
    :update (fn [s _] (explain-state/explain-step s :first))}
   {:id "step-prev" :label "‹ prev" :title "previous step (,)" :kind :button
    :update (fn [s _] (explain-state/explain-step s :prev))}
   {:id "step-play" :label "▶ play" :title "play / pause (P)" :kind :button
    :pressed #(get-in % [:explain :playing?])
    :update (fn [s _] (explain-state/toggle-play s))}
   {:id "step-next" :label "next ›" :title "next step (.)" :kind :button
    :update (fn [s _] (explain-state/explain-step s :next))}
   {:id "step-last" :label "last »" :title "last step (End)" :kind :button
    :update (fn [s _] (explain-state/explain-step s :last))}
   {:id "failing-ray" :label "Show a failing ray" :title "a ray of the stability families where this method is wrong"
    :kind :button :effect :failing-ray}
   {:id "zoom" :label "Zoom" :kind :range :min (first (:zoom state/limits))
    :max (constantly (second (:zoom state/limits))) :step 0.5
    :value :zoom :show #(str % "×")
    :update #(explain-state/set-zoom %1 (js/parseFloat %2))}
   {:id "tool" :label "Press on the view" :kind :select :options ["ray" "walls"]
    :value (comp name :tool)
    :update #(explain-state/set-tool %1 (keyword %2))}])

(def key-toggles
  "KeyboardEvent.code to the updater a key press (not a held key) applies."
  {"KeyT" state/toggle-textures
   "KeyG" state/toggle-floor})

(defn- el [tag attrs & children]
  (let [e (js/document.createElement tag)]
    (doseq [[k v] attrs] (.setAttribute e (name k) v))
    (doseq [c children] (.append e c))
    e))

(defn- input-for [{:keys [id kind options option-text step min label title]}]
  (case kind
    :button (el "button" (cond-> {:type "button" :id id} title (assoc :title title)) label)
    :range (el "input" {:type "range" :id id :min (str min) :step (str step)})
    :select (apply el "select" {:id id} (for [o options] (el "option" {:value o} (if option-text (option-text o) o))))
    :checkbox (el "input" {:type "checkbox" :id id})
    :colour (el "input" {:type "color" :id id})))

(defn- input-value [^js input kind]
  (if (= kind :checkbox) (.-checked input) (.-value input)))

(defn mount-group!
  "Builds the controls `cs` inside DOM element `root`: each input calls
  `(dispatch! f)` with a function of the state when it changes, a button
  with an `:effect` calls that function of `effects` instead."
  [^js root cs dispatch! effects]
  (doseq [{:keys [id label kind update effect] :as c} cs]
    (let [input (input-for c)
          event (case kind (:range :colour) "input" :button "click" "change")]
      (.addEventListener input event
                         (fn [_] (if effect
                                   ((get effects effect))
                                   (let [v (input-value input kind)]
                                     (dispatch! #(update % v))))))
      (.append root (if (= kind :button)
                      input
                      (el "label" {:class "control"} (el "span" {} label) input
                          (el "output" {:id (str id "-value") :for id})))))))

(def ^:private read-chunk
  "Bytes of a chosen file read and decoded a task: `File.text()` decodes a
  whole file in one task (a 16 MB map held Firefox's frames about 40 ms)."
  (* 1024 1024))

(defn read-text
  "A promise of the text of File (or Blob) `f`, decoded as UTF-8 a
  `read-chunk` a task (a character split across two pieces is decoded
  whole, TextDecoder's stream mode), so reading a big map file never holds
  a frame up."
  [^js f]
  (let [n (.-size f)
        ^js dec (js/TextDecoder. "utf-8")]
    (letfn [(from [i ^string text]
              (-> (.arrayBuffer (.slice f i (min n (+ i read-chunk))))
                  (.then (fn [buf]
                           (let [end (min n (+ i read-chunk))
                                 ;; String.prototype.concat, not Array.join:
                                 ;; engines keep a concatenation as a rope and
                                 ;; flatten it once when read (Firefox's join
                                 ;; of a 16 MB text took about 55 ms at once,
                                 ;; the rope's flattening about 18 ms)
                                 text (.concat text (.decode dec buf #js {:stream (< end n)}))]
                             (if (< end n)
                               (.then (tasks/next-task) #(from end text))
                               text))))))]
      (if (zero? n) (js/Promise.resolve "") (from 0 "")))))

(defn mount!
  "Builds the controls inside DOM element `root` (see `mount-group!`); a map
  file chosen with the file input is read and given to the `:load-file`
  effect (name, text), or without one dispatched as a `load-map`."
  ([root dispatch!] (mount! root dispatch! {}))
  ([^js root dispatch! effects]
   (mount-group! root controls dispatch! effects)
   (let [file (el "input" {:type "file" :id "map-file" :accept ".txt,text/plain"})]
     (.addEventListener file "change"
                        (fn [_]
                          (when-let [^js f (aget (.-files file) 0)]
                            (-> (read-text f)
                                (.then (fn [text] (if-let [load (:load-file effects)]
                                                    (load (.-name f) text)
                                                    (dispatch! #(state/load-map % (.-name f) text)))))
                                (.catch (fn [e] (dispatch! #(assoc % :error (str (.-name f) ": " e)))))))))
     (.append root (el "label" {:class "control"} (el "span" {} "Map file") file)))))

(defn sync!
  "Makes every control in the document show `state`: positions, ranges and
  the printed values. Touches only what differs, so it is cheap per frame."
  [state]
  (doseq [{:keys [id kind value show max step pressed enabled]} (concat controls explain-controls)]
    (let [^js input (js/document.getElementById id)
          v (when value (value state))]
      (when (and input (= kind :button))
        (when pressed
          (let [p (str (boolean (pressed state)))]
            (when (not= (.getAttribute input "aria-pressed") p) (.setAttribute input "aria-pressed" p))))
        (when enabled
          (let [d (not (enabled state))]
            (when (not= (.-disabled input) d) (set! (.-disabled input) d)))))
      (when (and input (not= kind :button))
        (when max
          (let [m (str (max state))]
            (when (not= (.-max input) m) (set! (.-max input) m))))
        (case kind
          :checkbox (when (not= (.-checked input) (boolean v))
                      (set! (.-checked input) (boolean v)))
          ;; a range snaps to its step: only a value off by more than half a
          ;; step needs moving
          :range (when (> (js/Math.abs (- (js/parseFloat (.-value input)) v)) (/ step 2))
                   (set! (.-value input) (str v)))
          (when (not= (.-value input) (str v))
            (set! (.-value input) (str v))))
        (when-let [^js out (js/document.getElementById (str id "-value"))]
          (let [s (if show (show v) "")]
            (when (not= (.-textContent out) s) (set! (.-textContent out) s))))))))

(defn hud-text
  "The HUD for `state` and frame statistics `stats`: `:fps`, and in
  milliseconds per frame `:ms` (all), `:cast-ms` (the method's cast),
  `:draw-ms` (drawing and blit); `:error-px` the meter's worst column-height
  error against DDA, pixels, `:error-texels` its worst texture-coordinate
  error, texels; when given, `:thing-px` the things' pixels the method's
  wall depths draw differently from the reference's (raycaster.render.meter/
  thing-pixels!), `:scale` the render scale drawn at (percent),
  `:threads` how many threads drew, `:main-ms` the main thread's share of a
  frame; `:still?` when the view has not changed for a while (it is not
  redrawn: the timings are the last drawn frames'); for a method with
  `:frame-stats` (raycaster.cast.registry), the
  rays its last frame walked and filled. The settings' words come from
  their schema entries' `:hud` (raycaster.settings). Two lines, and a
  third (raycaster.state/door-hint) while the player faces a closed door
  within reach."
  [state {:keys [fps ms cast-ms draw-ms error-px error-texels thing-px main-ms still?] :as stats}]
  ;; a still view is not redrawn: its timings are the last drawn frames'
  (str (str/join "  " (into (if still?
                              ["still (not redrawn)" (str "last " (.toFixed ms 1) " ms")]
                              [(str (.toFixed fps 0) " fps") (str (.toFixed ms 1) " ms")])
                            (keep (fn [{:keys [hud]}] (when hud (hud state stats))))
                            settings/settings))
       "\n"
       "cast " (.toFixed cast-ms 2) " ms  "
       ;; a method that walks fewer rays than it answers (its registry
       ;; entry's :frame-stats, the last frame cast) says how many
       (when-let [f (:frame-stats (registry/by-id (:method state)))]
         (let [{:keys [walked filled]} (f)] (str "walked " walked " filled " filled "  ")))
       "draw " (.toFixed draw-ms 2) " ms  "
       (when main-ms (str "main " (.toFixed main-ms 2) " ms  "))
       "error vs " (name registry/meter-reference) " " (.toFixed error-px 1) " px " (.toFixed (or error-texels 0) 2) " texels"
       (when thing-px (str ", things " (js/Math.round thing-px) " px"))
       ;; a third line only while the player faces a closed door within reach
       (when-let [hint (state/door-hint state)] (str "\n" hint))))
