// `npm run bench`: builds the benchmark page (build/bench.edn), drives it in
// headless Chromium (every stage) and headless Firefox (the frame stages, the
// page's frame and plain JS against cljs; TEST_BROWSERS=chromium leaves
// Firefox out) and writes bench/results/latest.json, docs/charts/*.svg,
// docs/bench.md and the README's bench block. The one source of every
// performance and accuracy figure the project states.
//
//   npm run bench                   full run (a few minutes)
//   npm run bench -- --quick        smoke run: fewer reps, sizes and steps; writes
//                                   bench/results/quick.json only
//   npm run bench -- --no-build     reuse bench/page/js/bench.js
//   npm run bench -- --report-only  regenerate docs and charts from latest.json
//   npm run bench -- --parallel-only  only the frames-in-parallel stage (builds the
//                                   page), merged into latest.json, then the docs
//   npm run bench -- --things-only  only the things-and-doors stage (builds the bench
//                                   page): bench/results/things.json (the full run keeps
//                                   it in latest.json and docs/bench.md)
//   npm run bench -- --floor-only   only the textured frame against the plainest loop,
//                                   style by style (builds the bench page):
//                                   bench/results/floor.json (the full run keeps it in
//                                   latest.json and docs/bench.md)
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execSync, spawnSync } = require('child_process');
const { engines } = require('../script/browser');
const { snake, summary } = require('./compare');

const root = path.join(__dirname, '..');
const args = process.argv.slice(2);
const QUICK = args.includes('--quick');
const NO_BUILD = args.includes('--no-build');
const REPORT_ONLY = args.includes('--report-only');
const PARALLEL_ONLY = args.includes('--parallel-only');
const THINGS_ONLY = args.includes('--things-only');
const FLOOR_ONLY = args.includes('--floor-only');

const T0 = Date.now();
const elapsed = () => `${((Date.now() - T0) / 1000).toFixed(1)} s`;
const log = (msg) => console.log(`bench [${elapsed()}] ${msg}`);

const FULL = {
  steps: [1, 0.5, 0.25, 0.1, 0.05, 0.01, 0.001],
  widths: [320, 640, 1280, 1920, 3840],
  fovs: [60, 90, 120, 150],
  costSamples: 9, costMinMs: 20,
  frameSamples: 9, frameMinMs: 60,
  compareSamples: 11, compareMinMs: 25,
  longRays: 600, allocFrames: 64, allocRepeats: 2,
  bigSizes: [250, 1000, 3000], bigSamples: 7, bigMinMs: 20, pageMs: 3000,
  precisionSizes: [16, 64, 256, 1024, 4096, 16384, 65536], precisionMinMs: 20, precisionSamples: 5,
  parallelSizes: [[640, 320], [1280, 640], [1920, 1080], [2560, 1440], [3840, 2160]],
  parallelThreads: [1, 2, 4], parallelFrames: 40, parallelWarm: 40,
  floorSizes: [[1920, 1080], [1024, 512]], floorWarm: 16, floorRounds: 9, durationFrames: 120,
  thingsSamples: 31, thingsMinMs: 250,
};
const QUICKCFG = {
  steps: [1, 0.1, 0.01],
  widths: [320, 1920],
  fovs: [60, 150],
  costSamples: 5, costMinMs: 8,
  frameSamples: 3, frameMinMs: 20,
  compareSamples: 5, compareMinMs: 8,
  longRays: 120, allocFrames: 16, allocRepeats: 1,
  bigSizes: [250, 1000], bigSamples: 3, bigMinMs: 8, pageMs: 1500,
  precisionSizes: [16, 4096, 65536], precisionMinMs: 8, precisionSamples: 2,
  parallelSizes: [[640, 320], [1920, 1080]],
  parallelThreads: [1, 2], parallelFrames: 10, parallelWarm: 3,
  floorSizes: [[1920, 1080], [1024, 512]], floorWarm: 8, floorRounds: 3, durationFrames: 30,
  thingsSamples: 5, thingsMinMs: 40,
};
const CFG = QUICK ? QUICKCFG : FULL;
// the registries' lists, read from the bench page (raycaster.cast.registry,
// raycaster.camera/projection-registry) once it is up
let METHODS = null;
let PROJECTIONS = null;
const FRAME_MODES = ['flat', 'textured'];
// the textured frame's styles timed pass by pass against the plainest loop
// (raycaster.bench/frame-modes): plane without and with fog, the other
// projections, and the page's default settings
const PASS_MODES = ['textured', 'textured-fog', 'fan-textured', 'fisheye-textured', 'page'];
const FRAME_STAGES = ['cast', 'columns', 'floor', 'walls', 'minimap', 'blit', 'total'];
const STAGES = 12;

/** The grazing view rendered once per method for docs/bench.md (the CLI's `render`). */
const GRAZING = {
  map: path.join('bench', 'grazing.txt'),
  args: ['--pos', '1.5,2.5', '--angle', '4', '--fov', '66', '--projection', 'plane',
         '--width', '480', '--height', '240', '--textures', 'on', '--floor', 'textured'],
  methods: [{ label: 'subcell', args: ['--method', 'subcell'] },
            { label: 'dda', args: ['--method', 'dda'] },
            { label: 'march 0.1', args: ['--method', 'march', '--step', '0.1'] },
            { label: 'march 0.5', args: ['--method', 'march', '--step', '0.5'] }],
  file: (label) => require('./report').grazingFile(label),
};

