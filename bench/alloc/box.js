// What the Chromium allocation probes share: the probes' own scene (the plain
// JS DDA of bench/page/plain-dda.js on 640 rays a frame in a 24x24 walled
// box, as bench/alloc/node-probe.js casts under Node) and one sampling of the
// heap profiler with the bytes attributed to the functions that allocated them.
'use strict';

/** Script text for a page that has `plainDda`: defines `window.boxFrames(k)`,
 *  which casts k frames of the box scene and returns the number of rays. */
const BOX_SCENE = `(() => {
  const w = 24, h = 24, tiles = new Uint8Array(w * h);
  for (let x = 0; x < w; x++) { tiles[x] = 1; tiles[(h - 1) * w + x] = 1; }
  for (let y = 0; y < h; y++) { tiles[y * w] = 1; tiles[y * w + w - 1] = 1; }
  const n = 640, dx = new Float64Array(n), dy = new Float64Array(n);
  const len = new Float64Array(n), cell = new Int32Array(n);
  for (let i = 0; i < n; i++) { const a = -0.6 + 1.2 * i / n; dx[i] = Math.cos(a); dy[i] = Math.sin(a); }
  window.boxFrames = (k) => { for (let j = 0; j < k; j++) plainDda(tiles, w, h, 5.5, 7.3, dx, dy, n, Infinity, len, cell); return k * n; };
})()`;

/** Runs `run()` (resolving to a ray count) under the sampling heap profiler of
 *  CDP session `cdp` (16-byte interval, as npm run bench), after a full GC.
 *  Resolves to {rays, total, by}: bytes in all and per `keyOf(callFrame)`. */
async function sampleBytes(cdp, run, keyOf) {
  await cdp.send('HeapProfiler.collectGarbage');
  await cdp.send('HeapProfiler.startSampling', { samplingInterval: 16,
    includeObjectsCollectedByMajorGC: true, includeObjectsCollectedByMinorGC: true });
  const rays = await run();
  const { profile } = await cdp.send('HeapProfiler.stopSampling');
  const by = new Map();
  let total = 0;
  const walk = (nd) => { total += nd.selfSize; const k = keyOf(nd.callFrame);
                         by.set(k, (by.get(k) || 0) + nd.selfSize); (nd.children || []).forEach(walk); };
  walk(profile.head);
  return { rays, total, by };
}

/** The `most` largest entries of `by` as "key N B/ray", joined by `sep`. */
const topAllocators = (by, rays, most, sep) => [...by].filter(([, b]) => b > 0)
  .sort((a, b) => b[1] - a[1]).slice(0, most)
  .map(([k, b]) => `${k} ${(b / Math.max(rays, 1)).toFixed(1)} B/ray`).join(sep);

module.exports = { BOX_SCENE, sampleBytes, topAllocators };
