// wellclear dashboard: live snapshots of wellclear-monitor (/api/stream,
// Server-Sent Events; /api/snapshot polled once a second when EventSource
// fails) drawn as a map in local metres (labels placed clear of each other
// and crowded tracks clustered by maplayout.js; optional tiles), an alert
// table, the vehicle and service lists, a chart of the minimum clearance and
// a details panel of the object clicked. Plain JS, no dependencies, relative
// URLs only (tiles only from a configured template), so it works offline
// from the binary.
'use strict';

const LEVELS = ['CLEAR', 'ADVISORY', 'WARNING', 'CONFLICT', 'COLLISION'];
const CHART_WINDOW_MS = 5 * 60 * 1000;
const STALE_AFTER_MS = 2000;
const POLL_PERIOD_MS = 1000;
// A vertical speed above this (m/s) gets a climb or descent arrow.
const CLIMB_MPS = 0.5;
// The opacity factor of what lies outside the altitude band.
const OUT_OF_BAND_ALPHA = 0.3;
const BAND_STORAGE_KEY = 'wellclear.dashboard.altitude-band';

// The well-clear profiles: short (alert tables) and long (the header) names.
const PROFILE_SHORT = { PAPER: 'paper', ASTM_F3442: 'F3442', DO365B: 'DO-365B' };
const PROFILE_LONG = { PAPER: 'paper', ASTM_F3442: 'ASTM F3442', DO365B: 'DO-365B' };
// The tag of a track's category on its label; UNKNOWN (or none) has none.
const CATEGORY_TAG = {
  MANNED_AIRCRAFT: 'MANNED', ROTORCRAFT: 'ROTORCRAFT', UAS: 'UAS', BIRD: 'BIRD', BALLOON: 'BALLOON',
};

const css = getComputedStyle(document.documentElement);
const colour = (name) => css.getPropertyValue(name).trim();
const LEVEL_COLOUR = Object.fromEntries(LEVELS.map((l) => [l, colour('--level-' + l)]));
const INK = {
  vehicle: colour('--vehicle'),
  track: colour('--track'),
  truth: colour('--truth'),
  route: colour('--route'),
  grid: colour('--grid'),
  axis: colour('--grid-axis'),
  muted: colour('--muted'),
  text: colour('--ink'),
};

const $ = (id) => document.getElementById(id);
const levelRank = (level) => Math.max(0, LEVELS.indexOf(level));

// ---------------------------------------------------------------- state

const state = {
  snapshot: null,
  separation: [],  // {t_ms, clearance_m, true_m}, oldest first, CHART_WINDOW_MS long
  lastEventMs: 0,  // performance.now() of the last snapshot
  transport: 'stream',
  streamOk: false,  // the EventSource is open
};

// ---------------------------------------------------------------- text helpers

function escapeHtml(text) {
  return String(text).replace(/[&<>"']/g, (c) => ({
    '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;',
  })[c]);
}

function isNumber(x) { return typeof x === 'number' && Number.isFinite(x); }

// Sets an element's HTML only when it changed: an unchanged list costs no
// parse and no layout at each update.
const lastHtml = new WeakMap();
function setHtml(el, html) {
  if (lastHtml.get(el) !== html) {
    el.innerHTML = html;
    lastHtml.set(el, html);
  }
}

function metres(x, digits = 1) { return isNumber(x) ? x.toFixed(digits) + ' m' : '—'; }

function duration(seconds) {
  if (!isNumber(seconds) || seconds < 0) return '—';
  if (seconds < 60) return seconds.toFixed(1) + ' s';
  const m = Math.floor(seconds / 60);
  const s = Math.floor(seconds - 60 * m);
  return m + ' min ' + String(s).padStart(2, '0') + ' s';
}

function clockText(stampNs) {
  if (!isNumber(stampNs)) return '—';
  const d = new Date(stampNs / 1e6);
  return d.toISOString().replace('T', ' ').slice(0, 21) + ' UTC';
}

// 'alt 30 m', 'alt ↑ 30 m' climbing, 'alt ↓ 30 m' descending, 'alt ?' unknown.
function altitudeText(altitude, verticalSpeed) {
  if (!isNumber(altitude)) return 'alt ?';
  const arrow = isNumber(verticalSpeed) && Math.abs(verticalSpeed) > CLIMB_MPS
    ? (verticalSpeed > 0 ? '↑ ' : '↓ ') : '';
  return 'alt ' + arrow + String(Math.round(altitude)) + ' m';
}

// A track's altitude (m above the origin), or null when unknown.
function trackAltitude(t) {
  return t.has_altitude === true && isNumber(t.altitude_m) ? t.altitude_m : null;
}

// A vehicle's altitude, or null from a monitor without altitudes.
function vehicleAltitude(v) { return isNumber(v.altitude_m) ? v.altitude_m : null; }

// The altitude line of a track's label; null from a monitor without
// altitudes (no has_altitude), so that its labels stay as they were.
function trackAltitudeLine(t) {
  if (typeof t.has_altitude !== 'boolean') return null;
  return altitudeText(trackAltitude(t), t.vertical_speed_mps);
}

function vehicleAltitudeLine(v) {
  const altitude = vehicleAltitude(v);
  return altitude === null ? null : altitudeText(altitude, v.vertical_speed_mps);
}

function profileName(profile, long = false) {
  if (typeof profile !== 'string' || !profile) return '';
  return (long ? PROFILE_LONG : PROFILE_SHORT)[profile] || profile;
}

// |z1 − z2| of an alert; '—' when an altitude is unknown (−1) or absent.
function verticalDistance(alert) {
  const d = alert.vertical_distance_m;
  return isNumber(d) && d >= 0 ? metres(d) : '—';
}

// Time to the loss of well clear: 'now' (0), '—' (−1: not within the
// look-ahead, or absent), else seconds.
function timeToLossOfWellClear(alert) {
  const t = alert.time_to_loss_of_well_clear_s;
  if (!isNumber(t) || t < 0) return '—';
  return t === 0 ? 'now' : t.toFixed(1) + ' s';
}

// Whether an altitude lies in [lo, hi] (null = open); an unknown altitude
// (null) is always in.
function inBand(altitude, lo, hi) {
  if (!isNumber(altitude)) return true;
  if (isNumber(lo) && altitude < lo) return false;
  if (isNumber(hi) && altitude > hi) return false;
  return true;
}

function closestApproach(alert) {
  const t = alert.time_to_cpa_s;
  const d = alert.distance_at_cpa_m;
  if (!isNumber(t) || !isNumber(d)) return '—';
  if (t <= 0) return 'now · ' + metres(d);
  return 'in ' + t.toFixed(1) + ' s · ' + metres(d);
}

// ---------------------------------------------------------------- connection

function setConnection(status, detail) {
  const el = $('connection');
  el.dataset.state = status;
  // A replay is live on its own clock (replay.js): say which.
  const replaying = status === 'live' && state.snapshot && state.snapshot.replay;
  $('connection-label').textContent = replaying ? 'replay' : status;
  el.title = detail || '';
}

function onSnapshot(snapshot) {
  state.snapshot = snapshot;
  state.lastEventMs = performance.now();
  recordSeparation(snapshot);
  updateConnection();
  const t0 = performance.now();
  renderPanels(snapshot);
  renderDetails(snapshot);
  attention.update(snapshot);
  map.drawNow();
  chart.draw();
  recordRender(performance.now() - t0);
  // For the other panels (history.js: the alerts to acknowledge).
  window.dispatchEvent(new CustomEvent('wellclear-snapshot', { detail: snapshot }));
}

function updateConnection() {
  const age = performance.now() - state.lastEventMs;
  const via = state.transport === 'stream' ? 'Server-Sent Events' : 'polling /api/snapshot';
  if (state.lastEventMs === 0) {
    setConnection(state.streamOk ? 'connecting' : 'reconnecting', via);
  } else if (state.transport === 'stream' && !state.streamOk) {
    setConnection('reconnecting', via + ', no event for ' + (age / 1000).toFixed(0) + ' s');
  } else if (age <= STALE_AFTER_MS) {
    setConnection('live', via + ', last event ' + Math.round(age) + ' ms ago');
  } else {
    setConnection('stale', via + ', no event for ' + (age / 1000).toFixed(0) + ' s');
  }
}

function parseAndShow(text) {
  let snapshot;
  try {
    snapshot = JSON.parse(text);
  } catch (e) {
    console.warn('dashboard: not JSON:', e);
    return;
  }
  onSnapshot(snapshot);
}

