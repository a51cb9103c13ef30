// The sit-stand rules as the tuning screen's controls apply them, against hand-worked cases of the
// library's rules (split off: one value for both directions; split on: at most 60 points apart).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { setSitStandAware } from '../../web/app/tuning/sit-stand-rules.js';

const keys = ['sit_to_stand_pct', 'stand_to_sit_pct'];
const start = { push_off_pct: 10, sit_to_stand_pct: 0, stand_to_sit_pct: 0 };

test('with split off, sit-to-stand moves stand-to-sit with it; other values are untouched', () => {
  const { values, bite } = setSitStandAware(start, 'sit_to_stand_pct', 35, { keys, split: false, separation: 60 });
  assert.deepEqual(values, { push_off_pct: 10, sit_to_stand_pct: 35, stand_to_sit_pct: 35 });
  assert.equal(bite, null);
  assert.deepEqual(start, { push_off_pct: 10, sit_to_stand_pct: 0, stand_to_sit_pct: 0 }, 'the input is not changed');
  assert.deepEqual(setSitStandAware(start, 'push_off_pct', 20, { keys, split: false, separation: 60 }).values,
    { push_off_pct: 20, sit_to_stand_pct: 0, stand_to_sit_pct: 0 });
});

test('with split on, the moved direction is held 60 points from the other', () => {
  const apart = { ...start, sit_to_stand_pct: 50, stand_to_sit_pct: 0 };
  const within = setSitStandAware(apart, 'stand_to_sit_pct', -10, { keys, split: true, separation: 60 });
  assert.deepEqual([within.values.sit_to_stand_pct, within.values.stand_to_sit_pct, within.bite], [50, -10, null]);
  const beyond = setSitStandAware(apart, 'stand_to_sit_pct', -30, { keys, split: true, separation: 60 });
  assert.equal(beyond.values.stand_to_sit_pct, -10, '50 − 60');
  assert.deepEqual(beyond.bite, { moved: 'stand_to_sit_pct', other: 'sit_to_stand_pct', held: -10 });
  const up = setSitStandAware({ ...start, stand_to_sit_pct: -20 }, 'sit_to_stand_pct', 60, { keys, split: true, separation: 60 });
  assert.equal(up.values.sit_to_stand_pct, 40, '−20 + 60');
  // Exactly at the limit is allowed (the library's rule is ≤ 60).
  assert.equal(setSitStandAware(apart, 'stand_to_sit_pct', -10, { keys, split: true, separation: 60 }).bite, null);
  assert.equal(setSitStandAware(apart, 'sit_to_stand_pct', 60, { keys, split: true, separation: 60 }).bite, null);
});

test('without a published limit nothing is held', () => {
  const { values, bite } = setSitStandAware(start, 'stand_to_sit_pct', -50, { keys, split: true, separation: null });
  assert.equal(values.stand_to_sit_pct, -50);
  assert.equal(bite, null);
});
