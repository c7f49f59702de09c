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
  for (const stage of ['none', 'js', 'cast', 'js', 'cast']) {
    await cdp.send('HeapProfiler.collectGarbage');
    await cdp.send('HeapProfiler.startSampling', { samplingInterval: 16,
      includeObjectsCollectedByMajorGC: true, includeObjectsCollectedByMinorGC: true });
    const rays = await page.evaluate((s) => raycaster.bench.alloc_run(s, 16), stage);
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
