// A stopwatch for the timed clinical tests (five-times sit-to-stand, timed walk). Start/Stop and
// Reset are ordinary buttons (keyboard: Tab to them, Space or Enter); the measured time lands in
// a typed seconds field, which the clinician may correct by hand (a test restarted, a watch used).
import { h } from '../ui.js';
import { formatSeconds } from '../format.js';

/**
 * stopwatch({id: 'sts-1', label: 'Five-times sit-to-stand', context: 'first condition'})
 * → {element, value(), set(s), running()}. value() is the field's seconds (NaN when empty).
 * `context` completes the controls' accessible names (several stopwatches share a page).
 */
export function stopwatch({ id, label, context = '' }) {
  const where = context ? `, ${context}` : '';
  let startedAt = null; // performance.now() while running
  let timer = null;
  const display = h('output', { class: 'watch-display', id: `${id}-display`, 'aria-live': 'off', for: `${id}-toggle` }, '0.00 s');
  const input = h('input', {
    type: 'number', id: `${id}-seconds`, name: `${id}-seconds`, min: '0', max: '3600', step: '0.01',
    inputmode: 'decimal', class: 'watch-seconds',
  });
  const toggle = h('button', { type: 'button', id: `${id}-toggle`, class: 'watch-toggle' }, 'Start');
  const reset = h('button', { type: 'button', id: `${id}-reset`, class: 'compact' }, 'Reset');
  const announce = h('span', { class: 'visually-hidden', role: 'status', 'aria-live': 'polite' });

  const name = () => {
    toggle.setAttribute('aria-label', `${toggle.textContent} the ${label.toLowerCase()} stopwatch${where}`);
  };
  reset.setAttribute('aria-label', `Reset the ${label.toLowerCase()} stopwatch${where}`);
  const elapsed = () => (performance.now() - startedAt) / 1000;
  const show = (s) => { display.textContent = formatSeconds(s); };

  function start() {
    startedAt = performance.now();
    toggle.textContent = 'Stop';
    toggle.setAttribute('aria-pressed', 'true');
    name();
    timer = setInterval(() => show(elapsed()), 50);
    announce.textContent = `${label}: running`;
  }
  function stop() {
    const s = elapsed();
    clearInterval(timer);
    timer = null;
    startedAt = null;
    show(s);
    input.value = s.toFixed(2);
    toggle.textContent = 'Start';
    toggle.setAttribute('aria-pressed', 'false');
    name();
    announce.textContent = `${label}: ${s.toFixed(2)} seconds`;
  }
  toggle.setAttribute('aria-pressed', 'false');
  name();
  toggle.addEventListener('click', () => (startedAt === null ? start() : stop()));
  reset.addEventListener('click', () => {
    if (timer) clearInterval(timer);
    timer = null;
    startedAt = null;
    toggle.textContent = 'Start';
    toggle.setAttribute('aria-pressed', 'false');
    name();
    show(0);
    input.value = '';
  });
  input.addEventListener('input', () => {
    const s = Number(input.value);
    if (input.value !== '' && Number.isFinite(s)) show(s);
  });

  const element = h('fieldset', { class: 'watch' },
    h('legend', {}, label),
    h('div', { class: 'watch-row' },
      display, toggle, reset,
      h('label', { for: input.id, class: 'hint watch-label' }, 'Seconds', h('span', { class: 'visually-hidden' }, ` (${label.toLowerCase()}${where})`)), input),
    announce);
  return {
    element,
    value: () => (input.value === '' ? NaN : Number(input.value)),
    set: (s) => { input.value = Number.isFinite(s) ? String(s) : ''; if (Number.isFinite(s)) show(s); },
    running: () => startedAt !== null,
  };
}
