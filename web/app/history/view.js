// History of one patient's tuning: every recorded iteration (time, how it came about, parameters,
// gauges, minutes since the previous one), revert to any earlier one (recorded as a new
// iteration: the history is never rewritten), and the comparison of any two: the parameter diff,
// the changed quantities, and both models' figures overlaid (each a real refit of that
// iteration's parameters, via preview, which records nothing). render(state) draws the screen from
// its state (the parameter table, the iterations, the pair compared); renderComparison(state)
// redraws the comparison alone when another pair is picked, so the pickers keep the focus.
import * as api from '../endpoints.js';
import { registerView } from '../router.js';

import { h, fill, field, statusLine, showError, showOk, link, readOrShow } from '../ui.js';
import { overlayFigures } from '../overlay-plots.js';
import { palette } from '../plots.js';
import { GAUGES, gaugeValue, byRevision, kindText } from '../iterations.js';
import { historyRows, historyCaption, comparison } from './model.js';
import { parameterValue, signed, unitText, percent, duration, when, formatTimeOfDay } from '../format.js';

registerView({
  path: '/patients/:id/history',
  title: 'History',
  mount: (section, params) => {
    const state = { root: section, id: params.id, status: statusLine('history-status'), table: [], iterations: null, pair: null, charts: null };
    load(state);
    return () => state.charts?.();
  },
});

async function load(state) {
  render(state);
  const answer = await readOrShow(state.status, api.parameters());
  if (!answer) return;
  state.table = answer.parameters;
  await loadIterations(state);
}

async function loadIterations(state) {
  const answer = await readOrShow(state.status, api.listIterations(state.id));
  if (!answer) return;
  const its = byRevision(answer.iterations);
  state.iterations = its;
  state.minutesPerIteration = answer.minutes_per_iteration;
  state.pair = its.length ? { a: its[Math.max(0, its.length - 2)].revision, b: its[its.length - 1].revision } : null;
  render(state);
}

function render(state) {
  const { id, iterations } = state;
  state.compareResult = h('div', { id: 'compare-result' });
  fill(state.root, h('div', { class: 'page', 'aria-labelledby': 'history-title' },
    h('p', { class: 'crumbs' }, link(`/patients/${id}`, '← Patient'), ' · ', link(`/tune/${id}`, 'Tuning screen')),
    h('h1', { id: 'history-title' }, 'History and comparison'),
    state.status,
    h('div', { class: 'table-wrap', id: 'history-table-wrap' }, iterations === null ? null
      : iterations.length ? historyTable(state)
        : h('p', { class: 'muted' }, 'No iteration yet: generate a model on the tuning screen first.')),
    h('div', { id: 'compare-slot' }, iterations?.length ? comparePicker(state) : null)));
  if (iterations?.length) renderComparison(state);
}

