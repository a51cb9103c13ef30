// The tuning views: #/tune picks a patient (with a minimal new-patient form for a fresh database),
// #/tune/{id} is that patient's tuning screen (tuning/screen.js and the parts beside it).
import { api } from '../api.js';
import { registerView, go } from '../router.js';
import { h, errorText, statusLine } from '../ui.js';
import { TuningScreen } from './screen.js';
import { newPatientForm } from '../patients/view.js';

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

function mountPicker(section) {
  const box = h('div', { class: 'empty' }, h('h1', {}, 'Tuning'), h('p', {}, 'Loading patients…'));
  section.append(box);
  const last = localStorage.getItem('legtune.lastPatient');
  const status = statusLine('new-patient-status');
  api
    .get('/api/patients')
    .then(({ patients: all = [] }) => {
      const patients = all.filter((p) => !p.archived);
      if (last && patients.some((p) => String(p.id) === last)) return go(`/tune/${last}`);
      if (patients.length === 1) return go(`/tune/${patients[0].id}`);
      box.replaceChildren(
        h('h1', {}, 'Choose a patient to tune'),
        patients.length
          ? h('ul', {}, patients.map((p) => h('li', {}, h('a', { href: `#/tune/${p.id}` }, `${p.name} · ${p.mass_kg} kg`))))
          : h('p', {}, 'No patients yet.'),
        newPatientForm(status, (created) => go(`/tune/${created.id}`)), status,
      );
    })
    .catch((error) => box.replaceChildren(h('p', { class: 'notice bad' }, errorText(error))));
}

// ---------------------------------------------------------------- the tuning screen

function mountTuning(section, patientId) {
  const screen = new TuningScreen(section, patientId);
  return () => screen.dispose();
}
