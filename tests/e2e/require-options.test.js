// End-to-end tests of the options of "What spec do I need?" (www/js/require.js)
// and "Which device is enough?" (www/js/devices.js) that the CLI has, in
// headless Chromium against the CLI as the reference, to 1e-9 relative (REL)
// from the data-value attributes:
//   residual bias along a fixed direction = gyrodrift require --rb-direction X,Y,Z --json
//   the bias-capture time for a typed noise density = gyrodrift require --nd Q --json
//   uncalibrated devices = gyrodrift compare --uncalibrated --json
//   devices on a recording at t = gyrodrift compare --csv (the recording's first t s) --json
// and bad input marked at its own input.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { sharedBrowser, withPage, gyrodriftJson, assertClose } from './browser.js';
import {
  MOVEMENT,
  CLI_MOVEMENT,
  value,
  runSection,
  marked,
  assertRanking,
  chooseDevices,
  fillTarget,
} from './sections.js';

const env = sharedBrowser();
/** Fills the requirement form and searches only the residual bias. */
async function residualBiasOnly(page, { deg, at, quantile }) {
  await fillTarget(page, { deg, at, quantile });
  for (const k of ['wn', 'bi', 'sf']) await page.getByTestId(`rq-kind-${k}`).uncheck();
}

/** Every number of kind `k`'s table equals the CLI's requirement `r`. */
async function assertRequirement(page, k, r) {
  assertClose(await value(page, `rq-level-${k}`), r.level, `${k} level`);
  assertClose(await value(page, `rq-level-${k}-lo`), r.interval[0], `${k} level low`);
  assertClose(await value(page, `rq-level-${k}-hi`), r.interval[1], `${k} level high`);
  assertClose(await value(page, `rq-value-${k}`), r.value_deg, `${k} θ at the level`);
  for (const [name, f] of Object.entries(r.datasheet)) {
    const id = `rq-fig-${k}-${name}`;
    assertClose(await value(page, id), f.value, id);
    assertClose(await value(page, `${id}-lo`), f.interval[0], `${id} low`);
    assertClose(await value(page, `${id}-hi`), f.interval[1], `${id} high`);
  }
}

test('a fixed residual bias along X,Y,Z equals `gyrodrift require --rb-direction X,Y,Z --json`', async () => {
  await withPage(env, MOVEMENT, async (page) => {
    await residualBiasOnly(page, { deg: 2, at: 20, quantile: 0.9 });
    assert.equal(await page.getByTestId('rq-rb-direction').isHidden(), true, 'drawn: no direction');
    await page.getByTestId('rq-rb').selectOption('fixed');
    await page.getByTestId('rq-rb-direction').fill('1, -2, 0.5');
    assert.equal(await runSection(page, 'rq'), '');
    const ref = gyrodriftJson(
      'require',
      ...['--target-deg', '2', '--at', '20', '--quantile', '0.9', '--kinds', 'rb'],
      ...['--rb-direction', '1,-2,0.5'],
      ...CLI_MOVEMENT,
      '--json',
    );
    assert.deepEqual(ref.kinds.rb.knob, { residual_bias_fixed: { direction: [1, -2, 0.5] } });
    assert.ok('residual_bias' in ref.kinds.rb.datasheet, 'the fixed form has its |b| figure');
    await assertRequirement(page, 'rb', ref.kinds.rb);
    assert.match(await page.locator('#rq-out h3').first().textContent(), /along \(1, -2, 0\.5\)/);
    // Drawn per run again: a different search, the CLI's without --rb-direction.
    await page.getByTestId('rq-rb').selectOption('drawn');
    assert.equal(await runSection(page, 'rq'), '');
    const drawn = gyrodriftJson(
      'require',
      ...['--target-deg', '2', '--at', '20', '--quantile', '0.9', '--kinds', 'rb'],
      ...CLI_MOVEMENT,
      '--json',
    );
    assert.equal(drawn.kinds.rb.knob, 'residual_bias_drawn');
    await assertRequirement(page, 'rb', drawn.kinds.rb);
  });
});