/** The variants of `methods` (the bench page's `info().methods`), in registry
 *  order: each method once, a stepped one (the march) at each of `steps`. */
function variantsOf(methods, steps) {
  return methods.flatMap((m) => (m.stepped
    ? steps.map((s) => ({ method: m.id, step: s, label: `${m.label} ${s}` }))
    : [{ method: m.id, step: null, label: m.label }]));
}

/** The method variants of this run's configuration. */
function variants() {
  return variantsOf(METHODS, CFG.steps);
}

function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  const m = (s.length - 1) / 2;
  return (s[Math.floor(m)] + s[Math.ceil(m)]) / 2;
}


function git(cmd) {
  try { return execSync(`git ${cmd}`, { cwd: root, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim(); }
  catch (e) { return null; }
}

async function measure() {
  const { build } = require('../script/build');
  const { serve } = require('../script/serve');
  const { launch } = require('../script/browser');

  if (!NO_BUILD) {
    log(`stage 1/${STAGES}: compiling the bench page and the page itself (advanced, build/bench.edn, build/app.edn) ...`);
    build(['bench', 'app']);
  }
  const server = await serve(path.join(__dirname, 'page'));
  const browser = await launch('chromium', ['--disable-renderer-backgrounding', '--disable-background-timer-throttling',
                                '--disable-backgrounding-occluded-windows']);
  const results = { quick: QUICK };
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(600000);
    page.on('pageerror', (e) => console.error(`bench page error: ${e.message}`));
    await page.setViewport({ width: 1280, height: 800, deviceScaleFactor: 1 });
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && window.raycaster.bench && window.plainDda);
    // `fn` names an export of raycaster.bench, or of a namespace under it ('plain.plain_compare')
    const call = (fn, ...a) => page.evaluate((f, xs) => f.split('.').reduce((o, k) => o[k], window.raycaster.bench)(...xs), fn, a)
      .then(snake);

    const cpus = os.cpus();
    results.machine = {
      cpu: cpus.length ? cpus[0].model.trim() : 'unknown', cores: cpus.length,
      memory_gb: +(os.totalmem() / 2 ** 30).toFixed(1), os: `${os.type()} ${os.release()} ${os.arch()}`,
      node: process.version, chromium: await browser.version(),
      load_average_at_start: os.loadavg().map((x) => +x.toFixed(2)),
    };
    results.date = new Date().toISOString();
    results.git = { commit: git('rev-parse HEAD'), dirty: !!git('status --porcelain -- src') };
    results.page = await call('info');
    METHODS = results.page.methods;
    PROJECTIONS = results.page.projections;
    results.config = CFG;
    log(`page up: ${results.machine.chromium}, timer resolution ${results.page.timer_resolution_ms} ms, ` +
        `${results.page.views.length} views x ${results.page.rays_per_view} rays`);

    log(`stage 2/${STAGES}: cost, ${variants().length} methods x ${PROJECTIONS.length} projections ...`);
    // every method under every projection in one call: their samples in turn
    const configs = variants().flatMap((v) => PROJECTIONS.map((p) => ({ label: v.label, method: v.method, step: v.step || 0, projection: p })));
    const costs = await call('costs', configs, CFG.costMinMs, CFG.costSamples);
    results.cost = configs.map((c, i) => ({ label: c.label, ...costs[i] }));
    for (const v of variants()) {
      const plane = results.cost.find((c) => c.label === v.label && c.projection === 'plane');
      log(`  ${v.label}: ${plane.ns_per_ray.median.toFixed(1)} ns/ray (plane; samples ` +
          `${plane.ns_per_ray.min.toFixed(1)}-${plane.ns_per_ray.max.toFixed(1)}, warm-up ${plane.warm_up.rounds} rounds` +
          `${plane.warm_up.settled ? '' : ', not settled'})`);
    }

    log(`stage 3/${STAGES}: accuracy against the exact reference ...`);
    results.accuracy = [];
    results.exact_ms = {};
    for (const p of PROJECTIONS) {
      results.exact_ms[p] = await page.evaluate((x) => raycaster.bench.prepare_exact(x), p);
      for (const v of variants()) {
        results.accuracy.push({ label: v.label, ...(await call('accuracy', v.method, v.step || 0, p)) });
      }
      log(`  ${p}: exact reference in ${(results.exact_ms[p] / 1000).toFixed(1)} s`);
    }

    log(`stage 4/${STAGES}: error against ray length (${CFG.longRays} rays, open 600x600 map) ...`);
    results.error_vs_length = [];
    for (const v of variants()) {
      const rows = await page.evaluate((m, s, n) => raycaster.bench.error_vs_length(m, s, n),
                                       v.method, v.step || 0, CFG.longRays);
      results.error_vs_length.push({ label: v.label, method: v.method, step: v.step, rays: rows });
    }

    log(`stage 5/${STAGES}: projection geometry (wall straightness) ...`);
    results.straightness = [];
    for (const p of PROJECTIONS) {
      for (const f of CFG.fovs) results.straightness.push(await call('straightness', p, f));
    }

    log(`stage 6/${STAGES}: frame stages at ${CFG.widths.join(', ')} columns x 1080, ${FRAME_MODES.join(' and ')} ...`);
    results.frames = await frameStages(call);

    log(`stage 6/${STAGES} (b): the plainest loop over the same pixels, one texel fetch each (bench/page/plain-floor.js) ...`);
    results.floor_loop = [];
    for (const [w, h] of CFG.floorSizes) {
      const r = await page.evaluate((w, h, n, ms, k) => plainFloorBench(w, h, n, ms, k),
                                    w, h, CFG.frameSamples, CFG.frameMinMs, CFG.floorWarm);
      results.floor_loop.push({ width: w, height: h, loop: summary(r.loop_ms), blit: summary(r.blit_ms) });
      log(`  ${w}x${h}: loop ${summary(r.loop_ms).median.toFixed(2)} ms, putImageData ${summary(r.blit_ms).median.toFixed(2)} ms`);
    }
    results.floor_rounds = await floorRounds(page, call);

    results.things = await thingsStage(call);

    log(`stage 7/${STAGES}: plain JavaScript DDA against the cljs dda ...`);
    results.plain_js = await call('plain.plain_compare', CFG.compareMinMs, CFG.compareSamples);
    results.plain_js.ratio_cast_spread = summary(results.plain_js.ratio_cast_samples);
    log(`  cljs/JS = ${results.plain_js.ratio_cast.toFixed(2)} (cast loop; per sample ` +
        `${results.plain_js.ratio_cast_spread.min.toFixed(2)}-${results.plain_js.ratio_cast_spread.max.toFixed(2)}, warm-up ` +
        `${results.plain_js.warm_up.cljs_cast.rounds} and ${results.plain_js.warm_up.js.rounds} rounds), ` +
        `max length difference ${results.plain_js.check.max_diff}`);

    log(`stage 7/${STAGES} (b): the step recorder, off and on ...`);
    results.recorder = await call('recorder_cost', METHODS.map((m) => m.id), 0.05,
                                  CFG.compareMinMs, CFG.compareSamples);
    for (const r of results.recorder) {
      log(`  ${r.method}: renderer ${r.renderer_ns_per_ray.median.toFixed(1)}, off ${r.off_ns_per_ray.median.toFixed(1)}, ` +
          `on ${r.on_ns_per_ray.median.toFixed(1)} ns/ray; ${r.mismatched_rays} rays differ`);
    }

    log(`stage 8/${STAGES}: allocation (sampling heap profiler) ...`);
    results.allocation = await allocation(page);

    log(`stage 9/${STAGES}: big open maps (${CFG.bigSizes.join(', ')} cells a side), fog off and on ...`);
    results.big_maps = [];
    for (const n of CFG.bigSizes) {
      const r = await call('big_map', n, CFG.bigSamples, CFG.bigMinMs);
      results.big_maps.push(r);
      log(`  ${n}x${n}: fog off ${r.fog_off.ms_per_frame.median.toFixed(2)} ms (${r.fog_off.ns_per_step.toFixed(2)} ns/cell), ` +
          `fog on ${r.fog_on.ms_per_frame.median.toFixed(3)} ms`);
    }

    log(`stage 10/${STAGES}: precision, maps ${CFG.precisionSizes.join(', ')} cells across, rooms and corridors ...`);
    results.precision = await call('precision.precision', ['room', 'corridor'], CFG.precisionSizes,
                                   CFG.precisionMinMs, CFG.precisionSamples);
    for (const r of results.precision.filter((x) => x.size === CFG.precisionSizes[CFG.precisionSizes.length - 1])) {
      log(`  ${r.kind} ${r.size} ${r.label}: ` + (r.refused ? `refused (${r.refused})`
        : `${(100 * r.wrong_cell_share).toFixed(1)}% wrong cell, max texel error ${r.max_texel_error.toPrecision(2)}, ` +
          `${r.ns_per_ray.toFixed(0)} ns/ray`));
    }

    log(`stage 11/${STAGES}: the page itself (1024x512, 512 rays, whole rAF callback) ...`);
    results.page_frames = await pageFrames(browser);
    for (const f of results.page_frames) log(`  ${f.label}: ${f.ms.median.toFixed(2)} ms/frame, ${f.fps.toFixed(1)} fps`);
    log(`stage 11/${STAGES}: frames in parallel (workers), the page's share, the render scale ...`);
    results.parallel = await parallelFrames(browser);
    results.parallel.date = new Date().toISOString();
    log(`stage 11/${STAGES} (b): durations npm test prints and never asserts (bench/durations.js) ...`);
    results.durations = await require('./durations').durations(browser, CFG);
    results.durations.load_average = os.loadavg().map((x) => +x.toFixed(2));
    const d = results.durations;
    log(`  explain mode ${d.explain.ms.median.toFixed(2)} ms/frame (${d.explain.fps.toFixed(1)} fps); failing-ray search ` +
        `${(d.failing_search.total_ms / 1000).toFixed(1)} s, longest gap ${d.failing_search.max_gap_ms.toFixed(0)} ms; ` +
        `4096x4096 upload longest gap ${d.big_map.upload.gap.toFixed(0)} ms, download ${d.big_map.download.gap.toFixed(0)} ms`);
    results.machine.load_average_at_end = os.loadavg().map((x) => +x.toFixed(2));
  } catch (e) {
    console.error(`bench: ${e.stack || e.message}`);
    throw e;
  } finally {
    await browser.close();
    server.close();
  }
  results.engines = {};
  for (const engine of engines().filter((e) => e !== 'chromium')) {
    log(`stage 10/${STAGES} (b): ${engine}: the frame stages, plain JS against cljs, the page itself ...`);
    results.engines[engine] = await otherEngine(engine);
  }
  return results;
}

