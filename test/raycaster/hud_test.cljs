(ns raycaster.hud-test
  (:require [cljs.test :refer [deftest is testing]]
            [raycaster.hud :as hud]))

(defn- run-frames
  "Statistics after frames at times ts0, ts0+dt, ... (n of them)."
  [st ts0 dt n]
  (reduce (fn [st k] (hud/add-frame st (+ ts0 (* k dt)) {:ms 2 :error-px 0 :error-texels 0}))
          st (range n)))

(deftest sixty-frames-a-second-read-as-sixty
  (let [st (run-frames hud/empty-stats 0 (/ 1000 60) 80)]
    (is (< 55 (get-in st [:shown :fps]) 65))
    (is (= 2 (get-in st [:shown :ms])))))

(defn- shown-fps
  "The fps shown after each of n frames from ts0, dt apart."
  [st ts0 dt n]
  (rest (map #(get-in % [:shown :fps])
             (reductions (fn [st k] (hud/add-frame st (+ ts0 (* k dt)) {:ms 2 :error-px 0 :error-texels 0}))
                         st (range n)))))

(deftest a-hidden-tab-slows-the-counter-unless-it-restarts
  (let [st (run-frames hud/empty-stats 0 (/ 1000 60) 40)
        ;; the tab was hidden for 10 s: no frames, then it is visible again
        back 10660]
    (testing "edge case: without a restart the hidden time counts in the window"
      (is (some #(< % 10) (shown-fps st back (/ 1000 60) 80))))
    (testing "restarted at the visibilitychange, every shown value is the real rate"
      (is (every? #(< 55 % 65) (shown-fps (hud/restart st back) back (/ 1000 60) 80))))))

(deftest restart-keeps-the-shown-values
  (let [st (run-frames hud/empty-stats 0 (/ 1000 60) 40)]
    (is (= (:shown st) (:shown (hud/restart st 99999))))
    (is (= 0 (:frames (hud/restart st 99999))))))

(deftest windows-count-the-renewals
  (testing "80 frames at 60 fps span 1.3 s: the averages were renewed twice (at 500 and 1000 ms)"
    (is (= 2 (:windows (run-frames hud/empty-stats 0 (/ 1000 60) 80)))))
  (testing "no frame, no window"
    (is (= 0 (:windows hud/empty-stats)))))

(deftest still-frames-keep-the-last-drawn-figures
  (let [drawn (run-frames hud/empty-stats 0 (/ 1000 60) 40)
        w0 (:windows drawn)
        ;; then a still view: 100 callbacks that draw nothing
        still (reduce (fn [st k] (hud/add-still st (+ 700 (* k (/ 1000 60))))) drawn (range 100))]
    (testing "the windows go on renewing, so the HUD says the view is still"
      (is (> (:windows still) w0))
      (is (true? (get-in still [:shown :still?])))
      (is (= 0 (get-in still [:shown :fps]))))
    (testing "the last drawn frames' timings stay shown"
      (is (= 2 (get-in still [:shown :ms]))))
    (testing "a drawn frame after a still spell counts as drawn again"
      (let [again (run-frames still 3000 (/ 1000 60) 40)]
        (is (false? (get-in again [:shown :still?])))
        (is (pos? (get-in again [:shown :fps])))))
    (testing "a window with drawn and still frames shows the drawn frames' averages"
      (let [mixed (-> hud/empty-stats (hud/add-frame 600 {:ms 1}) ; ends the first window
                      (hud/add-frame 700 {:ms 4}) (hud/add-still 800)
                      (hud/add-frame 900 {:ms 6}) (hud/add-still 1200))]
        (is (= 5 (get-in mixed [:shown :ms])))
        (is (false? (get-in mixed [:shown :still?])))))
    (testing "a window a still frame ends shows the last drawn frame's scale and threads, never a mean"
      (let [mixed (-> hud/empty-stats (hud/add-frame 600 {:ms 1 :threads 1 :scale 100})
                      (hud/add-frame 700 {:ms 4 :threads 1 :scale 100})
                      (hud/add-frame 900 {:ms 6 :threads 2 :scale 50}) (hud/add-still 1200))]
        (is (= 2 (get-in mixed [:shown :threads])))
        (is (= 50 (get-in mixed [:shown :scale])))))))
