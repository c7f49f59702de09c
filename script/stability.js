// `npm run stability`: builds the report and writes docs/stability.md.
'use strict';
const { spawnSync } = require('child_process');
const path = require('path');
const { build } = require('./build');

const root = path.join(__dirname, '..');
try { build(['stability']); } catch (e) { console.error(e.message); process.exit(1); }
const r = spawnSync(process.execPath, [path.join(root, 'out', 'stability.js'), path.join(root, 'docs', 'stability.md')],
                    { cwd: root, stdio: 'inherit' });
process.exit(r.status === null ? 1 : r.status);
