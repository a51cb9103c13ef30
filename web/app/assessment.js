// The blinded A/B assessment of the paper's protocol. The clinician picks two profiles (e.g. the
// baseline preset and the saved tuned profile) and a number of trials. The service draws, per
// trial, which profile is presented first and which second, and exports each under a neutral
// name ("trial-2-first") without a checksum, so the page never knows which is which. After each
// trial the clinician records the preferred presentation and, optionally, the five-times
// sit-to-stand time and a timed walk (built-in stopwatches) and observations. At the end the
// service reveals the order and summarizes per condition; this page shows it.
import * as api from './endpoints.js';
import { registerView } from './router.js';

import { h, fill, field, statusLine, showError, showOk } from './sessions-util.js';
import { link } from './sessions-nav.js';
import { stopwatch } from './stopwatch.js';
import { summaryTable, orderTable } from './assessment-summary.js';
import { limitText } from './text-rules.js';
import { when } from './format.js';

registerView({
  path: '/patients/:id/assessment',
  title: 'Blinded assessment',
  mount: (section, params) => { renderAssessment(section, params); },
});

const PRESENTATIONS = ['first', 'second'];
const capital = (word) => `${word[0].toUpperCase()}${word.slice(1)}`;

export async function renderAssessment(root, { id }) {
  const status = statusLine('assessment-status');
  const body = h('div', { id: 'assessment-body' });
  fill(root, h('div', { class: 'st-view', 'aria-labelledby': 'assessment-title' },
    h('p', { class: 'st-crumbs' }, link(`/patients/${id}`, '← Patient'), ' · ', link(`/tune/${id}`, 'Tuning screen')),
    h('h1', { id: 'assessment-title' }, 'Blinded A/B assessment'),
    status, body));
  const state = { id, status, body, root };
  try {
    const { assessments } = await api.listAssessments(id);
    const open = assessments.find((x) => !x.revealed && !x.abandoned);
    if (open) return showAssessment(state, open.id);
    return showSetup(state, assessments);
  } catch (err) {
    showError(status, err);
  }
}

// ---- setup ---------------------------------------------------------------------------------

async function showSetup(state, earlier) {
  const [{ presets }, { profiles }] = await Promise.all([api.parameters(), api.listProfiles(state.id)]);
  // Saved names win over presets of the same name (as the service resolves them).
  const saved = new Set(profiles.map((pr) => pr.name));
  const names = [...profiles.map((pr) => ({ name: pr.name, text: `${pr.name} (saved profile)` })),
    ...presets.filter((pr) => !saved.has(pr.name)).map((pr) => ({ name: pr.name, text: `${pr.name} (preset)` }))];
  const pick = (selected) => h('select', { required: true }, names.map((n) => h('option', { value: n.name, selected: n.name === selected }, n.text)));
  const tuned = profiles.length ? profiles[profiles.length - 1].name : names[0] && names[0].name;
  const a = pick('baseline');
  const b = pick(tuned === 'baseline' && names[1] ? names[1].name : tuned);
  const trials = h('input', { type: 'number', min: '1', max: '20', step: '1', value: '3', inputmode: 'numeric', required: true });
  const saveName = limitText(h('input', { type: 'text', value: 'tuned' }), 'profile.name');
  const saveForm = h('form', { class: 'st-inline-form', id: 'save-current' },
    field('save-current-name', 'Save the current tuning as the profile', saveName),
    h('button', { type: 'submit' }, 'Save profile'));
  saveForm.addEventListener('submit', async (event) => {
    event.preventDefault();
    try {
      const name = saveName.value.trim();
      let saved;
      try {
        saved = await api.saveProfile(state.id, { name });
      } catch (err) {
        if (err.status !== 409) throw err;
        if (!confirm(`A profile named “${name}” exists. Replace it with the current tuning?`)) return;
        saved = await api.saveProfile(state.id, { name, replace: true });
      }
      showOk(state.status, `Saved the current tuning as “${saved.name}”.`);
      await showSetup(state, earlier);
    } catch (err) {
      showError(state.status, err);
    }
  });
  const form = h('form', { class: 'st-card st-form', id: 'assessment-setup', 'aria-labelledby': 'setup-title' },
    h('h2', { id: 'setup-title' }, 'New blinded comparison'),
    h('p', {}, 'Pick the two profiles to compare. Each trial puts both on the leg one after the other, in a random order and under neutral names; which one was which stays hidden until you reveal it at the end.'),
    h('div', { class: 'st-row' },
      field('assess-a', 'Condition A', a),
      field('assess-b', 'Condition B', b),
      Object.assign(field('assess-trials', 'Trials', trials, 'The paper ran three.'), { className: 'st-field st-narrow' })),
    h('button', { type: 'submit', class: 'primary' }, 'Start the blinded comparison'));
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    if (a.value === b.value) {
      showError(state.status, new Error('Pick two different profiles for A and B.'));
      return;
    }
    try {
      const created = await api.createAssessment(state.id, { profile_a: a.value, profile_b: b.value, trials: Number(trials.value) });
      showOk(state.status, `Blinded comparison started: ${created.trials.length} trials.`);
      await showAssessment(state, created.id);
    } catch (err) {
      showError(state.status, err);
    }
  });
  const past = earlier.filter((x) => x.revealed);
  fill(state.body,
    h('section', { class: 'st-card' }, h('h2', {}, 'Profiles'),
      h('p', {}, 'Only saved profiles and presets can be compared. Save the current tuning first if it is not saved yet.'), saveForm),
    form,
    past.length ? h('section', { class: 'st-card' },
      h('h2', {}, 'Earlier comparisons'),
      h('ul', {}, past.map((x) => h('li', {},
        h('button', { type: 'button', class: 'link', onclick: () => showAssessment(state, x.id) },
          `${when(x.created_utc)}: ${x.profile_a} against ${x.profile_b}`))))) : null);
}

