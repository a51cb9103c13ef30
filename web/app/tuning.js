// The main tuning screen (the paper's Clinical Tuning Interface, Fig. 5): parameter controls built
// from GET /api/parameters, presets, profiles, Generate, Export, VAF gauges and the plots. One
// screen per patient at #/tune/{id}; #/tune picks a patient.
import { api, subscribe, throttleLatest, ApiError } from './api.js';
import { registerView, go } from './router.js';
import { h, toast, errorText } from './ui.js';
import { renderPlots } from './tuning-plots.js';
import { loadUPlot } from './plots.js';
import { legStateView, crcText } from './leg-state.js';
import { openPresetPicker, presetLabel } from './preset-picker.js';
import { renderRealized, renderRealizedBesideControls } from './realized.js';
import { createVirtualLegPanel } from './virtual-leg.js';
import { limitText } from './text-rules.js';
import { createSessionGuide, openCalibration } from './session-guide.js';
import { parameterValue, parameterNumber, snapToStep, unitText, percent, clock, when, taskText, excludedText } from './format.js';

// At most one preview request in flight, the next at least this long after: a refit takes about a
// millisecond and the round trip a few, so a dragged slider updates the screen ~15 times a second.
const PREVIEW_INTERVAL_MS = 60;

registerView({
  path: '/tune',
  title: 'Tuning',
  home: 1,
  nav: { label: 'Tuning', href: '#/tune', order: 10 },
  mount: mountPicker,
});

registerView({
  path: '/tune/:id',
  title: 'Tuning',
  mount: (section, params) => mountTuning(section, params.id),
});

// ---------------------------------------------------------------- patient picker

function mountPicker(section) {
  const box = h('div', { class: 'empty' }, h('h1', {}, 'Tuning'), h('p', {}, 'Loading patients…'));
  section.append(box);
  const last = localStorage.getItem('legtune.lastPatient');
  api
    .get('/api/patients')
    .then(({ patients = [] }) => {
      if (last && patients.some((p) => String(p.id) === last)) return go(`/tune/${last}`);
      if (patients.length === 1) return go(`/tune/${patients[0].id}`);
      box.replaceChildren(
        h('h1', {}, 'Choose a patient to tune'),
        patients.length
          ? h('ul', {}, patients.map((p) => h('li', {}, h('a', { href: `#/tune/${p.id}` }, `${p.name} · ${p.mass_kg} kg`))))
          : h('p', {}, 'No patients yet.'),
        newPatientForm(),
      );
    })
    .catch((error) => box.replaceChildren(h('p', { class: 'notice bad' }, errorText(error))));
}

/// A minimal "new patient" form so the screen works on a fresh database; the patients page has
/// the full record.
function newPatientForm() {
  const name = h('input', { type: 'text', id: 'np-name', required: true, autocomplete: 'off' });
  const mass = h('input', { type: 'number', id: 'np-mass', required: true, min: 20, max: 250, step: 0.5 });
  const side = h('select', { id: 'np-side' }, h('option', { value: 'right' }, 'right'), h('option', { value: 'left' }, 'left'));
  const form = h(
    'form',
    {
      class: 'panel',
      style: { padding: '12px', display: 'grid', gap: '8px', gridTemplateColumns: 'auto 1fr', alignItems: 'center', marginTop: '12px' },
      onsubmit: async (event) => {
        event.preventDefault();
        try {
          const p = await api.post('/api/patients', { name: name.value.trim(), mass_kg: Number(mass.value), side: side.value });
          go(`/tune/${p.id}`);
        } catch (error) {
          toast(errorText(error), 'error');
        }
      },
    },
    h('label', { for: 'np-name' }, 'Name or initials'), name,
    h('label', { for: 'np-mass' }, 'Body mass (kg)'), mass,
    h('label', { for: 'np-side' }, 'Prosthesis side'), side,
    h('span'), h('button', { class: 'primary', type: 'submit' }, 'Add patient and start tuning'),
  );
  return form;
}

// ---------------------------------------------------------------- the tuning screen

