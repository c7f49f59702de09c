(ns raycaster.exact-test
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer-macros [deftest is testing]]
            [raycaster.exact :as exact]))

(defn- grid
  "Grid map from row strings: '.' empty, any other char a wall (its char code)."
  [rows]
  (let [h (count rows)
        w (count (first rows))
        tiles (js/Uint8Array. (* w h))]
    (each [[y row] (map-indexed vector rows)
            [x ch] (map-indexed vector row)]
      (aset tiles (+ (* y w) x) (if (= ch ".") 0 (.charCodeAt ch 0))))
    {:width w :height h :tiles tiles}))

(defn- big [n] (js/BigInt n))

(defn- rat=
  "Exact equality of the result's t with p/q (integers or BigInts)."
  [{:keys [t-num t-den]} p q]
  (js* "(~{} * ~{} === ~{} * ~{})" t-num (big q) (big p) t-den))

(defn- close?
  "Within 1 ulp-ish (relative 2^-52)."
  [a b]
  (<= (js/Math.abs (- a b)) (* (js/Math.abs a) 2.220446049250313e-16)))

(def ^:private box
  (grid ["#######"
         "#.....#"
         "#.....#"
         "#.....#"
         "#######"]))

(deftest axis-aligned-rays
  (testing "right: wall column 6, from x = 1.5"
    (let [r (exact/cast-exact box [1.5 2.5] [1 0])]
      (is (:hit? r))
      (is (rat= r 9 2))
      (is (= 4.5 (:length r)))
      (is (= [6 2] (:cell r)))
      (is (= :x (:side r)))
      (is (= 35 (:tile r)))
      (is (= [6 2.5] (:point r)))
      (is (= 5 (:steps r)))
      (is (false? (:corner-tie? r)))))
  (testing "left"
    (let [r (exact/cast-exact box [3.5 2.5] [-1 0])]
      (is (= [2.5 [0 2] :x [1 2.5]] ((juxt :length :cell :side :point) r)))))
  (testing "down, unnormalised direction: t = 1.25, length 2.5"
    (let [r (exact/cast-exact box [1.5 1.5] [0 2])]
      (is (rat= r 5 4))
      (is (= [2.5 [1 4] :y] ((juxt :length :cell :side) r)))))
  (testing "up"
    (let [r (exact/cast-exact box [1.5 3.5] [0 -0.5])]
      (is (rat= r 5 1))
      (is (= [2.5 [1 0] :y [1.5 1]] ((juxt :length :cell :side :point) r))))))

(deftest negative-zero-components
  (testing "-0.0 acts as 0: the column stays floor(ox)"
    (let [r (exact/cast-exact box [2.5 2.5] [-0.0 1])]
      (is (= [1.5 [2 4] :y] ((juxt :length :cell :side) r)))))
  (testing "-0.0 origin coordinate"
    (let [g (grid ["..#"])
          r (exact/cast-exact g [-0.0 0.5] [1 0])]
      (is (= [2.0 [2 0] :x] ((juxt :length :cell :side) r)))
      (is (:start-on-edge? r))))
  (testing "dy = -0.0 along the grid line y = 1: row is floor(1) = 1"
    (let [g (grid ["####"
                   "...."
                   "...#"])
          r (exact/cast-exact g [0.5 1.0] [1 -0.0])]
      (is (= [3.5 [4 1]] [(:length r) (:point r)]) "passes over row 1, leaves the map")
      (is (false? (:hit? r)))
      (is (:grazing? r)))))

(deftest origin-on-edge
  (let [g (grid ["#...#"])]
    (testing "on the edge x = 1 facing into the wall at column 0: t = 0 hit"
      (let [r (exact/cast-exact g [1.0 0.5] [-1 0])]
        (is (:hit? r))
        (is (rat= r 0 1))
        (is (= [0 [0 0] nil 0 [1 0.5]] ((juxt :length :cell :side :steps :point) r)))))
    (testing "same edge facing away"
      (let [r (exact/cast-exact g [1.0 0.5] [1 0])]
        (is (= [3 [4 0] :x] ((juxt :length :cell :side) r)))))
    (testing "on the edge x = 4 facing the wall at column 4"
      (let [r (exact/cast-exact g [4.0 0.5] [1 0.25])]
        (is (= [0 [4 0] nil] ((juxt :length :cell :side) r)))))
    (testing "starting inside a wall"
      (let [r (exact/cast-exact g [0.3 0.5] [1 0])]
        (is (= [true 0 [0 0] nil] ((juxt :hit? :length :cell :side) r)))))))

