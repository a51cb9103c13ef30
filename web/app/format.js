// One formatting of every value a screen or the report shows: parameter values at their step,
// signed values with units, percentages, durations, times and dates, stopwatch statistics. Every
// screen imports its words for a number from here, so the same value reads the same everywhere.

/// Digits after the decimal point that show a multiple of `step` exactly (0.5 → 1, 1 → 0).
export function stepDigits(step) {
  if (!Number.isFinite(step) || step <= 0) return 1;
  let digits = 0;
  while (digits < 6 && Math.abs(Math.round(step * 10 ** digits) - step * 10 ** digits) > 1e-9) digits += 1;
  return digits;
}

/// `value` rounded to the nearest multiple of the parameter's step, halves away from zero: the
/// value the service records for it (the library's snap_to_step). Out-of-bounds values are kept,
/// for the bounds check to name as entered.
export function snapToStep(value, info) {
  const v = Number(value);
  if (!Number.isFinite(v) || v < info.lower || v > info.upper || !(info.step > 0)) return v;
  return Math.sign(v) * Math.round(Math.abs(v) / info.step) * info.step;
}

/// A parameter's value as an input box holds it: "12.5", "-5", "0".
export function parameterNumber(value, info) {
  return trimZeros(Math.abs(Number(value)).toFixed(stepDigits(info.step)), Number(value) < 0 ? '-' : '');
}

/// A parameter's value in words, at its step: "+12.5 %", "−5°", "0 %".
export function parameterValue(value, info) {
  return signed(value, info.unit, stepDigits(info.step), true);
}

function trimZeros(text, sign) {
  const t = text.includes('.') ? text.replace(/0+$/, '').replace(/\.$/, '') : text;
  return t === '0' ? '0' : `${sign}${t}`;
}

/// An incline as a clinician reads it: "level", "+5°", "−10°".
export function inclineText(deg) {
  return deg === 0 ? 'level' : `${deg > 0 ? '+' : '−'}${Math.abs(deg)}°`;
}

/// An incline in words: "level", "+10° incline", "−10° decline".
export function slopeText(deg) {
  return deg === 0 ? 'level' : `${inclineText(deg)} ${deg > 0 ? 'incline' : 'decline'}`;
}

/// A walking task: "+10° incline at 1.2 m/s", "level at 1.0 m/s"; the slope alone without a speed.
export function taskText(task) {
  if (!task || typeof task !== 'object') return String(task);
  const slope = slopeText(Number(task.incline_deg));
  return task.speed_mps === undefined ? slope : `${slope} at ${Number(task.speed_mps).toFixed(1)} m/s`;
}

/// A task left out of the fit: "knee +10° incline at 1.2 m/s" (a service note as it is).
export function excludedText(entry) {
  if (typeof entry === 'string') return entry;
  return [entry.joint, entry.incline_deg !== undefined ? taskText(entry) : null].filter(Boolean).join(' ') || JSON.stringify(entry);
}

/// Unit text as a clinician reads it.
/// What a change of parameter `info` re-solves, from the table's `dirties` (" Regenerates the knee
/// stance model."), with its leading space; empty when the table does not say.
export function regeneratesText(info) {
  const pieces = info?.dirties || [];
  if (!pieces.length) return '';
  const names = pieces.length > 1 ? `${pieces.slice(0, -1).join(', ')} and ${pieces.at(-1)}` : pieces[0];
  return ` Regenerates the ${names} model${pieces.length > 1 ? 's' : ''}.`;
}

export function unitText(unit) {
  return unit === 'deg' ? '°' : unit;
}

/// A signed value with its unit: "+25 %", "−5°", "0 %", "+1.5" without a unit; zero (and what
/// rounds to it) has no sign; "–" when there is no number. `trim` drops trailing zeros ("+5 %"
/// for 5.0 at one digit, as a parameter's value reads).
export function signed(value, unit = '', digits = 0, trim = false) {
  const v = Number(value);
  if (!Number.isFinite(v)) return '–';
  const fixed = Math.abs(v).toFixed(digits);
  const text = trim ? trimZeros(fixed, '') : fixed;
  const sign = text === '0' || Number(fixed) === 0 ? '' : v > 0 ? '+' : '−';
  const u = unitText(unit);
  return `${sign}${text}${u === '°' ? '°' : u ? ` ${u}` : ''}`;
}

export function percent(fraction, digits = 1) {
  return Number.isFinite(fraction) ? `${(100 * fraction).toFixed(digits)} %` : '–';
}

/// "3 min 05 s", "42 s".
export function duration(seconds) {
  const s = Math.max(0, Math.round(seconds));
  const m = Math.floor(s / 60);
  const rest = String(s % 60).padStart(2, '0');
  return m ? `${m} min ${rest} s` : `${s} s`;
}

/// Elapsed time that cannot be read as a time of day: "45 s", "3 min 05 s", "1 h 02 min".
export function clock(seconds) {
  const s = Math.max(0, Math.floor(seconds));
  if (s < 3600) return duration(s);
  const mm = String(Math.floor((s % 3600) / 60)).padStart(2, '0');
  return `${Math.floor(s / 3600)} h ${mm} min`;
}

/// "14 Dec 2026, 23:59" in the viewer's locale and time zone.
export function when(isoUtc) {
  const d = new Date(isoUtc);
  if (Number.isNaN(d.getTime())) return isoUtc || '';
  return d.toLocaleString(undefined, { dateStyle: 'medium', timeStyle: 'short' });
}

/// "00:48" today, else "14 Dec, 23:59": short enough for a status line.
export function whenShort(isoUtc) {
  const d = new Date(isoUtc);
  if (Number.isNaN(d.getTime())) return isoUtc || '';
  const time = d.toLocaleTimeString(undefined, { hour: '2-digit', minute: '2-digit', hour12: false });
  if (d.toDateString() === new Date().toDateString()) return `today ${time}`;
  return `${d.toLocaleDateString(undefined, { day: 'numeric', month: 'short' })}, ${time}`;
}

// ---- time ----------------------------------------------------------------------------------

export function formatTimeOfDay(iso) {
  if (!iso) return '—';
  const d = new Date(iso);
  if (Number.isNaN(d.getTime())) return String(iso);
  return d.toLocaleTimeString(undefined, { hour: '2-digit', minute: '2-digit', second: '2-digit' });
}

/** Stopwatch seconds → "12.34 s". */
export function formatSeconds(seconds, digits = 2) {
  if (seconds === null || seconds === undefined || !Number.isFinite(seconds)) return '—';
  return `${seconds.toFixed(digits)} s`;
}

export function todayIso() {
  const d = new Date();
  const pad = (n) => String(n).padStart(2, '0');
  return `${d.getFullYear()}-${pad(d.getMonth() + 1)}-${pad(d.getDate())}`;
}

// ---- statistics ----------------------------------------------------------------------------

/** The service's {n, mean, sd} (sd: sample standard deviation, null below two values) as
 *  "15.75 ± 0.49 s (n = 3)"; "—" when nothing was measured. */
export function formatStats(stats, unit = 's', digits = 2) {
  if (!stats || !stats.n) return '—';
  const sd = Number.isFinite(stats.sd) ? ` ± ${stats.sd.toFixed(digits)}` : '';
  return `${stats.mean.toFixed(digits)}${sd} ${unit} (n = ${stats.n})`;
}
