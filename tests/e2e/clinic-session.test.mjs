// What the leg holds, on the tuning screen: "Try on the leg" generates and exports in one action,
// the screen says when the current revision is generated but not on the leg, and after a blinded
// trial put a condition on the leg it says so and puts the tuned model back in one click. Each
// state is checked against the service's record and the package on disk.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { crc32 } from 'node:zlib';
import { skipUnlessRunnable, startServer, launchBrowser, openPage } from './lib.mjs';

skipUnlessRunnable();

let server;
let browser;
let patient;
let page;

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  patient = (await server.api('POST', '/api/patients', { name: 'Leg', mass_kg: 80, side: 'left' })).body;
  page = await openPage(browser, server);
  await page.goto(`${server.url}/#/tune/${patient.id}`);
  await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

const leg = () => server.api('GET', `/api/patients/${patient.id}/leg`).then((r) => r.body);
const info = () => page.locator('#export-info');

/// The CRC-32 of the model file in the patient's package directory, computed here.
function crcOnDisk() {
  const dir = join(server.exportDir, `patient-${patient.id}`);
  const manifest = JSON.parse(readFileSync(join(dir, 'manifest.json'), 'utf8'));
  const model = readFileSync(join(dir, manifest.files.model));
  const value = crc32(Buffer.concat([model.subarray(0, 12), model.subarray(16)]));
  return `0x${value.toString(16).toUpperCase().padStart(8, '0')}`;
}

test('Try on the leg generates the values shown and puts them on the leg', async () => {
  assert.equal(await info().getAttribute('data-on-leg'), 'none');
  await page.locator('#p-push_off_pct').focus();
  // The slider steps at the parameter's resolution, 0.5 %: six presses are +3 %.
  for (let i = 0; i < 6; i++) await page.keyboard.press('ArrowRight');
  await page.waitForSelector('section.is-preview, .is-preview');
  await page.click('#try-on-leg');
  await page.waitForSelector('#export-info[data-current-exported="true"]');
  const state = await leg();
  assert.equal(state.on_leg.kind, 'revision');
  assert.equal(state.on_leg.revision, 1);
  assert.equal(state.current_exported, true);
  assert.equal(await page.locator('#export-crc').textContent(), crcOnDisk());
  assert.equal(state.on_leg.crc32, crcOnDisk());
  const { iterations } = (await server.api('GET', `/api/patients/${patient.id}/iterations`)).body;
  assert.equal(iterations.length, 1, 'one action, one recorded iteration');
  assert.equal(iterations[0].parameters.push_off_pct, 3);
});

test('a generated revision that is not exported is said to be off the leg', async () => {
  await page.locator('#p-push_off_pct').focus();
  await page.keyboard.press('ArrowRight');
  await page.click('#generate');
  await page.waitForSelector('#export-info[data-current-exported="false"] #leg-pending');
  assert.match(await page.locator('#leg-pending').textContent(), /Revision 2 is generated but not on the leg/);
  assert.match(await info().textContent(), /On the leg: revision 1/);
  assert.equal((await leg()).current_exported, false);
});

test('after a blinded trial the screen says a trial condition is on the leg and puts the tuned model back', async () => {
  const created = await server.api('POST', `/api/patients/${patient.id}/assessments`,
    { profile_a: 'baseline', profile_b: 'push-off-high', trials: 1 });
  assert.equal(created.status, 201, JSON.stringify(created.body));
  const exported = await server.api('POST', `/api/patients/${patient.id}/assessments/${created.body.id}/trials/1/export`,
    { presentation: 'first' });
  assert.equal(exported.status, 200, JSON.stringify(exported.body));
  // The page learns of the trial export from the patient's event stream, not from a reload.
  await page.waitForSelector('#export-info[data-on-leg="trial"]');
  assert.match(await info().textContent(), /a blinded trial condition \(trial-1-first\)/);
  assert.equal(await page.locator('#export-crc').count(), 0, 'no checksum while blinded');
  assert.match(await page.locator('#leg-pending').textContent(), /Put revision 2 back/);
  await page.click('#leg-put-back');
  await page.waitForSelector('#export-info[data-on-leg="revision"][data-current-exported="true"]');
  const state = await leg();
  assert.equal(state.on_leg.revision, 2);
  assert.equal(state.on_leg.crc32, crcOnDisk());
  assert.deepEqual(page.errors, []);
});

