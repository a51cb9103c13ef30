// Small shared helpers for every view: an element builder, filling a node, labelled fields,
// status lines, links between views, notices, error texts, and loading a vendor script (values
// and times are written by format.js).

/// h('button', {class: 'primary', onclick: fn, 'aria-label': '…'}, 'Text', child, …)
/// Attributes starting with "on" become listeners; `dataset` and `style` objects are merged;
/// false / null / undefined attributes and children are skipped.
export function h(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes || {})) {
    if (value === false || value === null || value === undefined) continue;
    if (name.startsWith('on') && typeof value === 'function') node.addEventListener(name.slice(2), value);
    else if (name === 'dataset') Object.assign(node.dataset, value);
    else if (name === 'style')
      for (const [k, v] of Object.entries(value)) {
        if (k.startsWith('--')) node.style.setProperty(k, String(v));
        else node.style[k] = v;
      }
    else if (name === 'class') node.className = value;
    else if (name in node && typeof value !== 'string') node[name] = value;
    else node.setAttribute(name, value === true ? '' : value);
  }
  for (const child of children.flat()) {
    if (child === false || child === null || child === undefined) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

/// Replaces the children of `el` (nested arrays flattened; false / null / undefined skipped).
export function fill(el, ...children) {
  el.replaceChildren();
  for (const child of children.flat(Infinity)) {
    if (child === undefined || child === null || child === false) continue;
    el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return el;
}

/// A labelled form field: label above, control, optional hint; ids tie them together.
export function field(id, labelText, control, hint) {
  control.id = id;
  const parts = [h('label', { for: id }, labelText), control];
  if (hint) {
    const hintId = `${id}-hint`;
    control.setAttribute('aria-describedby', hintId);
    parts.push(h('small', { id: hintId, class: 'hint' }, hint));
  }
  return h('div', { class: 'field' }, parts);
}

/// A status line that screen readers announce; showError and showOk write it.
export function statusLine(id) {
  return h('p', { id, class: 'status', role: 'status', 'aria-live': 'polite' });
}

export function showError(el, err) {
  el.textContent = errorText(err);
  el.classList.add('error-text');
}

export function showOk(el, text) {
  el.textContent = text;
  el.classList.remove('error-text');
}

/// The value of a read of the records, or undefined once its error is shown on `status`.
export async function readOrShow(status, promise) {
  try {
    return await promise;
  } catch (err) {
    showError(status, err);
    return undefined;
  }
}

/// A link to a view of the page: link('/patients/3', 'Open').
export function link(path, text, attrs = {}) {
  return h('a', { href: `#${path}`, ...attrs }, text);
}

/// Loads a vendor library served as a classic script defining `window[name]` (uPlot, marked) on
/// first use, once; a failed load is tried again on the next call.
const scripts = new Map();
export function loadScript(src, name, what) {
  if (window[name]) return Promise.resolve(window[name]);
  if (!scripts.has(src))
    scripts.set(src, new Promise((resolve, reject) => {
      const script = document.createElement('script');
      script.src = src;
      script.onload = () => resolve(window[name]);
      script.onerror = () => {
        scripts.delete(src);
        reject(new Error(`${what} could not be loaded`));
      };
      document.head.append(script);
    }));
  return scripts.get(src);
}

/// At most this many notices at once, so they never stack over the plots: the oldest goes first
/// (an information before an error).
const MAX_TOASTS = 3;

/// A short notice at the bottom of the page; errors stay until dismissed (or, for "the service
/// does not answer", until it answers again), others fade. The same message twice is one notice.
export function toast(message, kind = 'info', ms = 4000) {
  const box = document.getElementById('toasts');
  const text = String(message);
  for (const old of box.querySelectorAll('.toast'))
    if (old.dataset.text === text) old.remove();
  const item = h('div', { class: `toast ${kind}`, role: kind === 'error' ? 'alert' : 'status', dataset: { text } }, text);
  if (kind === 'error' && text === SERVICE_DOWN) item.dataset.connection = 'true';
  const close = h('button', { class: 'link', 'aria-label': 'Dismiss', onclick: () => item.remove() }, '×');
  item.append(close);
  box.append(item);
  const all = [...box.querySelectorAll('.toast')];
  while (all.length > MAX_TOASTS) {
    const oldest = all.find((t) => !t.classList.contains('error')) ?? all[0];
    all.splice(all.indexOf(oldest), 1);
    oldest.remove();
  }
  if (kind !== 'error') setTimeout(() => item.remove(), ms);
  return item;
}

/// The service answered again: the notices that said it does not answer are no longer true.
export function clearConnectionToasts() {
  document.querySelectorAll('#toasts .toast[data-connection]').forEach((t) => t.remove());
}

const SERVICE_DOWN = 'The legtune service does not answer. Is it still running?';

/// A field of the API in words, from its key (units are in the keys: "mass_kg", "push_off_pct",
/// "first.walk_s"): {name: "Mass", unit: "kg"}.
export function fieldWords(field) {
  const key = String(field || '').split('.').pop();
  const suffixes = { pct: '%', deg: '°', kg: 'kg', s: 's', mps: 'm/s' };
  const parts = key.split('_');
  const unit = parts.length > 1 && suffixes[parts.at(-1)] !== undefined ? suffixes[parts.pop()] : '';
  const words = parts.join(' ');
  return { name: words ? `${words[0].toUpperCase()}${words.slice(1)}` : '', unit };
}

const withUnit = (v, unit) => (unit === '°' ? `${v}°` : unit ? `${v} ${unit}` : String(v));

/// The message an ApiError (or any error) should show a clinician: a value out of its bounds as a
/// sentence in the field's words and unit, never "mass_kg = 300 is outside [20, 250]".
export function errorText(error) {
  if (!error) return '';
  if (error.name === 'ApiError') {
    const b = error.body || {};
    if (b.field && Number.isFinite(b.lower) && Number.isFinite(b.upper)) {
      const { name, unit } = fieldWords(b.field);
      const entered = Number.isFinite(b.value) ? ` (${withUnit(b.value, unit)} was entered)` : '';
      return `${name} must be between ${withUnit(b.lower, unit)} and ${withUnit(b.upper, unit)}${entered}.`;
    }
    let text = b.error || error.message;
    if (b.field && !text.includes(b.field)) text += ` (${fieldWords(b.field).name.toLowerCase()})`;
    return text;
  }
  if (error.name === 'TypeError') return SERVICE_DOWN;
  return error.message || String(error);
}
