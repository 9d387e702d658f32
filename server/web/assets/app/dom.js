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
