// The tuning screen's plots, from the plot data of docs/api.md (baseline: GET /api/plots/baseline;
// tuned: the plots of the last preview or generate). Baseline grey and dashed, tuned in colour;
// each incline and each sit-stand motion has its own colour, dash pattern and marker
// (series-styles.js); every axis names its unit. Four panels:
//   commanded torque per task — small multiples over every incline (columns) for ankle and knee
//                               (rows) at one speed: the automatic carry-over made visible;
//   impedance over stance      — stiffness, equilibrium, damping per incline for one joint;
//   swing knee trajectory      — the knee's swing reference per incline;
//   sit-stand knee torque      — sit-to-stand and stand-to-sit.
import { h } from '../ui.js';
import { inclineText } from '../format.js';
import { linePlot, sharedRange } from '../plots.js';
import { baselineStyle, tunedStyle, inclineStyle, motionStyle, styleKey } from '../series-styles.js';

const JOINTS = [
  ['ankle', 'Ankle'],
  ['knee', 'Knee'],
];
const IMPEDANCE = [
  ['stiffness_Nm_per_rad_kg', 'Stiffness', 'N·m/rad/kg'],
  ['equilibrium_deg', 'Equilibrium', 'Angle (°)'],
  ['damping_Nms_per_rad_kg', 'Damping', 'N·m·s/rad/kg'],
];

/// Draws (first call) or updates the plots. `store` keeps the charts between calls.
export function renderPlots(container, store, baseline, tuned, { preview } = {}) {
  if (!baseline || !tuned) return;
  if (!store.built) build(container, store, baseline);
  store.tuned = tuned;
  store.baseline = baseline;
  store.badge.hidden = !preview;
  draw(store);
}

function build(container, store, baseline) {
  const speeds = [...new Set(baseline.walking.map((t) => t.speed_mps))].sort((a, b) => a - b);
  store.speed = baseline.impedance_speed_mps ?? speeds[Math.floor(speeds.length / 2)];
  store.joint = 'knee';
  store.inclines = [...new Set(baseline.walking.map((t) => t.incline_deg))].sort((a, b) => a - b);
  store.charts = {};

  const speedPicker = segmented('Speed', speeds.map((v) => [v, `${v} m/s`]), store.speed, (v) => {
    store.speed = Number(v);
    draw(store);
  }, 'speed');
  const jointPicker = segmented('Joint', JOINTS.map(([k, l]) => [k, l]), store.joint, (v) => {
    store.joint = v;
    draw(store);
  }, 'joint');
  store.badge = h('span', { class: 'badge warn preview-badge', id: 'preview-badge', hidden: true }, 'Preview — not recorded');

  const legend = h('div', { class: 'plot-legend small', 'aria-label': 'Legend', id: 'plots-legend' },
    styleKey(baselineStyle(), 'baseline (untuned)'),
    styleKey(tunedStyle(), 'tuned'),
    h('span', { class: 'legend-sep' }),
    ...store.inclines.map((d, i) => styleKey(inclineStyle(d, i), inclineText(d))));

  // Torque small multiples.
  const torqueGrid = h('div', { class: 'multiples', style: { '--cols': store.inclines.length } });
  for (const [joint, jointLabel] of JOINTS) {
    torqueGrid.append(h('div', { class: 'multiples-row-label' }, h('span', {}, jointLabel)));
    for (const incline of store.inclines) {
      const cell = h('div', { class: 'plot cell', dataset: { joint, incline } });
      torqueGrid.append(cell);
      store.charts[`torque:${joint}:${incline}`] = { cell, joint, incline };
    }
  }
  const torquePanel = h('section', { class: 'plot-panel torque-panel', 'aria-labelledby': 'torque-title' },
    h('header', {}, h('h2', { id: 'torque-title' }, 'Commanded torque per task'),
      h('span', { class: 'hint' }, 'N·m/kg over the gait cycle (%), every trained incline'), speedPicker),
    torqueGrid, unavailableNote('walking'));

  const impedanceRow = h('div', { class: 'impedance-row' });
  for (const [field] of IMPEDANCE) {
    const cell = h('div', { class: 'plot' });
    impedanceRow.append(cell);
    store.charts[`imp:${field}`] = { cell };
  }
  const impedancePanel = h('section', { class: 'plot-panel impedance-panel', 'aria-labelledby': 'imp-title' },
    h('header', {}, h('h2', { id: 'imp-title' }, 'Impedance over stance'), speedNote(baseline.impedance_speed_mps ?? store.speed), jointPicker),
    impedanceRow, unavailableNote('walking'));

  const swingCell = h('div', { class: 'plot' });
  const sitCell = h('div', { class: 'plot' });
  store.charts.swing = { cell: swingCell };
  store.charts.sit = { cell: sitCell };
  const swingPanel = h('section', { class: 'plot-panel swing-panel', 'aria-labelledby': 'swing-title' },
    h('header', {}, h('h2', { id: 'swing-title' }, 'Swing knee angle')), swingCell, unavailableNote('walking'));
  const sitPanel = h('section', { class: 'plot-panel sit-panel', 'aria-labelledby': 'sit-title' },
    h('header', {}, h('h2', { id: 'sit-title' }, 'Sit-stand')), sitCell, unavailableNote('sit-stand'));

  container.replaceChildren(
    h('div', { class: 'plots-head' }, legend, store.badge),
    torquePanel,
    h('div', { class: 'plots-bottom' }, impedancePanel, swingPanel, sitPanel));
  store.built = true;
}

