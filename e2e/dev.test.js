// End-to-end check of `npm run dev` (script/dev.js): in a throwaway copy of
// the repository (so the working tree is never edited), starts the dev
// server, opens the page in headless Chromium at a chosen view, then
//   1. edits a source file: the page must rebuild and reload, on the same
//      view (the URL fragment); how long that took is printed (rebuild_ms),
//      not asserted (REBUILD_MS only bounds the wait, so that a broken
//      watcher fails instead of hanging);
//   2. breaks the file (a syntax error): an overlay must name the file while
//      the last good build keeps running;
//   3. fixes it: the page reloads with the fix, the overlay is gone.
// Prints one line per check and `DEV ran=N passed=N failed=N rebuild_ms=..`.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn } = require('child_process');
const { launch } = require('../script/chromium');
const { hostileProblems } = require('./hostile');

const root = path.join(__dirname, '..');
const FIRST_BUILD_MS = 300000; // a cold unoptimised build on a busy machine
const REBUILD_MS = 120000;     // how long to wait for edit -> page reloaded before calling it broken
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function assert(cond, msg) { if (!cond) throw new Error(msg); }

/** A copy of what the dev server needs, in a fresh temporary folder. */
function copyRepo() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-dev-'));
  for (const p of ['bin', 'build', 'script', 'src', 'resources', 'deps.edn', '.cpcache']) {
    const from = path.join(root, p);
    if (!fs.existsSync(from)) continue;
    fs.cpSync(from, path.join(dir, p), {
      recursive: true,
      filter: (f) => !f.startsWith(path.join(root, 'resources', 'public', 'js')),
    });
  }
  return dir;
}

/** Polls `f` (async, may throw while the page reloads) until it returns truthy. */
async function until(f, ms, what) {
  const deadline = Date.now() + ms;
  let last;
  for (;;) {
    try { const v = await f(); if (v) return v; } catch (e) { last = e; }
    if (Date.now() > deadline) throw new Error(`timed out after ${ms} ms waiting for ${what}${last ? ` (${last.message})` : ''}`);
    await sleep(150);
  }
}

