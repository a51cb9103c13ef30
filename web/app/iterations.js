// What the history, the comparison and the report read from recorded iterations (docs/api.md:
// GET /api/patients/{id}/iterations): the four VAF gauges, excluded tasks in words, and which
// parameters changed.
import { excludedText } from './format.js';

/** The four gauges, in the order the tuning screen shows them. */
export const GAUGES = [
  { task: 'walking', joint: 'knee', label: 'Walking knee' },
  { task: 'walking', joint: 'ankle', label: 'Walking ankle' },
  { task: 'sit_stand', joint: 'knee', label: 'Sit-stand knee' },
  { task: 'sit_stand', joint: 'ankle', label: 'Sit-stand ankle' },
];

/** `fit` is an iteration's fit summary, or any object with `vaf` (generate's answer, the report's final). */
export function gaugeValue(fit, gauge) {
  const v = fit && fit.vaf && fit.vaf[gauge.task];
  return v && Number.isFinite(v[gauge.joint]) ? v[gauge.joint] : NaN;
}

/** Oldest first. */
export function byRevision(iterations) {
  return [...iterations].sort((a, b) => a.revision - b.revision);
}

export function excludedList(fit) {
  const list = (fit && fit.excluded) || [];
  return list.length ? list.map(excludedText).join('; ') : 'none';
}

/** How the iteration came about, in words. */
export function kindText(iteration) {
  if (iteration.kind === 'revert') {
    return iteration.reverted_to === 0 ? 'revert to baseline' : `revert to ${iteration.reverted_to}`;
  }
  if (iteration.kind === 'profile') return `profile ${iteration.profile || ''}`.trim();
  if (iteration.kind === 'preset') return `preset ${iteration.preset_label || iteration.profile || ''}`.trim();
  return 'generate';
}

/** Keys whose value differs between two parameter sets. */
export function changedKeys(table, a, b) {
  return table.filter((info) => Math.abs((a[info.key] ?? 0) - (b[info.key] ?? 0)) > 1e-9).map((i) => i.key);
}
