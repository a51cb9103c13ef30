// A revealed blinded assessment as tables: the service's summary per condition (preference
// counts, five-times sit-to-stand and timed-walk times as mean ± SD, observations) and what each
// trial presented first and second. Shared by the assessment view and the session report.
import { h } from '../ui.js';
import { formatStats } from '../format.js';

const CONDITIONS = ['A', 'B'];

export function summaryTable(assessment) {
  const s = assessment.summary;
  return h('div', {},
    h('table', { class: 'table summary-table', dataset: { assessment: assessment.id } },
      h('caption', {}, `${s.trials_recorded} trial${s.trials_recorded === 1 ? '' : 's'} recorded; no preference in ${s.no_preference}.`),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Condition'),
        h('th', { scope: 'col', class: 'num' }, 'Preferred'),
        h('th', { scope: 'col', class: 'num' }, 'Five-times sit-to-stand'),
        h('th', { scope: 'col', class: 'num' }, 'Timed walk'),
        h('th', { scope: 'col' }, 'Observations'))),
      h('tbody', {}, CONDITIONS.map((c) => {
        const row = s[c];
        return h('tr', { dataset: { condition: c } },
          h('th', { scope: 'row' }, `${c}: ${row.profile}`),
          h('td', { class: 'num', dataset: { measure: 'preferred' } }, `${row.preferred} of ${s.trials_recorded}`),
          h('td', { class: 'num', dataset: { measure: 'sit_to_stand_s' } }, formatStats(row.sit_to_stand_s)),
          h('td', { class: 'num', dataset: { measure: 'walk_s' } }, formatStats(row.walk_s)),
          h('td', {}, row.observations && row.observations.length
            ? h('ul', { class: 'notes-list' }, row.observations.map((o) => h('li', {}, o)))
            : '—'));
      }))),
    h('p', { class: 'hint' }, 'Times as mean ± sample standard deviation. For scale, the paper\'s case study: five-times sit-to-stand 15.75 ± 0.49 s on the baseline, 14.66 ± 0.79 s tuned.'));
}

export function orderTable(assessment) {
  const profile = (condition) => (condition === 'A' ? assessment.profile_a : condition === 'B' ? assessment.profile_b : '?');
  const cell = (t, word) => `${t[word].condition}: ${profile(t[word].condition)}`;
  const preferred = (t) => (t.preference === 'first' || t.preference === 'second' ? cell(t, t.preference) : 'no preference');
  return h('table', { class: 'table order-table' },
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Trial'), h('th', { scope: 'col' }, 'First'),
      h('th', { scope: 'col' }, 'Second'), h('th', { scope: 'col' }, 'Preferred'))),
    h('tbody', {}, assessment.trials.filter((t) => t.recorded_utc).map((t) => h('tr', { dataset: { trial: t.index } },
      h('th', { scope: 'row' }, String(t.index)),
      h('td', {}, cell(t, 'first')), h('td', {}, cell(t, 'second')),
      h('td', {}, preferred(t))))));
}
