// The blinded A/B assessment of the paper's protocol. The clinician picks two profiles (e.g. the
// baseline preset and the saved tuned profile) and a number of trials. The service draws, per
// trial, which profile is presented first and which second, and exports each under a neutral
// name ("trial-2-first") without a checksum, so the page never knows which is which. After each
// trial the clinician records the preferred presentation and, optionally, the five-times
// sit-to-stand time and a timed walk (built-in stopwatches) and observations. At the end the
// service reveals the order and summarizes per condition; this page shows it. render(state) draws
// the screen the state is at (setup, the trials, a trial being corrected, the revealed summary);
// a trial's form keeps its own stopwatches and exports while it is open.
import * as api from '../endpoints.js';
import { registerView } from '../router.js';

import { h, fill, field, statusLine, showError, showOk, link } from '../ui.js';
import { stopwatch } from './stopwatch.js';
import { summaryTable, orderTable } from './summary.js';
import { limitText } from '../text-rules.js';
import { when } from '../format.js';
import { profileChoices, trialProgress, PRESENTATIONS, presented, legStanding } from './model.js';

registerView({
  path: '/patients/:id/assessment',
  title: 'Blinded assessment',
  mount: (section, params) => {
    const state = { root: section, id: params.id, status: statusLine('assessment-status'), screen: { kind: 'loading' } };
    start(state);
  },
});

const capital = (word) => `${word[0].toUpperCase()}${word.slice(1)}`;

/// Opens the comparison still running, else the setup of a new one.
async function start(state) {
  state.screen = { kind: 'loading' };
  render(state);
  try {
    const { assessments } = await api.listAssessments(state.id);
    const open = assessments.find((x) => !x.revealed && !x.abandoned);
    if (open) return await openAssessment(state, open.id);
    return await openSetup(state, assessments);
  } catch (err) {
    showError(state.status, err);
  }
}

async function openSetup(state, earlier) {
  const [{ presets }, { profiles }] = await Promise.all([api.parameters(), api.listProfiles(state.id)]);
  show(state, { kind: 'setup', earlier, choices: profileChoices(profiles, presets) });
}

async function openAssessment(state, aid) {
  try {
    const assessment = await api.getAssessment(state.id, aid);
    show(state, { kind: assessment.revealed ? 'summary' : 'trials', assessment });
  } catch (err) {
    showError(state.status, err);
  }
}

function show(state, screen) {
  state.screen = screen;
  render(state);
}

function render(state) {
  const { id, screen } = state;
  const body = {
    loading: () => null,
    setup: () => setupScreen(state, screen),
    trials: () => trialsScreen(state, screen.assessment),
    correcting: () => trialForm(state, screen.assessment, screen.trial, { correcting: true }),
    summary: () => summaryScreen(state, screen.assessment),
  }[screen.kind]();
  fill(state.root, h('div', { class: 'page', 'aria-labelledby': 'assessment-title' },
    h('p', { class: 'crumbs' }, link(`/patients/${id}`, '← Patient'), ' · ', link(`/tune/${id}`, 'Tuning screen')),
    h('h1', { id: 'assessment-title' }, 'Blinded A/B assessment'),
    state.status, h('div', { id: 'assessment-body' }, body)));
}

// ---- setup ---------------------------------------------------------------------------------

function setupScreen(state, { earlier, choices }) {
  const past = earlier.filter((x) => x.revealed);
  return [
    h('section', { class: 'panel' }, h('h2', {}, 'Profiles'),
      h('p', {}, 'Only saved profiles and presets can be compared. Save the current tuning first if it is not saved yet.'),
      saveProfileForm(state, earlier)),
    setupForm(state, choices),
    past.length ? h('section', { class: 'panel' },
      h('h2', {}, 'Earlier comparisons'),
      h('ul', {}, past.map((x) => h('li', {},
        h('button', { type: 'button', class: 'link', onclick: () => openAssessment(state, x.id) },
          `${when(x.created_utc)}: ${x.profile_a} against ${x.profile_b}`))))) : null,
  ];
}

