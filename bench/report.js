// docs/bench.md, the README block and the console summary, from the results
// of bench/run.js (every number comes from the results object).
'use strict';
const { ERROR_FLOOR, LENGTH_BINS } = require('./charts');

const FULL_HD_TARGET_MS = 1.5;        // flat walls, floor and ceiling (today's picture)
const TEXTURED_TARGET_MS = 4;         // textured walls, floor and ceiling
const PAGE_TARGET_MS = 1.0;           // the page's whole frame, 1024x512, 512 rays, flat
const JS_RATIO_TARGET = 0.85;        // issue 8: cljs DDA at least 0.85 x the plain JS DDA
const FLOOR_RATIO_TARGET = 1.2;      // each textured pass and frame over the plainest loop over its pixels
const FRAME_STAGES = ['cast', 'columns', 'floor', 'walls', 'minimap', 'blit'];
const STAGE_NAMES = { cast: 'cast', columns: 'columns', floor: 'floor+ceiling', walls: 'walls',
                      minimap: 'minimap', blit: 'blit' };
/** The grazing pictures bench/run.js renders (docs/charts/grazing-*.png). */
const GRAZING_LABELS = ['subcell', 'dda', 'march 0.1', 'march 0.5'];
const grazingFile = (label) => `grazing-${label.replace(/[^a-z0-9]+/g, '-')}.png`;

/** A number for a table: fixed decimals in a sensible range, else 3 significant digits. */
function num(x, digits = 2) {
  if (x === null || x === undefined || Number.isNaN(x)) return '–';
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e6 || a < 10 ** -digits) return x.toExponential(1).replace('e', 'e');
  return x.toFixed(digits);
}
const ms = (x) => num(x, 2);
const pct = (x) => (x === 0 ? '0 %' : x < 0.001 ? `${(100 * x).toFixed(3)} %` : `${(100 * x).toFixed(1)} %`);
const spread = (s, f = num) => `${f(s.median)} (${f(s.min)}–${f(s.max)})`;
/** Spreads wider than this share of the median are marked (raycaster.lab.measure/wide-spread). */
const WIDE_SPREAD = 0.2;
/** A cost figure: median (min–max), ⚠ when the spread is wider than WIDE_SPREAD. */
const costCell = (c) => spread(c.ns_per_ray, (x) => num(x, 1)) +
  ((c.ns_per_ray.max - c.ns_per_ray.min) / c.ns_per_ray.median > WIDE_SPREAD ? ' ⚠' : '');
/** A warm-up's rounds (raycaster.lab.warmup/summary), * when it had not settled; – for results without one. */
const warmUpRounds = (w) => (w ? `${w.rounds}${w.settled ? '' : '*'}` : '–');
/** The warm-up rule of results `r` (raycaster.lab.warmup/rule, from the page) in words. */
function warmUpText(r) {
  const w = r.page && r.page.warm_up_rule;
  if (!w) return 'a warm-up';
  return `an untimed warm-up in rounds of at least ${w.round_ms} ms of whole passes, until two consecutive rounds ` +
    `agree within ${pct(w.tolerance)} (at least ${w.min_rounds}, at most ${w.max_rounds} rounds; the same in the quick run)`;
}
const table = (head, rows) => [`| ${head.join(' | ')} |`, `|${head.map(() => '---').join('|')}|`,
                               ...rows.map((r) => `| ${r.join(' | ')} |`)].join('\n');

function fullHd(r, mode = 'flat') {
  return r.frames.find((f) => f.width === 1920 && (f.mode || 'flat') === mode);
}

function pageFlat(r) {
  return (r.page_frames || []).find((f) => !f.textured);
}

/** The pass-by-pass cases of the frame against the plainest loop (bench/run.js
 *  floorRounds), each with its worst median ratio of frame, floor and walls. */
function passCases(r) {
  const cases = (r.floor_rounds && r.floor_rounds.cases) || [];
  return cases.map((c) => ({ ...c, worst: Math.max(c.frame_ratio.median, c.floor_ratio.median, c.walls_ratio.median) }));
}

function headline(r) {
  const plane = r.cost.filter((c) => c.projection === 'plane');
  const f = fullHd(r);
  const t = fullHd(r, 'textured');
  const pf = pageFlat(r);
  return {
    textured_hd_ms: t ? t.stages.total.median : null,
    page_flat_ms: pf ? pf.ms.median : null,
    ns_per_ray: Object.fromEntries(plane.map((c) => [c.label, c.ns_per_ray.median])),
    js_ratio: r.plain_js.ratio_cast,
    js_ratio_with_aim: r.plain_js.ratio_view,
    full_hd_ms: f ? f.stages.total.median : null,
    full_hd_stages: f ? Object.fromEntries(Object.entries(f.stages).map(([k, v]) => [k, v.median])) : null,
    alloc_bytes_per_ray_cast: r.allocation.stages.cast.bytes_per_ray,
    alloc_bytes_per_frame: r.allocation.stages.frame.bytes_per_frame,
    wall_time_s: r.wall_time_s,
  };
}

function headlineText(h) {
  const lines = ['bench summary (plane projection):'];
  for (const [k, v] of Object.entries(h.ns_per_ray)) lines.push(`  ${k.padEnd(12)} ${v.toFixed(1)} ns/ray`);
  lines.push(`  cljs dda / plain JS dda: ${h.js_ratio.toFixed(2)} (cast loop; ${h.js_ratio_with_aim.toFixed(2)} with aiming)`);
  if (h.full_hd_ms !== null) {
    lines.push(`  1920x1080 flat frame: ${h.full_hd_ms.toFixed(2)} ms (target ${FULL_HD_TARGET_MS} ms): ` +
               Object.entries(h.full_hd_stages).filter(([k]) => k !== 'total')
                 .map(([k, v]) => `${k} ${v.toFixed(2)}`).join(', '));
  }
  if (h.textured_hd_ms !== null) lines.push(`  1920x1080 textured frame: ${h.textured_hd_ms.toFixed(2)} ms (target ${TEXTURED_TARGET_MS} ms)`);
  if (h.page_flat_ms !== null) lines.push(`  the page, 1024x512, 512 rays, flat: ${h.page_flat_ms.toFixed(2)} ms a frame (target ${PAGE_TARGET_MS} ms)`);
  lines.push(`  allocation: cast ${h.alloc_bytes_per_ray_cast.toFixed(1)} B/ray, whole frame ${Math.round(h.alloc_bytes_per_frame)} B/frame`);
  if (h.wall_time_s) lines.push(`  wall time ${h.wall_time_s} s`);
  return lines.join('\n');
}

function target(value, goal, better) {
  const met = better === 'lower' ? value <= goal : value >= goal;
  const by = better === 'lower' ? goal - value : value - goal;
  return `${met ? 'met' : 'missed'} (${by >= 0 ? 'by' : 'short by'} ${num(Math.abs(by))}${better === 'lower' ? ' ms' : ''})`;
}

