// `npm run fuzz -- --rays N --seed S [--check-every K]`: builds the fuzz
// command (test/raycaster/fuzz.cljs) and runs it; prints a table per method.
'use strict';
const { spawnSync } = require('child_process');
const path = require('path');
const { build } = require('./build');

const root = path.join(__dirname, '..');
try { build(['fuzz']); } catch (e) { console.error(e.message); process.exit(1); }
const r = spawnSync(process.execPath, ['--stack-size=8000', path.join(root, 'out', 'fuzz.js'), ...process.argv.slice(2)],
                    { cwd: root, stdio: 'inherit' });
process.exit(r.status === null ? 1 : r.status);
