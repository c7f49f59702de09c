(ns raycaster.explain
  "The explain mode's pure half: which ray is explained, its walk recorded
  step by step through the renderer's own walk (`raycaster.cast/cast-traced!`),
  the step's numbers in words, the shapes the top-down view draws for it
  (map units; `raycaster.render.topdown` only rasterises them), where a walk parts
  from the exact one, and the stability families' rays where a method
  fails."
  (:require [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.cast.words :as words :refer [fmt pt cell-str]]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]))

;; --- which ray -----------------------------------------------------------------

(defn- column-ray
  "Ray index of view fraction `u` among `n` rays."
  [u n]
  (min (dec n) (max 0 (js/Math.floor (* u n)))))

(defn- nearest-column
  "The index of the ray of `rays` whose direction is closest to `[dx dy]`
  (largest cosine), or nil when none is within half a degree."
  [^cast/RayBuffer rays [dx dy]]
  (let [[ux uy] (cast/unit [dx dy])
        n (.-n rays) xs (.-dir-x rays) ys (.-dir-y rays)]
    (loop [i 0 best -1 best-dot -2]
      (if (< i n)
        (let [d (/ (+ (* ux (aget xs i)) (* uy (aget ys i))) (js/Math.hypot (aget xs i) (aget ys i)))]
          (if (> d best-dot) (recur (inc i) i d) (recur (inc i) best best-dot)))
        (when (and (>= best 0) (> best-dot (js/Math.cos (/ js/Math.PI 360)))) best)))))

(defn ray-of
  "The explained ray of `state` for this frame's aimed RayBuffer `rays`:
  `{:origin [x y] :dir [dx dy] :column i}`, map units, `:column` the ray
  index the 3D view marks (nil when the ray is not one the view shows). A
  column ray starts at the player along that column's direction; a free ray
  (dragged on the top-down view, or a stability case) is marked on the
  column nearest its direction when it starts at the player."
  [state ^cast/RayBuffer rays]
  (let [{:keys [column origin dir]} (get-in state [:explain :ray])
        pos (get-in state [:player :pos])
        n (.-n rays)]
    (if column
      (let [i (column-ray column n)]
        {:origin pos :dir [(aget (.-dir-x rays) i) (aget (.-dir-y rays) i)] :column i})
      {:origin origin :dir dir
       :column (when (and (= origin pos) (pos? n)) (nearest-column rays dir))})))

;; --- the walk ------------------------------------------------------------------

(defn exact-options
  "The exact reference's options that match `method`: its registry entry's
  corner convention (the DDA steps y first through an exact lattice corner,
  the sub-cell walks take it diagonally), as raycaster.families/outcome
  compares them."
  [method]
  (fam/exact-options method))

(defn walk
  "The ray `ray` (of `ray-of`) cast on `grid` with `opts` (`:method`,
  `:step`) through the renderer's walk with the step recorder `rec` (a
  `raycaster.cast/step-buffer`, overwritten): `{:ray :grid :method :step
  :result r :count n :stored m :exact e}`, `r` the map of
  `raycaster.cast/read-ray`, `n` the steps taken (= the result's
  `:steps`), `m` those `rec` holds, `e` the exact reference's result for
  the same ray."
  [grid {[ox oy :as origin] :origin dir :dir :as ray} {:keys [method step]} rec]
  (let [b (cast/ray-buffer 1)
        [dx dy] (cast/check-direction dir)]
    (aset (.-dir-x b) 0 dx)
    (aset (.-dir-y b) 0 dy)
    (aset (.-corr b) 0 1)
    (cast/cast-traced! b 0 grid ox oy method step js/Infinity rec)
    (aset (.-dist b) 0 (aget (.-len b) 0))
    (let [n (cast/step-count rec)]
      {:ray ray :grid grid :method method :step step :rec rec
       :result (cast/read-ray b 0) :count n
       :stored (min n (.-capacity ^cast/StepBuffer rec))
       :exact (exact/cast-exact grid origin dir (exact-options method))})))

(defn step
  "Step `k` (1-based) of walk `w` as the map of `raycaster.cast/read-step`,
  or nil outside the recorded steps. Read from the walk's recorder, so only
  until the next walk overwrites it."
  [{:keys [rec method stored]} k]
  (when (<= 1 k stored) (cast/read-step rec method k)))

(defn end-point
  "Where a cast result `r` (a map of `raycaster.cast/read-ray`) ends: its
  hit point, or for a miss the point `:length` along its direction from
  `origin`."
  [origin r]
  (or (:point r)
      (let [[ox oy] origin [ux uy] (cast/unit (:dir r)) l (:length r)]
        [(+ ox (* ux l)) (+ oy (* uy l))])))

(defn- after-cell
  "The cell the walk is in after step `s` (of `method`: its entry's `:after-cell`)."
  [method s]
  ((:after-cell (registry/method method)) s))

