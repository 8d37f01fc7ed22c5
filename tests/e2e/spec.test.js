// End-to-end tests of the calculator's datasheet-spec mode (www/js/spec.js)
// in headless Chromium, against the CLI as the reference:
//   conversions      = gyrodrift spec … --json
//   device-preset run = gyrodrift simulate --scenario (the page's download) --breakdown --json
//   check my spec    = gyrodrift allan --device NAME --fs --duration --seed --json (same noise, same ADEV)
//   static recording = gyrodrift allan FILE --unit dps --columns 2,3,4 --json
// Every page must show no console error and make no request outside its origin.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync, rmSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import {
  open,
  sharedBrowser,
  runAndWait,
  assertClose,
  assertDeepClose,
  gyrodriftJson,
  withPage as withPageIn,
  fillSpec,
  clearSpec,
  staticCsv,
} from './browser.js';

const env = sharedBrowser();
const RAD_TO_DEG_H = (180 / Math.PI) * 3600;
const CONV = 1e-12; // the page's conversions come from the same library code as the CLI's

const gyrodrift = gyrodriftJson;
/** @param {string} hash @param {(page: any) => Promise<void>} fn */
const withPage = (hash, fn) => withPageIn(env, hash, fn);

/** The conversion table as shown: [{name, value (data-value), shown (text), unit}]. */
async function shownLines(page) {
  return page.$$eval('[data-testid=sp-lines] tbody tr', (rows) =>
    rows.map((r) => ({
      name: r.children[0].textContent,
      value: Number(r.children[1].dataset.value),
      shown: Number(r.children[1].textContent),
      unit: r.children[2].textContent,
    })),
  );
}

/** Waits until the conversion shown is the one for the current form (no pending request). */
async function settle(page) {
  await page.evaluate(() => window.gyrodrift.convert());
}

function assertLines(shown, cliLines, what) {
  assert.deepEqual(
    shown.map((l) => l.name),
    cliLines.map((l) => l.name),
    `${what}: line names`,
  );
  shown.forEach((l, i) => {
    const want = cliLines[i];
    assert.equal(l.unit, want.unit, `${what}: unit of ${l.name}`);
    if (want.value === 0) assert.equal(l.value, 0);
    else {
      assertClose(l.value, want.value, `${what}: ${l.name}`, CONV);
      // The text is the value rounded for reading (3 significant digits).
      assert.equal(l.shown, Number(want.value.toPrecision(3)), `${what}: ${l.name} as printed`);
    }
  });
}

test('conversions shown for the MPU-6050 preset and for a typed-in spec equal `gyrodrift spec --json`', async () => {
  await withPage('noise_mode=spec&sig_kind=constant&fs=100', async (page) => {
    await page.getByTestId('sp-device').selectOption('mpu-6050');
    await settle(page);
    const info = await page.getByTestId('sp-device-info').textContent();
    assert.match(info, /InvenSense PS-MPU-6000A-00, rev 3\.4, §6\.1/);
    // Figures the datasheet lacks are asked for.
    assert.equal(
      await page.getByTestId('sp-bias_instability').getAttribute('placeholder'),
      'not on the datasheet — enter it',
    );
    assert.equal(await page.getByTestId('sp-noise_density').inputValue(), '0.005');
    const ref = gyrodrift('spec', '--device', 'mpu-6050', '--fs', '100', '--json');
    const lines = await shownLines(page);
    assertLines(lines, ref.conversion.lines, 'mpu-6050');
    assert.equal(lines.find((l) => l.name === 'angle random walk N').value, 0.3); // PRESETS.md: ARW 0.30 °/√h, two-sided
    const sent = await page.evaluate(() => window.gyrodrift.scenario().noise);
    assert.deepEqual(sent, { device: 'mpu-6050' });

    // Typed in: one-sided density, B with τ, a 5 s bias capture, a tolerance — at fs = 128 Hz.
    await page.getByTestId('sp-device').selectOption('');
    await page.locator('[name=fs]').fill('128');
    const fill = (k, v, u) => fillSpec(page, k, v, u);
    await clearSpec(page, [
      'noise_density',
      'zero_rate_offset',
      'sensitivity_tolerance',
      'cross_axis',
      'resolution',
      'full_scale',
    ]);
    await fill('noise_density', '0.008', 'deg/s/rtHz');
    await page.locator('[name=sp_reading][value=one_sided]').check();
    await fill('bias_instability', '8', 'deg/h');
    await fill('correlation_time', '50', 's');
    await page.getByTestId('sp-bias').selectOption('duration');
    await fill('sensitivity_tolerance', '1', '%');
    await settle(page);
    const ref2 = gyrodrift(
      'spec',
      '--nd',
      '0.008deg/s/rtHz',
      '--one-sided',
      '--bi',
      '8deg/h',
      '--tau',
      '50s',
      '--capture',
      '5s',
      '--sens-tol',
      '1%',
      '--fs',
      '128',
      '--json',
    );
    assertLines(await shownLines(page), ref2.conversion.lines, 'typed spec');
    const c = await page.evaluate(() => window.gyrodrift.spec().conversion.conversion);
    assertDeepClose(c.model, ref2.conversion.model, 'model', () => CONV);
  });
});

