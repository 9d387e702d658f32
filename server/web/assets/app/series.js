// A job's diagnostics as columns, one entry per step, in step order.

export const COLUMNS = ['t', 'kinetic', 'internal', 'potential', 'total', 'drift', 'px', 'py', 'pz',
  'angular', 'dt', 'neighbours'];

export class Diagnostics {
  constructor() {
    this.columns = Object.fromEntries(COLUMNS.map((c) => [c, []]));
    this.lastStep = -1;
    this.e0 = null;
  }

  get length() {
    return this.columns.t.length;
  }

  /// Adds one `diagnostics` message; a step already held (a reconnect's overlap) is skipped.
  push(d) {
    if (d.step <= this.lastStep) return false;
    this.lastStep = d.step;
    if (this.e0 === null) this.e0 = d.total_energy;
    const c = this.columns;
    const l = d.angular_momentum;
    c.t.push(d.t);
    c.kinetic.push(d.kinetic_energy);
    c.internal.push(d.internal_energy);
    c.potential.push(d.potential_energy);
    c.total.push(d.total_energy);
    // Relative to the first step's total energy (absolute when that is zero).
    const scale = Math.abs(this.e0) > 0 ? Math.abs(this.e0) : 1;
    c.drift.push((d.total_energy - this.e0) / scale);
    c.px.push(d.momentum.x);
    c.py.push(d.momentum.y);
    c.pz.push(d.momentum.z);
    c.angular.push(Math.hypot(l.x, l.y, l.z));
    c.dt.push(d.dt);
    c.neighbours.push(d.mean_neighbours);
    return true;
  }
}

/// Reduces `x` and the columns `ys` to at most 2 points per bucket of `buckets` (the minimum
/// and the maximum of each column, in the order they occur), so that a long series draws in
/// time proportional to the chart's width and keeps its spikes.
export function decimate(x, ys, buckets) {
  const n = x.length;
  if (n <= 2 * buckets) return [x.slice(), ...ys.map((y) => y.slice())];
  const outX = [];
  const outYs = ys.map(() => []);
  const per = n / buckets;
  for (let b = 0; b < buckets; b++) {
    const lo = Math.floor(b * per);
    const hi = Math.min(n, Math.floor((b + 1) * per));
    if (hi <= lo) continue;
    outX.push(x[lo], x[hi - 1]);
    ys.forEach((y, s) => {
      let iMin = lo;
      let iMax = lo;
      for (let i = lo + 1; i < hi; i++) {
        if (y[i] < y[iMin]) iMin = i;
        if (y[i] > y[iMax]) iMax = i;
      }
      const [first, second] = iMin <= iMax ? [iMin, iMax] : [iMax, iMin];
      outYs[s].push(y[first], y[second]);
    });
  }
  return [outX, ...outYs];
}
