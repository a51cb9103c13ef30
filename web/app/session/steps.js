// The paper's protocol as steps a clinician can follow or skip: baseline walk → calibrate with
// presets → iterate walking → sit-stand → blinded comparison → report. Where the session stands is
// read from the records (iterations, exports, calibration preferences, assessments), never kept
// apart from them; only a skip is the page's own (kept per patient in this browser).

const STEPS = [
  { id: 'baseline', label: 'Baseline walk', hint: 'Put the untuned model on the leg and let the patient walk.' },
  { id: 'calibrate', label: 'Calibrate', hint: 'Try each parameter\'s HIGH and LOW on the leg; record which the patient prefers.' },
  { id: 'walking', label: 'Iterate walking', hint: 'Adjust the walking parameters and try each change on the leg.' },
  { id: 'sit_stand', label: 'Sit-stand', hint: 'Adjust the sit-to-stand and stand-to-sit support, and try them on the leg.' },
  { id: 'compare', label: 'Blinded comparison', hint: 'Compare two profiles, blinded, with the timed tests.' },
  { id: 'report', label: 'Report', hint: 'Print the session report.' },
];

const isNormative = (values, table) => table.every((p) => (values?.[p.key] ?? p.normative) === p.normative);
const changedGroup = (a, b, table, group) =>
  table.some((p) => p.group === group && (a?.[p.key] ?? p.normative) !== (b?.[p.key] ?? p.normative));

/// The walking and sit-stand iterations: recorded changes (not presets, reverts or loads) that
/// moved a parameter of that activity from the revision before.
function iterationsOf(iterations, table, group) {
  let before = {};
  let n = 0;
  for (const it of iterations) {
    if (it.kind === 'generate' && changedGroup(before, it.parameters, table, group)) n += 1;
    before = it.parameters;
  }
  return n;
}

/// Each step with `done` and a `detail` in words, from the patient's records:
/// {iterations, exports, preferred: {key: level}, assessments, table (GET /api/parameters),
///  calibrated: the parameter keys that have presets and the data can tune}.
export function sessionSteps({ iterations = [], exports = [], preferred = {}, assessments = [], table = [], calibrated = [] }) {
  const valuesAt = new Map(iterations.map((it) => [it.revision, it.parameters]));
  const baselineExports = exports.filter((e) => e.kind === 'export' && (e.revision === 0 || isNormative(valuesAt.get(e.revision), table)));
  const prefs = calibrated.filter((key) => preferred[key]).length;
  const walking = iterationsOf(iterations, table, 'walking');
  const sitStand = iterationsOf(iterations, table, 'sit_stand');
  const revealed = assessments.filter((a) => a.revealed).length;
  const plural = (n, word) => `${n} ${word}${n === 1 ? '' : 's'}`;
  const state = {
    baseline: { done: baselineExports.length > 0, detail: baselineExports.length ? 'on the leg' : 'not yet on the leg' },
    calibrate: { done: calibrated.length > 0 && prefs === calibrated.length, detail: `${prefs} of ${calibrated.length} preferences` },
    walking: { done: walking > 0 && (sitStand > 0 || revealed > 0), detail: plural(walking, 'iteration') },
    sit_stand: { done: sitStand > 0 && (assessments.length > 0), detail: plural(sitStand, 'iteration') },
    compare: { done: revealed > 0, detail: revealed ? plural(revealed, 'comparison') + ' revealed' : 'none revealed' },
    report: { done: false, detail: '' },
  };
  return STEPS.map((step) => ({ ...step, ...state[step.id] }));
}

/// The step the session is at: the first that is neither done nor skipped (the report last).
export function currentStep(steps, skipped = []) {
  return steps.find((s) => !s.done && !skipped.includes(s.id))?.id ?? 'report';
}
