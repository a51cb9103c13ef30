// The main tuning screen of one patient (the paper's Clinical Tuning Interface, Fig. 5): one
// TuningScreen holds the state (`s`: what the controls show, what was generated, what is shown),
// the elements (`ui`) and the patient's id; its methods come from the files beside this one, each
// a part of the screen, and are bound to it so they can be passed as callbacks.
import { throttleLatest } from '../api.js';
import { h, errorText } from '../ui.js';
import { stateMethods } from './state.js';
import { controlsMethods } from './controls.js';
import { recordingMethods } from './recording.js';
import { resultsMethods } from './results.js';
import { dialogsMethods } from './dialogs.js';
import { liveMethods } from './live.js';
import * as endpoints from '../endpoints.js';

// At most one preview request in flight, the next at least this long after: a refit takes about a
// millisecond and the round trip a few, so a dragged slider updates the screen ~15 times a second.
const PREVIEW_INTERVAL_MS = 60;

export class TuningScreen {
  constructor(section, patientId) {
    for (const name of Object.keys(TuningScreen.parts)) this[name] = TuningScreen.parts[name].bind(this);
    this.section = section;
    this.patientId = patientId;
    this.s = {
      table: [],          // GET /api/parameters .parameters
      presets: [],
      patient: null,
      values: {},         // what the controls show
      split: false,       // advanced: sit-to-stand and stand-to-sit tuned separately
      generated: null,    // {revision, parameters, result}: the last recorded model
      shown: null,        // the result on screen (a preview or the generated one)
      iterations: 0,
      sessionStart: Date.now(),
      separation: null,   // max |sit_to_stand − stand_to_sit| when the API publishes it
      preset: null,       // {name, values}: the last preset applied to the controls
      disposed: false,
    };
    this.ui = {};
    this.cleanups = [];
    this.preview = this.throttledPreview();
    localStorage.setItem('legtune.lastPatient', String(patientId));
    section.classList.add('tune');
    section.append(h('div', { class: 'tune-loading empty' }, h('h1', {}, 'Opening the tuning session…'),
      h('div', { class: 'progress', 'aria-label': 'Loading' }, h('span', { style: { width: '20%' } })),
      h('p', { class: 'muted', id: 'tune-progress-text' }, 'Loading the data set and fitting the baseline model.')));
    this.open();
  }

  /// A refit of the values on the controls, shown unless a newer change is on its way.
  throttledPreview() {
    const { s, patientId } = this;
    return throttleLatest(async (values) => {
      if (s.disposed) return;
      try {
        const result = await endpoints.preview(patientId, { parameters: values, split_sit_stand: s.split });
        if (s.disposed || !this.sameValues(values, s.values)) return;
        this.show(result, { preview: !this.sameValues(values, s.generated?.parameters) });
      } catch (error) {
        this.reportError(error);
      }
    }, PREVIEW_INTERVAL_MS);
  }

  /// Interactive first: the controls and gauges need only the patient's record; the plots (and
  /// the baseline's VAF ticks) follow as their refits arrive.
  async open() {
    const { s, section, patientId } = this;
    try {
      const [params] = await Promise.all([endpoints.parameters(), this.waitUntilReady()]);
      s.table = params.parameters;
      s.presets = params.presets || [];
      s.separation = params.max_sit_stand_separation_pct ?? null;
      if (s.disposed) return;
      const patient = await endpoints.patient(patientId);
      if (s.disposed) return;
      s.patient = patient;
      this.build();
      this.adopt(this.patientState(patient), { quiet: true });
      this.refreshGuide();
      this.cleanups.push(this.subscribeToPatient());
      performance.mark('legtune-interactive');
      document.documentElement.dataset.tuningReady = 'true';
      await this.loadFigures(patient);
    } catch (error) {
      if (s.disposed) return;
      section.replaceChildren(h('div', { class: 'empty' }, h('h1', {}, 'The tuning session could not open'),
        h('p', { class: 'notice bad' }, errorText(error)), h('p', {}, h('a', { href: '#/tune' }, 'Choose another patient'))));
    }
  }

  dispose() {
    this.s.disposed = true;
    this.preview.cancel();
    this.cleanups.forEach((c) => c());
    document.documentElement.dataset.tuningReady = '';
    document.documentElement.dataset.tuningComplete = '';
  }
}

/// Every part's methods, by name (a name defined twice would be a mistake: checked below).
TuningScreen.parts = {};
for (const part of [stateMethods, controlsMethods, recordingMethods, resultsMethods, dialogsMethods, liveMethods]) {
  for (const [name, fn] of Object.entries(part)) {
    if (name in TuningScreen.parts) throw new Error(`tuning screen: ${name} is defined twice`);
    TuningScreen.parts[name] = fn;
  }
}
