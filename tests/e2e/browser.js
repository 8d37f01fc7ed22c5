// Shared helpers of the end-to-end tests: a static server for www/ on a free
// loopback port, Debian's Chromium through playwright-core, and the CLI.
import { chromium } from 'playwright-core';
import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import net from 'node:net';
import assert from 'node:assert/strict';
import { before, after } from 'node:test';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

async function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
    s.on('error', reject);
  });
}

async function waitFor(url, ms = 10000) {
  const t0 = Date.now();
  for (;;) {
    try {
      const r = await fetch(url);
      if (r.ok) return;
    } catch (_) {
      /* not up yet */
    }
    if (Date.now() - t0 > ms) throw new Error(`server at ${url} did not start`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

/** Starts `python3 -m http.server` on www/; returns {url, stop}. */
export async function serve() {
  const port = await freePort();
  const p = spawn(
    'python3',
    [
      '-m',
      'http.server',
      '--bind',
      '127.0.0.1',
      String(port),
      '--directory',
      path.join(root, 'www'),
    ],
    { stdio: 'ignore' },
  );
  const url = `http://127.0.0.1:${port}/`;
  await waitFor(url);
  return { url, stop: () => p.kill() };
}

/** Launches headless Chromium with a fresh profile; returns {browser, stop}. */
export async function launch() {
  const dir = mkdtempSync(path.join(tmpdir(), 'gyrodrift-chromium-'));
  const browser = await chromium.launchPersistentContext(dir, {
    executablePath: CHROMIUM,
    headless: true,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
      '--disable-quic',
    ],
    viewport: { width: 1366, height: 768 },
  });
  return {
    context: browser,
    stop: async () => {
      await browser.close();
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

/**
 * One static server and one browser for a test file: registers before/after
 * hooks; returns {server, browser}, filled in once the hooks have run.
 */
export function sharedBrowser() {
  const env = {};
  before(async () => {
    env.server = await serve();
    env.browser = await launch();
  });
  after(async () => {
    await env.browser?.stop();
    env.server?.stop();
  });
  return env;
}

/**
 * `url` with `test` added to its query (fragment and other query parts
 * kept): the pages expose their test hooks (window.gyrodrift,
 * window.gyrodriftStudy) only then.
 */
export function testUrl(url) {
  const u = new URL(url);
  u.search = u.search ? `${u.search}&test` : '?test';
  return u.toString();
}

/**
 * Opens the app at `url` with its test hooks (testUrl) in `context`;
 * records console errors, page errors and any request that leaves the
 * origin.
 */
export async function open(context, url) {
  const page = await context.newPage();
  const problems = [];
  const origin = new URL(url).origin;
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  context.on('request', (r) => {
    const u = new URL(r.url());
    if (!['blob:', 'data:'].includes(u.protocol) && u.origin !== origin)
      problems.push(`request outside the origin: ${r.url()}`);
  });
  await page.goto(testUrl(url));
  await page.waitForSelector('html[data-ready="1"]');
  return { page, problems };
}

/**
 * Asserts that the console problems seen while offline are only the refused
 * requests of the offline network itself.
 * @param {string[]} problems
 */
export function assertOnlyOfflineNoise(problems) {
  const offline = /ERR_INTERNET_DISCONNECTED|ERR_CONNECTION_REFUSED|Failed to load resource/;
  assert.deepEqual(
    problems.filter((p) => !offline.test(p)),
    [],
  );
}

/**
 * Clicks Cancel, waits until the status line says 'cancelled', and checks
 * that the work stopped: the progress bar does not move over the next
 * 300 ms (a cancel that left workers running would move it). Returns how
 * long 'cancelled' took to show, ms — a figure for the test's diagnostics,
 * not a bound: latency belongs in benchmarks on a quiet machine.
 */
export async function cancelAndCheckStopped(page) {
  const { ms, before, after } = await page.evaluate(async () => {
    const bar = () => Number(document.querySelector('[data-testid=progress]')?.value ?? 0);
    const t0 = performance.now();
    document.querySelector('[data-testid=cancel]').click();
    await new Promise((resolve) => {
      const check = () =>
        document.querySelector('#status').textContent === 'cancelled'
          ? resolve()
          : setTimeout(check, 1);
      check();
    });
    const ms = performance.now() - t0;
    const before = bar();
    await new Promise((resolve) => setTimeout(resolve, 300));
    return { ms, before, after: bar() };
  });
  assert.equal(after, before, `the progress bar moved after the cancel (${before} → ${after})`);
  return ms;
}

/** Clicks Run and waits for the results (or an error). */
export async function runAndWait(page, timeout = 60000) {
  await page.getByTestId('run').click();
  await page.waitForFunction(
    () => {
      const r = document.querySelector('[data-testid=results]');
      const e = document.querySelector('[data-testid=error]');
      const run = document.querySelector('[data-testid=run]');
      return !run.disabled && (!r.hidden || !e.hidden);
    },
    null,
    { timeout },
  );
  const err = await page.getByTestId('error').textContent();
  if (err) throw new Error(`the page shows an error: ${err}`);
}

export const KINDS = ['rb', 'sf', 'wn', 'bi', 'combined'];

/**
 * The RMS-mean cells (degrees) the page shows, by kind (absent kinds:
 * undefined): their full values (data-value), not the rounded text.
 */
export async function rmsMeans(page) {
  const out = {};
  for (const k of KINDS) {
    const cell = page.getByTestId(`rms-mean-${k}`);
    if (await cell.count()) out[k] = Number(await cell.getAttribute('data-value'));
  }
  return out;
}

/** The CLI's breakdown (`gyrodrift simulate --scenario F --breakdown --json [--no-curve] …extra`). */
export function cli(scenario, { curve = false, extra = [] } = {}) {
  const dir = mkdtempSync(path.join(tmpdir(), 'gyrodrift-sc-'));
  const f = path.join(dir, 'scenario.json');
  writeFileSync(f, JSON.stringify(scenario));
  try {
    const out = execFileSync(
      path.join(root, 'target/release/gyrodrift'),
      [
        'simulate',
        '--scenario',
        f,
        '--breakdown',
        '--json',
        ...(curve ? [] : ['--no-curve']),
        ...extra,
      ],
      { encoding: 'utf8', maxBuffer: 1 << 28 }, // the output repeats a recording's samples
    );
    return JSON.parse(out);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

export const REL = 1e-9; // page cells carry every digit in data-value; CLI and wasm agree bit for bit

/** `got` equals `want` to REL relative. */
export function assertClose(got, want, what, rel = REL) {
  assert.ok(Number.isFinite(got), `${what}: page shows ${got}`);
  const d = Math.abs(got - want) / Math.abs(want);
  assert.ok(d <= rel, `${what}: page ${got}, CLI ${want}, relative difference ${d}`);
}

/**
 * Same shape, same strings, numbers equal to REL relative (exact zeros and
 * non-finite values stay exact); `tolerance(where)` may give a wider
 * relative tolerance for some paths (say why where it is used).
 */
export function assertDeepClose(got, want, where, tolerance = () => REL) {
  if (typeof want === 'number') {
    if (want === 0 || !Number.isFinite(want)) assert.equal(got, want, where);
    else assertClose(got, want, where, tolerance(where));
  } else if (Array.isArray(want)) {
    assert.ok(
      Array.isArray(got) && got.length === want.length,
      `${where}: length ${got?.length} ≠ ${want.length}`,
    );
    want.forEach((w, i) => assertDeepClose(got[i], w, `${where}[${i}]`, tolerance));
  } else if (want && typeof want === 'object') {
    assert.ok(got && typeof got === 'object', `${where}: page has ${got}`);
    assert.deepEqual(Object.keys(got).sort(), Object.keys(want).sort(), `${where}: keys`);
    for (const k of Object.keys(want)) assertDeepClose(got[k], want[k], `${where}.${k}`, tolerance);
  } else assert.equal(got, want, where);
}

/** `gyrodrift study NAME --params FILE` with `--json` (parsed) or `--csv` (text). */
export function cliStudy(name, params, format = 'json') {
  const dir = mkdtempSync(path.join(tmpdir(), 'gyrodrift-study-'));
  const f = path.join(dir, 'params.json');
  writeFileSync(f, JSON.stringify(params));
  try {
    const out = execFileSync(
      path.join(root, 'target/release/gyrodrift'),
      ['study', name, '--params', f, `--${format}`],
      { encoding: 'utf8', maxBuffer: 1 << 28 },
    );
    return format === 'json' ? JSON.parse(out) : out;
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/** `gyrodrift ARGS…` (ending in `--json`), parsed. */
export function gyrodriftJson(...args) {
  return JSON.parse(
    execFileSync(path.join(root, 'target/release/gyrodrift'), args, {
      encoding: 'utf8',
      maxBuffer: 1 << 28,
    }),
  );
}

/**
 * Opens the calculator at fragment `hash` (the share link's state) in
 * `env`'s browser, runs `fn(page)` once the page is ready (with `ready`,
 * also once that test-hook promise resolves, e.g. 'specReady') and
 * asserts no console error and no request outside the origin.
 * @param {{browser: any, server: {url: string}}} env
 * @param {string} hash
 * @param {(page: any) => Promise<void>} fn
 * @param {{ready?: string}} [options]
 */
export async function withPage(env, hash, fn, { ready = 'specReady' } = {}) {
  const { page, problems } = await open(
    env.browser.context,
    `${env.server.url}${hash ? `#${hash}` : ''}`,
  );
  try {
    if (ready) await page.evaluate((r) => window.gyrodrift[r], ready);
    await fn(page);
  } finally {
    await page.close();
  }
  assert.deepEqual(problems, [], 'console errors or requests outside the origin');
}

/**
 * Fills the spec form's figure `k` (data-testid sp-K) with `value` and its
 * unit box (sp-K-unit) with `unit`.
 * @param {any} page @param {string} k @param {string} value @param {string} unit
 */
export async function fillSpec(page, k, value, unit) {
  await page.getByTestId(`sp-${k}`).fill(value);
  await page.getByTestId(`sp-${k}-unit`).fill(unit);
}

/** Empties the spec form's figures `keys` (a preset's leftovers). @param {any} page @param {string[]} keys */
export async function clearSpec(page, keys) {
  for (const k of keys) await page.getByTestId(`sp-${k}`).fill('');
}

/**
 * A static gyro recording as CSV text, °/s, 3 axes: per axis `bias` plus a
 * rate random walk (`step` per sample, 0 for none) plus white noise
 * (`sigma` per sample), from a seeded LCG + Box–Muller (`seed`), time
 * column in s at `fs` Hz.
 * @param {number} n @param {number} fs @param {number[]} sigma
 * @param {{bias?: number[], step?: number[], seed?: bigint}} [options]
 */
export function staticCsv(
  n,
  fs,
  sigma,
  { bias = [0, 0, 0], step = [0, 0, 0], seed = 12345n } = {},
) {
  let st = seed;
  const u = () => {
    st = (st * 6364136223846793005n + 1442695040888963407n) & ((1n << 64n) - 1n);
    return (Number(st >> 11n) + 0.5) / 2 ** 53;
  };
  const g = () => Math.sqrt(-2 * Math.log(u())) * Math.cos(2 * Math.PI * u());
  const walk = bias.slice();
  const rows = ['time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps'];
  for (let k = 0; k < n; k++) {
    if (step.some((s) => s !== 0)) walk.forEach((_, i) => (walk[i] += step[i] * g()));
    rows.push(
      [(k / fs).toFixed(2), ...walk.map((w, i) => (w + sigma[i] * g()).toPrecision(10))].join(','),
    );
  }
  return `${rows.join('\n')}\n`;
}