function mountTuning(section, patientId) {
  localStorage.setItem('legtune.lastPatient', String(patientId));
  const base = `/api/patients/${encodeURIComponent(patientId)}`;
  const s = {
    table: [],          // GET /api/parameters .parameters
    presets: [],
    patient: null,
    values: {},         // what the controls show
    split: false,       // advanced: sit-to-stand and stand-to-sit tuned separately
    generated: null,    // {revision, parameters, result}: the last recorded model
    shown: null,        // the result on screen (a preview or the generated one)
    iterations: 0,
    sessionStart: Date.now(),
    separation: null,   // max |sit_to_stand − stand_to_sit| when the API publishes it
    preset: null,       // {name, values}: the last preset applied to the controls
    disposed: false,
  };
  const ui = {};
  const cleanups = [];

  section.classList.add('tune');
  section.append(h('div', { class: 'tune-loading empty' }, h('h1', {}, 'Opening the tuning session…'),
    h('div', { class: 'progress', 'aria-label': 'Loading' }, h('span', { style: { width: '20%' } })),
    h('p', { class: 'muted', id: 'tune-progress-text' }, 'Loading the data set and fitting the baseline model.')));

  // ---- loading
  (async () => {
    try {
      const [params] = await Promise.all([api.get('/api/parameters'), waitUntilReady()]);
      s.table = params.parameters;
      s.presets = params.presets || [];
      s.separation = params.max_sit_stand_separation_pct ?? null;
      if (s.disposed) return;
      // Interactive first: the controls and gauges need only the patient's record; the plots
      // (and the baseline's VAF ticks) follow as their refits arrive.
      const patient = await api.get(base);
      if (s.disposed) return;
      s.patient = patient;
      build();
      adopt(patientState(patient), { quiet: true });
      refreshGuide();
      cleanups.push(subscribeToPatient());
      performance.mark('legtune-interactive');
      document.documentElement.dataset.tuningReady = 'true';
      await loadFigures(patient);
    } catch (error) {
      if (s.disposed) return;
      section.replaceChildren(h('div', { class: 'empty' }, h('h1', {}, 'The tuning session could not open'),
        h('p', { class: 'notice bad' }, errorText(error)), h('p', {}, h('a', { href: '#/tune' }, 'Choose another patient'))));
    }
  })();

  /// The patient's current state: the parameters and revision of the last generated model, and
  /// its fit summary and plot data (a preview of the current values: a refit of a millisecond).
  async function loadState() {
    const patient = await api.get(base);
    s.patient = patient;
    const fitted = await api.post(`${base}/preview`, { parameters: patient.parameters, split_sit_stand: patient.split_sit_stand });
    return { ...patientState(patient), ...fitted, revision: patient.revision, parameters: patient.parameters, split_sit_stand: patient.split_sit_stand };
  }

  /// The state in a patient record (GET /api/patients/{id}): values, revision and fit summary.
  function patientState(patient) {
    const fit = patient.fit || patient;
    return {
      revision: patient.revision, iterations: patient.iterations, last_export: patient.last_export,
      parameters: patient.parameters, split_sit_stand: patient.split_sit_stand,
      vaf: fit.vaf, excluded: fit.excluded, regenerated: fit.regenerated, fit_ms: fit.fit_ms,
      realized: fit.realized, left_out_trajectories: fit.left_out_trajectories,
    };
  }

  /// The figures after the screen is usable: uPlot, the baseline's plot data and VAF, the current
  /// model's plot data, and the session's start for the clock.
  async function loadFigures(patient) {
    const normative = Object.fromEntries(s.table.map((p) => [p.key, p.normative]));
    const values = { ...patient.parameters };
    const [, baseline, current, baselineFit] = await Promise.all([
      loadUPlot(),
      api.get('/api/plots/baseline'),
      api.post(`${base}/preview`, { parameters: values, split_sit_stand: patient.split_sit_stand }),
      api.post(`${base}/preview`, { parameters: normative, split_sit_stand: false }),
      api.get(`${base}/sessions`).then((r) => (s.sessionStart = sessionStart(r.sessions) ?? s.sessionStart), () => {}),
    ]);
    if (s.disposed) return;
    s.baselinePlots = baseline;
    s.baselineFit = baselineFit;
    // Unless the screen moved on meanwhile (a slider, another tab), the refit is what it shows.
    if (!s.shown?.plots && sameValues(values, s.values)) {
      if (s.generated && sameValues(values, s.generated.parameters)) s.generated.result = current;
      show(current, { preview: !sameValues(values, s.generated?.parameters) });
    } else if (s.shown) show(s.shown, { preview: !sameValues(s.values, s.generated?.parameters) });
    performance.mark('legtune-complete');
    document.documentElement.dataset.tuningComplete = 'true';
    // A patient with a recorded model sees it on the virtual leg without generating again.
    if (s.generated?.revision) ui.virtualLeg.refresh(base);
  }

  /// While the service loads the data set and fits the baseline (503), show its progress.
  async function waitUntilReady() {
    const status = await api.get('/api/status');
    if (status.state === 'ready') return;
    if (status.state === 'failed') throw new Error(`The baseline model could not be fitted: ${status.message}`);
    await new Promise((resolve, reject) => {
      const close = subscribe('/api/events', {
        status: (st) => {
          showProgress(st);
          if (st.state === 'ready') { close(); resolve(); }
          if (st.state === 'failed') { close(); reject(new Error(`The baseline model could not be fitted: ${st.message}`)); }
        },
      });
      cleanups.push(close);
    });
  }

  function showProgress(st) {
    const bar = section.querySelector('.tune-loading .progress > span');
    const text = section.querySelector('#tune-progress-text');
    if (bar) bar.style.width = `${Math.round(100 * (st.progress ?? 0))}%`;
    if (text && st.message) text.textContent = `${st.message[0].toUpperCase()}${st.message.slice(1)}…`;
  }

  /// The session clock runs from the start of today's latest session, else from opening the page.
  function sessionStart(sessions = []) {
    const last = sessions[sessions.length - 1];
    const t = last ? Date.parse(last.created_utc) : NaN;
    return Number.isFinite(t) && Date.now() - t < 12 * 3600 * 1000 ? t : null;
  }

  // ---- building the screen
  function build() {
    section.replaceChildren();
    buildHeader();
    ui.controls = buildControls();
    ui.gauges = h('div', { class: 'gauges', role: 'group', 'aria-label': 'Model fit (variance accounted for)' });
    ui.warnings = h('div', { class: 'warnings', 'aria-live': 'polite' });
    ui.fitInfo = h('div', { class: 'fit-info small muted num', 'aria-live': 'polite' });
    ui.plots = h('div', { class: 'plots' });
    ui.realized = h('div', { class: 'realized', id: 'realized', 'aria-live': 'polite' });
    ui.realizedState = {};
    ui.virtualLeg = createVirtualLegPanel();
    ui.guide = createSessionGuide({ patientId, table: s.table, presets: s.presets, available, actions: guideActions() });
    const main = h('div', { class: 'tune-main' }, ui.guide.bar,
      h('div', { class: 'tune-status' }, ui.gauges, h('div', { class: 'tune-notes' }, ui.warnings, ui.fitInfo, ui.realized, ui.virtualLeg.panel)),
      ui.plots);
    section.append(ui.controls, main);
    ui.plotState = {};
  }

  /// What each step of the guided session does from its button.
  function guideActions() {
    const focusFirst = (fieldset) => () => fieldset.querySelector('input[type="range"]:not(:disabled)')?.focus();
    return {
      baseline: { label: 'Put the baseline on the leg', run: putBaselineOnLeg },
      calibrate: { label: 'Calibrate…', run: openCalibrationDialog },
      walking: { label: 'Adjust walking', run: focusFirst(ui.walkFieldset) },
      sit_stand: { label: 'Adjust sit-stand', run: focusFirst(ui.sitFieldset) },
      compare: { label: 'Open the comparison', run: () => go(`/patients/${patientId}/assessment`) },
      report: { label: 'Open the report', run: () => go(`/patients/${patientId}/report`) },
    };
  }

  function putBaselineOnLeg() {
    loadValues(Object.fromEntries(s.table.map((p) => [p.key, p.normative])), false);
    return tryOnLeg();
  }

  /// The calibration step: one click puts a HIGH or LOW preset on the leg (recorded as that
  /// preset), one click records the patient's preference.
  function openCalibrationDialog() {
    openCalibration(section, {
      table: s.table, presets: s.presets, available, preferred: ui.guide.preferred(),
      tryPreset: async (name) => {
        const note = applyPreset(name, { quiet: true });
        if (!(await generate()) || !(await exportToLeg())) throw new Error('The preset is not on the leg: see the notice.');
        return note;
      },
      prefer: async (key, level) => {
        await api.post(`${base}/calibrations`, { parameter: key, preferred: level });
        refreshGuide();
      },
    });
  }

  function refreshGuide() {
    ui.guide?.refresh().catch(() => {});  // the steps are a guide: a failed read leaves them as they were
  }

  function buildHeader() {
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
  }

  // ---- controls
  const isSitStand = (p) => (p.group ? p.group === 'sit_stand' : /sit/.test(p.key));
  const info = (key) => s.table.find((p) => p.key === key);
  const sitKeys = () => s.table.filter(isSitStand).map((p) => p.key); // [sit_to_stand, stand_to_sit]

  function buildControls() {
    ui.rows = {};
    const walking = s.table.filter((p) => !isSitStand(p));
    const sit = s.table.filter(isSitStand);
    ui.splitNote = h('p', { class: 'notice warn small', hidden: true, id: 'separation-note' });
    ui.sitFieldset = h('fieldset', { class: 'group' },
      h('legend', {}, 'Sit-stand knee torque'),
      ...sit.map((p, i) => parameterRow(p, i === 0 ? 'linked' : 'split')),
      ui.splitNote,
      h('button', { type: 'button', class: 'link small advanced-btn', onclick: openAdvanced, 'aria-haspopup': 'dialog' }, 'Advanced…'));
    ui.presetBtn = h('button', { type: 'button', id: 'preset', class: 'preset-open', 'aria-haspopup': 'dialog',
      onclick: () => openPresetPicker(section, { presets: s.presets, table: s.table, active: activePreset(), pick: applyPreset }) },
      'Choose a preset…');
    ui.generate = h('button', { type: 'button', class: 'primary generate', id: 'generate', onclick: generate }, 'Generate');
    ui.generateHint = h('div', { class: 'small muted', id: 'generate-hint', 'aria-live': 'polite' });
    ui.exportBtn = h('button', { type: 'button', id: 'export', class: 'grow', onclick: exportToLeg }, 'Export to leg');
    ui.tryBtn = h('button', { type: 'button', id: 'try-on-leg', class: 'grow', onclick: tryOnLeg,
      title: 'Generate the values shown (if changed) and put the model on the leg' }, 'Try on leg');
    ui.exportInfo = h('div', { class: 'small num export-info', id: 'export-info', 'aria-live': 'polite' }, 'Not exported yet');
    ui.leg = legStateView(ui.exportInfo, base, exportToLeg);
    ui.walkFieldset = h('fieldset', { class: 'group' }, h('legend', {}, 'Walking'), ...walking.map((p) => parameterRow(p)));
    return h('aside', { class: 'controls', 'aria-label': 'Tuning parameters' },
      h('div', { class: 'controls-params' }, ui.walkFieldset, ui.sitFieldset),
      h('div', { class: 'controls-foot' },
      h('div', { class: 'row' }, h('label', { for: 'preset', class: 'small' }, 'Preset'), h('div', { class: 'grow' }, ui.presetBtn)),
      h('div', { class: 'row', role: 'group', 'aria-labelledby': 'profile-label' },
        h('span', { class: 'small', id: 'profile-label' }, 'Profile'),
        h('button', { type: 'button', id: 'save-profile', class: 'grow', onclick: openSave, 'aria-label': 'Save profile' }, 'Save…'),
        h('button', { type: 'button', id: 'load-profile', class: 'grow', onclick: openLoad, 'aria-label': 'Load profile' }, 'Load…')),
      h('div', { class: 'actions-block' }, ui.generate, ui.generateHint),
      h('div', { class: 'actions-block' }, h('div', { class: 'row' }, ui.tryBtn, ui.exportBtn), ui.exportInfo)));
  }

  /// One parameter: label, typed value with unit, bounded slider with the normative value marked.
  /// role 'linked' = the sit-stand value that drives both directions while split is off.
  function parameterRow(p, role) {
    const id = `p-${p.key}`;
    const span = p.upper - p.lower;
    const normativeAt = (100 * (p.normative - p.lower)) / span;
    const slider = h('input', {
      type: 'range', id, min: p.lower, max: p.upper, step: p.step, value: p.normative,
      'aria-describedby': `${id}-help`,
      oninput: () => setValue(p.key, Number(slider.value), 'slider'),
      onchange: () => preview.flush(),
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
        showRowError(p.key, `${p.label} must be between ${parameterValue(p.lower, p)} and ${parameterValue(p.upper, p)} (${number.value || 'nothing'} was entered).`);
        return;
      }
      // Recorded at the parameter's step: the box shows what will be recorded.
      setValue(p.key, snapToStep(v, p), 'typed');
      number.value = parameterNumber(s.values[p.key], p);
      preview.flush();
    }
    const label = h('label', { for: id, class: 'p-label' }, rowLabel(p, role));
    const error = h('div', { class: 'row-error small', role: 'alert', hidden: true });
    const help = h('div', { class: 'visually-hidden', id: `${id}-help` },
      `${p.help || ''} Normative ${parameterValue(p.normative, p)}, range ${parameterValue(p.lower, p)} to ${parameterValue(p.upper, p)}, in steps of ${p.step}.`);
    const row = h('div', { class: 'param', dataset: { key: p.key, role: role || '' }, title: p.help || '' },
      h('div', { class: 'param-head' }, label, h('span', { class: 'param-value' }, number, h('span', { class: 'unit' }, unitText(p.unit)))),
      h('div', { class: 'slider-wrap', style: { '--normative': `${normativeAt}%` } },
        slider,
        h('span', { class: 'normative-mark', 'aria-hidden': 'true', title: 'Normative (0)' })),
      h('div', { class: 'scale small muted num', 'aria-hidden': 'true' },
        h('span', {}, parameterValue(p.lower, p)),
        h('span', { class: 'scale-normative', style: { left: `${normativeAt}%` } }, 'normative'),
        h('span', {}, parameterValue(p.upper, p))),
      h('div', { class: 'realized-value small num', dataset: { realized: p.key } }),
      error, help);
    ui.rows[p.key] = { row, slider, number, label, error, info: p, role };
    return row;
  }

  function rowLabel(p, role) {
    if (role === 'linked' && !s.split) return 'Sit-stand support';
    return p.label;
  }

  function showRowError(key, text) {
    const r = ui.rows[key];
    r.error.textContent = text;
    r.error.hidden = !text;
  }

  /// The controls' value changed (slider, typed, preset, profile, another tab). Keeps the
  /// sit-stand rules: linked while split is off; within the separation while on.
  function setValue(key, value, source) {
    const [sts, sts2] = sitKeys();
    s.values[key] = value;
    if (!s.split && key === sts) s.values[sts2] = value;
    if (s.split && (key === sts || key === sts2)) enforceSeparation(key);
    syncControls();
    if (source === 'slider' || source === 'typed') preview(snapshot());
  }

  function enforceSeparation(movedKey) {
    const [a, b] = sitKeys();
    const limit = s.separation;
    if (!limit) return;
    const other = movedKey === a ? b : a;
    const gap = s.values[movedKey] - s.values[other];
    if (Math.abs(gap) <= limit) {
      s.bitesAt = null;
      return;
    }
    const held = s.values[other] + Math.sign(gap) * limit;
    s.values[movedKey] = held;
    s.bitesAt = { moved: movedKey, other, held };
  }

  function syncControls() {
    const [sts, sts2] = sitKeys();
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
      r.row.classList.toggle('changed', v !== p.normative);
      r.label.textContent = rowLabel(p, r.role);
      showRowError(key, '');
    }
    if (ui.rows[sts2]) ui.rows[sts2].row.hidden = !s.split;
    // Where the separation rule bites, say so next to the sliders it holds.
    const bite = s.split && s.bitesAt;
    ui.splitNote.hidden = !bite;
    if (bite) {
      const moved = info(bite.moved);
      const other = info(bite.other);
      ui.splitNote.replaceChildren(
        `${moved.label} held at ${parameterValue(bite.held, moved)}: at most ${s.separation} points from ${other.label.toLowerCase()} (${parameterValue(s.values[bite.other], other)}). `,
        h('button', { type: 'button', class: 'link small', onclick: openAdvanced }, 'Why?'));
    }
    updateDirty();
    ui.presetBtn.textContent = presetLabel(s.presets, s.preset, activePreset() !== null) ?? 'Choose a preset…';
  }

  /// The name of the preset the controls show: the last one applied, while its values stand.
  const activePreset = () => (s.preset && sameValues(s.values, s.preset.values) ? s.preset.name : null);

  const snapshot = () => ({ ...s.values });
  const sameValues = (a, b) => s.table.every((p) => Math.abs((a?.[p.key] ?? 0) - (b?.[p.key] ?? 0)) < 1e-9);

  function updateDirty() {
    const dirty = !s.generated || !sameValues(s.values, s.generated.parameters);
    ui.generate.disabled = false;
    ui.generate.classList.toggle('pulse', dirty);
    ui.generateHint.textContent = dirty
      ? 'Preview: not recorded until you generate.'
      : s.generated?.revision
        ? `Recorded as revision ${s.generated.revision}`
        : 'Baseline model: nothing generated yet';
    ui.exportBtn.title = dirty ? 'Exports the last generated model, not the preview' : '';
    section.classList.toggle('is-preview', dirty);
  }

  // ---- preview, generate
  const preview = throttleLatest(async (values) => {
    if (s.disposed) return;
    try {
      const result = await api.post(`${base}/preview`, { parameters: values, split_sit_stand: s.split });
      if (s.disposed || !sameValues(values, s.values)) return; // a newer change is on its way
      show(result, { preview: !sameValues(values, s.generated?.parameters) });
    } catch (error) {
      reportError(error);
    }
  }, PREVIEW_INTERVAL_MS);

  /// Runs one recording request (generate, profile load) and remembers it while in flight: this
  /// tab's own change also arrives over SSE, possibly before the HTTP answer, and must not be
  /// mistaken for another screen's.
  function recording(run) {
    const p = run().finally(() => {
      if (s.inFlight === p) s.inFlight = null;
    });
    s.inFlight = p;
    return p;
  }

  function generate() {
    return recording(generateNow);
  }

  async function generateNow() {
    preview.cancel();
    ui.generate.disabled = true;
    ui.generate.textContent = 'Generating…';
    try {
      const preset = activePreset();
      const result = await api.post(`${base}/generate`, {
        parameters: snapshot(),
        split_sit_stand: s.split,
        revision: s.generated?.revision ?? 0,
        ...(preset ? { preset } : {}),
      });
      if (result.recorded === false) {
        // The values of the recorded revision again: the service recorded no duplicate.
        s.generated = { revision: result.revision, parameters: snapshot(), result };
        show(result, { preview: false });
        toast(`Revision ${result.revision} already has these values: nothing new was recorded.`, 'info', 3000);
        return true;
      }
      recorded(result);
      toast(`Iteration ${s.iterations} recorded`, 'info', 2500);
      ui.virtualLeg.refresh(base);
      return true;
    } catch (error) {
      if (error instanceof ApiError && error.status === 409) await staleRevision(snapshot());
      else reportError(error);
      return false;
    } finally {
      ui.generate.textContent = 'Generate';
      updateDirty();
    }
  }

  /// The paper's loop in one action: generate what the controls show (when it differs from the
  /// recorded model), then put it on the leg for the patient to walk on.
  async function tryOnLeg() {
    const dirty = !s.generated || !sameValues(s.values, s.generated.parameters);
    if (dirty && !(await generate())) return;
    await exportToLeg();
  }

  /// A generate, revert or profile load answered: it is the new recorded model.
  function recorded(result) {
    const [sts, sts2] = sitKeys();
    const values = result.parameters || snapshot();
    s.split = result.split_sit_stand ?? s.split;
    for (const p of s.table) s.values[p.key] = Number(values[p.key] ?? p.normative);
    s.generated = { revision: result.revision, parameters: snapshot(), result };
    s.iterations += 1;
    s.bitesAt = null;
    syncControls();
    show(result, { preview: false });
    refreshLeg();
  }

  /// Someone else generated a newer revision (409 here, or an SSE push): show theirs instead of
  /// overwriting it, and offer to bring this screen's values back as a preview.
  async function staleRevision(mine) {
    const state = await loadState().catch(reportError);
    if (!state) return;
    adopt(state, { quiet: true });
    const changed = describeChange(mine, s.values);
    ui.warnings.querySelectorAll('.stale').forEach((n) => n.remove());
    const note = h('div', { class: 'notice info stale', role: 'alert', id: 'stale-notice' },
      h('strong', {}, `Another screen recorded revision ${state.revision}. `),
      changed ? `It differs from your values in: ${changed}. ` : '',
      'This screen now shows it. ',
      sameValues(mine, s.values) ? null : h('button', { type: 'button', class: 'link', onclick: () => { note.remove(); loadValues(mine); } }, 'Bring back my values'),
      h('button', { type: 'button', class: 'link', 'aria-label': 'Dismiss', onclick: () => note.remove() }, '×'));
    ui.warnings.prepend(note);
  }

  function describeChange(a, b) {
    return s.table.filter((p) => Math.abs((a[p.key] ?? 0) - (b[p.key] ?? 0)) > 1e-9)
      .map((p) => `${p.label} ${parameterValue(b[p.key], p)} (yours ${parameterValue(a[p.key], p)})`).join(', ');
  }

  /// Puts a whole set of values on the controls (preset, profile) and previews them.
  function loadValues(values, split) {
    const [sts, sts2] = sitKeys();
    if (split !== undefined) s.split = split;
    else if (values[sts] !== values[sts2]) s.split = true;
    s.bitesAt = null;
    for (const p of s.table) s.values[p.key] = Number(values[p.key] ?? p.normative);
    syncControls();
    preview(snapshot());
    preview.flush();
  }

  /// Takes the service's state as the truth: the last generated model and its result.
  function adopt(state, { quiet } = {}) {
    const values = state.parameters || {};
    const [sts, sts2] = sitKeys();
    s.split = state.split_sit_stand ?? values[sts] !== values[sts2];
    for (const p of s.table) s.values[p.key] = Number(values[p.key] ?? p.normative);
    s.generated = { revision: state.revision ?? 0, parameters: snapshot(), result: state };
    s.iterations = state.iterations ?? s.iterations;
    refreshLeg();
    syncControls();
    show(state, { preview: false });
    if (!quiet) toast('Updated from another screen', 'info');
  }

  // ---- showing a result (gauges, warnings, plots)
  function show(result, { preview: isPreview }) {
    s.shown = result;
    ui.iterations.textContent = String(s.iterations);
    renderActivities(result);
    renderGauges(result);
    renderWarnings(result);
    ui.fitInfo.textContent = fitInfo(result, isPreview);
    ui.fitInfo.title = ui.fitInfo.textContent;
    renderRealizedBesideControls(ui.controls, result);
    renderRealized(ui.realized, ui.realizedState, result);
    if (window.uPlot) renderPlots(ui.plots, ui.plotState, s.baselinePlots, result.plots, { preview: isPreview });
    section.classList.toggle('is-preview', !!isPreview);
  }

  function fitInfo(result, isPreview) {
    const parts = [];
    if (isPreview) parts.push('Preview');
    if (result.regenerated?.length)
      parts.push(`regenerated ${result.regenerated.join(', ')}${Number.isFinite(result.fit_ms) ? ` in ${result.fit_ms.toFixed(1)} ms` : ''}`);
    return parts.join(' · ');
  }

  /// Which activities the session's model holds; a record from before activities were reported
  /// holds both.
  function activities(result = s.shown) {
    const a = result?.activities || {};
    return { walking: a.walking !== false, sit_stand: a.sit_stand !== false };
  }
  const available = (p) => activities()[isSitStand(p) ? 'sit_stand' : 'walking'];

  /// An activity the data lack: its controls are disabled with the reason and the fix, its
  /// gauges and plot say "not available".
  function renderActivities(result) {
    const a = activities(result);
    const notes = result.notes || [];
    const mark = (fieldset, on, prefix, id) => {
      fieldset.disabled = !on;
      fieldset.classList.toggle('unavailable', !on);
      fieldset.querySelector(`#${id}`)?.remove();
      if (on) return;
      const why = notes.find((n) => n.startsWith(prefix)) || `${prefix}: not available`;
      fieldset.append(h('p', { class: 'notice small', id }, `Not available: ${why.replace(/^[^:]*: not available: /, '')}.`));
    };
    mark(ui.walkFieldset, a.walking, 'walking', 'walking-unavailable');
    mark(ui.sitFieldset, a.sit_stand, 'sit-stand', 'sit-stand-unavailable');
    ui.plots.classList.toggle('no-sit-stand', !a.sit_stand);
    ui.plots.classList.toggle('no-walking', !a.walking);
  }

  function renderGauges(result) {
    const vaf = result.vaf || {};
    const a = activities(result);
    const items = [
      ['walking', 'knee', 'Walking · knee'],
      ['walking', 'ankle', 'Walking · ankle'],
      ['sit_stand', 'knee', 'Sit-stand · knee'],
      ['sit_stand', 'ankle', 'Sit-stand · ankle'],
    ];
    const base = s.baselineFit?.vaf || {};
    ui.gauges.replaceChildren(...items.map(([activity, joint, label]) =>
      a[activity] ? gauge(label, vaf[activity]?.[joint], base[activity]?.[joint], `${activity}-${joint}`)
        : gauge(label, null, null, `${activity}-${joint}`, 'n/a')));
  }

  function renderWarnings(result) {
    const keep = [...ui.warnings.querySelectorAll('.stale')];
    const notes = [];
    const excluded = result.excluded || [];
    if (excluded.length)
      notes.push(h('div', {
        class: 'notice warn', id: 'excluded-warning', role: 'alert',
        title: excluded.map((e) => `${excludedText(e)}: ${e.reason || 'not accepted'}`).join('\n'),
      },
        h('strong', {}, `Excluded ${excluded.length === 1 ? 'task' : 'tasks'}: `), excludedSummary(excluded),
        '. Bridged from the neighbouring tasks. ',
        h('a', { href: '#/help?section=when-a-task-is-excluded' }, 'What this means')));
    for (const w of result.warnings || []) notes.push(h('div', { class: 'notice warn' }, typeof w === 'string' ? w : w.message));
    ui.warnings.replaceChildren(...keep, ...notes);
  }

  // ---- presets and profiles
  function applyPreset(name, { quiet = false } = {}) {
    const preset = s.presets.find((p) => p.name === name);
    if (!preset) return;
    // What the model cannot hold stays normative: the service refuses tuning a missing activity.
    const missing = s.table.filter((p) => !available(p) && preset.values[p.key] !== p.normative);
    const values = { ...preset.values };
    for (const p of missing) values[p.key] = p.normative;
    const wasSplit = s.split;
    loadValues(values, missing.length ? false : preset.split_sit_stand);
    s.preset = { name, values: snapshot() };
    syncControls();
    const kept = missing.length ? `; ${missing.map((p) => p.label).join(', ')} left at normative (not available)` : '';
    const split = s.split && !wasSplit ? '; sit-to-stand and stand-to-sit are now tuned separately (Advanced…)' : '';
    if (quiet) return `${kept}${split}`.replace(/^; /, '');  // the caller says it where it reports
    toast(`Preset “${preset.label ?? name}” on the controls${kept}${split}. Try it on the leg, or Generate to record it.`, 'info');
  }

  function openSave() {
    const name = limitText(h('input', { type: 'text', id: 'profile-name', required: true, autocomplete: 'off' }), 'profile.name');
    const notes = limitText(h('textarea', { id: 'profile-notes', rows: 3 }), 'profile.notes');
    const dialog = modal('Save profile', [
      h('p', { class: 'small muted' }, 'Saves the values on the controls now under a name, for this patient.'),
      h('div', { class: 'form-grid' },
        h('label', { for: 'profile-name' }, 'Name'), name,
        h('label', { for: 'profile-notes' }, 'Notes'), notes),
    ], 'Save', async () => {
      const body = { name: name.value.trim(), notes: notes.value, parameters: snapshot(), split_sit_stand: s.split };
      try {
        await api.post(`${base}/profiles`, body);
      } catch (error) {
        if (!(error instanceof ApiError && error.status === 409)) throw error;
        if (!confirm(`A profile named “${body.name}” exists. Replace it?`)) throw new Error('Not saved: choose another name.');
        await api.post(`${base}/profiles`, { ...body, replace: true });
      }
      toast(`Profile “${body.name}” saved`, 'info');
    });
    dialog.showModal();
    name.focus();
  }

  async function openLoad() {
    let profiles = [];
    try {
      profiles = (await api.get(`${base}/profiles`)).profiles || [];
    } catch (error) {
      return reportError(error);
    }
    const list = h('div', { class: 'profile-list', role: 'radiogroup', 'aria-label': 'Saved profiles' },
      profiles.length ? profiles.map((p, i) => h('label', { class: 'profile-item' },
        h('input', { type: 'radio', name: 'profile', value: String(i), checked: i === 0 }),
        h('span', {}, h('strong', {}, p.name), ' ', h('span', { class: 'small muted' }, summary(p.parameters), ` · ${when(p.created_utc)}`),
          p.notes ? h('div', { class: 'small muted' }, p.notes) : null)))
        : h('p', { class: 'muted' }, 'No profiles saved for this patient yet.'));
    const dialog = modal('Load profile', [list], 'Load', async () => {
      const picked = list.querySelector('input:checked');
      if (!picked) return;
      const p = profiles[Number(picked.value)];
      preview.cancel();
      try {
        await recording(async () => recorded(await api.post(`${base}/profiles/load`, { name: p.name, revision: s.generated?.revision ?? 0 })));
        toast(`Profile “${p.name}” loaded and recorded as iteration ${s.iterations}`, 'info');
      } catch (error) {
        if (!(error instanceof ApiError && error.status === 409)) throw error;
        dialogClose();
        await staleRevision(snapshot());
      }
    }, !profiles.length);
    const dialogClose = () => dialog.close();
    dialog.showModal();
    list.querySelector('input')?.focus();
  }

  function summary(values = {}) {
    return s.table.filter((p) => (values[p.key] ?? 0) !== p.normative).map((p) => `${p.label} ${parameterValue(values[p.key], p)}`).join(', ') || 'all normative';
  }

  function openAdvanced() {
    const [a, b] = sitKeys();
    const A = info(a);
    const B = info(b);
    const toggle = h('input', { type: 'checkbox', id: 'split-sit-stand', checked: s.split });
    const limit = s.separation;
    const dialog = modal('Advanced: sit-stand', [
      h('label', { class: 'row', for: 'split-sit-stand' }, toggle, `Tune ${A.label.toLowerCase()} and ${B.label.toLowerCase()} separately`),
      h('p', { class: 'small' }, A.help),
      h('p', { class: 'small' }, B.help),
      limit === null ? null : h('p', { class: 'small muted' }, `The two may differ by at most ${limit} percentage points. The leg blends them over the last part of standing up and the first part of sitting down, so that small changes in thigh speed do not switch abruptly between the two; beyond ${limit} points that blend misbehaves. Turning this off sets ${B.label.toLowerCase()} back to the ${A.label.toLowerCase()} value.`),
    ], 'Apply', async () => {
      s.split = toggle.checked;
      if (!s.split) s.values[b] = s.values[a];
      s.bitesAt = null;
      syncControls();
      preview(snapshot());
      preview.flush();
    });
    dialog.showModal();
    toggle.focus();
  }

  /// A modal dialog with Cancel and one action; the action's errors show inside the dialog.
  function modal(title, body, actionLabel, action, actionDisabled) {
    const error = h('p', { class: 'notice bad small', hidden: true, role: 'alert' });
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
  }

  // ---- export
  async function exportToLeg() {
    ui.exportBtn.disabled = true;
    try {
      const result = await api.post(`${base}/export`, {});
      refreshLeg();
      toast(`Exported: checksum ${crcText(result.crc32)}`, 'info');
      return true;
    } catch (error) {
      reportError(error);
      return false;
    } finally {
      ui.exportBtn.disabled = false;
    }
  }

  function refreshLeg() {
    ui.leg.refresh().catch(reportError);
    refreshGuide();
  }

  // ---- live updates from other screens
  function subscribeToPatient() {
    const onChange = async (data) => {
      if (s.inFlight) await s.inFlight.catch(() => {});
      const revision = data?.revision;
      if (revision === undefined || revision <= (s.generated?.revision ?? -1)) return;
      const mine = snapshot();
      const wasDirty = !sameValues(mine, s.generated?.parameters);
      if (wasDirty) staleRevision(mine);
      else loadState().then((state) => adopt(state, { quiet: false })).catch(reportError);
    };
    const close = subscribe(`${base}/events`, {
      open: () => (ui.conn.textContent = '● live', ui.conn.classList.remove('off')),
      error: () => (ui.conn.textContent = '○ reconnecting', ui.conn.classList.add('off')),
      iteration: onChange,
      export: refreshLeg,
      calibration: refreshGuide,
      assessment: refreshGuide,
    });
    return close;
  }

  function reportError(error) {
    if (s.disposed) return;
    const field = String(error?.body?.field || '').replace(/^parameters\./, '');
    if (error instanceof ApiError && ui.rows[field]) showRowError(field, errorText(error));
    else toast(errorText(error), 'error');
  }

  return () => {
    s.disposed = true;
    preview.cancel();
    cleanups.forEach((c) => c());
    document.documentElement.dataset.tuningReady = '';
    document.documentElement.dataset.tuningComplete = '';
  };
}

