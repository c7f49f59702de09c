(ns raycaster.hud
  "The HUD's frame statistics, pure: frame timings summed over a window
  and turned into averages every 500 ms of frame time. The page keeps one
  value of this shape (raycaster.page.frame) and feeds it each frame.")

(def empty-stats
  "Statistics before the first frame: no frames counted, averages zero."
  {:frames 0 :stats-ts 0 :acc {} :windows 0
   :shown {:fps 0 :ms 0 :cast-ms 0 :draw-ms 0 :error-px 0 :error-texels 0}})

(def window-ms
  "How often, in ms of frame time, the shown averages are renewed."
  500)

(defn add-frame
  "Statistics `st` with one more frame at time `ts` (ms, the frame's
  requestAnimationFrame time) and its timings `sample` (ms per stage, and
  `:error-px` `:error-texels` `:thing-px` `:scale` `:threads`, shown as the last
  frame's). Once `window-ms`
  has passed since the window began, `:shown` becomes the window's averages
  and `:fps` its frame rate (frames per second), `:windows` (how many
  windows have been shown) counts one more, and a new window begins."
  [{:keys [frames stats-ts acc windows] :as st} ts sample]
  (let [acc (merge-with + acc sample)
        n (inc frames)]
    (if (>= (- ts stats-ts) window-ms)
      (assoc st :frames 0 :stats-ts ts :acc {} :windows (inc (or windows 0))
             :shown (-> (update-vals acc #(/ % n))
                        (assoc :fps (/ (* 1000 n) (max 1 (- ts stats-ts)))
                               :error-px (:error-px sample)
                               :error-texels (:error-texels sample)
                               :thing-px (:thing-px sample)
                               ;; the render scale and the threads: the last frame's
                               :scale (:scale sample)
                               :threads (:threads sample)
                               :still? false)))
      (assoc st :frames n :acc acc))))

(defn add-still
  "Statistics `st` with one more still frame at time `ts` (ms): a frame
  whose picture did not change, so nothing was cast or drawn and nothing
  is timed. The window's clock runs on: a window of still frames only
  keeps the shown averages of the last drawn frames, with `:fps` 0 and
  `:still?` true (the HUD says the view is still); `:windows` counts it."
  [{:keys [frames stats-ts windows] :as st} ts]
  (if (>= (- ts stats-ts) window-ms)
    (if (pos? frames)
      ;; drawn frames in this window: its averages, as a drawn frame ends it
      (-> st
          (update :shown merge (update-vals (:acc st) #(/ % frames))
                  {:fps (/ (* 1000 frames) (max 1 (- ts stats-ts))) :still? false})
          (assoc :frames 0 :stats-ts ts :acc {} :windows (inc (or windows 0))))
      (-> st
          (update :shown assoc :fps 0 :still? true)
          (assoc :stats-ts ts :windows (inc (or windows 0)))))
    st))

(defn restart
  "Statistics `st` counting again from time `ts` (ms): the frames of a
  hidden tab are not the page's speed, so the window they fell in is
  dropped; the shown averages stay until the next window ends."
  [st ts]
  (assoc st :frames 0 :acc {} :stats-ts ts))
