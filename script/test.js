// `npm test`: eight stages, each run by `runStage` (a command, its output
// kept, its machine-readable line read, one verdict line printed when it
// ends), started as soon as what it needs is there:
//
//   1 suite   test/raycaster/test_suite.cljs lists every *-test namespace (no command)
//   3 build   two JVMs side by side: one compiles the page (app), then the
//             Lab (lab); the other the page's drawing worker, the unit-test
//             bundle (test), then the command line (cli); each stage below
//             starts when the build it needs is written (the page: app and
//             its worker)
//   6 e2e     the page checks in Chromium and Firefox side by side (needs
//             app); the Lab's checks beside them (needs lab)
//   4 node    the unit tests under Node (needs test)
//   5 karma   the same bundle in headless Chromium and Firefox (needs test)
//   8 cli     the command line's checks (needs cli)
//   2 shadow  shadow-cljs.edn against deps.edn and the sources (needs the build JVMs' records)
//   7 dev     `npm run dev`: edit, reload, error overlay, recovery (once the
//             build's JVMs are done)
//
// No stage asserts a duration, so stages that share the two cores change
// each other's time, never a verdict. Every stage runs even when another
// failed (unless what it needs failed to build), then one summary line;
// exits non-zero on any failure.
//
// Quiet by default: a stage's own output is shown only when it fails.
// TEST_VERBOSE=1 shows everything. TEST_STAGES=node,karma (any of suite,
// shadow, build, node, karma, e2e, dev, cli) runs a subset, e.g. to skip the
// e2e stage; TEST_BROWSERS=chromium (or firefox) runs the Karma and e2e
// stages in one engine.
'use strict';
const fs = require('fs');
const path = require('path');
const { spawn, spawnSync } = require('child_process');
const { buildAsync, ALIASES, JVM } = require('./build');
const { engines } = require('./browser');

const root = path.join(__dirname, '..');
const verbose = !!process.env.TEST_VERBOSE;
const only = process.env.TEST_STAGES ? new Set(process.env.TEST_STAGES.split(',')) : null;
const want = (name) => !only || only.has(name);
const STAGE_TIMEOUT_MS = 10 * 60 * 1000;
const TOTAL = 8;
const t0 = Date.now();
let browserEngines;
try { browserEngines = engines(); } catch (e) { console.error(`npm test: ${e.message}`); process.exit(2); }

const secs = (ms) => `${(ms / 1000).toFixed(1)} s`;
const at = () => `${secs(Date.now() - t0)}`;
const say = (s) => console.log(`npm test: ${s}`);
const indent = (s) => s.replace(/\s+$/, '').replace(/^/gm, '    ');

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

/** Runs `cmd args` from the repository root; resolves to {status, out, ms}
 *  (status 1 and a line saying so when it ran past the stage timeout). */
function runCommand(cmd, args, env = {}) {
  return new Promise((resolve) => {
    const start = Date.now();
    const child = spawn(cmd, args, { cwd: root, env: { ...process.env, ...env }, detached: true });
    let out = '';
    child.stdout.on('data', (d) => { out += d; });
    child.stderr.on('data', (d) => { out += d; });
    // past the stage timeout: SIGTERM first (puppeteer closes the browsers it
    // launched, which live in process groups of their own), SIGKILL 10 s on
    let killer = null;
    const timer = setTimeout(() => {
      out += `\ntimed out after ${secs(STAGE_TIMEOUT_MS)}\n`;
      try { process.kill(-child.pid, 'SIGTERM'); } catch { /* gone */ }
      killer = setTimeout(() => { try { process.kill(-child.pid, 'SIGKILL'); } catch { /* gone */ } }, 10000);
    }, STAGE_TIMEOUT_MS);
    child.on('error', (e) => { out += `\n${e.message}\n`; });
    child.on('close', (code) => {
      clearTimeout(timer);
      if (killer) clearTimeout(killer);
      resolve({ status: code === null ? 1 : code, out, ms: Date.now() - start });
    });
  });
}

const results = []; // {name, ok, summary}, in the order the stages ended

