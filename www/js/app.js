// @ts-check
// The calculator page: form state ⇄ scenario ⇄ share link, the worker pool, results.
//
//   form (datasheet units) ─ scenario() ─► Scenario JSON (simulation units, the CLI's input;
//        in the datasheet-spec mode noise = {spec} | {device[, spec]}, see spec.js)
//        ─ estimate.js (the core's cost; asks above 10 s or 1 GB)
//        ─► pool: plan → simulate ranges in workers → summarize each part
//        ─► results.js (headline, shares, warnings, table, threshold), charts, downloads,
//           compare.js (this session's runs, pinned side by side)
//
// The form state (every named input) is what the share link carries in the
// URL's fragment (#…), so a link restores exactly what was typed. With
// `?test` in the URL (index.html?test#…) the page also exposes
// window.gyrodrift, the hooks of tests/e2e and scripts/bench-browser.mjs.
//
// The lists and defaults of the form (error types, built-in gaits, spec
// fields and their units, presets, Settings) are the core's facts
// (core.js meta()), and every datasheet unit is read by the core's parser
// (core.js quantity()), on this thread and synchronously, so scenario() stays a
// plain function.

import * as core from './core.js';
import { thetaChart, signalChart, saveButton, xyChart } from './charts.js';
import * as compare from './compare.js';
import * as csv from './csv.js';
import * as devices from './devices.js';
import * as estimate from './estimate.js';
import * as F from './form.js';
import * as requirements from './require.js';
import * as results from './results.js';
import * as spec from './spec.js';

const form = F.byId('form', HTMLFormElement);
const fields = F.fields(form);
const { $, fmt } = F;

const facts = await F.loadCore();
F.applyDefaults(form, facts.defaults);
fields.runs.max = String(facts.defaults.max_runs); // a hint: the core checks it
F.gaitOptions(F.byId('gait-select', HTMLSelectElement), facts.gait_models);
spec.wire(form, {
  fs: () => signalFs(state()),
  seed: () => fields.seed.valueAsNumber,
  onSpecChange: () => onChange(),
});
F.nameControls(form);

// ---------------------------------------------------------------- form state

const state = () => F.state(form);
/** @param {F.State} s */
const applyState = (s) => F.applyState(form, s);

const defaults = state();

function shareUrl() {
  const u = new URL(location.href);
  u.hash = F.fragment(state(), defaults);
  return u.toString();
}

function showHide() {
  const s = state();
  for (const el of document.querySelectorAll('[data-show]')) {
    if (!(el instanceof HTMLElement)) continue;
    const [k, v] = (el.dataset.show || '').split('=');
    el.hidden = s[k] !== v;
  }
  for (const { code: id } of facts.kinds) {
    const on = s[`${id}_on`] === '1';
    for (const e of $(`noise-${id}`).querySelectorAll('input:not([type=checkbox]), select')) {
      /** @type {HTMLInputElement | HTMLSelectElement} */ (e).disabled = !on;
    }
  }
}

// ---------------------------------------------------------------- scenario

const { InputError } = F;
/** @param {string} name @param {string} what @param {Parameters<typeof F.num>[3]} [limits] */
const num = (name, what, limits) => F.num(form, name, what, limits);

/** @typedef {F.State} State */

/** The signal's sampling rate, Hz, as the simulation will see it. @param {State} s */
function signalFs(s) {
  const c = csv.current();
  if (s.sig_kind === 'csv' && c && !csv.strideAverage()) return c.fs;
  return fields.fs.valueAsNumber;
}

/**
 * The value box `name` read by the core with the unit `unit` of the unit
 * box beside it (core.read: a bare number is in `unit`; a number typed
 * with a unit of that kind is in its own; a decimal comma is a point),
 * checked ≥ `min` in SI; an error marks the box and names `what`.
 * @param {string} name
 * @param {string} what
 * @param {string} unit
 * @param {string[]} dimensions
 * @param {{min?: number}} [limits]
 * @returns {import('./core.js').Reading}
 */
function reading(name, what, unit, dimensions, { min = -Infinity } = {}) {
  const e = fields[name];
  e.removeAttribute('aria-invalid');
  /** @param {string} why @returns {never} */
  const fail = (why) => {
    e.setAttribute('aria-invalid', 'true');
    throw new InputError(`${what}: ${why}`);
  };
  let r;
  try {
    r = core.read(e.value, unit, dimensions, e.dataset.field || name);
  } catch (err) {
    return fail(F.errorMessage(err));
  }
  if (r.si < min) fail(`must be ≥ ${min} (got "${e.value}")`);
  return r;
}

