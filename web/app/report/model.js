// What the session report says about the iterations, from the report's records (pure: no DOM).
import { changedKeys } from '../iterations.js';
import { parameterValue, duration } from '../format.js';

/// "3 iterations, 2.5 minutes per iteration on average, 5 min 00 s from the first to the last."
/// (`iterations` oldest first; the average and the span when known).
export function iterationSummary(iterations, minutesPerIteration) {
  const n = iterations.length;
  if (!n) return 'No iteration recorded.';
  const span = (Date.parse(iterations[n - 1].created_utc) - Date.parse(iterations[0].created_utc)) / 1000;
  return [`${n} iteration${n === 1 ? '' : 's'}`,
    Number.isFinite(minutesPerIteration) ? `, ${minutesPerIteration.toFixed(1)} minutes per iteration on average` : '',
    Number.isFinite(span) && n > 1 ? `, ${duration(span)} from the first to the last` : '', '.'].join('');
}

/// What each iteration changed from the one before (the first: from the normative values), as
/// "Label value" in the table's order, e.g. ["Push-off +60 %"].
export function iterationChanges(table, iterations) {
  const normative = Object.fromEntries(table.map((t) => [t.key, t.normative]));
  return iterations.map((it, i) => {
    const keys = changedKeys(table, i > 0 ? iterations[i - 1].parameters : normative, it.parameters);
    return table.filter((t) => keys.includes(t.key)).map((t) => `${t.label} ${parameterValue(it.parameters[t.key], t)}`);
  });
}
