(ns raycaster.page.explain
  "The explain mode on the page: the explained ray's walk (recast only
  when what it depends on changes), the top-down view drawn from it
  (raycaster.explain's scene, raycaster.render.topdown's pixels), the step's words
  and the panel shown or hidden."
  (:require [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.explain :as explain]
            [raycaster.page.core :as core]
            [raycaster.render.pixels :as pixels]
            [raycaster.state.explain :as explain-state]
            [raycaster.render.topdown :as topdown]
            [raycaster.world :as world]))

;; the explain view: the step recorder, the explained walk and its key, the
;; top-down framebuffer, ImageData and layout, the step text's key
(defonce explain-view (atom {:rec nil :walk nil :walk-key nil :tfb nil :timage nil :topdown nil :text-key nil}))

(defn show-explain!
  "Shows or hides the explain panel (and widens the page for it)."
  [on?]
  (let [^js panel (js/document.getElementById "explain")]
    (when (= on? (.-hidden panel))
      (set! (.-hidden panel) (not on?))
      (.toggle (.-classList (js/document.querySelector "main")) "explaining" on?))))

(defn recorder
  "The explain mode's step recorder, made once: room for 32768 steps (a
  march with a fine step on a big map may take more; those are counted,
  not stored)."
  []
  (or (:rec @explain-view)
      (let [r (cast/step-buffer 32768)] (swap! explain-view assoc :rec r) r)))

(defn explained-walk
  "The walk of the explained ray of state `s` for this frame's `rays`,
  recast only when the map, the ray, the method or the step changed."
  [s rays]
  (let [ray (explain/ray-of s rays)
        k [(world/cast-grid (:world s) (:grid s)) (:origin ray) (:dir ray) (:column ray) (:method s) (:step s)]]
    (if (= k (:walk-key @explain-view))
      (:walk @explain-view)
      (let [w (explain/walk (first k) ray s (recorder))]
        (core/counted! :explain-steps (:count w))
        (swap! explain-view assoc :walk w :walk-key k)
        w))))

(defn view-key
  "What the explain mode's pictures of state `s` are drawn from beyond the
  frame's plan: the explain state but its note (the ray, the shown step,
  the trace's count, play), the top-down zoom and the top-down canvas's
  size in CSS pixels. A frame whose plan and key equal those of the picture
  shown draws nothing again."
  [s]
  (let [^js canvas (js/document.getElementById "topdown")]
    [(dissoc (:explain s) :note) (:zoom s)
     (.-clientWidth canvas) (.-clientHeight canvas) js/window.devicePixelRatio]))

(defn show-step-text!
  "Writes the words of walk `w` (raycaster.explain) at the shown step of
  state `s` into #step-text, with the explain mode's note and, for a method
  that fills columns without walking them, whether the explained column
  was walked; the DOM is touched only when the words change."
  [s w]
  (let [k (explain-state/shown-step s)
        column (get-in w [:ray :column])
        walked (when-let [f (and column (:walked-columns (registry/method (:method s))))]
                 (explain/walked-note (:method s) (aget (f) column)))
        note (some->> [(get-in s [:explain :note]) walked] (remove nil?) seq (str/join "\n"))]
    (when (not= [w k note] (:text-key @explain-view))
      (swap! explain-view assoc :text-key [w k note])
      (set! (.-textContent (js/document.getElementById "step-text")) (explain/step-text w k note)))))

(defn show-still!
  "A still frame of the explain mode (its pictures kept): only the step's
  words follow state `s` (a search's progress note changes them)."
  [s]
  (show-step-text! s (:walk @explain-view)))

(defn draw-topdown!
  "Draws the top-down view of state `s` and walk `w` (raycaster.explain)
  at the shown step into its canvas, and keeps its layout for the pointer
  handlers; the step's words go into #step-text."
  [s w]
  (let [^js canvas (js/document.getElementById "topdown")
        [tw th] (core/fit-canvas! canvas)
        {:keys [^pixels/Framebuffer tfb timage]} @explain-view
        [tfb timage] (if (and tfb (= tw (.-width tfb)) (= th (.-height tfb)))
                       [tfb timage]
                       (let [fb (pixels/framebuffer tw th)] [fb (js/ImageData. (.-bytes fb) tw th)]))
        k (explain-state/shown-step s)
        g (world/cast-grid (:world s) (:grid s))
        l (topdown/layout tw th g (explain/focus s w k) (:zoom s))]
    (topdown/draw! tfb l g (explain/scene s w k))
    (core/counted! :topdown-pixels (* tw th))
    (.putImageData (.getContext canvas "2d") timage 0 0)
    (swap! explain-view assoc :tfb tfb :timage timage :topdown l)
    (show-step-text! s w)))
