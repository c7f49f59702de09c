;; The compiler half of `npm run dev` (script/dev.js starts it): watches src/
;; with cljs.build.api/watch, rebuilding build/dev.edn incrementally, and
;; reports each build on stdout as one line for script/dev.js:
;;   DEV-BUILD ok <JSON array of the build's warnings>
;;   DEV-BUILD error <JSON string: the error, file:line:column first>
;; Everything else the compiler says goes to stderr. Exits when stdin closes
;; (the Node side is gone).
(require '[cljs.analyzer :as ana] '[cljs.build.api :as api] '[clojure.edn :as edn]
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

(let [opts (edn/read-string (slurp "build/dev.edn"))]
  (binding [*out* *err*]                  ; compiler chatter to stderr
    (api/watch "src"
               (assoc opts
                      :warning-handlers [warning-handler]
                      :watch-fn built!
                      :watch-error-fn failed!))))
