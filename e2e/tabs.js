// What the page checks' modules share: a tab of the built page opened at a
// stated viewport and fragment, and a wait on the page's state.
'use strict';

/** How long a wait on the page may last before the check calls what it waits
 *  for never coming: a bound on hanging, not a speed asserted (the slowest run
 *  of any wait on a busy two-core machine is far below it). */
const WAIT_MS = 60000;

/** Gives `page`'s waits (waitForFunction, waitForSelector, navigations) the
 *  bound `WAIT_MS`; returns `page`. */
function bounded(page) {
  page.setDefaultTimeout(WAIT_MS);
  return page;
}

/** A new tab of `browser` at `viewport` on `url` with `#fragment`, resolved
 *  once the page has shown its first frames (debug_state().frames > 2). */
async function openTab(browser, url, viewport, fragment = '') {
  const page = bounded(await browser.newPage());
  await page.setViewport(viewport);
  await page.goto(`${url}#${fragment}`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 2);
  return page;
}

/** Resolves when `pred(arg)`, evaluated in `page` every 50 ms, is true;
 *  rejects after `ms` (default `WAIT_MS`). */
const waitState = (page, pred, arg, ms = WAIT_MS) =>
  page.waitForFunction(pred, { timeout: ms, polling: 50 }, arg);

module.exports = { openTab, waitState, bounded, WAIT_MS };
