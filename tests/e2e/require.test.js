// End-to-end tests of "What spec do I need?" (www/js/require.js) and
// "Which device is enough?" (www/js/devices.js) in headless Chromium,
// against the CLI as the reference:
//   requirements = gyrodrift require … --json   (every level, both interval bounds,
//                  every datasheet figure and its bounds, the device's advice)
//   comparison   = gyrodrift compare … --json   (every device's median and p95, both rankings,
//                  the dominant type, the noise density and bias instability conversions)
// to 1e-9 relative (REL) from the data-value attributes; errors at their
// inputs; the sections at 390 px without horizontal scroll.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import {
  sharedBrowser,
  withPage,
  gyrodriftJson,
  assertClose,
  assertDeepClose,
  root,
} from './browser.js';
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

test('requirements on a gait with a device equal `gyrodrift require … --device --uncalibrated --json`', async () => {
  await withPage(env, MOVEMENT, async (page) => {
    // Uncalibrated, the MPU-6050 misses 2°: its scale factor is to improve first, by a
    // factor; its fixed zero-rate offset is another form than the drawn bias searched.
    await fillTarget(page, { deg: 2, at: 20, quantile: 0.9 });
    await page.getByTestId('rq-device').selectOption('mpu-6050');
    await page.getByTestId('rq-uncalibrated').check();
    assert.equal(await runSection(page, 'rq'), '');
    const ref = gyrodriftJson(
      'require',
      ...['--target-deg', '2', '--at', '20', '--quantile', '0.9'],
      ...CLI_MOVEMENT,
      ...['--device', 'mpu-6050', '--uncalibrated', '--json'],
    );
    assert.equal(ref.device.advice.improve_first, 'scale_factor', 'the case this test is about');
    assert.ok(ref.device.advice.improve_by > 1);
    const kinds = Object.keys(ref.kinds);
    assert.deepEqual(kinds.sort(), ['bi', 'rb', 'sf', 'wn'], 'the CLI searched every type');
    for (const k of kinds) {
      const r = ref.kinds[k];
      assertClose(await value(page, `rq-level-${k}`), r.level, `${k} level`);
      assertClose(await value(page, `rq-level-${k}-lo`), r.interval[0], `${k} level low`);
      assertClose(await value(page, `rq-level-${k}-hi`), r.interval[1], `${k} level high`);
      assertClose(await value(page, `rq-value-${k}`), r.value_deg, `${k} θ at the level`);
      for (const [name, f] of Object.entries(r.datasheet)) {
        const id = `rq-fig-${k}-${name}`;
        assertClose(await value(page, id), f.value, id);
        assertClose(await value(page, `${id}-lo`), f.interval[0], `${id} low`);
        assertClose(await value(page, `${id}-hi`), f.interval[1], `${id} high`);
        assert.match(
          await page.getByTestId(id).textContent(),
          new RegExp(f.unit.replace(/[/]/g, '.')),
        );
      }
    }
    // The datasheet units the issue asks for are there.
    for (const id of [
      'rq-fig-wn-noise_density',
      'rq-fig-wn-angle_random_walk',
      'rq-fig-bi-bias_instability',
      'rq-fig-rb-residual_bias_sigma',
      'rq-fig-rb-bias_capture_time',
      'rq-fig-sf-sensitivity_error',
    ])
      assert.equal(await page.getByTestId(id).count(), 1, id);
    const adv = ref.device.advice;
    assertClose(await value(page, 'rq-device-value'), adv.value_deg, 'device θ');
    assertClose(await value(page, 'rq-device-value-lo'), adv.value_interval_deg[0], 'device θ low');
    assertClose(
      await value(page, 'rq-device-value-hi'),
      adv.value_interval_deg[1],
      'device θ high',
    );
    const code = (kind) =>
      ({ residual_bias: 'rb', scale_factor: 'sf', white_noise: 'wn', bias_instability: 'bi' })[
        kind
      ];
    for (const a of adv.kinds) {
      const c = code(a.kind);
      // (exact zeros stay exact: a type the device lacks has share and factor 0)
      assertDeepClose(await value(page, `rq-share-${c}`), 100 * a.share, `${c} share (%)`);
      if (a.factor === null)
        assert.equal(await page.getByTestId(`rq-factor-${c}`).count(), 0, `${c}: no factor`);
      else assertDeepClose(await value(page, `rq-factor-${c}`), a.factor, `${c} factor`);
    }
    assert.equal(
      await page.getByTestId('rq-improve-first').getAttribute('data-kind'),
      adv.improve_first ? code(adv.improve_first) : '',
    );
    if (adv.improve_by !== null)
      assertClose(await value(page, 'rq-improve-by'), adv.improve_by, 'improve by');
    // Progress was counted in simulations and the status says how many.
    assert.match(
      await page.getByTestId('rq-status').textContent(),
      /done in .* s, \d+ simulations in one worker/,
    );
  });
});