/**
 * The value box `name` in the unit select `unitName` holds (or the unit
 * typed with it), in SI.
 * @param {string} name
 * @param {string} what
 * @param {string} unitName
 * @param {string[]} dimensions
 * @param {{min?: number}} [limits]
 */
function quantity(name, what, unitName, dimensions, limits) {
  return reading(name, what, fields[unitName].value, dimensions, limits).si;
}

/** An angle in degrees typed in input `name`, rad. @param {string} name @param {string} what */
const degrees = (name, what) => core.si(num(name, `${what} (°)`), '°', ['angle']);

/** ω of the constant signal, rad/s. @param {State} s @returns {number[]} */
function omega(s) {
  if (s.sig_mode === 'polar') {
    const m = quantity('w_mag', '|ω|', 'w_unit', ['rate'], { min: 0 });
    const th = degrees('w_polar', 'polar angle θ');
    const ph = degrees('w_azimuth', 'azimuth φ');
    return [m * Math.sin(th) * Math.cos(ph), m * Math.sin(th) * Math.sin(ph), m * Math.cos(th)];
  }
  return ['wx', 'wy', 'wz'].map((n) => quantity(n, `ω${n[1]}`, 'w_unit', ['rate']));
}

/** The scenario's signal. @param {State} s */
function signal(s) {
  if (s.sig_kind === 'csv') {
    const c = csv.current();
    if (!c)
      throw new InputError(`Recording: choose or drop a CSV file first ${csv.pending()}`.trim());
    return csv.source(c);
  }
  if (s.sig_kind === 'gait') return { gait: { model: s.gait } };
  return { constant: { omega: omega(s) } };
}

/**
 * The units of the white-noise picker (its values are the share link's):
 * a per-sample σ (a rate) or a density (ND or ARW: the core reads °/√h as
 * a noise density, ARW = ND·60 by the units alone).
 * @type {Record<string, string>}
 */
const WHITE_UNITS = {
  sigma_rad: 'rad/s',
  sigma_deg: '°/s',
  nd_rad: 'rad/s/√Hz',
  nd_deg: '°/s/√Hz',
  nd_mdps: 'mdps/√Hz',
  arw: '°/√h',
};

/**
 * The scenario's noise (the paper's four types) in simulation units at `fs`, Hz.
 * @param {State} s
 * @param {number} fs
 */
function noise(s, fs) {
  /** @type {Record<string, any>} */
  const n = {};
  if (s.rb_on === '1') {
    n.residual_bias =
      s.rb_mode === 'drawn'
        ? {
            per_run_sigma: quantity('rb_sigma', 'residual bias σ', 'rb_unit', ['rate'], { min: 0 }),
          }
        : ['rbx', 'rby', 'rbz'].map((k) =>
            quantity(k, `residual bias b${k[2]}`, 'rb_unit', ['rate']),
          );
  }
  if (s.sf_on === '1') {
    const unit = s.sf_unit === 'fraction' ? '' : s.sf_unit;
    n.scale_factor = reading('sf', 'scale factor', unit, ['fraction']).si;
  }
  if (s.wn_on === '1') {
    // A density (rad/s/√Hz) becomes the per-sample σ = ND·√fs that keeps the angle random walk.
    const unit = WHITE_UNITS[s.wn_unit] ?? s.wn_unit;
    const q = reading('wn', 'white noise', unit, ['rate', 'noise_density'], { min: 0 });
    n.white_noise = q.dimension === 'noise_density' ? q.si * Math.sqrt(fs) : q.si;
  }
  if (s.bi_on === '1') {
    if (s.bi_model === 'rw') {
      n.bias_instability = {
        random_walk: {
          step: quantity('bi_step', 'bias instability step σ', 'bi_step_unit', ['rate'], {
            min: 0,
          }),
        },
      };
    } else if (s.bi_model === 'rrw') {
      n.bias_instability = {
        rate_random_walk: {
          k: quantity('bi_k', 'rate random walk K', 'bi_k_unit', ['rate_random_walk'], { min: 0 }),
        },
      };
    } else {
      n.bias_instability = {
        gauss_markov: {
          sigma: quantity('bi_sigma', 'Gauss–Markov σ_B', 'bi_sigma_unit', ['rate'], { min: 0 }),
          tau: positive(
            reading('bi_tau', 'Gauss–Markov τ', 's', ['time']).si,
            'bi_tau',
            'Gauss–Markov τ',
          ),
        },
      };
    }
  }
  return n;
}

