// `node bench/forms_compare.js`: `npm run bench`'s quick and full forms of the
// cost (plane projection) and of the cljs / plain-JS ratio, one after the
// other in one bench page of one headless Chromium (bench/page; builds it
// unless --no-build): per method both forms' ns/ray side by side, full /
// quick, and both ratios. Prints a table, writes bench/results/forms-compare.json.
//
//   node bench/forms_compare.js [--no-build]
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { snake } = require('./compare');
const { FULL, QUICKCFG } = require('./run');

const root = path.join(__dirname, '..');
const args = process.argv.slice(2);
for (const a of args) if (a !== '--no-build') { console.error(`forms_compare: unknown option ${a}`); process.exit(2); }

async function main() {
  if (!args.includes('--no-build')) {
    console.log('forms_compare: building the bench page (node script/build.js bench) ...');
    require('../script/build').build(['bench']);
  }
  const { serve } = require('../script/serve');
  const { launch } = require('../script/browser');
  const server = await serve(path.join(__dirname, 'page'));
  const browser = await launch('chromium', ['--disable-renderer-backgrounding', '--disable-background-timer-throttling',
                                            '--disable-backgrounding-occluded-windows']);
  const out = { date: new Date().toISOString(), cores: os.cpus().length, load_average_at_start: os.loadavg(), forms: {} };
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(600000);
    page.on('pageerror', (e) => console.error(`bench page error: ${e.message}`));
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && window.raycaster.bench && window.plainDda);
    // `fn` names an export of raycaster.bench, or of a namespace under it ('plain.plain_compare')
    const call = (fn, ...a) => page.evaluate((f, xs) => f.split('.').reduce((o, k) => o[k], window.raycaster.bench)(...xs), fn, a)
      .then(snake);
    out.chromium = await browser.version();
    const info = await call('info');
    for (const [form, cfg] of [['quick', QUICKCFG], ['full', FULL]]) {
      const variants = info.methods.flatMap((m) => (m.stepped
        ? cfg.steps.map((s) => ({ method: m.id, step: s, label: `${m.label} ${s}` }))
        : [{ method: m.id, step: null, label: m.label }]));
      const cost = [];
      for (const v of variants) {
        cost.push({ label: v.label, ...(await call('cost', v.method, v.step || 0, 'plane', cfg.costMinMs, cfg.costSamples)) });
      }
      const pj = await call('plain.plain_compare', cfg.compareMinMs, cfg.compareSamples);
      out.forms[form] = { cost, plain_js: pj };
      console.log(`forms_compare: ${form}: ${cost.length} methods, cljs/JS ${pj.ratio_cast.toFixed(3)}`);
    }
  } finally {
    await browser.close();
    server.close();
  }
  const q = out.forms.quick, f = out.forms.full;
  out.methods = q.cost.filter((c) => f.cost.some((x) => x.label === c.label)).map((c) => {
    const x = f.cost.find((y) => y.label === c.label);
    return { label: c.label, quick: c.ns_per_ray, full: x.ns_per_ray, quick_warm_up: c.warm_up.rounds,
             full_warm_up: x.warm_up.rounds, full_over_quick: x.ns_per_ray.median / c.ns_per_ray.median };
  });
  out.ratio = { quick: q.plain_js.ratio_cast, full: f.plain_js.ratio_cast,
                difference: q.plain_js.ratio_cast - f.plain_js.ratio_cast,
                quick_samples: q.plain_js.ratio_cast_samples, full_samples: f.plain_js.ratio_cast_samples };
  out.load_average_at_end = os.loadavg();
  const n = (x) => x.toFixed(1);
  console.log(`\n${'method'.padEnd(14)} ${'quick ns/ray (min–max) w'.padEnd(30)} ${'full ns/ray (min–max) w'.padEnd(30)} full/quick`);
  for (const m of out.methods) {
    console.log(`${m.label.padEnd(14)} ${`${n(m.quick.median)} (${n(m.quick.min)}–${n(m.quick.max)}) w${m.quick_warm_up}`.padEnd(30)} ` +
                `${`${n(m.full.median)} (${n(m.full.min)}–${n(m.full.max)}) w${m.full_warm_up}`.padEnd(30)} ${m.full_over_quick.toFixed(2)}`);
  }
  const worst = Math.max(...out.methods.map((m) => Math.max(m.full_over_quick, 1 / m.full_over_quick)));
  out.worst_factor = worst;
  console.log(`worst quick/full disagreement x${worst.toFixed(2)}; cljs/JS ratio quick ${out.ratio.quick.toFixed(3)}, ` +
              `full ${out.ratio.full.toFixed(3)} (difference ${out.ratio.difference.toFixed(3)})`);
  const file = path.join(__dirname, 'results', 'forms-compare.json');
  fs.writeFileSync(file, JSON.stringify(out, null, 1) + '\n');
  console.log(`forms_compare: wrote ${path.relative(root, file)}`);
}

main().catch((e) => { console.error(`forms_compare: ${e.stack || e.message}`); process.exit(1); });
