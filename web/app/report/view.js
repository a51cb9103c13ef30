// The printable session report: who was tuned, the final parameters and gauges, the figures
// (baseline grey against the final tuning in colour), every iteration with the minutes since the
// previous one (the paper's minutes-per-iteration figure), what went to the leg, and the revealed
// blinded comparisons. Laid out as a sheet of paper: the print rules of style.css hide the app
// around it and keep tables and figures whole across page breaks. render(state) draws it from
// the records once read; the figures are drawn into it once both models are refitted.
import * as api from '../endpoints.js';
import { baselineStyle, tunedStyle } from '../series-styles.js';
import { registerView } from '../router.js';

import { h, fill, statusLine, showError, link, readOrShow } from '../ui.js';
import { overlayFigures, inclineMultiples, legendKey } from '../overlay-plots.js';
import { loadUPlot } from '../plots.js';
import { GAUGES, gaugeValue, byRevision, excludedList, kindText } from '../iterations.js';
import { iterationSummary, iterationChanges } from './model.js';
import { summaryTable, orderTable } from '../assessment/summary.js';
import { parameterValue, percent, duration, when, formatTimeOfDay } from '../format.js';

registerView({
  path: '/patients/:id/report',
  title: 'Session report',
  mount: (section, params) => {
    const state = { root: section, id: params.id, status: statusLine('report-status'), data: null, table: null, charts: null };
    load(state);
    return () => {
      document.getElementById('report-page-margins')?.remove();
      state.charts?.();
    };
  },
});

const SIDE_TEXT = { left: 'left', right: 'right', unspecified: 'not given' };

async function load(state) {
  render(state);
  const read = await readOrShow(state.status, Promise.all([api.report(state.id), api.parameters()]));
  if (!read) return;
  [state.data, { parameters: state.table }] = read;
  render(state);
  await drawFigures(state);
  printedMargins(state.data);
  state.root.dataset.reportReady = 'true';
}

/// The report from its state: "Preparing" until the records are read, then the sheet (its
/// figures are drawn into it once the models are refitted).
function render(state) {
  const { id, data, table } = state;
  if (!data) {
    fill(state.root, h('p', { class: 'loading' }, 'Preparing the report…'), state.status);
    return;
  }
  state.figures = h('div', { class: 'report-charts', id: 'report-figures' });
  state.multiples = h('div', { class: 'incline-multiples', id: 'report-multiples' });
  fill(state.root, h('div', { class: 'report-page' },
    h('nav', { class: 'report-tools no-print', 'aria-label': 'Report tools' },
      link(`/patients/${id}`, '← Patient'),
      h('button', { type: 'button', class: 'primary', id: 'print-report', onclick: () => window.print() }, 'Print or save as PDF')),
    h('article', { class: 'report', id: 'report', 'aria-labelledby': 'report-title' },
      header(data),
      finalSection(data, table),
      calibrationSection(data, table),
      h('section', { class: 'report-section' },
        h('h2', {}, 'Figures: baseline and final tuning'),
        state.figures),
      h('section', { class: 'report-section keep-whole' },
        h('h2', {}, 'Ankle torque on every trained incline (carried over from level ground)'),
        state.multiples),
      iterationSection(data, table),
      exportSection(data),
      virtualLegSection(data),
      assessmentSection(data)),
    state.status));
}

/// A CSS string literal of any text (quotes, backslashes and line breaks escaped).
const cssString = (text) => `"${String(text).replace(/[\\"]/g, '\\$&').replace(/[\n\r\f]/g, ' ')}"`;

/// Every printed page names the patient and the report's date at its top and says "Page n of N"
/// at its bottom (CSS page-margin boxes; the rule lives only while the report is open).
function printedMargins(data) {
  const made = String(data.generated_utc || '').slice(0, 10);
  const style = h('style', { id: 'report-page-margins' }, `@media print { @page {
    @top-left { content: ${cssString(`legtune session report · ${data.patient.name}`)}; font: 9pt sans-serif; color: #555; }
    @top-right { content: ${cssString(made)}; font: 9pt sans-serif; color: #555; }
    @bottom-right { content: "Page " counter(page) " of " counter(pages); font: 9pt sans-serif; color: #555; }
  } }`);
  document.getElementById('report-page-margins')?.remove();
  document.head.append(style);
}

