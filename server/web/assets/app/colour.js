// A perceptual colour map (viridis, from its five published stops, interpolated linearly) and
// its colour bar.

const STOPS = [[0x44, 0x01, 0x54], [0x3b, 0x52, 0x8b], [0x21, 0x91, 0x8c], [0x5e, 0xc9, 0x62],
  [0xfd, 0xe7, 0x25]];

/// 256 entries of [r, g, b] in 0..255.
export const LUT = Array.from({ length: 256 }, (_, i) => {
  const s = (i / 255) * (STOPS.length - 1);
  const k = Math.min(STOPS.length - 2, Math.floor(s));
  const f = s - k;
  return STOPS[k].map((a, c) => Math.round(a + f * (STOPS[k + 1][c] - a)));
});

/// The LUT index of `v` in [min, max].
export function index(v, min, max) {
  if (!(max > min)) return 128;
  const i = Math.round(((v - min) / (max - min)) * 255);
  return i < 0 ? 0 : i > 255 ? 255 : i;
}

/// Draws the bar into `canvas` and writes the range beside it.
export function drawBar(canvas, minLabel, maxLabel, min, max) {
  const ctx = canvas.getContext('2d');
  canvas.width = 256;
  canvas.height = 1;
  const img = ctx.createImageData(256, 1);
  LUT.forEach(([r, g, b], i) => img.data.set([r, g, b, 255], i * 4));
  ctx.putImageData(img, 0, 0);
  minLabel.textContent = format(min);
  maxLabel.textContent = format(max);
}

export function format(v) {
  if (!Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  return a !== 0 && (a < 1e-3 || a >= 1e5) ? v.toExponential(3) : v.toPrecision(4);
}
