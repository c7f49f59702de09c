// A plain JavaScript DDA (Amanatides and Woo 1987), as tight as we can write
// it, for `npm run bench` to compare with raycaster.cast's :dda. Same
// semantics: unit directions in, the ray starts in the cell it faces (on an
// edge, moving negative, the cell before it), the length at a crossing is
// recomputed from the crossed line, a ray that leaves the map misses (cell -1)
// at its exit length; `maxDist` caps the length as in the cljs caster.
'use strict';
function plainDda(tiles, w, h, ox, oy, dirX, dirY, n, maxDist, outLen, outCell) {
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
    // every local is a number from the start (a `let t;` inside the loop
    // would start undefined and make V8 box t at every step)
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
      if (t > maxDist) { outLen[i] = maxDist; outCell[i] = -1; break; }
      if (cx < 0 || cx >= w || cy < 0 || cy >= h) { outLen[i] = t; outCell[i] = -1; break; }
      const k = cy * w + cx;
      if (tiles[k] !== 0) { outLen[i] = t; outCell[i] = k; break; }
      if (steps >= budget) { outLen[i] = t; outCell[i] = -1; break; }
      steps++;
    }
  }
}
window.plainDda = plainDda;
