// `node script/node-tests.js`: the unit tests under Node, from the same
// bundle the browsers run (out/test.js, build/test.edn; `node
// script/build.js test` makes it). The bundle is a browser script: it is
// run in this process's global scope, as a <script> tag would run it, with
// `require` given to the few Node-only helpers of the suite; then
// raycaster.test-runner/run runs every test namespace, prints the
// `TESTS ran=... assertions=... fail=... error=...` line and sets the exit code.
'use strict';
const fs = require('fs');
const path = require('path');
const vm = require('vm');

const bundle = path.join(__dirname, '..', 'out', 'test.js');
if (!fs.existsSync(bundle)) {
  console.error(`node-tests: ${path.relative(process.cwd(), bundle)} is missing; build it with: node script/build.js test`);
  process.exit(2);
}
globalThis.require = require;
vm.runInThisContext(fs.readFileSync(bundle, 'utf8'), { filename: bundle });
globalThis.raycaster.test_runner.run();
