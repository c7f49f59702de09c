// End-to-end tests of the command line: `node e2e/cli.test.js`.
// Runs the built CLI through script/cli.js (building it first only when the
// bundle is missing or stale) and checks the JSON of `cast`, the NDJSON of
// `cast --rays-from`, the PNG of `render`, and that every kind of bad input
// exits 2 with one line on stderr and nothing on stdout. The last line is
// `TESTS ran=N fail=M`; the exit code is non-zero on any failure.
'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const { spawn, spawnSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { PNG } = require('pngjs');

const root = path.join(__dirname, '..');
const cliScript = path.join(root, 'script', 'cli.js');
const maps = path.join(root, 'resources', 'maps');
const courtyard = path.join(maps, 'courtyard.txt');
const openField = path.join(maps, 'open-field.txt');
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-cli-'));

// ---------------------------------------------------------------------------
// Harness: counts tests for the final line.

let ran = 0;
let failed = 0;
function check(name, fn) {
  test(name, async (t) => {
    ran += 1;
    try { await fn(t); } catch (e) { failed += 1; throw e; }
  });
}
process.on('exit', (code) => {
  fs.rmSync(tmp, { recursive: true, force: true });
  if (ran === 0 && code !== 0) failed += 1; // died before any test ran
  process.stdout.write(`TESTS ran=${ran} fail=${failed}\n`);
  if (failed > 0 && !process.exitCode) process.exitCode = 1;
});

/** Runs `node script/cli.js ...args`; returns {status, stdout, stderr} (stdout a Buffer when `binary`). */
function cli(args, { input, binary } = {}) {
  const r = spawnSync(process.execPath, [cliScript, ...args],
                      { cwd: root, input: input ?? '', encoding: binary ? 'buffer' : 'utf8',
                        timeout: 120000, maxBuffer: 1 << 28 });
  if (r.error) throw r.error;
  return { status: r.status, signal: r.signal, stdout: r.stdout,
           stderr: binary ? r.stderr.toString('utf8') : r.stderr };
}

/** `cli`, without waiting: a promise of {status, signal, stdout, stderr} (text). */
function cliLater(args, { input } = {}) {
  return new Promise((resolve, reject) => {
    const child = spawn(process.execPath, [cliScript, ...args], { cwd: root });
    const out = [], err = [];
    const timer = setTimeout(() => child.kill(), 120000);
    child.stdout.on('data', (d) => out.push(d));
    child.stderr.on('data', (d) => err.push(d));
    child.on('error', (e) => { clearTimeout(timer); reject(e); });
    child.on('close', (status, signal) => {
      clearTimeout(timer);
      resolve({ status, signal, stdout: Buffer.concat(out).toString('utf8'), stderr: Buffer.concat(err).toString('utf8') });
    });
    child.stdin.on('error', () => {}); // a command that exits before reading its input
    child.stdin.end(input ?? '');
  });
}

/** Runs a command that must succeed silently on stderr; returns its stdout. */
function ok(args, opts) {
  const r = cli(args, opts);
  assert.equal(r.status, 0, `exit ${r.status} for ${args.join(' ')}: ${r.stderr}`);
  assert.equal(r.stderr, '', `no stderr for ${args.join(' ')}`);
  return r.stdout;
}

/** `cast` with `args`, parsed. */
function castJson(args) {
  const out = ok(['cast', ...args]);
  assert.doesNotMatch(out, /NaN|Infinity/);
  assert.ok(out.endsWith('}\n'), 'one JSON object, one line');
  assert.equal(out.trimEnd().split('\n').length, 1);
  return JSON.parse(out);
}

const rad = (d) => d * Math.PI / 180;
const close = (a, b, eps = 1e-9) => Math.abs(a - b) <= eps * Math.max(1, Math.abs(a), Math.abs(b));
const isInt = (x) => Number.isInteger(x);

/** Checks one ray object's fields (`withColumn`: a `cast` ray, else an NDJSON one). */
function checkRay(r, withColumn) {
  const keys = ['dir', 'hit', 'length', 'distance', 'point', 'cell', 'tile', 'side', 'steps'];
  assert.deepEqual(Object.keys(r), withColumn ? ['column', ...keys] : keys);
  assert.equal(r.dir.length, 2);
  // a camera ray's direction is a unit vector; a --rays-from ray's is the one given
  if (withColumn) assert.ok(close(Math.hypot(r.dir[0], r.dir[1]), 1), 'unit direction');
  assert.equal(typeof r.hit, 'boolean');
  assert.ok(Number.isFinite(r.length) && r.length >= 0, `length ${r.length}`);
  assert.ok(Number.isFinite(r.distance), `distance ${r.distance}`);
  assert.ok(isInt(r.steps) && r.steps >= 0);
  if (r.hit) {
    assert.ok(r.point.every(Number.isFinite));
    assert.ok(r.cell.every(isInt));
    assert.equal(typeof r.tile, 'string');
    assert.equal(r.tile.length, 1);
    assert.ok(['x', 'y'].includes(r.side), `side ${r.side}`);
  } else {
    assert.equal(r.point, null);
    assert.equal(r.cell, null);
    assert.equal(r.tile, null);
    assert.equal(r.side, null);
  }
}

/** The rows of a map file. */
const rows = (file) => fs.readFileSync(file, 'utf8').split('\n').filter((l) => l.length > 0);

// ---------------------------------------------------------------------------
// Build once (only when stale), then the tests.

check('the bundle is built, and a fresh bundle is not rebuilt', () => {
  const { ensureBuilt, fresh } = require(cliScript);
  ensureBuilt();
  assert.ok(fresh(), 'fresh after ensureBuilt');
  const r = cli(['cast', '--map', courtyard, '--rays', '1']);
  assert.equal(r.status, 0, r.stderr);
  assert.doesNotMatch(r.stderr, /building/);
});