function header(data) {
  const p = data.patient;
  const synthetic = data.data && data.data.synthetic;
  return h('header', { class: 'report-header' },
    h('h1', { id: 'report-title' }, `Tuning session report: ${p.name}`),
    h('dl', { class: 'st-facts facts-inline' },
      h('dt', {}, 'Body mass'), h('dd', {}, `${p.mass_kg} kg`),
      h('dt', {}, 'Prosthesis side'), h('dd', {}, SIDE_TEXT[p.side] || p.side || '—'),
      h('dt', {}, 'Sessions'), h('dd', {}, data.sessions.length
        ? data.sessions.map((s) => `${s.date} (${s.clinician})`).join('; ') : 'none recorded'),
      h('dt', {}, 'Report made'), h('dd', {}, when(data.generated_utc)),
      h('dt', {}, 'Gait data'), h('dd', {}, (data.data && data.data.source) || '—')),
    synthetic ? h('p', { class: 'synthetic' }, (data.data && data.data.label) || 'Synthetic data: not for clinical use.') : null,
    p.notes ? h('p', { class: 'notes-text' }, `Notes: ${p.notes}`) : null);
}

function finalSection(data, table) {
  const final = data.final;
  return h('section', { class: 'report-section keep-whole', 'aria-labelledby': 'final-title' },
    h('h2', { id: 'final-title' }, 'Final parameters'),
    h('div', { class: 'report-final' },
      h('table', { class: 'table', id: 'final-parameters' },
        h('thead', {}, h('tr', {},
          h('th', { scope: 'col' }, 'Parameter'), h('th', { scope: 'col', class: 'num' }, 'Final'),
          h('th', { scope: 'col', class: 'num' }, 'Normative'), h('th', { scope: 'col', class: 'num' }, 'Range'))),
        h('tbody', {}, table.map((info) => {
          const v = final.parameters[info.key] ?? 0;
          return h('tr', { class: v !== info.normative ? 'st-changed' : '', dataset: { key: info.key } },
            h('th', { scope: 'row' }, info.label),
            h('td', { class: 'num' }, parameterValue(v, info)),
            h('td', { class: 'num' }, parameterValue(info.normative, info)),
            h('td', { class: 'num' }, `${parameterValue(info.lower, info)} to ${parameterValue(info.upper, info)}`));
        })),
        h('caption', { class: 'caption-bottom' }, `Sit-to-stand and stand-to-sit ${final.split_sit_stand ? 'tuned separately' : 'tuned together'}.`)),
      h('div', { class: 'report-gauges', id: 'final-gauges' },
        h('h3', {}, 'Fit quality (VAF)'),
        GAUGES.map((g) => gauge(g.label, gaugeValue(final, g))),
        h('p', { class: 'excluded' }, `Excluded tasks: ${excludedList(final)}.`))));
}

/// The calibration step: which of each parameter's HIGH and LOW the patient preferred.
function calibrationSection(data, table) {
  const preferred = data.calibration?.preferred || {};
  const rows = table.filter((info) => preferred[info.key]);
  if (!rows.length) return null;
  const words = { high: 'HIGH', low: 'LOW', neither: 'neither' };
  return h('section', { class: 'report-section keep-whole', id: 'report-calibration' },
    h('h2', {}, 'Calibration: the patient\'s preference'),
    h('table', { class: 'table' },
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Parameter'), h('th', { scope: 'col' }, 'Preferred'), h('th', { scope: 'col' }, 'Notes'))),
      h('tbody', {}, rows.map((info) => {
        const last = [...data.calibration.calibrations].reverse().find((c) => c.parameter === info.key);
        return h('tr', { dataset: { key: info.key } }, h('th', { scope: 'row' }, info.label),
          h('td', {}, words[preferred[info.key]] ?? preferred[info.key]), h('td', {}, last?.notes || '—'));
      }))));
}

function gauge(label, fraction) {
  const pct = Number.isFinite(fraction) ? Math.max(0, Math.min(100, 100 * fraction)) : 0;
  return h('div', { class: 'bar-gauge' },
    h('span', { class: 'bar-gauge-label' }, label),
    h('span', { class: 'bar-gauge-bar', role: 'img', 'aria-label': `${label}: ${percent(fraction)}` },
      h('span', { class: 'bar-gauge-fill', style: { width: `${pct.toFixed(1)}%` } })),
    h('span', { class: 'bar-gauge-value' }, percent(fraction)));
}

