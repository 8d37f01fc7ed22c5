// @ts-check
// The study page: the form ⇄ the library's study parameters ⇄ the worker
// pool ⇄ plots, sphere maps, tables and downloads.
//
//   form ─ params() ─► {name, params}  (study::NAME::Params as JSON, the CLI's --params FILE)
//        ─► pool.study: plan in every worker → batches of job run ranges → merge + reduce in a worker
//        ─► {table (the CLI's --json), csv (the CLI's --csv)} ─► charts (uPlot), sphere map (canvas), table
//
// The form state (every named input) lives in the URL's fragment, so a link
// restores the study as typed. Nothing heavy runs on this thread: plans,
// simulation and the reduction run in the workers; drawing a sphere map is
// a nearest-direction search over 360 × 180 cells (a few ms). With `?test`
// in the URL (study.html?test#…) the page also exposes window.gyrodriftStudy,
// the hooks of tests/e2e. The studies, the error types, the built-in gaits
// and the defaults are the core's facts (core.js meta()).

import { xyChart } from './charts.js';
import { columnLabel } from './core.js';
import { drawSphereMap } from './spheremap.js';
import * as csv from './csv.js';
import * as F from './form.js';

const form = F.byId('form', HTMLFormElement);
const fields = F.fields(form);
const { $ } = F;

const facts = await F.loadCore();
const KINDS = facts.kinds;
/** @param {string} code */
const kindName = (code) =>
  ([...KINDS, ...facts.parts].find((k) => k.code === code) || { name: code }).name;

/** What the page says about each study it has a form for (the core's one-line `about` goes in the picker). @type {Record<string, string>} */
const HELP = {
  levels:
    "Error vs the paper's 11 levels of each error type on the chosen signal, with straight-line and parabola fits of the mean RMS error against |level|: the slope is a sensitivity coefficient (degrees per unit of noise) to scale by your own datasheet figure.",
  sphere:
    'Error over the directions of a constant ω of fixed |ω|, each type at its level; for the residual bias with the angle β between ω and b, the exact closed form and eq. A9. The map marks the bias direction b (and −b).',
  magnitude:
    'Error vs |ω| of a constant ω: the residual bias for directions at angles β from b (aligned, orthogonal and between), the other types along one direction (their models do not depend on it).',
  mounting:
    'For your recording (or any signal), the error of a residual bias of magnitude |b| as a function of its direction in the sensor frame: which way to mount the sensor. Deterministic, one run per direction.',
  rate: 'Error vs sampling rate for each type, the signal resampled; white noise keeps its noise density, bias instability is a rate random walk.',
  budget:
    'Each error type alone, all combined, and the root-sum-square of the parts — how far "adding in quadrature" is from the combined simulation. Every part draws the same noise as in the combined run.',
  paper:
    "Reproduce the paper: every study behind Fig. 2–7 and eq. A9 in one run (the paper's designs: 11 levels, 11 magnitudes on four directions, the ≈ 900-direction sphere for RB and SF), then every quantitative statement of its Results beside ours, each with the rule that decides it — the table of `gyrodrift reproduce` (findings.json). Pelvis and shank are gait:lumbar and gait:shank, one treadmill walk after stroke (Moving Reality, MIT data); the last column is the verdict with the IPOL gait:lower-back as the pelvis. About 10⁹ run-steps at 500 runs: minutes; 20–50 runs take seconds.",
};

// ---------------------------------------------------------------- the core's lists

/** The studies the page has a form for, in the core's order, with the core's description. */
function studyOptions() {
  const sel = /** @type {HTMLSelectElement} */ (form.elements.namedItem('study'));
  const known = facts.studies.filter((st) => st.name in HELP);
  sel.replaceChildren(...known.map((st) => new Option(`${st.name} — ${st.about}`, st.name)));
}

/** A checkbox per error type (k_CODE, ticked). */
function kindBoxes() {
  $('kinds').replaceChildren(
    ...KINDS.map((k) => {
      const box = Object.assign(document.createElement('input'), {
        type: 'checkbox',
        name: `k_${k.code}`,
        checked: true,
        defaultChecked: true,
      });
      const label = document.createElement('label');
      label.append(box, ` ${k.name}`);
      return label;
    }),
  );
}

