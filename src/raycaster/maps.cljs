(ns raycaster.maps
  "The built-in maps: the text of every file in resources/maps, inlined at
  compile time so the page and the tests need no file access."
  (:require-macros [raycaster.maps :refer [inline-maps]]))

(def builtin
  "The built-in maps as an ordered vector of [name text] pairs."
  (inline-maps "maps"))

(defn text
  "The text of the built-in map called `name`, or nil."
  [name]
  (some (fn [[n t]] (when (= n name) t)) builtin))
