# ruff: noqa: E501  (the page: HTML and script lines are kept whole)
"""The live dashboard: one self-contained page (no CDN, no chart library: the traces are
drawn on canvases by a few lines of script), fed by the server-sent events of
``/api/stream``.

Per monitor: its state at a glance (healthy, an alarm with its kind and size, or no
data), the age of its last sample, the measured channels of the last minute (those of
its sensor set among ``x, v, phi, a_base, a_ground``; the floors are not drawn), the smoothed residual, both estimates against their thresholds, and the alarm
timeline from the database (with the sensor a sensor fault names), its outages; the
post-earthquake reports are linked below.

Memory: the page holds one minute of trend rows per monitor (trimmed by time, and never
more than ``MAX_ROWS``), the newest 200 events and 20 report names, each replaced when
the stream sends new ones; nothing else accumulates (``benches/dashboard_soak.py``
measures its heap after forced garbage collections).
"""

from __future__ import annotations

__all__ = ["PAGE"]

PAGE = r"""<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>mrfault monitor</title>
<style>
body { font-family: system-ui, sans-serif; margin: 0; background: #f4f5f7; color: #222; }
header { padding: 10px 18px; background: #263238; color: #fff; display: flex; gap: 18px; align-items: baseline; }
header h1 { font-size: 18px; margin: 0; }
.monitor { background: #fff; margin: 12px 18px; padding: 12px 16px; border-radius: 6px; box-shadow: 0 1px 3px #0002; }
.top { display: flex; gap: 16px; align-items: center; flex-wrap: wrap; }
.badge { font-weight: 700; padding: 6px 14px; border-radius: 4px; color: #fff; font-size: 18px; }
.healthy { background: #2e7d32; } .alarm { background: #c62828; } .nodata { background: #757575; }
.facts { font-size: 13px; color: #444; }
.grid { display: grid; grid-template-columns: repeat(3, 1fr); gap: 8px; margin-top: 8px; }
.chart { border: 1px solid #ddd; border-radius: 4px; }
.chart h3 { font-size: 12px; margin: 2px 6px; font-weight: 600; color: #555; }
canvas { width: 100%; height: 130px; display: block; }
.timeline canvas { height: 60px; }
.recent { font-size: 12px; color: #333; margin: 4px 6px; }
.recent td { padding: 0 10px 0 0; }
#reports { margin: 12px 18px; font-size: 13px; }
</style>
</head>
<body>
<header><h1>mrfault monitor</h1><span id="clock"></span><span id="conn">connecting...</span></header>
<div id="monitors"></div>
<div id="reports"></div>
<script>
"use strict";
const token = new URLSearchParams(location.search).get("token");
const q = token ? "?token=" + encodeURIComponent(token) : "";
const WINDOW = 60;  // seconds of traces shown
const MAX_ROWS = 6000;  // trend rows kept per monitor at most (a minute at 100 Hz)
const traces = {};  // monitor -> rows [t, x, v, phi, smoothed, stiffness, damping, verdict, a_base, a_ground]
const MEASURED = {x: 1, v: 2, phi: 3, a_base: 8, a_ground: 9};  // channel -> its column in a row
let events = [];  // the newest events, replaced when the stream sends them
let reportsShown = null;
const COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c"];

function card(name) {
  let el = document.getElementById("m-" + name);
  if (el) return el;
  el = document.createElement("div");
  el.className = "monitor"; el.id = "m-" + name;
  el.innerHTML = `<div class="top"><span class="badge nodata" data-k="badge">no data</span>
    <b>${name}</b><span class="facts" data-k="facts"></span></div>
    <div class="grid">
      <div class="chart"><h3>x [m]</h3><canvas data-k="x"></canvas></div>
      <div class="chart"><h3>v [m/s]</h3><canvas data-k="v"></canvas></div>
      <div class="chart"><h3>phi [N]</h3><canvas data-k="phi"></canvas></div>
      <div class="chart" hidden><h3>a_base [m/s^2]</h3><canvas data-k="a_base"></canvas></div>
      <div class="chart" hidden><h3>a_ground [m/s^2]</h3><canvas data-k="a_ground"></canvas></div>
      <div class="chart"><h3>smoothed residual [1/s]</h3><canvas data-k="smoothed"></canvas></div>
      <div class="chart"><h3>stiffness dA vs threshold</h3><canvas data-k="stiffness"></canvas></div>
      <div class="chart"><h3>damping dA vs threshold</h3><canvas data-k="damping"></canvas></div>
    </div>
    <div class="chart timeline"><h3>alarm timeline (database)</h3><canvas data-k="timeline"></canvas>
      <table class="recent" data-k="recent"></table></div>`;
  document.getElementById("monitors").appendChild(el);
  return el;
}

function part(el, k) { return el.querySelector(`[data-k="${k}"]`); }

function plot(canvas, t, series, limits, tEnd) {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, w, h);
  let lo = Infinity, hi = -Infinity;
  for (const s of series) for (const y of s) if (y !== null) { lo = Math.min(lo, y); hi = Math.max(hi, y); }
  for (const l of limits) { lo = Math.min(lo, -l); hi = Math.max(hi, l); }
  if (!isFinite(lo)) { lo = -1; hi = 1; }
  if (hi - lo < 1e-12) { hi += 1e-6; lo -= 1e-6; }
  const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
  const tStart = tEnd - WINDOW;
  const X = tt => 36 + (tt - tStart) / WINDOW * (w - 40);
  const Y = y => h - 4 - (y - lo) / (hi - lo) * (h - 8);
  g.fillStyle = "#888"; g.font = "10px sans-serif";
  g.fillText(hi.toPrecision(3), 2, 10); g.fillText(lo.toPrecision(3), 2, h - 2);
  g.strokeStyle = "#eee"; g.beginPath(); g.moveTo(36, Y(0)); g.lineTo(w, Y(0)); g.stroke();
  for (const l of limits) {
    g.strokeStyle = "#c62828"; g.setLineDash([4, 3]);
    for (const y of [l, -l]) { g.beginPath(); g.moveTo(36, Y(y)); g.lineTo(w, Y(y)); g.stroke(); }
    g.setLineDash([]);
  }
  series.forEach((s, i) => {
    g.strokeStyle = COLOURS[i % COLOURS.length]; g.lineWidth = 1.3; g.beginPath();
    let pen = false;
    for (let j = 0; j < t.length; j++) {
      if (s[j] === null || t[j] < tStart) { pen = false; continue; }
      if (pen) g.lineTo(X(t[j]), Y(s[j])); else { g.moveTo(X(t[j]), Y(s[j])); pen = true; }
    }
    g.stroke();
  });
}

function timeline(canvas, events, tEnd) {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, w, h);
  if (!events.length) { g.fillStyle = "#888"; g.fillText("no alarms", 40, h / 2); return; }
  const t0 = Math.min(...events.map(e => e.start)), span = Math.max(tEnd - t0, 1);
  const X = tt => 36 + (tt - t0) / span * (w - 46);
  g.fillStyle = "#888"; g.font = "10px sans-serif";
  g.fillText(t0.toFixed(1) + " s", 36, h - 2); g.fillText(tEnd.toFixed(1) + " s", w - 50, h - 2);
  for (const e of events) {
    const end = e.end === null ? tEnd : e.end;
    g.fillStyle = e.kind === "stiffness" ? "#c62828" : e.kind === "damping" ? "#6a1b9a" : "#ef6c00";
    g.fillRect(X(e.start), 8, Math.max(2, X(end) - X(e.start)), 22);
    g.fillStyle = "#222";
    g.fillText(`${e.kind}${e.sensor ? " (" + e.sensor + ")" : ""} ${e.delta_a === null ? "" : e.delta_a.toFixed(3)}`, X(e.start), 42);
  }
}

function recent(table, list) {
  // The newest events as text, with the sensor a sensor fault names.
  const text = v => v === null ? "open" : v.toFixed(3);
  table.replaceChildren(...list.slice(0, 5).map(e => {
    const tr = document.createElement("tr");
    for (const cell of [e.kind, e.sensor ? "sensor " + e.sensor : "", "start " + e.start.toFixed(3),
                        "end " + text(e.end), "dA " + (e.delta_a === null ? "-" : e.delta_a.toFixed(3))]) {
      const td = document.createElement("td"); td.textContent = cell; tr.appendChild(td);
    }
    return tr;
  }));
}

function update(state) {
  document.getElementById("clock").textContent = new Date(state.time * 1000).toLocaleTimeString();
  const newEvents = state.events !== null;
  if (newEvents) events = state.events;
  for (const m of state.monitors) {
    const el = card(m.name);
    const rows = (traces[m.name] = traces[m.name] || []);
    for (const r of state.traces[m.name] || []) rows.push(r);
    const tEnd = rows.length ? rows[rows.length - 1][0] : 0;
    let drop = 0;
    while (drop < rows.length && (rows[drop][0] < tEnd - WINDOW || rows.length - drop > MAX_ROWS)) drop++;
    if (drop) rows.splice(0, drop);
    const badge = part(el, "badge");
    if (m.state === "alarm" && m.alarm) {
      badge.className = "badge alarm";
      badge.textContent = `ALARM: ${m.alarm.kind}${m.alarm.sensor ? " (sensor " + m.alarm.sensor + ")" : ""} dA = ${m.alarm.delta_a === null ? "?" : m.alarm.delta_a.toFixed(3)}`;
    } else if (m.state === "no data") {
      badge.className = "badge nodata"; badge.textContent = "NO DATA";
    } else {
      badge.className = "badge healthy"; badge.textContent = "healthy";
    }
    const age = m.last_sample_age === null ? "never" : m.last_sample_age.toFixed(1) + " s ago";
    const resumed = m.resumed_after ? ` | resumed after t = ${m.resumed_after.t.toFixed(3)} s` : "";
    const o = m.last_outage;
    const outages = m.outages ? ` | ${m.outages} outage${m.outages > 1 ? "s" : ""} (last: ${o.seconds.toFixed(1)} s without data before t = ${o.t_to.toFixed(3)} s)` : "";
    part(el, "facts").textContent =
      `last sample ${age} (t = ${m.last_t === null ? "-" : m.last_t.toFixed(3)} s) | ${m.samples} samples | ` +
      `${m.dropped} dropped | ${m.bad_lines} bad lines${resumed}${outages}`;
    const t = rows.map(r => r[0]);
    const col = k => rows.map(r => r[k]);
    // The channels the monitor's sensor set measures, each on its chart; the others hidden.
    const measured = m.channels || ["x", "v", "phi"];
    for (const [k, c] of Object.entries(MEASURED)) {
      const chart = part(el, k), shown = measured.includes(k);
      chart.parentElement.hidden = !shown;
      if (shown) plot(chart, t, [col(c)], [], tEnd);
    }
    plot(part(el, "smoothed"), t, [col(4)], [], tEnd);
    const th = m.thresholds || {};
    plot(part(el, "stiffness"), t, [col(5)], th.stiffness ? [th.stiffness] : [], tEnd);
    plot(part(el, "damping"), t, [col(6)], th.damping ? [th.damping] : [], tEnd);
    const mine = events.filter(e => e.monitor === m.name);
    timeline(part(el, "timeline"), mine, tEnd);
    if (newEvents) recent(part(el, "recent"), mine);
  }
  if (state.reports !== null) {
    const reports = state.reports;
    document.getElementById("reports").innerHTML = reports.length
      ? "<b>Earthquake reports:</b> " + reports.map(r => `<a href="/reports/${r}${q}">${r}</a>`).join(", ")
      : "";
  }
}

function connect() {
  const source = new EventSource("/api/stream" + q);
  source.onopen = () => { document.getElementById("conn").textContent = "live"; };
  source.onmessage = msg => update(JSON.parse(msg.data));
  source.onerror = () => { document.getElementById("conn").textContent = "reconnecting..."; };
}
connect();
</script>
</body>
</html>
"""
