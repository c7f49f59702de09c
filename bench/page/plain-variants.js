// Plain JavaScript variants of bench/page/plain-dda.js for `node bench/plain_probe.js`:
// each adds ONE piece of the work raycaster.cast.dda/cast-dda! does to plainDda,
// and two put them all together (ddaFull inlined in the ray loop, ddaFullCall a
// function called per ray, as raycaster.cast's `cast-loop!` calls the walk), so
// that the probe can say which piece costs what of the cljs/JS gap.
// raycaster.bench/plain-probe times them against the cljs walk on the same rays
// and checks their results against it. A transliteration for measurement only:
// the one implementation of the walk stays src/raycaster/cast/dda.cljs.
//
// `b` below is a plain object of typed arrays shaped like a RayBuffer
// (raycaster.bench/js-buffer): n, dirX, dirY, corr, len, dist, hitX, hitY,
// cellX, cellY, tile, side, steps, and cell (the 2-output variants' cell index).
'use strict';
(function () {
  const DDA_SAFE = 0.9999999999999991;          // 1 - 2^-50 (dda.cljs dda-safe)
  const TINY_T = 1.1830521861667747e-271;       // 2^-900 (dda.cljs tiny-t)
  const TWO_500 = 3.273390607896142e+150, TWO_M500 = 3.054936363499605e-151;
  const TWO_600 = 4.149515568880993e+180, TWO_M600 = 2.409919865102884e-181;
  const SIDE_X = 0, SIDE_Y = 1, SIDE_NONE = 2, SIDE_MISS = 2;
  const SPLITTER = 134217729;                   // 2^27 + 1
  const expansion = new Float64Array(16);

  // the cljs side's slow paths (BigInt), never taken on the bench's rays:
  // set by raycaster.bench/plain-probe
  const hooks = { compareCrossingsBig: null, exactInto: null };

  // raycaster.cast.core/dir-scale, scale-lossy?
  function dirScale(gx, gy) {
    const m = Math.max(Math.abs(gx), Math.abs(gy));
    return m > TWO_500 ? TWO_M600 : m < TWO_M500 ? TWO_600 : 1;
  }
  function scaleLossy(gx, gy, k) {
    return k < 1 && (gx * k * TWO_600 !== gx || gy * k * TWO_600 !== gy);
  }

  // raycaster.exact/grow!, grow-product!, compare-crossings (Shewchuk expansions)
  function grow(n, x) {
    let q = x, m = 0;
    for (let i = 0; i < n; i++) {
      const ei = expansion[i], s = q + ei, bv = s - q, h = (q - (s - bv)) + (ei - bv);
      if (h !== 0) expansion[m++] = h;
      q = s;
    }
    expansion[m] = q;
    return m + 1;
  }
  function growProduct(n, a, b) {
    const p = a * b;
    if (a === 0 || b === 0) return n;
    if (Math.abs(p) < 1.2e-271 || Math.abs(a) > 1e290 || Math.abs(b) > 1e290) return -1;
    const c = SPLITTER * a, ah = c - (c - a), al = a - ah;
    const d = SPLITTER * b, bh = d - (d - b), bl = b - bh;
    const err = (((ah * bh - p) + ah * bl) + al * bh) + al * bl;
    return grow(grow(n, err), p);
  }
  function compareCrossings(ox, oy, dx, dy, lx, ly) {
    if (dy === 0) return -1;
    if (dx === 0) return 1;
    const x1 = lx - ox, xb = x1 - lx, x0 = (lx - (x1 - xb)) + (-ox - xb);
    const y1 = ly - oy, yb = y1 - ly, y0 = (ly - (y1 - yb)) + (-oy - yb);
    const fy = dx < 0 ? -Math.abs(dy) : Math.abs(dy);
    const fx = dy < 0 ? Math.abs(dx) : -Math.abs(dx);
    let n = growProduct(0, x1, fy);
    if (n >= 0) n = growProduct(n, x0, fy);
    if (n >= 0) n = growProduct(n, y1, fx);
    if (n >= 0) n = growProduct(n, y0, fx);
    if (n < 0) return hooks.compareCrossingsBig(ox, oy, dx, dy, lx, ly);
    for (let i = n - 1; i >= 0; i--) {
      const v = expansion[i];
      if (v < 0) return -1;
      if (v > 0) return 1;
    }
    return 0;
  }

  // --- one piece each, added to plainDda (2 outputs: b.len, b.cell) -----------

  /** plainDda + the 8 outputs of hit!/miss! (len, hit point, cell, tile, side,
   *  steps) and cast-loop!'s dist = len * corr. */
  function ddaOut8(tiles, w, h, ox, oy, b, maxDist) {
    const n = b.n, dirX = b.dirX, dirY = b.dirY, len = b.len, dist = b.dist, corr = b.corr;
    const hitX = b.hitX, hitY = b.hitY, cellX = b.cellX, cellY = b.cellY, tile = b.tile, side = b.side, steps_ = b.steps;
    const budget = w + h + 4;
    const fx = Math.floor(ox), fy = Math.floor(oy), ex = Math.ceil(ox) - 1, ey = Math.ceil(oy) - 1;
    for (let i = 0; i < n; i++) {
      const dx = dirX[i], dy = dirY[i];
      const sx = dx > 0 ? 1 : dx < 0 ? -1 : 0;
      const sy = dy > 0 ? 1 : dy < 0 ? -1 : 0;
      let cx = dx < 0 ? ex : fx;
      let cy = dy < 0 ? ey : fy;
      if (cx < 0 || cx >= w || cy < 0 || cy >= h) {
        len[i] = 0; hitX[i] = ox; hitY[i] = oy; cellX[i] = -1; cellY[i] = -1; tile[i] = -1; side[i] = SIDE_MISS; steps_[i] = 0;
      } else if (tiles[cy * w + cx] !== 0) {
        len[i] = 0; hitX[i] = ox; hitY[i] = oy; cellX[i] = cx; cellY[i] = cy; tile[i] = tiles[cy * w + cx]; side[i] = SIDE_NONE; steps_[i] = 0;
      } else {
        const tdx = sx === 0 ? Infinity : sx / dx;
        const tdy = sy === 0 ? Infinity : sy / dy;
        let tx = sx > 0 ? (cx + 1 - ox) / dx : sx < 0 ? (cx - ox) / dx : Infinity;
        let ty = sy > 0 ? (cy + 1 - oy) / dy : sy < 0 ? (cy - oy) / dy : Infinity;
        let t = 0, steps = 1, vertical = false;
        for (;;) {
          if (tx < ty) {
            vertical = true;
            cx += sx;
            t = ((sx > 0 ? cx : cx + 1) - ox) / dx;
            tx += tdx;
          } else {
            vertical = false;
            cy += sy;
            t = ((sy > 0 ? cy : cy + 1) - oy) / dy;
            ty += tdy;
          }
          if (t > maxDist) {
            len[i] = maxDist; hitX[i] = ox + dx * maxDist; hitY[i] = oy + dy * maxDist;
            cellX[i] = -1; cellY[i] = -1; tile[i] = -1; side[i] = SIDE_MISS; steps_[i] = steps; break;
          }
          const lx = sx > 0 ? cx : cx + 1, ly = sy > 0 ? cy : cy + 1;
          if (cx < 0 || cx >= w || cy < 0 || cy >= h) {
            len[i] = t; hitX[i] = vertical ? lx : ox + dx * t; hitY[i] = vertical ? oy + dy * t : ly;
            cellX[i] = -1; cellY[i] = -1; tile[i] = -1; side[i] = SIDE_MISS; steps_[i] = steps; break;
          }
          const k = cy * w + cx, tk = tiles[k];
          if (tk !== 0) {
            len[i] = t; hitX[i] = vertical ? lx : ox + dx * t; hitY[i] = vertical ? oy + dy * t : ly;
            cellX[i] = cx; cellY[i] = cy; tile[i] = tk; side[i] = vertical ? SIDE_X : SIDE_Y; steps_[i] = steps; break;
          }
          if (steps >= budget) {
            len[i] = t; hitX[i] = ox + dx * t; hitY[i] = oy + dy * t;
            cellX[i] = -1; cellY[i] = -1; tile[i] = -1; side[i] = SIDE_MISS; steps_[i] = steps; break;
          }
          steps++;
        }
      }
      dist[i] = len[i] * corr[i];
    }
  }

  /** plainDda + the direction's scaling (dir-scale, scale-lossy?), its norm
   *  and the length l = t * norm (the max-distance test on l). */
  function ddaNorm(tiles, w, h, ox, oy, b, maxDist) {
    const n = b.n, dirX = b.dirX, dirY = b.dirY, outLen = b.len, outCell = b.cell;
    const budget = w + h + 4;
    const fx = Math.floor(ox), fy = Math.floor(oy), ex = Math.ceil(ox) - 1, ey = Math.ceil(oy) - 1;
    for (let i = 0; i < n; i++) {
      const gx = dirX[i], gy = dirY[i];
      const kk = dirScale(gx, gy);
      if (scaleLossy(gx, gy, kk)) { outLen[i] = NaN; outCell[i] = -2; continue; }
      const dx = gx * kk, dy = gy * kk;
      const norm = Math.sqrt(dx * dx + dy * dy);
      const sx = dx > 0 ? 1 : dx < 0 ? -1 : 0;
      const sy = dy > 0 ? 1 : dy < 0 ? -1 : 0;
      let cx = dx < 0 ? ex : fx;
      let cy = dy < 0 ? ey : fy;
      if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = 0; outCell[i] = -1; continue; }
      if (tiles[cy * w + cx] !== 0) { outLen[i] = 0; outCell[i] = cy * w + cx; continue; }
      const tdx = sx === 0 ? Infinity : sx / dx;
      const tdy = sy === 0 ? Infinity : sy / dy;
      let tx = sx > 0 ? (cx + 1 - ox) / dx : sx < 0 ? (cx - ox) / dx : Infinity;
      let ty = sy > 0 ? (cy + 1 - oy) / dy : sy < 0 ? (cy - oy) / dy : Infinity;
      let t = 0, l = 0, steps = 1;
      for (;;) {
        if (tx < ty) {
          cx += sx;
          t = ((sx > 0 ? cx : cx + 1) - ox) / dx;
          tx += tdx;
        } else {
          cy += sy;
          t = ((sy > 0 ? cy : cy + 1) - oy) / dy;
          ty += tdy;
        }
        l = t * norm;
        if (l > maxDist) { outLen[i] = maxDist; outCell[i] = -1; break; }
        if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = l; outCell[i] = -1; break; }
        const k = cy * w + cx;
        if (tiles[k] !== 0) { outLen[i] = l; outCell[i] = k; break; }
        if (steps >= budget) { outLen[i] = l; outCell[i] = -1; break; }
        steps++;
      }
    }
  }

  /** plainDda with the cljs walk's loop state: the next lines lx, ly carried,
   *  the crossed line's parameter t-x / t-y computed afresh from the line at
   *  each step (one division), no running sums. */
  function ddaFresh(tiles, w, h, ox, oy, b, maxDist) {
    const n = b.n, dirX = b.dirX, dirY = b.dirY, outLen = b.len, outCell = b.cell;
    const budget = w + h + 4;
    const fx = Math.floor(ox), fy = Math.floor(oy), ex = Math.ceil(ox) - 1, ey = Math.ceil(oy) - 1;
    for (let i = 0; i < n; i++) {
      const dx = dirX[i], dy = dirY[i];
      const sx = dx > 0 ? 1 : dx < 0 ? -1 : 0;
      const sy = dy > 0 ? 1 : dy < 0 ? -1 : 0;
      let cx = dx < 0 ? ex : fx;
      let cy = dy < 0 ? ey : fy;
      if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = 0; outCell[i] = -1; continue; }
      if (tiles[cy * w + cx] !== 0) { outLen[i] = 0; outCell[i] = cy * w + cx; continue; }
      let lx = sx > 0 ? cx + 1 : cx, ly = sy > 0 ? cy + 1 : cy;
      let tx = sx === 0 ? Infinity : (lx - ox) / dx;
      let ty = sy === 0 ? Infinity : (ly - oy) / dy;
      let t = 0, steps = 1;
      for (;;) {
        if (tx < ty) { cx += sx; t = tx; lx += sx; tx = (lx - ox) / dx; }
        else { cy += sy; t = ty; ly += sy; ty = (ly - oy) / dy; }
        if (t > maxDist) { outLen[i] = maxDist; outCell[i] = -1; break; }
        if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = t; outCell[i] = -1; break; }
        const k = cy * w + cx;
        if (tiles[k] !== 0) { outLen[i] = t; outCell[i] = k; break; }
        if (steps >= budget) { outLen[i] = t; outCell[i] = -1; break; }
        steps++;
      }
    }
  }

  /** plainDda + the decision with a float margin (t-x < t-y (1 - 2^-50)) and
   *  the exact tie-break (compare-crossings) in between; the tiny-t guard. */
  function ddaMargin(tiles, w, h, ox, oy, b, maxDist) {
    const n = b.n, dirX = b.dirX, dirY = b.dirY, outLen = b.len, outCell = b.cell;
    const budget = w + h + 4;
    const fx = Math.floor(ox), fy = Math.floor(oy), ex = Math.ceil(ox) - 1, ey = Math.ceil(oy) - 1;
    for (let i = 0; i < n; i++) {
      const dx = dirX[i], dy = dirY[i];
      const sx = dx > 0 ? 1 : dx < 0 ? -1 : 0;
      const sy = dy > 0 ? 1 : dy < 0 ? -1 : 0;
      let cx = dx < 0 ? ex : fx;
      let cy = dy < 0 ? ey : fy;
      if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = 0; outCell[i] = -1; continue; }
      if (tiles[cy * w + cx] !== 0) { outLen[i] = 0; outCell[i] = cy * w + cx; continue; }
      const tdx = sx === 0 ? Infinity : sx / dx;
      const tdy = sy === 0 ? Infinity : sy / dy;
      let tx = sx > 0 ? (cx + 1 - ox) / dx : sx < 0 ? (cx - ox) / dx : Infinity;
      let ty = sy > 0 ? (cy + 1 - oy) / dy : sy < 0 ? (cy - oy) / dy : Infinity;
      const safe = Math.min(tx, ty) < TINY_T ? 0 : DDA_SAFE;
      let t = 0, steps = 1;
      for (;;) {
        const vertical = tx < ty * safe ? true : ty < tx * safe ? false
          : compareCrossings(ox, oy, dx, dy, sx > 0 ? cx + 1 : cx, sy > 0 ? cy + 1 : cy) < 0;
        if (vertical) {
          cx += sx;
          t = ((sx > 0 ? cx : cx + 1) - ox) / dx;
          tx += tdx;
        } else {
          cy += sy;
          t = ((sy > 0 ? cy : cy + 1) - oy) / dy;
          ty += tdy;
        }
        if (t > maxDist) { outLen[i] = maxDist; outCell[i] = -1; break; }
        if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = t; outCell[i] = -1; break; }
        const k = cy * w + cx;
        if (tiles[k] !== 0) { outLen[i] = t; outCell[i] = k; break; }
        if (steps >= budget) { outLen[i] = t; outCell[i] = -1; break; }
        steps++;
      }
    }
  }

  /** plainDda's walk as a function called once per ray with cast-dda!'s 8
   *  arguments (b i tiles w h ox oy max-dist). */
  function ddaCallWalk(b, i, tiles, w, h, ox, oy, maxDist) {
    const outLen = b.len, outCell = b.cell;
    const budget = w + h + 4;
    const dx = b.dirX[i], dy = b.dirY[i];
    const sx = dx > 0 ? 1 : dx < 0 ? -1 : 0;
    const sy = dy > 0 ? 1 : dy < 0 ? -1 : 0;
    let cx = dx < 0 ? Math.ceil(ox) - 1 : Math.floor(ox);
    let cy = dy < 0 ? Math.ceil(oy) - 1 : Math.floor(oy);
    if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = 0; outCell[i] = -1; return; }
    if (tiles[cy * w + cx] !== 0) { outLen[i] = 0; outCell[i] = cy * w + cx; return; }
    const tdx = sx === 0 ? Infinity : sx / dx;
    const tdy = sy === 0 ? Infinity : sy / dy;
    let tx = sx > 0 ? (cx + 1 - ox) / dx : sx < 0 ? (cx - ox) / dx : Infinity;
    let ty = sy > 0 ? (cy + 1 - oy) / dy : sy < 0 ? (cy - oy) / dy : Infinity;
    let t = 0, steps = 1;
    for (;;) {
      if (tx < ty) {
        cx += sx;
        t = ((sx > 0 ? cx : cx + 1) - ox) / dx;
        tx += tdx;
      } else {
        cy += sy;
        t = ((sy > 0 ? cy : cy + 1) - oy) / dy;
        ty += tdy;
      }
      if (t > maxDist) { outLen[i] = maxDist; outCell[i] = -1; return; }
      if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = t; outCell[i] = -1; return; }
      const k = cy * w + cx;
      if (tiles[k] !== 0) { outLen[i] = t; outCell[i] = k; return; }
      if (steps >= budget) { outLen[i] = t; outCell[i] = -1; return; }
      steps++;
    }
  }
  function ddaCall(tiles, w, h, ox, oy, b, maxDist) {
    const n = b.n;
    for (let i = 0; i < n; i++) ddaCallWalk(b, i, tiles, w, h, ox, oy, maxDist);
  }

  // --- all of it: cast-dda! transliterated -----------------------------------------

  /** raycaster.cast.dda/cast-dda! in JavaScript, line for line: ray i of b. */
  function ddaFullWalk(b, i, tiles, w, h, ox, oy, maxDist) {
    const gx = b.dirX[i], gy = b.dirY[i];
    const kk = dirScale(gx, gy);
    if (scaleLossy(gx, gy, kk)) { hooks.exactInto(b, i, tiles, w, h, ox, oy, gx, gy, maxDist); return; }
    const dx = gx * kk, dy = gy * kk;
    const norm = Math.sqrt(dx * dx + dy * dy);
    const sx = dx > 0 ? 1 : dx < 0 ? -1 : 0;
    const sy = dy > 0 ? 1 : dy < 0 ? -1 : 0;
    const cx0 = dx < 0 ? Math.ceil(ox) - 1 : Math.floor(ox);
    const cy0 = dy < 0 ? Math.ceil(oy) - 1 : Math.floor(oy);
    const lx0 = sx > 0 ? cx0 + 1 : cx0;
    const ly0 = sy > 0 ? cy0 + 1 : cy0;
    const tx0 = sx === 0 ? Infinity : (lx0 - ox) / dx;
    const ty0 = sy === 0 ? Infinity : (ly0 - oy) / dy;
    const safe = Math.min(tx0, ty0) < TINY_T ? 0 : DDA_SAFE;
    const budget = w + h + 4;
    if (!(cx0 >= 0 && cx0 < w && cy0 >= 0 && cy0 < h)) {
      b.len[i] = 0; b.hitX[i] = ox; b.hitY[i] = oy; b.cellX[i] = -1; b.cellY[i] = -1; b.tile[i] = -1; b.side[i] = SIDE_MISS; b.steps[i] = 0;
      return;
    }
    if (tiles[cy0 * w + cx0] !== 0) {
      b.len[i] = 0; b.hitX[i] = ox; b.hitY[i] = oy; b.cellX[i] = cx0; b.cellY[i] = cy0; b.tile[i] = tiles[cy0 * w + cx0]; b.side[i] = SIDE_NONE; b.steps[i] = 0;
      return;
    }
    let cx = cx0, cy = cy0, lx = lx0, ly = ly0, tx = tx0, ty = ty0, steps = 1;
    for (;;) {
      const vertical = tx < ty * safe ? true : ty < tx * safe ? false
        : compareCrossings(ox, oy, dx, dy, lx, ly) < 0;
      const ncx = vertical ? cx + sx : cx;
      const ncy = vertical ? cy : cy + sy;
      const t = vertical ? tx : ty;
      const l = t * norm;
      if (l > maxDist) {
        const s = maxDist / norm;
        b.len[i] = maxDist; b.hitX[i] = ox + dx * s; b.hitY[i] = oy + dy * s; b.cellX[i] = -1; b.cellY[i] = -1; b.tile[i] = -1; b.side[i] = SIDE_MISS; b.steps[i] = steps;
        return;
      }
      if (!(ncx >= 0 && ncx < w && ncy >= 0 && ncy < h)) {
        if (vertical) { b.len[i] = l; b.hitX[i] = lx; b.hitY[i] = oy + dy * t; }
        else { b.len[i] = l; b.hitX[i] = ox + dx * t; b.hitY[i] = ly; }
        b.cellX[i] = -1; b.cellY[i] = -1; b.tile[i] = -1; b.side[i] = SIDE_MISS; b.steps[i] = steps;
        return;
      }
      if (tiles[ncy * w + ncx] !== 0) {
        if (vertical) { b.len[i] = l; b.hitX[i] = lx; b.hitY[i] = oy + dy * t; b.side[i] = SIDE_X; }
        else { b.len[i] = l; b.hitX[i] = ox + dx * t; b.hitY[i] = ly; b.side[i] = SIDE_Y; }
        b.cellX[i] = ncx; b.cellY[i] = ncy; b.tile[i] = tiles[ncy * w + ncx]; b.steps[i] = steps;
        return;
      }
      if (steps >= budget) {
        b.len[i] = l; b.hitX[i] = ox + dx * t; b.hitY[i] = oy + dy * t; b.cellX[i] = -1; b.cellY[i] = -1; b.tile[i] = -1; b.side[i] = SIDE_MISS; b.steps[i] = steps;
        return;
      }
      if (vertical) { lx = lx + sx; tx = (lx - ox) / dx; } else { ly = ly + sy; ty = (ly - oy) / dy; }
      cx = ncx; cy = ncy; steps++;
    }
  }

  /** cast-loop! over ddaFullWalk: the walk called per ray, then dist. */
  function ddaFullCall(tiles, w, h, ox, oy, b, maxDist) {
    const n = b.n, len = b.len, dist = b.dist, corr = b.corr;
    for (let i = 0; i < n; i++) {
      ddaFullWalk(b, i, tiles, w, h, ox, oy, maxDist);
      dist[i] = len[i] * corr[i];
    }
  }

  /** ddaFullCall with the walk inlined into the loop over rays (by hand). */
  function ddaFull(tiles, w, h, ox, oy, b, maxDist) {
    const n = b.n, dirX = b.dirX, dirY = b.dirY, len = b.len, dist = b.dist, corr = b.corr;
    const hitX = b.hitX, hitY = b.hitY, cellX = b.cellX, cellY = b.cellY, tile = b.tile, side = b.side, steps_ = b.steps;
    const budget = w + h + 4;
    for (let i = 0; i < n; i++) {
      const gx = dirX[i], gy = dirY[i];
      const kk = dirScale(gx, gy);
      if (scaleLossy(gx, gy, kk)) {
        hooks.exactInto(b, i, tiles, w, h, ox, oy, gx, gy, maxDist);
      } else {
        const dx = gx * kk, dy = gy * kk;
        const norm = Math.sqrt(dx * dx + dy * dy);
        const sx = dx > 0 ? 1 : dx < 0 ? -1 : 0;
        const sy = dy > 0 ? 1 : dy < 0 ? -1 : 0;
        const cx0 = dx < 0 ? Math.ceil(ox) - 1 : Math.floor(ox);
        const cy0 = dy < 0 ? Math.ceil(oy) - 1 : Math.floor(oy);
        const lx0 = sx > 0 ? cx0 + 1 : cx0;
        const ly0 = sy > 0 ? cy0 + 1 : cy0;
        const tx0 = sx === 0 ? Infinity : (lx0 - ox) / dx;
        const ty0 = sy === 0 ? Infinity : (ly0 - oy) / dy;
        const safe = Math.min(tx0, ty0) < TINY_T ? 0 : DDA_SAFE;
        if (!(cx0 >= 0 && cx0 < w && cy0 >= 0 && cy0 < h)) {
          len[i] = 0; hitX[i] = ox; hitY[i] = oy; cellX[i] = -1; cellY[i] = -1; tile[i] = -1; side[i] = SIDE_MISS; steps_[i] = 0;
        } else if (tiles[cy0 * w + cx0] !== 0) {
          len[i] = 0; hitX[i] = ox; hitY[i] = oy; cellX[i] = cx0; cellY[i] = cy0; tile[i] = tiles[cy0 * w + cx0]; side[i] = SIDE_NONE; steps_[i] = 0;
        } else {
          let cx = cx0, cy = cy0, lx = lx0, ly = ly0, tx = tx0, ty = ty0, steps = 1;
          for (;;) {
            const vertical = tx < ty * safe ? true : ty < tx * safe ? false
              : compareCrossings(ox, oy, dx, dy, lx, ly) < 0;
            const ncx = vertical ? cx + sx : cx;
            const ncy = vertical ? cy : cy + sy;
            const t = vertical ? tx : ty;
            const l = t * norm;
            if (l > maxDist) {
              const s = maxDist / norm;
              len[i] = maxDist; hitX[i] = ox + dx * s; hitY[i] = oy + dy * s; cellX[i] = -1; cellY[i] = -1; tile[i] = -1; side[i] = SIDE_MISS; steps_[i] = steps;
              break;
            }
            if (!(ncx >= 0 && ncx < w && ncy >= 0 && ncy < h)) {
              if (vertical) { len[i] = l; hitX[i] = lx; hitY[i] = oy + dy * t; }
              else { len[i] = l; hitX[i] = ox + dx * t; hitY[i] = ly; }
              cellX[i] = -1; cellY[i] = -1; tile[i] = -1; side[i] = SIDE_MISS; steps_[i] = steps;
              break;
            }
            if (tiles[ncy * w + ncx] !== 0) {
              if (vertical) { len[i] = l; hitX[i] = lx; hitY[i] = oy + dy * t; side[i] = SIDE_X; }
              else { len[i] = l; hitX[i] = ox + dx * t; hitY[i] = ly; side[i] = SIDE_Y; }
              cellX[i] = ncx; cellY[i] = ncy; tile[i] = tiles[ncy * w + ncx]; steps_[i] = steps;
              break;
            }
            if (steps >= budget) {
              len[i] = l; hitX[i] = ox + dx * t; hitY[i] = oy + dy * t; cellX[i] = -1; cellY[i] = -1; tile[i] = -1; side[i] = SIDE_MISS; steps_[i] = steps;
              break;
            }
            if (vertical) { lx = lx + sx; tx = (lx - ox) / dx; } else { ly = ly + sy; ty = (ly - oy) / dy; }
            cx = ncx; cy = ncy; steps++;
          }
        }
      }
      dist[i] = len[i] * corr[i];
    }
  }

  window.plainVariants = {
    hooks,
    // name -> [fn (tiles w h ox oy b maxDist), outputs: 2 (b.len, b.cell) or 8, what it adds to plainDda]
    variants: {
      out8: [ddaOut8, 8, 'the 8 outputs of hit!/miss! and dist = len * corr'],
      norm: [ddaNorm, 2, 'direction scaling and norm, l = t * norm'],
      fresh: [ddaFresh, 2, 'the loop state of cast-dda!: lines carried, t afresh from the line'],
      margin: [ddaMargin, 2, 'the float margin and the exact tie-break'],
      call: [ddaCall, 2, 'the walk a function called per ray with 8 arguments'],
      full: [ddaFull, 8, 'all of the above, inlined in the ray loop'],
      fullCall: [ddaFullCall, 8, 'all of the above, called per ray (cast-dda! in JS)'],
    },
  };
})();