/** Stage 6 (c): the halls map's frame at 1920x1080 textured with its things
 *  and doors against the same view without them (raycaster.bench/things-cost). */
async function thingsStage(call) {
  log(`stage 6/${STAGES} (c): things and doors: halls at 1920x1080 textured, against the map without them ...`);
  const r = await call('things_cost', 1920, 1080, CFG.thingsSamples, CFG.thingsMinMs);
  log(`  ${r.things_in_view} things and ${r.doors_in_view} doors in view (closed: their leaves drawn): ` +
      `${r.things_ms.median.toFixed(2)} ms against ${r.bare_ms.median.toFixed(2)} ms bare, ratio ${r.ratio.toFixed(3)} ` +
      `(rounds ${Math.min(...r.ratios).toFixed(3)}-${Math.max(...r.ratios).toFixed(3)}; target <= ${r.target}: ` +
      `${r.ratio <= r.target ? 'met' : 'MISSED'}); against the doors alone (${r.doors_ms.median.toFixed(2)} ms): ` +
      `${r.sprite_ratio.toFixed(3)}, the sprite pass's share`);
  return r;
}

/** The bench page in headless Chromium for one stage: runs `f(call, page)`, closes. */
async function onBenchPage(f) {
  const { serve } = require('../script/serve');
  const { launch } = require('../script/browser');
  const server = await serve(path.join(__dirname, 'page'));
  const browser = await launch('chromium', ['--disable-renderer-backgrounding', '--disable-background-timer-throttling']);
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(600000);
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && window.raycaster.bench);
    return await f((fn, ...a) => page.evaluate((g, xs) => window.raycaster.bench[g](...xs), fn, a).then(snake), page);
  } finally { await browser.close(); server.close(); }
}

