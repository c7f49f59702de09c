// What the bench's drivers share: for bench/frame_compare.js and
// bench/walk_compare.js their options, git, and the one-JVM advanced build
// of a Node bundle that holds an earlier commit's code (copied under
// raycaster.before.*) beside the tree's; for bench/run.js and
// bench/plain_probe.js `snake`, the bench page's results as the JSON files
// keep them.
'use strict';
const fs = require('fs');
const path = require('path');
const { execFileSync, spawnSync } = require('child_process');

const root = path.join(__dirname, '..');

/** The options of `argv` as `opt(name, default)`, and the checked numeric
 *  ones every comparison takes: `{opt, reps, rounds, clock}`; exits 2 with a
 *  one-line error naming the option on a bad value. */
function options(tool, argv, defaults) {
  const opt = (name, dflt) => {
    const i = argv.indexOf(`--${name}`);
    return i >= 0 ? argv[i + 1] : dflt;
  };
  const fail = (msg) => { console.error(`${tool}: ${msg}`); process.exit(2); };
  const clock = opt('clock', 'cpu');
  if (!['cpu', 'wall'].includes(clock)) fail(`--clock must be cpu or wall, got ${clock}`);
  const ints = {};
  for (const k of ['reps', 'rounds', ...(defaults.extra || [])]) {
    const v = Number(opt(k, defaults[k]));
    if (!Number.isInteger(v) || v < 1) fail(`--${k} must be a positive integer, got ${opt(k)}`);
    ints[k] = v;
  }
  return { opt, clock, ...ints };
}

const git = (...a) => execFileSync('git', a, { cwd: root, encoding: 'utf8' });

/** This tree's commit, `+dirty` when src/ has changes. */
const head = () => git('rev-parse', '--short', 'HEAD').trim() + (git('status', '--porcelain', 'src').trim() ? '+dirty' : '');

/** Compiles `inputs` (folders) into the advanced Node bundle `output`
 *  (out/<name>/<name>.js), `extraPaths` on the JVM's classpath too (the
 *  old code's macros); throws when the compiler fails or warns. */
function buildBundle(tool, name, inputs, extraPaths = []) {
  const form = `(require 'cljs.build.api)
(cljs.build.api/build (cljs.build.api/inputs ${inputs.map((i) => JSON.stringify(i)).join(' ')})
  {:target :nodejs :optimizations :advanced
   :output-to "out/${name}/${name}.js" :output-dir "out/${name}/build"
   :infer-externs true :closure-defines {'goog.DEBUG false}})`;
  const sdeps = `{:aliases {:compare-before {:extra-paths ${JSON.stringify(extraPaths)}}}}`;
  const r = spawnSync(path.join(root, 'bin', 'clj'), ['-Sdeps', sdeps, '-M:test:bench:compare-before', '-e', form],
                      { cwd: root, stdio: ['ignore', 'inherit', 'pipe'], encoding: 'utf8' });
  const err = (r.stderr || '').split('\n').filter((l) => !/^SLF4J:/.test(l)).join('\n');
  process.stderr.write(err);
  if (r.status !== 0) throw new Error(`${tool}: build failed (exit ${r.status})`);
  if (/^WARNING:/m.test(err)) throw new Error(`${tool}: the compiler printed warnings`);
  return path.join(root, 'out', name, `${name}.js`);
}

/** Runs `run()` (a comparison's bundle), stamps its result with `before`,
 *  this tree's commit, Node's version and the seconds it took, and writes it
 *  to bench/results/<name>.json (or to `file`); returns [result, file]. */
function runAndSave(name, before, run, file = path.join(root, 'bench', 'results', `${name}.json`)) {
  const t0 = Date.now();
  const res = run();
  res.before = before;
  res.after = head();
  res.node = process.version;
  res.seconds = (Date.now() - t0) / 1000;
  fs.writeFileSync(file, JSON.stringify(res, null, 2) + '\n');
  return [res, file];
}

/** Hyphenated keys (from clj->js) to snake_case, recursively. */
function snake(v) {
  if (Array.isArray(v)) return v.map(snake);
  if (v && typeof v === 'object') {
    return Object.fromEntries(Object.entries(v).map(([k, x]) => [k.replace(/-/g, '_'), snake(x)]));
  }
  return v;
}

/** Quartiles of the samples `xs`: {median, q1, q3, min, max, n}, the bench's
 *  summary of a figure. */
function summary(xs) {
  const s = [...xs].sort((a, b) => a - b);
  const q = (p) => { const i = p * (s.length - 1), lo = Math.floor(i), hi = Math.ceil(i);
                     return s[lo] + (i - lo) * (s[hi] - s[lo]); };
  return { median: q(0.5), q1: q(0.25), q3: q(0.75), min: s[0], max: s[s.length - 1], n: s.length };
}

module.exports = { root, options, git, head, buildBundle, runAndSave, snake, summary };
