// wellclear dashboard: where the map's labels go and which tracks are drawn
// as one cluster. Pure functions on screen boxes (CSS pixels), no drawing,
// so that app.js calls them once per render and node can run them alone.
'use strict';

const mapLayout = (() => {
  // A uniform grid of boxes {x, y, w, h}: what a new box would overlap.
  function boxGrid(cell) {
    const cells = new Map();
    const keysOf = (b, visit) => {
      const i0 = Math.floor(b.x / cell);
      const i1 = Math.floor((b.x + b.w) / cell);
      const j0 = Math.floor(b.y / cell);
      const j1 = Math.floor((b.y + b.h) / cell);
      for (let i = i0; i <= i1; ++i) {
        for (let j = j0; j <= j1; ++j) if (visit(i * 100003 + j) === false) return false;
      }
      return true;
    };
    return {
      add(b) {
        keysOf(b, (k) => {
          const list = cells.get(k);
          if (list) list.push(b); else cells.set(k, [b]);
        });
      },
      // The overlap area of `b` with the boxes in the grid (0: none); stops
      // at the first overlap when `any`.
      overlap(b, any) {
        let area = 0;
        keysOf(b, (k) => {
          const list = cells.get(k);
          if (!list) return true;
          for (const o of list) {
            const w = Math.min(b.x + b.w, o.x + o.w) - Math.max(b.x, o.x);
            const h = Math.min(b.y + b.h, o.y + o.h) - Math.max(b.y, o.y);
            if (w > 0 && h > 0) {
              area += w * h;
              if (any) return false;
            }
          }
          return true;
        });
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
  // their circles overlap by half while both are small (< `small` px); a
  // connected group of at least `min` is a cluster. Returns
  // [{members: [indices], x, y, r}] with the circle enclosing every member's.
  function clusterCircles(circles, { near = 18, small = 40, min = 3 } = {}) {
    const n = circles.length;
    const parent = new Int32Array(n);
    for (let i = 0; i < n; ++i) parent[i] = i;
    const find = (i) => {
      while (parent[i] !== i) { parent[i] = parent[parent[i]]; i = parent[i]; }
      return i;
    };
    const cell = Math.max(near, small);
    const grid = new Map();
    circles.forEach((c, i) => {
      const k = Math.floor(c.x / cell) * 100003 + Math.floor(c.y / cell);
      const list = grid.get(k);
      if (list) list.push(i); else grid.set(k, [i]);
    });
    circles.forEach((c, i) => {
      const ci = Math.floor(c.x / cell);
      const cj = Math.floor(c.y / cell);
      for (let di = -1; di <= 1; ++di) {
        for (let dj = -1; dj <= 1; ++dj) {
          for (const j of grid.get((ci + di) * 100003 + cj + dj) || []) {
            if (j <= i) continue;
            const o = circles[j];
            const d = Math.hypot(c.x - o.x, c.y - o.y);
            const linked = d < near || (c.r < small && o.r < small && d < 0.5 * (c.r + o.r));
            if (linked) parent[find(i)] = find(j);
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
