;; Static checks of shadow-cljs.edn, for machines that cannot fetch
;; shadow-cljs (npm test's `shadow` stage: `bin/clj -M:test script/check_shadow.clj`).
;; Checks: the file is EDN; its :deps aliases exist in deps.edn; every
;; build's entry namespace and function exist in the sources (and the app's
;; ^:dev/after-load hook); every input path it names exists, every output
;; path lies in a git-ignored folder; the page's <script> loads what the app
;; build writes; the npm shadow-cljs package matches the jar's version; no
;; source file under src/ or test/ would make shadow-cljs print an
;; :infer-warning (`--built out/infer-warnings.edn`, once per record: take
;; the files the last build compiled from its records, script/build.clj).
;; Prints one line per problem and `SHADOW checks=N problems=M`; exits 1 on
;; any problem.
(require '[clojure.edn :as edn] '[clojure.java.io :as io] '[clojure.string :as str]
         '[clojure.tools.reader :as r] '[clojure.tools.reader.reader-types :as rt])

(def problems (atom []))
(def checks (atom 0))
(defn check! [ok? msg] (swap! checks inc) (when-not ok? (swap! problems conj msg)) ok?)

(defn read-edn [f]
  (try (edn/read-string (slurp f))
       (catch Exception e (check! false (str f ": not EDN: " (.getMessage e))) nil)))

