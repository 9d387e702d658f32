// The time-series charts of a job page (uPlot): every step is held, and each redraw draws a
// min/max decimation of it to the chart's width, at most a few times a second.

import uPlot from '../vendor/uplot/uPlot.esm.js';
import { decimate } from './series.js';

export const PALETTE = ['#2563eb', '#dc2626', '#16a34a', '#111827', '#9333ea', '#ea580c',
  '#0891b2', '#be185d'];

/// The charts of a job page: [element id, title, [column, label]...].
export const CHARTS = [
  ['chart-energy', 'Energies', [['kinetic', 'kinetic'], ['internal', 'internal'],
    ['potential', 'potential'], ['total', 'total']]],
  ['chart-drift', 'Relative energy drift (E − E₀)/|E₀|', [['drift', 'drift']]],
  ['chart-momentum', 'Linear momentum', [['px', 'Px'], ['py', 'Py'], ['pz', 'Pz']]],
  ['chart-angular', 'Angular momentum |L|', [['angular', '|L|']]],
  ['chart-dt', 'Time step dt', [['dt', 'dt']]],
  ['chart-neighbours', 'Mean neighbours', [['neighbours', 'neighbours']]],
];

/// Draws a vertical line at `chart.markerT` (the replayed frame's time).
function markerPlugin() {
  return {
    hooks: {
      draw: (u) => {
        if (u.markerT == null) return;
        const x = u.valToPos(u.markerT, 'x', true);
        const ctx = u.ctx;
        ctx.save();
        ctx.strokeStyle = '#f59e0b';
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.moveTo(x, u.bbox.top);
        ctx.lineTo(x, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.restore();
      },
    },
  };
}

/// One chart: `sources` are [{label, columns}] — one diagnostics store per job compared —
/// and `fields` the [column, label] pairs drawn from each.
export class TimeChart {
  constructor(container, title, fields, sources) {
    this.container = container;
    this.fields = fields;
    this.sources = sources;
    const series = [{ label: 't' }];
    let colour = 0;
    for (const source of sources) {
      for (const [, label] of fields) {
        const name = sources.length > 1 ? `${source.label}: ${label}` : label;
        series.push({ label: name, stroke: PALETTE[colour++ % PALETTE.length], width: 1.5,
          spanGaps: true, points: { show: false } });
      }
    }
    const head = document.createElement('div');
    head.className = 'title';
    head.textContent = title;
    container.replaceChildren(head);
    this.plot = new uPlot({
      width: Math.max(300, container.clientWidth - 8),
      height: 220,
      series,
      scales: { x: { time: false } },
      axes: [{ label: 't' }, { size: 70 }],
      legend: { live: true },
      plugins: [markerPlugin()],
    }, [[], ...series.slice(1).map(() => [])], container);
  }

  /// Redraws from the sources' current data.
  redraw() {
    const buckets = Math.max(100, Math.floor(this.plot.bbox.width / devicePixelRatio));
    let data;
    if (this.sources.length === 1) {
      const c = this.sources[0].columns;
      data = decimate(c.t, this.fields.map(([f]) => c[f]), buckets);
    } else {
      data = mergeSources(this.sources, this.fields, buckets);
    }
    this.plot.setData(data);
    this.container.dataset.points = String(this.sources[0].length);
  }

  setMarker(t) {
    this.plot.markerT = t;
    this.plot.redraw(false);
  }

  resize() {
    this.plot.setSize({ width: Math.max(300, this.container.clientWidth - 8), height: 220 });
  }
}

/// Several jobs on one x axis: the union of their decimated times, each job's values at its
/// own times and gaps (spanned) elsewhere.
function mergeSources(sources, fields, buckets) {
  const parts = sources.map((s) => decimate(s.columns.t, fields.map(([f]) => s.columns[f]), buckets));
  const points = [];
  parts.forEach((p, s) => p[0].forEach((t, i) => points.push([t, s, i])));
  points.sort((a, b) => a[0] - b[0]);
  const x = points.map((p) => p[0]);
  const ys = [];
  parts.forEach((p, s) => {
    for (let f = 0; f < fields.length; f++) {
      ys.push(points.map(([, src, i]) => (src === s ? p[1 + f][i] : null)));
    }
  });
  return [x, ...ys];
}

/// Calls `draw` at most every `ms`, and once more after the last request.
export function throttle(draw, ms) {
  let timer = null;
  let last = 0;
  return () => {
    if (timer) return;
    const wait = Math.max(0, last + ms - performance.now());
    timer = setTimeout(() => {
      timer = null;
      last = performance.now();
      draw();
    }, wait);
  };
}
