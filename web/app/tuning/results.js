// Showing a result: the VAF gauges, activities the model lacks, warnings and excluded tasks, the
// realized figures and the plots.
import { h } from '../ui.js';
import { renderPlots } from './plots.js';
import { renderRealized, renderRealizedBesideControls } from './realized.js';
import { percent, taskText, excludedText } from '../format.js';

export const resultsMethods = {
  // ---- showing a result (gauges, warnings, plots)
  show(result, { preview: isPreview }) {
    const t = this;
    const { s, ui, section } = this;
    s.shown = result;
    ui.iterations.textContent = String(s.iterations);
    t.renderActivities(result);
    t.renderGauges(result);
    t.renderWarnings(result);
    ui.fitInfo.textContent = t.fitInfo(result, isPreview);
    ui.fitInfo.title = ui.fitInfo.textContent;
    renderRealizedBesideControls(ui.controls, result);
    renderRealized(ui.realized, ui.realizedState, result);
    if (window.uPlot) renderPlots(ui.plots, ui.plotState, s.baselinePlots, result.plots, { preview: isPreview });
    section.classList.toggle('is-preview', !!isPreview);
  },

  fitInfo(result, isPreview) {
    const parts = [];
    if (isPreview) parts.push('Preview');
    if (result.regenerated?.length)
      parts.push(`regenerated ${result.regenerated.join(', ')}${Number.isFinite(result.fit_ms) ? ` in ${result.fit_ms.toFixed(1)} ms` : ''}`);
    return parts.join(' · ');
  },

  /// An activity the data lack: its controls are disabled with the reason and the fix, its
  /// gauges and plot say "not available".
  renderActivities(result) {
    const t = this;
    const { ui } = this;
    const a = t.activities(result);
    const mark = (fieldset, activity, id) => {
      const on = a[activity];
      fieldset.disabled = !on;
      fieldset.classList.toggle('unavailable', !on);
      fieldset.querySelector(`#${id}`)?.remove();
      if (on) return;
      const why = (result.unavailable || []).find((u) => u.activity === activity)?.reason;
      fieldset.append(h('p', { class: 'notice', id }, why ? `Not available: ${why}.` : 'Not available.'));
    };
    mark(ui.walkFieldset, 'walking', 'walking-unavailable');
    mark(ui.sitFieldset, 'sit_stand', 'sit-stand-unavailable');
    ui.plots.classList.toggle('no-sit-stand', !a.sit_stand);
    ui.plots.classList.toggle('no-walking', !a.walking);
  },

  renderGauges(result) {
    const t = this;
    const { s, ui } = this;
    const vaf = result.vaf || {};
    const a = t.activities(result);
    const items = [
      ['walking', 'knee', 'Walking · knee'],
      ['walking', 'ankle', 'Walking · ankle'],
      ['sit_stand', 'knee', 'Sit-stand · knee'],
      ['sit_stand', 'ankle', 'Sit-stand · ankle'],
    ];
    const base = s.baselineFit?.vaf || {};
    ui.gauges.replaceChildren(...items.map(([activity, joint, label]) =>
      a[activity] ? gauge(label, vaf[activity]?.[joint], base[activity]?.[joint], `${activity}-${joint}`)
        : gauge(label, null, null, `${activity}-${joint}`, 'n/a')));
  },

  renderWarnings(result) {
    const { ui } = this;
    const keep = [...ui.warnings.querySelectorAll('.stale')];
    const notes = [];
    const excluded = result.excluded || [];
    if (excluded.length)
      notes.push(h('div', {
        class: 'notice warn', id: 'excluded-warning', role: 'alert',
        title: excluded.map((e) => `${excludedText(e)}: ${e.reason || 'not accepted'}`).join('\n'),
      },
        h('strong', {}, `Excluded ${excluded.length === 1 ? 'task' : 'tasks'}: `), excludedSummary(excluded),
        '. Bridged from the neighbouring tasks. ',
        h('a', { href: '#/help?section=when-a-task-is-excluded' }, 'What this means')));
    for (const w of result.warnings || []) notes.push(h('div', { class: 'notice warn' }, typeof w === 'string' ? w : w.message));
    ui.warnings.replaceChildren(...keep, ...notes);
  },
};

