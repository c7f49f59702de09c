(ns raycaster.exact
  "Exact reference ray caster for a 2D tile grid, free of floating-point rounding.

  Every finite double is a dyadic rational, so the inputs are converted exactly to
  BigInt rationals and the whole grid walk (Amanatides & Woo style) is done with
  exact integer comparisons. Doubles only appear in the outputs (:length, :point),
  and each of those is correctly rounded from the exact value.

  Conventions: x grows right (columns), y grows down (rows); cell (i, j) covers
  [i, i+1) x [j, j+1); cells outside [0,W) x [0,H) do not exist.

  Grid input: {:width W :height H :tiles t}, t a typed array (e.g. Uint8Array) of
  length W*H, row-major (index y*W + x), 0 = empty, non-zero = wall (the tile code),
  except a door's code (`|`, `-`: raycaster.grid/door-code?), whose cell holds a leaf
  (raycaster.door) at the open fraction of `(:doors grid)` (absent: closed). A ray
  entering a door cell meets the leaf's plane exactly (`leaf-t-exact`, its tie
  convention) or walks on through the cell.

  Of the project it uses only `raycaster.grid` (what is a wall). `raycaster.cast` uses
  `compare-crossings` as the exact fallback of its float decisions, and
  `cast-exact` for the rare direction its float walk cannot represent."
  (:require [raycaster.door :as door]
            [raycaster.grid :as grid]))

;; ---------------------------------------------------------------------------
;; BigInt primitives. js* keeps these plain JS operators on BigInt values; cljs
;; functions such as zero?, pos?, quot, mod or compare would coerce to Number.
;; Constants come from BigInt() calls, never 0n literals: Closure's optimiser
;; types `a % b` as a number and folds e.g. `(a % b) === 0n` to false.

(def ^:private B0 (js/BigInt 0))
(def ^:private B1 (js/BigInt 1))
(def ^:private B2P32 (js/BigInt 4294967296))
(def ^:private B2P52 (js/BigInt 4503599627370496))

(defn- big [n] (js/BigInt n))
(defn- b+ [a b] (js* "(~{} + ~{})" a b))
(defn- b- [a b] (js* "(~{} - ~{})" a b))
(defn- b* [a b] (js* "(~{} * ~{})" a b))
(defn- bquot [a b] (js* "(~{} / ~{})" a b))
(defn- brem [a b] (js* "(~{} % ~{})" a b))
(defn- bneg [a] (js* "(- ~{})" a))
(defn- ^boolean b< [a b] (js* "(~{} < ~{})" a b))
(defn- ^boolean b<= [a b] (js* "(~{} <= ~{})" a b))
(defn- ^boolean b= [a b] (js* "(~{} === ~{})" a b))
(defn- ^boolean bzero? [a] (js* "(~{} === ~{})" a B0))
(defn- ^boolean bneg? [a] (js* "(~{} < ~{})" a B0))
(defn- ^boolean bodd? [a] (js* "((~{} & ~{}) !== ~{})" a B1 B0))
(defn- bshl
  "a * 2^n for a Number n >= 0."
  [a n] (js* "(~{} << ~{})" a (big n)))
(defn- bshr
  "floor(a / 2^n) for a >= 0 and a Number n >= 0."
  [a n] (js* "(~{} >> ~{})" a (big n)))
(defn- babs [a] (if (bneg? a) (bneg a) a))
(defn- bmax [a b] (if (b< a b) b a))
(defn- bnum
  "BigInt -> Number (exact for |a| <= 2^53)."
  [a] (js/Number a))

(defn- bitlen
  "Number of bits of a BigInt a >= 0 (0 for 0)."
  [a]
  (if (bzero? a)
    0
    (let [^string s (.toString ^js a 16)]
      (+ (* 4 (dec (.-length s)))
         (- 32 (js/Math.clz32 (js/parseInt (.charAt s 0) 16)))))))

(defn- bfloor-div
  "floor(a / b) for BigInts, b > 0."
  [a b]
  (let [q (bquot a b)]
    (if (and (bneg? a) (not (bzero? (brem a b)))) (b- q B1) q)))

(defn- isqrt
  "floor(sqrt(n)) for a BigInt n >= 0 (Newton iteration from above)."
  [n]
  (if (bzero? n)
    B0
    (loop [x (bshl B1 (quot (inc (bitlen n)) 2))]
      (let [y (bshr (b+ x (bquot n x)) 1)]
        (if (b< y x) (recur y) x)))))

