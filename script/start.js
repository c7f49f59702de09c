// `npm start`: builds the page (advanced) and serves it on localhost.
'use strict';
const { build } = require('./build');
const { serve } = require('./serve');
const path = require('path');

try { build(['app']); } catch (e) { console.error(e.message); process.exit(1); }
const port = Number(process.env.PORT || 8000);
serve(path.join(__dirname, '..', 'resources', 'public'), port).then((s) => {
  console.log(`raycaster: open http://localhost:${s.address().port}/  (Ctrl-C to stop)`);
}, (e) => { console.error(`start: cannot listen on port ${port}: ${e.message} (set PORT=...)`); process.exit(2); });
