// @ts-check
// The calculator page: form state ⇄ scenario ⇄ share link, the worker pool, results.
//
//   form (datasheet units) ─ scenario() ─► Scenario JSON (simulation units, the CLI's input;
//        in the datasheet-spec mode noise = {spec} | {device[, spec]}, see spec.js)
//        ─► pool: plan → simulate ranges in workers → summarize each part ─► table, charts, downloads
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
import { thetaChart, signalChart } from './charts.js';
import * as csv from './csv.js';
import * as F from './form.js';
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
 * `value` in `unit` in SI, read by the core's parser (one of `dimensions`);
 * a unit it does not take marks control `unitName` and names `what`.
 * @param {number} value
 * @param {string} unit
 * @param {string[]} dimensions
 * @param {string} unitName
 * @param {string} what
 */
function parse(value, unit, dimensions, unitName, what) {
  const u = fields[unitName];
  u.removeAttribute('aria-invalid');
  try {
    return core.quantity(value, unit, dimensions);
  } catch (e) {
    u.setAttribute('aria-invalid', 'true');
    throw new InputError(`${what}: ${F.errorMessage(e)}`);
  }
}

/**
 * The number in input `name` in the unit select `unitName` holds, in SI.
 * @param {string} name
 * @param {string} what
 * @param {string} unitName
 * @param {string[]} dimensions
 * @param {Parameters<typeof F.num>[3]} [limits]
 */
function quantity(name, what, unitName, dimensions, limits) {
  const unit = fields[unitName].value;
  return parse(num(name, `${what} (${unit})`, limits), unit, dimensions, unitName, what).si;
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
    const v = num('sf', `scale factor (${s.sf_unit})`);
    n.scale_factor = parse(v, unit, ['fraction'], 'sf_unit', 'scale factor').si;
  }
  if (s.wn_on === '1') {
    // A density (rad/s/√Hz) becomes the per-sample σ = ND·√fs that keeps the angle random walk.
    const v = num('wn', 'white noise', { min: 0 });
    const q = parse(
      v,
      WHITE_UNITS[s.wn_unit] ?? s.wn_unit,
      ['rate', 'noise_density'],
      'wn_unit',
      'white noise',
    );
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
          tau: num('bi_tau', 'Gauss–Markov τ (s)', { positive: true }),
        },
      };
    }
  }
  return n;
}

/** The scenario (simulation units) for the current form. */
export function scenario() {
  const s = state();
  /** @type {Record<string, any>} */
  const sc = { signal: signal(s) };
  // a recording keeps its rate and length; its typical stride takes Settings' duration and fs
  if (s.sig_kind !== 'csv' || csv.strideAverage()) {
    sc.duration = num('duration', 'duration (s)', { positive: true });
    sc.fs = num('fs', 'sampling rate fs (Hz)', { positive: true });
  }
  sc.noise = s.noise_mode === 'spec' ? spec.noiseInput() : noise(s, signalFs(s));
  sc.runs = num('runs', 'Monte Carlo runs', { min: 1, integer: true });
  sc.seed = num('seed', 'seed', { min: 0, integer: true });
  return sc;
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
    return specDone;
  }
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

// ---------------------------------------------------------------- built-in signals

/** Shows the chosen built-in gait model's description (the core's). */
function gaitHelp() {
  const g = facts.gait_models.find((m) => m.name === fields.gait.value);
  $('gait-help').textContent = g
    ? `${g.description}; stride ${fmt(g.stride_time)} s, mean |ω| ${fmt(g.mean_magnitude)} rad/s; repeated for the duration at the chosen fs. ${g.attribution}`
    : '';
}

// ---------------------------------------------------------------- running

const thePool = F.pagePool(form);
const controls = new F.RunControls(form);
/**
 * @typedef {{scenario: Record<string, any>, plan: import('./pool.js').Plan, summaries: any[],
 *   preview: any, seconds: number, workers: number}} Result
 */
/** @type {Result | null} */
let lastResult = null;