function historyTable(state) {
  const { table, iterations } = state;
  return h('table', { class: 'table history-table', id: 'history-table' },
    h('caption', {}, historyCaption(iterations.length, state.minutesPerIteration)),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Rev.'),
      h('th', { scope: 'col' }, 'Time'),
      h('th', { scope: 'col', class: 'num' }, 'Since previous'),
      h('th', { scope: 'col' }, 'How'),
      table.map((info) => h('th', { scope: 'col', class: 'num' }, info.label, ' ', h('span', { class: 'unit' }, `(${unitText(info.unit)})`))),
      GAUGES.map((g) => h('th', { scope: 'col', class: 'num' }, `${g.label} VAF`)),
      h('th', { scope: 'col' }, h('span', { class: 'visually-hidden' }, 'Actions')))),
    h('tbody', {}, historyRows(table, iterations).map(({ iteration: it, current, changed }) => {
      const since = it.seconds_since_previous;
      return h('tr', { dataset: { revision: it.revision }, class: current ? 'current' : '' },
        h('th', { scope: 'row' }, String(it.revision)),
        h('td', {}, h('time', { datetime: it.created_utc, title: when(it.created_utc) }, formatTimeOfDay(it.created_utc))),
        h('td', { class: 'num' }, Number.isFinite(since) ? duration(since) : '—'),
        h('td', {}, kindText(it)),
        table.map((info) => h('td', { class: `num${changed.has(info.key) ? ' st-changed' : ''}` },
          parameterValue(it.parameters[info.key] ?? 0, info))),
        GAUGES.map((g) => h('td', { class: 'num' }, percent(gaugeValue(it.fit, g)))),
        h('td', {}, current
          ? h('span', { class: 'badge info' }, 'current')
          : h('button', {
            type: 'button', class: 'compact', dataset: { revert: it.revision },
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
  await loadIterations(state);
}

// ---- comparison ----------------------------------------------------------------------------

function comparePicker(state) {
  const options = (selected) => state.iterations.map((it) => h('option', { value: it.revision, selected: it.revision === selected },
    `Iteration ${it.revision} · ${formatTimeOfDay(it.created_utc)} · ${kindText(it)}`));
  const a = h('select', {}, options(state.pair.a));
  const b = h('select', {}, options(state.pair.b));
  const pick = () => {
    state.pair = { a: Number(a.value), b: Number(b.value) };
    renderComparison(state);
  };
  a.addEventListener('change', pick);
  b.addEventListener('change', pick);
  return h('section', { class: 'panel', 'aria-labelledby': 'compare-title' },
    h('h2', { id: 'compare-title' }, 'Compare two iterations'),
    h('div', { class: 'fields' }, field('compare-a', 'A (dashed)', a), field('compare-b', 'B (solid)', b)),
    state.compareResult);
}

/// The comparison of the pair picked: its table now, both models' figures once refitted.
function renderComparison(state) {
  const byRev = (rev) => state.iterations.find((it) => it.revision === rev);
  const A = byRev(state.pair.a);
  const B = byRev(state.pair.b);
  state.charts?.();
  state.charts = null;
  const figures = h('div', { class: 'charts', id: 'compare-figures', 'aria-label': 'Figures of A and B overlaid' });
  fill(state.compareResult, comparisonTable(state.table, A, B), figures);
  drawFigures(state, figures, A, B);
}

async function drawFigures(state, figures, A, B) {
  try {
    const [pa, pb] = await Promise.all([A, B].map((it) => api.preview(state.id, { parameters: it.parameters, split_sit_stand: !!it.split_sit_stand })));
    if (!figures.isConnected) return;
    const colours = palette();
    state.charts = overlayFigures(figures, [
      { label: `A: iteration ${A.revision}`, plots: pa.plots, colour: colours[1], dash: [6, 4] },
      { label: `B: iteration ${B.revision}`, plots: pb.plots, colour: colours[0] },
    ]);
  } catch (err) {
    fill(figures, h('p', { class: 'error-text' }, `The figures could not be drawn: ${err.message}`));
  }
}

function comparisonTable(table, A, B) {
  const c = comparison(table, A, B);
  const num = (text) => h('td', { class: 'num' }, text);
  const rows = [
    ...c.parameters.map(({ info, a, b, changed }) => h('tr', { class: changed ? 'st-changed' : '', dataset: { key: info.key } },
      h('th', { scope: 'row' }, info.label),
      num(parameterValue(a, info)), num(parameterValue(b, info)), num(changed ? parameterValue(b - a, info) : 'same'))),
    ...c.gauges.map(({ gauge, a, b }) => h('tr', { class: 'gauge-row' },
      h('th', { scope: 'row' }, `${gauge.label} VAF`),
      num(percent(a)), num(percent(b)), num(Number.isFinite(b - a) ? signed(100 * (b - a), 'points', 1) : '—'))),
    h('tr', { class: c.excluded.a === c.excluded.b ? '' : 'st-changed' },
      h('th', { scope: 'row' }, 'Excluded tasks'), h('td', { class: 'right' }, c.excluded.a), h('td', { class: 'right' }, c.excluded.b),
      num(c.excluded.a === c.excluded.b ? 'same' : 'changed')),
  ];
  return h('div', {},
    h('p', { class: 'summary-line', id: 'compare-summary' }, c.summary),
    h('table', { class: 'table compare', id: 'compare-table' },
      h('caption', { class: 'visually-hidden' }, `Iteration ${A.revision} against iteration ${B.revision}`),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Quantity'),
        h('th', { scope: 'col', class: 'num' }, `A: iteration ${A.revision}`),
        h('th', { scope: 'col', class: 'num' }, `B: iteration ${B.revision}`),
        h('th', { scope: 'col', class: 'num' }, 'B − A'))),
      h('tbody', {}, rows)));
}