studyOptions();
kindBoxes();
F.gaitOptions(
  /** @type {HTMLSelectElement} */ (form.elements.namedItem('gait')),
  facts.gait_models,
);
F.applyDefaults(form, facts.defaults);

// ---------------------------------------------------------------- form state

const state = () => F.state(form);
/** @param {F.State} s */
const applyState = (s) => F.applyState(form, s);

const defaults = state();

function showHide() {
  const s = state();
  for (const el of document.querySelectorAll('[data-studies]')) {
    if (el instanceof HTMLElement)
      el.hidden = !(el.dataset.studies || '').split(' ').includes(s.study);
  }
  for (const el of document.querySelectorAll('[data-show]')) {
    if (!(el instanceof HTMLElement)) continue;
    const [k, v] = (el.dataset.show || '').split('=');
    el.hidden = s[k] !== v;
  }
  $('study-help').textContent = HELP[s.study] ?? '';
}

function onChange() {
  showHide();
  history.replaceState(null, '', F.fragment(state(), defaults));
}

// ---------------------------------------------------------------- parameters

const { InputError } = F;
/** @param {string} name @param {string} what @param {Parameters<typeof F.num>[3]} [limits] */
const num = (name, what, limits) => F.num(form, name, what, limits);

/** @typedef {F.State} State */

/**
 * A list "a,b,c" or a range "from:step:to" of numbers.
 * @param {string} name
 * @param {string} what
 * @param {{min?: number}} [limits]
 * @returns {number[]}
 */
function list(name, what, { min = -Infinity } = {}) {
  const e = fields[name];
  const text = e.value.trim();
  /** @param {string} why @returns {never} */
  const fail = (why) => {
    e.setAttribute('aria-invalid', 'true');
    throw new InputError(`${what}: ${why} (got "${e.value}")`);
  };
  e.removeAttribute('aria-invalid');
  let out;
  const range = text.split(':');
  if (range.length === 3) {
    const [a, step, b] = range.map(Number);
    if (![a, step, b].every(Number.isFinite) || !(step > 0) || b < a)
      fail('a range is from:step:to with step > 0 and to ≥ from');
    const n = Math.round((b - a) / step);
    if (n > 10000) fail('more than 10000 values');
    out = Array.from({ length: n + 1 }, (_, i) => a + i * step);
  } else {
    out = text.split(',').map((t, i) => {
      const v = Number(t.trim());
      if (t.trim() === '' || !Number.isFinite(v)) fail(`value ${i + 1} is not a number`);
      return v;
    });
  }
  if (out.length === 0) fail('give at least one value');
  const bad = out.findIndex((v) => v < min);
  if (bad >= 0) fail(`value ${bad + 1} must be ≥ ${min}`);
  return out;
}

/** The error types ticked (serde names). @param {State} s */
function kinds(s) {
  const k = KINDS.filter((x) => s[`k_${x.code}`] === '1').map((x) => x.field);
  if (k.length === 0) throw new InputError('Error types: tick at least one');
  return k;
}

function biasDirection() {
  const v = ['bdx', 'bdy', 'bdz'].map((n) => num(n, `bias direction ${n[2]}`));
  if (v.every((c) => c === 0))
    throw new InputError('Residual-bias direction: must not be (0, 0, 0)');
  return v;
}

/** The study's signal (study::SignalSpec). @param {State} s */
function signalSpec(s) {
  const duration = num('duration', 'duration (s)', { positive: true });
  const fs = num('fs', 'sampling rate fs (Hz)', { positive: true });
  if (s.sig_kind === 'csv') {
    const c = csv.current();
    if (!c)
      throw new InputError(`Recording: choose or drop a CSV file first ${csv.pending()}`.trim());
    // a recording keeps its rate and length; its typical stride is resynthesised at duration and fs
    const avg = csv.strideAverage();
    return {
      name: c.name,
      source: csv.source(c),
      duration: avg ? duration : null,
      fs: avg ? fs : null,
    };
  }
  if (s.sig_kind === 'gait')
    return { name: `gait:${s.gait}`, source: { gait: { model: s.gait } }, duration, fs };
  const omega = ['wx', 'wy', 'wz'].map((n) => num(n, `ω${n[1]} (rad/s)`));
  return { name: 'constant', source: { constant: { omega } }, duration, fs };
}

