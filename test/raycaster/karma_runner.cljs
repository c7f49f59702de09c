(ns raycaster.karma-runner
  "The unit tests in a browser (the bundle of build/test.edn), and the
  Karma adapter: it sets `window.__karma__.start`, then runs every namespace
  of `raycaster.test-suite` with a cljs.test reporter that forwards to Karma
  `info` (the test count), one `result` per test var and `complete`.
  Results carry an extra `assertions` count for the summary reporter of
  karma.conf.js."
  (:require [cljs.test :as test]
            [clojure.string :as str]
            [goog.object :as gobj]
            [raycaster.test-suite :as suite])
  (:require-macros [raycaster.karma-runner :refer [suite-block]]))

(defn- karma [] (gobj/get js/window "__karma__"))

(defn- test-var?
  "True when `x` is a deftest function (it carries its Var with :test meta)."
  [x]
  (when (fn? x)
    (when-let [v (gobj/get x "cljs$lang$var")]
      (some? (:test (meta v))))))

(defn count-tests
  "The number of deftest vars in the suite's namespaces, found at run time
  on the compiled namespace objects."
  []
  (reduce + (for [ns suite/namespaces
                  :let [obj (js/goog.getObjectByName (munge (str ns)))]
                  :when obj]
              (count (filter #(test-var? (gobj/get obj %)) (js-keys obj))))))

;; The test var being run and what it reported so far.
(defonce ^:private current (atom nil))
;; Failures reported outside any test var (fixtures, say).
(defonce ^:private orphans (atom []))
(defonce ^:private ran-namespaces (atom #{}))

(defn- now [] (.now js/Date))

(defn- describe-failure
  "A readable message for a :fail or :error report."
  [{:keys [type message expected actual] :as m}]
  (let [ctx (test/testing-contexts-str)
        fmt (fn [x] (if (instance? js/Error x)
                      (str/join "\n" (take 6 (str/split-lines (str (.-stack x)))))
                      (pr-str x)))]
    (str/join "\n"
              (remove str/blank?
                      [(str (if (= type :error) "ERROR" "FAIL") " in " (test/testing-vars-str m))
                       ctx
                       message
                       (str "expected: " (pr-str expected))
                       (str "  actual: " (fmt actual))]))))

(defmethod test/report [::karma :begin-test-ns] [m]
  (swap! ran-namespaces conj (:ns m)))

(defmethod test/report [::karma :begin-test-var] [{:keys [var]}]
  (reset! current {:var var :start (now) :log [] :assertions 0 :failed? false}))

(defmethod test/report [::karma :pass] [_]
  (test/inc-report-counter! :pass)
  (swap! current update :assertions inc))

(defn- failed! [m]
  (test/inc-report-counter! (:type m))
  (let [msg (describe-failure m)]
    (if @current
      (swap! current #(-> % (update :assertions inc) (assoc :failed? true) (update :log conj msg)))
      (swap! orphans conj msg))))

(defmethod test/report [::karma :fail] [m] (failed! m))
(defmethod test/report [::karma :error] [m] (failed! m))

(defmethod test/report [::karma :end-test-var] [{:keys [var]}]
  (let [{:keys [start log assertions failed?]} @current
        {:keys [ns name]} (meta var)]
    (reset! current nil)
    (.result (karma)
             #js {:id (str ns "/" name)
                  :description (str name)
                  :suite #js [(str ns)]
                  :success (not failed?)
                  :skipped false
                  :log (clj->js log)
                  :assertions assertions
                  :time (- (now) start)})))

(defmethod test/report [::karma :end-run-tests] [{:keys [test pass fail error]}]
  (let [missing (remove @ran-namespaces suite/namespaces)
        problems (cond-> @orphans
                   (seq missing)
                   (conj (str "suite namespaces that did not run: " (str/join " " missing))))]
    (when (seq problems)
      (.result (karma) #js {:id "test-run" :description "outside any test" :suite #js ["cljs.test"]
                            :success false :skipped false :log (clj->js problems) :assertions 0 :time 0}))
    (js/console.log (str "TESTS ran=" test " assertions=" (+ pass fail error)
                         " fail=" fail " error=" error))
    (.complete (karma) #js {:coverage (gobj/get js/window "__coverage__")})))

(defn- pause
  "A block step that lets the browser run its other tasks before the next
  one (a message through a MessageChannel: no timer clamping). Without
  it the suite is one task of 20 s and more, and Karma's client cannot
  answer its server's pings meanwhile: on a busy machine the server then
  drops the browser (\"ping timeout\")."
  []
  (test/async done
    (let [c (js/MessageChannel.)]
      (set! (.-onmessage (.-port1 c)) (fn [_] (done)))
      (.postMessage (.-port2 c) nil))))

(defn start
  "Karma's start hook: announce the count, then run the suite, one step of
  cljs.test's block (a namespace's start or end, a fixture, a test var) a
  task."
  [& _]
  (reset! orphans [])
  (reset! ran-namespaces #{})
  (.info (karma) #js {:total (count-tests)})
  (test/run-block (interleave (suite-block #"raycaster\..+-test" (test/empty-env ::karma)) (repeat pause))))

(when (exists? js/window.__karma__)
  (gobj/set (karma) "start" start))