check('cast prints one JSON object of the documented shape (courtyard)', () => {
  const j = castJson(['--map', courtyard]);
  assert.deepEqual(Object.keys(j), ['map', 'camera', 'method', 'projection', 'rays']);
  assert.deepEqual(j.map, { width: 16, height: 13 });
  assert.deepEqual(j.camera, { pos: [3.5, 2.5], angle: 0, fov: 66 }, 'defaults: the @ cell, angle 0, fov 66');
  assert.equal(j.method, 'dda');
  assert.equal(j.projection, 'fan');
  assert.equal(j.rays.length, 64, 'default 64 rays');
  for (const r of j.rays) {
    checkRay(r, true);
    assert.equal(r.hit, true, 'the courtyard is walled in: every ray hits');
    assert.ok(r.distance <= r.length + 1e-12, 'fan distance = length * cos(offset)');
  }
  const grid = rows(courtyard);
  for (const r of j.rays) {
    assert.equal(r.tile, grid[r.cell[1]][r.cell[0]], 'tile is the map character of the hit cell');
    const dx = r.point[0] - 3.5, dy = r.point[1] - 2.5;
    assert.ok(close(Math.hypot(dx, dy), r.length, 1e-9), 'length is the Euclidean length to the point');
  }
});

check('columns are ordered left to right, middle ray along the angle', () => {
  for (const [angle, fov] of [[0, 66], [30, 90], [-135, 40], [200, 10]]) {
    const j = castJson(['--map', courtyard, '--angle', String(angle), '--fov', String(fov), '--rays', '9']);
    assert.deepEqual(j.rays.map((r) => r.column), [0, 1, 2, 3, 4, 5, 6, 7, 8]);
    const mid = j.rays[4].dir;
    assert.ok(close(mid[0], Math.cos(rad(angle))) && close(mid[1], Math.sin(rad(angle))),
              `middle dir ${mid} for angle ${angle}`);
    // offsets from the view direction grow left to right (angle grows towards +y)
    const off = j.rays.map((r) => {
      let a = Math.atan2(r.dir[1], r.dir[0]) - rad(angle);
      while (a > Math.PI) a -= 2 * Math.PI;
      while (a < -Math.PI) a += 2 * Math.PI;
      return a;
    });
    for (let i = 1; i < off.length; i++) assert.ok(off[i] > off[i - 1], `column ${i} right of ${i - 1}`);
    assert.ok(close(off[8] - off[0], rad(fov) * 8 / 9, 1e-9), 'fan spans (n-1)/n of the fov');
  }
});

check('every method and projection works', () => {
  const pos = [3.5, 2.5];
  for (const method of ['subcell', 'dda', 'march']) {
    for (const projection of ['fan', 'plane', 'fisheye']) {
      const j = castJson(['--map', courtyard, '--method', method, '--projection', projection,
                          '--rays', '33', '--angle', '20', '--step', '0.005']);
      assert.equal(j.method, method);
      assert.equal(j.projection, projection);
      assert.equal(j.rays.length, 33);
      for (const r of j.rays) {
        checkRay(r, true);
        if (projection === 'fisheye') assert.equal(r.distance, r.length);
        if (projection === 'plane' && r.hit) {
          // the perpendicular distance to the camera plane
          const along = (r.point[0] - pos[0]) * Math.cos(rad(20)) + (r.point[1] - pos[1]) * Math.sin(rad(20));
          assert.ok(close(r.distance, along, 1e-9), `${method} plane distance ${r.distance} vs ${along}`);
        }
      }
      assert.ok(j.rays.filter((r) => r.hit).length >= 30, `${method}/${projection}: rays hit the walls`);
    }
  }
  // the methods agree on the cells they hit (the march within its step)
  const cells = (m) => castJson(['--map', courtyard, '--method', m, '--rays', '16', '--angle', '200'])
    .rays.map((r) => r.cell.join(','));
  assert.deepEqual(cells('subcell'), cells('dda'));
});

check('faces answers every ray as dda does and says how many it walked', () => {
  for (const projection of ['fan', 'plane', 'fisheye']) {
    const args = ['--map', courtyard, '--projection', projection, '--rays', '640', '--angle', '20'];
    const d = castJson([...args, '--method', 'dda']);
    const f = castJson([...args, '--method', 'faces']);
    assert.deepEqual(Object.keys(f), ['map', 'camera', 'method', 'projection', 'rays', 'walked', 'filled']);
    assert.deepEqual(f.rays, d.rays, `${projection}: the same rays as dda`);
    assert.ok(Number.isInteger(f.walked) && f.walked >= 1 && f.walked < 640, `${projection}: walked ${f.walked}`);
    assert.equal(f.walked + f.filled, 640);
    assert.ok(!('walked' in d), 'dda walks every ray and says nothing');
  }
});

check('a ray that leaves an open map misses, with nulls', () => {
  const j = castJson(['--map', openField, '--angle', '-90', '--rays', '1']);
  assert.deepEqual(j.camera.pos, [10.5, 4.5]);
  const [r] = j.rays;
  checkRay(r, true);
  assert.equal(r.hit, false);
  assert.ok(close(r.length, 4.5), `leaves the map after 4.5 cells, got ${r.length}`);
  // and --max-distance turns a far hit into a miss at that distance
  const k = castJson(['--map', courtyard, '--rays', '1', '--max-distance', '2']);
  assert.equal(k.rays[0].hit, false);
  assert.equal(k.rays[0].length, 2);
});

