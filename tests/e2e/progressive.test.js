// Progressive answers of the calculator: a first estimate of every part
// from its first runs, refined as runs complete, the final numbers equal to
// the CLI's; a change of inputs recomputes only the parts it changed.
//
//   node --test tests/e2e/progressive.test.js   (needs www/pkg and target/release/gyrodrift)
//
// Checked from the page's estimate events (window.gyrodrift.estimates()),
// not by timing.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { open, sharedBrowser, runAndWait, rmsMeans, cli, KINDS, assertClose } from './browser.js';

const env = sharedBrowser();

test('a large scenario shows an estimate of every part before its final numbers, which equal the CLI', async () => {
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}#noise_mode=types&runs=5000&workers=2`,
  );
  try {
    await runAndWait(page, 600000);
    const events = await page.evaluate(() => window.gyrodrift.estimates());
    const plan = await page.evaluate(() => window.gyrodrift.result().plan);
    plan.parts.forEach((p, i) => {
      const mine = events.filter((e) => e.part === i);
      const last = mine[mine.length - 1];
      assert.ok(last.final && last.runs === p.runs, `${p.kind}: ends with its final answer`);
      assert.equal(mine.filter((e) => e.final).length, 1, `${p.kind}: one final answer`);
      if (p.runs > 1) {
        // The first estimate is from the first 32 runs, well before the 5000.
        assert.ok(
          !mine[0].final && mine[0].runs === 32,
          `${p.kind}: first ${JSON.stringify(mine[0])}`,
        );
        const runs = mine.map((e) => e.runs);
        assert.deepEqual(
          runs,
          [...runs].sort((a, b) => a - b),
          `${p.kind}: refined as runs complete`,
        );
      }
    });
    // Every stochastic part's first estimate came before the last part's final answer.
    const firstFinal = events.findIndex((e) => e.final && plan.parts[e.part].runs > 1);
    for (const [i, p] of plan.parts.entries())
      if (p.runs > 1)
        assert.ok(
          events.findIndex((e) => e.part === i) < firstFinal,
          `${p.kind}: estimated before any stochastic part is final`,
        );
    const sc = await page.evaluate(() => window.gyrodrift.scenario());
    assert.equal(sc.runs, 5000);
    const ref = cli(sc);
    const shown = await rmsMeans(page);
    for (const k of KINDS) assertClose(shown[k], ref.parts[k].rms_deg.mean, `rms-mean-${k}`);
    // The estimate from 32 runs is the CLI's answer for 32 runs.
    const first = events.find((e) => plan.parts[e.part].kind === 'wn');
    const ref32 = cli({ ...sc, runs: 32 });
    assertClose(first.rms_mean, ref32.parts.wn.rms_deg.mean, 'wn estimate from 32 runs');
  } finally {
    await page.close();
  }
  assert.deepEqual(problems, []);
});

test('a change of inputs recomputes only the parts whose scenario changed', async () => {
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}#noise_mode=types&runs=200&duration=10`,
  );
  try {
    await runAndWait(page);
    const before = await rmsMeans(page);
    await page.fill('[name=wn]', '0.04');
    await runAndWait(page);
    const events = await page.evaluate(() => window.gyrodrift.estimates());
    const plan = await page.evaluate(() => window.gyrodrift.result().plan);
    const kindOf = (e) => plan.parts[e.part].kind;
    for (const k of ['rb', 'sf', 'bi']) {
      const mine = events.filter((e) => kindOf(e) === k);
      assert.deepEqual(
        mine.map((e) => e.final),
        [true],
        `${k}: unchanged, answered from the cache at once`,
      );
    }
    assert.ok(
      events.filter((e) => kindOf(e) === 'wn').length > 1,
      'wn changed: estimated, then final',
    );
    const after = await rmsMeans(page);
    for (const k of ['rb', 'sf', 'bi']) assert.equal(after[k], before[k], k);
    assert.notEqual(after.wn, before.wn);
    const ref = cli(await page.evaluate(() => window.gyrodrift.scenario()));
    for (const k of KINDS) assertClose(after[k], ref.parts[k].rms_deg.mean, `rms-mean-${k}`);
  } finally {
    await page.close();
  }
  assert.deepEqual(problems, []);
});
