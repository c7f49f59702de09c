(ns raycaster.cast.leaf-test
  "Door leaves in every walk (raycaster/cast.clj's leaf test), against the
  exact reference (raycaster.exact/leaf-t-exact): named rays at closed,
  half-open and open doors, the tie at the open edge, rays along the
  leaf's plane, through the jamb corners and from inside a door cell, a
  property test over random rays on the door map for every method of the
  registry (a new method gets it by registering), and what a leaf hit
  writes (tile, side, point, door-u, the jamb flag)."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [clojure.test.check :as tc]
            [clojure.test.check.generators :as gen]
            [clojure.test.check.properties :as prop]
            [raycaster.cast :as cast]
            [raycaster.cast.registry :as registry]
            [raycaster.door :as door]
            [raycaster.exact :as exact]
            [raycaster.families :as fam]
            [raycaster.grid :as grid]
            [raycaster.stability :as st]))

(def ^:private base (grid/parse fam/door-map "doors"))

(defn- at
  "The door map with every door at open fraction `f`."
  [f]
  (door/with-open-fractions base (constantly f)))

(def ^:private bar (.charCodeAt "|" 0))
(def ^:private dash (.charCodeAt "-" 0))
(def ^:private hash-code (.charCodeAt "#" 0))

(defn- exact-of
  "The exact reference's cast, by method `id`'s corner convention."
  [id g o d]
  (exact/cast-exact g o d (fam/exact-options id)))

(defn- opts-of [id] {:method id :step 0.01})

(deftest a-closed-door-stops-every-method
  ;; the `|` door in cell (6, 2): its leaf on x = 6.5, from the west room
  (each [{:keys [id]} registry/methods
          :let [r (cast/cast-ray (at 0) [4.5 2.5] [1 0] (opts-of id))]]
    (testing (name id)
      (is (:hit? r))
      (is (= bar (:tile r)))
      (is (= [6 2] (:cell r)))
      (is (= :x (:side r)))
      (is (< (js/Math.abs (- (:length r) 2)) 0.011) "the leaf's distance")
      (when (not= id :march) (is (= [6.5 2.5] (:point r)) "on the leaf's plane"))))
  (testing "the `-` door in cell (3, 4), its leaf on y = 4.5, from the north"
    (each [{:keys [id]} registry/methods
            :let [r (cast/cast-ray (at 0) [3.25 2] [0 1] (opts-of id))]]
      (is (= [dash [3 4] :y] [(:tile r) (:cell r) (:side r)]) (name id))
      (is (< (js/Math.abs (- (:length r) 2.5)) 0.011) (name id)))))

(deftest open-and-half-open-doors
  (each [{:keys [id]} registry/methods]
    (testing (name id)
      (testing "fully open: the ray passes into the east room and hits its wall"
        (let [r (cast/cast-ray (at 1) [4.5 2.5] [1 0] (opts-of id))]
          (is (= [[12 2] hash-code] [(:cell r) (:tile r)]))))
      (testing "half open: the leaf covers s in [0, 0.5) (the north half)"
        (is (= [6 2] (:cell (cast/cast-ray (at 0.5) [4.5 2.25] [1 0] (opts-of id)))))
        (is (= [12 2] (:cell (cast/cast-ray (at 0.5) [4.5 2.75] [1 0] (opts-of id)))))))))

(deftest the-open-edge-passes-the-closed-end-hits
  ;; the tie convention (raycaster/cast.clj, raycaster.exact/leaf-t-exact):
  ;; a ray exactly through the open edge s = 1 - f passes, one through the
  ;; closed end s = 0 hits; the exact methods follow it to the bit
  (each [f [0.25 0.5 0.75 0.3]
          :let [g (at f) edge (+ 2 (door/leaf-end f))]
          [o d] [[[4.5 edge] [1 0]] [[8.5 edge] [-1 0]]
                 ;; oblique, exact: through (6.5, edge) from two cells before
                 [[4.5 (- edge 0.5)] [1 0.25]] [[8.5 (+ edge 0.5)] [-1 -0.25]]]]
    (testing (str "f " f " " (pr-str o d))
      (is (not= [6 2] (:cell (exact-of :dda g o d))) "the reference: the ray passes the open edge")
      (each [{:keys [id expect]} registry/methods
              :when (= :exact (:cells expect))]
        (is (= (:cell (exact-of id g o d)) (:cell (cast/cast-ray g o d (opts-of id)))) (name id)))))
  ;; the closed end (6.5, 2) lies on the north jamb's face: reached along
  ;; the row y = 2 or from inside the door cell
  (each [{:keys [id expect]} registry/methods
          :when (= :exact (:cells expect))
          [o d] [[[4.5 2] [1 0]] [[6.25 2.5] [1 -2]] [[6.75 2.5] [-1 -2]]]]
    (testing (str (name id) " the closed end " (pr-str o d))
      (let [r (cast/cast-ray (at 0.5) o d (opts-of id))]
        (is (= [6 2] (:cell r)) "s = 0 is the leaf's")
        (is (= (:cell (exact-of id (at 0.5) o d)) (:cell r)))))))

