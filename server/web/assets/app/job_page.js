// A job's page: its status, progress and ETA; the diagnostics charts fed by the WebSocket
// stream; the particle view of the latest frame (or, once finished, of the replayed one);
// and the comparison with the case's reference.

import * as api from './api.js';
import { CHARTS, TimeChart, throttle } from './charts.js';
import { format } from './colour.js';
import { ReferenceView } from './reference.js';
import { Diagnostics } from './series.js';
import { COLOUR_FIELDS, Viewer } from './viewer.js';
import { el, state } from './dom.js';

const TEMPLATE = `
<h2 id="job-title"></h2>
<div class="panel controls">
  <span>Status <b id="job-status"></b></span>
  <progress id="progress" max="1" value="0"></progress>
  <span id="progress-text" class="muted"></span>
  <span>ETA <b id="eta">–</b></span>
  <span id="job-error" class="muted"></span>
</div>
<div class="row">
  <section class="panel grow viewer">
    <h3>Particles</h3>
    <canvas id="particles"></canvas>
    <div class="controls">
      <label>Colour by <select id="colour-field">${COLOUR_FIELDS.map(([f, l]) => `<option value="${f}">${l}</option>`).join('')}</select></label>
      <span id="colour-bar" class="colour-bar"><span id="colour-label"></span>
        <span id="colour-min"></span><canvas></canvas><span id="colour-max"></span></span>
      <span id="frame-t" class="muted"></span>
    </div>
    <div class="controls" id="replay" hidden>
      <button id="play" type="button">Play</button>
      <input id="replay-slider" type="range" min="0" max="0" value="0" step="1">
    </div>
  </section>
</div>
<section id="reference" class="panel" hidden>
  <h3>Against the reference</h3>
  <div id="reference-norms" class="norms"></div>
  <div id="reference-panels" class="charts"></div>
</section>
<div class="charts">${CHARTS.map(([id]) => `<div class="chart" id="${id}"></div>`).join('')}</div>`;

const TERMINAL = ['succeeded', 'failed', 'cancelled', 'paused'];

/// How many times a lost stream is opened again before the page gives up.
const MAX_RECONNECTS = 30;

export async function showJob(root, id, life) {
  root.innerHTML = TEMPLATE;
  const info = await api.job(id);
  if (life.ended) return;
  el('job-title').textContent = `${info.name}  (${id})`;
  const diagnostics = new Diagnostics();
  diagnostics.label = info.name;
  const charts = CHARTS.map(([elId, title, fields]) => new TimeChart(el(elId), title, fields, [diagnostics]));
  const redraw = throttle(() => {
    if (life.ended) return;
    charts.forEach((c) => c.redraw());
    state.steps = diagnostics.length;
  }, 250);
  const listed = await api.frames(id);
  if (life.ended) return;
  const viewer = new Viewer(id, listed.dimension, {
    canvas: el('particles'), field: el('colour-field'), bar: el('colour-bar').querySelector('canvas'),
    barMin: el('colour-min'), barMax: el('colour-max'), barLabel: el('colour-label'),
    status: el('frame-t'),
  }, (frame, figures) => {
    el('frame-t').textContent = `frame ${frame.header.index}, t = ${format(frame.header.t)}, ${frame.header.particles} particles`;
    Object.assign(state, { frameIndex: frame.header.index, lastDrawMs: figures.drawMs,
      lastFetchMs: figures.fetchMs, lastFrameBytes: figures.bytes });
    referenceView.show(frame.header.index);
  }, life);
  const referenceView = new ReferenceView(id, el('reference'), life);
  const page = { id, life, info, diagnostics, charts, viewer, referenceView, redraw, finished: false };
  life.onEnd(() => page.ws && page.ws.close());
  showStatus(page, info);
  if (listed.frames.length) viewer.show(listed.complete ? listed.frames.length - 1 : 'latest');
  // A job that has already ended needs no frame messages: its frames are listed.
  page.frameMessages = !TERMINAL.includes(info.status);
  follow(page, 0);
  state.page = page;
  window.addEventListener('resize', () => charts.forEach((c) => c.resize()), { signal: life.signal });
}

function showStatus(page, info) {
  el('job-status').textContent = info.status;
  const progress = el('progress');
  progress.max = info.t_end || 1;
  progress.value = Math.min(info.t, progress.max);
  el('progress-text').textContent = `t = ${format(info.t)} of ${format(info.t_end)}, step ${info.step}`;
  el('job-error').textContent = info.error || '';
}

/// The ETA from the simulated time gained per wall second since the page opened.
function updateEta(page, t) {
  const now = performance.now();
  if (!page.rate0) page.rate0 = { now, t };
  const dt = t - page.rate0.t;
  const wall = (now - page.rate0.now) / 1000;
  if (dt > 0 && wall > 0.5) {
    const left = ((page.info.t_end - t) * wall) / dt;
    el('eta').textContent = left < 1 ? '< 1 s' : left < 120 ? `${left.toFixed(0)} s` : `${(left / 60).toFixed(1)} min`;
  }
}

/// Opens the stream from step `from` (again after a lost connection, from the next step).
function follow(page, attempt) {
  const from = page.diagnostics.lastStep + 1;
  const query = [page.frameMessages ? 'frames=true' : '', from > 0 ? `from_step=${from}` : '']
    .filter(Boolean).join('&');
  page.ws = api.stream(page.id, query, (m) => {
    if (!page.life.ended) onMessage(page, m);
  }, () => {
    if (page.life.ended) return;
    page.redraw();
    if (page.finished) return;
    if (attempt < MAX_RECONNECTS) page.life.timeout(() => follow(page, attempt + 1), 1000);
  });
}

function onMessage(page, m) {
  if (m.type === 'diagnostics') {
    if (page.diagnostics.push(m)) {
      page.redraw();
      if (!page.finished) {
        showStatus(page, Object.assign(page.info, { t: m.t, step: m.step, status: 'running' }));
        updateEta(page, m.t);
      }
    }
  } else if (m.type === 'frame') {
    if (!page.finished) page.viewer.show(m.index);
  } else if (m.type === 'status') {
    Object.assign(page.info, { status: m.status, step: m.step, t: m.t, error: m.error });
    showStatus(page, page.info);
    if (TERMINAL.includes(m.status)) finish(page);
  }
}

/// Once the job has ended: the replay of its recorded frames.
async function finish(page) {
  if (page.finished) return;
  page.finished = true;
  el('eta').textContent = '–';
  page.redraw();
  const listed = await api.frames(page.id);
  if (page.life.ended || !listed.frames.length) return;
  const slider = el('replay-slider');
  const last = listed.frames.length - 1;
  slider.max = String(last);
  slider.value = String(last);
  el('replay').hidden = false;
  const go = (k) => {
    slider.value = String(k);
    page.viewer.show(k);
    page.referenceView.show(k, true);
    page.charts.forEach((c) => c.setMarker(listed.frames[k].t));
  };
  slider.oninput = () => go(Number(slider.value));
  let timer = null;
  el('play').onclick = () => {
    if (timer) {
      page.life.clear(timer);
      timer = null;
      el('play').textContent = 'Play';
      return;
    }
    el('play').textContent = 'Pause';
    if (Number(slider.value) >= last) go(0);
    timer = page.life.interval(() => {
      if (page.viewer.busy) return;
      const k = Number(slider.value) + 1;
      if (k > last) {
        page.life.clear(timer);
        timer = null;
        el('play').textContent = 'Play';
        return;
      }
      go(k);
    }, 150);
  };
  go(last);
}

