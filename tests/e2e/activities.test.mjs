// End-to-end test of the tuning screen on data that hold one activity only, as most gait-lab
// recordings do: a walking-only CSV and a sit-stand-only CSV (two subjects of the embedded
// population, written by `legtune data export-csv` and filtered by activity). The screen must say
// which activity is not available and why, disable its controls, show no VAF for it, keep a
// preset's values for it at normative, and still generate and export what the data support.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { createReadStream, createWriteStream, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import { once } from 'node:events';
import { skipUnlessRunnable, legtunePath, startServer, launchBrowser, openPage } from './lib.mjs';

skipUnlessRunnable();

const dir = mkdtempSync(join(tmpdir(), 'legtune-activities-'));
let browser;

/// Splits `full` in one pass: rows of subjects AB01 and AB02 into `walking` or `sitStand` by
/// their activity column, each with the header.
async function splitByActivity(full, walking, sitStand) {
  const sinks = [createWriteStream(walking), createWriteStream(sitStand)];
  let header = true;
  for await (const line of createInterface({ input: createReadStream(full) })) {
    const [subject, , activity] = line.split(',', 3);
    if (header) sinks.forEach((sink) => sink.write(`${line}\n`));
    else if (subject === 'AB01' || subject === 'AB02') sinks[activity === 'walk' ? 0 : 1].write(`${line}\n`);
    header = false;
  }
  for (const sink of sinks) sink.end();
  await Promise.all(sinks.map((sink) => once(sink, 'finish')));
}

const walkingCsv = join(dir, 'walking.csv');
const sitStandCsv = join(dir, 'sit-stand.csv');

before(async () => {
  const full = join(dir, 'full.csv');
  const made = spawnSync(legtunePath(), ['data', 'export-csv', '--out', full], { encoding: 'utf8' });
  assert.equal(made.status, 0, made.stderr);
  await splitByActivity(full, walkingCsv, sitStandCsv);
  rmSync(full);
  browser = await launchBrowser();
});

after(async () => {
  await browser?.close();
  rmSync(dir, { recursive: true, force: true });
});

/// A server on `csv` with one patient, its tuning screen open.
async function openOn(csv) {
  const server = await startServer({ extraArgs: ['--data', csv] });
  const { body: patient } = await server.api('POST', '/api/patients', { name: 'One activity', mass_kg: 80 });
  const page = await openPage(browser, server);
  await page.goto(`${server.url}/#/tune/${patient.id}`);
  await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
  return { server, patient, page };
}

const gaugeText = (page, id) => page.locator(`#gauge-${id} .gauge-value`).textContent();

test('walking-only data: sit-stand is not available, walking tunes and exports', async () => {
  const { server, patient, page } = await openOn(walkingCsv);
  try {
    // The API says so: no VAF and no kept piece for sit-stand, and why.
    const preview = await server.api('POST', `/api/patients/${patient.id}/preview`, { parameters: {} });
    assert.equal(preview.status, 200, JSON.stringify(preview.body));
    assert.deepEqual(preview.body.activities, { walking: true, sit_stand: false });
    assert.equal(preview.body.vaf.sit_stand.knee, null);
    assert.ok(preview.body.vaf.walking.knee > 0.5, JSON.stringify(preview.body.vaf));
    assert.ok(!preview.body.reused.some((piece) => /sit-stand/.test(piece)), preview.body.reused.join(', '));
    assert.match(preview.body.notes.join('\n'), /sit-stand: not available: .*no sit_to_stand or stand_to_sit trials/);

    // The screen says so.
    assert.equal(await gaugeText(page, 'sit_stand-knee'), 'n/a');
    assert.match(await gaugeText(page, 'walking-knee'), /%/);
    assert.equal(await page.locator('#p-sit_to_stand_pct').isDisabled(), true);
    assert.equal(await page.locator('#p-push_off_pct').isDisabled(), false);
    assert.match(await page.locator('#sit-stand-unavailable').textContent(), /no sit_to_stand or stand_to_sit trials; add/);
    assert.equal(await page.locator('.sit-stand-note').isVisible(), true);
    assert.equal(await page.locator('.walking-note').first().isVisible(), false);

    // A preset that also tunes sit-stand: its walking values apply, sit-stand stays normative.
    const { body: table } = await server.api('GET', '/api/parameters');
    const tf01 = table.presets.find((p) => p.name === 'case-study-TF01');
    assert.notEqual(tf01.values.sit_to_stand_pct, 0, 'the preset should tune sit-stand for this test to mean anything');
    await page.click('#preset');
    await page.click('[data-preset="case-study-TF01"]');
    assert.equal(Number(await page.locator('#p-push_off_pct-num').inputValue()), tf01.values.push_off_pct);
    assert.equal(Number(await page.locator('#p-sit_to_stand_pct-num').inputValue()), 0);
    const generated = page.waitForResponse((r) => r.url().endsWith('/generate'));
    await page.locator('#generate').click();
    assert.equal((await generated).status(), 200);
    await page.waitForFunction(() => document.querySelector('#iteration-count .num').textContent === '1');
    const { body: iterations } = await server.api('GET', `/api/patients/${patient.id}/iterations`);
    const last = iterations.iterations.at(-1);
    assert.equal(last.parameters.push_off_pct, tf01.values.push_off_pct);
    assert.equal(last.parameters.sit_to_stand_pct, 0);

    const exported = await server.api('POST', `/api/patients/${patient.id}/export`, {});
    assert.equal(exported.status, 200, JSON.stringify(exported.body));
    assert.deepEqual(page.errors, []);
  } finally {
    await page.close();
    await server.stop();
  }
});

test('sit-stand-only data: walking is not available, sit-stand tunes', async () => {
  const { server, patient, page } = await openOn(sitStandCsv);
  try {
    assert.equal(await gaugeText(page, 'walking-knee'), 'n/a');
    assert.match(await gaugeText(page, 'sit_stand-knee'), /%/);
    assert.equal(await page.locator('#p-push_off_pct').isDisabled(), true);
    assert.equal(await page.locator('#p-sit_to_stand_pct').isDisabled(), false);
    assert.match(await page.locator('#walking-unavailable').textContent(), /no walking trials/);
    assert.equal(await page.locator('.walking-note').first().isVisible(), true);

    const refused = await server.api('POST', `/api/patients/${patient.id}/preview`, { parameters: { push_off_pct: 20 } });
    assert.equal(refused.status, 422, JSON.stringify(refused.body));
    assert.equal(refused.body.field, 'parameters.push_off_pct');
    assert.match(refused.body.error, /push_off_pct = 20 % changes the ankle stance model, which this session does not have \(walking: not available: .*no walking trials.*\); leave it at 0 %/);
    const tuned = await server.api('POST', `/api/patients/${patient.id}/preview`, { parameters: { sit_to_stand_pct: 20, stand_to_sit_pct: 20 } });
    assert.equal(tuned.status, 200, JSON.stringify(tuned.body));
    assert.deepEqual(tuned.body.regenerated, ['knee sit-stand']);
    assert.equal(tuned.body.vaf.walking.ankle, null);
    assert.deepEqual(page.errors, []);
  } finally {
    await page.close();
    await server.stop();
  }
});
