// wellclear dashboard: where the map's labels go and which tracks are drawn
// as one cluster. Pure functions on screen boxes (CSS pixels), no drawing,
// so that app.js calls them once per render and node can run them alone.
'use strict';

const mapLayout = (() => {
  // A uniform grid of boxes {x, y, w, h}: what a new box would overlap.
  function boxGrid(cell) {
    const cells = new Map();
    const key = (i, j) => i * 100003 + j;
    return {
      add(b) {
        const i1 = Math.floor((b.x + b.w) / cell);
        const j1 = Math.floor((b.y + b.h) / cell);
        for (let i = Math.floor(b.x / cell); i <= i1; ++i) {
          for (let j = Math.floor(b.y / cell); j <= j1; ++j) {
            const list = cells.get(key(i, j));
            if (list) list.push(b); else cells.set(key(i, j), [b]);
          }
        }
      },
      // The overlap area of `b` with the boxes in the grid (0: none); stops
      // at the first overlap when `any`. (A box in two cells counts twice:
      // a ranking, not a measure.)
      overlap(b, any) {
        let area = 0;
        const i1 = Math.floor((b.x + b.w) / cell);
        const j1 = Math.floor((b.y + b.h) / cell);
        for (let i = Math.floor(b.x / cell); i <= i1; ++i) {
          for (let j = Math.floor(b.y / cell); j <= j1; ++j) {
            const list = cells.get(key(i, j));
            if (!list) continue;
            for (let k = 0; k < list.length; ++k) {
              const o = list[k];
              const w = Math.min(b.x + b.w, o.x + o.w) - Math.max(b.x, o.x);
              if (w <= 0) continue;
              const h = Math.min(b.y + b.h, o.y + o.h) - Math.max(b.y, o.y);
              if (h <= 0) continue;
              if (any) return w * h;
              area += w * h;
            }
          }
        }
        return area;
      },
    };
  }

  // Candidate top-left corners of a w × h label around an anchor at gap d:
  // below right first (where labels always were), then the other corners and
  // sides.
  function candidates(ax, ay, w, h, d) {
    const s = d * 0.6;
    return [
      [ax + d, ay + s], [ax + d, ay - s - h], [ax + d, ay - h / 2], [ax - d - w, ay + s],
      [ax - d - w, ay - s - h], [ax - d - w, ay - h / 2], [ax - w / 2, ay - d - h],
      [ax - w / 2, ay + d],
    ];
  }

  // Greedy placement. `items`: {id, x, y (anchor), gap (px to the first
  // ring), w, h, forced, rings}, in priority order. `fixed`: boxes already
  // there (alert labels, cluster counts). `markers`: the symbols' boxes,
  // which a label avoids when it can. A label takes the first candidate, ring
  // by ring, that overlaps no label and no marker, else the first that
  // overlaps no label; an item that finds none is left out — unless it is
  // `forced` (an object of an active alert), which takes the candidate of
  // least overlap. Returns the placed boxes {id, x, y, w, h, item, leader}
  // (leader: placed away from the first ring, so drawn with a line).
  function placeLabels(items, { width, height, fixed = [], markers = [] }) {
    const labels = boxGrid(64);
    const symbols = boxGrid(64);
    for (const b of fixed) labels.add(b);
    for (const b of markers) symbols.add(b);
    const inside = (b) => b.x >= 0 && b.y >= 0 && b.x + b.w <= width && b.y + b.h <= height;
    const placed = [];
    for (const it of items) {
      const rings = it.rings || 1;
      let chosen = null;
      let fallback = null;
      let best = null;
      for (let k = 0; k < rings && !chosen; ++k) {
        const d = it.gap + k * (it.h * 0.8 + 6);
        for (const [x, y] of candidates(it.x, it.y, it.w, it.h, d)) {
          const b = { x, y, w: it.w, h: it.h, ring: k };
          if (!inside(b)) continue;
          if (labels.overlap(b, true) > 0) {
            if (it.forced) {
              const area = labels.overlap(b, false);
              if (!best || area < best.area) best = { box: b, area };
            }
            continue;
          }
          if (symbols.overlap(b, true) === 0) { chosen = b; break; }
          if (!fallback) fallback = b;
        }
        if (!chosen && fallback && k === 0) chosen = fallback;
      }
      chosen = chosen || fallback || (it.forced && best ? best.box : null);
      if (!chosen) continue;
      labels.add(chosen);
      placed.push({
        id: it.id, x: chosen.x, y: chosen.y, w: it.w, h: it.h, item: it, leader: chosen.ring > 0,
      });
    }
    return placed;
  }

  // Clusters of circles {x, y, r} (screen px) packed too close to read:
  // two are linked when their centres are closer than `near` px, or when
  // their circles overlap by half while both are small (< `small` px) —
  // searched in the 3 × 3 cells of `near` px around each —, unless the
  // link would make a group wider or taller than `span` px (so that a dense
  // sky gives many readable clusters, not one circle over everything); a
  // connected group of at least `min` is a cluster. Returns
  // [{members: [indices], x, y, r}] with the circle enclosing every member's.
  function clusterCircles(circles, { near = 18, small = 40, min = 3, span = 64 } = {}) {
    const n = circles.length;
    const parent = new Int32Array(n);
    const box = new Float64Array(4 * n);  // x0, y0, x1, y1 of each root's group
    circles.forEach((c, i) => {
      parent[i] = i;
      box[4 * i] = c.x; box[4 * i + 1] = c.y; box[4 * i + 2] = c.x; box[4 * i + 3] = c.y;
    });
    const find = (i) => {
      while (parent[i] !== i) { parent[i] = parent[parent[i]]; i = parent[i]; }
      return i;
    };
    const link = (i, j) => {
      const a = find(i);
      const b = find(j);
      if (a === b) return;
      const x0 = Math.min(box[4 * a], box[4 * b]);
      const y0 = Math.min(box[4 * a + 1], box[4 * b + 1]);
      const x1 = Math.max(box[4 * a + 2], box[4 * b + 2]);
      const y1 = Math.max(box[4 * a + 3], box[4 * b + 3]);
      if (x1 - x0 > span || y1 - y0 > span) return;
      parent[a] = b;
      box[4 * b] = x0; box[4 * b + 1] = y0; box[4 * b + 2] = x1; box[4 * b + 3] = y1;
    };
    const grid = new Map();
    const key = (i, j) => i * 100003 + j;
    circles.forEach((c, i) => {
      const k = key(Math.floor(c.x / near), Math.floor(c.y / near));
      const list = grid.get(k);
      if (list) list.push(i); else grid.set(k, [i]);
    });
    circles.forEach((c, i) => {
      const ci = Math.floor(c.x / near);
      const cj = Math.floor(c.y / near);
      for (let di = -1; di <= 1; ++di) {
        for (let dj = -1; dj <= 1; ++dj) {
          const list = grid.get(key(ci + di, cj + dj));
          if (!list) continue;
          for (const j of list) {
            if (j <= i) continue;
            const o = circles[j];
            const dx = c.x - o.x;
            const dy = c.y - o.y;
            const d2 = dx * dx + dy * dy;  // (Math.hypot is slow)
            const half = 0.5 * (c.r + o.r);
            if (d2 < near * near || (c.r < small && o.r < small && d2 < half * half)) link(i, j);
          }
        }
      }
    });
    const groups = new Map();
    for (let i = 0; i < n; ++i) {
      const root = find(i);
      const list = groups.get(root);
      if (list) list.push(i); else groups.set(root, [i]);
    }
    const clusters = [];
    for (const members of groups.values()) {
      if (members.length < min) continue;
      let x0 = Infinity; let y0 = Infinity; let x1 = -Infinity; let y1 = -Infinity;
      for (const i of members) {
        const c = circles[i];
        x0 = Math.min(x0, c.x - c.r); x1 = Math.max(x1, c.x + c.r);
        y0 = Math.min(y0, c.y - c.r); y1 = Math.max(y1, c.y + c.r);
      }
      const x = (x0 + x1) / 2;
      const y = (y0 + y1) / 2;
      let r = 0;
      for (const i of members) {
        const c = circles[i];
        r = Math.max(r, Math.hypot(c.x - x, c.y - y) + c.r);
      }
      clusters.push({ members, x, y, r });
    }
    return clusters;
  }

  return { placeLabels, clusterCircles, boxGrid };
})();

if (typeof module !== 'undefined') module.exports = mapLayout;
