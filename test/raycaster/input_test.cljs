(ns raycaster.input-test
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.test.check :as tc]
            [clojure.test.check.generators :as gen]
            [clojure.test.check.properties :as prop]
            [raycaster.input :as input]
            [raycaster.player :as player]
            [raycaster.state :as state]
            [raycaster.test-util :as u :refer [delta= each]]))

(def dead (:dead-zone input/stick))
(def radius (:radius input/stick))

(defn- len [[a b]] (js/Math.hypot a b))

(deftest stick-vector-dead-zone-and-cap
  (testing "inside the dead zone nothing moves (edge: exactly on it)"
    (is (= [0 0] (input/stick-vector 0 0)))
    (is (= [0 0] (input/stick-vector 3 -4)))
    (is (= [0 0] (input/stick-vector 0 (- dead)))))
  (testing "dragging up walks forward, right strafes right"
    (let [[f s] (input/stick-vector 0 (- radius))]
      (is (delta= 1 f))
      (is (delta= 0 s)))
    (let [[f s] (input/stick-vector radius 0)]
      (is (delta= 0 f))
      (is (delta= 1 s)))
    (let [[f _] (input/stick-vector 0 radius)]
      (is (delta= -1 f) "dragging down walks back")))
  (testing "speed grows linearly from the dead zone to the radius"
    (let [mid (/ (+ dead radius) 2)]
      (is (delta= 0.5 (len (input/stick-vector 0 (- mid)))))))
  (testing "beyond the radius the length is capped at 1 and the direction kept"
    (let [[f s] (input/stick-vector 3000 -4000)]
      (is (delta= 1 (len [f s])))
      (is (delta= 0.8 f))
      (is (delta= 0.6 s))))
  (testing "non-finite drags do not move"
    (is (= [0 0] (input/stick-vector js/NaN js/Infinity)))))

(deftest stick-vector-never-longer-than-one
  ;; seeded, so a run is repeatable; the seed is printed on failure
  (let [d (gen/double* {:min -1e6 :max 1e6 :NaN? false})
        r (tc/quick-check 300 (prop/for-all [dx d dy d]
                                (<= (len (input/stick-vector dx dy)) (+ 1 1e-12)))
                          :seed 20261213)]
    (is (:pass? r) (pr-str (select-keys r [:seed :fail :shrunk])))))

(deftest mouse-movement-to-turn
  (is (delta= 20 (input/turn-degrees 100 0.2)))
  (is (delta= -7.5 (input/turn-degrees -50 0.15)) "left is negative")
  (is (= 0 (input/turn-degrees js/NaN 0.2)))
  (is (delta= 30 (:turn (input/intents (-> input/empty-input (input/look 40) (input/look 20)) 0.5)))
      "movements under pointer lock add up"))

(def width 400)

(deftest pointers-to-intents
  (testing "a touch on the left half is the stick, its drag a move vector"
    (let [in (-> input/empty-input (input/press 1 :touch 100 200 width) (input/drag 1 100 140))
          {:keys [turn move]} (input/intents in 0.2)]
      (is (= 0 turn))
      (is (delta= 1 (first move)))))
  (testing "a touch on the right half turns by its horizontal movement"
    (let [in (-> input/empty-input (input/press 2 :touch 300 200 width)
                 (input/drag 2 330 180) (input/drag 2 350 260))]
      (is (delta= 10 (:turn (input/intents in 0.2))))
      (is (= [0 0] (:move (input/intents in 0.2))) "a turning finger does not walk")))
  (testing "a mouse drag turns on either half (the fallback without pointer lock)"
    (let [in (-> input/empty-input (input/press 1 :mouse 50 50 width) (input/drag 1 10 50))]
      (is (delta= -8 (:turn (input/intents in 0.2))))))
  (testing "two fingers at once: walk and turn together"
    (let [in (-> input/empty-input
                 (input/press 1 :touch 100 200 width) (input/press 2 :touch 300 200 width)
                 (input/drag 1 100 140) (input/drag 2 350 200))
          {:keys [turn move]} (input/intents in 0.2)]
      (is (delta= 10 turn))
      (is (delta= 1 (first move)))))
  (testing "consume spends the turn; the held stick keeps walking"
    (let [in (-> input/empty-input
                 (input/press 1 :touch 100 200 width) (input/press 2 :touch 300 200 width)
                 (input/drag 1 100 140) (input/drag 2 350 200) input/consume)]
      (is (= 0 (:turn (input/intents in 0.2))))
      (is (delta= 1 (first (:move (input/intents in 0.2)))))))
  (testing "released and unknown pointers do nothing (edge: a move with no press)"
    (let [in (-> input/empty-input (input/press 1 :touch 100 200 width) (input/release 1)
                 (input/drag 1 300 0) (input/drag 7 500 0))]
      (is (= {:turn 0 :move [0 0] :use? false} (input/intents in 0.2)))))
  (testing "losing focus releases every pointer"
    (let [in (-> input/empty-input (input/press 1 :touch 100 200 width) (input/drag 1 100 100)
                 input/release-all)]
      (is (= [0 0] (:move (input/intents in 0.2)))))))