/** The one stage runner. `stage`: {name, n, label, command: [cmd, ...args]
 *  (or `run`, an async function resolving to {status, out}), judge(out,
 *  status) -> {ok, detail, summary}}. Prints the stage's line when it ends
 *  (its output too when it failed, or with TEST_VERBOSE), records its
 *  verdict and resolves to it. */
async function runStage(stage) {
  const start = Date.now();
  let r;
  try {
    r = stage.run ? await stage.run() : await runCommand(stage.command[0], stage.command.slice(1), stage.env);
  } catch (e) { r = { status: 1, out: String(e && e.stack || e) }; }
  const ms = Date.now() - start;
  let v;
  try { v = stage.judge(r.out, r.status); } catch (e) { v = { ok: false, detail: `could not read its output: ${e.message}` }; }
  const ok = !!v.ok;
  if (verbose || !ok) { const shown = (r.out || '').split('\n').filter((l) => !/^SLF4J:/.test(l)).join('\n'); if (shown.trim()) console.log(indent(shown)); }
  say(`[${stage.n}/${TOTAL}] ${stage.label}: ${ok ? 'ok' : 'FAILED'} in ${secs(ms)} (ended at ${at()})${v.detail ? `: ${v.detail}` : ''}`);
  const rec = { name: stage.name, ok, summary: v.summary || `${stage.name} ${ok ? 'ok' : 'FAILED'}` };
  results.push(rec);
  return rec;
}

/** A stage that could not run: what it needed failed. */
function notRun(stage, why) {
  say(`[${stage.n}/${TOTAL}] ${stage.label}: not run (${why})`);
  const rec = { name: stage.name, ok: false, summary: `${stage.name} not run (${why})` };
  results.push(rec);
  return rec;
}

// ---------------------------------------------------------------------------
// 1. The suite list: test/raycaster/test_suite.cljs must name every namespace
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

const suiteStage = {
  name: 'suite', n: 1, label: 'test/raycaster/test_suite.cljs lists every *-test namespace',
  run: async () => {
    const { count, problems } = checkSuite();
    return problems.length
      ? { status: 1, out: 'ERROR: the suite list is out of date; add these to test/raycaster/test_suite.cljs\n' +
                          '(both the :require and `namespaces`):\n' + problems.map((p) => '  ' + p).join('\n'), count, problems }
      : { status: 0, out: `COUNT namespaces=${count}` };
  },
  judge: (out, status) => {
    const kv = machineLine(out, 'COUNT');
    return status === 0 && kv
      ? { ok: true, detail: `${kv.namespaces} test namespaces, all listed`, summary: `${kv.namespaces} namespaces` }
      : { ok: false, detail: 'the suite list is out of date', summary: 'suite list out of date' };
  },
};

// ---------------------------------------------------------------------------
// 3. The build: its builds in the order the stages want them.

// the builds the selected stages need; the page first (the e2e stage, the
// longest, waits for it), then the unit-test bundle, the Lab, the command line
const needs = { app: ['e2e'], test: ['node', 'karma'], lab: ['e2e'], cli: ['cli'] };
const buildNames = !want('build') ? [] : ['app', 'test', 'lab', 'cli'].filter((b) => needs[b].some(want));
// per build: a promise of whether it was written (true when the build stage is skipped)
const built = {};
const buildTimes = [];
let buildDone = Promise.resolve({ ok: true, recorded: false });
// Two JVMs side by side, each with its own record of inference warnings
// (script/build.clj --record). The page is its two builds, app and its
// drawing worker, one in each JVM, so that the e2e stage (the longest)
// starts when the slower of the two is written: the page then the Lab in
// one JVM; the worker, the unit-test bundle and the command line in the
// other. One JVM compiles one file at a time, so the two keep both cores
// busy from the start.
// (the Lab's checks open it in the page: its build is the page's and its own)
const units = { app: ['app', 'worker'], test: ['test'], lab: ['app', 'worker', 'lab'], cli: ['cli'] };
const jvms = [['app', 'lab'], ['worker', 'test', 'cli']]
  .map((g) => g.filter((u) => buildNames.some((b) => units[b].includes(u)))).filter((g) => g.length);