function iterationSection(data, table) {
  const its = byRevision(data.iterations);
  const byActivity = data.minutes_per_iteration_by_activity || {};
  const minutes = (v) => (Number.isFinite(v) ? `${v.toFixed(1)} min` : 'none');
  const changes = iterationChanges(table, its);
  return h('section', { class: 'report-section', 'aria-labelledby': 'iterations-title' },
    h('h2', { id: 'iterations-title' }, 'Iterations'),
    h('p', { id: 'iteration-summary' }, iterationSummary(its, data.minutes_per_iteration)),
    its.length ? h('p', { id: 'minutes-by-activity' },
      `Minutes per iteration: walking ${minutes(byActivity.walking)}, sit-stand ${minutes(byActivity.sit_stand)} `,
      h('span', { class: 'muted' }, '(the paper: about 2 min walking, 1 min sit-stand).')) : null,
    its.length ? h('table', { class: 'table', id: 'report-iterations' },
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Rev.'), h('th', { scope: 'col' }, 'Time'),
        h('th', { scope: 'col', class: 'num' }, 'Since previous'), h('th', { scope: 'col' }, 'How'),
        h('th', { scope: 'col' }, 'Changed'),
        h('th', { scope: 'col', class: 'num' }, 'VAF walk knee / ankle'))),
      h('tbody', {}, its.map((it, i) => h('tr', {},
        h('th', { scope: 'row' }, String(it.revision)),
        h('td', { class: 'nowrap' }, formatTimeOfDay(it.created_utc)),
        h('td', { class: 'num' }, Number.isFinite(it.seconds_since_previous) ? duration(it.seconds_since_previous) : '—'),
        h('td', {}, kindText(it)),
        h('td', {}, changes[i].join(', ') || 'nothing'),
        h('td', { class: 'num' }, `${percent(gaugeValue(it.fit, GAUGES[0]))} / ${percent(gaugeValue(it.fit, GAUGES[1]))}`))))) : null);
}

/// The final model against the baseline on the simulated leg (docs/simulation.md), in words.
function virtualLegSection(data) {
  const v = data.virtual_leg;
  if (!v) return null;
  return h('section', { class: 'report-section', 'aria-labelledby': 'virtual-leg-title', id: 'report-virtual-leg' },
    h('h2', { id: 'virtual-leg-title' }, 'Virtual leg: baseline against final tuning'),
    h('ul', {}, v.summary.map((line) => h('li', {}, line))),
    h('p', { class: 'hint' }, `Simulated Open-Source Leg at ${v.user_mass_kg} kg running the exported controller; `
      + 'swing from toe-off to heel strike, stance under the recorded load and 20 % more.'));
}

function exportSection(data) {
  const rows = data.exports || [];
  return h('section', { class: 'report-section', 'aria-labelledby': 'exports-title' },
    h('h2', { id: 'exports-title' }, 'Exports to the leg'),
    rows.length ? h('table', { class: 'table', id: 'report-exports' },
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Time'), h('th', { scope: 'col' }, 'What'),
        h('th', { scope: 'col', class: 'num' }, 'Rev.'), h('th', { scope: 'col' }, 'CRC-32'),
        h('th', { scope: 'col' }, 'Folder'))),
      h('tbody', {}, rows.map((e) => h('tr', {},
        h('td', {}, when(e.created_utc)),
        h('td', {}, e.kind === 'trial' ? 'blinded trial' : 'model'),
        h('td', { class: 'num' }, e.revision ?? '—'),
        h('td', {}, h('code', {}, e.crc32 || '—')),
        h('td', { class: 'path' }, h('code', {}, e.path)))))) : h('p', {}, 'Nothing was exported.'));
}

function assessmentSection(data) {
  const revealed = (data.assessments || []).filter((x) => x.revealed);
  return h('section', { class: 'report-section', 'aria-labelledby': 'assessments-title' },
    h('h2', { id: 'assessments-title' }, 'Blinded comparisons'),
    revealed.length ? revealed.map((x) => h('div', { class: 'keep-whole report-assessment' },
      h('h3', {}, `${x.profile_a} (A) against ${x.profile_b} (B), ${when(x.created_utc)}`),
      summaryTable(x), orderTable(x))) : h('p', {}, 'No blinded comparison was revealed.'));
}

async function drawFigures(state) {
  const { id, data } = state;
  try {
    // The charts draw once uPlot has loaded: wait for it, so the report is whole when it says ready.
    const [baseline, , final] = await Promise.all([
      api.baselinePlots(),
      loadUPlot(),
      api.preview(id, { parameters: data.final.parameters, split_sit_stand: !!data.final.split_sit_stand }),
    ]);
    const base = { ...baselineStyle(), label: 'Baseline', plots: baseline };
    const tuned = { ...tunedStyle(), label: 'Final tuning', plots: final.plots };
    state.figures.before(legendKey([base, tuned]));
    const a = overlayFigures(state.figures, [base, tuned], { className: 'report-chart', legend: false });
    const b = inclineMultiples(state.multiples, base, tuned);
    state.charts = () => { a(); b(); };
  } catch (err) {
    showError(state.status, err);
  }
}
