// `node bench/alloc/bench-probe.js`: the allocation stage of npm run bench
// ("cast" = raycaster.cast/cast-all! through cast-view!, "js" = the plain JS
// DDA), run on the built benchmark page (node script/build.js bench) under
// the same sampling heap profiler, with the bytes attributed to the
// functions that allocated them.
'use strict';
const path = require('path');
const { launch } = require('../../script/chromium');
const { serve } = require('../../script/serve');
const { BOX_SCENE, sampleBytes, topAllocators } = require('./box');

(async () => {
  const server = await serve(path.join(__dirname, '..', 'page'));
  const browser = await launch(['--js-flags=--allow-natives-syntax ' + process.argv.slice(2).join(' ')]);
  const page = await browser.newPage();
  await page.goto(`http://127.0.0.1:${server.address().port}/`);
  await page.evaluate(() => raycaster.bench.alloc_prepare(1920));
  console.log('plainDda status', (await page.evaluate('%GetOptimizationStatus(plainDda)')).toString(2));
  const cdp = await page.createCDPSession();
  await cdp.send('HeapProfiler.enable');
  // the probe's own rays (bench/alloc/probe.js: a 24x24 box, 640 rays), on this page
  await page.evaluate(BOX_SCENE);
  await page.evaluate(() => window.boxFrames(200));
  for (const stage of ['none', 'js', 'cast', 'box', 'js', 'cast', 'box']) {
    const { rays, total, by } = await sampleBytes(cdp,
      () => page.evaluate((s) => (s === 'box' ? window.boxFrames(16) : raycaster.bench.alloc_run(s, 16)), stage),
      (f) => `${f.functionName || '(anon)'}@${f.url.split('/').pop()}:${f.lineNumber}:${f.columnNumber}`);
    const top = topAllocators(by, rays, 4, '; ');
    console.log(`${stage}: ${total} bytes, ${rays} rays, ${(total / Math.max(rays, 1)).toFixed(1)} B/ray; ${top}`);
  }
  await browser.close();
  server.close();
})().catch((e) => { console.error(e); process.exit(1); });
