// End-to-end tests of the import panel with real-export shapes
// (tests/fixtures/csv, written by tests/fixtures/make_csv_fixtures.py): the
// importer's questions are asked in the panel beside the drop zone, the
// answers are given in its controls (data-testid csv-sensor, csv-fs,
// csv-gyro-x/y/z, csv-segment, csv-stride-average), and every run equals
// `gyrodrift simulate --csv FILE` with the same answers as flags, to 1e-9
// relative on every RMS mean. The page's numbers are read at full
// precision from each cell's data-value.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { open, sharedBrowser, runAndWait, cli, root, assertClose } from './browser.js';

const fixture = (name) => path.join(root, 'tests/fixtures/csv', name);
const env = sharedBrowser();

/**
 * The RMS means the page shows, by kind, at full precision: each cell's
 * data-value (its text is rounded for reading).
 */
async function pageMeans(page) {
  const means = await page.evaluate(() => {
    const r = window.gyrodrift.result();
    return Object.fromEntries(
      r.plan.parts.map((p) => {
        const cell = document.querySelector(`[data-testid=rms-mean-${p.kind}][data-value]`);
        return [p.kind, cell ? Number(cell.getAttribute('data-value')) : null];
      }),
    );
  });
  for (const [k, v] of Object.entries(means))
    assert.ok(Number.isFinite(v), `data-value of rms-mean-${k}`);
  return means;
}

/** The CLI flags of the page scenario's noise (the paper's four types). */
function noiseFlags(n) {
  const v = (x) => (Array.isArray(x) ? x.join(',') : String(x));
  const out = [];
  if (n.residual_bias) {
    assert.ok(Array.isArray(n.residual_bias), 'a fixed residual bias');
    out.push('--rb', v(n.residual_bias));
  }
  if (n.scale_factor !== undefined) out.push('--sf', v(n.scale_factor));
  if (n.white_noise !== undefined) out.push('--wn', v(n.white_noise));
  const bi = n.bias_instability;
  if (bi?.random_walk) out.push('--bi-step', v(bi.random_walk.step));
  if (bi?.rate_random_walk) out.push('--bi-rrw', v(bi.rate_random_walk.k));
  if (bi?.gauss_markov) out.push('--bi-gm', `${bi.gauss_markov.sigma},${bi.gauss_markov.tau}`);
  return out;
}

/** `gyrodrift simulate --csv FILE ANSWERS…` with the page scenario's noise, runs and seed. */
function cliCsv(file, answers, sc) {
  const args = ['simulate', '--csv', file, ...answers, ...noiseFlags(sc.noise)];
  args.push('--runs', String(sc.runs), '--seed', String(sc.seed));
  args.push('--breakdown', '--json', '--no-curve');
  const out = execFileSync(path.join(root, 'target/release/gyrodrift'), args, {
    encoding: 'utf8',
    stdio: ['ignore', 'pipe', 'pipe'],
    maxBuffer: 1 << 28,
  });
  return JSON.parse(out);
}

/**
 * Runs the page and checks every RMS mean against the CLI on `file` with
 * the flags `answers`, and against the CLI on the page's own scenario JSON
 * (which carries the samples, not the file).
 */
async function runEqualsCli(page, file, answers) {
  await runAndWait(page);
  const sc = await page.evaluate(() => window.gyrodrift.scenario());
  const shown = await pageMeans(page);
  for (const [what, ref] of [
    [`simulate --csv ${path.basename(file)} ${answers.join(' ')}`, cliCsv(file, answers, sc)],
    ['simulate --scenario (the page JSON)', cli(sc)],
  ]) {
    assert.deepEqual(Object.keys(shown).sort(), Object.keys(ref.parts).sort(), what);
    for (const k of Object.keys(shown))
      assertClose(shown[k], ref.parts[k].rms_deg.mean, `${what}: rms mean ${k}`);
  }
  return sc;
}

/**
 * The import panel and every error element hold no `--` followed by a
 * letter (a command-line flag); an import error is in the panel, beside the
 * drop zone, and the page's own error box is empty.
 */
