// End-to-end test of the tuning screen in headless chromium against a real `legtune serve`:
// open the page, move a slider and see a real preview change the gauges and plots, generate,
// save and load a profile, export and see the package's checksum, and two tabs on one patient
// (a stale revision answered 409, a push over SSE) updating instead of overwriting.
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
  const created = await server.api('POST', '/api/patients', { name: 'E2E', mass_kg: 80, side: 'left' });
  assert.equal(created.status, 201, JSON.stringify(created.body));
  patient = created.body;
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

const pushOff = () => page.locator('#p-push_off_pct');
const gaugeVaf = (id) => page.locator(`#gauge-${id}`).getAttribute('data-vaf').then(Number);
const gaugeText = (id) => page.locator(`#gauge-${id} .gauge-value`).textContent();
const pct = (f) => `${(100 * f).toFixed(1)} %`;

async function openTuning(p, id = patient.id) {
  await p.goto(`${server.url}/#/tune/${id}`);
  await p.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
}

test('the screen opens with controls built from /api/parameters and fits without scrolling', async () => {
  page = await openPage(browser, server);
  await openTuning(page);
  const table = (await server.api('GET', '/api/parameters')).body.parameters;
  for (const p of table) {
    const slider = page.locator(`#p-${p.key}`);
    assert.equal(await slider.getAttribute('min'), String(p.lower), `${p.key} lower bound`);
    assert.equal(await slider.getAttribute('max'), String(p.upper), `${p.key} upper bound`);
  }
  assert.equal(await page.locator('#patient-name').textContent(), 'E2E');
  for (const [width, height] of [[1366, 768], [1024, 768]]) {
    await page.setViewportSize({ width, height });
    await page.waitForTimeout(150);
    const m = await page.evaluate(() => {
      const c = document.querySelector('.controls-params');
      return { doc: document.scrollingElement.scrollHeight, view: innerHeight, docW: document.scrollingElement.scrollWidth, viewW: innerWidth,
        controls: c.scrollHeight - c.clientHeight };
    });
    assert.ok(m.doc <= m.view && m.docW <= m.viewW, `page scrolls at ${width}×${height}: ${JSON.stringify(m)}`);
    assert.ok(m.controls <= 1, `the parameters scroll at ${width}×${height}: ${JSON.stringify(m)}`);
  }
  await page.setViewportSize({ width: 1366, height: 768 });
});

test('every control of the screen is labelled', async () => {
  const unlabelled = await page.evaluate(() =>
    [...document.querySelectorAll('.view input, .view select, .view button')]
      .filter((n) => !n.closest('[hidden]'))
      .filter((n) => !(n.labels?.length || n.getAttribute('aria-label') || n.getAttribute('aria-labelledby') || (n.tagName === 'BUTTON' && n.textContent.trim())))
      .map((n) => n.outerHTML.slice(0, 80)));
  assert.deepEqual(unlabelled, []);
});