test('a run with a device preset equals `gyrodrift simulate` on the scenario JSON the page downloads', async () => {
  await withPage('noise_mode=spec&sp_device=mpu-6050&runs=12&duration=5&seed=4', async (page) => {
    await page.waitForFunction(
      () => document.querySelector('[data-testid=sp-noise_density]').value === '0.005',
    );
    // The datasheet lacks B: enter it (sent as an override of the preset).
    await page.getByTestId('sp-bias_instability').fill('30');
    await runAndWait(page);
    const [d] = await Promise.all([
      page.waitForEvent('download'),
      page.getByTestId('dl-scenario').click(),
    ]);
    const file = await d.path();
    const sc = JSON.parse(readFileSync(file, 'utf8'));
    assert.deepEqual(sc.noise, {
      device: 'mpu-6050',
      spec: { bias_instability: { value: 30, unit: 'deg/h' } },
    });
    const [dj] = await Promise.all([
      page.waitForEvent('download'),
      page.locator('#dl-json').click(),
    ]);
    const shown = JSON.parse(readFileSync(await dj.path(), 'utf8'));
    const ref = gyrodrift('simulate', '--scenario', file, '--breakdown', '--json');
    assert.ok(Object.keys(ref.parts).length >= 3, Object.keys(ref.parts).join());
    assertDeepClose(shown, ref, 'download'); // every statistic and curve, 1e-9 relative
  });
});

test('check my spec: the plotted ADEV is `gyrodrift allan --device` on the same noise, with the datasheet lines', async () => {
  await withPage(
    'noise_mode=spec&sp_device=adis16470&sig_kind=constant&fs=100&seed=3&sp_check_duration=600',
    async (page) => {
      await page.waitForFunction(
        () => document.querySelector('[data-testid=sp-noise_density]').value !== '',
      );
      await page.getByTestId('check-spec').click();
      await page.waitForFunction(
        () => /done in/.test(document.querySelector('[data-testid=check-status]').textContent),
        null,
        { timeout: 60000 },
      );
      const { checkData: data, check } = await page.evaluate(() => window.gyrodrift.spec());
      const ref = gyrodrift(
        'allan',
        '--device',
        'adis16470',
        '--fs',
        '100',
        '--duration',
        '600',
        '--seed',
        '3',
        '--json',
      );
      const pts = ref.axes[0].adev.points;
      assert.equal(data[0].length, pts.length);
      pts.forEach((p, i) => {
        assert.equal(data[0][i], p.tau);
        assertClose(data[1][i], p.adev * RAD_TO_DEG_H, `ADEV at τ = ${p.tau}`, CONV);
        assertClose(data[2][i], p.ci_low * RAD_TO_DEG_H, `interval low at τ = ${p.tau}`, CONV);
        assertClose(data[3][i], p.ci_high * RAD_TO_DEG_H, `interval high at τ = ${p.tau}`, CONV);
      });
      assertDeepClose(check.report, ref, 'report', () => CONV);
      // The datasheet's N line passes through N at τ = 1 s (slope −½), the B line is flat at 0.664·B.
      const N = check.conversion.lines.find((l) => l.name === 'angle random walk N (SI)').value;
      const floor = check.conversion.lines.find((l) => l.name === 'Allan floor 0.664·B').value;
      const i1 = data[0].findIndex((t) => Math.abs(t - 1.28) < 1e-9); // τ = 128 samples at 100 Hz
      assert.ok(i1 >= 0);
      assertClose(data[4][i1], (N / Math.sqrt(data[0][i1])) * RAD_TO_DEG_H, 'N line', CONV);
      assertClose(data[5][0], floor * RAD_TO_DEG_H, 'floor line', CONV);
      // White noise dominates the short τ: the simulated curve's slope is −½ there.
      const slope = Math.log(data[1][3] / data[1][0]) / Math.log(data[0][3] / data[0][0]);
      assert.ok(Math.abs(slope + 0.5) < 0.03, `slope ${slope}`);
      assert.match(await page.getByTestId('check-fit').textContent(), /°\/√h/);
      // The chart saves as a PNG image.
      const [png] = await Promise.all([
        page.waitForEvent('download'),
        page.getByTestId('chart-check-png').click(),
      ]);
      const head = [...readFileSync(await png.path()).subarray(0, 4)];
      assert.deepEqual(head, [0x89, 0x50, 0x4e, 0x47], 'a PNG file');
    },
  );
});

