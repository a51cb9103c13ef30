// What records and what goes to the leg: preview, Generate, Try on leg, a stale revision, Export.
import { ApiError } from '../api.js';
import { h, toast } from '../ui.js';
import { crcText } from './leg-state.js';
import { parameterValue } from '../format.js';
import * as endpoints from '../endpoints.js';

export const recordingMethods = {
  /// Runs one recording request (generate, profile load) and remembers it while in flight: this
  /// tab's own change also arrives over SSE, possibly before the HTTP answer, and must not be
  /// mistaken for another screen's.
  recording(run) {
    const { s } = this;
    const p = run().finally(() => {
      if (s.inFlight === p) s.inFlight = null;
    });
    s.inFlight = p;
    return p;
  },

  generate() {
    const t = this;
    return t.recording(t.generateNow);
  },

  async generateNow() {
    const t = this;
    const { s, ui, patientId } = this;
    t.preview.cancel();
    ui.generate.disabled = true;
    ui.generate.textContent = 'Generating…';
    try {
      const preset = t.activePreset();
      const result = await endpoints.generate(patientId, {
        parameters: t.snapshot(),
        split_sit_stand: s.split,
        revision: s.generated?.revision ?? 0,
        ...(preset ? { preset } : {}),
      });
      if (result.recorded === false) {
        // The values of the recorded revision again: the service recorded no duplicate.
        s.generated = { revision: result.revision, parameters: t.snapshot(), result };
        t.show(result, { preview: false });
        toast(`Revision ${result.revision} already has these values: nothing new was recorded.`, 'info', 3000);
        return true;
      }
      t.recorded(result);
      toast(`Iteration ${s.iterations} recorded`, 'info', 2500);
      ui.virtualLeg.refresh(patientId);
      return true;
    } catch (error) {
      if (error instanceof ApiError && error.status === 409) await t.staleRevision(t.snapshot());
      else t.reportError(error);
      return false;
    } finally {
      ui.generate.textContent = 'Generate';
      t.updateDirty();
    }
  },

  /// The paper's loop in one action: generate what the controls show (when it differs from the
  /// recorded model), then put it on the leg for the patient to walk on.
  async tryOnLeg() {
    const t = this;
    const { s } = this;
    const dirty = !s.generated || !t.sameValues(s.values, s.generated.parameters);
    if (dirty && !(await t.generate())) return;
    await t.exportToLeg();
  },

  /// A generate, revert or profile load answered: it is the new recorded model.
  recorded(result) {
    const t = this;
    const { s } = this;
    const [sts, sts2] = t.sitKeys();
    const values = result.parameters || t.snapshot();
    s.split = result.split_sit_stand ?? s.split;
    for (const p of s.table) s.values[p.key] = Number(values[p.key] ?? p.normative);
    s.generated = { revision: result.revision, parameters: t.snapshot(), result };
    s.iterations += 1;
    s.bitesAt = null;
    t.syncControls();
    t.show(result, { preview: false });
    t.refreshLeg();
  },

  /// Someone else generated a newer revision (409 here, or an SSE push): show theirs instead of
  /// overwriting it, and offer to bring this screen's values back as a preview.
  async staleRevision(mine) {
    const t = this;
    const { s, ui } = this;
    const state = await t.loadState().catch(t.reportError);
    if (!state) return;
    t.adopt(state, { quiet: true });
    const changed = t.describeChange(mine, s.values);
    ui.warnings.querySelectorAll('.stale').forEach((n) => n.remove());
    const note = h('div', { class: 'notice info stale', role: 'alert', id: 'stale-notice' },
      h('strong', {}, `Another screen recorded revision ${state.revision}. `),
      changed ? `It differs from your values in: ${changed}. ` : '',
      'This screen now shows it. ',
      t.sameValues(mine, s.values) ? null : h('button', { type: 'button', class: 'link', onclick: () => { note.remove(); t.loadValues(mine); } }, 'Bring back my values'),
      h('button', { type: 'button', class: 'link', 'aria-label': 'Dismiss', onclick: () => note.remove() }, '×'));
    ui.warnings.prepend(note);
  },

  describeChange(a, b) {
    const { s } = this;
    return s.table.filter((p) => Math.abs((a[p.key] ?? 0) - (b[p.key] ?? 0)) > 1e-9)
      .map((p) => `${p.label} ${parameterValue(b[p.key], p)} (yours ${parameterValue(a[p.key], p)})`).join(', ');
  },

  /// Puts a whole set of values on the controls (preset, profile) and previews them.
  loadValues(values, split) {
    const t = this;
    const { s } = this;
    const [sts, sts2] = t.sitKeys();
    if (split !== undefined) s.split = split;
    else if (values[sts] !== values[sts2]) s.split = true;
    s.bitesAt = null;
    for (const p of s.table) s.values[p.key] = Number(values[p.key] ?? p.normative);
    t.syncControls();
    t.preview(t.snapshot());
    t.preview.flush();
  },

  /// Takes the service's state as the truth: the last generated model and its result.
  adopt(state, { quiet } = {}) {
    const t = this;
    const { s } = this;
    const values = state.parameters || {};
    const [sts, sts2] = t.sitKeys();
    s.split = state.split_sit_stand ?? values[sts] !== values[sts2];
    for (const p of s.table) s.values[p.key] = Number(values[p.key] ?? p.normative);
    s.generated = { revision: state.revision ?? 0, parameters: t.snapshot(), result: state };
    s.iterations = state.iterations ?? s.iterations;
    t.refreshLeg();
    t.syncControls();
    t.show(state, { preview: false });
    if (!quiet) toast('Updated from another screen', 'info');
  },

  // ---- export
  async exportToLeg() {
    const t = this;
    const { ui, patientId } = this;
    ui.exportBtn.disabled = true;
    try {
      const result = await endpoints.exportToLeg(patientId);
      t.refreshLeg();
      toast(`Exported: checksum ${crcText(result.crc32)}`, 'info');
      return true;
    } catch (error) {
      t.reportError(error);
      return false;
    } finally {
      ui.exportBtn.disabled = false;
    }
  },

  refreshLeg() {
    const t = this;
    const { ui } = this;
    ui.leg.refresh().catch(t.reportError);
    t.refreshGuide();
  },
};
