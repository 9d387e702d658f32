// The run against the reference its case declares (`GET /v1/jobs/{id}/reference`): the same
// panels and error norms `sph plot` and `sph run` give, for the frame on view.

import { ApiError, reference } from './api.js';
import { format } from './colour.js';
import { Pacer } from './dom.js';
import { drawXY } from './xychart.js';

const MIN_INTERVAL_MS = 1000;

export class ReferenceView {
  /// `life` is the job page's: an answer that arrives after it ended is not drawn.
  constructor(id, section, life) {
    this.id = id;
    this.life = life;
    this.section = section;
    this.panels = section.querySelector('#reference-panels');
    this.norms = section.querySelector('#reference-norms');
    this.absent = false;
    this.pacer = new Pacer(MIN_INTERVAL_MS, (index) => this.fetchAndDraw(index), life);
  }

  /// Asks for the comparison at frame `index`; live updates at most once a second, `now`
  /// (a replayed frame) at once.
  show(index, now = false) {
    if (!this.absent) this.pacer.ask(index, now);
  }

  async fetchAndDraw(index) {
    try {
      const answer = await reference(this.id, index);
      if (this.life.ended) return;
      this.draw(answer);
    } catch (e) {
      if (this.life.ended) return;
      if (e instanceof ApiError && e.status === 404 && /reference/.test(e.message)) {
        this.absent = true;
        this.section.hidden = true;
      } else {
        this.norms.textContent = `comparison unavailable: ${e.message}`;
      }
    }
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
