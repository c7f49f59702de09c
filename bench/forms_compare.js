// `node bench/forms_compare.js`: `npm run bench`'s quick and full forms of the
// cost (plane projection, every method's samples in turn, as the bench times them) and of the cljs / plain-JS ratio, one after the
// other in one bench page (bench/page; builds it unless --no-build), in each
// engine of --browsers (default chromium,firefox) in turn: per method both
// forms' ns/ray side by side, full / quick, and both ratios. --order names
// the forms in the order they run in the page (default quick,full: the quick
// form in a fresh page, as CI's smoke run times it; a form may repeat, as in
// full,quick,full, and the comparison takes each form's last run). Prints a
// table per engine, writes bench/results/forms-compare.json.
//
//   node bench/forms_compare.js [--no-build] [--browsers chromium,firefox] [--order quick,full]
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { snake } = require('./compare');
const { FULL, QUICKCFG, variantsOf } = require('./run');

const root = path.join(__dirname, '..');
const FORMS = { quick: QUICKCFG, full: FULL };

function parseArgs(argv) {
  const o = { build: true, browsers: 'chromium,firefox', order: 'quick,full' };
  const fail = (msg) => { console.error(`forms_compare: ${msg}`); process.exit(2); };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--no-build') o.build = false;
    else if (a === '--browsers' || a === '--order') {
      if (i + 1 >= argv.length) fail(`${a} needs a value`);
      o[a.slice(2)] = argv[++i];
    } else fail(`unknown option ${a}`);
  }
  o.order = o.order.split(',').map((s) => s.trim());
  for (const f of o.order) if (!FORMS[f]) fail(`--order: unknown form "${f}" (known: quick, full)`);
  if (!o.order.includes('quick') || !o.order.includes('full')) fail('--order must name both quick and full');
  return o;
}

/** Both forms of one engine's bench page, in `order`: `{browser, runs, forms, methods, ratio, worst_factor}`. */
async function compareIn(engine, server, order) {
  const { launch } = require('../script/browser');
  const args = engine === 'chromium'
    ? ['--disable-renderer-backgrounding', '--disable-background-timer-throttling', '--disable-backgrounding-occluded-windows']
    : [];
  const browser = await launch(engine, args);
  const out = { browser: await browser.version(), load_average_at_start: os.loadavg(), runs: [] };
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(900000);
    page.on('pageerror', (e) => console.error(`bench page error: ${e.message}`));
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && window.raycaster.bench && window.plainDda);
    // `fn` names an export of raycaster.bench, or of a namespace under it ('plain.plain_compare')
    const call = (fn, ...a) => page.evaluate((f, xs) => f.split('.').reduce((o, k) => o[k], window.raycaster.bench)(...xs), fn, a)
      .then(snake);
    const info = await call('info');
    for (const form of order) {
      const cfg = FORMS[form];
      const variants = variantsOf(info.methods, cfg.steps);
      const costs = await call('costs', variants.map((v) => ({ method: v.method, step: v.step || 0, projection: 'plane' })),
                               cfg.costMinMs, cfg.costSamples);
      const cost = variants.map((v, i) => ({ label: v.label, ...costs[i] }));
      const pj = await call('plain.plain_compare', cfg.compareMinMs, cfg.compareSamples);
      out.runs.push({ form, cost, plain_js: pj });
      console.log(`forms_compare: ${engine}: ${form}: ${cost.length} methods, cljs/JS ${pj.ratio_cast.toFixed(3)}`);
    }
  } finally {
    await browser.close();
  }
  const last = (form) => out.runs.filter((r) => r.form === form).pop();
  const q = last('quick'), f = last('full');
  out.methods = q.cost.filter((c) => f.cost.some((x) => x.label === c.label)).map((c) => {
    const x = f.cost.find((y) => y.label === c.label);
    return { label: c.label, quick: c.ns_per_ray, full: x.ns_per_ray, quick_warm_up: c.warm_up.rounds,
             full_warm_up: x.warm_up.rounds, full_over_quick: x.ns_per_ray.median / c.ns_per_ray.median };
  });
  out.ratio = { quick: q.plain_js.ratio_cast, full: f.plain_js.ratio_cast,
                difference: q.plain_js.ratio_cast - f.plain_js.ratio_cast,
                quick_samples: q.plain_js.ratio_cast_samples, full_samples: f.plain_js.ratio_cast_samples };
  out.worst_factor = Math.max(...out.methods.map((m) => Math.max(m.full_over_quick, 1 / m.full_over_quick)));
  out.load_average_at_end = os.loadavg();
  return out;
}

function print(engine, r) {
  const n = (x) => x.toFixed(1);
  console.log(`\n${engine} (${r.browser})`);
  console.log(`${'method'.padEnd(14)} ${'quick ns/ray (min–max) w'.padEnd(30)} ${'full ns/ray (min–max) w'.padEnd(30)} full/quick`);
  for (const m of r.methods) {
    console.log(`${m.label.padEnd(14)} ${`${n(m.quick.median)} (${n(m.quick.min)}–${n(m.quick.max)}) w${m.quick_warm_up}`.padEnd(30)} ` +
                `${`${n(m.full.median)} (${n(m.full.min)}–${n(m.full.max)}) w${m.full_warm_up}`.padEnd(30)} ${m.full_over_quick.toFixed(2)}`);
  }
  console.log(`worst quick/full disagreement x${r.worst_factor.toFixed(2)}; cljs/JS ratio quick ${r.ratio.quick.toFixed(3)}, ` +
              `full ${r.ratio.full.toFixed(3)} (difference ${r.ratio.difference.toFixed(3)})`);
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const { engines } = require('../script/browser');
  let names;
  try { names = engines(o.browsers); } catch (e) { console.error(`forms_compare: --browsers: ${e.message}`); process.exit(2); }
  if (o.build) {
    console.log('forms_compare: building the bench page (node script/build.js bench) ...');
    require('../script/build').build(['bench']);
  }
  const { serve } = require('../script/serve');
  const server = await serve(path.join(__dirname, 'page'));
  const out = { date: new Date().toISOString(), cores: os.cpus().length, order: o.order, engines: {} };
  try {
    for (const e of names) out.engines[e] = await compareIn(e, server, o.order);
  } finally {
    server.close();
  }
  for (const e of names) print(e, out.engines[e]);
  const file = path.join(__dirname, 'results', 'forms-compare.json');
  fs.writeFileSync(file, JSON.stringify(out, null, 1) + '\n');
  console.log(`forms_compare: wrote ${path.relative(root, file)}`);
}

main().catch((e) => { console.error(`forms_compare: ${e.stack || e.message}`); process.exit(1); });