test('presets are named buttons: the keyboard moves without applying, a click applies and marks one, Generate records it as that preset', async () => {
  const { body: table } = await server.api('GET', '/api/parameters');
  const high = table.presets.find((p) => p.name === 'push-off-high');
  await page.click('#preset');
  await page.waitForSelector('dialog.preset-dialog');
  const before = await page.locator('#p-push_off_pct-num').inputValue();
  for (const key of ['ArrowDown', 'ArrowRight', 'Tab', 'p']) await page.keyboard.press(key);
  assert.equal(await page.locator('#p-push_off_pct-num').inputValue(), before, 'moving through the presets applies none');
  assert.equal(await page.locator('[data-preset="push-off-high"]').textContent(), 'HIGH');
  await page.click('[data-preset="push-off-high"]');
  await page.waitForSelector('dialog.preset-dialog', { state: 'detached' });
  assert.equal(Number(await page.locator('#p-push_off_pct-num').inputValue()), high.values.push_off_pct);
  assert.equal(await page.locator('#preset').textContent(), high.label);
  await page.click('#preset');
  assert.equal(await page.locator('[data-preset="push-off-high"]').getAttribute('aria-pressed'), 'true');
  await page.keyboard.press('Escape');
  // The leg already holds the current revision here: wait for this click's own export.
  const exported = page.waitForResponse((r) => r.url().endsWith(`/api/patients/${patient.id}/export`));
  await page.click('#try-on-leg');
  await exported;
  await page.waitForSelector('#export-info[data-current-exported="true"]');
  const { iterations } = (await server.api('GET', `/api/patients/${patient.id}/iterations`)).body;
  const last = iterations.at(-1);
  assert.equal(last.kind, 'preset');
  assert.equal(last.profile, 'push-off-high');
  assert.equal(last.preset_label, high.label);
  // A value moved after the preset: no longer that preset, recorded as a plain generate.
  await page.locator('#p-push_off_pct').focus();
  await page.keyboard.press('ArrowLeft');
  assert.equal(await page.locator('#preset').textContent(), 'Choose a preset…');
  assert.deepEqual(page.errors, []);
});

test('notices never stack over the plots, and "the service does not answer" goes when it answers', async () => {
  const shown = await page.evaluate(async () => {
    const ui = await import('/ui.js');
    document.querySelectorAll('#toasts .toast').forEach((t) => t.remove());
    for (let i = 0; i < 9; i++) ui.toast(`notice ${i}`, 'info', 60000);
    ui.toast('notice 8', 'info', 60000); // the same message again is still one notice
    return [...document.querySelectorAll('#toasts .toast')].map((t) => t.dataset.text);
  });
  assert.deepEqual(shown, ['notice 6', 'notice 7', 'notice 8']);
  const left = await page.evaluate(async () => {
    const ui = await import('/ui.js');
    const { api } = await import('/api.js');
    ui.toast(ui.errorText(new TypeError('Failed to fetch')), 'error');
    const before = document.querySelectorAll('#toasts .toast[data-connection]').length;
    await api.get('/api/health');
    return { before, after: document.querySelectorAll('#toasts .toast[data-connection]').length };
  });
  assert.deepEqual(left, { before: 1, after: 0 });
});

