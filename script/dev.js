// `npm run dev`: rebuild on save, reload the page.
//
// Starts the compiler (script/dev.clj: its own watch loop on src/ and
// resources/maps/, building when a file's content changed and settled, the
// unoptimised build/dev.edn, incremental) in one JVM and serves the page on
// http://localhost:PORT/ (PORT, default 8000; 0 picks a free one) with
// out/dev/js as /js. The page gets a small client (script/dev-client.js)
// listening to server-sent events on /__dev/events: after each good build it
// reloads (the URL fragment keeps the view); after a failed one it shows the
// error as an overlay and keeps running the last good build. The error is
// also printed here. Changes under resources/ reload the page too (a map
// file makes raycaster.maps, which inlines the maps, recompile).
'use strict';
const fs = require('fs');
const path = require('path');
const { spawn } = require('child_process');
const { sendFile, requestPath, listen, createServer, ISOLATION } = require('./serve');
// the builds' JVM flags (first JIT tier only): the first build is most of
// the compiling a session does, each rebuild after it a namespace or two
const { JVM, ALIASES } = require('./build');

const root = path.join(__dirname, '..');
const pub = path.join(root, 'resources', 'public');
const devJs = path.join(root, 'out', 'dev', 'js');
const client = fs.readFileSync(path.join(__dirname, 'dev-client.js'));

const say = (s) => console.log(`dev: ${s}`);
const clock = () => new Date().toTimeString().slice(0, 8);

// The state of the last finished build: `id` counts finished builds (and
// resource changes), `ok` is null before the first one.
let status = { id: 0, ok: null, error: null, warnings: [] };
const listeners = new Set();

function publish(next) {
  status = { ...status, ...next, id: status.id + 1 };
  const event = `event: status\ndata: ${JSON.stringify(status)}\n\n`;
  for (const res of listeners) res.write(event);
}

// index.html with the build id it is served at and the client.
function withClient(data) {
  const tag = `<script>window.__DEV_BUILD__ = ${status.id};</script><script src="/__dev/client.js"></script>`;
  return data.toString('utf8').replace('</head>', `${tag}\n</head>`);
}

// the same hardened server as `npm start` (script/serve.js): no request stops it
const server = createServer((req, res) => {
  const url = requestPath(req);
  if (url === '/__dev/events') {
    res.writeHead(200, { ...ISOLATION, 'content-type': 'text/event-stream', 'cache-control': 'no-store', connection: 'keep-alive' });
    res.write(`retry: 500\nevent: status\ndata: ${JSON.stringify(status)}\n\n`);
    listeners.add(res);
    req.on('close', () => listeners.delete(res));
  } else if (url === '/__dev/client.js') {
    res.writeHead(200, { ...ISOLATION, 'content-type': 'text/javascript; charset=utf-8', 'cache-control': 'no-store' });
    res.end(client);
  } else if (url !== null && url.startsWith('/js/')) {
    sendFile(res, devJs, url.slice('/js'.length));
  } else if (url === '/' || url === '/index.html') {
    sendFile(res, pub, url, withClient);
  } else {
    sendFile(res, pub, url);
  }
});
// keep the event streams alive through idle proxies
setInterval(() => { for (const res of listeners) res.write(': keep-alive\n\n'); }, 15000).unref();

// ---------------------------------------------------------------------------
// The compiler.

const jvm = spawn(path.join(root, 'bin', 'clj'), [...JVM, `-M${ALIASES}`, 'script/dev.clj'],
                  { cwd: root, stdio: ['pipe', 'pipe', 'pipe'] });
let stopping = false;

function lines(stream, f) {
  let buf = '';
  stream.setEncoding('utf8');
  stream.on('data', (s) => {
    buf += s;
    let i;
    while ((i = buf.indexOf('\n')) >= 0) { f(buf.slice(0, i)); buf = buf.slice(i + 1); }
  });
}

lines(jvm.stderr, (l) => { if (!/^SLF4J:/.test(l) && l.trim()) process.stderr.write(`  ${l}\n`); });
lines(jvm.stdout, (l) => {
  const m = /^DEV-BUILD (ok|error) (.*)$/.exec(l);
  if (!m) { if (l.trim()) console.log(`  ${l}`); return; }
  if (m[1] === 'ok') {
    const warnings = JSON.parse(m[2]);
    publish({ ok: true, error: null, warnings });
    say(`${clock()} build ${status.id} ok${warnings.length ? ` with ${warnings.length} warning(s)` : ''}; reloading the page`);
  } else {
    const error = JSON.parse(m[2]);
    publish({ ok: false, error });
    say(`${clock()} build ${status.id} FAILED; the page keeps the last good build:\n${error.replace(/^/gm, '    ')}`);
  }
});
jvm.on('exit', (code, signal) => {
  if (stopping) return;
  say(`the compiler stopped (${signal || `exit ${code}`})`);
  process.exit(1);
});

function stop() {
  if (stopping) return;
  stopping = true;
  jvm.stdin.end(); // script/dev.clj exits when its stdin closes
  jvm.kill();
  server.close();
  process.exit(0);
}
process.on('SIGINT', stop);
process.on('SIGTERM', stop);

// ---------------------------------------------------------------------------
// resources/: the page's own files reload it; a map recompiles raycaster.maps.

let pending = null;
try {
  fs.watch(path.join(root, 'resources'), { recursive: true }, (_, file) => {
    if (!file || file.startsWith(`public${path.sep}js`)) return;
    clearTimeout(pending);
    pending = setTimeout(() => {
      if (file.startsWith(`maps${path.sep}`)) {
        // the compiler watches the maps itself (raycaster.maps inlines them)
      } else if (status.ok) {
        publish({});
        say(`${clock()} ${file} changed; reloading the page`);
      }
    }, 100);
  });
} catch (e) { say(`not watching resources/ (${e.message})`); }

const port = Number(process.env.PORT ?? 8000);
listen(server, port).then((s) => {
  say(`http://localhost:${s.address().port}/  (first build under way; Ctrl-C to stop)`);
}, (e) => { console.error(`dev: cannot listen on port ${port}: ${e.message} (set PORT=...)`); stop(); process.exit(2); });
