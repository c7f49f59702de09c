// Karma: the unit tests in headless Chromium. The bundle out/test-karma.js
// (build/test-karma.edn) is its own adapter: raycaster.karma-runner sets
// window.__karma__.start, so no framework plugin is needed.
'use strict';
process.env.CHROME_BIN = process.env.CHROME_BIN || '/usr/bin/chromium';

/** Prints failures readably and one machine-readable line at the end:
 *  KARMA ran=<tests> assertions=<n> failed=<n> skipped=<n> errors=<browser errors>
 *  assertions=unreported when a result carries no count: raycaster.karma-runner
 *  (the cljs.main bundle) counts them, shadow-cljs's karma runner does not. */
function SummaryReporter(baseReporterDecorator) {
  baseReporterDecorator(this);
  let ran = 0, failed = 0, skipped = 0, assertions = 0, uncounted = 0, errors = 0;
  const baseRunStart = this.onRunStart.bind(this);
  this.onRunStart = (browsers) => { baseRunStart(browsers); ran = failed = skipped = assertions = uncounted = errors = 0; };
  this.onBrowserError = (browser, error) => {
    errors++;
    this.write(`ERROR in ${browser.name}: ${typeof error === 'string' ? error : JSON.stringify(error)}\n`);
  };
  this.onBrowserLog = (browser, log, type) => {
    // the runner's own TESTS line is redundant here; keep other console output
    if (!/^'?TESTS ran=/.test(log)) this.write(`${type.toUpperCase()}: ${log}\n`);
  };
  this.specSuccess = this.specSkipped = this.specFailure = () => {};
  this.onSpecComplete = (browser, r) => {
    if (r.skipped) { skipped++; return; }
    ran++;
    if (typeof r.assertions === 'number') assertions += r.assertions; else uncounted++;
    if (!r.success) {
      failed++;
      this.write(`\nFAILED ${r.suite.join(' ')} ${r.description}\n`);
      for (const l of r.log) this.write('  ' + String(l).replace(/\n/g, '\n  ') + '\n');
    }
  };
  this.onRunComplete = (browsers, results) => {
    this.write(`KARMA ran=${ran} assertions=${uncounted ? 'unreported' : assertions} failed=${failed} skipped=${skipped} ` +
               `errors=${errors + (results.error ? 1 : 0)}${results.disconnected ? ' disconnected' : ''}\n`);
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
    files: [shadowBundle || 'out/test-karma.js'],
    plugins: ['karma-chrome-launcher', { 'reporter:summary': ['type', SummaryReporter] },
              ...(shadowBundle ? ['karma-cljs-test'] : [])],
    reporters: ['summary'],
    browsers: ['ChromiumHeadlessCI'],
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
    concurrency: 1,
    port: 9876,
    listenAddress: '127.0.0.1',
    hostname: '127.0.0.1',
    logLevel: config.LOG_WARN,
    browserNoActivityTimeout: 30000,
    captureTimeout: 60000,
    failOnEmptyTestSuite: true,
  });
};
