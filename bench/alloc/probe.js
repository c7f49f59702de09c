// `node bench/alloc/probe.js [--js-flags=...]`: what V8 allocates in the
// plain JS DDA loop of bench/page/plain-dda.js inside headless Chromium, on
// 640 rays per frame, under the same sampling heap profiler (16-byte interval)
// as npm run bench. Prints bytes per ray after each warm-up length, the
// optimisation tier (%GetOptimizationStatus) and which functions allocated.
'use strict';
const fs = require('fs');
const path = require('path');
const { launch } = require('../../script/chromium');

const dda = fs.readFileSync(path.join(__dirname, '..', 'page', 'plain-dda.js'), 'utf8');
const setup = `
  const w = 24, h = 24, tiles = new Uint16Array(w * h);
  for (let x = 0; x < w; x++) { tiles[x] = 1; tiles[(h - 1) * w + x] = 1; }
  for (let y = 0; y < h; y++) { tiles[y * w] = 1; tiles[y * w + w - 1] = 1; }
  const n = 640, dx = new Float64Array(n), dy = new Float64Array(n);
  const len = new Float64Array(n), cell = new Int32Array(n);
  for (let i = 0; i < n; i++) { const a = -0.6 + 1.2 * i / n; dx[i] = Math.cos(a); dy[i] = Math.sin(a); }
  window.frames_ = (k) => { for (let j = 0; j < k; j++) plainDda(tiles, w, h, 5.5, 7.3, dx, dy, n, Infinity, len, cell); return k * n; };
  window.status_ = () => %GetOptimizationStatus(plainDda);
`;

(async () => {
  const extra = process.argv.slice(2);
  const browser = await launch(['--js-flags=--allow-natives-syntax' + (extra.length ? ' ' + extra.join(' ') : '')]);
  const page = await browser.newPage();
  await page.setContent('<html><body></body></html>');
  await page.addScriptTag({ content: dda });
  await page.addScriptTag({ content: setup });
  const cdp = await page.createCDPSession();
  await cdp.send('HeapProfiler.enable');
  let warmed = 0;
  for (const warm of [0, 20, 60, 200, 2000]) {
    await page.evaluate((k) => window.frames_(k), warm - warmed);
    warmed = warm;
    await cdp.send('HeapProfiler.collectGarbage');
    await cdp.send('HeapProfiler.startSampling', { samplingInterval: 16,
      includeObjectsCollectedByMajorGC: true, includeObjectsCollectedByMinorGC: true });
    const rays = await page.evaluate(() => window.frames_(16));
    const { profile } = await cdp.send('HeapProfiler.stopSampling');
    warmed += 16;
    const by = new Map();
    let total = 0;
    const walk = (nd) => { total += nd.selfSize; const k = `${nd.callFrame.functionName || '(anon)'}:${nd.callFrame.lineNumber}`;
                           by.set(k, (by.get(k) || 0) + nd.selfSize); (nd.children || []).forEach(walk); };
    walk(profile.head);
    const status = await page.evaluate(() => window.status_());
    const top = [...by].filter(([, b]) => b > 0).sort((a, b) => b[1] - a[1]).slice(0, 3)
      .map(([k, b]) => `${k} ${(b / rays).toFixed(1)} B/ray`).join(', ');
    console.log(`warm-up ${String(warm).padStart(4)} frames: ${(total / rays).toFixed(2)} B/ray; ` +
                `status ${status.toString(2)} (bit 4 TurboFan, bit 15 Maglev); ${top}`);
  }
  await browser.close();
})().catch((e) => { console.error(e); process.exit(1); });
