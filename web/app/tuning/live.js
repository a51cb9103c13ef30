// Live updates from the patient's other screens (SSE), and errors shown where they belong.
import { subscribe, ApiError } from '../api.js';
import { toast, errorText } from '../ui.js';
import * as endpoints from '../endpoints.js';

export const liveMethods = {
  // ---- live updates from other screens
  subscribeToPatient() {
    const t = this;
    const { s, ui, patientId } = this;
    const onChange = async (data) => {
      if (s.inFlight) await s.inFlight.catch(() => {});
      const revision = data?.revision;
      if (revision === undefined || revision <= (s.generated?.revision ?? -1)) return;
      const mine = t.snapshot();
      const wasDirty = !t.sameValues(mine, s.generated?.parameters);
      if (wasDirty) t.staleRevision(mine);
      else t.loadState().then((state) => t.adopt(state, { quiet: false })).catch(t.reportError);
    };
    const close = subscribe(endpoints.patientEventsPath(patientId), {
      open: () => (ui.conn.textContent = '● live', ui.conn.classList.remove('off')),
      error: () => (ui.conn.textContent = '○ reconnecting', ui.conn.classList.add('off')),
      iteration: onChange,
      export: t.refreshLeg,
      calibration: t.refreshGuide,
      assessment: t.refreshGuide,
    });
    return close;
  },

  reportError(error) {
    const t = this;
    const { s, ui } = this;
    if (s.disposed) return;
    const field = String(error?.body?.field || '').replace(/^parameters\./, '');
    if (error instanceof ApiError && ui.rows[field]) t.showRowError(field, errorText(error));
    else toast(errorText(error), 'error');
  },
};
