// `npm run screenshot:lab`: builds the page and writes docs/lab.png, the
// README's picture of the Lab panel after a quick run on the courtyard at a
// fixed pose (the figures in it are this machine's, measured as it runs).
'use strict';
const path = require('path');
const { build } = require('./build');
const { serve } = require('./serve');
const { launch } = require('./chromium');

(async () => {
  if (!process.argv.includes('--no-build')) build(['app']);
  const server = await serve(path.join(__dirname, '..', 'resources', 'public'));
  const browser = await launch(['--disable-renderer-backgrounding', '--disable-background-timer-throttling']);
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(180000);
    await page.setViewport({ width: 1280, height: 2000, deviceScaleFactor: 1 });
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && raycaster.main.debug_state().map);
    await page.evaluate(() => raycaster.main.set_pose(13.5, 11.2, 215));
    await page.focus('#view');
    await page.keyboard.press('KeyB');
    await page.waitForFunction(() => document.querySelector('#lab-chart-ref svg'));
    await page.click('#lab-quick');
    await page.waitForFunction(() => raycaster.main.lab_results() !== null, { polling: 200 });
    await page.waitForFunction(() => document.querySelector('#lab-chart-yours svg'));
    const panel = await page.$('#lab');
    const out = path.join(__dirname, '..', 'docs', 'lab.png');
    await panel.screenshot({ path: out });
    console.log(`screenshot:lab: wrote ${path.relative(process.cwd(), out)}`);
  } finally {
    await browser.close();
    server.close();
  }
})().catch((e) => { console.error(`screenshot:lab: ${e.message}`); process.exit(1); });