/** Stage 6 (b): the textured frame in each of PASS_MODES at each of
 *  CFG.floorSizes against the plainest loop over its pixels, in alternating
 *  rounds on the bench page, so that both sides of a ratio see the same
 *  spell of the host's speed: per round and size one sample of the loop and
 *  its put, then per mode the frame's stages and pixels (one sample of
 *  `frame_stages`); the ratios are the medians of the rounds' own. Returns
 *  {cases}, each {width, height, mode, projection, fog, rounds,
 *  frame_ratio, floor_ratio, walls_ratio}. */
async function floorRounds(page, call) {
  const cases = [];
  for (const [w, h] of CFG.floorSizes) for (const mode of PASS_MODES) cases.push({ width: w, height: h, mode, rounds: [] });
  for (let k = 0; k < CFG.floorRounds; k++) {
    for (const [w, h] of CFG.floorSizes) {
      const l = await page.evaluate((w, h, ms, warm) => plainFloorBench(w, h, 1, ms, warm), w, h, CFG.frameMinMs, CFG.floorWarm);
      const loop = l.loop_ms[0], put = l.blit_ms[0], perPx = loop / (w * h);
      for (const c of cases.filter((c) => c.width === w && c.height === h)) {
        const f = await call('frame_stages', w, h, c.mode, 1, CFG.frameMinMs);
        const s = f.samples[0];
        c.projection = f.projection; c.fog = f.fog;
        c.rounds.push({ frame: s.total, floor: s.floor, walls: s.walls, floor_px: s.floor_px, wall_px: s.wall_px, loop, put,
                        frame_ratio: s.total / (loop + put), floor_ratio: s.floor / (perPx * s.floor_px),
                        walls_ratio: s.walls / (perPx * s.wall_px) });
      }
    }
  }
  for (const c of cases) {
    for (const key of ['frame_ratio', 'floor_ratio', 'walls_ratio']) c[key] = summary(c.rounds.map((r) => r[key]));
    log(`  ${c.width}x${c.height} ${c.mode}, ${c.rounds.length} alternating rounds: frame / (loop + put) ${c.frame_ratio.median.toFixed(2)}, ` +
        `floor pass ${c.floor_ratio.median.toFixed(2)}, walls pass ${c.walls_ratio.median.toFixed(2)} of the loop over their pixels`);
  }
  return { cases };
}

/** Stage 6's frame stages on the bench page (`call` runs a raycaster.bench fn there). */
async function frameStages(call) {
  const out = [];
  for (const mode of FRAME_MODES) {
    for (const w of CFG.widths) {
      const r = await call('frame_stages', w, 1080, mode, CFG.frameSamples, CFG.frameMinMs);
      const stages = {};
      for (const k of FRAME_STAGES) stages[k] = summary(r.samples.map((s) => s[k]));
      out.push({ width: w, height: r.height, rays: r.rays, mode,
                 frames_per_sample: r.samples.map((s) => s.frames), stages, warm_up: r.warm_up,
                 // the pixels a frame's floor and ceiling pass and its walls pass write
                 pixels: { floor: summary(r.samples.map((s) => s.floor_px)).median,
                           walls: summary(r.samples.map((s) => s.wall_px)).median } });
      log(`  ${mode} ${w}: ${stages.total.median.toFixed(2)} ms/frame`);
    }
  }
  return out;
}

/** The stages that compare engines, in `engine` (not Chromium): the frame
 *  stages, plain JS against the cljs DDA, and the page's own frame. */