const records = jvms.map((g, k) => `out/infer-warnings-${k + 1}.edn`);
// The JVMs' classpath (deps.edn with the aliases every JVM here uses),
// resolved once before they start: on a clean clone each would resolve it
// on its own (bin/clj caches it in .cpcache/, 10 CPU-s a resolution).
if (buildNames.length || want('shadow')) {
  const r = spawnSync(path.join(root, 'bin', 'clj'), [`-A${ALIASES}`, '-Spath'], { cwd: root, encoding: 'utf8' });
  if (r.status !== 0) {
    console.error(`npm test: bin/clj could not resolve deps.edn (${ALIASES}):\n${r.stderr}`);
    process.exit(2);
  }
}
if (buildNames.length) {
  const resolvers = {};
  for (const b of buildNames) built[b] = new Promise((r) => { resolvers[b] = r; });
  let log = '';
  const buildStage = {
    name: 'build', n: 3, label: `build ${jvms.map((g) => g.join(', ')).join(' | ')} (${jvms.length} JVMs side by side)`,
    run: async () => {
      // a build (of buildNames) is written once every unit it is made of is
      const pending = Object.fromEntries(buildNames.map((b) => [b, new Set(units[b])]));
      const start = Date.now();
      const written = (u) => {
        for (const b of buildNames) {
          if (!pending[b].delete(u) || pending[b].size) continue;
          buildTimes.push(`${b} at ${secs(Date.now() - start)}`);
          resolvers[b](true);
        }
      };
      const rs = await Promise.all(jvms.map(async (g, k) => {
        const r = await buildAsync(g, {
          record: records[k],
          onLine: (l) => { log += l + '\n'; },
          onDone: written,
        });
        // what this JVM ended without writing: a build of it failed
        // (warnings alone write it)
        for (const b of buildNames) if ([...pending[b]].some((u) => g.includes(u))) resolvers[b](false);
        return r;
      }));
      const status = rs.some((r) => r.status !== 0) ? 1 : 0;
      const errors = rs.map((r) => r.error).filter(Boolean);
      return { status, out: log + (errors.length ? `\n${errors.join('\n')}\n` : ''),
               warningsOnly: status !== 0 && rs.every((r) => r.status === 0 || r.warningsOnly) };
    },
    judge: (out, status) => {
      const warned = /^WARNING:/m.test(out);
      const ok = status === 0 && !warned;
      return { ok, detail: ok ? buildTimes.join(', ') : (warned ? 'the compiler printed warnings' : 'the build failed'),
               summary: ok ? `built ${buildNames.join(', ')}` : (warned ? 'build printed warnings' : 'build failed') };
    },
  };
  say(`[3/${TOTAL}] ${buildStage.label} ...`);
  // warnings alone still write the builds: the stages run on them, the build stage fails
  buildDone = runStage(buildStage).then((rec) => ({ ok: rec.ok, recorded: true }));
} else if (want('node') || want('karma') || want('e2e') || want('cli')) {
  say(`[3/${TOTAL}] build skipped (TEST_STAGES)`);
  for (const b of ['app', 'test', 'lab', 'cli']) built[b] = Promise.resolve(true);
}

// ---------------------------------------------------------------------------
// The stages that run a command, and how each reads its output.

let nodeCounts = null;
let karmaCounts = null;
const nodeStage = {
  name: 'node', n: 4, label: 'Node unit tests (out/test.js, script/node-tests.js)',
  command: [process.execPath, 'script/node-tests.js'],
  judge: (out, status) => {
    const kv = machineLine(out, 'TESTS');
    nodeCounts = kv;
    const ok = status === 0 && kv && kv.fail === 0 && kv.error === 0;
    const counts = kv ? `${kv.ran} tests/${kv.assertions} assertions` : 'no TESTS line';
    const bad = kv && (kv.fail || kv.error) ? `, ${kv.fail} failed, ${kv.error} errors` : '';
    return { ok, detail: counts + bad, summary: `node ${counts}${ok ? ' ok' : bad || ` exit ${status}`}` };
  },
};