test('the RMS metric and a random-walk bias instability equal the CLI too', async () => {
  await withPage(env, MOVEMENT, async (page) => {
    await fillTarget(page, { deg: 2, at: 10, quantile: 0.5 });
    await page.getByTestId('rq-metric').selectOption('rms');
    await page.getByTestId('rq-bi').selectOption('rrw');
    for (const k of ['rb', 'sf']) await page.getByTestId(`rq-kind-${k}`).uncheck();
    assert.equal(await runSection(page, 'rq'), '');
    const ref = gyrodriftJson(
      'require',
      ...['--target-deg', '2', '--at', '10', '--quantile', '0.5', '--metric', 'rms'],
      ...['--kinds', 'wn,bi', '--bi-form', 'rrw'],
      ...CLI_MOVEMENT,
      '--json',
    );
    assert.deepEqual(Object.keys(ref.kinds).sort(), ['bi', 'wn']);
    assert.equal(await page.getByTestId('rq-table-rb').count(), 0);
    for (const k of ['wn', 'bi']) {
      assertClose(await value(page, `rq-level-${k}`), ref.kinds[k].level, `${k} level`);
      assertClose(await value(page, `rq-level-${k}-lo`), ref.kinds[k].interval[0], `${k} low`);
      assertClose(await value(page, `rq-level-${k}-hi`), ref.kinds[k].interval[1], `${k} high`);
    }
    assertClose(
      await value(page, 'rq-fig-bi-rate_random_walk'),
      ref.kinds.bi.datasheet.rate_random_walk.value,
      'K in °/h/√h',
    );
  });
});

test('a bad target, quantile or time is shown at its input; a search can be cancelled', async () => {
  await withPage(env, MOVEMENT, async (page) => {
    await fillTarget(page, { deg: 0, at: 20, quantile: 0.9 });
    assert.match(await runSection(page, 'rq'), /target/);
    assert.deepEqual(await marked(page), ['rq-target']);
    await fillTarget(page, { deg: 5, at: 20, quantile: 1.5 });
    assert.match(await runSection(page, 'rq'), /quantile|fraction/);
    assert.deepEqual(await marked(page), ['rq-quantile']);
    await fillTarget(page, { deg: 5, at: -1, quantile: 0.9 });
    assert.match(await runSection(page, 'rq'), /at|time/);
    assert.deepEqual(await marked(page), ['rq-at']);
    await page.getByTestId('rq-target').fill('');
    assert.match(await runSection(page, 'rq'), /target θ: enter a number/);
    assert.deepEqual(await marked(page), ['rq-target']);
    // Cancel: a long search (many runs) stops at once and the page stays usable.
    await page.locator('[name=runs]').fill('20000');
    await fillTarget(page, { deg: 5, at: 60, quantile: 0.9 });
    await page.getByTestId('rq-run').click();
    await page.waitForFunction(() =>
      /searching/.test(document.querySelector('#rq-status').textContent),
    );
    await page.getByTestId('rq-cancel').click();
    await page.waitForFunction(
      () => document.querySelector('#rq-status').textContent === 'cancelled',
    );
    assert.equal(await page.getByTestId('rq-error').isHidden(), true);
  });
  // A recording of 10 s: a time beyond it names the time.
  await withPage(env, 'noise_mode=types&runs=40', async (page) => {
    await page
      .getByTestId('csv-input')
      .setInputFiles(path.join(root, 'tests/e2e/fixtures/walk_dps.csv'));
    await page.locator('#csv-preview').getByText('gyro_x_dps').waitFor();
    await fillTarget(page, { deg: 5, at: 60, quantile: 0.9 });
    assert.match(await runSection(page, 'rq'), /beyond the signal's 10 s/);
    assert.deepEqual(await marked(page), ['rq-at']);
  });
});

test('device comparison equals `gyrodrift compare … --json`: medians, p95s, rankings, dominant types', async () => {
  const devices = ['mpu-6050', 'bmi270', 'adis16470'];
  await withPage(env, MOVEMENT, async (page) => {
    await chooseDevices(page, devices);
    await page.getByTestId('dv-at').fill('20');
    assert.equal(await runSection(page, 'dv'), '');
    const ref = gyrodriftJson(
      'compare',
      ...['--devices', devices.join(','), '--duration', '20'],
      ...CLI_MOVEMENT,
      ...['--json', '--no-curve'],
    );
    await assertRanking(page, ref.ranking);
    // The chart: one pair of bars per device, the unit on its axis.
    const chart = await page.getByTestId('dv-chart').innerHTML();
    assert.match(chart, /final θ at t = 20 s, °/);
    assert.equal(
      (await page.$$('[data-testid=dv-chart] rect[data-value]')).length,
      2 * devices.length,
    );
    // "use this" switches the calculator to the device.
    await page.getByTestId(`dv-use-${ref.ranking.by_median[0]}`).click();
    const sc = await page.evaluate(() => window.gyrodrift.scenario());
    assert.deepEqual(sc.noise, { device: ref.ranking.by_median[0] });
  });
});

test('both sections fit a 390 px screen without horizontal scroll', async () => {
  await withPage(env, MOVEMENT, async (page) => {
    await page.setViewportSize({ width: 390, height: 800 });
    await page.locator('[name=runs]').fill('20');
    await fillTarget(page, { deg: 5, at: 5, quantile: 0.9 });
    await page.getByTestId('rq-device').selectOption('bmi270');
    assert.equal(await runSection(page, 'rq'), '');
    await page.getByTestId('dv-at').fill('5');
    assert.equal(await runSection(page, 'dv'), '');
    const [scroll, client] = await page.evaluate(() => [
      document.documentElement.scrollWidth,
      document.documentElement.clientWidth,
    ]);
    assert.ok(scroll <= client, `page ${scroll} px wide in a ${client} px screen`);
    if (process.env.SCREENSHOT)
      await page.screenshot({ path: process.env.SCREENSHOT, fullPage: true });
  });
});