test('the bias-capture time for a typed 5 mdps/rtHz equals `gyrodrift require --nd 5mdps/rtHz`', async () => {
  await withPage(env, MOVEMENT, async (page) => {
    await residualBiasOnly(page, { deg: 2, at: 20, quantile: 0.9 });
    await page.getByTestId('rq-nd').fill('5 mdps/rtHz');
    assert.equal(await runSection(page, 'rq'), '');
    const ref = gyrodriftJson(
      'require',
      ...['--target-deg', '2', '--at', '20', '--quantile', '0.9', '--kinds', 'rb'],
      ...['--nd', '5mdps/rtHz'],
      ...CLI_MOVEMENT,
      '--json',
    );
    // 5 mdps/√Hz = 5e-3·π/180 rad/s/√Hz (the parser's number, not a copy of it)
    assertClose(ref.noise_density_for_capture, (5e-3 * Math.PI) / 180, 'the CLI read --nd');
    assertClose(await value(page, 'rq-nd-used'), ref.noise_density_for_capture, 'noise density');
    assert.ok('bias_capture_time' in ref.kinds.rb.datasheet, 'a capture time with --nd');
    await assertRequirement(page, 'rb', ref.kinds.rb);
    // A bare number is in °/s/√Hz: 0.005 is the same density, so the same capture time.
    await page.getByTestId('rq-nd').fill('0.005');
    assert.equal(await runSection(page, 'rq'), '');
    assertClose(await value(page, 'rq-nd-used'), ref.noise_density_for_capture, 'bare number');
    const t = ref.kinds.rb.datasheet.bias_capture_time;
    assertClose(await value(page, 'rq-fig-rb-bias_capture_time'), t.value, 'capture time');
    // Without a density or a device there is no capture time to give.
    await page.getByTestId('rq-nd').fill('');
    assert.equal(await runSection(page, 'rq'), '');
    assert.equal(await page.getByTestId('rq-fig-rb-bias_capture_time').count(), 0);
    assert.equal(await page.getByTestId('rq-nd-used').count(), 0);
  });
});

test('a bad direction or noise density is marked at its own input with what was expected', async () => {
  await withPage(env, MOVEMENT, async (page) => {
    await residualBiasOnly(page, { deg: 2, at: 5, quantile: 0.9 });
    await page.getByTestId('rq-rb').selectOption('fixed');
    const bad = [
      ['0,0,0', /non-zero, finite direction X,Y,Z/],
      ['1,2', /expected three numbers X,Y,Z, got 2/],
      ['fast', /expected three numbers X,Y,Z, got 1/],
      ['1,fast,0', /item 2 "fast" is not a number/],
      ['1,,0', /item 2 "" is not a number/],
    ];
    for (const [text, why] of bad) {
      await page.getByTestId('rq-rb-direction').fill(text);
      const error = await runSection(page, 'rq');
      assert.match(error, why, text);
      assert.match(error, /^direction X,Y,Z/, `${text}: the error names its input`);
      assert.deepEqual(await marked(page), ['rq-rb-direction'], text);
      assert.equal(await page.getByTestId('rq-out').isHidden(), true, `${text}: no answer`);
    }
    // typing clears the mark
    await page.getByTestId('rq-rb-direction').fill('0,0,1');
    assert.deepEqual(await marked(page), []);
    for (const [text, why] of [
      ['fast', /`fast` does not start with a number \(expected e\.g\. `0\.005 deg\/s\/rtHz`\)/],
      ['8 deg/h', /`deg\/h` is an angular rate; expected a noise density/],
      ['5 dps', /`dps` is an angular rate; expected a noise density/],
    ]) {
      await page.getByTestId('rq-nd').fill(text);
      const error = await runSection(page, 'rq');
      assert.match(error, why, text);
      assert.match(error, /^noise density for the bias-capture time/, `${text}: names its input`);
      assert.deepEqual(await marked(page), ['rq-nd'], text);
    }
  });
});

