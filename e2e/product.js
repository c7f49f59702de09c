// The page as a product, run by e2e/page.test.js on its browser and
// server: layout at phone, landscape, laptop and wide sizes (normal and
// explain mode), keys after a control was used, links that restore the
// view (an uploaded and edited map, a failing ray, a map too big for a
// link), bounded messages, the minimap on a map that scrolls, big maps
// whose work is cut into tasks. Each check opens its own tab.
'use strict';
const { openTab, waitState, bounded, WAIT_MS } = require('./tabs');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { watchGaps, markGap, stopGaps, gapText, randomMapFile } = require('./gaps');

/** The sizes the layout is checked at (CSS pixels). */
const SIZES = [
  { name: 'phone', width: 390, height: 844, deviceScaleFactor: 3, isMobile: true, hasTouch: true },
  { name: 'landscape phone', width: 844, height: 390, deviceScaleFactor: 3, isMobile: true, hasTouch: true },
  { name: 'small phone', width: 320, height: 568, deviceScaleFactor: 2, isMobile: true, hasTouch: true },
  { name: 'laptop', width: 1280, height: 800, deviceScaleFactor: 1 },
  { name: 'wide', width: 1920, height: 1080, deviceScaleFactor: 1 },
];

/** Boxes (viewport CSS pixels) of the page's parts and the sizes that matter. */
const boxes = (page) => page.evaluate(() => {
  const box = (sel) => {
    const e = document.querySelector(sel);
    if (!e || e.hidden || !e.getClientRects().length) return null;
    const r = e.getBoundingClientRect();
    return { x: r.left, y: r.top, w: r.width, h: r.height };
  };
  const s = raycaster.main.debug_state();
  const m = s.minimap;
  return {
    innerWidth, innerHeight, scrollWidth: document.documentElement.scrollWidth,
    view: box('#view'), hud: box('#hud'), topdown: box('#topdown'), steps: box('#explain-controls'),
    stepText: box('#step-text'), method: box('#method'), explainButton: box('#explain-mode'),
    error: box('#error'), minimap: m && { x: m.x, y: m.y, w: m.width, h: m.height },
  };
});

const inside = (a, b, slack = 0.5) => a && b && a.x >= b.x - slack && a.y >= b.y - slack &&
  a.x + a.w <= b.x + b.w + slack && a.y + a.h <= b.y + b.h + slack;
const disjoint = (a, b) => a.x + a.w <= b.x || b.x + b.w <= a.x || a.y + a.h <= b.y || b.y + b.h <= a.y;
const fmt = (b) => (b ? `${b.x.toFixed(0)},${b.y.toFixed(0)} ${b.w.toFixed(0)}x${b.h.toFixed(0)}` : 'none');

/** A temporary map file `name` with `text`; returns its path. */
function mapFile(name, text) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-product-'));
  const file = path.join(dir, name);
  fs.writeFileSync(file, text);
  return file;
}

