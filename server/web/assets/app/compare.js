// Two or more jobs (a study's variants) side by side: their diagnostics on the same charts,
// and, where their cases declare a reference, the primary error against the wall time
// (Pareto front marked) and against the resolution (with the fitted order), as `sph study`
// draws them.

import * as api from './api.js';
import { CHARTS, TimeChart } from './charts.js';
import { el, escape, state } from './dom.js';
import { Diagnostics } from './series.js';
import { drawXY } from './xychart.js';
import { format } from './colour.js';

const TEMPLATE = `
<h2>Compare</h2>
<div class="panel"><table id="compare-table"><thead><tr><th>job</th><th>name</th><th>status</th>
  <th>particles</th><th>wall</th><th>primary error</th></tr></thead><tbody></tbody></table></div>
<div class="row">
  <section class="panel grow"><canvas id="pareto" class="xy"></canvas></section>
  <section class="panel grow"><canvas id="convergence" class="xy"></canvas>
    <div id="convergence-order" class="muted"></div></section>
</div>
<div class="charts">${CHARTS.map(([id]) => `<div class="chart" id="${id}"></div>`).join('')}</div>`;

async function load(id) {
  const info = await api.job(id);
  const diagnostics = new Diagnostics();
  diagnostics.label = `${info.name} ${id.slice(-6)}`;
  const text = await api.text(`/v1/jobs/${id}/diagnostics`);
  for (const line of text.split('\n')) if (line) diagnostics.push(JSON.parse(line));
  const ref = await api.reference(id, 'latest').catch(() => null);
  const wall = info.started && info.finished ? (Date.parse(info.finished) - Date.parse(info.started)) / 1000 : null;
  const error = ref && ref.norms.length ? ref.norms[0] : null;
  const dimension = (await api.frames(id)).dimension;
  return { id, info, diagnostics, wall, error, dimension };
}

export async function showCompare(root, ids, life) {
  root.innerHTML = TEMPLATE;
  const page = {};
  state.page = page;
  const runs = await Promise.all(ids.map(load));
  if (life.ended) return;
  el('compare-table').querySelector('tbody').innerHTML = runs.map((r) => `<tr>
    <td><a href="#/job/${escape(r.id)}">${escape(r.id)}</a></td><td>${escape(r.info.name)}</td>
    <td>${escape(r.info.status)}</td><td>${r.info.particles}</td>
    <td>${r.wall === null ? '' : `${r.wall.toFixed(2)} s`}</td>
    <td>${r.error ? `${escape(r.error.name)} = ${format(r.error.value)}` : '–'}</td></tr>`).join('');
  const charts = CHARTS.map(([id, title, fields]) =>
    new TimeChart(el(id), title, fields, runs.map((r) => r.diagnostics)));
  charts.forEach((c) => c.redraw());
  drawStudy(runs);
}

/// The points on the Pareto front of (cost, error): none cheaper and more accurate.
export function paretoFront(points) {
  const sorted = [...points].sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  const front = [];
  for (const p of sorted) if (!front.length || p[1] < front[front.length - 1][1]) front.push(p);
  return front;
}

/// Least-squares slope of log y against log x.
export function logSlope(points) {
  const l = points.map(([x, y]) => [Math.log(x), Math.log(y)]);
  const n = l.length;
  const mx = l.reduce((s, p) => s + p[0], 0) / n;
  const my = l.reduce((s, p) => s + p[1], 0) / n;
  const sxy = l.reduce((s, p) => s + (p[0] - mx) * (p[1] - my), 0);
  const sxx = l.reduce((s, p) => s + (p[0] - mx) ** 2, 0);
  return sxx > 0 ? sxy / sxx : NaN;
}

function drawStudy(runs) {
  const measured = runs.filter((r) => r.error && r.error.value > 0);
  const name = measured.length ? measured[0].error.name : 'error';
  const cost = measured.filter((r) => r.wall > 0).map((r) => [r.wall, Math.abs(r.error.value)]);
  drawXY(el('pareto'), { title: 'Error against cost (Pareto front)', x_label: 'wall time (s)',
    y_label: name, log_x: true, log_y: true, series: [
      { name: 'variants', style: 'squares', points: cost },
      { name: 'Pareto front', style: 'line', points: paretoFront(cost) }] });
  // Resolution as particles per dimension, N^(1/d): error ∝ Δx^p ∝ N^(−p/d).
  const resolution = measured.map((r) => [r.info.particles ** (1 / r.dimension), Math.abs(r.error.value)]);
  const order = resolution.length >= 2 ? -logSlope(resolution) : NaN;
  drawXY(el('convergence'), { title: 'Error against resolution', x_label: 'N^(1/d)',
    y_label: name, log_x: true, log_y: true,
    series: [{ name: 'variants', style: 'squares', points: resolution }] });
  el('convergence-order').textContent = Number.isFinite(order)
    ? `fitted order p = ${order.toFixed(2)} (error ∝ Δx^p)` : 'the order needs two runs at different resolutions';
}
