// The paper's whole clinical session, driven as a prosthetist would with mouse and keyboard:
// create the patient and the session, the baseline walk, the calibration with the ten HIGH/LOW
// presets each put on the leg and a preference recorded per parameter, five walking iterations,
// four sit-stand iterations with the directions split, save and load a profile, export, a
// three-trial blinded A/B with the five-times sit-to-stand stopwatch, reveal, the tuned model put
// back on the leg, the report printed. Every click and key press (not the characters of typed
// text; clicking into a field to type counts as one click) is counted and printed; the session
// must take at most 120. The outcome is checked against the service's records.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { skipUnlessRunnable, startServer, launchBrowser, openPage } from './lib.mjs';

skipUnlessRunnable();

const MAX_INTERACTIONS = 120;
let server;
let browser;
let page;

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  page = await openPage(browser, server);
  await page.setViewportSize({ width: 1366, height: 768 });
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

/// The clinician's hands: each method is one counted interaction (a select by mouse is two).
function hands() {
  const count = { clicks: 0, keys: 0 };
  return {
    count,
    click: async (selector) => { count.clicks += 1; await page.click(selector); },
    key: async (selector, key) => { count.keys += 1; await page.press(selector, key); },
    type: async (selector, text) => { count.clicks += 1; await page.fill(selector, text); },
    select: async (selector, value) => { count.clicks += 2; await page.selectOption(selector, value); },
    follow: async (hash) => { count.clicks += 1; await page.goto(`${server.url}/#${hash}`); },
    total: () => count.clicks + count.keys,
  };
}

const api = (method, path, body) => server.api(method, path, body).then((r) => r.body);
const untilText = (selector, pattern) => page.waitForFunction(
  ([s, p]) => new RegExp(p).test(document.querySelector(s)?.textContent || ''), [selector, pattern.source]);

/// Types a value into a parameter's box, confirms it, and tries it on the leg.
async function tryValue(you, key, value) {
  await you.type(`#p-${key}-num`, String(value));
  await you.key(`#p-${key}-num`, 'Enter');
  const exported = page.waitForResponse((r) => r.url().endsWith('/export') && r.status() === 200);
  await you.click('#try-on-leg');
  await exported;
}

