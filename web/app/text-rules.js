// The library's rules for what a clinician types (GET /api/parameters): one text rule per
// free-text field ("text_rules") and the patient's mass bounds ("patient_mass_kg"). Each text
// input takes the length the service checks, and the mass hint says its bounds, so no limit is
// typed into the page. maxlength counts UTF-16 units, the service characters, so the page is
// never the looser of the two; control characters are the service's to refuse (its answer names
// the field, the value and the rule).
import { parameters } from './endpoints.js';

/// The table (read once per page by endpoints.js), or nothing if it cannot be read: the inputs
/// then keep no limit and the service still checks every one.
const load = () => parameters().catch(() => ({}));

/** `input` with the maxlength of the rule `id` ("patient.name", "profile.notes", …) once known. */
export function limitText(input, id) {
  load().then((p) => {
    const rule = p.text_rules?.[id];
    if (rule) input.maxLength = rule.max_chars;
  });
  return input;
}

/** A body-mass field's hint: `text`, then the controller's bounds once known ("… 20 to 250
 *  kg."). The bounds are said, not enforced by the browser: the service refuses a mass outside
 *  them with a sentence naming the bounds and the value entered. */
export function massHint(text) {
  const hint = document.createElement('span');
  hint.textContent = text;
  load().then((p) => {
    const bounds = p.patient_mass_kg;
    if (bounds) hint.textContent = `${text} ${bounds.lower} to ${bounds.upper} kg.`;
  });
  return hint;
}
