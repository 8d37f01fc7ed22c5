// @ts-check
/**
 * What the e2e files of the calculator's "What spec do I need?" and "Which
 * device is enough?" sections share: their movement (page hash and the
 * CLI's flags), reading a number's full value, running a section, the
 * marked inputs, and the comparison table against the CLI's ranking.
 */
import assert from 'node:assert/strict';
import { assertClose } from './browser.js';

/** The movement of both sections: a built-in gait at 100 Hz, 100 runs (seconds in the page). */
export const MOVEMENT = 'noise_mode=types&sig_kind=gait&gait=shank&fs=100&runs=100&seed=3';
export const CLI_MOVEMENT = [
  '--signal',
  'gait:shank',
  '--fs',
  '100',
  '--runs',
  '100',
  '--seed',
  '3',
];

/** The full value of the number `testid` (its data-value). */
export async function value(page, testid) {
  const el = page.getByTestId(testid);
  assert.equal(await el.count(), 1, `${testid} is shown once`);
  return Number(await el.getAttribute('data-value'));
}

/** Clicks a section's run button and waits until it is idle again; returns its error text. */
export async function runSection(page, prefix, timeout = 120000) {
  await page.getByTestId(`${prefix}-run`).click();
  await page.waitForFunction(
    (p) => document.querySelector(`[data-testid=${p}-cancel]`).disabled,
    prefix,
    { timeout },
  );
  return (await page.getByTestId(`${prefix}-error`).textContent()) || '';
}

/** The controls marked invalid in the requirement form (their data-testid). */
export const marked = (page) =>
  page.$$eval('#rq-form [aria-invalid=true]', (els) => els.map((e) => e.dataset.testid));

/** The comparison table's rows and numbers equal the CLI's `ranking` `ref`. */
export async function assertRanking(page, ref) {
  const rows = await page.$$eval('[data-testid=dv-table] tbody tr', (rs) =>
    rs.map((r) => ({
      device: r.dataset.device,
      p95Rank: Number(r.children[4].textContent),
      dominant: r.children[5].dataset.kind,
    })),
  );
  assert.deepEqual(
    rows.map((r) => r.device),
    ref.by_median,
    'ranked by median',
  );
  assert.deepEqual(
    rows
      .slice()
      .sort((a, b) => a.p95Rank - b.p95Rank)
      .map((r) => r.device),
    ref.by_p95,
    'ranked by p95',
  );
  for (const e of ref.devices) {
    assertClose(await value(page, `dv-median-${e.device}`), e.median_deg, `${e.device} median`);
    assertClose(await value(page, `dv-p95-${e.device}`), e.p95_deg, `${e.device} p95`);
    const row = rows.find((r) => r.device === e.device);
    assert.equal(row.dominant, e.dominant ?? '', `${e.device} dominant`);
    const nd = e.conversion.lines.find((l) => l.name === 'noise density ND');
    assertClose(await value(page, `dv-nd-${e.device}`), nd.value, `${e.device} noise density`);
    const bi = e.conversion.lines.find((l) => l.name === 'bias instability B');
    if (bi) assertClose(await value(page, `dv-bi-${e.device}`), bi.value, `${e.device} B`);
    else assert.equal(await page.getByTestId(`dv-bi-${e.device}`).count(), 0, 'not on the sheet');
    // The errors left out for want of a figure, as the CLI's conversion lists them.
    const missing = e.conversion.not_simulated;
    assert.ok(Array.isArray(missing), `${e.device}: the CLI lists what is not simulated`);
    assert.equal(
      await page.getByTestId(`dv-not-simulated-${e.device}`).textContent(),
      missing.length ? missing.join(', ') : '—',
      `${e.device} not simulated`,
    );
  }
}

/** Checks exactly `devices` in the comparison. */
export async function chooseDevices(page, devices) {
  for (const box of await page.$$('#dv-devices input')) await box.uncheck();
  for (const d of devices) await page.getByTestId(`dv-device-${d}`).check();
}

/** Fills the requirement form. */
export async function fillTarget(page, { deg, at, quantile }) {
  await page.getByTestId('rq-target').fill(String(deg));
  await page.getByTestId('rq-at').fill(String(at));
  await page.getByTestId('rq-quantile').fill(String(quantile));
}