async function productChecks({ browser, url, check, frames, state, sleep, assert, log, workOf }) {
  const console = { log };
  const open = (viewport, fragment = '') => openTab(browser, url, viewport, fragment);

  // --- layout -----------------------------------------------------------------
  // one tab a size: the normal view, then the explain mode (X), as a visitor
  // turns it on
  for (const size of SIZES) {
    await check(`layout at ${size.width}x${size.height} (${size.name}), normal and explain mode: ` +
                'no sideways scroll, the view fits the screen, the HUD inside it and off the minimap', async () => {
      const page = await open(size, '');
      try {
        for (const explain of [false, true]) {
          const mode = explain ? 'explain mode' : 'normal';
          if (explain) {
            await page.focus('#view');
            await page.keyboard.press('KeyX');
            await waitState(page, () => raycaster.main.debug_state().explain.on);
          }
          await frames(page, 3);
          // the HUD's figures are first shown after 500 ms of frames
          await waitState(page, () => raycaster.main.debug_state().hudWindows > 0);
          const b = await boxes(page);
          const where = `${mode}: ` + JSON.stringify(Object.fromEntries(Object.entries(b).map(([k, v]) => [k, typeof v === 'object' ? fmt(v) : v])));
          assert(b.scrollWidth <= b.innerWidth, `${mode}: the page scrolls sideways: scrollWidth ${b.scrollWidth} > ${b.innerWidth}; ${where}`);
          assert(b.view && b.view.h <= b.innerHeight, `${mode}: the view is ${b.view && b.view.h} px tall in a ${b.innerHeight} px screen`);
          assert(b.view.x >= 0 && b.view.x + b.view.w <= b.innerWidth + 0.5, `the view is off the screen: ${where}`);
          assert(inside(b.hud, b.view), `${mode}: the HUD ${fmt(b.hud)} is not inside the view ${fmt(b.view)}`);
          if (!explain) {
            assert(b.minimap && inside(b.minimap, b.view), `the minimap ${fmt(b.minimap)} is not inside the view`);
            assert(disjoint(b.hud, b.minimap), `the HUD ${fmt(b.hud)} covers the minimap ${fmt(b.minimap)}`);
          } else {
            assert(b.topdown && b.topdown.w >= 200, `the top-down view is ${fmt(b.topdown)}`);
            for (const k of ['topdown', 'steps', 'stepText']) {
              assert(b[k].x >= 0 && b[k].x + b[k].w <= b.innerWidth + 0.5, `${k} ${fmt(b[k])} is off the screen sideways`);
            }
            if (size.width >= 1000) {
              // a desktop: the 3D view, the top-down view, the steps and their words at once,
              // and the main controls one scroll away at most
              for (const k of ['view', 'topdown', 'steps', 'stepText']) {
                assert(b[k].y >= 0 && b[k].y + b[k].h <= b.innerHeight + 0.5, `${k} ${fmt(b[k])} is not inside the screen; ${where}`);
              }
              assert(b.method.y + b.method.h <= 2 * b.innerHeight, `the Method control is at y=${b.method.y}`);
              assert(b.explainButton.y + b.explainButton.h <= 2 * b.innerHeight, `the Explain button is at y=${b.explainButton.y}`);
            }
          }
        }
      } finally { await page.close(); }
    });
  }

  // --- touch ------------------------------------------------------------------
  await check('phone: a touch on the minimap walks (it draws walls only in the Edit walls mode)', async () => {
    // scale=100: the auto render scale would resize the canvas (and the minimap's
    // cells with it) between reading the layout and tapping it
    const page = await open(SIZES[0], 'map=maze&pos=1.5,1.5&angle=0&scale=100');
    try {
      const s0 = await state(page);
      const m = s0.minimap;
      const x = m.x + m.width / 2, y = m.y + m.height / 2;
      // drag up by at most 60 px (full walking speed), staying on the screen: WebDriver BiDi
      // (Firefox) refuses a move outside the viewport
      const dy = Math.min(60, y - 1);
      const t = await page.touchscreen.touchStart(x, y);
      for (let k = 1; k <= 8; k++) await t.move(x, y - (dy * k) / 8);
      // held until it walks (how far a frame walks is raycaster.state/tick's, unit-tested)
      await waitState(page, (p) => {
        const q = raycaster.main.debug_state().pos;
        return Math.hypot(q[0] - p[0], q[1] - p[1]) > 0.1;
      }, s0.pos);
      await t.end();
      await frames(page, 2);
      const s1 = await state(page);
      assert(!s1.edited && s1.mapText === s0.mapText, 'the touch edited the map');
      assert(Math.hypot(s1.pos[0] - s0.pos[0], s1.pos[1] - s0.pos[1]) > 0.05, `the touch did not walk: ${s0.pos} -> ${s1.pos}`);
      await page.tap('#edit-walls');
      await frames(page, 2); // the controls show the state at the next frame (raycaster.ui/sync!)
      assert(await page.$eval('#edit-walls', (e) => e.getAttribute('aria-pressed')) === 'true', 'Edit walls is not pressed');
      const s2 = await state(page);
      const box = s2.minimap;
      // a cell two to the right of the player's
      const cx = Math.floor(s2.pos[0]) + 2, cy = Math.floor(s2.pos[1]);
      await page.touchscreen.tap(box.x + (cx + 0.5) * box.cell - box.scrollX, box.y + (cy + 0.5) * box.cell - box.scrollY);
      await frames(page, 2);
      const s3 = await state(page);
      assert(s3.edited && s3.mapText !== s2.mapText, 'a touch in the Edit walls mode did not edit');
      // the mode zooms the minimap: cells a finger can hit, around the player
      assert(box.cell >= 28 && box.cell >= s0.minimap.cell, `Edit walls cells are ${box.cell} CSS px (want >= 28)`);
      const px = box.x + s2.pos[0] * box.cell - box.scrollX, py = box.y + s2.pos[1] * box.cell - box.scrollY;
      assert(px > box.x && px < box.x + box.width && py > box.y && py < box.y + box.height,
             `the player (${px}, ${py}) is outside the zoomed minimap ${JSON.stringify(box)}`);
      // exactly the tapped cell changed
      const rows2 = s2.mapText.split('\n'), rows3 = s3.mapText.split('\n');
      const changed = [];
      rows2.forEach((r, y) => { for (let x = 0; x < r.length; x++) if (r[x] !== rows3[y][x]) changed.push([x, y]); });
      assert(changed.length === 1 && changed[0][0] === cx && changed[0][1] === cy,
             `the tap at cell ${cx},${cy} changed ${JSON.stringify(changed)}`);
    } finally { await page.close(); }
  });

  // --- keys -------------------------------------------------------------------
  await check('keys after a control: ArrowRight turns (FOV stays), T toggles textures, X opens the explain mode; ' +
              'after the FOV slider, the method dropdown and an upload; Tab keeps a control\'s keys, Esc gives them back', async () => {
    const page = await open({ width: 1280, height: 800 }, 'map=maze&pos=1.5,1.5&angle=0');
    const file = mapFile('keys.txt', '########\n#@.....#\n#......#\n########\n');
    try {
      const turnTest = async (what) => {
        const a = await state(page);
        await page.keyboard.down('ArrowRight');
        await waitState(page, (a0) => raycaster.main.debug_state().angle !== a0, a.angle).catch(() => {});
        await page.keyboard.up('ArrowRight');
        await frames(page, 2);
        const b = await state(page);
        assert(b.angle !== a.angle, `${what}: ArrowRight did not turn`);
        assert(b.fov === a.fov, `${what}: ArrowRight moved the FOV ${a.fov} -> ${b.fov}`);
        assert(b.method === a.method && b.map === a.map, `${what}: ArrowRight changed a control: ${a.method}/${a.map} -> ${b.method}/${b.map}`);
        await page.keyboard.press('KeyT');
        await frames(page, 2);
        assert((await state(page)).textures === !b.textures, `${what}: T did not toggle textures`);
        await page.keyboard.press('KeyX');
        await frames(page, 2);
        assert((await state(page)).explain.on, `${what}: X did not open the explain mode`);
        await page.keyboard.press('KeyX');
        await frames(page, 2);
        assert(!(await state(page)).explain.on, `${what}: X did not close the explain mode`);
      };
      await page.click('#fov');
      await frames(page, 2);
      await turnTest('after a click on the FOV slider');
      // a dropdown chosen with the pointer: its popup is the browser's (and
      // takes the keys while open); once a choice closes it the focus stays
      // on the dropdown, focused by a pointer: that is the state tested here
      await page.evaluate(() => {
        const e = document.getElementById('method');
        e.dispatchEvent(new PointerEvent('pointerdown', { bubbles: true, pointerType: 'mouse' }));
        e.focus();
      });
      await page.select('#method', 'march');
      await frames(page, 2);
      assert(await page.evaluate(() => document.activeElement.id) === 'method', 'the dropdown lost the focus');
      await turnTest('after the method dropdown');
      const [chooser] = await Promise.all([page.waitForFileChooser(), page.click('#map-file')]);
      await chooser.accept([file]);
      await waitState(page, () => raycaster.main.debug_state().map === 'keys.txt');
      await turnTest('after an upload');
      // a control reached with the keyboard keeps its keys
      await page.focus('#view');
      await page.keyboard.press('Tab');
      await page.evaluate(() => document.getElementById('fov').focus());
      const a = await state(page);
      await page.keyboard.press('ArrowRight');
      await frames(page, 2);
      const b = await state(page);
      assert(b.fov === a.fov + 1 && b.angle === a.angle, `a Tab-focused slider: FOV ${a.fov} -> ${b.fov}, angle ${a.angle} -> ${b.angle}`);
      await page.keyboard.press('Escape');
      await frames(page, 1);
      assert(await page.evaluate(() => document.activeElement.id) === 'view', 'Esc did not give the keys back to the view');
      await turnTest('after Esc');
    } finally { await page.close(); fs.rmSync(path.dirname(file), { recursive: true, force: true }); }
  });

  // --- fullscreen ----------------------------------------------------------------
  await check('F puts the view full screen (HUD inside, device pixels kept at scale=100); F leaves', async () => {
    // scale=100: the auto render scale (raycaster.scale) may draw fewer pixels than the device has
    const page = await open({ width: 1280, height: 800 }, 'scale=100');
    try {
      await page.focus('#view');
      await page.keyboard.press('KeyF');
      await waitState(page, () => document.fullscreenElement === document.querySelector('.stage'));
      await frames(page, 3);
      const b = await boxes(page);
      const c = await page.$eval('#view', (e) => ({ w: e.width, cw: e.clientWidth, dpr: devicePixelRatio }));
      assert(Math.abs(b.view.w - b.innerWidth) <= 1 && Math.abs(b.view.h - b.innerHeight) <= 1, `the view is ${fmt(b.view)} in ${b.innerWidth}x${b.innerHeight}`);
      assert(c.w === Math.round(c.cw * c.dpr), `backing store ${c.w} for ${c.cw} CSS px at ratio ${c.dpr}`);
      assert(inside(b.hud, b.view) && disjoint(b.hud, b.minimap), `HUD ${fmt(b.hud)} minimap ${fmt(b.minimap)}`);
      await page.keyboard.press('KeyF');
      await waitState(page, () => !document.fullscreenElement);
    } finally { await page.close(); }
  });

  // --- links ------------------------------------------------------------------
  await check('links: an uploaded map, edited, survives a reload (same mapText and pose)', async () => {
    // scale=100: the minimap's box is laid out in backing-store pixels, which
    // an auto scale would change between reading it and the click
    const page = await open({ width: 1280, height: 800 }, 'scale=100');
    const file = mapFile('my upload.txt', '##########\n#@.......#\n#........#\n#....3...#\n##########\n');
    const mapz = () => page.evaluate(() => (/[#&]mapz=([^&]*)/.exec(location.hash) || [])[1] || null);
    try {
      const [chooser] = await Promise.all([page.waitForFileChooser(), page.click('#map-file')]);
      await chooser.accept([file]);
      await waitState(page, () => raycaster.main.debug_state().map === 'my upload.txt');
      await page.evaluate(() => raycaster.main.set_pose(2.5, 2.5, 30));
      await frames(page, 2);
      // the link of the upload as loaded, with this pose
      await waitState(page, () => /mapz=/.test(location.hash) && /pos=2\.5,2\.5/.test(location.hash));
      const uploaded = await mapz();
      const s = await state(page);
      const box = s.minimap;
      await page.mouse.click(box.x + 7.5 * box.cell - box.scrollX, box.y + 2.5 * box.cell - box.scrollY);
      await frames(page, 2);
      const edited = await state(page);
      assert(edited.edited && edited.mapText !== s.mapText, 'the click did not edit the map');
      // the link follows at most every 250 ms, the map is compressed off the frame
      await waitState(page, (u) => { const m = /[#&]mapz=([^&]*)/.exec(location.hash); return m && m[1] !== u; }, uploaded)
        .catch(() => { throw new Error('the link did not take the edited map'); });
      const link = await page.evaluate(() => location.hash);
      assert(/mapz=/.test(link), `the link does not carry the map: ${link.slice(0, 120)}`);
      await page.reload({ waitUntil: 'load' });
      await waitState(page, (t) => window.raycaster && raycaster.main && raycaster.main.debug_state().mapText === t, edited.mapText);
      const r = await state(page);
      assert(r.map === 'my upload.txt' && !r.error, `after reload: map ${r.map}, error ${r.error}`);
      assert(r.pos.join() === edited.pos.join() && Math.abs(r.angle - edited.angle) < 0.01, `pose ${r.pos} ${r.angle}, was ${edited.pos} ${edited.angle}`);
      // the same link in a fresh page (another tab, another browser)
      const other = bounded(await browser.newPage());
      try {
        await other.goto(`${url}${link}`, { waitUntil: 'load' });
        await waitState(other, (t) => window.raycaster && raycaster.main && raycaster.main.debug_state().mapText === t, edited.mapText);
      } finally { await other.close(); }
    } finally { await page.close(); fs.rmSync(path.dirname(file), { recursive: true, force: true }); }
  });

  await check('links: a failing ray\'s view survives a reload (map, ray, step, pose)', async () => {
    const page = await open({ width: 1280, height: 800 }, 'method=subcell&explain=1');
    try {
      // the search runs in slices across frames: its working note shows
      // while the page goes on drawing; the longest frame gap is printed
      await page.evaluate(() => {
        window.__search = { working: false, maxGap: 0 };
        let last = performance.now();
        const f = (t) => {
          window.__search.maxGap = Math.max(window.__search.maxGap, t - last); last = t;
          if (/^Working/.test(document.getElementById('step-text').textContent)) window.__search.working = true;
          if (!/ #\d+$/.test(raycaster.main.debug_state().map)) requestAnimationFrame(f);
        };
        requestAnimationFrame(f);
      });
      await page.evaluate(() => raycaster.main.reset_work());
      const f0 = (await state(page)).frames;
      await page.click('#failing-ray');
      await waitState(page, () => / #\d+$/.test(raycaster.main.debug_state().map), null, 90000);
      const search = await page.evaluate(() => window.__search);
      const after = await state(page);
      console.log(`       first failing-ray search (the families built too): longest frame gap ${search.maxGap.toFixed(0)} ms (printed, not asserted); ` +
                  `the page's work, longest piece, ms: ${JSON.stringify(after.work)}; counts: ${JSON.stringify(after.workCounts)}`);
      assert(search.working, 'no working note while searching');
      // the work of a task, in cases: one family (400 rays, the random
      // family's maps 50 at a time) a task to build them; at most 4 pieces
      // of 5 cases a task to judge them (raycaster.main/search-pieces)
      const built = workOf(after, 'family-cases'), judged = workOf(after, 'search-cases');
      assert(built.tasks >= 10 && built.max <= 400, `building the families: ${JSON.stringify(built)} (want at most 400 cases a task)`);
      assert(judged.tasks >= 10 && judged.max <= 20, `judging the cases: ${JSON.stringify(judged)} (want at most 20 a task)`);
      assert(after.frames > f0, 'no frame drawn during the search');
      await frames(page, 3);
      const s = await state(page);
      const t = await page.evaluate(() => raycaster.main.trace());
      // the link follows at most every 250 ms, the family's map compressed off the frame
      await waitState(page, () => /mapz=/.test(location.hash) && /ray=/.test(location.hash));
      await page.reload({ waitUntil: 'load' });
      await waitState(page, (m) => window.raycaster && raycaster.main && raycaster.main.debug_state().map === m, s.map);
      await frames(page, 3);
      const r = await state(page);
      const t2 = await page.evaluate(() => raycaster.main.trace());
      assert(!r.error, `error after reload: ${r.error}`);
      assert(r.mapText === s.mapText, 'the map differs after reload');
      assert(r.explain.on && r.explain.step === s.explain.step, `explain ${JSON.stringify(r.explain)}, was ${JSON.stringify(s.explain)}`);
      assert(JSON.stringify(t2.origin) === JSON.stringify(t.origin) && JSON.stringify(t2.direction ?? t2.dir) === JSON.stringify(t.direction ?? t.dir),
        `ray ${JSON.stringify([t2.origin, t2.direction ?? t2.dir])}, was ${JSON.stringify([t.origin, t.direction ?? t.dir])}`);
      // the pose travels to 1e-4 map units (the ray itself exactly)
      assert(Math.hypot(r.pos[0] - s.pos[0], r.pos[1] - s.pos[1]) < 2e-4, `pose ${r.pos}, was ${s.pos}`);
    } finally { await page.close(); }
  });

  await check('links: a map too big for a link says so at once, and the link it writes still loads', async () => {
    const page = await open({ width: 1280, height: 800 });
    // 1000x1000 random cells: far past the link's limit once compressed
    const file = randomMapFile('big.txt', 1000, 0.3, 7);
    try {
      const [chooser] = await Promise.all([page.waitForFileChooser(), page.click('#map-file')]);
      await chooser.accept([file]);
      await waitState(page, () => /too big for a link/.test(raycaster.main.debug_state().error || ''), null, 60000);
      assert(/Download/.test((await state(page)).error), 'the message does not say how to share the map');
      // the link follows at most every 250 ms: the settings without the map
      await waitState(page, () => location.hash.length > 1 && !/map=|mapz=/.test(location.hash)).catch(() => {});
      const link = await page.evaluate(() => location.hash);
      assert(!/map=|mapz=/.test(link), `the link names the map: ${link.slice(0, 100)}`);
      await page.reload({ waitUntil: 'load' });
      await waitState(page, () => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 2);
      const r = await state(page);
      assert(!r.error && r.map === 'courtyard', `the link does not load cleanly: ${r.map} ${r.error}`);
    } finally { await page.close(); fs.rmSync(path.dirname(file), { recursive: true, force: true }); }
  });

  await check('a 2048x2048 map loads in slices: a working line shows while frames go on', async () => {
    const page = await open({ width: 1280, height: 800 });
    const file = randomMapFile('huge.txt', 2048, 0.2, 11);
    try {
      await page.evaluate(() => {
        window.__load = { working: false, maxGap: 0, done: false };
        let last = performance.now();
        const f = (t) => {
          window.__load.maxGap = Math.max(window.__load.maxGap, t - last); last = t;
          if (/^Working/.test(document.getElementById('status').textContent)) window.__load.working = true;
          if (raycaster.main.debug_state().map === 'huge.txt') window.__load.done = true; else requestAnimationFrame(f);
        };
        requestAnimationFrame(f);
      });
      const [chooser] = await Promise.all([page.waitForFileChooser(), page.click('#map-file')]);
      await page.evaluate(() => raycaster.main.reset_work());
      await chooser.accept([file]);
      await waitState(page, () => window.__load.done, null, 90000);
      const load = await page.evaluate(() => window.__load);
      // the work counts alone (the whole state would carry 4 MB of mapText)
      const parse = workOf({ workCounts: await page.evaluate(() => raycaster.main.debug_state().workCounts) }, 'parse-cells');
      console.log(`       2048x2048 map: longest frame gap while loading ${load.maxGap.toFixed(0)} ms (reading the file included; printed, not asserted)`);
      // at most 262144 cells a task (raycaster.main/parse-cells): 16 tasks at least, a working line meanwhile
      assert(parse.total === 2048 * 2048 && parse.max <= 262144 && parse.tasks >= 16, `the parse's tasks: ${JSON.stringify(parse)}`);
      assert(load.working, 'no working line while the map was read');
      assert(await page.$eval('#status', (e) => e.hidden), 'the working line stays');
    } finally { await page.close(); fs.rmSync(path.dirname(file), { recursive: true, force: true }); }
  });

  await check('a 4096x4096 map: upload, an edit (a drag), its link, Download and Reset each cut their work into bounded tasks', async () => {
    // scale=100: the minimap's box is laid out in backing-store pixels, which
    // an auto scale would move between reading it and the press
    const page = await open({ width: 1280, height: 800 }, 'scale=100');
    const file = randomMapFile('huge4096.txt', 4096, 0.1, 13);
    // the longest gap between two animation frames of each phase, printed
    // (e2e/gaps.js; `npm run bench` reports them)
    const watch = () => watchGaps(page);
    const mark = (name) => markGap(page, name);
    const stop = () => stopGaps(page);
    // the page is asked for its state four times a second here (each ask
    // builds the whole debug state and lays the page out for the minimap's
    // box; every 50 ms it would be a load of its own on the main thread)
    const waitPage = (pred, ms, arg) => page.waitForFunction(pred, { timeout: ms, polling: 250 }, arg);
    // the work counts alone: the whole state would carry 16 MB of mapText
    const counts = () => page.evaluate(() => raycaster.main.debug_state().workCounts);
    const resetWork = () => page.evaluate(() => raycaster.main.reset_work());
    const gaps = {};
    const work = {};
    // a map's text: 4096 rows of 4096 cells, a line end after each but the last
    const textBytes = 4096 * 4097 - 1;
    try {
      // the window opens once the file picker is open: opening it is the
      // browser's own work (Firefox loads its form and input modules into a
      // fresh content process then), not the page's; the page's part starts
      // when the file is handed to it
      const [chooser] = await Promise.all([page.waitForFileChooser(), page.click('#map-file')]);
      await resetWork();
      await watch();
      await chooser.accept([file]);
      await mark('accepted');
      await waitPage(() => raycaster.main.debug_state().map === 'huge4096.txt', 120000);
      await mark('loaded');
      await frames(page, 5);
      gaps.upload = await stop();
      work.upload = await counts();
      // only the minimap's box: the whole state would carry 16 MB of mapText
      const m = await page.evaluate(() => raycaster.main.debug_state().minimap);
      // a mouse press on the minimap edits a cell, a drag paints 8 more
      // (the first edit copies the tiles, the next ones write in place)
      await resetWork();
      await watch();
      const cx = m.x + m.width / 2 + m.cell * 2, cy = m.y + m.height / 2;
      await page.mouse.move(cx, cy);
      await page.mouse.down();
      await mark('pressed');
      for (let k = 1; k <= 8; k++) await page.mouse.move(cx + m.cell * k, cy);
      await page.mouse.up();
      await mark('drawn');
      await waitPage(() => raycaster.main.debug_state().edited, WAIT_MS);
      // the link of an edited map is compressed in the next tasks, until it
      // passes what a link carries (a random map does) and the page says so
      await waitPage(() => raycaster.main.debug_state().link === 'too-big', 90000);
      gaps.edit = await stop();
      work.edit = await counts();
      await resetWork();
      await watch();
      await page.click('#download-map');
      // written a piece a task until the whole text is out
      await waitPage((n) => { const c = raycaster.main.debug_state().workCounts['map-bytes']; return c && c.total >= n; }, 90000, textBytes);
      await frames(page, 2);
      gaps.download = await stop();
      work.download = await counts();
      await resetWork();
      await watch();
      await page.click('#reset-map');
      await waitPage(() => !raycaster.main.debug_state().edited, WAIT_MS);
      await frames(page, 5);
      gaps.reset = await stop();
      work.reset = await counts();
      const ms = await page.evaluate(() => raycaster.main.debug_state().work);
      console.log(`       the page's own work, longest piece of each, ms: ${JSON.stringify(ms, (k, v) => (typeof v === 'number' ? +v.toFixed(1) : v))}`);
      for (const [k, v] of Object.entries(gaps)) console.log(`       ${gapText(`4096x4096 ${k}`, v)} (printed, not asserted)`);
      const of = (w, k) => workOf({ workCounts: w }, k);
      // the parse: at most 262144 cells a task (raycaster.main/parse-cells), so 64 tasks at least
      const parse = of(work.upload, 'parse-cells');
      assert(parse.total === 4096 * 4096 && parse.max <= 262144 && parse.tasks >= 64,
        `upload: ${JSON.stringify(parse)} (want every cell read, at most 262144 a task)`);
      // the link's and the download's text: at most 64 KiB a task (piece-bytes)
      const link = of(work.edit, 'map-bytes'), saved = of(work.download, 'map-bytes');
      assert(link.tasks >= 1 && link.max <= 65536, `the edited map's link: ${JSON.stringify(link)} (want at most 65536 bytes a task)`);
      assert(saved.total === textBytes && saved.max <= 65536 && saved.tasks >= textBytes / 65536,
        `Download: ${JSON.stringify(saved)} (want the whole text, at most 65536 bytes a task)`);
      // Reset goes back to the grid parsed at the upload: nothing read again
      assert(of(work.reset, 'parse-cells').tasks === 0 && of(work.reset, 'map-bytes').tasks === 0,
        `Reset: ${JSON.stringify(work.reset)} (want no parse, no text written)`);
    } finally { await page.close(); fs.rmSync(path.dirname(file), { recursive: true, force: true }); }
  }, 300000);

  await check('links: old links keep working (a built-in map, a failing ray named by its family case)', async () => {
    const page = await open({ width: 1280, height: 800 }, 'map=maze&pos=3.5,1.5&angle=30&fov=90');
    try {
      const s = await state(page);
      assert(s.map === 'maze' && s.pos.join() === '3.5,1.5' && s.fov === 90 && !s.error, JSON.stringify(s));
      await page.goto(`${url}#map=edge-origin%20%238`, { waitUntil: 'load' });
      await waitState(page, () => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 2);
      const r = await state(page);
      assert(r.map === 'edge-origin #8' && !r.error, `map ${r.map}, error ${r.error}`);
    } finally { await page.close(); }
  });

  // --- messages ---------------------------------------------------------------
  await check('messages: a long fragment gives one bounded line that wraps in the page; a link message clears when the view changes', async () => {
    for (const [what, fragment] of [['5,000 nines', `fov=${'9'.repeat(5000)}`], ['100,000 characters of map', `map=${'x'.repeat(100000)}`]]) {
      const page = await open({ width: 390, height: 844, deviceScaleFactor: 1 }, fragment);
      try {
        const text = await page.$eval('#error', (e) => e.textContent);
        const b = await boxes(page);
        assert(text.length > 0 && text.length < 400, `${what}: a ${text.length}-character message`);
        assert(!/\n/.test(text), `${what}: more than one line`);
        assert(b.error && b.error.w <= b.innerWidth && b.scrollWidth <= b.innerWidth, `${what}: the message box ${fmt(b.error)} is wider than the page`);
        if (what === '5,000 nines') {
          await page.focus('#view');
          const a0 = (await state(page)).angle;
          await page.keyboard.down('KeyD');
          await waitState(page, (a) => raycaster.main.debug_state().angle !== a, a0).catch(() => {});
          await page.keyboard.up('KeyD');
          await waitState(page, () => document.getElementById('error').hidden);
        }
      } finally { await page.close(); }
    }
  });

  // --- the minimap on a map that scrolls -----------------------------------------
  await check('minimap: a 400x400 striped map, player in the middle: wall colours in its box and none outside', async () => {
    const page = await open({ width: 1280, height: 800 }, 'textures=0&floor=flat&fog=0');
    const rows = [];
    for (let y = 0; y < 400; y++) {
      let r = '';
      for (let x = 0; x < 400; x++) r += x % 2 === 0 && !(x >= 198 && x <= 203) ? '#' : '.';
      rows.push(r);
    }
    const file = mapFile('stripes.txt', rows.join('\n') + '\n');
    try {
      const [chooser] = await Promise.all([page.waitForFileChooser(), page.click('#map-file')]);
      await chooser.accept([file]);
      await waitState(page, () => raycaster.main.debug_state().map === 'stripes.txt');
      await page.evaluate(() => raycaster.main.set_pose(200.5, 200.5, 90));
      await frames(page, 3);
      const s = await state(page);
      const counts = await page.evaluate((m) => {
        const c = document.getElementById('view');
        const k = c.width / c.getBoundingClientRect().width;
        const r = c.getBoundingClientRect();
        const bx0 = (m.x - r.left) * k, by0 = (m.y - r.top) * k, bx1 = bx0 + m.width * k, by1 = by0 + m.height * k;
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let inFloor = 0, outFloor = 0, inWall = 0;
        for (let y = 0; y < c.height; y++) {
          for (let x = 0; x < c.width; x++) {
            const i = 4 * (y * c.width + x);
            const floor = d[i] === 20 && d[i + 1] === 20 && d[i + 2] === 26; // the minimap's empty cells
            const inBox = x >= bx0 - 1 && x < bx1 + 1 && y >= by0 - 1 && y < by1 + 1;
            if (floor) { if (inBox) inFloor++; else outFloor++; }
            if (inBox && !floor) inWall++;
          }
        }
        return { inFloor, outFloor, inWall };
      }, s.minimap);
      assert(counts.outFloor === 0, `${counts.outFloor} minimap pixels outside its box`);
      assert(counts.inFloor > 100 && counts.inWall > 100, `the box shows ${counts.inFloor} empty and ${counts.inWall} other pixels`);
    } finally { await page.close(); fs.rmSync(path.dirname(file), { recursive: true, force: true }); }
  });
}

module.exports = { productChecks, SIZES };