test('the paper\'s whole session in at most 120 clicks and keys', async () => {
  const you = hands();
  // ---- The patient and today's session.
  await page.goto(`${server.url}/#/patients`);
  await page.waitForSelector('#new-patient');
  await you.type('#patient-name', 'P.S.');
  await you.type('#patient-mass', '78');
  await you.click('#new-patient button[type=submit]');
  await page.waitForSelector('#new-session');
  const patientId = Number(page.url().split('/').pop());
  await you.type('#session-clinician', 'A. Prosthetist');
  await you.click('#new-session button[type=submit]');
  await untilText('#patient-status', /started/);
  await you.click('a[href$="/tune/' + patientId + '"]');
  await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 60000 });
  await page.waitForSelector('#session-steps[data-step="baseline"]');

  // ---- Baseline walk, then calibration: ten presets on the leg, five preferences.
  await you.click('#session-steps .step-go');
  await page.waitForSelector('#session-steps[data-step="calibrate"]');
  await you.click('#session-steps .step-go');
  await page.waitForSelector('#calibration');
  const { parameters: table } = await api('GET', '/api/parameters');
  const preferred = { stance_flexion_resistance_pct: 'high', swing_knee_flexion_deg: 'low', push_off_pct: 'high', sit_to_stand_pct: 'high', stand_to_sit_pct: 'neither' };
  const statuses = [];
  for (const p of table) {
    for (const level of ['low', 'high']) {
      await you.click(`#calibration .calibration-row[data-parameter="${p.key}"] .try-preset:nth-child(${level === 'low' ? 1 : 2})`);
      await untilText('#calibration-status', /On the leg|not on the leg|must|could/);
      const said = await page.textContent('#calibration-status');
      assert.match(said, /On the leg/);
      statuses.push(said);
    }
    await you.click(`#calibration [data-parameter="${p.key}"][data-level="${preferred[p.key]}"]`);
    await untilText('#calibration-status', /recorded/);
  }
  // A sit-stand preset that splits the directions says so where the clinician looks.
  assert.ok(statuses.some((t) => /tuned separately/.test(t)), statuses.join(' | '));
  await you.click('#calibration-done');
  await page.waitForSelector('#session-steps[data-step="walking"]');

  // ---- Five walking iterations, each tried on the leg.
  for (const [key, value] of [['push_off_pct', 20], ['stance_flexion_resistance_pct', 15], ['swing_knee_flexion_deg', 5], ['push_off_pct', 25], ['swing_knee_flexion_deg', 7.5]])
    await tryValue(you, key, value);

  // ---- Sit-stand: the directions split (Advanced), four iterations.
  // (A sit-stand preset of the calibration may have split them already: the second row shows it.)
  if (!(await page.isVisible('#p-stand_to_sit_pct-num'))) {
    await you.click('.advanced-btn');
    await you.click('#split-sit-stand');
    await you.click('dialog button[type=submit]');
  }
  for (const [key, value] of [['sit_to_stand_pct', 20], ['stand_to_sit_pct', 10], ['sit_to_stand_pct', 30], ['stand_to_sit_pct', 5]])
    await tryValue(you, key, value);

  // ---- Save the tuning as a profile, load it back, export.
  await you.click('#save-profile');
  await you.type('#profile-name', 'tuned');
  await you.click('dialog button[type=submit]');
  await page.waitForSelector('dialog', { state: 'detached' });
  await you.click('#load-profile');
  await page.waitForSelector('dialog input[name=profile]');
  await you.click('dialog button[type=submit]');
  await page.waitForSelector('dialog', { state: 'detached' });
  const exported = page.waitForResponse((r) => r.url().endsWith('/export') && r.status() === 200);
  await you.click('#export');
  await exported;

  // ---- The blinded A/B: baseline against the tuned profile, three trials, stopwatch timed.
  await you.follow(`/patients/${patientId}/assessment`);
  await page.waitForSelector('#assess-b option[value="tuned"]', { state: 'attached' });
  await you.select('#assess-a', 'baseline');
  await you.select('#assess-b', 'tuned');
  await you.click('#assessment-setup button[type=submit]');
  for (let n = 1; n <= 3; n++) {
    await page.waitForSelector(`#trial-${n}`);
    for (const word of ['first', 'second']) {
      await you.click(`#t${n}-${word}-export`);
      await untilText(`#t${n}-${word}-export-info`, new RegExp(`trial-${n}-${word}`));
      await you.click(`#t${n}-${word}-sts-toggle`);
      await page.waitForTimeout(150);
      await you.click(`#t${n}-${word}-sts-toggle`);
    }
    await you.click(`input[name="preference-${n}"][value="second"]`);
    await you.click(`#record-${n}`);
    await untilText('#assessment-status', new RegExp(`Trial ${n} recorded`));
  }
  await you.click('#reveal');
  await page.waitForSelector('#assessment-summary');

  // ---- The tuned model back on the leg, then the report.
  await you.follow(`/tune/${patientId}`);
  await page.waitForSelector('#leg-put-back');
  await you.click('#leg-put-back');
  await page.waitForSelector('#export-info[data-on-leg="revision"][data-current-exported="true"]');
  await you.follow(`/patients/${patientId}/report`);
  await page.waitForSelector('[data-report-ready="true"]', { timeout: 30000 });
  you.count.clicks += 1;  // "Print or save as PDF" opens the browser's print dialog; printed here
  const pdf = await page.pdf({ format: 'A4' });
  assert.ok(pdf.length > 10000, 'a printed report');

  console.log(`protocol: ${you.total()} interactions (${you.count.clicks} clicks, ${you.count.keys} keys), at most ${MAX_INTERACTIONS}`);
  assert.ok(you.total() <= MAX_INTERACTIONS, `${you.total()} interactions`);

  // ---- What the records say happened.
  const { iterations } = await api('GET', `/api/patients/${patientId}/iterations`);
  const presets = iterations.filter((it) => it.kind === 'preset');
  assert.equal(presets.length, 10, 'each calibration preset recorded as that preset');
  assert.equal(iterations.filter((it) => it.kind === 'generate').length, 9, 'five walking and four sit-stand iterations');
  assert.equal(iterations.filter((it) => it.kind === 'profile').length, 1);
  const final = iterations.at(-1).parameters;
  assert.deepEqual([final.push_off_pct, final.sit_to_stand_pct, final.stand_to_sit_pct], [25, 30, 5]);
  const calibration = await api('GET', `/api/patients/${patientId}/calibrations`);
  assert.deepEqual(calibration.preferred, preferred);
  const [assessment] = (await api('GET', `/api/patients/${patientId}/assessments`)).assessments;
  assert.equal(assessment.revealed, true);
  assert.equal(assessment.trials.filter((t) => t.recorded_utc || t.preference).length, 3);
  const leg = await api('GET', `/api/patients/${patientId}/leg`);
  assert.equal(leg.current_exported, true, 'the tuned model is on the leg after the A/B');
  const report = await page.textContent('#report');
  assert.match(report, /Calibration: the patient's preference/);
  assert.match(report, /\+25 %/);
  assert.deepEqual(page.errors, []);
});
