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

const specs = require('./chart-specs');
const { ERROR_FLOOR, TEXEL_FLOOR, base, speedAccuracy, texelError } = specs;

async function svg(spec) {
  const { vega, vegaLite } = await load();
  return specs.toSVG(vega, vegaLite, spec);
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

/** How much precision a scene needs: max texel error and wrong-cell share against map size. */
function precision(r) {
  const rows = (r.precision || []).filter((x) => !x.refused).flatMap((x) => [
    { kind: x.kind, size: x.size, method: x.label, measure: 'max texel error (right cell), texels',
      value: Math.max(TEXEL_FLOOR, x.max_texel_error) },
    { kind: x.kind, size: x.size, method: x.label, measure: 'rays in a wrong cell, share',
      value: Math.max(1e-4, x.wrong_cell_share) },
  ]);
  return {
    ...base,
    title: { text: 'How much precision a scene needs: map size against error (camera near the far corner)',
             subtitle: [`against the DDA (exact cell decisions); zero texel errors drawn at ${TEXEL_FLOOR}, ` +
                        'zero wrong-cell shares at 1e-4; red: one texel; refused scenes left out'] },
    data: { values: rows },
    facet: { row: { field: 'measure', type: 'nominal', title: null },
             column: { field: 'kind', type: 'nominal', title: null } },
    spec: {
      width: 300, height: 220,
      layer: [
        { mark: { type: 'line', point: true },
          encoding: { x: { field: 'size', type: 'quantitative', scale: { type: 'log' }, title: 'map size, cells across (log)' },
                      y: { field: 'value', type: 'quantitative', scale: { type: 'log' }, title: null },
                      color: { field: 'method', type: 'nominal', title: 'method' } } },
        { transform: [{ filter: "datum.measure === 'max texel error (right cell), texels'" }],
          mark: { type: 'rule', color: 'red', strokeDash: [4, 3] },
          encoding: { y: { datum: 1 } } },
      ],
    },
    resolve: { scale: { y: 'independent' } },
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

const CHARTS = { 'faces.svg': specs.faces, 'precision.svg': precision, 'speed-accuracy.svg': speedAccuracy, 'error-vs-length.svg': errorVsLength,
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