// EventSource reconnects by itself after a dropped connection; it gives up
// (readyState CLOSED) only when the server answers with something other than
// an event stream. Then, or when it never delivered anything after a few
// attempts, poll /api/snapshot instead. `?transport=poll` polls from the
// start: headless browsers on virtual time (--virtual-time-budget) never
// advance it while a stream is open, and some proxies buffer streams.
function connect() {
  const forcePoll = new URLSearchParams(location.search).get('transport') === 'poll';
  if (forcePoll || typeof EventSource === 'undefined') { startPolling(); return; }
  const source = new EventSource('api/stream');
  let failures = 0;
  let received = false;
  source.onopen = () => { state.streamOk = true; updateConnection(); };
  source.onmessage = (event) => {
    received = true;
    failures = 0;
    state.streamOk = true;
    parseAndShow(event.data);
  };
  source.onerror = () => {
    state.streamOk = false;
    failures += 1;
    updateConnection();
    if (source.readyState === EventSource.CLOSED || (!received && failures >= 3)) {
      source.close();
      startPolling();
    }
  };
}

function startPolling() {
  state.transport = 'poll';
  const poll = () => {
    fetch('api/snapshot', { cache: 'no-store' })
      .then((r) => (r.ok ? r.text() : Promise.reject(new Error('HTTP ' + r.status))))
      .then(parseAndShow)
      .catch((e) => console.warn('dashboard: poll failed:', e))
      .finally(() => setTimeout(poll, POLL_PERIOD_MS));
  };
  poll();
}

// ---------------------------------------------------------------- panels

// The worst active level of each object id.
function worstLevels(snapshot) {
  const worst = new Map();
  for (const a of snapshot.alerts || []) {
    for (const id of [a.first_id, a.second_id]) {
      if (levelRank(a.level) > levelRank(worst.get(id) || 'CLEAR')) worst.set(id, a.level);
    }
  }
  return worst;
}

function renderPanels(snapshot) {
  const stamp = snapshot.stamp_ns;
  const vehicles = snapshot.vehicles || [];
  const alerts = snapshot.alerts || [];
  const worst = worstLevels(snapshot);

  $('clock').textContent = clockText(stamp);
  const byLevel = LEVELS.slice(1).map((l) => [l, alerts.filter((a) => a.level === l).length]);
  $('counts').innerHTML =
    '<span><b>' + vehicles.length + '</b> vehicles</span>' +
    '<span><b>' + (snapshot.tracks || []).length + '</b> tracks</span>' +
    byLevel.filter(([, n]) => n > 0)
      .map(([l, n]) => '<span><span class="swatch level-' + l + '"></span><b>' + n + '</b> ' +
           l.toLowerCase() + '</span>')
      .join('');

  const manned = profileName(snapshot.profile && snapshot.profile.manned_profile, true);
  $('manned-profile').hidden = !manned;
  $('manned-profile').textContent = manned ? 'well clear vs manned: ' + manned : '';

  renderAlerts(stamp, alerts, snapshot.recent || []);
  renderVehicles(vehicles, worst);
  renderPeers(snapshot.peers || []);

  const sep = snapshot.separation || {};
  $('separation-now').innerHTML = isNumber(sep.min_clearance_m)
    ? 'now <span style="color:' +
      (sep.min_clearance_m <= 0 ? LEVEL_COLOUR.COLLISION : INK.text) + '">' +
      metres(sep.min_clearance_m, 2) + '</span>' +
      (isNumber(sep.true_min_clearance_m)
        ? ' · <span style="color:' + INK.truth + '">true ' + metres(sep.true_min_clearance_m, 2) +
          '</span>'
        : '')
    : 'no pair evaluated';
}

const ALERT_COLUMNS = 8;

function alertRow(alert, level, seconds, kind) {
  const active = kind === 'active';
  const lostNow = alert.time_to_loss_of_well_clear_s === 0;
  return '<tr class="alert ' + kind + '" data-pair="' +
    escapeHtml(alert.first_id + '|' + alert.second_id) + '" data-level="' + escapeHtml(level) +
    '" data-state="' + kind + '" style="--row-colour:' + (LEVEL_COLOUR[level] || '') + '">' +
    '<td><span class="id">' + escapeHtml(alert.first_id) + '</span> – <span class="id">' +
    escapeHtml(alert.second_id) + '</span></td>' +
    '<td><span class="badge level-' + escapeHtml(level) + '">' + escapeHtml(level) + '</span></td>' +
    '<td>' + duration(seconds) + '</td>' +
    '<td>' + (active ? closestApproach(alert) : '') + '</td>' +
    '<td>' + metres(alert.min_distance_m) + '</td>' +
    '<td class="vertical">' + (active ? verticalDistance(alert) : '') + '</td>' +
    '<td class="lowc' + (active && lostNow ? ' lowc-now' : '') + '">' +
    (active ? timeToLossOfWellClear(alert) : '') + '</td>' +
    '<td class="profile">' + escapeHtml(profileName(alert.profile)) + '</td></tr>';
}

function renderAlerts(stampNs, alerts, recent) {
  $('alerts-active').innerHTML = alerts.length
    ? alerts.map((a) => alertRow(a, a.level, (stampNs - a.begin_ns) / 1e9, 'active')).join('')
    : '<tr class="empty"><td colspan="' + ALERT_COLUMNS + '">no active alert</td></tr>';
  $('alerts-recent').innerHTML = recent.length
    ? recent.slice(0, 8)
      .map((a) => alertRow(a, a.worst_level || a.level, (a.end_ns - a.begin_ns) / 1e9, 'recent'))
      .join('')
    : '<tr class="empty"><td colspan="' + ALERT_COLUMNS + '">none yet</td></tr>';
}

function renderVehicles(vehicles, worst) {
  $('vehicle-count').textContent = vehicles.length ? '(' + vehicles.length + ')' : '';
  const sorted = vehicles.slice().sort((a, b) => (a.vehicle_id < b.vehicle_id ? -1 : 1));
  setHtml($('vehicles'), sorted.length ? sorted.map((v) => {
    const level = worst.get(v.vehicle_id) || 'CLEAR';
    const speed = Math.hypot(v.velocity.x, v.velocity.y);
    const altitude = vehicleAltitude(v);
    const altitudeTitle = altitude === null ? '' : metres(altitude) + ' above the origin' +
      (isNumber(v.vertical_speed_mps) ? ', vertical speed ' + v.vertical_speed_mps.toFixed(1) + ' m/s' : '') +
      (isNumber(v.safety_half_height_m)
        ? '; half heights h_s ' + halfHeight(v.safety_half_height_m) +
          ', h_a ' + halfHeight(v.avoidance_half_height_m)
        : '');
    const clearance = v.nearest_obstacle_id
      ? 'clear ' + metres(v.nearest_clearance_m) + ' of ' + escapeHtml(v.nearest_obstacle_id)
      : 'nothing near';
    return '<li data-vehicle-id="' + escapeHtml(v.vehicle_id) + '" data-level="' + level + '"' +
      (v.alive === false ? ' class="lost" title="no state within its deadline"' : '') + '>' +
      '<span class="dot level-' + level + '" title="' + level + '"></span>' +
      '<span><span class="id">' + escapeHtml(v.vehicle_id) + '</span> <span class="mode ' +
      escapeHtml(v.mode) + '">' + escapeHtml(v.mode) + '</span></span>' +
      '<span class="alt" title="' + escapeHtml(altitudeTitle) + '">' +
      (altitude === null ? '' : altitudeText(altitude, v.vertical_speed_mps)) + '</span>' +
      '<span>' + speed.toFixed(1) + ' m/s</span>' +
      '<span class="clearance">' + clearance + '</span></li>';
  }).join('') : '<li class="none">no vehicle yet</li>');
}

// A half height of a vehicle's volumes; 0 = unbounded.
function halfHeight(h) {
  if (!isNumber(h)) return '?';
  return h > 0 ? metres(h, 0) : 'unbounded';
}

function renderPeers(peers) {
  const sorted = peers.slice().sort((a, b) => (a.service_id < b.service_id ? -1 : 1));
  setHtml($('peers'), sorted.length ? sorted.map((p) =>
    '<li class="' + (p.alive ? '' : 'dead') + '" data-service-id="' + escapeHtml(p.service_id) + '">' +
    '<span class="dot ' + (p.alive ? 'alive' : 'dead-dot') + '"></span>' +
    '<span>' + escapeHtml(p.service_id) + '</span><span class="kind">' + escapeHtml(p.kind) + '</span>' +
    '<span class="state">' + escapeHtml(p.state) + (p.alive ? '' : ' · lost') + '</span></li>').join('')
    : '<li class="none">no service heard yet</li>');
}

$('vehicles').addEventListener('click', (event) => {
  const item = event.target.closest('[data-vehicle-id]');
  if (item) map.centreOn(item.dataset.vehicleId);
});

// ---------------------------------------------------------------- canvas helpers

