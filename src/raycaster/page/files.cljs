(ns raycaster.page.files
  "Map files on the page: a chosen file parsed a slice per task and loaded,
  the map saved as a download (its text written a slice per task when it
  has to be made), both with the working line while they take long."
  (:require [raycaster.grid :as grid]
            [raycaster.page.core :as core :refer [app timed!]]
            [raycaster.page.tasks :as tasks]
            [raycaster.state :as state]
            [raycaster.url :as url]))

(def piece-bytes
  "Bytes of map text a task writes or compresses while a big map is
  downloaded or put in a link: 16 rows of a 4096-wide map, a small part
  of a frame (raycaster.page.core/work-log's `:map-rows` keeps the longest piece)."
  65536)

(defn piece-rows
  "Rows of grid `g` to a piece of `piece-bytes` (at least one)."
  [g]
  (max 1 (js/Math.floor (/ piece-bytes (inc (:width g))))))

(defn- map-bytes!
  "Calls `(done bytes)` with the map text of grid `g` as bytes
  (raycaster.grid/write-rows!), written `piece-rows` rows a task so a
  4096-row map never holds a frame up; `(progress share)` after each
  piece, 0 to 1."
  [g progress done]
  (let [out (grid/text-bytes g)
        h (:height g)
        n (piece-rows g)]
    (tasks/slices! {:init 0
                    :step (fn [y] (timed! :map-rows #(grid/write-rows! out g y (+ y n))) (+ y n))
                    ;; the text's bytes a slice wrote: a newline after each row but the map's last
                    :work [:map-bytes (fn [y0 y1] (- (* (- (min h y1) y0) (inc (:width g))) (if (>= y1 h) 1 0)))]
                    :done? #(>= % h)
                    :progress #(progress (/ % h))
                    :finish (fn [_] (done out))})))

(defn- file-name
  "A download name for the map called `map-name`: letters, digits, `.`, `_`
  and `-` kept, the rest turned to `-`, ending in .txt."
  [map-name]
  (let [base (-> (str map-name) (.replace #"\.txt$" "") (.replace #"[^A-Za-z0-9._-]+" "-"))]
    (str (if (seq base) base "map") ".txt")))

(defn- save-file!
  "Hands `data` (a string or bytes) to the browser as a download called `file`."
  [data file]
  (let [blob (js/Blob. #js [data] #js {:type "text/plain"})
        url (js/URL.createObjectURL blob)
        ^js a (js/document.createElement "a")]
    (set! (.-href a) url)
    (set! (.-download a) file)
    (.append js/document.body a)
    (.click a)
    (.remove a)
    (js/setTimeout #(js/URL.revokeObjectURL url) 10000)))

(defn download-map!
  "Saves the current map, edits included, as a text file: the text it was
  loaded from while unedited (no work on a big map; it loads as the same
  map), else `mapText` of `debug-state`, written as bytes across tasks
  (`map-bytes!`), with the working line meanwhile."
  []
  (let [s @app
        file (file-name (:map-name s))
        g (:grid s)]
    (if-not (or (:edited? s) (nil? (:map-text s)))
      (save-file! (:map-text s) file)
      (map-bytes! g
                  (fn [p] (when (> (:height g) (piece-rows g))
                            (core/show-status! (str "Working: writing " (url/quoted file) " (" (js/Math.round (* 100 p)) "%)"))))
                  (fn [out] (core/show-status! nil) (save-file! out file))))))

(def parse-cells
  "The most cells one task of a map's parse reads (64 rows of a 4096-wide
  map; fewer when 8 ms are up first): a bound on a task's work that does
  not depend on the machine's speed."
  262144)

(defn load-file!
  "Loads map text `text` of the file called `name`: parsed in slices across
  frames (16 rows at a time, as many as fit in 8 ms and `parse-cells`, then
  the browser draws a frame), with a working line where it takes longer than a slice, then
  loaded as raycaster.state/load-grid; a parse error goes to the error line
  and the current map stays."
  [name text]
  (let [fail (fn [e] (core/show-status! nil) (swap! app assoc :error (ex-message e)))]
    (try
      (let [job (timed! :parse-start #(grid/parser text name))
            w (max 1 (:width job))
            ;; rows a step reads: 16, fewer where 16 would pass `parse-cells`
            rows (max 1 (min 16 (js/Math.floor (/ parse-cells w))))]
      (tasks/slices! {:init job
                      :step #(grid/parse-rows % rows)
                      :done? grid/parse-done?
                      :budget-ms 8
                      :max-steps (max 1 (js/Math.floor (/ parse-cells (* rows w))))
                      :work [:parse-cells (fn [a b] (* (- (:y b) (:y a)) w))]
                      :progress (fn [job]
                                  (core/show-status! (str "Working: reading " (url/quoted name) " ("
                                                          (js/Math.round (* 100 (grid/parse-progress job))) "%)")))
                      :finish (fn [job]
                                (let [g (grid/parse-result job)]
                                  (core/show-status! nil)
                                  (timed! :load-grid #(swap! app state/load-grid name text g))))
                      :fail fail}))
      (catch :default e (fail e)))))
