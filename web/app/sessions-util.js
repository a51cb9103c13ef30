// Helpers shared by the patient, history, report and assessment views on top of ui.js: labelled
// fields and status lines.
import { h, errorText } from './ui.js';

export { h };

/** Replaces the children of `el`. */
export function fill(el, ...children) {
  el.replaceChildren();
  for (const child of children.flat(Infinity)) {
    if (child === undefined || child === null || child === false) continue;
    el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return el;
}

/** A labelled form field: label above, control, optional hint; ids tie them together. */
export function field(id, labelText, control, hint) {
  control.id = id;
  const parts = [h('label', { for: id }, labelText), control];
  if (hint) {
    const hintId = `${id}-hint`;
    control.setAttribute('aria-describedby', hintId);
    parts.push(h('small', { id: hintId, class: 'st-hint' }, hint));
  }
  return h('div', { class: 'st-field' }, parts);
}

/** A status line that screen readers announce. */
export function statusLine(id) {
  return h('p', { id, class: 'st-status', role: 'status', 'aria-live': 'polite' });
}

export function showError(el, err) {
  el.textContent = errorText(err);
  el.classList.add('st-error');
}

export function showOk(el, text) {
  el.textContent = text;
  el.classList.remove('st-error');
}
