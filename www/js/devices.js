// @ts-check
// "Which device is enough?": device presets (the core's list, meta()) on the
// calculator's movement at time t (a recording cut to its first t seconds
// by the core, core.movementAt), each simulated as the scenario
// `simulate --device NAME [--uncalibrated]` builds (the pool's plan → simulate, its cache
// keyed by part scenario), ranked by the median and the p95 of the final θ
// as `gyrodrift compare --json` ranks them, each with its dominant error
// type (the headline's largest mean-square share) and its datasheet
// conversion at the signal's rate (the worker's convertSpec).
//
//   devices ☑ + t ─► per device: plan, simulate (all parts), headline, convertSpec
//               ─► table ranked by median (rank by p95 beside it), "use this", bar chart (SVG)

import * as core from './core.js';
import * as F from './form.js';
import { barChart } from './charts.js';

/**
 * One device's entry, as the CLI's `ranking.devices[]`.
 * @typedef {{device: string, name: string, median_deg: number, p95_deg: number,
 *   dominant: string | null, shares: import('./core.js').Share[], conversion: any}} Entry
 * @typedef {{entries: Entry[], by_median: string[], by_p95: string[], at: number,
 *   recording: boolean, uncalibrated: boolean}} Ranking
 *   `at`: t, s — the duration simulated (core.movementAt makes every scenario last it)
 */

/** @param {string} tag @param {(Node | string)[]} children @param {Record<string, string>} [attrs] */
function el(tag, children = [], attrs = {}) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  e.append(...children);
  return e;
}

/** Device ids sorted by `key` ascending (the CLI's `ranked`). @param {Entry[]} entries @param {'median_deg' | 'p95_deg'} key */
const ranked = (entries, key) =>
  entries
    .slice()
    .sort((a, b) => a[key] - b[key])
    .map((e) => e.device);

/** The conversion's line named `name` as a span with its unit, or '—'. @param {any} conversion @param {RegExp} name @param {string} testid */
function line(conversion, name, testid) {
  const l = conversion?.lines?.find((/** @type {{name: string}} */ x) => name.test(x.name));
  return l ? F.numberSpan(l.value, l.unit, testid) : '—';
}

/** The errors a conversion leaves out for want of a figure (the core's list), or '—'. @param {any} conversion */
const notSimulated = (conversion) => conversion?.not_simulated?.join(', ') || '—';

/** How the devices were calibrated, in words (the core's default capture). @param {boolean} uncalibrated */
function calibrationWords(uncalibrated) {
  if (uncalibrated) return "uncalibrated: the datasheets' zero-rate offsets as they are";
  const c = core.meta().defaults.calibration.bias_capture;
  return `each after ${c.duration ? `a ${c.duration}` : `a ${c.samples}-sample`} bias capture at rest`;
}

/**
 * The ranking table's columns: the header, whether the column holds words
 * (set flush left; numbers are flush right) and the cell of the device
 * ranked `i` (0-based) by median.
 * @typedef {{head: string, words?: boolean, cell: (e: Entry, i: number) => HTMLElement}} Column
 * @param {Ranking} r @param {(id: string, uncalibrated: boolean) => void} useDevice
 * @returns {Column[]}
 */
function columns(r, useDevice) {
  const parts = [...core.meta().kinds, ...core.meta().parts];
  /** @param {Entry} e */
  const use = (e) => {
    const b = el('button', ['use this'], { type: 'button', 'data-testid': `dv-use-${e.device}` });
    b.addEventListener('click', () => useDevice(e.device, r.uncalibrated));
    return b;
  };
  return [
    { head: 'rank (median)', cell: (_, i) => el('td', [String(i + 1)]) },
    {
      head: 'device',
      words: true,
      cell: (e) => el('th', [e.name], { scope: 'row', class: 'name' }),
    },
    {
      head: 'median final θ, °',
      cell: (e) => el('td', [F.numberSpan(e.median_deg, '°', `dv-median-${e.device}`)]),
    },
    {
      head: 'p95 final θ, °',
      cell: (e) => el('td', [F.numberSpan(e.p95_deg, '°', `dv-p95-${e.device}`)]),
    },
    { head: 'rank (p95)', cell: (e) => el('td', [String(r.by_p95.indexOf(e.device) + 1)]) },
    {
      head: 'dominant error type',
      words: true,
      cell: (e) =>
        el('td', [parts.find((k) => k.code === e.dominant)?.name ?? 'none'], {
          'data-kind': e.dominant ?? '',
        }),
    },
    {
      head: 'noise density',
      cell: (e) => el('td', [line(e.conversion, /^noise density ND$/, `dv-nd-${e.device}`)]),
    },
    {
      head: 'bias instability',
      cell: (e) => el('td', [line(e.conversion, /^bias instability B$/, `dv-bi-${e.device}`)]),
    },
    {
      head: 'not simulated (no datasheet figure)',
      words: true,
      cell: (e) =>
        el('td', [notSimulated(e.conversion)], { 'data-testid': `dv-not-simulated-${e.device}` }),
    },
    { head: '', cell: (e) => el('td', [use(e)]) },
  ];
}

