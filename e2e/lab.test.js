// End-to-end checks of the Lab panel (raycaster.lab.panel) in headless
// Chromium. Builds nothing: run `node script/build.js app` first (npm test
// does; it builds the Lab's bundle and files with the page). Prints one line
// per check and a machine-readable last line:
//   LAB ran=<n> passed=<n> failed=<n> quick_s=<f> max_gap_ms=<f> lab_gap_ms=<f>
// Exits non-zero when a check fails. E2E_VERBOSE=1 prints browser console output.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { serve } = require('../script/serve');
const { launch } = require('../script/chromium');

const root = path.join(__dirname, '..');
// a fixed small size: the canvas at 640 x 320, the quick form at 64 rays a view
const VIEWPORT = { width: 800, height: 900, deviceScaleFactor: 1 };
const RAYS = 64;
const GAP_LIMIT_MS = 100;
const RUN_TIMEOUT_MS = 120000;

function assert(cond, msg) { if (!cond) throw new Error(msg); }
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Waits for a file to appear in `dir` (a finished download); resolves to its path. */
async function download(dir, before, ms = 15000) {
  const t0 = Date.now();
  while (Date.now() - t0 < ms) {
    const files = fs.readdirSync(dir).filter((f) => !before.has(f) && !f.endsWith('.crdownload'));
    if (files.length) return path.join(dir, files[0]);
    await sleep(100);
  }
  throw new Error(`no download in ${dir} after ${ms} ms`);
}

/** Starts recording the gaps between animation frames in the page. */
const recordGaps = (page) => page.evaluate(() => {
  window.__gaps = { max: 0, frames: 0, last: null, on: true, where: '' };
  const step = (ts) => {
    const g = window.__gaps;
    if (g.last !== null && ts - g.last > g.max) {
      // where the largest gap fell: the Lab's stage line when it ended
      const s = document.getElementById('lab-stage');
      g.max = ts - g.last;
      g.where = s ? s.textContent : '';
    }
    g.last = ts; g.frames++;
    if (g.on) requestAnimationFrame(step);
  };
  requestAnimationFrame(step);
});
const stopGaps = (page) => page.evaluate(() => { window.__gaps.on = false; return window.__gaps; });
const status = (page) => page.evaluate(() => raycaster.lab.panel.status());

