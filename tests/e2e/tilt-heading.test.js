// End-to-end tests of "Split into tilt and heading" (issue 15, point 3) in
// headless Chromium, against the CLI as the reference:
//   tilt and heading of every part = gyrodrift simulate --scenario (the page's JSON) --breakdown --json
//                                    (final median and p95, RMS mean, max mean, and the curve points
//                                    of the table under the chart), to 1e-9 relative, with 1 and 2
//                                    workers, and the two runs' summaries identical
//   a bad vertical                 = an error at the vertical's input (field `vertical`)
//   setVertical (the hook for other sources) = the input, the note of its source, the scenario
// Every page must show no console error and make no request outside its origin.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { open, sharedBrowser, runAndWait, cli, KINDS, assertClose, root } from './browser.js';

const env = sharedBrowser();

/** The paper's four types on the default gait, 100 runs of 20 s, split about a tilted vertical. */
const HASH =
  'noise_mode=types&runs=100&seed=5&duration=20&split_on=1&vertical=' +
  encodeURIComponent('0.3, -0.2, 9.8');

async function withPage(hash, fn) {
  const { page, problems } = await open(env.browser.context, `${env.server.url}#${hash}`);
  try {
    await fn(page);
  } finally {
    await page.close();
  }
  assert.deepEqual(problems, [], 'console errors or requests outside the origin');
}

/** A number the page shows: its full value (data-value). */
async function value(page, testid) {
  const el = page.getByTestId(testid);
  assert.equal(await el.count(), 1, `one ${testid}`);
  return Number(await el.getAttribute('data-value'));
}

/** The rows of the tilt-and-heading curve table of the part shown: [index, t, θ p50, tilt p50, tilt p95, heading p50, heading p95]. */
const curveRows = (page) =>
  page.$$eval('[data-testid=tilt-curve] tbody tr', (rows) =>
    rows.map((r) => [
      Number(r.dataset.index),
      ...Array.from(r.querySelectorAll('[data-value]'), (e) => Number(e.dataset.value)),
    ]),
  );

/** `got` equals `want` (relative 1e-9; an exact zero stays exact). */
function close(got, want, what) {
  if (want === 0) assert.equal(got, 0, what);
  else assertClose(got, want, what);
}

test("tilt and heading of every part equal the CLI's, with 1 and 2 workers alike", async () => {
  const runs = [];
  for (const w of [1, 2]) {
    await withPage(`${HASH}&workers=${w}`, async (page) => {
      await runAndWait(page);
      assert.match(await page.locator('#status').textContent(), new RegExp(`on ${w} worker`));
      // The scenario the page shows carries the vertical, so the CLI reproduces it.
      const sc = JSON.parse(await page.getByTestId('scenario-json').textContent());
      assert.deepEqual(sc.vertical, [0.3, -0.2, 9.8]);
      assert.equal(sc.runs, 100);
      const ref = cli(sc, { curve: true });
      assert.deepEqual(Object.keys(ref.parts).sort(), [...KINDS].sort());
      assert.equal(await page.getByTestId('tilt-heading').isHidden(), false);
      for (const k of KINDS) {
        for (const angle of ['tilt', 'heading']) {
          const want = ref.parts[k][angle];
          assert.ok(want, `the CLI gives ${angle} for ${k}`);
          const at = (what) => value(page, `${angle}-${what}-${k}`);
          close(await at('final-p50'), want.final_deg.p50, `${angle} final median, ${k}`);
          close(await at('final-p95'), want.final_deg.p95, `${angle} final p95, ${k}`);
          close(await at('rms-mean'), want.rms_deg.mean, `${angle} RMS mean, ${k}`);
          close(await at('max-mean'), want.max_deg.mean, `${angle} max mean, ${k}`);
        }
      }
      // A split worth showing: heading and tilt both grow, neither beyond θ.
      const c = ref.parts.combined;
      assert.ok(c.tilt.final_deg.p50 > 0 && c.heading.final_deg.p50 > 0);
      assert.ok(c.heading.final_deg.max <= c.final_deg.max + 1e-12);
      // The curve table of every part (chosen in the chart's part menu) holds the CLI's points.
      for (const [i, k] of KINDS.entries()) {
        await page.locator('#curve-part').selectOption(String(i));
        const rows = await curveRows(page);
        const p = ref.parts[k];
        const n = p.curve.t.length;
        assert.equal(rows.length, 11, `${k}: rows`);
        assert.deepEqual(
          rows.map((r) => r[0]),
          Array.from({ length: 11 }, (_, j) => Math.round((j * (n - 1)) / 10)),
        );
        for (const [j, t, theta, tilt, tilt95, heading, heading95] of rows) {
          const where = `${k} curve point ${j}`;
          close(t, p.curve.t[j], `${where} t`);
          close(theta, p.curve.p50_deg[j], `${where} θ median`);
          close(tilt, p.tilt.curve.p50_deg[j], `${where} tilt median`);
          close(tilt95, p.tilt.curve.p95_deg[j], `${where} tilt p95`);
          close(heading, p.heading.curve.p50_deg[j], `${where} heading median`);
          close(heading95, p.heading.curve.p95_deg[j], `${where} heading p95`);
        }
      }
      assert.equal(
        (await page.locator('#chart-tilt canvas').count()) > 0,
        true,
        'the chart is drawn',
      );
      runs.push(await page.evaluate(() => JSON.stringify(window.gyrodrift.result().summaries)));
    });
  }
  assert.equal(runs[0], runs[1], '1 and 2 workers: the same summaries');
});

