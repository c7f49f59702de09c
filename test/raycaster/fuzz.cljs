(ns raycaster.fuzz
  "Fuzzing the casting methods: generated maps and rays of the awkward
  families (axis-aligned and -0.0, exact and one-ulp-off diagonals through
  lattice corners, origins on grid lines, corners and map edges, subnormal
  and huge components, long corridors, diagonal staircases, random rooms,
  rooms with doors at any open fraction),
  every result checked for termination (steps within the walk's bound),
  finiteness and a wall or a door at the hit, and rays checked against the exact
  reference (raycaster.exact) with each method's corner convention.
  `npm run fuzz -- --rays N --seed S [--check-every K]`; `run` is the
  function the small CI run in raycaster.fuzz-test calls."
  (:refer-clojure :exclude [methods])
  (:require [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.door :as door]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]))

(def methods
  "The methods fuzzed, as [label cast-options]: every entry of the registry,
  the march at a step of 0.1."
  (vec (for [m registry/methods]
         (if (contains? (:params m) :step)
           [(str (:label m) " 0.1") {:method (:id m) :step 0.1}]
           [(:label m) {:method (:id m)}]))))

(defn- exact-method?
  "True when the registry entry of `method` promises exact cells."
  [method]
  (= :exact (get-in (registry/method method) [:expect :cells])))

;; --- generators ----------------------------------------------------------------

(defn- pick [r xs] (nth xs (js/Math.floor (* (r) (count xs)))))
(defn- between [r lo hi] (+ lo (* (r) (- hi lo))))
(defn- int-between [r lo hi] (+ lo (js/Math.floor (* (r) (- (inc hi) lo)))))

(def ^:private neg-zero (/ -1 js/Infinity))

(defn- pow2 [e] (* (js/Math.pow 2 (quot e 2)) (js/Math.pow 2 (- e (quot e 2)))))

(defn- next-up
  "The double after `x` towards +infinity (x finite)."
  [x]
  (let [b (js/Float64Array. 1) u (js/Uint32Array. (.-buffer b))]
    (aset b 0 x)
    (cond (zero? x) 5e-324
          (pos? x) (do (if (== (aget u 0) 0xffffffff)
                         (do (aset u 0 0) (aset u 1 (inc (aget u 1))))
                         (aset u 0 (inc (aget u 0))))
                       (aget b 0))
          :else (- (let [y (- x)]
                     (aset b 0 y)
                     (if (== (aget u 0) 0) (do (aset u 0 0xffffffff) (aset u 1 (dec (aget u 1))))
                         (aset u 0 (dec (aget u 0))))
                     (aget b 0))))))

(defn- next-down [x] (- (next-up (- x))))

(defn- magnitude
  "A random positive double: subnormal, tiny, ordinary, huge or the largest."
  [r]
  (pick r [5e-324 1e-323 (* (r) 2.2250738585072014e-308) 1e-300 (pow2 (int-between r -1074 1023))
           1 (between r 0.1 4) 1e300 1.7976931348623157e308 (between r 1e307 1.7e308)]))

(defn- sign [r] (if (< (r) 0.5) -1 1))

(defn- staircase-map
  "An n x n walled map with a wall on every cell of one diagonal next to the
  main one (x, x + k), k = 1 or -1: rays near 45 degrees pass next to every
  lattice corner."
  [n k]
  (str/join "\n" (for [y (range n)]
                   (apply str (for [x (range n)]
                                (if (or (= x 0) (= y 0) (= x (dec n)) (= y (dec n)) (= y (+ x k)))
                                  "#" "."))))))

