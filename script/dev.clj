;; The compiler half of `npm run dev` (script/dev.js starts it): watches src/
;; (and resources/maps/, which raycaster.maps inlines), rebuilding
;; build/dev.edn incrementally, and reports each build on stdout as one line
;; for script/dev.js:
;;   DEV-BUILD ok <JSON array of the build's warnings>
;;   DEV-BUILD error <JSON string: the error, file:line:column first>
;; Everything else the compiler says goes to stderr. Exits when stdin closes
;; (the Node side is gone).
;;
;; Its own watch loop, not cljs.build.api/watch: that one rebuilds on every
;; batch of file-system events, and one save is several (truncate, write, a
;; touch), so one save could give two builds, two reloads of the page, and a
;; page navigating under whoever was using it after the first (the flake of
;; e2e/dev.test.js). Here a build follows a change of the files' *content*
;; once it has settled, so one save is one build and a touch is none.
(require '[cljs.analyzer :as ana] '[cljs.build.api :as api] '[cljs.closure :as closure]
         '[cljs.env :as env] '[clojure.edn :as edn] '[clojure.java.io :as io]
         '[clojure.string :as str])

(def warnings
  "The warnings of the build under way (reset after each report)."
  (atom []))

(defn- json-str
  "`s` as a JSON string literal."
  [s]
  (str "\"" (-> (str s)
                (str/replace "\\" "\\\\") (str/replace "\"" "\\\"")
                (str/replace "\n" "\\n") (str/replace "\r" "\\r") (str/replace "\t" "\\t")
                (str/replace #"[\x00-\x1f]" (fn [c] (format "\\u%04x" (int (first c))))))
       "\""))

(defn- report! [line]
  (locking *out*
    (binding [*out* (java.io.PrintWriter. System/out true)] ; the real stdout
      (println line))))

(defn- warning-handler [warning-type env extra]
  (when (warning-type ana/*cljs-warnings*)
    (when-let [s (ana/error-message warning-type extra)]
      (let [w (str (or ana/*cljs-file* "?") ":" (:line env) ":" (:column env) ": " s)]
        (binding [*out* *err*] (println "WARNING:" w))
        (swap! warnings conj w)))))

(defn- where
  "file:line:column of the first exception in the chain of `e` that says."
  [e]
  (some (fn [x] (let [{:keys [file line column]} (ex-data x)]
                  (when (and file line)
                    (str file ":" line (when column (str ":" column))))))
        (take-while some? (iterate ex-cause e))))

(defn- describe
  "The error of a failed build: where, then each distinct message of the
  exception chain."
  [e]
  (let [msgs (distinct (keep ex-message (take-while some? (iterate ex-cause e))))
        here (str (System/getProperty "user.dir") "/")]
    ;; paths relative to the repository, as the user typed them
    (str/replace (str (when-let [w (where e)] (str w ": ")) (str/join "\n" msgs)) here "")))

(defn- built! []
  (report! (str "DEV-BUILD ok [" (str/join "," (map json-str @warnings)) "]"))
  (reset! warnings []))

(defn- failed! [e]
  (let [msg (describe e)]
    (binding [*out* *err*] (println "ERROR:" msg))
    (report! (str "DEV-BUILD error " (json-str msg)))
    (reset! warnings [])))

;; the Node side owns us: stop when it closes our stdin
(doto (Thread. (fn [] (while (not= -1 (.read System/in))) (System/exit 0)))
  (.setDaemon true)
  (.start))

(def ^:private poll-ms
  "How often the sources are looked at."
  200)

(def ^:private settle-ms
  "How long a change must stay as it is before it is built (an editor may
  save in several writes)."
  150)

(defn- snapshot
  "{path content-hash} of every source (.cljs .cljc .clj .js under src/)
  and map (resources/maps/): what a build compiles."
  []
  (into (sorted-map)
        (for [dir ["src" "resources/maps"]
              ^java.io.File f (file-seq (io/file dir))
              :let [n (.getName f)]
              :when (and (.isFile f) (not (str/starts-with? n ".#"))
                         (or (str/starts-with? dir "resources") (re-find #"\.(cljs|cljc|clj|js)$" n)))]
          [(.getPath f) (hash (slurp f))])))

(defn- changed
  "The paths whose content differs between snapshots `a` and `b`."
  [a b]
  (filter #(not= (get a %) (get b %)) (distinct (concat (keys a) (keys b)))))

(defn- prepare!
  "Before a build of the change from `paths`: macro namespaces (.clj,
  .cljc) are reloaded and the cljs namespaces using them marked for
  recompiling (as cljs.closure/watch does); a changed map marks
  raycaster.maps, whose macro inlines the maps, by touching its source."
  [compiler-env opts paths]
  (let [macro-files (filter #(and (str/starts-with? % "src") (re-find #"\.(clj|cljc)$" %)) paths)]
    (when (seq macro-files)
      (let [nses (keep #(:ns (ana/parse-ns (io/file %))) (filter #(.exists (io/file %)) macro-files))]
        (doseq [ns nses] (require ns :reload))
        (doseq [ns (closure/cljs-dependents-for-macro-namespaces compiler-env nses)]
          (closure/mark-cljs-ns-for-recompile! ns (:output-dir opts)))))
    (when (some #(str/starts-with? % "resources") paths)
      (.setLastModified (io/file "src/raycaster/maps.cljs") (System/currentTimeMillis)))))

(defn- build!
  "One build; reports it (`built!` or `failed!`)."
  [compiler-env opts]
  (try
    (api/build "src" opts compiler-env)
    (built!)
    (catch Throwable e (failed! e))))

(let [opts (assoc (edn/read-string (slurp "build/dev.edn")) :warning-handlers [warning-handler])
      compiler-env (env/default-compiler-env opts)]
  (binding [*out* *err*]                  ; compiler chatter to stderr
    (println "Building ...")
    (loop [built (let [s (snapshot)] (build! compiler-env opts) s)]
      (Thread/sleep poll-ms)
      (let [now (snapshot)]
        (if (= now built)
          (recur built)
          ;; the snapshot is taken before the build: a change made while
          ;; it runs is seen on the next look and built then
          (let [now (loop [a now] (Thread/sleep settle-ms) (let [b (snapshot)] (if (= a b) a (recur b))))]
            (println "Change detected in" (str/join ", " (changed built now)) "- recompiling ...")
            (prepare! compiler-env opts (changed built now))
            (build! compiler-env opts)
            (recur now)))))))
