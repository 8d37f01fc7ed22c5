// @ts-check
// "What spec do I need?": the inverse search of the core (src/require.rs,
// through src/wasm/require.rs) on the calculator's movement, in one worker
// of the pool — the search runs its simulations one after another, the
// same calls as `gyrodrift require --json`, so the numbers are the CLI's.
//
//   form (target °, t s, quantile, metric, kinds, residual bias drawn | along X,Y,Z,
//         bias-instability form, τ, noise density for the capture time, device)
//     + the calculator's movement (app.js movement(): signal, fs, runs, seed)
//     ─► pool.require(scenario, request) ─► {kinds: {code: Requirement}, device: {device, advice}}
//     ─► a table per kind: level and interval (simulation units), datasheet figures;
//        with a device: its share and factor per kind, what to improve first and by how much
//
// Every number shown carries its full value in data-value (F.numberSpan);
// an error's field (target_deg, at, quantile, tau, rb_direction, nd,
// kinds, device) marks the control with that data-field.

import * as core from './core.js';
import * as F from './form.js';

/**
 * @typedef {{value: number, interval: [number, number], unit: string}} Figure a datasheet figure
 * @typedef {{knob: any, level: number, interval: [number, number], unit: string, value_deg: number,
 *   value_interval_deg: [number, number], runs: number, evaluations: number,
 *   datasheet: Record<string, Figure>}} Requirement src/require.rs
 * @typedef {{kind: string, share: number, device_level: number | null, required_level: number,
 *   factor: number | null}} KindAdvice
 * @typedef {{value_deg: number, value_interval_deg: [number, number], meets: boolean,
 *   measurement_deg: number | null, kinds: KindAdvice[], improve_first: string | null,
 *   improve_by: number | null}} Advice
 * @typedef {{target: any, duration: number, fs: number, runs: number, seed: number,
 *   noise_density_for_capture: number | null, kinds: Record<string, Requirement>,
 *   device: {device: string, advice: Advice} | null, evaluations: number}} Answer
 */

/** The figures' names in words (the keys are the core's, src/require.rs figures()). */
const FIGURE_NAMES = {
  noise_density: 'noise density',
  angle_random_walk: 'angle random walk',
  bias_instability: 'bias instability',
  rate_random_walk: 'rate random walk',
  residual_bias_sigma: 'residual bias σ',
  residual_bias: 'residual bias',
  bias_capture_time: 'bias-capture time',
  sensitivity_error: 'sensitivity error',
};

/**
 * The residual bias direction typed as `X,Y,Z`, read as the CLI reads
 * `--rb-direction` (three comma-separated finite numbers); the core
 * rejects a zero vector (field rb_direction).
 * @param {string} text
 * @returns {[number, number, number]}
 */
function direction(text) {
  const items = text.split(',').map((t) => t.trim());
  /** @param {string} why */
  const fail = (why) =>
    Object.assign(new F.InputError(`direction X,Y,Z: ${why} (e.g. 0,0,1)`), {
      field: 'rb_direction',
    });
  if (items.length !== 3) throw fail(`expected three numbers X,Y,Z, got ${items.length}`);
  const v = items.map((t, i) => {
    const x = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(t) ? Number(t) : NaN;
    if (!Number.isFinite(x)) throw fail(`item ${i + 1} "${t}" is not a number`);
    return x;
  });
  return [v[0], v[1], v[2]];
}

/** A kind's name as the core gives it. @param {string} code */
const kindName = (code) => core.meta().kinds.find((k) => k.code === code)?.name ?? code;
/** A kind's code from its serde name (`white_noise`) or its code. @param {string} kind */
const kindCode = (kind) =>
  core.meta().kinds.find((k) => k.field === kind || k.code === kind)?.code ?? kind;

/** @param {string} tag @param {(Node | string)[]} children @param {Record<string, string>} [attrs] */
function el(tag, children = [], attrs = {}) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  e.append(...children);
  return e;
}

/** A number and its 95 % interval as spans ("1.2e-3 (9.8e-4 … 1.5e-3) rad/s"). @param {number} v @param {[number, number]} iv @param {string} unit @param {string} id */
function withInterval(v, iv, unit, id) {
  return el('span', [
    F.numberSpan(v, unit, id),
    ' (',
    F.numberSpan(iv[0], '', `${id}-lo`),
    ' … ',
    F.numberSpan(iv[1], '', `${id}-hi`),
    ')',
  ]);
}

