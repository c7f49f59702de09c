(ns raycaster.png-bench
  "`npm run bench:png`: the CLI's PNG encoder, pngjs, against the small
  encoder this project used to write by hand (raycaster.png, kept only as
  this benchmark's baseline), on the frames `render` writes. Every encoded
  file is decoded again with pngjs and compared with the frame, so a wrong
  encoder cannot win. Prints a table and writes bench/results/png.json."
  (:require [clojure.string :as str]
            [raycaster.camera :as camera]
            [raycaster.cast :as cast]
            [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.png :as png]
            [raycaster.render.minimap :as minimap]
            [raycaster.render.pixels :as pixels]
            [raycaster.render.view :as view]))

(def ^js PNG (.-PNG (js/require "pngjs")))
(def ^js zlib (js/require "zlib"))
(def ^js fs (js/require "fs"))

(defn- frame
  "The RGBA bytes of the view `render` draws of built-in map `map-name`
  from its start, `w` x `h` pixels, a ray per column."
  [map-name w h minimap?]
  (let [g (grid/parse (maps/text map-name) map-name)
        pos (grid/start-position g)
        fb (pixels/framebuffer w h)
        rays (cast/ray-buffer w)]
    (camera/cast-view! rays g {:pos pos :angle 30 :fov 66} :fan
                       (cast/check-options {:method :dda :step 0.01 :max-distance js/Infinity}))
    (view/draw-view! fb rays)
    (when minimap? (minimap/draw-minimap! fb g rays pos))
    (.-bytes ^pixels/Framebuffer fb)))

(def frames
  "The frames measured: the CLI's default size, a Full-HD one, one with the minimap."
  [{:name "courtyard 640x400" :map "courtyard" :w 640 :h 400 :minimap? false}
   {:name "maze 640x400 + minimap" :map "maze" :w 640 :h 400 :minimap? true}
   {:name "courtyard 1920x1080" :map "courtyard" :w 1920 :h 1080 :minimap? false}])

(defn- pngjs-encoder [options]
  (fn [w h ^js bytes]
    (let [^js img (PNG. #js {:width w :height h})]
      (.set (.-data img) bytes)
      (.write (.-sync PNG) img options))))

(def encoders
  "name -> (fn [w h rgba] file bytes)."
  [["pngjs, filter None, zlib level 6 (the CLI's)"
    (pngjs-encoder #js {:colorType 6 :inputColorType 6 :bitDepth 8 :filterType 0
                        :deflateLevel 6 :deflateStrategy 0})]
   ["pngjs, filter None, its zlib defaults (level 9, RLE)"
    (pngjs-encoder #js {:colorType 6 :inputColorType 6 :bitDepth 8 :filterType 0})]
   ["pngjs, adaptive filters, zlib level 6"
    (pngjs-encoder #js {:colorType 6 :inputColorType 6 :bitDepth 8 :deflateLevel 6 :deflateStrategy 0})]
   ["pngjs, all its defaults" (pngjs-encoder #js {:colorType 6 :inputColorType 6 :bitDepth 8})]
   ["hand-written raycaster.png" (fn [w h bytes] (png/encode w h bytes #(.deflateSync zlib %)))]])

(defn- now [] (js/Number (/ (js/process.hrtime.bigint) (js/BigInt 1000))))

(defn- median [xs] (let [v (vec (sort xs))] (nth v (quot (count v) 2))))

(defn- measure
  "Median milliseconds of `f` over at least 5 runs and about 1.5 s, after 2 warm-up runs."
  [f]
  (dotimes [_ 2] (f))
  (loop [times [] spent 0]
    (if (and (>= (count times) 5) (> spent 1.5e6))
      (/ (median times) 1000)
      (let [t0 (now) _ (f) dt (- (now) t0)]
        (recur (conj times dt) (+ spent dt))))))

(defn- same-picture? [file w h ^js rgba]
  (let [^js img (.read (.-sync PNG) (js/Buffer.from file))]
    (and (= w (.-width img)) (= h (.-height img))
         (= 0 (.compare (js/Buffer.from (.-data img)) (js/Buffer.from (.-buffer rgba) (.-byteOffset rgba) (.-length rgba)))))))

(defn -main []
  (let [rows (vec (for [{:keys [name map w h minimap?]} frames
                        :let [rgba (frame map w h minimap?)]
                        [enc f] encoders]
                    (let [file (f w h rgba)]
                      (when-not (same-picture? file w h rgba)
                        (throw (js/Error. (str enc " wrote a different picture for " name))))
                      {:frame name :encoder enc :ms (measure #(f w h rgba)) :bytes (.-length file)})))]
    (println "| frame | encoder | ms per frame (median) | bytes |")
    (println "|---|---|---|---|")
    (doseq [{:keys [frame encoder ms bytes]} rows]
      (println (str "| " frame " | " encoder " | " (.toFixed ms 2) " | " bytes " |")))
    (.mkdirSync fs "bench/results" #js {:recursive true})
    (.writeFileSync fs "bench/results/png.json"
                    (str (js/JSON.stringify (clj->js {:node js/process.version :rows rows}) nil 1) "\n"))
    (println "\nwritten to bench/results/png.json")))

(set! *main-cli-fn* -main)