async function otherEngine(engine) {
  const { serve } = require('../script/serve');
  const { launch } = require('../script/browser');
  const server = await serve(path.join(__dirname, 'page'));
  // Firefox clamps performance.now to 1 ms on a page that is not cross-origin
  // isolated; the frame stages time sub-millisecond spans, so the bench's profile
  // turns the clamp off (Chromium's clock here: 0.1 ms, see timer_resolution_ms)
  const browser = await launch(engine, [], { firefoxPrefs: { 'privacy.reduceTimerPrecision': false } });
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(600000);
    page.on('pageerror', (e) => console.error(`bench page error (${engine}): ${e.message}`));
    await page.setViewport({ width: 1280, height: 800, deviceScaleFactor: 1 });
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && window.raycaster.bench && window.plainDda);
    // `fn` names an export of raycaster.bench, or of a namespace under it ('plain.plain_compare')
    const call = (fn, ...a) => page.evaluate((f, xs) => f.split('.').reduce((o, k) => o[k], window.raycaster.bench)(...xs), fn, a)
      .then(snake);
    const out = { browser: await browser.version(), page: await call('info') };
    log(`  ${out.browser}, timer resolution ${out.page.timer_resolution_ms} ms`);
    out.frames = await frameStages(call);
    out.plain_js = await call('plain.plain_compare', CFG.compareMinMs, CFG.compareSamples);
    out.plain_js.ratio_cast_spread = summary(out.plain_js.ratio_cast_samples);
    log(`  cljs/JS = ${out.plain_js.ratio_cast.toFixed(2)} (cast loop), max length difference ${out.plain_js.check.max_diff}`);
    await page.close();
    out.page_frames = await pageFrames(browser);
    for (const f of out.page_frames) log(`  ${f.label}: ${f.ms.median.toFixed(2)} ms/frame, ${f.fps.toFixed(1)} fps`);
    return out;
  } finally {
    await browser.close();
    server.close();
  }
}

/** Bytes allocated per frame by each stage, from the sampling heap profiler. */
async function allocation(page) {
  const cdp = await page.createCDPSession();
  const W = 1920;
  const interval = 16;
  await page.evaluate((w) => raycaster.bench.alloc_prepare(w), W);
  await cdp.send('HeapProfiler.enable');
  const sumSelf = (n) => n.selfSize + (n.children || []).reduce((a, c) => a + sumSelf(c), 0);
  const once = async (stage, frames) => {
    await cdp.send('HeapProfiler.collectGarbage');
    await cdp.send('HeapProfiler.startSampling', { samplingInterval: interval,
      includeObjectsCollectedByMajorGC: true, includeObjectsCollectedByMinorGC: true });
    const rays = await page.evaluate((s, f) => raycaster.bench.alloc_run(s, f), stage, frames);
    const { profile } = await cdp.send('HeapProfiler.stopSampling');
    return { bytes: sumSelf(profile.head), samples: profile.samples.length, rays };
  };
  const stages = ['none', 'cast', 'background', 'walls', 'textured', 'minimap', 'frame', 'js'];
  const raw = {};
  for (const s of stages) {
    raw[s] = [];
    for (let k = 0; k < CFG.allocRepeats; k++) raw[s].push(await once(s, CFG.allocFrames));
  }
  const base = median(raw.none.map((r) => r.bytes));
  const out = { width: W, height: 1080, frames: CFG.allocFrames, sampling_interval_bytes: interval,
                baseline_bytes: base, stages: {} };
  for (const s of stages.slice(1)) {
    const bytes = Math.max(0, median(raw[s].map((r) => r.bytes)) - base);
    const rays = raw[s][0].rays;
    out.stages[s] = { bytes_total: bytes, bytes_per_frame: bytes / CFG.allocFrames,
                      bytes_per_ray: s === 'background' ? null : bytes / rays,
                      rays_per_frame: rays / CFG.allocFrames, runs: raw[s].map((r) => r.bytes) };
  }
  await cdp.detach();
  return out;
}

/** The built page (resources/public) in its own tab at 1024x512, 512 rays:
 *  the whole requestAnimationFrame callback (raycaster.main/frame_times)
 *  while turning, flat (the seed demo's own work) and textured (the default). */
async function pageFrames(browser) {
  const { serve } = require('../script/serve');
  const server = await serve(path.join(root, 'resources', 'public'), 0);
  const out = [];
  try {
    const page = await browser.newPage();
    page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
    await page.setViewport({ width: 1280, height: 1000, deviceScaleFactor: 1 });
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.frame_times);
    await page.$eval('#rays', (e) => { e.value = '512'; e.dispatchEvent(new Event('input', { bubbles: true })); });
    const setTextured = async (on) => {
      await page.$eval('#textures', (e, on) => { if (e.checked !== on) e.click(); }, on);
      await page.select('#floor', on ? 'textured' : 'flat');
    };
    // the page turning (so that every frame differs) for `ms` after `settleMs`:
    // its frames drawn, the time they took, and the median frame's summary
    const turning = async (settleMs, ms) => {
      await page.focus('#view');
      await page.keyboard.down('KeyD');
      await new Promise((r) => setTimeout(r, settleMs));
      const before = await page.evaluate(() => raycaster.main.frames_drawn());
      const t0 = Date.now();
      await new Promise((r) => setTimeout(r, ms));
      const [after, times] = await page.evaluate(() => [raycaster.main.frames_drawn(), Array.from(raycaster.main.frame_times())]);
      const elapsed = Date.now() - t0;
      await page.keyboard.up('KeyD');
      return { frames: after - before, elapsed, ms: summary(times.slice(-Math.max(1, Math.min(times.length, after - before)))) };
    };
    for (const mode of [{ label: 'flat (the seed demo)', textured: false }, { label: 'textured (the default)', textured: true }]) {
      await setTextured(mode.textured);
      const t = await turning(500, CFG.pageMs);
      const state = await page.evaluate(() => raycaster.main.debug_state());
      out.push({ label: mode.label, textured: mode.textured, width: 1024, height: 512, rays: state.rays,
                 method: state.method, projection: state.projection, fog: true, frames: t.frames,
                 fps: t.frames / (t.elapsed / 1000),
                 ms: t.ms, hud: await page.$eval('#hud', (e) => e.textContent) });
    }
    // the default view against the plainest loop over its pixels, in alternating rounds in this
    // tab (bench/page/plain-floor.js added to it): a spell of turning frames, then one loop sample
    await page.addScriptTag({ path: path.join(root, 'bench', 'page', 'plain-floor.js') });
    const rounds = [];
    for (let k = 0; k < CFG.floorRounds; k++) {
      const t = await turning(300, 700);
      const frame = t.ms.median;
      const l = await page.evaluate((ms, w) => plainFloorBench(1024, 512, 1, ms, w), CFG.frameMinMs, CFG.floorWarm);
      rounds.push({ frame, frames: t.frames, loop: l.loop_ms[0], put: l.blit_ms[0], ratio: frame / (l.loop_ms[0] + l.blit_ms[0]) });
    }
    const tex = out.find((m) => m.textured);
    tex.floor_rounds = { rounds, ratio: summary(rounds.map((r) => r.ratio)) };
    log(`  the default view against the plainest loop over its 1024x512 pixels, ${rounds.length} alternating rounds: ` +
        `${tex.floor_rounds.ratio.median.toFixed(2)}`);
    await page.close();
  } finally { server.close(); }
  return out;
}

