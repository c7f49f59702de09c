// Hostile requests against a running server (the one of `npm start` in
// e2e/page.test.js, the one of `npm run dev` in e2e/dev.test.js): each must
// be answered, with a 4xx where it is bad, and the next normal request
// must still be served (with the cross-origin isolation headers).
'use strict';
const net = require('net');

/** Sends the raw request text `raw` to 127.0.0.1:`port`; resolves to the
 *  status code of the answer (0 when the socket closed without one). */
function rawRequest(port, raw, ms = 5000) {
  return new Promise((resolve) => {
    const socket = net.connect(port, '127.0.0.1');
    let data = '';
    const done = () => { socket.destroy(); const m = /^HTTP\/1\.[01] (\d{3})/.exec(data); resolve(m ? Number(m[1]) : 0); };
    const timer = setTimeout(done, ms);
    socket.on('connect', () => socket.write(raw));
    socket.on('data', (d) => { data += d; if (/\r\n\r\n/.test(data)) { clearTimeout(timer); done(); } });
    socket.on('error', () => { clearTimeout(timer); done(); });
    socket.on('close', () => { clearTimeout(timer); done(); });
  });
}

const get = (path, method = 'GET') => `${method} ${path} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n`;

/** [what, raw request, acceptable statuses] */
const CASES = [
  ['an encoded NUL byte', get('/%00'), [400]],
  ['a NUL byte inside a path', get('/css%00/style.css'), [400]],
  ['a NUL byte at the end of a real file', get('/index.html%00'), [400]],
  ['a broken %-escape', get('/%E0%A4%A'), [400]],
  ['a lone %', get('/%'), [400]],
  ['traversal with ..', get('/../package.json'), [400, 403, 404]],
  ['traversal with %2e%2e', get('/%2e%2e/package.json'), [400, 403, 404]],
  ['traversal with ..%2f', get('/..%2fpackage.json'), [400, 403, 404]],
  ['traversal with backslashes', get('/..%5c..%5cpackage.json'), [400, 403, 404]],
  ['a 20,000-character path', get('/' + 'a'.repeat(20000)), [400, 404, 414, 431]],
  ['POST', get('/', 'POST'), [405]],
  ['DELETE', get('/index.html', 'DELETE'), [405]],
  ['OPTIONS', get('*', 'OPTIONS'), [400, 405]],
  ['an unknown method', get('/', 'BREW'), [400, 405]],
  ['a request line that is not HTTP', 'hello\r\n\r\n', [0, 400]],
  ['an absolute URL to another host', get('http://example.invalid/%00'), [400]],
];

/** Runs every case against `port`; resolves to a list of problems (empty when all pass). */
async function hostileProblems(port) {
  const problems = [];
  for (const [what, raw, ok] of CASES) {
    const status = await rawRequest(port, raw);
    if (!ok.includes(status)) problems.push(`${what}: answered ${status || 'nothing'}, expected ${ok.join(' or ')}`);
    const after = await rawRequest(port, get('/index.html'));
    if (after !== 200) { problems.push(`after ${what}: GET /index.html answered ${after || 'nothing'}`); break; }
  }
  return problems;
}

module.exports = { hostileProblems, rawRequest };
