;; Compiles the named builds in one JVM: `bin/clj -M:test:bench script/build.clj app test`.
;; Each build's compiler options are the EDN file build/<name>.edn.
;;
;; It also records what shadow-cljs would print as :infer-warning in the
;; source files it compiled (script/infer_warnings.clj), in
;; out/infer-warnings.edn (or the file `--record FILE`, first, names; npm
;; test runs two of these JVMs, each with a record of its own):
;; {:compiled [files] :warnings [[file line column form] ...]}. script/check_shadow.clj takes that record and analyses only
;; the files no build compiled this time (in no build, or from a build whose
;; output folder existed already: its cache may have served them).
(require '[cljs.analyzer :as ana] '[cljs.build.api :as api] '[clojure.edn :as edn]
         '[clojure.java.io :as io] '[clojure.string :as str])
(load-file "script/infer_warnings.clj")
(alias 'iw 'raycaster.script.infer-warnings)

(defn- known-warning?
  "test.check 1.1.3's random/longs.cljs calls goog.math.Long through an alias
  that ClojureScript 1.12 no longer declares; the calls work at run time (the
  property tests exercise them). Only that warning, from that file, is known."
  [warning-type extra]
  (and (= :undeclared-var warning-type)
       (str/ends-with? (str ana/*cljs-file*) "clojure/test/check/random/longs.cljs")
       (str/starts-with? (str (:prefix extra)) "goog.math.Long")))

(def infer-found (atom []))

(defn- warning-handler [warning-type env extra]
  (when-not (or (iw/record! infer-found warning-type env extra)
                (known-warning? warning-type extra))
    (ana/default-warning-handler warning-type env extra)))

(defn- compiled-sources
  "The source files under script/infer_warnings.clj's folders that a build
  into `output-dir` compiled, when that folder was new (`fresh?`): every
  one with a .js there. Into a folder that existed, the compiler may have
  taken some from its cache (without analysing them, so without warnings;
  it gives the .js the source's time, so times do not tell): none then."
  [output-dir fresh?]
  (when fresh?
    (let [out (io/file output-dir)]
      (for [^java.io.File js (file-seq out)
            :when (and (.isFile js) (str/ends-with? (.getName js) ".js"))
            :let [rel (str/replace (subs (.getPath js) (inc (count (.getPath out)))) #"\.js$" "")]
            d iw/dirs, ext [".cljs" ".cljc"]
            :let [src (io/file d (str rel ext))]
            :when (.isFile src)]
        (iw/source-path src)))))

(def compiled (atom #{}))

(defn- forget-stale-maps!
  "Deletes the compiled raycaster.maps of a build into `output-dir` when a
  built-in map (resources/maps/*.txt) is newer than it: the namespace
  inlines the maps' text at compile time (raycaster/maps.clj), and the
  compiler only looks at the source's own time, so a new or edited map
  would otherwise stay out of an incremental build."
  [output-dir]
  (let [js (io/file output-dir "raycaster" "maps.js")
        newest (->> (.listFiles (io/file "resources" "maps"))
                    (filter #(str/ends-with? (.getName ^java.io.File %) ".txt"))
                    (map #(.lastModified ^java.io.File %))
                    (reduce max 0))]
    (when (and (.exists js) (> newest (.lastModified js)))
      (doseq [f (.listFiles (io/file output-dir "raycaster"))
              :when (str/starts-with? (.getName ^java.io.File f) "maps.")]
        (io/delete-file f true)))))

(def record-file (if (= "--record" (first *command-line-args*)) (second *command-line-args*) "out/infer-warnings.edn"))
(def builds (if (= "--record" (first *command-line-args*)) (drop 2 *command-line-args*) *command-line-args*))

(doseq [build builds]
  (let [opts (edn/read-string (slurp (str "build/" build ".edn")))
        t0 (System/nanoTime)
        fresh? (not (.exists (io/file (:output-dir opts))))
        _ (forget-stale-maps! (:output-dir opts))]
    (binding [*out* *err*] (println (str "build " build ": compiling ...")))
    (api/build (-> opts
                   (assoc :warning-handlers [warning-handler])
                   (update :warnings #(merge (if (map? %) % {}) {:infer-warning true}))))
    (swap! compiled into (compiled-sources (:output-dir opts) fresh?))
    (binding [*out* *err*]
      (println (format "build %s: done in %.1f s" build (/ (- (System/nanoTime) t0) 1e9))))))

(io/make-parents record-file)
(spit record-file
      (pr-str {:compiled (vec (sort @compiled)) :warnings (vec (distinct @infer-found))}))
(shutdown-agents)
