(ns raycaster.families
  "The stability suite's families of awkward rays, generated
  deterministically: one definition for `raycaster.stability` (the tests and
  docs/stability.md), the benchmark and the page's \"show a failing ray\",
  and `outcome`, how the suite judges one ray of a method against the exact
  reference."
  (:require [clojure.string :as str]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.door :as door]
            [raycaster.exact :as exact]
            [raycaster.grid :as grid]))

;; --- deterministic randomness ----------------------------------------------

(defn rng
  "A deterministic generator of doubles in [0, 1) from integer `seed`
  (mulberry32), as a function of no arguments. Same seed, same sequence, on
  every JS engine."
  [seed]
  (let [state (volatile! (bit-or seed 0))]
    (fn []
      (let [s (vswap! state #(bit-or (+ % 0x6D2B79F5) 0))
            t (js/Math.imul (bit-xor s (unsigned-bit-shift-right s 15)) (bit-or s 1))
            t (bit-xor t (+ t (js/Math.imul (bit-xor t (unsigned-bit-shift-right t 7)) (bit-or t 61))))]
        (/ (unsigned-bit-shift-right (bit-xor t (unsigned-bit-shift-right t 14)) 0) 4294967296)))))

(defn- pick [r xs] (nth xs (js/Math.floor (* (r) (count xs)))))
(defn- between [r lo hi] (+ lo (* (r) (- hi lo))))

;; --- maps ------------------------------------------------------------------

(defn random-map
  "A `w` x `h` map text with walls of density `p` inside and, when
  `border?`, walls all round; tiles drawn from 1-4."
  [r w h p border?]
  (str/join "\n"
            (for [y (range h)]
              (apply str (for [x (range w)]
                           (cond
                             (and border? (or (= x 0) (= y 0) (= x (dec w)) (= y (dec h)))) "#"
                             (< (r) p) (pick r ["1" "2" "3" "4"])
                             :else "."))))))

(defn corridor-map
  "A corridor `n` cells long, one cell wide, walled all round."
  [n]
  (str/join "\n" [(apply str (repeat (+ n 2) "#"))
                  (str "#" (apply str (repeat n ".")) "#")
                  (apply str (repeat (+ n 2) "#"))]))

(defn generated-grid
  "A grid (as raycaster.grid/parse gives) of `w` x `h` cells built without
  map text, so larger than raycaster.grid/max-size: cell (x, y) holds tile
  `(tile-at x y)` (a char code, 0 empty). For the far family and the
  benchmark's precision maps."
  [w h source tile-at]
  (let [tiles (js/Uint8Array. (* w h))]
    ;; deliberate mutation: filling the new map's tiles
    (dotimes [y h]
      (dotimes [x w]
        (let [t (tile-at x y)] (when (pos? t) (aset tiles (+ (* y w) x) t)))))
    {:width w :height h :tiles tiles :start nil :name source}))

(defn- random-empty-cell [r g]
  (loop [k 0]
    (let [x (js/Math.floor (* (r) (:width g))) y (js/Math.floor (* (r) (:height g)))]
      (if (or (not (grid/solid? g x y)) (> k 10000)) [x y] (recur (inc k))))))

(defn- interior-point [r g]
  (let [[x y] (random-empty-cell r g)]
    [(+ x (between r 0.01 0.99)) (+ y (between r 0.01 0.99))]))

(defn- random-dir [r]
  (let [a (* 2 js/Math.PI (r))] [(js/Math.cos a) (js/Math.sin a)]))

;; --- the families ----------------------------------------------------------

(def neg-zero (/ -1 js/Infinity))

(defn- cases
  "`k` cases on grid `g`, each `(f)` giving [origin dir]."
  [g k f]
  (vec (for [_ (range k)] (let [[o d] (f)] {:grid g :origin o :dir d}))))

(defn- axis [r room n]
  {:name "axis"
   :doc "angles exactly 0/90/180/270, as exact unit vectors, with negative-zero components, and as cos/sin of the angle in radians (components like 6e-17)"
   :cases (cases room n
                 #(vector (interior-point r room)
                          (pick r [[1 0] [-1 0] [0 1] [0 -1] [neg-zero 1] [1 neg-zero]
                                   [neg-zero -1] [-1 neg-zero]
                                   [(js/Math.cos (/ js/Math.PI 2)) (js/Math.sin (/ js/Math.PI 2))]
                                   [(js/Math.cos js/Math.PI) (js/Math.sin js/Math.PI)]
                                   [(js/Math.cos (* 1.5 js/Math.PI)) (js/Math.sin (* 1.5 js/Math.PI))]])))})

