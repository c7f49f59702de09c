// `node bench/alloc/bench-probe.js`: the allocation stage of npm run bench
// ("cast" = raycaster.cast/cast-all! through cast-view!, "js" = the plain JS
// DDA), run on the built benchmark page (node script/build.js bench) under
// the same sampling heap profiler, with the bytes attributed to the
// functions that allocated them.
'use strict';
const path = require('path');
const { launch } = require('../../script/chromium');
const { serve } = require('../../script/serve');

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
  await page.evaluate(`(() => {
    const w = 24, h = 24, tiles = new Uint16Array(w * h);
    for (let x = 0; x < w; x++) { tiles[x] = 1; tiles[(h - 1) * w + x] = 1; }
    for (let y = 0; y < h; y++) { tiles[y * w] = 1; tiles[y * w + w - 1] = 1; }
    const n = 640, dx = new Float64Array(n), dy = new Float64Array(n);
    const len = new Float64Array(n), cell = new Int32Array(n);
    for (let i = 0; i < n; i++) { const a = -0.6 + 1.2 * i / n; dx[i] = Math.cos(a); dy[i] = Math.sin(a); }
    window.boxFrames = (k) => { for (let j = 0; j < k; j++) plainDda(tiles, w, h, 5.5, 7.3, dx, dy, n, Infinity, len, cell); return k * n; };
    boxFrames(200); })()`);
  for (const stage of ['none', 'js', 'cast', 'box', 'js', 'cast', 'box']) {
    await cdp.send('HeapProfiler.collectGarbage');
    await cdp.send('HeapProfiler.startSampling', { samplingInterval: 16,
      includeObjectsCollectedByMajorGC: true, includeObjectsCollectedByMinorGC: true });
    const rays = await page.evaluate((s) => (s === 'box' ? window.boxFrames(16) : raycaster.bench.alloc_run(s, 16)), stage);
    const { profile } = await cdp.send('HeapProfiler.stopSampling');
    const by = new Map();
    let total = 0;
    const walk = (nd) => { total += nd.selfSize; const k = `${nd.callFrame.functionName || '(anon)'}@${nd.callFrame.url.split('/').pop()}:${nd.callFrame.lineNumber}:${nd.callFrame.columnNumber}`;
                           by.set(k, (by.get(k) || 0) + nd.selfSize); (nd.children || []).forEach(walk); };
    walk(profile.head);
    const top = [...by].filter(([, b]) => b > 0).sort((a, b) => b[1] - a[1]).slice(0, 4)
      .map(([k, b]) => `${k} ${(b / Math.max(rays, 1)).toFixed(1)} B/ray`).join('; ');
    console.log(`${stage}: ${total} bytes, ${rays} rays, ${(total / Math.max(rays, 1)).toFixed(1)} B/ray; ${top}`);
  }
  await browser.close();
  server.close();
})().catch((e) => { console.error(e); process.exit(1); });
