// The presets as data: a parameter's HIGH and LOW, a preset by name, and the label the controls
// show, read from a hand-made list shaped like `GET /api/parameters`'s presets.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { presetOf, presetNamed, presetLabel } from '../../web/app/presets.js';

const presets = [
  { name: 'baseline', label: 'Baseline (normative)' },
  { name: 'push_off_pct-high', label: 'Push-off HIGH', parameter: 'push_off_pct', level: 'high' },
  { name: 'push_off_pct-low', label: 'Push-off LOW', parameter: 'push_off_pct', level: 'low' },
  { name: 'unlabelled' },
];

test("a parameter's calibration preset is found by parameter and level, and only then", () => {
  assert.equal(presetOf(presets, 'push_off_pct', 'low').name, 'push_off_pct-low');
  assert.equal(presetOf(presets, 'push_off_pct', 'high').name, 'push_off_pct-high');
  assert.equal(presetOf(presets, 'swing_knee_flexion_deg', 'high'), undefined);
});

test('a preset is found by its name', () => {
  assert.equal(presetNamed(presets, 'baseline').label, 'Baseline (normative)');
  assert.equal(presetNamed(presets, 'nothing'), undefined);
});

test('the label shows the applied preset only while its values stand, else its name', () => {
  assert.equal(presetLabel(presets, { name: 'push_off_pct-low' }, true), 'Push-off LOW');
  assert.equal(presetLabel(presets, { name: 'push_off_pct-low' }, false), null);
  assert.equal(presetLabel(presets, null, true), null);
  assert.equal(presetLabel(presets, { name: 'unlabelled' }, true), 'unlabelled');
});
