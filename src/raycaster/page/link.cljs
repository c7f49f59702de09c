(ns raycaster.page.link
  "The page's link: the view in the URL fragment (raycaster.url), read when
  the page starts or the fragment changes, written back as the view
  changes; a map that is not built in travels in it, compressed off the
  frame (raycaster.share); a link's problems are named in the error line
  until the view changes."
  (:require [raycaster.grid :as grid]
            [raycaster.maps :as maps]
            [raycaster.page.core :refer [app counted! timed!]]
            [raycaster.page.failing :as failing]
            [raycaster.page.files :as files]
            [raycaster.share :as share]
            [raycaster.state :as state]
            [raycaster.url :as url]))

;; the URL writer (`write-url!`): the fragment written, when, whether a map
;; link is still being restored, a link message, the map's encoding
(defonce url-writer (atom {:fragment nil :url-ts nil :restoring? false :link-msg nil :map-enc nil}))

(defn- family-map-text
  "The map text of a stability family's case called `label` (\"edge-origin
  #8\", as the failing-ray search names them), or nil: links written before
  maps travelled in the fragment name the case, not the map."
  [label]
  ;; bounded quantifiers: on a long label an unbounded `\S+` backtracks once per
  ;; character, and Firefox's regexp engine gives up ("too much recursion")
  (when-let [[_ family i] (re-matches #"([A-Za-z0-9-]{1,40}) #(\d{1,9})" (str label))]
    (when-let [f (some #(when (= family (:name %)) %) (failing/stability-families))]
      (when-let [c (get (:cases f) (js/parseInt i 10))]
        (grid/to-text (:grid c))))))

(defn- link-key
  "What a link message is about: the view as the fragment spells it and the
  map; once it changes, the message is stale."
  [s]
  [(url/fragment s) (:grid s)])

(defn- apply-url!
  "Sets the state to the view fragment `hash` names, over the defaults
  (`opts` as for raycaster.url/restore); a bad part of it keeps its default
  and is named in the error line until the view changes."
  [hash opts]
  (let [{s :state :keys [problems]} (url/restore (state/initial-state) hash url/fields
                                                 (assoc opts :resolve-map family-map-text))
        msg (url/message problems)]
    (reset! app (cond-> s msg (assoc :error msg)))
    (swap! url-writer assoc :fragment (subs hash 1) :restoring? false
           :link-msg (when msg {:msg msg :key (link-key s)}))))

(defn from-url!
  "Sets the state to the view URL fragment `hash` (with its #) names. A map
  carried in the fragment (raycaster.share) decodes asynchronously: until
  it is there the page draws the defaults and writes no link (it would
  overwrite this one)."
  [hash]
  (let [data (url/map-data hash)]
    (cond
      (nil? data) (apply-url! hash {})
      (not (share/supported?))
      (apply-url! hash {:map-problem "this browser cannot decompress a map (no CompressionStream)"})
      :else
      (do (when (nil? @app) (reset! app (state/initial-state)))
          (swap! url-writer assoc :restoring? true)
          (-> (share/decode data)
              (.then (fn [text] (apply-url! hash {:map-text text}))
                     (fn [e] (apply-url! hash {:map-problem (ex-message e)}))))))))

(defn- needs-map-data?
  "True when the map of `s` is not a built-in one as it stands (uploaded,
  edited, a stability family's): a link must carry it."
  [s]
  (or (:edited? s) (nil? (maps/text (:map-name s)))))

(defn- encode-map!
  "Starts encoding the map of `s` for a link (raycaster.share, off the
  frame); when done, `:map-enc` of `url-writer` holds it for that grid, or
  `:too-big` and the page says so. An edited map goes to the compressor
  `piece-rows` rows a task as they are written (raycaster.grid/rows-bytes):
  no whole copy of its text, and nothing past the link's limit."
  [s]
  (let [g (:grid s)
        h (:height g)
        n (files/piece-rows g)]
    (swap! url-writer assoc :map-enc {:grid g :data :pending})
    (-> (if (or (:edited? s) (nil? (:map-text s)))
          (share/encode-pieces (fn [y] (when (< y h)
                                         (let [^js b (timed! :map-rows #(grid/rows-bytes g y (+ y n)))]
                                           (counted! :map-bytes (.-length b))
                                           [b (+ y n)])))
                               share/max-link-chars)
          (share/encode (:map-text s) share/max-link-chars))
        (.then (fn [data]
                 (let [too-big? (or (nil? data) (> (count data) share/max-link-chars))]
                   (swap! url-writer assoc :map-enc {:grid g :data (if too-big? :too-big data)})
                   (when (and too-big? (identical? g (:grid @app)))
                     (swap! app assoc :error
                            (str "This map is too big for a link (more than " share/max-link-chars
                                 " characters compressed, all a link carries): the link keeps the settings, not"
                                 " the map. Use Download map to share it."))))))
        (.catch (fn [e]
                  (swap! url-writer assoc :map-enc {:grid g :data :too-big})
                  (js/console.error e))))))

(defn- map-data-for
  "The map data the link of `s` carries: nil for a built-in map, the
  encoded text, `:too-big`, or `:pending` while it is being encoded (the
  link is then written on a later frame)."
  [s]
  (let [{:keys [grid data]} (:map-enc @url-writer)]
    (cond
      (not (needs-map-data? s)) nil
      (not (share/supported?)) :too-big
      (identical? grid (:grid s)) data
      (= :pending data) :pending
      :else (do (encode-map! s) :pending))))

(defn write-url!
  "Keeps the URL fragment showing the view of `s` (at most every 250 ms of
  frame time `ts`, only when it changed, replacing the history entry), so a
  reload comes back to it and the address bar shares it; a map that is not
  built in goes with it (compressed, see `map-data-for`). A link message
  clears once the view it was about has changed."
  [s ts]
  (let [{:keys [fragment url-ts restoring? link-msg]} @url-writer]
    (when (and (not restoring?) (>= (- ts (or url-ts 0)) 250))
      (swap! url-writer assoc :url-ts ts)
      (when link-msg
        (when (or (not= (:msg link-msg) (:error s)) (not= (:key link-msg) (link-key s)))
          (when (= (:msg link-msg) (:error s)) (swap! app state/clear-error))
          (swap! url-writer dissoc :link-msg)))
      (let [data (map-data-for s)]
        (when-not (= :pending data)
          (let [f (url/fragment s url/fields {:map-data data})]
            (when (not= f fragment)
              (swap! url-writer assoc :fragment f)
              (js/history.replaceState nil "" (str "#" f)))))))))