const runsSeed = () => ({
  runs: num('runs', 'Monte Carlo runs', { min: 1, integer: true }),
  seed: num('seed', 'seed', { min: 0, integer: true }),
});

/** {name, params}: the study and its parameters (the library's study::NAME::Params, simulation units). */
export function params() {
  const s = state();
  const name = s.study;
  const synthetic = () => ({
    duration: num('duration', 'duration (s)', { positive: true }),
    fs: num('fs', 'sampling rate fs (Hz)', { positive: true }),
  });
  const grid = () => ({
    ring_step_deg: num('ring_step', 'ring spacing (°)', { positive: true }),
    equator_step_deg: num('equator_step', 'azimuth spacing (°)', { positive: true }),
  });
  switch (name) {
    case 'paper':
      return { name, params: runsSeed() };
    case 'levels':
      return {
        name,
        params: {
          signals: [signalSpec(s)],
          kinds: kinds(s),
          bias_direction: biasDirection(),
          bi: s.bi,
          ...runsSeed(),
        },
      };
    case 'sphere':
      return {
        name,
        params: {
          magnitude: num('magnitude', '|ω| (rad/s)', { min: 0 }),
          ...grid(),
          grid_around_bias: s.grid_around_bias === '1',
          kinds: kinds(s),
          bias_direction: biasDirection(),
          levels: [
            num('lv_rb', 'residual bias |b|', { min: 0 }),
            num('lv_sf', 'scale factor'),
            num('lv_wn', 'white noise σ', { min: 0 }),
            num('lv_bi', 'bias instability', { min: 0 }),
          ],
          bi: s.bi,
          ...synthetic(),
          ...runsSeed(),
        },
      };
    case 'magnitude':
      return {
        name,
        params: {
          magnitudes: list('magnitudes', '|ω| values', { min: 0 }),
          betas_deg: list('betas', 'β values'),
          kinds: kinds(s),
          bias_direction: biasDirection(),
          bi: s.bi,
          ...synthetic(),
          ...runsSeed(),
        },
      };
    case 'mounting':
      return {
        name,
        params: {
          signal: signalSpec(s),
          bias_magnitude: num('bias_magnitude', 'residual bias |b| (rad/s)', { min: 0 }),
          ...grid(),
        },
      };
    case 'rate':
      return {
        name,
        params: {
          signal: signalSpec(s),
          rates: list('rates', 'sampling rates', { min: 0 }),
          reference_fs: num('reference_fs', 'white-noise reference rate (Hz)', { positive: true }),
          kinds: kinds(s),
          bias_direction: biasDirection(),
          ...runsSeed(),
        },
      };
    case 'budget': {
      const d = biasDirection();
      const norm = Math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const rb = num('lv_rb', 'residual bias |b|', { min: 0 }),
        sf = num('lv_sf', 'scale factor'),
        wn = num('lv_wn', 'white noise σ', { min: 0 }),
        bi = num('lv_bi', 'bias instability K', { min: 0 });
      /** @type {Record<string, any>} */
      const noise = {};
      if (rb !== 0) noise.residual_bias = d.map((c) => (c / norm) * rb);
      if (sf !== 0) noise.scale_factor = sf;
      if (wn !== 0) noise.white_noise = wn;
      if (bi !== 0) noise.bias_instability = { rate_random_walk: { k: bi } };
      if (Object.keys(noise).length === 0)
        throw new InputError('Levels: give at least one type a level other than 0');
      return { name, params: { signal: signalSpec(s), noise, ...runsSeed() } };
    }
    default:
      throw new InputError(`unknown study ${name}`);
  }
}