/** Serves the built page (resources/public) on a free port, cross-origin
 *  isolated when `isolated` (COOP/COEP: SharedArrayBuffer allowed). */
function pageServer(isolated) {
  const http = require('http');
  const { sendFile, requestPath, listen } = require('../script/serve');
  const pub = path.join(root, 'resources', 'public');
  return listen(http.createServer((req, res) => {
    if (isolated) {
      res.setHeader('Cross-Origin-Opener-Policy', 'same-origin');
      res.setHeader('Cross-Origin-Embedder-Policy', 'require-corp');
    }
    sendFile(res, pub, requestPath(req));
  }), 0);
}

/** Frames in parallel (raycaster.parallel), each figure beside its one-thread
 *  value of the same run: whole frames by size and threads
 *  (raycaster.parallel/bench_frames: cast, draw, put), the two ways strips
 *  reach the canvas, the page at 1024x512 with and without workers (from
 *  the start of the cast to the image put, and the main thread's share), and
 *  the page at device pixel ratios 1-3, the last with scale=auto. */
async function parallelFrames(browser) {
  const out = { cores: os.cpus().length, load_average_at_start: os.loadavg().map((x) => +x.toFixed(2)),
                frames: CFG.parallelFrames, warm: CFG.parallelWarm };
  const plain = await pageServer(false), isolated = await pageServer(true);
  const at = (srv) => `http://127.0.0.1:${srv.address().port}/`;
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(600000);
    page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
    await page.setViewport({ width: 1280, height: 1000, deviceScaleFactor: 1 });
    let loads = 0;
    const open = async (u, srv = plain) => {
      // a fresh document each time (a new query; only the fragment differing would not reload)
      await page.goto(`${at(srv)}?load=${++loads}${u}`);
      await page.waitForFunction(() => window.raycaster && raycaster.main && raycaster.main.debug_state);
    };
    // a page that draws nothing of its own while frames are timed: one thread, a tiny view
    await open('#threads=1&scale=25&rays=16');
    out.hardware_concurrency = await page.evaluate(() => navigator.hardwareConcurrency);
    const frames = (w, h, t, mode, blit = 'transfer') => page.evaluate(
      (a) => raycaster.parallel.bench_frames(...a).then((r) => ({ ...r, ms: Array.from(r.ms), main: Array.from(r.main),
                                                                   draw: Array.from(r.draw || []) })),
      [w, h, t, CFG.parallelFrames, CFG.parallelWarm, mode, blit]);
    out.sizes = [];
    for (const [w, h] of CFG.parallelSizes) {
      for (const mode of ['textured', 'flat']) {
        if (mode === 'flat' && w !== 1920) continue;
        const row = { width: w, height: h, mode, threads: {} };
        for (const t of CFG.parallelThreads) {
          const r = await frames(w, h, t, mode);
          row.threads[t] = { ms: summary(r.ms), main_ms: summary(r.main), draw_ms: summary(r.draw), blit: r.blit };
        }
        const one = row.threads[1].ms.median;
        for (const t of CFG.parallelThreads) row.threads[t].speedup = one / row.threads[t].ms.median;
        out.sizes.push(row);
        log(`  ${mode} ${w}x${h}: ` + CFG.parallelThreads.map((t) =>
          `${t} thread${t > 1 ? 's' : ''} ${row.threads[t].ms.median.toFixed(2)} ms (x${row.threads[t].speedup.toFixed(2)})`).join(', '));
      }
    }
    // the strips' way to the canvas: transferred buffers against one shared buffer (copied before the put)
    await open('#threads=1&scale=25&rays=16', isolated);
    const isolatedOk = await page.evaluate(() => self.crossOriginIsolated === true);
    out.blit = { isolated: isolatedOk, width: 1920, height: 1080, threads: 2, mode: 'textured' };
    for (const blit of ['transfer', 'shared']) {
      const r = await frames(1920, 1080, 2, 'textured', blit);
      out.blit[blit] = { ms: summary(r.ms), main_ms: summary(r.main), draw_ms: summary(r.draw), used: r.blit };
    }
    log(`  blit at 1920x1080, 2 threads: transfer ${out.blit.transfer.ms.median.toFixed(2)} ms ` +
        `(main ${out.blit.transfer.main_ms.median.toFixed(2)}), shared ${out.blit.shared.ms.median.toFixed(2)} ms ` +
        `(main ${out.blit.shared.main_ms.median.toFixed(2)}; ${out.blit.shared.used})`);

    // the page itself, turning, textured (the default), 512 rays
    const pageRun = async (fragment, dpr) => {
      await page.setViewport({ width: 1280, height: 1000, deviceScaleFactor: dpr });
      await open(`#rays=512&${fragment}`);
      await page.focus('#view');
      await page.keyboard.down('KeyD');
      await new Promise((r) => setTimeout(r, 1500)); // workers up, JIT warm, the auto scale settled
      const before = await page.evaluate(() => raycaster.main.frames_drawn());
      const t0 = Date.now();
      await new Promise((r) => setTimeout(r, CFG.pageMs));
      const [after, main, lat, s] = await page.evaluate(() => [raycaster.main.frames_drawn(),
        Array.from(raycaster.main.frame_times()), Array.from(raycaster.main.frame_latencies()),
        raycaster.main.debug_state()]);
      const elapsed = Date.now() - t0;
      await page.keyboard.up('KeyD');
      const n = Math.max(1, Math.min(main.length, after - before));
      return { fragment, dpr, canvas: s.render.canvas, scale: s.render.scale, threads: s.render.threads,
               rays: s.rays, frames: after - before, fps: (after - before) / (elapsed / 1000),
               latency_ms: summary(lat.slice(-n)), main_ms: summary(main.slice(-n)),
               hud: await page.$eval('#hud', (e) => e.textContent) };
    };
    // alone beside a pool of two workers, by count: `auto` is the page
    // alone on two cores (raycaster.parallel/auto-threads)
    out.page = [];
    for (const threads of ['1', '2']) {
      const r = await pageRun(`threads=${threads}&scale=100`, 1);
      out.page.push(r);
      log(`  page 1024x512, threads=${threads} (${r.threads}): ${r.latency_ms.median.toFixed(2)} ms cast to put, ` +
          `main thread ${r.main_ms.median.toFixed(2)} ms, ${r.fps.toFixed(1)} fps`);
    }
    out.dpr = [];
    for (const dpr of [1, 2, 3]) {
      for (const threads of ['1', '2']) {
        const r = await pageRun(`threads=${threads}&scale=100`, dpr);
        out.dpr.push(r);
        log(`  page at ratio ${dpr} (${r.canvas.join('x')}), threads=${threads}: ${r.latency_ms.median.toFixed(2)} ms, ${r.fps.toFixed(1)} fps`);
      }
    }
    out.auto = [];
    for (const threads of ['1', '2']) {
      const r = await pageRun(`threads=${threads}&scale=auto`, 3);
      out.auto.push(r);
      log(`  page at ratio 3, scale=auto, threads=${threads}: settled at ${r.scale} % (${r.canvas.join('x')}), ` +
          `${r.latency_ms.median.toFixed(2)} ms, ${r.fps.toFixed(1)} fps`);
    }
    await page.close();
  } finally { plain.close(); isolated.close(); }
  out.load_average_at_end = os.loadavg().map((x) => +x.toFixed(2));
  return out;
}

