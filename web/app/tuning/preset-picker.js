// The presets as named buttons in a dialog opened from the tuning screen: the paper's calibration
// step (HIGH and LOW of each parameter, one row per parameter) and the whole-profile presets
// (baseline, the paper's case study). One click applies one preset; moving through the dialog
// with the keyboard applies nothing. The preset the controls show is marked.
import { h } from '../ui.js';
import { presetOf } from '../presets.js';

function presetButton(preset, text, active, pick) {
  const on = active === preset.name;
  return h('button', {
    type: 'button', class: `preset-btn${on ? ' active' : ''}`, 'aria-pressed': String(on),
    'data-preset': preset.name, title: preset.description, onclick: () => pick(preset.name),
  }, text);
}

/// Opens the dialog inside `container`; `pick(name)` is called once, for the preset clicked.
export function openPresetPicker(container, { presets, table, active, pick }) {
  const choose = (name) => {
    dialog.close();
    pick(name);
  };
  const rows = table.map((info) => {
    const low = presetOf(presets, info.key, 'low');
    const high = presetOf(presets, info.key, 'high');
    return h('div', { class: 'preset-row', role: 'group', 'aria-label': info.label },
      h('span', { class: 'preset-param' }, info.label),
      low ? presetButton(low, 'LOW', active, choose) : h('span'),
      high ? presetButton(high, 'HIGH', active, choose) : h('span'));
  });
  const whole = presets.filter((p) => !p.parameter).map((p) => presetButton(p, p.label, active, choose));
  const dialog = h('dialog', { 'aria-labelledby': 'preset-title', class: 'preset-dialog' },
    h('h2', { id: 'preset-title' }, 'Presets'),
    h('p', { class: 'hint' }, 'HIGH and LOW put one parameter at 80 % of its range, the others normative: try each on the leg to learn what the patient prefers.'),
    h('div', { class: 'preset-grid' }, ...rows),
    h('div', { class: 'preset-whole' }, ...whole),
    h('div', { class: 'actions' }, h('button', { type: 'button', onclick: () => dialog.close() }, 'Close')));
  dialog.addEventListener('close', () => dialog.remove());
  container.append(dialog);
  dialog.showModal();
  (dialog.querySelector('.preset-btn.active') || dialog.querySelector('.preset-btn'))?.focus();
  return dialog;
}
