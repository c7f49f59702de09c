// `npm run bench:png`: compiles build/png-bench.edn and runs it (see
// bench/src/raycaster/png_bench.cljs): pngjs against the hand-written
// encoder on the frames the CLI renders; writes bench/results/png.json.
'use strict';
const path = require('path');
const { spawnSync } = require('child_process');
const { build } = require('../script/build');

const root = path.join(__dirname, '..');
try { build(['png-bench']); } catch (e) { console.error(e.message); process.exit(1); }
const r = spawnSync(process.execPath, [path.join(root, 'out', 'png-bench.js')], { cwd: root, stdio: 'inherit' });
process.exit(r.status ?? 1);
