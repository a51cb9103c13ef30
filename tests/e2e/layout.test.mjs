// The tuning screen's small print at the smallest supported screen (1024×768) and the common
// laptop (1366×768): the "Push-off per task" toggle on one line, "Left out of the fit" and its list
// inside their panel, and the impedance panel's speed note shown while the torque panel shows
// another speed. Each is checked by its box: inside the viewport and every clipping ancestor, not
// cut short by an ellipsis, not overlapping its neighbours; the plots' legend on one line beside
// the preview badge.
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
  patient = (await server.api('POST', '/api/patients', { name: 'L.O.', mass_kg: 116, side: 'right' })).body;
  // The paper's final tuning: its fit leaves trajectories out, so the left-out list is long.
  const { body: table } = await server.api('GET', '/api/parameters');
  const tf01 = table.presets.find((p) => p.name === 'case-study-TF01');
  const g = await server.api('POST', `/api/patients/${patient.id}/generate`, { parameters: tf01.values, split_sit_stand: tf01.split_sit_stand });
  assert.equal(g.status, 200, JSON.stringify(g.body));
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

/// For each selector: its box, the boxes of its clipping ancestors, whether its text is cut by an
/// ellipsis, and its line count.
const measure = (page, selectors) => page.evaluate((selectors) => {
  const box = (el) => {
    const r = el.getBoundingClientRect();
    return { left: r.left, top: r.top, right: r.right, bottom: r.bottom };
  };
  return Object.fromEntries(selectors.map((sel) => {
    const el = document.querySelector(sel);
    if (!el) return [sel, null];
    const clips = [];
    for (let a = el.parentElement; a; a = a.parentElement) {
      const o = getComputedStyle(a);
      if (o.overflowX !== 'visible' || o.overflowY !== 'visible') clips.push({ what: a.className || a.tagName, ...box(a) });
    }
    const style = getComputedStyle(el);
    const lineHeight = parseFloat(style.lineHeight) || 1.35 * parseFloat(style.fontSize);
    return [sel, {
      box: box(el), clips, visible: el.getClientRects().length > 0 && style.visibility !== 'hidden',
      cut: el.scrollWidth > el.clientWidth + 1, lines: Math.round(el.getBoundingClientRect().height / lineHeight),
      text: el.textContent,
    }];
  }));
}, selectors);

const inside = (a, b, slack = 1) => a.left >= b.left - slack && a.top >= b.top - slack && a.right <= b.right + slack && a.bottom <= b.bottom + slack;
const overlap = (a, b) => Math.min(a.right, b.right) - Math.max(a.left, b.left) > 1 && Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 1;

/// What is wrong with how `sel` is shown (nothing: []).
function shownProblems(m, sel, viewport) {
  const e = m[sel];
  if (!e || !e.visible) return [`${sel} is not shown`];
  const out = [];
  if (!inside(e.box, viewport)) out.push(`${sel} outside the viewport: ${JSON.stringify(e.box)}`);
  for (const c of e.clips) if (!inside(e.box, c)) out.push(`${sel} clipped by .${c.what}: ${JSON.stringify(e.box)} in ${JSON.stringify(c)}`);
  if (e.cut) out.push(`${sel} cut short: "${e.text}"`);
  return out;
}

for (const [width, height] of [[1024, 768], [1366, 768]]) {
  test(`tuning screen small print at ${width}×${height}`, async () => {
    const page = await openPage(browser, server, { width, height });
    await page.goto(`${server.url}/#/tune/${patient.id}`);
    await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
    await page.waitForSelector('#left-out-trajectories');
    await page.click('#seg-speed button[data-value="1.2"]');
    await page.waitForTimeout(200);
    const viewport = { left: 0, top: 0, right: width, bottom: height };
    assert.deepEqual(await smallPrintProblems(page, viewport), [], 'as opened');
    // A preview adds a line above the panel ("Preview · regenerated …"): still nothing clipped.
    await page.locator('#p-swing_knee_flexion_deg').focus();
    for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowRight');
    await page.waitForSelector('#preview-badge:not([hidden])');
    await page.waitForTimeout(200);
    assert.deepEqual(await smallPrintProblems(page, viewport), [], 'during a preview');
    assert.equal(await page.getAttribute('#seg-speed button[aria-pressed="true"]', 'data-value'), '1.2');
    // The whole left-out list can be read: it scrolls inside its box when longer.
    const list = await page.$eval('#left-out-trajectories', (el) => ({ scroll: el.scrollHeight, client: el.clientHeight, overflow: getComputedStyle(el).overflowY }));
    assert.ok(list.scroll <= list.client || ['auto', 'scroll'].includes(list.overflow), `the left-out list scrolls: ${JSON.stringify(list)}`);
    assert.deepEqual(page.errors, []);
    await page.close();
  });
}

/// The toggle, the left-out box, the impedance speed note and the plots' legend: shown whole, on
/// one line where they are one line, apart.
async function smallPrintProblems(page, viewport) {
  const note = '.impedance-panel > header .muted';
  const sels = ['.realized-tasks > summary', '#left-out-trajectories', '#left-out-trajectories strong',
    '#deviation-response-plot', note, '#imp-title', '#seg-joint', '#plots-legend'];
  const m = await measure(page, sels);
  const problems = ['.realized-tasks > summary', '#left-out-trajectories', '#left-out-trajectories strong', note]
    .flatMap((sel) => shownProblems(m, sel, viewport));
  if (m['.realized-tasks > summary'].lines !== 1) problems.push(`the toggle takes ${m['.realized-tasks > summary'].lines} lines`);
  if (m['#plots-legend'].lines > 1) problems.push(`the plots' legend takes ${m['#plots-legend'].lines} lines`);
  if (m[note]?.visible && !/at 1 m\/s/.test(m[note].text)) problems.push(`the impedance note does not say its speed: ${m[note].text}`);
  const apart = [['.realized-tasks > summary', '#left-out-trajectories'], ['.realized-tasks > summary', '#deviation-response-plot'],
    ['#left-out-trajectories', '#deviation-response-plot'], [note, '#imp-title'], [note, '#seg-joint']];
  for (const [a, b] of apart) if (m[a]?.visible && overlap(m[a].box, m[b].box)) problems.push(`${a} and ${b} overlap: ${JSON.stringify([m[a].box, m[b].box])}`);
  return problems;
}
