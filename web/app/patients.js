// Patients: the clinic's list, a new patient (name or initials, body mass, side, notes), and one
// patient's page with the sessions (date, clinician) and the ways into tuning, history, the
// report and the blinded assessment.
import * as api from './endpoints.js';

import { h, fill, field, statusLine, showError, showOk } from './sessions-util.js';
import { link } from './sessions-nav.js';
import { registerView } from './router.js';
import { limitText, massHint } from './text-rules.js';
import { when, todayIso } from './format.js';

registerView({
  path: '/patients',
  title: 'Patients',
  nav: { label: 'Patients', href: '#/patients', order: 5 },
  mount: (section) => { renderPatientList(section); },
});

registerView({
  path: '/patients/:id',
  title: 'Patient',
  mount: (section, params) => { renderPatient(section, params); },
});

const SIDES = [['unspecified', 'Not given'], ['left', 'Left'], ['right', 'Right']];

export async function renderPatientList(root) {
  const status = statusLine('patients-status');
  const tableSlot = h('div', { class: 'st-table-wrap' });
  fill(root, h('div', { class: 'st-view', 'aria-labelledby': 'patients-title' },
    h('h1', { id: 'patients-title' }, 'Patients'),
    h('div', { class: 'st-columns' },
      h('div', { class: 'st-col-main' }, h('h2', {}, 'Clinic list'), tableSlot),
      h('div', { class: 'st-col-side' }, newPatientForm(status), status))));
  await refreshList(tableSlot, status);
}

async function refreshList(slot, status) {
  try {
    const { patients } = await api.listPatients();
    const active = patients.filter((pt) => !pt.archived);
    const archived = patients.filter((pt) => pt.archived);
    fill(slot, active.length ? patientTable(active, 'patient-table')
      : h('p', { class: 'st-empty' }, archived.length ? 'Every patient is archived.' : 'No patients yet. Create the first one with the form.'),
    archived.length ? h('details', { class: 'st-archived', id: 'archived-patients' },
      h('summary', {}, `Archived patients (${archived.length})`),
      patientTable(archived, 'archived-table')) : null);
  } catch (err) {
    showError(status, err);
  }
}

function patientTable(patients, id) {
  return h('table', { class: 'st-table', id },
    h('caption', { class: 'visually-hidden' }, 'Patients of this clinic'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Name'), h('th', { scope: 'col', class: 'st-num' }, 'Body mass'),
      h('th', { scope: 'col' }, 'Side'), h('th', { scope: 'col', class: 'st-num' }, 'Iterations'),
      h('th', { scope: 'col' }, 'Last export'),
      h('th', { scope: 'col' }, h('span', { class: 'visually-hidden' }, 'Actions')))),
    h('tbody', {}, patients.map((pt) => h('tr', { dataset: { patientId: pt.id } },
      h('th', { scope: 'row' }, pt.name),
      h('td', { class: 'st-num' }, `${pt.mass_kg} kg`),
      h('td', {}, sideText(pt.side)),
      h('td', { class: 'st-num' }, String(pt.iterations ?? 0)),
      h('td', {}, pt.last_export ? when(pt.last_export.created_utc) : '—'),
      h('td', {}, link(`/patients/${pt.id}`, 'Open', { 'aria-label': `Open ${pt.name}` }))))));
}

function sideText(side) {
  const found = SIDES.find(([value]) => value === side);
  return found ? found[1] : (side || '—');
}

/// The record's controls (name, body mass, side, notes), empty for a new patient or holding
/// `patient`'s values; the new-patient and the correction forms share them.
function patientControls(patient = null) {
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
  const form = h('form', { class: 'st-card st-form', id: 'new-patient', 'aria-labelledby': 'new-patient-title' },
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

/// Corrects the record (a typo in the mass scales every exported torque): only the fields changed
/// are sent, and a new mass is confirmed first, since the next export changes the leg's torques.
function editPatientForm(patient, status, reload) {
  const { name, mass, side, notes } = patientControls(patient);
  const form = h('form', { class: 'st-card st-form', id: 'edit-patient', 'aria-labelledby': 'edit-patient-title' },
    h('h2', { id: 'edit-patient-title' }, 'Correct the record'),
    field('edit-name', 'Name or initials', name),
    field('edit-mass', 'Body mass (kg)', mass, massHint('A new mass scales every torque of the next export.')),
    field('edit-side', 'Prosthesis side', side),
    field('edit-notes', 'Notes', notes),
    h('button', { type: 'submit' }, 'Save changes'));
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    const body = {};
    if (name.value.trim() !== patient.name) body.name = name.value.trim();
    if (Number(mass.value) !== patient.mass_kg) body.mass_kg = Number(mass.value);
    if (side.value !== patient.side) body.side = side.value;
    if (notes.value !== (patient.notes || '')) body.notes = notes.value;
    if (!Object.keys(body).length) return showOk(status, 'Nothing changed.');
    if (body.mass_kg !== undefined &&
        !confirm(`Change the body mass from ${patient.mass_kg} kg to ${body.mass_kg} kg? The next export scales every torque of the leg to the new mass.`)) return;
    try {
      const updated = await api.updatePatient(patient.id, body);
      await reload();
      showOk(document.getElementById('patient-status'), ['Saved.', ...(updated.warnings || [])].join(' '));
    } catch (err) {
      showError(status, err);
    }
  });
  return form;
}