;; ---------------------------------------------------------------------------
;; Double <-> rational

(def ^:private ^js scratch (js/DataView. (js/ArrayBuffer. 8)))

(defn- pow2
  "2^k as an exact double, for integer k in [-1074, 1023]."
  [k]
  (if (>= k -1022)
    (do (.setUint32 scratch 0 (* (+ k 1023) 1048576))
        (.setUint32 scratch 4 0))
    (let [bit (+ k 1074)]                       ; subnormal: a single mantissa bit
      (if (>= bit 32)
        (do (.setUint32 scratch 0 (js/Math.pow 2 (- bit 32)))
            (.setUint32 scratch 4 0))
        (do (.setUint32 scratch 0 0)
            (.setUint32 scratch 4 (js/Math.pow 2 bit))))))
  (.getFloat64 scratch 0))

(defn- ctz32
  "Trailing zero bits of a non-zero 32-bit unsigned Number."
  [v]
  (- 31 (js/Math.clz32 (bit-and v (- v)))))

(defn double->rational
  "Exact value of a finite double x as [num den]: two BigInts with den = 2^k > 0
  (k >= 0, as small as possible, so the fraction is in lowest terms) and
  x = num/den. -0.0 gives [0 1]. Handles subnormals (5e-324 -> [1 2^1074]) and
  large values (den 1). Throws ex-info for NaN, infinities and non-numbers."
  [x]
  (when-not (and (number? x) (js/isFinite x))
    (throw (ex-info (str "double->rational: not a finite number: " x) {:value x})))
  (.setFloat64 scratch 0 x)
  (let [hi (.getUint32 scratch 0)
        lo (.getUint32 scratch 4)
        neg? (not (zero? (unsigned-bit-shift-right hi 31)))
        bexp (bit-and (unsigned-bit-shift-right hi 20) 0x7ff)
        mhi (bit-and hi 0xfffff)
        mhi* (if (zero? bexp) mhi (bit-or mhi 0x100000)) ; implicit leading 1
        ;; x = m * 2^e with m the 53-bit significand
        e (if (zero? bexp) -1074 (- bexp 1075))]
    (if (and (zero? mhi*) (zero? lo))
      [B0 B1]
      (let [m (b+ (b* (big mhi*) B2P32) (big lo))
            m (if neg? (bneg m) m)]
        (if (>= e 0)
          [(bshl m e) B1]
          (let [tz (if (zero? lo) (+ 32 (ctz32 mhi*)) (ctz32 lo))
                sh (min tz (- e))
                m (if (pos? sh) (js* "(~{} / ~{})" m (bshl B1 sh)) m)]
            [m (bshl B1 (- (- e) sh))]))))))

(defn- round-scaled
  "Correctly rounded (nearest, ties to even) double of (q + f) * 2^-s, where q is a
  BigInt >= 0, s a Number, and f in [0,1) is a fraction known only by inexact?
  (true iff f > 0). When inexact?, q must carry at least 55 significant bits."
  [q inexact? s]
  (if (bzero? q)
    (if inexact?
      (throw (ex-info "round-scaled: not enough precision (internal)" {:s s}))
      0)
    (let [l (bitlen q)
          e (- l 1 s)                 ; value in [2^e, 2^(e+1))
          ulp-exp (max (- e 52) -1074)
          sh (+ ulp-exp s)]           ; low bits of q below the target ulp
      (if (> e 1023)
        js/Infinity
        (let [base (if (pos? sh)
                     (let [base (bshr q sh)
                           r (b- q (bshl base sh))
                           half (bshl B1 (dec sh))
                           up? (or (b< half r)
                                   (and (b= r half) (or inexact? (bodd? base))))]
                       (if up? (b+ base B1) base))
                     (if inexact?
                       (throw (ex-info "round-scaled: not enough precision (internal)"
                                       {:s s}))
                       (bshl q (- sh))))]
          ;; base <= 2^53 and base * 2^ulp-exp is representable (or overflows to
          ;; Infinity when rounding carries past the largest double)
          (* (bnum base) (pow2 ulp-exp)))))))