const karmaStage = {
  name: 'karma', n: 5, label: `Karma unit tests (headless ${browserEngines.join(' and ')})`,
  command: [process.execPath, path.join('node_modules', 'karma', 'bin', 'karma'), 'start', 'karma.conf.js'],
  judge: (out, status) => {
    const rows = perEngine(out, 'KARMA');
    let allOk = status === 0;
    const parts = rows.map(({ engine, kv }) => {
      let ok = !!kv && kv.failed === 0 && kv.errors === 0 && kv.ran > 0;
      allOk = allOk && ok;
      const counts = kv ? `${kv.ran} tests/${typeof kv.assertions === 'number' ? kv.assertions : 'unreported'} assertions` : 'no KARMA line';
      const bad = kv && (kv.failed || kv.errors) ? `, ${kv.failed} failed, ${kv.errors} errors` : '';
      return { engine, kv, ok, text: `${engine} ${counts}${bad}` };
    });
    karmaCounts = parts.map((x) => x.kv);
    const ran = [...new Set(parts.map((x) => (x.kv ? x.kv.ran : '?')))].join('/');
    return { ok: allOk, detail: parts.map((x) => x.text).join('; '),
             summary: `karma ${ran}${allOk ? ' ok' : ` FAILED in ${parts.filter((x) => !x.ok).map((x) => x.engine).join(', ') || `exit ${status}`}`}` +
                      ` (${browserEngines.join(', ')})` };
  },
};

const okOf = (kv) => !!kv && kv.failed === 0 && kv.ran > 0;
const pageStage = {
  name: 'e2e', n: 6, label: `end-to-end page checks (e2e/page.test.js, ${browserEngines.join(' and ')} side by side)`,
  command: [process.execPath, 'e2e/page.test.js'],
  judge: (out, status) => {
    const rows = perEngine(out, 'E2E');
    const ok = status === 0 && rows.every(({ kv }) => okOf(kv));
    const parts = rows.map(({ engine, kv }) => `${engine} ${kv ? `${kv.passed}/${kv.ran} checks` : 'no E2E line'}` +
      (kv && kv.fps !== undefined ? ` (512 rays at 1024x512: ${kv.fps} fps, printed)` : ''));
    const summary = rows.map(({ engine, kv }) => `${engine} ${kv ? kv.passed : 0}${okOf(kv) ? '' : `/${kv ? kv.ran : '?'}`}`).join(', ');
    return { ok, detail: parts.join('; '), summary: `e2e ${summary}${ok ? ' ok' : ' FAILED'}` };
  },
};

const labStage = {
  name: 'e2e', n: 6, label: 'the Lab panel (e2e/lab.test.js)',
  command: [process.execPath, 'e2e/lab.test.js'],
  judge: (out, status) => {
    const kv = machineLine(out, 'LAB');
    const ok = status === 0 && okOf(kv);
    return { ok, detail: kv ? `${kv.passed}/${kv.ran} checks` + (kv.quick_s !== undefined ? ` (quick form ${kv.quick_s} s, printed)` : '') : 'no LAB line',
             summary: `lab ${kv ? kv.passed : 0}${ok ? ' ok' : `/${kv ? kv.ran : '?'}, ${kv ? kv.failed : '?'} failed`}` };
  },
};

const devStage = {
  name: 'dev', n: 7, label: 'npm run dev: edit, reload, error overlay, recovery (e2e/dev.test.js)',
  command: [process.execPath, 'e2e/dev.test.js'],
  judge: (out, status) => {
    const kv = machineLine(out, 'DEV');
    const ok = status === 0 && okOf(kv);
    return { ok, detail: `${kv ? `${kv.passed}/${kv.ran} checks` : 'no DEV line'}${kv && kv.rebuild_ms ? ` (edit to reloaded page: ${kv.rebuild_ms} ms, printed)` : ''}`,
             summary: `dev ${kv ? kv.passed : 0}${ok ? ' ok' : `/${kv ? kv.ran : '?'}, ${kv ? kv.failed : '?'} failed`}` };
  },
};

