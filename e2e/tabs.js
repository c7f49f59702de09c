// What the page checks' modules share: a tab of the built page opened at a
// stated viewport and fragment, and a wait on the page's state.
'use strict';

/** A new tab of `browser` at `viewport` on `url` with `#fragment`, resolved
 *  once the page has shown its first frames (debug_state().frames > 2). */
async function openTab(browser, url, viewport, fragment = '') {
  const page = await browser.newPage();
  await page.setViewport(viewport);
  await page.goto(`${url}#${fragment}`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state().frames > 2);
  return page;
}

/** Resolves when `pred(arg)`, evaluated in `page` every 50 ms, is true;
 *  rejects after `ms`. */
const waitState = (page, pred, arg, ms = 30000) =>
  page.waitForFunction(pred, { timeout: ms, polling: 50 }, arg);

module.exports = { openTab, waitState };
