// Unit tests of the page's pure formatting (web/app/ui.js, format.js) under node's own test runner: the
// clock never reads as a time of day, API fields become words with their unit, and an out-of-bounds
// answer becomes a sentence with the bounds in the field's unit.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { fieldWords, errorText } from '../../web/app/ui.js';
import { clock, duration } from '../../web/app/format.js';

test('the session clock is an elapsed time, not a time of day', () => {
  assert.equal(clock(0), '0 s');
  assert.equal(clock(45.9), '45 s');
  assert.equal(clock(185), '3 min 05 s');
  assert.equal(clock(3600 + 2 * 60 + 59), '1 h 02 min');
  assert.equal(clock(-3), '0 s');
  assert.equal(duration(60), '1 min 00 s');
  for (const s of [0, 59, 61, 3599, 3601, 7322]) assert.doesNotMatch(clock(s), /^\d{1,2}:\d{2}/);
});

test('an API field in words, with the unit its key names', () => {
  assert.deepEqual(fieldWords('mass_kg'), { name: 'Mass', unit: 'kg' });
  assert.deepEqual(fieldWords('parameters.push_off_pct'), { name: 'Push off', unit: '%' });
  assert.deepEqual(fieldWords('parameters.swing_knee_flexion_deg'), { name: 'Swing knee flexion', unit: '°' });
  assert.deepEqual(fieldWords('first.walk_s'), { name: 'Walk', unit: 's' });
  assert.deepEqual(fieldWords('trials'), { name: 'Trials', unit: '' });
});

const apiError = (body) => ({ name: 'ApiError', message: body.error, body });

test('a value out of bounds reads as a sentence in its unit', () => {
  const text = errorText(apiError({ error: 'mass_kg = 300 is outside [20, 250]', field: 'mass_kg', value: 300, lower: 20, upper: 250 }));
  assert.equal(text, 'Mass must be between 20 kg and 250 kg (300 kg was entered).');
  assert.doesNotMatch(text, /mass_kg|\[|allowed/);
  assert.equal(errorText(apiError({ error: 'x', field: 'parameters.swing_knee_flexion_deg', value: 31, lower: -10, upper: 30 })),
    'Swing knee flexion must be between -10° and 30° (31° was entered).');
});

test('other errors keep the service sentence; an unreachable service says so', () => {
  assert.equal(errorText(apiError({ error: 'No patient 9.', field: 'patient_id' })), 'No patient 9. (patient id)');
  assert.match(errorText(new TypeError('fetch failed')), /does not answer/);
  assert.equal(errorText(null), '');
});
