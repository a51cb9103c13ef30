// History of one patient's tuning: every recorded iteration (time, how it came about, parameters,
// gauges, minutes since the previous one), revert to any earlier one (recorded as a new
// iteration: the history is never rewritten), and the comparison of any two: the parameter diff,
// the changed quantities, and both models' figures overlaid (each a real refit of that
// iteration's parameters, via preview, which records nothing).
import * as api from './endpoints.js';
import { registerView } from './router.js';

import { h, fill, field, statusLine, showError, showOk } from './sessions-util.js';
import { link } from './sessions-nav.js';
import { overlayFigures } from './sessions-plots.js';
import { palette } from './plots.js';
import { GAUGES, gaugeValue, byRevision, changedKeys, excludedList, kindText } from './iterations.js';
import { parameterValue, unitText, percent, duration, when, formatTimeOfDay } from './format.js';

registerView({
  path: '/patients/:id/history',
  title: 'History',
  mount: (section, params) => {
    const state = { destroy: null };
    renderHistory(section, params, state);
    return () => state.destroy && state.destroy();
  },
});

/** The history page: fills `root`; `life.destroy` is set to what tears the charts down. */
export async function renderHistory(root, { id }, life = {}) {
  const status = statusLine('history-status');
  const tableSlot = h('div', { class: 'st-table-wrap', id: 'history-table-wrap' });
  const compareSlot = h('div', { id: 'compare-slot' });
  fill(root, h('div', { class: 'st-view', 'aria-labelledby': 'history-title' },
    h('p', { class: 'st-crumbs' }, link(`/patients/${id}`, '← Patient'), ' · ', link(`/tune/${id}`, 'Tuning screen')),
    h('h1', { id: 'history-title' }, 'History and comparison'),
    status, tableSlot, compareSlot));
  const state = { id, status, tableSlot, compareSlot, table: [], iterations: [], life };
  try {
    state.table = (await api.parameters()).parameters;
  } catch (err) {
    showError(status, err);
    return;
  }
  await refresh(state);
}

async function refresh(state) {
  try {
    const answer = await api.listIterations(state.id);
    state.iterations = byRevision(answer.iterations);
    state.minutesPerIteration = answer.minutes_per_iteration;
  } catch (err) {
    showError(state.status, err);
    return;
  }
  if (!state.iterations.length) {
    fill(state.tableSlot, h('p', { class: 'st-empty' },
      'No iteration yet: generate a model on the tuning screen first.'));
    fill(state.compareSlot);
    return;
  }
  fill(state.tableSlot, historyTable(state));
  fill(state.compareSlot, comparePicker(state));
}

function historyTable(state) {
  const { table, iterations } = state;
  const latest = iterations[iterations.length - 1].revision;
  const mpi = state.minutesPerIteration;
  return h('table', { class: 'st-table st-history', id: 'history-table' },
    h('caption', {}, `${iterations.length} iteration${iterations.length > 1 ? 's' : ''}, oldest first`,
      Number.isFinite(mpi) ? `; ${mpi.toFixed(1)} minutes per iteration on average.` : '.'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Rev.'),
      h('th', { scope: 'col' }, 'Time'),
      h('th', { scope: 'col', class: 'st-num' }, 'Since previous'),
      h('th', { scope: 'col' }, 'How'),
      table.map((info) => h('th', { scope: 'col', class: 'st-num' }, info.label, ' ', h('span', { class: 'st-unit' }, `(${unitText(info.unit)})`))),
      GAUGES.map((g) => h('th', { scope: 'col', class: 'st-num' }, `${g.label} VAF`)),
      h('th', { scope: 'col' }, h('span', { class: 'visually-hidden' }, 'Actions')))),
    h('tbody', {}, iterations.map((it, index) => {
      const prev = index > 0 ? iterations[index - 1] : null;
      const changed = new Set(prev ? changedKeys(table, prev.parameters, it.parameters) : []);
      const since = it.seconds_since_previous;
      return h('tr', { dataset: { revision: it.revision }, class: it.revision === latest ? 'st-current' : '' },
        h('th', { scope: 'row' }, String(it.revision)),
        h('td', {}, h('time', { datetime: it.created_utc, title: when(it.created_utc) }, formatTimeOfDay(it.created_utc))),
        h('td', { class: 'st-num' }, Number.isFinite(since) ? duration(since) : '—'),
        h('td', {}, kindText(it)),
        table.map((info) => h('td', { class: `st-num${changed.has(info.key) ? ' st-changed' : ''}` },
          parameterValue(it.parameters[info.key] ?? 0, info))),
        GAUGES.map((g) => h('td', { class: 'st-num' }, percent(gaugeValue(it.fit, g)))),
        h('td', {}, it.revision === latest
          ? h('span', { class: 'st-tag' }, 'current')
          : h('button', {
            type: 'button', class: 'st-small', dataset: { revert: it.revision },
            'aria-label': `Revert to iteration ${it.revision}`,
            onclick: () => revert(state, it.revision),
          }, 'Revert')));
    })));
}