test('uncalibrated devices equal `gyrodrift compare --uncalibrated --json`', async () => {
  const devices = ['mpu-6050', 'bmi270', 'adis16470'];
  const cliCompare = (...extra) =>
    gyrodriftJson(
      'compare',
      ...['--devices', devices.join(','), '--duration', '20'],
      ...CLI_MOVEMENT,
      ...['--json', '--no-curve', ...extra],
    ).ranking;
  await withPage(env, MOVEMENT, async (page) => {
    await chooseDevices(page, devices);
    await page.getByTestId('dv-at').fill('20');
    await page.getByTestId('dv-uncalibrated').check();
    assert.equal(await runSection(page, 'dv'), '');
    const ref = cliCompare('--uncalibrated');
    const calibrated = cliCompare();
    // the case this test is about: the zero-rate offset changes the answer
    const mpu = (r) => r.devices.find((e) => e.device === 'mpu-6050');
    assert.ok(mpu(ref).median_deg > 2 * mpu(calibrated).median_deg, 'the offset dominates');
    await assertRanking(page, ref);
    assert.match(await page.locator('#dv-out p.help').first().textContent(), /uncalibrated/);
    // "use this" keeps the calibration: the calculator's noise is the CLI's --uncalibrated device.
    await page.getByTestId(`dv-use-${ref.by_median[0]}`).click();
    const sc = await page.evaluate(() => window.gyrodrift.scenario());
    assert.deepEqual(sc.noise, { device: ref.by_median[0], calibration: 'uncalibrated' });
    // Calibrated again: the CLI without the flag.
    await page.getByTestId('dv-uncalibrated').uncheck();
    assert.equal(await runSection(page, 'dv'), '');
    await assertRanking(page, calibrated);
    assert.match(
      await page.locator('#dv-out p.help').first().textContent(),
      /bias capture at rest/,
    );
  });
});

test('devices on a recording at t simulate its first t seconds: `gyrodrift compare --csv` on them', async () => {
  // A 10 s recording at 100 Hz (a time column, rates in °/s) of a swinging
  // sensor; the CLI runs a recording its whole length (its --duration is for
  // synthetic signals), so its reference for t is a file of the first t s.
  const rows = (n) => [
    'time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps',
    ...Array.from({ length: n }, (_, k) => {
      const t = k / 100;
      const w = [
        30 * Math.sin(2 * Math.PI * t),
        20 * Math.cos(2 * Math.PI * t) + 5,
        10 * Math.sin(4 * Math.PI * t),
      ];
      return `${t.toFixed(2)},${w.map((x) => x.toFixed(5)).join(',')}`;
    }),
  ];
  const dir = mkdtempSync(path.join(tmpdir(), 'gyrodrift-dv-'));
  const file = (name, n) => {
    const f = path.join(dir, name);
    writeFileSync(f, `${rows(n).join('\n')}\n`);
    return f;
  };
  const devices = ['mpu-6050', 'bmi270'];
  const cliCompare = (csv) =>
    gyrodriftJson(
      'compare',
      ...['--devices', devices.join(','), '--csv', csv, '--runs', '40', '--seed', '3'],
      ...['--json', '--no-curve'],
    ).ranking;
  try {
    const first4 = cliCompare(file('first4.csv', 400));
    const whole = cliCompare(file('whole.csv', 1000));
    assert.notEqual(first4.devices[0].median_deg, whole.devices[0].median_deg, 't matters');
    await withPage(env, 'noise_mode=types&runs=40&seed=3', async (page) => {
      await page.getByTestId('csv-input').setInputFiles({
        name: 'swing.csv',
        mimeType: 'text/csv',
        buffer: Buffer.from(`${rows(1000).join('\n')}\n`),
      });
      await page.locator('#csv-preview').getByText('gyro_x_dps').waitFor();
      await chooseDevices(page, devices);
      await page.getByTestId('dv-at').fill('4');
      assert.equal(await runSection(page, 'dv'), '');
      await assertRanking(page, first4);
      const caption = await page.locator('#dv-out p.help').first().textContent();
      assert.match(caption, /^final θ at t = 4 s, the recording's first 4 s,/);
      assert.match(await page.getByTestId('dv-chart').innerHTML(), /final θ at t = 4 s, °/);
      // t = the recording's length: all of it, as the CLI runs it.
      await page.getByTestId('dv-at').fill('10');
      assert.equal(await runSection(page, 'dv'), '');
      await assertRanking(page, whole);
      // beyond it: an error at the t input naming the recording's length
      await page.getByTestId('dv-at').fill('12');
      assert.match(await runSection(page, 'dv'), /^at time t, s: .*beyond the signal's 10 s/);
      assert.deepEqual(
        await page.$$eval('#dv-form [aria-invalid=true]', (els) =>
          els.map((e) => e.dataset.testid),
        ),
        ['dv-at'],
      );
    });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
