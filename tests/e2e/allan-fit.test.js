// @ts-check
/**
 * The page's fit table against `gyrodrift allan FILE --json` on a static
 * recording with both white noise and a rate random walk (so N and K are
 * fitted): every figure — N, B (and its floor) where reported, K — its
 * 95 % interval and its τ range, to 1e-9 relative via the cells' data
 * attributes, and a figure the CLI does not report is "not identified".
 * And a filtered recording (a 4-sample moving average over white noise):
 * the CLI's band-limited warning of each axis is shown in the fit notes.
 */
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { sharedBrowser, assertClose, gyrodriftJson, staticCsv, withPage } from './browser.js';

const env = sharedBrowser();
const REL = 1e-9; // the bar: page and CLI run the same library code

const gyrodrift = gyrodriftJson;

/**
 * Writes `csv` (a recording at `fs` Hz, °/s in columns 2–4) to a temporary
 * file, loads it into the page's "from a recording" panel, waits for the fit,
 * and runs `fn(page, ref)` with the CLI's `gyrodrift allan FILE --json` of
 * the same file; no console error, no request outside the origin.
 * @param {string} csv @param {number} fs @param {(page: any, ref: any) => Promise<void>} fn
 */
async function withFit(csv, fs, fn) {
  const dir = mkdtempSync(path.join(tmpdir(), 'gyrodrift-allan-fit-'));
  const file = path.join(dir, 'recording.csv');
  writeFileSync(file, csv);
  try {
    await withPage(env, 'noise_mode=spec', async (page) => {
      await page.getByTestId('rec-input').setInputFiles(file);
      await page.waitForFunction(
        () => !document.querySelector('[data-testid=use-spec]').disabled,
        null,
        { timeout: 120000 },
      );
      const args = ['--fs', String(fs), '--unit', 'dps', '--columns', '2,3,4', '--json'];
      await fn(page, gyrodrift('allan', file, ...args));
    });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

test('fit table equals `gyrodrift allan FILE --json`: N, B, K, their intervals and τ ranges', async () => {
  const fs = 100; // Hz
  // N = σ/√fs = 0.005 °/√s; K = step·√fs ≈ 0.004 °/s/√s: they cross at √3·N/K ≈ 2 s.
  const csv = staticCsv(60000, fs, [0.05, 0.05, 0.05], {
    bias: [0.3, -0.1, 0.7],
    step: [4e-4, 6e-4, 3e-4],
    seed: 2024n,
  });
  await withFit(csv, fs, async (page, ref) => {
    assert.ok(
      ref.axes.every((/** @type {any} */ a) => a.fit.n && a.fit.k),
      'the recording has N and K on every axis',
    );
    for (const k of ['n', 'b', 'floor', 'k']) {
      const cells = await page.$$eval(`[data-testid=rec-fit] tr[data-testid=fit-${k}] td`, (tds) =>
        tds.map((t) => ({ ...t.dataset, text: t.textContent })),
      );
      assert.ok(cells.length >= 3, `${k}: a cell per axis`);
      ref.axes.forEach((/** @type {any} */ a, /** @type {number} */ i) => {
        const c = a.fit[k];
        const cell = cells[i];
        if (!c) {
          assert.equal(cell.text, 'not identified', `${k}, axis ${a.axis}`);
          assert.equal(cell.value, undefined, `${k}, axis ${a.axis}: no value`);
          return;
        }
        const what = `${k}, axis ${a.axis}`;
        assertClose(Number(cell.value), c.value, what, REL);
        assertClose(Number(cell.lo), c.interval[0], `${what}: interval low`, REL);
        assertClose(Number(cell.hi), c.interval[1], `${what}: interval high`, REL);
        assertClose(Number(cell.tau0), c.tau_range[0], `${what}: τ range start`, REL);
        assertClose(Number(cell.tau1), c.tau_range[1], `${what}: τ range end`, REL);
        assert.ok(
          c.interval[0] <= c.value && c.value <= c.interval[1],
          `${what} inside its interval`,
        );
        assert.ok(cell.text.includes(c.datasheet_unit), `${what}: its unit is shown`);
      });
    }
    const shownWarnings = await page.$$eval('[data-testid=rec-fit-warnings] li', (lis) =>
      lis.filter((l) => l.dataset.kind !== 'convention').map((l) => l.textContent),
    );
    assert.deepEqual(shownWarnings, [
      ...ref.warnings.map((/** @type {any} */ w) => `warning: ${w.message}`),
      ...ref.axes.flatMap((/** @type {any} */ a) =>
        a.fit.warnings.map((/** @type {any} */ w) => `warning, axis ${a.axis}: ${w.message}`),
      ),
    ]);
    if (process.env.SCREENSHOT)
      await page.screenshot({ path: process.env.SCREENSHOT, fullPage: true });
  });
});

/**
 * A recording of white noise through a 4-sample moving average, °/s
 * (a seeded LCG + Box–Muller): band-limited data.
 * @param {number} n @param {number} fs @param {number} sigma
 */
function filteredCsv(n, fs, sigma) {
  let st = 77n;
  const u = () => {
    st = (st * 6364136223846793005n + 1442695040888963407n) & ((1n << 64n) - 1n);
    return (Number(st >> 11n) + 0.5) / 2 ** 53;
  };
  const g = () => Math.sqrt(-2 * Math.log(u())) * Math.cos(2 * Math.PI * u());
  /** @type {number[][]} */
  const last = [[], [], []];
  const rows = ['time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps'];
  for (let k = 0; k < n + 3; k++) {
    last.forEach((l) => {
      l.push(sigma * g());
      if (l.length > 4) l.shift();
    });
    if (k >= 3)
      rows.push(
        [
          ((k - 3) / fs).toFixed(2),
          ...last.map((l) => (l.reduce((a, b) => a + b, 0) / 4).toPrecision(10)),
        ].join(','),
      );
  }
  return `${rows.join('\n')}\n`;
}

test('a filtered recording: the band-limited warning is in the fit table, as `gyrodrift allan --json` says', async () => {
  const fs = 100; // Hz
  await withFit(filteredCsv(60000, fs, 0.05), fs, async (page, ref) => {
    const band = ref.axes.map((/** @type {any} */ a) =>
      a.fit.warnings.find((/** @type {any} */ w) => w.kind === 'band_limited'),
    );
    assert.ok(band.every(Boolean), 'the CLI warns on every axis');
    const shown = await page.$$eval('[data-testid=rec-fit-warnings] li', (lis) =>
      lis.map((l) => ({ kind: l.dataset.kind, text: l.textContent })),
    );
    ref.axes.forEach((/** @type {any} */ a, /** @type {number} */ i) => {
      const text = `warning, axis ${a.axis}: ${band[i].message}`;
      assert.ok(
        shown.some((w) => w.kind === 'band_limited' && w.text === text),
        `axis ${a.axis}: "${text}" shown`,
      );
    });
  });
});
