// The jobs page: the job list (refreshed every second), the submit form (a preset, a file or
// pasted JSON; a 422's errors shown with their JSON pointers) and each job's actions.

import * as api from './api.js';
import { el, escape, state, toast } from './dom.js';

const TEMPLATE = `
<div>
  <section class="panel">
    <h2>Jobs</h2>
    <div class="table-wrap"><table id="jobs"><thead><tr><th></th><th>name</th><th>status</th><th>progress</th>
      <th>particles</th><th>started</th><th>finished</th><th>wall</th><th></th></tr></thead>
      <tbody></tbody></table></div>
    <p><button id="compare" type="button">Compare selected</button>
      <span class="muted">(two or more: their diagnostics on the same charts, and their errors against cost)</span></p>
  </section>
  <section class="panel">
    <h2>Submit a case</h2>
    <div class="controls">
      <label>Preset <select id="preset"><option value="">—</option></select></label>
      <label>or a file <input id="case-file" type="file" accept=".json,application/json"></label>
    </div>
    <textarea id="case-text" spellcheck="false" placeholder="case JSON" style="height: 9em"></textarea>
    <ul id="submit-errors"></ul>
    <button id="submit" type="button">Submit</button>
  </section>
</div>`;

const REFRESH_MS = 1000;

export async function showJobs(root, life) {
  root.innerHTML = TEMPLATE;
  const selected = new Set();
  const page = { selected };
  state.page = page;
  el('submit').onclick = () => submit(life);
  el('preset').onchange = async () => {
    const name = el('preset').value;
    if (!name) return;
    const text = await api.preset(name);
    if (!life.ended) el('case-text').value = text;
  };
  el('case-file').onchange = async () => {
    const file = el('case-file').files[0];
    if (!file) return;
    const text = await file.text();
    if (!life.ended) el('case-text').value = text;
  };
  el('compare').onclick = () => {
    if (selected.size < 2) return toast('select two or more jobs to compare');
    location.hash = `#/compare/${[...selected].join(',')}`;
  };
  el('jobs').addEventListener('click', (e) => action(e, selected));
  const presets = await api.presets().catch((e) => (toast(`presets: ${e.message}`), []));
  if (life.ended) return;
  el('preset').insertAdjacentHTML('beforeend', presets.map((p) =>
    `<option value="${escape(p.name)}">${escape(p.name)}</option>`).join(''));
  // The list answered after the user left for another page is dropped with the page.
  const refresh = async () => {
    try {
      const { jobs } = await api.listJobs();
      if (life.ended) return;
      renderRows(jobs, selected);
    } catch (e) {
      if (life.ended) return;
      el('jobs').querySelector('tbody').innerHTML = `<tr><td colspan="9">${escape(e.message)}</td></tr>`;
    }
    life.timeout(refresh, REFRESH_MS);
  };
  await refresh();
}

function seconds(a, b) {
  if (!a || !b) return '';
  const s = (Date.parse(b) - Date.parse(a)) / 1000;
  return s < 120 ? `${s.toFixed(1)} s` : `${(s / 60).toFixed(1)} min`;
}

function time(s) {
  return s ? new Date(s).toLocaleTimeString() : '';
}

function renderRows(jobs, selected) {
  const rows = jobs.map((j) => {
    const id = escape(j.id);
    const share = j.t_end > 0 ? Math.min(1, j.t / j.t_end) : 0;
    const ended = ['succeeded', 'failed', 'cancelled', 'paused'].includes(j.status);
    return `<tr data-job-id="${id}">
      <td><input class="compare" type="checkbox" ${selected.has(j.id) ? 'checked' : ''}></td>
      <td><a class="open" href="#/job/${id}">${escape(j.name)}</a></td>
      <td class="status ${escape(j.status)}" title="${escape(j.error || '')}">${escape(j.status)}</td>
      <td><progress max="1" value="${share}"></progress> ${(100 * share).toFixed(0)} %</td>
      <td>${j.particles}</td><td>${time(j.started)}</td><td>${time(j.finished)}</td>
      <td>${seconds(j.started, j.finished)}</td>
      <td>${ended ? '' : '<button class="cancel" type="button">Cancel</button>'}
        ${ended ? '<button class="delete" type="button">Delete</button>' : ''}
        ${ended ? `<a class="download" href="/v1/jobs/${id}/recording" download="${id}.mcap">Download</a>
        <a class="foxglove" target="_blank" rel="noopener"
           href="https://app.foxglove.dev/~/view?ds=remote-file&amp;ds.url=${encodeURIComponent(api.recordingUrl(j.id))}">Foxglove</a>` : ''}</td>
    </tr>`;
  });
  el('jobs').querySelector('tbody').innerHTML = rows.join('');
}

async function action(e, selected) {
  const row = e.target.closest('tr[data-job-id]');
  if (!row) return;
  const id = row.dataset.jobId;
  const t = e.target;
  try {
    if (t.classList.contains('compare')) {
      if (t.checked) selected.add(id);
      else selected.delete(id);
    } else if (t.classList.contains('cancel')) {
      await api.cancel(id);
      toast(`cancelling ${id}`);
    } else if (t.classList.contains('delete')) {
      await api.remove(id);
      row.remove();
      selected.delete(id);
    } else if (t.classList.contains('download') && api.token()) {
      // A link cannot carry the token: fetch the file with it and save the blob.
      e.preventDefault();
      const blob = new Blob([await api.bytes(`/v1/jobs/${id}/recording`)]);
      const a = document.createElement('a');
      a.href = URL.createObjectURL(blob);
      a.download = `${id}.mcap`;
      a.click();
      setTimeout(() => URL.revokeObjectURL(a.href), 10000);
    }
  } catch (err) {
    toast(`${id}: ${err.message}`);
  }
}

async function submit(life) {
  const list = el('submit-errors');
  list.replaceChildren();
  try {
    const job = await api.submit(el('case-text').value);
    // A user who has gone to another page meanwhile stays there.
    if (life.ended) toast(`submitted ${job.id}`);
    else location.hash = `#/job/${job.id}`;
  } catch (e) {
    if (life.ended) return toast(`submit: ${e.message}`);
    const errors = (e.problem && e.problem.errors) || [];
    const items = errors.length ? errors : [{ pointer: '', detail: e.message }];
    for (const { pointer, detail } of items) {
      const li = document.createElement('li');
      li.dataset.pointer = pointer;
      li.innerHTML = `${pointer ? `<code>${escape(pointer)}</code> ` : ''}${escape(detail)}`;
      list.appendChild(li);
    }
  }
}
