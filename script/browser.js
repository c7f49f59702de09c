// Launching the test browsers through puppeteer-core, shared by the e2e tests,
// the screenshots and the benchmark: Debian's Chromium (over CDP) and
// Debian's firefox-esr (over WebDriver BiDi, puppeteer's protocol for Firefox).
//
//   const { launch } = require('./browser');
//   const browser = await launch('firefox', []);   // or 'chromium'
//
// Each browser gets a fresh profile and its own downloads folder
// (downloadDir(browser)), removed when it disconnects. TEST_BROWSERS
// (comma-separated, default "chromium,firefox") names the engines the tests
// and the benchmark run: engines().
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const puppeteer = require('puppeteer-core');

const ENGINES = {
  chromium: {
    executable: process.env.CHROME_BIN || '/usr/bin/chromium',
    install: 'apt-get install -y chromium, or set CHROME_BIN',
  },
  firefox: {
    executable: process.env.FIREFOX_BIN || '/usr/bin/firefox-esr',
    install: 'apt-get install -y firefox-esr, or set FIREFOX_BIN',
  },
};

const CHROMIUM_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
                       '--disable-component-update', '--disable-sync', '--no-first-run',
                       '--disable-quic', '--disable-dev-shm-usage'];

// Firefox preferences: no first-run pages, updates or telemetry; downloads
// go to the browser's downloads folder without asking.
const firefoxPrefs = (downloads) => ({
  'browser.download.dir': downloads,
  'browser.download.folderList': 2,
  'browser.download.useDownloadDir': true,
  'browser.download.always_ask_before_handling_new_types': false,
  'browser.download.start_downloads_in_tmp_dir': false,
  'browser.helperApps.neverAsk.saveToDisk': 'text/plain,application/octet-stream',
  'app.update.enabled': false,
  'datareporting.policy.dataSubmissionEnabled': false,
  'toolkit.telemetry.reportingpolicy.firstRun': false,
});

const downloadDirs = new WeakMap();
const launched = new WeakMap();

/** The engines to run, from TEST_BROWSERS (default both), in a fixed order;
 *  throws on a name it does not know. */
function engines(spec = process.env.TEST_BROWSERS) {
  const names = (spec || 'chromium,firefox').split(',').map((s) => s.trim().toLowerCase()).filter(Boolean);
  for (const n of names) {
    if (!ENGINES[n]) throw new Error(`TEST_BROWSERS: unknown engine "${n}" (known: ${Object.keys(ENGINES).join(', ')})`);
  }
  return Object.keys(ENGINES).filter((n) => names.includes(n));
}

/** Launches headless `engine` ('chromium' or 'firefox') with a fresh profile;
 *  `extraArgs` are command-line flags for that engine, `firefoxPrefs` more
 *  preferences for Firefox's profile (Chromium has none). Resolves to the browser. */
async function launch(engine = 'chromium', extraArgs = [], { firefoxPrefs: prefs = {} } = {}) {
  const e = ENGINES[engine];
  if (!e) throw new Error(`unknown browser engine "${engine}" (known: ${Object.keys(ENGINES).join(', ')})`);
  if (!fs.existsSync(e.executable)) {
    throw new Error(`${engine} not found at ${e.executable} (install it: ${e.install})`);
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), `raycaster-${engine}-`));
  const downloads = fs.mkdtempSync(path.join(os.tmpdir(), `raycaster-${engine}-downloads-`));
  const browser = engine === 'firefox'
    ? await puppeteer.launch({
      browser: 'firefox', executablePath: e.executable, headless: true, userDataDir: profile,
      args: extraArgs, extraPrefsFirefox: { ...firefoxPrefs(downloads), ...prefs },
    })
    : await puppeteer.launch({
      browser: 'chrome', executablePath: e.executable, headless: true, userDataDir: profile,
      args: [...CHROMIUM_ARGS, ...extraArgs],
    });
  if (engine === 'chromium') {
    const cdp = await browser.target().createCDPSession();
    await cdp.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: downloads });
  }
  downloadDirs.set(browser, downloads);
  launched.set(browser, engine);
  // a browser may still be writing its profile as it exits: retry, and leave
  // the temporary folder behind rather than fail the caller
  browser.on('disconnected', () => {
    for (const d of [profile, downloads]) {
      try { fs.rmSync(d, { recursive: true, force: true, maxRetries: 5, retryDelay: 100 }); } catch { /* ignore */ }
    }
  });
  return browser;
}

/** The folder a download of `browser`'s pages lands in. */
const downloadDir = (browser) => downloadDirs.get(browser);

/** 'chromium' or 'firefox': the engine `browser` was launched as. */
const engineOf = (browser) => launched.get(browser);

module.exports = { launch, engines, downloadDir, engineOf, ENGINES };
