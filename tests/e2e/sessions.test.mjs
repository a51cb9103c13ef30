// End-to-end test of the patient, history, report and assessment views in headless chromium
// against a real `legtune serve` (temporary database and export directory, loopback port):
// create a patient and a session, generate two iterations, revert, compare, run a three-trial
// blinded A/B assessment to the reveal (summary checked against the revealed order), and print
// the session report to PDF, converted to PNG pages with pdftoppm (poppler-utils).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { skipUnlessRunnable, startServer, launchBrowser, openPage } from './lib.mjs';
import { run } from './sessions-flow.mjs';

skipUnlessRunnable();
const PDFTOPPM = '/usr/bin/pdftoppm';

let server;
let browser;
const dir = mkdtempSync(join(tmpdir(), 'legtune-sessions-e2e-'));

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
});

after(async () => {
  await browser?.close();
  await server?.stop();
  rmSync(dir, { recursive: true, force: true });
});

for (const [width, height] of [[1366, 768], [1024, 768]]) {
  test(`patients, history, blinded assessment and the printed report at ${width}×${height}`, async () => {
    const page = await openPage(browser, server, { width, height });
    const pdfPath = join(dir, `report-${width}.pdf`);
    await run(page, server.url, { pdfPath });
    assert.deepEqual(page.foreign, [], 'the page fetched nothing from outside the service');
    // The one 422 is the deliberate out-of-bounds mass; anything else is a fault.
    assert.deepEqual(page.errors.filter((e) => !/status of 422/.test(e)), []);

    // The PDF: A4 pages, each a PNG that is not blank.
    assert.ok(statSync(pdfPath).size > 20000, 'the PDF holds the figures');
    assert.ok(existsSync(PDFTOPPM), `${PDFTOPPM} missing (apt-get install poppler-utils; scripts/install-deps does)`);
    execFileSync(PDFTOPPM, ['-r', '40', '-png', pdfPath, join(dir, `page-${width}`)]);
    const pages = readdirSync(dir).filter((f) => f.startsWith(`page-${width}`) && f.endsWith('.png'));
    assert.ok(pages.length >= 2 && pages.length <= 5, `report pages: ${pages.length}`);
    for (const p of pages) assert.ok(statSync(join(dir, p)).size > 3000, `${p} is not blank`);
    // Every page says whose report it is and which page of how many (pdftotext, poppler-utils).
    for (let n = 1; n <= pages.length; n++) {
      const text = execFileSync('/usr/bin/pdftotext', ['-f', String(n), '-l', String(n), pdfPath, '-']).toString();
      assert.match(text, /legtune session report · T\.F\./, `page ${n} names the patient`);
      assert.match(text, new RegExp(`Page ${n} of ${pages.length}`), `page ${n} is numbered`);
    }
    await page.close();
  });
}
