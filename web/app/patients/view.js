// Patients: the clinic's list, a new patient (name or initials, body mass, side, notes), and one
// patient's page with the sessions (date, clinician) and the ways into tuning, history, the
// report and the blinded assessment. Each screen is drawn by one render function from its state
// (renderList, renderPatient); the handlers change the records, read them again and render.
import * as api from '../endpoints.js';

import { h, fill, field, statusLine, showError, showOk, link, readOrShow } from '../ui.js';
import { registerView } from '../router.js';
import { limitText, massHint } from '../text-rules.js';
import { when, todayIso } from '../format.js';
import { sideText, clinicList, correction } from './model.js';
import { patientControls, newPatientForm } from './forms.js';

registerView({
  path: '/patients',
  title: 'Patients',
  nav: { label: 'Patients', href: '#/patients', order: 5 },
  mount: (section) => { loadList(listState(section)); },
});

registerView({
  path: '/patients/:id',
  title: 'Patient',
  mount: (section, params) => { loadPatient(patientState(section, params.id)); },
});

// ---- the clinic list ----------------------------------------------------------------------

/// The list's state: the patients once read (null before), the new-patient form and the status
/// line, both kept across renders (what is typed stays).
function listState(root) {
  const status = statusLine('patients-status');
  return { root, status, form: newPatientForm(status), patients: null };
}

async function loadList(state) {
  renderList(state);
  state.patients = (await readOrShow(state.status, api.listPatients()))?.patients ?? null;
  renderList(state);
}

function renderList(state) {
  const list = state.patients && clinicList(state.patients);
  fill(state.root, h('div', { class: 'page', 'aria-labelledby': 'patients-title' },
    h('h1', { id: 'patients-title' }, 'Patients'),
    h('div', { class: 'columns' },
      h('div', { class: 'col-main' }, h('h2', {}, 'Clinic list'), h('div', { class: 'table-wrap' }, list ? [
        list.empty ? h('p', { class: 'muted' }, list.empty) : patientTable(list.active, 'patient-table'),
        list.archived.length ? h('details', { class: 'archived', id: 'archived-patients' },
          h('summary', {}, `Archived patients (${list.archived.length})`),
          patientTable(list.archived, 'archived-table')) : null] : null)),
      h('div', { class: 'col-side' }, state.form, state.status))));
}

function patientTable(patients, id) {
  return h('table', { class: 'table', id },
    h('caption', { class: 'visually-hidden' }, 'Patients of this clinic'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Name'), h('th', { scope: 'col', class: 'num' }, 'Body mass'),
      h('th', { scope: 'col' }, 'Side'), h('th', { scope: 'col', class: 'num' }, 'Iterations'),
      h('th', { scope: 'col' }, 'Last export'),
      h('th', { scope: 'col' }, h('span', { class: 'visually-hidden' }, 'Actions')))),
    h('tbody', {}, patients.map((pt) => h('tr', { dataset: { patientId: pt.id } },
      h('th', { scope: 'row' }, pt.name),
      h('td', { class: 'num' }, `${pt.mass_kg} kg`),
      h('td', {}, sideText(pt.side)),
      h('td', { class: 'num' }, String(pt.iterations ?? 0)),
      h('td', {}, pt.last_export ? when(pt.last_export.created_utc) : '—'),
      h('td', {}, link(`/patients/${pt.id}`, 'Open', { 'aria-label': `Open ${pt.name}` }))))));
}

/// Corrects the record (a typo in the mass scales every exported torque): only the fields changed
/// are sent, and a new mass is confirmed first, since the next export changes the leg's torques.
function editPatientForm(state) {
  const { patient, status } = state;
  const { name, mass, side, notes } = patientControls(patient);
  const form = h('form', { class: 'panel form', id: 'edit-patient', 'aria-labelledby': 'edit-patient-title' },
    h('h2', { id: 'edit-patient-title' }, 'Correct the record'),
    field('edit-name', 'Name or initials', name),
    field('edit-mass', 'Body mass (kg)', mass, massHint('A new mass scales every torque of the next export.')),
    field('edit-side', 'Prosthesis side', side),
    field('edit-notes', 'Notes', notes),
    h('button', { type: 'submit' }, 'Save changes'));
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    const body = correction(patient, { name: name.value, mass_kg: mass.value, side: side.value, notes: notes.value });
    if (!Object.keys(body).length) return showOk(status, 'Nothing changed.');
    if (body.mass_kg !== undefined &&
        !confirm(`Change the body mass from ${patient.mass_kg} kg to ${body.mass_kg} kg? The next export scales every torque of the leg to the new mass.`)) return;
    try {
      const updated = await api.updatePatient(patient.id, body);
      await loadPatient(state);
      showOk(status, ['Saved.', ...(updated.warnings || [])].join(' '));
    } catch (err) {
      showError(status, err);
    }
  });
  return form;
}