(async () => {
  const server = await serve(path.join(root, 'resources', 'public'));
  const url = `http://127.0.0.1:${server.address().port}/`;
  const browser = await launch(['--disable-renderer-backgrounding', '--disable-background-timer-throttling',
                                '--disable-backgrounding-occluded-windows']);
  const dl = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-lab-dl-'));
  const results = [];
  const figures = {};
  const check = async (name, fn) => {
    try { await fn(); results.push({ name, ok: true }); console.log(`ok   ${name}`); }
    catch (e) { results.push({ name, ok: false }); console.log(`FAIL ${name}: ${e.message}`); }
  };
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(RUN_TIMEOUT_MS);
    const errors = [];
    const requested = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('request', (r) => requested.push(new URL(r.url()).pathname));
    page.on('console', (m) => { if (process.env.E2E_VERBOSE) console.log(`  [browser ${m.type()}] ${m.text()}`); });
    await page.setViewport(VIEWPORT);
    const cdp = await page.createCDPSession();
    await cdp.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: dl });
    await page.goto(url);
    await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 3);

    await check('the first load fetches none of the Lab\'s files; lab_results() is null', async () => {
      const lab = requested.filter((p) => p.startsWith('/js/lab/'));
      assert(lab.length === 0, `first load fetched ${lab.join(', ')}`);
      assert(await page.evaluate(() => raycaster.main.lab_results()) === null, 'lab_results() not null before a run');
    });

    await check('B opens the Lab: its bundle, the chart library and the reference chart load', async () => {
      await page.focus('#view');
      await page.keyboard.press('KeyB');
      await page.waitForFunction(() => !document.getElementById('lab').hidden && window.raycaster.lab
                                 && document.querySelector('#lab-chart-ref svg'), { timeout: 30000 });
      // (vega and vega-lite load inside the chart worker: the drawn chart shows them)
      for (const f of ['/js/lab/lab.js', '/js/lab/chart-specs.js', '/js/lab/reference.json']) {
        assert(requested.includes(f), `${f} not fetched`);
      }
      const ref = await page.$eval('#lab-machines', (e) => e.textContent);
      assert(/Reference run/.test(ref) && /cores/.test(ref), `machines: ${ref}`);
      assert(await page.evaluate(() => raycaster.main.lab_results()) === null, 'lab_results() not null before a run');
    });

    let quick = null;
    await check(`the quick form at ${RAYS} rays a view: every registry method, finite figures, frames keep coming`, async () => {
      await page.$eval('#lab-rays', (e, n) => { e.value = String(n); }, RAYS);
      await recordGaps(page);
      const framesBefore = (await page.evaluate(() => raycaster.main.debug_state())).frames;
      const t0 = Date.now();
      await page.click('#lab-quick');
      await page.waitForFunction(() => raycaster.main.lab_results() !== null, { timeout: RUN_TIMEOUT_MS, polling: 200 });
      figures.quick_s = (Date.now() - t0) / 1000;
      const gaps = await stopGaps(page);
      const framesAfter = (await page.evaluate(() => raycaster.main.debug_state())).frames;
      quick = await page.evaluate(() => raycaster.main.lab_results());
      figures.max_gap_ms = gaps.max;
      figures.lab_gap_ms = quick.lab.max_frame_gap_ms;
      console.log(`     quick form: ${figures.quick_s.toFixed(1)} s in the test (${(quick.lab.duration_ms / 1000).toFixed(1)} s by the Lab), ` +
                  `${framesAfter - framesBefore} frames drawn, largest rAF gap ${gaps.max.toFixed(1)} ms ` +
                  `(the Lab's own count ${quick.lab.max_frame_gap_ms.toFixed(1)} ms), ending at "${gaps.where}"; ` +
                  `the Lab's longest slice ${quick.lab.longest_slice_ms.toFixed(1)} ms (${quick.lab.longest_slice_stage}), ` +
                  `its largest gap before "${quick.lab.max_frame_gap_stage}"`);
      assert(quick.config.rays === RAYS, `rays a view ${quick.config.rays}`);
      const methods = quick.page.methods;
      const steps = quick.config.steps;
      const labels = methods.flatMap((m) => (m.stepped ? steps.map((s) => `${m.label} ${s}`) : [m.label]));
      for (const part of [quick, quick.current]) {
        for (const k of ['cost', 'accuracy']) {
          const got = part[k].map((x) => x.label);
          assert(JSON.stringify(got) === JSON.stringify(labels), `${k}: ${got.join(', ')} (want ${labels.join(', ')})`);
        }
        for (const c of part.cost) {
          assert(Number.isFinite(c.ns_per_ray.median) && c.ns_per_ray.median > 0, `${c.label}: ns/ray ${c.ns_per_ray.median}`);
          assert(c.rays > 0 && c.steps > 0, `${c.label}: rays ${c.rays}, steps ${c.steps}`);
        }
        for (const a of part.accuracy) {
          for (const f of ['max_error', 'mean_error', 'max_error_right_cell', 'wrong_cell_share', 'max_texel_error']) {
            assert(Number.isFinite(a[f]), `${a.label}: ${f} = ${a[f]}`);
          }
        }
      }
      const dda = quick.accuracy.find((a) => a.method === 'dda');
      assert(dda.wrong_cell_share === 0 && dda.max_error < 1e-9, `dda against the exact walk: ${JSON.stringify(dda)}`);
      assert(quick.current.map && quick.current.pos.length === 2, `current view: ${JSON.stringify(quick.current).slice(0, 200)}`);
      assert(quick.machine.cores > 0 && /Chrome/.test(quick.machine.user_agent), `machine ${JSON.stringify(quick.machine)}`);
      assert(framesAfter - framesBefore >= 10, `only ${framesAfter - framesBefore} frames drawn during the run`);
      assert(gaps.max < GAP_LIMIT_MS, `largest gap between frames ${gaps.max.toFixed(1)} ms (limit ${GAP_LIMIT_MS})`);
    });

    await check('the chart has a mark per method; the table a row per method', async () => {
      await page.waitForFunction(() => document.querySelector('#lab-chart-yours svg') && !document.getElementById('lab-svg').disabled);
      const marks = await page.$eval('#lab-chart-yours svg', (s) => s.querySelectorAll('g.mark-symbol.role-mark path').length);
      assert(quick && marks === quick.cost.length, `${marks} marks for ${quick && quick.cost.length} methods`);
      const rows = await page.$$eval('#lab-results-table tbody tr', (rs) => rs.map((r) => r.dataset.method));
      assert(JSON.stringify(rows) === JSON.stringify(quick.cost.map((c) => c.label)), `rows ${rows.join(', ')}`);
    });

    let jsonFile = null;
    await check('Download JSON gives the JSON lab_results() gives; Download SVG an SVG', async () => {
      let before = new Set(fs.readdirSync(dl));
      await page.click('#lab-json');
      jsonFile = await download(dl, before);
      const parsed = JSON.parse(fs.readFileSync(jsonFile, 'utf8'));
      assert(JSON.stringify(parsed) === JSON.stringify(quick), 'the downloaded JSON differs from lab_results()');
      before = new Set(fs.readdirSync(dl));
      await page.click('#lab-svg');
      const svg = fs.readFileSync(await download(dl, before), 'utf8');
      assert(/^<svg/.test(svg) && /Speed against accuracy/.test(svg), `SVG starts ${svg.slice(0, 60)}`);
    });

    await check('a results file loaded back shows its chart; a bad file is named', async () => {
      const input = await page.$('#lab-load');
      const bad = path.join(dl, 'not-results.json');
      fs.writeFileSync(bad, '{"cost": 3');
      await input.uploadFile(bad);
      await page.waitForFunction(() => !document.getElementById('lab-error').hidden);
      const msg = await page.$eval('#lab-error', (e) => e.textContent);
      assert(/not-results\.json: not JSON/.test(msg), `error: ${msg}`);
      await page.$eval('#lab-chart-yours', (e) => { e.textContent = ''; });
      await input.uploadFile(jsonFile);
      await page.waitForFunction(() => document.querySelector('#lab-chart-yours svg'));
      const head = await page.$eval('#lab-machines h3', (e) => e.textContent);
      assert(head === `Loaded: ${path.basename(jsonFile)}`, `heading ${head}`);
      assert(await page.$eval('#lab-error', (e) => e.hidden), 'error still shown');
      const marks = await page.$eval('#lab-chart-yours svg', (s) => s.querySelectorAll('g.mark-symbol.role-mark path').length);
      assert(marks === quick.cost.length, `${marks} marks`);
    });

    await check('Cancel stops a full run; the last results stay', async () => {
      await page.$eval('#lab-rays', (e) => { e.value = ''; });
      await page.click('#lab-full');
      await page.waitForFunction(() => raycaster.lab.panel.status().fraction > 0.01, { polling: 100 });
      await page.click('#lab-cancel');
      const s1 = await status(page);
      assert(!s1.running && s1.cancelled, `status ${JSON.stringify(s1)}`);
      assert(/^Cancelled during /.test(s1.stage), `stage ${s1.stage}`);
      await sleep(700);
      const s2 = await status(page);
      assert(s2.fraction === s1.fraction && s2.stage === s1.stage, `still moving: ${JSON.stringify(s1)} then ${JSON.stringify(s2)}`);
      const frames1 = (await page.evaluate(() => raycaster.main.debug_state())).frames;
      await sleep(300);
      assert((await page.evaluate(() => raycaster.main.debug_state())).frames > frames1, 'the game stopped');
      const r = await page.evaluate(() => raycaster.main.lab_results());
      assert(JSON.stringify(r) === JSON.stringify(quick), 'lab_results() changed by a cancelled run');
      assert(!(await page.$eval('#lab-quick', (b) => b.disabled)), 'Quick run still disabled');
    });

    await check('B closes the Lab', async () => {
      await page.focus('#view');
      await page.keyboard.press('KeyB');
      assert(await page.$eval('#lab', (e) => e.hidden), 'still open');
    });

    await check('no page errors', async () => { assert(errors.length === 0, errors.join('; ')); });
  } catch (e) {
    results.push({ name: 'setup', ok: false });
    console.log(`FAIL setup: ${e.stack || e.message}`);
  } finally {
    await browser.close();
    server.close();
    fs.rmSync(dl, { recursive: true, force: true });
  }
  const failed = results.filter((r) => !r.ok).length;
  const f = (x) => (x === undefined ? 'nan' : x.toFixed(1));
  console.log(`LAB ran=${results.length} passed=${results.length - failed} failed=${failed} ` +
              `quick_s=${f(figures.quick_s)} max_gap_ms=${f(figures.max_gap_ms)} lab_gap_ms=${f(figures.lab_gap_ms)}`);
  process.exit(failed ? 1 : 0);
})();
