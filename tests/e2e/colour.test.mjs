// The plots read without telling colours apart: on every screen that overlays lines (tuning,
// history's comparison, the report), every two lines of one plot differ in dash pattern or marker,
// or their colours differ by at least MIN_DELTA_E (CIEDE2000) as seen with protanopia,
// deuteranopia and tritanopia (simulated with Machado et al. 2009, tests/e2e/cvd.mjs) and with
// normal vision; every two inclines differ in dash pattern or marker whatever their colours; and
// one colour stands for one thing on a screen. The styles are read from what the page hands to
// uPlot (a wrapper around its constructor, installed before the page loads), not from the page's
// style table, so the test sees what is drawn.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { skipUnlessRunnable, startServer, launchBrowser, openPage } from './lib.mjs';
import { deltaE2000, seenDifference } from './cvd.mjs';

skipUnlessRunnable();

/// Two thin lines in colours this far apart (ΔE2000; about 2 is a just-noticeable difference
/// between patches side by side) are told apart without a dash or a marker. Our choice for lines
/// 1.25-2 px wide: ten times the patch threshold.
const MIN_DELTA_E = 20;
const VISIONS = [null, 'protanopia', 'deuteranopia', 'tritanopia'];

let server;
let browser;
let patient;

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  patient = (await server.api('POST', '/api/patients', { name: 'C.V.', mass_kg: 80, side: 'left' })).body;
  const { body: table } = await server.api('GET', '/api/parameters');
  const tf01 = table.presets.find((p) => p.name === 'case-study-TF01');
  const g1 = await server.api('POST', `/api/patients/${patient.id}/generate`, { parameters: { push_off_pct: 30 } });
  assert.equal(g1.status, 200, JSON.stringify(g1.body));
  const g2 = await server.api('POST', `/api/patients/${patient.id}/generate`, { parameters: tf01.values, split_sit_stand: tf01.split_sit_stand, revision: g1.body.revision });
  assert.equal(g2.status, 200, JSON.stringify(g2.body));
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

/// Records, per chart container, the series options the page gives uPlot.
function recordCharts() {
  let real;
  window.__charts = new Map();
  Object.defineProperty(window, 'uPlot', {
    configurable: true,
    get: () => real,
    set(U) {
      real = new Proxy(U, {
        construct(target, args) {
          const [opts, , where] = args;
          window.__charts.set(where, {
            title: opts.title,
            series: opts.series.slice(1).map((s) => ({ label: s.label, colour: s.stroke, dash: s.dash ?? [], marker: s.marker ?? null })),
          });
          return Reflect.construct(target, args);
        },
      });
    },
  });
}

/// The series of every chart on screen now (containers still in the page and not hidden).
const chartsOnScreen = (page) => page.evaluate(() => [...window.__charts]
  .filter(([el]) => el.isConnected && el.getClientRects().length)
  .map(([el, { title, series }]) => ({ where: title || el.closest('figure')?.querySelector('figcaption')?.textContent || '?', series })));

const INCLINE = /(level|[+−-]\d+°)$/;
const styleOf = (s) => JSON.stringify([s.dash, s.marker]);

/// What a line's colour stands for: "baseline" for every baseline, else the line's name without
/// "tuned " (an incline, a motion, or the tuned model itself).
const meaning = (label) => (/^baseline/i.test(label) ? 'baseline' : label.replace(/^tuned /, '') || 'tuned');