async function assertErrorsInPanel(page) {
  const seen = await page.evaluate(() => {
    const box = (e) => e.getBoundingClientRect().toJSON();
    const panel = document.querySelector('[data-testid=csv-panel]');
    const err = document.querySelector('[data-testid=csv-error]');
    return {
      texts: [
        panel.innerText,
        ...[...document.querySelectorAll('.error, [role=alert]')].map((e) => e.textContent),
      ],
      inPanel: panel.contains(err) && !err.hidden,
      pageError: document.querySelector('[data-testid=error]').textContent,
      drop: box(document.getElementById('drop')),
      err: box(err),
    };
  });
  for (const t of seen.texts) assert.doesNotMatch(t, /--[A-Za-z]/, `a flag in: ${t}`);
  assert.ok(seen.inPanel, 'the import error is shown in the import panel');
  assert.equal(seen.pageError, '', 'the page error box stays empty');
  // beside the drop zone: to its right, its top within the drop zone's height
  assert.ok(
    seen.err.left >= seen.drop.right,
    `error at x ${seen.err.left}, drop zone ends at ${seen.drop.right}`,
  );
  assert.ok(
    seen.err.top <= seen.drop.bottom,
    `error at y ${seen.err.top}, drop zone ends at ${seen.drop.bottom}`,
  );
}

const focused = (page) => page.evaluate(() => document.activeElement?.dataset?.testid ?? '');
const errorText = (page) => page.getByTestId('csv-error').textContent();

/** Waits until the panel's error says `re` (and shows). */
async function errorSays(page, re) {
  await page.waitForFunction((src) => {
    const e = document.querySelector('[data-testid=csv-error]');
    return !e.hidden && new RegExp(src).test(e.textContent);
  }, re.source);
}

/** Waits until the panel's found table says `text` (an import without error). */
async function found(page, text) {
  await page.locator('#csv-preview').getByText(text).first().waitFor();
  assert.equal(await page.getByTestId('csv-error').isHidden(), true);
}

test('two sensors without a time column: choose the sensor, type its rate, run = CLI', async () => {
  const file = fixture('two_sensors_no_time.csv');
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}#noise_mode=types&runs=40`,
  );
  await page.getByTestId('csv-input').setInputFiles(file);
  await errorSays(page, /choose one with sensor/);
  assert.match(await errorText(page), /`left_sensor`, `right_sensor`/);
  assert.equal(
    await focused(page),
    'csv-error',
    'the error after the choice of a file takes the focus',
  );
  assert.equal(await page.getByTestId('csv-sensor').getAttribute('aria-invalid'), 'true');
  await assertErrorsInPanel(page);
  await page.getByTestId('csv-sensor').focus();
  await page.getByTestId('csv-sensor').selectOption('right_sensor');
  await errorSays(page, /give fs/);
  assert.equal(await focused(page), 'csv-sensor', 'an answer keeps the focus');
  assert.equal(await page.getByTestId('csv-fs').getAttribute('aria-invalid'), 'true');
  await assertErrorsInPanel(page);
  await page.getByTestId('csv-fs').fill('128');
  await found(page, '128 Hz (as you set it)');
  assert.equal(await focused(page), 'csv-fs');
  await runEqualsCli(page, file, ['--sensor', 'right_sensor', '--fs', '128']);
  await page.close();
  assert.deepEqual(problems, []);
});

test('an MT Manager export with an empty SampleTimeFine: its rate read off VelInc / Acc, shown as guessed; run = CLI', async () => {
  const file = fixture('mtmanager_empty_sampletimefine.txt');
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}#noise_mode=types&runs=40`,
  );
  await page.getByTestId('csv-input').setInputFiles(file);
  // No time, no rate above the header: the increments say 0.0981 m/s over 9.81 m/s² = 0.01 s.
  await found(page, '100 Hz (guessed — check it)');
  assert.equal(await page.getByTestId('csv-fs').inputValue(), '100');
  assert.notEqual(await page.getByTestId('csv-fs').getAttribute('aria-invalid'), 'true');
  const text = await page.locator('#csv-preview').textContent();
  for (const t of [
    'SampleTimeFine (col 2): empty',
    'DeviceId: 00B4F00D',
    'Coordinate system: ENU',
    '2 dropped packet(s)',
    'sampling rate 100 Hz read off VelInc / Acc',
  ])
    assert.ok(text.includes(t), `found table lacks ${t}: ${text}`);
  await runEqualsCli(page, file, []);
  // Typed, the rate is the user's.
  await page.getByTestId('csv-fs').fill('100');
  await found(page, '100 Hz (as you set it)');
  await runEqualsCli(page, file, ['--fs', '100']);
  // The panel's long column list wraps on a phone: nothing wider than 390 px.
  await page.setViewportSize({ width: 390, height: 844 });
  const wide = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(wide <= 390, `scrollWidth ${wide} at 390 px with the import panel filled`);
  await page.close();
  assert.deepEqual(problems, []);
});

