// The benchmark's charts: vega-lite specs rendered to SVG under Node (no
// canvas needed), from the results of bench/run.js.
'use strict';
const fs = require('fs');
const path = require('path');
// vega and vega-lite are ES modules (vega with top-level await): imported lazily
let libs = null;
async function load() {
  if (!libs) libs = { vega: await import('vega'), vegaLite: await import('vega-lite') };
  return libs;
}

/** The floor that zero errors are drawn at on the log axes. */
const ERROR_FLOOR = 1e-17;
/** The floor that zero texel errors are drawn at (log axis). */
const TEXEL_FLOOR = 1e-12;

async function svg(spec) {
  const { vega, vegaLite } = await load();
  const compiled = vegaLite.compile(spec).spec;
  const view = new vega.View(vega.parse(compiled), { renderer: 'none' });
  const out = await view.toSVG();
  view.finalize();
  return out;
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
             err: Math.max(ERROR_FLOOR, a.max_error_right_cell), zero: a.max_error_right_cell === 0 };
  });
  return {
    ...base,
    title: { text: 'Speed against accuracy (plane projection, fixed scenes)',
             subtitle: [`ns per ray (median) vs max distance error of the rays that hit the right cell;`,
                        `zero errors drawn at ${ERROR_FLOOR}`] },
    width: 560, height: 360, data: { values: rows },
    layer: [
      { transform: [{ filter: "datum.method === 'march'" }],
        mark: { type: 'line', color: '#999', strokeDash: [4, 3] },
        encoding: { x: { field: 'ns', type: 'quantitative' }, y: { field: 'err', type: 'quantitative' },
                    order: { field: 'step', type: 'quantitative' } } },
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

const LENGTH_BINS = [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024];

function errorVsLength(r) {
  const rows = [];
  for (const m of r.error_vs_length) {
    for (let b = 0; b + 1 < LENGTH_BINS.length; b++) {
      const inBin = m.rays.filter(([l]) => l >= LENGTH_BINS[b] && l < LENGTH_BINS[b + 1]);
      if (!inBin.length) continue;
      const errs = inBin.map(([, e]) => e);
      rows.push({ label: m.label, lo: LENGTH_BINS[b], mid: Math.sqrt(LENGTH_BINS[b] * LENGTH_BINS[b + 1]),
                  max: Math.max(ERROR_FLOOR, Math.max(...errs)), rays: inBin.length });
    }
  }
  return {
    ...base,
    title: { text: 'Length error against ray length (open 600x600 map)',
             subtitle: `max |length - exact| per length bin (powers of 2); zero drawn at ${ERROR_FLOOR}` },
    width: 560, height: 360, data: { values: rows },
    mark: { type: 'line', point: true },
    encoding: {
      x: { field: 'mid', type: 'quantitative', scale: { type: 'log' }, title: 'exact ray length, map units (log, bin centre)' },
      y: { field: 'max', type: 'quantitative', scale: { type: 'log' }, title: 'max length error, map units (log)' },
      color: { field: 'label', type: 'nominal', title: 'method',
               sort: r.error_vs_length.map((m) => m.label) },
    },
  };
}

const STAGES = ['cast', 'columns', 'floor', 'walls', 'minimap', 'blit'];

function frameStages(r) {
  const rows = [];
  for (const f of r.frames) {
    STAGES.forEach((s, i) => rows.push({ width: String(f.width), mode: f.mode || 'flat', stage: s, order: i,
                                         ms: f.stages[s] ? f.stages[s].median : 0 }));
  }
  const widths = [...new Set(r.frames.map((f) => String(f.width)))];
  return {
    ...base,
    title: { text: 'Frame time by stage (x 1080 rows, DDA, plane, no fog)',
             subtitle: 'median ms per frame of each stage; one ray per column; flat and textured' },
    data: { values: rows },
    facet: { column: { field: 'mode', type: 'nominal', title: null, sort: ['flat', 'textured'] } },
    spec: {
      width: 300, height: 300,
      mark: 'bar',
      encoding: { x: { field: 'width', type: 'ordinal', sort: widths, title: 'columns' },
                  y: { field: 'ms', type: 'quantitative', stack: 'zero', title: 'ms per frame' },
                  color: { field: 'stage', type: 'nominal', sort: STAGES, title: 'stage' },
                  order: { field: 'order', type: 'quantitative' } },
    },
  };
}

function texelError(r) {
  // one point per method: plane cost against the worst texel error of the
  // rays that hit the right cell
  const rows = r.cost.filter((c) => c.projection === 'plane').map((c) => {
    const a = r.accuracy.find((x) => x.label === c.label && x.projection === 'plane');
    const t = a.max_texel_error;
    return { label: c.label, method: c.method, step: c.step, ns: c.ns_per_ray.median,
             texels: Math.max(TEXEL_FLOOR, t === undefined ? NaN : t) };
  }).filter((x) => Number.isFinite(x.texels));
  return {
    ...base,
    title: { text: 'Texture error against speed (plane projection, fixed scenes)',
             subtitle: [`ns per ray (median) vs max |u - u_exact| x 64 texels over the rays that hit the right cell;`,
                        `zero drawn at ${TEXEL_FLOOR}`] },
    width: 560, height: 360, data: { values: rows },
    layer: [
      { transform: [{ filter: "datum.method === 'march'" }],
        mark: { type: 'line', color: '#999', strokeDash: [4, 3] },
        encoding: { x: { field: 'ns', type: 'quantitative' }, y: { field: 'texels', type: 'quantitative' },
                    order: { field: 'step', type: 'quantitative' } } },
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

function straightness(r) {
  const rows = r.straightness.map((s) => ({ projection: s.projection, fov: s.fov,
                                             px: Math.max(1e-6, s.fit_px) }));
  return {
    ...base,
    title: { text: 'Wall straightness against field of view (1920 x 1080)',
             subtitle: 'max distance of a straight wall\'s top edge from its least-squares line; floor 1e-6 px' },
    width: 460, height: 320, data: { values: rows },
    mark: { type: 'line', point: true },
    encoding: {
      x: { field: 'fov', type: 'quantitative', title: 'FOV, degrees', scale: { zero: false } },
      y: { field: 'px', type: 'quantitative', scale: { type: 'log' }, title: 'deviation, pixels (log)' },
      color: { field: 'projection', type: 'nominal', sort: ['fan', 'plane', 'fisheye'] },
    },
  };
}

function parallel(r) {
  const rows = [];
  const sizes = [];
  for (const f of ((r.parallel && r.parallel.sizes) || []).filter((x) => x.mode === 'textured')) {
    const size = `${f.width}×${f.height}`;
    sizes.push(size);
    for (const [t, v] of Object.entries(f.threads)) {
      rows.push({ size, threads: `${t} thread${t === '1' ? '' : 's'}`, ms: v.ms.median, speedup: v.speedup });
    }
  }
  return {
    ...base,
    title: { text: 'Whole frames by threads (DDA, plane, textured walls, floor and ceiling, no fog)',
             subtitle: `median ms from the start of the cast to the image put; ${r.parallel ? r.parallel.cores : '?'} cores, ` +
                       `load average ${r.parallel ? r.parallel.load_average_at_start[0] : '?'} (shared with other processes)` },
    data: { values: rows },
    width: 420, height: 300,
    mark: 'bar',
    encoding: { x: { field: 'size', type: 'ordinal', sort: sizes, title: 'frame size' },
                xOffset: { field: 'threads', type: 'nominal' },
                y: { field: 'ms', type: 'quantitative', title: 'ms per frame' },
                color: { field: 'threads', type: 'nominal', title: 'threads' },
                tooltip: [{ field: 'speedup', format: '.2f' }] },
  };
}

const CHARTS = { 'speed-accuracy.svg': speedAccuracy, 'error-vs-length.svg': errorVsLength,
                 'frame-stages.svg': frameStages, 'straightness.svg': straightness,
                 'texel-error.svg': texelError, 'parallel.svg': parallel };

/** Writes every chart into `dir`; resolves to the paths written. */
async function write(results, dir) {
  fs.mkdirSync(dir, { recursive: true });
  const out = [];
  for (const [name, spec] of Object.entries(CHARTS)) {
    const file = path.join(dir, name);
    fs.writeFileSync(file, await svg(spec(results)));
    out.push(file);
  }
  return out;
}

module.exports = { write, ERROR_FLOOR, LENGTH_BINS };
