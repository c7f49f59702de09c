(ns raycaster.things
  "The things (sprites) that stand in a map's cells, by kind: a thing's
  kind is its letter's char code (raycaster.grid: `a`-`z` in an otherwise
  empty cell).")

(defn blocks?
  "True when a thing of kind `code` (its letter's char code) blocks
  movement: a pillar `p` and a barrel `b` do, a lamp `l` and a plant `t`
  (and every other letter) do not."
  [code]
  (or (== code 112) (== code 98))) ; p b
