// Things (sprites) in the page, run by e2e/page.test.js on its browser and
// server: a thing behind a wall pillar is not drawn and the same thing in
// the open is (maps of their own through `mapz=` links), and the drawing
// workers draw the built-in halls' things exactly as the main thread does.
// Each check opens its own tab.
'use strict';
const zlib = require('zlib');

/** The `mapz=` value of map text `text` (raw DEFLATE, base64url: raycaster.share). */
const mapz = (text) => zlib.deflateRawSync(Buffer.from(text)).toString('base64url');

// the camera at (2.5, 2.5) looking along +x: a wall pillar at cell (4, 2)
// hides the lamp at (7, 2); in the open map the pillar is gone
const BEHIND = ['##########', '#........#', '#.@.#..l.#', '#........#', '##########'].join('\n') + '\n';
const OPEN = BEHIND.replace('#.@.#..l.#', '#.@....l.#');
const noThings = (text) => text.replace(/[a-z]/g, '.');

async function thingsChecks({ browser, url, check, frames, state, assert }) {
  const open = async (fragment) => {
    const page = await browser.newPage();
    await page.setViewport({ width: 800, height: 600, deviceScaleFactor: 1 });
    await page.goto(`${url}#${fragment}`, { waitUntil: 'load' });
    await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 2);
    return page;
  };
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
  /** The canvas's pixels outside the minimap (which draws the map, things
   *  included, and is not the sprite pass), as {w, h, px: [..RGBA]}. */
  const picture = (page) => page.evaluate(() => {
    const v = document.getElementById('view');
    const d = v.getContext('2d').getImageData(0, 0, v.width, v.height).data;
    const m = raycaster.main.debug_state().minimap;
    if (m) {
      for (let y = Math.max(0, Math.floor(m.y)); y < Math.min(v.height, Math.ceil(m.y + m.height)); y++) {
        for (let x = Math.max(0, Math.floor(m.x)); x < Math.min(v.width, Math.ceil(m.x + m.width)); x++) {
          d.fill(0, 4 * (y * v.width + x), 4 * (y * v.width + x) + 4);
        }
      }
    }
    return { w: v.width, h: v.height, px: Array.from(d) };
  });
  /** The columns where pictures `a` and `b` differ. */
  const changedColumns = (a, b) => {
    const cols = new Set();
    for (let i = 0; i < a.px.length; i += 4) {
      if (a.px[i] !== b.px[i] || a.px[i + 1] !== b.px[i + 1] || a.px[i + 2] !== b.px[i + 2]) cols.add((i / 4) % a.w);
    }
    return [...cols].sort((x, y) => x - y);
  };

  const view = 'pos=2.5,2.5&angle=0&fov=66&projection=plane&scale=100&textures=1&floor=textured&threads=1';
  await check('things: a thing behind a pillar is not drawn, the same thing in the open is', async () => {
    const page = await open(`${view}&mapz=${mapz(noThings(BEHIND))}`);
    try {
      const pictureOf = async (text) => { await drawn(page, `${view}&mapz=${mapz(text)}`, 1, text); return picture(page); };
      const hiddenWith = await pictureOf(BEHIND);
      const hiddenWithout = await pictureOf(noThings(BEHIND));
      const behind = changedColumns(hiddenWith, hiddenWithout);
      assert(behind.length === 0, `behind the pillar the lamp changes columns ${behind.slice(0, 10).join(', ')}`);
      const openWith = await pictureOf(OPEN);
      const openWithout = await pictureOf(noThings(OPEN));
      const shown = changedColumns(openWith, openWithout);
      const mid = openWith.w / 2;
      assert(shown.length > 0, 'in the open the lamp changes no pixel');
      assert(shown.every((x) => Math.abs(x - mid) < openWith.w * 0.05),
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
      const single = [];
      for (const c of cases) { await drawn(page, `${base}&${c}&threads=1`, 1); single.push(await picture(page)); }
      const alone = await page.evaluate(() => raycaster.main.debug_state().render);
      for (const [i, c] of cases.entries()) {
        await drawn(page, `${base}&${c}&threads=3`, 3);
        const got = await picture(page);
        const diff = changedColumns(single[i], got);
        assert(diff.length === 0, `${c}: 3 threads differ from 1 in columns ${diff.slice(0, 10).join(', ')}`);
      }
      assert(alone, 'no render state');
    } finally { await page.close(); }
  });
}

module.exports = { thingsChecks };