check('--map also takes a built-in map name; files come first', () => {
  const a = castJson(['--map', 'courtyard', '--rays', '5']);
  const b = castJson(['--map', courtyard, '--rays', '5']);
  assert.deepEqual(a, b);
});

// Random rays from empty cells of the courtyard, strictly inside the cells.
function randomRays(n) {
  const grid = rows(courtyard);
  const empty = [];
  grid.forEach((row, y) => [...row].forEach((c, x) => { if (c === '.' || c === '@') empty.push([x, y]); }));
  let seed = 12345;
  const rnd = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };
  const rays = [];
  for (let i = 0; i < n; i++) {
    const [cx, cy] = empty[Math.floor(rnd() * empty.length)];
    const a = rnd() * 2 * Math.PI;
    rays.push([cx + 0.05 + 0.9 * rnd(), cy + 0.05 + 0.9 * rnd(), Math.cos(a) * (0.5 + rnd() * 3), Math.sin(a) * (0.5 + rnd() * 3)]);
  }
  return rays;
}

const rays1000 = randomRays(1000);
const raysText = '# x y dx dy\n\n' + rays1000.map((r, i) => (i % 100 === 7 ? '  ' : '') + r.join(i % 2 ? '\t' : ' ') + '\n').join('');
const raysFile = path.join(tmp, 'rays.txt');
fs.writeFileSync(raysFile, raysText);

function ndjson(out) {
  assert.doesNotMatch(out, /NaN|Infinity/);
  assert.ok(out.endsWith('\n'));
  return out.slice(0, -1).split('\n').map((l) => JSON.parse(l));
}

check('--rays-from FILE: 1000 rays give 1000 NDJSON lines that agree with cast', () => {
  for (const method of ['dda', 'subcell', 'subcell-fixed', 'march']) {
    const lines = ndjson(ok(['cast', '--map', courtyard, '--method', method, '--rays-from', raysFile]));
    assert.equal(lines.length, 1000);
    lines.forEach((r, i) => {
      checkRay(r, false);
      assert.equal(r.distance, r.length);
      const [, , dx, dy] = rays1000[i];
      assert.deepEqual(r.dir, [dx, dy], 'dir is the input direction, as given');
    });
    if (method !== 'march') assert.ok(lines.every((r) => r.hit), 'courtyard rays all hit');
    // the same ray through the camera: one ray is cast along the view angle
    for (const i of [0, 1, 99, 500, 999]) {
      const [x, y, dx, dy] = rays1000[i];
      const angle = Math.atan2(dy, dx) * 180 / Math.PI;
      const c = castJson(['--map', courtyard, '--method', method, '--pos', `${x},${y}`,
                          '--angle', String(angle), '--rays', '1']).rays[0];
      const r = lines[i];
      assert.equal(r.hit, c.hit);
      assert.ok(close(r.length, c.length, 1e-9), `ray ${i}: ${r.length} vs ${c.length}`);
      assert.deepEqual(r.cell, c.cell);
      assert.equal(r.tile, c.tile);
      assert.equal(r.side, c.side);
      assert.ok(close(r.point[0], c.point[0], 1e-9) && close(r.point[1], c.point[1], 1e-9));
    }
  }
});

check('--rays-from - reads stdin', () => {
  const a = ok(['cast', '--map', courtyard, '--rays-from', '-'], { input: raysText });
  const b = ok(['cast', '--map', courtyard, '--rays-from', raysFile]);
  assert.equal(a, b);
  assert.equal(ok(['cast', '--map', courtyard, '--rays-from', '-'], { input: '# nothing\n\n' }), '',
               'no rays, no output');
  // CRLF input and a miss on the open map
  const m = ndjson(ok(['cast', '--map', openField, '--rays-from', '-'], { input: '10.5 4.5 0 -1\r\n10.5 4.5 0 -2\r\n' }));
  assert.equal(m.length, 2);
  for (const r of m) { checkRay(r, false); assert.equal(r.hit, false); }
});

// A --rays-from batch is bounded ray by ray, not as a whole: 60,000 march
// rays at step 0.1 down a 1200-cell corridor each take at most about 12,000
// samples (the batch 7e8, more than the 2e8 budget of one request).
const corridor = path.join(tmp, 'corridor.txt');
fs.writeFileSync(corridor, `${'#'.repeat(1202)}\n#${'.'.repeat(1200)}#\n${'#'.repeat(1202)}\n`);

check('--rays-from: each ray is bounded alone, so a 60,000-ray march batch runs', () => {
  const n = 60000;
  const input = Array.from({ length: n }, (_, i) => `1.5 1.5 1 ${((i % 200) - 100) * 1e-5}\n`).join('');
  const r = cli(['cast', '--map', corridor, '--method', 'march', '--step', '0.1', '--rays-from', '-'], { input });
  assert.equal(r.status, 0, `exit ${r.status}: ${r.stderr}`);
  assert.equal(r.stderr, '');
  const lines = ndjson(r.stdout);
  assert.equal(lines.length, n);
  for (const i of [0, 100, 59999]) { checkRay(lines[i], false); assert.ok(lines[i].hit, `ray ${i} hits`); }
  assert.ok(lines[100].length > 1000, `the straight ray runs the corridor: ${lines[100].length}`);
  // one ray alone over the budget is still refused up front
  const wide4096 = path.join(tmp, 'wide4096.txt');
  fs.writeFileSync(wide4096, `${'.'.repeat(4096)}\n${'.'.repeat(4096)}\n`);
  const wideRay = cli(['cast', '--map', wide4096, '--method', 'march', '--step', '1e-6', '--rays-from', '-'],
                      { input: '0.5 0.5 1 0\n' });
  assert.equal(wideRay.status, 2);
  assert.match(wideRay.stderr, /^cast: --step: march step 0\.000001 on a 4096x2 map: 1 ray x 4\.1e\+9 samples exceed the budget/);
  assert.equal(wideRay.stdout, '');
});

