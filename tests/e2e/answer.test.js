// End-to-end tests of the calculator's answer (issue 12) in headless
// Chromium, against the CLI and the page's own downloads as the references:
//   values with units  = the core's parser (`gyrodrift spec --json` reads the same text)
//   default device run = gyrodrift simulate --scenario (the page's download) --breakdown --json
//   threshold time     = the first crossing recomputed here from the downloaded θ(t) CSV,
//                        and `gyrodrift simulate --threshold-deg`
//   compare            = each pinned run's own CLI numbers
//   cost               = run-steps recomputed from the run's plan; the question before large runs
//   layout             = scrollWidth at 390 × 844; accessible names; focus after a run
// Every page must show no console error and make no request outside its origin.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { open, sharedBrowser, runAndWait, assertClose, cli } from './browser.js';

const env = sharedBrowser();

/** `gyrodrift simulate --scenario (sc) --breakdown --json --no-curve …extra`, parsed. */
const simulate = (sc, ...extra) => cli(sc, { extra });

async function withPage(url, fn, viewport = null) {
  const { page, problems } = await open(env.browser.context, url);
  try {
    if (viewport) await page.setViewportSize(viewport);
    await page.evaluate(() => window.gyrodrift?.specReady);
    await fn(page);
  } finally {
    await page.close();
  }
  assert.deepEqual(problems, [], 'console errors or requests outside the origin');
}

const calculator = (hash = '') => `${env.server.url}${hash ? `#${hash}` : ''}`;

/** A displayed number: its full value (data-value) and its text. */
async function shown(page, testid) {
  const el = page.getByTestId(testid);
  return { value: Number(await el.getAttribute('data-value')), text: await el.textContent() };
}

/** The number as the page rounds it: 3 significant digits. */
const sig3 = (x) => Number(x.toPrecision(3));

/** The conversion table's value of line `name` (full value). */
async function line(page, name) {
  await page.evaluate(() => window.gyrodrift.convert());
  const rows = await page.$$eval('[data-testid=sp-lines] tbody tr', (rs) =>
    rs.map((r) => [r.children[0].textContent, Number(r.children[1].dataset.value)]),
  );
  const hit = rows.find(([n]) => n === name);
  assert.ok(hit, `no line "${name}" in ${rows.map(([n]) => n).join(' | ')}`);
  return hit[1];
}

/** Waits for the spec error box and returns its text and the names of the marked controls. */
async function specError(page) {
  await page.waitForFunction(() => !document.querySelector('[data-testid=sp-error]').hidden);
  return {
    text: await page.getByTestId('sp-error').textContent(),
    marked: await page.$$eval('#spec [aria-invalid=true]', (els) => els.map((e) => e.name)),
  };
}

async function specOk(page) {
  await page.evaluate(() => window.gyrodrift.convert());
  await page.waitForFunction(() => document.querySelector('[data-testid=sp-error]').hidden);
}

test('values with units: a typed unit overrides the unit box, a decimal comma is a point, a wrong or unknown unit is an error at its field', async () => {
  await withPage(calculator('noise_mode=spec'), async (page) => {
    const nd = page.getByTestId('sp-noise_density');
    const unit = page.getByTestId('sp-noise_density-unit');
    assert.equal(await nd.getAttribute('type'), 'text', 'a value box can hold a unit');
    await unit.fill('deg/s/rtHz');
    // 5 mdps/√Hz = 0.005 °/s/√Hz; the angle random walk ND·60 = 0.3 °/√h.
    await nd.fill('5 mdps/rtHz');
    await specOk(page);
    assertClose(await line(page, 'noise density ND'), 0.005, 'ND', 1e-12);
    assertClose(await line(page, 'angle random walk N'), 0.3, 'N', 1e-12);
    // A decimal comma is a decimal point.
    await nd.fill('0,005');
    await specOk(page);
    assertClose(await line(page, 'noise density ND'), 0.005, 'ND from 0,005', 1e-12);
    // A typed unit of another dimension than the field's: an error at that field.
    await unit.fill('deg/h');
    await nd.fill('5 mdps/rtHz');
    let e = await specError(page);
    assert.match(e.text, /^rate noise density ND: /);
    assert.ok(e.marked.includes('sp_noise_density'), e.marked.join());
    // An unknown unit typed in the value box: an error at that field, naming the unit.
    await unit.fill('deg/s/rtHz');
    await nd.fill('5 furlongs');
    e = await specError(page);
    assert.match(e.text, /^rate noise density ND: .*unknown unit `furlongs`/);
    assert.ok(e.marked.includes('sp_noise_density'), e.marked.join());
    assert.ok(!e.marked.some((n) => !n.startsWith('sp_noise_density')), e.marked.join());
    // A figure far outside the datasheets' range (5 °/s/√Hz, a unit slip most likely): a warning at the field.
    await nd.fill('5');
    await specOk(page);
    const warn = page.getByTestId('warn-noise_density');
    await warn.waitFor();
    assert.match(await warn.textContent(), /°\/s\/√Hz/);
    await nd.fill('0.005');
    await specOk(page);
    assert.equal(await warn.count(), 0, 'the warning goes with the figure');
  });
});