// ---------------------------------------------------------------- running

const thePool = F.pagePool(form);
const controls = new F.RunControls(form);
/**
 * The study's table (the CLI's --json) as the page reads it: rows of
 * named columns, and the fields of each study's summary.
 * @typedef {{coefficients: number[], r2: number}} Fit
 * @typedef {{signal: string, kind: string, unit: string, slope_deg_per_unit: number, linear: Fit, quadratic: Fit}} LevelFit
 * @typedef {{x: number, y: number, z: number, rms_deg: number}} Direction
 * @typedef {{rows: Record<string, any>[], fits: LevelFit[], summary: Record<string, any>[], best: Direction,
 *   worst: Direction, signal: string, spread_deg: number, mean_deg: number, rss_deg: number, combined_deg: number,
 *   combined_over_rss: number, reproduced: number, findings: Record<string, any>[]}} Table
 */
/**
 * A finished study: its name and parameters, the pool's answer, the time and the workers.
 * @typedef {{name: string, params: any, table: Table, csv: string, jobs: import('./pool.js').Job[], run_steps: number,
 *   reduce_ms: number, seconds: number, workers: number}} Result
 */
/** @type {Result | null} */
let last = null;
/** @type {{destroy(): void, axes: {label?: string}[]}[]} */
let charts = [];
/** @type {ReturnType<typeof drawSphereMap> | null} */
let map = null;

async function run() {
  if (controls.busy) return;
  const p = controls.input(params);
  if (!p) return;
  const po = thePool(true);
  const done = await controls.run(
    (progress, signal) =>
      po.study(p.name, p.params, {
        signal,
        onProgress: (d, total, jobsDone, jobs) =>
          progress(
            d,
            total,
            ` · jobs ${jobsDone}/${jobs} · run-steps ${d.toExponential(2)}/${total.toExponential(2)}`,
          ),
      }),
    'planning…',
  );
  if (!done) return;
  const { out, seconds } = done;
  $('status').textContent =
    `done in ${seconds.toFixed(2)} s on ${po.size} worker${po.size > 1 ? 's' : ''} (${out.jobs.length} jobs, ${out.run_steps.toExponential(3)} run-steps)`;
  last = { ...p, ...out, seconds, workers: po.size };
  try {
    await render(last);
  } catch (e) {
    controls.setError(e);
  }
}

// ---------------------------------------------------------------- results

/** A table cell's text: integers whole, other numbers to 6 significant digits. @param {unknown} x */
const fmt = (x) =>
  x === null || x === undefined
    ? ''
    : typeof x === 'number'
      ? Number.isInteger(x)
        ? String(x)
        : String(Number(x.toPrecision(6)))
      : String(x);

/**
 * A cell of column `col`: the x, y, z of a direction (the sphere's and
 * the mounting map's unit vectors) to 6 decimals, so that the grid's
 * cos 90° reads 0, not 6.12323e-17; any other as fmt. The downloads keep
 * every digit.
 * @param {string} col
 * @param {unknown} x
 */
const cell = (col, x) =>
  typeof x === 'number' && ['x', 'y', 'z'].includes(col.split('.').pop() ?? '')
    ? fmt(Number(x.toFixed(6)))
    : fmt(x);

/** A direction's x, y, z as cells. @param {{x: number, y: number, z: number}} v */
const direction = (v) => [cell('x', v.x), cell('y', v.y), cell('z', v.z)].join(', ');

/**
 * @template {keyof HTMLElementTagNameMap} K
 * @param {K} tag
 * @param {string} [text]
 * @param {Partial<HTMLElementTagNameMap[K]>} [attrs]
 * @returns {HTMLElementTagNameMap[K]}
 */
function el(tag, text, attrs = {}) {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  Object.assign(e, attrs);
  return e;
}

/**
 * A column header: the identifier in words with its unit (the core's
 * columnLabel); the identifier itself, as the CSV and JSON name it, in
 * data-column and the tooltip.
 * @param {string} id
 */
