// The server's HTTP and WebSocket API, with the token kept in session storage.

const TOKEN_KEY = 'sph.token';

export function token() {
  return sessionStorage.getItem(TOKEN_KEY) || '';
}

export function setToken(value) {
  if (value) sessionStorage.setItem(TOKEN_KEY, value);
  else sessionStorage.removeItem(TOKEN_KEY);
}

/// An error answer of the API: its status and its problem+json body (`detail`, `errors`).
export class ApiError extends Error {
  constructor(status, problem) {
    super(problem.detail || problem.title || `HTTP ${status}`);
    this.status = status;
    this.problem = problem;
  }
}

function headers(extra) {
  const h = Object.assign({}, extra);
  const t = token();
  if (t) h.Authorization = `Bearer ${t}`;
  return h;
}

async function fail(response) {
  let problem = {};
  try {
    problem = await response.json();
  } catch (_) {
    problem = { detail: `${response.status} ${response.statusText}` };
  }
  throw new ApiError(response.status, problem);
}

export async function request(method, path, body, contentType = 'application/json') {
  const init = { method, headers: headers(body === undefined ? {} : { 'Content-Type': contentType }) };
  if (body !== undefined) init.body = body;
  const response = await fetch(path, init);
  if (!response.ok) await fail(response);
  return response;
}

export async function json(path) {
  return (await request('GET', path)).json();
}

export async function text(path) {
  return (await request('GET', path)).text();
}

export async function bytes(path) {
  return (await request('GET', path)).arrayBuffer();
}

export const listJobs = () => json('/v1/jobs?limit=200');
export const job = (id) => json(`/v1/jobs/${id}`);
export const presets = () => json('/v1/presets');
export const preset = (name) => text(`/v1/presets/${name}`);
export const submit = async (caseText) => (await request('POST', '/v1/jobs', caseText)).json();
export const cancel = (id) => request('POST', `/v1/jobs/${id}/cancel`);
export const remove = (id) => request('DELETE', `/v1/jobs/${id}`);
export const frames = (id, kind = 'fluid') => json(`/v1/jobs/${id}/frames?kind=${kind}`);
export const reference = (id, frame) => json(`/v1/jobs/${id}/reference?frame=${frame}`);

/// A recording's absolute URL (for Foxglove's "open from URL").
export function recordingUrl(id) {
  return new URL(`/v1/jobs/${id}/recording`, location.href).href;
}

/// Opens a job's stream. The token goes in a subprotocol (a browser cannot set headers on a
/// WebSocket, and a URL ends up in logs). `onMessage` gets each parsed message, `onEnd` the
/// close event once.
export function stream(id, query, onMessage, onEnd) {
  const url = new URL(`/v1/jobs/${id}/stream?${query}`, location.href);
  url.protocol = url.protocol === 'https:' ? 'wss:' : 'ws:';
  const protocols = ['sph.v1'];
  if (token()) protocols.push(`bearer.${token()}`);
  const ws = new WebSocket(url, protocols);
  ws.onmessage = (e) => {
    if (typeof e.data === 'string') onMessage(JSON.parse(e.data));
  };
  ws.onclose = (e) => onEnd(e);
  return ws;
}
