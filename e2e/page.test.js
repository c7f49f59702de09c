// End-to-end checks of the page in headless Chromium and headless Firefox
// (puppeteer-core; TEST_BROWSERS=chromium or firefox runs one engine), the
// whole list in each engine, split into E2E_SHARDS shards (one per four
// cores unless set), each a browser of its own; every shard of both engines
// side by side (E2E_SERIAL=1: one after the other); a shard's lines are
// printed when it is done.
// Builds nothing: run `node script/build.js app` first (npm test does).
// Serves resources/public on a free port (E2E_PAGE_DIR=<dir> serves another
// copy of a built page: cljs.main's app build and shadow-cljs's :app build
// both write resources/public/js/main.js), drives the page, prints one line per
// check and a machine-readable last line:
//   E2E engine=<chromium|firefox> ran=<n> passed=<n> failed=<n> [fps=<f>] [explain_fps=<f>]
// a line per engine (its shards added up); fps and explain_fps, printed, never
// asserted, only when that engine ran the check that counts them.
// Exits non-zero when a check fails. E2E_VERBOSE=1 prints browser console output;
// E2E_ONLY=<regexp> runs only the checks whose names match.
//
// Every check states the page it starts from: its own tab, or the shared
// tab put back to a stated view (`reset`: raycaster.main/open_view, the
// path a link takes), so any one runs alone and the order does not matter.
// No check asserts a duration: what protects the page from stalling is
// asserted as the work it does per task and per frame, in counts
// (raycaster.main/debug_state's workCounts); durations are printed.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { serve } = require('../script/serve');
const { launch, engines, downloadDir } = require('../script/browser');
const { hostileProblems } = require('./hostile');
const { productChecks } = require('./product');
const { hostileLinkChecks } = require('./hostile_link');
const { settingsChecks } = require('./settings');
const { thingsChecks } = require('./things');
const { worldChecks } = require('./world');
const { bounded, WAIT_MS } = require('./tabs');

const root = path.join(__dirname, '..');
// Firefox runs every check but these, the stated subset issue 19 allows
// (the whole list twice would take npm test past its time budget): each
// tests state logic that is the same code in both engines, and Chromium runs
// it; what it drives through the engine (a key, a click, a reload, a file, a
// worker, a select, a colour input) another check runs in Firefox too, named
// beside it. Every check of the page's layout, keys, mouse, touch, links,
// hostile links, big maps, workers, pictures and frame rate runs in both.
const FIREFOX_SKIPS = [
  // movement, meter, explain and editing logic (keys: "holding W walks")
  'walls block movement',
  'the accuracy meter:',
  '"show a failing ray" for subcell',
  'next / previous (keys and buttons)',
  'dragging on the minimap paints',
  "the explain mode's frame:",
  // slicing and link logic ("a 4096x4096 map", "the URL fragment follows the
  // view, and a reload comes back to it", "a bad map file" for the upload)
  'a 2048x2048 map loads in slices',
  'minimap: a 400x400 striped map',
  'a shared link opens its view',
  'links: old links keep working',
  "links: a failing ray's view survives a reload",
  'links: an uploaded map, edited, survives a reload',
  'links: a map too big for a link',
  'init runs once',
  // the same bomb one size smaller ("a mapz of 1 GB of rows")
  'hostile link: a mapz of 200 MB',
  // the world's logic (its input: "doors: Space opens the door faced, a tap";
  // the editor's select: "selecting a map in #map"; workers' pixels:
  // "workers: the picture equals the single-threaded one")
  'doors: facing a door of halls, E opens it',
  'editor: the tile select places a door and a thing',
  'things: a thing behind a pillar',
  "things: the drawing workers draw the halls' things",
  // the settings' logic (the colour input: the fog check with threads=2;
  // the backing store: "the canvas backing store follows devicePixelRatio")
  'the fog colour (a setting of the schema): control, link and picture, threads=1',
  'a bad fog colour in the link',
  'workers: the HUD says the threads and the scale',
  'the auto scale:',
];
// E2E_ONLY=<regexp> runs only the checks whose names match (a quick local run)
const ONLY = process.env.E2E_ONLY ? new RegExp(process.env.E2E_ONLY) : null;
const PAGE_DIR = path.resolve(process.env.E2E_PAGE_DIR || path.join(root, 'resources', 'public'));
// main is max 1024 px wide with 12 px padding: 1280 leaves the canvas at 1024 x 512
const VIEWPORT = { width: 1280, height: 1000, deviceScaleFactor: 1 };
// how long a check may run before it is called hung (a bound on waiting, not a
// speed asserted: the busiest machine's run of any check is far below it)
const CHECK_TIMEOUT_MS = 120000;

const courtyard = fs.readFileSync(path.join(root, 'resources', 'maps', 'courtyard.txt'), 'utf8')
  .split('\n').filter((l) => l.length);

function assert(cond, msg) { if (!cond) throw new Error(msg); }
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Resolves after `n` animation frames of the page in which it also showed `n`
 *  frames, drawn or still (with workers a frame may take more than one animation frame: the
 *  last one drawn then started after whatever the caller changed before). */
const frames = (page, n = 3) => page.evaluate((n) => new Promise((resolve) => {
  // frames that show their state: drawn, or still (nothing changed, nothing redrawn)
  const drawn = () => (window.raycaster && raycaster.main && raycaster.main.frames_shown
    ? raycaster.main.frames_shown() : null);
  const start = drawn();
  let k = 0;
  const step = () => {
    k++;
    const d = drawn();
    if (k >= n && (start === null || d === null || d - start >= n)) resolve(); else requestAnimationFrame(step);
  };
  requestAnimationFrame(step);
}), n);

const state = (page) => page.evaluate(() => raycaster.main.debug_state());

/** Pixel statistics of the canvas: a hash of the whole picture and, in the band
 *  of +-16 rows around the horizon, the share of pixels that are neither the
 *  ceiling nor the floor colour there (i.e. walls). */
const picture = (page) => page.evaluate(() => {
  const c = document.getElementById('view');
  const { width: w, height: h } = c;
  const d = c.getContext('2d').getImageData(0, 0, w, h).data;
  let hash = 0;
  for (let i = 0; i < d.length; i += 4 * 7) hash = (hash * 31 + d[i] + 3 * d[i + 1] + 7 * d[i + 2]) | 0;
  const half = Math.floor(h / 2);
  const px = (x, y) => { const i = 4 * (y * w + x); return [d[i], d[i + 1], d[i + 2]]; };
  const diff = (a, b) => Math.abs(a[0] - b[0]) + Math.abs(a[1] - b[1]) + Math.abs(a[2] - b[2]);
  // the background colours next to the horizon (render/default-style)
  const ceiling = [52, 56, 72], floor = [70, 62, 54];
  let walls = 0, total = 0;
  for (let y = half - 16; y < half + 16; y++) {
    for (let x = 0; x < w; x++) {
      const p = px(x, y);
      total++;
      if (diff(p, ceiling) > 24 && diff(p, floor) > 24) walls++;
    }
  }
  return { w, h, hash, wallShare: walls / total };
});

/** Runs `fn` with flat walls, a flat floor and no fog (the colours `picture`
 *  classifies), then switches them back on. */
async function flat(page, fn) {
  const set = (id, on) => page.$eval(`#${id}`, (e, on) => {
    if (e.checked !== on) e.click();
  }, on);
  await set('textures', false);
  await page.select('#floor', 'flat');
  await set('fog', false);
  await frames(page, 2);
  try { return await fn(); } finally {
    await set('textures', true);
    await page.select('#floor', 'textured');
    await set('fog', true);
    await frames(page, 2);
  }
}

/** Distinct colours per column in the +-16 rows around the horizon, averaged
 *  over the 17 columns at the centre of the view. */
const centreColours = (page) => page.evaluate(() => {
  const c = document.getElementById('view');
  const { width: w, height: h } = c;
  const half = Math.floor(h / 2);
  const d = c.getContext('2d').getImageData(Math.floor(w / 2) - 8, half - 16, 17, 32).data;
  let sum = 0;
  for (let x = 0; x < 17; x++) {
    const seen = new Set();
    for (let y = 0; y < 32; y++) { const i = 4 * (y * 17 + x); seen.add(`${d[i]},${d[i + 1]},${d[i + 2]}`); }
    sum += seen.size;
  }
  return sum / 17;
});

function inWall(map, [x, y]) {
  const row = map[Math.floor(y)];
  if (!row) return true;
  const c = row[Math.floor(x)];
  return c === undefined || !('.0@'.includes(c));
}

async function holdKey(page, code, ms) {
  await page.focus('#view');
  await page.keyboard.down(code);
  await sleep(ms);
  await page.keyboard.up(code);
  await frames(page, 2);
}

/** A hash of the right half of the 3D view: the walls, without the minimap (top left). */
const viewHash = (page) => page.evaluate(() => {
  const c = document.getElementById('view');
  const d = c.getContext('2d').getImageData(Math.floor(c.width / 2), 0, Math.ceil(c.width / 2), c.height).data;
  let hash = 0;
  for (let i = 0; i < d.length; i += 4 * 3) hash = (hash * 31 + d[i] + 3 * d[i + 1] + 7 * d[i + 2]) | 0;
  return hash;
});

/** The viewport point at the centre of map cell (cx, cy) of a map box of debug_state. */
const cellPoint = (box, cx, cy) => [box.x + (cx + 0.5) * box.cell - box.scrollX,
                                    box.y + (cy + 0.5) * box.cell - box.scrollY];

const cellChar = (text, cx, cy) => text.split('\n')[cy][cx];

const pressKey = async (page, code) => { await page.focus('#view'); await page.keyboard.press(code); await frames(page, 2); };

/** Resolves once the HUD's figures have been renewed twice since it read
 *  `w0` windows (raycaster.hud, every 500 ms of frame time): the first
 *  renewal may close a window begun before whatever the caller changed, the
 *  second holds only frames after it. */
