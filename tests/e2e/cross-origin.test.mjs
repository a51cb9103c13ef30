// Another page in the clinician's browser must not change the leg. A real chromium page served
// from another loopback port (the attacker's) sends what a hostile page can send without the
// user's help: a form post, a no-cors fetch with a text body, a CORS fetch with a JSON body (which
// needs a preflight); and a name of the attacker's mapped to 127.0.0.1 (DNS rebinding, simulated
// with chromium's --host-resolver-rules) asks the service for its patients. Nothing is created,
// nothing is read; the service's own page still works (the other e2e tests use it throughout).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { skipUnlessRunnable, startServer, CHROMIUM, SOURCE_DIR } from './lib.mjs';
import { createRequire } from 'node:module';
import { join } from 'node:path';

skipUnlessRunnable();
const require = createRequire(join(SOURCE_DIR, 'web', 'package.json'));

let server;
let evil;
let evilPort;
let browser;

function attackPage(target) {
  return `<!doctype html><html><body>
<form id="f" method="POST" action="${target}/api/patients" enctype="text/plain" target="sink">
  <input name='{"name":"evil-form","mass_kg":70,"x":"' value='"}'>
</form>
<iframe name="sink"></iframe>
<script>
window.results = {};
window.attack = async () => {
  try {
    await fetch('${target}/api/patients', { method: 'POST', mode: 'no-cors',
      headers: { 'Content-Type': 'text/plain' }, body: JSON.stringify({ name: 'evil-nocors', mass_kg: 70 }) });
    window.results.nocors = 'sent';
  } catch (e) { window.results.nocors = 'failed: ' + e.message; }
  try {
    const r = await fetch('${target}/api/patients', { method: 'POST',
      headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ name: 'evil-cors', mass_kg: 70 }) });
    window.results.cors = 'status ' + r.status;
  } catch (e) { window.results.cors = 'blocked'; }
  try {
    const r = await fetch('${target}/api/patients');
    window.results.read = 'read ' + (await r.text()).slice(0, 80);
  } catch (e) { window.results.read = 'blocked'; }
  document.getElementById('f').submit();
  await new Promise((r) => setTimeout(r, 1500));
  return window.results;
};
</script></body></html>`;
}

before(async () => {
  server = await startServer();
  evil = createServer((req, res) => {
    res.writeHead(200, { 'Content-Type': 'text/html' });
    res.end(attackPage(server.url));
  });
  await new Promise((r) => evil.listen(0, '127.0.0.1', r));
  evilPort = evil.address().port;
  const { chromium } = require('playwright-core');
  browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-dev-shm-usage', '--disable-gpu', '--no-first-run',
      '--host-resolver-rules=MAP evil.example 127.0.0.1'],
  });
});

after(async () => {
  await browser?.close();
  await new Promise((r) => (evil ? evil.close(r) : r()));
  await server?.stop();
});

async function patientNames() {
  const { status, body } = await server.api('GET', '/api/patients');
  assert.equal(status, 200);
  return body.patients.map((p) => p.name);
}

test('a page on another loopback port can neither create nor read patients', async () => {
  const page = await browser.newPage();
  await page.goto(`http://127.0.0.1:${evilPort}/`);
  const results = await page.evaluate(() => window.attack());
  // The no-cors request is sent; its opaque answer is then withheld from the page by the
  // service's Cross-Origin-Resource-Policy (a network error), and the service refused it anyway.
  assert.match(results.nocors, /^(sent|failed: Failed to fetch)$/, JSON.stringify(results));
  assert.equal(results.cors, 'blocked', JSON.stringify(results)); // the preflight is refused
  assert.equal(results.read, 'blocked', JSON.stringify(results)); // no CORS grant
  const names = await patientNames();
  assert.deepEqual(names.filter((n) => n.startsWith('evil')), [], JSON.stringify(names));
  await page.close();
});

test('a name of the attacker resolving to 127.0.0.1 (DNS rebinding) is refused', async () => {
  const port = new URL(server.url).port;
  const page = await browser.newPage();
  const response = await page.goto(`http://evil.example:${port}/`);
  assert.equal(response.status(), 403);
  // The page at that origin is now "same-origin" with the service: it still gets nothing.
  const answers = await page.evaluate(async () => {
    const list = await fetch('/api/patients');
    const create = await fetch('/api/patients', { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ name: 'evil-rebind', mass_kg: 70 }) });
    return { list: list.status, listBody: await list.text(), create: create.status };
  });
  assert.equal(answers.list, 403);
  assert.ok(!answers.listBody.includes('"patients"'), answers.listBody);
  assert.equal(answers.create, 403);
  const names = await patientNames();
  assert.deepEqual(names.filter((n) => n.startsWith('evil')), [], JSON.stringify(names));
  await page.close();
});

test("the service's own page creates a patient (it sends what the policy requires)", async () => {
  const page = await browser.newPage();
  await page.goto(`${server.url}/`);
  const status = await page.evaluate(async () => {
    const api = await import('/api.js');
    const created = await api.api.post('/api/patients', { name: 'Own page', mass_kg: 70 });
    return created.id > 0 ? 'created' : 'no id';
  });
  assert.equal(status, 'created');
  assert.ok((await patientNames()).includes('Own page'));
  await page.close();
});
