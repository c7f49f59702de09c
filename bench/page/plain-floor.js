// The plainest loop over a frame's pixels, for `npm run bench`: every pixel
// of a w x h frame written with one fetch from a 64x64 texture, the texture
// coordinates stepped in 16.16 fixed point along each row (as a floor row's
// are). What one core can do at all for a frame of that size; the bench
// reports the textured frame as a ratio to it (and to its putImageData).
'use strict';

/** Writes every pixel of `out` (a Uint32Array of w * h) from `tex` (a
 *  Uint32Array of 64 * 64) with one fetch each; row y starts at its own
 *  texture point and steps by its own (du, dv), 16.16 fixed point. */
function plainFloor(out, w, h, tex, starts, steps) {
  // deliberate mutation: `out` is the frame's pixels
  let i = 0;
  for (let y = 0; y < h; y++) {
    let u = starts[2 * y], v = starts[2 * y + 1];
    const du = steps[2 * y], dv = steps[2 * y + 1];
    for (let x = 0; x < w; x++) {
      // row (v >> 16) & 63 times 64, plus column (u >> 16) & 63
      out[i++] = tex[((v >>> 10) & 0xfc0) | ((u >>> 16) & 63)];
      u = (u + du) | 0;
      v = (v + dv) | 0;
    }
  }
}

/** Times `plainFloor` on a w x h frame and its putImageData (then a 1-pixel
 *  getImageData, which waits for the put), `samples` samples of at least
 *  `minMs` each after `warm` untimed frames; resolves to {width, height,
 *  loop_ms: [...], blit_ms: [...]}, ms per frame per sample. */
function plainFloorBench(w, h, samples, minMs, warm) {
  const canvas = document.createElement('canvas');
  canvas.width = w; canvas.height = h;
  const ctx = canvas.getContext('2d');
  const bytes = new Uint8ClampedArray(w * h * 4);
  const out = new Uint32Array(bytes.buffer);
  const image = new ImageData(bytes, w, h);
  const tex = new Uint32Array(64 * 64);
  let seed = 12345;
  const rnd = () => { seed = (Math.imul(seed, 1103515245) + 12345) | 0; return seed >>> 0; };
  for (let k = 0; k < tex.length; k++) tex[k] = 0xff000000 | (rnd() & 0xffffff);
  // a floor's rows: nearer rows step faster across the texture
  const starts = new Int32Array(2 * h), steps = new Int32Array(2 * h);
  for (let y = 0; y < h; y++) {
    const d = h / (2 * Math.abs(y - h / 2) + 1);
    starts[2 * y] = rnd() & 0x3fffff; starts[2 * y + 1] = rnd() & 0x3fffff;
    steps[2 * y] = Math.round((d * 65536 * 2) / w); steps[2 * y + 1] = Math.round((d * 65536) / w);
  }
  for (let k = 0; k < warm; k++) { plainFloor(out, w, h, tex, starts, steps); ctx.putImageData(image, 0, 0); }
  const loop = [], blit = [];
  for (let s = 0; s < samples; s++) {
    let n = 0, tl = 0, tb = 0;
    const t0 = performance.now();
    do {
      const a = performance.now();
      plainFloor(out, w, h, tex, starts, steps);
      const b = performance.now();
      ctx.putImageData(image, 0, 0);
      ctx.getImageData(0, 0, 1, 1);
      const c = performance.now();
      tl += b - a; tb += c - b; n++;
    } while (performance.now() - t0 < minMs);
    loop.push(tl / n); blit.push(tb / n);
  }
  return { width: w, height: h, loop_ms: loop, blit_ms: blit };
}
