// What the page checks (e2e/product.js) and the benchmark's durations
// (bench/durations.js) share: the gaps between animation frames while the
// page works, and the big random maps they load. The checks print the gaps;
// only the benchmark reports them as figures.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');

/** Starts recording, in `page`, the longest gap between two animation
 *  frames (ms), when it ended and the moments `markGap` names. */
const watchGaps = (page) => page.evaluate(() => {
  const t0 = performance.now();
  window.__gaps = { max: 0, at: 0, on: true, t0, marks: [] };
  let last = t0;
  const f = (t) => {
    const g = window.__gaps;
    if (t - last > g.max) { g.max = t - last; g.at = t - t0; }
    last = t; if (g.on) requestAnimationFrame(f);
  };
  requestAnimationFrame(f);
});

/** Names the moment now in the recording of `watchGaps`. */
const markGap = (page, name) => page.evaluate((n) => {
  window.__gaps.marks.push(`${n} ${(performance.now() - window.__gaps.t0).toFixed(0)}`);
}, name);

/** Stops the recording: {gap, at, marks, frame}, the longest gap (ms), when
 *  it ended (ms after the start), the marks, and the longest of the page's
 *  own last 60 frames (raycaster.main/frame_times, ms). */
const stopGaps = (page) => page.evaluate(() => {
  const g = window.__gaps; g.on = false;
  return { gap: g.max, at: g.at, marks: g.marks, frame: Math.max(...raycaster.main.frame_times().slice(-60)) };
});

/** One line of a recording of `stopGaps`, for printing. */
const gapText = (label, v) => `${label}: longest frame gap ${v.gap.toFixed(0)} ms, ending ${v.at.toFixed(0)} ms in` +
  `${v.marks.length ? ` (${v.marks.join(', ')})` : ''}; longest page frame then ${v.frame.toFixed(0)} ms`;

/** Writes an `n` x `n` map with a wall border and walls at random (a share
 *  `p` of the cells, a fixed `seed`) to a temporary file called `name`;
 *  returns its path (its folder is the caller's to remove). */
function randomMapFile(name, n, p, seed) {
  const rnd = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };
  const rows = [];
  for (let y = 0; y < n; y++) {
    const r = new Array(n);
    for (let x = 0; x < n; x++) r[x] = (x === 0 || y === 0 || x === n - 1 || y === n - 1 || rnd() < p) ? '#' : '.';
    rows.push(r.join(''));
  }
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-map-'));
  const file = path.join(dir, name);
  fs.writeFileSync(file, rows.join('\n') + '\n');
  return file;
}

module.exports = { watchGaps, markGap, stopGaps, gapText, randomMapFile };