// ---------------------------------------------------------------- pieces

/// A half-circle VAF gauge with the baseline's VAF as a grey tick. No colour bands: there is no
/// fixed good value (the walking VAF includes scatter no model follows), the comparison that
/// means something is against the baseline.
/// `missing` replaces the value's text for an activity the model does not hold.
function gauge(label, fraction, baseline, id, missing) {
  const clamp = (v) => (Number.isFinite(v) ? Math.max(0, Math.min(1, v)) : null);
  const f = clamp(fraction);
  const b = clamp(baseline);
  const r = 26;
  const circumference = Math.PI * r; // half circle
  const arc = f === null ? 0 : f * circumference;
  const at = (v, radius) => {
    const angle = Math.PI * (1 - v);
    return [32 + radius * Math.cos(angle), 32 - radius * Math.sin(angle)].map((n) => n.toFixed(2));
  };
  const tick = b === null ? '' : `<line x1="${at(b, r - 6)[0]}" y1="${at(b, r - 6)[1]}" x2="${at(b, r + 6)[0]}" y2="${at(b, r + 6)[1]}" stroke="var(--baseline)" stroke-width="2.5"/>`;
  const svg = `<svg viewBox="0 0 64 36" width="64" height="36" aria-hidden="true">
    <path d="M6 32 A26 26 0 0 1 58 32" fill="none" stroke="var(--line-soft)" stroke-width="7"/>
    <path d="M6 32 A26 26 0 0 1 58 32" fill="none" stroke="currentColor" stroke-width="7"
      stroke-dasharray="${arc.toFixed(2)} ${circumference.toFixed(2)}"/>${tick}</svg>`;
  const node = h('div', {
    class: `gauge${f === null ? ' none' : ''}`, id: `gauge-${id}`, role: 'meter', 'aria-valuemin': 0, 'aria-valuemax': 100,
    'aria-valuenow': f === null ? 0 : Math.round(1000 * f) / 10,
    'aria-label': `VAF ${label}${missing ? ': not available' : ''}${b === null ? '' : `, baseline ${percent(b)}`}`,
    title: missing ? `${label}: not available (the data set has no trials of this activity)` : undefined,
    dataset: { vaf: f === null ? '' : String(fraction) },
  });
  node.innerHTML = svg;
  node.append(h('div', { class: 'gauge-text' },
    h('div', { class: 'gauge-value num' }, missing ?? (f === null ? '–' : percent(f))),
    h('div', { class: 'gauge-label' }, label),
    b === null ? null : h('div', { class: 'gauge-base num' }, `baseline ${percent(b)}`)));
  return node;
}

/// "ankle −10° decline at 0.8, 1, 1.2 m/s; knee +10° incline at 1.2 m/s": one entry per joint
/// and incline, its speeds together.
function excludedSummary(excluded) {
  const groups = new Map();
  for (const e of excluded) {
    if (typeof e !== 'object' || e.incline_deg === undefined) {
      groups.set(JSON.stringify(e), { text: excludedText(e) });
      continue;
    }
    const key = `${e.joint}|${e.incline_deg}`;
    if (!groups.has(key)) groups.set(key, { joint: e.joint, incline: e.incline_deg, speeds: [] });
    groups.get(key).speeds.push(e.speed_mps);
  }
  return [...groups.values()]
    .map((g) => g.text ?? `${g.joint} ${taskText({ incline_deg: g.incline })} at ${g.speeds.sort((a, b) => a - b).map((v) => v.toFixed(1)).join(', ')} m/s`)
    .join('; ');
}