(def corridor
  (u/grid "#######"
          "#.....#"
          "#######"))

(def s0 (state/initial-state))

(defn- at [x y angle]
  (assoc s0 :grid corridor :player {:pos [x y] :angle angle}))

(defn- dist [s1 s2]
  (let [[x1 y1] (get-in s1 [:player :pos]) [x2 y2] (get-in s2 [:player :pos])]
    (js/Math.hypot (- x2 x1) (- y2 y1))))

(deftest tick-with-pointer-intents
  (testing "a turn of N pixels at sensitivity s turns N*s degrees"
    (each [[n s] [[100 0.2] [-37 0.35] [900 1]]]
      (let [st (state/set-sensitivity (at 2.5 1.5 10) s)
            in (input/look input/empty-input n)
            st' (state/tick st (merge {:dt 0.016} (input/intents in (:sensitivity st))))]
        (is (delta= (mod (+ 10 (* n s)) 360) (get-in st' [:player :angle])) (str n " px at " s)))))
  (testing "the turn does not depend on the frame time (edge: dt 0)"
    (is (delta= 30 (get-in (state/tick (at 2.5 1.5 0) {:dt 0 :turn 30}) [:player :angle]))))
  (testing "a capped stick never moves faster than walking speed"
    (let [st (at 2.5 1.5 0)
          far (input/intents (-> input/empty-input (input/press 1 :touch 10 10 width)
                                 (input/drag 1 5000 -9000)) 0.2)
          st' (state/tick st (merge {:dt 0.1} far))]
      (is (<= (dist st st') (+ (* 0.1 (:move state/speeds)) 1e-12)))
      (is (> (dist st st') 0.2) "but it does move"))
    (let [st (at 2.5 1.5 0)
          st' (state/tick st {:dt 0.1 :move [30 40]})]
      (is (delta= (* 0.1 (:move state/speeds)) (dist st st')) "tick shortens a vector longer than 1")))
  (testing "the stick walks along the view direction"
    (let [st' (state/tick (at 2.5 1.5 0) {:dt 0.1 :move [0.5 0]})]
      (is (delta= 2.65 (first (get-in st' [:player :pos]))))
      (is (delta= 1.5 (second (get-in st' [:player :pos]))))))
  (testing "stick and keys together are still capped at full speed per axis"
    (let [st' (state/tick (at 2.5 1.5 0) {:dt 0.1 :keys #{:forward} :move [1 0]})]
      (is (delta= 2.8 (first (get-in st' [:player :pos]))))))
  (testing "walls still block a stick walk"
    (let [s (nth (iterate #(state/tick % {:dt 0.1 :move [1 0]}) (at 2.5 1.5 0)) 50)
          [x y] (get-in s [:player :pos])]
      (is (<= x (- 6 player/radius)))
      (is (> x 5.5))
      (is (delta= 1.5 y)))
    (let [s (nth (iterate #(state/tick % {:dt 0.1 :move [0 1]}) (at 2.5 1.5 0)) 50)]
      (is (<= (second (get-in s [:player :pos])) (- 2 player/radius)) "strafing into the south wall")))
  (testing "non-finite intents change nothing"
    (let [st (at 2.5 1.5 0)
          st' (state/tick st {:dt 0.1 :turn js/NaN :move [js/NaN js/Infinity]})]
      (is (= (:player st) (:player st'))))))

(deftest sensitivity-is-clamped
  (is (= 0.05 (:sensitivity (state/set-sensitivity s0 0))))
  (is (= 1 (:sensitivity (state/set-sensitivity s0 50))))
  (is (= 0.4 (:sensitivity (state/set-sensitivity s0 0.4))))
  (is (= (:sensitivity s0) (:sensitivity (state/set-sensitivity s0 js/NaN)))))

(deftest keys-go-to-the-page-unless-a-control-was-reached-with-the-keyboard
  (testing "nothing focused, or the view: every key is the page's"
    (each [c ["ArrowRight" "KeyT" "KeyX" "Space"]] (is (= :page (input/key-goes-to c nil)) c)))
  (testing "a control clicked or touched: arrows turn, letters act (the slider does not move)"
    (each [c ["ArrowRight" "ArrowLeft" "ArrowUp" "KeyT" "KeyX" "KeyF" "Home"]]
      (is (= :page (input/key-goes-to c :pointer)) c)))
  (testing "a control reached with Tab keeps its own keys; the page's letters still act"
    (each [c ["ArrowRight" "ArrowLeft" "Home" "End" "Space" "Enter" "Tab"]]
      (is (= :control (input/key-goes-to c :keyboard)) c))
    (each [c ["KeyI" "KeyO" "KeyK" "KeyL" "KeyT" "KeyG" "KeyX" "KeyF" "KeyW" "Escape"]]
      (is (= :page (input/key-goes-to c :keyboard)) c)))
  (testing "a text field keeps every key but Escape"
    (is (= :control (input/key-goes-to "KeyT" :text)))
    (is (= :page (input/key-goes-to "Escape" :text)))))

(deftest a-short-still-touch-is-a-tap
  (let [width 400
        tapped (fn [in] (:use? (input/intents in 0.2)))]
    (testing "pressed and lifted within 300 ms, never moved: a tap (either half of the view)"
      (each [x [100 300]]
        (let [in (-> input/empty-input (input/press 1 :touch x 200 width 1000) (input/release 1 1100))]
          (is (true? (tapped in)) x)
          (is (= 1 (:taps in)))
          (is (false? (tapped (input/consume in))) "a tick spends it"))))
    (testing "edge: moving within the slop (8 px) is still a tap, past it is a drag"
      (is (true? (tapped (-> input/empty-input (input/press 1 :touch 100 200 width 0)
                             (input/drag 1 108 200) (input/release 1 50)))))
      (is (false? (tapped (-> input/empty-input (input/press 1 :touch 100 200 width 0)
                              (input/drag 1 106 207) (input/release 1 50)))) "9.2 px on a slant")
      (is (false? (tapped (-> input/empty-input (input/press 1 :touch 100 200 width 0)
                              (input/drag 1 140 200) (input/drag 1 100 200) (input/release 1 50))))
          "a drag that came back to its start"))
    (testing "held too long, lifted by a cancel, a mouse, an unknown pointer: no tap"
      (is (false? (tapped (-> input/empty-input (input/press 1 :touch 100 200 width 0) (input/release 1 300))))
          "edge: exactly 300 ms")
      (is (false? (tapped (-> input/empty-input (input/press 1 :touch 100 200 width 0) (input/release 1)))))
      (is (false? (tapped (-> input/empty-input (input/press 1 :mouse 100 200 width 0) (input/release 1 50)))))
      (is (false? (tapped (-> input/empty-input (input/release 9 50)))))
      (is (false? (tapped (-> input/empty-input (input/press 1 :touch 100 200 width 0) (input/release 1 js/NaN))))))
    (testing "a tap does not walk or turn"
      (let [in (-> input/empty-input (input/press 1 :touch 100 200 width 0) (input/release 1 50))]
        (is (= {:turn 0 :move [0 0] :use? true} (input/intents in 0.2)))))))
