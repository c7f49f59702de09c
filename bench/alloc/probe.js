// `node bench/alloc/probe.js [--js-flags=...]`: what V8 allocates in the
// plain JS DDA loop of bench/page/plain-dda.js inside headless Chromium, on
// 640 rays per frame, under the same sampling heap profiler (16-byte interval)
// as npm run bench. Prints bytes per ray after each warm-up length, the
// optimisation tier (%GetOptimizationStatus) and which functions allocated.
'use strict';
const fs = require('fs');
const path = require('path');
const { launch } = require('../../script/chromium');
const { BOX_SCENE, sampleBytes, topAllocators } = require('./box');

const dda = fs.readFileSync(path.join(__dirname, '..', 'page', 'plain-dda.js'), 'utf8');
const statusScript = 'window.status_ = () => %GetOptimizationStatus(plainDda);';

(async () => {
  const extra = process.argv.slice(2);
  const browser = await launch(['--js-flags=--allow-natives-syntax' + (extra.length ? ' ' + extra.join(' ') : '')]);
  const page = await browser.newPage();
  await page.setContent('<html><body></body></html>');
  await page.addScriptTag({ content: dda });
  await page.addScriptTag({ content: BOX_SCENE });
  await page.addScriptTag({ content: statusScript });
  const cdp = await page.createCDPSession();
  await cdp.send('HeapProfiler.enable');
  let warmed = 0;
  for (const warm of [0, 20, 60, 200, 2000]) {
    await page.evaluate((k) => window.boxFrames(k), warm - warmed);
    warmed = warm;
    const { rays, total, by } = await sampleBytes(cdp, () => page.evaluate(() => window.boxFrames(16)),
                                                  (f) => `${f.functionName || '(anon)'}:${f.lineNumber}`);
    warmed += 16;
    const status = await page.evaluate(() => window.status_());
    const top = topAllocators(by, rays, 3, ', ');
    console.log(`warm-up ${String(warm).padStart(4)} frames: ${(total / rays).toFixed(2)} B/ray; ` +
                `status ${status.toString(2)} (bit 4 TurboFan, bit 15 Maglev); ${top}`);
  }
  await browser.close();
})().catch((e) => { console.error(e); process.exit(1); });
