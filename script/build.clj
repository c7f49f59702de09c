;; Compiles the named builds in one JVM: `bin/clj -M:test:bench script/build.clj app test`.
;; Each build's compiler options are the EDN file build/<name>.edn.
(require '[cljs.analyzer :as ana] '[cljs.build.api :as api] '[clojure.edn :as edn]
         '[clojure.string :as str])

(defn- known-warning?
  "test.check 1.1.3's random/longs.cljs calls goog.math.Long through an alias
  that ClojureScript 1.12 no longer declares; the calls work at run time (the
  property tests exercise them). Only that warning, from that file, is known."
  [warning-type extra]
  (and (= :undeclared-var warning-type)
       (str/ends-with? (str ana/*cljs-file*) "clojure/test/check/random/longs.cljs")
       (str/starts-with? (str (:prefix extra)) "goog.math.Long")))

(defn- warning-handler [warning-type env extra]
  (when-not (known-warning? warning-type extra)
    (ana/default-warning-handler warning-type env extra)))

(doseq [build *command-line-args*]
  (let [opts (edn/read-string (slurp (str "build/" build ".edn")))
        t0 (System/nanoTime)]
    (binding [*out* *err*] (println (str "build " build ": compiling ...")))
    (api/build (assoc opts :warning-handlers [warning-handler]))
    (binding [*out* *err*]
      (println (format "build %s: done in %.1f s" build (/ (- (System/nanoTime) t0) 1e9))))))
(shutdown-agents)
