// The figures of the comparison and the report: the same quantities for two or more models
// overlaid (level-ground knee and ankle torque, the swing knee trajectory, sit-to-stand and
// stand-to-sit knee torque), and the ankle torque per incline as small multiples. Drawn with the
// shell's linePlot (uPlot), so axes, units and colours match the tuning screen.
import { linePlot, sharedRange } from './plots.js';
import { h } from './ui.js';
import { styleKey } from './series-styles.js';
import { inclineText } from './format.js';

/** The level-ground task at the impedance speed (the tuned task), else the flattest. */
export function levelTask(plots) {
  const walking = plots.walking || [];
  const atSpeed = walking.filter((t) => t.speed_mps === plots.impedance_speed_mps);
  const pool = atSpeed.length ? atSpeed : walking;
  return pool.reduce((best, t) => (!best || Math.abs(t.incline_deg) < Math.abs(best.incline_deg) ? t : best), null);
}

const FIGURES = [
  { id: 'knee-torque', title: 'Knee torque, level walking', y: 'Torque (N·m/kg)', pick: (p) => levelTask(p)?.knee.torque_Nm_per_kg },
  { id: 'ankle-torque', title: 'Ankle torque, level walking', y: 'Torque (N·m/kg)', pick: (p) => levelTask(p)?.ankle.torque_Nm_per_kg },
  { id: 'swing-knee', title: 'Knee angle reference, level walking', y: 'Knee angle (°)', pick: (p) => levelTask(p)?.knee.swing_reference_deg },
  { id: 'sit-to-stand', title: 'Knee torque, sit-to-stand', y: 'Torque (N·m/kg)', pick: (p) => sitStand(p, 'sit_to_stand') },
  { id: 'stand-to-sit', title: 'Knee torque, stand-to-sit', y: 'Torque (N·m/kg)', pick: (p) => sitStand(p, 'stand_to_sit') },
];

function sitStand(plots, activity) {
  const found = (plots.sit_stand || []).find((s) => s.activity === activity);
  return found ? found.knee.torque_Nm_per_kg : undefined;
}

/** A legend drawn once for a group of figures (the printed report has no live legends), each key
 * drawn as its line is (colour, dash, marker). */
export function legendKey(models) {
  return h('p', { class: 'legend-row' }, models.map((m) => styleKey(m, m.label)));
}

/**
 * models: [{label, plots, colour, dash}] (first is drawn first). Fills `container` with one chart
 * per figure; returns a function destroying the charts.
 */
export function overlayFigures(container, models, { className = 'chart', legend = true } = {}) {
  const charts = [];
  const phase = models[0].plots.phase_pct;
  for (const fig of FIGURES) {
    const series = models.map((m) => ({ ...m, values: fig.pick(m.plots) || [] }));
    if (series.every((s) => !s.values.length)) continue;
    const box = h('div', { class: `plot ${className}-plot` });
    const figure = h('figure', { class: className, dataset: { figure: fig.id } }, h('figcaption', {}, fig.title), box);
    container.append(figure);
    charts.push(linePlot(box, { x: phase, xLabel: 'Cycle (%)', yLabel: fig.y, series, legend }));
  }
  return () => charts.forEach((c) => c.destroy());
}

/** Ankle torque per incline at the impedance speed: baseline against tuned, one small chart per
 * slope, all on one y scale so that the slopes compare at a glance. */
export function inclineMultiples(container, baseline, tuned) {
  const charts = [];
  const tasks = (tuned.plots.walking || []).filter((t) => t.speed_mps === tuned.plots.impedance_speed_mps)
    .sort((a, b) => a.incline_deg - b.incline_deg);
  const baseOf = (task) => (baseline.plots.walking || []).find((t) => t.speed_mps === task.speed_mps && t.incline_deg === task.incline_deg);
  const yRange = sharedRange(tasks.flatMap((t) => [t.ankle.torque_Nm_per_kg, baseOf(t)?.ankle.torque_Nm_per_kg]));
  for (const task of tasks) {
    const base = baseOf(task);
    const box = h('div', { class: 'plot incline-multiple-plot' });
    container.append(h('figure', { class: 'incline-multiple', dataset: { incline: task.incline_deg } },
      h('figcaption', {}, inclineText(task.incline_deg)), box));
    charts.push(linePlot(box, {
      x: tuned.plots.phase_pct, xLabel: 'Cycle (%)', yLabel: 'N·m/kg', compact: true, legend: false, yRange,
      series: [
        { ...baseline, values: base ? base.ankle.torque_Nm_per_kg : [] },
        { ...tuned, values: task.ankle.torque_Nm_per_kg },
      ],
    }));
  }
  return () => charts.forEach((c) => c.destroy());
}