async function revert(state, toRevision) {
  const latest = state.iterations[state.iterations.length - 1];
  try {
    const result = await api.revert(state.id, toRevision, latest.revision);
    showOk(state.status, `Reverted to the parameters of iteration ${toRevision}: recorded as iteration ${result.revision}.`);
  } catch (err) {
    showError(state.status, err);
  }
  await refresh(state);
}

// ---- comparison ----------------------------------------------------------------------------

function comparePicker(state) {
  const { iterations } = state;
  const options = (selected) => iterations.map((it) => h('option', { value: it.revision, selected: it.revision === selected },
    `Iteration ${it.revision} · ${formatTimeOfDay(it.created_utc)} · ${kindText(it)}`));
  const first = iterations.length > 1 ? iterations[iterations.length - 2].revision : iterations[0].revision;
  const last = iterations[iterations.length - 1].revision;
  const a = h('select', {}, options(first));
  const b = h('select', {}, options(last));
  const result = h('div', { id: 'compare-result' });
  const show = () => showComparison(state, result, Number(a.value), Number(b.value));
  a.addEventListener('change', show);
  b.addEventListener('change', show);
  const box = h('section', { class: 'st-card', 'aria-labelledby': 'compare-title' },
    h('h2', { id: 'compare-title' }, 'Compare two iterations'),
    h('div', { class: 'st-row' }, field('compare-a', 'A (dashed)', a), field('compare-b', 'B (solid)', b)),
    result);
  show();
  return box;
}

async function showComparison(state, slot, revA, revB) {
  const A = state.iterations.find((it) => it.revision === revA);
  const B = state.iterations.find((it) => it.revision === revB);
  if (state.life.destroy) state.life.destroy();
  state.life.destroy = null;
  const figures = h('div', { class: 'st-figures', id: 'compare-figures', 'aria-label': 'Figures of A and B overlaid' });
  fill(slot, comparisonTable(state, A, B), figures);
  try {
    const [pa, pb] = await Promise.all([A, B].map((it) => api.preview(state.id, { parameters: it.parameters, split_sit_stand: !!it.split_sit_stand })));
    if (!figures.isConnected) return;
    const colours = palette();
    state.life.destroy = overlayFigures(figures, [
      { label: `A: iteration ${revA}`, plots: pa.plots, colour: colours[1], dash: [6, 4] },
      { label: `B: iteration ${revB}`, plots: pb.plots, colour: colours[0] },
    ]);
  } catch (err) {
    fill(figures, h('p', { class: 'st-error' }, `The figures could not be drawn: ${err.message}`));
  }
}

function comparisonTable(state, A, B) {
  const changed = new Set(changedKeys(state.table, A.parameters, B.parameters));
  const rows = [];
  for (const info of state.table) {
    const va = A.parameters[info.key] ?? 0;
    const vb = B.parameters[info.key] ?? 0;
    rows.push(h('tr', { class: changed.has(info.key) ? 'st-changed' : '', dataset: { key: info.key } },
      h('th', { scope: 'row' }, info.label),
      h('td', { class: 'st-num' }, parameterValue(va, info)),
      h('td', { class: 'st-num' }, parameterValue(vb, info)),
      h('td', { class: 'st-num' }, changed.has(info.key) ? parameterValue(vb - va, info) : 'same')));
  }
  for (const g of GAUGES) {
    const va = gaugeValue(A.fit, g);
    const vb = gaugeValue(B.fit, g);
    const delta = 100 * (vb - va);
    rows.push(h('tr', { class: 'st-gauge-row' },
      h('th', { scope: 'row' }, `${g.label} VAF`),
      h('td', { class: 'st-num' }, percent(va)),
      h('td', { class: 'st-num' }, percent(vb)),
      h('td', { class: 'st-num' }, Number.isFinite(delta) ? `${delta >= 0 ? '+' : '−'}${Math.abs(delta).toFixed(1)} points` : '—')));
  }
  const exA = excludedList(A.fit);
  const exB = excludedList(B.fit);
  rows.push(h('tr', { class: exA === exB ? '' : 'st-changed' },
    h('th', { scope: 'row' }, 'Excluded tasks'), h('td', { class: 'st-right' }, exA), h('td', { class: 'st-right' }, exB),
    h('td', { class: 'st-num' }, exA === exB ? 'same' : 'changed')));
  const gap = (Date.parse(B.created_utc) - Date.parse(A.created_utc)) / 1000;
  const names = state.table.filter((i) => changed.has(i.key)).map((i) => i.label);
  return h('div', {},
    h('p', { class: 'st-summary', id: 'compare-summary' },
      names.length ? `Changed: ${names.join(', ')}.` : 'The parameters are the same.',
      Number.isFinite(gap) ? ` Recorded ${duration(Math.abs(gap))} apart.` : ''),
    h('table', { class: 'st-table st-compare', id: 'compare-table' },
      h('caption', { class: 'visually-hidden' }, `Iteration ${A.revision} against iteration ${B.revision}`),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Quantity'),
        h('th', { scope: 'col', class: 'st-num' }, `A: iteration ${A.revision}`),
        h('th', { scope: 'col', class: 'st-num' }, `B: iteration ${B.revision}`),
        h('th', { scope: 'col', class: 'st-num' }, 'B − A'))),
      h('tbody', {}, rows)));
}