function columnHeader(id) {
  const th = el('th', columnLabel(id), { scope: 'col', title: id });
  th.dataset.column = id;
  return th;
}

/** A table of objects: one column per key (nested objects flattened as a.b). @param {Record<string, any>[]} items */
function objectTable(items) {
  /** @param {Record<string, any>} o @param {string} [pre] @returns {[string, unknown][]} */
  const flat = (o, pre = '') =>
    Object.entries(o).flatMap(([k, v]) =>
      v && typeof v === 'object' && !Array.isArray(v)
        ? flat(v, `${pre}${k}.`)
        : [[`${pre}${k}`, Array.isArray(v) ? v.map(fmt).join(', ') : v]],
    );
  const rows = items.map((o) => flat(o));
  const t = el('table');
  const head = el('tr');
  for (const [k] of rows[0]) head.append(columnHeader(k));
  t.append(el('thead'));
  t.tHead?.append(head);
  const body = el('tbody');
  for (const r of rows) {
    const tr = el('tr');
    for (const [k, v] of r) tr.append(el('td', cell(k, v)));
    body.append(tr);
  }
  t.append(body);
  return t;
}

// The HTML table shows a page of rows at a time (laying out thousands of
// cells would hold the main thread for long); the downloads hold every row.
const PAGE_ROWS = 200;
let tablePage = 0;
/** Shows the current page of the table's rows. @param {Result} r */
function rowsTable(r) {
  const cols = r.csv.split('\n', 1)[0].split(',');
  const n = r.table.rows.length;
  const pages = Math.max(1, Math.ceil(n / PAGE_ROWS));
  tablePage = Math.min(Math.max(0, tablePage), pages - 1);
  const head = el('tr');
  for (const c of cols) head.append(columnHeader(c));
  const table = F.byId('table', HTMLTableElement);
  table.tHead?.replaceChildren(head);
  const frag = document.createDocumentFragment();
  const first = tablePage * PAGE_ROWS;
  for (const row of r.table.rows.slice(first, first + PAGE_ROWS)) {
    const tr = el('tr');
    for (const c of cols) tr.append(el('td', cell(c, row[c])));
    frag.append(tr);
  }
  table.tBodies[0].replaceChildren(frag);
  $('rows-shown').textContent =
    `rows ${n ? first + 1 : 0}–${Math.min(n, first + PAGE_ROWS)} of ${n}`;
  F.byId('rows-prev', HTMLButtonElement).disabled = tablePage === 0;
  F.byId('rows-next', HTMLButtonElement).disabled = tablePage >= pages - 1;
  $('table-note').textContent =
    `Columns as gyrodrift study ${r.name} --csv; angles in degrees; the downloads hold every row.`;
}

/**
 * `x` sorted ascending and each of `ys` in the same order.
 * @param {number[]} x
 * @param {number[][]} ys
 * @returns {number[][]}
 */
function sortedBy(x, ...ys) {
  const idx = x.map((_, i) => i).sort((a, b) => x[a] - x[b]);
  return [idx.map((i) => x[i]), ...ys.map((y) => idx.map((i) => y[i]))];
}