check('--rays-from - streams: rays come out before the input ends', async () => {
  const { spawn } = require('node:child_process');
  const child = spawn(process.execPath, [cliScript, 'cast', '--map', courtyard, '--rays-from', '-'],
                      { cwd: root, stdio: ['pipe', 'pipe', 'pipe'] });
  let out = '';
  let err = '';
  child.stderr.on('data', (d) => { err += d; });
  const firstOutput = new Promise((resolve) => child.stdout.once('data', resolve));
  child.stdout.on('data', (d) => { out += d; });
  const line = '3.5 2.5 1 0.25\n';
  child.stdin.write(line.repeat(20000));
  // stdin stays open: the rays cast so far must arrive anyway
  // the timer is cleared once output came: a pending one would hold the
  // process (and npm test) open for the rest of its 60 s
  let timer;
  const got = await Promise.race([firstOutput.then(() => 'output'),
                                  new Promise((resolve) => { timer = setTimeout(() => resolve('timeout'), 60000); })]);
  clearTimeout(timer);
  assert.equal(got, 'output', `no output within 60 s while stdin is open (stderr: ${err})`);
  child.stdin.end(line);
  const code = await new Promise((resolve) => child.on('close', resolve));
  assert.equal(code, 0, err);
  assert.equal(out.split('\n').length - 1, 20001);
});

// ---------------------------------------------------------------------------
// PNG decoding with pngjs, the library the CLI encodes with (it checks every
// chunk's CRC and the zlib stream).

/** Decodes an 8-bit RGBA non-interlaced PNG: {width, height, pixel(x, y) -> [r,g,b,a]}. */
function decodePng(buf) {
  assert.deepEqual([...buf.subarray(0, 8)], [137, 80, 78, 71, 13, 10, 26, 10], 'PNG signature');
  const img = PNG.sync.read(buf);
  assert.deepEqual([img.depth, img.colorType, img.interlace], [8, 6, false], '8-bit RGBA, no interlace');
  const { width, height, data: px } = img;
  return { width, height, pixel: (x, y) => [...px.subarray(4 * (y * width + x), 4 * (y * width + x) + 4)] };
}

check('render writes a PNG of the requested size with walls in it', () => {
  const out = path.join(tmp, 'frame.png');
  ok(['render', '--map', courtyard, '--width', '96', '--height', '60', '--out', out,
      '--textures', 'off', '--floor', 'flat']);
  const img = decodePng(fs.readFileSync(out));
  assert.equal(img.width, 96);
  assert.equal(img.height, 60);
  for (let y = 0; y < 60; y++) for (let x = 0; x < 96; x++) assert.equal(img.pixel(x, y)[3], 255, 'opaque');
  // looking along +x from (3.5, 2.5): the '#' wall 3.5 cells away, x-facing,
  // colour (150 150 156) fogged towards (40 42 52) by 3.5/24
  const f = 3.5 / 24;
  const want = [150, 150, 156].map((c, i) => c + ([40, 42, 52][i] - c) * f);
  const got = img.pixel(48, 30);
  got.slice(0, 3).forEach((c, i) => assert.ok(Math.abs(c - want[i]) <= 1.5, `wall pixel ${got} vs ${want}`));
  // ceiling at the top and floor at the bottom are not the wall's colour
  assert.notDeepEqual(img.pixel(48, 0), got);
  assert.notDeepEqual(img.pixel(48, 59), got);
});

check('render: --rays, --minimap, --out -', () => {
  const png = ok(['render', '--map', 'maze', '--width', '50', '--height', '31', '--rays', '7',
                  '--projection', 'plane', '--method', 'subcell', '--out', '-'], { binary: true });
  const img = decodePng(png);
  assert.equal(img.width, 50);
  assert.equal(img.height, 31);
  const a = path.join(tmp, 'a.png'), b = path.join(tmp, 'b.png');
  ok(['render', '--map', courtyard, '--width', '160', '--height', '100', '--out', a]);
  ok(['render', '--map', courtyard, '--width', '160', '--height', '100', '--out', b, '--minimap']);
  const pa = decodePng(fs.readFileSync(a)), pb = decodePng(fs.readFileSync(b));
  // scale 2 px a cell from (8, 8): cell (0, 0) is the '#' border, cell (1, 1) floor
  assert.deepEqual(pb.pixel(8, 8), [150, 150, 156, 255], "the minimap's corner wall");
  assert.deepEqual(pb.pixel(10, 10), [20, 20, 26, 255], "the minimap's floor");
  assert.notDeepEqual(pa.pixel(10, 10), pb.pixel(10, 10));
  assert.deepEqual(pa.pixel(150, 50), pb.pixel(150, 50), 'the view outside the minimap is unchanged');
});

check('render draws things: a lamp in the open changes the centre columns, behind a wall pillar nothing', () => {
  // the camera at (2.5, 2.5) looking along +x at a lamp at (7, 2); in the
  // second map a wall pillar at (4, 2) stands between them
  const open = ['##########', '#........#', '#.@....l.#', '#........#', '##########'].join('\n') + '\n';
  const behind = open.replace('#.@....l.#', '#.@.#..l.#');
  const pic = (name, text) => {
    const file = path.join(tmp, name);
    fs.writeFileSync(file, text);
    return decodePng(ok(['render', '--map', file, '--width', '120', '--height', '80', '--projection', 'plane',
                         '--out', '-'], { binary: true }));
  };
  const changed = (a, b) => {
    const cols = new Set();
    for (let y = 0; y < 80; y++) for (let x = 0; x < 120; x++) if (a.pixel(x, y).join() !== b.pixel(x, y).join()) cols.add(x);
    return [...cols].sort((x, y) => x - y);
  };
  const shown = changed(pic('open.txt', open), pic('open-bare.txt', open.replace('l', '.')));
  assert.ok(shown.length > 0 && shown.every((x) => Math.abs(x - 60) < 8), `the lamp in the open changes columns ${shown}`);
  assert.deepEqual(changed(pic('behind.txt', behind), pic('behind-bare.txt', behind.replace('l', '.'))), [],
                   'behind the pillar the lamp changes nothing');
});