test('a bad vertical is an error at its input; setVertical fills it with its source', async () => {
  await withPage('noise_mode=types&runs=10&duration=2&split_on=1', async (page) => {
    const input = page.getByTestId('vertical');
    for (const bad of ['0,0,0', 'up', '1,2']) {
      await input.fill(bad);
      await page.getByTestId('run').click();
      await page.waitForFunction(() => !document.querySelector('[data-testid=error]').hidden);
      assert.match(await page.getByTestId('error').textContent(), /vertical/);
      assert.equal(await input.getAttribute('aria-invalid'), 'true', bad);
    }
    // Another source of the vertical (a recording's accelerometer, a built-in model's) uses the hook.
    await page.evaluate(() => window.gyrodrift.setVertical([0.1, -9.7, 0.2], 'a test'));
    assert.equal(await input.inputValue(), '0.1, -9.7, 0.2');
    assert.equal(await page.getByTestId('vertical-source').textContent(), 'from a test');
    const sc = await page.evaluate(() => window.gyrodrift.scenario());
    assert.deepEqual(sc.vertical, [0.1, -9.7, 0.2]);
    await runAndWait(page);
    assert.equal(await input.getAttribute('aria-invalid'), null);
    // Typing over it: the note of the source goes; the split off: no vertical, no split shown.
    await input.fill('-z');
    assert.equal(await page.getByTestId('vertical-source').textContent(), '');
    assert.equal(await page.getByTestId('vertical-source').isHidden(), true);
    await page.getByTestId('split-on').uncheck();
    assert.equal(await page.evaluate(() => 'vertical' in window.gyrodrift.scenario()), false);
    await runAndWait(page);
    assert.equal(await page.getByTestId('tilt-heading').isHidden(), true);
  });
});

test("a built-in gait offers its model's vertical: the shipped one, and the run splits about it", async () => {
  const models = JSON.parse(readFileSync(path.join(root, 'src/signal/gait/models.json'), 'utf8'));
  const shank = models.models.shank;
  assert.ok(shank?.vertical, 'models.json ships the shank model with a vertical');
  await withPage(
    'sig_kind=gait&gait=shank&noise_mode=types&runs=20&seed=2&duration=10&split_on=1&vertical=z',
    async (page) => {
      const use = page.getByTestId('vertical-use');
      await use.waitFor();
      assert.match(await use.textContent(), /gait:shank/);
      await use.click();
      assert.match(await page.getByTestId('vertical-source').textContent(), /gait:shank/);
      await runAndWait(page);
      const sc = JSON.parse(await page.getByTestId('scenario-json').textContent());
      assert.deepEqual(sc.vertical, shank.vertical, "the scenario's vertical is the shipped one");
      const ref = cli(sc);
      const c = ref.parts.combined;
      close(await value(page, 'heading-final-p50-combined'), c.heading.final_deg.p50, 'heading');
      close(await value(page, 'tilt-final-p50-combined'), c.tilt.final_deg.p50, 'tilt');
    },
  );
});

test("a recording with accelerometer columns offers its first still second's vertical, carried back; one without says why", async () => {
  // 4 s at 100 Hz: 1.5 s turning about z at 1 rad/s, then at rest reading (0.5, -1.2, 9.6) m/s².
  // The still second starts at row 150, and the vertical at the first sample is its
  // reading turned back by the 1.5 rad: R_z(1.5)·a/|a|.
  const acc = [0.5, -1.2, 9.6];
  const rows = ['time,gx,gy,gz,acc_x,acc_y,acc_z'];
  for (let k = 0; k < 400; k++) {
    const [w, a] = k < 150 ? [1, [0, 9.8, 0]] : [0, acc];
    rows.push(`${(k / 100).toFixed(2)},0,0,${w},${a.join(',')}`);
  }
  const norm = Math.hypot(...acc);
  const [x, y, z] = acc.map((a) => a / norm);
  const [c, s] = [Math.cos(1.5), Math.sin(1.5)];
  const want = [c * x - s * y, s * x + c * y, z];
  await withPage('noise_mode=types&runs=10&seed=3&split_on=1&vertical=z', async (page) => {
    await page.getByTestId('csv-input').setInputFiles({
      name: 'still.csv',
      mimeType: 'text/csv',
      buffer: Buffer.from(`${rows.join('\n')}\n`),
    });
    const use = page.getByTestId('vertical-use');
    // until the import answers, the button offers the built-in gait's vertical
    await page.waitForFunction(() =>
      /accelerometer at rest/.test(document.querySelector('#vertical-use')?.textContent ?? ''),
    );
    assert.match(await use.textContent(), /first still second, at 1\.50 s .*rotation of 85\.9°/);
    await use.click();
    await runAndWait(page);
    const sc = JSON.parse(await page.getByTestId('scenario-json').textContent());
    sc.vertical.forEach((v, i) => close(v, want[i], `vertical ${'xyz'[i]}`));
    // the same file without its accelerometer imports, and the page says why there is no vertical
    const bare = rows.map((r) => r.split(',').slice(0, 4).join(','));
    await page.getByTestId('csv-input').setInputFiles({
      name: 'bare.csv',
      mimeType: 'text/csv',
      buffer: Buffer.from(`${bare.join('\n')}\n`),
    });
    const none = page.getByTestId('vertical-none');
    await none.waitFor();
    assert.match(
      await none.textContent(),
      /no accelerometer x, y, z columns among `time`, `gx`, `gy`, `gz`/,
    );
    assert.equal(await use.isHidden(), true);
  });
});