(defn- corner-45 [r room n]
  {:name "corner-45"
   :doc "45 degree rays from integer points: every grid crossing is a lattice corner"
   :cases (cases room n
                 #(vector (random-empty-cell r room)
                          (pick r [[1 1] [1 -1] [-1 1] [-1 -1]])))})

(defn- edge-origin [r room n]
  {:name "edge-origin"
   :doc "origins exactly on a vertical or horizontal cell edge, or on a corner, random directions (axis-aligned a quarter of the time)"
   :cases (cases room n
                 #(let [[x y] (interior-point r room)
                        o (pick r [[(js/Math.floor x) y] [x (js/Math.floor y)]
                                   [(js/Math.floor x) (js/Math.floor y)]])]
                    [o (if (< (r) 0.25) (pick r [[1 0] [-1 0] [0 1] [0 -1]]) (random-dir r))]))})

(defn- tiny [r room n]
  {:name "tiny"
   :doc "one direction component 1e-300, 5e-324 or 1e-17 (either sign), the other +-1"
   :cases (cases room n
                 #(let [t (* (pick r [1e-300 5e-324 1e-17]) (pick r [1 -1]))
                        s (pick r [1 -1])]
                    [(interior-point r room) (if (< (r) 0.5) [t s] [s t])]))})

(defn- near-edge [r room n]
  {:name "near-edge"
   :doc "origins within 1e-15 of a vertical or horizontal grid line, rays (nearly) parallel to it: one component 0, 1e-17 or 1e-300"
   :cases (cases room n
                 #(let [[x y] (random-empty-cell r room)
                        off (* (pick r [1e-15 -1e-15 2e-15]) (pick r [1 2 4]))
                        t (* (pick r [0 1e-17 1e-300]) (pick r [1 -1]))
                        s (pick r [1 -1])]
                    (if (< (r) 0.5)
                      [[(+ x (if (neg? off) 1 0) off) (+ y (between r 0.05 0.95))] [t s]]
                      [[(+ x (between r 0.05 0.95)) (+ y (if (neg? off) 1 0) off)] [s t]])))})

(defn- near-corner [r room n]
  {:name "near-corner"
   :doc "origins within a few 1e-15 of a lattice corner, rays at 45 degrees give or take 1e-12: the sub cell is a sliver and its diagonal nearly the ray"
   :cases (cases room n
                 #(let [[x y] (random-empty-cell r room)
                        ex (pick r [1e-15 2e-15 (- 1 1e-15) (- 1 2e-15)])
                        ey (pick r [1e-15 2e-15 (- 1 1e-15) (- 1 2e-15)])
                        a (+ (* (pick r [1 3 5 7]) (/ js/Math.PI 4)) (* (pick r [-1 0 1]) 1e-12))]
                    [[(+ x ex) (+ y ey)] [(js/Math.cos a) (js/Math.sin a)]]))})

(defn- long-corridor [r corridor n]
  {:name "long"
   :doc "a corridor 1200 cells long: rays from its first cells along slopes that reach the far wall or the side walls far away"
   :cases (cases corridor (max 20 (quot n 8))
                 #(vector [(between r 1 4) (between r 1.05 1.95)]
                          [1 (* (pick r [1 -1]) (js/Math.pow 10 (between r -12 -3)))]))})