/** Shows ranking `r` in `out`. @param {HTMLElement} out @param {Ranking} r @param {(id: string, uncalibrated: boolean) => void} useDevice */
function show(out, r, useDevice) {
  const cols = columns(r, useDevice);
  /** @param {HTMLElement} cell @param {Column} c */
  const aligned = (cell, c) => {
    cell.classList.add(c.words ? 'words' : 'number');
    return cell;
  };
  const rows = r.by_median.map((id, i) => {
    const e = /** @type {Entry} */ (r.entries.find((x) => x.device === id));
    return el(
      'tr',
      cols.map((c) => aligned(c.cell(e, i), c)),
      { 'data-device': id },
    );
  });
  const head = cols.map((c) => aligned(el('th', [c.head], { scope: 'col' }), c));
  const chart = el('div', [], { class: 'chart', 'data-testid': 'dv-chart' });
  out.replaceChildren(
    el(
      'p',
      [
        `final θ at t = ${F.fmt(r.at)} s${r.recording ? `, the recording's first ${F.fmt(r.at)} s` : ''}, ranked by the median over runs (p95 beside it); ${calibrationWords(r.uncalibrated)}. A device is simulated without the errors its datasheet gives no figure for: its θ is then a lower bound beside a device that has them.`,
      ],
      {
        class: 'help',
      },
    ),
    el(
      'div',
      [
        el('table', [el('thead', [el('tr', head)]), el('tbody', rows)], {
          'data-testid': 'dv-table',
        }),
      ],
      { class: 'table-wrap' },
    ),
    chart,
  );
  out.hidden = false;
  barChart(
    chart,
    r.by_median.map((id) => {
      const e = /** @type {Entry} */ (r.entries.find((x) => x.device === id));
      return { label: e.device, values: [e.median_deg, e.p95_deg] };
    }),
    { series: ['median', 'p95'], axisLabel: `final θ at t = ${F.fmt(r.at)} s, °` },
  );
}

/**
 * Wires the section: the devices' checkboxes from the core's presets,
 * Compare (submit) and Cancel.
 * @param {{pool: () => import('./pool.js').Pool, movement: () => Record<string, any>,
 *   useDevice: (id: string, uncalibrated: boolean) => void}} page
 * @returns {{run: () => Promise<Ranking | null>, last: () => Ranking | null}}
 */
export function wire({ pool, movement, useDevice }) {
  const form = F.byId('dv-form', HTMLFormElement);
  const fields = F.fields(form);
  const controls = new F.RunControls(form, 'dv-');
  const m = core.meta();
  const first = [m.defaults.device, ...m.presets.map((p) => p.id)]
    .filter((id, i, a) => a.indexOf(id) === i)
    .slice(0, 3);
  F.$('dv-devices').replaceChildren(
    ...m.presets.map((p) =>
      el('label', [
        el('input', [], {
          type: 'checkbox',
          name: 'dv_device',
          value: p.id,
          'data-testid': `dv-device-${p.id}`,
          ...(first.includes(p.id) ? { checked: '' } : {}),
        }),
        ` ${p.name}`,
      ]),
    ),
  );
  /** @type {Ranking | null} */
  let last = null;

  const read = () => {
    const ids = Array.from(form.querySelectorAll('input[name=dv_device]:checked')).map(
      (e) => /** @type {HTMLInputElement} */ (e).value,
    );
    if (!ids.length)
      throw Object.assign(new F.InputError('devices: choose at least one'), { field: 'devices' });
    const at = fields.dv_at.valueAsNumber;
    if (!(at > 0))
      throw Object.assign(
        new F.InputError(`at time t: must be > 0 s (got "${fields.dv_at.value}")`),
        { field: 'at' },
      );
    const movement0 = movement();
    const recording = Boolean(movement0.signal.samples && !movement0.signal.samples.stride_average);
    // the core cuts a recording to its first t seconds (an error with field `at` beyond it)
    const base = core.movementAt(movement0, at);
    /** @type {Record<string, string>} the scenario's calibration (absent: the preset's default) */
    const calibration = fields.dv_uncalibrated.checked ? { calibration: 'uncalibrated' } : {};
    return {
      at,
      recording,
      ids,
      calibration,
      scenarios: ids.map((id) => ({
        ...base,
        noise: { device: id, ...calibration },
      })),
    };
  };

  const run = async () => {
    const input = controls.input(read);
    if (!input) return null;
    const done = await controls.run(async (progress, signal) => {
      const p = pool();
      controls.phase('planning');
      /** @type {import('./pool.js').Plan[]} */
      const plans = [];
      for (const sc of input.scenarios) plans.push(await p.plan(sc, { signal }));
      const steps = plans.map((pl) => pl.parts.reduce((a, part) => a + part.runs * pl.samples, 0));
      const total = steps.reduce((a, b) => a + b, 0);
      let before = 0;
      /** @type {Entry[]} */
      const entries = [];
      for (let i = 0; i < plans.length; i++) {
        const id = input.ids[i];
        const name = m.presets.find((x) => x.id === id)?.name ?? id;
        const summaries = await p.simulate(input.scenarios[i], plans[i], {
          signal,
          onProgress: (d) => progress(before + d, total, ` · ${name}`),
        });
        before += steps[i];
        const h = core.headline(
          plans[i].parts.map((part, j) => ({ kind: part.kind, summary: summaries[j] })),
          plans[i].scenario,
        );
        const combined = summaries[summaries.length - 1];
        const conv = await p.one(
          {
            op: 'spec',
            request: JSON.stringify({ device: id, fs: plans[i].fs, ...input.calibration }),
          },
          { signal },
        );
        const dominant = h.segments[0]?.part ?? null;
        entries.push({
          device: id,
          name,
          median_deg: combined.final_deg.p50,
          p95_deg: combined.final_deg.p95,
          dominant,
          shares: h.shares,
          conversion: conv.conversion,
        });
      }
      return entries;
    });
    if (!done) return null;
    const entries = done.out;
    last = {
      entries,
      by_median: ranked(entries, 'median_deg'),
      by_p95: ranked(entries, 'p95_deg'),
      at: input.at,
      recording: input.recording,
      uncalibrated: 'calibration' in input.calibration,
    };
    controls.status.textContent = `done in ${done.seconds.toFixed(2)} s`;
    show(F.$('dv-out'), last, useDevice);
    return last;
  };
  return controls.section(run, () => last);
}
