// Where a session stands in the paper's protocol, read from hand-made records: each step is done
// only by the record the protocol asks for (a baseline on the leg, a preference per parameter, …).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { sessionSteps, currentStep } from '../../web/app/session/steps.js';

const table = [
  { key: 'push_off_pct', group: 'walking', normative: 0 },
  { key: 'swing_knee_flexion_deg', group: 'walking', normative: 0 },
  { key: 'sit_to_stand_pct', group: 'sit_stand', normative: 0 },
];
const calibrated = table.map((p) => p.key);
const it = (revision, kind, parameters) => ({ revision, kind, parameters });
const done = (steps) => Object.fromEntries(steps.map((s) => [s.id, s.done]));

test('a new patient starts at the baseline walk', () => {
  const steps = sessionSteps({ table, calibrated });
  assert.equal(currentStep(steps), 'baseline');
  assert.equal(steps.find((s) => s.id === 'calibrate').detail, '0 of 3 preferences');
});

test('the baseline is done by an export of normative values, not by a tuned one', () => {
  const iterations = [it(1, 'generate', { push_off_pct: 10 })];
  assert.equal(done(sessionSteps({ table, calibrated, iterations, exports: [{ kind: 'export', revision: 1 }] })).baseline, false);
  const normative = [it(1, 'generate', { push_off_pct: 0 })];
  assert.equal(done(sessionSteps({ table, calibrated, iterations: normative, exports: [{ kind: 'export', revision: 1 }] })).baseline, true);
  assert.equal(done(sessionSteps({ table, calibrated, exports: [{ kind: 'trial', revision: null }] })).baseline, false);
});

test('calibration needs a preference for every parameter; presets are not walking iterations', () => {
  const iterations = [
    it(1, 'generate', {}),
    it(2, 'preset', { push_off_pct: 48 }),
    it(3, 'preset', { push_off_pct: -40 }),
    it(4, 'generate', { push_off_pct: 10 }),
    it(5, 'generate', { push_off_pct: 10, swing_knee_flexion_deg: 5 }),
    it(6, 'generate', { push_off_pct: 10, swing_knee_flexion_deg: 5, sit_to_stand_pct: 20 }),
  ];
  const exports = [{ kind: 'export', revision: 1 }];
  const some = sessionSteps({ table, calibrated, iterations, exports, preferred: { push_off_pct: 'high' } });
  assert.equal(currentStep(some), 'calibrate');
  assert.equal(some.find((s) => s.id === 'walking').detail, '2 iterations');
  assert.equal(some.find((s) => s.id === 'sit_stand').detail, '1 iteration');
  const all = sessionSteps({ table, calibrated, iterations, exports, preferred: { push_off_pct: 'high', swing_knee_flexion_deg: 'neither', sit_to_stand_pct: 'low' } });
  // Walking is done once the session moved on to sit-stand; sit-stand once a comparison began.
  assert.deepEqual(done(all), { baseline: true, calibrate: true, walking: true, sit_stand: false, compare: false, report: false });
  assert.equal(currentStep(all), 'sit_stand');
  const compared = sessionSteps({ table, calibrated, iterations, exports, preferred: { push_off_pct: 'high', swing_knee_flexion_deg: 'neither', sit_to_stand_pct: 'low' }, assessments: [{ revealed: true }] });
  assert.equal(currentStep(compared), 'report');
});

test('a skipped step is passed over, and the report is where every path ends', () => {
  const steps = sessionSteps({ table, calibrated });
  assert.equal(currentStep(steps, ['baseline']), 'calibrate');
  assert.equal(currentStep(steps, ['baseline', 'calibrate', 'walking', 'sit_stand', 'compare']), 'report');
});
