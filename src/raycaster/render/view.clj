(ns raycaster.render.view
  "Macros for raycaster.render.view: the floor pass's pixel write, inline
  in each of its loops, and the walls pass's run of one pixel down a
  column.")

(defmacro put-pair!
  "Writes floor pixel `pf` at index `i-floor` and ceiling pixel `pc` at
  `i-ceiling` of the Int32Array `all`, fogged `a` of 256 towards the fog
  lanes `arb` `ag` (premultiplied by `a`; see `blend`). A macro, not a
  function: its arguments are the loop's own locals and expressions, so
  the optimiser sees no fresh variables to share with the loop's floats
  (the same reason as raycaster.cast's `hit!`); a function here made the
  floor pass measurably slower (bench/frame_compare.js)."
  [all i-floor i-ceiling pf pc a arb ag]
  `(if (> ~a 0)
     (do (aset ~all ~i-floor (blend ~pf ~a ~arb ~ag))
         (aset ~all ~i-ceiling (blend ~pc ~a ~arb ~ag)))
     (do (aset ~all ~i-floor ~pf)
         (aset ~all ~i-ceiling ~pc))))

(defmacro fill-column!
  "Writes pixel `p` (evaluated once) at indices `i0`, `i0` + `w`, ... below
  `end` of the Int32Array `all`: a run of rows of one screen column."
  [all i0 end w p]
  `(let [p# ~p]
     (loop [i# ~i0]
       (when (< i# ~end)
         (aset ~all i# p#)
         (recur (+ i# ~w))))))