(defn rational->double
  "The double nearest to num/den (BigInts or integer Numbers, den non-zero),
  CORRECTLY ROUNDED: round to nearest, ties to even, including the subnormal range;
  overflows to +/-Infinity, an exact zero gives 0. Accepts any den, not only powers
  of two."
  [num den]
  (let [num (big num) den (big den)]
    (when (bzero? den)
      (throw (ex-info "rational->double: zero denominator" {:num num})))
    (let [neg? (not= (bneg? num) (bneg? den))
          a (babs num) b (babs den)]
      (if (bzero? a)
        0
        (let [;; a/b > 2^(la-1-lb), so with this s the quotient has >= 56 bits
              s (- 56 (- (bitlen a) (bitlen b)))
              [q r] (if (>= s 0)
                      (let [n (bshl a s)] [(bquot n b) (brem n b)])
                      (let [bb (bshl b (- s))] [(bquot a bb) (brem a bb)]))
              v (round-scaled q (not (bzero? r)) s)]
          (if neg? (- v) v))))))

(defn- sqrt-rational->double
  "Correctly rounded double of sqrt(p/q), p >= 0, q > 0 BigInts."
  [p q]
  (if (bzero? p)
    0
    ;; choose s with sqrt(p * 4^s / q) >= 2^55
    (let [s (js/Math.ceil (/ (- 111 (- (bitlen p) (bitlen q))) 2))
          [x r] (if (>= s 0)
                  (let [n (bshl p (* 2 s))] [(bquot n q) (brem n q)])
                  (let [qq (bshl q (* -2 s))] [(bquot p qq) (brem p qq)]))
          root (isqrt x)
          inexact? (or (not (bzero? r)) (not (b= (b* root root) x)))]
      (round-scaled root inexact? s))))

(defn leaf-t-exact
  "The exact ray parameter `[tn td]` (BigInts, td > 0, t = tn/td >= 0) at
  which the ray (ox, oy) + t (dx, dy) meets the leaf of door tile `tile`
  (raycaster.grid/door-x-code `|` or door-y-code `-`) in cell (cx, cy) at
  open fraction `f` (a double in [0, 1], exact as a rational), or nil. The
  leaf (raycaster.door): the plane x = cx + 1/2 for `|`, y = cy + 1/2 for
  `-`, covering s in [0, 1 - f) along it (s = y - cy, or x - cx). Tie
  convention, the walks' too (raycaster/cast.clj, `leaf-t`): the closed end
  s = 0 hits, the open edge s = 1 - f passes (so a fully open leaf is
  never met); a ray in the leaf's plane (its across component zero) never
  meets it; t = 0, an origin on the leaf, hits. Any finite doubles."
  [ox oy dx dy cx cy tile f]
  (let [x? (== tile grid/door-x-code)
        oa (if x? ox oy) da (if x? dx dy) ob (if x? oy ox) db (if x? dy dx)
        ca (if x? cx cy) cb (if x? cy cx)]
    (when-not (zero? da)
      (let [[an ad] (double->rational oa) [dan dad] (double->rational da)
            two (big 2)
            ;; t = (ca + 1/2 - an/ad) / (dan/dad) = ((2 ca + 1) ad - 2 an) dad / (2 ad dan)
            tn0 (b* (b- (b* (big (inc (* 2 ca))) ad) (b* two an)) dad)
            td0 (b* (b* two ad) dan)
            tn (if (bneg? td0) (bneg tn0) tn0)
            td (babs td0)]
        (when-not (bneg? tn)
          (let [[bn bd] (double->rational ob) [dbn dbd] (double->rational db)
                ;; the along coordinate v = bn/bd + (dbn/dbd)(tn/td) = vn / vd, vd > 0
                vn (b+ (b* (b* bn dbd) td) (b* (b* dbn bd) tn))
                vd (b* (b* bd dbd) td)
                [fnum fden] (double->rational f)]
            ;; cb <= v and v < cb + 1 - f, over the positive denominators
            (when (and (b<= (b* (big cb) vd) vn)
                       (b< (b* vn fden) (b* (b- (b* (big (inc cb)) fden) fnum) vd)))
              [tn td])))))))

