(ns raycaster.maps
  "Compile-time inlining of the built-in maps."
  (:require [clojure.java.io :as io]))

(defmacro inline-maps
  "Expands to an ordered vector of [name text] pairs, one per `.txt` file in
  the classpath folder `dir`, sorted by name."
  [dir]
  (let [folder (io/file (io/resource dir))]
    (->> (.listFiles folder)
         (filter #(.endsWith (.getName %) ".txt"))
         (sort-by #(.getName %))
         (mapv (fn [f] [(subs (.getName f) 0 (- (count (.getName f)) 4)) (slurp f)])))))