/// Archiving takes the patient out of the clinic list and keeps every record; it can be undone.
function archiveForm(patient, status, reload) {
  const archiving = !patient.archived;
  const button = h('button', { type: 'button', id: 'archive-patient' }, archiving ? 'Archive patient' : 'Restore patient');
  button.addEventListener('click', async () => {
    if (archiving && !confirm(`Archive ${patient.name}? The records are kept, and the patient leaves the clinic list until restored.`)) return;
    try {
      await api.updatePatient(patient.id, { archived: archiving });
      await reload();
      showOk(document.getElementById('patient-status'), archiving ? 'Archived: every record is kept.' : 'Restored to the clinic list.');
    } catch (err) {
      showError(status, err);
    }
  });
  return h('div', { class: 'st-card' }, h('h2', {}, archiving ? 'Archive' : 'Archived'),
    h('p', { class: 'st-hint' }, archiving ? 'No longer seen? Archive keeps every record out of the clinic list.'
      : `Archived ${when(patient.archived_utc)}; its records are kept.`), button);
}

export async function renderPatient(root, { id }) {
  const status = statusLine('patient-status');
  fill(root, h('p', {}, 'Loading patient…'));
  let patient;
  try {
    patient = await api.getPatient(id);
  } catch (err) {
    fill(root, h('div', { class: 'st-view' }, h('h1', {}, 'Patient'), status));
    showError(status, err);
    return;
  }
  const sessionsSlot = h('div', { class: 'st-table-wrap' });
  fill(root, h('div', { class: 'st-view', 'aria-labelledby': 'patient-title' },
    h('p', { class: 'st-crumbs' }, link('/patients', '← All patients')),
    h('h1', { id: 'patient-title' }, patient.name, patient.archived ? h('span', { class: 'st-tag', id: 'archived-tag', style: { marginLeft: '0.5em' } }, 'archived') : null),
    h('dl', { class: 'st-facts' },
      h('dt', {}, 'Body mass'), h('dd', {}, `${patient.mass_kg} kg`),
      h('dt', {}, 'Side'), h('dd', {}, sideText(patient.side)),
      h('dt', {}, 'Notes'), h('dd', {}, patient.notes || '—'),
      h('dt', {}, 'Iterations'), h('dd', {}, String(patient.iterations ?? 0)),
      h('dt', {}, 'Last export'), h('dd', {}, patient.last_export
        ? `${when(patient.last_export.created_utc)} · CRC-32 ${patient.last_export.crc32}` : 'never')),
    h('nav', { class: 'st-actions', 'aria-label': 'Patient views' },
      link(`/tune/${id}`, 'Tune the leg', { class: 'button primary' }),
      link(`/patients/${id}/history`, 'History and comparison', { class: 'button' }),
      link(`/patients/${id}/assessment`, 'Blinded A/B assessment', { class: 'button' }),
      link(`/patients/${id}/report`, 'Session report', { class: 'button' })),
    h('div', { class: 'st-columns' },
      h('div', { class: 'st-col-main' }, h('h2', {}, 'Sessions'), sessionsSlot),
      h('div', { class: 'st-col-side' }, newSessionForm(id, sessionsSlot, status),
        editPatientForm(patient, status, () => renderPatient(root, { id })),
        archiveForm(patient, status, () => renderPatient(root, { id })), status))));
  await refreshSessions(id, sessionsSlot, status);
}

async function refreshSessions(id, slot, status) {
  try {
    const { sessions } = await api.listSessions(id);
    fill(slot, sessions.length ? sessionTable(sessions)
      : h('p', { class: 'st-empty' }, 'No session recorded yet.'));
  } catch (err) {
    showError(status, err);
  }
}

function sessionTable(sessions) {
  return h('table', { class: 'st-table', id: 'session-table' },
    h('caption', { class: 'visually-hidden' }, 'Sessions of this patient'),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Date'), h('th', { scope: 'col' }, 'Clinician'),
      h('th', { scope: 'col', class: 'st-num' }, 'Iterations'))),
    h('tbody', {}, sessions.map((s) => h('tr', {},
      h('td', {}, s.date), h('td', {}, s.clinician || '—'),
      h('td', { class: 'st-num' }, String(s.iterations ?? 0))))));
}

function newSessionForm(id, slot, status) {
  const date = h('input', { type: 'date', name: 'date', required: true, value: todayIso() });
  const clinician = limitText(h('input', { type: 'text', name: 'clinician', required: true }), 'session.clinician');
  const form = h('form', { class: 'st-card st-form', id: 'new-session', 'aria-labelledby': 'new-session-title' },
    h('h2', { id: 'new-session-title' }, 'Start a session'),
    field('session-date', 'Date', date),
    field('session-clinician', 'Clinician', clinician),
    h('button', { type: 'submit' }, 'Start session'));
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    try {
      await api.createSession(id, { date: date.value, clinician: clinician.value.trim() });
      showOk(status, `Session of ${date.value} started.`);
      clinician.value = '';
      await refreshSessions(id, slot, status);
    } catch (err) {
      showError(status, err);
    }
  });
  return form;
}
