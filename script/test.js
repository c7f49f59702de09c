// `npm test`: checks the test suite list, compiles the Node, Karma, page
// and CLI builds in one JVM, checks shadow-cljs.edn statically (in a JVM of
// its own, beside the Node and Karma unit tests), then runs the
// Node unit tests, the Karma unit tests and the end-to-end page checks (each
// in headless Chromium and headless Firefox; TEST_BROWSERS=chromium or
// firefox for one), the `npm run dev` check and the CLI checks. Every stage runs
// even when an earlier one failed (unless it has nothing to run), then one
// summary line; exits non-zero on any failure.
//
// Quiet by default: a stage's own output is shown only when it fails.
// TEST_VERBOSE=1 shows everything. TEST_STAGES=node,karma (any of suite,
// shadow, build, node, karma, e2e, dev, cli) runs a subset, e.g. to skip the e2e stage;
// TEST_BROWSERS=chromium (or firefox) runs the Karma and e2e stages in one engine.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, spawnSync } = require('child_process');
const { build } = require('./build');
const { engines } = require('./browser');

const root = path.join(__dirname, '..');
const verbose = !!process.env.TEST_VERBOSE;
const only = process.env.TEST_STAGES ? new Set(process.env.TEST_STAGES.split(',')) : null;
const STAGE_TIMEOUT_MS = 10 * 60 * 1000;
const t0 = Date.now();
let browserEngines;
try { browserEngines = engines(); } catch (e) { console.error(`npm test: ${e.message}`); process.exit(2); }

const secs = (ms) => `${(ms / 1000).toFixed(1)} s`;
const say = (s) => console.log(`npm test: ${s}`);
const indent = (s) => s.replace(/\s+$/, '').replace(/^/gm, '    ');

/** Runs a command from the repository root; returns {status, out, ms}. */
function run(cmd, args, env = {}) {
  const start = Date.now();
  const r = spawnSync(cmd, args, {
    cwd: root, encoding: 'utf8', timeout: STAGE_TIMEOUT_MS, maxBuffer: 256 * 1024 * 1024,
    env: { ...process.env, ...env },
  });
  const out = (r.stdout || '') + (r.stderr || '') +
    (r.error ? `\n${r.error.code === 'ETIMEDOUT' ? `timed out after ${secs(STAGE_TIMEOUT_MS)}` : r.error.message}\n` : '');
  return { status: r.error ? 1 : r.status, out, ms: Date.now() - start };
}

/** Starts `cmd args` in the background, its output and then its exit
 *  status written to files (nothing to drain while this script blocks in a
 *  spawnSync); `finishJob` waits for it. */
function startJob(cmd, args) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-test-job-'));
  spawn('sh', ['-c', '"$@" > "$J/out" 2>&1; echo $? > "$J/status.tmp" && mv "$J/status.tmp" "$J/status"', 'sh', cmd, ...args],
        { cwd: root, stdio: 'ignore', env: { ...process.env, J: dir } });
  return { dir, start: Date.now() };
}

/** Waits (synchronously, at most the stage timeout) for a `startJob` job:
 *  the same result as `run`, its time counted from the start. */
function finishJob(job) {
  const status = path.join(job.dir, 'status');
  const nap = new Int32Array(new SharedArrayBuffer(4));
  while (!fs.existsSync(status) && Date.now() - job.start < STAGE_TIMEOUT_MS) Atomics.wait(nap, 0, 0, 100);
  const done = fs.existsSync(status);
  const out = fs.readFileSync(path.join(job.dir, 'out'), 'utf8') +
    (done ? '' : `\ntimed out after ${secs(STAGE_TIMEOUT_MS)}\n`);
  const code = done ? Number(fs.readFileSync(status, 'utf8').trim()) : 1;
  fs.rmSync(job.dir, { recursive: true, force: true });
  return { status: code, out, ms: Date.now() - job.start };
}

/** key=value pairs of every line of `out` starting with `tag`. */
function machineLines(out, tag) {
  return out.split('\n').filter((l) => l.startsWith(tag + ' ')).map((l) => {
    const kv = {};
    for (const [, k, v] of l.matchAll(/(\w+)=(\S+)/g)) kv[k] = Number.isNaN(Number(v)) ? v : Number(v);
    return kv;
  });
}

/** key=value pairs of the last line of `out` starting with `tag`, or null. */
function machineLine(out, tag) {
  const all = machineLines(out, tag);
  return all.length ? all[all.length - 1] : null;
}

/** For stages that run in each engine: the engine's line of `out`, for each
 *  engine TEST_BROWSERS names (null where it printed none). */
function perEngine(out, tag) {
  const lines = machineLines(out, tag);
  return browserEngines.map((engine) => ({ engine, kv: lines.find((kv) => kv.engine === engine) || null }));
}