function draw(store) {
  const { baseline, tuned } = store;
  const x = baseline.phase_pct;
  const task = (plots, incline, speed = store.speed) => plots.walking.find((t) => t.incline_deg === incline && t.speed_mps === speed);

  // Torque: one y range per joint across all inclines, so the panels compare at a glance.
  for (const [joint] of JOINTS) {
    const pairs = store.inclines.map((incline) => [incline, task(baseline, incline), task(tuned, incline)]);
    const range = sharedRange(pairs.flatMap(([, b, t]) => [b?.[joint]?.torque_Nm_per_kg, t?.[joint]?.torque_Nm_per_kg]));
    for (const [incline, b, t] of pairs) {
      const entry = store.charts[`torque:${joint}:${incline}`];
      plot(entry, {
        title: `${joint === 'ankle' ? 'Ankle' : 'Knee'} ${inclineText(incline)}`,
        x,
        xRange: [0, 100],
        compact: true,
        legend: false,
        yRange: range,
        series: [
          { ...baselineStyle(), width: 1.5, label: 'baseline', values: b?.[joint]?.torque_Nm_per_kg ?? [] },
          { ...tunedStyle(), label: 'tuned', values: t?.[joint]?.torque_Nm_per_kg ?? [] },
        ],
      });
    }
  }

  // Impedance per incline at the impedance speed, for the chosen joint.
  const impSpeed = baseline.impedance_speed_mps ?? store.speed;
  // Impedance exists in stance only: the x axis ends at the latest toe-off (next 10 %).
  const toeOffs = baseline.walking.map((t) => t.toe_off_pct).filter(Number.isFinite);
  const stanceEnd = toeOffs.length ? Math.min(100, 10 * Math.ceil(Math.max(...toeOffs) / 10)) : 100;
  for (const [field, label, unit] of IMPEDANCE) {
    const series = perIncline(store, (plots, incline) => task(plots, incline, impSpeed)?.[store.joint]?.[field]);
    plot(store.charts[`imp:${field}`], {
      title: `${store.joint === 'ankle' ? 'Ankle' : 'Knee'} ${label.toLowerCase()}`,
      x, xRange: [0, stanceEnd], xLabel: 'Gait cycle (%)', yLabel: unit, legend: false, compact: true, series,
    });
  }

  // Swing knee angle per incline at the chosen speed.
  const swing = perIncline(store, (plots, incline) => task(plots, incline)?.knee?.swing_reference_deg);
  plot(store.charts.swing, { title: `Knee flexion at ${store.speed} m/s`, x, xRange: [0, 100], xLabel: 'Gait cycle (%)', yLabel: 'Flexion (°)', legend: false, compact: true, series: swing });

  // Sit-stand knee torque, both motions.
  const sitSeries = [];
  const motions = ['sit_to_stand', 'stand_to_sit'].map((activity) => [activity, motionStyle(activity)]);
  const motionTorque = (plots, activity) => plots.sit_stand?.find((m) => m.activity === activity)?.knee?.torque_Nm_per_kg;
  for (const [activity, style] of motions) {
    const b = motionTorque(baseline, activity);
    if (b) sitSeries.push({ ...baselineStyle(style.marker), label: `baseline ${style.label}`, values: b });
  }
  for (const [activity, style] of motions) {
    const t = motionTorque(tuned, activity);
    if (t) sitSeries.push({ ...style, label: `tuned ${style.label}`, values: t });
  }
  plot(store.charts.sit, { title: 'Knee torque', x, xRange: [0, 100], xLabel: 'Motion (%)', yLabel: 'N·m/kg', legend: false, compact: true, series: sitSeries });
  if (!store.sitLegend) {
    store.sitLegend = h('div', { class: 'plot-legend small inline', id: 'sit-legend' }, ...motions.map(([, style]) => styleKey(style, style.label)));
    store.charts.sit.cell.before(store.sitLegend);
  }
}

/// The impedance panel's speed, which need not be the torque panel's: on a narrow screen only
/// "at 1 m/s" stays, never hidden.
function speedNote(speed) {
  return h('span', { class: 'hint muted speed-note', id: 'impedance-speed-note' },
    h('span', { class: 'speed-note-extra' }, 'per incline '), `at ${speed} m/s`);
}

/// Shown in place of a panel's plots (by the .plots element's no-walking / no-sit-stand class)
/// when the model does not hold the activity.
function unavailableNote(activity) {
  return h('p', { class: `hint unavailable-note ${activity}-note` }, `Not available: the data set has no ${activity} trials.`);
}

function plot(entry, spec) {
  if (entry.chart) entry.chart.update(spec);
  else entry.chart = linePlot(entry.cell, spec);
}

/// The baseline lines (grey, with each incline's marker hollow) then the tuned lines (in each
/// incline's style) of one quantity; `pick(plots, incline)` finds its values.
function perIncline({ inclines, baseline, tuned }, pick) {
  const series = [];
  inclines.forEach((incline, i) => {
    const b = pick(baseline, incline);
    if (b) series.push({ ...baselineStyle(inclineStyle(incline, i).marker), label: `baseline ${inclineText(incline)}`, values: b });
  });
  inclines.forEach((incline, i) => {
    const t = pick(tuned, incline);
    if (t) series.push({ ...inclineStyle(incline, i), label: `tuned ${inclineText(incline)}`, values: t });
  });
  return series;
}

/// A row of toggle buttons (one pressed), keyboard-reachable, labelled.
function segmented(label, options, value, onChange, id) {
  const group = h('div', { class: 'segmented', role: 'group', 'aria-label': label, id: `seg-${id}` });
  for (const [v, text] of options) {
    const b = h('button', { type: 'button', 'aria-pressed': String(v === value), dataset: { value: String(v) } }, text);
    b.addEventListener('click', () => {
      group.querySelectorAll('button').forEach((x) => x.setAttribute('aria-pressed', String(x === b)));
      onChange(v);
    });
    group.append(b);
  }
  return group;
}