(defn- open-map [r open n]
  {:name "open"
   :doc "a map without border walls and few pillars: most rays leave the map"
   :cases (cases open n #(vector (interior-point r open) (random-dir r)))})

(defn- map-edge [r open n]
  {:name "map-edge"
   :doc "origins on the open map's outer boundary (x = 0, x = W, y = 0 or y = H), rays inward, outward and along it"
   :cases (cases open n
                 #(let [w (:width open) h (:height open)
                        u (between r 0 w) v (between r 0 h)]
                    [(pick r [[0 v] [w v] [u 0] [u h] [0 0] [w h]])
                     (if (< (r) 0.3) (pick r [[1 0] [-1 0] [0 1] [0 -1]]) (random-dir r))]))})

(defn- random-maps
  "The random family, or `k` of its cases (a piece of it, see
  `family-steps`)."
  [r k]
  {:name "random"
   :doc "random walled maps (8 to 32 cells a side, 10-40% walls), random poses"
   :cases (vec (for [_ (range k)]
                 (let [g (grid/parse (random-map r (+ 8 (js/Math.floor (* 24 (r))))
                                                 (+ 8 (js/Math.floor (* 24 (r))))
                                                 (between r 0.1 0.4) true) "random")]
                   {:grid g :origin (interior-point r g) :dir (random-dir r)})))})

(defn- ulp-diagonal [r room n]
  {:name "ulp-diagonal"
   :doc "from lattice points and cell centres, diagonals exact or one or two ulps off (1 and 1 - 2^-53, 1 + 2^-52, ...), any signs and scales: a near-tie at every corner"
   :cases (cases room n
                 #(let [[x y] (random-empty-cell r room)
                        off (pick r [1 0.9999999999999999 1.0000000000000002 0.9999999999999998
                                     1.0000000000000004])
                        m (pick r [1 1 3 1e-300 1e300 5e-324])
                        [dx dy] (if (< (r) 0.5) [1 off] [off 1])]
                    [(pick r [[x y] [(+ x 0.5) (+ y 0.5)] [(+ x 0.5) y]])
                     [(* (pick r [1 -1]) dx m) (* (pick r [1 -1]) dy m)]]))})

(defn- extreme [r room n]
  {:name "extreme"
   :doc "components anywhere from 5e-324 to 1.797e308, mixed: both subnormal, both huge (hypot overflows), one huge and one subnormal or zero"
   :cases (cases room n
                 #(let [mag (fn [] (pick r [5e-324 1e-323 2e-310 1e-300 1 (between r 0.1 4)
                                            1e300 1.7976931348623157e308 (between r 1e307 1.7e308)]))
                        s (fn [] (pick r [1 -1]))
                        [x y] (interior-point r room)]
                    [(pick r [[x y] [(js/Math.floor x) y] [x (js/Math.floor y)]])
                     (case (js/Math.floor (* 3 (r)))
                       0 [(* (s) (mag)) (* (s) (mag))]
                       1 (let [m (mag)] [(* (s) m) (* (s) m)])
                       [(* (s) (mag)) (pick r [0 neg-zero 5e-324 -5e-324])])]))})

(defn- staircase [r n]
  {:name "staircase"
   :doc "a 96x96 map with a wall on every cell just above its diagonal, (x, x + 1): rays one ulp below 45 degrees pass next to every lattice corner and must never enter one of those cells (DDA's running sums used to drift into one)"
   :cases (let [g (grid/parse (str/join "\n" (for [y (range 96)]
                                                (apply str (for [x (range 96)]
                                                             (if (or (= x 0) (= y 0) (= x 95) (= y 95) (= y (inc x)))
                                                               "#" ".")))))
                              "staircase")]
            (cases g (max 20 (quot n 8))
                   #(let [k (+ 1 (js/Math.floor (* 80 (r))))]
                      [(pick r [[(+ k 0.5) (+ k 0.5)] [k k] [(+ k 0.5) (- k 0.5)]])
                       (pick r [[1 0.9999999999999999] [1 0.9999999999999998] [0.9999999999999999 1]
                                [-1 -0.9999999999999999] [1 1]])])))})

