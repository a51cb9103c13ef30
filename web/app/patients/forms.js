// The patient record's form controls, and the new-patient form: on the patients screen and on
// the tuning screen's patient picker (a fresh database has no patient to tune yet).
import * as api from '../endpoints.js';
import { h, field, showError, showOk } from '../ui.js';
import { limitText, massHint } from '../text-rules.js';
import { SIDES } from './model.js';

/// The record's controls (name, body mass, side, notes), empty for a new patient or holding
/// `patient`'s values; the new-patient and the correction forms share them.
export function patientControls(patient = null) {
  const name = limitText(h('input', { type: 'text', name: 'name', required: true, autocomplete: 'off', value: patient?.name ?? '' }), 'patient.name');
  const mass = h('input', { type: 'number', name: 'mass_kg', required: true, step: '0.1', inputmode: 'decimal', value: patient ? String(patient.mass_kg) : '' });
  const side = h('select', { name: 'side' }, SIDES.map(([v, t]) => h('option', { value: v, selected: v === patient?.side }, t)));
  const notes = limitText(h('textarea', { name: 'notes', rows: 3 }, patient?.notes || ''), 'patient.notes');
  return { name, mass, side, notes };
}

/// The new-patient form; `opened(created)` is where the clinician goes next (the patient's page,
/// or the tuning screen when the form is on the tuning screen's patient picker).
export function newPatientForm(status, opened = (created) => { location.hash = `#/patients/${created.id}`; }) {
  const { name, mass, side, notes } = patientControls();
  const form = h('form', { class: 'panel form', id: 'new-patient', 'aria-labelledby': 'new-patient-title' },
    h('h2', { id: 'new-patient-title' }, 'New patient'),
    field('patient-name', 'Name or initials', name, 'Initials are enough; this stays on this computer.'),
    field('patient-mass', 'Body mass (kg)', mass, massHint('Torques are scaled by it.')),
    field('patient-side', 'Prosthesis side', side),
    field('patient-notes', 'Notes', notes),
    h('button', { type: 'submit', class: 'primary' }, 'Create patient'));
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    try {
      const created = await api.createPatient({
        name: name.value.trim(), mass_kg: Number(mass.value), side: side.value, notes: notes.value,
      });
      showOk(status, `Created ${created.name || name.value}.`);
      opened(created);
    } catch (err) {
      showError(status, err);
      const target = err.body && err.body.field && form.querySelector(`[name="${err.body.field}"]`);
      if (target) target.focus();
    }
  });
  return form;
}