/**
 * `v` when > 0; else an error at input `name` naming `what`.
 * @param {number} v
 * @param {string} name
 * @param {string} what
 */
function positive(v, name, what) {
  if (v > 0) return v;
  fields[name].setAttribute('aria-invalid', 'true');
  throw new InputError(`${what}: must be > 0 (got "${fields[name].value}")`);
}

/**
 * The form's movement without noise (signal, Settings' duration and fs,
 * runs, seed): what "What spec do I need?" and "Which device is enough?"
 * simulate on.
 */
export function movement() {
  const s = state();
  /** @type {Record<string, any>} */
  const sc = { signal: signal(s) };
  // a recording keeps its rate and length; its typical stride takes Settings' duration and fs
  if (s.sig_kind !== 'csv' || csv.strideAverage()) {
    sc.duration = num('duration', 'duration (s)', { positive: true });
    sc.fs = num('fs', 'sampling rate fs (Hz)', { positive: true });
  }
  sc.runs = num('runs', 'Monte Carlo runs', { min: 1, integer: true });
  sc.seed = num('seed', 'seed', { min: 0, integer: true });
  // the core reads the vertical (an error names field `vertical`, which marks its input)
  if (s.split_on === '1') sc.vertical = core.vertical(fields.vertical.value);
  return sc;
}

/** The scenario (simulation units) for the current form. */
export function scenario() {
  const s = state();
  const { runs, seed, ...rest } = movement();
  const errors = s.noise_mode === 'spec' ? spec.noiseInput() : noise(s, signalFs(s));
  return { ...rest, noise: errors, runs, seed };
}

/**
 * Switches the calculator to device preset `id` (datasheet mode), uncalibrated
 * when the comparison was, and shows it.
 * @param {string} id
 * @param {boolean} [uncalibrated]
 */
function useDevice(id, uncalibrated = false) {
  /** @type {any} */ (fields.noise_mode).value = 'spec';
  const sel = F.byId('sp-device', HTMLSelectElement);
  sel.value = id;
  sel.dispatchEvent(new Event('change', { bubbles: true }));
  if (uncalibrated) {
    const bias = fields.sp_bias;
    bias.value = 'none';
    bias.dispatchEvent(new Event('change', { bubbles: true }));
  }
  onChange();
  $('h-noise').scrollIntoView();
}

// ---------------------------------------------------------------- live conversions