function saveProfileForm(state, earlier) {
  const saveName = limitText(h('input', { type: 'text', value: 'tuned' }), 'profile.name');
  const form = h('form', { class: 'inline-form', id: 'save-current' },
    field('save-current-name', 'Save the current tuning as the profile', saveName),
    h('button', { type: 'submit' }, 'Save profile'));
  form.addEventListener('submit', async (event) => {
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
      await openSetup(state, earlier);
    } catch (err) {
      showError(state.status, err);
    }
  });
  return form;
}

function setupForm(state, { names, a: first, b: second }) {
  const pick = (selected) => h('select', { required: true }, names.map((n) => h('option', { value: n.name, selected: n.name === selected }, n.text)));
  const a = pick(first);
  const b = pick(second);
  const trials = h('input', { type: 'number', min: '1', max: '20', step: '1', value: '3', inputmode: 'numeric', required: true });
  const form = h('form', { class: 'panel form', id: 'assessment-setup', 'aria-labelledby': 'setup-title' },
    h('h2', { id: 'setup-title' }, 'New blinded comparison'),
    h('p', {}, 'Pick the two profiles to compare. Each trial puts both on the leg one after the other, in a random order and under neutral names; which one was which stays hidden until you reveal it at the end.'),
    h('div', { class: 'fields' },
      field('assess-a', 'Condition A', a),
      field('assess-b', 'Condition B', b),
      Object.assign(field('assess-trials', 'Trials', trials, 'The paper ran three.'), { className: 'field narrow' })),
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
      await openAssessment(state, created.id);
    } catch (err) {
      showError(state.status, err);
    }
  });
  return form;
}

// ---- trials --------------------------------------------------------------------------------

function trialsScreen(state, assessment) {
  const aid = assessment.id;
  const { next, done, total } = trialProgress(assessment);
  const progress = h('p', { class: 'progress-line', id: 'assessment-progress' },
    `Comparing ${assessment.profile_a} and ${assessment.profile_b}, order hidden. ${done} of ${total} trials recorded.`);
  const revealBox = (text) => h('section', { class: 'panel', id: 'reveal-box' },
    h('h2', {}, text),
    h('p', {}, 'Revealing ends the comparison: no trial can be recorded after it.'),
    h('button', { type: 'button', class: next ? '' : 'primary', id: 'reveal', onclick: () => doReveal(state, aid) },
      next ? `Stop after ${done} trial${done === 1 ? '' : 's'} and reveal` : 'Reveal and summarize'));
  const abandonBox = h('p', {}, h('button', { type: 'button', class: 'link', id: 'abandon', onclick: () => doAbandon(state, aid) },
    'Abandon this comparison'), ' (it is kept in the records, marked abandoned, and stays blinded).');
  const recorded = done > 0 ? recordedTrials(state, assessment) : null;
  if (!next) return [progress, revealBox('All trials recorded'), recorded, abandonBox];
  return [progress, trialForm(state, assessment, next), recorded, done > 0 ? revealBox('Stop early') : null, abandonBox];
}