function checkScreen(name, charts) {
  assert.ok(charts.length > 0, `${name}: charts drawn`);
  const problems = [];
  const meanings = new Map();
  for (const { where, series } of charts) {
    for (const s of series) {
      const m = s.label === 'tuned' ? 'tuned' : meaning(s.label);
      (meanings.get(s.colour) ?? meanings.set(s.colour, new Set()).get(s.colour)).add(m);
    }
    for (let i = 0; i < series.length; i++)
      for (let j = i + 1; j < series.length; j++) {
        const [a, b] = [series[i], series[j]];
        const sameStyle = styleOf(a) === styleOf(b);
        if (INCLINE.test(a.label) && INCLINE.test(b.label) && meaning(a.label) !== 'baseline' && sameStyle)
          problems.push(`${where}: inclines "${a.label}" and "${b.label}" share dash and marker`);
        if (!sameStyle) continue;
        const [d, vision] = VISIONS.map((v) => [seenDifference(a.colour, b.colour, v), v ?? 'normal vision']).sort((x, y) => x[0] - y[0])[0];
        if (d < MIN_DELTA_E)
          problems.push(`${where}: "${a.label}" ${a.colour} and "${b.label}" ${b.colour}, same dash and marker, ΔE ${d.toFixed(1)} (${vision})`);
      }
  }
  for (const [colour, set] of meanings)
    if (set.size > 1) problems.push(`${colour} stands for ${[...set].join(', ')}`);
  assert.deepEqual([...new Set(problems)], [], `${name}: lines told apart by colour alone`);
}

test('the CIEDE2000 of tests/e2e/cvd.mjs matches Sharma et al. (2005) test data', () => {
  // Pairs 1, 7, 17 and 25 of the paper's Table 1.
  const pairs = [
    [[50, 2.6772, -79.7751], [50, 0, -82.7485], 2.0425],
    [[50, 0, 0], [50, -1, 2], 2.3669],
    [[50, 2.5, 0], [73, 25, -18], 27.1492],
    [[60.2574, -34.0099, 36.2677], [60.4626, -34.1751, 39.4387], 1.2644],
  ];
  for (const [a, b, want] of pairs) assert.ok(Math.abs(deltaE2000(a, b) - want) < 1e-4, `${a} / ${b}`);
  // Machado 2009: red and green collapse for a deuteranope, stay apart for normal vision.
  assert.ok(seenDifference('#d55e00', '#e69f00', 'deuteranopia') < seenDifference('#d55e00', '#e69f00', null));
});

test('tuning screen: inclines by dash and marker, colours apart under simulated CVD, one colour one meaning', async () => {
  const page = await openPage(browser, server);
  await page.addInitScript(recordCharts);
  await page.goto(`${server.url}/#/tune/${patient.id}`);
  await page.waitForSelector('html[data-tuning-complete="true"]', { timeout: 30000 });
  await page.waitForTimeout(300);
  const charts = await chartsOnScreen(page);
  checkScreen('tuning', charts);

  // The legend shows each incline's style as its tuned lines are drawn.
  const keys = await page.$$eval('.plots .legend-key', (els) => els.map((e) => ({ label: e.textContent.trim(), ...e.dataset })));
  const drawn = new Map(charts.flatMap((c) => c.series).filter((s) => /^tuned ./.test(s.label)).map((s) => [s.label.replace(/^tuned /, ''), s]));
  assert.ok(drawn.size >= 6, `incline and motion lines drawn: ${[...drawn.keys()]}`);
  for (const [label, s] of drawn) {
    const key = keys.find((k) => k.label === label);
    assert.ok(key, `a legend key for ${label}: ${keys.map((k) => k.label)}`);
    assert.deepEqual([key.colour, JSON.parse(key.dash), key.marker || null], [s.colour, s.dash, s.marker], `legend key of ${label}`);
  }
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('history comparison and report: lines apart under simulated CVD, one colour one meaning', async () => {
  const page = await openPage(browser, server);
  await page.addInitScript(recordCharts);
  await page.goto(`${server.url}/#/patients/${patient.id}/history`);
  await page.waitForSelector('#compare-figures figure canvas');
  checkScreen('history', await chartsOnScreen(page));

  await page.goto(`${server.url}/#/patients/${patient.id}/report`);
  await page.waitForSelector('[data-report-ready="true"]', { timeout: 20000 });
  checkScreen('report', await chartsOnScreen(page));
  assert.deepEqual(page.errors, []);
  await page.close();
});
