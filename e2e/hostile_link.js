// Hostile links (a `mapz=` the page never wrote), run by e2e/page.test.js on
// its browser and server: a link far longer than any the page writes is
// refused before anything is inflated; one within that length that inflates
// past the largest map stops there; a cut, an altered, a non-UTF-8 and a
// bad map each say what is wrong in their own line. Each check counts the
// bytes the decoder inflated (raycaster.share.last_decode()), checks that
// the page goes on drawing, and in Chromium that the heap after a garbage
// collection is within a few MB of what it was before (Firefox, over
// WebDriver BiDi, has no heap API: there the byte count alone bounds what
// the page held). The fragments are generated here, not stored.
'use strict';
const { openTab } = require('./tabs');
const zlib = require('zlib');

// raycaster.grid/max-text-bytes: a byte-order mark and 4096 rows of 4096
// cells ended by \r\n; raycaster.share/max-link-chars; the most
// raycaster.share/decode reads past the bound (max-inflate-overshoot)
const MAX_MAP_BYTES = 3 + 4096 * (4096 + 2);
const MAX_LINK_CHARS = 32768;
const MAX_OVERSHOOT = 1032 * 1024;
// how far the heap after may be from the heap before, MB (Chromium)
const HEAP_SLACK_MB = 8;

const b64url = (buf) => buf.toString('base64url');

/** Raw DEFLATE of `rows` rows of `width` '.' (each ended by \n), built by
 *  repeating one compressed segment of `rowsPerSegment` rows: each segment
 *  ends in a full flush (byte-aligned, the history reset), so copies of it
 *  follow one another, and an empty final block (03 00) ends the stream.
 *  A gigabyte of map compresses in the time of ten megabytes. */
function repeatedRows(width, rows, rowsPerSegment) {
  const unit = Buffer.from(('.'.repeat(width) + '\n').repeat(rowsPerSegment));
  const seg = zlib.deflateRawSync(unit, { level: 9, finishFlush: zlib.constants.Z_FULL_FLUSH });
  const n = Math.ceil(rows / rowsPerSegment);
  return { bytes: Buffer.concat([...Array(n).fill(seg), Buffer.from([3, 0])]), inflated: n * unit.length };
}

// Each check opens its own page (10-20 s on a loaded host, Firefox the
// slower): the checks' time limits (60-120 s) catch a hang, not a speed.

