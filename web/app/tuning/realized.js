// What the leg will get: beside the request, each parameter's realized change measured on the model
// the leg will run (the `realized` of a generate / preview response, docs/api.md), every task's
// push-off change, the trajectories left out of each task's fit, and the knee's torque response to
// a 5° deviation from the mean trajectory (baseline grey, tuned in colour), which is what the
// stiffness parameter changes and the torque along the mean trajectory cannot show.
import { h } from '../ui.js';
import { taskText, signed } from '../format.js';
import { linePlot, baselineColour, tunedColour } from '../plots.js';

/// The realized figure shown beside each parameter's control, by parameter key: {text, moved}
/// (moved: some realized figure is at least 0.05 away from zero).
export function realizedByParameter(realized) {
  const level = realized?.level;
  const out = {};
  const entry = (values, text) => ({ text, moved: values.some((v) => Number.isFinite(v) && Math.abs(v) >= 0.05) });
  if (level) {
    out.push_off_pct = entry([level.push_off_pct], `${signed(level.push_off_pct, '%', 1)} peak at level`);
    const k = level.knee_stiffness_pct_at_stance_pct || {};
    out.stance_flexion_resistance_pct = entry([k['0'], k['10'], k['20'], k['30']],
      `K ${['0', '10', '20', '30'].map((at) => signed(k[at], '', 1)).join(' / ')} % at 0/10/20/30 % stance`);
    out.swing_knee_flexion_deg = entry([level.swing_peak_flexion_change_deg],
      `${signed(level.swing_peak_flexion_change_deg, 'deg', 1)} peak at level`);
  }
  for (const [key, d] of [['sit_to_stand_pct', realized?.sit_to_stand], ['stand_to_sit_pct', realized?.stand_to_sit]])
    if (d) {
      // How it is made: the largest K change and equilibrium shift along the motion.
      const how = Number.isFinite(d.knee_stiffness_change_pct)
        ? ` (K changed ≤ ${d.knee_stiffness_change_pct.toFixed(1)} %, resting angle ≤ ${d.knee_equilibrium_change_deg.toFixed(1)}°)`
        : '';
      out[key] = entry([d.peak_knee_torque_pct], `${signed(d.peak_knee_torque_pct, '%', 1)} peak${how}`);
    }
  return out;
}

/// Writes the realized figures into the `[data-realized="key"]` slots beside the controls, where
/// something was realized (a moved parameter, or one that moved with another).
export function renderRealizedBesideControls(root, result) {
  const entries = realizedByParameter(result?.realized);
  for (const slot of root.querySelectorAll('[data-realized]')) {
    const e = entries[slot.dataset.realized];
    slot.textContent = e?.moved ? `Realized: ${e.text}` : '';
    slot.title = 'Measured on the model the leg will run, along the mean trajectory, against the baseline';
  }
}

/// The "what the leg will get" panel: per-task push-off, left-out trajectories, deviation response.
export function renderRealized(container, store, result) {
  const realized = result?.realized;
  if (!realized) {
    container.replaceChildren();
    store.chart?.destroy?.();
    store.chart = null;
    return;
  }
  const rows = (realized.walking || []).map((w) =>
    h('tr', {}, h('td', {}, taskText(w)), h('td', { class: 'num' }, signed(w.push_off_pct, '%', 1))));
  const leftOut = (result.left_out_trajectories || []).map((t) =>
    h('li', {}, `${t.joint} ${taskText(t)}: ${t.left_out.map((e) => e.subject).join(', ')} left out ` +
      `(${t.trajectories_kept} of ${t.trajectories_total} kept)`));
  if (!store.plot) {
    store.chartBox = h('div', { class: 'realized-chart' });
    store.plot = h('div', { class: 'realized-plot', id: 'deviation-response-plot' },
      h('div', {
        class: 'hint realized-caption',
        title: 'The knee torque change if the knee bends 5° more than on the mean trajectory, over stance at level ground (N·m/kg against the gait cycle %): what stance flexion resistance changes',
      }, 'Knee, 5° more bend (N·m/kg): ',
        h('span', { class: 'realized-key-baseline' }, 'baseline'), ' / ', h('span', { class: 'realized-key-tuned' }, 'tuned')),
      store.chartBox);
  }
  container.replaceChildren(
    h('details', { class: 'realized-tasks' },
      h('summary', {}, 'Push-off per task'),
      h('table', { class: 'small num', id: 'realized-push-off' }, h('tbody', {}, ...rows))),
    h('div', { class: leftOut.length ? 'notice warn' : 'hint', id: 'left-out-trajectories' },
      leftOut.length ? h('strong', {}, 'Left out of the fit: ') : 'No trajectory left out of any fit.',
      leftOut.length ? h('ul', {}, ...leftOut) : null),
    store.plot);
  drawDeviation(store, realized.knee_deviation_response);
}

function drawDeviation(store, d) {
  if (!d || !d.phase_pct?.length) return;
  const spec = {
    x: d.phase_pct,
    legend: false,
    series: [
      { label: 'baseline', values: d.baseline_Nm_kg, colour: baselineColour(), dash: [4, 3] },
      { label: 'tuned', values: d.tuned_Nm_kg, colour: tunedColour() },
    ],
    compact: true,
  };
  if (store.chart) store.chart.update(spec);
  else store.chart = linePlot(store.chartBox, spec);
}
