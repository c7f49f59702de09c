// Karma: the unit tests in headless Chromium and headless Firefox (firefox-esr),
// TEST_BROWSERS=chromium (or firefox) for one of them. The bundle
// out/test.js (build/test.edn, the one Node runs too) is its own adapter:
// raycaster.karma-runner sets window.__karma__.start, so no framework plugin
// is needed.
'use strict';
const { engines, ENGINES } = require('./script/browser');

process.env.CHROME_BIN = process.env.CHROME_BIN || ENGINES.chromium.executable;
process.env.FIREFOX_BIN = process.env.FIREFOX_BIN || ENGINES.firefox.executable;

/** The engine ('chromium' or 'firefox') of a Karma browser, from its name. */
const engineOf = (browser) => (/firefox/i.test(browser.name) ? 'firefox' : /chrom/i.test(browser.name) ? 'chromium' : browser.name);

/** Prints failures readably and one machine-readable line per browser at the end:
 *  KARMA engine=<chromium|firefox> ran=<tests> assertions=<n> failed=<n> skipped=<n> errors=<browser errors>
 *  assertions=unreported when a result carries no count: raycaster.karma-runner
 *  (the cljs.main bundle) counts them, shadow-cljs's karma runner does not. */
function SummaryReporter(baseReporterDecorator) {
  baseReporterDecorator(this);
  let counts = new Map(); // browser id -> counts
  const of = (browser) => {
    if (!counts.has(browser.id)) {
      counts.set(browser.id, { engine: engineOf(browser), ran: 0, failed: 0, skipped: 0, assertions: 0, uncounted: 0, errors: 0,
                               slowest: null });
    }
    return counts.get(browser.id);
  };
  const baseRunStart = this.onRunStart.bind(this);
  this.onRunStart = (browsers) => { baseRunStart(browsers); counts = new Map(); };
  this.onBrowserError = (browser, error) => {
    of(browser).errors++;
    this.write(`ERROR in ${browser.name}: ${typeof error === 'string' ? error : JSON.stringify(error)}\n`);
  };
  this.onBrowserLog = (browser, log, type) => {
    // the runner's own TESTS line is redundant here; keep other console output
    if (!/^'?TESTS ran=/.test(log)) this.write(`${type.toUpperCase()} (${engineOf(browser)}): ${log}\n`);
  };
  this.specSuccess = this.specSkipped = this.specFailure = () => {};
  this.onSpecComplete = (browser, r) => {
    const c = of(browser);
    if (r.skipped) { c.skipped++; return; }
    c.ran++;
    if (!c.slowest || r.time > c.slowest.time) c.slowest = { time: r.time, name: `${r.suite.join(' ')}/${r.description}` };
    if (typeof r.assertions === 'number') c.assertions += r.assertions; else c.uncounted++;
    if (!r.success) {
      c.failed++;
      this.write(`\nFAILED (${c.engine}) ${r.suite.join(' ')} ${r.description}\n`);
      for (const l of r.log) this.write('  ' + String(l).replace(/\n/g, '\n  ') + '\n');
    }
  };
  this.onRunComplete = (browsers, results) => {
    browsers.forEach((b) => of(b)); // a browser that reported nothing still gets its line
    for (const c of counts.values()) {
      this.write(`KARMA engine=${c.engine} ran=${c.ran} assertions=${c.uncounted ? 'unreported' : c.assertions} ` +
                 `failed=${c.failed} skipped=${c.skipped} ` +
                 `errors=${c.errors + (results.error ? 1 : 0)}${results.disconnected ? ' disconnected' : ''}` +
                 `${c.slowest ? ` slowest=${c.slowest.name}:${c.slowest.time}ms` : ''}\n`);
    }
  };
}
SummaryReporter.$inject = ['baseReporterDecorator'];

// KARMA_BUNDLE=out/shadow/karma.js runs shadow-cljs's :karma build instead
// (shadow-cljs.edn), through the karma-cljs-test adapter it expects.
const shadowBundle = process.env.KARMA_BUNDLE;

module.exports = (config) => {
  config.set({
    basePath: __dirname,
    frameworks: shadowBundle ? ['cljs-test'] : [],
    files: [shadowBundle || 'out/test.js'],
    plugins: ['karma-chrome-launcher', 'karma-firefox-launcher', { 'reporter:summary': ['type', SummaryReporter] },
              ...(shadowBundle ? ['karma-cljs-test'] : [])],
    reporters: ['summary'],
    browsers: engines().map((e) => ({ chromium: 'ChromiumHeadlessCI', firefox: 'FirefoxHeadless' })[e]),
    customLaunchers: {
      ChromiumHeadlessCI: {
        base: 'ChromeHeadless',
        flags: ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
                '--disable-component-update', '--disable-sync', '--no-first-run',
                '--disable-dev-shm-usage'],
      },
    },
    client: { captureConsole: true, clearContext: false,
              ...(shadowBundle ? { args: ['shadow.test.karma.init'] } : {}) },
    singleRun: true,
    autoWatch: false,
    // both engines at once: the suite has no timing checks, and two cores
    concurrency: Infinity,
    port: 9876,
    listenAddress: '127.0.0.1',
    hostname: '127.0.0.1',
    logLevel: config.LOG_WARN,
    // bounds on waiting that say "hung", not speeds: npm test runs Karma
    // beside the build and the page checks, so a var may wait for a core
    browserNoActivityTimeout: 120000,
    // the client answers the server's pings between test vars (the runner
    // pauses after each, raycaster.karma-runner/pause); one var alone may
    // take 5 s on a busy machine (the slowest is named on the KARMA line)
    pingTimeout: 120000,
    captureTimeout: 180000,
    failOnEmptyTestSuite: true,
  });
};