/** Shows the live conversions; in the spec mode returns the spec's (spec.convert). */
function conversions() {
  const s = state();
  const specDone = s.noise_mode === 'spec' ? spec.convert() : null;
  const fs = signalFs(s);
  const at = Number.isFinite(fs) && fs > 0 ? ` at fs = ${fmt(fs)} Hz` : '';
  /** @template T @param {() => T} f @returns {T | string} */
  const safe = (f) => {
    try {
      return f();
    } catch (e) {
      return e instanceof InputError ? e.message : String(e);
    }
  };
  /** SI `x` in `unit` (the core's unit), formatted. @param {number} x @param {string} unit @param {string} dim */
  const as = (x, unit, dim) => fmt(core.inUnit(x, unit, dim));
  $('omega-out').textContent = safe(() => {
    const w = omega(s);
    const m = Math.hypot(...w);
    return `ω = (${w.map(fmt).join(', ')}) rad/s, |ω| = ${fmt(m)} rad/s = ${as(m, '°/s', 'rate')} °/s`;
  });
  const n = safe(() => noise({ ...s, rb_on: '1', sf_on: '1', wn_on: '1', bi_on: '1' }, fs));
  if (typeof n === 'string') {
    for (const { code } of facts.kinds) $(`${code}-conv`).textContent = n;
    typesWarnings(null, fs, s);
    return specDone;
  }
  typesWarnings(n, fs, s);
  const rb = n.residual_bias;
  /** @param {number} x */
  const degH = (x) => as(x, '°/h', 'rate');
  $('rb-conv').textContent = Array.isArray(rb)
    ? `b = (${rb.map(fmt).join(', ')}) rad/s = (${rb.map(degH).join(', ')}) °/h; |b| = ${fmt(Math.hypot(...rb))} rad/s`
    : `σ = ${fmt(rb.per_run_sigma)} rad/s = ${degH(rb.per_run_sigma)} °/h per axis, drawn anew each run`;
  const sf = n.scale_factor;
  $('sf-conv').textContent =
    `s = ${fmt(sf)} (fraction) = ${as(sf, '%', 'fraction')} % = ${as(sf, 'ppm', 'fraction')} ppm`;
  const sigma = n.white_noise;
  const nd = sigma / Math.sqrt(fs); // rad/s/√Hz
  /** @param {string} unit */
  const density = (unit) => as(nd, unit, 'noise_density');
  $('wn-conv').textContent =
    `per-sample σ = ${fmt(sigma)} rad/s = ${as(sigma, '°/s', 'rate')} °/s${at}; noise density = ${density('°/s/√Hz')} °/s/√Hz = ${density('mdps/√Hz')} mdps/√Hz = ${density('rad/s/√Hz')} rad/s/√Hz; ARW = ${density('°/√h')} °/√h. (MATLAB's double-sided σ = ND·√(fs/2) would be ${fmt(nd * Math.sqrt(fs / 2))} rad/s; not used.)`;
  const bi = n.bias_instability;
  const dt = 1 / fs;
  /** @param {number} k */
  const rrw = (k) => `K = ${fmt(k)} rad/s/√s = ${as(k, '°/h/√h', 'rate_random_walk')} °/h/√h`;
  if (bi.random_walk) {
    const k = bi.random_walk.step / Math.sqrt(dt);
    $('bi-conv').textContent =
      `step σ = ${fmt(bi.random_walk.step)} rad/s per sample${at}, i.e. rate random walk ${rrw(k)}; after 60 s the bias has SD ${as(k * Math.sqrt(60), '°/s', 'rate')} °/s`;
  } else if (bi.rate_random_walk) {
    const k = bi.rate_random_walk.k;
    $('bi-conv').textContent =
      `${rrw(k)} → step σ = K·√Δt = ${fmt(k * Math.sqrt(dt))} rad/s per sample${at}`;
  } else {
    const { sigma, tau } = bi.gauss_markov;
    $('bi-conv').textContent =
      `σ_B = ${fmt(sigma)} rad/s = ${degH(sigma)} °/h, τ = ${fmt(tau)} s → b_{k+1} = ${fmt(Math.exp(-dt / tau))}·b_k + ${fmt(sigma * Math.sqrt(1 - Math.exp((-2 * dt) / tau)))} rad/s·n_k${at}`;
  }
  return specDone;
}

/**
 * The paper's four types read as datasheet figures (residual bias per
 * axis, scale factor as a sensitivity tolerance, white noise as a noise
 * density σ/√fs, bias instability as K or σ_B as B): a warning at each
 * ticked type far outside what datasheets give (the core's typical ranges).
 * @param {Record<string, any> | null} n the noise of noise() with every type on
 * @param {number} fs
 * @param {State} s
 */
function typesWarnings(n, fs, s) {
  for (const el of form.querySelectorAll('fieldset.noise > .warn')) el.remove();
  if (!n) return;
  const rb = n.residual_bias;
  const bi = n.bias_instability;
  /** @type {[string, string, number, string][]} */
  const checks = [
    [
      'rb',
      'residual_bias',
      Array.isArray(rb) ? Math.max(...rb.map(Math.abs)) : rb.per_run_sigma,
      'rate',
    ],
    ['sf', 'sensitivity_tolerance', n.scale_factor, 'fraction'],
    ['wn', 'noise_density', n.white_noise / Math.sqrt(fs), 'noise_density'],
    bi.gauss_markov
      ? ['bi', 'bias_instability', bi.gauss_markov.sigma, 'rate']
      : [
          'bi',
          'rate_random_walk',
          bi.random_walk ? bi.random_walk.step * Math.sqrt(fs) : bi.rate_random_walk.k,
          'rate_random_walk',
        ],
  ];
  for (const [code, field, si, dim] of checks) {
    const w = s[`${code}_on`] === '1' && Number.isFinite(si) ? core.typical(field, si, dim) : null;
    if (!w) continue;
    const p = document.createElement('p');
    p.className = 'warn';
    p.setAttribute('role', 'status');
    p.dataset.testid = `warn-${code}`;
    p.textContent = `Read as a datasheet figure: ${w}`;
    $(`noise-${code}`).append(p);
  }
}

// ---------------------------------------------------------------- built-in signals

/** Shows the chosen built-in gait model's description (the core's). */
function gaitHelp() {
  const g = facts.gait_models.find((m) => m.name === fields.gait.value);
  $('gait-help').textContent = g
    ? `${g.description}; stride ${fmt(g.stride_time)} s, mean |ω| ${fmt(g.mean_magnitude)} rad/s; repeated for the duration at the chosen fs. ${g.attribution}`
    : '';
}

