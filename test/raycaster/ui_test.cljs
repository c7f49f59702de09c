(ns raycaster.ui-test
  "The pure half of the UI: the controls' updaters and the HUD text (the DOM
  half is covered end to end)."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [async deftest is testing]]
            [clojure.string :as str]
            [raycaster.state :as state]
            [raycaster.ui :as ui]))

(def s0 (state/initial-state))

(defn- control [id] (first (filter #(= id (:id %)) ui/controls)))

(defn- set-control [s id value] ((:update (control id)) s value))

(deftest controls-go-through-clamping-updaters
  (is (= 170 (:fov (set-control s0 "fov" "999"))))
  (is (= 20 (:fov (set-control s0 "fov" "-5"))))
  (is (= (:fov s0) (:fov (set-control s0 "fov" "wide"))) "text that is not a number changes nothing")
  (is (= 16 (:rays (set-control s0 "rays" "3"))))
  (is (= :march (:method (set-control s0 "method" "march"))))
  (is (= :dda (:method (set-control s0 "method" "warp"))))
  (is (= 0.25 (:step (set-control s0 "step" "0.25"))))
  (is (= 0.35 (:sensitivity (set-control s0 "sensitivity" "0.35"))))
  (is (= 1 (:sensitivity (set-control s0 "sensitivity" "7"))))
  (is (= :fisheye (:projection (set-control s0 "projection" "fisheye"))))
  (is (false? (:fog? (set-control s0 "fog" false))))
  (is (= "maze" (:map-name (set-control s0 "map" "maze"))))
  (is (false? (:textures? (set-control s0 "textures" false))))
  (is (= :flat (:floor (set-control s0 "floor" "flat"))))
  (is (= :textured (:floor (set-control s0 "floor" "shiny"))) "an unknown floor mode changes nothing"))

(deftest textures-are-on-by-default-and-keys-toggle-them
  (is (and (:textures? s0) (= :textured (:floor s0))) "the page starts textured")
  (let [t (ui/key-toggles "KeyT") g (ui/key-toggles "KeyG")]
    (is (false? (:textures? (t s0))))
    (is (true? (:textures? (t (t s0)))))
    (is (= :flat (:floor (g s0))))
    (is (= :textured (:floor (g (g s0))))))
  (testing "the render style follows the switches"
    (is (= {:fog-distance 24 :fog [40 42 52] :textured-walls? true :textured-floor? true :origin [1 2]}
           (state/view-style s0 [1 2])))
    (is (= {:fog-distance nil :fog [40 42 52] :textured-walls? false :textured-floor? false :origin [1 2]}
           (state/view-style (-> s0 state/toggle-textures state/toggle-floor (assoc :fog? false)) [1 2])))))

(deftest every-option-a-control-offers-is-accepted
  (each [{:keys [id kind options value]} ui/controls
          :when (= kind :select)
          o options]
    (is (= o (str (value (set-control s0 id o)))) (str id " " o))))

(deftest the-slider-ranges-are-the-state-limits
  (is (= (first (:fov state/limits)) (:min (control "fov"))))
  (is (= (second (:fov state/limits)) ((:max (control "fov")) s0)))
  (is (= 300 ((:max (control "rays")) (state/set-max-rays s0 300))))
  (is (= 300 ((:value (control "rays")) (-> s0 (state/set-rays 1000) (state/set-max-rays 300)))) "the slider shows the count cast"))

(deftest hud-names-method-projection-and-timings
  (let [stats {:fps 59.6 :ms 3.21 :cast-ms 0.42 :draw-ms 1.5 :error-px 2.25}
        [line1 line2] (str/split-lines (ui/hud-text (-> s0 (state/set-method :march) (state/set-step 0.1)) stats))]
    (is (= "60 fps  3.2 ms  FOV 66°  256 rays  march  step 0.1  fan  textured  floor textured" line1))
    (is (= "cast 0.42 ms  draw 1.50 ms  error vs dda 2.3 px 0.00 texels" line2)))
  (testing "the HUD names what is switched on, and the texel error"
    (let [[line1 line2] (str/split-lines (ui/hud-text (-> s0 state/toggle-textures state/toggle-floor)
                                                      {:fps 1 :ms 1 :cast-ms 0 :draw-ms 0 :error-px 0
                                                       :error-texels 12.5}))]
      (is (str/ends-with? line1 "fan  flat  floor flat"))
      (is (str/ends-with? line2 "error vs dda 0.0 px 12.50 texels"))))
  (is (str/ends-with? (ui/hud-text s0 {:fps 1 :ms 1 :cast-ms 0 :draw-ms 0 :error-px 0 :thing-px 37.2}) "texels, things 37 px")
      "the things' wrong pixels, when the frame measured them")
  (is (not (str/includes? (ui/hud-text s0 {:fps 1 :ms 1 :cast-ms 0 :draw-ms 0 :error-px 0}) "step"))
      "the march step shows only for the march")
  (testing "a still view says so in place of the frame rate"
    (let [[line1] (str/split-lines (ui/hud-text s0 {:fps 0 :ms 3 :cast-ms 0 :draw-ms 0 :error-px 0 :still? true}))]
      (is (str/starts-with? line1 "still (not redrawn)  last 3.0 ms"))
      (is (not (str/includes? line1 "fps"))))))

(deftest a-file-is-read-a-piece-at-a-time
  (async done
    ;; edge case: a two-byte character (e acute) across the end of the
    ;; first 1 MiB piece, and a file of more than two pieces
    (let [text (str (apply str (repeat (dec (* 1024 1024)) "#")) "\u00e9" (apply str (repeat (* 1100 1024) ".")) "\n")]
      (-> (ui/read-text (js/Blob. #js [text]))
          (.then (fn [t] (is (= text t) "the text is whole")))
          (.then (fn [_] (ui/read-text (js/Blob. #js []))))
          (.then (fn [t] (is (= "" t) "edge case: an empty file")))
          (.catch (fn [e] (is false (str e))))
          (.finally done)))))

(deftest hud-names-scale-and-threads
  (let [stats {:fps 60 :ms 3 :cast-ms 0.1 :draw-ms 2 :error-px 0 :scale 60 :threads 2 :main-ms 0.75}
        [line1 line2] (str/split-lines (ui/hud-text s0 stats))]
    (is (str/ends-with? line1 "floor textured  scale 60% auto  2 threads"))
    (is (str/includes? line2 "draw 2.00 ms  main 0.75 ms  error"))
    (testing "a fixed scale, one thread"
      (is (str/ends-with? (first (str/split-lines (ui/hud-text (state/set-scale s0 50)
                                                               (assoc stats :scale 50 :threads 1))))
                          "scale 50%  1 thread")))))
