// The world's moving parts on the page, run by e2e/page.test.js on its
// browser and server: a door of the built-in halls map opened with E (and
// Space, and a tap) and walked through, closing again behind the player;
// the editor placing a door and a thing, which the map text and a link
// keep. Each check opens its own tab.
'use strict';
const { openTab, waitState, bounded } = require('./tabs');

async function worldChecks({ browser, url, check, frames, state, assert }) {
  const open = (viewport, fragment = '') => openTab(browser, url, viewport, fragment);
  const doorAt = (s, x, y) => s.doors.findIndex((d) => d.x === x && d.y === y);

  await check('doors: facing a door of halls, E opens it (its fraction reaches 1), W walks through it into the next room, ' +
              'and it closes behind the player', async () => {
    // the west room, a unit from the leaf (x = 7.5) of the door in cell (7, 2), facing east
    const page = await open({ width: 1280, height: 800 }, 'map=halls&pos=6.5,2.5&angle=0');
    try {
      await frames(page, 2);
      const s0 = await state(page);
      const k = doorAt(s0, 7, 2);
      assert(s0.map === 'halls' && k >= 0, `map ${s0.map}, doors ${JSON.stringify(s0.doors)}`);
      assert(s0.doors.length === 9 && s0.doors.every((d) => d.open === 0 && d.phase === 'closed'), `doors ${JSON.stringify(s0.doors)}`);
      assert(s0.facingDoor === k && /open the door/.test(s0.hint), `facing ${s0.facingDoor}, hint ${s0.hint}`);
      assert(/open the door/.test(await page.$eval('#hud', (e) => e.textContent)), 'the HUD does not say how to open it');
      // W alone: the closed leaf stops the player (the door cell is not a wall: the leaf is mid-cell)
      await page.focus('#view');
      await page.keyboard.down('KeyW');
      await waitState(page, () => raycaster.main.debug_state().pos[0] > 7.2);
      await frames(page, 10);
      await page.keyboard.up('KeyW');
      const s1 = await state(page);
      assert(s1.pos[0] <= 7.3 + 1e-9, `walked into the closed leaf: x = ${s1.pos[0]}`);
      await page.keyboard.press('KeyE');
      await waitState(page, (k) => raycaster.main.debug_state().doors[k].open === 1, k);
      const s2 = await state(page);
      assert(s2.doors[k].phase === 'open' && s2.doors.filter((d) => d.open > 0).length === 1, `doors ${JSON.stringify(s2.doors)}`);
      await page.keyboard.down('KeyW');
      await waitState(page, () => raycaster.main.debug_state().pos[0] > 9);
      await page.keyboard.up('KeyW');
      const s3 = await state(page);
      assert(s3.pos[0] > 9 && Math.abs(s3.pos[1] - 2.5) < 1e-9, `the player is at ${s3.pos}, not in the east room`);
      // out of its cell, the door closes after its delay (4 s) and a second
      await waitState(page, (k) => raycaster.main.debug_state().doors[k].phase === 'closed', k);
    } finally { await page.close(); }
  });

  await check('doors: Space opens the door faced, a tap on a touch screen too; a door out of reach does not open', async () => {
    // the `-` door in cell (3, 5), leaf y = 5.5, from the room north of it facing south
    const page = await open({ width: 390, height: 844, deviceScaleFactor: 2, isMobile: true, hasTouch: true },
                            'map=halls&pos=3.5,3.5&angle=90');
    try {
      await frames(page, 2);
      const s0 = await state(page);
      const k = doorAt(s0, 3, 5);
      assert(k >= 0 && s0.facingDoor === null && s0.hint === null, `2 units away: facing ${s0.facingDoor}, hint ${s0.hint}`);
      await page.focus('#view');
      await page.keyboard.press(' '); // Space (Firefox's WebDriver BiDi knows it only by its key, ' ')
      await frames(page, 3);
      assert((await state(page)).doors[k].phase === 'closed', 'a door 2 units from the player opened');
      await page.evaluate(() => raycaster.main.set_pose(3.5, 4.5, 90));
      await frames(page, 2);
      assert((await state(page)).facingDoor === k, 'not facing the door a unit away');
      await page.keyboard.press(' '); // Space (Firefox's WebDriver BiDi knows it only by its key, ' ')
      await waitState(page, (k) => raycaster.main.debug_state().doors[k].open > 0, k);
      // another door, opened by a tap: the `|` door in cell (7, 12), from the west.
      // The pointer events are made in the page, so the tap's duration is theirs,
      // not the machine's load (raycaster.input/tap: under 300 ms, under 8 px)
      await page.evaluate(() => raycaster.main.set_pose(6.5, 12.5, 0));
      await frames(page, 2);
      const s1 = await state(page);
      const j = doorAt(s1, 7, 12);
      assert(s1.facingDoor === j, `facing ${s1.facingDoor}, want ${j}`);
      await page.evaluate(() => {
        const c = document.getElementById('view');
        const r = c.getBoundingClientRect();
        const at = { clientX: r.left + r.width * 0.75, clientY: r.top + r.height * 0.6, pointerId: 41,
                     pointerType: 'touch', isPrimary: true, bubbles: true, cancelable: true };
        c.dispatchEvent(new PointerEvent('pointerdown', at));
        c.dispatchEvent(new PointerEvent('pointerup', at));
      });
      await waitState(page, (j) => raycaster.main.debug_state().doors[j].open > 0, j);
      const s2 = await state(page);
      assert(s2.pos[0] === 6.5 && s2.angle === 0, `the tap moved or turned the player: ${s2.pos} ${s2.angle}`);
    } finally { await page.close(); }
  });

  await check('editor: the tile select places a door and a thing on halls (mapText shows them), and a link keeps them', async () => {
    // scale=100: the minimap's box is laid out in backing-store pixels, which
    // an auto scale would change between reading it and the click
    const page = await open({ width: 1280, height: 800 }, 'scale=100');
    const cellPoint = (box, cx, cy) => [box.x + (cx + 0.5) * box.cell - box.scrollX,
                                        box.y + (cy + 0.5) * box.cell - box.scrollY];
    const cellChar = (text, cx, cy) => text.split('\n')[cy][cx];
    try {
      const options = await page.$$eval('#map option', (os) => os.map((o) => o.value));
      assert(options.includes('halls'), `the map select offers ${options}`);
      await page.select('#map', 'halls');
      await waitState(page, () => raycaster.main.debug_state().map === 'halls');
      await frames(page, 2);
      const s0 = await state(page);
      assert(cellChar(s0.mapText, 5, 3) === '.' && cellChar(s0.mapText, 2, 4) === '.', 'the cells to edit are not empty');
      const tiles = await page.$$eval('#edit-tile option', (os) => os.map((o) => [o.value, o.textContent]));
      for (const t of ['|', '-', 'p', 'l', 'b', 't']) {
        assert(tiles.some(([v]) => v === t), `the tile select lacks ${t}: ${JSON.stringify(tiles)}`);
      }
      await page.select('#edit-tile', '|');
      await page.mouse.click(...cellPoint(s0.minimap, 5, 3));
      await page.select('#edit-tile', 'p');
      await page.mouse.click(...cellPoint(s0.minimap, 2, 4));
      await frames(page, 2);
      const s1 = await state(page);
      assert(cellChar(s1.mapText, 5, 3) === '|' && cellChar(s1.mapText, 2, 4) === 'p' && s1.edited,
             `after the clicks: (5, 3) ${cellChar(s1.mapText, 5, 3)}, (2, 4) ${cellChar(s1.mapText, 2, 4)}`);
      assert(s1.doors.length === 10 && doorAt(s1, 5, 3) >= 0, `doors ${JSON.stringify(s1.doors)}`);
      // the map is compressed off the frame ('written': done for this grid), the
      // link follows at most every 250 ms of frame time: 20 frames are at least 333 ms
      await waitState(page, () => raycaster.main.debug_state().link === 'written');
      await frames(page, 20);
      assert(/mapz=/.test(await page.evaluate(() => location.hash)), 'the link does not carry the map');
      const link = await page.evaluate(() => location.hash);
      const other = bounded(await browser.newPage());
      try {
        await other.setViewport({ width: 1280, height: 800 });
        await other.goto(`${url}${link}`, { waitUntil: 'load' });
        await waitState(other, (t) => window.raycaster && raycaster.main && raycaster.main.debug_state().mapText === t, s1.mapText);
        const s2 = await state(other);
        assert(!s2.error && s2.doors.length === 10 && doorAt(s2, 5, 3) >= 0, `the link's map: ${s2.error} ${JSON.stringify(s2.doors)}`);
      } finally { await other.close(); }
    } finally {
      await page.close();
    }
  });
}

module.exports = { worldChecks };