// ---------------------------------------------------------------- the vertical's sources

/**
 * Where the chosen signal gives the world's vertical: a built-in gait its
 * model's (the source recordings' accelerometer at the typical stride's
 * phase 0), a recording its accelerometer's first still second; else why
 * not (`none`), or nothing to say.
 * @returns {{v: number[], source: string} | {none: string} | null}
 */
function verticalSource() {
  const kind = state().sig_kind;
  if (kind === 'gait') {
    const g = facts.gait_models.find((m) => m.name === fields.gait.value);
    return g?.vertical
      ? {
          v: g.vertical,
          source: `the built-in model gait:${g.name} (its accelerometer at phase 0)`,
        }
      : null;
  }
  const c = kind === 'csv' ? csv.current() : null;
  if (!c) return null;
  if (csv.strideAverage())
    return {
      none: "No vertical from the recording: its typical stride starts at the stride's phase 0, not at the recording's first sample.",
    };
  return c.vertical
    ? { v: c.vertical, source: `the recording's accelerometer at rest (${c.vertical_from})` }
    : { none: `No vertical from the recording: ${c.vertical_from ?? 'not read'}.` };
}

/** Offers the chosen signal's vertical beside the vertical input. */
function offerVertical() {
  const s = verticalSource();
  const use = F.byId('vertical-use', HTMLButtonElement);
  const none = $('vertical-none');
  use.hidden = !(s && 'v' in s);
  none.hidden = !(s && 'none' in s);
  if (s && 'v' in s) use.textContent = `Use ${s.source}`;
  if (s && 'none' in s) none.textContent = s.none;
}

// ---------------------------------------------------------------- running

const thePool = F.pagePool(form);
const controls = new F.RunControls(form);
/**
 * @typedef {{scenario: Record<string, any>, plan: import('./pool.js').Plan, summaries: any[],
 *   preview: any, seconds: number, workers: number, headline: import('./core.js').Headline}} Result
 */
/** @type {Result | null} */
let lastResult = null;
/**
 * The estimates of the last run as they came (the test hooks and
 * scripts/bench-browser.mjs read them): part, runs summarised of the part's
 * total, whether it was the final answer, and when it came (ms after Run).
 * @type {{part: number, runs: number, total: number, final: boolean, rms_mean: number, ms: number}[]}
 */
let estimates = [];

/**
 * Shows part `i`'s estimate from its first runs while the rest run: the
 * table's row with the Monte Carlo standard error of the RMS mean (sd/√r).
 * @param {import('./pool.js').Plan} plan
 * @param {any[]} shown the latest summary of each part so far
 */
function showEstimates(plan, shown) {
  const tbody = F.byId('table', HTMLTableElement).tBodies[0];
  tbody.replaceChildren();
  plan.parts.forEach((p, i) => {
    const s = shown[i];
    const tr = document.createElement('tr');
    const cells = s
      ? [
          `${s.runs} of ${p.runs}`,
          `${fmt(s.rms_deg.mean)} ± ${fmt(s.rms_deg.sd / Math.sqrt(s.runs))}`,
          fmt(s.rms_deg.sd),
          `${fmt(s.rms_deg.p5)} – ${fmt(s.rms_deg.p95)}`,
          `${fmt(s.final_deg.mean)} ± ${fmt(s.final_deg.sd)}`,
          `${fmt(s.max_deg.mean)} ± ${fmt(s.max_deg.sd)}`,
        ]
      : [`0 of ${p.runs}`, '…', '', '', '', ''];
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = p.name;
    tr.append(
      th,
      ...cells.map((c) => Object.assign(document.createElement('td'), { textContent: c })),
    );
    tbody.append(tr);
  });
  const runs = shown.filter(Boolean).map((s) => s.runs);
  $('results-caption').textContent =
    `Estimate from the first runs (${runs.length ? Math.min(...runs) : 0} or more of each part so far), refined as runs complete; RMS mean ± its Monte Carlo standard error (SD/√runs), degrees.`;
  $('results').hidden = false;
}

/** Shows the cost of running the form's scenario (nothing when the form is not valid yet). */
function showCost() {
  try {
    $('cost').replaceChildren(...estimate.estimate(scenario(), F.workers(form)).text);
  } catch (_) {
    $('cost').replaceChildren();
  }
}

/**
 * The scenario to run, after asking when its estimate is above the limits
 * (null: a bad input, shown; or the question cancelled: nothing runs).
 */
