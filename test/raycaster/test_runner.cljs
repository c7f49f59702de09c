(ns raycaster.test-runner
  "The unit tests under Node (`run`, called by script/node-tests.js on the
  bundle of build/test.edn): runs every namespace of `raycaster.test-suite`
  with cljs.test's default reporter, prints a machine-readable last line

      TESTS ran=<vars> assertions=<n> fail=<n> error=<n>

  and exits non-zero on any failure or error (or when the namespaces that
  ran differ from the suite's list)."
  (:require [cljs.test :as test :refer-macros [run-all-tests]]
            [clojure.string :as str]
            [raycaster.test-suite :as suite]))

(defonce ^:private ran-namespaces (atom #{}))
(defonce ^:private finished? (atom false))
(defonce ^:private started (atom {:vars 0 :last nil}))

(defonce ^:private var-times (atom []))

(defmethod test/report [::test/default :begin-test-var] [{:keys [var]}]
  (swap! started #(-> % (update :vars inc)
                      (assoc :last (symbol (:ns (meta var)) (:name (meta var))) :t0 (js/Date.now)))))

(defmethod test/report [::test/default :end-test-var] [{:keys [var]}]
  (swap! var-times conj [(- (js/Date.now) (:t0 @started)) (symbol (:ns (meta var)) (:name (meta var)))]))

(defn- print-slowest
  "With TEST_PROFILE set, the 20 slowest tests and their milliseconds
  (printed, never asserted: what to look at when the suite grows slow)."
  []
  (when js/process.env.TEST_PROFILE
    (let [times @var-times]
      (println (str "slowest tests (of " (count times) ", " (reduce + (map first times)) " ms in all):"))
      (doseq [[ms v] (take 20 (sort-by (comp - first) times))]
        (println (str "  " ms " ms  " v))))))

(defmethod test/report [::test/default :begin-test-ns] [m]
  (swap! ran-namespaces conj (:ns m))
  (when js/process.env.TEST_VERBOSE (println "Testing" (name (:ns m)))))

(defmethod test/report [::test/default :end-run-tests] [{:keys [test pass fail error]}]
  (let [missing (remove @ran-namespaces suite/namespaces)
        extra (remove (set suite/namespaces) @ran-namespaces)]
    (when (seq missing)
      (println "ERROR: suite namespaces that did not run:" (str/join " " missing)))
    (when (seq extra)
      (println "ERROR: namespaces that ran but are not in raycaster.test-suite/namespaces:"
               (str/join " " extra)))
    (print-slowest)
    (println (str "TESTS ran=" test " assertions=" (+ pass fail error)
                  " fail=" fail " error=" error))
    (reset! finished? true)
    (when-not (and (zero? fail) (zero? error) (empty? missing) (empty? extra))
      (set! (.-exitCode js/process) 1))))

(defn ^:export run
  "Runs the suite under Node: output to stdout, the exit code set as the
  namespace docstring says."
  []
  (set! *print-newline* true)
  (set! *print-fn* (fn [& args] (.write js/process.stdout (apply str args))))
  (set! *print-err-fn* (fn [& args] (.write js/process.stderr (apply str args))))
  ;; an async test that never calls done lets Node exit early: fail then
  (.on js/process "exit"
       (fn [_] (when-not @finished?
                 (let [{:keys [vars last]} @started]
                   (println (str "ERROR: the test run did not finish: " vars " tests started, the last "
                                 last " (an async test that never called done?)"))
                   (println (str "TESTS ran=" vars " assertions=0 fail=0 error=1")))
                 (set! (.-exitCode js/process) 1))))
  ;; every namespace the suite required that ends in -test; the runner then
  ;; cross-checks them against suite/namespaces
  (run-all-tests #"raycaster\..+-test"))
