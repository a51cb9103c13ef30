// What the leg will get, beside each control (web/app/tuning/realized.js), and the signed values it
// is written with (format.js): texts worked out by hand from the realized figures below.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { realizedByParameter } from '../../web/app/tuning/realized.js';
import { signed } from '../../web/app/format.js';
import { levelTask } from '../../web/app/overlay-plots.js';

test('a signed value: a sign but on zero, its unit, a dash for no number', () => {
  assert.equal(signed(12.34, '%', 1), '+12.3 %');
  assert.equal(signed(-2, 'deg', 1), '−2.0°');
  assert.equal(signed(0, '%', 1), '0.0 %');
  assert.equal(signed(-0.04, '', 1), '0.0', 'what rounds to zero has no sign');
  assert.equal(signed(1.5, '', 1), '+1.5');
  assert.equal(signed(NaN, '%', 1), '–');
  assert.equal(signed(3.2, 'points', 1), '+3.2 points');
});

test('the realized figure of each parameter, and whether it moved', () => {
  const out = realizedByParameter({
    level: {
      push_off_pct: 12.34,
      knee_stiffness_pct_at_stance_pct: { 0: 0, 10: -0.04, 20: 3, 30: NaN },
      swing_peak_flexion_change_deg: 0.04,
    },
    sit_to_stand: { peak_knee_torque_pct: 10, knee_stiffness_change_pct: 4.44, knee_equilibrium_change_deg: 1 },
  });
  assert.deepEqual(out.push_off_pct, { text: '+12.3 % peak at level', moved: true });
  assert.deepEqual(out.stance_flexion_resistance_pct, { text: 'K 0.0 / 0.0 / +3.0 / – % at 0/10/20/30 % stance', moved: true });
  assert.deepEqual(out.swing_knee_flexion_deg, { text: '0.0° peak at level', moved: false });
  assert.deepEqual(out.sit_to_stand_pct, { text: '+10.0 % peak (K changed ≤ 4.4 %, resting angle ≤ 1.0°)', moved: true });
  assert.equal(out.stand_to_sit_pct, undefined, 'nothing realized for a motion the answer lacks');
  assert.deepEqual(realizedByParameter(undefined), {});
});

test('the level task of the figures: the flattest at the impedance speed', () => {
  const plots = { impedance_speed_mps: 1, walking: [
    { speed_mps: 1, incline_deg: 5 }, { speed_mps: 1, incline_deg: -2 }, { speed_mps: 1.2, incline_deg: 0 }] };
  assert.deepEqual(levelTask(plots), { speed_mps: 1, incline_deg: -2 });
  assert.deepEqual(levelTask({ impedance_speed_mps: 0.8, walking: plots.walking }), { speed_mps: 1.2, incline_deg: 0 });
});
