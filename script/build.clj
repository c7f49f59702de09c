;; Compiles the named builds in one JVM: `bin/clj -M:test:bench script/build.clj app test-node`.
;; Each build's compiler options are the EDN file build/<name>.edn.
(require '[cljs.build.api :as api] '[clojure.edn :as edn])

(doseq [build *command-line-args*]
  (let [opts (edn/read-string (slurp (str "build/" build ".edn")))
        t0 (System/nanoTime)]
    (binding [*out* *err*] (println (str "build " build ": compiling ...")))
    (api/build opts)
    (binding [*out* *err*]
      (println (format "build %s: done in %.1f s" build (/ (- (System/nanoTime) t0) 1e9))))))
(shutdown-agents)
