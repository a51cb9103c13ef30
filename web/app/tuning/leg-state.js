// What the leg holds, where the clinician exports (GET /api/patients/{id}/leg): the model on the
// leg (a revision with its checksum, or a blinded trial condition), whether the current revision
// is generated but not on the leg, and the one action that puts it there. The service is the one
// source of this state; every export, generate and trial refreshes it.
import { legState } from '../endpoints.js';
import { h } from '../ui.js';
import { when, whenShort } from '../format.js';

export function crcText(crc) {
  if (typeof crc === 'number') return `0x${crc.toString(16).toUpperCase().padStart(8, '0')}`;
  return String(crc ?? '');
}

const revisionText = (n) => (n ? `revision ${n}` : 'the baseline');

/// What is on the leg, in words: the first line of the panel.
function onLegLine(on) {
  if (!on) return [h('span', { id: 'leg-model' }, 'Nothing on the leg from this screen yet')];
  if (on.kind === 'trial') {
    return [h('span', {}, 'On the leg: '), h('strong', { id: 'leg-model' }, 'a blinded trial condition'),
      h('span', { class: 'muted' }, ` (${on.name}) · ${whenShort(on.exported_utc)}`)];
  }
  return [h('span', { id: 'leg-model' }, `On the leg: ${revisionText(on.revision)} `),
    h('strong', { id: 'export-crc' }, crcText(on.crc32)),
    h('span', { class: 'muted' }, ` · ${whenShort(on.exported_utc)}`)];
}

/// When the leg does not hold the current revision: why, and the button that puts it there.
function notOnLegLine(state, exportCurrent) {
  if (state.current_exported || (!state.on_leg && !state.current_revision)) return null;
  const current = revisionText(state.current_revision);
  const text = state.on_leg?.kind === 'trial'
    ? `The comparison left a trial condition on the leg. Put ${current} back when it is done.`
    : `${current[0].toUpperCase()}${current.slice(1)} is generated but not on the leg.`;
  return h('div', { class: 'leg-pending', id: 'leg-pending' }, h('span', {}, text), ' ',
    h('button', { type: 'button', class: 'link', id: 'leg-put-back', onclick: exportCurrent },
      `Put ${current} on the leg`));
}

/// Renders the leg's state into `container`; `refresh()` asks the service again (the latest
/// answer wins when several are in flight).
export function legStateView(container, patientId, exportCurrent) {
  let asked = 0;
  function render(state) {
    container.replaceChildren(h('div', {}, ...onLegLine(state.on_leg)),
      notOnLegLine(state, exportCurrent) ?? '');
    container.title = state.on_leg ? when(state.on_leg.exported_utc) : '';
    container.dataset.onLeg = state.on_leg?.kind ?? 'none';
    container.dataset.currentExported = String(Boolean(state.current_exported));
  }
  async function refresh() {
    const ticket = ++asked;
    const state = await legState(patientId);
    if (ticket === asked) render(state);
    return state;
  }
  return { refresh, render };
}
