// End-to-end test of the study page's "reproduce the paper" (study=paper):
// the page's findings equal `gyrodrift reproduce --runs 20`'s findings.json
// (numbers to 1e-9 relative, p-values to 1e-12: statrs' distribution tails
// use the platform's exp/ln natively and Rust's libm in wasm), for 1 and 2
// workers, and a run at the paper's 500 runs shows progress and cancels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { open, sharedBrowser, root, assertDeepClose, cancelAndCheckStopped } from './browser.js';

const env = sharedBrowser();

/** `gyrodrift reproduce --runs N`'s findings.json. */
function cliFindings(runs) {
  const dir = mkdtempSync(path.join(tmpdir(), 'gyrodrift-paper-'));
  try {
    execFileSync(
      path.join(root, 'target/release/gyrodrift'),
      ['reproduce', '--out', dir, '--runs', String(runs)],
      { encoding: 'utf8' },
    );
    return JSON.parse(readFileSync(path.join(dir, 'findings.json'), 'utf8'));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/** Opens study.html at `#hash`, runs `fn(page)`, then checks the page's problems. */
async function withPage(hash, fn) {
  const { page, problems } = await open(env.browser.context, `${env.server.url}study.html#${hash}`);
  try {
    await fn(page);
  } finally {
    await page.close();
  }
  assert.deepEqual(problems, [], 'console errors or requests outside the origin');
}

const pValues = (where) => (/p_value$|\.p$|_p$/.test(where) ? 1e-12 : 1e-9);

test('reproduce the paper: the findings equal `gyrodrift reproduce --runs 20` for 1 and 2 workers', async () => {
  const want = cliFindings(20);
  for (const w of [1, 2]) {
    await withPage(`study=paper&runs=20&workers=${w}`, async (page) => {
      await page.getByTestId('run').click();
      await page.waitForFunction(
        () =>
          window.gyrodriftStudy.result() || !document.querySelector('[data-testid=error]').hidden,
        null,
        { timeout: 300000 },
      );
      const err = await page.getByTestId('error').textContent();
      assert.equal(err, '', 'no error');
      const table = await page.evaluate(() =>
        JSON.parse(JSON.stringify(window.gyrodriftStudy.result().table)),
      );
      assertDeepClose(table.findings, want, `findings (${w} workers)`, pValues);
      assert.equal(table.reproduced, want.filter((f) => f.reproduced).length);
      assert.match(await page.getByTestId('status').textContent(), new RegExp(`on ${w} worker`));
      // one table row per finding, with the verdict
      assert.equal(await page.locator('[data-testid=table] tbody tr').count(), want.length);
      const head = await page.locator('[data-testid=table] thead th').allTextContents();
      assert.ok(head.includes('reproduced') && head.includes('rule'), head.join(','));
      if (w === 2)
        await page.screenshot({ path: path.join(tmpdir(), 'gyrodrift-paper.png'), fullPage: true });
    });
  }
});

test('reproduce the paper at 500 runs: progress, then cancel', async (t) => {
  await withPage('study=paper&runs=500&workers=2', async (page) => {
    await page.getByTestId('run').click();
    await page.waitForFunction(
      () => /% · jobs \d+\/\d+/.test(document.querySelector('#status').textContent),
      null,
      { timeout: 120000 },
    );
    const ms = await cancelAndCheckStopped(page);
    t.diagnostic(`'cancelled' shown ${ms.toFixed(1)} ms after Cancel`);
    assert.equal(await page.evaluate(() => window.gyrodriftStudy.result()), null);
    assert.equal(await page.getByTestId('run').isDisabled(), false);
  });
});