test('the default page opens on a named device, calibrated; its headline equals the CLI on the downloaded scenario; focus moves to the results', async () => {
  await withPage(calculator(), async (page) => {
    assert.equal(await page.getByTestId('mode-spec').isChecked(), true);
    const device = await page.getByTestId('sp-device').inputValue();
    assert.notEqual(device, '', 'a device is selected');
    const info = await page.getByTestId('sp-device-info').textContent();
    assert.match(info, /bias capture|calibrat/i, info);
    await runAndWait(page);
    assert.equal(await page.evaluate(() => document.activeElement?.id), 'h-results');
    const sc = await page.evaluate(() => window.gyrodrift.result().scenario);
    assert.equal(sc.noise.device, device);
    const ref = simulate(sc);
    const combined = ref.parts.combined;
    const median = await shown(page, 'headline-median');
    const p95 = await shown(page, 'headline-p95');
    assertClose(median.value, combined.final_deg.p50, 'headline median');
    assertClose(p95.value, combined.final_deg.p95, 'headline p95');
    assert.equal(median.text, `${sig3(combined.final_deg.p50)}°`);
    assert.equal(p95.text, `${sig3(combined.final_deg.p95)}°`);
    const headline = await page.getByTestId('headline').textContent();
    assert.match(headline, /^After 60 s: typically .*\(median\), 95 % of runs below .*; mostly /);
    // The shares bar: one segment per type and one for the device's measurement stage
    // (misalignment, full scale, resolution) when it adds anything, the CLI's mean-square
    // shares, largest first, summing to 1.
    const segs = await page.$$eval('[data-testid=shares] .share-bar span', (ss) =>
      ss.map((s) => [s.dataset.kind, Number(s.dataset.value)]),
    );
    /** @type {[string, number][]} */
    const want = ref.headline.shares.map((s) => [s.kind, s.share]);
    const stage = ref.headline.measurement_stage;
    if (stage && stage.share > 0) want.push(['measurement_stage', stage.share]);
    want.sort((a, b) => b[1] - a[1]);
    assert.deepEqual(
      segs.map(([k]) => k),
      want.map(([k]) => k),
    );
    segs.forEach(([k, v], i) => assertClose(v, want[i][1], `share of ${k}`));
    assertClose(
      segs.reduce((a, [, v]) => a + v, 0),
      1,
      'shares sum',
      1e-12,
    );
    // The table's RMS mean: rounded text, full data-value.
    const rms = await shown(page, 'rms-mean-combined');
    assertClose(rms.value, combined.rms_deg.mean, 'RMS mean');
    assert.equal(Number(rms.text), sig3(combined.rms_deg.mean));
  });
});

/** The first time `y` (at `t`, from θ = 0 at t = 0) reaches `x`, linear between points; null: never. */
function firstCrossing(t, y, x) {
  let [t0, y0] = [0, 0];
  for (let j = 0; j < t.length; j++) {
    if (y[j] >= x) return t0 + ((x - y0) / (y[j] - y0)) * (t[j] - t0);
    [t0, y0] = [t[j], y[j]];
  }
  return null;
}

