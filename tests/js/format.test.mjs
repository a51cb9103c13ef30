// Values as every screen writes them (web/app/format.js): a parameter's value at its step, the
// same text on the tuning screen, in the history and in the report. Expectations are hand-written
// from the parameter table's steps (0.5 of each unit), independent of the code's arithmetic.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parameterValue, parameterNumber, snapToStep, stepDigits, slopeText, taskText, excludedText, regeneratesText } from '../../web/app/format.js';

const pushOff = { key: 'push_off_pct', unit: '%', lower: -50, upper: 60, step: 0.5 };
const swing = { key: 'swing_knee_flexion_deg', unit: 'deg', lower: -10, upper: 30, step: 0.5 };

test('a typed value is recorded at the step: the nearest multiple, halves away from zero', () => {
  assert.equal(snapToStep(12.5, pushOff), 12.5);
  assert.equal(snapToStep(12.3, pushOff), 12.5);
  assert.equal(snapToStep(12.2, pushOff), 12);
  assert.equal(snapToStep(2.25, swing), 2.5);
  assert.equal(snapToStep(-2.25, swing), -2.5);
  assert.equal(snapToStep(2.24, swing), 2);
  // Outside the bounds the value is kept, for the bounds check to name as entered.
  assert.equal(snapToStep(60.2, pushOff), 60.2);
  assert.equal(snapToStep(-10.2, swing), -10.2);
});

test('a parameter value reads the same at its step wherever it is shown', () => {
  assert.equal(parameterValue(12.5, pushOff), '+12.5 %');
  assert.equal(parameterValue(5, pushOff), '+5 %');
  assert.equal(parameterValue(-50, pushOff), '−50 %');
  assert.equal(parameterValue(0, pushOff), '0 %');
  assert.equal(parameterValue(2.5, swing), '+2.5°');
  assert.equal(parameterValue(-7, swing), '−7°');
  // An old record off the step reads at the step's resolution, not rounded to whole units.
  assert.equal(parameterValue(4.5, swing), '+4.5°');
  assert.equal(parameterNumber(12.5, pushOff), '12.5');
  assert.equal(parameterNumber(-5, swing), '-5');
  assert.equal(parameterNumber(0, swing), '0');
  assert.equal(stepDigits(0.5), 1);
  assert.equal(stepDigits(1), 0);
  assert.equal(stepDigits(0.25), 2);
});

test('tasks and slopes in words, one way', () => {
  assert.equal(slopeText(0), 'level');
  assert.equal(slopeText(10), '+10° incline');
  assert.equal(slopeText(-5), '−5° decline');
  assert.equal(taskText({ speed_mps: 1.2, incline_deg: 10 }), '+10° incline at 1.2 m/s');
  assert.equal(taskText({ speed_mps: 1, incline_deg: 0 }), 'level at 1.0 m/s');
  assert.equal(excludedText({ joint: 'knee', speed_mps: 0.8, incline_deg: -10 }), 'knee −10° decline at 0.8 m/s');
  assert.equal(excludedText('sit-stand: not available'), 'sit-stand: not available');
});

test('what a change regenerates, in words, from the table\'s dirties', () => {
  assert.equal(regeneratesText({ dirties: ['knee stance'] }), ' Regenerates the knee stance model.');
  assert.equal(regeneratesText({ dirties: ['knee swing', 'ankle swing'] }), ' Regenerates the knee swing and ankle swing models.');
  assert.equal(regeneratesText({ dirties: ['a', 'b', 'c'] }), ' Regenerates the a, b and c models.');
  assert.equal(regeneratesText({}), '');
  assert.equal(regeneratesText(undefined), '');
});
