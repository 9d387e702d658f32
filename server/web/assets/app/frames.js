// The compact binary frames of `GET /v1/jobs/{id}/frames/{k}` (docs/frames.md):
// "SPHF", u32 LE header length, JSON header, zero padding to 8 bytes, then one
// little-endian column per field.

import { bytes } from './api.js';

export function decodeFrame(buffer) {
  const view = new DataView(buffer);
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, 4));
  if (magic !== 'SPHF') throw new Error(`not a frame (magic ${JSON.stringify(magic)})`);
  const length = view.getUint32(4, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 8, length)));
  let offset = Math.ceil((8 + length) / 8) * 8;
  const n = header.particles;
  const f64 = header.precision === 'f64';
  const size = f64 ? 8 : 4;
  const columns = {};
  for (const field of header.fields) {
    // The body is 8-byte aligned, so typed arrays view it without a copy.
    columns[field.name] = f64 ? new Float64Array(buffer, offset, n) : new Float32Array(buffer, offset, n);
    offset += n * size;
  }
  return { header, columns };
}

export async function fetchFrame(id, index, fields, kind = 'fluid') {
  const started = performance.now();
  const buffer = await bytes(`/v1/jobs/${id}/frames/${index}?fields=${fields.join(',')}&kind=${kind}`);
  const frame = decodeFrame(buffer);
  frame.fetchMs = performance.now() - started;
  frame.bytes = buffer.byteLength;
  return frame;
}