async function run() {
  if (controls.busy) return;
  const sc = controls.input(scenario);
  if (!sc) return;
  const p = thePool(true);
  const done = await controls.run(async (progress, signal) => {
    /** @type {import('./pool.js').Plan} */
    const plan = await p.one({ op: 'plan', scenario: sc }, { signal });
    const previewP = p.one({ op: 'preview', scenario: sc, points: 2000 }, { signal });
    const summaries = await p.simulate(sc, plan, {
      signal,
      onProgress: (d, total) => progress(d, total),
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
  lastResult = { scenario: sc, plan, summaries, preview, seconds, workers: p.size };
  try {
    render(lastResult);
  } catch (e) {
    controls.setError(e);
  }
}

// ---------------------------------------------------------------- results

/** @type {Record<string, string>} */
const testid = {
  rb: 'rms-mean-rb',
  sf: 'rms-mean-sf',
  wn: 'rms-mean-wn',
  bi: 'rms-mean-bi',
  combined: 'rms-mean-combined',
};
/** The number as printed in the table's mean cell: 12 significant digits. @param {number} x */
const full = (x) => String(Number(x.toPrecision(12)));

/** @type {{destroy(): void}[]} */
let charts = [];
/** Shows result `r`: the table, the caption, the scenario JSON and the charts. @param {Result} r */
function render(r) {
  const tbody = F.byId('table', HTMLTableElement).tBodies[0];
  tbody.replaceChildren();
  r.plan.parts.forEach((p, i) => {
    const s = r.summaries[i];
    const tr = document.createElement('tr');
    /** @param {string} text @param {{th?: boolean, testid?: string}} [attrs] */
    const cell = (text, attrs = {}) => {
      const td = document.createElement(attrs.th ? 'th' : 'td');
      td.textContent = text;
      if (td instanceof HTMLTableCellElement && attrs.th) td.scope = 'row';
      if (attrs.testid) td.dataset.testid = attrs.testid;
      tr.append(td);
    };
    cell(p.name, { th: true });
    cell(String(s.runs));
    cell(full(s.rms_deg.mean), { testid: testid[p.kind] });
    cell(fmt(s.rms_deg.sd));
    cell(`${fmt(s.rms_deg.p5)} – ${fmt(s.rms_deg.p95)}`);
    cell(`${fmt(s.final_deg.mean)} ± ${fmt(s.final_deg.sd)}`);
    cell(`${fmt(s.max_deg.mean)} ± ${fmt(s.max_deg.sd)}`);
    tbody.append(tr);
  });
  const sig = r.scenario.signal.constant
    ? `constant ω = (${r.scenario.signal.constant.omega.map((/** @type {number} */ w) => fmt(w)).join(', ')}) rad/s`
    : r.scenario.signal.samples
      ? r.scenario.signal.samples.stride_average
        ? `typical stride of a recording of ${r.scenario.signal.samples.omega.length} samples`
        : `recording, ${r.preview.samples} samples`
      : r.scenario.signal.gait
        ? `built-in typical stride gait:${r.scenario.signal.gait.model}`
        : 'signal';
  $('results-caption').textContent =
    `${sig}; ${fmt(r.plan.duration)} s at ${fmt(r.plan.fs)} Hz (${r.plan.samples} samples); seed ${r.scenario.seed}; ${r.seconds.toFixed(2)} s on ${r.workers} worker(s). RMS, final and max of θ: mean ± SD over the runs; p5–p95 of the RMS over the runs.`;
  $('scenario-json').textContent = JSON.stringify(r.scenario, null, 2);
  const sel = F.byId('curve-part', HTMLSelectElement);
  const keep = sel.value;
  sel.replaceChildren(...r.plan.parts.map((p, i) => new Option(p.name, String(i))));
  sel.value = keep && Number(keep) < r.plan.parts.length ? keep : String(r.plan.parts.length - 1);
  $('results').hidden = false;
  drawCharts();
}

function drawCharts() {
  if (!lastResult) return;
  for (const c of charts) c.destroy();
  const r = lastResult;
  const i = Number(F.byId('curve-part', HTMLSelectElement).value);
  charts = [
    thetaChart($('chart-theta'), r.summaries[i].curve, r.plan.parts[i].name),
    signalChart($('chart-signal'), r.preview),
  ];
}

/** The JSON download: the scenario and every part's summary (the CLI's `--breakdown --json`). @param {Result} r */
function breakdownJson(r) {
  /** @type {Record<string, any>} */
  const parts = {};
  r.plan.parts.forEach((p, i) => {
    parts[p.kind] = { ...r.summaries[i], noise: p.scenario.noise };
  });
  return { scenario: r.plan.scenario, parts };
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
  });
  rows.push([]);
  rows.push([
    't_s',
    ...r.plan.parts.flatMap((p) => [`${p.kind}_mean_deg`, `${p.kind}_p5_deg`, `${p.kind}_p95_deg`]),
  ]);
  const len = Math.max(...r.summaries.map((s) => s.curve.t.length));
  for (let j = 0; j < len; j++) {
    const t = r.summaries.find((s) => s.curve.t.length > j).curve.t[j];
    rows.push([
      t,
      ...r.summaries.flatMap((s) =>
        j < s.curve.t.length
          ? [s.curve.mean_deg[j], s.curve.p5_deg[j], s.curve.p95_deg[j]]
          : ['', '', ''],
      ),
    ]);
  }
  return rows.map((r) => r.join(',')).join('\n') + '\n';
}

// ---------------------------------------------------------------- wiring

function onChange() {
  showHide();
  gaitHelp();
  conversions();
  history.replaceState(null, '', shareUrl());
}

function init() {
  F.wirePage(form, {
    onChange,
    run,
    onResize: drawCharts,
    pool: () => thePool(),
    controls,
  });
  $('curve-part').addEventListener('change', drawCharts);
  $('dl-json').addEventListener(
    'click',
    () =>
      lastResult &&
      download(
        'gyrodrift-results.json',
        'application/json',
        JSON.stringify(breakdownJson(lastResult), null, 2),
      ),
  );
  $('dl-scenario').addEventListener(
    'click',
    () =>
      lastResult &&
      download(
        'gyrodrift-scenario.json',
        'application/json',
        JSON.stringify(lastResult.scenario, null, 2),
      ),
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
  spec.restoreDevice();
  showHide();
  gaitHelp();
  const specReady = Promise.resolve(conversions());
  if (F.testing()) {
    /** @type {any} */ (window).gyrodrift = {
      scenario,
      run,
      cancel: () => controls.cancel(),
      spec: spec.debug,
      specReady,
      convert: spec.convert,
      panic: (/** @type {string} */ m) => thePool().panic(m),
      result: () => lastResult,
    };
  }
  document.documentElement.dataset.ready = '1';
}

init();
