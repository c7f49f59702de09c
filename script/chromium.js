// Launching Debian's Chromium through puppeteer-core: script/browser.js's
// launch('chromium', ...), kept under this name for the callers that only
// drive Chromium (the heap-profiler probes need its CDP).
'use strict';
const { launch: launchEngine, ENGINES } = require('./browser');

/** Launches headless Chromium with a fresh profile; resolves to the browser. */
const launch = (extraArgs = []) => launchEngine('chromium', extraArgs);

module.exports = { launch, CHROMIUM: ENGINES.chromium.executable };
