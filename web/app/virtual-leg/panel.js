// The tuning screen's "Virtual leg" panel: after each Generate the patient's last generated model
// and the baseline run on the simulated Open-Source Leg (POST /api/patients/{id}/virtual-leg,
// docs/api.md): the realized swing knee angle against the reference, toe clearance, the knee's
// yield at loading, baseline against tuned, and the result in clinical words.
import { virtualLeg } from '../endpoints.js';
import { h, errorText } from '../ui.js';

const SVG = 'http://www.w3.org/2000/svg';

function svg(tag, attributes) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attributes)) node.setAttribute(k, String(v));
  return node;
}

/// Realized (solid) and reference (dashed) swing knee angle, baseline grey, tuned blue.
function swingChart(c) {
  const width = 320, height = 150, pad = 28;
  const all = [...c.baseline_knee_deg, ...c.tuned_knee_deg, ...c.baseline_reference_deg, ...c.tuned_reference_deg];
  const lo = Math.min(0, ...all), hi = Math.max(...all) + 5;
  const x0 = c.phase_pct[0], x1 = c.phase_pct[c.phase_pct.length - 1];
  const x = (p) => pad + ((p - x0) / (x1 - x0 || 1)) * (width - pad - 6);
  const y = (d) => height - pad + 8 - ((d - lo) / (hi - lo)) * (height - pad);
  const chart = svg('svg', { viewBox: `0 0 ${width} ${height}`, class: 'vleg-chart', role: 'img',
    'aria-label': `Swing knee angle, ${c.task}: realized against reference, baseline and tuned` });
  const line = (values, cls) => chart.append(svg('polyline', {
    class: cls, fill: 'none', points: values.map((v, i) => `${x(c.phase_pct[i]).toFixed(1)},${y(v).toFixed(1)}`).join(' ') }));
  line(c.baseline_reference_deg, 'baseline ref');
  line(c.tuned_reference_deg, 'tuned ref');
  line(c.baseline_knee_deg, 'baseline');
  line(c.tuned_knee_deg, 'tuned');
  const label = (text, px, py, anchor = 'start') => {
    const t = svg('text', { x: px, y: py, 'text-anchor': anchor, class: 'axis' });
    t.textContent = text;
    chart.append(t);
  };
  label(`${Math.round(hi)}°`, pad - 4, y(hi) + 4, 'end');
  label(`${Math.round(lo)}°`, pad - 4, y(lo), 'end');
  label(`${Math.round(x0)} %`, x(x0), height - 4);
  label(`${Math.round(x1)} % of stride`, x(x1), height - 4, 'end');
  return chart;
}

const mm = (m) => `${Math.round(1000 * m)} mm`;
const deg = (d) => `${d.toFixed(0)}°`;

function taskRow(b, t) {
  const name = `${b.speed_mps.toFixed(1)} m/s ${b.incline_deg > 0 ? '+' : ''}${b.incline_deg}°`;
  const flags = [...new Set([...t.flags])].map((f) => f.replace(/^(swing|stance)\./, '').replaceAll('_', ' '));
  return h('tr', {},
    h('th', { scope: 'row' }, name),
    h('td', { class: 'num' }, `${deg(b.swing.knee_peak_flexion_deg)} → ${deg(t.swing.knee_peak_flexion_deg)}`,
      h('span', { class: 'muted' }, ` (ref ${deg(t.swing.knee_peak_flexion_reference_deg)})`)),
    h('td', { class: 'num' }, `${mm(b.swing.min_toe_clearance_m)} → ${mm(t.swing.min_toe_clearance_m)}`),
    h('td', { class: 'num' }, `${deg(b.stance.knee_loading_yield_deg)} → ${deg(t.stance.knee_loading_yield_deg)}`),
    h('td', { class: flags.length ? 'warn' : 'muted' }, flags.length ? flags.join(', ') : 'none'));
}

function render(body, r) {
  const rows = r.baseline.tasks.map((b, i) => taskRow(b, r.tuned.tasks[i]));
  body.replaceChildren(
    h('ul', { class: 'vleg-summary' }, ...r.summary.map((s) => h('li', {}, s))),
    r.swing_curves?.phase_pct ? swingChart(r.swing_curves) : '',
    h('table', { class: 'vleg-table small' },
      h('thead', {}, h('tr', {}, h('th', {}, 'Task'), h('th', {}, 'Peak swing flexion'),
        h('th', {}, 'Toe clearance'), h('th', {}, 'Knee yield at loading'), h('th', {}, 'Flags (tuned)'))),
      h('tbody', {}, ...rows)),
    h('div', { class: 'hint num' },
      `Simulated Open-Source Leg, ${r.user_mass_kg} kg, baseline → tuned; ${r.sim_ms.toFixed(0)} ms`));
}

/// The panel and its refresh(base), base = '/api/patients/<id>'. A newer refresh wins. A
/// disclosure in the status row: its summary line is the level-walking sentence, the details open
/// over the plots (the screen does not scroll).
export function createVirtualLegPanel() {
  const line = h('span', { class: 'vleg-line' }, 'Generate a model to see it on the virtual leg.');
  const body = h('div', { class: 'vleg-body small' }, 'Nothing simulated yet.');
  const panel = h('details', { class: 'virtual-leg small', id: 'virtual-leg', 'aria-live': 'polite' },
    h('summary', {}, h('strong', {}, 'Virtual leg: '), line), body);
  let latest = 0;
  async function refresh(patientId) {
    const mine = ++latest;
    body.classList.add('busy');
    try {
      const r = await virtualLeg(patientId);
      if (mine === latest) {
        render(body, r);
        const level = r.summary.find((text) => text.includes('1.0 m/s +0')) ?? r.summary[0] ?? '';
        line.textContent = level.replace(/^[^:]*:\s*/, '');
      }
    } catch (error) {
      if (mine === latest) {
        line.textContent = 'not available';
        body.replaceChildren(h('div', { class: 'error-text' }, `Virtual leg: ${errorText(error)}`));
      }
    } finally {
      if (mine === latest) body.classList.remove('busy');
    }
  }
  return { panel, refresh };
}
