// The Lab panel's files beside its bundle, in resources/public/js/lab/:
// the chart libraries' browser builds (node_modules/vega, vega-lite), the
// bench's chart definitions (bench/chart-specs.js) and the reference run,
// bench/results/latest.json reduced to what the panel shows (machine, date,
// the plane projection's cost and accuracy, faces beside dda per map and
// column count). Run by script/build.js after
// the page's build.
'use strict';
const fs = require('fs');
const path = require('path');

const root = path.join(__dirname, '..');
const out = path.join(root, 'resources', 'public', 'js', 'lab');

/** latest.json's parts the Lab shows. */
function reduce(r) {
  const plane = (xs) => (xs || []).filter((x) => x.projection === 'plane')
    .map(({ ms_per_pass, ...rest }) => rest);
  return { machine: r.machine, date: r.date, git: r.git, config: r.config,
           page: r.page && { fov: r.page.fov, rays_per_view: r.page.rays_per_view,
                             poses_per_scene: r.page.poses_per_scene, user_agent: r.page.user_agent },
           cost: plane(r.cost), accuracy: plane(r.accuracy),
           ...(r.faces && r.faces.rows ? { faces: r.faces } : {}) };
}

/** Copies the files; returns their paths. */
function copyLabAssets() {
  fs.mkdirSync(out, { recursive: true });
  const copies = [[path.join(root, 'node_modules', 'vega', 'build', 'vega.min.js'), 'vega.min.js'],
                  [path.join(root, 'node_modules', 'vega-lite', 'build', 'vega-lite.min.js'), 'vega-lite.min.js'],
                  [path.join(root, 'bench', 'chart-specs.js'), 'chart-specs.js']];
  const written = [];
  for (const [from, name] of copies) {
    fs.copyFileSync(from, path.join(out, name));
    written.push(path.join(out, name));
  }
  const latest = JSON.parse(fs.readFileSync(path.join(root, 'bench', 'results', 'latest.json'), 'utf8'));
  fs.writeFileSync(path.join(out, 'reference.json'), JSON.stringify(reduce(latest)));
  written.push(path.join(out, 'reference.json'));
  return written;
}

module.exports = { copyLabAssets, reduce };

if (require.main === module) {
  for (const f of copyLabAssets()) console.log(`lab-assets: wrote ${path.relative(root, f)}`);
}
