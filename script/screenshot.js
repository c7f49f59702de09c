// `npm run screenshot`: builds the page and writes docs/screenshot.png, the
// README's picture, from the courtyard map at a fixed pose.
'use strict';
const path = require('path');
const { build } = require('./build');
const { serve } = require('./serve');
const { launch } = require('./chromium');

(async () => {
  build(['app']);
  const server = await serve(path.join(__dirname, '..', 'resources', 'public'));
  const browser = await launch();
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1048, height: 900, deviceScaleFactor: 1 });
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && raycaster.main.debug_state().map);
    // a fixed pose: the courtyard's south-east room, looking back north-west
    await page.evaluate(() => raycaster.main.set_pose(13.5, 11.2, 215));
    await page.$eval('#rays', (el) => { el.value = '512'; el.dispatchEvent(new Event('input')); });
    await new Promise((r) => setTimeout(r, 500));
    const canvas = await page.$('#view');
    const out = path.join(__dirname, '..', 'docs', 'screenshot.png');
    await canvas.screenshot({ path: out });
    console.log(`screenshot: wrote ${path.relative(process.cwd(), out)}`);
  } finally {
    await browser.close();
    server.close();
  }
})().catch((e) => { console.error(`screenshot: ${e.message}`); process.exit(1); });