const hudRenewedTwice = (page, w0) =>
  page.waitForFunction((w) => raycaster.main.debug_state().hudWindows >= w + 2, { timeout: WAIT_MS }, w0);

/** Turns (D held: every frame differs) for `n` drawn frames, the page's
 *  work counted from the start (raycaster.main/reset_work): the state after
 *  (`after`, its workCounts), the frames drawn, how long they took (ms; for
 *  printing, never asserted), the frame rate that makes and the HUD. */
async function frameRate(page, n) {
  await page.focus('#view');
  await page.evaluate(() => raycaster.main.reset_work());
  const t0 = Date.now();
  const f0 = (await state(page)).frames;
  const w0 = (await state(page)).hudWindows;
  await page.keyboard.down('KeyD');
  let after, ms, hud;
  try {
    await frames(page, n);
    after = await state(page);
    ms = Date.now() - t0;
    // The HUD is read while the key is held: after its release the next
    // frame is still and, once a window of still frames closes (500 ms of
    // frame time: a single frame on a slow host), the HUD says so; two
    // renewals since the key went down hold turning frames only.
    await hudRenewedTwice(page, w0);
    hud = await page.$eval('#hud', (e) => e.textContent);
  } finally { await page.keyboard.up('KeyD'); }
  return { after, frames: after.frames - f0, ms, fps: (1000 * (after.frames - f0)) / ms, hud };
}

/** Smallest signed difference b - a of two angles, degrees. */
const turned = (a, b) => ((b - a + 540) % 360) - 180;

/** Drags one finger from (x, y) by (dx, dy) CSS pixels of the page in `steps` moves,
 *  holds it for `holdMs`, lifts it and waits two frames. */
async function touchDrag(page, x, y, dx, dy, { steps = 8, holdMs = 0 } = {}) {
  const t = await page.touchscreen.touchStart(x, y);
  for (let k = 1; k <= steps; k++) await t.move(x + (dx * k) / steps, y + (dy * k) / steps);
  if (holdMs) await sleep(holdMs);
  await t.end();
  await frames(page, 2);
}

/** The work counts of the page (debug_state's workCounts) of task kind `k`:
 *  {max, total, tasks}, zeros when no task of that kind ran. */
/** The machine's busy CPU seconds so far (Linux /proc/stat; null elsewhere):
 *  with E2E_CPU=1 each check's line says what it cost the whole machine
 *  (browser processes included), printed, never asserted. */
function busyCpu() {
  try {
    const [, ...f] = fs.readFileSync('/proc/stat', 'utf8').split('\n')[0].trim().split(/\s+/);
    const [u, n, sy, , , irq, sirq, st] = f.map(Number);
    return (u + n + sy + irq + sirq + st) / 100;
  } catch { return null; }
}

const workOf = (s, k) => (s.workCounts && s.workCounts[k]) || { max: 0, total: 0, tasks: 0 };

/** Every check in `engine`; `log` prints a line. Resolves to {failed, line}: the
 *  failure count and the engine's E2E line. */