// Sizes a canvas to its CSS box at the device pixel ratio; returns the 2D
// context scaled to CSS pixels and the box size.
function fitCanvas(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return { ctx, w, h };
}

// The smallest 1-2-5 step at or above `raw`.
function niceStep(raw) {
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

// The largest 1-2-5 step at or below `raw` (the step before 10 is 5, before
// 5 is 2, before 2 is 1: dividing by 2.5 and rounding up finds each).
function niceStepBelow(raw) {
  const step = niceStep(raw);
  return step > raw ? niceStep(step / 2.5) : step;
}

function stepLabel(value, step) {
  const digits = step < 1 ? Math.ceil(-Math.log10(step)) : 0;
  return value.toFixed(digits);
}

// ---------------------------------------------------------------- altitude band

// Two inputs (m above the origin, empty = open), kept in localStorage. What
// lies outside the band is drawn faded, never hidden; an unknown altitude is
// always in. A band whose minimum exceeds its maximum is ignored (and shown
// invalid) rather than fading everything.
const band = (() => {
  const form = $('altitude-band');
  const inputs = { min: $('altitude-min'), max: $('altitude-max') };
  let lo = null;
  let hi = null;

  const parse = (input) => {
    const text = input.value.trim();
    if (text === '' || (input.validity && input.validity.badInput)) return null;
    const x = Number(text);
    return Number.isFinite(x) ? x : null;
  };

  function apply() {
    const min = parse(inputs.min);
    const max = parse(inputs.max);
    const bad = (input) => input.validity && input.validity.badInput;
    const swapped = min !== null && max !== null && min > max;
    inputs.min.classList.toggle('invalid', swapped || bad(inputs.min));
    inputs.max.classList.toggle('invalid', swapped || bad(inputs.max));
    lo = swapped ? null : min;
    hi = swapped ? null : max;
    const active = lo !== null || hi !== null;
    form.classList.toggle('active', active);
    $('altitude-band-note').hidden = !active;
    form.title = swapped ? 'the minimum is above the maximum: no band applied'
      : active ? 'outside ' + (lo === null ? '−∞' : lo) + ' … ' + (hi === null ? '∞' : hi) +
                 ' m: drawn faded; tracks of unknown altitude and alert lines are always drawn'
        : 'altitude band (m above the origin); empty = open';
  }

  function save() {
    try {
      localStorage.setItem(BAND_STORAGE_KEY,
                           JSON.stringify({ min: inputs.min.value, max: inputs.max.value }));
    } catch (e) { /* storage unavailable: the band lasts the page */ }
  }

  try {
    const saved = JSON.parse(localStorage.getItem(BAND_STORAGE_KEY) || 'null');
    if (saved && typeof saved === 'object') {
      if (typeof saved.min === 'string') inputs.min.value = saved.min;
      if (typeof saved.max === 'string') inputs.max.value = saved.max;
    }
  } catch (e) { /* nothing saved, or storage unavailable */ }
  apply();

  for (const input of [inputs.min, inputs.max]) {
    input.addEventListener('input', () => { apply(); save(); map.redraw(); });
  }
  form.addEventListener('submit', (e) => e.preventDefault());
  $('altitude-clear').addEventListener('click', () => {
    inputs.min.value = '';
    inputs.max.value = '';
    apply(); save(); map.redraw();
  });

  return {
    // The opacity factor of an object at `altitude` (null = unknown).
    alpha(altitude) { return inBand(altitude, lo, hi) ? 1 : OUT_OF_BAND_ALPHA; },
  };
})();

// ---------------------------------------------------------------- geodesy

// The airspace's local frame is a tangent plane at the geodetic origin, x
// east and y north in metres (libs/geo, GeographicLib's LocalCartesian in
// the tracker). The page converts with a flat earth around the origin
// instead — the WGS-84 radii of curvature at the origin's latitude —, which
// is within a metre of the tangent plane inside a few kilometres: enough for
// a cursor readout and for placing tiles.
const WGS84_A = 6378137;
const WGS84_E2 = 6.69437999014e-3;

function geoFrame(origin) {
  if (!origin || !isNumber(origin.latitude_deg) || !isNumber(origin.longitude_deg)) return null;
  const deg = Math.PI / 180;
  const phi = origin.latitude_deg * deg;
  const w = Math.sqrt(1 - WGS84_E2 * Math.sin(phi) ** 2);
  const meridian = WGS84_A * (1 - WGS84_E2) / (w * w * w);  // m per radian of latitude
  const parallel = WGS84_A / w * Math.cos(phi);              // m per radian of longitude
  return {
    toGeo: (x, y) => [origin.latitude_deg + y / meridian / deg,
                      origin.longitude_deg + x / parallel / deg],
    toLocal: (lat, lon) => [(lon - origin.longitude_deg) * deg * parallel,
                            (lat - origin.latitude_deg) * deg * meridian],
    latitude: origin.latitude_deg,
  };
}

// Web Mercator (slippy map) tile coordinates of a latitude/longitude at zoom z.
function tileOf(lat, lon, z) {
  const n = 2 ** z;
  const phi = lat * Math.PI / 180;
  return [(lon + 180) / 360 * n, (1 - Math.log(Math.tan(phi) + 1 / Math.cos(phi)) / Math.PI) / 2 * n];
}

function tileCorner(tx, ty, z) {
  const n = 2 ** z;
  return [Math.atan(Math.sinh(Math.PI * (1 - 2 * ty / n))) * 180 / Math.PI, tx / n * 360 - 180];
}

function latLonText(lat, lon) {
  return Math.abs(lat).toFixed(6) + '° ' + (lat < 0 ? 'S' : 'N') + ', ' +
    Math.abs(lon).toFixed(6) + '° ' + (lon < 0 ? 'W' : 'E');
}

// ---------------------------------------------------------------- map

// Below this scale (px per metre: 10 m a pixel) only the labels of objects
// in an active alert are drawn.
const LABEL_MIN_SCALE = 0.1;
// Tiles: at most this many drawn, kept in memory, and how opaque.
const TILE_MAX_VISIBLE = 80;
const TILE_CACHE = 400;
const TILE_ALPHA = 0.55;

const map = (() => {
  const canvas = $('map');
  // World (x east, y north, metres) to screen: s = centre + (p - view) * scale, y flipped.
  const view = { x: 0, y: 0, scale: 2 };  // metres at the canvas centre, px per metre
  let autoFit = true;
  let size = { w: 1, h: 1 };
  let drawPending = false;
  let placed = [];      // the label boxes of the last render, for wellclearLabels()
  let hits = [];        // {kind, id, x, y, r, members?} of the last render, for clicks
  let queue = [];       // the labels asked for during a render
  let frame = null;     // geoFrame of /api/config's origin
  let tilesUrl = '';
  const tiles = new Map();  // url -> {img, ok}
  const tileStats = { requested: 0, loaded: 0, failed: 0, drawn: 0, z: null };
  const widths = new Map(); // font + text -> px

  const toScreen = (x, y) => [size.w / 2 + (x - view.x) * view.scale,
                              size.h / 2 - (y - view.y) * view.scale];
  const toWorld = (sx, sy) => [view.x + (sx - size.w / 2) / view.scale,
                               view.y - (sy - size.h / 2) / view.scale];

  function bounds(snapshot) {
    const b = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
    const add = (p, r = 0) => {
      if (!p || !isNumber(p.x) || !isNumber(p.y)) return;
      b.x0 = Math.min(b.x0, p.x - r); b.x1 = Math.max(b.x1, p.x + r);
      b.y0 = Math.min(b.y0, p.y - r); b.y1 = Math.max(b.y1, p.y + r);
    };
    for (const v of snapshot.vehicles || []) add(v.position, v.avoidance_radius_m || 0);
    for (const m of snapshot.missions || []) for (const w of m.waypoints || []) add(w, 2);
    for (const t of snapshot.tracks || []) {
      add(t.position, t.radius_m || 0);
      if (t.operator_known) add(t.operator_position, 4);
    }
    for (const t of snapshot.truth || []) add(t.position, t.radius_m || 0);
    return b;
  }

  function frameBox(b) {
    size = { w: canvas.clientWidth || 1, h: canvas.clientHeight || 1 };
    if (!isFinite(b.x0)) { view.x = 0; view.y = 0; view.scale = Math.min(size.w, size.h) / 200; return; }
    const wm = Math.max(b.x1 - b.x0, 20);
    const hm = Math.max(b.y1 - b.y0, 20);
    view.x = (b.x0 + b.x1) / 2;
    view.y = (b.y0 + b.y1) / 2;
    // Room for the labels and the button at the top, the legend at the bottom.
    view.scale = Math.min((size.w - 60) / wm, (size.h - 170) / hm);
    view.y -= 20 / view.scale;
  }

  // The boxes of what covers the canvas (legend, tools, details), which
  // labels keep clear of when they can.
  function overlays() {
    const origin = canvas.getBoundingClientRect();
    const boxes = [];
    for (const el of [$('legend'), document.querySelector('.map-tools'), $('details')]) {
      if (!el || el.hidden) continue;
      const r = el.getBoundingClientRect();
      if (r.width && r.height) {
        boxes.push({ x: r.left - origin.left, y: r.top - origin.top, w: r.width, h: r.height });
      }
    }
    return boxes;
  }

  function fit() { frameBox(state.snapshot ? bounds(state.snapshot) : { x0: Infinity }); }

  function requestDraw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => { drawPending = false; draw(); });
  }

  function positionsById(snapshot) {
    const at = new Map();
    for (const t of snapshot.truth || []) at.set(t.object_id, t.position);
    for (const t of snapshot.tracks || []) at.set(t.track_id, t.position);
    for (const v of snapshot.vehicles || []) at.set(v.vehicle_id, v.position);
    return at;
  }

  function circle(ctx, x, y, r) {
    ctx.beginPath();
    ctx.arc(x, y, Math.max(r, 0.5), 0, 2 * Math.PI);
  }

  // Whether a point (with a margin) is on the canvas: what is not is not drawn.
  const onCanvas = (sx, sy, margin) => sx > -margin && sy > -margin &&
    sx < size.w + margin && sy < size.h + margin;

  function drawGrid(ctx) {
    const step = niceStep(90 / view.scale);
    const [x0, y1] = toWorld(0, 0);
    const [x1, y0] = toWorld(size.w, size.h);
    ctx.lineWidth = 1;
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = INK.muted;
    for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) {
      const [sx] = toScreen(x, 0);
      ctx.strokeStyle = Math.abs(x) < step / 2 ? INK.axis : INK.grid;
      ctx.beginPath(); ctx.moveTo(Math.round(sx) + 0.5, 0); ctx.lineTo(Math.round(sx) + 0.5, size.h); ctx.stroke();
      ctx.textAlign = 'left'; ctx.textBaseline = 'top';
      ctx.fillText(stepLabel(x, step), sx + 3, 4);
    }
    for (let y = Math.ceil(y0 / step) * step; y <= y1; y += step) {
      const [, sy] = toScreen(0, y);
      ctx.strokeStyle = Math.abs(y) < step / 2 ? INK.axis : INK.grid;
      ctx.beginPath(); ctx.moveTo(0, Math.round(sy) + 0.5); ctx.lineTo(size.w, Math.round(sy) + 0.5); ctx.stroke();
      if (sy < 32) continue;  // under the x labels
      ctx.textAlign = 'left'; ctx.textBaseline = 'bottom';
      ctx.fillText(stepLabel(y, step), 4, sy - 2);
    }
    ctx.textAlign = 'right'; ctx.textBaseline = 'bottom';
    ctx.fillText('x east, y north (m)', size.w - 20, size.h - 56);
  }

  // The slippy-map tiles under the traffic, at the zoom whose pixels are
  // nearest the view's; only with a tile template and an origin.
  function drawTiles(ctx) {
    if (!tilesUrl || !frame) return;
    const circumference = 2 * Math.PI * WGS84_A * Math.cos(frame.latitude * Math.PI / 180);
    let z = Math.round(Math.log2(circumference * view.scale / 256));
    z = Math.min(Math.max(z, 0), 19);
    const corners = [[0, 0], [size.w, 0], [0, size.h], [size.w, size.h]].map(([sx, sy]) => {
      const [lat, lon] = frame.toGeo(...toWorld(sx, sy));
      return tileOf(Math.max(Math.min(lat, 85), -85), lon, z);
    });
    const n = 2 ** z;
    const tx0 = Math.max(0, Math.floor(Math.min(...corners.map((c) => c[0]))));
    const tx1 = Math.min(n - 1, Math.floor(Math.max(...corners.map((c) => c[0]))));
    const ty0 = Math.max(0, Math.floor(Math.min(...corners.map((c) => c[1]))));
    const ty1 = Math.min(n - 1, Math.floor(Math.max(...corners.map((c) => c[1]))));
    if ((tx1 - tx0 + 1) * (ty1 - ty0 + 1) > TILE_MAX_VISIBLE) return;
    tileStats.z = z;
    ctx.globalAlpha = TILE_ALPHA;
    for (let tx = tx0; tx <= tx1; ++tx) {
      for (let ty = ty0; ty <= ty1; ++ty) {
        const url = tilesUrl.replace('{z}', z).replace('{x}', tx).replace('{y}', ty);
        let tile = tiles.get(url);
        if (!tile) {
          if (tiles.size >= TILE_CACHE) tiles.delete(tiles.keys().next().value);
          const img = new Image();
          tile = { img, ok: false };
          tileStats.requested += 1;
          img.src = url;
          // Decoded before it is drawn, so that a frame never has a blank tile.
          img.decode()
            .then(() => { tile.ok = true; tileStats.loaded += 1; requestDraw(); })
            .catch(() => { tileStats.failed += 1; });
          tiles.set(url, tile);
        }
        if (!tile.ok) continue;
        const [x0, y0] = toScreen(...frame.toLocal(...tileCorner(tx, ty, z)));
        const [x1, y1] = toScreen(...frame.toLocal(...tileCorner(tx + 1, ty + 1, z)));
        ctx.drawImage(tile.img, x0, y0, x1 - x0, y1 - y0);
        tileStats.drawn += 1;
      }
    }
    ctx.globalAlpha = 1;
  }

  function drawScaleBar(ctx) {
    const metresLong = niceStepBelow(150 / view.scale);
    const px = metresLong * view.scale;
    const x = size.w - 20 - px;
    const y = size.h - 34;
    ctx.strokeStyle = INK.text;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, y - 5); ctx.lineTo(x, y); ctx.lineTo(x + px, y); ctx.lineTo(x + px, y - 5);
    ctx.stroke();
    ctx.fillStyle = INK.text;
    ctx.font = '600 11px system-ui, sans-serif';
    ctx.textAlign = 'center'; ctx.textBaseline = 'bottom';
    ctx.fillText(stepLabel(metresLong, metresLong) + ' m', x + px / 2, y - 4);
  }

  // ------------------------------------------------------------ labels

  const FONT_FIRST = '600 12px system-ui, sans-serif';
  const FONT_OTHER = '11px system-ui, sans-serif';
  const LINE_PX = 14;

  function textWidth(ctx, font, text) {
    const key = font + '\n' + text;
    let w = widths.get(key);
    if (w === undefined) {
      if (widths.size > 20000) widths.clear();
      ctx.font = font;
      w = ctx.measureText(text).width;
      widths.set(key, w);
    }
    return w;
  }

  // Asks for a label of `lines` at the screen point (sx, sy), `gap` px from
  // it; placed and drawn after every symbol. rank: lower first.
  function queueLabel(ctx, { id, kind, lines, colourOf, alpha, sx, sy, gap, forced, rank }) {
    let w = 0;
    lines.forEach((text, i) => { w = Math.max(w, textWidth(ctx, i ? FONT_OTHER : FONT_FIRST, text)); });
    queue.push({
      id, kind, lines, colourOf, alpha, x: sx, y: sy, gap, forced: !!forced, rank,
      w: Math.ceil(w) + 4, h: LINE_PX * lines.length + 2, rings: forced ? 6 : kind === 'vehicle' ? 3 : 2,
    });
  }

  function drawLabels(ctx, fixed, markers) {
    const show = view.scale >= LABEL_MIN_SCALE;
    const items = queue.filter((it) => it.forced || show)
      .sort((a, b) => (b.forced - a.forced) || (a.rank - b.rank));
    placed = mapLayout.placeLabels(items, { width: size.w, height: size.h, fixed, markers });
    ctx.textAlign = 'left';
    ctx.textBaseline = 'top';
    ctx.lineWidth = 3;
    for (const p of placed) {
      const it = p.item;
      ctx.globalAlpha = it.alpha;
      if (p.leader) {
        // Placed away from its object: a thin line from the box to it.
        const cx = Math.min(Math.max(it.x, p.x), p.x + p.w);
        const cy = Math.min(Math.max(it.y, p.y), p.y + p.h);
        ctx.strokeStyle = INK.muted; ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(it.x, it.y); ctx.lineTo(cx, cy); ctx.stroke();
        ctx.lineWidth = 3;
      }
      it.lines.forEach((text, i) => {
        ctx.font = i ? FONT_OTHER : FONT_FIRST;
        ctx.strokeStyle = 'rgba(255,255,255,0.9)';
        ctx.strokeText(text, p.x + 2, p.y + 1 + LINE_PX * i);
        ctx.fillStyle = it.colourOf(i);
        ctx.fillText(text, p.x + 2, p.y + 1 + LINE_PX * i);
      });
    }
    ctx.globalAlpha = 1;
    // Every box on the canvas: the objects' labels, the alert labels and the cluster counts.
    placed = placed.map((p) => ({ id: p.id, kind: p.item.kind, x: p.x, y: p.y, w: p.w, h: p.h,
                                  forced: p.item.forced }))
      .concat(fixed.map((b) => ({ id: b.id, kind: b.kind, x: b.x, y: b.y, w: b.w, h: b.h,
                                  forced: false })));
  }

  // ------------------------------------------------------------ objects

  function drawRoutes(ctx, snapshot) {
    const next = new Map((snapshot.vehicles || []).map((v) => [v.vehicle_id, v]));
    for (const m of snapshot.missions || []) {
      const points = (m.waypoints || []).map((w) => toScreen(w.x, w.y));
      if (!points.length) continue;
      const v = next.get(m.vehicle_id);
      const fade = v ? band.alpha(vehicleAltitude(v)) : 1;
      ctx.strokeStyle = INK.route;
      ctx.globalAlpha = 0.55 * fade;
      ctx.lineWidth = 1.5;
      ctx.setLineDash([6, 5]);
      ctx.beginPath();
      if (v) ctx.moveTo(...toScreen(v.position.x, v.position.y));
      const from = v ? Math.min(v.waypoint_index, points.length) : 0;
      for (let i = from; i < points.length; ++i) {
        if (i === from && !v) ctx.moveTo(...points[i]); else ctx.lineTo(...points[i]);
      }
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.globalAlpha = fade;
      points.forEach(([sx, sy], i) => {
        const isNext = v && i === v.waypoint_index && v.mode !== 'ARRIVED';
        const passed = v && i < v.waypoint_index;
        ctx.fillStyle = passed ? '#fff' : INK.route;
        ctx.strokeStyle = INK.route;
        ctx.lineWidth = 1.5;
        const r = isNext ? 5 : 3.5;
        ctx.beginPath(); ctx.rect(sx - r, sy - r, 2 * r, 2 * r);
        ctx.fill(); ctx.stroke();
        if (isNext) {
          ctx.beginPath(); ctx.arc(sx, sy, 10, 0, 2 * Math.PI); ctx.stroke();
          queueLabel(ctx, { id: m.vehicle_id + ' wp ' + i, kind: 'waypoint',
                            lines: [m.vehicle_id + ' wp ' + i], colourOf: () => INK.route,
                            alpha: fade, sx, sy, gap: 12, rank: 4 });
        }
      });
      ctx.globalAlpha = 1;
    }
  }

  function drawTruth(ctx, snapshot) {
    ctx.strokeStyle = INK.truth;
    ctx.fillStyle = INK.truth;
    ctx.lineWidth = 1;
    ctx.setLineDash([2, 3]);
    for (const t of snapshot.truth || []) {
      const [sx, sy] = toScreen(t.position.x, t.position.y);
      ctx.globalAlpha = 0.6 * band.alpha(isNumber(t.altitude_m) ? t.altitude_m : null);
      circle(ctx, sx, sy, t.radius_m * view.scale); ctx.stroke();
      circle(ctx, sx, sy, 2); ctx.fill();
    }
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
  }

  // Tracks packed too close to read (none of them in an alert) become one
  // circle with their count; returns the count boxes, which labels avoid.
  function drawClusters(ctx, tracks, worst, skip) {
    const loose = [];
    const circles = [];
    for (const t of tracks) {
      if (worst.has(t.track_id)) continue;
      const [sx, sy] = toScreen(t.position.x, t.position.y);
      loose.push(t);
      circles.push({ x: sx, y: sy, r: Math.max(t.radius_m * view.scale, 5) });
    }
    const boxes = [];
    ctx.font = '700 12px system-ui, sans-serif';
    ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
    for (const c of mapLayout.clusterCircles(circles)) {
      const ids = c.members.map((i) => loose[i].track_id);
      for (const id of ids) skip.add(id);
      if (!onCanvas(c.x, c.y, c.r)) continue;
      ctx.strokeStyle = INK.track; ctx.fillStyle = INK.track; ctx.lineWidth = 2;
      ctx.globalAlpha = 0.14;
      circle(ctx, c.x, c.y, c.r); ctx.fill();
      ctx.globalAlpha = 1;
      ctx.stroke();
      const text = '×' + ids.length;
      const w = textWidth(ctx, '700 12px system-ui, sans-serif', text) + 10;
      ctx.fillStyle = '#fff';
      ctx.fillRect(c.x - w / 2, c.y - 9, w, 18);
      ctx.strokeRect(c.x - w / 2, c.y - 9, w, 18);
      ctx.fillStyle = INK.track;
      ctx.fillText(text, c.x, c.y + 0.5);
      boxes.push({ id: 'cluster:' + ids[0], kind: 'cluster', x: c.x - w / 2, y: c.y - 9, w, h: 18 });
      hits.push({ kind: 'cluster', id: ids[0], x: c.x, y: c.y, r: Math.max(c.r, 12), members: ids });
    }
    return boxes;
  }

  function drawTracks(ctx, snapshot, worst, skip, markers) {
    for (const t of snapshot.tracks || []) {
      if (skip.has(t.track_id)) continue;
      const [sx, sy] = toScreen(t.position.x, t.position.y);
      const r = t.radius_m * view.scale;
      if (!onCanvas(sx, sy, r + 150)) continue;
      const level = worst.get(t.track_id) || 'CLEAR';
      const alpha = (t.status === 'COASTING' ? 0.5 : 1) * band.alpha(trackAltitude(t));
      ctx.strokeStyle = INK.track;
      ctx.fillStyle = INK.track;
      ctx.globalAlpha = alpha;
      ctx.lineWidth = 1.5;
      circle(ctx, sx, sy, r);
      ctx.globalAlpha *= 0.08; ctx.fill(); ctx.globalAlpha = alpha;
      if (level !== 'CLEAR') { ctx.strokeStyle = LEVEL_COLOUR[level]; ctx.lineWidth = 2.5; }
      ctx.stroke();
      // Velocity: where it will be in 2 s.
      ctx.strokeStyle = INK.track; ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.moveTo(sx, sy);
      ctx.lineTo(sx + 2 * t.velocity.x * view.scale, sy - 2 * t.velocity.y * view.scale); ctx.stroke();
      ctx.beginPath();
      ctx.moveTo(sx, sy - 5); ctx.lineTo(sx + 5, sy); ctx.lineTo(sx, sy + 5); ctx.lineTo(sx - 5, sy);
      ctx.closePath(); ctx.fill();
      if (t.track_id === selected.id) { ctx.lineWidth = 2; circle(ctx, sx, sy, 9); ctx.stroke(); }
      markers.push({ x: sx - 6, y: sy - 6, w: 12, h: 12 });
      hits.push({ kind: 'track', id: t.track_id, x: sx, y: sy, r: Math.max(r, 8) });
      if (t.operator_known) {
        // A Remote ID drone's operator: a square, a dashed line to the drone.
        const [ox, oy] = toScreen(t.operator_position.x, t.operator_position.y);
        ctx.setLineDash([3, 3]);
        ctx.beginPath(); ctx.moveTo(ox, oy); ctx.lineTo(sx, sy); ctx.stroke();
        ctx.setLineDash([]);
        ctx.fillRect(ox - 4, oy - 4, 8, 8);
        queueLabel(ctx, { id: 'operator:' + t.track_id, kind: 'operator',
                          lines: ['operator of ' + (t.external_id || t.track_id)],
                          colourOf: () => INK.muted, alpha, sx: ox, sy: oy, gap: 7, rank: 3 });
      }
      const name = t.callsign ? t.callsign + ' (' + t.track_id + ')' : t.track_id;
      const tag = CATEGORY_TAG[t.category];
      const lines = [name, (tag ? tag + ' · ' : '') + t.source +
                           (t.status === 'CONFIRMED' ? '' : ' · ' + t.status)];
      const altitude = trackAltitudeLine(t);
      if (altitude !== null) lines.push(altitude);
      queueLabel(ctx, { id: t.track_id, kind: 'track', lines, alpha, sx, sy,
                        colourOf: (i) => (i ? INK.muted : INK.track),
                        gap: Math.min(Math.max(8, r * 0.72), 40), forced: level !== 'CLEAR',
                        rank: 2 - levelRank(level) });
      ctx.globalAlpha = 1;
    }
  }

  function drawVehicles(ctx, snapshot, worst, markers) {
    for (const v of snapshot.vehicles || []) {
      const [sx, sy] = toScreen(v.position.x, v.position.y);
      const level = worst.get(v.vehicle_id) || 'CLEAR';
      const alpha = (v.alive === false ? 0.4 : 1) * band.alpha(vehicleAltitude(v));
      ctx.globalAlpha = alpha;
      // Avoidance area: dashed, faint.
      ctx.strokeStyle = INK.vehicle;
      ctx.lineWidth = 1;
      ctx.setLineDash([4, 4]);
      ctx.globalAlpha *= 0.45;
      circle(ctx, sx, sy, v.avoidance_radius_m * view.scale); ctx.stroke();
      ctx.setLineDash([]);
      ctx.globalAlpha = alpha;
      // Safety area in the colour of the vehicle's worst level.
      ctx.strokeStyle = LEVEL_COLOUR[level];
      ctx.fillStyle = LEVEL_COLOUR[level];
      ctx.lineWidth = level === 'CLEAR' ? 1.5 : 2.5;
      circle(ctx, sx, sy, v.safety_radius_m * view.scale);
      ctx.stroke();
      ctx.globalAlpha *= level === 'CLEAR' ? 0.06 : 0.18; ctx.fill();
      ctx.globalAlpha = alpha;
      // Heading: the velocity direction (the command's when hovering).
      const speed = Math.hypot(v.velocity.x, v.velocity.y);
      const heading = speed > 0.05 ? Math.atan2(v.velocity.y, v.velocity.x)
        : Math.atan2(v.command.y, v.command.x);
      ctx.save();
      ctx.translate(sx, sy);
      ctx.rotate(-heading);
      ctx.fillStyle = INK.vehicle;
      ctx.beginPath();
      ctx.moveTo(11, 0); ctx.lineTo(-7, 7); ctx.lineTo(-3, 0); ctx.lineTo(-7, -7);
      ctx.closePath(); ctx.fill();
      ctx.restore();
      if (speed > 0.05) {
        ctx.strokeStyle = INK.vehicle; ctx.lineWidth = 1.5;
        ctx.beginPath(); ctx.moveTo(sx, sy);
        ctx.lineTo(sx + v.velocity.x * view.scale, sy - v.velocity.y * view.scale); ctx.stroke();
      }
      if (v.vehicle_id === selected.id) {
        ctx.strokeStyle = INK.vehicle; ctx.lineWidth = 2; circle(ctx, sx, sy, 14); ctx.stroke();
      }
      markers.push({ x: sx - 9, y: sy - 9, w: 18, h: 18 });
      hits.push({ kind: 'vehicle', id: v.vehicle_id, x: sx, y: sy, r: 12 });
      const r = v.safety_radius_m * view.scale;
      const lines = [v.vehicle_id, v.mode + ' · ' + speed.toFixed(1) + ' m/s'];
      const altitude = vehicleAltitudeLine(v);
      if (altitude !== null) lines.push(altitude);
      queueLabel(ctx, {
        id: v.vehicle_id, kind: 'vehicle', lines, alpha, sx, sy,
        gap: Math.min(Math.max(10, r * 0.72), 40), forced: level !== 'CLEAR',
        rank: 1 - levelRank(level),
        colourOf: (i) => (i === 0 ? INK.vehicle
          : i === 1 && v.mode === 'AVOIDING' ? LEVEL_COLOUR.ADVISORY : INK.muted),
      });
      ctx.globalAlpha = 1;
    }
  }

  // The lines between the pairs of active alerts, the most severe on top;
  // returns their labels, drawn after the vehicles so that they stay readable.
  function drawAlertLines(ctx, snapshot) {
    const at = positionsById(snapshot);
    const alerts = (snapshot.alerts || []).slice().sort((a, b) => levelRank(a.level) - levelRank(b.level));
    const labels = [];
    for (const a of alerts) {
      const p = at.get(a.first_id);
      const q = at.get(a.second_id);
      if (!p || !q) continue;
      const [x0, y0] = toScreen(p.x, p.y);
      const [x1, y1] = toScreen(q.x, q.y);
      ctx.strokeStyle = LEVEL_COLOUR[a.level] || LEVEL_COLOUR.CLEAR;
      ctx.lineWidth = levelRank(a.level) >= 3 ? 4 : 3;
      ctx.lineCap = 'round';
      ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
      ctx.lineCap = 'butt';
      // In a crowded sky only the conflicts and collisions are labelled.
      if (alerts.length <= 3 || levelRank(a.level) >= levelRank('CONFLICT')) {
        labels.push({ id: a.first_id + '|' + a.second_id, level: a.level,
                      text: a.level + ' ' + metres(a.distance_m), x: (x0 + x1) / 2, y: (y0 + y1) / 2 });
      }
    }
    return labels;
  }

  // The most severe first; a label that would cover one already drawn is
  // left out. Returns the boxes drawn.
  function drawAlertLabels(ctx, labels) {
    ctx.font = '700 11px system-ui, sans-serif';
    ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
    const drawn = [];
    for (const l of labels.slice().sort((a, b) => levelRank(b.level) - levelRank(a.level))) {
      const w = ctx.measureText(l.text).width + 8;
      const box = { id: 'alert:' + l.id, kind: 'alert', x: l.x - w / 2, y: l.y - 8, w, h: 16 };
      if (!onCanvas(l.x, l.y, w)) continue;
      if (drawn.some((d) => d.x < box.x + box.w && box.x < d.x + d.w && d.y < box.y + box.h &&
                            box.y < d.y + d.h)) continue;
      drawn.push(box);
      ctx.fillStyle = LEVEL_COLOUR[l.level];
      ctx.fillRect(box.x, box.y, w, 16);
      ctx.fillStyle = l.level === 'WARNING' ? INK.text : '#fff';
      ctx.fillText(l.text, l.x, l.y);
    }
    return drawn;
  }

  function draw() {
    const fitted = fitCanvas(canvas);
    size = { w: fitted.w, h: fitted.h };
    const ctx = fitted.ctx;
    if (autoFit) fit();
    ctx.clearRect(0, 0, size.w, size.h);
    drawTiles(ctx);
    drawGrid(ctx);
    const snapshot = state.snapshot;
    queue = [];
    hits = [];
    if (snapshot) {
      const worst = worstLevels(snapshot);
      const markers = [];
      drawRoutes(ctx, snapshot);
      drawTruth(ctx, snapshot);
      const skip = new Set();
      const clusterBoxes = drawClusters(ctx, snapshot.tracks || [], worst, skip);
      drawTracks(ctx, snapshot, worst, skip, markers);
      const labels = drawAlertLines(ctx, snapshot);
      drawVehicles(ctx, snapshot, worst, markers);
      const alertBoxes = drawAlertLabels(ctx, labels);
      drawLabels(ctx, alertBoxes.concat(clusterBoxes), markers.concat(overlays()));
    } else {
      placed = [];
      ctx.fillStyle = INK.muted;
      ctx.font = '14px system-ui, sans-serif';
      ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
      ctx.fillText('waiting for the monitor…', size.w / 2, size.h / 2);
    }
    drawScaleBar(ctx);
  }

  // ------------------------------------------------------------ the mouse

  function showCursor(sx, sy) {
    const [wx, wy] = toWorld(sx, sy);
    let text = 'x ' + wx.toFixed(1) + ' m, y ' + wy.toFixed(1) + ' m';
    if (frame) text += ' · ' + latLonText(...frame.toGeo(wx, wy));
    $('cursor').textContent = text;
  }

  // The object under a click: a vehicle before a track before a cluster, the nearest.
  function hitAt(sx, sy) {
    const order = { vehicle: 0, track: 1, cluster: 2 };
    let best = null;
    for (const h of hits) {
      const d = Math.hypot(h.x - sx, h.y - sy);
      if (d > h.r) continue;
      if (!best || order[h.kind] < order[best.h.kind] ||
          (order[h.kind] === order[best.h.kind] && d < best.d)) best = { h, d };
    }
    return best && best.h;
  }

  // Pan by dragging, zoom with the wheel around the cursor, a click selects,
  // a double click fits all again.
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, moved: 0 };
    try { canvas.setPointerCapture(e.pointerId); } catch (err) { /* a synthetic pointer */ }
    canvas.classList.add('dragging');
  });
  canvas.addEventListener('pointermove', (e) => {
    const rect = canvas.getBoundingClientRect();
    showCursor(e.clientX - rect.left, e.clientY - rect.top);
    if (!drag) return;
    drag.moved += Math.abs(e.clientX - drag.x) + Math.abs(e.clientY - drag.y);
    if (drag.moved < 3) return;
    autoFit = false;
    view.x -= (e.clientX - drag.x) / view.scale;
    view.y += (e.clientY - drag.y) / view.scale;
    drag.x = e.clientX;
    drag.y = e.clientY;
    requestDraw();
  });
  canvas.addEventListener('pointerup', (e) => {
    const click = drag && drag.moved < 3;
    drag = null;
    canvas.classList.remove('dragging');
    if (!click) return;
    const rect = canvas.getBoundingClientRect();
    const h = hitAt(e.clientX - rect.left, e.clientY - rect.top);
    if (h && h.kind === 'cluster') {
      zoomTo(h.members);
    } else {
      select(h ? { kind: h.kind, id: h.id } : { kind: null, id: null });
    }
  });
  canvas.addEventListener('pointercancel', () => { drag = null; canvas.classList.remove('dragging'); });
  canvas.addEventListener('pointerleave', () => { $('cursor').textContent = ''; });
  canvas.addEventListener('dblclick', () => { autoFit = true; requestDraw(); });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    autoFit = false;
    const rect = canvas.getBoundingClientRect();
    const sx = e.clientX - rect.left;
    const sy = e.clientY - rect.top;
    const [wx, wy] = toWorld(sx, sy);
    const factor = Math.exp(-e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015));
    view.scale = Math.min(Math.max(view.scale * factor, 1e-3), 1e3);
    // Keep the point under the cursor where it was.
    view.x = wx - (sx - size.w / 2) / view.scale;
    view.y = wy + (sy - size.h / 2) / view.scale;
    showCursor(sx, sy);
    requestDraw();
  }, { passive: false });
  $('fit-all').addEventListener('click', () => { autoFit = true; requestDraw(); });

  // Frames the tracks of a cluster (which then falls apart).
  function zoomTo(ids) {
    const want = new Set(ids);
    const b = bounds({ tracks: (state.snapshot.tracks || []).filter((t) => want.has(t.track_id)) });
    autoFit = false;
    frameBox(b);
    requestDraw();
  }

  // Frames the objects of `ids` (an alert history entry clicked) once they
  // are in a snapshot: at once live, after the seek in a replay.
  let pendingFocus = null;
  function tryFocus() {
    if (!pendingFocus || !state.snapshot) return;
    const want = new Set(pendingFocus);
    const s = state.snapshot;
    const b = bounds({
      vehicles: (s.vehicles || []).filter((v) => want.has(v.vehicle_id)),
      tracks: (s.tracks || []).filter((t) => want.has(t.track_id)),
    });
    if (!isFinite(b.x0)) return;
    pendingFocus = null;
    autoFit = false;
    frameBox(b);
    requestDraw();
  }
  window.addEventListener('wellclear-focus', (e) => {
    pendingFocus = (e.detail && e.detail.ids) || null;
    tryFocus();
  });
  window.addEventListener('wellclear-snapshot', tryFocus);

  return {
    redraw: requestDraw,
    drawNow() { drawPending = false; draw(); },
    centreOn(id) {
      const p = state.snapshot && positionsById(state.snapshot).get(id);
      if (!p) return;
      autoFit = false;
      view.x = p.x;
      view.y = p.y;
      requestDraw();
    },
    configure(config) {
      frame = geoFrame(config && config.origin);
      tilesUrl = frame && config && typeof config.tiles_url === 'string' ? config.tiles_url : '';
      requestDraw();
    },
    labels: () => placed.map((p) => ({ ...p })),
    tiles: () => ({ ...tileStats }),
    view: () => ({ ...view, auto_fit: autoFit, width: size.w, height: size.h }),
    toScreen: (x, y) => toScreen(x, y),
  };
})();