// ---------------------------------------------------------------- pieces

/// A half-circle VAF gauge with the baseline's VAF as a grey tick. No colour bands: there is no
/// fixed good value (the walking VAF includes scatter no model follows), the comparison that
/// means something is against the baseline.
/// `missing` replaces the value's text for an activity the model does not hold.
function gauge(label, fraction, baseline, id, missing) {
  const clamp = (v) => (Number.isFinite(v) ? Math.max(0, Math.min(1, v)) : null);
  const f = clamp(fraction);
  const b = clamp(baseline);
  const r = 26;
  const circumference = Math.PI * r; // half circle
  const arc = f === null ? 0 : f * circumference;
  const at = (v, radius) => {
    const angle = Math.PI * (1 - v);
    return [32 + radius * Math.cos(angle), 32 - radius * Math.sin(angle)].map((n) => n.toFixed(2));
  };
  const tick = b === null ? '' : `<line x1="${at(b, r - 6)[0]}" y1="${at(b, r - 6)[1]}" x2="${at(b, r + 6)[0]}" y2="${at(b, r + 6)[1]}" stroke="var(--baseline)" stroke-width="2.5"/>`;
  const svg = `<svg viewBox="0 0 64 36" width="64" height="36" aria-hidden="true">
    <path d="M6 32 A26 26 0 0 1 58 32" fill="none" stroke="var(--line-soft)" stroke-width="7"/>
    <path d="M6 32 A26 26 0 0 1 58 32" fill="none" stroke="currentColor" stroke-width="7"
      stroke-dasharray="${arc.toFixed(2)} ${circumference.toFixed(2)}"/>${tick}</svg>`;
  const node = h('div', {
    class: `gauge${f === null ? ' none' : ''}`, id: `gauge-${id}`, role: 'meter', 'aria-valuemin': 0, 'aria-valuemax': 100,
    'aria-valuenow': f === null ? 0 : Math.round(1000 * f) / 10,
    'aria-label': `VAF ${label}${missing ? ': not available' : ''}${b === null ? '' : `, baseline ${percent(b)}`}`,
    title: missing ? `${label}: not available (the data set has no trials of this activity)` : undefined,
    dataset: { vaf: f === null ? '' : String(fraction) },
  });
  node.innerHTML = svg;
  node.append(h('div', { class: 'gauge-text' },
    h('div', { class: 'gauge-value num' }, missing ?? (f === null ? '–' : percent(f))),
    h('div', { class: 'gauge-label' }, label),
    b === null ? null : h('div', { class: 'gauge-base num' }, `baseline ${percent(b)}`)));
  return node;
}

/// "ankle −10° decline at 0.8, 1, 1.2 m/s; knee +10° incline at 1.2 m/s": one entry per joint
/// and incline, its speeds together.
function excludedSummary(excluded) {
  const groups = new Map();
  for (const e of excluded) {
    if (typeof e !== 'object' || e.incline_deg === undefined) {
      groups.set(JSON.stringify(e), { text: excludedText(e) });
      continue;
    }
    const key = `${e.joint}|${e.incline_deg}`;
    if (!groups.has(key)) groups.set(key, { joint: e.joint, incline: e.incline_deg, speeds: [] });
    groups.get(key).speeds.push(e.speed_mps);
  }
  return [...groups.values()]
    .map((g) => g.text ?? `${g.joint} ${taskText({ incline_deg: g.incline })} at ${g.speeds.sort((a, b) => a - b).map((v) => v.toFixed(1)).join(', ')} m/s`)
    .join('; ');
}
