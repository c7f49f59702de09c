(ns raycaster.url-test
  (:require [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.state :as state]
            [raycaster.url :as url]))

(def s0 (state/initial-state))

(defn- restored [fragment] (url/restore s0 fragment))

(defn- view
  "The settings the fragment carries, for comparing states."
  [s]
  (into {} (map (fn [f] [(:name f) ((:get f) s)]) url/fields)))

(deftest the-defaults-spell-every-field
  (is (= (str "map=courtyard&pos=3.5,2.5&angle=0&fov=66&rays=256&method=dda&step=0.05"
              "&projection=fan&fog=1&overlay=0&sensitivity=0.2&textures=1&floor=textured"
              "&scale=auto&threads=auto")
         (url/fragment s0))))

(deftest round-trip
  (let [s (-> (state/load-map s0 "maze" (raycaster.maps/text "maze"))
              (assoc :player {:pos [1.5 1.5] :angle 30})
              (state/set-fov 90) (state/set-rays 100) (state/set-method :march)
              (state/set-step 0.1) (state/set-projection :plane)
              (assoc :fog? false :overlay? true) (state/set-sensitivity 0.5)
              (state/set-textures false) (state/set-floor :flat))
        {s' :state :keys [problems]} (restored (str "#" (url/fragment s)))]
    (is (= [] problems))
    (is (= (view s) (view s')))
    (is (= "maze" (:map-name s')))
    (is (= 22 (:width (:grid s'))) "the maze's grid is loaded, not just its name")))

(deftest the-issue's-example-link
  (let [{s :state :keys [problems]} (restored "#map=maze&pos=1.5,1.5&angle=30&fov=90&method=march&step=0.1")]
    (is (= [] problems))
    (is (= [1.5 1.5] (get-in s [:player :pos])))
    (is (= 30 (get-in s [:player :angle])))
    (is (= 90 (:fov s)))
    (is (= :march (:method s)))
    (is (= 0.1 (:step s)))
    (is (= (:rays s0) (:rays s)) "fields not given keep the defaults")))

(deftest empty-and-partial-fragments
  (is (= s0 (:state (restored ""))))
  (is (= s0 (:state (restored "#"))))
  (is (= s0 (:state (restored nil))))
  (is (= [] (:problems (restored "#&&"))) "empty parts are skipped")
  (is (= 120 (:fov (:state (restored "fov=120")))) "the # is optional"))

(deftest bad-fragments-fall-back-with-a-message
  (testing "each bad field keeps its default and is named"
    (let [{s :state :keys [problems]}
          (restored "#map=nowhere&fov=wide&rays=2.5&method=teleport&fog=maybe&zoom=3&pos=1,2,3")]
      (is (= (view s0) (view s)))
      (is (= 7 (count problems)) (pr-str problems))
      (doseq [needle ["map=nowhere: no built-in map called \"nowhere\""
                      "fov=wide: expected a number"
                      "rays=2.5: expected a whole number"
                      "method=teleport: expected one of subcell, "
                      "fog=maybe: expected 1 or 0"
                      "unknown setting \"zoom\""
                      "pos=1,2,3: expected two numbers X,Y"]]
        (is (some #(str/includes? % needle) problems) needle))
      (is (str/starts-with? (url/message problems) "Link: "))
      (is (not (str/includes? (url/message problems) "\n")) "one line")))
  (testing "out of range values are clamped and said"
    (let [{s :state :keys [problems]} (restored "fov=500&rays=99999&step=0")]
      (is (= 170 (:fov s)))
      (is (= 4096 (:rays s)))
      (is (= 0.001 (:step s)))
      (is (= ["fov=500: out of range, using 170" "rays=99999: out of range, using 4096"
              "step=0: out of range, using 0.001"]
             problems))))
  (testing "a position in a wall, off the map or against a wall keeps the map's start"
    (doseq [p ["0.5,0.5" "-3,2" "99,2" "NaN,1" "1.1,1.5"]]
      (let [{s :state :keys [problems]} (restored (str "map=maze&pos=" p))]
        (is (= [1.5 1.5] (get-in s [:player :pos])) p)
        (is (= 1 (count problems)) (pr-str p problems)))))
  (testing "broken escapes and parts without = are problems, not exceptions"
    (let [{:keys [problems]} (restored "fov=%E0%A4%A&justtext")]
      (is (= 2 (count problems)) (pr-str problems))))
  (testing "a field given twice: the last wins, and it is said"
    (let [{s :state :keys [problems]} (restored "fov=80&fov=90")]
      (is (= 90 (:fov s)))
      (is (= 1 (count problems))))))

(deftest no-message-without-problems
  (is (nil? (url/message []))))

(deftest values-are-escaped
  (let [f (url/fragment (assoc s0 :map-name "my map&more.txt"))]
    (is (str/includes? f "map=my%20map%26more.txt"))
    (is (= ["map" "my map&more.txt"] (first (:pairs (url/parse-fragment f)))))))

(deftest a-field-is-one-line-of-data
  (testing "a caller's extra field rides along with the same codec"
    (let [fields (conj url/fields {:name "zoom" :kind :number :get :zoom :set #(assoc %1 :zoom %2)})
          s (assoc s0 :zoom 2.5)
          f (url/fragment s fields)]
      (is (str/ends-with? f "&zoom=2.5"))
      (is (= 2.5 (:zoom (:state (url/restore s0 f fields))))))))

(deftest scale-and-threads
  (let [{s :state :keys [problems]} (restored "#scale=50&threads=1")]
    (is (= [] problems))
    (is (= 50 (:scale s)))
    (is (= 1 (:threads s))))
  (is (= :auto (:scale (:state (restored "#scale=50&scale=auto")))) "the last one counts")
  (testing "out of range: clamped and named"
    (let [{s :state :keys [problems]} (restored "#scale=10&threads=99")]
      (is (= 25 (:scale s)))
      (is (= 8 (:threads s)))
      (is (= ["scale=10: out of range, using 25" "threads=99: out of range, using 8"] problems))))
  (testing "not auto nor a whole number: the default stays"
    (let [{s :state :keys [problems]} (restored "#scale=half&threads=-2")]
      (is (= :auto (:scale s)))
      (is (= :auto (:threads s)))
      (is (= ["scale=half: expected auto or a whole number" "threads=-2: expected auto or a whole number"]
             problems)))))