test('threshold: the crossing times equal the downloaded θ(t) curve’s and `simulate --threshold-deg`; "not within the duration" beyond it', async () => {
  await withPage(calculator('runs=50&duration=20&seed=5'), async (page) => {
    await runAndWait(page);
    const sc = await page.evaluate(() => window.gyrodrift.result().scenario);
    // The downloaded CSV's θ(t) block of the combined part.
    const [d] = await Promise.all([page.waitForEvent('download'), page.locator('#dl-csv').click()]);
    const block = readFileSync(await d.path(), 'utf8')
      .split('\n\n')[1]
      .trim()
      .split('\n');
    const cols = block[0].split(',');
    const rows = block.slice(1).map((l) => l.split(',').map(Number));
    const col = (name) => rows.map((r) => r[cols.indexOf(name)]);
    const t = col('t_s');
    const mean = col('combined_mean_deg');
    const x = sig3(0.5 * mean[mean.length - 1]); // reached about half-way
    await page.getByTestId('threshold-deg').fill(String(x));
    await page.getByTestId('threshold-mean').waitFor();
    const cli = simulate(sc, '--threshold-deg', String(x)).parts.combined.threshold;
    for (const [what, series, key] of [
      ['mean', mean, 'mean_s'],
      ['median', col('combined_p50_deg'), 'median_s'],
      ['p95', col('combined_p95_deg'), 'p95_s'],
    ]) {
      const want = firstCrossing(t, series, x);
      assert.ok(want !== null && want > 0 && want < sc.duration, `${what} crosses: ${want}`);
      const got = await shown(page, `threshold-${what}`);
      assertClose(got.value, want, `page ${what} crossing`);
      assertClose(cli[key], want, `CLI ${what} crossing`);
    }
    // The θ(t) chart marks the threshold and each crossing.
    assert.equal(
      await page.locator('#chart-theta').getAttribute('data-marks'),
      'threshold mean median p95',
    );
    // A threshold θ(t) never reaches: said in words, and null in the CLI.
    const far = 1000 * x;
    await page.getByTestId('threshold-deg').fill(String(far));
    await page.getByText('mean not within the duration').waitFor();
    assert.match(
      await page.getByTestId('threshold-time').textContent(),
      /median not within the duration \(20 s\)/,
    );
    const none = simulate(sc, '--threshold-deg', String(far)).parts.combined.threshold;
    assert.deepEqual([none.mean_s, none.median_s, none.p95_s], [null, null, null]);
  });
});

