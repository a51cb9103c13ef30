// What the history screen shows, from the recorded iterations (pure: no DOM): each row's changes
// from the iteration before, the table's caption, and the comparison of two iterations.
import { GAUGES, gaugeValue, changedKeys, excludedList } from '../iterations.js';
import { duration } from '../format.js';

/// The history table's rows, oldest first: each iteration, the keys it changed from the one
/// before (none for the first), and whether it is the latest (the current one).
export function historyRows(table, iterations) {
  const latest = iterations.at(-1)?.revision;
  return iterations.map((it, i) => ({
    iteration: it,
    current: it.revision === latest,
    changed: new Set(i > 0 ? changedKeys(table, iterations[i - 1].parameters, it.parameters) : []),
  }));
}

/// "3 iterations, oldest first; 2.5 minutes per iteration on average." (the average when known).
export function historyCaption(count, minutesPerIteration) {
  return `${count} iteration${count > 1 ? 's' : ''}, oldest first` +
    (Number.isFinite(minutesPerIteration) ? `; ${minutesPerIteration.toFixed(1)} minutes per iteration on average.` : '.');
}

/// Iteration A against B: every parameter ({info, a, b, changed}), every gauge ({gauge, a, b},
/// fractions), the excluded tasks of each in words, and the summary sentence (what changed, how
/// far apart they were recorded).
export function comparison(table, A, B) {
  const changed = new Set(changedKeys(table, A.parameters, B.parameters));
  const parameters = table.map((info) => ({
    info, a: A.parameters[info.key] ?? 0, b: B.parameters[info.key] ?? 0, changed: changed.has(info.key),
  }));
  const gauges = GAUGES.map((gauge) => ({ gauge, a: gaugeValue(A.fit, gauge), b: gaugeValue(B.fit, gauge) }));
  const gap = (Date.parse(B.created_utc) - Date.parse(A.created_utc)) / 1000;
  const names = parameters.filter((p) => p.changed).map((p) => p.info.label);
  const summary = (names.length ? `Changed: ${names.join(', ')}.` : 'The parameters are the same.') +
    (Number.isFinite(gap) ? ` Recorded ${duration(Math.abs(gap))} apart.` : '');
  return { parameters, gauges, excluded: { a: excludedList(A.fit), b: excludedList(B.fit) }, summary };
}