/** One kind's table: its level and each datasheet figure. @param {string} code @param {Requirement} r */
function kindTable(code, r) {
  const rows = [
    el('tr', [
      el('th', ['level (simulation units)'], { scope: 'row' }),
      el('td', [withInterval(r.level, r.interval, r.unit, `rq-level-${code}`)]),
    ]),
    ...Object.entries(r.datasheet).map(([name, f]) =>
      el('tr', [
        el('th', [/** @type {Record<string, string>} */ (FIGURE_NAMES)[name] ?? name], {
          scope: 'row',
        }),
        el('td', [withInterval(f.value, f.interval, f.unit, `rq-fig-${code}-${name}`)]),
      ]),
    ),
  ];
  return el('div', [
    el('h3', [`${kindName(code)}: ${r.knob ? describeKnob(r.knob) : ''}`]),
    el('div', [el('table', [el('tbody', rows)], { 'data-testid': `rq-table-${code}` })], {
      class: 'table-wrap',
    }),
    el(
      'p',
      [
        `θ at the level: `,
        withInterval(r.value_deg, r.value_interval_deg, '°', `rq-value-${code}`),
        ` — ${r.runs} run${r.runs > 1 ? 's' : ''} per evaluation, ${r.evaluations} evaluations; interval: 95 %.`,
      ],
      { class: 'help' },
    ),
  ]);
}

/** The knob in words (its serde form, src/require.rs Knob). @param {any} knob */
function describeKnob(knob) {
  if (knob === 'white_noise') return 'σ per sample, every axis';
  if (knob === 'scale_factor') return 's, every axis';
  if (knob === 'residual_bias_drawn') return 'drawn per run, σ per axis';
  if (knob === 'rate_random_walk') return 'rate random walk K, every axis';
  if (knob.gauss_markov) return `Gauss–Markov σ_B at τ = ${knob.gauss_markov.tau} s, every axis`;
  if (knob.residual_bias_fixed)
    return `|b| along (${knob.residual_bias_fixed.direction.join(', ')})`;
  return '';
}

/** The device's advice. @param {string} device @param {Advice} a @param {Answer} ans */
function adviceBlock(device, a, ans) {
  const q = ans.target.quantile * 100;
  const rows = a.kinds.map((k) => {
    const code = kindCode(k.kind);
    return el('tr', [
      el('th', [kindName(code)], { scope: 'row' }),
      el('td', [F.numberSpan(100 * k.share, '%', `rq-share-${code}`)]),
      el('td', [
        k.factor === null
          ? 'another form than searched'
          : el('span', [F.numberSpan(k.factor, '×', `rq-factor-${code}`)]),
      ]),
    ]);
  });
  const first =
    a.improve_first === null
      ? a.meets
        ? 'nothing: it meets the target'
        : 'the misalignment, saturation or quantisation (above the target alone)'
      : kindName(kindCode(a.improve_first));
  return el('div', [
    el('h3', [
      `${device}: θ at the ${q} % quantile `,
      withInterval(a.value_deg, a.value_interval_deg, '°', 'rq-device-value'),
      a.meets ? ' — meets the target' : ' — misses the target',
    ]),
    el('p', [
      'improve first: ',
      el('strong', [first], {
        'data-testid': 'rq-improve-first',
        'data-kind': a.improve_first ? kindCode(a.improve_first) : '',
      }),
      ...(a.improve_by === null
        ? []
        : [', by a factor of ', F.numberSpan(a.improve_by, '×', 'rq-improve-by')]),
    ]),
    el(
      'div',
      [
        el(
          'table',
          [
            el('thead', [
              el('tr', [
                el('th', ['error type'], { scope: 'col' }),
                el('th', ['share of the combined mean square'], { scope: 'col' }),
                el('th', ['device level ÷ largest level that meets the target alone'], {
                  scope: 'col',
                }),
              ]),
            ]),
            el('tbody', rows),
          ],
          { 'data-testid': 'rq-advice' },
        ),
      ],
      { class: 'table-wrap' },
    ),
  ]);
}