test('a device with cross-axis sensitivity: the measurement stage is a part of its own, in the table, the shares bar and the headline, as the CLI', async () => {
  await withPage(calculator('runs=40&duration=10'), async (page) => {
    await page.getByTestId('sp-device').selectOption('mpu-6050');
    await runAndWait(page);
    const sc = await page.evaluate(() => window.gyrodrift.result().scenario);
    const ref = simulate(sc);
    assert.equal(ref.parts.ms.runs, 1, 'the stage alone runs once');
    assert.equal(await page.getByTestId('headline').textContent(), ref.headline.text);
    // The walk never reaches the MPU-6050's ±2000 °/s, so the full scale is not named.
    assert.equal(ref.parts.ms.clipped_samples, 0, 'nothing beyond the full scale');
    assert.match(ref.headline.text, /the measurement stage: misalignment, resolution \(/);
    const rms = await shown(page, 'rms-mean-ms');
    assertClose(rms.value, ref.parts.ms.rms_deg.mean, 'the stage alone: RMS mean');
    const seg = page.locator('[data-testid=shares] .share-bar span[data-kind=measurement_stage]');
    assertClose(
      Number(await seg.getAttribute('data-value')),
      ref.headline.measurement_stage.share,
      'the stage share',
    );
    const legend = await page.getByTestId('shares').textContent();
    assert.match(legend, /measurement stage \(misalignment, resolution\)/);
  });
});

test('compare: two pinned runs of different devices show two rows with their own numbers and two curves with a legend', async () => {
  await withPage(calculator('runs=40&duration=10'), async (page) => {
    const refs = [];
    for (const device of ['opal-v2', 'mpu-6050']) {
      await page.getByTestId('sp-device').selectOption(device);
      await runAndWait(page);
      const sc = await page.evaluate(() => window.gyrodrift.result().scenario);
      assert.equal(sc.noise.device, device);
      refs.push(simulate(sc).parts.combined.final_deg);
    }
    assert.equal(await page.locator('[data-testid=runs-list] li').count(), 2);
    await page.getByTestId('pin-1').check();
    await page.getByTestId('pin-2').check();
    for (const [i, want] of refs.entries()) {
      const row = page.getByTestId(`compare-row-${i + 1}`);
      const value = async (id) =>
        Number(await row.getByTestId(id).locator('.num').getAttribute('data-value'));
      assertClose(await value('compare-median'), want.p50, `run ${i + 1} median`);
      assertClose(await value('compare-p95'), want.p95, `run ${i + 1} p95`);
    }
    assert.notEqual(refs[0].p50, refs[1].p50, 'the devices differ');
    const labels = await page.locator('[data-testid=compare-table] tbody th').allTextContents();
    assert.match(labels[0], /Opal/);
    assert.match(labels[1], /MPU-6050/);
    // The overlaid chart: two series besides time, named in the legend, in distinct colours.
    const legend = await page.$$eval('#chart-compare .u-legend .u-series', (ss) =>
      ss.slice(1).map((s) => ({
        label: s.querySelector('.u-label')?.textContent ?? '',
        colour: getComputedStyle(s.querySelector('.u-marker')).borderColor,
      })),
    );
    assert.equal(legend.length, 2, JSON.stringify(legend));
    assert.match(legend[0].label, /Opal/);
    assert.match(legend[1].label, /MPU-6050/);
    assert.notEqual(legend[0].colour, legend[1].colour);
    // Every chart has a PNG download.
    const [png] = await Promise.all([
      page.waitForEvent('download'),
      page.getByTestId('chart-compare-png').click(),
    ]);
    const bytes = readFileSync(await png.path());
    assert.deepEqual([...bytes.subarray(0, 4)], [0x89, 0x50, 0x4e, 0x47], 'a PNG file');
    for (const id of ['chart-theta-png', 'chart-signal-png'])
      assert.equal(await page.getByTestId(id).count(), 1, id);
  });
});

test('cost: the estimate counts the plan’s run-steps; above the limits the page asks, and cancelling runs nothing', async () => {
  await withPage(calculator('runs=30&duration=10'), async (page) => {
    await page.getByTestId('cost-run-steps').waitFor();
    const before = Number(await page.getByTestId('cost-run-steps').getAttribute('data-value'));
    await runAndWait(page);
    const plan = await page.evaluate(() => window.gyrodrift.result().plan);
    const steps = plan.parts.reduce((a, p) => a + p.runs * plan.samples, 0);
    assert.equal(before, steps, 'run-steps = Σ runs × samples over the parts');
    // 10 h at 1000 Hz: 3.6·10⁷ samples — above 10 s: the page asks first. The
    // gait is synthesised block by block, so memory stays under the 150 MB
    // the layout promises for 10 h (the per-run curves are most of it).
    await page.locator('[name=duration]').fill('36000');
    await page.locator('[name=fs]').fill('1000');
    await page.locator('[name=runs]').fill('500');
    await page.getByTestId('cost-memory').waitFor();
    const memory = Number(await page.getByTestId('cost-memory').getAttribute('data-value'));
    assert.ok(memory > 0 && memory < 150e6, `${memory} B`);
    assert.ok(Number(await page.getByTestId('cost-seconds').getAttribute('data-value')) > 10);
    const progress = () =>
      page.evaluate(() => document.querySelector('[data-testid=progress]').value);
    const progressBefore = await progress();
    await page.getByTestId('run').click();
    const dialog = page.getByTestId('confirm');
    await dialog.waitFor();
    assert.match(await dialog.textContent(), /run-steps.*\d s .*[kMG]B/s);
    await page.getByTestId('confirm-cancel').click();
    await page.waitForFunction(() => !document.querySelector('[data-testid=confirm]').open);
    // The dialog's `close` event, which the page answers, is queued after
    // `open` turns false: wait for the status it sets rather than race it.
    await page.waitForFunction(() => /not run/.test(document.getElementById('status').textContent));
    assert.equal(await page.getByTestId('run').isDisabled(), false);
    assert.equal(await page.evaluate(() => window.gyrodrift.runs().length), 1, 'nothing ran');
    assert.equal(await progress(), progressBefore, 'no progress: no work started');
  });
});

test('layout and access: 390 px wide after a run, on the calculator and the studies page; every unit control is named', async () => {
  const phone = { width: 390, height: 844 };
  await withPage(
    calculator('runs=20&duration=10'),
    async (page) => {
      await runAndWait(page);
      await page.getByTestId('pin-1').check();
      const w = await page.evaluate(() => document.documentElement.scrollWidth);
      assert.ok(w <= 390, `calculator scrollWidth ${w}`);
      await page.screenshot({ path: path.join(tmpdir(), 'gyrodrift-390.png'), fullPage: true });
    },
    phone,
  );
  await withPage(
    `${env.server.url}study.html#study=magnitude&magnitudes=0,0.5,2&betas=30,90&runs=5&duration=2&fs=64`,
    async (page) => {
      await page.getByTestId('run').click();
      await page.waitForFunction(() => window.gyrodriftStudy.result(), null, { timeout: 60000 });
      const w = await page.evaluate(() => document.documentElement.scrollWidth);
      assert.ok(w <= 390, `study page scrollWidth ${w}`);
    },
    phone,
  );
  await withPage(calculator('noise_mode=types'), async (page) => {
    assert.equal(
      await page.getByRole('combobox', { name: 'residual bias unit', exact: true }).count(),
      1,
    );
    assert.equal(
      await page.getByRole('combobox', { name: 'white noise given as', exact: true }).count(),
      1,
    );
    const names = await page.evaluate(() =>
      [...document.querySelectorAll('#form input, #form select')].map(
        (el) =>
          el.getAttribute('aria-label') ||
          el.labels?.[0]?.textContent?.replace(/\s+/g, ' ').trim() ||
          '',
      ),
    );
    const bare = names.filter((n) => /^(unit|given as)$/i.test(n));
    assert.deepEqual(bare, [], 'controls named only "unit" or "given as"');
  });
});
