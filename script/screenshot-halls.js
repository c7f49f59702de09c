// `node script/screenshot-halls.js [--no-build]`: pictures of the built-in
// halls map (rooms joined by doors, things in them) as a user sees the page,
// at a phone (390x844) and a desktop (1280x800) size:
// docs/halls-phone.png and docs/halls-desktop.png from the hall of pillars
// looking west at the door to the first room, opened with E first (so the
// minimap shows one door open, the others' leaves closed, the things' dots),
// and docs/halls-desktop-edit.png with the minimap zoomed (Edit walls).
'use strict';
const path = require('path');
const { build } = require('./build');
const { serve } = require('./serve');
const { launch } = require('./chromium');

const SIZES = [
  { name: 'phone', width: 390, height: 844, deviceScaleFactor: 2, isMobile: true, hasTouch: true },
  { name: 'desktop', width: 1280, height: 800, deviceScaleFactor: 1 },
  { name: 'desktop-edit', width: 1280, height: 800, deviceScaleFactor: 1, edit: true },
];

// the west room, a unit from the door in cell (7, 2), facing it
const VIEW = 'map=halls&pos=6.5,2.5&angle=0&rays=512&scale=100';

(async () => {
  if (!process.argv.includes('--no-build')) build(['app']);
  const server = await serve(path.join(__dirname, '..', 'resources', 'public'));
  const base = `http://127.0.0.1:${server.address().port}/`;
  const docs = path.join(__dirname, '..', 'docs');
  const browser = await launch();
  try {
    for (const { name, edit, ...viewport } of SIZES) {
      const page = await browser.newPage();
      await page.setViewport(viewport);
      await page.goto(`${base}#${VIEW}`);
      await page.waitForFunction(() => window.raycaster && raycaster.main.debug_state().frames > 2);
      // E opens the door; once it is open the player steps back into the hall
      // of pillars, 4 units east of the door, looking back west at it
      await page.waitForFunction(() => raycaster.main.debug_state().facingDoor !== null);
      await page.focus('#view');
      await page.keyboard.press('KeyE');
      await page.waitForFunction(() => raycaster.main.debug_state().doors.some((d) => d.open === 1));
      await page.evaluate(() => raycaster.main.set_pose(11.5, 3.5, 195));
      await page.waitForFunction(() => raycaster.main.debug_state().pos[0] === 11.5);
      // a few frames at the new pose (the HUD's words follow); debug_state's
      // frames, which a page that skips still frames counts too
      await page.waitForFunction((f) => raycaster.main.debug_state().frames > f + 5, {},
                                 await page.evaluate(() => raycaster.main.debug_state().frames));
      if (edit) {
        await page.click('#edit-walls');
        await page.evaluate(() => window.scrollTo(0, 0));
      }
      const out = path.join(docs, `halls-${name}.png`);
      await page.screenshot({ path: out });
      const s = await page.evaluate(() => raycaster.main.debug_state().doors.filter((d) => d.open > 0));
      console.log(`screenshot-halls: wrote ${path.relative(process.cwd(), out)} (${viewport.width}x${viewport.height} CSS px; ` +
                  `doors open: ${s.map((d) => `${d.x},${d.y} at ${d.open.toFixed(2)}`).join(' ')})`);
      await page.close();
    }
  } finally {
    await browser.close();
    server.close();
  }
})().catch((e) => { console.error(`screenshot-halls: ${e.message}`); process.exit(1); });
