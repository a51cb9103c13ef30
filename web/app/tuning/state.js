// The tuning screen's state: what it loads, and the questions every part asks of it (which
// parameters are sit-stand, which activities the model holds, whether two value sets are the same).
import { subscribe } from '../api.js';
import { loadUPlot } from '../plots.js';
import * as endpoints from '../endpoints.js';

export const stateMethods = {
  /// The patient's current state: the parameters and revision of the last generated model, and
  /// its fit summary and plot data (a preview of the current values: a refit of a millisecond).
  async loadState() {
    const t = this;
    const { s, patientId } = this;
    const patient = await endpoints.patient(patientId);
    s.patient = patient;
    const fitted = await endpoints.preview(patientId, { parameters: patient.parameters, split_sit_stand: patient.split_sit_stand });
    return { ...t.patientState(patient), ...fitted, revision: patient.revision, parameters: patient.parameters, split_sit_stand: patient.split_sit_stand };
  },

  /// The state in a patient record (GET /api/patients/{id}): values, revision and fit summary.
  patientState(patient) {
    const fit = patient.fit || patient;
    return {
      revision: patient.revision, iterations: patient.iterations, last_export: patient.last_export,
      parameters: patient.parameters, split_sit_stand: patient.split_sit_stand,
      vaf: fit.vaf, excluded: fit.excluded, regenerated: fit.regenerated, fit_ms: fit.fit_ms,
      realized: fit.realized, left_out_trajectories: fit.left_out_trajectories,
    };
  },

  /// The figures after the screen is usable: uPlot, the baseline's plot data and VAF, the current
  /// model's plot data, and the session's start for the clock.
  async loadFigures(patient) {
    const t = this;
    const { s, ui, patientId } = this;
    const normative = Object.fromEntries(s.table.map((p) => [p.key, p.normative]));
    const values = { ...patient.parameters };
    const [, baseline, current, baselineFit] = await Promise.all([
      loadUPlot(),
      endpoints.baselinePlots(),
      endpoints.preview(patientId, { parameters: values, split_sit_stand: patient.split_sit_stand }),
      endpoints.preview(patientId, { parameters: normative, split_sit_stand: false }),
      endpoints.listSessions(patientId).then((r) => (s.sessionStart = t.sessionStart(r.sessions) ?? s.sessionStart), () => {}),
    ]);
    if (s.disposed) return;
    s.baselinePlots = baseline;
    s.baselineFit = baselineFit;
    // Unless the screen moved on meanwhile (a slider, another tab), the refit is what it shows.
    if (!s.shown?.plots && t.sameValues(values, s.values)) {
      if (s.generated && t.sameValues(values, s.generated.parameters)) s.generated.result = current;
      t.show(current, { preview: !t.sameValues(values, s.generated?.parameters) });
    } else if (s.shown) t.show(s.shown, { preview: !t.sameValues(s.values, s.generated?.parameters) });
    performance.mark('legtune-complete');
    document.documentElement.dataset.tuningComplete = 'true';
    // A patient with a recorded model sees it on the virtual leg without generating again.
    if (s.generated?.revision) ui.virtualLeg.refresh(patientId);
  },

  /// While the service loads the data set and fits the baseline (503), show its progress.
  async waitUntilReady() {
    const t = this;
    const { cleanups } = this;
    const status = await endpoints.status();
    if (status.state === 'ready') return;
    if (status.state === 'failed') throw new Error(`The baseline model could not be fitted: ${status.message}`);
    await new Promise((resolve, reject) => {
      const close = subscribe(endpoints.serviceEventsPath, {
        status: (st) => {
          t.showProgress(st);
          if (st.state === 'ready') { close(); resolve(); }
          if (st.state === 'failed') { close(); reject(new Error(`The baseline model could not be fitted: ${st.message}`)); }
        },
      });
      cleanups.push(close);
    });
  },

  showProgress(st) {
    const { section } = this;
    const bar = section.querySelector('.tune-loading .progress > span');
    const text = section.querySelector('#tune-progress-text');
    if (bar) bar.style.width = `${Math.round(100 * (st.progress ?? 0))}%`;
    if (text && st.message) text.textContent = `${st.message[0].toUpperCase()}${st.message.slice(1)}…`;
  },

  /// The session clock runs from the start of today's latest session, else from opening the page.
  sessionStart(sessions = []) {
    const last = sessions[sessions.length - 1];
    const t = last ? Date.parse(last.created_utc) : NaN;
    return Number.isFinite(t) && Date.now() - t < 12 * 3600 * 1000 ? t : null;
  },

  // ---- controls
  isSitStand(p) {
    return p.group === 'sit_stand';  // the table's group (GET /api/parameters)
  },

  info(key) {
    const { s } = this;
    return s.table.find((p) => p.key === key);
  },

  /// [leader, follower]: the linked pair of the table (the follower's linked_to names its leader;
  /// with split off it takes the leader's value).
  sitKeys() {
    const follower = this.s.table.find((p) => p.linked_to);
    return follower ? [follower.linked_to, follower.key] : [];
  },

  /// The name of the preset the controls show: the last one applied, while its values stand.
  activePreset() {
    const t = this;
    const { s } = this;
    return (s.preset && t.sameValues(s.values, s.preset.values) ? s.preset.name : null);
  },

  snapshot() {
    const { s } = this;
    return ({ ...s.values });
  },

  sameValues(a, b) {
    const { s } = this;
    return s.table.every((p) => Math.abs((a?.[p.key] ?? 0) - (b?.[p.key] ?? 0)) < 1e-9);
  },

  /// Which activities the session's model holds; a record from before activities were reported
  /// holds both.
  activities(result = this.s.shown) {
    const a = result?.activities || {};
    return { walking: a.walking !== false, sit_stand: a.sit_stand !== false };
  },

  available(p) {
    const t = this;
    return t.activities()[t.isSitStand(p) ? 'sit_stand' : 'walking'];
  },
};