(deftest origin-on-lattice-corner
  (let [g (grid ["#.."
                 "..."
                 "..#"])]
    (testing "corner (1,1) looking up-left: occupied cell is (0,0), a wall"
      (let [r (exact/cast-exact g [1.0 1.0] [-1 -1])]
        (is (= [true 0 [0 0] nil] ((juxt :hit? :length :cell :side) r)))
        (is (:corner-tie? r))
        (is (= [[1 0] [0 1]] (:tie-cells r)))))
    (testing "corner (1,1) looking down-right: through corner (2,2) into the wall"
      (let [r (exact/cast-exact g [1.0 1.0] [1 1])]
        (is (= [true [2 2] :corner] ((juxt :hit? :cell :side) r)))
        (is (rat= r 1 1))
        (is (= (js/Math.sqrt 2) (:length r)))
        (is (= [2 2] (:point r)))
        (is (:corner-tie? r))
        (is (= [[0 1] [1 0] [2 1] [1 2]] (:tie-cells r)))))
    (testing "corner (1,1) looking right along y = 1: row 1 is open"
      (let [r (exact/cast-exact g [1.0 1.0] [1 0])]
        (is (= [false 2 nil] ((juxt :hit? :length :cell) r)))
        (is (false? (:corner-tie? r)))
        (is (:grazing? r))))))

