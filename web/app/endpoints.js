// The one client of docs/api.md: every endpoint the page calls, each path written once, so the
// views read as clinical steps. (api.js does the HTTP: tokens, JSON, errors, events.)
import { request } from './api.js';

const p = (id) => `/api/patients/${encodeURIComponent(id)}`;
const a = (id, aid) => `${p(id)}/assessments/${encodeURIComponent(aid)}`;

let parameterTable = null;
/** The parameter table, presets and rules (`GET /api/parameters`): fixed while the service runs,
 *  so the page reads it once and every screen shares that one answer, frozen so none can change
 *  it for the others. A failed read is not kept: the next call asks again. */
export function parameters() {
  parameterTable ??= request('GET', '/api/parameters').then(deepFreeze, (err) => {
    parameterTable = null;
    throw err;
  });
  return parameterTable;
}

function deepFreeze(value) {
  if (value && typeof value === 'object' && !Object.isFrozen(value)) {
    Object.freeze(value);
    Object.values(value).forEach(deepFreeze);
  }
  return value;
}

export const baselinePlots = () => request('GET', '/api/plots/baseline');
/** The service's state: fitting the baseline, ready, or failed (`GET /api/status`). */
export const status = () => request('GET', '/api/status');
/** The event streams (Server-Sent Events): the service's, and one patient's. */
export const serviceEventsPath = '/api/events';
export const patientEventsPath = (id) => `${p(id)}/events`;

export const listPatients = () => request('GET', '/api/patients');
/** The patient with its tuning state; waits while the service fits the baseline (503). */
export async function getPatient(id, { attempts = 120, waitMs = 500 } = {}) {
  for (let i = 1; ; i += 1) {
    try {
      return await request('GET', p(id));
    } catch (err) {
      if (err.status !== 503 || i >= attempts) throw err;
      await new Promise((resolve) => setTimeout(resolve, waitMs));
    }
  }
}
/** The patient with its tuning state, once the baseline is ready. */
export const patient = (id) => request('GET', p(id));
export const createPatient = (body) => request('POST', '/api/patients', body);
/** Changes the fields given (name, mass_kg, side, notes); the answer carries `warnings`. */
export const updatePatient = (id, body) => request('PATCH', p(id), body);
/** What the leg holds and whether it is the current revision. */
export const legState = (id) => request('GET', `${p(id)}/leg`);

export const listSessions = (id) => request('GET', `${p(id)}/sessions`);
export const createSession = (id, body) => request('POST', `${p(id)}/sessions`, body);

export const listIterations = (id) => request('GET', `${p(id)}/iterations`);
export const generate = (id, body) => request('POST', `${p(id)}/generate`, body);
export const preview = (id, body) => request('POST', `${p(id)}/preview`, body);
/** Makes iteration `toRevision` (0: the baseline) current again, as a new iteration. */
export const revert = (id, toRevision, revision) =>
  request('POST', `${p(id)}/revert`, { to_revision: toRevision, revision });

export const listProfiles = (id) => request('GET', `${p(id)}/profiles`);
export const saveProfile = (id, body) => request('POST', `${p(id)}/profiles`, body);
/** Makes a saved profile (or a preset) current, as a new iteration. */
export const loadProfile = (id, body) => request('POST', `${p(id)}/profiles/load`, body);
export const exportToLeg = (id) => request('POST', `${p(id)}/export`, {});
export const listExports = (id) => request('GET', `${p(id)}/exports`);
/** The calibration step: the HIGH/LOW preference per parameter. */
export const recordCalibration = (id, body) => request('POST', `${p(id)}/calibrations`, body);
export const listCalibrations = (id) => request('GET', `${p(id)}/calibrations`);
/** The generated model on the simulated Open-Source Leg against the baseline. */
export const virtualLeg = (id) => request('POST', `${p(id)}/virtual-leg`, {});
export const report = (id) => request('GET', `${p(id)}/report`);

export const listAssessments = (id) => request('GET', `${p(id)}/assessments`);
export const createAssessment = (id, body) => request('POST', `${p(id)}/assessments`, body);
export const getAssessment = (id, aid) => request('GET', a(id, aid));
/** presentation: 'first' | 'second'. */
export const exportTrial = (id, aid, n, presentation) =>
  request('POST', `${a(id, aid)}/trials/${n}/export`, { presentation });
export const recordTrial = (id, aid, n, body) => request('POST', `${a(id, aid)}/trials/${n}`, body);
export const reveal = (id, aid) => request('POST', `${a(id, aid)}/reveal`, {});
/** Ends an assessment without revealing it; it is kept, marked abandoned. */
export const abandonAssessment = (id, aid) => request('POST', `${a(id, aid)}/abandon`, {});