/// The trials recorded so far, each with its record and a way to correct it (kept as a correction).
function recordedTrials(state, assessment) {
  const text = { first: 'First', second: 'Second', none: 'No preference' };
  const rows = assessment.trials.filter((t) => t.recorded_utc).map((t) => h('tr', { id: `recorded-${t.index}` },
    h('th', { scope: 'row' }, `Trial ${t.index}`),
    h('td', {}, text[t.preference] || '—'),
    h('td', {}, when(t.recorded_utc), t.corrections?.length ? ` (corrected ${t.corrections.length}×)` : ''),
    h('td', {}, h('button', { type: 'button', class: 'link', id: `correct-${t.index}`,
      onclick: () => show(state, { kind: 'correcting', assessment, trial: t }) }, 'View or correct'))));
  return h('section', { class: 'panel', 'aria-labelledby': 'recorded-title' },
    h('h2', { id: 'recorded-title' }, 'Recorded trials'),
    h('table', { class: 'table' }, h('thead', {}, h('tr', {}, h('th', {}, 'Trial'), h('th', {}, 'Preferred'), h('th', {}, 'Recorded'), h('th', {}, ''))),
      h('tbody', {}, rows)));
}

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
  const preference = h('fieldset', { class: 'preference' },
    h('legend', {}, 'Which did the user prefer?'),
    [['first', 'First'], ['second', 'Second'], ['none', 'No preference']].map(([value, text]) => h('label', { class: 'radio' },
      h('input', { type: 'radio', name: `preference-${n}`, value, required: true, checked: correcting && trial.preference === value }), ` ${text}`)));
  const record = h('button', { type: 'submit', class: 'primary', id: `record-${n}` }, correcting ? `Save the correction of trial ${n}` : `Record trial ${n}`);
  const recordHint = h('p', { class: 'hint', id: `record-${n}-hint` }, 'Put both conditions on the leg before recording: a preference needs both tried.');
  const form = h('form', { class: 'panel form trial', id: `trial-${n}`, 'aria-labelledby': `trial-${n}-title` },
    h('h2', { id: `trial-${n}-title` }, correcting ? `Correcting trial ${n}` : `Trial ${n} of ${assessment.trials.length}`),
    h('p', {}, correcting ? 'The earlier record is kept as a correction.' : 'Put the first condition on the leg and run the tests; then the second. The times and observations are optional.'),
    h('div', { class: 'conditions' }, blocks.map((b) => b.element)),
    preference, recordHint, record,
    correcting ? h('button', { type: 'button', onclick: () => openAssessment(state, assessment.id) }, 'Cancel') : null);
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
      await openAssessment(state, assessment.id);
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
  const info = h('p', { class: 'hint trial-export-info', id: `${prefix}-export-info` }, 'Not on the leg yet.');
  const exportButton = h('button', { type: 'button', id: `${prefix}-export` }, `Put the ${word} on the leg`);
  const name = `trial-${n}-${word}`;
  const show = (latest) => {
    const at = trial[word]?.exported_utc;
    const standing = legStanding(trial, word, latest);
    if (standing === 'not yet') fill(info, 'Not on the leg yet.');
    else if (standing === 'now') fill(info, 'On the leg now as ', h('code', {}, name), ` since ${when(at)}.`);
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
  const element = h('section', { class: 'condition', 'aria-labelledby': `${prefix}-title`, dataset: { presentation: word } },
    h('h3', { id: `${prefix}-title` }, capital(word)),
    h('div', { class: 'export-row' }, exportButton, info),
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
    await start(state);
  } catch (err) {
    showError(state.status, err);
  }
}

async function doReveal(state, aid) {
  try {
    const revealed = await api.reveal(state.id, aid);
    showOk(state.status, 'Revealed.');
    show(state, { kind: 'summary', assessment: revealed });
  } catch (err) {
    showError(state.status, err);
  }
}

function summaryScreen(state, assessment) {
  return [
    h('section', { class: 'panel', id: 'assessment-summary', 'aria-labelledby': 'summary-title' },
      h('h2', { id: 'summary-title' }, `Revealed: ${assessment.profile_a} (A) against ${assessment.profile_b} (B)`),
      summaryTable(assessment)),
    h('section', { class: 'panel', 'aria-labelledby': 'order-title' },
      h('h2', { id: 'order-title' }, 'What each trial presented'),
      orderTable(assessment)),
    h('p', {}, h('button', { type: 'button', id: 'new-assessment', onclick: () => { showOk(state.status, ''); start(state); } }, 'Start another comparison'),
      ' ', link(`/patients/${state.id}/report`, 'Session report')),
  ];
}
