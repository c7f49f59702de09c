// `node script/lab-forms.js`: the Lab's quick and full forms one after the
// other in one page of the built app (resources/public; `node script/build.js
// app` first), in each engine of TEST_BROWSERS (default both), while the game
// runs: per method, both forms' ns/ray (median and min-max, warm-up rounds)
// side by side and full / quick, and the bench's full form beside them (below). Prints a table per engine and writes
// bench/results/lab-forms.json. Figures are this machine's at the time.
//
//   node script/lab-forms.js [--fragment 'rays=16&scale=25&threads=1'] [--forms quick,full] [--rays N] [--out FILE]
//
// --rays sets the Lab's "Rays a view" for both forms (default: each form's
// own, 640 both): a method whose cost per ray depends on the rays a view
// (faces walks a view's edges whatever their count) compares like with like.
//
// --fragment sets the page's view (its URL fragment) while the Lab measures:
// a small one makes the running game's own work small, to see how much the
// game slows the Lab.
//
// After the Lab's forms, the same engine times `npm run bench`'s full cost
// (every method, plane projection, samples in turn) in a page of the bench
// (bench/page; `node script/build.js bench` first), and the table gains a
// column for it and the Lab's full form over it: the Lab, run in the game's
// page, against the bench on the same machine a minute later.
'use strict';
const fs = require('fs');
const path = require('path');
const os = require('os');
const { serve } = require('./serve');
const { launch, engines } = require('./browser');
const { FULL, variantsOf } = require('../bench/run');
const { snake } = require('../bench/compare');

const root = path.join(__dirname, '..');
const args = process.argv.slice(2);
const opt = (name, dflt) => { const i = args.indexOf(`--${name}`); return i >= 0 ? args[i + 1] : dflt; };
const known = new Set(['--fragment', '--forms', '--out', '--rays']);
for (let i = 0; i < args.length; i += 2) {
  if (!known.has(args[i]) || args[i + 1] === undefined) {
    console.error(`lab-forms: unknown option or missing value: ${args[i]} (known: ${[...known].join(', ')})`);
    process.exit(2);
  }
}
const FRAGMENT = opt('fragment', '');
const FORMS = opt('forms', 'quick,full').split(',');
for (const f of FORMS) if (!['quick', 'full'].includes(f)) { console.error(`lab-forms: --forms: unknown form "${f}"`); process.exit(2); }
const RAYS = opt('rays', '');
if (RAYS && !(Number.isInteger(Number(RAYS)) && Number(RAYS) >= 16 && Number(RAYS) <= 4096)) {
  console.error(`lab-forms: --rays must be an integer from 16 to 4096, got ${RAYS}`);
  process.exit(2);
}
const OUT = opt('out', path.join(root, 'bench', 'results', 'lab-forms.json'));
const RUN_TIMEOUT_MS = 45 * 60 * 1000;
let benchServer = null;

/** One Lab run of `form` in `page`: its results and the page's frames drawn meanwhile. */
async function labRun(page, form) {
  const before = await page.evaluate(() => [raycaster.main.debug_state().frames, raycaster.main.lab_results()]);
  // the Lab's "Rays a view": the form's own count when empty
  await page.$eval('#lab-rays', (e, n) => { e.value = n; }, RAYS);
  const t0 = Date.now();
  await page.click(form === 'quick' ? '#lab-quick' : '#lab-full');
  // a new result object: its date differs from the last one's
  await page.waitForFunction((d) => { const r = raycaster.main.lab_results(); return r && r.date !== d; },
                             { timeout: RUN_TIMEOUT_MS, polling: 500 }, before[1] && before[1].date);
  const [frames, r] = await page.evaluate(() => [raycaster.main.debug_state().frames, raycaster.main.lab_results()]);
  return { form, seconds: (Date.now() - t0) / 1000, page_frames: frames - before[0], results: r };
}

const fmt = (x, d = 1) => (Number.isFinite(x) ? x.toFixed(d) : '–');
const cell = (c) => (c ? `${fmt(c.ns_per_ray.median)} (${fmt(c.ns_per_ray.min)}–${fmt(c.ns_per_ray.max)}) w${c.warm_up.rounds}${c.warm_up.settled ? '' : '*'}` : '–');

async function engineRun(engine, server) {
  const browser = await launch(engine, engine === 'chromium'
    ? ['--disable-renderer-backgrounding', '--disable-background-timer-throttling', '--disable-backgrounding-occluded-windows']
    : []);
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(RUN_TIMEOUT_MS);
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.setViewport({ width: 1280, height: 800, deviceScaleFactor: 1 });
    await page.goto(`http://127.0.0.1:${server.address().port}/${FRAGMENT ? `#${FRAGMENT}` : ''}`);
    await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 3);
    await page.focus('#view');
    await page.keyboard.press('KeyB');
    await page.waitForFunction(() => window.raycaster.lab && document.getElementById('lab-quick'), { timeout: 60000 });
    const runs = [];
    for (const form of FORMS) {
      console.log(`lab-forms: ${engine}: ${form} form ...`);
      const r = await labRun(page, form);
      console.log(`lab-forms: ${engine}: ${form} form done in ${r.seconds.toFixed(1)} s, ${r.page_frames} page frames`);
      runs.push(r);
    }
    if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);
    console.log(`lab-forms: ${engine}: the bench's full cost ...`);
    const bench = await benchCost(browser, benchServer);
    return { engine, browser: await browser.version(), fragment: FRAGMENT, runs, bench };
  } finally { await browser.close(); }
}

