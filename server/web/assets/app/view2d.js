// The particle view of 1D and 2D cases on a canvas: a 2D case as a scatter of x–y coloured by
// the chosen field (written straight into an ImageData, so that 1e6 particles draw in tens of
// milliseconds), a 1D case as the field against x.

import { LUT, index } from './colour.js';
import { drawXY } from './xychart.js';

const BACKGROUND = 0xff1a1310; // #10131a as little-endian RGBA
const WALL = 0xffafa39c >>> 0; // #9ca3af

function rgba([r, g, b]) {
  return (0xff000000 | (b << 16) | (g << 8) | r) >>> 0;
}
const LUT32 = LUT.map(rgba);

export class View2D {
  constructor(canvas) {
    this.canvas = canvas;
    this.bounds = null;
  }

  /// Grows the sticky bounds (so that the view does not jump between frames).
  fit(frame) {
    const f = Object.fromEntries(frame.header.fields.map((h) => [h.name, h]));
    const b = [f.x.min, f.x.max, f.y.min, f.y.max];
    if (!this.bounds) this.bounds = b;
    else this.bounds = [Math.min(this.bounds[0], b[0]), Math.max(this.bounds[1], b[1]),
      Math.min(this.bounds[2], b[2]), Math.max(this.bounds[3], b[3])];
  }

  /// Draws `fluid` coloured by `field` over [min, max], and `walls` (if any) in grey.
  /// Returns the number of particles drawn.
  draw(fluid, walls, field, min, max) {
    const canvas = this.canvas;
    const w = Math.max(1, canvas.clientWidth);
    const h = Math.max(1, canvas.clientHeight);
    canvas.width = w;
    canvas.height = h;
    const ctx = canvas.getContext('2d');
    if (walls) this.fit(walls);
    this.fit(fluid);
    const [x0, x1, y0, y1] = this.bounds;
    const scale = 0.94 * Math.min(w / Math.max(x1 - x0, 1e-12), h / Math.max(y1 - y0, 1e-12));
    const ox = (w - scale * (x1 - x0)) / 2;
    const oy = (h + scale * (y1 - y0)) / 2;
    const n = fluid.header.particles;
    // A particle covers about (area / n) of the fluid: its side in pixels, at least one.
    const area = (x1 - x0) * (y1 - y0) * scale * scale;
    const side = Math.max(1, Math.min(8, Math.round(Math.sqrt(area / Math.max(1, n + (walls ? walls.header.particles : 0))))));
    const img = ctx.createImageData(w, h);
    const pixels = new Uint32Array(img.data.buffer);
    pixels.fill(BACKGROUND);
    const put = (x, y, colour) => {
      const px = Math.floor(ox + (x - x0) * scale);
      const py = Math.floor(oy - (y - y0) * scale) - side + 1;
      for (let j = 0; j < side; j++) {
        const row = py + j;
        if (row < 0 || row >= h) continue;
        for (let i = 0; i < side; i++) {
          const col = px + i;
          if (col >= 0 && col < w) pixels[row * w + col] = colour;
        }
      }
    };
    if (walls) {
      const { x, y } = walls.columns;
      for (let i = 0; i < x.length; i++) put(x[i], y[i], WALL);
    }
    const { x, y } = fluid.columns;
    const values = fluid.columns[field];
    for (let i = 0; i < n; i++) put(x[i], y[i], LUT32[index(values[i], min, max)]);
    ctx.putImageData(img, 0, 0);
    return n;
  }
}

/// A 1D case: the field against x.
export class View1D {
  constructor(canvas) {
    this.canvas = canvas;
  }

  draw(fluid, _walls, field, _min, _max, label) {
    const { x } = fluid.columns;
    const values = fluid.columns[field];
    const points = Array.from(x, (xi, i) => [xi, values[i]]);
    drawXY(this.canvas, { title: `${label} against x, t = ${fluid.header.t.toPrecision(4)}`,
      x_label: 'x', y_label: label, series: [{ name: 'SPH', style: 'dots', points, colour: '#2563eb' }] });
    return points.length;
  }
}
