// `node script/build.js NAME...` compiles build/NAME.edn for each NAME in one JVM.
'use strict';
const { spawn, spawnSync } = require('child_process');
const path = require('path');

const root = path.join(__dirname, '..');

// The compiler's JVM with its first JIT tier only: a build is over before
// the optimising tier pays for the second core it takes (measured: the five
// builds npm test needs, one JVM, quiet machine: 100 s and 182 CPU-s with
// both tiers, 121 s and 124 CPU-s with the first)
const JVM = ['-J-XX:TieredStopAtLevel=1'];
// deps.edn's aliases of every JVM npm test starts (the builds, the shadow
// check, the dev server): one classpath, resolved and cached once
const ALIASES = ':test:bench';

/** The builds to compile for `names`: the page (`app`) always with its
 *  drawing worker (`worker`, build/worker.edn), which it loads as js/worker.js,
 *  and the Lab's bundle (`lab`) and its files (script/lab-assets.js). */
function expand(names) {
  return [...new Set(names.flatMap((n) => (n === 'app' ? ['app', 'worker', 'lab'] : [n])))];
}

/** Compiles the named builds; throws when the compiler fails. */
function build(names) {
  names = expand(names);
  const r = spawnSync(path.join(root, 'bin', 'clj'), [...JVM, `-M${ALIASES}`, 'script/build.clj', ...names],
                      { cwd: root, stdio: ['ignore', 'inherit', 'pipe'], encoding: 'utf8' });
  const err = (r.stderr || '').split('\n').filter((l) => !/^SLF4J:/.test(l)).join('\n');
  process.stderr.write(err);
  if (r.status !== 0) throw new Error(`build ${names.join(' ')} failed (exit ${r.status})`);
  if (/^WARNING:/m.test(err)) throw new Error(`build ${names.join(' ')}: the compiler printed warnings`);
  if (names.includes('lab')) require('./lab-assets').copyLabAssets();
}

/** Compiles exactly the named builds (no expansion: the caller names
 *  `worker` and `lab` where it wants them), in one JVM, in that order,
 *  without blocking: resolves to {status, warningsOnly, error} when it
 *  ends. `onLine(line)` gets each line of the compiler's output (SLF4J's
 *  noise left out); `onDone(name, secs)` is called as each build is written
 *  (`lab` once the Lab's files are copied beside it), so a caller can start
 *  what needs one build while the JVM compiles the next. `record`: the file
 *  of its inference-warning record (script/build.clj's --record). */
function buildAsync(all, { onLine = () => {}, onDone = () => {}, record = null } = {}) {
  return new Promise((resolve) => {
    const child = spawn(path.join(root, 'bin', 'clj'),
                        [...JVM, `-M${ALIASES}`, 'script/build.clj', ...(record ? ['--record', record] : []), ...all],
                        { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] });
    let warned = false;
    const take = (chunk) => {
      for (const line of String(chunk).split('\n')) {
        if (!line || /^SLF4J:/.test(line)) continue;
        onLine(line);
        if (/^WARNING:/.test(line)) warned = true;
        const m = /^build (\S+): done in ([\d.]+) s/.exec(line);
        if (!m) continue;
        if (m[1] === 'lab') require('./lab-assets').copyLabAssets();
        onDone(m[1], Number(m[2]).toFixed(1));
      }
    };
    // whole lines of each stream (a line cut between two chunks is kept until its end)
    const bufs = { out: '', err: '' };
    const lines = (k) => (d) => {
      bufs[k] += d;
      const i = bufs[k].lastIndexOf('\n');
      if (i >= 0) { take(bufs[k].slice(0, i)); bufs[k] = bufs[k].slice(i + 1); }
    };
    child.stdout.on('data', lines('out'));
    child.stderr.on('data', lines('err'));
    child.on('error', (e) => resolve({ status: 1, error: e.message }));
    child.on('close', (code) => {
      for (const k of ['out', 'err']) if (bufs[k]) take(bufs[k]);
      resolve({ status: code === 0 && !warned ? 0 : 1, warningsOnly: code === 0 && warned,
                error: code === 0 ? (warned ? `build ${all.join(' ')}: the compiler printed warnings` : null)
                                  : `build ${all.join(' ')} failed (exit ${code})` });
    });
  });
}

module.exports = { build, buildAsync, JVM, ALIASES };

if (require.main === module) {
  try { build(process.argv.slice(2).length ? process.argv.slice(2) : ['app']); }
  catch (e) { console.error(e.message); process.exit(1); }
}