(defn- enter-event
  "The event of the ray `o` + t `d` entering cell (cx, cy) on `grid` at
  the crossing t = tn/td with side `side`: a wall's hit `[true tn td cell
  side steps corner? ties]`, a door's leaf hit (at the leaf's t, side :x
  for `|`, :y for `-`), or nil (empty, or the ray passes the leaf)."
  [grid cx cy tn td side steps corner? ties [ox oy] [dx dy]]
  (let [t (grid/tile grid cx cy)]
    (cond
      (or (nil? t) (zero? t)) nil
      (grid/door-code? t)
      (when-let [[ln ld] (leaf-t-exact ox oy dx dy cx cy t (door/open-fraction grid cx cy))]
        [true ln ld [cx cy] (if (== t grid/door-x-code) :x :y) steps corner? ties])
      :else [true tn td [cx cy] side steps corner? ties])))

;; ---------------------------------------------------------------------------
;; Grid

;; ---------------------------------------------------------------------------
;; The caster

;; ---------------------------------------------------------------------------
;; The exact decision the float walks fall back to

(defn- rational-diff
  "The exact value of `l - o` for doubles l and o, as [num den] BigInts
  (den a power of two > 0)."
  [l o]
  (let [[ln ld] (double->rational l)
        [on od] (double->rational o)
        den (bmax ld od)]
    [(b- (b* ln (bquot den ld)) (b* on (bquot den od))) den]))

(defn compare-crossings-big
  "`compare-crossings` in BigInt rationals (any finite doubles): the slow
  path, and the check of the fast one in the tests."
  [ox oy dx dy lx ly]
  ;; t_x vs t_y = X/dx vs Y/dy, compared as X sgn(dx) |dy| vs Y sgn(dy) |dx|
  ;; over the common positive denominators
  (let [[xn xd] (rational-diff lx ox)
        [yn yd] (rational-diff ly oy)
        [dxn dxd] (double->rational dx)
        [dyn dyd] (double->rational dy)
        xs (if (bneg? dxn) (bneg xn) xn)
        ys (if (bneg? dyn) (bneg yn) yn)
        lhs (b* (b* xs dxd) (b* yd (babs dyn)))
        rhs (b* (b* ys dyd) (b* xd (babs dxn)))]
    (cond (b< lhs rhs) -1
          (b< rhs lhs) 1
          :else 0)))

;; Shewchuk (1997), "Adaptive precision floating-point arithmetic and fast
;; robust geometric predicates": two-sum and two-product (Dekker's split, no
;; FMA) are error-free, so X sgn(dx)|dy| - Y sgn(dy)|dx| becomes an exact sum
;; of eight doubles; grow-expansion sums it without error, and the sign of
;; the largest component is the sign of the sum. Valid without overflow or
;; underflow: factors below 2^996 and no product below 2^-900 (else BigInts).

(def ^:private ^js expansion (js/Float64Array. 16))
(def ^:private ^:const splitter 134217729) ; 2^27 + 1

(defn- grow!
  "Adds `x` to the expansion of `n` components in `expansion`, without error
  (zero components dropped); returns the new component count."
  [n x]
  (let [e expansion]
    (loop [i 0, q x, m 0]
      (if (< i n)
        (let [ei (aget e i)
              s (+ q ei)
              bv (- s q)
              h (+ (- q (- s bv)) (- ei bv))]
          (if (zero? h)
            (recur (inc i) s m)
            (do (aset e m h) (recur (inc i) s (inc m)))))
        (do (aset e m q) (inc m))))))

(defn- grow-product!
  "Adds the exact product a * b (two doubles) to the expansion; returns the
  new count, or -1 when the product is out of the exact range."
  [n a b]
  (let [p (* a b)]
    (cond
      (or (zero? a) (zero? b)) n
      (or (< (js/Math.abs p) 1.2e-271) (> (js/Math.abs a) 1e290) (> (js/Math.abs b) 1e290)) -1
      :else
      (let [c (* splitter a) ah (- c (- c a)) al (- a ah)
            d (* splitter b) bh (- d (- d b)) bl (- b bh)
            err (+ (+ (+ (- (* ah bh) p) (* ah bl)) (* al bh)) (* al bl))]
        (grow! (grow! n err) p)))))

(defn compare-crossings
  "Which of two grid lines the ray from (ox, oy) along (dx, dy) reaches
  first, decided exactly for the given doubles: -1 when it reaches the
  vertical line x = `lx` before the horizontal line y = `ly`, 1 when it
  reaches y = `ly` first, 0 when both at once (a lattice corner). A zero
  component (or -0.0) never reaches a line on its axis. Compares the ray
  parameters t_x = (lx - ox)/dx and t_y = (ly - oy)/dy, signs included;
  any common scaling of (dx, dy) gives the same answer. Exact floating-point
  expansions (Shewchuk) where they cannot overflow or underflow, BigInt
  rationals otherwise. Inputs are finite doubles, (dx, dy) non-zero."
  [ox oy dx dy lx ly]
  (cond
    (zero? dy) -1
    (zero? dx) 1
    :else
    (let [;; X = lx - ox and Y = ly - oy as exact two-sums (hi + lo)
          x1 (- lx ox) xb (- x1 lx) x0 (+ (- lx (- x1 xb)) (- (- ox) xb))
          y1 (- ly oy) yb (- y1 ly) y0 (+ (- ly (- y1 yb)) (- (- oy) yb))
          fy (if (neg? dx) (- (js/Math.abs dy)) (js/Math.abs dy))
          fx (if (neg? dy) (js/Math.abs dx) (- (js/Math.abs dx)))
          n (grow-product! 0 x1 fy)
          n (if (neg? n) n (grow-product! n x0 fy))
          n (if (neg? n) n (grow-product! n y1 fx))
          n (if (neg? n) n (grow-product! n y0 fx))]
      (if (neg? n)
        (compare-crossings-big ox oy dx dy lx ly)
        ;; the most significant non-zero component has the sign of the sum
        (loop [i (dec n)]
          (if (< i 0)
            0
            (let [v (aget expansion i)]
              (cond (neg? v) -1 (pos? v) 1 :else (recur (dec i))))))))))

(def ^:private max-tie-cells 8)

(defn- check-input! [what v]
  (when-not (and (number? v) (js/isFinite v))
    (throw (ex-info (str "cast-exact: " what " must be a finite number, got " v)
                    {:arg what :value v}))))

(defn- axis
  "Exact per-axis data for origin o and direction component d (doubles), all
  over one power-of-two denominator den: o = on/den, d = dn/den."
  [o d]
  (let [[on od] (double->rational o)
        [dn dd] (double->rational d)
        den (bmax od dd)]
    {:on (b* on (bquot den od))
     :dn (b* dn (bquot den dd))
     :den den}))

(defn- start-cell
  "Exact cell index (BigInt) occupied at t = 0+ along one axis."
  [{:keys [on dn den]}]
  (if (bneg? dn)
    ;; moving towards -inf: the cell containing o - eps is ceil(o) - 1
    (b- (bneg (bfloor-div (bneg on) den)) B1)
    (bfloor-div on den)))

(defn- first-crossing
  "Numerator of t at the first grid line crossed on this axis, over |dn|
  (t = num/|dn|, num > 0). Meaningless when dn = 0."
  [{:keys [on dn den]} c]
  (if (bneg? dn)
    (b- on (b* c den))                    ; line x = c, o > c
    (b- (b* (b+ c B1) den) on)))          ; line x = c+1, o < c+1

(defn- integer-coord? [{:keys [on den]}]
  (bzero? (brem on den)))

(defn- check-ray!
  "Throws a one-line ex-info unless the origin (ox, oy) and direction
  (dx, dy) are finite, the direction is non-zero and `max-d` is nil or a
  number >= 0."
  [ox oy dx dy max-d]
  (check-input! "ox" ox) (check-input! "oy" oy)
  (check-input! "dx" dx) (check-input! "dy" dy)
  (when (and (zero? dx) (zero? dy))
    (throw (ex-info "cast-exact: direction must be non-zero" {:direction [dx dy]})))
  (when (and (some? max-d)
             (not (and (number? max-d) (>= max-d 0))))
    (throw (ex-info (str "cast-exact: :max-distance must be a number >= 0, got " max-d)
                    {:max-distance max-d}))))

(defn- bsign [v] (cond (bneg? v) -1 (bzero? v) 0 :else 1))

(defn- ray-start
  "The exact start of the ray from (ox, oy) along (dx, dy): `{:ax :ay}` the
  per-axis rationals (`axis`), `:sx` `:sy` the step signs (-1, 0, 1),
  `:cx0` `:cy0` the start cell (BigInts), `:x-int?` `:y-int?` whether each
  origin coordinate lies on a grid line, `:start-corner?` whether the
  origin is a lattice point the ray leaves diagonally, and `:ties0` the two
  side cells that corner skips (else [])."
  [ox oy dx dy]
  (let [ax (axis ox dx) ay (axis oy dy)
        sx (bsign (:dn ax)) sy (bsign (:dn ay))
        cx0 (start-cell ax) cy0 (start-cell ay)
        x-int? (integer-coord? ax) y-int? (integer-coord? ay)
        start-corner? (and x-int? y-int? (not= 0 sx) (not= 0 sy))]
    {:ax ax :ay ay :sx sx :sy sy :cx0 cx0 :cy0 cy0 :x-int? x-int? :y-int? y-int?
     :start-corner? start-corner?
     :ties0 (if start-corner?
              (let [cx (bnum cx0) cy (bnum cy0)]
                [[(- cx sx) cy] [cx (- cy sy)]])
              [])}))

(defn- walk-lines
  "The grid walk from the start cell (inside the map, not a wall) of `ray`
  (`ray-start`), crossing one grid line (or one lattice corner) per step:
  the event `[hit? tn td cell side steps corner? ties]` of the first wall
  entered or of leaving the map, t = tn/td. At an exact corner tie the ray
  moves diagonally, or with `y-first?` crosses the horizontal line first.
  Bounded: more than W + H + 4 steps throws (an internal error)."
  [{:keys [width height] :as grid} {:keys [ax ay sx sy cx0 cy0 start-corner? ties0]} y-first? o d]
  (let [dxn (:den ax) dyn (:den ay)
        avx (babs (:dn ax)) avy (babs (:dn ay))
        in-x? (fn [c] (and (<= 0 c) (< c width)))
        in-y? (fn [c] (and (<= 0 c) (< c height)))
        limit (+ width height 4)
        both? (and (not= 0 sx) (not= 0 sy))
        ;; t_x = nx/|vx|, t_y = ny/|vy|; compared as ax = nx*|vy| vs
        ;; ay = ny*|vx| (common denominator |vx||vy|), so each step
        ;; only adds the per-line increments.
        nx0 (first-crossing ax cx0) ny0 (first-crossing ay cy0)
        inc-ax (b* dxn avy) inc-ay (b* dyn avx)]
    (loop [cx (bnum cx0) cy (bnum cy0)
           nx nx0 ny ny0
           cax (b* nx0 avy) cay (b* ny0 avx)
           steps 0 corner? start-corner? ties ties0]
      (when (> steps limit)
        (throw (ex-info "cast-exact: walk did not terminate (internal)"
                        {:origin o :direction d})))
      (let [which (cond (zero? sy) :x
                        (zero? sx) :y
                        (b< cax cay) :x
                        (b< cay cax) :y
                        y-first? :y
                        :else :corner)
            steps (inc steps)]
        (case which
          :x (let [ncx (+ cx sx)]
               (if (not (in-x? ncx))
                 [false nx avx nil nil steps corner? ties]
                 (if-let [ev (enter-event grid ncx cy nx avx :x steps corner? ties o d)]
                   ev
                   (recur ncx cy (b+ nx dxn) ny
                          (if both? (b+ cax inc-ax) cax) cay
                          steps corner? ties))))
          :y (let [ncy (+ cy sy)]
               (if (not (in-y? ncy))
                 [false ny avy nil nil steps corner? ties]
                 (if-let [ev (enter-event grid cx ncy ny avy :y steps corner? ties o d)]
                   ev
                   (recur cx ncy nx (b+ ny dyn)
                          cax (if both? (b+ cay inc-ay) cay)
                          steps corner? ties))))
          :corner
          (let [ncx (+ cx sx) ncy (+ cy sy)
                ties (if (< (count ties) max-tie-cells)
                       (conj ties [ncx cy] [cx ncy])
                       ties)]
            (if (not (and (in-x? ncx) (in-y? ncy)))
              [false nx avx nil nil steps true ties]
              (if-let [ev (enter-event grid ncx ncy nx avx :corner steps true ties o d)]
                ev
                (recur ncx ncy (b+ nx dxn) (b+ ny dyn)
                       (b+ cax inc-ax) (b+ cay inc-ay)
                       steps true ties)))))))))

(defn- walk
  "The event `[hit? tn td cell side steps corner? ties]` of `ray`
  (`ray-start`) on `grid`: a miss at t = 0 from outside the map, a hit at
  t = 0 inside a wall, a hit on the leaf of the door cell it starts in,
  else `walk-lines`."
  [{:keys [width height] :as grid} {:keys [cx0 cy0 start-corner? ties0] :as ray} y-first? o d]
  (cond
    (not (and (b<= B0 cx0) (b< cx0 (big width)) (b<= B0 cy0) (b< cy0 (big height))))
    [false B0 B1 nil nil 0 start-corner? ties0]

    :else
    ;; a wall at t = 0 has no side; a leaf met from inside its cell (ahead,
    ;; t >= 0) has its own; a ray that misses the leaf walks on from the cell
    (or (enter-event grid (bnum cx0) (bnum cy0) B0 B1 nil 0 start-corner? ties0 o d)
        (walk-lines grid ray y-first? o d))))

(defn- squared-length
  "The ray's length at t = tn/td, squared, as the exact fraction
  [len-p len-q] (BigInts)."
  [{:keys [ax ay]} tn td]
  ;; |d|^2 = (vx/dxn)^2 + (vy/dyn)^2 = n2 / g^2 over g = max(dxn, dyn)
  (let [dxn (:den ax) dyn (:den ay)
        g (bmax dxn dyn)
        vxg (b* (:dn ax) (bquot g dxn)) vyg (b* (:dn ay) (bquot g dyn))
        n2 (b+ (b* vxg vxg) (b* vyg vyg))]
    ;; length^2 = tn^2 n2 / (td g)^2
    [(b* (b* tn tn) n2) (let [q (b* td g)] (b* q q))]))

(defn- beyond?
  "True when the exact squared length len-p / len-q exceeds `max-d`
  squared (nil or ##Inf: never)."
  [max-d len-p len-q]
  (and (some? max-d) (js/isFinite max-d)
       (let [[mn md] (double->rational max-d)]
         ;; length > D  <=>  len-p * md^2 > mn^2 * len-q
         (b< (b* (b* mn mn) len-q) (b* len-p (b* md md))))))

(defn- max-distance-result
  "The result fields of a ray from (ox, oy) along (dx, dy) cut at length
  `max-d`: a miss, t and the point approximate (see `cast-exact`)."
  [ox oy dx dy max-d]
  (let [tmax (/ max-d (js/Math.hypot dx dy))
        [mn md] (double->rational tmax)]
    {:hit? false :reason :max-distance
     :t-num mn :t-den md
     :length max-d
     :point [(+ ox (* tmax dx)) (+ oy (* tmax dy))]
     :cell nil :tile nil :side nil}))

(defn- crossing-result
  "The result fields of the walk's event: its t, the correctly rounded
  length (from the exact len-p / len-q) and point, and for a hit its cell,
  tile and side."
  [grid {:keys [ax ay]} [hit? tn td cell side] len-p len-q]
  (let [;; p(t) = on/den + (tn/td)(vn/den) = (on td + tn vn) / (den td)
        coord (fn [{:keys [on dn den]}]
                (rational->double (b+ (b* on td) (b* tn dn)) (b* den td)))]
    {:hit? hit?
     :reason (if hit? :hit :left-map)
     :t-num tn :t-den td
     :length (sqrt-rational->double len-p len-q)
     :point [(coord ax) (coord ay)]
     :cell cell
     :tile (when hit? (grid/tile grid (nth cell 0) (nth cell 1)))
     :side (when hit? side)
     ;; a wall entered from a door cell: the face is the door's jamb
     :jamb? (boolean
             (when (and hit? side (not= side :door))
               (let [[cx cy] cell sx (bsign (:dn ax)) sy (bsign (:dn ay))
                     px (if (= side :y) cx (- cx sx)) py (if (= side :x) cy (- cy sy))
                     t (grid/tile grid px py)]
                 (and (not (grid/door-code? (grid/tile grid cx cy))) (some? t) (grid/door-code? t)))))}))

(defn cast-exact
  "Cast one ray exactly through grid {:width W :height H :tiles t} (see ns doc).

  Ray: origin o = [ox oy], direction d = [dx dy] (finite doubles, d non-zero, any
  length, not normalised); p(t) = o + t*d, t >= 0. The cell occupied at t+ is the
  cell containing p(t + eps) for arbitrarily small eps > 0: a point on a cell edge
  belongs to the cell the ray moves into, and with dx = 0 (or -0.0) the column is
  floor(ox) (likewise rows). The HIT is the smallest t >= 0 at which the occupied
  cell is a wall; t = 0 when the ray starts inside a wall or on its edge facing
  into it. If the occupied cell leaves [0,W) x [0,H) first, it is a MISS (an origin
  outside the grid is a miss at t = 0). When the next x- and y-crossings coincide
  exactly (the ray passes through a lattice corner) the ray moves diagonally into
  (cx+sx, cy+sy) without entering either side cell.

  opts: {:max-distance D :corner C}. C is :diagonal (the default, as above)
  or :y-first, the convention of raycaster.cast's DDA: at an exact corner
  tie the ray crosses the horizontal line first, entering (cx, cy+sy), then
  the vertical one (so :corner-tie? and :tie-cells stay empty for such
  passes, and :side is never :corner). D is a double >= 0 in Euclidean length units (##Inf = no
  limit). A hit or map exit whose length t*|d| exceeds D is replaced by a miss at
  length D; a hit at exactly D is a hit.

  Returns a map:
    :hit?        true/false
    :reason      :hit, :left-map or :max-distance
    :t-num :t-den  BigInts, t = t-num/t-den exactly (t-den > 0, not reduced): the
                 hit parameter, or for :left-map the parameter where the ray leaves
                 the map. For :max-distance, t = D/|d| is irrational in general and
                 these are the exact rational of the double D/hypot(dx,dy)
                 (APPROXIMATE, the only inexact case).
    :length      double, t*|d| in length units, correctly rounded from the exact
                 value (exact integer square root; so 2.5 comes out as 2.5). For
                 :max-distance it is D itself.
    :point       [px py] doubles, p(t) with each coordinate correctly rounded from
                 the exact rational (approximate for :max-distance, computed in
                 floats as o + (D/hypot(dx,dy))*d).
    :cell        [cx cy] hit cell (Numbers), nil for a miss
    :tile        tile code of the hit cell, nil for a miss
    :side        :x if the hit came from crossing a vertical line x = k, :y for a
                 horizontal line y = k, :corner for a diagonal entry through a
                 lattice corner, nil for a t = 0 hit in a wall and for every miss;
                 a hit on a door's leaf: :x for `|` (the plane x = i + 1/2), :y
                 for `-`, also at t = 0
    :jamb?       true for a wall hit entered from a door cell (a jamb's face)
    :steps       grid lines crossed up to and including the hit / exit crossing
                 (a corner pass counts once; 0 for a t = 0 result)
    :corner-tie? true iff the ray passed exactly through a lattice corner at or
                 before the hit / exit (also when the origin itself is a lattice
                 point and dx, dy are both non-zero)
    :tie-cells   [[x y] ...] the side cells skipped at those corners, in order,
                 at most 8 (they may lie outside the grid)
    :grazing?    true iff the ray runs exactly along a grid line (dx = 0 with ox
                 integer, or dy = 0 with oy integer)
    :start-on-edge?  true iff ox or oy is an integer

  Throws ex-info (one-line message) for a zero direction, NaN/infinite inputs or a
  negative/NaN :max-distance."
  ([grid o d] (cast-exact grid o d nil))
  ([grid o d opts]
   (let [ox (nth o 0) oy (nth o 1) dx (nth d 0) dy (nth d 1)
         max-d (get opts :max-distance)]
     (check-ray! ox oy dx dy max-d)
     (let [{:keys [sx sy x-int? y-int?] :as ray} (ray-start ox oy dx dy)
           [_ tn td _ _ steps corner? ties :as event]
           (walk grid ray (= :y-first (get opts :corner)) [ox oy] [dx dy])
           [len-p len-q] (squared-length ray tn td)]
       (merge {:steps steps
               :corner-tie? (boolean corner?)
               :tie-cells ties
               :grazing? (or (and (zero? sx) x-int?) (and (zero? sy) y-int?))
               :start-on-edge? (or x-int? y-int?)}
              (if (beyond? max-d len-p len-q)
                (max-distance-result ox oy dx dy max-d)
                (crossing-result grid ray event len-p len-q)))))))
