// The run against the reference its case declares (`GET /v1/jobs/{id}/reference`): the same
// panels and error norms `sph plot` and `sph run` give, for the frame on view.

import { ApiError, reference } from './api.js';
import { format } from './colour.js';
import { drawXY } from './xychart.js';

const MIN_INTERVAL_MS = 1000;

export class ReferenceView {
  constructor(id, section) {
    this.id = id;
    this.section = section;
    this.panels = section.querySelector('#reference-panels');
    this.norms = section.querySelector('#reference-norms');
    this.absent = false;
    this.busy = false;
    this.pending = null;
    this.last = 0;
  }

  /// Asks for the comparison at frame `index`; live updates at most once a second.
  show(index, now = false) {
    if (this.absent) return;
    this.pending = index;
    if (now) this.last = 0;
    this.pump();
  }

  async pump() {
    if (this.busy || this.pending === null) return;
    const wait = this.last + MIN_INTERVAL_MS - performance.now();
    if (wait > 0) {
      setTimeout(() => this.pump(), wait);
      return;
    }
    const index = this.pending;
    this.pending = null;
    this.busy = true;
    this.last = performance.now();
    try {
      this.draw(await reference(this.id, index));
    } catch (e) {
      if (e instanceof ApiError && e.status === 404 && /reference/.test(e.message)) {
        this.absent = true;
        this.section.hidden = true;
      } else {
        this.norms.textContent = `comparison unavailable: ${e.message}`;
      }
    } finally {
      this.busy = false;
    }
    this.pump();
  }

  draw(answer) {
    this.section.hidden = false;
    this.section.querySelector('h3').textContent =
      `Against the reference: ${answer.reference} (frame ${answer.frame.index}, t = ${format(answer.frame.t)})`;
    this.norms.textContent = answer.norms.map((n) => `${n.name} = ${format(n.value)}`).join('   ');
    while (this.panels.children.length < answer.panels.length) {
      const canvas = document.createElement('canvas');
      canvas.className = 'xy';
      this.panels.appendChild(canvas);
    }
    while (this.panels.children.length > answer.panels.length) this.panels.lastChild.remove();
    answer.panels.forEach((panel, k) => drawXY(this.panels.children[k], panel));
  }
}