async function main() {
  const dir = copyRepo();
  const mainFile = path.join(dir, 'src', 'raycaster', 'main.cljs');
  const original = fs.readFileSync(mainFile, 'utf8');
  const dev = spawn(process.execPath, [path.join(dir, 'script', 'dev.js')],
                    { cwd: dir, env: { ...process.env, PORT: '0' }, detached: true, stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  dev.stdout.on('data', (s) => { out += s; if (process.env.DEV_VERBOSE) process.stdout.write(s); });
  dev.stderr.on('data', (s) => { if (process.env.DEV_VERBOSE) process.stderr.write(s); });
  const exited = new Promise((r) => dev.on('exit', r));
  let browser;
  const results = [];
  const metrics = {};
  const check = async (name, fn) => {
    const t0 = Date.now();
    try { await fn(); results.push(true); console.log(`  ok   ${name} (${Date.now() - t0} ms)`); }
    catch (e) { results.push(false); console.log(`  FAIL ${name} (${Date.now() - t0} ms)\n       ${String(e.message || e).replace(/\n/g, '\n       ')}`); }
  };
  const builds = (kind) => (out.match(new RegExp(`build \\d+ ${kind}`, 'g')) || []).length;

  try {
    let page;
    const state = () => page.evaluate(() => raycaster.main.debug_state());
    const probe = () => page.evaluate(() => raycaster.main.dev_probe && raycaster.main.dev_probe());
    let before;

    await check('the dev server builds and serves the page at the view of its URL', async () => {
      const port = await until(() => (/dev: http:\/\/localhost:(\d+)\//.exec(out) || [])[1], 60000, 'the server');
      await until(() => builds('ok') >= 1 || builds('FAILED') >= 1, FIRST_BUILD_MS, 'the first build');
      assert(builds('ok') === 1, `first build failed:\n${out}`);
      browser = await launch();
      page = await browser.newPage();
      await page.setViewport({ width: 1000, height: 800 });
      const errors = [];
      page.on('pageerror', (e) => errors.push(e.message));
      await page.goto(`http://127.0.0.1:${port}/#map=maze&pos=3.5,1.5&angle=30&fov=80`, { waitUntil: 'load' });
      await until(() => page.evaluate(() => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 3),
                  30000, 'the page to draw');
      const s = await state();
      assert(s.map === 'maze' && s.pos.join() === '3.5,1.5' && s.fov === 80 && s.inits === 1, `state ${JSON.stringify(s)}`);
      assert(errors.length === 0, errors.join('\n'));
      // walk somewhere else: that is the pose a reload must keep
      await page.evaluate(() => raycaster.main.set_pose(5.5, 1.5, 45));
      // the fragment follows at most every 250 ms
      await until(() => page.evaluate(() => /pos=5\.5,1\.5/.test(location.hash) && /angle=45/.test(location.hash)), 10000, 'the fragment to follow the pose');
      before = await state();
      assert(before.pos.join() === '5.5,1.5' && before.angle === 45, `set_pose: ${JSON.stringify(before)}`);
    });

    const samePose = async () => {
      const s = await state();
      assert(s.map === before.map && Math.abs(s.pos[0] - before.pos[0]) < 1e-4 &&
             Math.abs(s.pos[1] - before.pos[1]) < 1e-4 && Math.abs(s.angle - before.angle) < 0.01 && s.fov === before.fov,
             `view after reload ${JSON.stringify(s)}, was ${JSON.stringify(before)}`);
    };

    await check('editing a source file rebuilds and reloads the page, same view', async () => {
      const t0 = Date.now();
      fs.writeFileSync(mainFile, `${original}\n(defn ^:export dev-probe [] 1)\n`);
      await until(async () => (await probe()) === 1, REBUILD_MS, 'the reloaded page with the edit');
      metrics.rebuildMs = Date.now() - t0;
      await samePose();
    });

    await check('one save in several writes (truncate, write, touch) is one build and one reload; a touch is none', async () => {
      // cljs.build.api/watch rebuilt on every batch of file events, and a
      // save is several: one save could give two builds and two reloads, the
      // second navigating the page under the previous check's feet (the
      // flake "Execution context was destroyed")
      const ok0 = builds('ok');
      const fd = fs.openSync(mainFile, 'w'); // truncates: the file is empty for a moment
      await sleep(60);
      const text = `${original}\n(defn ^:export dev-probe [] 3)\n`;
      fs.writeSync(fd, text.slice(0, 2000));
      await sleep(60);
      fs.writeSync(fd, text.slice(2000));
      fs.closeSync(fd);
      const now = new Date();
      fs.utimesSync(mainFile, now, now);
      await until(async () => (await probe()) === 3, REBUILD_MS, 'the reloaded page with the edit');
      await page.evaluate(() => { window.__notReloaded = true; });
      await sleep(2500); // longer than a look at the sources, a settle and a rebuild
      assert(builds('ok') === ok0 + 1 && builds('FAILED') === 0, `${builds('ok') - ok0} good and ${builds('FAILED')} failed builds for one save:\n${out}`);
      assert(await page.evaluate(() => window.__notReloaded === true), 'the page reloaded a second time');
      fs.utimesSync(mainFile, new Date(), new Date());
      await sleep(1500);
      assert(builds('ok') === ok0 + 1, 'a touch without a change rebuilt');
      await samePose();
    });

    await check('a syntax error shows an overlay naming the file; the last good build keeps running', async () => {
      const failed = builds('FAILED');
      const good = await probe(); // what the last good build says
      fs.writeFileSync(mainFile, `${original}\n(defn ^:export dev-probe [] 1)\n(defn broken [\n`);
      const text = await until(() => page.evaluate(() => {
        const o = document.getElementById('dev-overlay');
        return o && !o.hidden && o.textContent;
      }), REBUILD_MS, 'the error overlay');
      assert(/main\.cljs/.test(text) && /Compile error/.test(text), `overlay says ${JSON.stringify(text)}`);
      assert(builds('FAILED') === failed + 1 && /main\.cljs/.test(out.slice(out.lastIndexOf('FAILED'))),
             `the terminal does not show the error:\n${out}`);
      const f0 = (await state()).frames;
      await until(async () => (await state()).frames > f0 + 5, 10000, 'frames of the last good build');
      const s = await state();
      assert(s.frames > f0, 'the page stopped drawing');
      assert(await probe() === good, 'the page lost the last good build');
      await samePose();
    });

    await check('fixing it recovers: reload with the fix, no overlay', async () => {
      fs.writeFileSync(mainFile, `${original}\n(defn ^:export dev-probe [] 2)\n`);
      await until(async () => (await probe()) === 2, REBUILD_MS, 'the reloaded page with the fix');
      const overlay = await page.evaluate(() => { const o = document.getElementById('dev-overlay'); return !!o && !o.hidden; });
      assert(!overlay, 'the overlay is still shown');
      await samePose();
    });

    await check('the dev server answers hostile requests with a 4xx and goes on serving', async () => {
      const port = Number((/dev: http:\/\/localhost:(\d+)\//.exec(out) || [])[1]);
      const p = await hostileProblems(port);
      assert(p.length === 0, p.join('\n'));
    });
  } finally {
    if (browser) await browser.close().catch(() => {});
    try { process.kill(-dev.pid, 'SIGTERM'); } catch { /* already gone */ }
    await Promise.race([exited, sleep(5000)]);
    try { process.kill(-dev.pid, 'SIGKILL'); } catch { /* gone */ }
    fs.rmSync(dir, { recursive: true, force: true });
  }
  const failed = results.filter((r) => !r).length;
  console.log(`DEV ran=${results.length} passed=${results.length - failed} failed=${failed} rebuild_ms=${metrics.rebuildMs ?? 'NaN'}`);
  return failed ? 1 : 0;
}

main().then((code) => { process.exitCode = code; }, (e) => {
  console.error(`dev e2e: ${e && e.stack || e}`);
  console.log('DEV ran=0 passed=0 failed=1');
  process.exitCode = 1;
});