test('moving a slider previews a real refit: the gauges and plots change', async () => {
  const before = await gaugeVaf('walking-ankle');
  const cell = page.locator('.plot.cell[data-joint="ankle"][data-incline="0"] canvas');
  const pixelsBefore = await cell.screenshot();
  const preview = page.waitForResponse((r) => r.url().endsWith(`/api/patients/${patient.id}/preview`) && r.request().method() === 'POST');
  await pushOff().focus();
  await page.keyboard.press('End'); // the upper bound, by keyboard
  const response = await preview;
  assert.equal(response.status(), 200);
  const body = await response.json();
  assert.equal(JSON.parse(response.request().postData()).parameters.push_off_pct, 60);
  await page.waitForFunction((v) => Number(document.querySelector('#gauge-walking-ankle').dataset.vaf) !== v, before);
  const after = await gaugeVaf('walking-ankle');
  assert.equal(after, body.vaf.walking.ankle, 'the gauge shows the refit VAF');
  assert.notEqual(after, before);
  assert.equal(await gaugeText('walking-ankle'), pct(body.vaf.walking.ankle));
  assert.equal(await page.locator('#p-push_off_pct-num').inputValue(), '60');
  assert.ok(await page.locator('#preview-badge').isVisible(), 'the preview is marked as not recorded');
  const pixelsAfter = await cell.screenshot();
  assert.ok(!pixelsBefore.equals(pixelsAfter), 'the level-ground ankle torque plot changed');
  // What the leg will get: the realized change beside the slider, every task's push-off, the
  // left-out trajectories and the 5° deviation response, all from the preview's `realized`.
  const realized = body.realized.level.push_off_pct;
  assert.ok(Math.abs(realized - 60) <= 2, `level push-off realized ${realized} %`);
  await page.waitForFunction(() => /Realized/.test(document.querySelector('[data-realized="push_off_pct"]').textContent));
  assert.match(await page.locator('[data-realized="push_off_pct"]').textContent(), new RegExp(`\\+${realized.toFixed(1)} %`));
  assert.equal(await page.locator('#realized-push-off tr').count(), body.realized.walking.length);
  const leftOut = body.left_out_trajectories.reduce((n, t) => n + t.left_out.length, 0);
  assert.equal(await page.locator('#left-out-trajectories li').count(), body.left_out_trajectories.length);
  if (leftOut) assert.match(await page.locator('#left-out-trajectories').textContent(), new RegExp(body.left_out_trajectories[0].left_out[0].subject));
  assert.ok(await page.locator('#deviation-response-plot canvas').count() > 0, 'the 5° deviation response is drawn');
  // Nothing recorded by a preview.
  assert.equal((await server.api('GET', `/api/patients/${patient.id}/iterations`)).body.iterations.length, 0);
});

test('a typed value out of bounds is refused with its range', async () => {
  const input = page.locator('#p-swing_knee_flexion_deg-num');
  await input.fill('45');
  await input.press('Enter');
  assert.equal(await input.getAttribute('aria-invalid'), 'true');
  assert.match(await page.locator('.param[data-key="swing_knee_flexion_deg"] .row-error').textContent(), /between −10° and \+30° \(45 was entered\)/);
  await input.fill('5');
  await input.press('Enter');
  assert.equal(await page.locator('#p-swing_knee_flexion_deg').inputValue(), '5');
});

test('Generate records the iteration', async () => {
  const generated = page.waitForResponse((r) => r.url().endsWith('/generate'));
  await page.locator('#generate').click();
  assert.equal((await generated).status(), 200);
  await page.waitForFunction(() => document.querySelector('#iteration-count .num').textContent === '1');
  const { iterations } = (await server.api('GET', `/api/patients/${patient.id}/iterations`)).body;
  assert.equal(iterations.length, 1);
  assert.equal(iterations[0].parameters.push_off_pct, 60);
  assert.equal(iterations[0].parameters.swing_knee_flexion_deg, 5);
  assert.ok(await page.locator('#preview-badge').isHidden());
});

test('save a profile, change the values, load the profile back', async () => {
  await page.locator('#save-profile').click();
  await page.locator('#profile-name').fill('tuned-e2e');
  await page.locator('dialog button[type="submit"]').click();
  await page.waitForSelector('dialog', { state: 'detached' });
  const saved = (await server.api('GET', `/api/patients/${patient.id}/profiles`)).body.profiles;
  assert.equal(saved.find((p) => p.name === 'tuned-e2e')?.parameters.push_off_pct, 60);

  await pushOff().focus();
  await page.keyboard.press('Home');
  await page.waitForFunction(() => document.querySelector('#p-push_off_pct-num').value === '-50');

  await page.locator('#load-profile').click();
  await page.locator('dialog .profile-item', { hasText: 'tuned-e2e' }).locator('input').check();
  const loaded = page.waitForResponse((r) => r.url().endsWith('/profiles/load'));
  await page.locator('dialog button[type="submit"]').click();
  assert.equal((await loaded).status(), 200);
  await page.waitForFunction(() => document.querySelector('#p-push_off_pct-num').value === '60');
  assert.equal(await pushOff().inputValue(), '60');
  await page.waitForFunction(() => document.querySelector('#iteration-count .num').textContent === '2');
  const { iterations } = (await server.api('GET', `/api/patients/${patient.id}/iterations`)).body;
  assert.equal(iterations.at(-1).kind, 'profile');
});

