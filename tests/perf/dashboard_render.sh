#!/usr/bin/env bash
# The dashboard's render time per update (issue 25: ≤ 16 ms with 2,000
# tracks), measured in headless Chromium with the Performance API: the page
# of services/conflict_monitor/web/ (copied as it is into a temporary folder
# and opened from file://, so no monitor, no DDS, no network) gets a script
# after its own that feeds onSnapshot() — the function every /api/snapshot or
# /api/stream event goes through — UPDATES synthetic snapshots: TRACKS radar
# and ADS-B tracks spread uniformly over SPAN × SPAN metres moving at up to
# 15 m/s, 20 vehicles, 10 alerts. The page times panels + map + chart of each
# update with performance.now() (window.wellclearRenderStats()); this prints
# the median, 95th percentile and maximum of the measured updates in the
# page's fitted view ("fit all").
#
#   tests/perf/dashboard_render.sh [--tracks N] [--span M] [--updates K] [--json]
#
#   --tracks N   tracks in each snapshot (default 2000)
#   --span M     side of the square they are spread over, metres (default 3000)
#   --updates K  snapshots measured, 50 ms of snapshot time apart, after 30
#                unmeasured ones (default 200, at most 200)
#   --json       print the page's statistics as JSON only
#
# Exit 0 when measured (a missed target is "missed" in the output), 1 when
# Chromium or the page failed, 2 for a usage error. Needs Debian's chromium.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
tracks=2000
span=3000
updates=200
json=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --tracks) tracks=${2:?--tracks needs a value}; shift 2 ;;
    --span) span=${2:?--span needs a value}; shift 2 ;;
    --updates) updates=${2:?--updates needs a value}; shift 2 ;;
    --json) json=1; shift ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "dashboard_render.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
(( updates <= 200 )) || { echo "dashboard_render.sh: --updates: at most 200 (the page keeps 200 times)" >&2; exit 2; }
for n in "$tracks" "$span" "$updates"; do
  [[ $n =~ ^[0-9]+$ && $n -gt 0 ]] || { echo "dashboard_render.sh: $n: expected a positive integer" >&2; exit 2; }