function readmeBlock(r) {
  const h = headline(r);
  const f = fullHd(r);
  const acc = (label) => r.accuracy.find((a) => a.label === label && a.projection === 'plane');
  const rows = [...new Set(r.cost.map((c) => c.label))]
    .filter((l) => h.ns_per_ray[l] !== undefined)
    .map((l) => [l, num(h.ns_per_ray[l], 1), num(acc(l).max_error_right_cell), num(acc(l).max_error),
                 pct(acc(l).wrong_cell_share), num(acc(l).max_texel_error)]);
  const t = fullHd(r, 'textured');
  const pf = pageFlat(r);
  return [
    '<!-- generated by `npm run bench` (bench/run.js); do not edit by hand -->',
    `Measured by \`npm run bench\` on ${r.machine.cpu} (${r.machine.cores} cores), ${r.machine.chromium}, ${r.date.slice(0, 10)}; details in [docs/bench.md](docs/bench.md).`,
    '',
    table(['method (plane)', 'ns/ray', 'max error, right cell', 'max error, all rays', 'wrong cell', 'max texel error'], rows),
    '',
    'Errors are in map units against the exact reference; a march ray that jumps a wall has an',
    'error of cells, whatever its step, hence both columns. The texel error is |u − u_exact| × 64',
    '(the wall texture\'s column, 64 texels a cell) over the rays that hit the right cell.',
    '',
    `- Full-HD frame (1920×1080, DDA, plane, no fog), flat: **${ms(f.stages.total.median)} ms** median, target ${FULL_HD_TARGET_MS} ms ${target(f.stages.total.median, FULL_HD_TARGET_MS, 'lower')}.`,
    ...(t ? [`- The same, textured walls, floor and ceiling: **${ms(t.stages.total.median)} ms**, target ${TEXTURED_TARGET_MS} ms ${target(t.stages.total.median, TEXTURED_TARGET_MS, 'lower')}.`] : []),
    ...(pf ? [`- The page itself (1024×512, 512 rays, minimap, flat; the whole frame callback): **${ms(pf.ms.median)} ms**, target ${PAGE_TARGET_MS} ms ${target(pf.ms.median, PAGE_TARGET_MS, 'lower')}.`] : []),
    ...parallelLines(r),
    `- cljs DDA vs plain JavaScript DDA: **${num(h.js_ratio)}** of the JS speed (target ${JS_RATIO_TARGET}).`,
    `- Allocation: ${num(r.allocation.stages.cast.bytes_per_ray, 1)} bytes per ray in the cast, ${Math.round(r.allocation.stages.frame.bytes_per_frame)} bytes per Full-HD frame (boxed doubles made by V8; see docs/bench.md and docs/allocation.md).`,
    '',
    '![speed against accuracy](docs/charts/speed-accuracy.svg)',
    '',
    ...(r.precision ? ['### How much precision a scene needs', '', precisionParagraph(r),
                       '', '![precision against map size](docs/charts/precision.svg)', ''] : []),
  ].join('\n');
}

/** The first map size (cells across, either scene) at which method `label`
 *  passes `bad` (a predicate of a precision row), or null; and the refusals. */
function firstSize(r, label, bad) {
  const rows = r.precision.filter((x) => x.label === label && !x.refused && bad(x)).map((x) => x.size);
  return rows.length ? Math.min(...rows) : null;
}

/** The README paragraph: where each number representation stops being enough, from the precision runs. */
function precisionParagraph(r) {
  const sizes = [...new Set(r.precision.map((x) => x.size))].sort((a, b) => a - b);
  const largest = sizes[sizes.length - 1];
  const say = (label) => {
    const texel = firstSize(r, label, (x) => x.max_texel_error >= 1);
    const pixel = firstSize(r, label, (x) => x.max_column_px >= 1);
    const cell = firstSize(r, label, (x) => x.wrong_cell_share > 0);
    const refused = r.precision.filter((x) => x.label === label && x.refused).map((x) => x.size);
    const at = (n) => (n === null ? `not up to ${largest}` : `from ${n}`);
    return `\`${label}\`: a texel off ${at(texel)}, a pixel of wall height ${at(pixel)}, a wrong cell ${at(cell)}` +
      (refused.length ? ` (refused at ${[...new Set(refused)].join(' and ')} cells across by its own limit:` +
                        ` ${r.precision.find((x) => x.label === label && x.refused).refused.split(';')[0]})` : '');
  };
  const labels = [...new Set(r.precision.map((x) => x.label))];
  return [
    `Maps ${sizes.join(', ')} cells across (open rooms and 1-cell corridors, the camera near the far corner, so`,
    'coordinates up to the size), every method against the DDA. A double (53 bits) keeps 2^-36 map units at',
    'coordinate 65,536, far below a texel (1/64 of a cell); float32 keeps 24 bits, so its spacing is 2^-10 at',
    '16,384 and 2^-7 (half a texel) at 65,536, and each t = (line − o)/d adds roundings of that size; 16.16',
    'fixed point keeps 2^-16 whatever the coordinate, but its intercepts are running sums of truncated tangents,',
    'an error of up to 2^-16 per cell crossed, stretched by the slope on grazing rays, and its int32 holds',
    'coordinates below 32,768 (the walk refuses maps over 16,382 cells a side). First map size, in `npm run bench`\'s',
    'precision runs, at which each method draws a texture column a texel off (|u − u_dda| × 64 ≥ 1), a wall a pixel',
    'too tall or short at 1080 rows, or a ray in the wrong cell:',
    '',
    ...labels.map((l) => `- ${say(l)}.`),
  ].join('\n');
}

/** docs/bench.md's side-by-side section: Chromium's frame stages, page frames
 *  and cljs/JS ratio beside `engine`'s (`e`, from bench/run.js's otherEngine). */
function enginesSection(r, engine, e) {
  const name = engine[0].toUpperCase() + engine.slice(1);
  const both = (a, b, f = ms) => `${f(a)} / ${f(b)}`;
  const ratio = (a, b) => (a && b ? num(b / a) : '–');
  const out = [`## Chromium and ${name}`,
    `The frame stages, the page's frame and the plain-JavaScript comparison again in ${e.browser} (headless, ` +
    `same machine, run after the Chromium stages; ${m(r).chromium} above). Each cell: Chromium / ${name}, ms per frame, ` +
    `medians; "${name} ÷ Chromium" compares the totals. ${name}'s performance.now resolution here: ` +
    `${num(e.page.timer_resolution_ms, 3)} ms (Chromium's: ${num(r.page.timer_resolution_ms, 3)} ms; the bench's ` +
    `${name} profile turns off the 1 ms clamp it puts on pages that are not cross-origin isolated).`];
  const modes = [...new Set(e.frames.map((f) => f.mode || 'flat'))];
  for (const mode of modes) {
    const rows = e.frames.filter((f) => (f.mode || 'flat') === mode).map((f) => {
      const c = r.frames.find((x) => x.width === f.width && (x.mode || 'flat') === mode);
      return [f.width, ...[...FRAME_STAGES, 'total'].map((s) => both(c && c.stages[s] && c.stages[s].median, f.stages[s] && f.stages[s].median)),
              ratio(c && c.stages.total.median, f.stages.total.median)];
    });
    out.push(`### ${mode}, Chromium / ${name}`,
             table(['columns × 1080', ...FRAME_STAGES.map((s) => STAGE_NAMES[s]), 'total', `${name} ÷ Chromium`], rows));
  }
  const fhd = (fr, mode) => fr.find((f) => f.width === 1920 && (f.mode || 'flat') === mode);
  const pfl = (pf, textured) => (pf || []).find((f) => f.textured === textured);
  const targets = [
    ['1920×1080 frame, flat', FULL_HD_TARGET_MS, fhd(r.frames, 'flat'), fhd(e.frames, 'flat'), (f) => f.stages.total.median],
    ['1920×1080 frame, textured', TEXTURED_TARGET_MS, fhd(r.frames, 'textured'), fhd(e.frames, 'textured'), (f) => f.stages.total.median],
    ['the page (1024×512, 512 rays), flat', PAGE_TARGET_MS, pfl(r.page_frames, false), pfl(e.page_frames, false), (f) => f.ms.median],
  ].filter(([, , c, f]) => c && f);
  out.push(`### Targets in both`,
    table(['target', 'Chromium', name, `${name}: result`],
          targets.map(([label, goal, c, f, v]) => [`${label}, ≤ ${goal} ms`, `${ms(v(c))} ms`, `${ms(v(f))} ms`, target(v(f), goal, 'lower')])));
  if (e.page_frames && e.page_frames.length) {
    out.push(`### The page, Chromium / ${name}`,
      'The built page at 1024×512, 512 rays, DDA, fan, fog on, turning (as in *The page* below): the whole ' +
      '`requestAnimationFrame` callback, median (q1–q3), and the frames drawn per second.',
      table(['view', 'ms a frame, Chromium', `ms a frame, ${name}`, 'fps, Chromium', `fps, ${name}`],
            e.page_frames.map((f) => {
              const c = pfl(r.page_frames, f.textured);
              return [f.label, c ? `${ms(c.ms.median)} (${ms(c.ms.q1)}–${ms(c.ms.q3)})` : '–',
                      `${ms(f.ms.median)} (${ms(f.ms.q1)}–${ms(f.ms.q3)})`, c ? num(c.fps, 1) : '–', num(f.fps, 1)];
            })));
  }
  if (e.plain_js) {
    const pj = e.plain_js, cj = r.plain_js;
    out.push(`### Plain JavaScript DDA, Chromium / ${name}`,
      table(['loop', 'ns/ray, Chromium', `ns/ray, ${name}`],
            [['plain JS', num(cj.js_ns_per_ray.median, 1), num(pj.js_ns_per_ray.median, 1)],
             ['cljs, cast loop', num(cj.cljs_cast_ns_per_ray.median, 1), num(pj.cljs_cast_ns_per_ray.median, 1)],
             ['cljs ÷ JS speed (cast loop)', num(cj.ratio_cast), num(pj.ratio_cast)]]),
      `${name}: same results as the cljs DDA, max length difference ${pj.check.max_diff}, ${pj.check.cell_mismatch} cell mismatches.`);
  }
  return out;
}