(def far-size
  "The far family's map: `[w h]` cells, as wide as 16.16 fixed point's
  largest map allows, so every method casts it."
  [16000 16])

(defn- far [r n]
  (let [[w h] far-size
        g (generated-grid w h "far" (fn [x y]
                                      (cond (or (= x 0) (= y 0) (= x (dec w)) (= y (dec h))) 35
                                            (< (r) 0.08) (+ 49 (js/Math.floor (* 4 (r))))
                                            :else 0)))]
    {:name "far"
     :doc (str "far from the origin: a " w "x" h " map with pillars, origins within 100 cells of its far end (coordinates near "
               w "), random directions and 1-ulp diagonals: float32's spacing there is 2^-10 map units")
     :cases (cases g (max 20 (quot n 4))
                   #(let [x (between r (- w 100) (- w 1.5)) y (between r 1 (- h 1))
                          [cx cy] [(js/Math.floor x) (js/Math.floor y)]
                          o (if (grid/solid? g cx cy) [(+ (- w 50) 0.5) (+ (js/Math.floor (/ h 2)) 0.5)] [x y])]
                      [o (if (< (r) 0.5) (random-dir r) (pick r [[-1 0.9999999999999999] [1 1] [-1 -1] [-1 1e-3]]))]))}))

(def door-map
  "The door families' map: four rooms joined by two `|` doors (leaves on
  x = 6.5, jambs north and south) and two `-` doors (leaves on y = 4.5,
  jambs west and east)."
  (str/join "\n" ["#############"
                  "#.....#.....#"
                  "#.....|.....#"
                  "#.....#.....#"
                  "###-#####-###"
                  "#.....#.....#"
                  "#.....|.....#"
                  "#.....#.....#"
                  "#############"]))

(def door-fractions
  "The open fractions the door families set, each door of a case the same:
  closed, a quarter, half, three quarters open (dyadic: every open edge is
  an exact double), 0.3 (not dyadic: its edge 1 - 0.3 is a rounding) and
  fully open."
  [0 0.25 0.5 0.75 0.3 1])

(defn- door-grid
  "The door map with every door at open fraction `f`."
  [g f]
  (door/with-open-fractions g (constantly f)))

(defn- door-leaf
  "A random door of grid `g`: `{:cell [cx cy] :x? (true for |)}`."
  [r g]
  (let [^js cells (grid/door-cells g) k (js/Math.floor (* (r) (.-length cells)))
        idx (aget cells k) w (:width g) cx (mod idx w) cy (quot idx w)]
    {:cell [cx cy] :x? (== (grid/tile g cx cy) grid/door-x-code)}))

(defn- on-leaf
  "The point at cell coordinate `s` along the leaf of `leaf` (its plane)."
  [{[cx cy] :cell x? :x?} s]
  (if x? [(+ cx 0.5) (+ cy s)] [(+ cx s) (+ cy 0.5)]))

(defn- toward
  "A ray [origin dir] from a point `back` units before `p` along the exact
  direction `d` (small dyadics, so origin and crossing are exact doubles),
  turned one or two ulps off a fifth of the time each way."
  [r [px py] [dx dy] back]
  (let [o [(- px (* back dx)) (- py (* back dy))]
        off (pick r [1 1 1 0.9999999999999999 1.0000000000000002])]
    [o (if (< (r) 0.5) [(* dx off) dy] [dx (* dy off)])]))

(defn- dyadic-dir
  "A direction crossing the leaf of `leaf` (across component +-1, along
  component a small dyadic), from the side `sign` (+1: from the west or
  north)."
  [r {x? :x?} sign]
  (let [a (* sign 1) b (* (pick r [1 -1]) (pick r [0 0.125 0.25 0.5]))]
    (if x? [a b] [b a])))

(defn- door-cases
  "`n` cases on the door map `g`, each at an open fraction of
  `door-fractions` on a random door leaf (drawn from `r` first, in that
  order): `(ray f leaf)` gives the case's `{:origin :dir}`, drawing what it
  needs from `r` after them."
  [r g n ray]
  (vec (for [_ (range n)]
         (let [f (pick r door-fractions) gf (door-grid g f) leaf (door-leaf r g)]
           (assoc (ray f leaf) :grid gf)))))

