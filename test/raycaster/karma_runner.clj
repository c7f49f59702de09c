(ns raycaster.karma-runner
  "Macros of raycaster.karma-runner (cljs)."
  (:require [cljs.analyzer.api :as ana-api]))

(defmacro suite-block
  "The cljs.test block (run-tests-block, in test env `env`) of every
  namespace analysed so far whose name matches regular expression `re`:
  what cljs.test/run-all-tests runs, as a sequence of functions to
  interleave with pauses."
  [re env]
  `(cljs.test/run-tests-block
    ~env
    ~@(map (fn [ns] `(quote ~ns)) (filter #(re-matches re (name %)) (ana-api/all-ns)))))