/** Shows answer `ans` in `out`. @param {HTMLElement} out @param {Answer} ans */
function show(out, ans) {
  const t = ans.target;
  out.replaceChildren(
    el(
      'p',
      [
        `${t.metric === 'rms' ? 'RMS θ' : 'θ'} ≤ ${t.deg}° at ${t.at} s for ${t.quantile * 100} % of runs; ${ans.runs} runs, seed ${ans.seed}, fs ${ans.fs} Hz.`,
        ...(ans.noise_density_for_capture === null
          ? []
          : [
              ' Bias-capture time for a noise density of ',
              F.numberSpan(ans.noise_density_for_capture, 'rad/s/√Hz', 'rq-nd-used'),
              '.',
            ]),
      ],
      { class: 'help' },
    ),
    ...Object.entries(ans.kinds).map(([code, r]) => kindTable(code, r)),
    ...(ans.device ? [adviceBlock(ans.device.device, ans.device.advice, ans)] : []),
  );
  out.hidden = false;
}

/**
 * Wires the section: the kinds' checkboxes and the device list from the
 * core's facts, Find (submit) and Cancel.
 * @param {{pool: () => import('./pool.js').Pool, movement: () => Record<string, any>}} page
 * @returns {{run: () => Promise<Answer | null>, last: () => Answer | null}}
 */
export function wire({ pool, movement }) {
  const form = F.byId('rq-form', HTMLFormElement);
  const fields = F.fields(form);
  const controls = new F.RunControls(form, 'rq-');
  const m = core.meta();
  F.$('rq-kinds').replaceChildren(
    ...m.kinds.map((k) =>
      el('label', [
        el('input', [], {
          type: 'checkbox',
          name: 'rq_kind',
          value: k.code,
          checked: '',
          'data-testid': `rq-kind-${k.code}`,
        }),
        ` ${k.name}`,
      ]),
    ),
  );
  const device = F.byId('rq-device', HTMLSelectElement);
  for (const p of m.presets) device.append(new Option(p.name, p.id));
  /** @type {Answer | null} */
  let last = null;

  const read = () => {
    const n = (/** @type {string} */ name) => fields[name].valueAsNumber;
    const kinds = Array.from(form.querySelectorAll('input[name=rq_kind]:checked')).map(
      (e) => /** @type {HTMLInputElement} */ (e).value,
    );
    /** @type {Record<string, any>} */
    const request = {
      target: {
        deg: n('rq_target'),
        at: n('rq_at'),
        quantile: n('rq_quantile'),
        metric: fields.rq_metric.value,
      },
      kinds,
      random_walk: fields.rq_bi.value === 'rrw',
      tau: n('rq_tau'),
    };
    if (fields.rq_rb.value === 'fixed')
      request.rb_direction = direction(fields.rq_rb_direction.value);
    const nd = fields.rq_nd.value.trim();
    // the core's unit parser (a bare number in °/s/√Hz); an error names field `nd`
    if (nd) request.nd = core.read(nd, '°/s/√Hz', ['noise_density'], 'nd').si;
    if (device.value) {
      request.device = device.value;
      if (fields.rq_uncalibrated.checked) request.calibration = 'uncalibrated';
    }
    /** @type {[string, string, number][]} an empty box, with the core's field name */
    const boxes = [
      ['target_deg', 'target θ', request.target.deg],
      ['at', 'at time t', request.target.at],
      ['quantile', 'share of runs', request.target.quantile],
      ['tau', 'correlation time τ', request.tau],
    ];
    for (const [field, what, v] of boxes)
      if (!Number.isFinite(v))
        throw Object.assign(new F.InputError(`${what}: enter a number`), { field });
    return { scenario: movement(), request };
  };

  const run = async () => {
    const input = controls.input(read);
    if (!input) return null;
    const done = await controls.run(async (_progress, signal) => {
      controls.phase('searching: 0 simulations');
      return pool().require(input.scenario, input.request, {
        signal,
        onProgress: (n) => controls.phase(`searching: ${n} simulations done`),
      });
    });
    if (!done) return null;
    last = done.out;
    controls.status.textContent = `done in ${done.seconds.toFixed(2)} s, ${last.evaluations} simulations in one worker`;
    show(F.$('rq-out'), last);
    return last;
  };
  const rbForm = () => {
    F.$('rq-rb-direction-field').hidden = fields.rq_rb.value !== 'fixed';
  };
  fields.rq_rb.addEventListener('change', rbForm);
  rbForm();
  return controls.section(run, () => last);
}