(deftest rays-along-the-leafs-plane
  ;; a ray in the plane never meets the leaf (it has no thickness): it runs
  ;; to the jamb wall at the cell's end, and that hit carries the jamb flag
  (each [{:keys [id]} registry/methods
          dy [1 -1]
          dx [0 (/ -1 js/Infinity)]
          :let [r (cast/cast-ray (at 0) [6.5 2.5] [dx dy] (opts-of id))]]
    (testing (str (name id) " " dy)
      (is (= [6 (if (pos? dy) 3 1)] (:cell r)))
      (is (= hash-code (:tile r)))
      (is (:jamb? r) "a jamb's face")
      (when (not= id :march) (is (= 0.5 (:length r)))))))

(deftest rays-from-inside-a-door-cell
  (each [{:keys [id]} registry/methods]
    (testing (name id)
      (testing "the leaf ahead is met, the one behind is not"
        (let [ahead (cast/cast-ray (at 0) [6.25 2.5] [1 0] (opts-of id))
              behind (cast/cast-ray (at 0) [6.75 2.5] [1 0] (opts-of id))]
          (is (= [6 2] (:cell ahead)))
          (is (= [12 2] (:cell behind)))))
      (when (not= id :march)
        (testing "an origin on the leaf hits it at length 0, with its side"
          (let [r (cast/cast-ray (at 0) [6.5 2.25] [1 0.5] (opts-of id))]
            (is (= [[6 2] 0 :x] [(:cell r) (:length r) (:side r)]))))))))

(deftest a-leaf-hit-carries-its-texture-u
  ;; door-u = s + f (raycaster.door/leaf-u): the texture moves with the leaf
  (each [{:keys [id]} registry/methods
          :when (not= id :march)
          f [0 0.25 0.5]]
    (let [r (cast/cast-ray (at f) [4.5 2.125] [1 0] (opts-of id))]
      (is (= (door/leaf-u 0.125 f) (:door-u r)) (str (name id) " " f))))
  (is (nil? (:door-u (cast/cast-ray (at 0) [4.5 1.5] [1 0]))) "a wall hit has none"))

(deftest a-leaf-beyond-the-maximum-distance-is-a-miss
  (each [{:keys [id]} registry/methods
          :let [r (cast/cast-ray (at 0) [4.5 2.5] [1 0] (assoc (opts-of id) :max-distance 1.5))]]
    (is (not (:hit? r)) (name id))
    (is (= 1.5 (:length r)) (name id))))

(deftest jamb-corners
  ;; rays exactly through the door cell's corners (where its jambs end) and
  ;; the leaf's closed end on the jamb's face: the exact methods match the
  ;; reference, ties included
  (each [f [0 0.5 1]
          :let [g (at f)]
          p [[6 2] [7 2] [6 3] [7 3] [6.5 2] [6.5 3]]
          d [[1 0.5] [1 -0.5] [-1 0.5] [-1 -0.5] [1 0.25] [-1 -0.125]]
          :let [o [(- (first p) (first d)) (- (second p) (second d))]]
          {:keys [id expect]} registry/methods
          :when (= :exact (:cells expect))
          :let [e (exact-of id g o d)]]
    (is (= [(:hit? e) (:cell e) (:tile e)]
           (let [r (cast/cast-ray g o d (opts-of id))] [(:hit? r) (:cell r) (:tile r)]))
        (str (name id) " f " f " " (pr-str o d)))))

(def ^:private gen-ray
  "A random ray on the door map: an origin anywhere inside it (a door cell
  a third of the time), a direction (axis-aligned a fifth of the time),
  an open fraction of the door families'."
  (gen/let [door? (gen/frequency [[1 (gen/return true)] [2 (gen/return false)]])
            k (gen/choose 0 3)
            fx (gen/double* {:min 0.001 :max 0.999 :NaN? false})
            fy (gen/double* {:min 0.001 :max 0.999 :NaN? false})
            ax? (gen/frequency [[1 (gen/return true)] [4 (gen/return false)]])
            a (gen/double* {:min 0 :max 6.283 :NaN? false})
            f (gen/elements fam/door-fractions)]
    (let [cells (grid/door-cells base) idx (aget cells k) w (:width base)
          [cx cy] (if door? [(mod idx w) (quot idx w)] (nth [[2 2] [9 6] [4 6] [10 1]] k))]
      {:grid (at f) :origin [(+ cx fx) (+ cy fy)]
       :dir (if ax? (nth [[1 0] [0 1] [-1 0] [0 -1]] k) [(js/Math.cos a) (js/Math.sin a)])})))

(deftest every-method-within-its-declaration-on-doors
  ;; each registry entry's :expect against the exact reference: :exact
  ;; methods get every cell (leaves included) and their lengths to
  ;; :rel-length; the others' right-cell lengths within their bounds
  (each [[label opts] st/methods]
    (let [res (tc/quick-check
               300
               (prop/for-all [c gen-ray]
                 (let [{:keys [exact got wrong? error]} (fam/outcome c opts)
                       exact? (= :exact (get-in (registry/method (:method opts)) [:expect :cells]))]
                   (and (or (not exact?) (not wrong?))
                        (or wrong? (nil? error) (st/length-within? opts c exact got)))))
               :seed 20261224)]
      (is (:pass? res) (str label " " (pr-str (:smallest (:shrunk res))))))))
