// The library's text rules, one per free-text field (GET /api/parameters, "text_rules"): each
// input takes the length the service checks, so no limit is typed into the page. maxlength counts
// UTF-16 units, the service characters, so the page is never the looser of the two; control
// characters are the service's to refuse (its answer names the field, the value and the rule).
import { parameters } from './endpoints.js';

let rules = null;

function load() {
  rules ??= parameters().then((p) => p.text_rules || {}).catch(() => ({}));
  return rules;
}

/** `input` with the maxlength of the rule `id` ("patient.name", "profile.notes", …) once known. */
export function limitText(input, id) {
  load().then((r) => {
    if (r[id]) input.maxLength = r[id].max_chars;
  });
  return input;
}