async function hostileLinkChecks({ browser, url, check, frames, state, assert, log }) {
  // what the checks print goes with their engine's lines (e2e/page.test.js)
  const console = { log: log || globalThis.console.log };
  const open = () => openTab(browser, url, { width: 1280, height: 800 }, 'scale=100');

  /** Heap in use after a garbage collection, MB, or null where the engine
   *  has no way to ask (Firefox over WebDriver BiDi). */
  const heapMB = async (page) => {
    let cdp;
    try { cdp = await page.target().createCDPSession(); } catch (_) { return null; }
    try {
      await cdp.send('HeapProfiler.enable');
      await cdp.send('HeapProfiler.collectGarbage');
      const { usedSize } = await cdp.send('Runtime.getHeapUsage');
      return usedSize / (1 << 20);
    } catch (_) { return null; } finally { await cdp.detach().catch(() => {}); }
  };

  /** On `page`, sets the fragment to `mapz=<mapz>` (after `extra`), waits
   *  for the link's message (one other than the page shows now); returns
   *  it, the decoder's count, the frames drawn around it and (Chromium) the
   *  heap before and after. */
  const linkOn = async (page, mapz, extra = '') => {
    await frames(page, 3);
    const heapBefore = await heapMB(page);
    const s0 = await state(page);
    const f0 = s0.frames;
    // an engine may refuse a URL this long (Firefox's limit is 1 MB of
    // URL): then the page never sees the link
    const set = await page.evaluate((f) => {
      // the longest gap between animation frames from here to the message
      // (printed, not asserted: it is this machine's load as much as the page's)
      window.__gaps = { max: 0, on: true };
      let last = performance.now();
      const tick = (t) => {
        window.__gaps.max = Math.max(window.__gaps.max, t - last); last = t;
        if (window.__gaps.on) requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
      try { location.hash = f; } catch (e) { return { refused: String(e && e.message || e) }; }
      return { length: location.hash.length };
    }, `${extra}mapz=${mapz}`);
    if (set.refused) {
      await frames(page, 5);
      return { refused: set.refused, decoded: await page.evaluate(() => raycaster.share.last_decode()),
               error: (await state(page)).error, framesBefore: f0, framesAfter: (await state(page)).frames };
    }
    await page.waitForFunction((n, before) => {
      const d = raycaster.share.last_decode();
      const e = raycaster.main.debug_state().error || '';
      return d && d.chars === n && d.outcome !== 'reading' && /^Link: /.test(e) && e !== before;
    }, { timeout: 60000, polling: 50 }, mapz.length, s0.error || '');
    const s = await state(page);
    const decoded = await page.evaluate(() => raycaster.share.last_decode());
    const maxGapMs = await page.evaluate(() => { window.__gaps.on = false; return window.__gaps.max; });
    await frames(page, 5);
    const f1 = (await state(page)).frames;
    const heapAfter = await heapMB(page);
    const text = await page.$eval('#error', (e) => (e.hidden ? null : e.textContent));
    return { error: s.error, shown: text, map: s.map, decoded, framesBefore: f0, framesAfter: f1, heapBefore, heapAfter,
             hashLength: set.length, maxGapMs };
  };

  /** `linkOn` on a page of its own. */
  const tryLink = async (mapz, extra = '') => {
    const page = await open();
    try { return await linkOn(page, mapz, extra); } finally { await page.close(); }
  };

  const checkLine = (r, what) => {
    assert(r.shown === r.error, `${what}: the page shows ${JSON.stringify(r.shown)}, the state has ${JSON.stringify(r.error)}`);
    assert(!/\n/.test(r.error) && r.error.length < 400, `${what}: not one short line: ${r.error.length} characters`);
    assert(!/[A-Za-z0-9_-]{41}/.test(r.error), `${what}: a value is quoted past 40 characters: ${r.error}`);
    assert((r.error.match(/Link: /g) || []).length === 1, `${what}: the source is named more than once: ${r.error}`);
    assert(r.map === 'courtyard', `${what}: the map is ${r.map}, not the default`);
    assert(r.framesAfter >= r.framesBefore + 5, `${what}: the page stopped drawing (${r.framesBefore} -> ${r.framesAfter} frames)`);
  };

  const heapLine = (r) => (r.heapBefore === null
    ? 'heap: no API in this engine (Firefox over WebDriver BiDi), the byte count bounds it'
    : `heap after a GC ${r.heapBefore.toFixed(1)} MB before, ${r.heapAfter.toFixed(1)} MB after`);
  const checkHeap = (r, what) => {
    if (r.heapBefore === null) return;
    assert(r.heapAfter - r.heapBefore < HEAP_SLACK_MB,
      `${what}: the heap grew from ${r.heapBefore.toFixed(1)} to ${r.heapAfter.toFixed(1)} MB`);
  };

  for (const [what, rows] of [['200 MB', 40000], ['1 GB', 200000]]) {
    await check(`hostile link: a mapz of ${what} of rows (the report's) is refused before inflating, frames go on, the heap stays`, async () => {
      const { bytes, inflated } = repeatedRows(5000, rows, 2000);
      const mapz = b64url(bytes);
      assert(mapz.length > MAX_LINK_CHARS, `the fragment is only ${mapz.length} characters`);
      const r = await tryLink(mapz);
      if (r.refused) {
        // the engine did not take the URL: the page went on as it was
        console.log(`       ${mapz.length}-character mapz: this engine refuses a URL this long (${r.refused.slice(0, 80)}); ` +
                    `the page never saw it`);
        assert(r.decoded === null && !r.error, `a refused URL reached the page: ${JSON.stringify(r.decoded)} ${r.error}`);
        assert(r.framesAfter >= r.framesBefore + 5, `${what}: the page stopped drawing (${r.framesBefore} -> ${r.framesAfter} frames)`);
        return;
      }
      console.log(`       ${mapz.length}-character mapz (${(inflated / 1e6).toFixed(0)} MB of rows 5000 cells wide once inflated; ` +
                  `location.hash ${r.hashLength} characters): inflated ${r.decoded.inflated} bytes; ${heapLine(r)}; ` +
                  `longest frame gap ${r.maxGapMs.toFixed(0)} ms; "${r.error}"`);
      checkLine(r, what);
      // the page may not have taken the whole fragment (an engine's URL
      // limit): whatever it took is refused by its length
      assert(r.decoded.outcome === 'too-long', `${what}: the decoder's outcome is ${r.decoded.outcome}`);
      assert(r.decoded.inflated === 0, `${what}: ${r.decoded.inflated} bytes inflated`);
      assert(new RegExp(`^Link: mapz=[A-Za-z0-9_-]{40}\\.\\.\\.: ${r.decoded.chars} characters, longer than any link the page writes ` +
                        `\\(${MAX_LINK_CHARS}\\): not decompressed \\(defaults used for those\\)$`).test(r.error), `${what}: ${r.error}`);
      checkHeap(r, what);
    }, 120000);
  }

  await check('hostile link: a map bomb within a link\'s length stops inflating past the largest map, frames go on, the heap stays', async () => {
    // rows 65,536 cells wide compress about 1000:1: 20 MB in under 32,768 characters
    const { bytes, inflated } = repeatedRows(65536, 300, 60);
    const mapz = b64url(bytes);
    assert(mapz.length <= MAX_LINK_CHARS && inflated > MAX_MAP_BYTES + MAX_OVERSHOOT,
      `the bomb is ${mapz.length} characters for ${inflated} bytes`);
    const r = await tryLink(mapz);
    console.log(`       ${mapz.length}-character mapz (${(inflated / 1e6).toFixed(1)} MB once inflated): inflated ${r.decoded.inflated} bytes ` +
                `(bound ${MAX_MAP_BYTES}); ${heapLine(r)}; longest frame gap ${r.maxGapMs.toFixed(0)} ms; "${r.error}"`);
    checkLine(r, 'the bomb');
    assert(r.decoded.outcome === 'too-big', `the decoder's outcome is ${r.decoded.outcome}`);
    assert(r.decoded.inflated > MAX_MAP_BYTES && r.decoded.inflated <= MAX_MAP_BYTES + MAX_OVERSHOOT,
      `${r.decoded.inflated} bytes inflated; the bound is ${MAX_MAP_BYTES} and one read more`);
    assert(new RegExp(`^Link: mapz=[A-Za-z0-9_-]{40}\\.\\.\\.: the link's map is larger than 4096x4096 cells ` +
                      `\\(more than ${MAX_MAP_BYTES} bytes once decompressed\\) \\(defaults used for those\\)$`).test(r.error), r.error);
    checkHeap(r, 'the bomb');
  }, 90000);

  // bad mapz texts and bad maps: each message its own
  const good = zlib.deflateRawSync(Buffer.from('#####\n#@..#\n#...#\n#####\n'), { level: 9 });
  const goodZ = b64url(good);
  // a cut: the first half of the text (a length base64 allows)
  let cut = goodZ.slice(0, Math.floor(goodZ.length / 2));
  if (cut.length % 4 === 1) cut = cut.slice(0, -1);
  // altered: the first block's type set to 3, which RFC 1951 reserves
  const altered = Buffer.from(good);
  altered[0] |= 6;
  const cases = [
    ['a cut mapz', cut, '', 'cut', /^Link: mapz=[^:]*: the compressed map ends early \(the link is cut\) \(defaults used for those\)$/],
    ['an altered mapz', b64url(altered), '', 'not-deflate', /^Link: mapz=[^:]*: not DEFLATE-compressed data \(the link is altered\) \(defaults used for those\)$/],
    ['a mapz that is not UTF-8', b64url(zlib.deflateRawSync(Buffer.from([0x23, 0x40, 0xff, 0xfe, 0x0a]))), '', 'not-utf8',
     /^Link: mapz=[^:]*: the map in it is not UTF-8 text \(the link is altered\) \(defaults used for those\)$/],
    ['a mapz that is not base64url', `${goodZ.slice(0, 5)}~${goodZ.slice(6)}`, '', 'not-base64url',
     /^Link: mapz=[^:]*: not base64url: "~" at character 6 \(the link is altered\) \(defaults used for those\)$/],
    ['a ragged map', b64url(zlib.deflateRawSync(Buffer.from('#####\n#@.#\n#####\n'))), 'map=my%20map.txt&', 'ok',
     /^Link: map=my map\.txt: line 2, column 5: ragged row: 4 columns, expected 5 like line 1 \(defaults used for those\)$/],
    ['a map of 4097 rows', b64url(zlib.deflateRawSync(Buffer.from('#@#\n'.repeat(4097)))), '', 'ok',
     /^Link: map=shared map: line 4097, column 1: the map has more than 4096 rows \(defaults used for those\)$/],
  ];
  await check('hostile link: a cut, an altered, a non-UTF-8, a non-base64url mapz and two bad maps each say so in their own line', async () => {
    // one page, the links one after the other (each replaces the last)
    const page = await open();
    try {
      for (const [what, mapz, extra, outcome, re] of cases) {
        const r = await linkOn(page, mapz, extra);
        console.log(`       ${what}: inflated ${r.decoded.inflated} bytes; "${r.error}"`);
        checkLine(r, what);
        assert(r.decoded.outcome === outcome, `${what}: the decoder's outcome is ${r.decoded.outcome}, expected ${outcome}`);
        assert(re.test(r.error), `${what}: ${r.error}`);
      }
    } finally { await page.close(); }
  }, 120000);
}

module.exports = { hostileLinkChecks };