check('render --scale 50: the frame drawn at half the size, each pixel repeated 2x2', () => {
  const args = ['render', '--map', courtyard, '--angle', '20', '--textures', 'on', '--floor', 'textured'];
  const half = decodePng(ok([...args, '--width', '48', '--height', '30', '--out', '-'], { binary: true }));
  const big = decodePng(ok([...args, '--width', '96', '--height', '60', '--scale', '50', '--out', '-'], { binary: true }));
  assert.deepEqual([big.width, big.height], [96, 60]);
  for (let y = 0; y < 60; y++) {
    for (let x = 0; x < 96; x++) assert.deepEqual(big.pixel(x, y), half.pixel(x >> 1, y >> 1), `pixel ${x},${y}`);
  }
});

// The golden picture: a fixed textured pose, compared pixel by pixel (decoded,
// so a different PNG encoder or compression level does not matter).
const GOLDEN = path.join('e2e', 'golden', 'courtyard-textured-160x80.png');
const GOLDEN_ARGS = ['--map', 'courtyard', '--pos', '3.5,2.5', '--angle', '30', '--fov', '66',
                     '--projection', 'plane', '--method', 'dda', '--width', '160', '--height', '80',
                     '--textures', 'on', '--floor', 'textured'];

check('render: the textured golden picture, exactly', () => {
  const png = ok(['render', ...GOLDEN_ARGS, '--out', '-'], { binary: true });
  const got = decodePng(png);
  const want = decodePng(fs.readFileSync(path.join(root, GOLDEN)));
  const regen = `if the picture is meant to change, regenerate it with: ` +
    `npm run --silent render -- ${GOLDEN_ARGS.join(' ')} --out ${GOLDEN}`;
  assert.deepEqual([got.width, got.height], [want.width, want.height], `size; ${regen}`);
  let diff = 0, first = null;
  for (let y = 0; y < want.height; y++) {
    for (let x = 0; x < want.width; x++) {
      const a = got.pixel(x, y), b = want.pixel(x, y);
      if (a.some((c, i) => c !== b[i])) { diff += 1; if (!first) first = `(${x}, ${y}): ${a} instead of ${b}`; }
    }
  }
  assert.equal(diff, 0, `${diff} pixels differ from ${GOLDEN}, the first at ${first}; ${regen}`);
  // the picture is not trivially flat: many colours on walls, floor and ceiling
  const colours = new Set();
  for (let y = 0; y < want.height; y++) for (let x = 0; x < want.width; x++) colours.add(want.pixel(x, y).join());
  assert.ok(colours.size > 500, `only ${colours.size} colours in the golden picture`);
});

check('render: --textures and --floor switch walls and floor between textures and flat', () => {
  const pic = (t, f) => decodePng(ok(['render', ...GOLDEN_ARGS.slice(0, -4), '--textures', t, '--floor', f,
                                      '--out', '-'], { binary: true }));
  const pics = { onT: pic('on', 'textured'), onF: pic('on', 'flat'), offT: pic('off', 'textured'), offF: pic('off', 'flat') };
  // row 40 crosses walls; row 79 is floor in every column here, row 0 ceiling
  const row = (img, y) => Array.from({ length: 160 }, (_, x) => img.pixel(x, y).join()).join(' ');
  assert.equal(row(pics.onT, 79), row(pics.offT, 79), 'the floor does not depend on the wall switch');
  assert.notEqual(row(pics.onT, 79), row(pics.onF, 79), '--floor flat changes the floor');
  assert.equal(new Set(row(pics.offF, 79).split(' ')).size, 1, 'a flat floor row is one colour');
  assert.notEqual(row(pics.onT, 40), row(pics.offT, 40), '--textures off changes the walls');
  assert.equal(row(pics.onF, 40), row(pics.onT, 40), 'the walls do not depend on the floor switch at the horizon');
});

// The door families' map (raycaster.families/door-map): `|` doors in cells
// (6, 2) and (6, 6), leaves on x = 6.5; `-` doors in (3, 4) and (9, 4).
const doorsMap = path.join(tmp, 'doors.txt');
fs.writeFileSync(doorsMap, ['#############', '#.....#.....#', '#.....|.....#', '#.....#.....#',
                            '###-#####-###', '#.....#.....#', '#.....|.....#', '#.....#.....#',
                            '#############'].join('\n') + '\n');

check('cast: a ray that ends on a door leaf reports the door\'s tile and the distance to the leaf', () => {
  for (const method of ['dda', 'subcell', 'subcell-fixed', 'march', 'dda-f32', 'dda-fixed', 'faces']) {
    const r = castJson(['--map', doorsMap, '--method', method, '--pos', '4.5,2.5', '--angle', '0', '--rays', '1']).rays[0];
    checkRay(r, true);
    assert.equal(r.tile, '|', method);
    assert.deepEqual(r.cell, [6, 2], method);
    assert.equal(r.side, 'x', method);
    assert.ok(Math.abs(r.length - 2) <= 0.011, `${method}: length ${r.length}`);
    // --doors 1: every door open, the ray goes on to the east room's wall
    const o = castJson(['--map', doorsMap, '--method', method, '--pos', '4.5,2.5', '--angle', '0', '--rays', '1',
                        '--doors', '1']).rays[0];
    assert.equal(o.tile, '#', method);
    assert.deepEqual(o.cell, [12, 2], method);
  }
  // a `-` door from the north, and the camera's whole fan
  const d = castJson(['--map', doorsMap, '--pos', '3.25,2', '--angle', '90', '--rays', '1']).rays[0];
  assert.deepEqual([d.tile, d.cell, d.side, d.length], ['-', [3, 4], 'y', 2.5]);
  const fan = castJson(['--map', doorsMap, '--pos', '3.5,2.5', '--angle', '0', '--fov', '10', '--rays', '9']);
  assert.ok(fan.rays.every((r) => r.tile === '|' && r.cell[0] === 6), 'the fan meets the closed leaf');
});

