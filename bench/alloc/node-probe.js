// `node --allow-natives-syntax --expose-gc --max-semi-space-size=128 bench/alloc/node-probe.js [WARM]`:
// bytes allocated per ray by the plain JS DDA of bench/page/plain-dda.js under
// Node, on 640 rays per frame in a 24x24 walled box, after WARM warm-up frames
// (default 2000), and the function's optimisation status. The young
// generation is made large enough that no scavenge runs while measuring, so
// the growth of heapUsed is what the frames allocated.
'use strict';
global.window = global;
require('../page/plain-dda.js');
const warm = Number(process.argv[2] || 2000);
const w = 24, h = 24, tiles = new Uint8Array(w * h);
for (let x = 0; x < w; x++) { tiles[x] = 1; tiles[(h - 1) * w + x] = 1; }
for (let y = 0; y < h; y++) { tiles[y * w] = 1; tiles[y * w + w - 1] = 1; }
const n = 640, dx = new Float64Array(n), dy = new Float64Array(n), len = new Float64Array(n), cell = new Int32Array(n);
for (let i = 0; i < n; i++) { const a = -0.6 + 1.2 * i / n; dx[i] = Math.cos(a); dy[i] = Math.sin(a); }
function frame() { plainDda(tiles, w, h, 5.5, 7.3, dx, dy, n, Infinity, len, cell); }
for (let k = 0; k < warm; k++) frame();
global.gc();
const before = process.memoryUsage().heapUsed;
const frames = 200;
for (let k = 0; k < frames; k++) frame();
const after = process.memoryUsage().heapUsed;
console.log(`warm-up ${warm} frames: ${((after - before) / (frames * n)).toFixed(2)} B/ray; ` +
            `status ${(%GetOptimizationStatus(plainDda)).toString(2)}`);
