// `node bench/cli_stream.js [N...]`: time and peak memory of
// `cast --rays-from -` on N rays (default 1e5 1e6 1e7), the rays generated
// on the fly into the CLI's stdin (a pipe, no file) and its NDJSON output
// discarded, measured by /usr/bin/time -v around the CLI process alone.
// Writes bench/results/cli-stream.json and prints a table.
'use strict';
const fs = require('fs');
const path = require('path');
const { spawnSync } = require('child_process');

const root = path.join(__dirname, '..');
const sizes = process.argv.slice(2).length ? process.argv.slice(2).map(Number) : [1e5, 1e6, 1e7];
for (const n of sizes) {
  if (!Number.isInteger(n) || n < 1) { console.error(`cli_stream: ray counts must be positive integers, got ${n}`); process.exit(2); }
}
if (!fs.existsSync('/usr/bin/time')) { console.error('cli_stream: needs /usr/bin/time (GNU time)'); process.exit(2); }

// the generator: n rays from (3.5, 2.5) in the courtyard, directions around the circle
const gen = "const n=Number(process.argv[1]);let i=0;const out=process.stdout;" +
  "function more(){while(i<n){let s='';const end=Math.min(n,i+4096);" +
  "for(;i<end;i++){const a=i*2.399963229728653;s+='3.5 2.5 '+Math.cos(a)+' '+Math.sin(a)+'\\n';}" +
  "if(!out.write(s)){out.once('drain',more);return;}}}more();";

// build the CLI first (script/cli.js builds when stale), outside the timing
spawnSync(process.execPath, [path.join(root, 'script', 'cli.js'), 'cast', '--map', 'courtyard', '--rays', '1'],
          { cwd: root, stdio: ['ignore', 'ignore', 'inherit'] });

const rows = [];
for (const n of sizes) {
  const cmd = `${JSON.stringify(process.execPath)} -e ${JSON.stringify(gen)} ${n} | ` +
    `/usr/bin/time -v ${JSON.stringify(process.execPath)} script/cli.js cast --map courtyard --rays-from - | wc -l`;
  const r = spawnSync('bash', ['-o', 'pipefail', '-c', cmd], { cwd: root, encoding: 'utf8', maxBuffer: 1 << 24 });
  if (r.status !== 0) { console.error(`cli_stream: ${n} rays failed (exit ${r.status}): ${r.stderr}`); process.exit(1); }
  const lines = Number(r.stdout.trim());
  if (lines !== n) { console.error(`cli_stream: ${n} rays gave ${lines} lines`); process.exit(1); }
  const wall = /Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)/.exec(r.stderr);
  const rss = /Maximum resident set size \(kbytes\): (\d+)/.exec(r.stderr);
  const seconds = (Number(wall[1] || 0) * 3600) + Number(wall[2]) * 60 + Number(wall[3]);
  const row = { rays: n, seconds, peakRssMB: Number(rss[1]) / 1024, usPerRay: seconds / n * 1e6 };
  rows.push(row);
  console.log(`${String(n).padStart(9)} rays  ${seconds.toFixed(2).padStart(7)} s  ${row.usPerRay.toFixed(2).padStart(6)} us/ray  peak RSS ${row.peakRssMB.toFixed(0).padStart(5)} MB`);
}
const file = path.join(root, 'bench', 'results', 'cli-stream.json');
fs.writeFileSync(file, JSON.stringify({ node: process.version, map: 'courtyard', method: 'dda', rows }, null, 2) + '\n');
console.log(`wrote ${path.relative(root, file)}`);