check('cast --doors F: half open, the leaf covers the north half of its cell; the open edge passes', () => {
  const ndj = (doors, input) => ndjson(ok(['cast', '--map', doorsMap, '--doors', doors, '--rays-from', '-'], { input }));
  const rays = '4.5 2.25 1 0\n4.5 2.75 1 0\n4.5 2.5 1 0\n8.5 2.25 -1 0\n';
  const half = ndj('0.5', rays);
  assert.deepEqual(half.map((r) => r.tile), ['|', '#', '#', '|'], 'the edge s = 0.5 itself passes');
  assert.deepEqual(half.map((r) => r.length), [2, 7.5, 7.5, 2]);
  assert.deepEqual(ndj('0', rays).map((r) => r.tile), ['|', '|', '|', '|']);
  assert.deepEqual(ndj('1', rays).map((r) => r.tile), ['#', '#', '#', '#']);
  assert.deepEqual(ndj('.25', rays).map((r) => r.tile), ['|', '#', '|', '|']);
});

check('render --doors: closed and open doors draw different pictures of the same size', () => {
  const pic = (doors) => {
    const r = cli(['render', '--map', doorsMap, '--pos', '3.5,2.5', '--angle', '0', '--doors', doors,
                   '--width', '96', '--height', '64', '--out', '-'], { binary: true });
    assert.equal(r.status, 0, r.stderr);
    decodePng(r.stdout);
    return PNG.sync.read(r.stdout);
  };
  const closed = pic('0'), open = pic('1');
  assert.deepEqual([closed.width, closed.height, open.width, open.height], [96, 64, 96, 64]);
  assert.ok(!closed.data.equals(open.data), 'an open door shows the room behind it');
  assert.ok(pic('0').data.equals(closed.data), 'deterministic');
});

check('--help prints usage and exits 0', () => {
  for (const cmd of ['cast', 'render']) {
    const out = ok([cmd, '--help']);
    assert.match(out, new RegExp(`^usage: ${cmd} `));
    assert.match(out, /--map/);
  }
  assert.match(ok(['--help']), /usage/);
});

// ---------------------------------------------------------------------------
// Bad input: exit 2, one line on stderr, nothing on stdout.

const ragged = path.join(tmp, 'ragged.txt');
fs.writeFileSync(ragged, '####\n#..#\n#...#\n####\n');
const badRays = path.join(tmp, 'bad-rays.txt');
fs.writeFileSync(badRays, '3.5 2.5 1 0\n3.5 2.5 0 1\n\n# fine so far\n3.5 2.5 1\n');

const wide = path.join(tmp, 'wide.txt');
fs.writeFileSync(wide, `${'.'.repeat(4096)}\n${'.'.repeat(4096)}\n`);
const hugeLine = `3.5 2.5 1 ${'x'.repeat(10 * 1024 * 1024)}\n`;
const hugeWord = `${'y'.repeat(10 * 1024 * 1024)}\n`;

