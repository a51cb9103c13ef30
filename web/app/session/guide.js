// The guided session on the tuning screen: the protocol's steps (session/steps.js) as a bar that
// shows where the session stands, with the one action each step needs and a skip; and the
// calibration dialog, where one click tries a parameter's HIGH or LOW on the leg and one click
// records which the patient preferred.
import { h, showOk, showError } from '../ui.js';
import { throttleLatest } from '../api.js';
import * as endpoints from '../endpoints.js';
import { sessionSteps, currentStep } from './steps.js';
import { presetOf } from '../presets.js';

// Reads of the records at most this often (a burst of events gives one read after it).
const GUIDE_READ_INTERVAL_MS = 100;

const skipKey = (id) => `legtune.skipped.${id}`;
const readSkipped = (id) => {
  try {
    return JSON.parse(localStorage.getItem(skipKey(id)) || '[]');
  } catch {
    return [];
  }
};

/// The parameters a calibration covers: those with a HIGH and a LOW preset that the data can tune.
function calibratedParameters(table, presets, available) {
  return table.filter((p) => available(p) && ['high', 'low'].every((level) => presetOf(presets, p.key, level)));
}

/// The bar; `actions[stepId]` is what the step's button does. `refresh()` re-reads the records:
/// one Try on leg asks three times (recorded, exported, the export's event), so the reads are
/// coalesced into one at a time with the latest request always served.
export function createSessionGuide({ patientId, table, presets, available, actions }) {
  const bar = h('nav', { class: 'session-steps', id: 'session-steps', 'aria-label': 'Session steps' });
  const state = { preferred: {}, steps: [] };
  async function read() {
    const [iterations, exports, calibrations, assessments] = await Promise.all([
      endpoints.listIterations(patientId), endpoints.listExports(patientId),
      endpoints.listCalibrations(patientId), endpoints.listAssessments(patientId),
    ]);
    state.preferred = calibrations.preferred || {};
    state.steps = sessionSteps({
      iterations: iterations.iterations, exports: exports.exports, preferred: state.preferred,
      assessments: assessments.assessments, table,
      calibrated: calibratedParameters(table, presets, available).map((p) => p.key),
    });
    render();
  }
  // The steps are a guide: a failed read leaves them as they were.
  const refresh = throttleLatest(() => read().catch(() => {}), GUIDE_READ_INTERVAL_MS);
  function skip(stepId) {
    localStorage.setItem(skipKey(patientId), JSON.stringify([...new Set([...readSkipped(patientId), stepId])]));
    render();
  }
  function render() {
    const skipped = readSkipped(patientId);
    const at = currentStep(state.steps, skipped);
    bar.dataset.step = at;
    bar.replaceChildren(h('ol', {}, state.steps.map((step, i) => {
      const current = step.id === at;
      const mark = step.done ? '✓' : skipped.includes(step.id) ? '–' : String(i + 1);
      return h('li', { class: `step${current ? ' current' : ''}${step.done ? ' done' : ''}`, dataset: { step: step.id }, 'aria-current': current ? 'step' : null, title: step.detail ? `${step.hint} (${step.detail})` : step.hint },
        h('span', { class: 'step-mark', 'aria-hidden': 'true' }, mark),
        h('span', { class: 'step-label' }, step.label),
        step.detail ? h('span', { class: 'step-detail small' }, step.detail) : null,
        current && actions[step.id] ? h('button', { type: 'button', class: 'link small step-go', onclick: actions[step.id].run }, actions[step.id].label) : null,
        current && step.id !== 'report' ? h('button', { type: 'button', class: 'link small step-skip', onclick: () => skip(step.id), 'aria-label': `Skip ${step.label.toLowerCase()}` }, 'Skip') : null);
    })));
  }
  return { bar, refresh, preferred: () => state.preferred };
}

/// The calibration dialog inside `container`: per parameter, Try LOW / Try HIGH (each puts that
/// preset on the leg: `tryPreset(name)` resolves once it is there, with what else it changed) and
/// the patient's preference
/// (`prefer(key, level)` records it). The recorded preference is marked.
export function openCalibration(container, { table, presets, available, preferred, tryPreset, prefer }) {
  const status = h('p', { class: 'small', id: 'calibration-status', role: 'status', 'aria-live': 'polite' },
    'Try each preset on the leg, let the patient walk, then record which they preferred.');
  const rows = calibratedParameters(table, presets, available).map((p) => calibrationRow(p, presets, preferred, status, tryPreset, prefer));
  const dialog = h('dialog', { class: 'calibration-dialog', id: 'calibration', 'aria-labelledby': 'calibration-title' },
    h('h2', { id: 'calibration-title' }, 'Calibrate with presets'),
    h('div', { class: 'calibration-grid', role: 'table', 'aria-label': 'Presets and preferences' }, ...rows),
    status,
    h('div', { class: 'actions' }, h('button', { type: 'button', id: 'calibration-done', onclick: () => dialog.close() }, 'Done')));
  dialog.addEventListener('close', () => dialog.remove());
  container.append(dialog);
  dialog.showModal();
  return dialog;
}

function calibrationRow(p, presets, preferred, status, tryPreset, prefer) {
  const tries = ['low', 'high'].map((level) => {
    const preset = presetOf(presets, p.key, level);
    const button = h('button', { type: 'button', class: 'try-preset', dataset: { preset: preset.name }, title: preset.description }, `Try ${level.toUpperCase()}`);
    button.addEventListener('click', () => run(status, `${preset.label} is going on the leg…`, async () => {
      const note = await tryPreset(preset.name);
      button.classList.add('tried');
      return `On the leg: ${preset.label}.${note ? ` ${note[0].toUpperCase()}${note.slice(1)}.` : ''}`;
    }));
    return button;
  });
  const choices = ['low', 'high', 'neither'].map((level) => {
    const button = h('button', { type: 'button', class: 'prefer', 'aria-pressed': String(preferred[p.key] === level), dataset: { parameter: p.key, level } },
      level === 'neither' ? 'Neither' : level.toUpperCase());
    button.addEventListener('click', () => run(status, 'Recording…', async () => {
      await prefer(p.key, level);
      for (const b of choices) b.setAttribute('aria-pressed', String(b === button));
      return `${p.label}: the patient preferred ${level === 'neither' ? 'neither' : level.toUpperCase()} (recorded).`;
    }));
    return button;
  });
  return h('div', { class: 'calibration-row', role: 'row', dataset: { parameter: p.key } },
    h('span', { class: 'calibration-param', role: 'rowheader' }, p.label),
    h('span', { role: 'cell', class: 'calibration-tries' }, ...tries),
    h('span', { role: 'cell', class: 'calibration-prefs', 'aria-label': `${p.label}: the patient preferred` }, h('span', { class: 'hint' }, 'Preferred'), ...choices));
}

async function run(status, pending, action) {
  showOk(status, pending);
  try {
    showOk(status, await action());
  } catch (error) {
    showError(status, error);
  }
}