async function confirmedScenario() {
  const sc = controls.input(scenario);
  if (!sc) return null;
  const est = controls.input(() => estimate.estimate(sc, F.workers(form)));
  if (!est) return null;
  if (!est.large) return sc;
  const ok = await F.ask(F.byId('confirm', HTMLDialogElement), [
    ...est.text,
    ` Limits: ${estimate.LIMIT_SECONDS} s, ${estimate.LIMIT_BYTES / 1e9} GB. Run it?`,
  ]);
  if (!ok) $('status').textContent = 'not run: the estimate was above the limits';
  return ok ? sc : null;
}

async function run() {
  if (controls.busy) return;
  const sc = await confirmedScenario();
  if (!sc) return;
  const p = thePool(true);
  estimates = [];
  const t0 = performance.now();
  const done = await controls.run(async (progress, signal) => {
    controls.phase('planning: the signal and the parts');
    /** @type {import('./pool.js').Plan} */
    const plan = await p.plan(sc, { signal });
    const previewP = p.preview(sc, plan, 2000, { signal });
    controls.phase(
      `preparing ${plan.parts.length} part${plan.parts.length > 1 ? 's' : ''} of ${plan.samples} samples in ${p.size} worker${p.size > 1 ? 's' : ''}`,
    );
    /** @type {any[]} */
    const shown = plan.parts.map(() => null);
    const summaries = await p.simulate(sc, plan, {
      signal,
      onProgress: (d, total) => progress(d, total),
      onEstimate: (i, s, final) => {
        estimates.push({
          part: i,
          runs: s.runs,
          total: plan.parts[i].runs,
          final,
          rms_mean: s.rms_deg.mean,
          ms: performance.now() - t0,
        });
        shown[i] = s;
        if (!final || shown.some((x, j) => !x || x.runs < plan.parts[j].runs))
          showEstimates(plan, shown);
      },
    });
    return { plan, summaries, preview: await previewP };
  });
  if (!done) return;
  const {
    out: { plan, summaries, preview },
    seconds,
  } = done;
  $('status').textContent =
    `done in ${seconds.toFixed(2)} s on ${p.size} worker${p.size > 1 ? 's' : ''}`;
  const steps = plan.parts.reduce((a, part) => a + part.runs * plan.samples, 0);
  estimate.measuredSpeed(steps, seconds, p.size);
  const headline = results.headlineOf(plan, summaries);
  lastResult = { scenario: sc, plan, summaries, preview, seconds, workers: p.size, headline };
  try {
    render(lastResult);
    compare.add(lastResult, headline);
    results.focusResults();
  } catch (e) {
    controls.setError(e);
  }
  showCost();
}

// ---------------------------------------------------------------- results

/** @type {{destroy(): void}[]} */
let charts = [];
/** Shows result `r`: headline, shares, warnings, table, caption, scenario JSON, charts. @param {Result} r */
function render(r) {
  results.showHeadline($('headline'), r.headline);
  results.showShares($('shares'), r.headline);
  results.showWarnings($('warnings'), r.plan.parts, r.summaries);
  results.showTable(F.byId('table', HTMLTableElement).tBodies[0], r.plan.parts, r.summaries);
  results.showTiltHeading(
    $('tilt-heading'),
    F.byId('tilt-table', HTMLTableElement).tBodies[0],
    r.plan.parts,
    r.summaries,
  );
  const sig = r.scenario.signal.constant
    ? `constant ω = (${r.scenario.signal.constant.omega.map((/** @type {number} */ w) => fmt(w)).join(', ')}) rad/s`
    : r.scenario.signal.samples
      ? r.scenario.signal.samples.stride_average
        ? `typical stride of a recording of ${F.sampleCount(r.scenario.signal.samples.omega)} samples`
        : `recording, ${r.preview.samples} samples`
      : r.scenario.signal.gait
        ? `built-in typical stride gait:${r.scenario.signal.gait.model}`
        : 'signal';
  $('results-caption').textContent =
    `${sig}; ${fmt(r.plan.duration)} s at ${fmt(r.plan.fs)} Hz (${r.plan.samples} samples); seed ${r.scenario.seed}; ${r.seconds.toFixed(2)} s on ${r.workers} worker(s). The headline is the final θ over the runs of ${r.plan.parts.length > 1 ? 'all errors combined' : 'the one part'}. Table: RMS, final and max of θ, mean ± SD over the runs; p5–p95 of the RMS over the runs; degrees, 3 significant digits (the downloads hold every digit).`;
  $('scenario-json').textContent = F.shownJson(r.scenario);
  const sel = F.byId('curve-part', HTMLSelectElement);
  const keep = sel.value;
  sel.replaceChildren(...r.plan.parts.map((p, i) => new Option(p.name, String(i))));
  sel.value = keep && Number(keep) < r.plan.parts.length ? keep : String(r.plan.parts.length - 1);
  $('results').hidden = false;
  drawCharts();
}