done
chromium=$(command -v chromium) || { echo "dashboard_render.sh: chromium is not on PATH" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$root"/services/conflict_monitor/web/* "$work"/
cat > "$work/bench.js" <<'EOF'
// Synthetic snapshots into the page's own onSnapshot(), then the statistics.
'use strict';
(() => {
  const q = new URLSearchParams(location.search);
  const N = Number(q.get('tracks'));
  const SPAN = Number(q.get('span'));
  const UPDATES = Number(q.get('updates'));
  let seed = 12345;
  const random = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };
  const t0 = Date.now() * 1e6;
  const tracks = [];
  for (let i = 0; i < N; ++i) {
    const heading = 2 * Math.PI * random();
    const speed = 15 * random();
    const adsb = i % 10 === 0;
    tracks.push({
      track_id: 'T' + i, stamp_ns: t0, source: adsb ? 'ADSB' : 'RADAR',
      external_id: adsb ? (0x400000 + i).toString(16) : '', callsign: adsb ? 'FLT' + i : '',
      position: { x: (random() - 0.5) * SPAN, y: (random() - 0.5) * SPAN },
      velocity: { x: speed * Math.cos(heading), y: speed * Math.sin(heading) },
      radius_m: 2 + 8 * random(), altitude_m: 100 * random(), status: 'CONFIRMED',
      quality: random(), source_stamp_ns: t0, operator_known: false,
      operator_position: { x: 0, y: 0 }, has_altitude: adsb, vertical_speed_mps: 0,
      altitude_source: adsb ? 'PRESSURE' : 'UNKNOWN', category: adsb ? 'MANNED_AIRCRAFT' : 'UNKNOWN',
    });
  }
  const vehicles = [];
  for (let i = 0; i < 20; ++i) {
    vehicles.push({
      vehicle_id: 'uav' + i, stamp_ns: t0, position: { x: (random() - 0.5) * SPAN, y: (random() - 0.5) * SPAN },
      velocity: { x: 3, y: 1 }, command: { x: 3, y: 1 }, max_speed_mps: 6, gain_l: 5,
      safety_radius_m: 5, avoidance_radius_m: 7.5, mode: 'EN_ROUTE', waypoint_index: 0,
      nearest_obstacle_id: 'T' + i, nearest_clearance_m: 4, source_stamp_ns: t0, altitude_m: 30,
      vertical_speed_mps: 0, safety_half_height_m: 10, avoidance_half_height_m: 20, alive: true,
    });
  }
  const levels = ['ADVISORY', 'WARNING', 'CONFLICT'];
  function snapshot(k) {
    const dt = 0.05 * k;
    const stamp = t0 + Math.round(dt * 1e9);
    const moved = tracks.map((t) => ({
      ...t, stamp_ns: stamp,
      position: { x: t.position.x + t.velocity.x * dt, y: t.position.y + t.velocity.y * dt },
    }));
    const alerts = [];
    for (let i = 0; i < 10; ++i) {
      alerts.push({
        first_id: 'T' + i, second_id: 'uav' + i, level: levels[i % 3], distance_m: 12,
        filtered_distance_m: 12, time_to_cpa_s: 3, distance_at_cpa_m: 6, since_ns: t0, stamp_ns: stamp,
        vertical_distance_m: 5, time_to_loss_of_well_clear_s: 2, profile: 'PAPER', begin_ns: t0,
        worst_level: levels[i % 3], min_distance_m: 10,
      });
    }
    return {
      stamp_ns: stamp, vehicles, missions: [], tracks: moved, truth: [], alerts, recent: [],
      separation: { min_distance_m: 12, min_clearance_m: 4, true_min_clearance_m: null,
                    true_min_clearance_run_m: null, true_losses_of_separation: 0 },
      peers: [],
    };
  }
  const done = (result) => {
    const pre = document.createElement('pre');
    pre.id = 'bench';
    pre.textContent = JSON.stringify(result);
    document.body.appendChild(pre);
  };
  // Every update in the load event's task, one after the other: Chromium's
  // virtual time (--virtual-time-budget, which lets the page load and run
  // before --dump-dom) starts after it, and under it performance.now() stands
  // still within a task, so that every render would take 0 ms.
  window.addEventListener('load', () => {
    // WARMUP updates first (the JIT, the text width cache); the page keeps
    // the times of its last 200 updates, so UPDATES <= 200 are all measured.
    // Each snapshot is made as the monitor's would arrive: JSON text, parsed
    // (not timed), then onSnapshot() (timed by the page).
    const WARMUP = 30;
    {
      try {
        for (let k = 0; k < WARMUP + UPDATES; ++k) {
          onSnapshot(JSON.parse(JSON.stringify(snapshot(k))));  // eslint-disable-line no-undef
        }
      } catch (e) { done({ error: String(e) }); return; }
      const stats = window.wellclearRenderStats();
      stats.labels = window.wellclearLabels().length;
      stats.clusters = window.wellclearLabels().filter((l) => l.kind === 'cluster').length;
      stats.scale_px_per_m = window.wellclearView().scale;
      done(stats);
    }
  });
})();
EOF
sed -i 's|<script src="app.js"></script>|<script src="app.js"></script>\n<script src="bench.js"></script>|' "$work/index.html"
grep -q 'bench.js' "$work/index.html" || { echo "dashboard_render.sh: no app.js script tag in index.html" >&2; exit 1; }

budget=3000
url="file://$work/index.html?transport=poll&tracks=$tracks&span=$span&updates=$updates"
dom=$(HOME=$work timeout --kill-after=5 120 "$chromium" --headless --no-sandbox --disable-gpu \
  --no-first-run --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$work/profile" --window-size=1400,900 --virtual-time-budget=$budget \
  --dump-dom "$url" 2>"$work/chromium.log") || { echo "dashboard_render.sh: chromium failed:" >&2; tail -20 "$work/chromium.log" >&2; exit 1; }
stats=$(sed -n 's|.*<pre id="bench">\([^<]*\)</pre>.*|\1|p' <<<"$dom")
[[ -n $stats ]] || { echo "dashboard_render.sh: no statistics from the page" >&2; tail -20 "$work/chromium.log" >&2; exit 1; }
if [[ $stats == *'"error"'* ]]; then echo "dashboard_render.sh: the page failed: $stats" >&2; exit 1; fi
if [[ $json == 1 ]]; then echo "$stats"; exit 0; fi
python3 - "$stats" "$tracks" "$span" <<'EOF'
import json, sys
s = json.loads(sys.argv[1])
met = s["p95_ms"] is not None and s["p95_ms"] <= 16
print(f"dashboard render per update, {s['tracks']} tracks over {sys.argv[3]} m square, "
      f"{s['count']} updates (fit all, {s['scale_px_per_m']:.3f} px/m, {s['labels']} label boxes, "
      f"{s['clusters']} clusters): median {s['median_ms']:.1f} ms, p95 {s['p95_ms']:.1f} ms, "
      f"max {s['max_ms']:.1f} ms; target p95 <= 16 ms: {'met' if met else 'missed'}")
EOF
