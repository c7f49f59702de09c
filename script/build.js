// `node script/build.js NAME...` compiles build/NAME.edn for each NAME in one JVM.
'use strict';
const { spawnSync } = require('child_process');
const path = require('path');

const root = path.join(__dirname, '..');

/** The builds to compile for `names`: the page (`app`) always with its
 *  drawing worker (`worker`, build/worker.edn), which it loads as js/worker.js,
 *  and the Lab's bundle (`lab`) and its files (script/lab-assets.js). */
function expand(names) {
  return [...new Set(names.flatMap((n) => (n === 'app' ? ['app', 'worker', 'lab'] : [n])))];
}

/** Compiles the named builds; throws when the compiler fails. */
function build(names) {
  names = expand(names);
  const r = spawnSync(path.join(root, 'bin', 'clj'), ['-M:test:bench', 'script/build.clj', ...names],
                      { cwd: root, stdio: ['ignore', 'inherit', 'pipe'], encoding: 'utf8' });
  const err = (r.stderr || '').split('\n').filter((l) => !/^SLF4J:/.test(l)).join('\n');
  process.stderr.write(err);
  if (r.status !== 0) throw new Error(`build ${names.join(' ')} failed (exit ${r.status})`);
  if (/^WARNING:/m.test(err)) throw new Error(`build ${names.join(' ')}: the compiler printed warnings`);
  if (names.includes('lab')) require('./lab-assets').copyLabAssets();
}

module.exports = { build };

if (require.main === module) {
  try { build(process.argv.slice(2).length ? process.argv.slice(2) : ['app']); }
  catch (e) { console.error(e.message); process.exit(1); }
}