(deftest diagonal-between-corner-touching-walls
  ;; walls (1,0) and (0,1) touch only at the corner (1,1); the 45 degree ray from
  ;; (0,0) slips between them and goes on through the corners (2,2), (3,3)
  (let [g (grid [".#...."
                 "#....."
                 "......"
                 "...X.."
                 "......"])
        r (exact/cast-exact g [0 0] [1 1])]
    (is (:hit? r))
    (is (= [[3 3] :corner 88] ((juxt :cell :side :tile) r)))
    (is (rat= r 3 1))
    (is (= [3 3] (:point r)))
    (is (= (js/Math.sqrt 18) (:length r)) "correctly rounded 3*sqrt(2), not 3*fl(sqrt 2)")
    (is (= 3 (:steps r)))
    (is (:corner-tie? r))
    (is (some #{[1 0]} (:tie-cells r)))
    (is (some #{[0 1]} (:tie-cells r)))
    (is (<= (count (:tie-cells r)) 8)))
  (testing "without the X the ray leaves the map through its corner (5,5)"
    (let [g (grid [".#..."
                   "#...."
                   "....."
                   "....."
                   "....."])
          r (exact/cast-exact g [0 0] [1 1])]
      (is (= [false nil 5] ((juxt :hit? :cell :steps) r)))
      (is (rat= r 5 1))
      (is (= [5 5] (:point r)))
      (is (:corner-tie? r))
      (is (= 8 (count (:tie-cells r))) "capped at 8"))))

(deftest tiny-components
  (testing "dy = 1e-300: no row change before the wall"
    (let [r (exact/cast-exact box [1.5 2.5] [1 1e-300])]
      (is (= [true [6 2] :x 4.5] ((juxt :hit? :cell :side :length) r)))
      (is (= [6 2.5] (:point r)))))
  (testing "origin on y = 1 with dy = -1e-300: occupied row is 0 (a wall), t = 0"
    (let [r (exact/cast-exact box [1.5 1.0] [1 -1e-300])]
      (is (= [true [1 0] nil 0] ((juxt :hit? :cell :side :length) r)))))
  (testing "origin on y = 1 with dy = +1e-300: row 1, runs to the right wall"
    (let [r (exact/cast-exact box [1.5 1.0] [1 1e-300])]
      (is (= [true [6 1] :x 4.5] ((juxt :hit? :cell :side :length) r)))))
  (testing "dy = 5e-324 (smallest subnormal), huge dx"
    (let [r (exact/cast-exact box [1.5 2.5] [1e300 5e-324])]
      (is (= [true [6 2] :x [6 2.5]] ((juxt :hit? :cell :side :point) r)))
      (is (not (rat= r 0 1)) "t is tiny but not zero")
      (is (= 4.5 (:length r))))))

(deftest open-map-miss
  (let [g (grid ["..." "..." "..."])]
    (testing "leaves through the right edge"
      (let [r (exact/cast-exact g [0.5 1.5] [1 0])]
        (is (= [false :left-map 2.5 [3 1.5] nil nil nil]
               ((juxt :hit? :reason :length :point :cell :tile :side) r)))
        (is (rat= r 5 2))))
    (testing "leaves through the top edge, slanted 3-4-5"
      (let [r (exact/cast-exact g [1.5 1.5] [3 -4])]
        ;; y reaches 0 at t = 1.5/4 = 0.375, length 0.375 * 5
        (is (rat= r 3 8))
        (is (= 1.875 (:length r)))
        (is (= [2.625 0] (:point r)))))
    (testing "origin outside the grid: miss at t = 0"
      (let [r (exact/cast-exact g [-0.5 1.5] [1 0])]
        (is (= [false 0 0] ((juxt :hit? :length :steps) r)))))
    (testing "origin on the map corner (0,0) heading down-left: outside at once, a corner tie"
      (let [r (exact/cast-exact g [0 0] [-1 1])]
        (is (= [false 0 true [[0 0] [-1 -1]]] ((juxt :hit? :length :corner-tie? :tie-cells) r)))))))

(deftest long-corridor
  (let [g (grid (vec (repeat 1200 ".")))
        gw (grid (conj (vec (repeat 1199 ".")) "#"))]
    (testing "straight down the 1x1200 corridor: miss at y = 1200"
      (let [r (exact/cast-exact g [0.5 0.5] [0 1])]
        (is (= [false 1199.5 [0.5 1200] 1200] ((juxt :hit? :length :point :steps) r)))))
    (testing "wall at the far end"
      (let [r (exact/cast-exact gw [0.5 0.25] [0 3])]
        (is (= [true [0 1199] :y 1198.75] ((juxt :hit? :cell :side :length) r)))
        (is (rat= r 4795 12))))
    (testing "slightly slanted: leaves through the bottom"
      (let [r (exact/cast-exact g [0.5 0.5] [1e-4 1])]
        (is (false? (:hit? r)))
        (is (rat= r 2399 2))
        (is (= 1200 (second (:point r))))
        (is (close? (* 1199.5 (js/Math.hypot 1e-4 1)) (:length r)))))))

(deftest max-distance
  (testing "wall at length 4.5"
    (let [o [1.5 2.5] d [1 0]]
      (is (= [false :max-distance 2.0 nil [3.5 2.5]]
             ((juxt :hit? :reason :length :cell :point)
              (exact/cast-exact box o d {:max-distance 2.0}))))
      (is (:hit? (exact/cast-exact box o d {:max-distance 4.5})) "exactly at D is a hit")
      (is (not (:hit? (exact/cast-exact box o d {:max-distance 4.499999999999999}))))
      (is (:hit? (exact/cast-exact box o d {:max-distance ##Inf})))))
  (testing "map exit before max distance stays :left-map"
    (let [r (exact/cast-exact (grid ["..."]) [0.5 0.5] [1 0] {:max-distance 10})]
      (is (= [:left-map 2.5] ((juxt :reason :length) r)))))
  (testing "unnormalised direction: D is a Euclidean length, not a t"
    (let [g (grid ["....#"])
          r (exact/cast-exact g [0.5 0.1] [3 0.0] {:max-distance 3.5})]
      (is (= [:hit 3.5] ((juxt :reason :length) r)))))
  (testing "slanted: length 5 at t = 1 for d = (3,4)"
    (let [g (grid (vec (repeat 10 "..........")))
          r (exact/cast-exact g [0.5 0.5] [3 4] {:max-distance 5})]
      (is (= [:max-distance 5] ((juxt :reason :length) r)))
      (is (= [3.5 4.5] (:point r))))))

(defn- thrown-message [f]
  (try (f) nil (catch :default e (ex-message e))))

(deftest bad-input
  (each [[o d] [[[1.5 1.5] [0 0]]
                 [[1.5 1.5] [-0.0 0.0]]
                 [[1.5 1.5] [##NaN 1]]
                 [[1.5 1.5] [1 ##Inf]]
                 [[1.5 1.5] [##-Inf 0]]
                 [[##NaN 1.5] [1 0]]
                 [[1.5 ##Inf] [1 0]]]]
    (let [msg (thrown-message #(exact/cast-exact box o d))]
      (is (string? msg) (str "throws for " o " " d))
      (is (and msg (not (re-find #"\n" msg))))))
  (is (re-find #"non-zero" (thrown-message #(exact/cast-exact box [1.5 1.5] [0 0]))))
  (is (string? (thrown-message #(exact/cast-exact box [1.5 1.5] [1 0] {:max-distance -1}))))
  (is (string? (thrown-message #(exact/double->rational ##NaN)))))

(defn- pow2 [k] (js* "(~{} << ~{})" (big 1) (big k)))
(defn- b+ [a b] (js* "(~{} + ~{})" (big a) (big b)))
(defn- b* [a b] (js* "(~{} * ~{})" (big a) (big b)))

(deftest double->rational-values
  (let [[n d] (exact/double->rational 0.1)]
    (is (= "3602879701896397" (str n)))
    (is (identical? (pow2 55) d)))
  (is (= ["0" "1"] (map str (exact/double->rational -0.0))))
  (is (= ["0" "1"] (map str (exact/double->rational 0))))
  (is (= ["-5" "2"] (map str (exact/double->rational -2.5))))
  (is (= ["3" "1"] (map str (exact/double->rational 3))))
  (let [[n d] (exact/double->rational 5e-324)]
    (is (= "1" (str n)))
    (is (identical? (pow2 1074) d)))
  (let [[n d] (exact/double->rational 1e-300)]
    (is (identical? d (pow2 1049)) "53-bit odd significand, 2^-1049 ulp")
    (is (= 1e-300 (exact/rational->double n d))))
  (let [[n d] (exact/double->rational 1e300)]
    (is (= "1" (str d)))
    (is (= (str (js/BigInt 1e300)) (str n))))
  (let [[n d] (exact/double->rational (js/Math.pow 2 -1074))]
    (is (= ["1" (str (pow2 1074))] [(str n) (str d)])))
  (let [[n d] (exact/double->rational 2.2250738585072014e-308)] ; smallest normal
    (is (= ["1" (str (pow2 1022))] [(str n) (str d)]))))

(deftest rational->double-rounding
  (is (= (/ 1 3) (exact/rational->double 1 3)))
  (is (= (/ 2 3) (exact/rational->double 2 3)))
  (is (= (/ -2 3) (exact/rational->double -2 3)))
  (is (= (/ -2 3) (exact/rational->double 2 -3)))
  (is (= 0.1 (exact/rational->double 1 10)))
  (is (= 0 (exact/rational->double 0 7)))
  (testing "ties to even"
    (let [p53 (pow2 53)]
      (is (= 9007199254740992 (exact/rational->double (b+ p53 1) 1)))
      (is (= 9007199254740996 (exact/rational->double (b+ p53 3) 1)))
      ;; just above the tie rounds up
      (is (= 9007199254740994
             (exact/rational->double (b+ (b* p53 4) 5) 4)))))
  (testing "subnormals"
    (is (= 5e-324 (exact/rational->double 3 (pow2 1076))) "0.75 ulp -> 1 ulp")
    (is (= 0 (exact/rational->double 1 (pow2 1075))) "half ulp ties to 0")
    (is (= 1e-323 (exact/rational->double 3 (pow2 1075))) "1.5 ulp ties to 2")
    (is (= 5e-324 (exact/rational->double 1 (b+ (pow2 1075) -1))))
    (is (= 2.225073858507201e-308 (exact/rational->double (b+ (pow2 52) -1) (pow2 1074)))))
  (testing "overflow and the largest double"
    (is (= ##Inf (exact/rational->double (pow2 1024) 1)))
    (is (= ##-Inf (exact/rational->double (b* (pow2 1100) -1) 3)))
    (let [[n d] (exact/double->rational 1.7976931348623157e308)]
      (is (= 1.7976931348623157e308 (exact/rational->double n d)))))
  (testing "round trip"
    (each [x [0.1 -0.3 1e300 -1e-300 5e-324 1.7976931348623157e308 12345.678
               2.2250738585072014e-308 4.9e-322 0.5 -7]]
      (let [[n d] (exact/double->rational x)]
        (is (= x (exact/rational->double n d)) (str x))))
    (let [xs (for [i (range 400)]
               (* (- (js/Math.random) 0.5)
                  (js/Math.pow 2 (- (rand-int 2099) 1075))))]
      (is (every? (fn [x] (let [[n d] (exact/double->rational x)]
                            (= x (exact/rational->double n d))))
                  xs)))))

;; --- the exact decision the walks fall back to ---------------------------------

(defn- next-up [x]
  (let [b (js/Float64Array. 1) u (js/Uint32Array. (.-buffer b))]
    (aset b 0 x)
    (if (== (aget u 0) 0xffffffff) (do (aset u 0 0) (aset u 1 (inc (aget u 1)))) (aset u 0 (inc (aget u 0))))
    (aget b 0)))

(deftest compare-crossings-decides-ties-and-near-ties
  (testing "an exact corner: 45 degrees from a lattice point"
    (is (= 0 (exact/compare-crossings 1 1 1 1 2 2)))
    (is (= 0 (exact/compare-crossings 1.5 1.5 -3 -3 1 1))))
  (testing "one ulp off either way"
    (is (= 1 (exact/compare-crossings 1.5 1.5 1 (next-up 1) 2 2)) "steeper: y first")
    (is (= -1 (exact/compare-crossings 1.5 1.5 1 0.9999999999999999 2 2)) "flatter: x first"))
  (testing "zero components never reach their axis's line"
    (is (= -1 (exact/compare-crossings 1.5 1.5 1 0 2 2)))
    (is (= 1 (exact/compare-crossings 1.5 1.5 (/ -1 js/Infinity) 1 2 2)))))

(deftest the-fast-exact-path-agrees-with-bigint-rationals
  ;; near-ties from random origins, directions a few ulps off the corner's,
  ;; and extreme magnitudes (which take the BigInt path inside)
  (let [r (let [s (volatile! 7)] #(do (vswap! s (fn [x] (mod (+ (* x 1103515245) 12345) 2147483648)))
                                      (/ @s 2147483648)))]
    (each [_ (range 3000)]
      (let [ox (+ (js/Math.floor (* 50 (r))) (if (< (r) 0.3) 0 (r)))
            oy (+ (js/Math.floor (* 50 (r))) (if (< (r) 0.3) 0 (r)))
            lx (+ (js/Math.floor ox) (if (< (r) 0.5) 1 2))
            ly (+ (js/Math.floor oy) (if (< (r) 0.5) 1 2))
            dx (- lx ox) dy (- ly oy)
            dy (loop [d dy k (js/Math.floor (* 4 (r)))] (if (pos? k) (recur (next-up d) (dec k)) d))
            m (nth [1 1e-300 5e-324 1e300 3.7] (js/Math.floor (* 5 (r))))
            dx (* dx m) dy (* dy m)]
        (when (and (not (zero? dx)) (not (zero? dy)))
          (is (= (exact/compare-crossings-big ox oy dx dy lx ly)
                 (exact/compare-crossings ox oy dx dy lx ly))
              (pr-str [ox oy dx dy lx ly])))))))
