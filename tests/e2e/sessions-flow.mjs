// The patient, history, report and assessment views driven end to end in Chromium: create a
// patient and a session, generate two iterations, revert, compare, run a short blinded A/B
// assessment to the reveal, and print the report to PDF. `run(page, base, options)` is shared by
// the ctest test (sessions.test.mjs) and the screenshot script (sessions-screenshots.mjs).
import assert from 'node:assert/strict';

const api = async (page, method, path, body) => page.evaluate(async ({ method, path, body }) => {
  const res = await fetch(path, { method, headers: { 'Content-Type': 'application/json' }, body: body === undefined ? undefined : JSON.stringify(body) });
  return { status: res.status, body: await res.json() };
}, { method, path, body });

/** Sample mean and SD (n − 1), computed here independently of the service. */
function meanSd(xs) {
  const n = xs.length;
  const mean = xs.reduce((a, b) => a + b, 0) / n;
  const sd = Math.sqrt(xs.reduce((a, x) => a + (x - mean) ** 2, 0) / (n - 1));
  return { n, mean, sd };
}

/** Every control in the view has an accessible name and is reachable by Tab. */
async function assertLabelled(page, where) {
  const bad = await page.$$eval('#view button, #view input, #view select, #view textarea, #view a[href]', (els) => els
    .filter((el) => {
      const named = el.getAttribute('aria-label') || el.getAttribute('aria-labelledby')
        || (el.labels && el.labels.length && [...el.labels].some((l) => l.textContent.trim()))
        || (['BUTTON', 'A'].includes(el.tagName) && el.textContent.trim());
      return !named || el.tabIndex < 0 || el.disabled;
    })
    .map((el) => el.outerHTML.slice(0, 120)));
  assert.deepEqual(bad, [], `unlabelled or unreachable controls on ${where}`);
}

async function waitForText(page, selector, text, timeout = 15000) {
  await page.waitForFunction(({ selector, text }) => {
    const el = document.querySelector(selector);
    return el && el.textContent.includes(text);
  }, { selector, text }, { timeout });
}

/**
 * Runs the whole flow. options.shot(name) is called at each screen worth a screenshot.
 * Returns facts the caller may check further ({patientId, pdfPath?}).
 */
