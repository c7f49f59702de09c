// `node bench/plain_probe.js`: where the cljs DDA's time goes against the plain
// JavaScript DDA (npm run bench's stage 7, plain-compare). On the bench page in
// headless Chromium, on the same aimed rays, raycaster.bench.plain/plain-probe times
// plainDda (bench/page/plain-dda.js), plain-JS variants that each add one piece
// of cast-dda!'s work to it, and all of it (bench/page/plain-variants.js), and
// the cljs walk, interleaved; every variant's results are checked against the
// cljs walk's first. Prints a table and writes bench/results/plain-probe.json;
// exits 1 when a variant disagrees with the cljs walk.
//
//   node bench/plain_probe.js [--samples 15] [--min-ms 20] [--no-build]
// (each timed function warms up first under raycaster.lab.warmup/rule)
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execSync } = require('child_process');
const { snake } = require('./compare');

const root = path.join(__dirname, '..');
const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1] : dflt;
};
const SAMPLES = Number(opt('samples', 15));
const MIN_MS = Number(opt('min-ms', 20));
for (const [k, v] of [['samples', SAMPLES], ['min-ms', MIN_MS]]) {
  if (!(Number.isInteger(v) && v >= 1)) {
    console.error(`plain_probe: --${k} must be a positive integer, got ${opt(k)}`);
    process.exit(2);
  }
}
const known = new Set(['--samples', '--min-ms', '--no-build']);
for (let i = 0; i < args.length; i++) {
  if (!known.has(args[i])) { console.error(`plain_probe: unknown option ${args[i]}`); process.exit(2); }
  if (args[i] !== '--no-build') i++;
}

const git = (cmd) => {
  try { return execSync(`git ${cmd}`, { cwd: root, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim(); }
  catch (e) { return null; }
};


async function main() {
  if (!args.includes('--no-build')) {
    console.log('plain_probe: building the bench page (node script/build.js bench) ...');
    require('../script/build').build(['bench']);
  }
  const { serve } = require('../script/serve');
  const { launch } = require('../script/browser');
  const server = await serve(path.join(__dirname, 'page'));
  const browser = await launch('chromium', ['--disable-renderer-backgrounding', '--disable-background-timer-throttling',
                                            '--disable-backgrounding-occluded-windows']);
  let res;
  const t0 = Date.now();
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(120000);
    page.on('pageerror', (e) => console.error(`bench page error: ${e.message}`));
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && window.raycaster.bench && window.plainDda && window.plainVariants);
    res = snake(await page.evaluate((a, b) => window.raycaster.bench.plain.plain_probe(a, b), MIN_MS, SAMPLES));
    res.chromium = await browser.version();
  } finally {
    await browser.close();
    server.close();
  }
  res.seconds = (Date.now() - t0) / 1000;
  res.commit = (git('rev-parse --short HEAD') || 'unknown') + (git('status --porcelain -- src bench') ? '+dirty' : '');
  res.load_average = os.loadavg().map((x) => +x.toFixed(2));
  res.date = new Date().toISOString();
  const file = path.join(root, 'bench', 'results', 'plain-probe.json');
  fs.writeFileSync(file, JSON.stringify(res, null, 2) + '\n');

  console.log(`${res.views} views, ${res.rays} rays; ${res.samples} interleaved samples of >= ${res.min_ms} ms; ` +
              `${res.chromium}, load average ${res.load_average.join(' ')}`);
  console.log('ns/ray = median over samples (q1-q3); speed = median over samples of plainDda time / variant time');
  console.log('variant    outs   ns/ray (q1-q3)        +ns/ray  speed  mismatches (len, cell, other)  adds to plainDda');
  const base = res.variants[0].ns_per_ray.median;
  let bad = 0;
  for (const v of res.variants) {
    const s = v.ns_per_ray;
    const c = v.check;
    const mism = c ? `${c.len_mismatch}, ${c.cell_mismatch}, ${c.other_mismatch}` : '(reference)';
    if (c && (c.len_mismatch || c.cell_mismatch || c.other_mismatch)) bad++;
    console.log(`${v.name.padEnd(10)} ${String(v.outputs).padStart(4)}  ${s.median.toFixed(1).padStart(6)} ` +
                `(${s.q1.toFixed(1)}-${s.q3.toFixed(1)})`.padEnd(16) +
                `${(s.median - base >= 0 ? '+' : '') + (s.median - base).toFixed(1)}`.padStart(8) +
                `  ${v.speed_vs_plain.toFixed(3)}  ${mism.padEnd(29)}  ${v.adds}`);
  }
  console.log(`wrote ${path.relative(root, file)} (${res.seconds.toFixed(1)} s in the browser)`);
  if (bad) { console.error(`plain_probe: ${bad} variant(s) disagree with the cljs walk`); process.exit(1); }
}

main().catch((e) => { console.error(`plain_probe: ${e.message}`); process.exit(1); });