(defn source-forms
  "The top-level forms of a .cljs/.cljc file, read as ClojureScript reads them."
  [f]
  (binding [r/*data-readers* {'js identity 'inst identity 'uuid identity 'queue identity}
            ;; ::alias/kw: any alias will do, only names are compared
            r/*alias-map* (fn [alias] alias)
            *ns* (create-ns 'check-shadow.reading)]
    (let [rdr (rt/indexing-push-back-reader (slurp f) 1 (str f))]
      (loop [forms []]
        (let [form (r/read {:eof ::eof :read-cond :allow :features #{:cljs}} rdr)]
          (if (= ::eof form) forms (recur (conj forms form))))))))

(def deps (read-edn "deps.edn"))
(def shadow (read-edn "shadow-cljs.edn"))

(def aliases (get-in shadow [:deps :aliases]))
(check! (and (map? shadow) (map? (:builds shadow))) "shadow-cljs.edn: expected a map with :builds")
(check! (seq aliases) "shadow-cljs.edn: :deps {:aliases [...]} is missing")
(doseq [a aliases]
  (check! (contains? (:aliases deps) a) (str "shadow-cljs.edn: alias " a " is not in deps.edn")))
(check! (some #(get-in deps [:aliases % :extra-deps 'thheller/shadow-cljs]) aliases)
        "shadow-cljs.edn: none of its aliases adds thheller/shadow-cljs")

(def source-paths
  (distinct (concat (:paths deps) (mapcat #(get-in deps [:aliases % :extra-paths]) aliases))))

(def namespaces
  "ns symbol -> top-level forms, for every .cljs/.cljc file on the source paths."
  (into {}
        (for [p source-paths
              :let [d (io/file p)] :when (.isDirectory d)
              f (file-seq d) :when (re-find #"\.clj[cs]$" (.getName f))
              :let [forms (source-forms f)
                    ns-form (first (filter #(and (seq? %) (= 'ns (first %))) forms))]
              :when ns-form]
          [(second ns-form) forms])))

(defn defined
  "The name symbol of a def/defn form (its metadata kept), else nil."
  [form]
  (when (and (seq? form) ('#{def defn defn- defonce} (first form)) (symbol? (second form)))
    (second form)))

(defn check-fn! [build sym]
  (let [ns (some-> sym namespace symbol)
        forms (namespaces ns)]
    (when (check! forms (str "build " build ": namespace " ns " (of " sym ") is not in " (str/join ", " source-paths)))
      (check! (some #(= (name sym) (some-> (defined %) name)) forms)
              (str "build " build ": " sym " is not defined in " ns)))))

(def ignored (set (map #(str/replace % #"^/|/$" "") (str/split-lines (slurp ".gitignore")))))

(defn output-path! [build p]
  (let [parts (str/split p #"/")]
    (check! (and (not (str/starts-with? p "/")) (not (some #{".."} parts))
                 (some #(ignored (str/join "/" (take % parts))) (range 1 (inc (count parts)))))
            (str "build " build ": output " p " is not inside a git-ignored folder"))))

;; without a Clojure CLI, `npx shadow-cljs` finds bin/clojure when bin/ is on PATH
(check! (.canExecute (io/file "bin/clojure"))
        "bin/clojure (the `clojure` stand-in for `npx shadow-cljs` without the Clojure CLI) is missing or not executable")
(check! (ignored ".shadow-cljs")
        ".gitignore: shadow-cljs's cache folder .shadow-cljs/ is not ignored (a shadow build leaves it untracked)")

(doseq [root (vals (:dev-http shadow))]
  (check! (.isDirectory (io/file root)) (str ":dev-http serves " root ", which does not exist")))

(defn worker-build?
  "A :browser build whose every module is a :web-worker: not loaded by the
  page but by raycaster.parallel, at the URL the app build defines for it."
  [cfg]
  (and (seq (:modules cfg)) (every? :web-worker (vals (:modules cfg)))))

(doseq [[build cfg] (:builds shadow)
        :when (and (= :browser (:target cfg)) (worker-build? cfg))]
  (doseq [[m {:keys [init-fn]}] (:modules cfg)]
    (check! init-fn (str "build " build ": module " m " has no :init-fn"))
    (when init-fn (check-fn! build init-fn))
    (let [url (str (:asset-path cfg) "/" (name m) ".js")]
      (check! (some #(= url (get-in % [:closure-defines 'raycaster.parallel/worker-url])) (vals (:builds shadow)))
              (str "build " build ": no build sets raycaster.parallel/worker-url to " url))))
  (output-path! build (:output-dir cfg)))

(doseq [[build cfg] (:builds shadow)
        :when (not (and (= :browser (:target cfg)) (worker-build? cfg)))]
  (case (:target cfg)
    :browser
    (do (doseq [[m {:keys [init-fn entries depends-on]}] (:modules cfg)]
          (if (seq depends-on)
            ;; a module the page loads later (the Lab): its entries exist, and
            ;; the build tells raycaster.lab.loader where it writes it
            (let [url (str (:asset-path cfg) "/" (name m) ".js")]
              (check! (seq entries) (str "build " build ": module " m " has no :entries"))
              (doseq [e entries]
                (check! (contains? namespaces e) (str "build " build ": module " m "'s entry " e " is no namespace under src/")))
              (check! (= url (get-in cfg [:closure-defines 'raycaster.lab.loader/bundle-url]))
                      (str "build " build ": module " m " is written to " url
                           ", but raycaster.lab.loader/bundle-url is not set to it")))
            (do (check! init-fn (str "build " build ": module " m " has no :init-fn"))
                (when init-fn (check-fn! build init-fn))
                ;; the page the dev server serves must load this module's output
                (doseq [root (vals (:dev-http shadow))
                        :let [html (io/file root "index.html")] :when (.exists html)]
                  (check! (str/includes? (slurp html) (str "src=\"" (:asset-path cfg) "/" (name m) ".js\""))
                          (str root "/index.html does not load " (:asset-path cfg) "/" (name m) ".js (build " build ")"))))))
        (check! (some (fn [[_ forms]] (some #(:dev/after-load (meta (defined %))) forms))
                      (select-keys namespaces (keep #(some-> % :init-fn namespace symbol) (vals (:modules cfg)))))
                (str "build " build ": no ^:dev/after-load hook in the init-fn's namespace"))
        (output-path! build (:output-dir cfg)))
    (:node-test :karma)
    (let [re (re-pattern (:ns-regexp cfg))
          matched (filter #(re-find re (name %)) (keys namespaces))]
      (check! (seq matched) (str "build " build ": :ns-regexp " (:ns-regexp cfg) " matches no namespace"))
      (check! (= (set matched) (set (filter #(str/ends-with? (name %) "-test") (keys namespaces))))
              (str "build " build ": :ns-regexp does not pick exactly the *-test namespaces"))
      (output-path! build (:output-to cfg)))
    :node-script
    (do (check-fn! build (:main cfg))
        (output-path! build (:output-to cfg)))
    (check! false (str "build " build ": unknown :target " (:target cfg)))))

(let [jar (some #(get-in deps [:aliases % :extra-deps 'thheller/shadow-cljs :mvn/version]) aliases)
      npm (second (re-find #"\"shadow-cljs\"\s*:\s*\"([^\"]+)\"" (slurp "package.json")))]
  (check! (and jar (= jar npm))
          (str "package.json's shadow-cljs " (pr-str npm) " is not the jar's version " (pr-str jar))))

;; shadow-cljs's :infer-warning (script/infer_warnings.clj): every source
;; file under src/ and test/ is analysed, except those the last builds
;; compiled when `--built FILE` names their records (npm test names the
;; record of each of its two build JVMs, right after them: their warnings
;; come from those records).
(load-file "script/infer_warnings.clj")
(alias 'iw 'raycaster.script.infer-warnings)

(let [records (keep (fn [[flag f]] (when (= "--built" flag) (read-edn f)))
                    (partition 2 1 *command-line-args*))
      built {:compiled (mapcat :compiled records) :warnings (mapcat :warnings records)}
      skip (set (:compiled built))
      files (remove skip (iw/source-files))]
  (swap! checks inc)
  (println (str "SHADOW infer-warnings: " (count skip) " files from the build's record, " (count files) " analysed here"))
  (doseq [[f line col form] (sort-by (juxt first second) (distinct (concat (filter #(skip (first %)) (:warnings built))
                                                                          (iw/analyse files))))]
    (swap! problems conj (str f ":" line ":" col ": shadow-cljs :infer-warning, needs a ^js hint: "
                              (pr-str form)))))

(doseq [p @problems] (println "PROBLEM:" p))
(println (str "SHADOW checks=" @checks " problems=" (count @problems)))
(shutdown-agents)
(System/exit (if (seq @problems) 1 0))
