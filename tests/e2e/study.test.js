// End-to-end tests of the study page (www/study.html) in headless Chromium,
// against `gyrodrift study NAME --params FILE --json|--csv` as the reference:
// the page's parameters (the library's study::NAME::Params, shown and
// downloadable) go to the CLI unchanged, and the page's table and CSV must
// be the CLI's. Studies are kept small (2 cores; a few seconds each).
//
// Pages are opened with `?test` (window.gyrodriftStudy). Every page must
// show no console error, no page error and make no request outside its own
// origin.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import {
  serve,
  launch,
  open,
  sharedBrowser,
  root,
  assertDeepClose,
  cliStudy,
  cancelAndCheckStopped,
  testUrl,
  assertOnlyOfflineNoise,
} from './browser.js';

const env = sharedBrowser();

/** Opens study.html at `#hash`, runs `fn(page)`, then checks the page's problems. */
async function withPage(hash, fn) {
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}study.html${hash ? `#${hash}` : ''}`,
  );
  try {
    await fn(page);
  } finally {
    await page.close();
  }
  assert.deepEqual(problems, [], 'console errors or requests outside the origin');
}

/** Clicks Run and waits for the results (or an error); returns {name, params (as downloaded), table, csv}. */
async function runStudy(page, timeout = 60000) {
  await page.getByTestId('run').click();
  await page.waitForFunction(
    () => {
      const r = window.gyrodriftStudy.result();
      const e = document.querySelector('[data-testid=error]');
      return !document.querySelector('[data-testid=run]').disabled && (r || !e.hidden);
    },
    null,
    { timeout },
  );
  const err = await page.getByTestId('error').textContent();
  if (err) throw new Error(`the page shows an error: ${err}`);
  return page.evaluate(() => {
    const r = window.gyrodriftStudy.result();
    return {
      name: r.name,
      params: JSON.parse(window.gyrodriftStudy.paramsJson()),
      table: JSON.parse(JSON.stringify(r.table)),
      csv: r.csv,
    };
  });
}

/** The page's JSON and CSV downloads. */
async function downloads(page) {
  const [dj] = await Promise.all([
    page.waitForEvent('download'),
    page.getByTestId('dl-json').click(),
  ]);
  const [dc] = await Promise.all([
    page.waitForEvent('download'),
    page.getByTestId('dl-csv').click(),
  ]);
  return {
    json: JSON.parse(await readFile(await dj.path(), 'utf8')),
    csv: await readFile(await dc.path(), 'utf8'),
  };
}

/** The page's study equals the CLI's on the same parameters: the JSON download to
 * 1e-9 relative on every number (`tolerance` widens it where stated), and the
 * CSV download byte for byte when `exactCsv`. */
async function assertEqualsCli(page, r, { tolerance, exactCsv = true } = {}) {
  const { json, csv } = await downloads(page);
  assert.deepEqual(json, r.table);
  const ref = cliStudy(r.name, r.params, 'json');
  assertDeepClose(json, ref, r.name, tolerance);
  const refCsv = cliStudy(r.name, r.params, 'csv');
  if (exactCsv) assert.equal(csv, refCsv, 'CSV download = gyrodrift study --csv');
  else {
    // Same columns and rows; cells equal as text, or as numbers to the JSON's tolerance of their column.
    const [got, want] = [csv, refCsv].map((t) =>
      t
        .trim()
        .split('\n')
        .map((l) => l.split(',')),
    );
    assert.deepEqual(got[0], want[0], 'CSV columns');
    assert.equal(got.length, want.length, 'CSV rows');
    for (let i = 1; i < want.length; i++) {
      want[i].forEach((w, j) => {
        if (got[i][j] === w) return;
        assertDeepClose(Number(got[i][j]), Number(w), `csv row ${i} ${want[0][j]}`, () =>
          tolerance(want[0][j]),
        );
      });
    }
  }
  return ref;
}

test('magnitude: plots with units, table and downloads equal `gyrodrift study magnitude` (1 worker = 2 workers)', async () => {
  // (β = 30° and 90°: at β = 0 the error does not depend on |ω|, the straight-line fit is of a
  // constant and its slope (~1e-14) and R² are rounding noise, which differs between native and
  // wasm — nalgebra's SVD calls hypot, the platform libm natively and Rust's libm in wasm.)
  const hash = 'study=magnitude&magnitudes=0,0.5,2&betas=30,90&runs=20&duration=5&fs=64&seed=3';
  const tables = [];
  for (const w of [1, 2]) {
    await withPage(`${hash}&workers=${w}`, async (page) => {
      const r = await runStudy(page);
      assert.match(await page.getByTestId('status').textContent(), new RegExp(`on ${w} worker`));
      assert.deepEqual(r.params.magnitudes, [0, 0.5, 2]);
      assert.equal(r.params.runs, 20);
      assert.equal(r.table.rows.length, (2 + 3) * 3); // rb at 2 β + sf, wn, bi; 3 |ω| each
      tables.push(JSON.stringify(r.table));
      if (w === 2) {
        const ref = await assertEqualsCli(page, r);
        // The page's plots: RB by β and the other types, every axis with its unit.
        const axes = await page.evaluate(() => window.gyrodriftStudy.axes());
        assert.deepEqual(axes, [
          ['|ω|, rad/s', 'mean RMS error, °'],
          ['|ω|, rad/s', 'mean RMS error, °'],
        ]);
        // The HTML table has the CLI's CSV columns (each header names its identifier in
        // data-column) and one row per CSV row; the headers read as words with units.
        const columns = cliStudy(r.name, r.params, 'csv').split('\n')[0].split(',');
        const head = await page.$$eval('[data-testid=table] thead th', (ths) =>
          ths.map((th) => [th.dataset.column, th.textContent]),
        );
        assert.deepEqual(
          head.map(([c]) => c),
          columns,
        );
        assert.deepEqual(
          Object.fromEntries(head.filter(([c]) => ['rms_mean_deg', 'magnitude'].includes(c))),
          { rms_mean_deg: 'RMS mean, °', magnitude: '|ω|, rad/s' },
        );
        for (const [c, text] of head) assert.doesNotMatch(text, /_/, `header of ${c}: ${text}`);
        assert.equal(await page.locator('[data-testid=table] tbody tr').count(), ref.rows.length);
      }
    });
  }
  assert.equal(tables[0], tables[1], '1 and 2 workers give the same table');
});

test('sphere: equals the CLI; the heat map has its colour bar in ° and the largest RB error at the marked bias direction', async () => {
  await withPage(
    'study=sphere&ring_step=30&equator_step=30&runs=8&duration=5&fs=64&k_sf=0&k_bi=0&bdx=0.2&bdy=-0.5&bdz=1&workers=2',
    async (page) => {
      const r = await runStudy(page);
      assert.deepEqual(r.params.kinds, ['residual_bias', 'white_noise']);
      // Kruskal–Wallis p (statrs' χ² tail) is computed with the platform's exp/ln natively and
      // Rust's libm port in wasm: allow 1e-12 relative on those p-values only; every other number 1e-9
      // (and, on this build, the CSV — which holds no p-value — byte for byte).
      const ref = await assertEqualsCli(page, r, {
        tolerance: (where) => (/kruskal_p$/.test(where) ? 1e-12 : 1e-9),
      });
      assert.equal(r.table.rows.length, 2 * ref.directions);
      assert.equal(
        await page.getByTestId('rows-shown').textContent(),
        `rows 1–${r.table.rows.length} of ${r.table.rows.length}`,
      );
      assert.ok(await page.locator('#map-box').isVisible());
      const probe = await page.evaluate(() => {
        const m = window.gyrodriftStudy.map();
        const ctx = document.querySelector('[data-testid=map]').getContext('2d');
        const b = window.gyrodriftStudy.result().params.bias_direction;
        const at = (v) => {
          const { px, py } = m.pixelOf(v);
          return {
            rgb: Array.from(
              ctx.getImageData(Math.round(px), Math.round(py), 1, 1).data.slice(0, 3),
            ),
            value: m.valueAt(px, py).value,
          };
        };
        const rows = window.gyrodriftStudy.result().table.rows.filter((r) => r.kind === 'rb');
        const low = rows.find((r) => r.rms_mean_deg === m.min);
        return {
          min: m.min,
          max: m.max,
          b: at(b),
          minusB: at(b.map((c) => -c)),
          low: at([low.x, low.y, low.z]),
        };
      });
      const rb = ref.summary.find((s) => s.kind === 'rb');
      assert.equal(probe.min, rb.min_deg);
      assert.equal(probe.max, rb.max_deg);
      // ω ∥ b (or antiparallel: the two tie to rounding) is the largest error (the paper's finding;
      // the summary's β at the max is 0° or 180°), ω ⊥ b the smallest: the cells under the marks
      // of b and −b hold the largest value and have the top colour of the bar (matplotlib's viridis(1)
      // = #fde725; the page's polynomial fit of viridis is within 5/255 of it), the smallest the bottom
      // colour (#440154).
      assert.ok(
        rb.beta_at_max_deg < 1e-9 || rb.beta_at_max_deg > 180 - 1e-9,
        `β at max ${rb.beta_at_max_deg}`,
      );
      assert.ok(Math.abs(rb.beta_at_min_deg - 90) < 1e-9);
      for (const at of [probe.b, probe.minusB]) {
        assert.ok(
          Math.abs(at.value - rb.max_deg) <= 1e-12 * rb.max_deg,
          `value under the mark ${at.value}, max ${rb.max_deg}`,
        );
        at.rgb.forEach((c, i) =>
          assert.ok(Math.abs(c - [253, 231, 37][i]) <= 5, `pixel under the mark ${at.rgb}`),
        );
      }
      assert.equal(probe.low.value, rb.min_deg);
      probe.low.rgb.forEach((c, i) =>
        assert.ok(
          Math.abs(c - [68, 1, 84][i]) <= 5,
          `pixel at the smallest error ${probe.low.rgb}`,
        ),
      );
      // Another type on the same map.
      await page.locator('#map-kind').selectOption('wn');
      const wn = await page.evaluate(() => window.gyrodriftStudy.map().max);
      assert.equal(wn, ref.summary.find((s) => s.kind === 'wn').max_deg);
    },
  );
});

test('levels (fits with R² and slope), rate and budget equal the CLI; budget identical with 1 and 2 workers', async () => {
  await withPage('study=levels&k_rb=0&k_bi=0&runs=20&duration=5&fs=64&workers=2', async (page) => {
    const r = await runStudy(page);
    // Shapiro–Wilk p (statrs' normal quantiles and exp/ln: platform libm natively, Rust's libm
    // in wasm) may differ in the last bits: 1e-12 relative on those only, in the JSON; the CSV
    // carries them too, so it is compared by columns and then row by row to the same tolerances.
    const ref = await assertEqualsCli(page, r, {
      tolerance: (where) => (/shapiro_p$/.test(where) ? 1e-12 : 1e-9),
      exactCsv: false,
    });
    assert.equal(ref.fits.length, 2);
    const titles = await page.locator('#plots h4').allTextContents();
    assert.equal(titles.length, 2);
    for (const [i, f] of ref.fits.entries())
      assert.match(
        titles[i],
        new RegExp(
          `slope ${Number(f.slope_deg_per_unit.toPrecision(6))} °.*R² ${Number(f.linear.r2.toPrecision(6))}`,
        ),
      );
    const axes = await page.evaluate(() => window.gyrodriftStudy.axes());
    assert.deepEqual(axes, [
      ['level, fraction', 'mean RMS error, °'],
      ['level, rad/s per sample', 'mean RMS error, °'],
    ]);
  });
  await withPage('study=rate&rates=32,64,200&k_sf=0&runs=12&duration=4&workers=2', async (page) => {
    const r = await runStudy(page);
    await assertEqualsCli(page, r);
    const axes = await page.evaluate(() => window.gyrodriftStudy.axes());
    assert.equal(axes.length, 3);
    for (const a of axes) assert.deepEqual(a, ['sampling rate fs, Hz', 'mean RMS error, °']);
  });
  const budgets = [];
  for (const w of [1, 2]) {
    await withPage(
      `study=budget&sig_kind=gait&gait=foot&runs=40&duration=8&workers=${w}`,
      async (page) => {
        const r = await runStudy(page);
        budgets.push(JSON.stringify(r.table));
        if (w === 2) {
          const ref = await assertEqualsCli(page, r);
          assert.equal(r.params.signal.name, 'gait:foot');
          assert.equal(
            await page.locator('[data-testid=budget-bars] tr').count(),
            ref.rows.length + 1,
          ); // parts, combined, RSS
        }
      },
    );
  }
  assert.equal(budgets[0], budgets[1], '1 and 2 workers give the same budget');
});

test('mounting on an uploaded CSV recording equals the CLI; best and worst are marked on the map', async () => {
  await withPage('study=mounting&ring_step=30&equator_step=30&workers=2', async (page) => {
    await page.locator('input[name=sig_kind][value=csv]').check();
    await page
      .getByTestId('csv-input')
      .setInputFiles(path.join(root, 'tests/e2e/fixtures/walk_dps.csv'));
    await page.locator('#csv-preview').getByText('gyro_x_dps').waitFor();
    const r = await runStudy(page);
    assert.equal(r.params.signal.name, 'walk_dps.csv');
    assert.equal(r.params.signal.source.samples.fs, 100);
    const ref = await assertEqualsCli(page, r);
    assert.ok(ref.spread_deg > 0);
    // Directions read to 6 decimals: the grid's cos 90° (6.12e-17 in the CSV) reads 0.
    const shown = await page.locator('#results').innerText();
    assert.doesNotMatch(shown, /e-1\d/);
    const six = (v) => [v.x, v.y, v.z].map((c) => String(Number(c.toFixed(6)) || 0)).join(', ');
    assert.ok(
      shown.includes(`bias along (${six(ref.best)})`),
      `best (${six(ref.best)}) in: ${shown.slice(0, 300)}`,
    );
    const m = await page.evaluate(() => {
      const map = window.gyrodriftStudy.map();
      const { best, worst } = window.gyrodriftStudy.result().table;
      const at = (v) => {
        const p = map.pixelOf([v.x, v.y, v.z]);
        return map.valueAt(p.px, p.py).value;
      };
      return { min: map.min, max: map.max, best: at(best), worst: at(worst) };
    });
    assert.deepEqual(m, {
      min: ref.best.rms_deg,
      max: ref.worst.rms_deg,
      best: ref.best.rms_deg,
      worst: ref.worst.rms_deg,
    });
  });
});

test('progress moves, the page stays responsive, Cancel stops the workers and the next study runs', async (t) => {
  await withPage('study=levels&runs=4000&workers=2', async (page) => {
    // Long main-thread tasks (≥ 50 ms, Chromium's Long Tasks API) during the run: what
    // "responsive" means for the page's own code. A timer's lateness also counts the OS
    // scheduler on a loaded 2-core machine (over 100 ms late under load 8 with every task
    // short), so it is reported, not asserted.
    await page.evaluate(() => {
      window.longTasks = [];
      new PerformanceObserver((l) => {
        for (const e of l.getEntries()) window.longTasks.push(e.duration);
      }).observe({ type: 'longtask' });
    });
    await page.getByTestId('run').click();
    await page.waitForFunction(
      () => document.querySelector('[data-testid=progress]').value > 0,
      null,
      { timeout: 30000 },
    );
    // While the workers run: the main thread answers timers promptly and the progress advances.
    const probe = await page.evaluate(async () => {
      const bar = document.querySelector('[data-testid=progress]');
      const first = bar.value;
      let worst = 0;
      let t = performance.now();
      for (let i = 0; i < 40; i++) {
        await new Promise((r) => setTimeout(r, 10));
        const now = performance.now();
        worst = Math.max(worst, now - t - 10);
        t = now;
      }
      return {
        first,
        later: bar.value,
        worst,
        status: document.querySelector('[data-testid=status]').textContent,
        longest: Math.max(0, ...window.longTasks),
      };
    });
    assert.ok(probe.later > probe.first, `progress ${probe.first} → ${probe.later}`);
    // No main-thread task of the page's over 100 ms while the workers run (the planning task
    // that starts the run is included).
    assert.ok(probe.longest <= 100, `a main-thread task took ${probe.longest} ms during the run`);
    assert.match(probe.status, /% · jobs \d+\/44 · run-steps .* ETA/);
    const ms = await cancelAndCheckStopped(page);
    t.diagnostic(
      `cancel took ${ms.toFixed(1)} ms; worst timer delay during the run ${probe.worst.toFixed(1)} ms; longest main-thread task ${probe.longest.toFixed(0)} ms (0: none ≥ 50 ms)`,
    );
    assert.equal(await page.getByTestId('run').isDisabled(), false);
    assert.equal(await page.evaluate(() => window.gyrodriftStudy.result()), null);
    // The pool restarts: a small study completes.
    await page.locator('input[name=runs]').fill('8');
    await page.locator('input[name=duration]').fill('2');
    const r = await runStudy(page);
    assert.equal(r.table.rows.length, 44);
    assert.equal(await page.getByTestId('progress').evaluate((e) => e.value), 1);
  });
});

test('bad parameters show an error naming them', async () => {
  await withPage('study=magnitude&magnitudes=1,x', async (page) => {
    await page.getByTestId('run').click();
    await page.getByTestId('error').waitFor({ state: 'visible' });
    assert.match(
      await page.getByTestId('error').textContent(),
      /\|ω\| values: value 2 is not a number/,
    );
    // Well-formed for the page, refused by the library: its reason at the input's label, with the value.
    await page.locator('input[name=magnitudes]').fill('1');
    await page.locator('select[name=study]').selectOption('sphere');
    await page.locator('input[name=ring_step]').fill('0.5');
    await page.getByTestId('run').click();
    await page.waitForFunction(() =>
      /ring spacing/.test(document.querySelector('[data-testid=error]').textContent),
    );
    assert.match(
      await page.getByTestId('error').textContent(),
      /^ring spacing, °: .*between 1 and 90.* \(got 0\.5\)$/,
    );
  });
});

test('the study page works offline after one visit and is linked from the calculator', async () => {
  const own = await serve();
  const { context, stop } = await launch();
  try {
    const { page, problems } = await open(context, own.url);
    assert.equal(await page.getByTestId('studies-link').getAttribute('href'), 'study.html');
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.waitForFunction(async () => {
      const keys = (await (await caches.open('gyrodrift-v1')).keys()).map(
        (r) => new URL(r.url).pathname,
      );
      return ['/study.html', '/js/study.js', '/js/spheremap.js'].every((p) => keys.includes(p));
    });
    own.stop();
    await context.setOffline(true);
    await page.goto(testUrl(`${own.url}study.html#study=budget&runs=8&duration=2`));
    await page.waitForSelector('html[data-ready="1"]');
    const r = await runStudy(page);
    assert.equal(r.table.rows.length, 5);
    await page.close();
    assertOnlyOfflineNoise(problems);
  } finally {
    await stop();
    own.stop();
  }
});
