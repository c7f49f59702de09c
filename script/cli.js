// `node script/cli.js cast|render ARGS...` runs the command line
// (src/raycaster/cli.cljs). The Node bundle out/cli/raycaster-cli.js
// (build/cli.edn) is compiled first when it is missing or older than any
// file it is built from (src/, resources/maps/, build/cli.edn, deps.edn),
// then run in this process with ARGS, so stdin, stdout, stderr and the exit
// code are the bundle's own.
'use strict';
const fs = require('fs');
const path = require('path');
const { spawnSync } = require('child_process');

const root = path.join(__dirname, '..');
const bundle = path.join(root, 'out', 'cli', 'raycaster-cli.js');
const inputs = ['src', 'resources/maps', 'build/cli.edn', 'deps.edn'].map((p) => path.join(root, p));
const lock = path.join(root, 'out', 'cli-build.lock');

/** The newest mtime (ms) of `p`, a file or a folder searched recursively; 0 when absent. */
function newest(p) {
  let st;
  try { st = fs.statSync(p); } catch { return 0; }
  if (!st.isDirectory()) return st.mtimeMs;
  let m = 0;
  for (const name of fs.readdirSync(p)) m = Math.max(m, newest(path.join(p, name)));
  return m;
}

/** True when the bundle exists and is at least as new as every input. */
function fresh() {
  let built;
  try { built = fs.statSync(bundle).mtimeMs; } catch { return false; }
  return inputs.every((p) => newest(p) <= built);
}

function sleep(ms) { Atomics.wait(new Int32Array(new SharedArrayBuffer(4)), 0, 0, ms); }

/** Runs `f` holding the build lock (a directory), so concurrent runs build once. */
function withLock(f) {
  fs.mkdirSync(path.dirname(lock), { recursive: true });
  const deadline = Date.now() + 15 * 60 * 1000;
  for (;;) {
    try { fs.mkdirSync(lock); break; } catch (e) {
      if (e.code !== 'EEXIST') throw e;
      let age = 0;
      try { age = Date.now() - fs.statSync(lock).mtimeMs; } catch { continue; }
      if (age > 10 * 60 * 1000) { fs.rmSync(lock, { recursive: true, force: true }); continue; }
      if (Date.now() > deadline) throw new Error(`timed out waiting for ${lock} (remove it if no build is running)`);
      sleep(250);
    }
  }
  try { return f(); } finally { fs.rmSync(lock, { recursive: true, force: true }); }
}

/** Compiles the bundle unless it is fresh; throws when the build fails. */
function ensureBuilt() {
  if (fresh()) return;
  withLock(() => {
    if (fresh()) return; // another run built it while we waited
    process.stderr.write('building the CLI (once)...\n');
    const started = Date.now();
    // script/build.js in a child whose stdout is our stderr: the compiler's
    // chatter must never mix with the command's output.
    const r = spawnSync(process.execPath, [path.join(__dirname, 'build.js'), 'cli'],
                        { cwd: root, stdio: ['ignore', 2, 2] });
    if (r.status !== 0) {
      fs.rmSync(bundle, { force: true }); // a failed or warning build is never "fresh"
      throw new Error(`building the CLI failed (${r.error ? r.error.message : `exit ${r.status}`})`);
    }
    // Stamp the bundle with the build's start, so a source edited during the
    // build makes it stale again.
    const t = new Date(started);
    fs.utimesSync(bundle, t, t);
  });
}

module.exports = { bundle, ensureBuilt, fresh };

if (require.main === module) {
  try { ensureBuilt(); } catch (e) {
    process.stderr.write(`raycaster: ${e.message}\n`);
    process.exit(1);
  }
  // the bundle reads its arguments from process.argv.slice(2)
  process.argv = [process.argv[0], bundle, ...process.argv.slice(2)];
  require(bundle);
}
