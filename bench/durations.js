// The durations `npm test` prints and never asserts, measured by `npm run
// bench` (bench/run.js) on the built page (resources/public): the explain
// mode's frame, the failing-ray search, a 4096x4096 map's upload, and the
// plainest loop over a frame's pixels against the textured frame. The page
// checks assert the work per task and per frame in counts; these are the
// times that work takes on the machine that ran the bench.
'use strict';
const fs = require('fs');
const path = require('path');
const { serve } = require('../script/serve');
const { watchGaps, markGap, stopGaps, randomMapFile } = require('../e2e/gaps');
const { summary } = require('./compare');

const root = path.join(__dirname, '..');


/** Opens the page at `fragment` in a new tab of `browser` (1280x1000, the
 *  e2e checks' viewport: a 1024x512 view) once it has drawn. */
async function open(browser, url, fragment) {
  const page = await browser.newPage();
  page.on('pageerror', (e) => console.error(`durations: page error: ${e.message}`));
  await page.setViewport({ width: 1280, height: 1000, deviceScaleFactor: 1 });
  await page.goto(`${url}#${fragment}`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 2);
  return page;
}

/** The explain mode at 1024x512, 512 rays, turning for `frames` frames:
 *  the main thread's ms per frame (raycaster.main/frame_times) and fps. */
async function explainFrames(browser, url, frames) {
  const page = await open(browser, url, 'scale=100&rays=512&explain=1&method=dda');
  try {
    await page.focus('#view');
    await page.keyboard.down('KeyD');
    const f0 = await page.evaluate(() => raycaster.main.frames_drawn());
    const t0 = Date.now();
    await page.waitForFunction((n) => raycaster.main.frames_drawn() >= n, { timeout: 120000 }, f0 + frames);
    const ms = Date.now() - t0;
    const [f1, times] = await page.evaluate(() => [raycaster.main.frames_drawn(), Array.from(raycaster.main.frame_times())]);
    await page.keyboard.up('KeyD');
    return { frames: f1 - f0, fps: (1000 * (f1 - f0)) / ms, ms: summary(times.slice(-(f1 - f0))) };
  } finally { await page.close(); }
}

/** The first failing-ray search for subcell (the stability families built
 *  too): its longest frame gap and the page's longest piece of each kind of
 *  its work (raycaster.main/work-log), ms, and its tasks (workCounts). */
async function failingSearch(browser, url) {
  const page = await open(browser, url, 'scale=100&method=subcell&explain=1');
  try {
    await page.evaluate(() => raycaster.main.reset_work());
    await watchGaps(page);
    const t0 = Date.now();
    await page.click('#failing-ray');
    await page.waitForFunction(() => / #\d+$/.test(raycaster.main.debug_state().map), { timeout: 120000, polling: 250 });
    const ms = Date.now() - t0;
    const g = await stopGaps(page);
    const s = await page.evaluate(() => { const d = raycaster.main.debug_state(); return { work: d.work, counts: d.workCounts }; });
    return { total_ms: ms, max_gap_ms: g.gap, longest_ms: s.work, tasks: s.counts };
  } finally { await page.close(); }
}

/** A 4096x4096 random map uploaded, then downloaded: the longest frame gap
 *  of each, the longest piece of work, ms, and the tasks' counts. */
async function bigMap(browser, url, downloadDir) {
  const file = randomMapFile('huge4096.txt', 4096, 0.1, 13);
  const page = await open(browser, url, 'scale=100');
  const counts = () => page.evaluate(() => raycaster.main.debug_state().workCounts);
  try {
    const out = {};
    const [chooser] = await Promise.all([page.waitForFileChooser(), page.click('#map-file')]);
    await page.evaluate(() => raycaster.main.reset_work());
    await watchGaps(page);
    const t0 = Date.now();
    await chooser.accept([file]);
    await markGap(page, 'accepted');
    await page.waitForFunction(() => raycaster.main.debug_state().map === 'huge4096.txt', { timeout: 120000, polling: 250 });
    out.upload = { total_ms: Date.now() - t0, ...(await stopGaps(page)), tasks: await counts() };
    // the page writes the edited map's text for the download, a piece a task
    const m = await page.evaluate(() => raycaster.main.debug_state().minimap);
    await page.mouse.click(m.x + m.width / 2 + 2 * m.cell, m.y + m.height / 2);
    await page.waitForFunction(() => raycaster.main.debug_state().link === 'too-big', { timeout: 120000, polling: 250 });
    await page.evaluate(() => raycaster.main.reset_work());
    await watchGaps(page);
    const t1 = Date.now();
    await page.click('#download-map');
    await page.waitForFunction((n) => { const c = raycaster.main.debug_state().workCounts['map-bytes']; return c && c.total >= n; },
                               { timeout: 120000, polling: 250 }, 4096 * 4097 - 1);
    out.download = { total_ms: Date.now() - t1, ...(await stopGaps(page)), tasks: await counts() };
    out.longest_ms = await page.evaluate(() => raycaster.main.debug_state().work);
    for (const f of fs.readdirSync(downloadDir)) if (/^huge4096/.test(f)) fs.rmSync(path.join(downloadDir, f), { force: true });
    return out;
  } finally {
    await page.close();
    fs.rmSync(path.dirname(file), { recursive: true, force: true });
  }
}

/** Every duration above, in `browser` (one of script/browser.js). */
async function durations(browser, cfg) {
  const { downloadDir } = require('../script/browser');
  const server = await serve(path.join(root, 'resources', 'public'), 0);
  const url = `http://127.0.0.1:${server.address().port}/`;
  try {
    return {
      explain: await explainFrames(browser, url, cfg.durationFrames),
      failing_search: await failingSearch(browser, url),
      big_map: await bigMap(browser, url, downloadDir(browser)),
    };
  } finally { server.close(); }
}

module.exports = { durations };