// ---------------------------------------------------------------- details (provenance)

// The object clicked on the map: its fields as the snapshot has them.
const selected = { kind: null, id: null };

function select(which) {
  selected.kind = which.kind;
  selected.id = which.id;
  renderDetails(state.snapshot);
  map.redraw();
}

// Seconds from an object's stamp to the evaluation's, e.g. "0.3 s ago".
function ageText(nowNs, stampNs) {
  if (!isNumber(nowNs) || !isNumber(stampNs) || stampNs <= 0) return '—';
  return duration(Math.max(0, (nowNs - stampNs) / 1e9)) + ' ago';
}

function detailRows(rows) {
  return rows.filter(([, value]) => value !== null && value !== undefined && value !== '')
    .map(([key, value, title]) => '<tr data-field="' + escapeHtml(key) + '"' +
      (title ? ' title="' + escapeHtml(title) + '"' : '') + '><th>' + escapeHtml(key) +
      '</th><td>' + escapeHtml(value) + '</td></tr>').join('');
}

const vec = (p) => (p && isNumber(p.x) && isNumber(p.y) ? p.x.toFixed(1) + ', ' + p.y.toFixed(1) : '—');
const speedOf = (v) => (v && isNumber(v.x) && isNumber(v.y) ? Math.hypot(v.x, v.y).toFixed(1) + ' m/s' : '—');