// ---------------------------------------------------------------------------
// The suite list: test/raycaster/test_suite.cljs must name every namespace
// under test/raycaster whose name ends in -test (cljs cannot discover them).

function nsName(text) {
  const m = /^\s*\(ns\s+([^\s()\[\]]+)/m.exec(text);
  return m && m[1];
}

function checkSuite() {
  const dir = path.join(root, 'test', 'raycaster');
  const files = [];
  const walk = (d) => {
    for (const e of fs.readdirSync(d, { withFileTypes: true })) {
      const p = path.join(d, e.name);
      if (e.isDirectory()) walk(p);
      else if (/\.clj[cs]$/.test(e.name)) files.push(p);
    }
  };
  walk(dir);
  const testNs = new Map(); // ns -> file
  for (const f of files) {
    const ns = nsName(fs.readFileSync(f, 'utf8'));
    if (ns && /-test$/.test(ns)) testNs.set(ns, path.relative(root, f));
  }
  const suiteFile = path.join(dir, 'test_suite.cljs');
  const text = fs.readFileSync(suiteFile, 'utf8');
  const nsForm = text.slice(text.indexOf('(ns '), text.indexOf('(def namespaces'));
  const required = new Set([...nsForm.matchAll(/\[\s*([\w.-]+-test)\b/g)].map((m) => m[1]));
  const defIdx = text.indexOf('(def namespaces');
  const listed = new Set(defIdx < 0 ? [] :
    [...text.slice(defIdx, text.indexOf(']', defIdx)).matchAll(/\b(raycaster\.[\w.-]+-test)\b/g)].map((m) => m[1]));
  const problems = [];
  for (const [ns, f] of testNs) {
    if (!required.has(ns)) problems.push(`${ns} (${f}) is not required by raycaster.test-suite`);
    if (!listed.has(ns)) problems.push(`${ns} (${f}) is not in raycaster.test-suite/namespaces`);
  }
  for (const ns of new Set([...required, ...listed])) {
    if (!testNs.has(ns)) problems.push(`raycaster.test-suite names ${ns}, but no file under test/raycaster declares it`);
  }
  return { count: testNs.size, problems };
}

// ---------------------------------------------------------------------------

const stages = [];
const want = (name) => !only || only.has(name);
const record = (name, ok, summary, extra = {}) => { stages.push({ name, ok, summary, ...extra }); return ok; };

function stage(name, n, total, label) { say(`[${n}/${total}] ${label} ...`); }

function showFailure(out) { if (out.trim()) console.log(indent(out)); }

const TOTAL = 8;
let built = { test: false, app: false, cli: false };

if (want('suite')) {
  stage('suite', 1, TOTAL, 'checking test/raycaster/test_suite.cljs lists every *-test namespace');
  const { count, problems } = checkSuite();
  if (problems.length) {
    console.log(indent('ERROR: the suite list is out of date; add these to test/raycaster/test_suite.cljs\n' +
                       '(both the :require and `namespaces`):\n' + problems.map((p) => '  ' + p).join('\n')));
    record('suite', false, `suite list out of date (${problems.length} problem${problems.length > 1 ? 's' : ''})`);
  } else {
    say(`      ${count} test namespaces, all listed`);
    record('suite', true, `${count} namespaces`);
  }
}

function finishShadow() {
  if (!shadowJob) return;
  const r = finishJob(shadowJob);
  shadowJob = null;
  const kv = machineLine(r.out, 'SHADOW');
  const ok = r.status === 0 && kv && kv.problems === 0;
  say(`[2/${TOTAL}] shadow-cljs.edn check ...`);
  if (verbose || !ok) showFailure(r.out.split('\n').filter((l) => !/^SLF4J:/.test(l)).join('\n'));
  say(`      ${ok ? 'ok' : 'FAILED'} in ${secs(r.ms)} (beside the unit tests): ${kv ? `${kv.checks} checks, ${kv.problems} problems` : 'no SHADOW line'}`);
  record('shadow', ok, `shadow-cljs.edn ${ok ? 'ok' : 'has problems'}`);
}

// true once this run's build wrote out/infer-warnings.edn (script/build.clj)
let buildRecorded = false;
// the builds the selected stages need (one unit-test bundle, out/test.js,
// serves Node and the browsers)
const names = !want('build') ? [] : ['test', 'app', 'cli'].filter((b) =>
  ({ test: ['node', 'karma'], app: ['e2e'], cli: ['cli'] })[b].some(want));
if (names.length) {
  stage('build', 3, TOTAL, `compiling ${names.join(', ')} (one JVM)`);
  const start = Date.now();
  // build() echoes the compiler's stderr; keep it unless the build fails
  const write = process.stderr.write;
  let captured = '';
  if (!verbose) process.stderr.write = (s) => { captured += s; return true; };
  let ok = false;
  try {
    build(names);
    ok = true;
  } catch (e) {
    process.stderr.write = write;
    showFailure(captured);
    console.log(indent(e.message));
    // warnings alone still produce fresh output: run the tests on it, but fail
    if (/printed warnings/.test(e.message)) { for (const b of names) built[b] = true; buildRecorded = true; }
    record('build', false, /printed warnings/.test(e.message) ? 'build printed warnings' : 'build failed');
  }
  process.stderr.write = write;
  if (ok) {
    for (const b of names) built[b] = true;
    buildRecorded = true;
    const times = [...captured.matchAll(/build (\S+): done in ([\d.]+) s/g)].map((m) => `${m[1]} ${m[2]} s`);
    say(`      built in ${secs(Date.now() - start)} (${times.join(', ')})`);
    record('build', true, `built in ${secs(Date.now() - start)}`);
  }
} else if (want('node') || want('karma') || want('e2e')) {
  say(`[3/${TOTAL}] build skipped (TEST_STAGES)`);
  built = { test: true, app: true, cli: true };
}
// the shadow check's JVM runs beside the Node and Karma stages (each works on
// about one core; no test there is timed); its result is reported before the
// page checks, which run alone
let shadowJob = null;
if (want('shadow')) {
  stage('shadow', 2, TOTAL, 'checking shadow-cljs.edn against deps.edn and the sources (script/check_shadow.clj), beside the unit tests');
  // after a build, the files it compiled come with their inference warnings
  // in its record (script/build.clj); the check analyses only the others
  const record = buildRecorded ? ['--built', 'out/infer-warnings.edn'] : [];
  shadowJob = startJob(path.join(root, 'bin', 'clj'), ['-M:test', 'script/check_shadow.clj', ...record]);
}

let nodeCounts = null;
if (want('node')) {
  stage('node', 4, TOTAL, 'Node unit tests (out/test.js, script/node-tests.js)');
  if (!built.test) record('node', false, 'node not run (build failed)');
  else {
    const r = run(process.execPath, ['script/node-tests.js']);
    const kv = machineLine(r.out, 'TESTS');
    nodeCounts = kv;
    const ok = r.status === 0 && kv && kv.fail === 0 && kv.error === 0;
    if (verbose || !ok) showFailure(r.out);
    const counts = kv ? `${kv.ran} tests/${kv.assertions} assertions` : 'no TESTS line';
    const bad = kv && (kv.fail || kv.error) ? `, ${kv.fail} failed, ${kv.error} errors` : '';
    say(`      ${ok ? 'ok' : 'FAILED'} in ${secs(r.ms)}: ${counts}${bad}${r.status !== 0 && ok ? '' : ''}`);
    record('node', ok, `node ${counts}${ok ? ' ok' : bad || ` exit ${r.status}`}`, { ms: r.ms });
  }
}

if (want('karma')) {
  stage('karma', 5, TOTAL, `Karma unit tests (headless ${browserEngines.join(' and ')})`);
  if (!built.test) record('karma', false, 'karma not run (build failed)');
  else {
    const r = run(process.execPath, [path.join('node_modules', 'karma', 'bin', 'karma'), 'start', 'karma.conf.js']);
    const rows = perEngine(r.out, 'KARMA');
    let allOk = r.status === 0;
    const parts = rows.map(({ engine, kv }) => {
      let ok = !!kv && kv.failed === 0 && kv.errors === 0 && kv.ran > 0;
      let note = '';
      if (ok && nodeCounts && kv.ran !== nodeCounts.ran) { ok = false; note = `, but Node ran ${nodeCounts.ran}`; }
      allOk = allOk && ok;
      const counts = kv ? `${kv.ran} tests/${typeof kv.assertions === 'number' ? kv.assertions : 'unreported'} assertions` : 'no KARMA line';
      const bad = kv && (kv.failed || kv.errors) ? `, ${kv.failed} failed, ${kv.errors} errors` : '';
      return { engine, kv, ok, text: `${engine} ${counts}${bad}${note}` };
    });
    if (verbose || !allOk) showFailure(r.out);
    say(`      ${allOk ? 'ok' : 'FAILED'} in ${secs(r.ms)}: ${parts.map((x) => x.text).join('; ')}`);
    const ran = [...new Set(parts.map((x) => (x.kv ? x.kv.ran : '?')))].join('/');
    record('karma', allOk, `karma ${ran}${allOk ? ' ok' : ` FAILED in ${parts.filter((x) => !x.ok).map((x) => x.engine).join(', ') || `exit ${r.status}`}`}` +
           ` (${browserEngines.join(', ')})`, { ms: r.ms });
  }
}

finishShadow();

if (want('e2e')) {
  stage('e2e', 6, TOTAL, `end-to-end page checks (e2e/page.test.js, ${browserEngines.join(' and ')})`);
  if (!built.app) record('e2e', false, 'e2e not run (build failed)');
  else {
    const r = run(process.execPath, ['e2e/page.test.js']);
    const rows = perEngine(r.out, 'E2E');
    const okOf = (kv) => !!kv && kv.failed === 0 && kv.ran > 0;
    const allOk = r.status === 0 && rows.every(({ kv }) => okOf(kv));
    if (verbose || !allOk) showFailure(r.out);
    const parts = rows.map(({ engine, kv }) => `${engine} ${kv ? `${kv.passed}/${kv.ran} checks` : 'no E2E line'}` +
      (kv ? ` (512 rays at 1024x512: ${kv.fps} fps, HUD ${kv.hud_ms} ms/frame)` : ''));
    say(`      ${allOk ? 'ok' : 'FAILED'} in ${secs(r.ms)}: ${parts.join('; ')}`);
    const summary = rows.map(({ engine, kv }) => `${engine} ${kv ? kv.passed : 0}${okOf(kv) ? '' : `/${kv ? kv.ran : '?'}`}`).join(', ');
    record('e2e', allOk, `e2e ${summary}${allOk ? ' ok' : ' FAILED'}`, { ms: r.ms });
    // the Lab panel (e2e/lab.test.js): its own line and record
    const l = run(process.execPath, ['e2e/lab.test.js']);
    const lk = machineLine(l.out, 'LAB');
    const lok = l.status === 0 && lk && lk.failed === 0 && lk.ran > 0;
    if (verbose || !lok) showFailure(l.out);
    say(`      lab ${lok ? 'ok' : 'FAILED'} in ${secs(l.ms)}: ${lk ? `${lk.passed}/${lk.ran} checks` : 'no LAB line'}` +
        (lk ? ` (quick form ${lk.quick_s} s, largest frame gap ${lk.max_gap_ms} ms)` : ''));
    record('e2e', lok, `lab ${lk ? lk.passed : 0}${lok ? ' ok' : `/${lk ? lk.ran : '?'}, ${lk ? lk.failed : '?'} failed`}`, { ms: l.ms });
  }
}

if (want('dev')) {
  stage('dev', 7, TOTAL, 'npm run dev: edit, reload, error overlay, recovery (e2e/dev.test.js)');
  const r = run(process.execPath, ['e2e/dev.test.js']);
  const kv = machineLine(r.out, 'DEV');
  const ok = r.status === 0 && kv && kv.failed === 0 && kv.ran > 0;
  if (verbose || !ok) showFailure(r.out);
  say(`      ${ok ? 'ok' : 'FAILED'} in ${secs(r.ms)}: ${kv ? `${kv.passed}/${kv.ran} checks` : 'no DEV line'}` +
      `${kv && kv.rebuild_ms ? ` (edit to reloaded page: ${kv.rebuild_ms} ms)` : ''}`);
  record('dev', ok, `dev ${kv ? kv.passed : 0}${ok ? ' ok' : `/${kv ? kv.ran : '?'}, ${kv ? kv.failed : '?'} failed`}`, { ms: r.ms });
}

if (want('cli')) {
  stage('cli', 8, TOTAL, 'command-line checks (e2e/cli.test.js)');
  if (!built.cli) record('cli', false, 'cli not run (build failed)');
  else {
    const r = run(process.execPath, ['e2e/cli.test.js']);
    const kv = machineLine(r.out, 'TESTS');
    const ok = r.status === 0 && kv && kv.fail === 0 && kv.ran > 0;
    if (verbose || !ok) showFailure(r.out);
    say(`      ${ok ? 'ok' : 'FAILED'} in ${secs(r.ms)}: ${kv ? `${kv.ran - kv.fail}/${kv.ran} checks` : 'no TESTS line'}`);
    record('cli', ok, `cli ${kv ? kv.ran - kv.fail : 0}${ok ? ' ok' : `/${kv ? kv.ran : '?'}, ${kv ? kv.fail : '?'} failed`}`, { ms: r.ms });
  }
}

const failed = stages.filter((s) => !s.ok);
let shown = stages.filter((s) => !['build', 'suite', 'shadow'].includes(s.name) || !s.ok);
if (!shown.length) shown = stages;
console.log(`npm test: ${shown.map((s) => s.summary).join(' · ')} — ` +
            `${failed.length ? `FAIL (${failed.map((s) => s.name).join(', ')})` : 'PASS'} in ${secs(Date.now() - t0)}`);
process.exitCode = failed.length ? 1 : 0;