const cliStage = {
  name: 'cli', n: 8, label: 'command-line checks (e2e/cli.test.js)',
  command: [process.execPath, 'e2e/cli.test.js'],
  judge: (out, status) => {
    const kv = machineLine(out, 'TESTS');
    const ok = status === 0 && kv && kv.fail === 0 && kv.ran > 0;
    return { ok, detail: kv ? `${kv.ran - kv.fail}/${kv.ran} checks` : 'no TESTS line',
             summary: `cli ${kv ? kv.ran - kv.fail : 0}${ok ? ' ok' : `/${kv ? kv.ran : '?'}, ${kv ? kv.fail : '?'} failed`}` };
  },
};

const shadowStage = (recorded) => ({
  name: 'shadow', n: 2, label: 'shadow-cljs.edn against deps.edn and the sources (script/check_shadow.clj)',
  // after a build, the files it compiled come with their inference warnings
  // in its record (script/build.clj); the check analyses only the others
  command: [path.join(root, 'bin', 'clj'), ...JVM, `-M${ALIASES}`, 'script/check_shadow.clj',
            ...(recorded ? records.flatMap((f) => ['--built', f]) : [])],
  judge: (out, status) => {
    const kv = machineLine(out, 'SHADOW');
    const ok = status === 0 && kv && kv.problems === 0;
    return { ok, detail: kv ? `${kv.checks} checks, ${kv.problems} problems${kv.analysed !== undefined ? `, ${kv.analysed} files analysed` : ''}` : 'no SHADOW line',
             summary: `shadow-cljs.edn ${ok ? 'ok' : 'has problems'}` };
  },
});

/** Runs `stage` once build `b` is written (at once when the build stage is
 *  not run), or says it could not run. */
async function after(b, stage) {
  if (!(await built[b])) return notRun(stage, `the ${b} build failed`);
  return runStage(stage);
}

// ---------------------------------------------------------------------------
// The schedule: what starts when (the list at the top of this file).

async function main() {
  const lines = [];
  if (want('suite')) lines.push(runStage(suiteStage));
  // the page checks and the Lab's, each as soon as its build is written
  if (want('e2e')) { lines.push(after('app', pageStage)); lines.push(after('lab', labStage)); }
  // the dev server compiles in a JVM of its own: once the build's is done
  if (want('dev')) lines.push(buildDone.then(() => runStage(devStage)));
  // the unit tests: Node and the browsers at once (one core each at most)
  if (want('node') || want('karma')) {
    lines.push((async () => {
      const unit = [];
      if (want('node')) unit.push(after('test', nodeStage));
      if (want('karma')) unit.push(after('test', karmaStage));
      await Promise.all(unit);
    })());
  }
  if (want('cli')) lines.push(after('cli', cliStage));
  if (want('shadow')) {
    lines.push((async () => {
      const b = await buildDone;
      await runStage(shadowStage(b.recorded));
    })());
  }
  await Promise.all(lines);
  // the unit tests: the same suite in Node and in each browser
  if (nodeCounts && karmaCounts) {
    const odd = karmaCounts.filter((kv) => kv && kv.ran !== nodeCounts.ran);
    if (odd.length) {
      say(`Karma ran ${odd.map((kv) => `${kv.ran} tests in ${kv.engine}`).join(', ')}, but Node ran ${nodeCounts.ran}`);
      results.push({ name: 'karma', ok: false, summary: `karma ran other tests than Node (${nodeCounts.ran})` });
    }
  }
  const failed = results.filter((s) => !s.ok);
  let shown = results.filter((s) => !['build', 'suite', 'shadow'].includes(s.name) || !s.ok);
  if (!shown.length) shown = results;
  console.log(`npm test: ${shown.map((s) => s.summary).join(' · ')} — ` +
              `${failed.length ? `FAIL (${failed.map((s) => s.name).join(', ')})` : 'PASS'} in ${secs(Date.now() - t0)}`);
  process.exitCode = failed.length ? 1 : 0;
}

main().catch((e) => { console.error(`npm test: ${e && e.stack || e}`); process.exitCode = 1; });
