// End-to-end tests of the spec mode's "copy as" menu (www/js/formats.js) in
// headless Chromium, against the CLI as the reference: the text shown (and
// downloaded) for each format is `gyrodrift spec … --format ID` to the
// character, so every number is the CLI's to the bit.
// Every page must show no console error and make no request outside its origin.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { sharedBrowser, root, withPage as withPageIn, fillSpec, clearSpec } from './browser.js';

const env = sharedBrowser();
const FORMATS = ['kalibr', 'vins', 'orbslam3', 'matlab', 'gnss-ins-sim'];

/** `gyrodrift spec ARGS --format ID` as printed. */
const cli = (args, id) =>
  execFileSync(path.join(root, 'target/release/gyrodrift'), ['spec', ...args, '--format', id], {
    encoding: 'utf8',
  });

/** @param {string} hash @param {(page: any) => Promise<void>} fn */
const withPage = (hash, fn) => withPageIn(env, hash, fn);

/** The text shown for format `id` once the conversion of the current form is in. */
async function shown(page, id) {
  await page.evaluate(() => window.gyrodrift.convert());
  await page.getByTestId('sp-format').selectOption(id);
  return page.getByTestId('sp-format-text').textContent();
}

test('each format shown for a device preset is `gyrodrift spec --device NAME --format ID`', async () => {
  await withPage('noise_mode=spec&sig_kind=constant&fs=100', async (page) => {
    const options = await page.$$eval('[data-testid=sp-format] option', (os) =>
      os.map((o) => o.value),
    );
    assert.deepEqual(options, FORMATS, 'the core lists the formats');
    for (const device of ['mpu-6050', 'gnss-ins-sim-mid', 'adis16470']) {
      await page.getByTestId('sp-device').selectOption(device);
      for (const id of FORMATS)
        assert.equal(
          await shown(page, id),
          cli(['--device', device, '--fs', '100'], id),
          `${device} ${id}`,
        );
    }
  });
});

test('a typed-in spec in every format equals the CLI, and Download saves the same text', async () => {
  await withPage('noise_mode=spec&sig_kind=constant&fs=128', async (page) => {
    await page.getByTestId('sp-device').selectOption('');
    await clearSpec(page, [
      'noise_density',
      'zero_rate_offset',
      'sensitivity_tolerance',
      'cross_axis',
      'resolution',
      'full_scale',
    ]);
    const fill = (k, v, u) => fillSpec(page, k, v, u);
    await fill('noise_density', '0.008', 'deg/s/rtHz');
    await fill('bias_instability', '8', 'deg/h');
    await fill('correlation_time', '50', 's');
    await fill('cross_axis', '2', '%');
    await fill('full_scale', '2000', 'dps');
    await page.getByTestId('sp-bias').selectOption('duration'); // a 5 s bias capture
    const args = [
      '--capture',
      '5s',
      '--nd',
      '0.008deg/s/rtHz',
      '--bi',
      '8deg/h',
      '--tau',
      '50s',
      '--cross-axis',
      '2%',
      '--full-scale',
      '2000dps',
      '--fs',
      '128',
    ];
    for (const id of FORMATS) assert.equal(await shown(page, id), cli(args, id), id);
    // MATLAB's two-sided NoiseDensity: N·√2 with N = 0.008 °/s/√Hz.
    const m = await shown(page, 'matlab');
    const nd = Number(/'NoiseDensity', ([^,]+),/.exec(m)[1]);
    assert.ok(Math.abs(nd - ((0.008 * Math.PI) / 180) * Math.SQRT2) < 1e-18, String(nd));

    await page.getByTestId('sp-format').selectOption('kalibr');
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.getByTestId('sp-format-download').click(),
    ]);
    assert.equal(download.suggestedFilename(), 'imu.yaml');
    assert.equal(readFileSync(await download.path(), 'utf8'), cli(args, 'kalibr'));
  });
});

test('Copy puts the text on the clipboard; a bad figure clears the texts and marks its field', async () => {
  await env.browser.context.grantPermissions(['clipboard-read', 'clipboard-write']);
  await withPage('noise_mode=spec&sig_kind=constant&fs=100', async (page) => {
    await page.getByTestId('sp-device').selectOption('mpu-6050');
    const text = await shown(page, 'orbslam3');
    await page.getByTestId('sp-format-copy').click();
    await page.waitForFunction(() =>
      /copied/.test(document.getElementById('sp-format-status').textContent),
    );
    assert.equal(await page.evaluate(() => navigator.clipboard.readText()), text);

    await page.getByTestId('sp-noise_density-unit').fill('deg/h');
    await page.evaluate(() => window.gyrodrift.convert());
    assert.equal(await page.getByTestId('sp-format-text').textContent(), '');
    assert.equal(await page.getByTestId('sp-noise_density').getAttribute('aria-invalid'), 'true');
  });
});