(defn- start-cell
  "The cell the walk starts in, from its first step `s`; nil when the method
  does not say (the march: its samples start one step out)."
  [method s]
  ((:start-cell (registry/method method)) s))

;; --- where the walk and the exact walk part ----------------------------------------

(defn- ^boolean t< [an ad bn bd] (js* "(~{} * ~{} < ~{} * ~{})" an bd bn ad))
(defn- ^boolean t= [an ad bn bd] (js* "(~{} * ~{} === ~{} * ~{})" an bd bn ad))

(defn- on-exact-path?
  "True when cell `[cx cy]` is one the exact ray `e` (of `cast-exact` for
  `origin`, `dir` on `grid`) enters up to its end: found exactly by casting
  the ray on a map where that cell alone is a wall, and comparing the
  parameter where it enters with the exact end's. A cell off the map is on
  the path when the exact ray leaves the map."
  [grid origin dir opts e [cx cy]]
  (let [w (:width grid) h (:height grid)]
    (if-not (and (>= cx 0) (< cx w) (>= cy 0) (< cy h))
      (= :left-map (:reason e))
      (let [tiles (js/Uint8Array. (* w h))]
        ;; deliberate mutation: a one-wall copy of the map's size
        (aset tiles (+ (* cy w) cx) 1)
        (let [c (exact/cast-exact {:width w :height h :tiles tiles} origin dir opts)]
          (boolean
           (and (:hit? c)
                (or (t< (:t-num c) (:t-den c) (:t-num e) (:t-den e))
                    (and (t= (:t-num c) (:t-den c) (:t-num e) (:t-den e))
                         (= [cx cy] (:cell e)))))))))))

