// End-to-end checks of the Lab panel (raycaster.lab.panel) in headless
// Chromium. Builds nothing: run `node script/build.js app` first (npm test
// does; it builds the Lab's bundle and files with the page). Prints one line
// per check and a machine-readable last line:
//   LAB ran=<n> passed=<n> failed=<n> quick_s=<f> max_gap_ms=<f> lab_gap_ms=<f> frames=<n> slices=<n>
//       max_overrun_rays=<n>
// The checks assert counts (methods, rays, warm-up rounds, frames drawn),
// never durations: the durations (the run, frame gaps, slices) are printed.
// Exits non-zero when a check fails. E2E_VERBOSE=1 prints browser console output.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { serve } = require('../script/serve');
const { launch } = require('../script/chromium');
const { WAIT_MS } = require('./tabs');

const root = path.join(__dirname, '..');
// a fixed small size: the canvas at 640 x 320, the quick form at 64 rays a view
const VIEWPORT = { width: 800, height: 900, deviceScaleFactor: 1 };
const RAYS = 64;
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
                                 && document.querySelector('#lab-chart-ref svg'), { timeout: WAIT_MS });
      // (vega and vega-lite load inside the chart worker: the drawn chart shows them)
      for (const f of ['/js/lab/lab.js', '/js/lab/chart-specs.js', '/js/lab/reference.json']) {
        assert(requested.includes(f), `${f} not fetched`);
      }
      const ref = await page.$eval('#lab-machines', (e) => e.textContent);
      assert(/Reference run/.test(ref) && /cores/.test(ref), `machines: ${ref}`);
      assert(await page.evaluate(() => raycaster.main.lab_results()) === null, 'lab_results() not null before a run');
    });

    let quick = null;
    await check(`the quick form at ${RAYS} rays a view: every registry method, finite figures, the page draws on`, async () => {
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
      // the game goes on: the page's own frame counter moved during the run
      figures.frames = framesAfter - framesBefore;
      assert(framesAfter > framesBefore, `the page drew no frame during the run (${framesBefore} -> ${framesAfter})`);
      // the Lab's slices are bounded in work: past its deadline a slice casts
      // one step at most (a chunk of chunk_rays for a cost, a view part or 32
      // exact rays for an accuracy), whatever the machine's speed
      const lab = quick.lab;
      figures.slices = lab.slices;
      figures.max_overrun_rays = lab.max_overrun_rays;
      // on both scenes the cost of every variant (one stage, samples in turn) and the accuracy
      // of each (a stage each), then faces beside dda on the current view
      const stages = 2 * (1 + labels.length) + 1;
      assert(Number.isInteger(lab.slices) && lab.slices >= stages, `slices ${lab.slices} for ${stages} stages`);
      assert(lab.frames === lab.slices, `the Lab counted ${lab.frames} frames and ${lab.slices} slices: one slice a frame`);
      // (a faces step is a frame a method at most: a frame cannot be cut)
      const bound = Math.max(lab.chunk_rays, lab.ray_chunk, lab.exact_chunk, lab.faces_step_rays);
      assert(lab.chunk_rays > 0 && lab.max_overrun_rays > 0 && lab.max_overrun_rays <= bound,
             `a slice cast ${lab.max_overrun_rays} rays past its deadline (bound ${bound})`);
      assert(lab.max_slice_rays >= lab.max_overrun_rays && lab.rays >= lab.max_slice_rays,
             `rays: ${lab.rays} in all, ${lab.max_slice_rays} the most in a slice`);
      // the page holds its drawing while a method is timed (cost stages), draws during the accuracy stages
      assert(lab.held_frames > 0 && lab.held_frames < lab.frames, `held ${lab.held_frames} of ${lab.frames} frames`);
      console.log(`     the page held its drawing ${lab.held_frames} of the Lab's ${lab.frames} frames`);
      console.log(`     work: ${lab.slices} slices, ${lab.rays} rays, at most ${lab.max_slice_rays} in a slice, ` +
                  `at most ${lab.max_overrun_rays} past a slice's deadline (bound ${bound})`);
    });

    await check('every figure of the quick run says its warm-up rounds and its spread', async () => {
      assert(quick, 'no quick run');
      const rule = quick.config.warm;
      assert(rule && rule.min_rounds >= 2 && rule.max_rounds >= rule.min_rounds && rule.tolerance > 0 && rule.round_ms > 0,
             `config.warm ${JSON.stringify(rule)}`);
      const rounds = [];
      for (const part of [quick, quick.current]) {
        for (const c of part.cost) {
          const w = c.warm_up;
          assert(w && Number.isInteger(w.rounds) && w.rounds >= rule.min_rounds && w.rounds <= rule.max_rounds,
                 `${c.label}: warm-up ${JSON.stringify(w)}`);
          assert(typeof w.settled === 'boolean', `${c.label}: settled ${w.settled}`);
          assert(Array.isArray(w.ns_per_ray) && w.ns_per_ray.length === w.rounds && w.per_unit_ms.length === w.rounds,
                 `${c.label}: a figure per warm-up round`);
          const s = c.ns_per_ray;
          assert(s.n === quick.config.samples && c.ms_per_pass.length === s.n, `${c.label}: ${s.n} samples`);
          assert(s.min <= s.q1 && s.q1 <= s.median && s.median <= s.q3 && s.q3 <= s.max, `${c.label}: spread ${JSON.stringify(s)}`);
          assert(Number.isFinite(c.spread) && Math.abs(c.spread - (s.max - s.min) / s.median) < 1e-9, `${c.label}: spread ${c.spread}`);
          rounds.push(`${c.label} ${w.rounds}${w.settled ? '' : '*'}`);
        }
      }
      // the table shows both; the note beside it counts the wide ones
      const rows = await page.$$eval('#lab-results-table tbody tr', (rs) => rs.map((r) => [r.dataset.warmUp, r.children[1].textContent]));
      assert(rows.length === quick.cost.length, `${rows.length} rows`);
      quick.cost.forEach((c, i) => {
        assert(rows[i][0] === `${c.warm_up.rounds}${c.warm_up.settled ? '' : '*'}`, `${c.label}: row warm-up ${rows[i][0]}`);
        assert(/\(.+–.+\)/.test(rows[i][1]), `${c.label}: row ns/ray ${rows[i][1]}`);
      });
      const wide = [quick, quick.current].flatMap((p) => p.cost).filter((c) => c.spread > 0.2).length;
      const note = await page.$eval('#lab-trust', (e) => [e.dataset.wide, e.textContent]);
      assert(Number(note[0]) === wide, `the note counts ${note[0]} wide figures, the JSON ${wide}`);
      assert(wide === 0 ? /Every figure/.test(note[1]) : /Too wide to trust/.test(note[1]), `note: ${note[1]}`);
      console.log(`     warm-up rounds: ${rounds.join(', ')}; ${wide} figures spread over 20 %`);
    });

    await check('the chart has a mark per method; the table a row per method', async () => {
      await page.waitForFunction(() => document.querySelector('#lab-chart-yours svg') && !document.getElementById('lab-svg').disabled);
      const marks = await page.$eval('#lab-chart-yours svg', (s) => s.querySelectorAll('g.mark-symbol.role-mark path').length);
      assert(quick && marks === quick.cost.length, `${marks} marks for ${quick && quick.cost.length} methods`);
      const rows = await page.$$eval('#lab-results-table tbody tr', (rs) => rs.map((r) => r.dataset.method));
      assert(JSON.stringify(rows) === JSON.stringify(quick.cost.map((c) => c.label)), `rows ${rows.join(', ')}`);
    });

    await check('faces beside dda on the current view: a row per column count, walks and cast time charted', async () => {
      assert(quick, 'no quick run');
      const f = quick.faces;
      assert(f && f.poses === 1 && f.reps === quick.config.faces.reps && f.rounds === quick.config.faces.rounds,
             `faces ${JSON.stringify(f && { poses: f.poses, reps: f.reps, rounds: f.rounds })}`);
      assert(JSON.stringify(f.rows.map((r) => r.columns)) === JSON.stringify(f.columns) && f.columns.length >= 2,
             `columns ${f.rows.map((r) => r.columns)} of ${f.columns}`);
      for (const r of f.rows) {
        assert(r.map === quick.current.map, `row of ${r.map}, the current map ${quick.current.map}`);
        assert(r.differing_frames === 0, `${r.columns} columns: faces differs from dda in ${r.differing_frames} frames`);
        assert(r.walks >= 1 && r.walks_max <= r.columns, `${r.columns} columns: ${r.walks} walks (most ${r.walks_max})`);
        // the times are the clock's (printed below, not asserted); the batches lasted min_ms by their warm-up
        assert(typeof r.dda_ms === 'number' && typeof r.faces_ms === 'number', `${r.columns} columns: ${JSON.stringify(r)}`);
        assert(r.batch_frames.dda >= f.reps && r.batch_frames.faces >= f.reps, `${r.columns} columns: batches ${JSON.stringify(r.batch_frames)}`);
      }
      // the third chart of the run: two facets (walks, cast time), a line per method
      const titles = await page.$$eval('#lab-chart-yours svg', (ss) => ss.map((s) => s.textContent));
      assert(titles.length === 3 && /faces beside dda/.test(titles[2]) && /rays walked per frame/.test(titles[2]),
             `${titles.length} charts; the last: ${(titles[2] || '').slice(0, 120)}`);
      console.log(`     faces on ${quick.current.map}: ${f.rows.map((r) => `${r.columns} columns ${r.walks} walks, ` +
                  `${r.faces_ms.toFixed(3)} ms against dda's ${r.dda_ms.toFixed(3)}`).join('; ')} (printed, not asserted)`);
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
      // the game goes on: its frame counter moves again (awaited, not timed)
      const frames1 = (await page.evaluate(() => raycaster.main.debug_state())).frames;
      await page.waitForFunction((f) => raycaster.main.debug_state().frames > f, { timeout: WAIT_MS, polling: 50 }, frames1)
        .catch(() => { throw new Error(`the game stopped at frame ${frames1}`); });
      const r = await page.evaluate(() => raycaster.main.lab_results());
      assert(JSON.stringify(r) === JSON.stringify(quick), 'lab_results() changed by a cancelled run');
      assert(!(await page.$eval('#lab-quick', (b) => b.disabled)), 'Quick run still disabled');
    });

    await check('B closes the Lab', async () => {
      await page.focus('#view');
      await page.keyboard.press('KeyB');
      assert(await page.$eval('#lab', (e) => e.hidden), 'still open');
    });

    await check('a run asked for while the charts are drawn waits for them, then measures', async () => {
      // a page of its own whose chart worker's script is held back until the test lets it load
      const p2 = await browser.newPage();
      const errors2 = [];
      p2.on('pageerror', (e) => errors2.push(e.message));
      let held = null;
      let released = false;
      const release = async () => { if (held && !released) { released = true; await held.continue(); } };
      // the request reaches this process some time after the page asked for
      // it (after its "Drawing" line, on a busy machine): awaited, bounded
      let onHeld;
      const heldSeen = new Promise((r) => { onHeld = r; });
      await p2.setRequestInterception(true);
      p2.on('request', (r) => {
        if (new URL(r.url()).pathname === '/js/lab/chart-specs.js' && !held) { held = r; onHeld(); }
        else r.continue();
      });
      try {
        await p2.setViewport(VIEWPORT);
        await p2.goto(url);
        await p2.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 3);
        await p2.focus('#view');
        await p2.keyboard.press('KeyB');
        await p2.waitForFunction(() => window.raycaster.lab && document.getElementById('lab-quick'));
        await p2.waitForFunction(() => document.getElementById('lab-chart-ref').textContent.startsWith('Drawing'), { polling: 50 });
        await Promise.race([heldSeen, sleep(WAIT_MS)]);
        assert(held, `the chart worker was not requested in ${WAIT_MS} ms`);
        await p2.click('#lab-quick');
        await p2.waitForFunction(() => /^Waiting for the charts/.test(raycaster.lab.panel.status().stage), { polling: 50 });
        // the game goes on meanwhile (awaited frames), and the run has not sliced
        const f0 = (await p2.evaluate(() => raycaster.main.debug_state())).frames;
        await p2.waitForFunction((f) => raycaster.main.debug_state().frames > f + 5, { timeout: WAIT_MS, polling: 50 }, f0);
        const s = await p2.evaluate(() => raycaster.lab.panel.status());
        assert(s.running && s.fraction === 0 && /^Waiting for the charts/.test(s.stage), `status ${JSON.stringify(s)}`);
        await release();
        await p2.waitForFunction(() => document.querySelector('#lab-chart-ref svg'));
        await p2.waitForFunction(() => /^Measuring /.test(raycaster.lab.panel.status().stage), { polling: 50 });
        await p2.click('#lab-cancel');
        assert(errors2.length === 0, errors2.join('; '));
      } finally {
        await release();
        await p2.close();
      }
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
  const n = (x) => (x === undefined ? 'nan' : String(x));
  console.log(`LAB ran=${results.length} passed=${results.length - failed} failed=${failed} ` +
              `quick_s=${f(figures.quick_s)} max_gap_ms=${f(figures.max_gap_ms)} lab_gap_ms=${f(figures.lab_gap_ms)} ` +
              `frames=${n(figures.frames)} slices=${n(figures.slices)} max_overrun_rays=${n(figures.max_overrun_rays)}`);
  process.exit(failed ? 1 : 0);
})();
