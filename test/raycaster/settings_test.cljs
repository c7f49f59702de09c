(ns raycaster.settings-test
  "The settings schema against everything made from it: every setting
  round-trips through the link and the command line, its control clamps
  as its state setter does, its default is the same wherever it is read,
  and a setting that changes the picture changes the frame plan."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [raycaster.cli.options :as options]
            [raycaster.render.plan :as plan]
            [raycaster.settings :as settings]
            [raycaster.state :as state]
            [raycaster.ui :as ui]
            [raycaster.url :as url]))

(def s0 (state/initial-state))

(defn- other-value
  "A value of setting entry `e` other than its default (inside its limits)."
  [{:keys [kind default limits choices]}]
  (case kind
    :number (let [[lo hi] limits] (if (= default hi) lo (/ (+ default hi) 2)))
    :int (let [[lo _] limits] (+ lo 3))
    :choice (first (remove #{default} choices))
    :bool (not default)
    :auto-int (let [[lo hi] limits] (if (= default :auto) (quot (+ lo hi) 2) :auto))
    :colour [200 10 90]))

(defn- values
  "The values of `e` a test puts through each form: its default, another
  one, its limits (for numbers), every choice."
  [{:keys [kind default limits choices] :as e}]
  (distinct (concat [default (other-value e)]
                    (when (#{:number :int} kind) limits)
                    (when (= :auto-int kind) (cons :auto limits))
                    choices)))

(def setters
  "The state's named setters, by setting key: the schema's `put` under the
  names the rest of the program calls."
  {:fov state/set-fov :rays state/set-rays :sensitivity state/set-sensitivity
   :method state/set-method :step state/set-step :projection state/set-projection
   :fog? state/set-fog :fog-colour state/set-fog-colour :textures? state/set-textures
   :floor state/set-floor :overlay? state/set-overlay :scale state/set-scale
   :threads state/set-threads})

(deftest every-setting-has-a-setter-and-a-link-field
  (is (= (set (map :key settings/settings)) (set (keys setters))))
  (is (every? :url settings/settings) "every setting travels in the link")
  (is (= (count (set (map (comp :name :url) settings/settings))) (count settings/settings))
      "no two settings share a link name"))

(deftest defaults-are-the-same-everywhere
  (each [{k :key :keys [default cli] :as e} settings/settings]
    (testing (name k)
      (is (= default (get s0 k)) "the state starts at it")
      (is (= default (get (:state (url/restore (settings/put s0 k (other-value e)) (url/fragment s0))) k))
          "the starting state's link spells it")
      (when-let [c (first (filter #(= k (:setting %)) ui/controls))]
        (is (= ((:value c) s0) (if (= :range (:kind c)) default (settings/control-text e default)))
            "the control shows it"))
      (each [command (:commands cli)]
        (let [got (get (options/settings-of command {}) k)]
          (if (contains? cli :default)
            (do (is (= (:default cli) got) (str command ": the command line's own default"))
                (is (seq (:why cli)) (str command ": a command line default of its own says why")))
            (is (= default got) (str command ": the command line's default"))))))))

(deftest every-setting-round-trips-through-the-link
  (each [{k :key :as e} settings/settings
          v (values e)]
    (let [s (state/set-max-rays (settings/put s0 k v) 4096)
          {s' :state :keys [problems]} (url/restore s0 (url/fragment s))]
      (is (= [] problems) (str (name k) " " (pr-str v)))
      (is (= (get s k) (get s' k)) (str (name k) " " (pr-str v))))))

(defn- cli-text
  "Value `v` of entry `e` as the command line spells it."
  [{:keys [kind]} v]
  (case kind
    :bool (if v "on" "off")
    :choice (name v)
    :colour (settings/colour-hex v)
    (str v)))

(deftest every-setting-round-trips-through-the-command-line
  (each [{k :key :keys [cli] :as e} settings/settings
          :when cli
          command (:commands cli)
          v (values e)
          :when (not= :auto v)]
    (let [args ["--map" "courtyard" (first (.split (:flag cli) " ")) (cli-text e v)]]
      (is (= v (get (options/settings-of command (options/parse-args command args)) k))
          (str command " " (pr-str args)))))
  (testing "a value the command line does not take is a one-line error naming the option"
    (each [[command flag bad] [["render" "--fog-colour" "red"] ["render" "--scale" "auto"]
                                ["render" "--fog" "maybe"] ["cast" "--fov" "180"]]]
      (let [msg (try (options/parse-args command ["--map" "courtyard" flag bad]) nil
                     (catch :default e (ex-message e)))]
        (is (and msg (.startsWith msg (str flag ": "))) (str command " " flag " " bad ": " msg))))))

(defn- control-of [k] (first (filter #(= k (:setting %)) ui/controls)))

(deftest every-control-clamps-as-its-setter-does
  (each [{k :key :keys [kind limits] :as e} settings/settings
          :let [c (control-of k)]
          :when c
          text (case (:kind c)
                 :range (let [[lo hi] limits] [(str (- lo 1)) (str (+ hi 1)) (str lo) "NaN" "wide"])
                 :select (concat (:options c) ["nonsense"])
                 :checkbox [true false]
                 :colour ["#c80a5a" "#000000" "red"])]
    (is (= (get ((setters k) s0 (settings/control-value e text)) k)
           (get ((:update c) s0 text) k))
        (str (name k) " " (pr-str text)))
    (when (= :range (:kind c))
      (is (= (:min c) (first limits)))
      (is (= ((:max c) s0) (min (second limits) (get s0 (:hi-key e) js/Infinity)))))))

(deftest a-setting-that-changes-the-picture-changes-the-plan
  ;; from a march (the step and the meter's overlay count); the render scale
  ;; changes the view's size, which the page gives the plan, not the plan itself
  (let [base (state/set-method s0 :march)
        plan-of (fn [s] (dissoc (plan/page-plan (state/set-max-rays s 640) 640 400 1) :grid))]
    (each [{k :key :keys [picture?] :as e} settings/settings
            :when (not= :scale k)]
      (let [changed (not= (plan-of base) (plan-of (settings/put base k (other-value e))))]
        (if picture?
          (is changed (str (name k) " is marked as changing the picture: the plan must differ"))
          (is (not changed) (str (name k) " is marked as not changing the picture: the plan must not differ")))))))