async function runEngine(engine, log, { shard = 0, shards = 1 } = {}) {
  const server = await serve(PAGE_DIR, 0);
  const url = `http://127.0.0.1:${server.address().port}/`;
  const browser = await launch(engine);
  log(`e2e in ${engine} (${await browser.version()}):`);
  const problems = []; // console errors and page errors, for the whole session
  const results = [];
  const metrics = {};
  let page;
  let seen = 0; // the checks this engine runs, counted in the order of the list
  const check = async (name, fn, timeoutMs = CHECK_TIMEOUT_MS) => {
    if (ONLY && !ONLY.test(name)) return;
    if (engine === 'firefox' && FIREFOX_SKIPS.some((p) => name.startsWith(p))) {
      if (shard === 0) log(`  skip ${name} (Firefox's stated subset: engine-independent logic, run in Chromium)`);
      return;
    }
    // every shard walks the whole list and runs every `shards`-th check
    if (seen++ % shards !== shard) return;
    const t0 = Date.now();
    const c0 = process.env.E2E_CPU ? busyCpu() : null;
    const took = () => `${Date.now() - t0} ms${c0 === null ? '' : `, ${(busyCpu() - c0).toFixed(1)} CPU-s`}`;
    let timer;
    try {
      await Promise.race([fn(), new Promise((_, rej) => {
        timer = setTimeout(() => rej(new Error(`did not finish in ${timeoutMs} ms`)), timeoutMs);
      })]);
      results.push({ name, ok: true });
      log(`  ok   ${name} (${took()})`);
    } catch (e) {
      results.push({ name, ok: false });
      log(`  FAIL ${name} (${took()})\n       ${String(e && e.message || e).replace(/\n/g, '\n       ')}`);
    } finally { clearTimeout(timer); }
  };
  // what a check prints besides its verdict (figures, durations)
  const console = { log };

  // the viewport the shared tab has now (set only when a check wants another)
  let viewportNow = null;
  const setViewport = async (p, v) => {
    const k = JSON.stringify(v);
    if (p !== page || k !== viewportNow) { await p.setViewport(v); if (p === page) viewportNow = k; await frames(p, 2); }
  };
  /** Puts the shared tab at a stated view: VIEWPORT (or `viewport`), render
   *  scale 100 (the checks measure the backing store; the auto scale has its
   *  own checks) and the settings `fragment` names, everything else at its
   *  default (raycaster.main/open_view: the path a link takes); held keys and
   *  pointers let go. Resolves once three frames of it are drawn. */
  const reset = async (fragment = '', viewport = VIEWPORT) => {
    await setViewport(page, viewport);
    await page.evaluate((f) => raycaster.main.open_view(f), ['scale=100', fragment].filter(Boolean).join('&'));
    await frames(page, 3);
  };

  try {
    page = bounded(await browser.newPage());
    page.on('console', (m) => {
      if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
      else if (process.env.E2E_VERBOSE) log(`  [browser ${m.type()}] ${m.text()}`);
    });
    if (process.env.E2E_THROTTLE && engine === 'chromium') {
      // E2E_THROTTLE=N: the shared tab's main thread N times slower (CDP's CPU
      // throttling, Chromium only), to find checks that race the host's speed
      const cdp = await page.target().createCDPSession();
      await cdp.send('Emulation.setCPUThrottlingRate', { rate: Number(process.env.E2E_THROTTLE) });
    }
    page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
    page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
    page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
    if (engine === 'firefox') {
      // Under pointer lock Firefox reports movementX as the pointer's offset from the
      // window's centre, where it warps a real mouse back after every event; synthetic
      // WebDriver moves are not warped back, so each one reads as the whole way from the
      // centre and no drag under the lock can be measured here. Firefox runs the mouse
      // checks with the lock refused (the drag path, which a check of its own covers
      // too); Chromium checks the lock path. Every load of the shared tab gets it.
      await page.evaluateOnNewDocument(() => {
        HTMLCanvasElement.prototype.requestPointerLock = function () {
          return Promise.reject(new DOMException('refused by the test (Firefox, see e2e/page.test.js)', 'NotSupportedError'));
        };
      });
    }
    await setViewport(page, VIEWPORT);
    // the shared tab (the checks that need a fresh load open their own)
    await page.goto(url + '#scale=100', { waitUntil: 'load' });
    await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state);
    await frames(page, 5);

    await check('page loads without console or page errors; canvas is 1024x512', async () => {
      await reset();
      const s = await state(page);
      const size = await page.$eval('#view', (c) => ({ cw: c.clientWidth, ch: c.clientHeight, w: c.width, h: c.height }));
      assert(problems.length === 0, problems.join('\n'));
      assert(size.cw === 1024 && size.ch === 512 && size.w === 1024 && size.h === 512,
        `canvas ${JSON.stringify(size)}, expected 1024x512 CSS and backing pixels`);
      assert(s.map === 'courtyard' && !s.error, `state ${JSON.stringify(s)}`);
      assert(await page.$eval('#error', (e) => e.hidden), '#error is shown on load');
    });

    await check('the canvas shows walls around the horizon', async () => {
      await reset();
      const p = await flat(page, () => picture(page));
      assert(p.wallShare > 0.5, `only ${(100 * p.wallShare).toFixed(1)}% of the horizon band is wall`);
    });

    await check('textured by default; T and the checkbox switch wall textures, G the floor; the HUD says which', async () => {
      await reset();
      const s = await state(page);
      assert(s.textures === true && s.floor === 'textured', `default ${JSON.stringify(s)}`);
      const hud = () => page.$eval('#hud', (e) => e.textContent);
      assert(/textured\s+floor textured/.test(await hud()), `HUD ${await hud()}`);
      const before = await picture(page);
      await page.focus('#view');
      await page.keyboard.press('KeyT');
      await frames(page, 3);
      const off = await picture(page);
      assert((await state(page)).textures === false, 'T did not switch textures off');
      assert(off.hash !== before.hash, 'switching textures off did not change the canvas');
      assert(/flat\s+floor textured/.test(await hud()), `HUD ${await hud()}`);
      await page.click('#textures');
      await frames(page, 3);
      assert((await state(page)).textures === true, 'the checkbox did not switch textures on');
      assert((await picture(page)).hash === before.hash, 'textures back on: not the same picture');
      await page.focus('#view');
      await page.keyboard.press('KeyG');
      await frames(page, 3);
      assert((await state(page)).floor === 'flat', 'G did not switch the floor to flat');
      assert((await picture(page)).hash !== before.hash, 'a flat floor did not change the canvas');
      assert(/floor flat/.test(await hud()), `HUD ${await hud()}`);
      await page.keyboard.press('KeyG');
      await frames(page, 3);
      assert((await state(page)).floor === 'textured', 'G did not switch the floor back');
    });

    await check('with textures on, a wall region has many distinct colours (flat: one a column)', async () => {
      await reset();
      const textured = await centreColours(page);
      const plain = await flat(page, () => centreColours(page));
      assert(textured >= 4, `textured walls: ${textured.toFixed(1)} colours per column`);
      assert(plain <= 1.5, `flat walls: ${plain.toFixed(1)} colours per column`);
    });

    await check('the FOV slider changes the picture and the shown value', async () => {
      await reset();
      const before = await picture(page);
      const oldShown = await page.$eval('#fov-value', (e) => e.textContent);
      await page.$eval('#fov', (e) => { e.value = '120'; e.dispatchEvent(new Event('input', { bubbles: true })); });
      await frames(page, 3);
      const after = await picture(page);
      const shown = await page.$eval('#fov-value', (e) => e.textContent);
      const s = await state(page);
      assert(s.fov === 120, `fov ${s.fov}, expected 120`);
      assert(shown === '120°' && shown !== oldShown, `#fov-value shows ${JSON.stringify(shown)} (was ${oldShown})`);
      assert(after.hash !== before.hash, 'the picture did not change');
    });

    await check('holding W walks the player forward along the view (+x at angle 0), and letting go stops', async () => {
      await reset('pos=3.5,2.5&angle=0');
      const s0 = await state(page);
      await page.focus('#view');
      await page.keyboard.down('KeyW');
      // (how far a frame walks is raycaster.state/tick's, unit-tested: speed x dt)
      await page.waitForFunction((x) => raycaster.main.debug_state().pos[0] > x + 0.5, { timeout: WAIT_MS }, s0.pos[0]);
      await page.keyboard.up('KeyW');
      await frames(page, 2);
      const s1 = await state(page);
      await frames(page, 5);
      const s2 = await state(page);
      assert(s1.pos[0] > s0.pos[0] + 0.5 && Math.abs(s1.pos[1] - s0.pos[1]) < 1e-9 && s1.angle === s0.angle,
        `expected to move along +x: ${s0.pos} ${s0.angle}° -> ${s1.pos} ${s1.angle}°`);
      assert(s2.pos.join() === s1.pos.join(), `still moving after W was let go: ${s1.pos} -> ${s2.pos}`);
    });

    await check('walls block movement (W held until the player stops against the wall)', async () => {
      await reset('pos=3.5,2.5&angle=0');
      await page.focus('#view');
      await page.keyboard.down('KeyW');
      try {
        // the footprint (radius 0.2) stops at 6.8 before the wall at x = 7
        await page.waitForFunction(() => raycaster.main.debug_state().pos[0] > 6.7, { timeout: WAIT_MS });
        await frames(page, 10); // held on against the wall
      } finally { await page.keyboard.up('KeyW'); }
      await frames(page, 2);
      const s = await state(page);
      const [x, y] = s.pos;
      const h = courtyard.length, w = courtyard[0].length;
      assert(x > 0 && y > 0 && x < w && y < h, `player left the map: ${s.pos}`);
      assert(!inWall(courtyard, s.pos), `player inside a wall cell: ${s.pos}`);
      // the start row "#..@...#..." has a wall at column 7: the footprint (radius 0.2) stops at 6.8
      assert(x <= 6.8 + 1e-9 && x > 6.5, `expected to stop against the wall at x = 7, at ${s.pos}`);
    });

    await check('the ray slider max follows the canvas width', async () => {
      await reset();
      const max = () => page.$eval('#rays', (e) => Number(e.max));
      assert(await max() === 1024, `#rays max ${await max()}, expected 1024`);
      await setViewport(page, { ...VIEWPORT, width: 800 });
      await frames(page, 3);
      const cw = await page.$eval('#view', (c) => c.width);
      assert(cw === 800 - 24, `canvas ${cw} px wide at an 800 px viewport`);
      assert(await max() === cw, `#rays max ${await max()} after resizing to ${cw}`);
      await setViewport(page, VIEWPORT);
      await frames(page, 3);
      assert(await max() === 1024, `#rays max ${await max()} after resizing back`);
    });

    await check('the canvas backing store follows devicePixelRatio', async () => {
      await reset('', { ...VIEWPORT, deviceScaleFactor: 2 });
      await frames(page, 3);
      const size = await page.$eval('#view', (c) => ({ cw: c.clientWidth, w: c.width, h: c.height }));
      assert(size.cw === 1024 && size.w === 2048 && size.h === 1024, `at DPR 2: ${JSON.stringify(size)}`);
      const p = await flat(page, () => picture(page));
      assert(p.wallShare > 0.5, `at DPR 2 only ${(100 * p.wallShare).toFixed(1)}% of the horizon band is wall`);
      await setViewport(page, VIEWPORT);
      await frames(page, 3);
      const back = await page.$eval('#view', (c) => c.width);
      assert(back === 1024, `canvas ${back} px wide back at DPR 1`);
    });

    await check('a bad map file shows file:line:column in #error and keeps the map', async () => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-e2e-'));
      const file = path.join(dir, 'bad-map.txt');
      fs.writeFileSync(file, '#####\n#.@.#\n#..#\n#####\n'); // line 3 is ragged
      try {
        await reset();
        const before = await state(page);
        const input = await page.$('#map-file');
        await input.uploadFile(file);
        await page.waitForFunction(() => !document.getElementById('error').hidden, { timeout: WAIT_MS });
        const text = await page.$eval('#error', (e) => e.textContent);
        assert(/bad-map\.txt:3:5: .*ragged/.test(text), `#error says ${JSON.stringify(text)}`);
        await frames(page, 2);
        const after = await state(page);
        assert(after.map === before.map && after.pos.join() === before.pos.join(),
          `map changed: ${before.map} ${before.pos} -> ${after.map} ${after.pos}`);
        assert((await flat(page, () => picture(page))).wallShare > 0.3, 'the view is no longer drawn');
      } finally { fs.rmSync(dir, { recursive: true, force: true }); }
    });

    await check('selecting a map in #map switches map and clears the error', async () => {
      // a stated error first: a bad fragment part, which keeps its default
      await reset('fov=wide');
      assert((await state(page)).error, 'no error to clear');
      const before = await picture(page);
      await page.select('#map', 'maze');
      await frames(page, 3);
      const s = await state(page);
      assert(s.map === 'maze', `map ${s.map}`);
      assert(s.pos[0] === 1.5 && s.pos[1] === 1.5, `maze start ${s.pos}, expected [1.5, 1.5]`);
      assert(!s.error && await page.$eval('#error', (e) => e.hidden), `error still shown: ${s.error}`);
      assert((await picture(page)).hash !== before.hash, 'the picture did not change');
    });

    await check('512 rays on 1024x512 while turning: every frame casts 512 rays (no second cast with dda) and draws 1024x512 pixels, and the frames go on', async () => {
      await reset('rays=512&method=dda');
      const s = await state(page);
      assert(s.rays === 512, `rays ${s.rays}`);
      const r = await frameRate(page, 30); // turning: every frame differs
      const w = r.after;
      metrics.fps = r.fps;
      console.log(`       ${r.frames} frames in ${r.ms} ms = ${r.fps.toFixed(1)} fps (printed, not asserted); HUD "${r.hud}"`);
      const rays = workOf(w, 'frame-rays'), pixels = workOf(w, 'frame-pixels');
      assert(rays.tasks >= 30 && rays.max === 512 && rays.total === 512 * rays.tasks,
        `rays cast per frame: ${JSON.stringify(rays)} (want 512 in each of 30 frames or more)`);
      assert(pixels.max === 1024 * 512 && pixels.total === 1024 * 512 * pixels.tasks, `pixels drawn per frame: ${JSON.stringify(pixels)}`);
      assert(/([\d.]+) fps\s+([\d.]+) ms/.test(r.hud), `HUD ${JSON.stringify(r.hud)} has no fps / ms`);
    });

    await check('the accuracy meter: DDA reads 0 px, a coarse march does not, the overlay tints its wrong columns', async () => {
      await reset();
      const hudError = async () => {
        // each renewal of the HUD carries the last frame's error (a frame
        // posted to the workers before the change may close the first)
        await hudRenewedTwice(page, (await state(page)).hudWindows);
        const hud = await page.$eval('#hud', (e) => e.textContent);
        const m = /error vs dda ([\d.]+) px ([\d.]+) texels/.exec(hud);
        assert(m, `HUD ${JSON.stringify(hud)} has no error figures`);
        return { hud, px: Number(m[1]), texels: Number(m[2]) };
      };
      // reddish pixels in the view's top row: only the overlay tints the ceiling red
      const redTop = () => page.evaluate(() => {
        const c = document.getElementById('view');
        const d = c.getContext('2d').getImageData(0, 1, c.width, 1).data;
        let n = 0;
        for (let i = 0; i < d.length; i += 4) if (d[i] > 120 && d[i + 1] < 80 && d[i + 2] < 80) n++;
        return n;
      });
      await page.select('#method', 'dda');
      const dda = await hudError();
      assert(dda.px === 0 && dda.texels === 0, `DDA against itself: ${dda.hud}`);
      await page.select('#method', 'march');
      await page.select('#step', '1');
      const march = await hudError();
      assert(/march/.test(march.hud) && /step 1\b/.test(march.hud), `HUD does not name the method: ${march.hud}`);
      assert(march.px > 1, `march step 1 should be off by pixels: ${march.hud}`);
      assert(march.texels > 1 && march.texels > dda.texels,
        `march step 1 should read texels further off than DDA: ${march.hud}`);
      const plain = await redTop();
      await page.click('#overlay');
      await frames(page, 3);
      const tinted = await redTop();
      assert(tinted > plain + 20, `overlay tinted ${tinted} top-row pixels red (without: ${plain})`);
      await page.select('#projection', 'plane');
      await frames(page, 2);
      assert(/plane/.test(await page.$eval('#hud', (e) => e.textContent)), 'HUD does not name the projection');
      const s = await state(page);
      assert(s.method === 'march' && s.projection === 'plane', `state ${JSON.stringify(s)}`);
    });

    const setRange = (id, v) => page.$eval(`#${id}`, (e, v) => {
      e.value = String(v); e.dispatchEvent(new Event('input', { bubbles: true }));
    }, v);

    await check("the seed's keys: I/O widen/narrow the FOV 1° a press, K/L double/halve the rays", async () => {
      await reset('fov=66&rays=256');
      await page.focus('#view');
      const press = async (code, n = 1) => { for (let i = 0; i < n; i++) await page.keyboard.press(code); await frames(page, 2); };
      await press('KeyI');
      let s = await state(page);
      assert(s.fov === 67, `I: fov ${s.fov}, expected 67`);
      await press('KeyO', 3);
      s = await state(page);
      assert(s.fov === 64, `O three times: fov ${s.fov}, expected 64`);
      await press('KeyK');
      s = await state(page);
      assert(s.rays === 512, `K: rays ${s.rays}, expected 512`);
      await press('KeyL', 2);
      s = await state(page);
      assert(s.rays === 128, `L twice: rays ${s.rays}, expected 128`);
      await press('KeyK', 5);
      s = await state(page);
      assert(s.rays === 1024, `K five times: rays ${s.rays}, expected the column count 1024`);
      const help = await page.$eval('.help', (e) => e.textContent);
      assert(/I\/O: wider\/narrower FOV/.test(help) && /K\/L: double\/halve rays/.test(help), `help line ${help}`);
    });

    await check('settings survive a transient resize: 50 px casts 26 rays, widening brings back the count asked', async () => {
      await reset('rays=512');
      await setViewport(page, { ...VIEWPORT, width: 50 });
      await frames(page, 3);
      let s = await state(page);
      const cw = await page.$eval('#view', (c) => c.width);
      // 50 px is narrower than the page, which scrolls: Chromium's headless scrollbars
      // overlay it (50 - 2 x 12 px padding = 26), Firefox's classic one takes its own
      // width from the layout; either way the canvas fills what is left inside the padding
      const inner = await page.evaluate(() => document.documentElement.clientWidth);
      try {
        assert(cw === inner - 24 && (engine === 'firefox' || cw === 26),
               `canvas ${cw} px wide at a 50 px viewport (${inner} px inside the scrollbar)`);
        // (16 rays at least, the slider's minimum, even on Firefox's 14 columns)
        assert(s.rays === Math.max(16, cw) && s.rays_asked === 512, `at 50 px: rays ${s.rays}, asked ${s.rays_asked}`);
      } finally { await setViewport(page, VIEWPORT); }
      await frames(page, 3);
      s = await state(page);
      assert(s.rays === 512, `after widening: rays ${s.rays}, expected 512 again`);
    });

    /** A fresh tab on `u`, its console and page errors collected in `errs`. */
    const openPage = async (u, errs) => {
      const p = bounded(await browser.newPage());
      await p.setViewport(VIEWPORT);
      p.on('console', (m) => { if (m.type() === 'error') errs.push(`console error: ${m.text()}`); });
      p.on('pageerror', (e) => errs.push(`page error: ${e.message}`));
      await p.goto(u, { waitUntil: 'load' });
      await p.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state);
      await frames(p, 5);
      return p;
    };
    const near = (a, b, eps) => Math.abs(a - b) <= eps;

    await check('a new fragment is followed even when the page rewrites its own fragment before the hashchange event', async () => {
      // the page writes its fragment at most every 250 ms from a frame: a
      // frame can run between a navigation to #... and its hashchange event
      // and replace the new fragment with the page's own; simulated here by
      // doing that replaceState at once
      await reset('fov=70');
      const fov = 80;
      await page.evaluate((f) => {
        const own = location.hash;
        location.hash = `map=courtyard&pos=3.5,2.5&angle=10&fov=${f}&scale=100`;
        history.replaceState(null, '', own);
      }, fov);
      await page.waitForFunction((f) => raycaster.main.debug_state().fov === f, { timeout: WAIT_MS }, fov)
        .catch(() => { throw new Error(`the navigation to fov=${fov} was lost`); });
    });

    await check('the URL fragment follows the view, and a reload comes back to it', async () => {
      await reset('pos=3.5,2.5&angle=0');
      await holdKey(page, 'KeyD', 300);
      await holdKey(page, 'KeyW', 300);
      await setRange('fov', 90);
      await page.select('#method', 'march');
      await page.select('#step', '0.1');
      await page.select('#projection', 'plane');
      await setRange('rays', 300);
      await page.click('#overlay');
      const parts = ['map=courtyard', 'fov=90', 'rays=300', 'method=march', 'step=0.1', 'projection=plane', 'overlay=1'];
      // the fragment is written from a frame, at most every 250 ms; the pose
      // settled before these settings changed, so the fragment that has them has it
      await page.waitForFunction((parts) => parts.every((p) => location.hash.includes(p)), { timeout: WAIT_MS }, parts)
        .catch(async () => { throw new Error(`fragment ${await page.evaluate(() => location.hash)} lacks one of ${parts}`); });
      const before = await state(page);
      await page.reload({ waitUntil: 'load' });
      await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state);
      await frames(page, 3);
      const after = await state(page);
      assert(near(after.pos[0], before.pos[0], 1e-4) && near(after.pos[1], before.pos[1], 1e-4) &&
             near(after.angle, before.angle, 0.01), `pose ${after.pos} ${after.angle} after reload, was ${before.pos} ${before.angle}`);
      // the settings (rays_asked: the count cast, `rays`, is at most the
      // canvas's columns, which an auto render scale lowers on a busy machine)
      for (const k of ['fov', 'rays_asked', 'method', 'projection', 'map']) {
        assert(after[k] === before[k], `${k} ${after[k]} after reload, was ${before[k]}`);
      }
      assert(after.render.scaleSetting === before.render.scaleSetting,
        `scale ${after.render.scaleSetting} after reload, was ${before.render.scaleSetting}`);
      assert(await page.$eval('#overlay', (e) => e.checked), 'the overlay switch is off after reload');
      assert(await page.$eval('#error', (e) => e.hidden), 'an error shows after reload');
    });

    await check('a shared link opens its view (in a new tab, and by changing the fragment)', async () => {
      const errs = [];
      const link = '#map=maze&pos=3.5,1.5&angle=30&fov=90&method=march&step=0.1&rays=200';
      const p = await openPage(url + link, errs);
      try {
        const s = await state(p);
        assert(s.map === 'maze' && s.pos[0] === 3.5 && s.pos[1] === 1.5 && s.angle === 30 &&
               s.fov === 90 && s.method === 'march' && s.rays === 200, `state ${JSON.stringify(s)}`);
        assert(await p.$eval('#error', (e) => e.hidden), 'an error shows for a good link');
        assert((await picture(p)).wallShare > 0.3, 'no walls drawn');
        await p.evaluate(() => { location.hash = 'map=courtyard&pos=5.5,3.5&angle=90'; });
        await frames(p, 3);
        const t = await state(p);
        assert(t.map === 'courtyard' && t.pos[0] === 5.5 && t.angle === 90 && t.fov === 66,
               `after changing the fragment: ${JSON.stringify(t)}`);
        assert(errs.length === 0, errs.join('\n'));
      } finally { await p.close(); }
    });

    await check('a bad fragment falls back to defaults with a visible message', async () => {
      const errs = [];
      const p = await openPage(url + '#map=nowhere&fov=wide&pos=0.5,0.5&flavour=2&%E0%A4%A', errs);
      try {
        const s = await state(p);
        assert(s.map === 'courtyard' && s.fov === 66 && s.pos[0] === 3.5 && s.pos[1] === 2.5, `state ${JSON.stringify(s)}`);
        assert(!(await p.$eval('#error', (e) => e.hidden)), 'no message shown');
        const text = await p.$eval('#error', (e) => e.textContent);
        for (const part of ['map=nowhere', 'fov=wide', 'pos=0.5,0.5', '"flavour"']) {
          assert(text.includes(part), `message ${JSON.stringify(text)} does not name ${part}`);
        }
        assert((await picture(p)).wallShare > 0.5, 'the default view is not drawn');
        assert(errs.length === 0, errs.join('\n'));
      } finally { await p.close(); }
    });

    // "once": the page starts once however often init is called. index.html
    // calls it (1 call with cljs.main's build); shadow-cljs's :init-fn calls it
    // before (2 calls); a third call here must start nothing either.
    await check('init runs once: the page starts once (index.html and :init-fn both call it), a further call starts no second loop', async () => {
      const errs = [];
      const own = await openPage(url + '#scale=100', errs);
      try {
      const page = own;
      const s0 = await state(page);
      assert(s0.starts === 1, `the page started ${s0.starts} times on load`);
      assert(s0.inits === 1 || s0.inits === 2, `init called ${s0.inits} times on load (index.html, and :init-fn with shadow-cljs)`);
      await page.evaluate(() => raycaster.main.init());
      const s1 = await state(page);
      assert(s1.inits === s0.inits + 1 && s1.starts === 1, `after one more call: ${s1.inits} calls, ${s1.starts} starts`);
      const a = s1.frames;
      await frames(page, 30);
      const b = (await state(page)).frames;
      assert(b - a < 45, `${b - a} frames drawn in 30 animation frames: a second loop runs`);
      assert(await page.$$eval('#fov', (l) => l.length) === 1, 'controls mounted twice');
      assert(errs.length === 0, errs.join('\n'));
      } finally { await own.close(); }
    });

    await check('mouse: a drag on the view turns by pixels x sensitivity (pointer lock or drag)', async () => {
      await reset();
      await page.$eval('#sensitivity', (e) => { e.value = '0.4'; e.dispatchEvent(new Event('input', { bubbles: true })); });
      await frames(page, 2);
      assert(await page.$eval('#sensitivity-value', (e) => e.textContent) === '0.40°/px', 'sensitivity not shown');
      const box = await page.$eval('#view', (c) => { const r = c.getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; });
      const s0 = await state(page);
      await page.mouse.move(box.x + box.w / 2, box.y + box.h / 2);
      await page.mouse.down();
      await page.mouse.move(box.x + box.w / 2 + 100, box.y + box.h / 2, { steps: 10 });
      await page.mouse.up();
      await frames(page, 3);
      const locked = await page.evaluate(() => document.pointerLockElement === document.getElementById('view'));
      const s1 = await state(page);
      const d = turned(s0.angle, s1.angle);
      console.log(`       pointer lock ${locked ? 'granted' : 'not granted'}; 100 px turned ${d.toFixed(2)}°`);
      assert(Math.abs(d - 40) < 4, `100 px at 0.4°/px turned ${d}° (${s0.angle} -> ${s1.angle})`);
      assert(s1.pos.join() === s0.pos.join(), `the mouse moved the player: ${s0.pos} -> ${s1.pos}`);
      if (locked) {
        // Esc is handled by the browser itself, not by a key event the page or CDP can send;
        // headless Chromium keeps the lock on a synthetic Escape, so release it from script
        await page.evaluate(() => document.exitPointerLock());
        await frames(page, 2);
      }
    });

    await check('mouse: with pointer lock refused, dragging with a held button turns', async () => {
      await reset('sensitivity=0.4');
      // refused for this check only (Firefox's tab refuses it always, above)
      await page.evaluate(() => {
        const proto = HTMLCanvasElement.prototype;
        window.__requestPointerLock = proto.requestPointerLock;
        proto.requestPointerLock = function () {
          return Promise.reject(new DOMException('refused by the test', 'NotSupportedError'));
        };
      });
      try {
      const box = await page.$eval('#view', (c) => { const r = c.getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; });
      const s0 = await state(page);
      // (right of the minimap: a press on the minimap draws walls instead)
      await page.mouse.move(box.x + 600, box.y + 100);
      await page.mouse.down();
      await page.mouse.move(box.x + 550, box.y + 300, { steps: 10 });
      await page.mouse.up();
      await page.mouse.move(box.x + 400, box.y + 100); // no button held: no turn
      await frames(page, 3);
      const d = turned(s0.angle, (await state(page)).angle);
      assert(Math.abs(d + 20) < 1e-6, `-50 px at 0.4°/px turned ${d}°, expected -20°`);
      assert(!(await page.evaluate(() => document.pointerLockElement)), 'pointer lock taken after refusal');
      } finally {
        await page.evaluate(() => { HTMLCanvasElement.prototype.requestPointerLock = window.__requestPointerLock; });
      }
    });

    await check('touch: left half walks along the view, right half turns, both at once; the page does not scroll', async () => {
      const tp = bounded(await browser.newPage());
      tp.on('console', (m) => { if (m.type() === 'error') problems.push(`console error (touch page): ${m.text()}`); });
      tp.on('pageerror', (e) => problems.push(`page error (touch page): ${e.message}`));
      try {
        // a short viewport, so the page is taller than the window and a drag could scroll it
        await tp.setViewport({ width: 1280, height: 420, deviceScaleFactor: 1, hasTouch: true });
        await tp.goto(url, { waitUntil: 'load' });
        await tp.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state);
        await frames(tp, 3);
        const scrollable = await tp.evaluate(() => document.documentElement.scrollHeight - innerHeight);
        assert(scrollable > 100, `the page is only ${scrollable} px taller than the window`);
        const box = await tp.$eval('#view', (c) => { const r = c.getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; });
        const scrolls = [];
        const scrollY = () => tp.evaluate(() => window.scrollY);

        // left half: a stick pushed up (beyond its radius) walks forward at -20°
        await tp.evaluate(() => raycaster.main.set_pose(1.5, 5.5, 340));
        await frames(tp, 2);
        const a = await state(tp);
        // the pose of the first frame past 0.3 map units, recorded in the page
        // (a frame walks at most 0.3: raycaster.state/tick, unit-tested), before a
        // wall could turn the walk into a slide, however slowly the moves arrive
        await tp.evaluate((p) => {
          window.__walked = null;
          const f = () => {
            const q = raycaster.main.debug_state().pos;
            if (Math.hypot(q[0] - p[0], q[1] - p[1]) > 0.3) window.__walked = q; else requestAnimationFrame(f);
          };
          requestAnimationFrame(f);
        }, a.pos);
        const t = await tp.touchscreen.touchStart(box.x + box.w / 4, box.y + 300);
        for (let k = 1; k <= 8; k++) { await t.move(box.x + box.w / 4, box.y + 300 - 15 * k); scrolls.push(await scrollY()); }
        // held until it has walked
        const walked = await (await tp.waitForFunction(() => window.__walked, { timeout: WAIT_MS })).jsonValue();
        scrolls.push(await scrollY());
        await t.end();
        await frames(tp, 2);
        assert(scrolls.every((y) => y === 0), `the page scrolled during the drag: scrollY ${scrolls}`);
        const b = await state(tp);
        const [dx, dy] = [walked[0] - a.pos[0], walked[1] - a.pos[1]];
        const moved = Math.hypot(dx, dy);
        const h = [Math.cos(a.angle * Math.PI / 180), Math.sin(a.angle * Math.PI / 180)];
        assert(moved > 0.3, `the stick moved ${moved.toFixed(3)} map units: ${a.pos} -> ${walked}`);
        assert((dx * h[0] + dy * h[1]) / moved > 0.99, `moved (${dx.toFixed(3)}, ${dy.toFixed(3)}), not along the view ${h}`);
        assert(Math.abs(turned(a.angle, b.angle)) < 1e-9, `the stick turned the view: ${a.angle} -> ${b.angle}`);

        // right half: a horizontal drag of 100 px turns 20° at the default 0.2°/px
        await touchDrag(tp, box.x + (3 * box.w) / 4, box.y + 300, 100, -40);
        const c = await state(tp);
        assert(Math.abs(turned(b.angle, c.angle) - 20) < 1e-6, `a 100 px drag on the right half turned ${turned(b.angle, c.angle)}°`);
        assert(c.pos.join() === b.pos.join(), `turning moved the player: ${b.pos} -> ${c.pos}`);

        // two fingers: one walks, the other turns, at the same time
        await tp.evaluate(() => raycaster.main.set_pose(1.5, 5.5, 0));
        await frames(tp, 2);
        const d0 = await state(tp);
        const walk = await tp.touchscreen.touchStart(box.x + box.w / 4, box.y + 300);
        const turn = await tp.touchscreen.touchStart(box.x + (3 * box.w) / 4, box.y + 300);
        for (let k = 1; k <= 5; k++) {
          await walk.move(box.x + box.w / 4, box.y + 300 - 20 * k);
          await turn.move(box.x + (3 * box.w) / 4 - 10 * k, box.y + 300);
        }
        await tp.waitForFunction((p) => {
          const q = raycaster.main.debug_state().pos;
          return Math.hypot(q[0] - p[0], q[1] - p[1]) > 0.1;
        }, { timeout: WAIT_MS }, d0.pos);
        await walk.end();
        await turn.end();
        await frames(tp, 2);
        const d1 = await state(tp);
        assert(Math.abs(turned(d0.angle, d1.angle) + 10) < 1e-6, `the second finger turned ${turned(d0.angle, d1.angle)}°, expected -10°`);
        assert(Math.hypot(d1.pos[0] - d0.pos[0], d1.pos[1] - d0.pos[1]) > 0.1, `the first finger did not walk: ${d0.pos} -> ${d1.pos}`);
        assert(await scrollY() === 0, 'the page scrolled');

        // the controls below the view still take touches
        await tp.evaluate(() => document.getElementById('fog').scrollIntoView());
        await tp.tap('#fog');
        await frames(tp, 2);
        assert(await tp.$eval('#fog', (e) => !e.checked), 'tapping the Fog checkbox did not change it');
      } finally { await tp.close(); }
    });

    await check('clicking a minimap cell toggles it: mapText and the 3D view change; the player\'s cell stays empty', async () => {
      // scale=100 (reset's): the minimap's box is laid out in backing-store
      // pixels, which an auto scale would change between reading it and the click
      await reset('pos=3.5,2.5&angle=0');
      const s0 = await state(page);
      assert(s0.minimap && s0.minimap.cell > 2, `minimap box ${JSON.stringify(s0.minimap)}`);
      assert(cellChar(s0.mapText, 5, 2) === '.', `cell (5, 2) is ${cellChar(s0.mapText, 5, 2)}`);
      const h0 = await viewHash(page);
      await page.mouse.click(...cellPoint(s0.minimap, 5, 2));
      await frames(page, 3);
      const s1 = await state(page);
      assert(cellChar(s1.mapText, 5, 2) === '#', `after a click cell (5, 2) is ${cellChar(s1.mapText, 5, 2)}`);
      assert(s1.edited, 'the map is not marked edited');
      assert(await viewHash(page) !== h0, 'the 3D view did not change');
      await page.mouse.click(...cellPoint(s1.minimap, 3, 2)); // the player's own cell
      await frames(page, 2);
      assert((await state(page)).mapText === s1.mapText, 'the player\'s cell was walled');
      await page.mouse.click(...cellPoint(s1.minimap, 5, 2));
      await frames(page, 3);
      const s2 = await state(page);
      assert(s2.mapText === s0.mapText, 'a second click did not empty the cell again');
    });

    await check('dragging on the minimap paints; "Download map" saves mapText, which loads back identically; "Reset map" restores', async () => {
      await reset('pos=3.5,2.5&angle=0'); // scale=100: the minimap's box stays put (see the check before)
      const s0 = await state(page);
      const [x0, y0] = cellPoint(s0.minimap, 9, 3);
      const [x1] = cellPoint(s0.minimap, 12, 3);
      await page.select('#edit-tile', '2');
      await page.mouse.move(x0, y0);
      await page.mouse.down();
      await page.mouse.move(x1, y0, { steps: 12 });
      await page.mouse.up();
      await frames(page, 2);
      const s1 = await state(page);
      const row = s1.mapText.split('\n')[3];
      assert(row.slice(9, 13) === '2222', `row 3 after the drag: ${row}`);
      const dir = downloadDir(browser); // where the launcher sends this browser's downloads
      const file = path.join(dir, 'courtyard.txt');
      try {
        await page.click('#download-map');
        const t0 = Date.now();
        while (!fs.existsSync(file) && Date.now() - t0 < WAIT_MS) await sleep(100);
        assert(fs.existsSync(file), `no download in ${dir}: ${fs.readdirSync(dir)}`);
        const text = fs.readFileSync(file, 'utf8');
        assert(text === s1.mapText, `the download differs from mapText:\n${text}\n---\n${s1.mapText}`);
        await page.click('#reset-map');
        await frames(page, 2);
        const s2 = await state(page);
        assert(s2.mapText === s0.mapText && !s2.edited, 'reset did not restore the map');
        const input = await page.$('#map-file');
        await input.uploadFile(file);
        await page.waitForFunction(() => raycaster.main.debug_state().map === 'courtyard.txt', { timeout: WAIT_MS });
        const s3 = await state(page);
        assert(s3.mapText === s1.mapText, 'the downloaded map did not load back identically');
      } finally {
        fs.rmSync(file, { force: true });
        await page.select('#edit-tile', '#'); // the editor's tile is not part of the view
      }
    });

    await check('explain mode (X) turns the minimap into a top-down view and marks the explained column', async () => {
      await reset('pos=3.5,2.5&angle=0');
      await pressKey(page, 'KeyX');
      await frames(page, 3);
      const s = await state(page);
      assert(s.explain.on && s.minimap === null, `explain ${JSON.stringify(s.explain)}, minimap ${JSON.stringify(s.minimap)}`);
      assert(await page.$eval('#explain', (e) => !e.hidden), 'the explain panel is hidden');
      assert(s.topdown && s.topdown.width > 300 && s.topdown.cell >= 14, `top-down box ${JSON.stringify(s.topdown)}`);
      const view = await page.$eval('#view', (c) => c.getBoundingClientRect().toJSON());
      assert(s.topdown.x >= view.right, 'the top-down view is not beside the 3D view');
      assert(s.explain.column === Math.floor(s.rays / 2), `marked column ${s.explain.column} of ${s.rays}`);
      // the mark: bright cyan pixels in the view's top row, around its middle
      const cyan = await page.evaluate(() => {
        const c = document.getElementById('view');
        const d = c.getContext('2d').getImageData(0, 0, c.width, 1).data;
        const xs = [];
        for (let i = 0; i < d.length; i += 4) if (d[i] === 80 && d[i + 1] === 240 && d[i + 2] === 255) xs.push(i / 4);
        return { xs, w: c.width };
      });
      assert(cyan.xs.length === 2 && Math.abs(cyan.xs[0] - cyan.w / 2) < 6, `mark at ${cyan.xs} of ${cyan.w}`);
      const t = await page.evaluate(() => raycaster.main.trace());
      assert(t && t.result.hit && t.result.cell[0] === 7 && t.result.cell[1] === 2, `trace ${JSON.stringify(t && t.result)}`);
    });

    await check('explain mode with faces: the walked rays\' columns are lined, the filled ones banded, the panel says which', async () => {
      await reset('pos=3.5,2.5&angle=20&method=faces');
      await pressKey(page, 'KeyX');
      await frames(page, 3);
      // the HUD's words come a window (500 ms) after the frames: wait for faces' counts
      await page.waitForFunction(() => /faces[\s\S]*walked \d+ filled \d+/.test(document.getElementById('hud').textContent),
        { timeout: WAIT_MS, polling: 100 });
      // the overlay's colours (raycaster.render.overlay/walked-rgb, filled-rgb): columns
      // amber in the middle and bottom rows (a walked ray's line), the top row's amber
      // (lines and tabs) and teal (the band over filled rays)
      const marks = () => page.evaluate(() => {
        const c = document.getElementById('view');
        const g = c.getContext('2d');
        const row = (y) => g.getImageData(0, y, c.width, 1).data;
        const top = row(0), mid = row(Math.floor(c.height / 2)), bottom = row(c.height - 1);
        const is = (d, x, [r, gr, b]) => d[4 * x] === r && d[4 * x + 1] === gr && d[4 * x + 2] === b;
        const amber = [255, 196, 40], teal = [40, 200, 170];
        let lines = 0, band = 0, tabs = 0;
        for (let x = 0; x < c.width; x++) {
          if (is(mid, x, amber) && is(bottom, x, amber)) lines++;
          if (is(top, x, teal)) band++;
          if (is(top, x, amber)) tabs++;
        }
        return { lines, band, tabs, w: c.width, hud: document.getElementById('hud').textContent };
      });
      const m = await marks();
      const hud = /walked (\d+) filled (\d+)/.exec(m.hud);
      assert(hud, `HUD ${m.hud}`);
      const [walked, filled] = [Number(hud[1]), Number(hud[2])];
      // a walked ray's line may lie under the explained ray's outline: at most one fewer
      assert(walked > 0 && filled > walked && m.lines >= walked - 1 && m.lines <= walked,
        `${m.lines} lines for ${walked} walked rays (${JSON.stringify(m)})`);
      assert(m.band > m.tabs && m.band + m.tabs >= m.w - 2, `top row: ${m.band} banded, ${m.tabs} amber of ${m.w}`);
      const text = await page.$eval('#step-text', (e) => e.textContent);
      assert(/^faces (walked|filled) this ray/.test(text), `panel: ${text.slice(0, 120)}`);
      // a method that walks every ray marks nothing of the kind
      await page.select('#method', 'dda');
      await frames(page, 3);
      const d = await marks();
      assert(d.lines === 0 && d.band === 0, `dda: ${JSON.stringify(d)}`);
      assert(!/this ray/.test(await page.$eval('#step-text', (e) => e.textContent)), 'dda: the panel still speaks of faces');
    });

    await check('hovering a 3D column moves the explained ray, a click pins it', async () => {
      await reset('explain=1&pos=3.5,2.5&angle=0');
      const r = await page.$eval('#view', (c) => c.getBoundingClientRect().toJSON());
      // aim at the middle of a column: Firefox rounds a pointer position to whole CSS
      // pixels, Chromium keeps the fraction, and 10 % of the width is a column's edge
      const { rays } = await state(page);
      const at = (f) => r.left + (r.width * (Math.floor(f * rays) + 0.5)) / rays;
      await page.mouse.move(at(0.1), r.top + r.height / 2);
      await frames(page, 3);
      const s1 = await state(page);
      assert(s1.explain.column === Math.floor(0.1 * s1.rays), `hover at 10%: column ${s1.explain.column} of ${s1.rays}`);
      await page.mouse.click(at(0.8), r.top + r.height / 2);
      await page.mouse.move(at(0.3), r.top + r.height / 2);
      await frames(page, 3);
      const s2 = await state(page);
      assert(s2.explain.pinned && s2.explain.column === Math.floor(0.8 * s2.rays), `after a click at 80%: ${JSON.stringify(s2.explain)}`);
      // the pointer leaves the view: the next check's hover starts from nowhere
      await page.mouse.move(0, 0);
    });

    await check('dragging on the top-down view sets the ray\'s origin and direction; the walls tool toggles cells', async () => {
      await reset('explain=1&pos=3.5,2.5&angle=0');
      await page.mouse.move(0, 0);
      const s0 = await state(page);
      const [x0, y0] = cellPoint(s0.topdown, 2, 4);
      await page.mouse.move(x0, y0);
      await page.mouse.down();
      await page.mouse.move(x0, y0 + 3 * s0.topdown.cell, { steps: 6 });
      await page.mouse.up();
      await frames(page, 3);
      const t = await page.evaluate(() => raycaster.main.trace());
      assert(Math.abs(t.origin[0] - 2.5) < 0.05 && Math.abs(t.origin[1] - 4.5) < 0.05, `origin ${t.origin}`);
      assert(Math.abs(t.dir[0]) < 1e-9 && t.dir[1] > 0, `direction ${t.dir}`);
      assert(t.result.cell && t.result.cell[0] === 2 && t.result.cell[1] === 6, `hit ${JSON.stringify(t.result)}`);
      await page.select('#tool', 'walls');
      await page.select('#edit-tile', '#');
      await page.mouse.click(...cellPoint(s0.topdown, 2, 5));
      await frames(page, 3);
      const s1 = await state(page);
      assert(cellChar(s1.mapText, 2, 5) === '#', `cell (2, 5) is ${cellChar(s1.mapText, 2, 5)}`);
      const t1 = await page.evaluate(() => raycaster.main.trace());
      assert(t1.result.cell[0] === 2 && t1.result.cell[1] === 5, `the ray now hits ${t1.result.cell}`);
    });

    await check('next / previous (keys and buttons) change the shown step and its words; trace() returns the steps', async () => {
      await reset('explain=1&method=subcell&pos=1.5,1.5&angle=30');
      await page.mouse.move(0, 0);
      const text = () => page.$eval('#step-text', (e) => e.textContent);
      const s0 = await state(page);
      const t = await page.evaluate(() => raycaster.main.trace());
      assert(s0.explain.count >= 2 && s0.explain.count === t.result.steps && t.steps.length === t.count,
        `count ${s0.explain.count}, trace ${t.count} steps, result ${t.result.steps}, ${t.steps.length} recorded`);
      assert(s0.explain.step === s0.explain.count, `a new ray shows its last step: ${JSON.stringify(s0.explain)}`);
      const last = t.steps[t.steps.length - 1];
      assert(last.newPoint[0] === t.result.point[0] && last.newPoint[1] === t.result.point[1],
        `the last step ends at ${last.newPoint}, the hit is at ${t.result.point}`);
      assert(['parent', 'sub', 'side', 'rayAngle', 'diagonalAngle', 'scale', 'newPoint'].every((k) => k in t.steps[0]),
        `step fields: ${Object.keys(t.steps[0])}`);
      const w0 = await text();
      await pressKey(page, 'Comma');
      const s1 = await state(page);
      const w1 = await text();
      assert(s1.explain.step === s0.explain.step - 1, `after ',' step ${s1.explain.step}`);
      assert(w1 !== w0 && w1.includes(`subcell: step ${s1.explain.step} of ${s1.explain.count}`), `step text:\n${w1}`);
      assert(/parent cell/.test(w1) && /diagonal angle/.test(w1) && /side chosen/.test(w1) && /new point/.test(w1),
        `the step's words:\n${w1}`);
      await page.click('#step-first');
      await frames(page, 2);
      assert((await state(page)).explain.step === 1, 'first');
      await page.click('#step-next');
      await frames(page, 2);
      assert((await state(page)).explain.step === 2, 'next');
      await page.click('#step-prev');
      await frames(page, 2);
      assert((await state(page)).explain.step === 1, 'prev');
      await pressKey(page, 'Period');
      assert((await state(page)).explain.step === 2, "'.'");
      await pressKey(page, 'End');
      assert((await state(page)).explain.step === s0.explain.count, 'End');
    });

    await check('"show a failing ray" for subcell lands on a stability-family ray whose exact hit differs, at the step where the walks part', async () => {
      await reset('explain=1&method=subcell');
      await page.click('#failing-ray');
      await page.waitForFunction(() => /^Failing ray/.test(document.getElementById('step-text').textContent), { timeout: WAIT_MS });
      await frames(page, 3);
      const s = await state(page);
      const t = await page.evaluate(() => raycaster.main.trace());
      const differs = t.result.hit !== t.exact.hit || String(t.result.cell) !== String(t.exact.cell);
      assert(differs, `the walk hits ${JSON.stringify(t.result)}, the exact ray ${JSON.stringify(t.exact)}`);
      assert(t.parting !== null && s.explain.step === Math.min(t.parting, t.count) && s.explain.count === t.count,
        `shown step ${s.explain.step} of ${s.explain.count}, parting at ${t.parting}`);
      assert(/ #\d+$/.test(s.map), `map ${s.map}`);
      const note = (await page.$eval('#step-text', (e) => e.textContent)).split('\n')[0];
      // the families and counts are those of docs/stability.md (npm run stability)
      const doc = fs.readFileSync(path.join(root, 'docs', 'stability.md'), 'utf8');
      const expected = [];
      for (const m of doc.matchAll(/^\| ([\w-]+) \| subcell \| \d+ \| \d+ \| (\d+) \| (\d+) \|/gm)) {
        const n = Number(m[2]) + Number(m[3]);
        if (n) expected.push(`${m[1]} ${n}`);
      }
      const total = expected.reduce((a, x) => a + Number(x.split(' ')[1]), 0);
      assert(expected.length && note.includes(`of ${total} for subcell`) && note.includes(`(${expected.join(', ')})`),
        `note "${note}", docs/stability.md says ${expected.join(', ')}`);
      await page.click('#failing-ray');
      await frames(page, 3);
      const s2 = await state(page);
      assert(s2.map !== s.map || (await page.$eval('#step-text', (e) => e.textContent)).startsWith('Failing ray 2 of'),
        'a second press goes to the next failing ray');
    });

    await check('the explain mode\'s frame: one view cast, one walk of the explained ray when it changes (none while still), one top-down picture', async () => {
      await reset('explain=1&pos=3.5,2.5&angle=0&rays=512&method=dda');
      await page.mouse.move(0, 0);
      await frames(page, 3);
      // still: the explained walk is kept, not walked again
      await page.evaluate(() => raycaster.main.reset_work());
      await frames(page, 10);
      const still = await state(page);
      const td = still.topdown;
      const walks = workOf(still, 'explain-steps');
      assert(walks.tasks === 0, `${walks.tasks} walks of the explained ray in 10 still frames`);
      // still: nothing changed, so nothing is cast or drawn again (the picture stays)
      const stillRays = workOf(still, 'frame-rays'), stillTop = workOf(still, 'topdown-pixels');
      assert(stillRays.tasks === 0 && stillTop.tasks === 0,
        `10 still frames cast ${stillRays.tasks} times and drew ${stillTop.tasks} top-down pictures (want none)`);
      // turning: the explained ray changes every frame
      const r = await frameRate(page, 20);
      console.log(`       explain mode: ${r.frames} frames in ${r.ms} ms = ${r.fps.toFixed(1)} fps (printed, not asserted); HUD "${r.hud}"`);
      metrics.explainFps = r.fps;
      const rays = workOf(r.after, 'frame-rays'), steps = workOf(r.after, 'explain-steps'), top = workOf(r.after, 'topdown-pixels');
      assert(rays.tasks >= 20 && rays.max === 512, `rays cast per frame: ${JSON.stringify(rays)} (want 512, dda casts once)`);
      assert(steps.tasks >= 1 && steps.tasks <= rays.tasks,
        `${steps.tasks} walks of the explained ray in ${rays.tasks} frames (want one a frame at most)`);
      // a dda walk crosses at most the map's width plus its height in cells
      const bound = courtyard.length + courtyard[0].length;
      assert(steps.max <= bound, `the explained walk took ${steps.max} steps (the map allows ${bound})`);
      const [tw, th] = await page.$eval('#topdown', (c) => [c.width, c.height]);
      assert(top.tasks === rays.tasks && top.max === tw * th, `top-down pictures: ${JSON.stringify(top)} for ${rays.tasks} frames of ${tw}x${th}`);
      assert(td && td.width > 0, `top-down box ${JSON.stringify(td)}`);
      await pressKey(page, 'KeyX');
      const s = await state(page);
      assert(!s.explain.on && s.minimap, 'X did not leave the explain mode');
    });

    await productChecks({ browser, url, check, frames, state, sleep, assert, log, workOf });
    await hostileLinkChecks({ browser, url, check, frames, state, assert, log });
    await settingsChecks({ browser, url, check, assert });
    await thingsChecks({ browser, url, check, frames, state, assert });
    await worldChecks({ browser, url, check, frames, state, assert });

    await check('the server (npm start) answers hostile requests with a 4xx and goes on serving', async () => {
      const p = await hostileProblems(server.address().port);
      assert(p.length === 0, p.join('\n'));
    });

    // ---- drawing workers and the render scale (raycaster.parallel, raycaster.scale)

    /** Sets the page's view by its fragment and waits until `threads` threads drew
     *  two frames of it. */
    const showWith = async (p, fragment, threads) => {
      await p.evaluate((f) => { location.hash = f; }, fragment);
      await p.waitForFunction((t) => raycaster.main.debug_state().render.threads === t, { timeout: WAIT_MS }, threads);
      await frames(p, 3);
    };

    await check('workers: the picture equals the single-threaded one pixel for pixel (projections, textures, fog, floor, overlay; 1001 px wide)', async () => {
      await reset('', { ...VIEWPORT, width: 1025 });
      const base = 'map=courtyard&pos=3.5,2.5&angle=17&fov=75&rays=333&scale=100';
      const cases = [];
      for (const projection of ['fan', 'plane', 'fisheye']) {
        for (const [textures, floor, fog] of [[1, 'textured', 1], [1, 'textured', 0], [0, 'flat', 1], [0, 'textured', 0], [1, 'flat', 0]]) {
          cases.push(`projection=${projection}&textures=${textures}&floor=${floor}&fog=${fog}`);
        }
      }
      cases.push('projection=plane&method=march&step=0.25&overlay=1');
      // Firefox compares a stated subset (the first case at 2, 3 and 4
      // threads, a flat fisheye, the overlay): which strip draws which
      // column is the same code in both engines, and the whole list twice
      // would take npm test past its time budget
      if (engine === 'firefox') cases.splice(1, cases.length - 2, 'projection=fisheye&textures=0&floor=flat&fog=1');
      // every case drawn alone first, then every case with workers: the pool
      // starts once per thread count, not twice per case
      const drawn = async (fragment, threads) => {
        // the count of frames put once the page has taken the new fragment
        // (this listener runs after the page's own); two more puts and one of
        // them was cast after it (a frame in flight at the change is put first)
        const f0 = await page.evaluate((f) => new Promise((resolve) => {
          if (location.hash === `#${f}`) { resolve(raycaster.main.debug_state().frames); return; }
          addEventListener('hashchange', () => resolve(raycaster.main.debug_state().frames), { once: true });
          location.hash = f;
        }), fragment);
        await page.waitForFunction((t, n) => {
          const s = raycaster.main.debug_state();
          return s.render.threads === t && s.frames >= n;
        }, { timeout: WAIT_MS }, threads, f0 + 2);
      };
      const runs = [...cases.map((c) => [c, 3]), [cases[0], 2], [cases[0], 4]];
      for (const c of cases) {
        await drawn(`${base}&${c}&threads=1`, 1);
        const size = await page.evaluate((c) => {
          const v = document.getElementById('view');
          (window.__single = window.__single || {})[c] = v.getContext('2d').getImageData(0, 0, v.width, v.height).data;
          return [v.width, v.height];
        }, c);
        assert(size[0] === 1001, `canvas ${size}, expected 1001 px wide`);
      }
      let compared = 0;
      for (const [c, threads] of runs) {
        await drawn(`${base}&${c}&threads=${threads}`, threads);
        const diff = await page.evaluate((c) => {
          const v = document.getElementById('view');
          const d = v.getContext('2d').getImageData(0, 0, v.width, v.height).data;
          const a = window.__single[c];
          if (a.length !== d.length) return `size ${a.length / 4} vs ${d.length / 4} pixels`;
          for (let i = 0; i < d.length; i++) {
            if (a[i] !== d[i]) {
              const px = i >> 2;
              return `first different pixel (${px % v.width}, ${Math.floor(px / v.width)}): ` +
                `${Array.from(a.slice(px * 4, px * 4 + 4))} alone, ${Array.from(d.slice(px * 4, px * 4 + 4))} with workers`;
            }
          }
          return null;
        }, c);
        assert(diff === null, `${c}, ${threads} threads: ${diff}`);
        compared++;
      }
      await page.evaluate(() => { delete window.__single; });
      console.log(`       ${compared} pictures compared, each ${1001} px wide`);
    }, 300000);

    await check('workers: the HUD says the threads and the scale; #threads=1 draws alone, #scale=50 halves the backing store', async () => {
      const errs = [];
      const p = await openPage(url + '#threads=1&scale=100', errs);
      try {
        await frames(p, 3);
        let s = await state(p);
        assert(s.render.threads === 1 && s.render.canvas[0] === 1024, `render ${JSON.stringify(s.render)}`);
        // the HUD's statistics are renewed every 500 ms of frame time (raycaster.hud): wait for
        // the first window rather than read it a few frames after the load
        await p.waitForFunction(() => /scale 100%\s+1 thread$/m.test(document.getElementById('hud').textContent.split('\n')[0]),
          { timeout: WAIT_MS, polling: 50 }).catch(() => {});
        assert(/scale 100%\s+1 thread$/m.test(await p.$eval('#hud', (e) => e.textContent.split('\n')[0])),
          `HUD ${await p.$eval('#hud', (e) => e.textContent)}`);
        assert((await flat(p, () => picture(p))).wallShare > 0.5, 'threads=1: no walls drawn');
        await showWith(p, 'threads=2&scale=50', 2);
        s = await state(p);
        const size = await p.$eval('#view', (c) => ({ cw: c.clientWidth, ch: c.clientHeight, w: c.width, h: c.height }));
        assert(size.cw === 1024 && size.w === 512 && size.h === 256, `scale=50: ${JSON.stringify(size)}`);
        // the HUD's statistics are renewed twice a second
        await p.waitForFunction(() => /scale 50%\s+2 threads/.test(document.getElementById('hud').textContent),
          { timeout: WAIT_MS }).catch(() => {});
        const hud = await p.$eval('#hud', (e) => e.textContent);
        assert(/scale 50%\s+2 threads/.test(hud), `HUD ${hud}`);
        assert((await flat(p, () => picture(p))).wallShare > 0.5, 'scale=50 with workers: no walls drawn');
        assert(errs.length === 0, errs.join('\n'));
      } finally { await p.close(); }
    });

    await check('workers: without Worker, or with a worker that fails, the page draws alone, says 1 thread, logs no error', async () => {
      const scripts = {
        'no Worker': null,
        'a worker script that throws': 'throw new Error("worker test: broken on purpose");',
        'a worker that fails a frame': 'postMessage({ready: true}); onmessage = (e) => postMessage({id: e.data.id, error: "broken on purpose"});',
      };
      for (const [label, body] of Object.entries(scripts)) {
        const errs = [];
        const t0 = Date.now();
        const p = bounded(await browser.newPage());
        try {
          await p.setViewport(VIEWPORT);
          p.on('console', (m) => { if (m.type() === 'error') errs.push(`console error: ${m.text()}`); });
          p.on('pageerror', (e) => errs.push(`page error: ${e.message}`));
          // the page's workers run `body` instead of js/worker.js
          await p.evaluateOnNewDocument((body) => {
            if (body === null) { delete window.Worker; return; }
            const W = window.Worker;
            window.Worker = class extends W {
              constructor(u, o) { super(URL.createObjectURL(new Blob([body], { type: 'text/javascript' })), o); }
            };
          }, body);
          await p.goto(url + '#threads=2&scale=100', { waitUntil: 'load' });
          await p.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state);
          // until the page draws alone and its HUD says so (the HUD is renewed
          // every 500 ms): a pool that broke, or none
          await p.waitForFunction((none) => {
            const r = raycaster.main.debug_state().render;
            const hud = document.getElementById('hud').textContent.split('\n')[0];
            return r.threads === 1 && (none || r.broken) && /1 thread$/m.test(hud);
          }, { timeout: WAIT_MS, polling: 100 }, body === null).catch(() => {});
          const s = await state(p);
          assert(s.render.threads === 1, `${label}: ${JSON.stringify(s.render)}`);
          assert(body === null || s.render.broken, `${label}: the pool is not marked broken: ${JSON.stringify(s.render)}`);
          const hud = await p.$eval('#hud', (e) => e.textContent);
          assert(/1 thread$/m.test(hud.split('\n')[0]), `${label}: HUD ${hud}`);
          const f0 = s.frames;
          await frames(p, 5);
          assert((await state(p)).frames >= f0 + 5, `${label}: the page stopped drawing`);
          assert((await flat(p, () => picture(p))).wallShare > 0.5, `${label}: no walls drawn`);
          assert(errs.length === 0, `${label}: ${errs.join('\n')}`);
          console.log(`       ${label}: ${Date.now() - t0} ms (printed, not asserted)`);
        } finally { await p.close(); }
      }
    });

    await check('the auto scale: frames over their budget lower the backing store, the HUD says auto', async () => {
      const errs = [];
      // a 4x device pixel ratio from the start (4096x2048 at 100 %) and a
      // budget of 1 µs (raycaster.main/set_scale_budget): every frame is over
      // it on any machine, so the controller acts whatever this one's speed
      const p = bounded(await browser.newPage());
      try {
        p.on('console', (m) => { if (m.type() === 'error') errs.push(`console error: ${m.text()}`); });
        p.on('pageerror', (e) => errs.push(`page error: ${e.message}`));
        await p.setViewport({ ...VIEWPORT, deviceScaleFactor: 4 });
        await p.goto(url + '#scale=auto&threads=1', { waitUntil: 'load' });
        await p.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state);
        await p.evaluate(() => raycaster.main.set_scale_budget(0.001));
        // turning: a still view is not redrawn, so it has no frame over any budget
        await p.focus('#view');
        await p.keyboard.down('KeyD');
        await p.waitForFunction(() => raycaster.main.debug_state().render.scale < 100, { timeout: WAIT_MS });
        await p.keyboard.up('KeyD');
        // one evaluate: no frame in between may resize the canvas
        const [scale, size] = await p.evaluate(() => {
          const c = document.getElementById('view');
          return [raycaster.main.debug_state().render.scale,
                  { cw: c.clientWidth, w: c.width, dpr: window.devicePixelRatio }];
        });
        assert(size.dpr === 4 && size.w < 4096 && size.w === Math.round(4 * 1024 * scale / 100),
          `scale ${scale}: ${JSON.stringify(size)}`);
        await p.waitForFunction(() => /scale \d+% auto/.test(document.getElementById('hud').textContent), { timeout: WAIT_MS }).catch(() => {});
        const hud = await p.$eval('#hud', (e) => e.textContent);
        assert(/scale \d+% auto/.test(hud), `HUD ${hud}`);
        assert(errs.length === 0, errs.join('\n'));
      } finally { await p.close(); }
    });

  } finally {
    // whatever ran (E2E_ONLY included): no console or page errors in the session
    if (problems.length) {
      results.push({ name: 'no console errors or page errors during the session', ok: false });
      log(`  FAIL no console errors or page errors during the session\n       ${problems.join('\n       ')}`);
    }
    await browser.close().catch(() => {});
    server.close();
  }
  return { ran: results.length, failed: results.filter((r) => !r.ok).length, metrics };
}

