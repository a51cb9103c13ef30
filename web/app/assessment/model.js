// What the blinded assessment screen shows, from its records (pure: no DOM): the profiles that can
// be compared, where the trials stand, and where each presentation of a trial stands.

/// The profiles to pick A and B from: saved profiles first, then the presets whose name no saved
/// profile takes (a saved name wins, as the service resolves names); A defaults to the baseline,
/// B to the last saved profile (or the next choice when that is the baseline).
export function profileChoices(profiles, presets) {
  const saved = new Set(profiles.map((pr) => pr.name));
  const names = [...profiles.map((pr) => ({ name: pr.name, text: `${pr.name} (saved profile)` })),
    ...presets.filter((pr) => !saved.has(pr.name)).map((pr) => ({ name: pr.name, text: `${pr.name} (preset)` }))];
  const tuned = profiles.length ? profiles[profiles.length - 1].name : names[0] && names[0].name;
  return { names, a: 'baseline', b: tuned === 'baseline' && names[1] ? names[1].name : tuned };
}

/// Where the trials stand: the next trial to record (undefined when all are), how many are done.
export function trialProgress(assessment) {
  return {
    next: assessment.trials.find((t) => !t.recorded_utc),
    done: assessment.trials.filter((t) => t.recorded_utc).length,
    total: assessment.trials.length,
  };
}

export const PRESENTATIONS = ['first', 'second'];

/// Whether each presentation of the trial has been on the leg (the service's record).
export const presented = (trial) => PRESENTATIONS.every((word) => trial[word]?.exported_utc);

/// Where presentation `word` of a trial stands: 'not yet' on the leg, 'now' on it, or 'tried'.
/// Only the presentation exported last is on the leg: `latest`, the one exported from this page,
/// else the later of the two export times.
export function legStanding(trial, word, latest) {
  const at = trial[word]?.exported_utc;
  if (!at) return 'not yet';
  const other = trial[word === 'first' ? 'second' : 'first']?.exported_utc || '';
  return latest === word || (!latest && at >= other) ? 'now' : 'tried';
}
