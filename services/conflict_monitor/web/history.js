// The alert history panel: the monitor's SQLite history through
// /api/history (filter by pair member, level and time window; sort by any
// column; CSV export), and the operator's acknowledgement of active alerts
// (POST /api/ack, who and when stored in the history). When the monitor
// needs a bearer token (http.token_file), the operator types it once; it is
// kept in this browser's localStorage and sent as "Authorization: Bearer".
// Plain script, no build step; reads the snapshot app.js dispatches as the
// 'wellclear-snapshot' window event.
'use strict';

(function historyPanel() {
  const el = (id) => document.getElementById(id);
  const store = {
    get: (k) => { try { return localStorage.getItem(k) || ''; } catch (e) { return ''; } },
    set: (k, v) => { try { localStorage.setItem(k, v); } catch (e) { /* private mode */ } },
  };
  const hist = {
    config: null,
    rows: [],
    sort: { key: 'stamp_ns', descending: true },
    selected: null,  // the row id clicked
    activeAlerts: [],
  };

  function headers() {
    const token = el('history-token').value.trim();
    return token ? { Authorization: 'Bearer ' + token } : {};
  }

  function utc(ns) {
    if (typeof ns !== 'number' || ns <= 0) return '—';
    return new Date(ns / 1e6).toISOString().slice(5, 19).replace('T', ' ');
  }

  function escapeText(text) {
    return String(text).replace(/[&<>"']/g, (c) => (
      { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
  }

  // The query of the filter form, as URL parameters.
  function queryParams() {
    const p = new URLSearchParams();
    const id = el('history-id').value.trim();
    if (id) p.set('id', id);
    const level = el('history-level').value;
    if (level) p.set('level', level);
    const hours = Number(el('history-window').value);
    if (hours > 0) p.set('from', String(Math.max(0, Date.now() - hours * 3600e3) * 1e6));
    p.set('order', 'desc');
    p.set('limit', '1000');
    return p;
  }

  function setStatus(text, isError = false) {
    const s = el('history-status');
    s.textContent = text;
    s.classList.toggle('error', isError);
  }

  async function load() {
    if (!hist.config || !hist.config.history) return;
    try {
      const r = await fetch('api/history?' + queryParams().toString(), { headers: headers(), cache: 'no-store' });
      const body = await r.json();
      if (!r.ok) {
        setStatus(r.status === 401 ? 'needs the token (the monitor\'s http.token_file)'
          : body.error || ('HTTP ' + r.status), true);
        return;
      }
      hist.rows = body.events;
      setStatus(body.count + ' event' + (body.count === 1 ? '' : 's') + (body.truncated ? ' (the newest 1,000; narrow the filter)' : ''));
      render();
    } catch (e) {
      setStatus('history: ' + e.message, true);
    }
  }

  const levels = ['CLEAR', 'ADVISORY', 'WARNING', 'CONFLICT', 'COLLISION'];
  function sortValue(row, key) {
    if (key === 'pair') return row.first_id + '/' + row.second_id;
    if (key === 'level' || key === 'worst_level') return levels.indexOf(row[key]);
    return row[key];
  }

  function render() {
    const { key, descending } = hist.sort;
    const rows = hist.rows.slice().sort((a, b) => {
      const x = sortValue(a, key);
      const y = sortValue(b, key);
      const c = x < y ? -1 : x > y ? 1 : a.id - b.id;
      return descending ? -c : c;
    });
    document.querySelectorAll('#history-table th[data-key]').forEach((th) => {
      th.dataset.sorted = th.dataset.key === key ? (descending ? 'desc' : 'asc') : '';
    });
    el('history-rows').innerHTML = rows.map((r) => (
      '<tr data-id="' + r.id + '" class="level-row-' + escapeText(r.worst_level) +
      (r.id === hist.selected ? ' selected' : '') + '">' +
      '<td title="' + escapeText(new Date(r.stamp_ns / 1e6).toISOString()) + '">' + escapeText(utc(r.stamp_ns)) + '</td>' +
      '<td>' + escapeText(r.event) + (r.acknowledged_by ? ' <span class="hint">by ' + escapeText(r.acknowledged_by) + '</span>' : '') + '</td>' +
      '<td>' + escapeText(r.first_id + ' / ' + r.second_id) + '</td>' +
      '<td><span class="level level-' + escapeText(r.level) + '">' + escapeText(r.level) + '</span></td>' +
      '<td><span class="level level-' + escapeText(r.worst_level) + '">' + escapeText(r.worst_level) + '</span></td>' +
      '<td>' + (typeof r.min_distance_m === 'number' ? r.min_distance_m.toFixed(1) + ' m' : '—') + '</td>' +
      '</tr>')).join('');
  }

  // A clicked entry: the map shows the pair (app.js's hook), at the entry's
  // time when the page replays a recording.
  function select(row) {
    hist.selected = row.id;
    render();
    window.dispatchEvent(new CustomEvent('wellclear-focus', {
      detail: { ids: [row.first_id, row.second_id], stamp_ns: row.stamp_ns, at: row.min_distance_ns },
    }));
  }

  async function exportCsv() {
    try {
      const r = await fetch('api/history.csv?' + queryParams().toString(), { headers: headers(), cache: 'no-store' });
      if (!r.ok) { setStatus('CSV: HTTP ' + r.status, true); return; }
      const url = URL.createObjectURL(await r.blob());
      const a = document.createElement('a');
      a.href = url;
      a.download = 'wellclear-alerts.csv';
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    } catch (e) {
      setStatus('CSV: ' + e.message, true);
    }
  }

  // Active alerts with an acknowledge button each.
  function renderActive() {
    const list = el('history-active');
    if (!hist.activeAlerts.length) { list.innerHTML = '<li class="hint">no active alert</li>'; return; }
    list.innerHTML = hist.activeAlerts.map((a) => (
      '<li><span class="level level-' + escapeText(a.level) + '">' + escapeText(a.level) + '</span> ' +
      escapeText(a.first_id + ' / ' + a.second_id) + ' ' +
      (a.acknowledged_by
        ? '<span class="ack-done" data-pair="' + escapeText(a.first_id + '/' + a.second_id) + '">acknowledged by ' + escapeText(a.acknowledged_by) + '</span>'
        : '<button type="button" class="ack" data-first="' + escapeText(a.first_id) + '" data-second="' + escapeText(a.second_id) + '">acknowledge</button>') +
      '</li>')).join('');
  }

  async function acknowledge(first, second) {
    const by = el('history-operator').value.trim();
    if (!by) { setStatus('type your name (operator) to acknowledge', true); el('history-operator').focus(); return; }
    const p = new URLSearchParams({ first, second, by });
    try {
      const r = await fetch('api/ack?' + p.toString(), { method: 'POST', headers: headers() });
      const body = await r.json();
      if (!r.ok) { setStatus(r.status === 401 ? 'acknowledging needs the token' : body.error, true); return; }
      setStatus('acknowledged ' + first + ' / ' + second + ' by ' + by);
      setTimeout(load, 400);  // the ACK row, once the writer committed it
    } catch (e) {
      setStatus('acknowledge: ' + e.message, true);
    }
  }

  window.addEventListener('wellclear-snapshot', (e) => {
    const alerts = (e.detail && e.detail.alerts) || [];
    const key = JSON.stringify(alerts.map((a) => [a.first_id, a.second_id, a.level, a.acknowledged_by || '']));
    if (key === hist.activeKey) return;
    hist.activeKey = key;
    hist.activeAlerts = alerts;
    renderActive();
  });

  async function start() {
    try {
      const r = await fetch('api/config', { cache: 'no-store' });
      hist.config = await r.json();
    } catch (e) {
      hist.config = { history: false };
    }
    if (!hist.config.history) {
      el('history').classList.add('no-history');
      setStatus('this monitor keeps no history (history { path: "" })');
    }
    el('history-token-row').hidden = !hist.config.token_required;
    // A replay has nothing to acknowledge: that is the live monitor's.
    if (hist.config.replay) {
      el('history-active').hidden = true;
      el('history-operator').closest('label').hidden = true;
    }
    el('history-token').value = store.get('wellclear.token');
    el('history-operator').value = store.get('wellclear.operator');
    renderActive();
    load();
    setInterval(() => { if (el('history-follow').checked) load(); }, 5000);
  }

  el('history-filter').addEventListener('submit', (e) => { e.preventDefault(); load(); });
  el('history-filter').addEventListener('change', load);
  el('history-csv').addEventListener('click', exportCsv);
  el('history-token').addEventListener('change', () => { store.set('wellclear.token', el('history-token').value.trim()); load(); });
  el('history-operator').addEventListener('change', () => store.set('wellclear.operator', el('history-operator').value.trim()));
  document.querySelectorAll('#history-table th[data-key]').forEach((th) => th.addEventListener('click', () => {
    const k = th.dataset.key;
    hist.sort = { key: k, descending: hist.sort.key === k ? !hist.sort.descending : true };
    render();
  }));
  el('history-rows').addEventListener('click', (e) => {
    const tr = e.target.closest('tr[data-id]');
    if (!tr) return;
    const row = hist.rows.find((r) => String(r.id) === tr.dataset.id);
    if (row) select(row);
  });
  el('history-active').addEventListener('click', (e) => {
    const b = e.target.closest('button.ack');
    if (b) acknowledge(b.dataset.first, b.dataset.second);
  });
  // For the browser test: the rows shown, in order.
  window.wellclearHistory = () => Array.from(document.querySelectorAll('#history-rows tr')).map((tr) => tr.dataset.id);
  start();
})();