function alertsOf(snapshot, id) {
  return (snapshot.alerts || []).filter((a) => a.first_id === id || a.second_id === id)
    .map((a) => (a.first_id === id ? a.second_id : a.first_id) + ' ' + a.level).join(', ');
}

function trackRows(t, now, snapshot) {
  const altitude = trackAltitude(t);
  return [
    ['source', t.source, 'which sensors contributed'],
    ['external id', t.external_id, 'the identity the feed reported (ICAO address, Remote ID serial…)'],
    ['callsign', t.callsign],
    ['category', t.category],
    ['status', t.status],
    ['quality', isNumber(t.quality) ? Math.round(100 * t.quality) + ' %' : '—', "the tracker's confidence"],
    ['age', ageText(now, t.stamp_ns), 'from the estimate (stamp_ns) to the evaluation'],
    ['last plot', t.source_stamp_ns > 0 ? ageText(now, t.source_stamp_ns) : 'none',
     'from the newest plot that updated the track (source_stamp_ns) to the evaluation'],
    ['position', vec(t.position) + ' m'],
    ['speed', speedOf(t.velocity)],
    ['radius', metres(t.radius_m)],
    ['altitude', altitude === null ? 'unknown' : metres(altitude) +
      (isNumber(t.vertical_speed_mps) ? ', ' + t.vertical_speed_mps.toFixed(1) + ' m/s up' : '')],
    ['altitude source', t.has_altitude ? t.altitude_source : ''],
    ['operator', t.operator_known ? vec(t.operator_position) + ' m' : ''],
    ['alerts', alertsOf(snapshot, t.track_id)],
  ];
}

