// `npm run screenshot:explain`: builds the page and writes docs/explain.png,
// the README's picture of the explain mode: the courtyard, the faithful
// subcell walk of one ray stopped at its second step, the top-down view
// zoomed in 2.5 times.
'use strict';
const path = require('path');
const { build } = require('./build');
const { serve } = require('./serve');
const { launch } = require('./chromium');

const frames = (page, n) => page.evaluate((n) => new Promise((resolve) => {
  const step = (k) => (k <= 0 ? resolve() : requestAnimationFrame(() => step(k - 1)));
  step(n);
}), n);

(async () => {
  if (!process.argv.includes('--no-build')) build(['app']);
  const server = await serve(path.join(__dirname, '..', 'resources', 'public'));
  const browser = await launch();
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 900, deviceScaleFactor: 1 });
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && raycaster.main.debug_state().map);
    // a fixed pose in the courtyard's north-west room, looking east-south-east
    await page.evaluate(() => raycaster.main.set_pose(1.7, 1.6, 24));
    await page.select('#method', 'subcell');
    await page.focus('#view');
    await page.keyboard.press('KeyX');
    await frames(page, 3);
    await page.$eval('#zoom', (e) => { e.value = '2.5'; e.dispatchEvent(new Event('input', { bubbles: true })); });
    await page.focus('#view');
    await page.keyboard.press('Home');
    await page.keyboard.press('Period');
    await frames(page, 5);
    const s = await page.evaluate(() => raycaster.main.debug_state());
    if (!s.explain.on || s.explain.step !== 2) throw new Error(`not at step 2: ${JSON.stringify(s.explain)}`);
    // the HUD's timings say how busy the machine was, not what the picture shows
    await page.$eval('#hud', (e) => { e.style.visibility = 'hidden'; });
    await frames(page, 2);
    const box = await page.$eval('.workspace', (e) => e.getBoundingClientRect().toJSON());
    const out = path.join(__dirname, '..', 'docs', 'explain.png');
    await page.screenshot({ path: out, clip: { x: box.x, y: box.y, width: box.width, height: box.height } });
    console.log(`screenshot: wrote ${path.relative(process.cwd(), out)}`);
  } finally {
    await browser.close();
    server.close();
  }
})().catch((e) => { console.error(`screenshot: ${e.message}`); process.exit(1); });