/** The threshold θ in Settings, degrees (NaN when empty). */
const threshold = () =>
  fields.threshold_deg.value === '' ? NaN : fields.threshold_deg.valueAsNumber;

function drawCharts() {
  if (!lastResult) return;
  for (const c of charts) c.destroy();
  const r = lastResult;
  const i = Number(F.byId('curve-part', HTMLSelectElement).value);
  const summary = r.summaries[i];
  /** @type {import('./core.js').Crossings | null} */
  let marks = null;
  try {
    marks = results.crossingsOf(summary.curve, threshold());
  } catch (e) {
    controls.setError(e);
  }
  results.showCrossings($('threshold-time'), marks, r.plan.parts[i].name, r.plan.duration);
  const theta = thetaChart($('chart-theta'), summary.curve, r.plan.parts[i].name, marks);
  const sig = signalChart($('chart-signal'), r.preview);
  charts = [theta, sig];
  results.showTiltCurve(F.byId('tilt-curve', HTMLTableElement).tBodies[0], summary);
  $('chart-tilt').replaceChildren();
  if (summary.tilt && summary.heading) charts.push(tiltChart(summary, r.plan.parts[i].name));
  saveButton($('chart-theta'), () => theta, 'gyrodrift-theta.png', `θ(t), ${r.plan.parts[i].name}`);
  saveButton(
    $('chart-signal'),
    () => sig,
    'gyrodrift-signal.png',
    'the signal |ω| and ωx, ωy, ωz, rad/s',
  );
  compare.redraw();
}

/**
 * θ, tilt and heading over time of one part (median, and p95 dashed), degrees.
 * @param {any} s the part's summary (with tilt and heading)
 * @param {string} name
 */
function tiltChart(s, name) {
  return xyChart($('chart-tilt'), {
    title: `θ, tilt and heading over time, ${name}`,
    x: s.curve.t,
    xLabel: 't, s',
    yLabel: 'angle, °',
    series: [
      { label: 'θ median', y: s.curve.p50_deg, points: false, color: '#555' },
      { label: 'tilt median', y: s.tilt.curve.p50_deg, points: false, color: '#1d4e89' },
      { label: 'tilt p95', y: s.tilt.curve.p95_deg, points: false, dash: true, color: '#1d4e89' },
      { label: 'heading median', y: s.heading.curve.p50_deg, points: false, color: '#d35400' },
      {
        label: 'heading p95',
        y: s.heading.curve.p95_deg,
        points: false,
        dash: true,
        color: '#d35400',
      },
    ],
  });
}

/**
 * The JSON download: the scenario, the headline and every part's summary
 * with, when a threshold is set, its crossings (the CLI's `--breakdown
 * --json [--threshold-deg X]`). @param {Result} r
 */
function breakdownJson(r) {
  /** @type {Record<string, any>} */
  const parts = {};
  const t = threshold();
  r.plan.parts.forEach((p, i) => {
    const c = results.crossingsOf(r.summaries[i].curve, t);
    parts[p.kind] = { ...r.summaries[i], noise: p.noise, ...(c ? { threshold: c } : {}) };
  });
  return { scenario: r.plan.scenario, headline: r.headline, parts };
}

const { download } = F;

