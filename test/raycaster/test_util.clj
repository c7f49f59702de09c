(ns raycaster.test-util
  "Macros of raycaster.test-util (cljs).")

(defmacro each
  "As `doseq` (bindings, `:let`, `:when`; no `:while`), with `body`
  compiled once: doseq compiles its body twice per binding (a path for
  chunked seqs, one for the others), so a test with three bindings carries
  eight copies of its assertions, and the test bundle grows and compiles
  slowly. Walks each seq with first/next, in order, one element at a time
  (a chunked seq's element is still not bound before the body of the one
  before has run). Returns nil."
  [seq-exprs & body]
  (when-not (even? (count seq-exprs))
    (throw (ex-info "each: an even number of binding forms" {:bindings seq-exprs})))
  (letfn [(step [[b e & more :as exprs]]
            (cond (empty? exprs) `(do ~@body)
                  (= :let b) `(let ~e ~(step more))
                  (= :when b) `(when ~e ~(step more))
                  (keyword? b) (throw (ex-info (str "each: " b " is not supported") {:bindings seq-exprs}))
                  :else (let [s (gensym "s")]
                          `(loop [~s (seq ~e)]
                             (when ~s
                               (let [~b (first ~s)] ~(step more))
                               (recur (next ~s)))))))]
    `(do ~(step seq-exprs) nil)))