(defn- flip-map
  "Map text flipped left-right and/or top-bottom."
  [text fx? fy?]
  (let [rows (str/split-lines text)
        rows (if fy? (reverse rows) rows)
        rows (if fx? (map #(apply str (reverse %)) rows) rows)]
    (str/join "\n" rows)))

(defn- checker-map [w h]
  (str/join "\n" (for [y (range h)]
                   (apply str (for [x (range w)] (if (even? (+ x y)) "." "#"))))))

(defn- with-empty-cell
  "Map text with its middle cell made empty when it has no empty cell."
  [text]
  (if (str/includes? text ".")
    text
    (let [rows (vec (str/split-lines text))
          y (quot (count rows) 2) row (nth rows y) x (quot (count row) 2)]
      (str/join "\n" (assoc rows y (str (subs row 0 x) "." (subs row (inc x))))))))

(def ^:private cells-of (volatile! [nil nil]))

(defn- empty-cells
  "The empty cells of `g`, computed once per map (a batch shares its map)."
  [g]
  (let [[g0 cells] @cells-of]
    (if (identical? g g0)
      cells
      (let [cells (vec (grid/empty-cells g))] (vreset! cells-of [g cells]) cells))))

(defn- empty-cell [r g]
  (let [cs (empty-cells g)] (nth cs (js/Math.floor (* (r) (count cs))))))

(defn- on-lines
  "An origin in or on the edges of empty cell (cx, cy): inside, on a
  vertical or horizontal edge, or on a corner."
  [r [cx cy]]
  (let [fx (pick r [0 (between r 0.01 0.99) 1 0.5])
        fy (pick r [0 (between r 0.01 0.99) 1 0.5])]
    [(+ cx fx) (+ cy fy)]))

(defn- ulp-off
  "x, or one or two ulps either side."
  [r x]
  (pick r [x (next-up x) (next-down x) (next-up (next-up x)) (next-down (next-down x))]))

(defn- scaled [r [dx dy]]
  (let [m (pick r [1 1 (pow2 (int-between r -1070 1020)) 1e-310 1e300])]
    [(* dx m) (* dy m)]))

(defn- with-doors
  "Map text `text` with doors put in from generator `r`: an empty cell
  between walls north and south and open west and east becomes `|` (its
  leaf across the passage), one between walls west and east `-`, each
  half the time."
  [r text]
  (let [rows (vec (str/split-lines text)) h (count rows) w (count (first rows))
        at (fn [x y] (if (and (>= x 0) (< x w) (>= y 0) (< y h)) (nth (nth rows y) x) \#))
        wall? (fn [x y] (not (#{\. \@} (at x y))))]
    (str/join "\n"
              (for [y (range h)]
                (apply str (for [x (range w)]
                             (let [c (at x y)]
                               (cond (not= c \.) c
                                     (and (wall? x (dec y)) (wall? x (inc y))
                                          (not (wall? (dec x) y)) (not (wall? (inc x) y)) (< (r) 0.5)) "|"
                                     (and (wall? (dec x) y) (wall? (inc x) y)
                                          (not (wall? x (dec y))) (not (wall? x (inc y))) (< (r) 0.5)) "-"
                                     :else c))))))))

(defn- family-cases
  "`k` cases of family `fam-name` drawn with generator `r`: each
  `{:grid g :origin o :dir d}`, sharing one generated map."
  [r fam-name k]
  (let [parse #(grid/parse (with-empty-cell %) fam-name)
        room #(parse (fam/random-map r (int-between r 3 40) (int-between r 3 40) (between r 0.05 0.4)
                                     (< (r) 0.8)))]
    (case fam-name
      "axis"
      (let [g (room)]
        (vec (for [_ (range k)]
               {:grid g :origin (on-lines r (empty-cell r g))
                :dir (scaled r (pick r [[1 0] [-1 0] [0 1] [0 -1] [neg-zero 1] [1 neg-zero]
                                        [neg-zero -1] [-1 neg-zero] [0 -3] [7 0]]))})))
      "diagonal"
      (let [g (room)]
        (vec (for [_ (range k)]
               (let [[cx cy] (empty-cell r g)]
                 {:grid g
                  :origin (pick r [[cx cy] [(+ cx 0.5) (+ cy 0.5)] [(+ cx 0.5) cy]
                                   [(+ cx 1) (+ cy 0.25)] (on-lines r [cx cy])])
                  :dir (scaled r [(* (sign r) (ulp-off r 1)) (* (sign r) (ulp-off r 1))])}))))
      "slope"
      ;; rational slopes p/q through lattice points: exact corner passes every q cells
      (let [g (room)]
        (vec (for [_ (range k)]
               (let [[cx cy] (empty-cell r g)
                     p (int-between r 1 5) q (int-between r 1 5)]
                 {:grid g :origin (pick r [[cx cy] [(+ cx 0.5) cy] (on-lines r [cx cy])])
                  :dir (scaled r [(* (sign r) (ulp-off r p)) (* (sign r) (ulp-off r q))])}))))
      "edge-origin"
      (let [g (room) w (:width g) h (:height g)]
        (vec (for [_ (range k)]
               {:grid g
                :origin (pick r [[0 (between r 0 h)] [w (between r 0 h)] [(between r 0 w) 0]
                                 [(between r 0 w) h] [0 0] [w h] [0 h] [w 0]
                                 [(int-between r 0 w) (int-between r 0 h)]
                                 [5e-324 (between r 0 h)] [(between r 0 w) 1e-310]])
                :dir (if (< (r) 0.3)
                       (pick r [[1 0] [-1 0] [0 1] [0 -1] [neg-zero 1] [1 neg-zero]])
                       (let [a (* 2 js/Math.PI (r))] [(js/Math.cos a) (js/Math.sin a)]))})))
      "extreme"
      (let [g (room)]
        (vec (for [_ (range k)]
               {:grid g :origin (on-lines r (empty-cell r g))
                :dir (let [d [(* (sign r) (magnitude r)) (* (sign r) (magnitude r))]]
                       (case (int-between r 0 3)
                         0 d
                         1 [(first d) (pick r [0 neg-zero 5e-324 -5e-324])]
                         2 [(pick r [0 neg-zero 5e-324 -5e-324]) (second d)]
                         3 (let [m (magnitude r)] [(* (sign r) m) (* (sign r) m)])))})))
      "corridor"
      (let [n (int-between r 100 1000)
            text (fam/corridor-map n)
            vertical? (< (r) 0.5)
            text (if vertical?
                   (str/join "\n" (apply map str (str/split-lines text)))
                   text)
            g (parse text)]
        (vec (for [_ (range k)]
               (let [along (between r 1 (min 10 n)) across (pick r [1 1.5 2 (between r 1 2)])
                     s (* (sign r) (pick r [0 5e-324 1e-17 (js/Math.pow 10 (between r -12 -3))]))
                     o [along across] d [(sign r) s]]
                 (if vertical?
                   {:grid g :origin (vec (reverse o)) :dir (vec (reverse d))}
                   {:grid g :origin o :dir d})))))
      "staircase"
      (let [n (int-between r 16 64)
            g (parse (flip-map (staircase-map n (pick r [1 -1])) (< (r) 0.5) (< (r) 0.5)))]
        (vec (for [_ (range k)]
               (let [[cx cy] (empty-cell r g)]
                 {:grid g :origin (pick r [[(+ cx 0.5) (+ cy 0.5)] [cx cy] (on-lines r [cx cy])])
                  :dir (scaled r [(* (sign r) (ulp-off r 1)) (* (sign r) (ulp-off r 1))])}))))
      "thin"
      (let [w (int-between r 1 60) h (if (< (r) 0.5) 1 (int-between r 1 3))
            [w h] (if (< (r) 0.5) [w h] [h w])
            text (if (< (r) 0.3)
                   (checker-map (max w 2) (max h 2))
                   (str/join "\n" (repeat h (apply str (repeat w ".")))))
            text (if (str/includes? text ".") text (str "." (subs text 1)))
            g (parse text)]
        (vec (for [_ (range k)]
               {:grid g :origin (on-lines r (empty-cell r g))
                :dir (let [a (* 2 js/Math.PI (r))]
                       (pick r [[(js/Math.cos a) (js/Math.sin a)] [1 0] [0 -1] [1 1] [-1 1]]))})))
      "doors"
      ;; rooms with doors across their passages, each at its own open
      ;; fraction (closed, open, half, or any); origins in door cells a third
      ;; of the time, on a leaf's plane or edge some of those
      (let [g0 (grid/parse (with-empty-cell
                             (with-doors r (fam/random-map r (int-between r 4 40) (int-between r 4 40)
                                                           (between r 0.3 0.6) (< (r) 0.8))))
                           fam-name)
            g (door/with-open-fractions g0 (fn [_] (pick r [0 1 0.5 0.25 (r)])))
            ^js doors (grid/door-cells g) w (:width g)]
        (vec (for [_ (range k)]
               (let [[cx cy] (if (and (pos? (.-length doors)) (< (r) 0.35))
                               (let [i (aget doors (js/Math.floor (* (r) (.-length doors))))] [(mod i w) (quot i w)])
                               (empty-cell r g))
                     o (pick r [[(+ cx (r)) (+ cy (r))] [(+ cx 0.5) (+ cy (r))] [(+ cx (r)) (+ cy 0.5)]
                                (on-lines r [cx cy]) [(+ cx 0.5) (+ cy 0.5)]])]
                 {:grid g :origin o
                  :dir (pick r [(let [a (* 2 js/Math.PI (r))] [(js/Math.cos a) (js/Math.sin a)])
                                [1 0] [0 -1] [neg-zero 1] [(* (sign r) (ulp-off r 1)) (* (sign r) (ulp-off r 1))]
                                (scaled r [(sign r) (* (sign r) (pick r [0.5 0.25 2 1e-17]))])])}))))
      "random"
      (let [g (room)]
        (vec (for [_ (range k)]
               (let [[cx cy] (empty-cell r g) a (* 2 js/Math.PI (r))]
                 {:grid g :origin [(+ cx (r)) (+ cy (r))]
                  :dir [(js/Math.cos a) (js/Math.sin a)]})))))))

(def family-names
  "The fuzz families, with their share of the rays."
  [["axis" 12] ["diagonal" 14] ["slope" 10] ["edge-origin" 12] ["extreme" 14]
   ["corridor" 3] ["staircase" 10] ["thin" 8] ["random" 17] ["doors" 12]])

;; --- checks --------------------------------------------------------------------

(defn- bound
  "The most steps `method` may report on grid `g` (the walk's own bound)."
  [{:keys [method step]} g]
  ((:max-steps (registry/method method)) (:width g) (:height g) step))

(defn- finite? [x] (and (number? x) (js/isFinite x)))

(defn- check-case
  "Casts case `c` with `opts`; returns a map of the problems found and, when
  `e` (the exact result for the method's convention) is given, the
  comparison."
  [{:keys [grid origin dir]} opts e]
  (let [g (cast/cast-ray grid origin dir opts)
        hang? (> (:steps g) (bound opts grid))
        non-finite? (or (not (finite? (:length g))) (< (:length g) 0)
                        (and (:hit? g) (not (every? finite? (:point g)))))
        no-wall? (and (:hit? g) (not (apply grid/solid? grid (:cell g))))]
    (merge {:hang? hang? :non-finite? non-finite? :no-wall? no-wall?}
           (when e
             (let [wrong? (or (not= (:hit? e) (:hit? g)) (not= (:cell e) (:cell g)))
                   rel (when (and (not wrong?) (:hit? e))
                         (let [l (:length e) err (js/Math.abs (- (:length g) l))]
                           (cond (pos? l) (/ err l) (zero? err) 0 :else js/Infinity)))]
               {:checked? true :wrong? wrong? :tie? (boolean (:corner-tie? e)) :rel rel})))))

(defn- add [acc {:keys [hang? non-finite? no-wall? checked? wrong? tie? rel]}]
  (-> acc
      (update :rays inc)
      (update :hangs + (if hang? 1 0))
      (update :non-finite + (if non-finite? 1 0))
      (update :no-wall + (if no-wall? 1 0))
      (update :checked + (if checked? 1 0))
      (update :wrong + (if wrong? 1 0))
      (update :wrong-ties + (if (and wrong? tie?) 1 0))
      (update :max-rel max (or rel 0))))

(def ^:private zero-counts
  {:rays 0 :hangs 0 :non-finite 0 :no-wall 0 :checked 0 :wrong 0 :wrong-ties 0 :max-rel 0})

(defn run
  "Fuzzes `n` rays (about; drawn in batches per family) from integer `seed`,
  every method of `methods` on every ray; every `check-every`-th ray (1 =
  all) is checked against the exact reference. Returns `{:rays :seed
  :per-method {label counts} :per-family {family {label counts}} :examples
  [...]}`, counts as in `zero-counts` (`:wrong-ties`: wrong at an exact
  corner tie, among `:wrong`; `:max-rel`: the largest relative length error
  on right-cell hits). `:examples` holds the first few wrong or failing rays
  of the exact methods."
  ([n seed] (run n seed 1))
  ([n seed check-every]
   (let [r (fam/rng seed)
         total-share (reduce + (map second family-names))
         batch 50]
     (loop [done 0, acc {}, examples []]
       (if (>= done n)
         {:rays done :seed seed :check-every check-every
          :per-method (into {} (for [[label] methods]
                                 [label (reduce (fn [a [_ fams]] (merge-with + a (dissoc (get fams label zero-counts) :max-rel)))
                                                (dissoc zero-counts :max-rel)
                                                acc)]))
          :max-rel (into {} (for [[label] methods]
                              [label (reduce max 0 (map #(:max-rel (get (val %) label) 0) acc))]))
          :ms-per-family (into {} (for [[f m] acc] [f (:ms m 0)]))
          :per-family acc
          :examples examples}
         (let [;; pick a family by its share
               x (* (r) total-share)
               fam-name (loop [[[nm s] & more] family-names, x x]
                          (if (or (< x s) (empty? more)) nm (recur more (- x s))))
               t0 (js/Date.now)
               cases (family-cases r fam-name (min batch (- n done)))
               [acc examples]
               (reduce
                (fn [[acc examples] [j c]]
                  (let [check? (zero? (mod (+ done j) check-every))
                        e-diag (when check? (exact/cast-exact (:grid c) (:origin c) (:dir c)))
                        e-y (when check?
                              (if (:corner-tie? e-diag)
                                (exact/cast-exact (:grid c) (:origin c) (:dir c) {:corner :y-first})
                                e-diag))]
                    (reduce
                     (fn [[acc examples] [label opts]]
                       (let [res (check-case c opts (if (= :y-first (:corner (registry/method (:method opts)))) e-y e-diag))
                             bad? (or (:hang? res) (:non-finite? res) (:no-wall? res) (:wrong? res))
                             exact? (exact-method? (:method opts))]
                         [(update-in acc [fam-name label] #(add (or % zero-counts) res))
                          (if (and bad? exact? (< (count examples) 10))
                            (conj examples {:method label :family fam-name
                                            :origin (:origin c) :dir (:dir c)
                                            :map [(:width (:grid c)) (:height (:grid c))]
                                            :problem (select-keys res [:hang? :non-finite? :no-wall? :wrong?])})
                            examples)]))
                     [acc examples] methods)))
                [acc examples] (map-indexed vector cases))]
           (recur (+ done (count cases))
                  (update-in acc [fam-name :ms] (fnil + 0) (- (js/Date.now) t0))
                  examples)))))))

(defn- fmt-rel [x] (if (zero? x) "0" (.toExponential x 1)))

(defn report-lines
  "The result of `run` as text lines: one table row per method."
  [{:keys [rays seed check-every per-method max-rel examples ms-per-family]}]
  (concat
   [(str "fuzz: " rays " rays per method, seed " seed ", every "
         (if (= 1 check-every) "ray" (str check-every "th ray")) " checked against the exact reference")
    "| method | rays | hangs | non-finite | hit not a wall | checked | wrong cell | of which at a corner tie | max rel length error (right cell) |"
    "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
   (for [[label] methods
         :let [{:keys [rays hangs non-finite no-wall checked wrong wrong-ties]} (get per-method label)]]
     (str "| " label " | " rays " | " hangs " | " non-finite " | " no-wall " | " checked " | "
          wrong " | " wrong-ties " | " (fmt-rel (get max-rel label)) " |"))
   (when ms-per-family [(str "time per family (ms): " (pr-str ms-per-family))])
   (when (seq examples)
     (cons "first failures of the exact methods:" (map pr-str examples)))))

(def doc-start "<!-- fuzz:start -->")
(def doc-end "<!-- fuzz:end -->")

(defn- write-doc!
  "Replaces the fuzz block of the markdown file at `path` (between
  `doc-start` and `doc-end`) with `text`; appends the block when missing."
  [path text]
  (let [fs (js/require "fs")
        old (if (.existsSync fs path) (.readFileSync fs path "utf8") "")
        block (str doc-start "\n" text "\n" doc-end)
        i (.indexOf old doc-start) j (.indexOf old doc-end)
        new (if (and (>= i 0) (> j i))
              (str (subs old 0 i) block (subs old (+ j (count doc-end))))
              (str old "\n## Fuzzing\n\n" block "\n"))]
    (.writeFileSync fs path new)
    (println (str "fuzz: wrote the fuzz block of " path))))

(defn- arg [args name default]
  (let [i (.indexOf (to-array args) name)]
    (if (and (>= i 0) (< (inc i) (count args)))
      (let [v (js/Number (nth args (inc i)))]
        (if (and (js/isFinite v) (== v (js/Math.floor v)) (pos? v))
          v
          (do (println (str "fuzz: " name " expects a positive whole number, got "
                            (pr-str (subs (str (nth args (inc i))) 0 40))))
              (js/process.exit 2))))
      default)))

(defn -main [& args]
  (let [n (arg args "--rays" 10000)
        seed (arg args "--seed" 1)
        every (arg args "--check-every" 1)
        t0 (js/Date.now)
        res (run n seed every)]
    (doseq [l (report-lines res)] (println l))
    (println (str "fuzz: " (.toFixed (/ (- (js/Date.now) t0) 1000) 1) " s"))
    (when (some #{"--write-doc"} args)
      (write-doc! (str "docs/stability.md")
                  (str/join "\n" (concat [(str "Generated by `npm run fuzz -- --rays " n " --seed " seed
                                                (when (not= 1 every) (str " --check-every " every))
                                                " --write-doc` (test/raycaster/fuzz.cljs); "
                                                "`npm run stability` keeps this block.")
                                           ""]
                                          (rest (report-lines (assoc res :ms-per-family nil)))))))
    (let [exact-bad (reduce + (for [[label opts] methods
                                    :when (exact-method? (:method opts))
                                    :let [c (get-in res [:per-method label])]]
                                (+ (:hangs c) (:non-finite c) (:no-wall c) (:wrong c))))
          any-bad (reduce + (for [[label] methods
                                  :let [c (get-in res [:per-method label])]]
                              (+ (:hangs c) (:non-finite c) (:no-wall c))))]
      (set! (.-exitCode js/process) (if (pos? (+ exact-bad any-bad)) 1 0)))))

(set! *main-cli-fn* -main)
