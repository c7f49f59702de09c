// `node bench/host_noise.js`: how much this machine's speed moves on its own.
// One fixed loop (arithmetic over a 32 KiB array, nothing allocated), timed
// back to back for --seconds (default 30) in this Node process alone; the
// median time of each 250 ms window, in order, and the slowest window over
// the fastest. A host whose windows differ by more than a benchmark's
// tolerance cannot hold a quick figure to a full one by luck alone: the
// bench interleaves its samples for that (raycaster.lab.measure/costs-task).
// Prints a line per 10 windows and a summary; bench/results/host-noise.json.
//
//   node bench/host_noise.js [--seconds 30]
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');

const args = process.argv.slice(2);
let seconds = 30;
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--seconds' && i + 1 < args.length) {
    seconds = Number(args[++i]);
    if (!Number.isFinite(seconds) || seconds < 1 || seconds > 600) {
      console.error(`host_noise: --seconds must be a number from 1 to 600, got ${args[i]}`);
      process.exit(2);
    }
  } else { console.error(`host_noise: unknown option ${args[i]} (known: --seconds N)`); process.exit(2); }
}

const a = new Float64Array(4096);
for (let i = 0; i < a.length; i++) a[i] = (i * 2654435761 % 1000) / 1000;
// one block: 200 passes over the array, a strided read each step
function block() {
  let s = 0;
  for (let r = 0; r < 200; r++) for (let i = 0; i < a.length; i++) s += a[i] * a[(i * 7) & 4095];
  return s;
}
const median = (xs) => { const s = [...xs].sort((x, y) => x - y); return (s[(s.length - 1) >> 1] + s[s.length >> 1]) / 2; };

let sink = 0;
for (let i = 0; i < 100; i++) sink += block(); // warm: optimised before the first window
const windows = [];
const start = Date.now();
while (Date.now() - start < seconds * 1000) {
  const xs = [];
  const t1 = performance.now();
  while (performance.now() - t1 < 250) { const t0 = performance.now(); sink += block(); xs.push(performance.now() - t0); }
  windows.push(median(xs));
  if (windows.length % 10 === 0) console.log(windows.slice(-10).map((x) => x.toFixed(2)).join(' '));
}
const fastest = Math.min(...windows), slowest = Math.max(...windows);
const out = { date: new Date().toISOString(), cores: os.cpus().length, cpu: os.cpus()[0] && os.cpus()[0].model.trim(),
              load_average_at_start: os.loadavg(), window_ms: 250, block_ms_medians: windows,
              fastest_ms: fastest, median_ms: median(windows), slowest_ms: slowest, slowest_over_fastest: slowest / fastest,
              checksum: sink > 0 };
console.log(`host_noise: ${windows.length} windows of 250 ms: a block takes ${fastest.toFixed(3)} ms at the fastest, ` +
            `${out.median_ms.toFixed(3)} at the median, ${slowest.toFixed(3)} at the slowest (${out.slowest_over_fastest.toFixed(2)}x)`);
const file = path.join(__dirname, 'results', 'host-noise.json');
fs.writeFileSync(file, JSON.stringify(out, null, 1) + '\n');
console.log(`host_noise: wrote ${path.relative(path.join(__dirname, '..'), file)}`);
