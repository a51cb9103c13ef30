// The one client for legtune's HTTP API (docs/api.md). Every view talks to the service through
// this module: JSON in and out, errors as ApiError (status + the service's JSON body, which names
// the field), the optional bearer token, and Server-Sent Events subscriptions.

const TOKEN_KEY = 'legtune.token';

/// An error answer from the service. `body` is its JSON ({error, field, value, lower, upper, …}).
export class ApiError extends Error {
  constructor(status, body, path) {
    const text = body && body.error ? body.error : `HTTP ${status}`;
    super(body && body.field ? `${text} (${body.field})` : text);
    this.name = 'ApiError';
    this.status = status;
    this.body = body || {};
    this.field = this.body.field;
    this.path = path;
  }
}

/// The token for a service bound beyond loopback. The server prints the page's address with
/// "#token=TOKEN" (a fragment is never sent over the network); captureToken() takes it from there
/// once, keeps it in sessionStorage for the tab, and clears it from the address bar. Empty when
/// none is needed.
export function captureToken() {
  const m = /^#token=([^&]+)/.exec(location.hash);
  if (!m) return;
  sessionStorage.setItem(TOKEN_KEY, decodeURIComponent(m[1]));
  history.replaceState(null, '', `${location.pathname}${location.search}#/`);
}

function token() {
  return sessionStorage.getItem(TOKEN_KEY) || '';
}

function headers(hasBody) {
  const h = { Accept: 'application/json' };
  if (hasBody) h['Content-Type'] = 'application/json';
  const t = token();
  if (t) h.Authorization = `Bearer ${t}`;
  return h;
}

/// One request. Resolves to the parsed JSON body (or null for an empty one); rejects with
/// ApiError for any non-2xx answer, and with the fetch error when the service is unreachable.
export async function request(method, path, body, { signal } = {}) {
  const hasBody = body !== undefined;
  const response = await fetch(path, {
    method,
    headers: headers(hasBody),
    body: hasBody ? JSON.stringify(body) : undefined,
    signal,
  });
  const text = await response.text();
  let json = null;
  if (text) {
    try {
      json = JSON.parse(text);
    } catch {
      json = { error: text.slice(0, 200) };
    }
  }
  // Any answer means the service is up again: its "does not answer" notices are stale.
  window.dispatchEvent(new Event('legtune:service-answered'));
  if (!response.ok) throw new ApiError(response.status, json, path);
  return json;
}

export const api = {
  get: (path, options) => request('GET', path, undefined, options),
  post: (path, body = {}, options) => request('POST', path, body, options),
};

/// Subscribes to a Server-Sent Events stream. `handlers` maps event names to functions of the
/// parsed JSON data ('message' for unnamed events; 'open' and 'error' get the raw event).
/// EventSource cannot send headers, so the token travels as ?token=. Returns a function that
/// closes the stream. The browser reconnects by itself after a drop.
export function subscribe(path, handlers) {
  const t = token();
  const url = t ? `${path}${path.includes('?') ? '&' : '?'}token=${encodeURIComponent(t)}` : path;
  const source = new EventSource(url);
  for (const [name, handler] of Object.entries(handlers)) {
    if (name === 'open' || name === 'error') {
      source.addEventListener(name, handler);
      continue;
    }
    source.addEventListener(name, (event) => {
      let data = event.data;
      try {
        data = JSON.parse(event.data);
      } catch {
        /* plain-text event: pass it as is */
      }
      handler(data, event);
    });
  }
  return () => source.close();
}

/// Calls `fn` with the newest arguments at most once per `ms`, and never while an earlier call is
/// still running; a burst of calls (a slider being dragged) thus gives a steady stream of calls
/// with the latest values, and the last values are always sent. Used for the live preview.
export function throttleLatest(fn, ms) {
  let timer = null;
  let running = false;
  let pending = null;
  const run = async () => {
    timer = null;
    if (running || !pending) return;
    running = true;
    const args = pending;
    pending = null;
    try {
      await fn(...args);
    } finally {
      running = false;
      if (pending && !timer) timer = setTimeout(run, ms);
    }
  };
  const call = (...args) => {
    pending = args;
    if (!timer && !running) timer = setTimeout(run, ms);
  };
  call.flush = () => {
    clearTimeout(timer);
    timer = null;
    return run();
  };
  call.cancel = () => {
    clearTimeout(timer);
    timer = null;
    pending = null;
  };
  return call;
}