/** Runs every engine's checks in E2E_SHARDS shards (one per four cores
 *  unless set), each
 *  shard a browser of its own running every shards-th check of the list,
 *  all side by side unless E2E_SERIAL is set (the checks assert no
 *  durations and each sets up the page it needs, so a shared machine and
 *  the split change nothing but the time). A shard's lines are printed
 *  together once it is done; then one E2E line per engine. */
async function main() {
  for (const f of ['index.html', 'js/main.js']) {
    if (!fs.existsSync(path.join(PAGE_DIR, f))) throw new Error(`no ${f} in ${PAGE_DIR} (E2E_PAGE_DIR): build the page first`);
  }
  // one shard per four cores: the two engines' page checks alone keep two
  // cores busy (measured here: 1.9 of 2 cores; two shards each took longer)
  const shards = Math.max(1, Math.floor(Number(process.env.E2E_SHARDS || os.cpus().length / 4)) || 1);
  const one = async (engine, shard) => {
    const lines = [];
    const t0 = Date.now();
    let r;
    try { r = await runEngine(engine, (l) => lines.push(l), { shard, shards }); } catch (e) {
      lines.push(`e2e (${engine}): ${e && e.stack || e}`);
      r = { ran: 0, failed: 1, metrics: {} };
    }
    lines.splice(1, 0, `  (${engine}${shards > 1 ? `, shard ${shard + 1} of ${shards}` : ''}: ${((Date.now() - t0) / 1000).toFixed(1)} s)`);
    console.log(lines.join('\n'));
    return { engine, ...r };
  };
  const runs = engines().flatMap((e) => Array.from({ length: shards }, (_, k) => [e, k]));
  const done = [];
  if (process.env.E2E_SERIAL) { for (const [e, k] of runs) done.push(await one(e, k)); }
  else done.push(...(await Promise.all(runs.map(([e, k]) => one(e, k)))));
  let failedAll = 0;
  for (const engine of engines()) {
    const mine = done.filter((r) => r.engine === engine);
    const ran = mine.reduce((a, r) => a + r.ran, 0);
    const failed = mine.reduce((a, r) => a + r.failed, 0);
    const m = Object.assign({}, ...mine.map((r) => r.metrics));
    failedAll += failed;
    const printed = (key, v) => (typeof v === 'number' && Number.isFinite(v) ? ` ${key}=${v.toFixed(1)}` : '');
    console.log(`E2E engine=${engine} ran=${ran} passed=${ran - failed} failed=${failed}` +
                printed('fps', m.fps) + printed('explain_fps', m.explainFps));
  }
  return failedAll === 0 ? 0 : 1;
}

main().then((code) => { process.exitCode = code; }, (e) => {
  console.error(`e2e: ${e && e.stack || e}`);
  console.log('E2E ran=0 passed=0 failed=1');
  process.exitCode = 1;
});