const badCases = [
  [['cast'], /--map: missing/],
  [['cast', '--map'], /--map: missing value/],
  [['cast', '--map', path.join(tmp, 'nope.txt')], /--map: cannot read .*nope\.txt/],
  [['cast', '--map', tmp], /--map: cannot read/],
  [['cast', '--map', ragged], new RegExp(`^cast: ${ragged.replace(/[.\\/]/g, '\\$&')}:3:5: ragged row`)],
  [['cast', '--map', courtyard, '--bogus', '1'], /unknown option "--bogus"/],
  [['cast', '--map', courtyard, 'stray'], /unexpected argument "stray"/],
  [['cast', '--map', courtyard, '--pos', 'abc'], /^cast: --pos: expected X,Y numbers, got "abc"$/],
  [['cast', '--map', courtyard, '--pos', '1,2,3'], /--pos: expected X,Y/],
  [['cast', '--map', courtyard, '--pos', '0.5,0.5'], /--pos: .*inside a wall/],
  [['cast', '--map', courtyard, '--pos', '30,2'], /--pos: .*off the map/],
  [['cast', '--map', courtyard, '--pos', '-1,2'], /--pos: .*off the map/],
  [['cast', '--map', courtyard, '--angle', 'NaN'], /--angle: expected a number, got "NaN"/],
  [['cast', '--map', courtyard, '--angle', '1e999'], /--angle: expected a number/],
  [['cast', '--map', courtyard, '--fov', '0'], /--fov/],
  [['cast', '--map', courtyard, '--fov', '180'], /--fov/],
  [['cast', '--map', courtyard, '--rays', '0'], /--rays: 0 is too small/],
  [['cast', '--map', courtyard, '--rays', '-3'], /--rays/],
  [['cast', '--map', courtyard, '--rays', '2.5'], /--rays: expected a whole number/],
  [['cast', '--map', courtyard, '--method', 'bogus'], /--method: unknown method "bogus"/],
  [['cast', '--map', courtyard, '--projection', 'bogus'], /--projection: unknown projection "bogus"/],
  [['cast', '--map', courtyard, '--step', '0'], /--step/],
  [['cast', '--map', courtyard, '--max-distance', '-1'], /--max-distance/],
  [['cast', '--map', courtyard, '--doors', '1.5'], /^cast: --doors: 1.5 is not between 0 \(closed\) and 1 \(open\)$/],
  [['cast', '--map', courtyard, '--doors', '-0.25'], /^cast: --doors: -0.25 is not between 0/],
  [['cast', '--map', courtyard, '--doors', 'ajar'], /^cast: --doors: expected a number, got "ajar"$/],
  [['cast', '--map', courtyard, '--doors', 'NaN'], /^cast: --doors: expected a number/],
  [['render', '--map', courtyard, '--doors', '2', '--out', path.join(tmp, 'x.png')], /^render: --doors: 2 is not between 0/],
  [['cast', '--map', courtyard, '--rays', '4', '--rays', '5'], /--rays: given twice/],
  [['cast', '--map', courtyard, '--rays-from', badRays], new RegExp(`${badRays.replace(/[.\\/]/g, '\\$&')}:5: expected 4 numbers`)],
  [['cast', '--map', courtyard, '--rays-from', '-', { input: '3.5 2.5 1 0\n3.5 2.5 0 0\n' }], /<stdin>:2: direction \[0, 0\] is zero/],
  [['cast', '--map', courtyard, '--rays-from', '-', { input: '3.5 2.5 1 x\n' }], /<stdin>:1: expected a number, got "x"/],
  [['cast', '--map', courtyard, '--rays-from', '-', { input: '0.5 0.5 1 0\n' }], /<stdin>:1: .*inside a wall/],
  [['cast', '--map', courtyard, '--rays-from', '-', { input: '3.5 NaN 1 0\n' }], /<stdin>:1: expected a number/],
  [['cast', '--map', courtyard, '--rays-from', path.join(tmp, 'none.txt')], /--rays-from: cannot read/],
  // a rejected 10 MB line is quoted, not echoed whole (the one line stays short)
  [['cast', '--map', courtyard, '--rays-from', '-', { input: hugeLine }], /^cast: <stdin>:1: expected a number, got "x{40}"\.\.\. \(10485760 characters\)$/],
  [['cast', '--map', courtyard, '--rays-from', '-', { input: hugeWord }], /^cast: <stdin>:1: expected 4 numbers "x y dx dy", got 1 field in "y{40}"\.\.\. \(10485760 characters\)$/],
  // a byte-order mark is skipped at the start of a stream (as of a map), refused elsewhere
  [['cast', '--map', courtyard, '--rays-from', '-', { input: '3.5 2.5 1 0\n\uFEFF3.5 2.5 0 1\n' }], /<stdin>:2: byte-order mark U\+FEFF at column 1/],
  // march work is bounded up front
  [['cast', '--map', wide, '--method', 'march', '--step', '1e-6'], /^cast: --step: march step 0\.000001 on a 4096x2 map: 64 rays x 4\.1e\+9 samples exceed the budget of 200000000 samples; use a step of at least .* or fewer rays$/],
  [['render', '--map', wide, '--method', 'march', '--step', '1e-6', '--out', path.join(tmp, 'x.png')], /--step: march step 0\.000001 .* exceed the budget/],
  [['cast', '--map', courtyard, '--rays-from', raysFile, '--pos', '3.5,2.5'], /--rays-from: cannot be combined with --pos/],
  [['render', '--map', courtyard], /--out: missing/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--width', '0'], /--width/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--width', '1.5'], /--width: expected a whole number/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--height', '20000'], /--height: 20000 is too large/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--width', 'abc'], /--width/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--width', '64', '--rays', '65'], /--rays: 65 is more than --width 64/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--rays', '0'], /--rays/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'no', 'dir', 'x.png')], /--out: cannot write/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--rays-from', raysFile], /unknown option "--rays-from"/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--pos', '0,0'], /--pos: .*inside a wall/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--textures', 'maybe'], /--textures: unknown textures "maybe"; expected one of on, off/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--floor', 'carpet'], /--floor: unknown floor "carpet"; expected one of textured, flat/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--scale', '10'], /--scale: 10 is too small/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--scale', 'auto'], /--scale: expected a whole number/],
  [['render', '--map', courtyard, '--out', path.join(tmp, 'x.png'), '--width', '64', '--scale', '25', '--rays', '20'], /--rays: 20 is more than the 16 columns drawn at --scale 25/],
  [['cast', '--map', courtyard, '--textures', 'on'], /unknown option "--textures"/],
  [['frobnicate'], /unknown command "frobnicate"/],
];

check('a byte-order mark at the start of a map file or a --rays-from stream is skipped', () => {
  const bomMap = path.join(tmp, 'bom-map.txt');
  fs.writeFileSync(bomMap, '\uFEFF' + fs.readFileSync(courtyard, 'utf8'));
  const plain = castJson(['--map', courtyard, '--pos', '3.5,2.5', '--rays', '4']);
  assert.deepEqual(castJson(['--map', bomMap, '--pos', '3.5,2.5', '--rays', '4']).rays, plain.rays);
  const lines = ndjson(ok(['cast', '--map', bomMap, '--rays-from', '-'], { input: '\uFEFF3.5 2.5 1 0\n' }));
  assert.equal(lines.length, 1);
  assert.ok(lines[0].hit);
});