(defn parting-step
  "The first step (1-based) of walk `w` after which the walk is in a cell
  the exact walk never enters before its own end (or leaves the map when
  the exact ray hits, or the other way round), i.e. where the two walks
  part. A wrong starting cell parts at step 1; a walk that stays on the
  exact path but ends elsewhere parts at its last step (0 when it takes no
  step: it starts in a wall the exact ray is not in); nil when the walks
  agree."
  [{:keys [grid ray method stored exact result count] :as w}]
  (let [{:keys [origin dir]} ray
        opts (exact-options method)
        on? (memoize #(on-exact-path? grid origin dir opts exact %))]
    (or (loop [k 1 prev nil]
          (when (<= k stored)
            (let [s (step w k)
                  c0 (when (= k 1) (start-cell method s))
                  c (after-cell method s)]
              (cond
                (and c0 (not (on? c0))) 1
                (and (not= c prev) (not (on? c))) k
                :else (recur (inc k) c)))))
        (when (not= [(:hit? result) (:cell result)] [(:hit? exact) (:cell exact)])
          count))))

;; --- the families' failing rays --------------------------------------------------

(defn failures
  "The cases of `families` (of `raycaster.families/families`) where the
  casting options `opts` disagree with the exact reference as the stability
  suite counts them (`raycaster.families/outcome`: a different hit or miss,
  or a different wall cell; ties included), in family order, leaving out
  maps larger than the page holds (raycaster.grid/max-size): a vector of
  `{:family name :index i :case c :outcome o}`."
  [families opts]
  (vec (for [{:keys [name cases]} families
             [i c] (map-indexed vector cases)
             ;; the page holds maps of at most grid/max-size cells a side (the
             ;; far family's is larger: the stability suite casts it, the page does not)
             :when (<= (max (:width (:grid c)) (:height (:grid c))) grid/max-size)
             :let [o (fam/outcome c opts)]
             :when (:wrong? o)]
         {:family name :index i :case c :outcome o})))

;; --- words -----------------------------------------------------------------------

(defn step-context
  "What a method's `:words` and `:shapes` may need of walk `w` besides the
  step: `:step-of`, step k of the walk by number, and `:unit`, the ray's
  unit direction."
  [w]
  {:step-of #(step w %) :unit (cast/unit (get-in w [:ray :dir]))})

(defn- result-words [{:keys [hit? point cell length steps]}]
  (if hit?
    (str "hits cell " (cell-str cell) " at " (pt point) ", length " (fmt length) ", " steps " steps")
    (str "misses (leaves the map) after " steps " steps, length " (fmt length))))

(defn walked-note
  "For a method that fills columns without walking them (`faces`): what
  it did for the explained ray in the last frame, from its per-ray record
  `flag` (1 walked, 2 filled: raycaster.cast.faces/walked-columns); nil
  for any other flag."
  [method flag]
  (case flag
    1 (str (name method) " walked this ray in the frame (dda's walk, below)")
    2 (str (name method) " filled this ray from the face its walked neighbours found: no walk in the frame; "
           "below, the walk dda takes, whose answer it equals")
    nil))

(defn step-text
  "The explain panel's text for walk `w` (of `walk`) at step `k`: the ray,
  the step's numbers in words, the walk's result and the exact one's;
  `note`, when given, comes first (e.g. which failing ray this is)."
  ([w k] (step-text w k nil))
  ([{:keys [ray method result exact count stored] :as w} k note]
   (let [s (step w k)]
     (str/join
      "\n"
      (concat
       (when note [note])
       [(str "ray from " (pt (:origin ray)) " along " (pt (:dir ray))
             (when-let [c (:column ray)] (str ", column " c)))
        (str (name method) ": step " k " of " count
             (when (< stored count) (str " (the first " stored " recorded)")))]
       (cond
         s (map #(str "  " %) ((:words (registry/method method)) w s (step-context w)))
         (zero? count) ["  no steps: the ray starts in a wall or off the map"]
         :else [])
       [(str (name method) " " (result-words result))
        (str "exact " (result-words exact))])))))

(defn- camel
  "A keyword's name in camelCase, without a final ?: :t-max-x -> tMaxX."
  [k]
  (let [[h & more] (str/split (str/replace (name k) #"\?$" "") #"-")]
    (apply str h (map str/capitalize more))))

(defn trace-data
  "Walk `w` as plain JS data for `raycaster.main/trace`: `origin`, `dir`,
  `column`, `method`, `result` and `exact` (hit, length, point, cell,
  side, steps), `count`, `parting` (see `parting-step`) and `steps`, one
  object per recorded step with the fields `raycaster.cast/read-step`
  gives (camelCase)."
  [{:keys [ray method result exact count stored] :as w}]
  (let [res (fn [r] (select-keys r [:hit? :length :point :cell :tile :side :steps]))]
    (clj->js {:origin (:origin ray) :dir (:dir ray) :column (:column ray) :method method
              :result (res result) :exact (res exact) :count count :parting (parting-step w)
              :steps (mapv #(step w %) (range 1 (inc stored)))}
             :keyword-fn camel)))

;; --- the top-down view's shapes ---------------------------------------------------

(def colours
  "The roles of the top-down view's colours (raycaster.cast.words/colours;
  raycaster.render.topdown/palette gives them their [r g b])."
  words/colours)

(defn- step-shapes
  "The shapes of step `k` of walk `w`: the method's own (its entry's
  `:shapes`: cells, sub cells, candidates), the ray so far, the points
  reached (the last `:trail` of them, when the entry limits it) and the
  step's new point."
  [{:keys [method ray] :as w} k]
  (when-let [s (step w k)]
    (let [m (registry/method method)
          np (:new-point s)
          first-k (if-let [n (:trail m)] (max 1 (- k n)) 1)
          dots (for [j (range first-k k)] {:at (:new-point (step w j)) :rgb (:step colours) :size 3})
          own ((:shapes m) w s (step-context w))]
      {:rects (vec (:rects own))
       :lines (into [{:from (:origin ray) :to np :rgb (:ray colours) :width 3}] (:lines own))
       :points (-> (vec dots) (into (:points own)) (conj {:at np :rgb (:step colours) :size 7}))})))

(defn scene
  "The shapes the top-down view draws for `state`, walk `w` (of `walk`,
  or nil) shown at step `k`: the player's view edges, the whole ray dimly,
  the step's cells shaded, its diagonal or candidate crossings, the ray so
  far, the points reached, the walk's end, the exact hit (green) and the
  player."
  [state w k]
  (let [[px py :as pos] (get-in state [:player :pos])
        a (* (get-in state [:player :angle]) (/ js/Math.PI 180))
        half (* (:fov state) (/ js/Math.PI 360))
        edge (fn [off] {:from pos :to [(+ px (* 2 (js/Math.cos (+ a off)))) (+ py (* 2 (js/Math.sin (+ a off))))]
                        :rgb (:view colours)})
        {:keys [ray result exact]} w
        end (when w (end-point (:origin ray) result))
        ex (when w (:point exact))
        ss (when w (step-shapes w k))]
    {:rects (vec (:rects ss))
     :lines (cond-> [(edge (- half)) (edge half)]
              w (conj {:from (:origin ray) :to end :rgb (:rest colours)})
              ss (into (:lines ss)))
     :points (cond-> (vec (:points ss))
               w (conj {:at end :rgb (:end colours) :size 5})
               ex (conj {:at ex :rgb (:exact colours) :size 5})
               true (conj {:at pos :rgb (:player colours) :size 7}))}))

(defn focus
  "The point the top-down view keeps in sight: walk `w`'s step `k` point,
  else its end, else the player."
  [state w k]
  (or (when w (:new-point (step w k)))
      (when w (end-point (get-in w [:ray :origin]) (:result w)))
      (get-in state [:player :pos])))
