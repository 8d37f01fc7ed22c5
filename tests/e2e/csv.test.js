// End-to-end tests of CSV recordings in the page: upload, preview of what
// the importer detected, overrides, a run equal to the CLI on the same
// samples, and a malformed file whose error names the line and column.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { open, sharedBrowser, runAndWait, rmsMeans, cli, root } from './browser.js';

const fixture = (name) => path.join(root, 'tests/e2e/fixtures', name);
const env = sharedBrowser();

test('a CSV recording: detected columns, units and rate; the run equals the CLI on the same samples', async () => {
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}#noise_mode=types&runs=40&bi_on=0`,
  );
  await page.getByTestId('csv-input').setInputFiles(fixture('walk_dps.csv'));
  const preview = page.locator('#csv-preview');
  await preview.getByText('gyro_x_dps').waitFor();
  const text = await preview.textContent();
  assert.match(text, /deg\/s \(from the header\)/);
  assert.match(text, /100 Hz \(from the time column\)/);
  assert.match(text, /1000 samples/);
  await runAndWait(page);
  const sc = await page.evaluate(() => window.gyrodrift.scenario());
  // The samples are the file's values in rad/s (independent reading of the fixture).
  const rows = readFileSync(fixture('walk_dps.csv'), 'utf8')
    .trim()
    .split('\n')
    .slice(1)
    .map((l) => l.split(',').map(Number));
  assert.equal(sc.signal.samples.fs, 100);
  assert.equal(sc.signal.samples.omega.length, rows.length);
  for (const k of [0, 1, 517, 999]) {
    for (let a = 0; a < 3; a++) {
      assert.ok(
        Math.abs(sc.signal.samples.omega[k][a] - (rows[k][a + 1] * Math.PI) / 180) <= 1e-15 * 2,
        `sample ${k} axis ${a}`,
      );
    }
  }
  // The JSON download holds the samples (the core's plan leaves them out of
  // its answer; the pool puts the page's back).
  const [d] = await Promise.all([page.waitForEvent('download'), page.locator('#dl-json').click()]);
  const saved = JSON.parse(readFileSync(await d.path(), 'utf8'));
  assert.deepEqual(saved.scenario.signal.samples, JSON.parse(JSON.stringify(sc.signal.samples)));
  // The scenario shown on the page gives the samples' count, not their rows.
  const onPage = JSON.parse(await page.getByTestId('scenario-json').textContent());
  assert.match(onPage.signal.samples.omega, /^1000 samples \[x, y, z\] in rad\/s/);
  assert.equal(onPage.signal.samples.fs, 100);
  const ref = cli(sc);
  const shown = await rmsMeans(page);
  assert.deepEqual(Object.keys(shown).sort(), ['combined', 'rb', 'sf', 'wn']);
  for (const k of Object.keys(shown)) {
    const want = ref.parts[k].rms_deg.mean;
    assert.ok(
      Math.abs(shown[k] - want) <= 1e-9 * Math.abs(want),
      `rms-mean-${k}: page ${shown[k]}, CLI ${want}`,
    );
  }
  // Override the rate: the file is imported again at 50 Hz (twice as long).
  await page.getByTestId('csv-fs').fill('50');
  await preview.getByText('50 Hz (as you set it)').waitFor();
  const sc50 = await page.evaluate(() => window.gyrodrift.scenario());
  assert.equal(sc50.signal.samples.fs, 50);
  await page.close();
  assert.deepEqual(problems, []);
});

test('a malformed CSV shows an error naming the line and the column', async () => {
  const { page, problems } = await open(env.browser.context, env.server.url);
  await page.getByTestId('csv-input').setInputFiles(fixture('bad_cell.csv'));
  // in the import panel, beside the drop zone (tests/e2e/import.test.js checks where)
  await page.getByTestId('csv-error').waitFor({ state: 'visible' });
  const msg = await page.getByTestId('csv-error').textContent();
  assert.match(msg, /bad_cell\.csv/);
  assert.match(msg, /line 7/);
  assert.match(msg, /column 3/);
  assert.match(msg, /oops/);
  // Nothing was loaded: Run says so instead of running an old signal.
  await page.evaluate(() => {
    document.querySelector('input[name=sig_kind][value=csv]').click();
  });
  await page.getByTestId('run').click();
  await page.waitForFunction(() =>
    /choose or drop a CSV/.test(document.querySelector('[data-testid=error]').textContent),
  );
  await page.close();
  assert.deepEqual(problems, []);
});

test('a long import shows its size and progress and can be cancelled; the next file then reads and runs', async () => {
  // 2 M rows (≈ 75 MB): about a second of reading, then the typical stride: time to press Cancel.
  const big = path.join(mkdtempSync(path.join(tmpdir(), 'gd-')), 'long.csv');
  const rows = ['t,wx,wy,wz'];
  for (let k = 0; k < 2_000_000; k++) rows.push(`${k / 500},${Math.sin(k / 300)},0.1,-0.2`);
  writeFileSync(big, rows.join('\n'));
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}#noise_mode=types&runs=40&bi_on=0`,
  );
  await page.evaluate(() => document.querySelector('input[name=sig_kind][value=csv]').click());
  await page.getByTestId('csv-input').setInputFiles(big);
  const cancel = page.getByTestId('csv-cancel');
  await cancel.waitFor({ state: 'visible' });
  assert.match(
    await page.locator('#csv-status').textContent(),
    /reading long\.csv \(\d+\.?\d* MB\): \d+ % of it…/,
  );
  // the share read moves on (or the rows are read and the typical stride is being found)
  await page.waitForFunction(() =>
    /: [1-9]\d* % of it…|read; finding its typical stride…/.test(
      document.querySelector('#csv-status').textContent,
    ),
  );
  await cancel.click();
  await page.locator('#csv-status').getByText('Reading long.csv was cancelled').waitFor();
  assert.equal(await cancel.isHidden(), true);
  assert.equal(await page.getByTestId('csv-error').isHidden(), true);
  // Nothing was loaded: Run says the file did not import.
  await page.getByTestId('run').click();
  await page.waitForFunction(() =>
    /long\.csv did not import yet/.test(document.querySelector('[data-testid=error]').textContent),
  );
  // The next file reads and runs (the pool's workers were not stopped with the import's).
  await page.getByTestId('csv-input').setInputFiles(fixture('walk_dps.csv'));
  await page.locator('#csv-preview').getByText('1000 samples').waitFor();
  await runAndWait(page);
  assert.match(await page.getByTestId('headline').textContent(), /After 10 s/);
  await page.close();
  assert.deepEqual(problems, []);
});