test('a phone export: choose the three gyro columns, the time column is found; run = CLI', async () => {
  const file = fixture('phone_attr.csv');
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}#noise_mode=types&runs=40`,
  );
  await page.getByTestId('csv-input').setInputFiles(file);
  await errorSays(page, /no gyro columns found/);
  await assertErrorsInPanel(page);
  assert.equal(await page.getByTestId('csv-gyro-x').isVisible(), true);
  for (const [a, col] of [
    ['x', '3'],
    ['y', '4'],
    ['z', '5'],
  ])
    await page.getByTestId(`csv-gyro-${a}`).selectOption(col);
  await found(page, 'attr_time (col 2), ms (guessed), since 1970');
  await found(page, '50 Hz (from the time column)');
  // 47 gaps over 0.1 s: 48 segments, the longest (the 21st) used, never interpolated across a gap
  assert.equal(await page.getByTestId('csv-segment').inputValue(), '21');
  assert.equal(await page.getByTestId('csv-segment').locator('option').count(), 48);
  const sc = await runEqualsCli(page, file, ['--gyro-cols', '3,4,5']);
  assert.equal(sc.signal.samples.omega.length, 500);
  // another segment: imported again at once, as the CLI's --segment reads it
  await page.getByTestId('csv-segment').selectOption('3');
  await page.waitForFunction(() => window.gyrodrift.scenario().signal.samples.omega.length !== 500);
  const inspect = JSON.parse(
    execFileSync(
      path.join(root, 'target/release/gyrodrift'),
      ['inspect', file, '--gyro-cols', '3,4,5', '--segment', '3', '--json'],
      { encoding: 'utf8' },
    ),
  );
  const sc3 = await page.evaluate(() => window.gyrodrift.scenario());
  assert.equal(sc3.signal.samples.omega.length, inspect.import.samples);
  await page.close();
  assert.deepEqual(problems, []);
});

/**
 * Uploads an MT Manager export `file` (its rate `fs` guessed from VelInc / Acc), confirms
 * `fs`, ticks the typical stride and checks the run against the CLI.
 */
async function strideAverage(file, fs) {
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}#noise_mode=types&runs=40`,
  );
  await page.getByTestId('csv-input').setInputFiles(file);
  await found(page, `${fs} Hz (guessed — check it)`);
  await page.getByTestId('csv-fs').fill(String(fs));
  await found(page, `${fs} Hz (as you set it)`);
  const box = page.getByTestId('csv-stride-average');
  assert.equal(await box.isEnabled(), true);
  await box.check();
  const info = await page.getByTestId('csv-stride-info').textContent();
  assert.match(
    info,
    /\d+ steady strides, stride time [\d.]+ ± [\d.]+ s; resynthesised for 60 s at 128 Hz/,
  );
  const sc = await runEqualsCli(page, file, ['--fs', String(fs), '--stride-average']);
  assert.equal(sc.signal.samples.stride_average, true);
  assert.equal(sc.duration, 60);
  assert.equal(sc.fs, 128);
  await page.close();
  assert.deepEqual(problems, []);
}

test('the typical stride of an uploaded walk equals simulate --csv F --stride-average', async () => {
  await strideAverage(fixture('mtmanager_empty_sampletimefine.txt'), 100);
});

const shank = path.join(root, '../shared/data/gait-movingreality/pp12_1Reg_rightshank.txt');
test(
  'the typical stride of the shared MT Manager shank recording equals the CLI',
  { skip: !existsSync(shank) && 'needs ../shared/data' },
  async () => {
    await strideAverage(shank, 100);
  },
);

test('a malformed file: its error is in the panel, names line and column, no flag', async () => {
  const bad = path.join(root, 'tests/e2e/fixtures/bad_cell.csv');
  assert.ok(readFileSync(bad, 'utf8').includes('oops'));
  const { page, problems } = await open(env.browser.context, env.server.url);
  await page.getByTestId('csv-input').setInputFiles(bad);
  await errorSays(page, /line 7, column 3/);
  await assertErrorsInPanel(page);
  await page.close();
  assert.deepEqual(problems, []);
});