/** The plots of each study. @type {Record<string, (r: Result, box: HTMLElement) => void>} */
const plots = {
  paper() {},
  levels(r, box) {
    for (const f of r.table.fits) {
      const rows = r.table.rows.filter((row) => row.signal === f.signal && row.kind === f.kind);
      const x = rows.map((row) => row.level);
      /** @param {Fit} fit @param {number} v */
      const ev = (fit, v) => fit.coefficients.reduceRight((acc, c) => acc * Math.abs(v) + c, 0);
      charts.push(
        xyChart(box, {
          title: `${f.signal} — ${kindName(f.kind)}: slope ${fmt(f.slope_deg_per_unit)} °/(${f.unit}), R² ${fmt(f.linear.r2)} (line), ${fmt(f.quadratic.r2)} (parabola)`,
          x,
          xLabel: `level, ${f.unit}`,
          yLabel: 'mean RMS error, °',
          series: [
            { label: 'simulation, °', y: rows.map((row) => row.rms_mean_deg) },
            {
              label: `line: ${fmt(f.linear.coefficients[0])} + ${fmt(f.linear.coefficients[1])}·|level| °, R² ${fmt(f.linear.r2)}`,
              y: x.map((v) => ev(f.linear, v)),
              dash: true,
              points: false,
            },
            {
              label: `parabola, R² ${fmt(f.quadratic.r2)}`,
              y: x.map((v) => ev(f.quadratic, v)),
              dash: true,
              points: false,
            },
          ],
          height: 240,
        }),
      );
    }
  },
  magnitude(r, box) {
    const mags = r.params.magnitudes;
    /** The rows of one curve (a kind, and β for the residual bias). @param {Record<string, any>} c */
    const curve = (c) =>
      r.table.rows.filter((row) => row.kind === c.kind && row.beta_deg === c.beta_deg);
    const rb = r.table.summary.filter((c) => c.kind === 'rb');
    const other = r.table.summary.filter((c) => c.kind !== 'rb');
    if (rb.length) {
      const series = rb.flatMap((c) => {
        const rows = curve(c);
        return [
          { label: `simulation β = ${c.beta_deg}°, °`, y: rows.map((row) => row.rms_mean_deg) },
          {
            label: `exact β = ${c.beta_deg}°, °`,
            y: rows.map((row) => row.exact_deg),
            dash: true,
            points: false,
          },
        ];
      });
      const [x, ...ys] = sortedBy(mags, ...series.map((s) => s.y));
      charts.push(
        xyChart(box, {
          title: 'Residual bias: error vs |ω| for directions at β from b',
          x,
          xLabel: '|ω|, rad/s',
          yLabel: 'mean RMS error, °',
          series: series.map((s, i) => ({
            ...s,
            y: ys[i],
            color: ['#1d4e89', '#c0392b', '#27ae60', '#8e44ad', '#d35400', '#16a085'][
              Math.floor(i / 2) % 6
            ],
          })),
        }),
      );
    }
    if (other.length) {
      const series = other.map((c) => ({
        label: `${kindName(c.kind)}, °`,
        y: curve(c).map((row) => row.rms_mean_deg),
      }));
      const [x, ...ys] = sortedBy(mags, ...series.map((s) => s.y));
      charts.push(
        xyChart(box, {
          title: 'Scale factor, white noise, bias instability: error vs |ω|',
          x,
          xLabel: '|ω|, rad/s',
          yLabel: 'mean RMS error, °',
          series: series.map((s, i) => ({ ...s, y: ys[i] })),
        }),
      );
    }
  },
  rate(r, box) {
    for (const k of KINDS) {
      const rows = r.table.rows.filter((row) => row.kind === k.code);
      if (!rows.length) continue;
      const [x, y, sd] = sortedBy(
        rows.map((row) => row.fs),
        rows.map((row) => row.rms_mean_deg),
        rows.map((row) => row.rms_sd_deg),
      );
      charts.push(
        xyChart(box, {
          title: `${k.name}: error vs sampling rate`,
          x,
          xLabel: 'sampling rate fs, Hz',
          yLabel: 'mean RMS error, °',
          logX: x[0] > 0,
          series: [
            { label: 'mean RMS, °', y },
            { label: 'SD over runs, °', y: sd, dash: true },
          ],
          height: 220,
        }),
      );
    }
  },
  budget(r, box) {
    const t = el('table');
    t.dataset.testid = 'budget-bars';
    const top = Math.max(r.table.rss_deg, ...r.table.rows.map((row) => row.rms_mean_deg));
    /** @param {string} label @param {number} v @param {string} colour */
    const bar = (label, v, colour) => {
      const tr = el('tr');
      tr.append(el('th', label, { scope: 'row' }));
      const td = el('td');
      td.style.textAlign = 'left';
      td.style.width = '70%';
      const b = el('div');
      b.style.cssText = `height: 1rem; background: ${colour}; width: ${(100 * v) / top}%`;
      td.append(b);
      const val = el('td', `${fmt(v)} °`);
      val.style.whiteSpace = 'nowrap';
      tr.append(td, val);
      t.append(tr);
    };
    for (const row of r.table.rows)
      bar(
        row.part === 'combined' ? 'all combined' : kindName(row.part),
        row.rms_mean_deg,
        row.part === 'combined' ? '#c0392b' : '#1d4e89',
      );
    bar('root-sum-square of the parts', r.table.rss_deg, '#7f8c8d');
    box.append(
      el(
        'h4',
        'Mean RMS error of each part alone, all combined, and the root-sum-square of the parts, °',
      ),
      t,
    );
  },
  sphere(r) {
    const sel = F.byId('map-kind', HTMLSelectElement);
    const keep = sel.value;
    sel.replaceChildren(...r.table.summary.map((s) => new Option(kindName(s.kind), s.kind)));
    if (r.table.summary.some((s) => s.kind === keep)) sel.value = keep;
    $('map-kind-label').hidden = false;
    $('map-title').textContent =
      `Sphere map: mean RMS error over directions of ω, |ω| = ${r.params.magnitude} rad/s`;
    $('map-box').hidden = false;
    drawMap();
  },
  mounting(r) {
    $('map-kind-label').hidden = true;
    $('map-title').textContent =
      `Mounting map: RMS error vs the direction of a residual bias |b| = ${r.params.bias_magnitude} rad/s on ${r.table.signal}`;
    $('map-box').hidden = false;
    drawMap();
  },
};

