// The dashboard's entry: hash routing between the jobs page, a job's page and a comparison,
// the token form, and the state tests read (`window.sphDashboard`).

import * as api from './api.js';
import { showCompare } from './compare.js';
import { el, state, toast } from './dom.js';
import { showJob } from './job_page.js';
import { showJobs } from './jobs_page.js';
import { Lifetime } from './lifetime.js';

window.sphDashboard = state;
window.addEventListener('error', (e) => state.errors.push(String(e.message)));
window.addEventListener('unhandledrejection', (e) => {
  const message = e.reason && e.reason.message ? e.reason.message : String(e.reason);
  state.errors.push(message);
  toast(message);
});

/// The lifetime of the page on view. Each route ends the previous page's (its timers, its
/// stream) before it shows the next; a page still rendering when another is asked for finds
/// itself ended, and neither reports its errors nor marks the page ready.
let current = null;

async function route() {
  const root = el('app');
  if (current) current.end();
  const life = new Lifetime();
  current = life;
  state.ready = false;
  state.page = null;
  const [, page, arg] = location.hash.split('/');
  try {
    if (page === 'job' && arg) await showJob(root, arg, life);
    else if (page === 'compare' && arg) await showCompare(root, arg.split(',').filter(Boolean), life);
    else await showJobs(root, life);
  } catch (e) {
    if (life.ended) return;
    root.innerHTML = '';
    const p = document.createElement('p');
    p.className = 'panel';
    p.textContent = e.message;
    root.appendChild(p);
  }
  if (!life.ended) state.ready = true;
}

async function health() {
  try {
    const h = await api.json('/v1/health');
    el('server-health').textContent = h.version ? `v${h.version}` : 'up';
  } catch (e) {
    el('server-health').textContent = `unreachable: ${e.message}`;
  }
}

el('token').value = api.token();
el('token-form').onsubmit = (e) => {
  e.preventDefault();
  api.setToken(el('token').value.trim());
  route();
};
window.addEventListener('hashchange', route);
health();
route();