(defn- door-edge [r g n]
  {:name "door-edge"
   :doc "rays grazing a door leaf's open edge (s = 1 - f) exactly, or one ulp off, from either side, at every open fraction of door-fractions"
   :cases (door-cases r g n
                      (fn [f leaf]
                        (let [sign (pick r [1 -1])
                              [o d] (toward r (on-leaf leaf (door/leaf-end f)) (dyadic-dir r leaf sign) (pick r [0.5 1 2]))]
                          {:origin o :dir d})))})

(defn- door-plane [r g n]
  {:name "door-plane"
   :doc "rays along a door leaf's plane from inside its cell (the across component 0, -0, 1e-17 or 5e-324), or crossing the plane at a grazing angle"
   :cases (door-cases r g n
                      (fn [_ leaf]
                        (let [o (on-leaf leaf (between r 0.02 0.98))
                              along (pick r [1 -1])
                              across (pick r [0 neg-zero 1e-17 -1e-17 5e-324 1e-3 -1e-3])]
                          {:origin o :dir (if (:x? leaf) [across along] [along across])})))})

(defn- door-jamb [r g n]
  {:name "door-jamb"
   :doc "rays through the corners of a door cell (where its jambs end) and through the leaf's closed end (s = 0, on the jamb's face), exactly along dyadic directions"
   :cases (door-cases r g n
                      (fn [_ leaf]
                        (let [[cx cy] (:cell leaf)
                              p (pick r [[cx cy] [(inc cx) cy] [cx (inc cy)] [(inc cx) (inc cy)]
                                         (on-leaf leaf 0) (on-leaf leaf 1)])
                              [o d] (toward r p (dyadic-dir r leaf (pick r [1 -1])) (pick r [0.5 1 2]))]
                          {:origin o :dir d})))})

(defn- door-inside [r g n]
  {:name "door-inside"
   :doc "rays from inside a door cell: random origins (on the leaf's plane a fifth of the time) and random or axis-aligned directions, the leaf ahead or behind"
   :cases (door-cases r g n
                      (fn [_ leaf]
                        (let [[cx cy] (:cell leaf)
                              o (if (< (r) 0.2)
                                  (on-leaf leaf (between r 0 1))
                                  [(+ cx (between r 0.01 0.99)) (+ cy (between r 0.01 0.99))])]
                          {:origin o
                           :dir (if (< (r) 0.3) (pick r [[1 0] [-1 0] [0 1] [0 -1]]) (random-dir r))})))})

(defn- door-open [r g n]
  {:name "door-open"
   :doc "random and axis-aligned rays from the rooms through the doors, closed, half open and fully open"
   :cases (vec (for [_ (range n)]
                 (let [f (pick r [0 0.5 1 (between r 0 1)]) gf (door-grid g f) leaf (door-leaf r g)
                       [cx cy] (:cell leaf)
                       ;; an origin a few cells before the door, across its leaf
                       s (pick r [1 -1]) k (between r 1.2 3.5)
                       o (if (:x? leaf)
                           [(+ cx 0.5 (* s -1 k)) (+ cy (between r 0.05 0.95))]
                           [(+ cx (between r 0.05 0.95)) (+ cy 0.5 (* s -1 k))])
                       d (if (< (r) 0.3)
                           (if (:x? leaf) [s 0] [0 s])
                           (let [a (between r -0.6 0.6)] (if (:x? leaf) [s a] [a s])))]
                   {:grid gf :origin o :dir d})))})