function vehicleRows(v, now, snapshot) {
  return [
    ['source', 'vehicle state (wellclear/vehicle_state)', 'reported by the vehicle itself'],
    ['mode', v.mode],
    ['state', v.alive === false ? 'lost: no state within its deadline' : 'alive'],
    ['age', ageText(now, v.stamp_ns), 'from the state (stamp_ns) to the evaluation'],
    ['newest track used', v.source_stamp_ns > 0 ? ageText(now, v.source_stamp_ns) : 'none',
     'the newest plot behind the tracks its last command used (source_stamp_ns)'],
    ['position', vec(v.position) + ' m'],
    ['speed', speedOf(v.velocity) + (isNumber(v.max_speed_mps) ? ' (max ' + v.max_speed_mps.toFixed(1) + ')' : '')],
    ['altitude', vehicleAltitude(v) === null ? '' : metres(v.altitude_m)],
    ['r_s, r_a', metres(v.safety_radius_m) + ', ' + metres(v.avoidance_radius_m)],
    ['nearest', v.nearest_obstacle_id ? v.nearest_obstacle_id + ', clear ' + metres(v.nearest_clearance_m) : 'nothing near'],
    ['true clearance', isNumber(v.true_clearance_m) ? metres(v.true_clearance_m) : ''],
    ['alerts', alertsOf(snapshot, v.vehicle_id)],
  ];
}

