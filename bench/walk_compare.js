// `node bench/walk_compare.js`: the casting walks of an earlier commit against
// the working tree's registry walks, in one Node process (V8, as in
// Chromium): the bench's scenes, same rays, alternating rounds. The earlier
// src/raycaster/cast.cljs and its macros (cast.clj) at --before are copied
// under the namespace raycaster.before.cast, and
// bench/walk-compare/raycaster/walk_compare.cljs drives both; every ray's
// result must agree (length, cell, side, steps). Writes
// bench/results/walk-compare.json; `npm run bench -- --report-only` shows it
// in docs/bench.md.
//
//   node bench/walk_compare.js [--before REV] [--reps 3] [--rounds 9]
//                              [--clock cpu|wall] [--no-build]
//
// --clock cpu (the default) times with the process's CPU time, so that the
// time a loaded machine keeps this process waiting for a core is not counted.
//
// The default --before is the last commit before the method registry
// (issue 16): one namespace with a four-way `case` per ray.
'use strict';
const fs = require('fs');
const path = require('path');
const { root, options, git, buildBundle, runAndSave } = require('./compare');

const out = path.join(root, 'out', 'walk-compare');
const args = process.argv.slice(2);
const { opt, reps: REPS, rounds: ROUNDS, clock: CLOCK } = options('walk_compare', args, { reps: 3, rounds: 9 });
const BEFORE = opt('before', '3b66954');
/** Copies cast.cljs and cast.clj at BEFORE into out/walk-compare/src as raycaster.before.cast. */
function copyBefore() {
  const files = ['src/raycaster/cast.cljs', 'src/raycaster/cast.clj'];
  const dir = path.join(out, 'src', 'raycaster', 'before');
  fs.rmSync(path.join(out, 'src'), { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  for (const f of files) {
    let text;
    try { text = git('show', `${BEFORE}:${f}`); } catch (e) {
      throw new Error(`walk_compare: ${f} does not exist at ${BEFORE} (--before must be a commit before the registry)`);
    }
    fs.writeFileSync(path.join(dir, path.basename(f)), text.replace(/\braycaster\.cast\b/g, 'raycaster.before.cast'));
  }
  return files;
}

function main() {
  if (!args.includes('--no-build')) {
    const files = copyBefore();
    console.log(`walk_compare: before = ${BEFORE} (${files.join(', ')}); building ...`);
    // the old macros (raycaster/before/cast.clj) must be on the JVM's classpath
    buildBundle('walk_compare', 'walk-compare', ['bench/walk-compare', 'out/walk-compare/src'], ['out/walk-compare/src']);
  }
  const { run } = require(path.join(out, 'walk-compare.js'));
  const [res, file] = runAndSave('walk-compare', BEFORE, () => run(REPS, ROUNDS, CLOCK, Infinity));
  console.log(`${res.views} views x ${res.rays} rays x ${REPS} reps, ${ROUNDS} rounds; ${CLOCK} ns per ray, median over rounds; ratio = median of new/old per round`);
  console.log('method          old ns   new ns   ratio');
  let bad = 0;
  for (const m of res.methods) {
    console.log(`${m.method.padEnd(14)} ${m['old-ns'].toFixed(1).padStart(7)} ${m['new-ns'].toFixed(1).padStart(8)} ${m.ratio.toFixed(3).padStart(7)}`);
    if (m['differing-rays'] !== 0) { bad++; console.log(`${m.method}: ${m['differing-rays']} rays differ between old and new`); }
  }
  console.log(`wrote ${path.relative(root, file)} (${res.seconds.toFixed(1)} s)`);
  if (bad) process.exit(1);
}

main();
