// `npm run dev`: rebuild on save, reload the page.
//
// Starts the compiler (script/dev.clj: cljs.build.api/watch on src/, the
// unoptimised build/dev.edn, incremental) in one JVM and serves the page on
// http://localhost:PORT/ (PORT, default 8000; 0 picks a free one) with
// out/dev/js as /js. The page gets a small client (script/dev-client.js)
// listening to server-sent events on /__dev/events: after each good build it
// reloads (the URL fragment keeps the view); after a failed one it shows the
// error as an overlay and keeps running the last good build. The error is
// also printed here. Changes under resources/ reload the page too (a map
// file makes raycaster.maps, which inlines the maps, recompile).
'use strict';
const crypto = require('crypto');
const fs = require('fs');
const path = require('path');
const { spawn } = require('child_process');
const { sendFile, requestPath, listen, createServer, ISOLATION } = require('./serve');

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

const jvm = spawn(path.join(root, 'bin', 'clj'), ['-M:test:bench', 'script/dev.clj'],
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

// A hash of the build's own output (the compiled namespaces and the
// dependency list; not the unchanging Closure library), to tell a build that
// changed the page from one that did not.
let lastHash = null;
function outputHash() {
  const h = crypto.createHash('sha1');
  const add = (p) => {
    let st;
    try { st = fs.statSync(p); } catch { return; }
    if (st.isDirectory()) { for (const e of fs.readdirSync(p).sort()) add(path.join(p, e)); return; }
    // the source-map comment carries a cache-busting time (?rel=...): not a change
    if (/\.js$/.test(p)) { h.update(p); h.update(fs.readFileSync(p, 'utf8').replace(/^\/\/# sourceMappingURL=.*$/gm, '')); }
  };
  for (const p of ['raycaster', 'cljs_deps.js', 'main.js']) add(path.join(devJs, p));
  return h.digest('hex');
}

lines(jvm.stderr, (l) => { if (!/^SLF4J:/.test(l) && l.trim()) process.stderr.write(`  ${l}\n`); });
lines(jvm.stdout, (l) => {
  const m = /^DEV-BUILD (ok|error) (.*)$/.exec(l);
  if (!m) { if (l.trim()) console.log(`  ${l}`); return; }
  if (m[1] === 'ok') {
    const warnings = JSON.parse(m[2]);
    const hash = outputHash();
    if (status.ok && hash === lastHash && warnings.length === status.warnings.length) {
      // one save can give two builds: the compiler's watcher polls every
      // 300 ms and rebuilds on any event, and a save is several (truncate,
      // write, a second write or a touch). A build that wrote the same code
      // as the page has must not reload it again: the second reload would
      // land while the page (or a test) is using the first.
      say(`${clock()} build ok, same output as build ${status.id}; the page is current`);
      return;
    }
    lastHash = hash;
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
        const now = new Date();
        fs.utimesSync(path.join(root, 'src', 'raycaster', 'maps.cljs'), now, now); // the compiler sees a change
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
