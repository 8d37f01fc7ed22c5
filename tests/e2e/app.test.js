// End-to-end tests of the browser calculator in headless Chromium
// (playwright-core + /usr/bin/chromium), against the CLI as the reference.
//
//   node --test tests/e2e/      (needs www/pkg and target/release/gyrodrift; scripts/test.d/60-browser-e2e.sh builds them)
//
// Each test opens a fresh page (with `?test`, which exposes window.gyrodrift);
// every page must show no console error, no page error and make no request
// outside its own origin.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import {
  serve,
  launch,
  open,
  sharedBrowser,
  runAndWait,
  rmsMeans,
  cli,
  KINDS,
  assertClose,
  assertDeepClose,
  cancelAndCheckStopped,
  testUrl,
  assertOnlyOfflineNoise,
} from './browser.js';

const env = sharedBrowser();

/** Opens the page at `#hash`, runs `fn(page)`, then checks the page's problems
 * (except those matching `allow`). */
async function withPage(hash, fn, allow = null) {
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}${hash ? `#${hash}` : ''}`,
  );
  try {
    await fn(page);
  } finally {
    await page.close();
  }
  assert.deepEqual(
    problems.filter((p) => !(allow && allow.test(p))),
    [],
    'console errors or requests outside the origin',
  );
}

test("the paper's four types: every RMS mean equals the CLI breakdown", async () => {
  await withPage('noise_mode=types', async (page) => {
    await runAndWait(page);
    const sc = await page.evaluate(() => window.gyrodrift.scenario());
    // The paper's four-type mode at its levels on the default built-in lower-back gait, 500 runs, 60 s at 128 Hz.
    assert.deepEqual(sc.signal, { gait: { model: 'lower-back' } });
    assert.equal(sc.runs, 500);
    assert.equal(sc.seed, 1);
    const shown = await rmsMeans(page);
    const ref = cli(sc);
    assert.deepEqual(Object.keys(shown).sort(), Object.keys(ref.parts).sort());
    assert.deepEqual(Object.keys(shown).sort(), [...KINDS].sort());
    for (const k of KINDS) assertClose(shown[k], ref.parts[k].rms_deg.mean, `rms-mean-${k}`);
    // The page's own JSON is the scenario it ran.
    const pre = JSON.parse(await page.getByTestId('scenario-json').textContent());
    assert.deepEqual(pre, sc);
    // The caption names the built-in gait.
    assert.match(
      await page.locator('#results-caption').textContent(),
      /^built-in typical stride gait:lower-back; 60 s at 128 Hz/,
    );
    // The JSON download holds every statistic and the θ(t) curves: all equal the CLI's (to 1e-9
    // relative, the tolerance of every page-vs-CLI comparison here).
    const [dl] = await Promise.all([
      page.waitForEvent('download'),
      page.locator('#dl-json').click(),
    ]);
    const file = JSON.parse(await readFile(await dl.path(), 'utf8'));
    const full = cli(sc, { curve: true });
    assertDeepClose(file, full, 'download');
    // The CSV download has a row per part and metric, then the curves.
    const [dc] = await Promise.all([
      page.waitForEvent('download'),
      page.locator('#dl-csv').click(),
    ]);
    const lines = (await readFile(await dc.path(), 'utf8')).trim().split('\n');
    assert.equal(
      lines[0],
      'part,runs,metric,mean_deg,sd_deg,min_deg,p5_deg,p50_deg,p95_deg,max_deg',
    );
    const wnRms = lines.find((l) => l.startsWith('wn,500,rms,')).split(',');
    assert.equal(Number(wnRms[3]), full.parts.wn.rms_deg.mean);
    assert.equal(lines.length, 1 + 15 + 2 + full.parts.combined.curve.t.length);
  });
});

test('1 and 2 workers give identical numbers, equal to the CLI', async () => {
  const hash = 'noise_mode=types&runs=37&seed=9&duration=10&bi_model=gm&bi_sigma=3600&bi_tau=5';
  const results = [];
  for (const w of [1, 2]) {
    await withPage(`${hash}&workers=${w}`, async (page) => {
      await runAndWait(page);
      assert.match(await page.locator('#status').textContent(), new RegExp(`on ${w} worker`));
      // Full summaries (every statistic and the curve), straight from the page's state.
      results.push(await page.evaluate(() => JSON.stringify(window.gyrodrift.result().summaries)));
      if (w === 2) {
        const sc = await page.evaluate(() => window.gyrodrift.scenario());
        assert.equal(sc.noise.bias_instability.gauss_markov.tau, 5);
        const ref = cli(sc);
        const shown = await rmsMeans(page);
        for (const k of KINDS) assertClose(shown[k], ref.parts[k].rms_deg.mean, `rms-mean-${k}`);
      }
    });
  }
  assert.equal(results[0], results[1]);
});

test('Cancel stops the work and the next run works', async (t) => {
  await withPage('noise_mode=types&runs=200000&wn_on=0&rb_on=0&sf_on=0', async (page) => {
    await page.getByTestId('run').click();
    // 1.5·10⁹ run-steps are above the page's limits: it asks first.
    await page.getByTestId('confirm-run').click();
    await page.waitForFunction(
      () => document.querySelector('[data-testid=progress]').value > 0,
      null,
      { timeout: 30000 },
    );
    const ms = await cancelAndCheckStopped(page);
    t.diagnostic(`'cancelled' shown ${ms.toFixed(1)} ms after Cancel`);
    assert.equal(await page.getByTestId('run').isDisabled(), false);
    assert.equal(await page.getByTestId('error').isHidden(), true);
    // The pool restarts: a small run completes.
    await page.locator('input[name=runs]').fill('8');
    await runAndWait(page);
    assert.ok((await rmsMeans(page)).bi > 0);
  });
});

test('bad input shows an error naming the parameter; a Rust panic becomes an error and the pool survives', async () => {
  await withPage(
    'runs=0',
    async (page) => {
      await page.getByTestId('run').click();
      await page.getByTestId('error').waitFor({ state: 'visible' });
      assert.match(await page.getByTestId('error').textContent(), /Monte Carlo runs: must be ≥ 1/);
      // Out of the core's domain though well-formed for the page: the core's message names it.
      await page.locator('input[name=runs]').fill('2000000');
      await page.getByTestId('run').click();
      await page.waitForFunction(() =>
        /runs/.test(document.querySelector('[data-testid=error]').textContent),
      );
      assert.match(
        await page.getByTestId('error').textContent(),
        /^Monte Carlo runs: must be in 1..=1000000 \(got 2000000\)$/,
      );
      // The core's error names the field: its input is marked, until the next run.
      assert.equal(await page.locator('input[name=runs]').getAttribute('aria-invalid'), 'true');
      const message = await page.evaluate(() =>
        window.gyrodrift.panic('deliberate panic for the test').then(
          () => 'no error',
          (e) => e.message,
        ),
      );
      assert.match(message, /Rust panic.*deliberate panic for the test/s);
      await page.locator('input[name=runs]').fill('8');
      await runAndWait(page);
      assert.ok((await rmsMeans(page)).combined > 0);
    },
    /^console error: panicked at .*deliberate panic for the test/s,
  ); // console_error_panic_hook logs the panic, by design
});

test('a share link restores the scenario (datasheet units converted as documented)', async () => {
  const hash =
    'noise_mode=types&sig_kind=constant&wn_unit=arw&wn=0.5&sf_unit=ppm&sf=3000&rb_unit=deg%2Fh&rbx=36&rby=0&rbz=-36&sig_mode=polar&w_mag=90&w_unit=deg%2Fs&w_polar=90&w_azimuth=0&fs=200&bi_on=0';
  await withPage(hash, async (page) => {
    const sc = await page.evaluate(() => window.gyrodrift.scenario());
    const deg = Math.PI / 180;
    assert.equal(sc.fs, 200);
    assertClose(sc.noise.white_noise, (0.5 / 60) * deg * Math.sqrt(200), 'white noise σ from ARW');
    assertClose(sc.noise.scale_factor, 0.003, 'scale factor from ppm');
    assertClose(sc.noise.residual_bias[0], (36 * deg) / 3600, 'bias x from °/h');
    assert.equal(sc.noise.residual_bias[1], 0);
    assertClose(sc.signal.constant.omega[0], 90 * deg, 'ωx from polar');
    assert.ok(Math.abs(sc.signal.constant.omega[2]) < 1e-15);
    assert.equal(sc.noise.bias_instability, undefined);
    // The link the page builds from this state carries the same state.
    const again = await page.evaluate(() => location.hash);
    assert.equal(new URLSearchParams(again.slice(1)).get('wn_unit'), 'arw');
    // Keyboard: Enter in a field runs the scenario; the progress bar ends full.
    await page.locator('input[name=runs]').fill('8');
    await page.locator('input[name=duration]').fill('5');
    await page.locator('input[name=runs]').press('Enter');
    await page.getByTestId('results').waitFor({ state: 'visible' });
    await page.waitForFunction(() => !document.querySelector('[data-testid=run]').disabled);
    assert.equal(await page.getByTestId('progress').evaluate((e) => e.value), 1);
    const ran = await page.evaluate(() => window.gyrodrift.result().scenario);
    const ref = cli(ran);
    const shown = await rmsMeans(page);
    assert.deepEqual(Object.keys(shown).sort(), ['combined', 'rb', 'sf', 'wn']);
    for (const k of Object.keys(shown))
      assertClose(shown[k], ref.parts[k].rms_deg.mean, `rms-mean-${k}`);
  });
});

test('the test hooks exist only with ?test in the URL', async () => {
  const page = await env.browser.context.newPage();
  try {
    for (const [path, hook] of [
      ['', 'gyrodrift'],
      ['study.html', 'gyrodriftStudy'],
    ]) {
      await page.goto(`${env.server.url}${path}#runs=8`);
      await page.waitForSelector('html[data-ready="1"]');
      assert.equal(
        await page.evaluate((h) => typeof window[h], hook),
        'undefined',
        `${path || 'index'} without ?test`,
      );
      await page.goto(testUrl(`${env.server.url}${path}#runs=8`));
      await page.waitForSelector('html[data-ready="1"]');
      assert.equal(
        await page.evaluate((h) => typeof window[h], hook),
        'object',
        `${path || 'index'} with ?test`,
      );
      assert.equal(await page.evaluate(() => location.hash), '#runs=8');
    }
  } finally {
    await page.close();
  }
});

test('after one visit the app works with the network off (service worker)', async () => {
  const own = await serve();
  const { context, stop } = await launch();
  try {
    const { page, problems } = await open(context, `${own.url}#runs=8`);
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.waitForFunction(
      () => !!navigator.serviceWorker.controller || caches.has('gyrodrift-v1'),
    );
    await page.waitForFunction(
      async () => (await (await caches.open('gyrodrift-v1')).keys()).length >= 15,
    );
    own.stop();
    await context.setOffline(true);
    await page.reload();
    await page.waitForSelector('html[data-ready="1"]');
    await runAndWait(page);
    assert.ok((await rmsMeans(page)).combined > 0);
    assertOnlyOfflineNoise(problems);
  } finally {
    await stop();
    own.stop();
  }
});