/** `npm run bench`'s full cost of every method (plane) in a new page of `browser` on the bench page: cost entries with labels. */
async function benchCost(browser, benchServer) {
  const page = await browser.newPage();
  try {
    page.setDefaultTimeout(RUN_TIMEOUT_MS);
    await page.goto(`http://127.0.0.1:${benchServer.address().port}/`);
    await page.waitForFunction(() => window.raycaster && window.raycaster.bench);
    const info = snake(await page.evaluate(() => window.raycaster.bench.info()));
    const vs = variantsOf(info.methods, FULL.steps);
    const r = snake(await page.evaluate((configs, ms, n) => window.raycaster.bench.costs(configs, ms, n),
                                        vs.map((v) => ({ method: v.method, step: v.step || 0, projection: 'plane' })),
                                        FULL.costMinMs, FULL.costSamples));
    return vs.map((v, i) => ({ label: v.label, ns_per_ray: r[i].ns_per_ray, warm_up: { rounds: r[i].warm_up.rounds, settled: r[i].warm_up.settled } }));
  } finally { await page.close(); }
}

/** Per method (plane, bench scenes): each form's cost entry, and full / quick. */
function compare(er) {
  const by = Object.fromEntries(er.runs.map((r) => [r.form, r.results]));
  const labels = [...new Set(er.runs.flatMap((r) => r.results.cost.map((c) => c.label)))];
  const find = (form, l) => by[form] && by[form].cost.find((c) => c.label === l && c.projection === 'plane');
  return labels.map((l) => {
    const q = find('quick', l), f = find('full', l), b = (er.bench || []).find((c) => c.label === l);
    return { label: l, quick: q && { ns_per_ray: q.ns_per_ray, spread: q.spread, warm_up_rounds: q.warm_up.rounds, settled: q.warm_up.settled },
             full: f && { ns_per_ray: f.ns_per_ray, spread: f.spread, warm_up_rounds: f.warm_up.rounds, settled: f.warm_up.settled },
             bench: b && { ns_per_ray: b.ns_per_ray, warm_up_rounds: b.warm_up.rounds, settled: b.warm_up.settled },
             full_over_quick: q && f ? f.ns_per_ray.median / q.ns_per_ray.median : null,
             full_over_bench: f && b ? f.ns_per_ray.median / b.ns_per_ray.median : null };
  });
}

(async () => {
  const server = await serve(path.join(root, 'resources', 'public'));
  benchServer = await serve(path.join(root, 'bench', 'page'));
  const out = { date: new Date().toISOString(), cores: os.cpus().length, load_average_at_start: os.loadavg(), engines: {} };
  try {
    for (const engine of engines()) {
      const er = await engineRun(engine, server);
      const rows = compare(er);
      out.engines[engine] = { browser: er.browser, fragment: er.fragment,
                              runs: er.runs.map((r) => ({ form: r.form, seconds: r.seconds, page_frames: r.page_frames,
                                                          lab: r.results.lab, config: r.results.config })),
                              methods: rows, bench: er.bench, results: Object.fromEntries(er.runs.map((r) => [r.form, r.results])) };
      console.log(`\n${engine} (${er.browser})${FRAGMENT ? `, page #${FRAGMENT}` : ''}: ns/ray, median (min–max) wN = warm-up rounds`);
      console.log(`${'method'.padEnd(14)} ${'quick'.padEnd(30)} ${'full'.padEnd(30)} ${'bench (full)'.padEnd(30)} full/quick full/bench`);
      const wu = (x) => x && { ns_per_ray: x.ns_per_ray, warm_up: { rounds: x.warm_up_rounds, settled: x.settled } };
      for (const r of rows) {
        console.log(`${r.label.padEnd(14)} ${cell(wu(r.quick)).padEnd(30)} ${cell(wu(r.full)).padEnd(30)} ${cell(wu(r.bench)).padEnd(30)} ` +
                    `${fmt(r.full_over_quick, 2).padEnd(10)} ${fmt(r.full_over_bench, 2)}`);
      }
      const worstOf = (k) => {
        const xs = rows.map((r) => r[k]).filter(Number.isFinite);
        return xs.length ? Math.max(...xs.map((x) => Math.max(x, 1 / x))) : null;
      };
      for (const [k, what, key] of [['full_over_quick', 'quick/full', 'worst_factor'], ['full_over_bench', 'Lab full/bench', 'worst_bench_factor']]) {
        const worst = worstOf(k);
        if (worst === null) continue;
        out.engines[engine][key] = worst;
        console.log(`worst ${what} disagreement: x${worst.toFixed(2)} (${worst <= 1.5 ? 'within' : 'OUTSIDE'} 1.5x)`);
      }
    }
  } finally { server.close(); benchServer.close(); }
  out.load_average_at_end = os.loadavg();
  fs.mkdirSync(path.dirname(OUT), { recursive: true });
  fs.writeFileSync(OUT, JSON.stringify(out, null, 1) + '\n');
  console.log(`lab-forms: wrote ${path.relative(root, OUT)}`);
})().catch((e) => { console.error(`lab-forms: ${e.stack || e.message}`); process.exit(1); });
