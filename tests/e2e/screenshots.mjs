// Screenshots of the tuning screen for docs/screenshots/ (the clinician's guide shows them):
//   node tests/e2e/screenshots.mjs [--legtune build/test/legtune] [--out docs/screenshots]
// Starts its own `legtune serve`, records the paper's final tuning (preset case-study-TF01) for a
// patient so the plots show baseline against tuned, and captures the tuning screen (as opened, a
// preview, the advanced dialog, the separation rule) and the help at 1366×768 and 1024×768.
import { join } from 'node:path';
import { mkdirSync } from 'node:fs';
import { SOURCE_DIR, skipUnlessRunnable, startServer, launchBrowser, openPage } from './lib.mjs';

skipUnlessRunnable();
/// Every screen at the common laptop size and at the smallest the screens are laid out for.
const SIZES = [[1366, 768], [1024, 768]];
const outIndex = process.argv.indexOf('--out');
const out = outIndex > 0 ? process.argv[outIndex + 1] : join(SOURCE_DIR, 'docs', 'screenshots');
mkdirSync(out, { recursive: true });

const server = await startServer();
const browser = await launchBrowser();
try {
  const { body: patient } = await server.api('POST', '/api/patients', { name: 'T.F.', mass_kg: 116, side: 'right' });
  const { body: table } = await server.api('GET', '/api/parameters');
  const tf01 = table.presets.find((p) => p.name === 'case-study-TF01');
  const gen = await server.api('POST', `/api/patients/${patient.id}/generate`, { parameters: tf01.values, split_sit_stand: tf01.split_sit_stand });
  if (gen.status !== 200) throw new Error(`generate: ${JSON.stringify(gen.body)}`);
  await server.api('POST', `/api/patients/${patient.id}/export`, {});

  for (const [width, height] of SIZES) {
    const page = await openPage(browser, server, { width, height });
    await page.goto(`${server.url}/#/tune/${patient.id}`);
    await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
    await page.waitForTimeout(300);
    await page.screenshot({ path: join(out, `tuning-${width}x${height}.png`) });

    // A slider being moved: the live preview.
    await page.locator('#p-swing_knee_flexion_deg').focus();
    for (let i = 0; i < 20; i++) await page.keyboard.press('ArrowRight');
    await page.waitForSelector('#preview-badge:not([hidden])');
    await page.waitForTimeout(300);
    await page.screenshot({ path: join(out, `preview-${width}x${height}.png`) });

    // The advanced sit-stand dialog, then the separation rule where it bites.
    await page.locator('.advanced-btn').click();
    await page.locator('#split-sit-stand').check();
    await page.waitForTimeout(100);
    await page.screenshot({ path: join(out, `advanced-${width}x${height}.png`) });
    await page.locator('dialog button[type="submit"]').click();
    await page.locator('#p-stand_to_sit_pct').focus();
    await page.keyboard.press('Home');
    await page.waitForSelector('#separation-note:not([hidden])');
    await page.waitForTimeout(300);
    await page.screenshot({ path: join(out, `separation-${width}x${height}.png`) });
    if (page.errors.length) throw new Error(page.errors.join('\n'));
    await page.close();
  }
  // The calibration step of a new patient: the baseline on the leg, one preset tried, one
  // preference recorded.
  for (const [width, height] of SIZES) {
    const { body: fresh } = await server.api('POST', '/api/patients', { name: 'C.S.', mass_kg: 80, side: 'left' });
    await server.api('POST', `/api/patients/${fresh.id}/export`, {});
    const page = await openPage(browser, server, { width, height });
    await page.goto(`${server.url}/#/tune/${fresh.id}`);
    await page.waitForSelector('#session-steps[data-step="calibrate"]', { timeout: 30000 });
    await page.click('#session-steps .step-go');
    await page.click('#calibration .calibration-row[data-parameter="push_off_pct"] .try-preset:nth-child(2)');
    await page.waitForFunction(() => /On the leg/.test(document.getElementById('calibration-status').textContent));
    await page.click('#calibration [data-parameter="push_off_pct"][data-level="high"]');
    await page.waitForFunction(() => /recorded/.test(document.getElementById('calibration-status').textContent));
    await page.screenshot({ path: join(out, `calibration-${width}x${height}.png`) });
    if (page.errors.length) throw new Error(page.errors.join('\n'));
    await page.close();
  }
  for (const [width, height] of SIZES) {
    const help = await openPage(browser, server, { width, height });
    await help.goto(`${server.url}/#/help`);
    await help.waitForSelector('.prose h2');
    await help.screenshot({ path: join(out, `help-${width}x${height}.png`) });
    await help.close();
  }
  console.log(`screenshots written to ${out}`);
} finally {
  await browser.close();
  await server.stop();
}
