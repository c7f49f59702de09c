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

(def ^:private last-keys
  "The sample keys shown as the last drawn frame's, not averaged: the
  meter's errors, the render scale and the threads."
  [:error-px :error-texels :thing-px :scale :threads])

(defn- window-shown
  "What a window of `n` drawn frames from `stats-ts` to `ts` shows: the
  averages of `acc`, its frame rate, and the last-keys of `last` (the last
  drawn frame's sample)."
  [acc n last stats-ts ts]
  (merge (update-vals acc #(/ % n))
         {:fps (/ (* 1000 n) (max 1 (- ts stats-ts)))}
         (select-keys last last-keys)
         {:still? false}))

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
      (assoc st :frames 0 :stats-ts ts :acc {} :windows (inc (or windows 0)) :last nil
             :shown (window-shown acc n sample stats-ts ts))
      (assoc st :frames n :acc acc :last sample))))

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
      ;; (the scale and the threads the last drawn frame's, never a mean)
      (-> st
          (update :shown merge (window-shown (:acc st) frames (:last st) stats-ts ts))
          (assoc :frames 0 :stats-ts ts :acc {} :last nil :windows (inc (or windows 0))))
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