// ---- trials --------------------------------------------------------------------------------

async function showAssessment(state, aid) {
  let assessment;
  try {
    assessment = await api.getAssessment(state.id, aid);
  } catch (err) {
    showError(state.status, err);
    return;
  }
  if (assessment.revealed) return showSummary(state, assessment);
  const next = assessment.trials.find((t) => !t.recorded_utc);
  const done = assessment.trials.filter((t) => t.recorded_utc).length;
  const total = assessment.trials.length;
  const progress = h('p', { class: 'st-progress', id: 'assessment-progress' },
    `Comparing ${assessment.profile_a} and ${assessment.profile_b}, order hidden. ${done} of ${total} trials recorded.`);
  const revealBox = (text) => h('section', { class: 'st-card', id: 'reveal-box' },
    h('h2', {}, text),
    h('p', {}, 'Revealing ends the comparison: no trial can be recorded after it.'),
    h('button', { type: 'button', class: next ? '' : 'primary', id: 'reveal', onclick: () => doReveal(state, aid) },
      next ? `Stop after ${done} trial${done === 1 ? '' : 's'} and reveal` : 'Reveal and summarize'));
  const abandonBox = h('p', {}, h('button', { type: 'button', class: 'link', id: 'abandon', onclick: () => doAbandon(state, aid) },
    'Abandon this comparison'), ' (it is kept in the records, marked abandoned, and stays blinded).');
  const recorded = done > 0 ? recordedTrials(state, assessment) : null;
  if (!next) {
    fill(state.body, progress, revealBox('All trials recorded'), recorded, abandonBox);
    return;
  }
  fill(state.body, progress, trialForm(state, assessment, next), recorded, done > 0 ? revealBox('Stop early') : null, abandonBox);
}