check('directions are walked as given: huge, subnormal, tiny next to large', () => {
  const input = '3.5 2.5 1.7976931348623157e308 1e308\n3.5 2.2 5e-324 5e-324\n3 2.5 -5e-324 -3.0\n';
  const [huge, sub, tiny] = ndjson(ok(['cast', '--map', courtyard, '--rays-from', '-'], { input }));
  assert.ok(huge.hit, 'no overflow into a false miss');
  assert.deepEqual(huge.dir, [1.7976931348623157e308, 1e308]);
  assert.ok(sub.hit && Math.abs(sub.length - Math.hypot(sub.point[0] - 3.5, sub.point[1] - 2.2)) < 1e-12,
            'length is the distance to the hit');
  assert.ok(tiny.hit && tiny.cell[0] === 2, `faces column 2, the cell before x = 3: ${tiny.cell}`);
});

// The largest map's text (raycaster.grid/max-text-bytes): a byte-order mark
// and 4096 rows of 4096 cells ended by \r\n.
const MAX_MAP_BYTES = 3 + 4096 * (4096 + 2);

/** Writes about `mb` MB of rows of 4096 '.' to `file` quickly: one buffer of 256 rows (1 MiB and a
 *  line ends) written again and again. */
function bigMapFile(file, mb) {
  const row = Buffer.from('.'.repeat(4096) + '\n');
  const block = Buffer.alloc(256 * row.length);
  for (let at = 0; at < block.length; at += row.length) row.copy(block, at);
  const fd = fs.openSync(file, 'w');
  try { for (let i = 0; i < mb; i++) fs.writeSync(fd, block); } finally { fs.closeSync(fd); }
}

/** `cli` under /usr/bin/time -v: {status, stdout, stderr (the CLI's, time's report removed), peakRssMB}. */
function timedCli(args) {
  const r = spawnSync('/usr/bin/time', ['-v', process.execPath, cliScript, ...args],
                      { cwd: root, input: '', encoding: 'utf8', timeout: 120000 });
  if (r.error) throw r.error;
  const at = r.stderr.search(/(Command exited with non-zero status \d+\n)?\tCommand being timed:/);
  const rss = /Maximum resident set size \(kbytes\): (\d+)/.exec(r.stderr);
  return { status: r.status, stdout: r.stdout, stderr: at >= 0 ? r.stderr.slice(0, at) : r.stderr,
           peakRssMB: rss ? Number(rss[1]) / 1024 : NaN };
}

check('a map file larger than the largest map is refused after reading its bound, not whole: 300 MB and 20 MB', (t) => {
  if (!fs.existsSync('/usr/bin/time')) { t.skip('needs /usr/bin/time (GNU time)'); return; }
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-cli-big-'));
  try {
    const results = [];
    for (const mb of [20, 300]) {
      const file = path.join(dir, `big-${mb}.txt`);
      bigMapFile(file, mb);
      for (const command of ['cast', 'render']) {
        const r = timedCli([command, '--map', file, ...(command === 'render' ? ['--out', path.join(dir, 'x.png')] : [])]);
        const what = `${command} on ${mb} MB`;
        assert.equal(r.status, 2, `exit code for ${what}: ${r.status} (${r.stderr})`);
        assert.equal(r.stdout, '', `no stdout for ${what}`);
        assert.match(r.stderr, /^[^\n]+\n$/, `one stderr line for ${what}: ${JSON.stringify(r.stderr.slice(0, 300))}`);
        const m = new RegExp(`^${command}: ${file.replace(/[.\\/]/g, '\\$&')}: larger than the largest map ` +
                             `\\(4096x4096 cells: at most ${MAX_MAP_BYTES} bytes\\); refused after reading (\\d+) bytes$`).exec(r.stderr.trimEnd());
        assert.ok(m, `message for ${what}: ${r.stderr}`);
        // what it read: one byte past the bound, whatever the file's size
        assert.equal(Number(m[1]), MAX_MAP_BYTES + 1, `bytes read for ${what}`);
        results.push({ what, peakRssMB: r.peakRssMB });
      }
      fs.rmSync(file);
    }
    console.log(`# peak RSS of a refused map file (/usr/bin/time -v): ${results.map((r) => `${r.what} ${r.peakRssMB.toFixed(0)} MB`).join(', ')}`);
    // a generous bound: a process that read the 300 MB file whole would
    // hold at least the file
    for (const r of results) assert.ok(r.peakRssMB < 300, `${r.what}: peak RSS ${r.peakRssMB.toFixed(0)} MB`);
    assert.ok(!fs.existsSync(path.join(dir, 'x.png')), 'no PNG written');
  } finally { fs.rmSync(dir, { recursive: true, force: true }); }
});

check('bad input: exit 2, one line on stderr, nothing on stdout', async () => {
  // three commands at a time (each is a Node start-up and a bundle load,
  // most of a case's time); the results are checked in the cases' order
  const runs = badCases.map((c) => {
    const opts = typeof c[0][c[0].length - 1] === 'object' ? c[0].pop() : {};
    return { args: c[0], re: c[1], opts };
  });
  let next = 0;
  const worker = async () => {
    while (next < runs.length) { const r = runs[next++]; r.result = await cliLater(r.args, r.opts); }
  };
  await Promise.all([worker(), worker(), worker()]);
  for (const { args, re, result: r } of runs) {
    const what = args.join(' ');
    assert.equal(r.status, 2, `exit code for ${what}: ${r.status} (${r.stderr})`);
    assert.equal(r.stdout, '', `no stdout for ${what}`);
    assert.match(r.stderr, /^[^\n]+\n$/, `one stderr line for ${what}: ${JSON.stringify(r.stderr)}`);
    assert.match(r.stderr.trimEnd(), re, `message for ${what}`);
    assert.match(r.stderr, /^(cast|render|raycaster): /, 'names the command');
  }
  assert.ok(!fs.existsSync(path.join(tmp, 'x.png')), 'no PNG written on bad input');
});
