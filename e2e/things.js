// Things (sprites) in the page, run by e2e/page.test.js on its browser and
// server: a thing behind a wall pillar is not drawn and the same thing in
// the open is (maps of their own through `mapz=` links), and the drawing
// workers draw the built-in halls' things exactly as the main thread does.
// Each check opens its own tab.
'use strict';
const { openTab } = require('./tabs');
const fs = require('fs');
const path = require('path');
const zlib = require('zlib');

const HALLS = fs.readFileSync(path.join(__dirname, '..', 'resources', 'maps', 'halls.txt'), 'utf8');

/** The `mapz=` value of map text `text` (raw DEFLATE, base64url: raycaster.share). */
const mapz = (text) => zlib.deflateRawSync(Buffer.from(text)).toString('base64url');

// the camera at (2.5, 2.5) looking along +x: a wall pillar at cell (4, 2)
// hides the lamp at (7, 2); in the open map the pillar is gone
const BEHIND = ['##########', '#........#', '#.@.#..l.#', '#........#', '##########'].join('\n') + '\n';
const OPEN = BEHIND.replace('#.@.#..l.#', '#.@....l.#');
const noThings = (text) => text.replace(/[a-z]/g, '.');

async function thingsChecks({ browser, url, check, frames, state, assert }) {
  const open = (fragment) => openTab(browser, url, { width: 800, height: 600, deviceScaleFactor: 1 }, fragment);
  /** Sets `page`'s fragment to `f` and resolves once two frames drawn after
   *  the page took it (and, given `text`, holds that map: a link's map is
   *  decoded off the frame) are on the canvas at `threads` threads (a frame
   *  in flight at the change is put first). */
  const drawn = async (page, f, threads, text = null) => {
    let f0 = await page.evaluate((f) => new Promise((resolve) => {
      if (location.hash === `#${f}`) { resolve(raycaster.main.debug_state().frames); return; }
      addEventListener('hashchange', () => resolve(raycaster.main.debug_state().frames), { once: true });
      location.hash = f;
    }), f);
    if (text) {
      await page.waitForFunction((want) => raycaster.main.debug_state().mapText.trim() === want,
                                 { timeout: 60000, polling: 50 }, text.trim());
      f0 = await page.evaluate(() => raycaster.main.debug_state().frames);
    }
    await page.waitForFunction((t, n) => {
      const s = raycaster.main.debug_state();
      return s.render.threads === t && s.frames >= n;
    }, { timeout: 60000, polling: 50 }, threads, f0 + 2);
  };
  /** Keeps the canvas's pixels outside the minimap (which draws the map,
   *  things included, and is not the sprite pass) in the page as `key`
   *  (pictures stay in the page: only the columns that differ travel). */
  const keep = (page, key) => page.evaluate((key) => {
    const v = document.getElementById('view');
    const d = v.getContext('2d').getImageData(0, 0, v.width, v.height).data;
    const m = raycaster.main.debug_state().minimap;
    if (m) {
      for (let y = Math.max(0, Math.floor(m.y)); y < Math.min(v.height, Math.ceil(m.y + m.height)); y++) {
        d.fill(0, 4 * (y * v.width + Math.max(0, Math.floor(m.x))), 4 * (y * v.width + Math.min(v.width, Math.ceil(m.x + m.width))));
      }
    }
    (window.__things = window.__things || {})[key] = { w: v.width, px: d };
    return v.width;
  }, key);
  /** The columns where the kept pictures `a` and `b` differ (in the page). */
  const changedColumns = (page, a, b) => page.evaluate((a, b) => {
    const p = window.__things[a], q = window.__things[b];
    if (p.px.length !== q.px.length) return [-1];
    const cols = new Set();
    for (let i = 0; i < p.px.length; i += 4) {
      if (p.px[i] !== q.px[i] || p.px[i + 1] !== q.px[i + 1] || p.px[i + 2] !== q.px[i + 2]) cols.add((i / 4) % p.w);
    }
    return [...cols].sort((x, y) => x - y);
  }, a, b);

  const view = 'pos=2.5,2.5&angle=0&fov=66&projection=plane&scale=100&textures=1&floor=textured&threads=1';
  await check('things: a thing behind a pillar is not drawn, the same thing in the open is', async () => {
    const page = await open(`${view}&mapz=${mapz(noThings(BEHIND))}`);
    try {
      const pictureOf = async (key, text) => { await drawn(page, `${view}&mapz=${mapz(text)}`, 1, text); return keep(page, key); };
      await pictureOf('behind', BEHIND);
      await pictureOf('behind-none', noThings(BEHIND));
      const behind = await changedColumns(page, 'behind', 'behind-none');
      assert(behind.length === 0, `behind the pillar the lamp changes columns ${behind.slice(0, 10).join(', ')}`);
      const w = await pictureOf('open', OPEN);
      await pictureOf('open-none', noThings(OPEN));
      const shown = await changedColumns(page, 'open', 'open-none');
      const mid = w / 2;
      assert(shown.length > 0, 'in the open the lamp changes no pixel');
      assert(shown.every((x) => Math.abs(x - mid) < w * 0.05),
        `in the open the lamp shows in columns ${shown[0]}-${shown[shown.length - 1]}, not around the centre ${mid}`);
    } finally { await page.close(); }
  });

  await check('things: the drawing workers draw the halls\' things as the main thread does, pixel for pixel', async () => {
    // the great hall from its east end: its things near and far, fogged and not
    const base = 'map=halls&pos=28.5,5.5&angle=185&fov=100&scale=100';
    const cases = ['projection=plane&textures=1&floor=textured&fog=1', 'projection=fan&textures=0&floor=flat&fog=0',
                   'projection=fisheye&textures=1&floor=flat&fog=1&rays=301'];
    const page = await open(`${base}&threads=1`);
    try {
      for (const c of cases) { await drawn(page, `${base}&${c}&threads=1`, 1); await keep(page, `1 ${c}`); }
      // the things are in those pictures: the first without them differs
      const bare = noThings(HALLS);
      await drawn(page, `${base.replace('map=halls', `mapz=${mapz(bare)}`)}&${cases[0]}&threads=1`, 1, bare);
      await keep(page, 'bare');
      const shown = await changedColumns(page, `1 ${cases[0]}`, 'bare');
      assert(shown.length > 50, `the halls' things change only ${shown.length} columns`);
      for (const c of cases) {
        await drawn(page, `${base}&${c}&threads=3`, 3);
        await keep(page, `3 ${c}`);
        const diff = await changedColumns(page, `1 ${c}`, `3 ${c}`);
        assert(diff.length === 0, `${c}: 3 threads differ from 1 in columns ${diff.slice(0, 10).join(', ')}`);
      }
    } finally { await page.close(); }
  });
}

module.exports = { thingsChecks };