function renderDetails(snapshot) {
  const panel = $('details');
  if (!selected.id || !snapshot) { panel.hidden = true; return; }
  const now = snapshot.stamp_ns;
  const object = selected.kind === 'vehicle'
    ? (snapshot.vehicles || []).find((v) => v.vehicle_id === selected.id)
    : (snapshot.tracks || []).find((t) => t.track_id === selected.id);
  panel.hidden = false;
  panel.dataset.kind = selected.kind;
  panel.dataset.id = selected.id;
  $('details-title').textContent = (selected.kind === 'vehicle' ? 'vehicle ' : 'track ') + selected.id;
  $('details-body').innerHTML = object
    ? detailRows(selected.kind === 'vehicle' ? vehicleRows(object, now, snapshot)
      : trackRows(object, now, snapshot))
    : '<tr><td class="gone">no longer in the snapshot</td></tr>';
}

$('details-close').addEventListener('click', () => select({ kind: null, id: null }));

// ---------------------------------------------------------------- attention

// The tab's title counts the active alerts; a beep (WebAudio) when a pair
// reaches CONFLICT or worse, off until switched on (browsers start audio only
// after a gesture: the switch is one).
const attention = (() => {
  const baseTitle = document.title;
  const button = $('sound-toggle');
  let on = false;
  let audio = null;
  let beeps = 0;
  let severe = new Set();  // the pairs at CONFLICT or worse in the last snapshot

  function beep() {
    beeps += 1;
    if (!audio) return;
    const t = audio.currentTime;
    for (const [start, hz] of [[0, 880], [0.18, 660]]) {
      const osc = audio.createOscillator();
      const gain = audio.createGain();
      osc.frequency.value = hz;
      gain.gain.setValueAtTime(0.0001, t + start);
      gain.gain.exponentialRampToValueAtTime(0.25, t + start + 0.02);
      gain.gain.exponentialRampToValueAtTime(0.0001, t + start + 0.15);
      osc.connect(gain).connect(audio.destination);
      osc.start(t + start);
      osc.stop(t + start + 0.16);
    }
  }

  function show() {
    button.setAttribute('aria-pressed', String(on));
    button.textContent = on ? '♪ sound on' : '♪ sound off';
    button.title = on ? 'a beep when an alert reaches CONFLICT; click to mute'
      : 'muted; click for a beep when an alert reaches CONFLICT';
  }

  button.addEventListener('click', () => {
    on = !on;
    if (on && !audio) {
      const Context = window.AudioContext || window.webkitAudioContext;
      try { audio = Context ? new Context() : null; } catch (e) { audio = null; }
    }
    if (audio && audio.state === 'suspended') audio.resume();
    show();
  });
  show();

  return {
    update(snapshot) {
      const alerts = snapshot.alerts || [];
      document.title = (alerts.length ? '(' + alerts.length + ') ' : '') + baseTitle;
      // An alert an operator acknowledged is silent (docs/console.md).
      const now = new Set(alerts.filter((a) => levelRank(a.level) >= levelRank('CONFLICT') &&
        !a.acknowledged_by).map((a) => a.first_id + '|' + a.second_id));
      const reached = [...now].some((pair) => !severe.has(pair));
      severe = now;
      if (reached && on) beep();
    },
    stats: () => ({ sound: on, beeps }),
  };
})();

