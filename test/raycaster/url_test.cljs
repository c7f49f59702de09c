(ns raycaster.url-test
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.state :as state]
            [raycaster.state.editor :as editor]
            [raycaster.state.explain :as explain-state]
            [raycaster.url :as url]))

(def s0 (state/initial-state))

(defn- restored [fragment] (url/restore s0 fragment))

(defn- view
  "The settings the fragment carries, for comparing states."
  [s]
  (into {} (map (fn [f] [(:name f) ((:get f) s)]) url/fields)))

(deftest the-defaults-spell-every-field
  (is (= (str "map=courtyard&pos=3.5,2.5&angle=0&fov=66&rays=256&sensitivity=0.2&method=dda&step=0.05"
              "&projection=fan&fog=1&fogcolour=282a34&textures=1&floor=textured&overlay=0"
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
          (restored "#map=nowhere&fov=wide&rays=2.5&method=teleport&fog=maybe&flavour=3&pos=1,2,3")]
      (is (= (view s0) (view s)))
      (is (= 7 (count problems)) (pr-str problems))
      (each [needle ["map=nowhere: no built-in map called \"nowhere\""
                      "fov=wide: expected a number"
                      "rays=2.5: expected a whole number"
                      "method=teleport: expected one of subcell, "
                      "fog=maybe: expected 1 or 0"
                      "unknown setting \"flavour\""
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
    (each [p ["0.5,0.5" "-3,2" "99,2" "NaN,1" "1.1,1.5"]]
      (let [{s :state :keys [problems]} (restored (str "map=maze&pos=" p))]
        (is (= [1.5 1.5] (get-in s [:player :pos])) p)
        (is (= 1 (count problems)) (pr-str p problems)))))
  (testing "a door's cell is a place to stand, clear of its closed leaf (halls: a `|` door in cell (7, 2), leaf x = 7.5)"
    (let [{s :state :keys [problems]} (restored "map=halls&pos=7.25,2.5")]
      (is (= [7.25 2.5] (get-in s [:player :pos])))
      (is (empty? problems)))
    (each [p ["7.5,2.5" "7.4,2.5" "10.5,2.5"]] ; across the leaf; a pillar's cell
      (let [{s :state :keys [problems]} (restored (str "map=halls&pos=" p))]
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
    (let [fields (conj url/fields {:name "flavour" :kind :number :get :flavour :set #(assoc %1 :flavour %2)})
          s (assoc s0 :flavour 2.5)
          f (url/fragment s fields)]
      (is (str/ends-with? f "&flavour=2.5"))
      (is (= 2.5 (:flavour (:state (url/restore s0 f fields))))))))

(deftest messages-quote-at-most-40-characters
  (each [[what fragment] [["5,000 nines" (str "fov=" (apply str (repeat 5000 "9")))]
                           ["a 100,000-character map name" (str "map=" (apply str (repeat 100000 "x")))]
                           ["a long part without =" (apply str (repeat 5000 "y"))]
                           ["a long unknown name" (str (apply str (repeat 5000 "z")) "=1")]
                           ["a long broken escape" (str "fov=%E0" (apply str (repeat 5000 "w")))]
                           ["1,000 unknown settings" (str/join "&" (for [i (range 1000)] (str "u" i "=1")))]]]
    (let [m (url/message (:problems (restored fragment)))]
      (is (string? m) what)
      (is (< (count m) 400) (str what ": " (count m) " characters"))
      (is (not (str/includes? m "\n")) what)
      (is (not (re-find #"[xyzw9]{41}" m)) (str what ": a value is quoted past 40 characters")))))

(deftest the-map-itself-travels-in-the-fragment
  (let [text "#####\n#@..#\n#####"
        s (state/load-map s0 "my upload.txt" text)
        f (url/fragment s url/fields {:map-data "ENCODED"})]
    (testing "mapz follows map"
      (is (str/starts-with? f "map=my%20upload.txt&mapz=ENCODED&pos=")))
    (testing "restored with the decoded text: the same map, name and pose"
      (let [{s' :state :keys [problems]} (url/restore s0 f url/fields {:map-text text})]
        (is (= [] problems))
        (is (= "my upload.txt" (:map-name s')))
        (is (= (editor/map-text s) (editor/map-text s')))
        (is (= (get-in s [:player :pos]) (get-in s' [:player :pos])))))
    (testing "the mapz text is read back"
      (is (= "ENCODED" (url/map-data f)))
      (is (nil? (url/map-data (url/fragment s0)))))
    (testing "without the decoded text: that one problem, the map and its pose keep their defaults"
      (let [{s' :state :keys [problems]} (url/restore s0 f url/fields {:map-problem "not DEFLATE-compressed data"})]
        (is (= "courtyard" (:map-name s')))
        (is (= (:player s0) (:player s')) "the pose of the map that did not come is not applied")
        (is (= ["mapz=ENCODED: not DEFLATE-compressed data"] problems))
        (is (= "Link: mapz=ENCODED: not DEFLATE-compressed data (defaults used for those)" (url/message problems)))))
    (testing "a long mapz is quoted to 40 characters"
      (let [m (url/message (:problems (url/restore s0 (str "map=x&mapz=" (.repeat "Q" 100000)) url/fields
                                                   {:map-problem "100000 characters, too long"})))]
        (is (= (str "Link: mapz=" (.repeat "Q" 40) "...: 100000 characters, too long (defaults used for those)") m))))
    (testing "a map error names its source once, with its line and column"
      (each [[what fragment map-text expected]
              [["4,097 rows, no map name" "mapz=E" (str/join "\n" (repeat 4097 "#"))
                "map=shared map: line 4097, column 1: the map has more than 4096 rows"]
               ["a ragged row of a named map" "map=my%20upload.txt&mapz=E" "#####\n#@.#\n#####"
                "map=my upload.txt: line 2, column 5: ragged row: 4 columns, expected 5 like line 1"]
               ["a byte that is not a tile" "map=m&mapz=E" "####\n#@\u00e9#\n####"
                "map=m: line 2, column 3: character U+00E9 is not a tile (use printable ASCII)"]]]
        (let [{:keys [problems]} (url/restore s0 fragment url/fields {:map-text map-text})]
          (is (= [expected] problems) what)
          (is (= (str "Link: " expected " (defaults used for those)") (url/message problems)) what))))
    (testing "mapz without map: a shared map"
      (is (= "shared map" (:map-name (:state (url/restore s0 "mapz=E" url/fields {:map-text text}))))))))

(deftest an-edited-built-in-map-restores-as-edited
  (let [s (-> (state/load-map s0 "maze" (raycaster.maps/text "maze"))
              (assoc :player {:pos [1.5 1.5] :angle 0})
              (editor/toggle-cell 5 5))
        edited (editor/map-text s)
        {s' :state :keys [problems]} (url/restore s0 (url/fragment s url/fields {:map-data "E"}) url/fields
                                                  {:map-text edited})]
    (is (:edited? s) "the toggle edited the map")
    (is (= [] problems))
    (is (= edited (editor/map-text s')))
    (is (:edited? s'))
    (is (= (raycaster.maps/text "maze") (:map-text s')) "Reset map goes back to the built-in maze")))

(deftest a-map-too-big-for-a-link-leaves-it-out
  (let [s (-> (state/load-map s0 "big.txt" "#####\n#@..#\n#####") (state/set-fov 90))
        f (url/fragment s url/fields {:map-data :too-big})
        {s' :state :keys [problems]} (restored f)]
    (is (not (str/includes? f "map=")))
    (is (not (str/includes? f "pos=")))
    (is (= [] problems) "the link still loads")
    (is (= 90 (:fov s')) "the other settings travel")
    (is (= "courtyard" (:map-name s')))))

(deftest the-explained-ray-travels-exactly
  (let [s (-> (state/load-map s0 "maze" (raycaster.maps/text "maze"))
              (assoc :player {:pos [1.5 1.5] :angle 0})
              (explain-state/toggle-explain)
              (explain-state/explain-ray [1 1.25] [(/ -1 js/Infinity) 5e-324] 3)
              (explain-state/set-zoom 2.5))
        f (url/fragment s)
        {s' :state :keys [problems]} (restored f)
        [dx dy] (get-in s' [:explain :ray :dir])]
    (is (str/includes? f "explain=1&ray=1,1.25,-0,5e-324&at=3&zoom=2.5"))
    (is (= [] problems))
    (is (:explain? s'))
    (is (= [1 1.25] (get-in s' [:explain :ray :origin])))
    (is (and (zero? dx) (neg? (/ 1 dx))) "negative zero kept")
    (is (= 5e-324 dy))
    (is (= 3 (get-in s' [:explain :step])))
    (is (= 2.5 (:zoom s'))))
  (testing "a pinned column"
    (let [s (-> s0 explain-state/toggle-explain (explain-state/explain-column 0.25 true))
          s' (:state (restored (url/fragment s)))]
      (is (= {:column 0.25} (get-in s' [:explain :ray])))
      (is (get-in s' [:explain :pinned?]))))
  (testing "outside the explain mode nothing of it is written"
    (is (not (re-find #"explain|ray=|column|at=|zoom" (url/fragment s0))))))

(deftest a-known-map-that-is-not-built-in-resolves
  (let [resolve {"edge-origin #8" "###\n#.#\n###"}
        {s :state :keys [problems]} (url/restore s0 "map=edge-origin%20%238" url/fields {:resolve-map resolve})]
    (is (= [] problems))
    (is (= "edge-origin #8" (:map-name s)))
    (is (= "###\n#.#\n###" (editor/map-text s)))))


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