/** Renders the grazing view once per method with the CLI into `dir`; returns the files. */
function grazingPictures(dir) {
  fs.mkdirSync(dir, { recursive: true });
  const files = [];
  for (const m of GRAZING.methods) {
    const file = path.join(dir, GRAZING.file(m.label));
    const r = spawnSync(process.execPath, [path.join(root, 'script', 'cli.js'), 'render', '--map', GRAZING.map,
                                           ...GRAZING.args, ...m.args, '--out', file],
                        { cwd: root, stdio: ['ignore', 'inherit', 'inherit'] });
    if (r.status !== 0) throw new Error(`render of the grazing view (${m.label}) failed (exit ${r.status})`);
    files.push(file);
  }
  return files;
}

/** The renderer's commit before the per-pixel work on the passes (fog
 *  tables, runs of one texel row): the frame stages are compared with it,
 *  pixel for pixel (an older renderer draws other pictures: doors' jambs,
 *  the door texture). */
const FRAME_BEFORE = '04071fe';

/** The walks of the tree before the registry and the frame stages of the
 *  renderer before the per-pixel work against this tree's, each in one Node
 *  process (bench/walk_compare.js, bench/frame_compare.js; CPU time,
 *  alternating rounds): `{walk, frame}` as those scripts write them. */
function beforeAfter() {
  const out = {};
  for (const [key, script, extra] of [['walk', 'walk_compare.js', []],
                                      ['frame', 'frame_compare.js', ['--before', FRAME_BEFORE, '--rounds', '7']]]) {
    log(`before and after: node bench/${script} ${extra.join(' ')} ...`);
    const r = spawnSync(process.execPath, [path.join(__dirname, script), ...extra],
                        { cwd: root, stdio: ['ignore', 'inherit', 'inherit'] });
    if (r.status !== 0) throw new Error(`bench/${script} failed (exit ${r.status})`);
    out[key] = JSON.parse(fs.readFileSync(path.join(__dirname, 'results', `${key}-compare.json`), 'utf8'));
  }
  return out;
}

