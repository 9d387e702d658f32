// The particle view of a job: fetches frames (the newest asked for, at most ~10 a second),
// draws them with the view of the case's dimension, colours by the chosen field and keeps
// the colour bar and the test-visible state (`data-frame-index`, `data-drawn`) current.

import { frames as listFrames } from './api.js';
import { drawBar } from './colour.js';
import { Pacer } from './dom.js';
import { fetchFrame } from './frames.js';
import { View1D, View2D } from './view2d.js';

/// The fields a user may colour by, with their labels.
export const COLOUR_FIELDS = [['rho', 'ρ'], ['p', 'p'], ['speed', '|v|'], ['u', 'u'], ['h', 'h']];

/// The colour range: the 1st and 99th percentiles of (a sample of at most ~10,000 of) the
/// values, so that a few outliers (a splash, a particle at a wall) do not flatten the rest.
export function robustRange(values) {
  const stride = Math.max(1, Math.floor(values.length / 10000));
  const sample = [];
  for (let i = 0; i < values.length; i += stride) if (Number.isFinite(values[i])) sample.push(values[i]);
  if (!sample.length) return { min: 0, max: 1 };
  sample.sort((a, b) => a - b);
  const at = (q) => sample[Math.min(sample.length - 1, Math.floor(q * (sample.length - 1)))];
  return { min: at(0.01), max: at(0.99) };
}

/// The least time between the starts of two frame fetches (≤ 10 view updates a second).
const MIN_INTERVAL_MS = 100;

export class Viewer {
  /// `life` is the job page's: a frame that arrives after it ended is not drawn.
  constructor(id, dimension, elements, onDrawn, life) {
    this.id = id;
    this.dimension = dimension;
    this.el = elements;
    this.onDrawn = onDrawn;
    this.life = life;
    this.pacer = new Pacer(MIN_INTERVAL_MS, (request) => this.fetchAndDraw(request), life);
    this.frame = null;
    this.forced = false;
    this.walls = undefined;
    this.view = null;
    this.el.field.onchange = () => this.frame && this.show(this.frame.header.index, true);
  }

  async makeView() {
    if (this.dimension === 3) {
      const { View3D } = await import('./view3d.js');
      return new View3D(this.el.canvas);
    }
    return this.dimension === 2 ? new View2D(this.el.canvas) : new View1D(this.el.canvas);
  }

  /// Asks for frame `index` (a number or 'latest'); only the newest request is kept, and one
  /// for the frame already shown is skipped unless `force`.
  show(index, force = false) {
    // A forced redraw (a new colour field) stands even when a newer request replaces it.
    if (force) this.forced = true;
    this.pacer.ask(index);
  }

  get busy() {
    return this.pacer.busy;
  }

  async fetchAndDraw(index) {
    if (!this.forced && this.frame && this.frame.header.index === index) return;
    this.forced = false;
    try {
      await this.load(index);
    } catch (e) {
      if (this.life.ended) return;
      // A frame that cannot be had now (the server busy, a frame not yet flushed): say so
      // and go on with the next one asked for.
      this.el.status.textContent = `frame ${index}: ${e.message}`;
    }
  }

  fields() {
    const axes = ['x', 'y', 'z'].slice(0, this.dimension);
    return axes.concat([this.el.field.value]);
  }

  async load(index) {
    if (!this.view) this.view = await this.makeView();
    if (this.walls === undefined && this.dimension > 1) this.walls = await this.loadWalls();
    const frame = await fetchFrame(this.id, index, this.fields());
    if (this.life.ended) return;
    const field = this.el.field.value;
    const range = robustRange(frame.columns[field]);
    const label = this.el.field.selectedOptions[0].textContent;
    const started = performance.now();
    const drawn = this.view.draw(frame, this.walls, field, range.min, range.max, label);
    const drawMs = performance.now() - started;
    this.frame = frame;
    this.el.canvas.dataset.frameIndex = String(frame.header.index);
    this.el.canvas.dataset.drawn = String(drawn);
    drawBar(this.el.bar, this.el.barMin, this.el.barMax, range.min, range.max);
    this.el.barLabel.textContent = label;
    this.onDrawn(frame, { drawMs, fetchMs: frame.fetchMs, bytes: frame.bytes });
  }

  /// The walls, once: the last boundary frame (walls move rarely; none for mirror walls).
  async loadWalls() {
    const list = await listFrames(this.id, 'boundary');
    if (!list.frames.length) return null;
    const axes = ['x', 'y', 'z'].slice(0, this.dimension);
    return fetchFrame(this.id, list.frames[list.frames.length - 1].index, axes, 'boundary');
  }
}
