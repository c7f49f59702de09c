// A small static file server for resources/public (no dependencies).
// Used by `npm start`, the end-to-end tests, the screenshot and the benchmark.
'use strict';
const http = require('http');
const fs = require('fs');
const path = require('path');

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.txt': 'text/plain; charset=utf-8',
  '.json': 'application/json', '.png': 'image/png', '.svg': 'image/svg+xml',
  '.map': 'application/json',
};

/** Serves `root` on 127.0.0.1:`port` (0 picks a free port); resolves to the server. */
function serve(root, port = 0) {
  const base = path.resolve(root);
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    let file = path.join(base, url.endsWith('/') ? url + 'index.html' : url);
    if (!file.startsWith(base)) { res.writeHead(403); res.end('forbidden'); return; }
    fs.readFile(file, (err, data) => {
      if (err) { res.writeHead(404, { 'content-type': 'text/plain' }); res.end('not found: ' + url); return; }
      res.writeHead(200, { 'content-type': TYPES[path.extname(file)] || 'application/octet-stream',
                           'cache-control': 'no-store' });
      res.end(data);
    });
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => resolve(server));
  });
}

module.exports = { serve };

if (require.main === module) {
  const port = Number(process.env.PORT || process.argv[2] || 8000);
  serve(path.join(__dirname, '..', 'resources', 'public'), port).then((s) => {
    console.log(`raycaster: http://localhost:${s.address().port}/  (Ctrl-C to stop)`);
  }, (e) => { console.error(`serve: cannot listen on port ${port}: ${e.message}`); process.exit(2); });
}
