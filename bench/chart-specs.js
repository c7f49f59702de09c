// The speed-against-accuracy charts' definitions (Vega-Lite specs), one
// source for the two places that draw them: bench/charts.js under Node
// (docs/charts/speed-accuracy.svg, texel-error.svg) and the page's Lab panel
// in the browser (raycaster.lab.panel; the build copies this file to
// resources/public/js/lab/). A CommonJS module under Node, a Web Worker
// drawing the charts in a page (below).
(function (root, factory) {
  if (typeof module === 'object' && module.exports) module.exports = factory();
  else root.raycasterChartSpecs = factory();
}(typeof self !== 'undefined' ? self : this, function () {
'use strict';

/** The floor that zero errors are drawn at on the log axes. */
const ERROR_FLOOR = 1e-17;
/** The floor that zero texel errors are drawn at (log axis). */
const TEXEL_FLOOR = 1e-12;

/** A point's samples spreading wider than this share of its median get an
 *  error bar from their min to their max (raycaster.lab.measure/wide-spread). */
const WIDE_SPREAD = 0.2;

/** The spread fields of cost entry `c` for a row: min and max ns per ray and
 *  whether (max - min) / median is wider than WIDE_SPREAD. */
function spreadFields(c) {
  const s = c.ns_per_ray;
  const ok = s && Number.isFinite(s.min) && Number.isFinite(s.max) && s.median > 0;
  return { nsMin: ok ? s.min : s.median, nsMax: ok ? s.max : s.median,
           wide: ok && (s.max - s.min) / s.median > WIDE_SPREAD };
}

/** The error-bar layer of a chart whose rows have `field` on y: a rule from
 *  nsMin to nsMax at each wide point. */
function spreadBars(field) {
  return { transform: [{ filter: 'datum.wide' }],
           mark: { type: 'rule', strokeWidth: 1.5 },
           encoding: { x: { field: 'nsMin', type: 'quantitative' }, x2: { field: 'nsMax' },
                       y: { field, type: 'quantitative' }, color: { field: 'method', type: 'nominal' } } };
}

const base = { $schema: 'https://vega.github.io/schema/vega-lite/v5.json', background: 'white',
               config: { font: 'sans-serif', view: { stroke: '#ddd' } } };

function speedAccuracy(r) {
  // one point per method: plane projection cost and accuracy
  const rows = r.cost.filter((c) => c.projection === 'plane').map((c) => {
    const a = r.accuracy.find((x) => x.label === c.label && x.projection === 'plane');
    // the march's worst rays jumped a wall (an error of cells, whatever the
    // step): plot the error of the rays that hit the right cell, which shows
    // the step trade-off, and give the share of wrong-cell rays in the label
    const wrong = a.wrong_cell_share > 0 ? ` (${(100 * a.wrong_cell_share).toFixed(1)}% wrong cell)` : '';
    return { label: c.label + wrong, method: c.method, step: c.step, ns: c.ns_per_ray.median,
             err: Math.max(ERROR_FLOOR, a.max_error_right_cell), zero: a.max_error_right_cell === 0,
             ...spreadFields(c) };
  });
  return {
    ...base,
    title: { text: 'Speed against accuracy (plane projection, fixed scenes)',
             subtitle: [`ns per ray (median) vs max distance error of the rays that hit the right cell;`,
                        `zero errors drawn at ${ERROR_FLOOR}`,
                        `a bar spans the samples' min-max where wider than ${100 * WIDE_SPREAD} % of the median`] },
    width: 560, height: 360, data: { values: rows },
    layer: [
      { transform: [{ filter: "datum.method === 'march'" }],
        mark: { type: 'line', color: '#999', strokeDash: [4, 3] },
        encoding: { x: { field: 'ns', type: 'quantitative' }, y: { field: 'err', type: 'quantitative' },
                    order: { field: 'step', type: 'quantitative' } } },
      spreadBars('err'),
      { mark: { type: 'point', filled: true, size: 70 },
        encoding: { x: { field: 'ns', type: 'quantitative', scale: { type: 'log' }, title: 'ns per ray (log)' },
                    y: { field: 'err', type: 'quantitative', scale: { type: 'log' },
                         title: 'max distance error (right cell), map units (log)' },
                    color: { field: 'method', type: 'nominal', title: 'method' } } },
      { mark: { type: 'text', align: 'left', dx: 6, dy: -6, fontSize: 10 },
        encoding: { x: { field: 'ns', type: 'quantitative' }, y: { field: 'err', type: 'quantitative' },
                    text: { field: 'label' } } },
    ],
  };
}

function texelError(r) {
  // one point per method: plane cost against the worst texel error of the
  // rays that hit the right cell
  const rows = r.cost.filter((c) => c.projection === 'plane').map((c) => {
    const a = r.accuracy.find((x) => x.label === c.label && x.projection === 'plane');
    const t = a.max_texel_error;
    return { label: c.label, method: c.method, step: c.step, ns: c.ns_per_ray.median,
             texels: Math.max(TEXEL_FLOOR, t === undefined ? NaN : t), ...spreadFields(c) };
  }).filter((x) => Number.isFinite(x.texels));
  return {
    ...base,
    title: { text: 'Texture error against speed (plane projection, fixed scenes)',
             subtitle: [`ns per ray (median) vs max |u - u_exact| x 64 texels over the rays that hit the right cell;`,
                        `zero drawn at ${TEXEL_FLOOR}`,
                        `a bar spans the samples' min-max where wider than ${100 * WIDE_SPREAD} % of the median`] },
    width: 560, height: 360, data: { values: rows },
    layer: [
      { transform: [{ filter: "datum.method === 'march'" }],
        mark: { type: 'line', color: '#999', strokeDash: [4, 3] },
        encoding: { x: { field: 'ns', type: 'quantitative' }, y: { field: 'texels', type: 'quantitative' },
                    order: { field: 'step', type: 'quantitative' } } },
      spreadBars('texels'),
      { mark: { type: 'point', filled: true, size: 70 },
        encoding: { x: { field: 'ns', type: 'quantitative', scale: { type: 'log' }, title: 'ns per ray (log)' },
                    y: { field: 'texels', type: 'quantitative', scale: { type: 'log' },
                         title: 'max texel error (right cell), texels (log)' },
                    color: { field: 'method', type: 'nominal', title: 'method' } } },
      { mark: { type: 'text', align: 'left', dx: 6, dy: -6, fontSize: 10 },
        encoding: { x: { field: 'ns', type: 'quantitative' }, y: { field: 'texels', type: 'quantitative' },
                    text: { field: 'label' } } },
      { data: { values: [{ y: 1 }] }, mark: { type: 'rule', color: 'red', strokeDash: [4, 3] },
        encoding: { y: { field: 'y', type: 'quantitative' } } },
    ],
  };
}

/** faces beside dda: walks per frame and cast time per frame against the column
 *  count, per map (bench/faces_compare.js's rows, or the Lab's for the current
 *  map and pose: raycaster.lab.faces). */
function faces(r) {
  const rows = ((r.faces && r.faces.rows) || []).flatMap((x) => [
    { map: x.map, columns: x.columns, method: 'faces', measure: 'rays walked per frame', value: x.walks },
    { map: x.map, columns: x.columns, method: 'dda', measure: 'rays walked per frame', value: x.columns },
    { map: x.map, columns: x.columns, method: 'faces', measure: 'cast time per frame, ms', value: x.faces_ms },
    { map: x.map, columns: x.columns, method: 'dda', measure: 'cast time per frame, ms', value: x.dda_ms },
  ]);
  const f = r.faces || {};
  return {
    ...base,
    title: { text: 'faces beside dda: what a picture costs against its column count',
             subtitle: `medians over ${f.poses} pose${f.poses === 1 ? '' : 's'} a map, ${f.rounds} rounds of ` +
                       `${f.min_ms ? `at least ${f.reps} frames and ${f.min_ms} ms` : `${f.reps} frames`}, ` +
                       `${f.clock} clock, ${f.projection} projection, FOV ${f.fov} (raycaster.lab.faces); dda walks every column` },
    data: { values: rows },
    facet: { column: { field: 'measure', type: 'nominal', title: null } },
    spec: {
      width: 200, height: 200,
      mark: { type: 'line', point: true },
      encoding: { x: { field: 'columns', type: 'quantitative', scale: { type: 'log' }, title: 'columns (log)' },
                  y: { field: 'value', type: 'quantitative', scale: { type: 'log' }, title: null },
                  color: { field: 'map', type: 'nominal', title: 'map' },
                  strokeDash: { field: 'method', type: 'nominal', title: 'method' } },
    },
    resolve: { scale: { y: 'independent' } },
  };
}

/** The SVG text of Vega-Lite `spec`, rendered by `vega` and `vegaLite` (the
 *  libraries' modules, Node's or the page's globals); resolves to a string. */
async function toSVG(vega, vegaLite, spec) {
  const compiled = vegaLite.compile(spec).spec;
  const view = new vega.View(vega.parse(compiled), { renderer: 'none' });
  const out = await view.toSVG();
  view.finalize();
  return out;
}

return { ERROR_FLOOR, TEXEL_FLOOR, WIDE_SPREAD, base, speedAccuracy, texelError, faces, toSVG };
}));

// Started as a Web Worker (the Lab panel does, so that compiling and drawing
// a chart never holds the page's frames back): loads the libraries' browser
// builds beside this file and answers {id, kind, results} with {id, svg} or
// {id, error}, `kind` naming one of the charts above.
if (typeof importScripts === 'function' && typeof window === 'undefined' && typeof module === 'undefined') {
  importScripts('vega.min.js', 'vega-lite.min.js');
  self.onmessage = function (e) {
    const { id, kind, results } = e.data;
    const specs = self.raycasterChartSpecs;
    Promise.resolve().then(() => specs.toSVG(self.vega, self.vegaLite, specs[kind](results)))
      .then((svg) => self.postMessage({ id, svg }),
            (err) => self.postMessage({ id, error: String(err && err.message || err) }));
  };
}