function drawMap() {
  const r = last;
  if (!r || !['sphere', 'mounting'].includes(r.name)) return;
  if (r.name === 'sphere') {
    const kind = F.byId('map-kind', HTMLSelectElement).value;
    const rows = r.table.rows
      .filter((row) => row.kind === kind)
      .map((row) => ({ x: row.x, y: row.y, z: row.z, value: row.rms_mean_deg }));
    const b = r.params.bias_direction;
    map = drawSphereMap(F.byId('map', HTMLCanvasElement), rows, {
      label: `mean RMS error (${kindName(kind)}), °`,
      marks: [
        { v: b, label: 'b', shape: 'ring' },
        { v: b.map((/** @type {number} */ c) => -c), label: '−b', shape: 'square' },
      ],
    });
  } else {
    const rows = r.table.rows.map((row) => ({ x: row.x, y: row.y, z: row.z, value: row.rms_deg }));
    const { best, worst } = r.table;
    map = drawSphereMap(F.byId('map', HTMLCanvasElement), rows, {
      label: 'RMS error, °',
      marks: [
        { v: [best.x, best.y, best.z], label: `best ${fmt(best.rms_deg)}°`, shape: 'ring' },
        { v: [worst.x, worst.y, worst.z], label: `worst ${fmt(worst.rms_deg)}°`, shape: 'square' },
      ],
    });
  }
}

/** The study's summary above the table. @param {Result} r */
function summary(r) {
  const t = r.table;
  const box = $('summary');
  switch (r.name) {
    case 'levels':
      box.replaceChildren(
        objectTable(
          t.fits.map((f) => ({
            signal: f.signal,
            kind: f.kind,
            slope_deg_per_unit: f.slope_deg_per_unit,
            unit: f.unit,
            linear_r2: f.linear.r2,
            quadratic_r2: f.quadratic.r2,
            linear: f.linear.coefficients,
            quadratic: f.quadratic.coefficients,
          })),
        ),
      );
      break;
    case 'sphere':
    case 'magnitude':
      box.replaceChildren(objectTable(t.summary));
      break;
    case 'mounting':
      box.replaceChildren(
        el(
          'p',
          `Best mounting (smallest error): bias along (${direction(t.best)}), ${fmt(t.best.rms_deg)}°; worst: (${direction(t.worst)}), ${fmt(t.worst.rms_deg)}°; spread ${fmt(t.spread_deg)}°, mean over directions ${fmt(t.mean_deg)}°.`,
        ),
        objectTable([t.best, t.worst].map((x, i) => ({ which: i ? 'worst' : 'best', ...x }))),
      );
      break;
    case 'rate':
      box.replaceChildren(el('p', `Signal: ${t.signal}.`));
      break;
    case 'paper':
      box.replaceChildren(
        el(
          'p',
          `${t.reproduced} of ${t.rows.length} statements of the paper reproduced at ${r.params.runs} runs (seed ${r.params.seed}); each row states its rule. The JSON download holds them as gyrodrift reproduce writes findings.json (its findings field), with the numbers behind each verdict.`,
        ),
      );
      break;
    case 'budget':
      box.replaceChildren(
        el(
          'p',
          `Root-sum-square of the parts ${fmt(t.rss_deg)}°, combined ${fmt(t.combined_deg)}°: combined / RSS = ${fmt(t.combined_over_rss)}.`,
        ),
      );
      break;
    default:
      box.replaceChildren();
  }
}

