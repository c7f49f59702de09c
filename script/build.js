// `node script/build.js NAME...` compiles build/NAME.edn for each NAME in one JVM.
'use strict';
const { spawnSync } = require('child_process');
const path = require('path');

const root = path.join(__dirname, '..');

/** Compiles the named builds; throws when the compiler fails. The page
 *  (`app`) comes with the Lab's bundle (`lab`) and its files (script/lab-assets.js). */
function build(names) {
  if (names.includes('app') && !names.includes('lab')) names = [...names, 'lab'];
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
