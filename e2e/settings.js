// The settings schema in the page, run by e2e/page.test.js on its browser
// and server: a setting made from the schema alone (the fog's colour) has
// its control, travels in the link both ways, and changes the picture, on
// the main thread and through the drawing workers alike.
'use strict';
const { openTab, WAIT_MS } = require('./tabs');

/** The mean colour of the view's middle row band (where fogged walls are). */
const middle = (page) => page.evaluate(() => {
  const c = document.getElementById('view');
  const d = document.createElement('canvas');
  d.width = c.width; d.height = 8;
  const g = d.getContext('2d');
  g.drawImage(c, 0, Math.floor(c.height / 2) - 4, c.width, 8, 0, 0, c.width, 8);
  const px = g.getImageData(0, 0, c.width, 8).data;
  const sum = [0, 0, 0];
  for (let i = 0; i < px.length; i += 4) { sum[0] += px[i]; sum[1] += px[i + 1]; sum[2] += px[i + 2]; }
  const n = px.length / 4;
  return sum.map((v) => v / n);
});

async function settingsChecks({ browser, url, check, assert }) {
  const open = (fragment) => openTab(browser, url, { width: 800, height: 600, deviceScaleFactor: 1 }, fragment);
  // flat walls, so that the fog's share of each wall column is all that differs
  const view = 'map=courtyard&pos=3.5,2.5&angle=0&fov=66&scale=100&textures=0&floor=flat';
  for (const threads of ['1', '2']) {
    await check(`the fog colour (a setting of the schema): control, link and picture, threads=${threads}`, async () => {
      const page = await open(`${view}&threads=${threads}&fogcolour=ff0000`);
      try {
        const input = await page.$('#fog-colour');
        assert(input, 'no #fog-colour control');
        const shown = await page.evaluate(() => document.getElementById('fog-colour').value);
        assert(shown === '#ff0000', `the control shows the link's colour: ${shown}`);
        // with threads=2 the workers draw once they are up
        await page.waitForFunction((t) => raycaster.main.debug_state().render.threads === t,
                                   { timeout: 60000, polling: 50 }, Number(threads));
        const red = await middle(page);
        // the picker's value through its input event, as a user's choice arrives
        await page.evaluate(() => {
          const e = document.getElementById('fog-colour');
          e.value = '#0000ff';
          e.dispatchEvent(new Event('input', { bubbles: true }));
        });
        await page.waitForFunction(() => location.hash.includes('fogcolour=0000ff'), { timeout: WAIT_MS, polling: 50 });
        const f0 = await page.evaluate(() => raycaster.main.debug_state().frames);
        await page.waitForFunction((n) => raycaster.main.debug_state().frames > n + 4, {}, f0);
        const blue = await middle(page);
        const show = (c) => c.map(Math.round).join(',');
        assert(red[0] > blue[0] + 10 && blue[2] > red[2] + 10,
               `the fog's colour shows in the picture: red fog ${show(red)}, blue fog ${show(blue)}`);
      } finally {
        await page.close();
      }
    });
  }
  await check('a bad fog colour in the link is named and the default kept', async () => {
    const page = await open(`${view}&fogcolour=red`);
    try {
      const s = await page.evaluate(() => raycaster.main.debug_state());
      assert(/fogcolour=red: expected six hex digits RRGGBB/.test(s.error || ''), `error: ${s.error}`);
      const shown = await page.evaluate(() => document.getElementById('fog-colour').value);
      assert(shown === '#282a34', `the control shows the default colour: ${shown}`);
    } finally {
      await page.close();
    }
  });
}

module.exports = { settingsChecks };
