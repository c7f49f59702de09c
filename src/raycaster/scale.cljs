(ns raycaster.scale
  "The render scale: the share of the canvas's device pixels the 3D view is
  drawn at (the canvas upscales it, pixelated), fixed or chosen by `auto`, a
  pure controller that holds a frame budget.

  The controller's model: a frame's drawing time grows with its pixels, the
  square of the scale. When the recent frames run over the budget it lowers
  the scale to where the model says they would take `:target` of it; when
  they have run under `:low` of the budget for a while it raises the scale,
  again to the model's `:target`. Between `:low` and the budget it holds:
  that band is the hysteresis (a scale it settles at predicts a time inside
  the band, so neither rule fires and a steady load does not make it
  flicker). Pure: the page feeds it one frame time at a time.")

(def limits
  "The render scale's range, percent of the device pixels."
  [25 100])

(def default-options
  "The auto controller's settings: `:budget` the frame time to hold, ms;
  `:target` the share of the budget a change aims at; `:low` the share under
  which there is room to raise; `:window` frames averaged per decision;
  `:patience` windows under `:low` before a raise; `:step` the scale's
  granularity, percent."
  {:budget 10 :target 0.75 :low 0.5 :window 8 :patience 4 :step 5})

(defn clamp-scale
  "Percent `s` rounded down to a multiple of `step` and clamped to `limits`."
  ([s] (clamp-scale s 1))
  ([s step]
   (let [[lo hi] limits]
     (max lo (min hi (* step (js/Math.floor (/ (+ s 1e-9) step))))))))

(defn controller
  "A fresh auto controller at scale `s` percent (default 100): `{:scale
  :sum :count :calm}`, the running window's sum of frame times (ms) and
  size, and how many windows in a row have run under `:low`."
  ([] (controller 100))
  ([s] {:scale (clamp-scale s) :sum 0 :count 0 :calm 0}))

(defn- aim
  "The scale, percent, at which a frame of `ms` drawn at scale `s` would
  take `goal` ms under the model time ~ scale^2."
  [s ms goal]
  (* s (js/Math.sqrt (/ goal (max ms 1e-3)))))

(defn update-auto
  "The controller `c` after one more frame that took `ms` milliseconds at
  its scale, with `opts` over `default-options`. Every `:window` frames it
  decides on their mean: over the budget, down at once to the model's
  `:target`; under `:low` for `:patience` windows in a row, up to the
  model's `:target`, by at most 25 points a time; otherwise unchanged.
  Non-finite or negative times are ignored. Returns the new controller."
  ([c ms] (update-auto c ms nil))
  ([{:keys [scale sum count calm] :as c} ms opts]
   (if-not (and (number? ms) (js/isFinite ms) (>= ms 0))
     c
     (let [{:keys [budget target low window patience step]} (merge default-options opts)
           sum (+ sum ms) count (inc count)]
       (if (< count window)
         (assoc c :sum sum :count count)
         (let [mean (/ sum count)
               fresh (assoc c :sum 0 :count 0)]
           (cond
             (> mean budget)
             (assoc fresh :calm 0
                    :scale (min scale (clamp-scale (aim scale mean (* target budget)) step)))

             (< mean (* low budget))
             (if (>= (inc calm) patience)
               (assoc fresh :calm 0
                      :scale (max scale (clamp-scale (min (+ scale 25) (aim scale mean (* target budget))) step)))
               (assoc fresh :calm (inc calm)))

             :else (assoc fresh :calm 0))))))))

(defn parse-setting
  "The scale setting of text `t`: `:auto`, or a whole number of percent
  within `limits`; nil when `t` spells neither."
  [t]
  (cond
    (= "auto" t) :auto
    (and (string? t) (re-matches #"\d{1,3}" t))
    (let [n (js/parseInt t 10) [lo hi] limits]
      (when (<= lo n hi) n))
    :else nil))

(defn setting-text
  "The text of scale setting `v` (`:auto` or percent), as `parse-setting` reads it."
  [v]
  (if (= :auto v) "auto" (str v)))

(defn current
  "The scale, percent, to draw at for setting `v` (`:auto` or percent) and
  auto controller `c`."
  [v c]
  (if (= :auto v) (:scale c) v))