test('the patient record shows its notes and can be corrected; a new mass is confirmed and warned', async () => {
  await server.api('PATCH', `/api/patients/${patient.id}`, { notes: 'new socket, liner 3 mm' });
  await page.goto(`${server.url}/#/patients/${patient.id}`);
  await page.waitForSelector('#edit-patient');
  assert.match(await page.locator('.st-facts').textContent(), /new socket, liner 3 mm/);
  await page.fill('#edit-mass', '85.5');
  const confirmed = new Promise((resolve) => page.once('dialog', (d) => { resolve(d.message()); d.accept(); }));
  await page.click('#edit-patient button[type="submit"]');
  assert.match(await confirmed, /from 80 kg to 85.5 kg/);
  await page.waitForFunction(() => /Saved\./.test(document.getElementById('patient-status')?.textContent || ''));
  assert.match(await page.locator('#patient-status').textContent(), /next export scales every torque to 85.5 kg/);
  const record = (await server.api('GET', `/api/patients/${patient.id}`)).body;
  assert.equal(record.mass_kg, 85.5);
  assert.equal(record.notes, 'new socket, liner 3 mm', 'fields not changed are kept');
  assert.match(await page.locator('.st-facts').textContent(), /85\.5 kg/);
  assert.deepEqual(page.errors, []);
});

test('A/B: an open comparison can be abandoned; a trial records only after both conditions were on the leg; a recorded trial is corrected with the earlier record kept', async () => {
  page.on('dialog', (d) => d.accept());
  await page.goto(`${server.url}/#/patients/${patient.id}/assessment`);
  // The comparison started through the API above is still open: abandon it, keeping it.
  await page.waitForSelector('#abandon');
  await page.click('#abandon');
  await page.waitForSelector('#assessment-setup');
  let { assessments } = (await server.api('GET', `/api/patients/${patient.id}/assessments`)).body;
  assert.equal(assessments.length, 1);
  assert.equal(assessments[0].abandoned, true);

  await page.selectOption('#assess-a', 'baseline');
  await page.selectOption('#assess-b', 'push-off-high');
  await page.fill('#assess-trials', '1');
  await page.click('#assessment-setup button[type="submit"]');
  await page.waitForSelector('#trial-1');
  await page.check('input[name="preference-1"][value="first"]');
  assert.equal(await page.getAttribute('#record-1', 'aria-disabled'), 'true');
  await page.focus('#record-1'); // still reachable: pressing it says why nothing is recorded
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /Put both conditions on the leg/.test(document.getElementById('assessment-status').textContent));
  for (const word of ['first', 'second']) {
    await page.click(`#t1-${word}-export`);
    await page.waitForFunction((w) => /On the leg now/.test(document.getElementById(`t1-${w}-export-info`).textContent), word);
  }
  assert.match(await page.textContent('#t1-first-export-info'), /^Tried \(was on the leg/);
  assert.match(await page.textContent('#t1-second-export-info'), /^On the leg now as trial-1-second/);
  await page.fill('#t1-first-sts-seconds', '15.5');
  await page.click('#record-1');
  await page.waitForSelector('#correct-1');

  await page.click('#correct-1');
  await page.waitForSelector('#trial-1');
  assert.equal(await page.isChecked('input[name="preference-1"][value="first"]'), true, 'the form starts from the record');
  assert.equal(await page.inputValue('#t1-first-sts-seconds'), '15.5');
  await page.check('input[name="preference-1"][value="second"]');
  await page.click('#record-1');
  await page.waitForFunction(() => /corrected/.test(document.getElementById('assessment-status').textContent));
  ({ assessments } = (await server.api('GET', `/api/patients/${patient.id}/assessments`)).body);
  const trial = assessments.find((a) => !a.abandoned).trials[0];
  assert.equal(trial.preference, 'second');
  assert.equal(trial.corrections.length, 1);
  assert.equal(trial.corrections[0].preference, 'first');
  assert.deepEqual(page.errors, []);
});