/** Shows result `r`: plots, maps, summary, table and parameters. @param {Result} r */
async function render(r) {
  for (const c of charts) c.destroy();
  charts = [];
  map = null;
  const box = $('plots');
  box.replaceChildren();
  $('map-box').hidden = true;
  $('results-caption').textContent =
    `Study ${r.name}: ${r.jobs.length} jobs, ${r.run_steps.toExponential(3)} run-steps, ${r.seconds.toFixed(2)} s on ${r.workers} worker(s), of which ${r.reduce_ms.toFixed(0)} ms merging and reducing (in a worker). Errors are the RMS over time of the orientation error θ, degrees.`;
  $('results').hidden = false;
  plots[r.name](r, box);
  summary(r);
  // Let the browser paint the plots before laying out the table.
  await new Promise((resolve) => requestAnimationFrame(() => setTimeout(resolve, 0)));
  tablePage = 0;
  rowsTable(r);
  $('params-json').textContent = F.shownJson(r.params);
}

const { download } = F;

// ---------------------------------------------------------------- wiring

function init() {
  F.wirePage(form, {
    onChange,
    run,
    onResize: () => last && render(last),
    pool: () => thePool(),
    controls,
  });
  $('map-kind').addEventListener('change', drawMap);
  $('rows-prev').addEventListener('click', () => {
    tablePage--;
    if (last) rowsTable(last);
  });
  $('rows-next').addEventListener('click', () => {
    tablePage++;
    if (last) rowsTable(last);
  });
  const canvas = F.byId('map', HTMLCanvasElement);
  canvas.addEventListener('mousemove', (e) => {
    if (!map) return;
    const rect = canvas.getBoundingClientRect();
    const v = map.valueAt(
      ((e.clientX - rect.left) * canvas.width) / rect.width,
      ((e.clientY - rect.top) * canvas.height) / rect.height,
    );
    $('map-hover').textContent = v
      ? `Direction ${v.index}: azimuth ${v.az.toFixed(1)}°, elevation ${v.el.toFixed(1)}°, ${fmt(v.value)}°.`
      : '';
  });
  $('dl-json').addEventListener(
    'click',
    () =>
      last &&
      download(
        `gyrodrift-study-${last.name}.json`,
        'application/json',
        JSON.stringify(last.table, null, 2),
      ),
  );
  $('dl-csv').addEventListener(
    'click',
    () => last && download(`gyrodrift-study-${last.name}.csv`, 'text/csv', last.csv),
  );
  $('dl-params').addEventListener(
    'click',
    () =>
      last &&
      download(
        `gyrodrift-study-${last.name}-params.json`,
        'application/json',
        F.jsonText(last.params),
      ),
  );
  showHide();
  if (F.testing()) {
    /** @type {any} */ (window).gyrodriftStudy = {
      params,
      run,
      cancel: () => controls.cancel(),
      result: () => last,
      paramsJson: () => last && F.jsonText(last.params), // what the parameters' download holds
      map: () => map,
      axes: () => charts.map((c) => c.axes.map((a) => a.label)),
    };
  }
  document.documentElement.dataset.ready = '1';
}

init();
