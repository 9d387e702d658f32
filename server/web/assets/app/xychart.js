// A small canvas chart of point sets with their own x (profiles against an exact solution,
// Pareto fronts, convergence): axes with round ticks, linear or log scales, a legend.

import { PALETTE } from './charts.js';
import { format } from './colour.js';

function ticks(lo, hi, count) {
  const step0 = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(step0));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0) || mag * 10;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(v);
  return out;
}

function range(values, include, log, tight = false) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values.concat(include)) {
    if (!Number.isFinite(v) || (log && v <= 0)) continue;
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  if (!(hi >= lo)) return [0, 1];
  if (log) return [Math.log10(lo) - 0.05, Math.log10(hi) + 0.05];
  const pad = tight && hi > lo ? 0 : hi > lo ? (hi - lo) * 0.05 : Math.abs(hi) * 0.1 || 1;
  return [lo - pad, hi + pad];
}

/// Draws `chart` = {title, x_label, y_label, series: [{name, style, points, colour?}],
/// log_x?, log_y?, y_include?, x_tight?} into `canvas` (sized to its CSS box); a series may
/// also carry `markers` (dots on its line), `size` (their radius in pixels) and `legend`
/// (false: not listed), as the reference panels of `GET /v1/jobs/{id}/reference` do.
export function drawXY(canvas, chart) {
  const dpr = devicePixelRatio || 1;
  const w = canvas.clientWidth || 480;
  const h = canvas.clientHeight || 300;
  canvas.width = Math.round(w * dpr);
  canvas.height = Math.round(h * dpr);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, w, h);
  const box = { left: 64, right: w - 12, top: 26, bottom: h - 40 };
  const all = chart.series.flatMap((s) => s.points);
  const [x0, x1] = range(all.map((p) => p[0]), [], chart.log_x, chart.x_tight);
  const [y0, y1] = range(all.map((p) => p[1]), chart.y_include || [], chart.log_y);
  const tx = (v) => (chart.log_x ? Math.log10(v) : v);
  const ty = (v) => (chart.log_y ? Math.log10(v) : v);
  const px = (v) => box.left + ((tx(v) - x0) / (x1 - x0)) * (box.right - box.left);
  const py = (v) => box.bottom - ((ty(v) - y0) / (y1 - y0)) * (box.bottom - box.top);
  ctx.strokeStyle = '#9ca3af';
  ctx.strokeRect(box.left, box.top, box.right - box.left, box.bottom - box.top);
  ctx.fillStyle = '#374151';
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'center';
  for (const v of ticks(x0, x1, 6)) {
    const x = box.left + ((v - x0) / (x1 - x0)) * (box.right - box.left);
    ctx.fillText(chart.log_x ? format(10 ** v) : format(v), x, box.bottom + 14);
  }
  ctx.textAlign = 'right';
  for (const v of ticks(y0, y1, 5)) {
    const y = box.bottom - ((v - y0) / (y1 - y0)) * (box.bottom - box.top);
    ctx.fillText(chart.log_y ? format(10 ** v) : format(v), box.left - 4, y + 4);
  }
  ctx.textAlign = 'center';
  ctx.fillText(chart.x_label || '', (box.left + box.right) / 2, h - 6);
  ctx.font = '600 12px system-ui, sans-serif';
  ctx.fillText(chart.title || '', (box.left + box.right) / 2, 16);
  ctx.save();
  ctx.translate(12, (box.top + box.bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.font = '11px system-ui, sans-serif';
  ctx.fillText(chart.y_label || '', 0, 0);
  ctx.restore();
  ctx.save();
  ctx.beginPath();
  ctx.rect(box.left, box.top, box.right - box.left, box.bottom - box.top);
  ctx.clip();
  chart.series.forEach((s, k) => {
    const colour = s.colour || PALETTE[k % PALETTE.length];
    ctx.strokeStyle = colour;
    ctx.fillStyle = colour;
    const pts = s.points.filter((p) => Number.isFinite(tx(p[0])) && Number.isFinite(ty(p[1])));
    if (s.style === 'line') {
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      pts.forEach((p, i) => (i ? ctx.lineTo(px(p[0]), py(p[1])) : ctx.moveTo(px(p[0]), py(p[1]))));
      ctx.stroke();
    }
    if (s.style !== 'line' || s.markers) {
      const r = s.size ? Math.min(4, s.size) : s.style === 'squares' ? 3 : pts.length > 2000 ? 1 : 2;
      if (s.style === 'squares') {
        ctx.lineWidth = 1.2;
        for (const p of pts) ctx.strokeRect(px(p[0]) - r, py(p[1]) - r, 2 * r, 2 * r);
      } else {
        ctx.globalAlpha = pts.length > 2000 ? 0.6 : 1;
        for (const p of pts) ctx.fillRect(px(p[0]) - r, py(p[1]) - r, 2 * r, 2 * r);
        ctx.globalAlpha = 1;
      }
    }
  });
  ctx.restore();
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'left';
  chart.series.filter((s) => s.legend !== false).forEach((s, k) => {
    ctx.fillStyle = s.colour || PALETTE[chart.series.indexOf(s) % PALETTE.length];
    ctx.fillRect(box.left + 8, box.top + 8 + k * 15, 10, 10);
    ctx.fillStyle = '#111827';
    ctx.fillText(s.name, box.left + 22, box.top + 17 + k * 15);
  });
}
