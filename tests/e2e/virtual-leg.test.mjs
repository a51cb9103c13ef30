// End-to-end test of the tuning screen's "Virtual leg" panel in headless chromium against a real
// `legtune serve`: Generate with more swing knee flexion, the panel refreshes from
// POST /api/patients/{id}/virtual-leg, says the realized peak rose in clinical words, draws the
// swing, and the screen still fits without scrolling.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { skipUnlessRunnable, startServer, launchBrowser, openPage } from './lib.mjs';

skipUnlessRunnable();

let server;
let browser;
let patient;

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  const created = await server.api('POST', '/api/patients', { name: 'VLEG', mass_kg: 75, side: 'left' });
  assert.equal(created.status, 201, JSON.stringify(created.body));
  patient = created.body;
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

test('Generate refreshes the virtual leg with the tuned swing, in clinical words', async () => {
  const page = await openPage(browser, server);
  await page.goto(`${server.url}/#/tune/${patient.id}`);
  await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
  await page.locator('#p-swing_knee_flexion_deg-num').fill('10');
  await page.locator('#p-swing_knee_flexion_deg-num').press('Enter');
  const simulated = page.waitForResponse((r) => r.url().endsWith('/virtual-leg'), { timeout: 60000 });
  await page.locator('#generate').click();
  const response = await simulated;
  assert.equal(response.status(), 200);
  const body = await response.json();
  const level = body.tuned.tasks.find((t) => t.speed_mps === 1 && t.incline_deg === 0);
  const base = body.baseline.tasks.find((t) => t.speed_mps === 1 && t.incline_deg === 0);
  const rise = level.swing.knee_peak_flexion_deg - base.swing.knee_peak_flexion_deg;
  assert.ok(rise >= 8 && rise <= 12, `realized peak rose by ${rise}°`);
  // The summary line: "peak swing flexion A° → B°" with B − A the rise.
  await page.waitForFunction(() => /peak swing flexion/.test(document.querySelector('#virtual-leg summary').textContent));
  const line = await page.locator('#virtual-leg summary').textContent();
  const m = line.match(/peak swing flexion (\d+)° → (\d+)°/);
  assert.ok(m, line);
  assert.equal(Number(m[1]), Math.round(base.swing.knee_peak_flexion_deg));
  assert.equal(Number(m[2]), Math.round(level.swing.knee_peak_flexion_deg));
  await page.locator('#virtual-leg summary').click();
  assert.equal(await page.locator('#virtual-leg .vleg-table tbody tr').count(), 3);
  assert.equal(await page.locator('#virtual-leg .vleg-chart polyline').count(), 4);
  const m2 = await page.evaluate(() => ({ doc: document.scrollingElement.scrollHeight, view: innerHeight }));
  assert.ok(m2.doc <= m2.view, `page scrolls with the panel open: ${JSON.stringify(m2)}`);
  await page.close();
});