/** `faces` beside `dda` per frame against the column count (bench/faces_compare.js,
 *  one Node process, CPU time, alternating rounds; fewer rounds in the quick
 *  form): its JSON, which fails the bench when a frame differs from dda's. */
function facesCompare() {
  // the quick form's figures stay out of bench/results/faces-compare.json
  const file = path.join(QUICK ? os.tmpdir() : path.join(__dirname, 'results'), QUICK ? `faces-compare-quick-${process.pid}.json` : 'faces-compare.json');
  const extra = QUICK ? ['--reps', '3', '--rounds', '3', '--out', file] : [];
  log(`faces against dda: node bench/faces_compare.js ${extra.join(' ')} ...`);
  const r = spawnSync(process.execPath, [path.join(__dirname, 'faces_compare.js'), ...extra],
                      { cwd: root, stdio: ['ignore', 'inherit', 'inherit'] });
  if (r.status !== 0) throw new Error(`bench/faces_compare.js failed (exit ${r.status})`);
  const res = JSON.parse(fs.readFileSync(file, 'utf8'));
  if (QUICK) fs.rmSync(file, { force: true });
  return res;
}

async function main() {
  const resultsDir = path.join(__dirname, 'results');
  const latest = path.join(resultsDir, 'latest.json');
  let results;
  if (REPORT_ONLY) {
    results = JSON.parse(fs.readFileSync(latest, 'utf8'));
  } else if (THINGS_ONLY || FLOOR_ONLY) {
    if (!NO_BUILD) { log('compiling the bench page (build/bench.edn) ...'); require('../script/build').build(['bench']); }
    const r = await onBenchPage(THINGS_ONLY ? thingsStage : (call, page) => floorRounds(page, call));
    const out = path.join(resultsDir, THINGS_ONLY ? 'things.json' : 'floor.json');
    fs.writeFileSync(out, JSON.stringify({ ...r, quick: QUICK, date: new Date().toISOString(),
                                           load_average: os.loadavg().map((x) => +x.toFixed(2)),
                                           git: { commit: git('rev-parse HEAD'), dirty: !!git('status --porcelain -- src') } }, null, 1) + '\n');
    log(`wrote ${path.relative(root, out)}`);
    return;
  } else if (PARALLEL_ONLY) {
    results = JSON.parse(fs.readFileSync(latest, 'utf8'));
    if (!NO_BUILD) { log('compiling the page and its worker (build/app.edn, build/worker.edn) ...'); require('../script/build').build(['app']); }
    const { launch } = require('../script/chromium');
    const browser = await launch(['--disable-renderer-backgrounding', '--disable-background-timer-throttling',
                                  '--disable-backgrounding-occluded-windows']);
    try {
      log(`stage 11/${STAGES}: frames in parallel (workers), the page's share, the render scale ...`);
      results.parallel = await parallelFrames(browser);
    } finally { await browser.close(); }
    results.parallel.date = new Date().toISOString();
    results.parallel.git = { commit: git('rev-parse HEAD'), dirty: !!git('status --porcelain -- src') };
    if (!QUICK) fs.writeFileSync(latest, JSON.stringify(results, null, 1) + '\n');
    log(QUICK ? 'quick: latest.json left alone' : `merged into ${path.relative(root, latest)}`);
  } else {
    results = await measure();
    results.faces = facesCompare();
    if (!QUICK) results.before_after = beforeAfter();
    results.wall_time_s = +((Date.now() - T0) / 1000).toFixed(1);
    fs.mkdirSync(resultsDir, { recursive: true });
    const out = QUICK ? path.join(resultsDir, 'quick.json') : latest;
    fs.writeFileSync(out, JSON.stringify(results, null, 1) + '\n');
    log(`wrote ${path.relative(root, out)}`);
  }
  const report = require('./report');
  const headline = report.headline(results);
  if (!PARALLEL_ONLY) {
    log(`stage 12/${STAGES}: the grazing view once per method (npm run render) ...`);
    const grazingDir = QUICK ? fs.mkdtempSync(path.join(os.tmpdir(), 'raycaster-grazing-')) : path.join(root, 'docs', 'charts');
    for (const f of grazingPictures(grazingDir)) log(`  wrote ${path.relative(root, f)}`);
  }
  if (QUICK) {
    console.log(report.headlineText(headline));
    log('quick run: docs/bench.md, the charts, latest.json and README left alone');
    return;
  }
  const charts = require('./charts');
  const written = await charts.write(results, path.join(root, 'docs', 'charts'));
  for (const f of written) log(`wrote ${path.relative(root, f)}`);
  fs.writeFileSync(path.join(root, 'docs', 'bench.md'), report.markdown(results));
  log('wrote docs/bench.md');
  const readme = path.join(root, 'README.md');
  if (fs.existsSync(readme)) {
    const text = fs.readFileSync(readme, 'utf8');
    const start = '<!-- bench:start -->', end = '<!-- bench:end -->';
    const a = text.indexOf(start), b = text.indexOf(end);
    if (a >= 0 && b > a) {
      const next = text.slice(0, a + start.length) + '\n' + report.readmeBlock(results) + text.slice(b);
      if (next !== text) { fs.writeFileSync(readme, next); log('updated the README bench block'); }
    }
  }
  console.log(report.headlineText(headline));
  log('done');
}

// the forms' configurations, for bench/forms_compare.js; run as a script, the bench
module.exports = { FULL, QUICKCFG, variantsOf };
if (require.main === module) main().catch((e) => { console.error(`bench: ${e.stack || e.message}`); process.exit(1); });
