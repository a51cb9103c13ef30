// The tuning views: #/tune picks a patient (with a minimal new-patient form for a fresh database),
// #/tune/{id} is that patient's tuning screen (tuning/screen.js and the parts beside it).
import { api } from './api.js';
import { registerView, go } from './router.js';
import { h, toast, errorText } from './ui.js';
import { TuningScreen } from './tuning/screen.js';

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
  api
    .get('/api/patients')
    .then(({ patients = [] }) => {
      if (last && patients.some((p) => String(p.id) === last)) return go(`/tune/${last}`);
      if (patients.length === 1) return go(`/tune/${patients[0].id}`);
      box.replaceChildren(
        h('h1', {}, 'Choose a patient to tune'),
        patients.length
          ? h('ul', {}, patients.map((p) => h('li', {}, h('a', { href: `#/tune/${p.id}` }, `${p.name} · ${p.mass_kg} kg`))))
          : h('p', {}, 'No patients yet.'),
        newPatientForm(),
      );
    })
    .catch((error) => box.replaceChildren(h('p', { class: 'notice bad' }, errorText(error))));
}

/// A minimal "new patient" form so the screen works on a fresh database; the patients page has
/// the full record.
function newPatientForm() {
  const name = h('input', { type: 'text', id: 'np-name', required: true, autocomplete: 'off' });
  const mass = h('input', { type: 'number', id: 'np-mass', required: true, min: 20, max: 250, step: 0.5 });
  const side = h('select', { id: 'np-side' }, h('option', { value: 'right' }, 'right'), h('option', { value: 'left' }, 'left'));
  const form = h(
    'form',
    {
      class: 'panel',
      style: { padding: '12px', display: 'grid', gap: '8px', gridTemplateColumns: 'auto 1fr', alignItems: 'center', marginTop: '12px' },
      onsubmit: async (event) => {
        event.preventDefault();
        try {
          const p = await api.post('/api/patients', { name: name.value.trim(), mass_kg: Number(mass.value), side: side.value });
          go(`/tune/${p.id}`);
        } catch (error) {
          toast(errorText(error), 'error');
        }
      },
    },
    h('label', { for: 'np-name' }, 'Name or initials'), name,
    h('label', { for: 'np-mass' }, 'Body mass (kg)'), mass,
    h('label', { for: 'np-side' }, 'Prosthesis side'), side,
    h('span'), h('button', { class: 'primary', type: 'submit' }, 'Add patient and start tuning'),
  );
  return form;
}

// ---------------------------------------------------------------- the tuning screen

function mountTuning(section, patientId) {
  const screen = new TuningScreen(section, patientId);
  return () => screen.dispose();
}
