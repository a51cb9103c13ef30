// What the patient screens show, from the records (pure: no DOM): the clinic list split into the
// patients seen and the archived ones, and a prosthesis side in words.

export const SIDES = [['unspecified', 'Not given'], ['left', 'Left'], ['right', 'Right']];

/// The side in words: "Left", "Not given"; an unknown value as it is, "—" for none.
export function sideText(side) {
  const found = SIDES.find(([value]) => value === side);
  return found ? found[1] : (side || '—');
}

/// The clinic list: {active, archived, empty}, `empty` the sentence shown instead of the table of
/// active patients when there is none (null when there is one).
export function clinicList(patients) {
  const active = patients.filter((pt) => !pt.archived);
  const archived = patients.filter((pt) => pt.archived);
  const empty = active.length ? null
    : archived.length ? 'Every patient is archived.' : 'No patients yet. Create the first one with the form.';
  return { active, archived, empty };
}

/// The fields of a correction that differ from the record (trimmed name, mass as a number):
/// the body of PATCH /api/patients/{id}, empty when nothing changed.
export function correction(patient, values) {
  const body = {};
  if (values.name.trim() !== patient.name) body.name = values.name.trim();
  if (Number(values.mass_kg) !== patient.mass_kg) body.mass_kg = Number(values.mass_kg);
  if (values.side !== patient.side) body.side = values.side;
  if (values.notes !== (patient.notes || '')) body.notes = values.notes;
  return body;
}