const m = (r) => r.machine;

const PAGE_PARALLEL_TARGET_MS = 2.5;  // the page, 1024x512, 512 rays, textured: cast start to image put
const PAGE_MAIN_TARGET_MS = 1.0;      // the main thread's share of that frame

/** The frames-in-parallel figures (raycaster.parallel), beside their one-thread values. */
function parallelSection(r, p) {
  const P = r.parallel;
  const threads = Object.keys(P.sizes[0].threads);
  const size = (w, mode) => P.sizes.find((s) => s.width === w && s.mode === mode);
  p('## Frames in parallel', '',
    `Measured ${P.date ? `on ${P.date} ` : ''}${P.git && P.git.commit ? `(commit \`${P.git.commit.slice(0, 12)}\`) ` : ''}` +
    `on ${P.cores} cores (navigator.hardwareConcurrency ${P.hardware_concurrency}); load average ` +
    `${P.load_average_at_start.join(', ')} at the start of this stage, ${P.load_average_at_end.join(', ')} at its end ` +
    '(other processes share the cores: the speedups are what this machine gave, not what two idle cores give). ' +
    'Whole frames in the built page by `raycaster.parallel/bench_frames`: courtyard, DDA, plane, a ray per column, ' +
    'no fog, turning; timed from the start of the cast to the image put (a 1-pixel `getImageData` waits for it); ' +
    '1 thread is the page drawing alone (the fallback), more threads a fresh pool of workers, strips transferred; ' +
    `${P.frames} frames a run, after ${P.warm} not counted (a fresh worker's code is not yet optimised).`, '',
    table(['size', 'walls, floor', ...threads.map((t) => `${t} thread${t === '1' ? '' : 's'}, ms`),
           ...threads.filter((t) => t !== '1').map((t) => `speedup, ${t}`),
           `drawing, ms (${threads.join(' / ')} threads)`, 'main thread, ms (most threads)'],
          P.sizes.map((s) => [`${s.width}×${s.height}`, s.mode, ...threads.map((t) => spread(s.threads[t].ms)),
                              ...threads.filter((t) => t !== '1').map((t) => num(s.threads[t].speedup)),
                              threads.map((t) => (s.threads[t].draw_ms ? ms(s.threads[t].draw_ms.median) : '–')).join(' / '),
                              ms(s.threads[threads[threads.length - 1]].main_ms.median)])),
    'The drawing column separates the work from the waiting: alone, the whole frame\'s drawing; with workers, ' +
    'the slowest strip\'s, timed inside its worker (`raycaster.worker` sends it with the strip).',
    '![frames by threads](charts/parallel.svg)');
  const tex = size(1920, 'textured'), flat = size(1920, 'flat');
  const best = (s) => threads.reduce((b, t) => (s.threads[t].ms.median < s.threads[b].ms.median ? t : b), '1');
  const rows = [];
  if (tex) {
    const b = best(tex);
    rows.push([`1920×1080, textured, ≤ ${TEXTURED_TARGET_MS} ms`, `${ms(tex.threads[b].ms.median)} ms (${b} thread${b === '1' ? '' : 's'})`,
               `${ms(tex.threads['1'].ms.median)} ms`, target(tex.threads[b].ms.median, TEXTURED_TARGET_MS, 'lower')]);
  }
  if (flat) {
    const b = best(flat);
    rows.push([`1920×1080, flat, ≤ ${FULL_HD_TARGET_MS} ms`, `${ms(flat.threads[b].ms.median)} ms (${b} thread${b === '1' ? '' : 's'})`,
               `${ms(flat.threads['1'].ms.median)} ms`, target(flat.threads[b].ms.median, FULL_HD_TARGET_MS, 'lower')]);
  }
  const one = P.page.find((x) => x.threads === 1), many = P.page.find((x) => x.threads > 1) || P.page[P.page.length - 1];
  rows.push([`the page, 1024×512, 512 rays, textured: cast to put ≤ ${PAGE_PARALLEL_TARGET_MS} ms`,
             `${ms(many.latency_ms.median)} ms (${many.threads} thread${many.threads === 1 ? '' : 's'})`,
             `${ms(one.latency_ms.median)} ms`, target(many.latency_ms.median, PAGE_PARALLEL_TARGET_MS, 'lower')]);
  rows.push([`the page: the main thread's share ≤ ${PAGE_MAIN_TARGET_MS} ms`, `${ms(many.main_ms.median)} ms`,
             `${ms(one.main_ms.median)} ms (it does everything)`, target(many.main_ms.median, PAGE_MAIN_TARGET_MS, 'lower')]);
  const autoMany = P.auto.find((x) => x.threads > 1) || P.auto[P.auto.length - 1];
  const autoOne = P.auto.find((x) => x.threads === 1);
  rows.push(['the page at ratio 3 (3072×1536), scale=auto: 60 fps',
             `${num(autoMany.fps, 1)} fps at ${autoMany.scale} % (${autoMany.canvas.join('×')})`,
             autoOne ? `${num(autoOne.fps, 1)} fps at ${autoOne.scale} %` : '–',
             autoMany.fps >= 58 ? 'met (counted as met from 58 fps: frames of a 60 Hz display over 3 s)' : 'missed']);
  p('### Targets', '', table(['target', 'with workers', 'one thread, same run', 'result'], rows),
    'The page\'s main-thread share is the callback that casts and posts the frame (input, cast, meter, HUD, URL) ' +
    'plus putting the strips and the minimap; alone, the whole callback.');
  p('### The page at device pixel ratios 1–3', '',
    table(['ratio', 'canvas', 'scale', 'threads', 'cast to put, ms', 'main thread, ms', 'fps', 'HUD'],
          [...P.dpr, ...P.auto].map((x) => [x.dpr, x.canvas.join('×'), `${x.scale} %${x.fragment.includes('scale=auto') ? ' (auto)' : ''}`,
                                            x.threads, spread(x.latency_ms), ms(x.main_ms.median), num(x.fps, 1),
                                            `\`${x.hud.split('\n')[0]}\``])));
  const B = P.blit;
  p('### How the strips reach the canvas', '',
    `1920×1080, textured, 2 workers, on a cross-origin isolated page (${B.isolated ? 'isolated' : 'NOT isolated: shared fell back to transfer'}): ` +
    'transferred per-strip buffers put without a copy, against one SharedArrayBuffer whose strips are copied into ImageData first ' +
    '(`putImageData` takes no shared memory). OffscreenCanvas in the workers was not measured.', '',
    table(['blit', 'frame, ms', 'main thread, ms'],
          ['transfer', 'shared'].map((k) => [`${k}${B[k].used !== k ? ` (ran as ${B[k].used})` : ''}`, spread(B[k].ms), spread(B[k].main_ms)])));
}

/** The README's lines on frames in parallel (empty without those figures). */
function parallelLines(r) {
  const P = r.parallel;
  if (!P) return [];
  const threads = Object.keys(P.sizes[0].threads);
  const at = (w, mode) => P.sizes.find((s) => s.width === w && s.mode === mode);
  const out = [];
  for (const [mode, goal] of [['textured', TEXTURED_TARGET_MS], ['flat', FULL_HD_TARGET_MS]]) {
    const s = at(1920, mode);
    if (!s) continue;
    const line = threads.filter((t) => t !== '1').map((t) => `${t} threads ${ms(s.threads[t].ms.median)} ms`).join(', ');
    const b = threads.reduce((x, t) => (s.threads[t].ms.median < s.threads[x].ms.median ? t : x), '1');
    out.push(`- In parallel (workers, ${P.cores} cores, ${P.date ? `${P.date.slice(0, 16).replace('T', ' ')} UTC, ` : ''}load average ${P.load_average_at_start[0]}), 1920×1080 ${mode}, the whole frame: ` +
             `1 thread ${ms(s.threads['1'].ms.median)} ms, ${line}; target ${goal} ms ${target(s.threads[b].ms.median, goal, 'lower')}.`);
  }
  const one = P.page.find((x) => x.threads === 1), many = P.page.find((x) => x.threads > 1) || P.page[P.page.length - 1];
  out.push(`- The page (1024×512, 512 rays, textured), cast to image put: **${ms(many.latency_ms.median)} ms** with ${many.threads} threads ` +
           `(alone ${ms(one.latency_ms.median)} ms), target ${PAGE_PARALLEL_TARGET_MS} ms ${target(many.latency_ms.median, PAGE_PARALLEL_TARGET_MS, 'lower')}; ` +
           `the main thread's share ${ms(many.main_ms.median)} ms, target ${PAGE_MAIN_TARGET_MS} ms ${target(many.main_ms.median, PAGE_MAIN_TARGET_MS, 'lower')}.`);
  const auto = P.auto.find((x) => x.threads > 1) || P.auto[P.auto.length - 1];
  out.push(`- At device pixel ratio 3 with scale=auto: ${num(auto.fps, 1)} fps, settled at ${auto.scale} % (${auto.canvas.join('×')}).`);
  return out;
}

function markdown(r) {
  const h = headline(r);
  const m = r.machine;
  const out = [];
  const p = (...xs) => { for (const x of xs) out.push(x, ''); };
  p('# Benchmark', '',
    '<!-- generated by `npm run bench` (bench/run.js) from bench/results/latest.json; do not edit by hand -->',
    `Generated by \`npm run bench\` from [bench/results/latest.json](../bench/results/latest.json) on ${r.date}, ` +
    `commit \`${(r.git.commit || 'unknown').slice(0, 12)}\`${r.git.dirty ? ' (src/ had uncommitted changes)' : ''}; ` +
    `the whole run took ${r.wall_time_s} s.`);

  p('## Machine', '',
    table(['', ''], [['CPU', `${m.cpu}, ${m.cores} logical cores`], ['memory', `${m.memory_gb} GiB`],
                     ['OS', m.os], ['Node', m.node], ['browser', `${m.chromium} (headless, --disable-gpu)`],
                     ['timer', `performance.now resolution ${num(r.page.timer_resolution_ms, 3)} ms observed` +
                               `${r.page.cross_origin_isolated ? ' (cross-origin isolated)' : ''}`],
                     ...(m.load_average_at_start ? [['load average (1, 5, 15 min)',
                       `${m.load_average_at_start.join(', ')} at start, ${m.load_average_at_end.join(', ')} at end`]] : [])]));

  const fps = fullHd(r);
  const tex = fullHd(r, 'textured');
  const pf = pageFlat(r);
  p('## Targets', '',
    table(['target', 'measured', 'result'], [
      [`1920×1080 frame, flat, ≤ ${FULL_HD_TARGET_MS} ms (median)`, `${ms(fps.stages.total.median)} ms`,
       target(fps.stages.total.median, FULL_HD_TARGET_MS, 'lower')],
      ...(tex ? [[`1920×1080 frame, textured walls, floor and ceiling, ≤ ${TEXTURED_TARGET_MS} ms`, `${ms(tex.stages.total.median)} ms`,
                  target(tex.stages.total.median, TEXTURED_TARGET_MS, 'lower')]] : []),
      ...(pf ? [[`the page, 1024×512, 512 rays, minimap, flat, ≤ ${PAGE_TARGET_MS} ms a frame (whole callback)`,
                 `${ms(pf.ms.median)} ms`, target(pf.ms.median, PAGE_TARGET_MS, 'lower')]] : []),
      ...(passCases(r).length ? [(() => {
        const cs = passCases(r);
        const met = cs.filter((c) => c.worst <= FLOOR_RATIO_TARGET);
        const worst = cs.reduce((a, c) => (c.worst > a.worst ? c : a));
        return [`the textured frame and each of its pixel passes ≤ ${FLOOR_RATIO_TARGET} × the plainest loop over the same pixels ` +
                `(${cs.length} styles and sizes, *The frame at one core's floor*)`,
                `met in ${met.length} of ${cs.length}; worst ${num(worst.worst, 2)} (${worst.width}×${worst.height} ${worst.mode})`,
                met.length === cs.length ? 'met' : 'missed'];
      })()] : []),
      [`cljs dda ≥ ${JS_RATIO_TARGET} × plain JS speed`, num(r.plain_js.ratio_cast),
       target(r.plain_js.ratio_cast, JS_RATIO_TARGET, 'higher')],
      ['no allocation per ray (cast and draw loops)', `${num(r.allocation.stages.frame.bytes_per_ray, 1)} B/ray`,
       r.allocation.stages.frame.bytes_per_ray < 1 ? 'met' : 'missed'],
    ]));

  const views = r.page.views;
  const maps = [...new Set(views.map((v) => `${v.map} (${v.width}×${v.height})`))];
  p('## Method', '',
    `- Scenes: the built-in maps and a seeded random 32×32 map: ${maps.join(', ')}; ` +
    `${r.page.poses_per_scene} seeded camera poses per map (in empty cells, random angle), FOV ${r.page.fov}°, ` +
    `${r.page.rays_per_view} rays per pose, ${views.length * r.page.rays_per_view} rays per pass.`,
    '- Cost: `raycaster.camera/cast-view!` (aim plus cast, the real hot path) into a reused `ray-buffer`, ' +
    `timed with performance.now around repeated passes over every pose; after ${warmUpText(r)}, ` +
    `each sample lasts at least ${r.config.costMinMs} ms, ${r.config.costSamples} samples; median and min–max. ` +
    'ns per step divides by the sum of the `steps` field.',
    '- Accuracy: the same directions (read from the buffer after aiming) cast by `raycaster.exact/cast-exact`. ' +
    'Distance = length × the projection\'s corr factor, for both. Wrong cell = a different hit/miss or cell. ' +
    'Column-height error = |1080/d − 1080/d_exact| px (`raycaster.render.meter/column-height`), over rays both hit.',
    `- Frames: ${r.config.frameSamples} samples per width, each drawing every pose once (or more to last ` +
    `${r.config.frameMinMs} ms); each stage timed per frame and averaged over the sample. Blit = ` +
    '`putImageData` of the framebuffer\'s ImageData onto a canvas of the same size, then `getImageData` of ' +
    'one pixel, which cannot return before the put is done; with the GPU disabled this is a software canvas, ' +
    'so it includes no compositing or display.',
    '- Allocation: the Chrome DevTools Protocol sampling heap profiler (`HeapProfiler.startSampling`, ' +
    `sampling interval ${r.allocation.sampling_interval_bytes} bytes, objects later collected by minor and major ` +
    `GC included) around ${r.allocation.frames} frames of one stage at 1920×1080 on warmed-up buffers, ` +
    'minus the same harness running no stage. The advanced build mangles names, so this measures around ' +
    'the calls rather than by function.',
    '- Noise: 2 cores, one run, medians of few samples, and other work may share the machine (see the load ' +
    'average above); differences below ~10–20 % are not meaningful, and min–max spreads are wide.');

  // cost
  const variants = [...new Set(r.cost.map((c) => c.label))];
  const projections = (r.page && r.page.projections) || ['fan', 'plane', 'fisheye'];
  const cost = (l, pj) => r.cost.find((c) => c.label === l && c.projection === pj);
  p('## Cost', '', 'ns per ray, median (min–max) of the samples; M rays/s and ns per grid step from the median; ' +
    'warm-up: the untimed rounds each figure ran first, per projection (a * marks one that had not settled when ' +
    `the rounds ran out); a spread (max − min over the median) wider than ${pct(WIDE_SPREAD)} is marked ⚠.`, '',
    table(['method', ...projections.map((pj) => `${pj} ns/ray`), 'warm-up rounds', 'plane M rays/s', 'plane steps/ray',
           'plane ns/step'],
          variants.map((l) => [l, ...projections.map((pj) => costCell(cost(l, pj))),
                               projections.map((pj) => warmUpRounds(cost(l, pj).warm_up)).join(' / '),
                               num(cost(l, 'plane').rays_per_s / 1e6), num(cost(l, 'plane').steps / cost(l, 'plane').rays, 1),
                               num(cost(l, 'plane').ns_per_step.median, 2)])));

  // accuracy
  const acc = (l, pj) => r.accuracy.find((a) => a.label === l && a.projection === pj);
  p('## Accuracy', '', `Against the exact reference, ${acc(variants[0], 'plane').rays} rays per projection. ` +
    'Errors in map units; "max (right cell)" leaves out rays that hit the wrong cell.', '');
  for (const pj of projections) {
    p(`### ${pj}`, '',
      table(['method', 'max error', 'mean error', 'max (right cell)', 'wrong cell', 'worst column px', 'mean column px',
             'max texel error', 'mean texel error'],
            variants.map((l) => { const a = acc(l, pj);
              return [l, num(a.max_error), num(a.mean_error), num(a.max_error_right_cell), pct(a.wrong_cell_share),
                      num(a.max_column_px), num(a.mean_column_px), num(a.max_texel_error), num(a.mean_texel_error)]; })));
  }
  p('![speed against accuracy](charts/speed-accuracy.svg)');

  // texels
  p('## Texture coordinates', '',
    'A wall texture is 64 texels a cell, and its column comes from where the ray hit the face ' +
    '(`raycaster.render.texture/face-u`): |u − u_exact| × 64 is how many texel columns off a method draws, over the ' +
    'rays that hit the right cell (plane projection, the fixed scenes). A march stops up to a step inside the ' +
    'wall, so on faces seen at a slant it reads texels further along: the walls smear and swim as you move.',
    '![texel error against cost](charts/texel-error.svg)',
    'The same grazing view (bench/grazing.txt, a corridor seen almost along its walls, 480×240, plane, ' +
    'textured), rendered by `npm run render` once per method:',
    table(GRAZING_LABELS, [GRAZING_LABELS.map((l) => `![${l}](charts/${grazingFile(l)})`)]),
    '`npm run --silent render -- --map bench/grazing.txt --pos 1.5,2.5 --angle 4 --fov 66 --projection plane ' +
    '--width 480 --height 240 --method march --step 0.5 --out grazing.png` gives the last one.');

  // error vs length
  const bins = LENGTH_BINS.slice(0, -1).map((lo, i) => [lo, LENGTH_BINS[i + 1]]);
  const used = bins.filter(([lo, hi]) => r.error_vs_length[0].rays.some(([l]) => l >= lo && l < hi));
  p('## Error against ray length', '',
    `${r.error_vs_length[0].rays.length} rays in an empty, walled 600×600 map, each aimed at the west wall from a ` +
    'length drawn log-uniformly in [1, 560]; max |length − exact length| per bin. On the chart a zero error is ' +
    `drawn at ${ERROR_FLOOR} (log axis).`, '',
    table(['method', ...used.map(([lo, hi]) => `[${lo}, ${hi})`), 'wrong cell'],
          r.error_vs_length.map((mth) => [mth.label, ...used.map(([lo, hi]) => {
            const e = mth.rays.filter(([l]) => l >= lo && l < hi).map(([, x]) => x);
            return num(Math.max(...e));
          }), pct(mth.rays.filter((x) => x[2]).length / mth.rays.length)])),
    '![error against length](charts/error-vs-length.svg)');

  // straightness
  const fovs = [...new Set(r.straightness.map((s) => s.fov))];
  const st = (pj, f) => r.straightness.find((s) => s.projection === pj && s.fov === f);
  p('## Projection geometry', '',
    'A straight wall 3.25 cells away, the view turned 25° from its normal, 1920 columns × 1080 rows (DDA): ' +
    'the top edge y = (1080 − 1080/d)/2 of every column that hits the wall, and its largest distance in pixels ' +
    'from the least-squares line through those points (and from the chord between the end columns).', '',
    table(['FOV', ...projections.map((pj) => `${pj} px (chord)`)],
          fovs.map((f) => [`${f}°`, ...projections.map((pj) => `${num(st(pj, f).fit_px)} (${num(st(pj, f).chord_px)})`)])),
    '![wall straightness](charts/straightness.svg)');

  // frames
  const modes = [...new Set(r.frames.map((f) => f.mode || 'flat'))];
  p('## Frame time', '', 'ms per frame, median over samples; total with min–max. One ray per column, DDA, plane, no fog. ' +
    '*Flat*: today\'s picture, flat wall colours over the flat floor and ceiling gradients; its walls pass paints ' +
    'whole rows (background included, copied with `copyWithin`), so its floor+ceiling stage is empty. *Textured*: ' +
    'textured walls (column by column) and floor and ceiling cast per pixel (row pairs). *Columns* is ' +
    '`prepare-columns!`: per column the wall\'s rows, texture column and fog; per row the background.');
  for (const mode of modes) {
    const fr = r.frames.filter((f) => (f.mode || 'flat') === mode);
    p(`### ${mode}`, '',
      table(['columns × 1080', ...FRAME_STAGES.map((s) => STAGE_NAMES[s]), 'total'],
            fr.map((f) => [f.width, ...FRAME_STAGES.map((s) => ms(f.stages[s] && f.stages[s].median)), spread(f.stages.total, ms)])),
      'ns per pixel (stage time ÷ columns × 1080):', '',
      table(['columns × 1080', ...FRAME_STAGES.map((s) => STAGE_NAMES[s]), 'total'],
            fr.map((f) => [f.width, ...[...FRAME_STAGES, 'total'].map((s) => num(f.stages[s] && f.stages[s].median * 1e6 / (f.width * f.height), 3))])));
  }
  p(`Full HD (1920×1080), flat: ${ms(fps.stages.total.median)} ms against the ${FULL_HD_TARGET_MS} ms target, ` +
    `${target(fps.stages.total.median, FULL_HD_TARGET_MS, 'lower')}` +
    (tex ? `; textured: ${ms(tex.stages.total.median)} ms against ${TEXTURED_TARGET_MS} ms, ${target(tex.stages.total.median, TEXTURED_TARGET_MS, 'lower')}.` : '.'),
    '![frame stages](charts/frame-stages.svg)');

  // the same frames in the other engines
  for (const [engine, e] of Object.entries(r.engines || {})) p(...enginesSection(r, engine, e));

  // the page
  if (r.page_frames && r.page_frames.length) {
    p('## The page', '',
      'The built page (resources/public) in its own tab of the same browser, 1024×512 canvas, 512 rays, DDA, fan, ' +
      'fog on, minimap, turning all the while: the duration of each whole `requestAnimationFrame` callback ' +
      '(input, cast, meter, drawing, `putImageData`, controls, HUD; `raycaster.main/frame_times`), median and ' +
      'quartiles over the frames; fps from the frames drawn in the window.', '',
      table(['view', 'frames', 'fps', 'ms a frame, median (q1–q3)', 'max'],
            r.page_frames.map((f) => [f.label, f.frames, num(f.fps, 1),
                                      `${ms(f.ms.median)} (${ms(f.ms.q1)}–${ms(f.ms.q3)})`, ms(f.ms.max)])),
      pf ? `Flat, the seed demo's own work: ${ms(pf.ms.median)} ms against the ${PAGE_TARGET_MS} ms target, ` +
           `${target(pf.ms.median, PAGE_TARGET_MS, 'lower')}.` : '');
  }

  // things and doors
  if (r.things) {
    const t = r.things;
    p('## Things and doors', '',
      `The built-in map ${t.map} (${t.things_on_map} things, ${t.doors_on_map} doors) at ${t.width}×${t.height}, ` +
      `one ray per column, DDA, ${t.projection} projection, the page's settings with textured walls, floor and ceiling, ` +
      `drawn through the frame plan on the main thread, at pos ${t.pose.pos.join(', ')}, angle ${t.pose.angle}°, ` +
      `FOV ${t.pose.fov}°: ${t.things_in_view} things and ${t.doors_in_view} doors in view, against the same view ` +
      'of the map with its things and doors replaced by empty cells (`raycaster.bench/things-cost`; ' +
      'the doors closed: their leaves drawn). Alternating rounds; the ratio is the median of ' +
      'the rounds\' ratios.', '',
      table(['frame', 'ms (median)', 'min–max'],
            [['bare', ms(t.bare_ms.median), `${ms(t.bare_ms.min)}–${ms(t.bare_ms.max)}`],
             ...(t.doors_ms ? [['doors only (things removed)', ms(t.doors_ms.median), `${ms(t.doors_ms.min)}–${ms(t.doors_ms.max)}`]] : []),
             ['things and doors', ms(t.things_ms.median), `${ms(t.things_ms.min)}–${ms(t.things_ms.max)}`]]), '',
      `Ratio ${num(t.ratio, 3)} (rounds ${num(Math.min(...t.ratios), 3)}–${num(Math.max(...t.ratios), 3)}); ` +
      `target ≤ ${t.target}: ${t.ratio <= t.target ? 'met' : 'missed'}.` +
      (t.sprite_ratio ? ` Against the doors alone (the sprite pass's share): ${num(t.sprite_ratio, 3)}.` : ''));
  }

  // big maps
  if (r.big_maps && r.big_maps.length) {
    p('## Big open maps', '',
      `An empty square room, walls all round, the camera in its middle, ${r.big_maps[0].rays} fan rays, DDA. ` +
      'Fog off: every ray walks to the far wall, so the cost grows with the map; ns per crossed cell says what ' +
      'each cell costs. Fog on: rays stop where the fog is complete (`raycaster.state/max-distance`, ' +
      `${num(r.big_maps[0].fog_on.max_distance, 1)} map units at FOV ${r.page.fov}°), nothing past it being visible.`, '',
      table(['map', 'fog off: ms a frame', 'cells a ray', 'ns a cell', 'fog on: ms a frame', 'cells a ray'],
            r.big_maps.map((b) => [`${b.size}×${b.size}`, ms(b.fog_off.ms_per_frame.median), num(b.fog_off.steps_per_ray, 0),
                                   num(b.fog_off.ns_per_step, 2), num(b.fog_on.ms_per_frame.median, 3), num(b.fog_on.steps_per_ray, 1)])));
  }

  // plain js
  const pj = r.plain_js;
  p('## Plain JavaScript DDA', '',
    '`bench/page/plain-dda.js`, a hand-written DDA (typed arrays in and out, same start-cell and length rules), ' +
    `on the same directions and tiles (plane projection, every pose, ${pj.rays} rays). ` +
    `Same results: max length difference ${pj.check.max_diff} (must be ≤ 1e-12), ${pj.check.cell_mismatch} cell mismatches.`, '',
    table(['loop', 'ns/ray median (min–max)', 'warm-up rounds', 'JS speed ÷ this'], [
      ['plain JS', spread(pj.js_ns_per_ray, (x) => num(x, 1)), warmUpRounds(pj.warm_up && pj.warm_up.js), '1'],
      ['cljs, cast loop (`raycaster.cast/cast-all!`: the registry entry\'s loop over the rays, the walk inlined; `cast-view!` without aiming)', spread(pj.cljs_cast_ns_per_ray, (x) => num(x, 1)), warmUpRounds(pj.warm_up && pj.warm_up.cljs_cast), num(pj.ratio_cast)],
      ['cljs, `cast-view!` (aiming included)', spread(pj.cljs_view_ns_per_ray, (x) => num(x, 1)), warmUpRounds(pj.warm_up && pj.warm_up.cljs_view), num(pj.ratio_view)],
    ]),
    `Ratio cljs ÷ JS speed (cast loop): ${num(pj.ratio_cast)}, the median of the samples' own ratios (a sample times both loops back to back; per-sample ${num(pj.ratio_cast_spread.min)}–` +
    `${num(pj.ratio_cast_spread.max)}); target ${JS_RATIO_TARGET}: ${target(pj.ratio_cast, JS_RATIO_TARGET, 'higher')}.`);

  // the step recorder
  if (r.recorder) {
    p('## The step recorder', '',
      'The explain mode records a ray\'s steps through the renderer\'s own walks: `defwalk` ' +
      '(src/raycaster/cast.clj) compiles each walk twice from one source, once with its `rec!` forms removed ' +
      '(what `cast-all!` and `cast-into!` run: the recorder off costs no instruction) and once writing each step ' +
      'into a reused StepBuffer (`cast-traced!`). Plane projection, every pose, sampled interleaved; ' +
      '"off ÷ renderer" compares the per-ray loop with the renderer\'s loop over the same walks.', '',
      table(['method', 'renderer `cast-all!` ns/ray', 'recorder off (`cast-into!`) ns/ray', 'recorder on (`cast-traced!`) ns/ray',
             'off ÷ renderer', 'on ÷ off', 'rays differing'],
            r.recorder.map((x) => [x.method + (x.step ? ` ${x.step}` : ''),
                                   spread(x.renderer_ns_per_ray, (v) => num(v, 1)), spread(x.off_ns_per_ray, (v) => num(v, 1)),
                                   spread(x.on_ns_per_ray, (v) => num(v, 1)), num(x.off_over_renderer), num(x.on_over_off),
                                   x.mismatched_rays])));
  }

  // precision
  if (r.precision) {
    const labels = [...new Set(r.precision.map((x) => x.label))];
    const kinds = [...new Set(r.precision.map((x) => x.kind))];
    p('## How much precision a scene needs', '',
      `${r.precision[0].rays || ''} rays per scene from a camera near the far corner of maps ${[...new Set(r.precision.map((x) => x.size))].join(', ')} ` +
      'cells across: open rooms (n × min(n, 256) cells, walls all round, 1 % pillars, rays over the quarter towards the ' +
      'origin) and corridors (n × 3, rays along them at slopes 10^-k), against the DDA (every cell decision exact, ' +
      'lengths within 1e-15 relative: the stability suite\'s guarantee, and far cheaper than the rational walk over ' +
      '65,536 cells). Wrong cell: a different hit, miss or cell; max length error (map units), texel error ' +
      '(|u − u_dda| × 64) and column error (wall height at 1080 rows, pixels) over the rays in the right cell; ns per ' +
      'ray of `cast-all!` on the same rays (best sample). A method whose limits refuse a scene says so.', '',
      precisionParagraph(r), '');
    for (const kind of kinds) {
      p(`### ${kind}`, '',
        table(['method', 'size', 'wrong cell', 'max length error', 'max texel error', 'max column px', 'ns/ray'],
              labels.flatMap((l) => r.precision.filter((x) => x.kind === kind && x.label === l).map((x) => (x.refused
                ? [l, x.size, `refused: ${x.refused}`, '', '', '', '']
                : [l, x.size, pct(x.wrong_cell_share), num(x.max_length_error), num(x.max_texel_error),
                   num(x.max_column_px), num(x.ns_per_ray, 1)])))));
    }
    p('![precision against map size](charts/precision.svg)');
  }
  if (r.parallel) parallelSection(r, p);
  if (r.durations || r.floor_loop) durationsSection(r, p);

  // allocation
  const al = r.allocation;
  const names = { cast: '`cast-view!`', background: '`prepare-columns!` + `draw-floor!` (flat)',
                  walls: '`draw-walls!` (flat)', textured: 'columns, floor and walls, textured',
                  minimap: '`draw-minimap!`', frame: 'the flat frame (cast, columns, floor, walls, minimap)',
                  js: 'plain JS DDA (640-ray views)' };
  if (r.faces) {
    const fc = r.faces;
    p('## faces: an exact picture from fewer walks', '',
      `\`faces\` beside \`dda\` frame by frame (\`node bench/faces_compare.js\`, run by \`npm run bench\`: one Node ` +
      `${fc.node} process, ${fc.poses} seeded poses a map, ${fc.rounds} rounds of ${fc.reps} frames, ${fc.clock} time, ` +
      `${fc.projection} projection, FOV ${fc.fov}; medians). Every frame's rays must equal dda's in every slot. ` +
      'Targets: at 1024 and 1920 columns at most half of dda\'s cast time on each built-in map, at most dda\'s on every map.', '',
      '![faces against dda](charts/faces.svg)', '',
      table(['map', 'columns', 'walks/frame (max)', 'dda ms/frame', 'faces ms/frame', 'faces/dda', 'frames that differ'],
            fc.rows.map((x) => [x.map, x.columns, `${num(x.walks, 1)} (${x.walks_max})`, num(x.dda_ms, 3),
                                num(x.faces_ms, 3), num(x.ratio, 2), x.differing_frames])));
  }
  if (r.before_after) {
    const { walk: w, frame: f } = r.before_after;
    p('## Before and after: the registry, the per-pixel work', '',
      `The casting walks of commit ${w.before} (one namespace, a \`case\` on the method per ray) against this tree's ` +
      `registry walks (${w.after}), and the frame stages of commit ${f.before}'s renderer (before the fog tables and the ` +
      `walls' runs of one texel row) against this tree's, each in one ` +
      `Node ${w.node} process (\`node bench/walk_compare.js\`, \`node bench/frame_compare.js\`, run by \`npm run bench\`): ` +
      `the same rays, alternating rounds, ${w.clock === 'cpu' ? 'CPU' : 'wall'} time; the median over rounds, and the ` +
      'median of the per-round ratios new / old (1 = the same speed). The results must agree: rays that differ, pixels that differ.', '',
      table(['walk', 'old ns/ray', 'new ns/ray', 'new / old', 'rays that differ'],
            w.methods.map((m) => [m.method, num(m['old-ns'], 1), num(m['new-ns'], 1), num(m.ratio, 3), m['differing-rays']])), '',
      `${w.views} views of ${w.rays} rays, ${w.reps} passes a round, ${w.rounds} rounds.`, '',
      table(['frame', 'stage', 'old ms', 'new ms', 'new / old'],
            Object.entries(f.modes).flatMap(([mode, md]) => Object.entries(md.stages).map(([stage, st]) =>
              [mode, stage, num(st['old-ms'], 3), num(st['new-ms'], 3), num(st.ratio, 3)]))), '',
      `${f.width}×${f.height}, ${f.views} views × ${f.reps} reps, ${f.rounds} rounds; pixels that differ: ` +
      `${Object.entries(f.modes).map(([mode, md]) => `${mode} ${md['differing-pixels']}`).join(', ')}.`);
  }
  p('## Allocation', '', `Bytes allocated at ${al.width}×${al.height}, sampling heap profiler estimate, ` +
    `harness baseline (${Math.round(al.baseline_bytes)} B per run) subtracted.`, '',
    table(['stage', 'bytes per frame', 'bytes per ray'],
          Object.entries(al.stages).map(([k, v]) => [names[k] || k, Math.round(v.bytes_per_frame),
                                                      v.bytes_per_ray === null ? '–' : num(v.bytes_per_ray, 1)])),
    'Nearly all of it is short-lived (the profiler sees none of it when objects collected by GC are left out): ' +
    'boxed doubles (HeapNumbers) made by optimised V8 code. The plain JavaScript DDA allocates at a similar rate ' +
    'per ray in the same harness, so the figure says how often the engine boxes a double, not that the cljs ' +
    'code builds data per ray; the floor+ceiling and minimap stages allocate per frame (style maps, destructuring). ' +
    'docs/allocation.md (probes in bench/alloc/) shows that the same plain JS loop allocates nothing once optimised in ' +
    'Node or on a blank Chromium page, and one HeapNumber per step on this page even for those rays: the boxing ' +
    'comes from the optimised code built in this page\'s context, not from the loop\'s source.');
  return out.join('\n').replace(/\n{3,}/g, '\n\n');
}

/** "Durations": what `npm test` prints and never asserts (bench/durations.js),
 *  and the textured frame against the plainest loop over its pixels. */
function durationsSection(r, p) {
  const m = r.machine;
  p('## Durations', '',
    `What the page checks of \`npm test\` print and never assert (they assert the work per task and per frame, ` +
    `in counts), timed here on ${m.cpu}, ${m.cores} logical cores, ${m.chromium}` +
    `${r.durations && r.durations.load_average ? `, load average ${r.durations.load_average.join(', ')} when they ran` : ''} ` +
    '(`bench/durations.js` on the built page, 1024×512 view).');
  const d = r.durations;
  if (d) {
    const work = (w) => Object.entries(w || {}).map(([k, v]) => `${k} ${ms(v)}`).join(', ');
    p(table(['what', 'measured'], [
      ['the explain mode, 512 rays, turning: main thread a frame (median, quartiles)',
       `${ms(d.explain.ms.median)} ms (${ms(d.explain.ms.q1)}–${ms(d.explain.ms.q3)}), ${num(d.explain.fps, 1)} fps over ${d.explain.frames} frames`],
      ['the first failing-ray search (subcell; the families built too)',
       `${num(d.failing_search.total_ms / 1000, 1)} s, longest frame gap ${num(d.failing_search.max_gap_ms, 0)} ms; longest piece of work, ms: ${work(d.failing_search.longest_ms)}`],
      ['a 4096×4096 map: the upload (read, parsed a slice a task)',
       `${num(d.big_map.upload.total_ms / 1000, 1)} s, longest frame gap ${num(d.big_map.upload.gap, 0)} ms, longest page frame ${num(d.big_map.upload.frame, 0)} ms`],
      ['the same map, edited, downloaded (its text written 64 KiB a task)',
       `${num(d.big_map.download.total_ms / 1000, 1)} s, longest frame gap ${num(d.big_map.download.gap, 0)} ms`],
      ['the big map\'s longest piece of each kind of work, ms', work(d.big_map.longest_ms)],
    ]));
  }
  if (r.floor_loop) {
    const rows = [];
    for (const f of r.floor_loop) {
      const floor = f.loop.median + f.blit.median;
      const tex = f.height === 1080 ? (r.frames || []).find((x) => x.mode === 'textured' && x.width === f.width) : null;
      const page = f.width === 1024 && f.height === 512 ? (r.page_frames || []).find((x) => x.textured) : null;
      if (tex) {
        rows.push([`${f.width}×${f.height}, the bench's textured frame (cast to put)`, ms(f.loop.median), ms(f.blit.median),
                   ms(tex.stages.total.median), num(tex.stages.total.median / floor, 2)]);
      }
      if (page) {
        rows.push([`${f.width}×${f.height}, the page's default view, textured (whole frame callback)`, ms(f.loop.median), ms(f.blit.median),
                   ms(page.ms.median), num(page.ms.median / floor, 2)]);
      }
    }
    p('The textured frame against the plainest loop that writes every one of its pixels with one texel fetch ' +
      '(a 64×64 texture, 16.16 stepping along rows, plain JS in the same page and run: `bench/page/plain-floor.js`), ' +
      'and that loop\'s `putImageData`; medians, ms; the ratio is the frame over loop plus put.', '',
      table(['frame', 'plainest loop', 'its put', 'the frame', 'ratio'], rows));
    // the page's ratio from alternating rounds: each round's frame and loop side by side
    // (the bench's own frames: the style-by-style table below)
    const spread = (s) => `${num(s.median, 2)} (${num(s.min, 2)}–${num(s.max, 2)})`;
    const pr = ((r.page_frames || []).find((x) => x.textured) || {}).floor_rounds;
    if (pr) {
      p('The same ratio from alternating rounds, each round a spell of the page\'s frames then one sample of the loop ' +
        'beside it, so that a spell of the host\'s speed (`node bench/host_noise.js`) moves both sides of a round: the ' +
        'median of the rounds\' own ratios (min–max).', '',
        table(['what', 'rounds', 'ratio'], [
          ['1024×512, the page\'s default view (whole frame callback) against loop plus put', pr.rounds.length, spread(pr.ratio)],
        ]));
    }
    const cs = passCases(r);
    if (cs.length) {
      p('### The frame at one core\'s floor, style by style', '',
        'Each textured style at each size against the plainest loop over the same pixels, in alternating rounds ' +
        '(per round and size one sample of the loop and its put, then one of each style: `raycaster.bench/frame-stages`, ' +
        'one ray per column, DDA, the styles of `raycaster.bench/frame-modes` through `raycaster.render.plan/style`): ' +
        'the frame (cast to put) against loop plus put, each pixel pass against the loop\'s time per pixel times the ' +
        `pixels it writes; the median of the rounds' own ratios (min–max). Target: each at most ${FLOOR_RATIO_TARGET}.`, '',
        table(['size', 'style', 'projection, fog', 'rounds', 'frame', 'floor and ceiling', 'walls', `all ≤ ${FLOOR_RATIO_TARGET}`],
              cs.map((c) => [`${c.width}×${c.height}`, c.mode, `${c.projection}, ${c.fog ? 'fog' : 'no fog'}`,
                             c.rounds.length, spread(c.frame_ratio), spread(c.floor_ratio), spread(c.walls_ratio),
                             c.worst <= FLOOR_RATIO_TARGET ? 'met' : 'missed'])));
    }
    // pass by pass: each pixel pass against the plainest loop over the pixels it writes
    const f1920 = r.floor_loop.find((f) => f.width === 1920 && f.height === 1080);
    const tex = (r.frames || []).find((x) => x.mode === 'textured' && x.width === 1920);
    if (f1920 && tex && tex.pixels) {
      const all = tex.width * tex.height;
      const perPx = f1920.loop.median / all;
      const pass = (name, stage, px) => [name, px === null ? '–' : `${num(px / 1e6, 2)} M (${num(100 * px / all, 0)} %)`,
                                         ms(tex.stages[stage].median), px === null ? '–' : ms(perPx * px),
                                         px === null ? '–' : num(tex.stages[stage].median / (perPx * px), 2)];
      p('The same 1920×1080 textured frame pass by pass: each pixel pass against the plainest loop over the pixels it ' +
        'writes (the loop\'s time per pixel times the pass\'s pixels, counted by `raycaster.bench/frame-stages`); the ' +
        'per-column work (cast, columns) and the put have no pixel loop of their own.', '',
        table(['pass', 'pixels', 'the pass, ms', 'plainest loop over them, ms', 'ratio'], [
          pass('floor and ceiling', 'floor', tex.pixels.floor),
          pass('walls', 'walls', tex.pixels.walls),
          pass('cast', 'cast', null), pass('columns', 'columns', null), pass('put', 'blit', null),
        ]));
    }
  }
}

module.exports = { headline, headlineText, markdown, readmeBlock, FULL_HD_TARGET_MS, TEXTURED_TARGET_MS, FLOOR_RATIO_TARGET,
                   PAGE_TARGET_MS, JS_RATIO_TARGET, GRAZING_LABELS, grazingFile };
