;; shadow-cljs's :infer-warning, reproduced with the cljs analyzer; loaded
;; (load-file) by script/build.clj, which records the warnings of what it
;; compiles, and by script/check_shadow.clj, which analyses the rest.
;;
;; shadow (shadow.build.cljs-hacks/infer-externs-dot, 2.28) warns on a dot
;; form `(.foo x)` / `(.-foo x)` when neither the form nor its target
;; carries a tag (no ^js, no inferred type), unless the property is one the
;; Closure externs already name (it needs no extern then) or is a cljs$ /
;; $arity$ / prototype / constructor / getBasis internal. The cljs analyzer
;; reports the same untagged targets as :infer-warning {:warn-type :target}
;; when the warning is switched on; the externs filter is applied here. Only
;; files on the source paths count (not the jars'), each site once.
;;
;; The ClojureScript compiler is loaded only when something needs it (`cljs`):
;; listing the files does not, so a check with nothing to analyse starts no
;; compiler.
(ns raycaster.script.infer-warnings
  (:require [clojure.java.io :as io] [clojure.string :as str]))

(defn- cljs
  "The var `sym` of the ClojureScript compiler (cljs.analyzer, cljs.env, ...),
  its namespace loaded on first use."
  [sym]
  (requiring-resolve sym))

(def dirs "The source folders whose files count." ["src" "test"])

(defn- dot-property [form]
  (let [[_ _ m] form]
    (str/replace (str (if (seq? m) (first m) m)) #"^-" "")))

(def known-properties
  "Every name in the Closure default externs, at any depth (type, property)."
  (delay (letfn [(names [m] (mapcat (fn [[k v]] (cons (name k) (when (map? v) (names v)))) m))]
           (set (names ((cljs 'cljs.externs/externs-map)))))))

(defn- needs-hint? [form]
  (let [p (dot-property form)]
    (not (or (@known-properties p) (str/starts-with? p "cljs$") (str/includes? p "$arity$")
             (#{"prototype" "constructor" "getBasis"} p)))))

(defn source-path
  "The repository-relative path of source file `f` (a path or file: URL)
  when it lies under one of `dirs`, else nil."
  [f]
  (let [p (.getCanonicalPath (io/file (str/replace (str f) #"^file:" "")))
        root (.getCanonicalPath (io/file "."))]
    (when (some #(str/starts-with? p (str (.getCanonicalPath (io/file %)) "/")) dirs)
      (subs p (inc (count root))))))

(defn record!
  "Handles one analyzer warning: when it is a :target :infer-warning that
  shadow-cljs would print, in a file under `dirs`, adds [file line column
  form] to atom `found`. True when the warning was an :infer-warning (the
  caller prints the others)."
  [found warning-type env extra]
  (when (= warning-type :infer-warning)
    (when (and (= :target (:warn-type extra)) (needs-hint? (:form extra)))
      (when-let [f (some-> @(cljs 'cljs.analyzer/*cljs-file*) source-path)]
        (swap! found conj [f (:line env) (:column env) (:form extra)])))
    true))

(defn source-files
  "Every .cljs/.cljc file under `dirs`, repository-relative, sorted."
  []
  (sort (for [d dirs :when (.isDirectory (io/file d))
              f (file-seq (io/file d)) :when (re-find #"\.clj[cs]$" (.getName f))]
          (source-path f))))

(defn analyse
  "The sites [file line column form] in source `files` (repository-relative)
  where shadow-cljs would print an :infer-warning, analysing each afresh."
  [files]
  (let [found (atom [])
        ;; :cache-analysis lets cljs.core come from the compiler's AOT cache
        opts {:optimizations :none :infer-externs true :cache-analysis true :output-dir "out/check-shadow"}]
    (when (seq files)
      (let [warnings (cljs 'cljs.analyzer/*cljs-warnings*)
            analyze-file (cljs 'cljs.analyzer/analyze-file)]
        (with-bindings {warnings (assoc @warnings :infer-warning true)
                        (cljs 'cljs.analyzer/*cljs-warning-handlers*) [(fn [t env extra] (record! found t env extra))]
                        (cljs 'cljs.env/*compiler*) ((cljs 'cljs.env/default-compiler-env) opts)}
          ((cljs 'cljs.compiler/with-core-cljs) opts
           (fn [] (doseq [f files] (analyze-file (io/file f) (assoc opts :cache-analysis false))))))))
    (distinct @found)))