// ---------------------------------------------------------------- render time

// performance.now() around each update's rendering (panels, map, chart),
// the last RENDER_SAMPLES; window.wellclearRenderStats() for the benchmark.
const RENDER_SAMPLES = 200;
const renderTimes = [];

function recordRender(ms) {
  renderTimes.push(ms);
  if (renderTimes.length > RENDER_SAMPLES) renderTimes.shift();
}

window.wellclearRenderStats = () => {
  const sorted = renderTimes.slice().sort((a, b) => a - b);
  const at = (q) => (sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))] : null);
  return {
    count: sorted.length,
    last_ms: renderTimes.length ? renderTimes[renderTimes.length - 1] : null,
    median_ms: at(0.5),
    p95_ms: at(0.95),
    max_ms: sorted.length ? sorted[sorted.length - 1] : null,
    tracks: state.snapshot ? (state.snapshot.tracks || []).length : 0,
  };
};
window.wellclearLabels = () => map.labels();
window.wellclearTiles = () => map.tiles();
window.wellclearView = () => map.view();
window.wellclearToScreen = (x, y) => map.toScreen(x, y);
window.wellclearAttention = () => attention.stats();

// ---------------------------------------------------------------- separation chart

function recordSeparation(snapshot) {
  const sep = snapshot.separation || {};
  const t = isNumber(snapshot.stamp_ns) ? snapshot.stamp_ns / 1e6 : Date.now();
  const series = state.separation;
  // A monitor restarted with an older clock (a replay): start over.
  if (series.length && t < series[series.length - 1].t_ms) series.length = 0;
  series.push({
    t_ms: t,
    clearance_m: isNumber(sep.min_clearance_m) ? sep.min_clearance_m : null,
    // Against the ground truth, when a simulation publishes it.
    true_m: isNumber(sep.true_min_clearance_m) ? sep.true_min_clearance_m : null,
  });
  const from = t - CHART_WINDOW_MS;
  let drop = 0;
  while (drop < series.length && series[drop].t_ms < from) ++drop;
  if (drop) series.splice(0, drop);
}

const chart = (() => {
  const canvas = $('chart');
  const pad = { left: 46, right: 12, top: 8, bottom: 20 };

  function draw() {
    const { ctx, w, h } = fitCanvas(canvas);
    ctx.clearRect(0, 0, w, h);
    const series = state.separation;
    const now = series.length ? series[series.length - 1].t_ms : Date.now();
    const values = series.flatMap((p) => [p.clearance_m, p.true_m]).filter(isNumber);
    let lo = Math.min(0, ...values);
    let hi = Math.max(10, ...values);
    const margin = (hi - lo) * 0.08;
    lo -= lo < 0 ? margin : 0;
    hi += margin;
    const pw = w - pad.left - pad.right;
    const ph = h - pad.top - pad.bottom;
    const xOf = (t) => pad.left + pw * (1 - (now - t) / CHART_WINDOW_MS);
    const yOf = (v) => pad.top + ph * (hi - v) / (hi - lo);

    ctx.font = '11px system-ui, sans-serif';
    ctx.lineWidth = 1;
    // Horizontal grid and labels.
    const step = niceStep((hi - lo) / 4);
    ctx.textAlign = 'right'; ctx.textBaseline = 'middle';
    for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
      const y = Math.round(yOf(v)) + 0.5;
      ctx.strokeStyle = INK.grid;
      ctx.beginPath(); ctx.moveTo(pad.left, y); ctx.lineTo(w - pad.right, y); ctx.stroke();
      ctx.fillStyle = INK.muted;
      ctx.fillText(stepLabel(v, step) + ' m', pad.left - 5, y);
    }
    // Time axis: one tick a minute, "now" at the right.
    ctx.textAlign = 'center'; ctx.textBaseline = 'top';
    for (let m = 0; m <= 5; ++m) {
      const x = Math.round(xOf(now - m * 60000)) + 0.5;
      ctx.strokeStyle = INK.grid;
      ctx.beginPath(); ctx.moveTo(x, pad.top); ctx.lineTo(x, h - pad.bottom); ctx.stroke();
      ctx.fillStyle = INK.muted;
      ctx.fillText(m === 0 ? 'now' : '−' + m + ' min', Math.min(x, w - pad.right - 12), h - pad.bottom + 4);
    }
    // Below zero the bodies overlap: a collision.
    const y0 = yOf(0);
    ctx.fillStyle = LEVEL_COLOUR.COLLISION;
    ctx.globalAlpha = 0.07;
    ctx.fillRect(pad.left, y0, pw, h - pad.bottom - y0);
    ctx.globalAlpha = 1;
    ctx.strokeStyle = LEVEL_COLOUR.COLLISION;
    ctx.lineWidth = 1.5;
    ctx.setLineDash([5, 4]);
    ctx.beginPath(); ctx.moveTo(pad.left, y0); ctx.lineTo(w - pad.right, y0); ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = LEVEL_COLOUR.COLLISION;
    ctx.textAlign = 'left'; ctx.textBaseline = 'bottom';
    ctx.fillText('0: the bodies touch', pad.left + 4, y0 - 2);

    // The series; gaps where no pair was evaluated.
    ctx.save();
    ctx.beginPath(); ctx.rect(pad.left, pad.top, pw, ph); ctx.clip();
    const line = (key, ink, dash) => {
      ctx.strokeStyle = ink;
      ctx.lineWidth = 1.75;
      ctx.setLineDash(dash);
      ctx.beginPath();
      let open = false;
      for (const p of series) {
        if (!isNumber(p[key])) { open = false; continue; }
        const x = xOf(p.t_ms);
        const y = yOf(p[key]);
        if (open) ctx.lineTo(x, y); else ctx.moveTo(x, y);
        open = true;
      }
      ctx.stroke();
      ctx.setLineDash([]);
    };
    line('true_m', INK.truth, [4, 3]);
    line('clearance_m', INK.vehicle, []);
    ctx.restore();
    if (!values.length) {
      ctx.fillStyle = INK.muted;
      ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
      ctx.fillText('no separation yet', pad.left + pw / 2, pad.top + ph / 2);
    }
  }
  return { draw };
})();

// ---------------------------------------------------------------- start

window.addEventListener('resize', () => { map.redraw(); chart.draw(); });
setInterval(updateConnection, 250);
map.redraw();
chart.draw();
// The origin and the tile layer; without them (an older monitor, or none
// configured) the map stays in local metres and fetches nothing.
fetch('api/config', { cache: 'no-store' })
  .then((r) => (r.ok ? r.json() : null))
  .then((config) => { if (config) map.configure(config); })
  .catch(() => { /* no config: local metres only */ });
connect();