/// The trials recorded so far, each with its record and a way to correct it (kept as a correction).
function recordedTrials(state, assessment) {
  const text = { first: 'First', second: 'Second', none: 'No preference' };
  const rows = assessment.trials.filter((t) => t.recorded_utc).map((t) => h('tr', { id: `recorded-${t.index}` },
    h('th', { scope: 'row' }, `Trial ${t.index}`),
    h('td', {}, text[t.preference] || '—'),
    h('td', {}, when(t.recorded_utc), t.corrections?.length ? ` (corrected ${t.corrections.length}×)` : ''),
    h('td', {}, h('button', { type: 'button', class: 'link', id: `correct-${t.index}`,
      onclick: () => fill(state.body, trialForm(state, assessment, t, { correcting: true })) }, 'View or correct'))));
  return h('section', { class: 'st-card', 'aria-labelledby': 'recorded-title' },
    h('h2', { id: 'recorded-title' }, 'Recorded trials'),
    h('table', { class: 'st-table' }, h('thead', {}, h('tr', {}, h('th', {}, 'Trial'), h('th', {}, 'Preferred'), h('th', {}, 'Recorded'), h('th', {}, ''))),
      h('tbody', {}, rows)));
}

/// Whether each presentation of the trial has been on the leg (the service's record).
const presented = (trial) => PRESENTATIONS.every((word) => trial[word]?.exported_utc);

function trialForm(state, assessment, trial, { correcting = false } = {}) {
  const n = trial.index;
  const onLeg = { latest: null };
  const blocks = PRESENTATIONS.map((word) => presentationBlock(state, assessment.id, trial, word, onLeg, () => refresh()));
  const refresh = () => {
    for (const b of blocks) b.show(onLeg.latest);
    // aria-disabled, not disabled: the button stays reachable and says why when pressed.
    record.setAttribute('aria-disabled', String(!presented(trial)));
    recordHint.hidden = presented(trial);
  };
  const preference = h('fieldset', { class: 'st-preference' },
    h('legend', {}, 'Which did the user prefer?'),
    [['first', 'First'], ['second', 'Second'], ['none', 'No preference']].map(([value, text]) => h('label', { class: 'st-radio' },
      h('input', { type: 'radio', name: `preference-${n}`, value, required: true, checked: correcting && trial.preference === value }), ` ${text}`)));
  const record = h('button', { type: 'submit', class: 'primary', id: `record-${n}` }, correcting ? `Save the correction of trial ${n}` : `Record trial ${n}`);
  const recordHint = h('p', { class: 'small muted', id: `record-${n}-hint` }, 'Put both conditions on the leg before recording: a preference needs both tried.');
  const form = h('form', { class: 'st-card st-form st-trial', id: `trial-${n}`, 'aria-labelledby': `trial-${n}-title` },
    h('h2', { id: `trial-${n}-title` }, correcting ? `Correcting trial ${n}` : `Trial ${n} of ${assessment.trials.length}`),
    h('p', {}, correcting ? 'The earlier record is kept as a correction.' : 'Put the first condition on the leg and run the tests; then the second. The times and observations are optional.'),
    h('div', { class: 'st-conditions' }, blocks.map((b) => b.element)),
    preference, recordHint, record,
    correcting ? h('button', { type: 'button', onclick: () => showAssessment(state, assessment.id) }, 'Cancel') : null);
  refresh();
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    if (!presented(trial)) {
      showError(state.status, new Error(recordHint.textContent));
      return;
    }
    const chosen = form.querySelector(`input[name="preference-${n}"]:checked`);
    if (!chosen) {
      showError(state.status, new Error('Record which one the user preferred (or no preference).'));
      return;
    }
    if (blocks.some((b) => b.running())) {
      showError(state.status, new Error('A stopwatch is still running: stop it first.'));
      return;
    }
    try {
      await api.recordTrial(state.id, assessment.id, n, {
        preference: chosen.value,
        first: blocks[0].measures(),
        second: blocks[1].measures(),
        ...(correcting ? { replace: true } : {}),
      });
      showOk(state.status, correcting ? `Trial ${n} corrected; the earlier record is kept.` : `Trial ${n} recorded.`);
      await showAssessment(state, assessment.id);
    } catch (err) {
      showError(state.status, err);
    }
  });
  return form;
}

