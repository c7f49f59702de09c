// A small static file server for resources/public (no dependencies: Node's
// http and fs do all a local server needs). Used by `npm start`, the
// end-to-end tests, the screenshot, the benchmark, and `npm run dev`.
//
// No request can stop it: every path is checked before it reaches the file
// system (a NUL byte, a broken %-escape, `..` out of the folder, a method
// other than GET or HEAD are answered 400/403/405), every file-system call
// is inside a try or has its error callback, and a request that throws
// anyway is answered 500 while the server goes on. Every answer carries
// the cross-origin isolation headers (COOP/COEP), which workers with shared
// memory need; everything the page loads is same-origin, so they cost nothing.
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

/** The headers every answer carries (cross-origin isolation). */
const ISOLATION = {
  'cross-origin-opener-policy': 'same-origin',
  'cross-origin-embedder-policy': 'require-corp',
  'cross-origin-resource-policy': 'same-origin',
  'x-content-type-options': 'nosniff',
};

/** Answers `res` with `status` and a short plain-text `body` (unless the
 *  answer has started already). */
function answer(res, status, body) {
  if (res.headersSent) { res.destroy(); return; }
  res.writeHead(status, { ...ISOLATION, 'content-type': 'text/plain; charset=utf-8', 'cache-control': 'no-store' });
  res.end(body);
}

/** The path of the request `req` (decoded), or null when it does not decode
 *  or holds a NUL byte (no file name has one; fs would throw on it). */
function requestPath(req) {
  try {
    const p = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    return p.includes('\0') ? null : p;
  } catch { return null; }
}

/** Answers `res` with the file `url` (a request path, `/` meaning index.html)
 *  under folder `base`; `transform(data, file)` may rewrite its content.
 *  A null `url` (see `requestPath`) is a 400, a path out of `base` a 403, a
 *  missing file a 404. */
function sendFile(res, base, url, transform) {
  if (url === null) { answer(res, 400, 'bad request path'); return; }
  base = path.resolve(base);
  const file = path.join(base, url.endsWith('/') ? url + 'index.html' : url);
  if (file !== base && !file.startsWith(base + path.sep)) { answer(res, 403, 'forbidden'); return; }
  try {
    fs.readFile(file, (err, data) => {
      try {
        if (err) { answer(res, 404, 'not found: ' + url.slice(0, 200)); return; }
        const body = transform ? transform(data, file) : data;
        res.writeHead(200, { ...ISOLATION, 'content-type': TYPES[path.extname(file)] || 'application/octet-stream',
                             'cache-control': 'no-store' });
        res.end(res.req && res.req.method === 'HEAD' ? undefined : body);
      } catch (e) { answer(res, 500, 'server error'); }
    });
  } catch (e) { answer(res, 400, 'bad request path'); }
}

/** `handler(req, res)` guarded: only GET and HEAD are served (405 else),
 *  and a handler that throws gets a 500 instead of stopping the process. */
function guarded(handler) {
  return (req, res) => {
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      res.setHeader('allow', 'GET, HEAD');
      answer(res, 405, 'method not allowed');
      return;
    }
    try { handler(req, res); } catch (e) { answer(res, 500, 'server error'); }
  };
}

/** An http server answering with `handler` (see `guarded`), hardened against
 *  malformed requests (answered 400 or 431 by Node, the socket closed). */
function createServer(handler) {
  const server = http.createServer(guarded(handler));
  server.on('clientError', (err, socket) => {
    if (!socket.writable) { socket.destroy(); return; }
    const status = err.code === 'HPE_HEADER_OVERFLOW' ? '431 Request Header Fields Too Large' : '400 Bad Request';
    socket.end(`HTTP/1.1 ${status}\r\nconnection: close\r\n\r\n`);
  });
  return server;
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
  return listen(createServer((req, res) => sendFile(res, root, requestPath(req))), port);
}

module.exports = { serve, sendFile, requestPath, listen, createServer, answer, ISOLATION };

if (require.main === module) {
  const port = Number(process.env.PORT || process.argv[2] || 8000);
  serve(path.join(__dirname, '..', 'resources', 'public'), port).then((s) => {
    console.log(`raycaster: http://localhost:${s.address().port}/  (Ctrl-C to stop)`);
  }, (e) => { console.error(`serve: cannot listen on port ${port}: ${e.message}`); process.exit(2); });
}
