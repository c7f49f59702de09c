(ns raycaster.stability-report-test
  "The text of docs/stability.md (raycaster.stability-report, `npm run
  stability`), on the smallest family: its sections, a row per method and
  family, every registry method in the list of promises."
  (:require [raycaster.test-util :refer [each]]
            [cljs.test :refer [deftest is testing]]
            [clojure.string :as str]
            [raycaster.cast.registry :as registry]
            [raycaster.families :as fam]
            [raycaster.stability :as st]
            [raycaster.stability-report :as report]))

(deftest the-report-has-a-row-per-method-and-family
  (let [family (first (sort-by (comp count :cases) (fam/families)))
        text (report/report [family] (st/run [family]))
        lines (set (str/split-lines text))]
    (is (str/starts-with? text "# Where each casting method breaks"))
    (each [section ["## The families" "## Results" "## Per method, over all families"]]
      (is (contains? lines section) section))
    (is (some #(str/starts-with? % (str "- **" (:name family) "** (" (count (:cases family)) " rays)")) lines))
    (each [[label _] st/methods]
      (testing label
        (is (some #(str/starts-with? % (str "| " (:name family) " | " label " | ")) lines) "a results row")
        (is (some #(str/starts-with? % (str "| " label " | " (count (:cases family)) " | ")) lines) "a per-method row")))))

(deftest the-promises-name-every-registry-method
  (let [text (report/methods-report)]
    (each [id registry/ids]
      (is (str/includes? text (name id)) (name id)))))

(deftest the-leaf-chart-has-a-row-per-march-step
  (let [fams (filterv #(str/starts-with? (:name %) "door-") (fam/families 40))
        text (report/leaf-report fams)
        lines (str/split-lines text)
        rows (report/leaf-misses fams)]
    (is (= "## Doors: where the march steps over a leaf" (first lines)))
    (is (= (count report/march-steps) (count rows)))
    (each [s report/march-steps]
      (is (some #(str/starts-with? % (str "| " s " | ")) lines) (str "a row for step " s)))
    (each [[step n missed n2 missed2] rows]
      (is (<= 0 missed n) (str step))
      (is (<= 0 missed2 n2) (str step)))
    (is (<= (nth (first rows) 2) (nth (peek rows) 2)) "a coarse step misses at least what a fine one does")))
