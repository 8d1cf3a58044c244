// The replay timeline, shown when the monitor serves a recording
// (wellclear-monitor --replay FILE.wcr): play/pause, speed 0.25×–20×, seek
// by dragging the slider (or clicking an entry of the alert history), and
// the alerts as recorded or recomputed by this monitor's configuration.
// The page is otherwise the live one: the snapshots come through the same
// stream, with a "replay" object carrying the position. Controls are POST
// /api/replay; with a token configured, history.js's token field is used.
'use strict';

(function replayBar() {
  const el = (id) => document.getElementById(id);
  let replay = null;     // the latest state (from /api/config, then each snapshot)
  let dragging = false;  // the slider is held: do not move it under the pointer

  function clock(ns) {
    return new Date(ns / 1e6).toISOString().slice(11, 23);
  }
  function seconds(ns) { return (ns / 1e9).toFixed(1) + ' s'; }

  function show(state) {
    replay = state;
    el('replay-bar').hidden = false;
    document.body.classList.add('replaying');
    const span = Math.max(1, state.end_ns - state.start_ns);
    if (!dragging) el('replay-slider').value = String(Math.round(1000 * (state.position_ns - state.start_ns) / span));
    el('replay-play').textContent = state.playing ? '❚❚ pause' : '▶ play';
    el('replay-play').setAttribute('aria-pressed', String(state.playing));
    el('replay-speed').value = String(state.speed);
    el('replay-alerts').value = state.alerts;
    el('replay-time').textContent = clock(state.position_ns) + ' UTC · ' +
      seconds(state.position_ns - state.start_ns) + ' / ' + seconds(span);
    el('replay-file').textContent = state.path.split('/').pop();
    el('replay-file').title = state.path + ' — ' + state.entries + ' entries';
  }

  async function control(params) {
    const token = (el('history-token') && el('history-token').value.trim()) || '';
    const r = await fetch('api/replay?' + new URLSearchParams(params).toString(), {
      method: 'POST', headers: token ? { Authorization: 'Bearer ' + token } : {},
    });
    const body = await r.json();
    if (r.ok) show(body); else el('replay-time').textContent = body.error || ('HTTP ' + r.status);
    return body;
  }

  function seekTo(ns) {
    if (!replay) return Promise.resolve();
    const t = Math.min(replay.end_ns, Math.max(replay.start_ns, ns));
    return control({ seek: String(t) });
  }

  el('replay-play').addEventListener('click', () => control({ play: replay && replay.playing ? '0' : '1' }));
  el('replay-speed').addEventListener('change', () => control({ speed: el('replay-speed').value }));
  el('replay-alerts').addEventListener('change', () => control({ alerts: el('replay-alerts').value }));
  const slider = el('replay-slider');
  slider.addEventListener('pointerdown', () => { dragging = true; });
  slider.addEventListener('change', () => {
    dragging = false;
    if (!replay) return;
    seekTo(replay.start_ns + Math.round((replay.end_ns - replay.start_ns) * Number(slider.value) / 1000));
  });
  window.addEventListener('wellclear-snapshot', (e) => { if (e.detail && e.detail.replay) show(e.detail.replay); });
  // An alert history entry clicked: its time, a little before, paused.
  window.addEventListener('wellclear-focus', (e) => {
    if (!replay || !e.detail || typeof e.detail.stamp_ns !== 'number') return;
    control({ play: '0', seek: String(Math.max(replay.start_ns, e.detail.stamp_ns)) });
  });
  // For tests and scripts: seek and wait for the snapshot at that instant.
  window.wellclearReplay = {
    state: () => replay,
    seek: seekTo,
    control,
  };

  fetch('api/config', { cache: 'no-store' }).then((r) => r.json()).then((c) => {
    if (c.replay) show(c.replay);
  }).catch(() => {});
})();
