// `npm run screenshot`: builds the page and writes the README's pictures:
// docs/screenshot.png (the 3D view of the courtyard at a fixed pose) and
// the whole page as a user sees it at each size of SIZES:
// docs/page-<size>.png (what fits the screen, no scrolling; -edit: with
// Edit walls pressed).
// `-- --no-build` uses the build already in resources/public/js.
'use strict';
const path = require('path');
const { build } = require('./build');
const { serve } = require('./serve');
const { launch } = require('./chromium');

/** The page sizes pictured: CSS pixels; phones at device pixel ratio 2
 *  (their 3 would triple the files for no more to see). */
const SIZES = [
  { name: 'phone', width: 390, height: 844, deviceScaleFactor: 2, isMobile: true, hasTouch: true },
  { name: 'phone-landscape', width: 844, height: 390, deviceScaleFactor: 2, isMobile: true, hasTouch: true },
  { name: 'phone-explain', width: 390, height: 844, deviceScaleFactor: 2, isMobile: true, hasTouch: true, explain: true },
  { name: 'phone-edit', width: 390, height: 844, deviceScaleFactor: 2, isMobile: true, hasTouch: true, edit: true },
  { name: 'desktop', width: 1280, height: 800, deviceScaleFactor: 1 },
  { name: 'desktop-edit', width: 1280, height: 800, deviceScaleFactor: 1, edit: true },
  { name: 'desktop-explain', width: 1280, height: 800, deviceScaleFactor: 1, explain: true },
  { name: 'wide', width: 1920, height: 1080, deviceScaleFactor: 1 },
];

// a fixed view: the courtyard's south-east room, looking back north-west, at
// the full render scale (auto would follow this machine's load of the moment)
const VIEW = 'map=courtyard&pos=13.5,11.2&angle=215&rays=512&scale=100';

(async () => {
  if (!process.argv.includes('--no-build')) build(['app']);
  const server = await serve(path.join(__dirname, '..', 'resources', 'public'));
  const base = `http://127.0.0.1:${server.address().port}/`;
  const docs = path.join(__dirname, '..', 'docs');
  const browser = await launch();
  try {
    const open = async (viewport, fragment) => {
      const page = await browser.newPage();
      await page.setViewport(viewport);
      await page.goto(`${base}#${fragment}`);
      await page.waitForFunction(() => window.raycaster && raycaster.main.debug_state().frames > 2);
      await new Promise((r) => setTimeout(r, 700)); // the HUD's statistics fill in
      return page;
    };
    {
      const page = await open({ width: 1048, height: 900, deviceScaleFactor: 1 }, VIEW);
      const out = path.join(docs, 'screenshot.png');
      await (await page.$('#view')).screenshot({ path: out });
      console.log(`screenshot: wrote ${path.relative(process.cwd(), out)}`);
      await page.close();
    }
    for (const { name, explain, edit, ...viewport } of SIZES) {
      const page = await open(viewport, VIEW + (explain ? '&explain=1' : ''));
      if (edit) { // the Edit walls mode: the minimap zoomed to finger-sized cells
        await page.click('#edit-walls');
        await page.evaluate(() => window.scrollTo(0, 0));
        await new Promise((r) => setTimeout(r, 300));
      }
      const out = path.join(docs, `page-${name}.png`);
      await page.screenshot({ path: out });
      console.log(`screenshot: wrote ${path.relative(process.cwd(), out)} (${viewport.width}x${viewport.height} CSS px)`);
      await page.close();
    }
  } finally {
    await browser.close();
    server.close();
  }
})().catch((e) => { console.error(`screenshot: ${e.message}`); process.exit(1); });
