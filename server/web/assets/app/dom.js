// Small shared pieces of the page: the state tests read, element lookup, HTML escaping.

/// Read-only state for tests and measurements (`window.sphDashboard`).
export const state = { ready: false, steps: 0, frameIndex: null, lastDrawMs: null, errors: [] };

export function el(id) {
  const e = document.getElementById(id);
  if (!e) throw new Error(`no element #${id}`);
  return e;
}

export function escape(s) {
  return String(s).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
}

/// A short message in the corner (an action that failed, an action done).
export function toast(message) {
  const t = document.getElementById('toast');
  t.textContent = message;
  t.hidden = false;
  clearTimeout(toast.timer);
  toast.timer = setTimeout(() => { t.hidden = true; }, 5000);
}

/// Runs `task(request)` for the newest request only: one at a time, their starts at least `ms`
/// apart; a request made while one runs replaces any other waiting. `task` handles its errors.
/// Nothing more starts once the page's `life` (lifetime.js) has ended.
export class Pacer {
  constructor(ms, task, life) {
    Object.assign(this, { ms, task, life, pending: null, busy: false, last: 0 });
  }

  /// Asks for `request`; `now` lets it start without waiting out the interval.
  ask(request, now = false) {
    this.pending = request;
    if (now) this.last = 0;
    this.pump();
  }

  async pump() {
    if (this.busy || this.pending === null || this.life.ended) return;
    const wait = this.last + this.ms - performance.now();
    if (wait > 0) {
      this.life.timeout(() => this.pump(), wait);
      return;
    }
    const request = this.pending;
    this.pending = null;
    this.busy = true;
    this.last = performance.now();
    try {
      await this.task(request);
    } finally {
      this.busy = false;
    }
    this.pump();
  }
}