(defn family-steps
  "The construction of `families` in steps: a vector of functions of no
  arguments, in report order, each returning the next family or, for the
  random family (a map parsed per case), the next 50 of its cases; join
  what they give with `add-piece`. They share one generator: call each
  once, in order (the page calls one a task, so no frame waits for all of
  them)."
  [n]
  (let [r (rng 20261212)
        room (grid/parse (random-map r 16 16 0.15 true) "room")
        open (grid/parse (random-map r 24 24 0.04 false) "open")
        corridor (grid/parse (corridor-map 1200) "corridor")]
    (-> [#(axis r room n) #(corner-45 r room n) #(edge-origin r room n) #(tiny r room n)
         #(near-edge r room n) #(near-corner r room n) #(long-corridor r corridor n)
         #(open-map r open n) #(map-edge r open n)]
        (into (map (fn [a] #(random-maps r (- (min n (+ a 50)) a)))) (range 0 n 50))
        (into [#(ulp-diagonal r room n) #(extreme r room n) #(staircase r n) #(far r n)])
        ;; the door families, after the others (so theirs do not change)
        (into (let [dg (delay (grid/parse door-map "doors"))]
                [#(door-edge r @dg n) #(door-plane r @dg n) #(door-jamb r @dg n)
                 #(door-inside r @dg n) #(door-open r @dg n)])))))

(defn add-piece
  "`families` (a vector) with `piece`, what a step of `family-steps` gave:
  the next family, or more cases of the last one (the same `:name`)."
  [families piece]
  (let [last-family (peek families)]
    (if (and last-family (= (:name last-family) (:name piece)))
      (conj (pop families) (update last-family :cases into (:cases piece)))
      (conj families piece))))

(defn families
  "The case families, in report order: maps of `:name`, `:doc`, and `:cases`,
  a vector of `{:grid g :origin [x y] :dir [dx dy]}`. `n` rays per family
  (fewer for the long corridor, the staircase and the far map). One
  generator feeds them in this order, so a family's rays do not change when
  one is added after it (see `family-steps`, the same construction a family
  at a time)."
  ([] (families 400))
  ([n]
   ;; in order: each family draws from the one generator
   (reduce (fn [acc step] (add-piece acc (step))) [] (family-steps n))))

;; --- judging a ray --------------------------------------------------------

(defn near-corner?
  "True when a ray along `dir`, not axis-aligned, hits at `[x y]` within 1e-9
  of a lattice corner in both coordinates: in floating point that is a
  corner tie. (A ray along a grid line meets lattice points without any tie:
  its row or column is fixed.)"
  [[x y] dir]
  (let [[ux uy] (cast/unit dir)]
    (boolean (and x (> (js/Math.abs ux) 1e-9) (> (js/Math.abs uy) 1e-9)
                  (< (js/Math.abs (- x (js/Math.round x))) 1e-9)
                  (< (js/Math.abs (- y (js/Math.round y))) 1e-9)))))

(defn exact-options
  "The exact reference's options that match `method`: the corner convention
  of its registry entry (`:y-first` for the DDAs, `:diagonal` for the
  others)."
  [method]
  {:corner (:corner (registry/method method))})

(defn exact
  "Case `c` cast by the exact reference with options `xo` (`exact-options`
  of a method): raycaster.exact/cast-exact's result."
  [{:keys [grid origin dir]} xo]
  (exact/cast-exact grid origin dir xo))

(defn outcome
  "One case cast by the method with `opts` and by the exact reference:
  `{:case c :exact e :got g :tie? :wrong? :error}`, where `:tie?` means the
  exact ray passed exactly through a lattice corner or hits within 1e-9 of
  one, `:wrong?` means a different
  hit or miss or a different wall cell, and `:error` is the absolute length
  difference in map units when both hit (nil otherwise). `e`, when given,
  is the case's exact result for that method (`exact`), cast once and
  shared by the methods of one corner convention."
  ([c opts] (outcome c opts (exact c (exact-options (:method opts)))))
  ([{:keys [grid origin dir] :as c} opts e]
   (let [g (cast/cast-ray grid origin dir opts)
         both (and (:hit? e) (:hit? g))]
     {:case c :exact e :got g :tie? (or (boolean (:corner-tie? e)) (near-corner? (:point e) dir))
      :wrong? (or (not= (:hit? e) (:hit? g)) (and both (not= (:cell e) (:cell g))))
      :error (when both (js/Math.abs (- (:length g) (:length e))))})))