/** The CSV download: every statistic of every part, then the θ(t) curves. @param {Result} r */
function resultsCsv(r) {
  /** @type {(string | number)[][]} */
  const rows = [
    [
      'part',
      'runs',
      'metric',
      'mean_deg',
      'sd_deg',
      'min_deg',
      'p5_deg',
      'p50_deg',
      'p95_deg',
      'max_deg',
    ],
  ];
  r.plan.parts.forEach((p, i) => {
    const s = r.summaries[i];
    for (const [m, st] of /** @type {[string, any][]} */ ([
      ['rms', s.rms_deg],
      ['final', s.final_deg],
      ['max', s.max_deg],
    ])) {
      rows.push([p.kind, s.runs, m, st.mean, st.sd, st.min, st.p5, st.p50, st.p95, st.max]);
    }
    for (const angle of s.tilt && s.heading ? ['tilt', 'heading'] : []) {
      for (const m of ['rms', 'final', 'max']) {
        const st = s[angle][`${m}_deg`];
        rows.push([
          p.kind,
          s.runs,
          `${angle}_${m}`,
          st.mean,
          st.sd,
          st.min,
          st.p5,
          st.p50,
          st.p95,
          st.max,
        ]);
      }
    }
  });
  rows.push([]);
  // per part: θ's curve, then with a vertical the tilt's and the heading's
  /** @type {[string, any][]} */
  const curves = r.plan.parts.flatMap((p, i) => {
    const s = r.summaries[i];
    /** @type {[string, any][]} */
    const own = [[p.kind, s.curve]];
    if (s.tilt && s.heading)
      own.push([`${p.kind}_tilt`, s.tilt.curve], [`${p.kind}_heading`, s.heading.curve]);
    return own;
  });
  rows.push([
    't_s',
    ...curves.flatMap(([name]) => [
      `${name}_mean_deg`,
      `${name}_p5_deg`,
      `${name}_p95_deg`,
      `${name}_p50_deg`,
    ]),
  ]);
  const len = Math.max(...r.summaries.map((s) => s.curve.t.length));
  for (let j = 0; j < len; j++) {
    const t = r.summaries.find((s) => s.curve.t.length > j).curve.t[j];
    rows.push([
      t,
      ...curves.flatMap(([, c]) =>
        j < c.mean_deg.length
          ? [c.mean_deg[j], c.p5_deg[j], c.p95_deg[j], c.p50_deg[j]]
          : ['', '', '', ''],
      ),
    ]);
  }
  return rows.map((r) => r.join(',')).join('\n') + '\n';
}

// ---------------------------------------------------------------- wiring

function onChange() {
  showHide();
  gaitHelp();
  offerVertical();
  conversions();
  showCost();
  history.replaceState(null, '', shareUrl());
}

function init() {
  const link = F.wirePage(form, {
    onChange,
    run,
    onResize: drawCharts,
    pool: () => thePool(),
    controls,
  });
  $('curve-part').addEventListener('change', drawCharts);
  // a vertical typed by hand is no longer the one a source gave (F.setVertical)
  fields.vertical.addEventListener('input', (e) => {
    if (!e.isTrusted) return;
    $('vertical-source').textContent = '';
    $('vertical-source').hidden = true;
  });
  F.byId('vertical-use', HTMLButtonElement).addEventListener('click', () => {
    const s = verticalSource();
    if (s && 'v' in s) F.setVertical(form, s.v, s.source);
  });
  fields.threshold_deg.addEventListener('input', drawCharts);
  $('dl-json').addEventListener(
    'click',
    () =>
      lastResult &&
      download('gyrodrift-results.json', 'application/json', F.jsonText(breakdownJson(lastResult))),
  );
  $('dl-scenario').addEventListener(
    'click',
    () =>
      lastResult &&
      download('gyrodrift-scenario.json', 'application/json', F.jsonText(lastResult.scenario)),
  );
  $('dl-csv').addEventListener(
    'click',
    () => lastResult && download('gyrodrift-results.csv', 'text/csv', resultsCsv(lastResult)),
  );
  $('share').addEventListener('click', async () => {
    const url = shareUrl();
    try {
      await navigator.clipboard.writeText(url);
      $('share-out').textContent = 'link copied';
    } catch (_) {
      $('share-out').textContent = url;
    }
  });
  spec.restoreDevice(link);
  showHide();
  gaitHelp();
  offerVertical();
  const specReady = Promise.resolve(conversions());
  showCost();
  const requirement = requirements.wire({ pool: () => thePool(), movement });
  const comparison = devices.wire({ pool: () => thePool(), movement, useDevice });
  if (F.testing()) {
    /** @type {any} */ (window).gyrodrift = {
      requirement,
      comparison,
      scenario: () => JSON.parse(F.jsonText(scenario())), // as the download holds it
      run,
      cancel: () => controls.cancel(),
      spec: spec.debug,
      specReady,
      convert: spec.convert,
      panic: (/** @type {string} */ m) => thePool().panic(m),
      result: () => lastResult,
      estimates: () => estimates,
      runs: compare.kept,
      setVertical: (/** @type {number[]} */ v, /** @type {string} */ source) =>
        F.setVertical(form, v, source),
    };
  }
  document.documentElement.dataset.ready = '1';
}

init();
