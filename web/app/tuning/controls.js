// The tuning screen's layout and controls: the steps bar, the header, one row per parameter
// (typed value, slider at its step, the normative mark) and the sit-stand rules (linked while split
// is off; within the separation while on).
import { go } from '../router.js';
import { h } from '../ui.js';
import { setSitStandAware } from './sit-stand-rules.js';
import { legStateView } from './leg-state.js';
import { openPresetPicker } from './preset-picker.js';
import { presetLabel } from '../presets.js';
import { createVirtualLegPanel } from '../virtual-leg/panel.js';
import { createSessionGuide } from '../session/guide.js';
import { parameterValue, parameterNumber, snapToStep, unitText, clock, regeneratesText } from '../format.js';

export const controlsMethods = {
  // ---- building the screen
  build() {
    const t = this;
    const { s, ui, section, patientId } = this;
    section.replaceChildren();
    t.buildHeader();
    ui.controls = t.buildControls();
    ui.gauges = h('div', { class: 'gauges', role: 'group', 'aria-label': 'Model fit (variance accounted for)' });
    ui.warnings = h('div', { class: 'warnings', 'aria-live': 'polite' });
    ui.fitInfo = h('div', { class: 'fit-info hint num', 'aria-live': 'polite' });
    ui.plots = h('div', { class: 'plots' });
    ui.realized = h('div', { class: 'realized', id: 'realized', 'aria-live': 'polite' });
    ui.realizedState = {};
    ui.virtualLeg = createVirtualLegPanel();
    ui.guide = createSessionGuide({ patientId, table: s.table, presets: s.presets, available: t.available, actions: t.guideActions() });
    const main = h('div', { class: 'tune-main' }, ui.guide.bar,
      h('div', { class: 'tune-status' }, ui.gauges, h('div', { class: 'tune-notes' }, ui.warnings, ui.fitInfo, ui.realized, ui.virtualLeg.panel)),
      ui.plots);
    section.append(ui.controls, main);
    ui.plotState = {};
  },

  /// What each step of the guided session does from its button.
  guideActions() {
    const t = this;
    const { ui, patientId } = this;
    const focusFirst = (fieldset) => () => fieldset.querySelector('input[type="range"]:not(:disabled)')?.focus();
    return {
      baseline: { label: 'Put the baseline on the leg', run: t.putBaselineOnLeg },
      calibrate: { label: 'Calibrate…', run: t.openCalibrationDialog },
      walking: { label: 'Adjust walking', run: focusFirst(ui.walkFieldset) },
      sit_stand: { label: 'Adjust sit-stand', run: focusFirst(ui.sitFieldset) },
      compare: { label: 'Open the comparison', run: () => go(`/patients/${patientId}/assessment`) },
      report: { label: 'Open the report', run: () => go(`/patients/${patientId}/report`) },
    };
  },

  putBaselineOnLeg() {
    const t = this;
    const { s } = this;
    t.loadValues(Object.fromEntries(s.table.map((p) => [p.key, p.normative])), false);
    return t.tryOnLeg();
  },

  refreshGuide() {
    const { ui } = this;
    ui.guide?.refresh();
  },

  buildHeader() {
    const { s, ui, cleanups } = this;
    const slot = document.getElementById('bar-slot');
    const p = s.patient;
    ui.clock = h('span', { class: 'num', 'aria-label': 'Session time' }, '00:00');
    ui.iterations = h('span', { class: 'num' }, '0');
    ui.conn = h('span', { class: 'conn', title: 'Live updates from other tabs' }, '');
    slot.replaceChildren(
      h('div', { class: 'patient-chip', 'aria-label': 'Patient' },
        h('strong', { id: 'patient-name' }, p.name),
        h('span', { class: 'muted-bar' }, `${p.mass_kg} kg`),
        p.side ? h('span', { class: 'muted-bar' }, `${p.side} side`) : null),
      h('div', { class: 'bar-stat' }, h('span', { class: 'muted-bar' }, 'Session'), ui.clock),
      h('div', { class: 'bar-stat', id: 'iteration-count' }, h('span', { class: 'muted-bar' }, 'Iterations'), ui.iterations),
      ui.conn,
    );
    const timer = setInterval(() => (ui.clock.textContent = clock((Date.now() - s.sessionStart) / 1000)), 1000);
    cleanups.push(() => clearInterval(timer));
  },

  buildControls() {
    const t = this;
    const { s, ui, patientId, section } = this;
    ui.rows = {};
    const walking = s.table.filter((p) => !t.isSitStand(p));
    const sit = s.table.filter(t.isSitStand);
    ui.splitNote = h('p', { class: 'notice warn', hidden: true, id: 'separation-note' });
    ui.sitFieldset = h('fieldset', { class: 'group' },
      h('legend', {}, 'Sit-stand knee torque'),
      ...sit.map((p) => t.parameterRow(p, p.linked_to ? 'split' : 'linked')),
      ui.splitNote,
      h('button', { type: 'button', class: 'link small advanced-btn', onclick: t.openAdvanced, 'aria-haspopup': 'dialog' }, 'Advanced…'));
    ui.presetBtn = h('button', { type: 'button', id: 'preset', class: 'preset-open', 'aria-haspopup': 'dialog',
      onclick: () => openPresetPicker(section, { presets: s.presets, table: s.table, active: t.activePreset(), pick: t.applyPreset }) },
      'Choose a preset…');
    ui.generate = h('button', { type: 'button', class: 'primary generate', id: 'generate', onclick: t.generate }, 'Generate');
    ui.generateHint = h('div', { class: 'hint', id: 'generate-hint', 'aria-live': 'polite' });
    ui.exportBtn = h('button', { type: 'button', id: 'export', class: 'grow', onclick: t.exportToLeg }, 'Export to leg');
    ui.tryBtn = h('button', { type: 'button', id: 'try-on-leg', class: 'grow', onclick: t.tryOnLeg,
      title: 'Generate the values shown (if changed) and put the model on the leg' }, 'Try on leg');
    ui.exportInfo = h('div', { class: 'hint num export-info', id: 'export-info', 'aria-live': 'polite' }, 'Not exported yet');
    ui.leg = legStateView(ui.exportInfo, patientId, t.exportToLeg);
    ui.walkFieldset = h('fieldset', { class: 'group' }, h('legend', {}, 'Walking'), ...walking.map((p) => t.parameterRow(p)));
    return h('aside', { class: 'controls', 'aria-label': 'Tuning parameters' },
      h('div', { class: 'controls-params' }, ui.walkFieldset, ui.sitFieldset),
      h('div', { class: 'controls-foot' },
      h('div', { class: 'row' }, h('label', { for: 'preset', class: 'small' }, 'Preset'), h('div', { class: 'grow' }, ui.presetBtn)),
      h('div', { class: 'row', role: 'group', 'aria-labelledby': 'profile-label' },
        h('span', { class: 'small', id: 'profile-label' }, 'Profile'),
        h('button', { type: 'button', id: 'save-profile', class: 'grow', onclick: t.openSave, 'aria-label': 'Save profile' }, 'Save…'),
        h('button', { type: 'button', id: 'load-profile', class: 'grow', onclick: t.openLoad, 'aria-label': 'Load profile' }, 'Load…')),
      h('div', { class: 'actions-block' }, ui.generate, ui.generateHint),
      h('div', { class: 'actions-block' }, h('div', { class: 'row' }, ui.tryBtn, ui.exportBtn), ui.exportInfo)));
  },

  /// One parameter: label, typed value with unit, bounded slider with the normative value marked.
  /// role 'linked' = the sit-stand value that drives both directions while split is off.
  parameterRow(p, role) {
    const t = this;
    const { s, ui } = this;
    const id = `p-${p.key}`;
    const span = p.upper - p.lower;
    const normativeAt = (100 * (p.normative - p.lower)) / span;
    const slider = h('input', {
      type: 'range', id, min: p.lower, max: p.upper, step: p.step, value: p.normative,
      'aria-describedby': `${id}-help`,
      oninput: () => t.setValue(p.key, Number(slider.value), 'slider'),
      onchange: () => t.preview.flush(),
    });
    const number = h('input', {
      type: 'number', id: `${id}-num`, min: p.lower, max: p.upper, step: p.step, value: p.normative, class: 'num',
      'aria-label': `${p.label} value in ${p.unit === 'deg' ? 'degrees' : 'percent'}`,
      onchange: () => typed(),
      onkeydown: (e) => { if (e.key === 'Enter') typed(); },
    });
    function typed() {
      const v = Number(number.value);
      if (number.value === '' || !Number.isFinite(v) || v < p.lower || v > p.upper) {
        number.setAttribute('aria-invalid', 'true');
        t.showRowError(p.key, `${p.label} must be between ${parameterValue(p.lower, p)} and ${parameterValue(p.upper, p)} (${number.value || 'nothing'} was entered).`);
        return;
      }
      // Recorded at the parameter's step: the box shows what will be recorded.
      t.setValue(p.key, snapToStep(v, p), 'typed');
      number.value = parameterNumber(s.values[p.key], p);
      t.preview.flush();
    }
    const label = h('label', { for: id, class: 'p-label' }, t.rowLabel(p, role));
    const error = h('div', { class: 'error-text small row-error', role: 'alert', hidden: true });
    const help = h('div', { class: 'visually-hidden', id: `${id}-help` },
      `${p.help || ''} Normative ${parameterValue(p.normative, p)}, range ${parameterValue(p.lower, p)} to ${parameterValue(p.upper, p)}, in steps of ${p.step}.${regeneratesText(p)}`);
    const row = h('div', { class: 'param', dataset: { key: p.key, role: role || '' }, title: `${p.help || ''}${regeneratesText(p)}` },
      h('div', { class: 'param-head' }, label, h('span', { class: 'param-value' }, number, h('span', { class: 'unit' }, unitText(p.unit)))),
      h('div', { class: 'slider-wrap', style: { '--normative': `${normativeAt}%` } },
        slider,
        h('span', { class: 'normative-mark', 'aria-hidden': 'true', title: `Normative (${parameterValue(p.normative, p)})` })),
      h('div', { class: 'scale hint num', 'aria-hidden': 'true' },
        h('span', {}, parameterValue(p.lower, p)),
        h('span', { class: 'scale-normative', style: { left: `${normativeAt}%` } }, 'normative'),
        h('span', {}, parameterValue(p.upper, p))),
      h('div', { class: 'realized-value small num', dataset: { realized: p.key } }),
      error, help);
    ui.rows[p.key] = { row, slider, number, label, error, info: p, role };
    return row;
  },

  rowLabel(p, role) {
    const { s } = this;
    if (role === 'linked' && !s.split) return 'Sit-stand support';
    return p.label;
  },

  showRowError(key, text) {
    const { ui } = this;
    const r = ui.rows[key];
    r.error.textContent = text;
    r.error.hidden = !text;
  },

  /// The controls' value changed (slider, typed, preset, profile, another tab). Keeps the
  /// sit-stand rules: linked while split is off; within the separation while on.
  setValue(key, value, source) {
    const t = this;
    const { s } = this;
    const { values, bite } = setSitStandAware(s.values, key, value,
      { keys: t.sitKeys(), split: s.split, separation: s.separation });
    s.values = values;
    if (s.split && t.sitKeys().includes(key)) s.bitesAt = bite;
    t.syncControls();
    if (source === 'slider' || source === 'typed') t.preview(t.snapshot());
  },

  syncControls() {
    const t = this;
    const { s, ui } = this;
    const [sts, sts2] = t.sitKeys();
    for (const [key, r] of Object.entries(ui.rows)) {
      const v = s.values[key];
      if (document.activeElement !== r.number) r.number.value = parameterNumber(v, r.info);
      r.number.removeAttribute('aria-invalid');
      r.slider.value = v;
      const p = r.info;
      const at = (100 * (v - p.lower)) / (p.upper - p.lower);
      const n = (100 * (p.normative - p.lower)) / (p.upper - p.lower);
      r.slider.style.setProperty('--from', `${Math.min(at, n)}%`);
      r.slider.style.setProperty('--to', `${Math.max(at, n)}%`);
      r.row.classList.toggle('st-changed', v !== p.normative);
      r.label.textContent = t.rowLabel(p, r.role);
      t.showRowError(key, '');
    }
    if (ui.rows[sts2]) ui.rows[sts2].row.hidden = !s.split;
    // Where the separation rule bites, say so next to the sliders it holds.
    const bite = s.split && s.bitesAt;
    ui.splitNote.hidden = !bite;
    if (bite) {
      const moved = t.info(bite.moved);
      const other = t.info(bite.other);
      ui.splitNote.replaceChildren(
        `${moved.label} held at ${parameterValue(bite.held, moved)}: at most ${s.separation} points from ${other.label.toLowerCase()} (${parameterValue(s.values[bite.other], other)}). `,
        h('button', { type: 'button', class: 'link small', onclick: t.openAdvanced }, 'Why?'));
    }
    t.updateDirty();
    ui.presetBtn.textContent = presetLabel(s.presets, s.preset, t.activePreset() !== null) ?? 'Choose a preset…';
  },

  updateDirty() {
    const t = this;
    const { s, ui, section } = this;
    const dirty = !s.generated || !t.sameValues(s.values, s.generated.parameters);
    ui.generate.disabled = false;
    ui.generate.classList.toggle('pulse', dirty);
    ui.generateHint.textContent = dirty
      ? 'Preview: not recorded until you generate.'
      : s.generated?.revision
        ? `Recorded as revision ${s.generated.revision}`
        : 'Baseline model: nothing generated yet';
    ui.exportBtn.title = dirty ? 'Exports the last generated model, not the preview' : '';
    section.classList.toggle('is-preview', dirty);
  },
};