test('static recording → spec: fitted N equals `gyrodrift allan FILE --json`; "use this spec" fills the form', async () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'gyrodrift-static-'));
  const file = path.join(dir, 'static.csv');
  const fs = 100;
  const sigma = [0.05, 0.03, 0.08]; // °/s per sample
  writeFileSync(file, staticCsv(20000, fs, sigma, { bias: [0.4, -0.2, 1.1] }));
  try {
    await withPage('noise_mode=spec', async (page) => {
      await page.getByTestId('rec-input').setInputFiles(file);
      await page.waitForFunction(
        () => !document.querySelector('[data-testid=use-spec]').disabled,
        null,
        { timeout: 60000 },
      );
      const rec = (await page.evaluate(() => window.gyrodrift.spec())).recording;
      assert.equal(rec.report.fs, fs);
      assert.equal(rec.importReport.units, 'deg/s');
      const ref = gyrodrift(
        'allan',
        file,
        '--fs',
        String(fs),
        '--unit',
        'dps',
        '--columns',
        '2,3,4',
        '--json',
      );
      const shownN = await page.$$eval('[data-testid=rec-fit] tr[data-testid=fit-n] td', (tds) =>
        tds.map((t) => Number(t.dataset.value)),
      );
      assert.equal(shownN.length, 3);
      ref.axes.forEach((a, i) => {
        assertClose(shownN[i], a.fit.n.value, `N, axis ${a.axis}`, CONV);
        // …and N is the white noise's σ/√fs (rad/√s) within 3 % (20 000 samples: the fit's spread is well under 1 %).
        const want = (sigma[i] * Math.PI) / 180 / Math.sqrt(fs);
        assert.ok(
          Math.abs(a.fit.n.value / want - 1) < 0.03,
          `axis ${a.axis}: N ${a.fit.n.value}, σ/√fs ${want}`,
        );
      });
      assertDeepClose(rec.report, ref, 'report', () => CONV);
      // The fit table: every coefficient with its interval, and every warning, as the CLI's JSON.
      for (const k of ['n', 'b', 'floor', 'k']) {
        const cells = await page.$$eval(
          `[data-testid=rec-fit] tr[data-testid=fit-${k}] td`,
          (tds) => tds.map((t) => ({ ...t.dataset, text: t.textContent })),
        );
        ref.axes.forEach((a, i) => {
          const c = a.fit[k];
          if (!c) {
            assert.equal(cells[i].text, 'not identified', `${k}, axis ${a.axis}`);
            return;
          }
          assertClose(Number(cells[i].value), c.value, `${k}, axis ${a.axis}`, CONV);
          assertClose(Number(cells[i].lo), c.interval[0], `${k} low, axis ${a.axis}`, CONV);
          assertClose(Number(cells[i].hi), c.interval[1], `${k} high, axis ${a.axis}`, CONV);
        });
      }
      const shownWarnings = await page.$$eval('[data-testid=rec-fit-warnings] li', (lis) =>
        lis.filter((l) => l.dataset.kind !== 'convention').map((l) => l.textContent),
      );
      assert.deepEqual(shownWarnings, [
        ...ref.warnings.map((w) => `warning: ${w.message}`),
        ...ref.axes.flatMap((a) =>
          a.fit.warnings.map((w) => `warning, axis ${a.axis}: ${w.message}`),
        ),
      ]);
      assert.ok(shownWarnings.length > 0, 'white noise alone: K and B not resolved');
      // Use axis z's figures.
      await page.locator('[name=sp_rec_axis]').selectOption('2');
      await page.getByTestId('use-spec').click();
      await settle(page);
      const z = ref.axes[2].fit;
      assert.equal(
        Number(await page.getByTestId('sp-angle_random_walk').inputValue()),
        z.n.datasheet,
      );
      assert.equal(await page.getByTestId('sp-angle_random_walk-unit').inputValue(), '°/rth');
      assert.equal(await page.getByTestId('sp-noise_density').inputValue(), '');
      const lines = await shownLines(page);
      assertClose(
        lines.find((l) => l.name === 'angle random walk N').value,
        z.n.datasheet,
        'N in the conversion',
        CONV,
      );
      const sent = await page.evaluate(() => window.gyrodrift.scenario().noise);
      assert.equal(sent.spec.angle_random_walk.value, z.n.datasheet);
    });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('bad figures: a unit the field does not take and a negative value name the field', async () => {
  await withPage('noise_mode=spec', async (page) => {
    await page.getByTestId('sp-noise_density').fill('0.005');
    await page.getByTestId('sp-noise_density-unit').fill('deg/s');
    await page.waitForFunction(() => !document.querySelector('[data-testid=sp-error]').hidden);
    const e1 = await page.getByTestId('sp-error').textContent();
    assert.match(e1, /rate noise density ND/);
    assert.match(e1, /noise_density.*expected a noise density/);
    assert.equal(
      await page.getByTestId('sp-noise_density-unit').getAttribute('aria-invalid'),
      'true',
    );
    await page.getByTestId('sp-noise_density-unit').fill('mdps/rtHz');
    await page.waitForFunction(() => document.querySelector('[data-testid=sp-error]').hidden);
    // A unit the parser does not know, in another field: the error's `field`
    // (spec.bias_instability) marks that field's value and unit, and only them.
    await page.getByTestId('sp-bias_instability').fill('8');
    await page.getByTestId('sp-bias_instability-unit').fill('furlongs/h');
    await page.waitForFunction(() => !document.querySelector('[data-testid=sp-error]').hidden);
    assert.match(
      await page.getByTestId('sp-error').textContent(),
      /^bias instability B: .*unknown unit `furlongs`/,
    );
    assert.deepEqual(
      await page.$$eval('#spec [aria-invalid=true]', (els) => els.map((e) => e.name)),
      ['sp_bias_instability', 'sp_bias_instability_unit'],
    );
    await page.getByTestId('sp-bias_instability-unit').fill('deg/h');
    await page.waitForFunction(() => document.querySelector('[data-testid=sp-error]').hidden);
    assert.equal(await page.locator('#spec [aria-invalid]').count(), 0);
    await page.getByTestId('sp-bias_instability').fill('');
    await page.getByTestId('sp-noise_density').fill('-5');
    await page.waitForFunction(() => !document.querySelector('[data-testid=sp-error]').hidden);
    assert.match(
      await page.getByTestId('sp-error').textContent(),
      /rate noise density ND: .*must be ≥ 0/,
    );
    // Running with it reports the field too (the core's `noise_density`): its input is marked,
    // the message is its label's, and nothing runs.
    await page.getByTestId('run').click();
    await page.waitForFunction(() => !document.querySelector('[data-testid=error]').hidden);
    assert.match(await page.getByTestId('error').textContent(), /^rate noise density ND: .*≥ 0/);
    assert.equal(await page.getByTestId('sp-noise_density').getAttribute('aria-invalid'), 'true');
    // A static recording with a bad cell: the importer's error names its line and column.
    const csv = `time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n${Array.from({ length: 20 }, (_, k) => `${(k / 100).toFixed(2)},0.1,${k === 5 ? 'x' : '0'},0`).join('\n')}\n`;
    await page
      .getByTestId('rec-input')
      .setInputFiles({ name: 'bad.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
    await page.waitForFunction(() => !document.querySelector('[data-testid=rec-error]').hidden);
    assert.match(await page.getByTestId('rec-error').textContent(), /bad\.csv: .*line 7.*column 3/);
    assert.equal(await page.getByTestId('use-spec').isDisabled(), true);
  });
});
