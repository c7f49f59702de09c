(ns raycaster.page.input
  "The page's input: the keyboard (held keys, presses, the explain mode's
  and the view's switches, where a key goes when a control has the focus),
  the mouse and touches on the 3D view (raycaster.input's pointer model)
  and the map editor's presses on the minimap and the top-down view."
  (:require [raycaster.input :as input]
            [raycaster.lab.loader :as lab]
            [raycaster.page.core :as core :refer [app]]
            [raycaster.page.explain :as page-explain]
            [raycaster.render.minimap :as minimap]
            [raycaster.state :as state]
            [raycaster.state.editor :as editor]
            [raycaster.state.explain :as explain-state]
            [raycaster.ui :as ui]))

;; held keys, pointers on the view (raycaster.input), the map editor's press
;; on a canvas (nil, :minimap, :walls or {:origin p}), what focused the last
;; control and what the last input was (raycaster.input/key-goes-to)
(defonce held (atom #{}))
(defonce pointers (atom input/empty-input))
(defonce editor-press (atom nil))
(defonce focus-by (atom :keyboard))
(defonce ^:private last-input (atom :keyboard))

(def key-actions
  "KeyboardEvent.code to the action it holds down."
  {"KeyW" :forward "ArrowUp" :forward "KeyS" :back "ArrowDown" :back
   "KeyA" :left "ArrowLeft" :left "KeyD" :right "ArrowRight" :right
   "KeyZ" :strafe-left "KeyC" :strafe-right})

(def key-presses
  "KeyboardEvent.code to the action of `raycaster.state/press` each keydown
  (the keyboard's own repeat repeats it while the key is held): E and
  Space use the door faced."
  {"KeyE" :use "Space" :use "KeyI" :fov-wider "KeyO" :fov-narrower "KeyK" :rays-double "KeyL" :rays-halve})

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

(defn listen-editor!
  "Pointer input of the explain mode and the map editor. On the 3D view: in
  the explain mode hovering picks the explained column and a click pins it;
  otherwise a press on the minimap toggles a cell and dragging paints. On
  the top-down view: the `:ray` tool drags an origin and a direction, the
  `:walls` tool toggles and paints cells. Added before `listen-pointers!`:
  a press on the 3D view that this uses goes no further (no mouse look).
  `minimap-view` `(fn [canvas state])` is the minimap's view on the 3D
  canvas now (raycaster.page.frame/minimap-view)."
  [^js view ^js top minimap-view]
  (let [u-of (fn [^js e] (let [[x] (core/pixel-at view e)] (/ x (max 1 (.-width view)))))
        map-point (fn [^js e]
                    (when-let [{:keys [scale ox oy]} (:topdown @page-explain/explain-view)]
                      (let [[x y] (core/pixel-at top e)] [(/ (+ x ox) scale) (/ (+ y oy) scale)])))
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
                             (let [[x y] (core/pixel-at view e)]
                               ;; a touch edits only in the explicit editor mode
                               ;; (Edit walls): else it walks like the rest of its half
                               (when-let [[cx cy] (and (or (not= "touch" (.-pointerType e)) (:edit-walls? s))
                                                       (minimap/view-cell (minimap-view view s) x y))]
                                 (.stopImmediatePropagation e)
                                 (core/capture! view e)
                                 (reset! editor-press :minimap)
                                 (swap! app editor/toggle-cell cx cy)))))))
    (.addEventListener view "pointermove"
                       (fn [^js e]
                         (let [s @app]
                           (cond
                             (= :minimap @editor-press)
                             (let [[x y] (core/pixel-at view e)]
                               ;; a touch edits only in the explicit editor mode
                               ;; (Edit walls): else it walks like the rest of its half
                               (when-let [[cx cy] (and (or (not= "touch" (.-pointerType e)) (:edit-walls? s))
                                                       (minimap/view-cell (minimap-view view s) x y))]
                                 (swap! app editor/paint-cell cx cy)))
                             (:explain? s) (swap! app explain-state/explain-column (u-of e) false)))))
    (.addEventListener top "pointerdown"
                       (fn [^js e]
                         (when-let [[mx my :as p] (map-point e)]
                           (core/capture! top e)
                           (let [s @app]
                             (if (= :walls (:tool s))
                               (do (reset! editor-press :walls)
                                   (swap! app editor/toggle-cell (js/Math.floor mx) (js/Math.floor my)))
                               (let [d (or (get-in @page-explain/explain-view [:walk :ray :dir]) [1 0])]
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

(defn listen-pointers!
  "Mouse and touch on the canvas, fed to the `pointers` model: a click asks
  for pointer lock (mouse look; Esc gives it back); while it is not granted,
  dragging with a held button turns. Touches are captured so a finger that
  leaves the view keeps steering until it lifts."
  [^js canvas]
  (let [local (fn [^js e]
                (let [^js r (.getBoundingClientRect canvas)]
                  [(- (.-clientX e) (.-left r)) (- (.-clientY e) (.-top r)) (.-width r)]))
        lift (fn [^js e] (swap! pointers input/release (.-pointerId e)))
        ;; a finger lifted (not cancelled) may be a tap: raycaster.input/tap?
        up (fn [^js e] (swap! pointers input/release (.-pointerId e) (.-timeStamp e)))]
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
                           (swap! pointers input/press (.-pointerId e) kind x y w (.-timeStamp e)))))
    (.addEventListener canvas "pointermove"
                       (fn [^js e]
                         (if (and (= "mouse" (.-pointerType e)) (locked? canvas))
                           ;; under the lock only movementX counts: drop the drag, so
                           ;; leaving the lock mid-drag does not jump by a stale position
                           (swap! pointers #(-> % (input/look (.-movementX e))
                                                (input/release (.-pointerId e))))
                           (let [[x y] (local e)]
                             (swap! pointers input/drag (.-pointerId e) x y)))))
    (.addEventListener canvas "pointerup" up)
    (doseq [t ["pointercancel" "lostpointercapture"]]
      (.addEventListener canvas t lift))
    (js/addEventListener "blur" (fn [_] (swap! pointers input/release-all)))))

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

(defn toggle-fullscreen!
  "Puts the view (the stage: canvas, HUD, minimap) full screen, or leaves."
  []
  (if js/document.fullscreenElement
    (.catch (js/document.exitFullscreen) (fn [_] nil))
    (let [^js stage (js/document.querySelector ".stage")]
      (when (.-requestFullscreen stage)
        (.catch (.requestFullscreen stage) (fn [e] (swap! app assoc :error (str "Fullscreen refused: " (ex-message e)))))))))

(defn listen-keys!
  "The keyboard. A key goes to the page or to the focused control as
  raycaster.input/key-goes-to decides: after a click on a control the game
  keys act at once (and arrows do not move it); a control reached with Tab
  keeps its own keys; Esc gives the keys back to the view. `on-visible`
  is called when a hidden tab shows again."
  [on-visible]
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
                           (on-visible)))))
