(ns raycaster.worker-test
  "The worker's handler, run in place: what it draws from a strip message
  is the whole frame's strip, and its first message gives it the page's
  textures (the page's e2e test runs the real workers)."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer-macros [deftest is testing]]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.parallel :as parallel]
            [raycaster.render.frame :as frame]
            [raycaster.render.frames :refer [room]]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.texture :as tex]
            [raycaster.render.view :as view]
            [raycaster.state :as state]
            [raycaster.things :as things]
            [raycaster.worker :as worker]))

(deftest a-strip-message-draws-the-frames-columns
  (let [w 77 h 45 n 30
        cam {:pos [1.5 2.5] :angle -10 :fov 80}
        rays (cast/ray-buffer n)
        cols (cast/ray-buffer w)
        _ (camera/cast-view! rays room cam :plane (cast/check-options {:method :dda}))
        _ (camera/aim! cols cam :plane)
        style (assoc (state/view-style (state/initial-state) [1.5 2.5]) :columns cols)
        wrong (doto (js/Uint8Array. n) (aset 3 1))
        ;; faces' record of walked (1) and filled (2) rays, as the explain mode marks them
        walked (doto (js/Uint8Array. n) (aset 0 1) (.fill 2 1 9) (aset 9 1) (aset 20 1) (.fill 2 21 30))
        marks {:wrong wrong :mark 12 :walked walked}
        ^pixels/Framebuffer whole (frame/draw! (pixels/framebuffer w h) rays style marks)
        mr (frame/ray-message rays cols)
        ms (frame/style-message style)]
    (each [[i [x0 sw :as part]] (map-indexed vector (frame/split w 3))]
      (testing (str "strip " i ", columns " x0 " + " sw)
        (each [buf [nil (js/ArrayBuffer. (pixels/strip-bytes sw h))]]
          (let [^js r (worker/draw-message! (parallel/strip-message 7 w h part mr ms marks buf 0))
                px (js/Uint32Array. (.-buf r) 0 (* sw h))]
            (is (= 7 (.-id r)))
            (is (= [x0 sw h] [(.-x0 r) (.-w r) (.-h r)]))
            (is (= (vec (for [y (range h) x (range x0 (+ x0 sw))] (aget (.-pixels whole) (+ (* y w) x))))
                   (vec px)))))))
    (testing "a shared buffer at an offset: the reply carries no buffer"
      (when (exists? js/SharedArrayBuffer)
        (let [[x0 sw :as part] (second (frame/split w 3))
              off (pixels/strip-bytes 10 h)
              sab (js/SharedArrayBuffer. (+ off (pixels/strip-bytes sw h)))
              ^js r (worker/draw-message! (parallel/strip-message 8 w h part mr ms {} sab off))
              px (js/Uint32Array. sab off (* sw h))
              ^pixels/Framebuffer ref (frame/draw! (pixels/framebuffer w h) rays style {})]
          (is (nil? (.-buf r)))
          (is (= (vec (for [y (range h) x (range x0 (+ x0 sw))] (aget (.-pixels ref) (+ (* y w) x))))
                 (vec px))))))))

(deftest the-first-message-gives-the-worker-the-page's-textures
  (let [before @view/textures
        before-things @things/textures
        ^js m (parallel/textures-message)
        ;; posting copies: a copy of each array, as the worker receives them
        copy (fn [^js a] (.slice a))
        ^js got #js {:textures (.map (.-textures m) copy) :things (copy (.-things m))}]
    (try
      (is (true? (.-ready (worker/adopt-message! got))) "the worker answers ready")
      (let [^tex/TextureSet ts @view/textures]
        (is (not (identical? before ts)) "the worker draws with the set it was sent")
        (is (= (vec (.-atlas ^tex/TextureSet before)) (vec (.-atlas ts))))
        (is (= (vec (.-signed-floor ^tex/TextureSet before)) (vec (.-signed-floor ts)))
            "its signed views are of the arrays it was sent")
        (is (identical? (.-buffer (.-ceiling ts)) (.-buffer (.-signed-ceiling ts))))
        (is (identical? (.-things got) @things/textures)))
      (finally
        (view/adopt-textures! before)
        (things/adopt-textures! before-things)))))
