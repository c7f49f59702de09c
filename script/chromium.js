// Launching Debian's Chromium through puppeteer-core, shared by the e2e tests,
// the screenshot and the benchmark.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const puppeteer = require('puppeteer-core');

const CHROMIUM = process.env.CHROME_BIN || '/usr/bin/chromium';

/** Launches headless Chromium with a fresh profile; resolves to the browser. */
async function launch(extraArgs = []) {
  if (!fs.existsSync(CHROMIUM)) {
    throw new Error(`Chromium not found at ${CHROMIUM} (install it, e.g. apt-get install -y chromium, or set CHROME_BIN)`);
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    userDataDir: profile,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run',
           '--disable-quic', '--disable-dev-shm-usage', ...extraArgs],
  });
  // Chromium may still be writing its profile as it exits: retry, and leave
  // the temporary folder behind rather than fail the caller
  browser.on('disconnected', () => {
    try { fs.rmSync(profile, { recursive: true, force: true, maxRetries: 5, retryDelay: 100 }); } catch { /* ignore */ }
  });
  return browser;
}

module.exports = { launch, CHROMIUM };
