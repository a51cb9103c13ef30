// The tuning views: #/tune picks a patient (with a minimal new-patient form for a fresh database),
// #/tune/{id} is that patient's tuning screen (tuning/screen.js and the parts beside it).
import { listPatients } from '../endpoints.js';
import { registerView, go } from '../router.js';
import { h, fill, errorText, statusLine } from '../ui.js';
import { TuningScreen } from './screen.js';
import { newPatientForm } from '../patients/forms.js';

registerView({
  path: '/tune',
  title: 'Tuning',
  home: 1,
  nav: { label: 'Tuning', href: '#/tune', order: 10 },
  mount: mountPicker,
});

registerView({
  path: '/tune/:id',
  title: 'Tuning',
  mount: (section, params) => mountTuning(section, params.id),
});

// ---------------------------------------------------------------- patient picker

/// The last patient tuned in this browser, or the only one, opens at once; otherwise the picker
/// lists the patients seen, with the new-patient form for a fresh database.
async function mountPicker(section) {
  const status = statusLine('new-patient-status');
  const state = { root: h('div', { class: 'empty' }), status, form: newPatientForm(status, (created) => go(`/tune/${created.id}`)), patients: null, error: null };
  section.append(state.root);
  renderPicker(state);
  try {
    state.patients = ((await listPatients()).patients ?? []).filter((p) => !p.archived);
  } catch (error) {
    state.error = error;
    return renderPicker(state);
  }
  const last = localStorage.getItem('legtune.lastPatient');
  if (last && state.patients.some((p) => String(p.id) === last)) return go(`/tune/${last}`);
  if (state.patients.length === 1) return go(`/tune/${state.patients[0].id}`);
  renderPicker(state);
}

function renderPicker({ root, status, form, patients, error }) {
  if (error) fill(root, h('p', { class: 'notice bad' }, errorText(error)));
  else if (!patients) fill(root, h('h1', {}, 'Tuning'), h('p', {}, 'Loading patients…'));
  else fill(root,
    h('h1', {}, 'Choose a patient to tune'),
    patients.length
      ? h('ul', {}, patients.map((p) => h('li', {}, h('a', { href: `#/tune/${p.id}` }, `${p.name} · ${p.mass_kg} kg`))))
      : h('p', {}, 'No patients yet.'),
    form, status);
}

// ---------------------------------------------------------------- the tuning screen

function mountTuning(section, patientId) {
  const screen = new TuningScreen(section, patientId);
  return () => screen.dispose();
}
