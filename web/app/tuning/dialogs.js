// The tuning screen's dialogs: presets, calibration, save and load a profile, the advanced
// sit-stand options.
import { ApiError } from '../api.js';
import { h, toast, errorText } from '../ui.js';
import { limitText } from '../text-rules.js';
import { openCalibration } from '../session/guide.js';
import { parameterValue, when } from '../format.js';
import { presetNamed } from '../presets.js';
import * as endpoints from '../endpoints.js';

export const dialogsMethods = {
  /// The calibration step: one click puts a HIGH or LOW preset on the leg (recorded as that
  /// preset), one click records the patient's preference.
  openCalibrationDialog() {
    const t = this;
    const { s, ui, patientId, section } = this;
    openCalibration(section, {
      table: s.table, presets: s.presets, available: t.available, preferred: ui.guide.preferred(),
      tryPreset: async (name) => {
        const note = t.applyPreset(name, { quiet: true });
        if (!(await t.generate()) || !(await t.exportToLeg())) throw new Error('The preset is not on the leg: see the notice.');
        return note;
      },
      prefer: async (key, level) => {
        await endpoints.recordCalibration(patientId, { parameter: key, preferred: level });
        t.refreshGuide();
      },
    });
  },

  // ---- presets and profiles
  applyPreset(name, { quiet = false } = {}) {
    const t = this;
    const { s } = this;
    const preset = presetNamed(s.presets, name);
    if (!preset) return;
    // What the model cannot hold stays normative: the service refuses tuning a missing activity.
    const missing = s.table.filter((p) => !t.available(p) && preset.values[p.key] !== p.normative);
    const values = { ...preset.values };
    for (const p of missing) values[p.key] = p.normative;
    const wasSplit = s.split;
    t.loadValues(values, missing.length ? false : preset.split_sit_stand);
    s.preset = { name, values: t.snapshot() };
    t.syncControls();
    const kept = missing.length ? `; ${missing.map((p) => p.label).join(', ')} left at normative (not available)` : '';
    const split = s.split && !wasSplit ? '; sit-to-stand and stand-to-sit are now tuned separately (Advanced…)' : '';
    if (quiet) return `${kept}${split}`.replace(/^; /, '');  // the caller says it where it reports
    toast(`Preset “${preset.label ?? name}” on the controls${kept}${split}. Try it on the leg, or Generate to record it.`, 'info');
  },

  openSave() {
    const t = this;
    const { s, patientId } = this;
    const name = limitText(h('input', { type: 'text', id: 'profile-name', required: true, autocomplete: 'off' }), 'profile.name');
    const notes = limitText(h('textarea', { id: 'profile-notes', rows: 3 }), 'profile.notes');
    const dialog = t.modal('Save profile', [
      h('p', { class: 'hint' }, 'Saves the values on the controls now under a name, for this patient.'),
      h('div', { class: 'form-grid' },
        h('label', { for: 'profile-name' }, 'Name'), name,
        h('label', { for: 'profile-notes' }, 'Notes'), notes),
    ], 'Save', async () => {
      const body = { name: name.value.trim(), notes: notes.value, parameters: t.snapshot(), split_sit_stand: s.split };
      try {
        await endpoints.saveProfile(patientId, body);
      } catch (error) {
        if (!(error instanceof ApiError && error.status === 409)) throw error;
        if (!confirm(`A profile named “${body.name}” exists. Replace it?`)) throw new Error('Not saved: choose another name.');
        await endpoints.saveProfile(patientId, { ...body, replace: true });
      }
      toast(`Profile “${body.name}” saved`, 'info');
    });
    dialog.showModal();
    name.focus();
  },

  async openLoad() {
    const t = this;
    const { s, patientId } = this;
    let profiles = [];
    try {
      profiles = (await endpoints.listProfiles(patientId)).profiles || [];
    } catch (error) {
      return t.reportError(error);
    }
    const list = h('div', { class: 'profile-list', role: 'radiogroup', 'aria-label': 'Saved profiles' },
      profiles.length ? profiles.map((p, i) => h('label', { class: 'profile-item' },
        h('input', { type: 'radio', name: 'profile', value: String(i), checked: i === 0 }),
        h('span', {}, h('strong', {}, p.name), ' ', h('span', { class: 'hint' }, t.summary(p.parameters), ` · ${when(p.created_utc)}`),
          p.notes ? h('div', { class: 'hint' }, p.notes) : null)))
        : h('p', { class: 'muted' }, 'No profiles saved for this patient yet.'));
    const dialog = t.modal('Load profile', [list], 'Load', async () => {
      const picked = list.querySelector('input:checked');
      if (!picked) return;
      const p = profiles[Number(picked.value)];
      t.preview.cancel();
      try {
        await t.recording(async () => t.recorded(await endpoints.loadProfile(patientId, { name: p.name, revision: s.generated?.revision ?? 0 })));
        toast(`Profile “${p.name}” loaded and recorded as iteration ${s.iterations}`, 'info');
      } catch (error) {
        if (!(error instanceof ApiError && error.status === 409)) throw error;
        dialogClose();
        await t.staleRevision(t.snapshot());
      }
    }, !profiles.length);
    const dialogClose = () => dialog.close();
    dialog.showModal();
    list.querySelector('input')?.focus();
  },

  summary(values = {}) {
    const { s } = this;
    return s.table.filter((p) => (values[p.key] ?? 0) !== p.normative).map((p) => `${p.label} ${parameterValue(values[p.key], p)}`).join(', ') || 'all normative';
  },

  openAdvanced() {
    const t = this;
    const { s } = this;
    const [a, b] = t.sitKeys();
    const A = t.info(a);
    const B = t.info(b);
    const toggle = h('input', { type: 'checkbox', id: 'split-sit-stand', checked: s.split });
    const limit = s.separation;
    const dialog = t.modal('Advanced: sit-stand', [
      h('label', { class: 'row', for: 'split-sit-stand' }, toggle, `Tune ${A.label.toLowerCase()} and ${B.label.toLowerCase()} separately`),
      h('p', { class: 'small' }, A.help),
      h('p', { class: 'small' }, B.help),
      limit === null ? null : h('p', { class: 'hint' }, `The two may differ by at most ${limit} percentage points. The leg blends them over the last part of standing up and the first part of sitting down, so that small changes in thigh speed do not switch abruptly between the two; beyond ${limit} points that blend misbehaves. Turning this off sets ${B.label.toLowerCase()} back to the ${A.label.toLowerCase()} value.`),
    ], 'Apply', async () => {
      s.split = toggle.checked;
      if (!s.split) s.values[b] = s.values[a];
      s.bitesAt = null;
      t.syncControls();
      t.preview(t.snapshot());
      t.preview.flush();
    });
    dialog.showModal();
    toggle.focus();
  },

  /// A modal dialog with Cancel and one action; the action's errors show inside the dialog.
  modal(title, body, actionLabel, action, actionDisabled) {
    const { section } = this;
    const error = h('p', { class: 'notice bad', hidden: true, role: 'alert' });
    const ok = h('button', { type: 'submit', class: 'primary', disabled: !!actionDisabled }, actionLabel);
    const dialog = h('dialog', { 'aria-labelledby': 'dialog-title' },
      h('form', {
        method: 'dialog',
        onsubmit: async (event) => {
          event.preventDefault();
          try {
            await action();
            dialog.close();
          } catch (e) {
            error.textContent = errorText(e);
            error.hidden = false;
          }
        },
      }, h('h2', { id: 'dialog-title' }, title), ...body, error,
      h('div', { class: 'actions' }, h('button', { type: 'button', onclick: () => dialog.close() }, 'Cancel'), ok)));
    dialog.addEventListener('close', () => dialog.remove());
    section.append(dialog);
    return dialog;
  },
};
