// Depth contours of a bathymetry grid (rows by north, columns by east) by marching squares.

/** Round contour levels, about `count` of them, strictly inside the grid's depth range. */
export function contourLevels(min, max, count = 8) {
  if (!(max > min)) return [];
  const raw = (max - min) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((k) => k * mag).find((s) => s >= raw) || raw;
  const levels = [];
  for (let v = Math.ceil(min / step) * step; v < max; v += step) if (v > min) levels.push(v);
  return levels;
}

/** Line segments [[n0, e0], [n1, e1]] where the bilinear depth surface crosses `level`. */
export function contourSegments(grid, level) {
  const { north_m: N, east_m: E, depth_m: D } = grid;
  const segs = [];
  const at = (i0, j0, i1, j1) => {
    const a = D[i0][j0];
    const b = D[i1][j1];
    const t = a === b ? 0.5 : (level - a) / (b - a);
    return [N[i0] + t * (N[i1] - N[i0]), E[j0] + t * (E[j1] - E[j0])];
  };
  for (let i = 0; i + 1 < N.length; i++) {
    for (let j = 0; j + 1 < E.length; j++) {
      // corners counter-clockwise: (i,j) (i,j+1) (i+1,j+1) (i+1,j)
      const c = [D[i][j], D[i][j + 1], D[i + 1][j + 1], D[i + 1][j]];
      const code = c.reduce((acc, v, k) => acc | ((v > level ? 1 : 0) << k), 0);
      if (code === 0 || code === 15) continue;
      const edges = [
        () => at(i, j, i, j + 1),
        () => at(i, j + 1, i + 1, j + 1),
        () => at(i + 1, j + 1, i + 1, j),
        () => at(i + 1, j, i, j),
      ];
      const crossed = [0, 1, 2, 3].filter((k) => (code >> k & 1) !== (code >> ((k + 1) % 4) & 1));
      if (crossed.length === 2) segs.push([edges[crossed[0]](), edges[crossed[1]]()]);
      else if (crossed.length === 4) {
        // a saddle: the cell's mean tells whether corners 0 and 2 connect (then the lines cut
        // off corners 1 and 3) or not (then they cut off 0 and 2)
        const mean = (c[0] + c[1] + c[2] + c[3]) / 4;
        const pairs = (mean > level) === (c[0] > level) ? [[0, 1], [2, 3]] : [[3, 0], [1, 2]];
        for (const [p, q] of pairs) segs.push([edges[p](), edges[q]()]);
      }
    }
  }
  return segs;
}

function bracket(axis, x) {
  let i = 0;
  while (i + 2 < axis.length && x > axis[i + 1]) i++;
  const span = axis[i + 1] - axis[i];
  return [i, span > 0 ? Math.min(1, Math.max(0, (x - axis[i]) / span)) : 0];
}

/** Seabed depth at a point, bilinear inside the grid, the nearest edge value outside. */
export function seabedDepth(grid, n, e) {
  const { north_m: N, east_m: E, depth_m: D } = grid;
  if (N.length === 1 && E.length === 1) return D[0][0];
  const [i, u] = N.length > 1 ? bracket(N, n) : [0, 0];
  const [j, v] = E.length > 1 ? bracket(E, e) : [0, 0];
  const i1 = Math.min(i + 1, N.length - 1);
  const j1 = Math.min(j + 1, E.length - 1);
  return (1 - u) * ((1 - v) * D[i][j] + v * D[i][j1]) + u * ((1 - v) * D[i1][j] + v * D[i1][j1]);
}
