// The presets of `GET /api/parameters` as data: a parameter's calibration preset (HIGH or LOW),
// a preset by name, the label of the one the controls show. The tuning screen's picker
// (tuning/preset-picker.js) and the guided session's calibration (session/guide.js) both read them.

/// The calibration preset of parameter `key` at `level` ('high' or 'low'), or undefined.
export function presetOf(presets, key, level) {
  return presets.find((p) => p.parameter === key && p.level === level);
}

/// The preset called `name`, or undefined.
export function presetNamed(presets, name) {
  return presets.find((p) => p.name === name);
}

/// The label of the preset the controls show: the last one applied, while its values stand.
export function presetLabel(presets, applied, sameAsApplied) {
  if (!applied || !sameAsApplied) return null;
  return presetNamed(presets, applied.name)?.label ?? applied.name;
}
