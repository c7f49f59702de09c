// A small static file server for resources/public (no dependencies: Node's
// http and fs do all a local server needs). Used by `npm start`, the
// end-to-end tests, the screenshot, the benchmark, and `npm run dev`.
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

/** The path of the request `req` (decoded), or null when it does not decode. */
function requestPath(req) {
  try { return decodeURIComponent(new URL(req.url, 'http://localhost').pathname); } catch { return null; }
}

/** Answers `res` with the file `url` (a request path, `/` meaning index.html)
 *  under folder `base`; `transform(data, file)` may rewrite its content. */
function sendFile(res, base, url, transform) {
  base = path.resolve(base);
  const file = url === null ? null : path.join(base, url.endsWith('/') ? url + 'index.html' : url);
  if (!file || (file !== base && !file.startsWith(base + path.sep))) { res.writeHead(403); res.end('forbidden'); return; }
  fs.readFile(file, (err, data) => {
    if (err) { res.writeHead(404, { 'content-type': 'text/plain' }); res.end('not found: ' + url); return; }
    res.writeHead(200, { 'content-type': TYPES[path.extname(file)] || 'application/octet-stream',
                         'cache-control': 'no-store' });
    res.end(transform ? transform(data, file) : data);
  });
}

/** Listens on 127.0.0.1:`port` (0 picks a free port); resolves to the server. */
function listen(server, port) {
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => resolve(server));
  });
}

/** Serves `root` on 127.0.0.1:`port` (0 picks a free port); resolves to the server. */
function serve(root, port = 0) {
  const server = http.createServer((req, res) => sendFile(res, root, requestPath(req)));
  return listen(server, port);
}

module.exports = { serve, sendFile, requestPath, listen };

if (require.main === module) {
  const port = Number(process.env.PORT || process.argv[2] || 8000);
  serve(path.join(__dirname, '..', 'resources', 'public'), port).then((s) => {
    console.log(`raycaster: http://localhost:${s.address().port}/  (Ctrl-C to stop)`);
  }, (e) => { console.error(`serve: cannot listen on port ${port}: ${e.message}`); process.exit(2); });
}