test('Export writes the package and shows its checksum and time', async () => {
  const exported = page.waitForResponse((r) => r.url().endsWith('/export'));
  await page.locator('#export').click();
  const body = await (await exported).json();
  await page.waitForSelector('#export-crc');
  assert.equal(await page.locator('#export-crc').textContent(), body.crc32);
  // Independently of the server's answer: the CRC-32 of the model file it wrote.
  const manifest = JSON.parse(readFileSync(join(body.path, 'manifest.json'), 'utf8'));
  // model.bin format 2: the CRC-32 the manifest and the page show covers every byte of the file
  // except the CRC field itself (header bytes 12-15).
  const model = readFileSync(join(body.path, manifest.files.model));
  assert.equal(model.subarray(0, 4).toString('latin1'), 'LGTC');
  const covered = Buffer.concat([model.subarray(0, 12), model.subarray(16)]);
  assert.equal(Number(body.crc32), crc32(covered), 'the checksum shown is the model file’s CRC-32');
  assert.equal(manifest.model_crc32, body.crc32);
  assert.match(await page.locator('#export-info').textContent(), /\d{1,2}:\d{2}/);
});

test('a stale revision (409) updates the screen instead of overwriting', async () => {
  // Tab B without live updates: it cannot learn of tab A's change except by its 409.
  const b = await openPage(browser, server);
  await b.route('**/events', (route) => route.abort());
  await openTuning(b);
  await page.locator('#p-stance_flexion_resistance_pct').focus();
  await page.keyboard.press('End');
  await page.locator('#generate').click();
  await page.waitForFunction(() => document.querySelector('#iteration-count .num').textContent === '3');

  await b.locator('#p-swing_knee_flexion_deg').focus();
  await b.keyboard.press('Home');
  const conflict = b.waitForResponse((r) => r.url().endsWith('/generate'));
  await b.locator('#generate').click();
  assert.equal((await conflict).status(), 409);
  await b.waitForSelector('#stale-notice');
  assert.equal(await b.locator('#p-stance_flexion_resistance_pct').inputValue(), '60', 'B shows A’s value');
  assert.equal(await b.locator('#p-swing_knee_flexion_deg').inputValue(), '5', 'B’s own change is not recorded');
  const { iterations } = (await server.api('GET', `/api/patients/${patient.id}/iterations`)).body;
  assert.equal(iterations.length, 3, 'B overwrote nothing');
  // B can bring its values back and record them on top.
  await b.locator('#stale-notice button', { hasText: 'Bring back my values' }).click();
  assert.equal(await b.locator('#p-swing_knee_flexion_deg').inputValue(), '-10');
  await b.close();
});

test('a change in another tab arrives over SSE', async () => {
  const c = await openPage(browser, server);
  await openTuning(c);
  await c.waitForFunction(() => /live/.test(document.querySelector('.conn')?.textContent || ''));
  await page.locator('#p-push_off_pct').focus();
  await page.keyboard.press('Home');
  await page.locator('#generate').click();
  await c.waitForFunction(() => document.querySelector('#p-push_off_pct-num').value === '-50', null, { timeout: 5000 });
  assert.equal(await c.locator('#iteration-count .num').textContent(), '4');
  assert.deepEqual(c.errors, []);
  await c.close();
});

test('the in-app help renders the clinician’s guide', async () => {
  await page.goto(`${server.url}/#/help`);
  await page.waitForSelector('.prose h1');
  assert.match(await page.locator('.prose h1').first().textContent(), /Clinician/);
  assert.ok((await page.locator('.prose h2').count()) >= 5);
});

test('the page loaded nothing from outside the server and raised no script error', async () => {
  assert.deepEqual(page.foreign, []);
  assert.deepEqual(page.errors, []);
});
