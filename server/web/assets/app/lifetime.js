// A page's lifetime: from the route that shows it until the next route replaces it. What the
// page starts (timers, its stream, window listeners) ends with it, and a continuation that
// resumes after an await asks `ended` first and returns quietly: a replaced page must never
// look up elements in, or write state for, the page that replaced it.

export class Lifetime {
  constructor() {
    this.controller = new AbortController();
    this.timers = new Set();
    this.endings = [];
  }

  /// True once another page has replaced this one.
  get ended() {
    return this.controller.signal.aborted;
  }

  /// Aborted when the page ends: `addEventListener(…, { signal })` removes a listener then.
  get signal() {
    return this.controller.signal;
  }

  /// `setTimeout` for as long as the page lives (nothing once it has ended).
  timeout(fn, ms) {
    if (this.ended) return null;
    const id = setTimeout(() => {
      this.timers.delete(id);
      fn();
    }, ms);
    this.timers.add(id);
    return id;
  }

  /// `setInterval` for as long as the page lives (nothing once it has ended).
  interval(fn, ms) {
    if (this.ended) return null;
    const id = setInterval(fn, ms);
    this.timers.add(id);
    return id;
  }

  /// Stops a timer of `timeout` or `interval` early.
  clear(id) {
    // Timeouts and intervals share one list of ids: clearTimeout stops either.
    clearTimeout(id);
    this.timers.delete(id);
  }

  /// Runs `fn` when the page ends (at once if it has): closing its stream, say.
  onEnd(fn) {
    if (this.ended) fn();
    else this.endings.push(fn);
  }

  /// Ends the page: called by the router when it shows another.
  end() {
    if (this.ended) return;
    this.controller.abort();
    for (const id of this.timers) clearTimeout(id);
    this.timers.clear();
    for (const fn of this.endings.splice(0)) fn();
  }
}
