// What the patient, history, report and assessment screens show, from records written here by
// hand (their model.js files: state → what is drawn, no DOM). Expected texts and sets are worked
// out by hand from the records, not computed by the code under test.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { clinicList, sideText, correction } from '../../web/app/patients/model.js';
import { historyRows, historyCaption, comparison } from '../../web/app/history/model.js';
import { iterationSummary, iterationChanges } from '../../web/app/report/model.js';
import { profileChoices, trialProgress, presented, legStanding } from '../../web/app/assessment/model.js';

const table = [
  { key: 'push_off_pct', label: 'Push-off', unit: '%', step: 0.5, normative: 0 },
  { key: 'swing_knee_flexion_deg', label: 'Swing flexion', unit: 'deg', step: 0.5, normative: 0 },
];
const at = (minute, second = 0) => `2026-12-25T10:${String(minute).padStart(2, '0')}:${String(second).padStart(2, '0')}Z`;

test('the clinic list keeps the archived patients apart and says why a list is empty', () => {
  const list = clinicList([{ id: 1 }, { id: 2, archived: true }, { id: 3, archived: false }]);
  assert.deepEqual(list.active.map((p) => p.id), [1, 3]);
  assert.deepEqual(list.archived.map((p) => p.id), [2]);
  assert.equal(list.empty, null);
  assert.equal(clinicList([{ id: 2, archived: true }]).empty, 'Every patient is archived.');
  assert.equal(clinicList([]).empty, 'No patients yet. Create the first one with the form.');
});

test('a side reads in words; an unknown one as it is', () => {
  assert.equal(sideText('left'), 'Left');
  assert.equal(sideText('unspecified'), 'Not given');
  assert.equal(sideText('both'), 'both');
  assert.equal(sideText(undefined), '—');
});

test('a correction sends only what changed, the mass as a number', () => {
  const patient = { name: 'T.F.', mass_kg: 86, side: 'left', notes: '' };
  assert.deepEqual(correction(patient, { name: ' T.F. ', mass_kg: '85.5', side: 'left', notes: '' }), { mass_kg: 85.5 });
  assert.deepEqual(correction(patient, { name: 'T.F.', mass_kg: '86', side: 'left', notes: '' }), {});
  assert.deepEqual(correction({ ...patient, notes: undefined }, { name: 'A.B.', mass_kg: '86', side: 'right', notes: 'liner' }),
    { name: 'A.B.', side: 'right', notes: 'liner' });
});

const iterations = [
  { revision: 1, created_utc: at(0), parameters: { push_off_pct: 0, swing_knee_flexion_deg: 0 } },
  { revision: 2, created_utc: at(2, 30), parameters: { push_off_pct: 5, swing_knee_flexion_deg: 0 } },
  { revision: 3, created_utc: at(5), parameters: { push_off_pct: 5, swing_knee_flexion_deg: -2.5 } },
];

test('each history row marks what it changed from the row before, and the latest as current', () => {
  const rows = historyRows(table, iterations);
  assert.deepEqual(rows.map((r) => [...r.changed]), [[], ['push_off_pct'], ['swing_knee_flexion_deg']]);
  assert.deepEqual(rows.map((r) => r.current), [false, false, true]);
  assert.equal(historyCaption(1, NaN), '1 iteration, oldest first.');
  assert.equal(historyCaption(3, 2.5), '3 iterations, oldest first; 2.5 minutes per iteration on average.');
});

test('two iterations compared: what changed, each gauge, how far apart', () => {
  const A = { ...iterations[0], fit: { vaf: { walking: { knee: 0.9, ankle: 0.8 } }, excluded: [] } };
  const B = { ...iterations[1], fit: { vaf: { walking: { knee: 0.95 } } } };
  const c = comparison(table, A, B);
  assert.deepEqual(c.parameters.map((p) => [p.info.key, p.a, p.b, p.changed]),
    [['push_off_pct', 0, 5, true], ['swing_knee_flexion_deg', 0, 0, false]]);
  assert.equal(c.summary, 'Changed: Push-off. Recorded 2 min 30 s apart.');
  assert.deepEqual([c.gauges[0].a, c.gauges[0].b], [0.9, 0.95]);
  assert.ok(Number.isNaN(c.gauges[1].b), 'no ankle VAF in B');
  assert.deepEqual(c.excluded, { a: 'none', b: 'none' });
  assert.equal(comparison(table, A, { ...A, created_utc: at(0) }).summary, 'The parameters are the same. Recorded 0 s apart.');
});

test('the report sums up the iterations and says what each changed, the first from the normative', () => {
  assert.equal(iterationSummary([], 2), 'No iteration recorded.');
  assert.equal(iterationSummary([iterations[0]], NaN), '1 iteration.');
  assert.equal(iterationSummary([iterations[0], iterations[2]], 2.5),
    '2 iterations, 2.5 minutes per iteration on average, 5 min 00 s from the first to the last.');
  assert.deepEqual(iterationChanges(table, iterations.slice(1)), [['Push-off +5 %'], ['Swing flexion −2.5°']]);
  assert.deepEqual(iterationChanges(table, iterations.slice(0, 1)), [[]]);
});

test('A and B are picked from the saved profiles, then the presets no saved name takes', () => {
  const presets = [{ name: 'baseline' }, { name: 'tuned' }, { name: 'case-study' }];
  const c = profileChoices([{ name: 'tuned' }], presets);
  assert.deepEqual(c.names.map((n) => n.text), ['tuned (saved profile)', 'baseline (preset)', 'case-study (preset)']);
  assert.deepEqual([c.a, c.b], ['baseline', 'tuned']);
  // Nothing saved: B is the choice after the baseline.
  const none = profileChoices([], [{ name: 'baseline' }, { name: 'case-study' }]);
  assert.deepEqual([none.a, none.b], ['baseline', 'case-study']);
});

test('where the trials stand, and which presentation is on the leg', () => {
  const assessment = { trials: [{ index: 1, recorded_utc: at(1) }, { index: 2 }, { index: 3 }] };
  const p = trialProgress(assessment);
  assert.deepEqual([p.next.index, p.done, p.total], [2, 1, 3]);
  const trial = { first: { exported_utc: at(1) }, second: { exported_utc: at(2) } };
  assert.equal(presented(trial), true);
  assert.equal(presented({ first: { exported_utc: at(1) } }), false);
  assert.equal(legStanding(trial, 'first', null), 'tried');
  assert.equal(legStanding(trial, 'second', null), 'now');
  assert.equal(legStanding(trial, 'first', 'first'), 'now', 'the one put on the leg from this page');
  assert.equal(legStanding({}, 'first', null), 'not yet');
});