/// Archiving takes the patient out of the clinic list and keeps every record; it can be undone.
function archiveForm(state) {
  const { patient, status } = state;
  const archiving = !patient.archived;
  const button = h('button', { type: 'button', id: 'archive-patient' }, archiving ? 'Archive patient' : 'Restore patient');
  button.addEventListener('click', async () => {
    if (archiving && !confirm(`Archive ${patient.name}? The records are kept, and the patient leaves the clinic list until restored.`)) return;
    try {
      await api.updatePatient(patient.id, { archived: archiving });
      await loadPatient(state);
      showOk(status, archiving ? 'Archived: every record is kept.' : 'Restored to the clinic list.');
    } catch (err) {
      showError(status, err);
    }
  });
  return h('div', { class: 'panel' }, h('h2', {}, archiving ? 'Archive' : 'Archived'),
    h('p', { class: 'hint' }, archiving ? 'No longer seen? Archive keeps every record out of the clinic list.'
      : `Archived ${when(patient.archived_utc)}; its records are kept.`), button);
}

// ---- one patient ---------------------------------------------------------------------------

/// The patient page's state: the record and its sessions once read (null before) and the status
/// line, kept across renders; the forms are made at each read of the record (they hold its values).
function patientState(root, id) {
  return { root, id, status: statusLine('patient-status'), patient: null, sessions: null, forms: [] };
}

async function loadPatient(state) {
  if (!state.patient) fill(state.root, h('p', {}, 'Loading patient…'));
  try {
    state.patient = await api.getPatient(state.id);
  } catch (err) {
    fill(state.root, h('div', { class: 'page' }, h('h1', {}, 'Patient'), state.status));
    showError(state.status, err);
    return;
  }
  state.forms = [newSessionForm(state), editPatientForm(state), archiveForm(state)];
  renderPatient(state);
  await loadSessions(state);
}

async function loadSessions(state) {
  const answer = await readOrShow(state.status, api.listSessions(state.id));
  if (!answer) return;
  state.sessions = answer.sessions;
  renderPatient(state);
}

function renderPatient(state) {
  const { id, patient, sessions } = state;
  fill(state.root, h('div', { class: 'page', 'aria-labelledby': 'patient-title' },
    h('p', { class: 'crumbs' }, link('/patients', '← All patients')),
    h('h1', { id: 'patient-title' }, patient.name, patient.archived ? h('span', { class: 'badge info', id: 'archived-tag', style: { marginLeft: '0.5em' } }, 'archived') : null),
    h('dl', { class: 'st-facts' },
      h('dt', {}, 'Body mass'), h('dd', {}, `${patient.mass_kg} kg`),
      h('dt', {}, 'Side'), h('dd', {}, sideText(patient.side)),
      h('dt', {}, 'Notes'), h('dd', {}, patient.notes || '—'),
      h('dt', {}, 'Iterations'), h('dd', {}, String(patient.iterations ?? 0)),
      h('dt', {}, 'Last export'), h('dd', {}, patient.last_export
        ? `${when(patient.last_export.created_utc)} · CRC-32 ${patient.last_export.crc32}` : 'never')),
    h('nav', { class: 'link-bar', 'aria-label': 'Patient views' },
      link(`/tune/${id}`, 'Tune the leg', { class: 'button primary' }),
      link(`/patients/${id}/history`, 'History and comparison', { class: 'button' }),
      link(`/patients/${id}/assessment`, 'Blinded A/B assessment', { class: 'button' }),
      link(`/patients/${id}/report`, 'Session report', { class: 'button' })),
    h('div', { class: 'columns' },
      h('div', { class: 'col-main' }, h('h2', {}, 'Sessions'), h('div', { class: 'table-wrap' },
        sessions === null ? null
          : sessions.length ? sessionTable(sessions) : h('p', { class: 'muted' }, 'No session recorded yet.'))),
      h('div', { class: 'col-side' }, state.forms, state.status))));
}

function sessionTable(sessions) {
  return h('table', { class: 'table', id: 'session-table' },
    h('caption', { class: 'visually-hidden' }, 'Sessions of this patient'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Date'), h('th', { scope: 'col' }, 'Clinician'),
      h('th', { scope: 'col', class: 'num' }, 'Iterations'))),
    h('tbody', {}, sessions.map((s) => h('tr', {},
      h('td', {}, s.date), h('td', {}, s.clinician || '—'),
      h('td', { class: 'num' }, String(s.iterations ?? 0))))));
}

function newSessionForm(state) {
  const date = h('input', { type: 'date', name: 'date', required: true, value: todayIso() });
  const clinician = limitText(h('input', { type: 'text', name: 'clinician', required: true }), 'session.clinician');
  const form = h('form', { class: 'panel form', id: 'new-session', 'aria-labelledby': 'new-session-title' },
    h('h2', { id: 'new-session-title' }, 'Start a session'),
    field('session-date', 'Date', date),
    field('session-clinician', 'Clinician', clinician),
    h('button', { type: 'submit' }, 'Start session'));
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    try {
      await api.createSession(state.id, { date: date.value, clinician: clinician.value.trim() });
      showOk(state.status, `Session of ${date.value} started.`);
      clinician.value = '';
      await loadSessions(state);
    } catch (err) {
      showError(state.status, err);
    }
  });
  return form;
}