test('a typed value is recorded at its step and reads the same on the tuning screen, in the history and in the report', async () => {
  const other = (await server.api('POST', '/api/patients', { name: 'Steps', mass_kg: 70, side: 'right' })).body;
  await page.goto(`${server.url}/#/tune/${other.id}`);
  await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
  const type = async (key, text) => {
    await page.fill(`#p-${key}-num`, text);
    await page.press(`#p-${key}-num`, 'Enter');
  };
  await type('push_off_pct', '12.5');
  await type('swing_knee_flexion_deg', '2.25');
  // The box and the slider show what will be recorded: 2.25° is between steps, 2.5° is recorded.
  assert.equal(await page.inputValue('#p-push_off_pct-num'), '12.5');
  assert.equal(await page.inputValue('#p-push_off_pct'), '12.5');
  assert.equal(await page.inputValue('#p-swing_knee_flexion_deg-num'), '2.5');
  assert.equal(await page.inputValue('#p-swing_knee_flexion_deg'), '2.5');
  await page.click('#generate');
  await page.waitForFunction(() => /Recorded as revision 1/.test(document.body.textContent));
  const { iterations } = (await server.api('GET', `/api/patients/${other.id}/iterations`)).body;
  assert.equal(iterations[0].parameters.push_off_pct, 12.5);
  assert.equal(iterations[0].parameters.swing_knee_flexion_deg, 2.5);
  // The service rounds an API client's value the same way.
  const direct = await server.api('POST', `/api/patients/${other.id}/preview`, { parameters: { swing_knee_flexion_deg: 2.25 } });
  assert.equal(direct.body.parameters.swing_knee_flexion_deg, 2.5);
  // Generate again with nothing changed: said, and no duplicate iteration.
  await page.click('#generate');
  await page.waitForFunction(() => /already has these values/.test(document.getElementById('toasts').textContent));
  assert.equal((await server.api('GET', `/api/patients/${other.id}/iterations`)).body.iterations.length, 1);

  await page.goto(`${server.url}/#/patients/${other.id}/history`);
  await page.waitForSelector('#history-table');
  const row = await page.textContent('#history-table tr[data-revision="1"]');
  assert.match(row, /\+12\.5 %/);
  assert.match(row, /\+2\.5°/);
  await page.goto(`${server.url}/#/patients/${other.id}/report`);
  await page.waitForSelector('[data-report-ready="true"]', { timeout: 20000 });
  const report = await page.textContent('#report');
  assert.match(report, /\+12\.5 %/);
  assert.match(report, /\+2\.5°/);
  assert.doesNotMatch(report, /\+13 %|\+2°|\+3°/);
  await page.goto(`${server.url}/#/tune/${patient.id}`);
  await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
});

test('a patient no longer seen is archived out of the clinic list with every record kept, and restored', async () => {
  const gone = (await server.api('POST', '/api/patients', { name: 'Gone', mass_kg: 60 })).body;
  await page.goto(`${server.url}/#/patients/${gone.id}`);
  await page.waitForSelector('#archive-patient');
  page.removeAllListeners('dialog');  // an earlier test's accept-everything handler
  const asked = new Promise((resolve) => page.once('dialog', (d) => { resolve(d.message()); d.accept(); }));
  await page.click('#archive-patient');
  assert.match(await asked, /records are kept/);
  await page.waitForSelector('#archived-tag');
  assert.equal((await server.api('GET', `/api/patients/${gone.id}`)).body.archived, true);
  await page.goto(`${server.url}/#/patients`);
  await page.waitForSelector('#patient-table, #archived-patients');
  assert.equal(await page.locator(`#patient-table tr[data-patient-id="${gone.id}"]`).count(), 0, 'not in the clinic list');
  assert.equal(await page.locator(`#archived-table tr[data-patient-id="${gone.id}"]`).count(), 1, 'listed apart');
  await page.goto(`${server.url}/#/patients/${gone.id}`);
  await page.click('#archive-patient');
  await page.waitForFunction(() => /Restored/.test(document.getElementById('patient-status')?.textContent || ''));
  assert.equal((await server.api('GET', `/api/patients/${gone.id}`)).body.archived, false);
  assert.deepEqual(page.errors, []);
});