/// One presentation of a trial: its export button and where it stands. Only the presentation
/// exported last is "on the leg"; the other, if tried, "was on the leg".
function presentationBlock(state, aid, trial, word, onLeg, changed) {
  const n = trial.index;
  const prefix = `t${n}-${word}`;
  const info = h('p', { class: 'st-export-info', id: `${prefix}-export-info` }, 'Not on the leg yet.');
  const exportButton = h('button', { type: 'button', id: `${prefix}-export` }, `Put the ${word} on the leg`);
  const name = `trial-${n}-${word}`;
  const show = (latest) => {
    const at = trial[word]?.exported_utc;
    if (!at) fill(info, 'Not on the leg yet.');
    else if (latest === word || (!latest && at >= (trial[word === 'first' ? 'second' : 'first']?.exported_utc || ''))) fill(info, 'On the leg now as ', h('code', {}, name), ` since ${when(at)}.`);
    else fill(info, 'Tried (was on the leg as ', h('code', {}, name), ` at ${when(at)}).`);
  };
  exportButton.addEventListener('click', async () => {
    try {
      const result = await api.exportTrial(state.id, aid, n, word);
      trial[word] = { ...trial[word], exported_utc: result.created_utc };
      onLeg.latest = word;
      changed();
      showOk(state.status, `Trial ${n}: the ${word} condition is on the leg as ${result.name}.`);
    } catch (err) {
      showError(state.status, err);
    }
  });
  const context = `trial ${n}, ${word} condition`;
  const sts = stopwatch({ id: `${prefix}-sts`, label: 'Five-times sit-to-stand', context });
  const walk = stopwatch({ id: `${prefix}-walk`, label: 'Timed walk', context });
  const notes = limitText(h('textarea', { rows: 2 }), 'trial.observations');
  const element = h('section', { class: 'st-condition', 'aria-labelledby': `${prefix}-title`, dataset: { presentation: word } },
    h('h3', { id: `${prefix}-title` }, capital(word)),
    h('div', { class: 'st-export-row' }, exportButton, info),
    sts.element, walk.element,
    field(`${prefix}-notes`, `Observations`, notes, null));
  notes.setAttribute('aria-label', `Observations, ${context}`);
  // A recorded trial opened for correction starts from what it holds.
  const held = trial.recorded_utc ? trial.measures?.[word] : null;
  if (held) {
    sts.set(held.sit_to_stand_s ?? NaN);
    walk.set(held.walk_s ?? NaN);
    notes.value = held.observations || '';
  }
  const orNull = (v) => (Number.isFinite(v) ? v : null);
  return {
    element,
    show,
    running: () => sts.running() || walk.running(),
    measures: () => ({ sit_to_stand_s: orNull(sts.value()), walk_s: orNull(walk.value()), observations: notes.value.trim() }),
  };
}

// ---- reveal --------------------------------------------------------------------------------

async function doAbandon(state, aid) {
  if (!confirm('Abandon this comparison? It stays in the records, marked abandoned and blinded; no more trials can be recorded in it.')) return;
  try {
    await api.abandonAssessment(state.id, aid);
    showOk(state.status, 'Comparison abandoned. It is kept in the records.');
    await renderAssessment(state.root, { id: state.id });
  } catch (err) {
    showError(state.status, err);
  }
}

async function doReveal(state, aid) {
  try {
    const revealed = await api.reveal(state.id, aid);
    showOk(state.status, 'Revealed.');
    showSummary(state, revealed);
  } catch (err) {
    showError(state.status, err);
  }
}

function showSummary(state, assessment) {
  fill(state.body,
    h('section', { class: 'st-card', id: 'assessment-summary', 'aria-labelledby': 'summary-title' },
      h('h2', { id: 'summary-title' }, `Revealed: ${assessment.profile_a} (A) against ${assessment.profile_b} (B)`),
      summaryTable(assessment)),
    h('section', { class: 'st-card', 'aria-labelledby': 'order-title' },
      h('h2', { id: 'order-title' }, 'What each trial presented'),
      orderTable(assessment)),
    h('p', {}, h('button', { type: 'button', id: 'new-assessment', onclick: () => renderAssessment(state.root, { id: state.id }) }, 'Start another comparison'),
      ' ', link(`/patients/${state.id}/report`, 'Session report')));
}