export async function run(page, base, { shot = async () => {}, pdfPath = null, log = () => {} } = {}) {
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));

  // ---- Patients: create one from the form, by keyboard only.
  await page.goto(`${base}/#/patients`);
  await page.waitForSelector('#new-patient');
  await page.focus('#patient-name');
  await page.keyboard.type('T.F.');
  await page.keyboard.press('Tab');
  await page.keyboard.type('300'); // out of bounds: the service's 422 names the field and bound
  await page.keyboard.press('Tab');
  await page.selectOption('#patient-side', 'left');
  await page.fill('#patient-notes', 'Case-study style session; experienced with the baseline controller.');
  log('form typed');
  await page.click('#new-patient button[type=submit]');
  await waitForText(page, '#patients-status', 'Mass must be between');
  log('422 shown');
  const bad = await page.textContent('#patients-status');
  assert.match(bad, /20 kg and 250 kg \(300 kg was entered\)/, `the 422 message names the bounds in kg: ${bad}`);
  assert.doesNotMatch(bad, /mass_kg|\[/, `a clinician's sentence, not the API's field: ${bad}`);
  await page.fill('#patient-mass', '86');
  await page.click('#new-patient button[type=submit]');
  await page.waitForFunction(() => /#\/patients\/\d+$/.test(location.hash));
  const patientId = Number((await page.evaluate(() => location.hash)).match(/(\d+)$/)[1]);
  await page.waitForSelector('#patient-title');
  assert.equal(await page.textContent('#patient-title'), 'T.F.');

  log('patient created');
  // A session (date, clinician).
  await page.fill('#session-clinician', 'A. Prosthetist');
  await page.click('#new-session button[type=submit]');
  await page.waitForSelector('#session-table');
  assert.match(await page.textContent('#session-table'), /A\. Prosthetist/);

  log('session');
  // ---- Two iterations, as the tuning screen would record them (its own tests drive the sliders).
  const g1 = await api(page, 'POST', `/api/patients/${patientId}/generate`, { parameters: { push_off_pct: 30 } });
  assert.equal(g1.status, 200, JSON.stringify(g1.body));
  const g2 = await api(page, 'POST', `/api/patients/${patientId}/generate`, { parameters: { stance_flexion_resistance_pct: 20, sit_to_stand_pct: 20 }, revision: g1.body.revision });
  assert.equal(g2.status, 200, JSON.stringify(g2.body));
  await page.goto(`${base}/#/patients/${patientId}`);
  await page.waitForSelector('#session-table');
  await assertLabelled(page, 'the patient page');
  await shot('patient');
  await page.goto(`${base}/#/patients`);
  await page.waitForSelector('#patient-table');
  await assertLabelled(page, 'the patient list');
  await shot('patients');

  // ---- History: both iterations, then revert to the first.
  await page.goto(`${base}/#/patients/${patientId}/history`);
  await page.waitForSelector('#history-table');
  assert.equal((await page.$$('#history-table tbody tr')).length, 2);
  await page.waitForSelector('#compare-figures figure');
  await shot('history');
  await page.click(`button[data-revert="${g1.body.revision}"]`);
  await waitForText(page, '#history-status', 'Reverted');
  // A revert is a new iteration; nothing is rewritten.
  await page.waitForFunction(() => document.querySelectorAll('#history-table tbody tr').length === 3);
  const its = (await api(page, 'GET', `/api/patients/${patientId}/iterations`)).body.iterations;
  const last = its[its.length - 1];
  assert.equal(last.kind, 'revert');
  assert.equal(last.parameters.push_off_pct, 30);
  assert.equal(last.parameters.stance_flexion_resistance_pct, 0, 'reverted to the first iteration\'s values');
  assert.match(await page.textContent(`#history-table tr[data-revision="${last.revision}"]`), /revert to 1/);

  // Compare iteration 1 and 2: exactly the two changed parameters are marked, with their deltas.
  await page.selectOption('#compare-a', String(g1.body.revision));
  await page.selectOption('#compare-b', String(g2.body.revision));
  await waitForText(page, '#compare-summary', 'Changed');
  const changed = await page.$$eval('#compare-table tr.st-changed[data-key]', (trs) => trs.map((t) => t.dataset.key));
  assert.deepEqual(changed.sort(), ['sit_to_stand_pct', 'stance_flexion_resistance_pct', 'stand_to_sit_pct'].sort());
  const delta = await page.textContent('#compare-table tr[data-key="stance_flexion_resistance_pct"] td:last-child');
  assert.match(delta, /\+20/);
  await page.waitForSelector('#compare-figures figure canvas');
  const figures = await page.$$('#compare-figures figure');
  assert.ok(figures.length >= 4, `overlaid figures: ${figures.length}`);
  await assertLabelled(page, 'the history');
  await shot('compare');
  await page.locator('#compare-figures').scrollIntoViewIfNeeded();
  await shot('compare-figures');

  // ---- Blinded A/B: save the tuning as a profile, then baseline against it.
  await page.goto(`${base}/#/patients/${patientId}/assessment`);
  await page.waitForSelector('#save-current');
  await page.fill('#save-current-name', 'tuned');
  await page.click('#save-current button[type=submit]');
  await waitForText(page, '#assessment-status', 'Saved');
  await page.waitForSelector('#assess-b option[value="tuned"]', { state: 'attached' });
  await page.selectOption('#assess-a', 'baseline');
  await page.selectOption('#assess-b', 'tuned');
  await page.fill('#assess-trials', '3');
  await assertLabelled(page, 'the assessment setup');
  await shot('assessment-setup');
  await page.click('#assessment-setup button[type=submit]');
  await page.waitForSelector('#trial-1');

  // Per trial: both presentations exported; the stopwatch measures, then the typed times
  // (known values) override it so the summary can be checked against an independent answer.
  const times = [
    { first: 15.2, second: 14.1, walk: [9.8, 9.4] },
    { first: 16.3, second: 15.0, walk: [10.1, 9.9] },
    { first: 15.75, second: 14.9, walk: [null, null] },
  ];
  const recorded = [];
  for (let n = 1; n <= 3; n++) {
    await page.waitForSelector(`#trial-${n}`);
    const t = times[n - 1];
    for (const [i, word] of ['first', 'second'].entries()) {
      await page.click(`#t${n}-${word}-export`);
      await waitForText(page, `#t${n}-${word}-export-info`, `trial-${n}-${word}`);
      if (n === 1 && word === 'first') {
        // The stopwatch by keyboard: focus, Space to start, Space to stop.
        await page.focus(`#t1-first-sts-toggle`);
        await page.keyboard.press('Space');
        await page.waitForTimeout(350);
        await page.keyboard.press('Space');
        const measured = Number(await page.inputValue('#t1-first-sts-seconds'));
        assert.ok(measured >= 0.3 && measured < 3, `stopwatch measured ${measured} s`);
        await assertLabelled(page, 'a trial');
        await shot('assessment-trial');
      }
      await page.fill(`#t${n}-${word}-sts-seconds`, String(t[word]));
      if (t.walk[i] !== null) await page.fill(`#t${n}-${word}-walk-seconds`, String(t.walk[i]));
      await page.fill(`#t${n}-${word}-notes`, `trial ${n} ${word}: ${word === 'first' ? 'steady' : 'quicker rise'}`);
    }
    const preference = n === 2 ? 'none' : 'second';
    await page.check(`input[name="preference-${n}"][value="${preference}"]`);
    await page.click(`#record-${n}`);
    await waitForText(page, '#assessment-status', `Trial ${n} recorded`);
    recorded.push({ n, preference, ...t });
  }
  // Nothing on the page tells the conditions apart before the reveal.
  const hiddenText = await page.textContent('#assessment-body');
  assert.doesNotMatch(hiddenText, /\b[AB]: (baseline|tuned)/);
  await page.click('#reveal');
  await page.waitForSelector('#assessment-summary');

  // Check the summary against the revealed order, computed here.
  const revealed = (await api(page, 'GET', `/api/patients/${patientId}/assessments`)).body.assessments.find((a) => a.revealed);
  const byCondition = { A: { sts: [], walk: [], preferred: 0 }, B: { sts: [], walk: [], preferred: 0 } };
  for (const r of recorded) {
    const trial = revealed.trials.find((x) => x.index === r.n);
    for (const [i, word] of ['first', 'second'].entries()) {
      const c = byCondition[trial[word].condition];
      c.sts.push(r[word]);
      if (r.walk[i] !== null) c.walk.push(r.walk[i]);
    }
    if (r.preference !== 'none') byCondition[trial[r.preference].condition].preferred += 1;
  }
  for (const c of ['A', 'B']) {
    const sts = meanSd(byCondition[c].sts);
    const cell = await page.textContent(`#assessment-summary tr[data-condition="${c}"] td[data-measure="sit_to_stand_s"]`);
    assert.equal(cell, `${sts.mean.toFixed(2)} ± ${sts.sd.toFixed(2)} s (n = 3)`, `condition ${c} sit-to-stand`);
    const walk = meanSd(byCondition[c].walk);
    const wcell = await page.textContent(`#assessment-summary tr[data-condition="${c}"] td[data-measure="walk_s"]`);
    assert.equal(wcell, `${walk.mean.toFixed(2)} ± ${walk.sd.toFixed(2)} s (n = 2)`, `condition ${c} walk`);
    const pcell = await page.textContent(`#assessment-summary tr[data-condition="${c}"] td[data-measure="preferred"]`);
    assert.equal(pcell, `${byCondition[c].preferred} of 3`);
  }
  assert.match(await page.textContent('#assessment-summary'), /quicker rise/);
  await assertLabelled(page, 'the assessment summary');
  await shot('assessment-summary');

  // ---- Export once, then the report.
  const ex = await api(page, 'POST', `/api/patients/${patientId}/export`, {});
  assert.equal(ex.status, 200, JSON.stringify(ex.body));
  await page.goto(`${base}/#/patients/${patientId}/report`);
  await page.waitForSelector('[data-report-ready="true"]', { timeout: 20000 });
  const reportText = await page.textContent('#report');
  assert.match(reportText, /T\.F\./);
  assert.match(reportText, /86 kg/);
  assert.match(reportText, /A\. Prosthetist/);
  assert.match(reportText, /\+30 %/, 'final push-off');
  assert.match(reportText, new RegExp(ex.body.crc32), 'the export checksum');
  assert.equal((await page.$$('#report-iterations tbody tr')).length, 3);
  assert.ok((await page.$$('#report-figures figure canvas')).length >= 4, 'report figures drawn');
  assert.equal((await page.$$('#report-multiples figure')).length >= 3, true, 'incline small multiples');
  // The small multiples share one y scale (as drawn: each chart's data-y-range), so slopes compare.
  const ranges = await page.$$eval('#report-multiples .plot', (els) => els.map((e) => e.dataset.yRange));
  assert.ok(ranges.every((r) => r && r === ranges[0]), `one y range for every incline: ${ranges.join(' | ')}`);
  const [lo, hi] = ranges[0].split(',').map(Number);
  assert.ok(lo < -1 && hi > 0, `the shared range holds the ankle's plantarflexion torque: ${ranges[0]}`);
  await assertLabelled(page, 'the report');
  await shot('report');
  await page.locator('#report-multiples').scrollIntoViewIfNeeded();
  await shot('report-multiples');
  if (pdfPath) {
    await page.emulateMedia({ media: 'print' });
    await page.pdf({ path: pdfPath, format: 'A4', printBackground: true });
    await page.emulateMedia({ media: 'screen' });
  }
  assert.deepEqual(errors, [], `no page errors: ${errors.join('; ')}`);
  return { patientId };
}
