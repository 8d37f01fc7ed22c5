// @ts-check
// CSV recordings and their import panel. A worker runs the core's importer
// (gyrodrift::signal::import::import_bytes through wasm: dialect, columns,
// units, rate, segments, resampling) and the typical stride; the panel
// beside the drop zone shows what was found and asks for every answer the
// importer may need, each control pre-filled with what was detected.
//
//   file ─► bytes ─► worker 'import' {bytes, options, strides: true}
//        ─► {report, fs, omega (Float64Array, x y z per sample), strides}   ─► panel, preview plot
//        └─ an error ─► worker 'columns' {bytes} ─► {columns, sensors}      ─► the controls to answer it
//   a control's answer (sensor, fs, units, gyro_cols, segment) ─► options ─► 'import' again at once
//   scenario.signal = {samples: {fs, omega: [[x, y, z], …][, stride_average: true]}}  (the CLI reads the same JSON)
//
// The answers are the user's only: a control shows the detected value until
// it is changed, and only changed controls go into the options. An error's
// `field` (an import option) marks the control that answers it; errors stay
// in the panel, and are focused only when they follow the choice of a file.

import { $, byId, fields, errorField, errorMessage, fmt } from './form.js';
import { importChart } from './charts.js';

/**
 * An imported recording: the file's name and bytes, the importer's report,
 * the rate (Hz), ω (rad/s, x y z per sample) and the typical stride found.
 * @typedef {{name: string, bytes: Uint8Array, report: Record<string, any>, fs: number,
 *   omega: Float64Array, strides: Record<string, any>, vertical: number[] | null,
 *   vertical_from: string | null}} Recording (`vertical`: the world's up at the first sample from
 *   the accelerometer's first still second, or null with `vertical_from` saying why)
 */

/**
 * What the user answered (ImportOptions' names).
 * @typedef {{sensor?: string, fs?: number, units?: string, gyro_cols?: number[], segment?: number}} Answers
 */

/** The chosen file. @type {{name: string, bytes: Uint8Array} | null} */
let file = null;
/** The imported recording, null while the file does not import. @type {Recording | null} */
let loaded = null;
/** The file's columns and the sensors with gyro columns. @type {{columns: string[], sensors: string[]} | null} */
let layout = null;
/** @type {Answers} */
let answers = {};
/** The last import's error, null after a success. @type {unknown} */
let failure = null;
/** Imports started: an answer that arrives after a newer request is dropped. */
let requests = 0;
/** The import in flight (a newer one or Cancel aborts it). @type {AbortController | null} */
let importing = null;
/** The gyro-column selects were asked for. */
let choosingGyro = false;

/**
 * What the page gives: `onLoaded()` after each import, `pool()` the pool
 * whose worker imports.
 * @typedef {{onLoaded: () => void, pool: () => import('./pool.js').Pool}} Hooks
 */
/** @type {Hooks} */
let hooks = {
  onLoaded: () => {},
  pool: () => {
    throw new Error('csv.wire was not called');
  },
};

const form = () => fields(byId('form', HTMLFormElement));

/** The imported recording, or null. */
export function current() {
  return loaded;
}

/** Whether the typical stride is to be used instead of the samples. */
export function strideAverage() {
  const box = document.querySelector('[data-testid=csv-stride-average]');
  return box instanceof HTMLInputElement && box.checked && !box.disabled;
}

/** Why there is no recording yet (for the Run error), '' when a file imported or none was chosen. */
export function pending() {
  return file && !loaded
    ? `${file.name} did not import yet: see the panel beside the drop zone`
    : '';
}

/**
 * The scenario's signal source for the imported recording, its samples the
 * import's own Float64Array (x, y, z per sample, rad/s): the core and the
 * workers read it so, a structured clone copies one buffer instead of a
 * million small arrays, and the JSON texts write it as the CLI's rows
 * (form.js jsonText).
 * @param {Recording} c
 */
export function source(c) {
  /** @type {{fs: number, omega: Float64Array, stride_average?: boolean}} */
  const samples = { fs: c.fs, omega: c.omega };
  if (strideAverage()) samples.stride_average = true;
  return { samples };
}

// ---------------------------------------------------------------- the panel's elements

/**
 * An element with attributes (`testid` → data-testid) and children.
 * @param {string} tag
 * @param {Record<string, string | boolean>} [attrs]
 * @param {(Node | string)[]} children
 */
function h(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === false) continue;
    e.setAttribute(k === 'testid' ? 'data-testid' : k, v === true ? '' : v);
  }
  e.append(...children);
  return e;
}

/** A labelled control with a help line. @param {string} label @param {HTMLElement} control @param {string} help */
const field = (label, control, help) =>
  h('label', { class: 'field' }, label, control, h('small', { class: 'help' }, help));

/** The panel's control with data-testid `id`. @param {string} id */
function control(id) {
  const e = document.querySelector(`#csv-panel [data-testid=${id}]`);
  if (!(e instanceof HTMLInputElement || e instanceof HTMLSelectElement))
    throw new Error(`the import panel has no control ${id}`);
  return e;
}

/** Builds the panel's controls into `panel` (#csv-panel). @param {HTMLElement} panel */
function build(panel) {
  const sel = (/** @type {string} */ id, /** @type {string} */ answer) =>
    h('select', { testid: id, 'data-answers': answer });
  const gyro = ['x', 'y', 'z'].map((a) =>
    field(`gyro ${a} column`, sel(`csv-gyro-${a}`, 'gyro_cols'), `The file's column of ω${a}.`),
  );
  // Beside the panel, not in it: the panel shows once a file has imported,
  // and the first reading of a large one takes seconds.
  panel.before(
    h(
      'div',
      { class: 'row' },
      h('p', { id: 'csv-status', role: 'status', class: 'help' }),
      h(
        'button',
        { type: 'button', id: 'csv-cancel', testid: 'csv-cancel', hidden: true },
        'Cancel reading',
      ),
    ),
  );
  panel.replaceChildren(
    h('div', {
      id: 'csv-error',
      testid: 'csv-error',
      role: 'alert',
      class: 'error',
      tabindex: '-1',
      hidden: true,
    }),
    h(
      'div',
      { class: 'row' },
      h(
        'span',
        { id: 'csv-sensor-field', hidden: true },
        field(
          'sensor',
          sel('csv-sensor', 'sensor'),
          'The file holds several sensors: use this one.',
        ),
      ),
      field(
        "file's sampling rate fs, Hz",
        h('input', {
          type: 'number',
          step: 'any',
          min: '0',
          testid: 'csv-fs',
          'data-answers': 'fs',
        }),
        '',
      ),
      field('units', sel('csv-units', 'units'), 'Unit of the three gyro columns.'),
      h(
        'span',
        { id: 'csv-segment-field', hidden: true },
        field(
          'segment',
          sel('csv-segment', 'segment'),
          'Gaps longer than 0.1 s split the recording: use this part.',
        ),
      ),
    ),
    h(
      'label',
      { class: 'check' },
      h('input', { type: 'checkbox', testid: 'csv-choose-gyro' }),
      ' choose the gyro columns',
    ),
    h('div', { class: 'row', id: 'csv-gyro', hidden: true }, ...gyro),
    h(
      'label',
      { class: 'check' },
      h('input', { type: 'checkbox', testid: 'csv-stride-average' }),
      ' use the typical stride ',
      h('output', { id: 'csv-stride-info', testid: 'csv-stride-info' }),
    ),
    h('div', { id: 'csv-preview', class: 'preview' }),
    h('div', {
      id: 'csv-plot',
      class: 'chart',
      role: 'img',
      'aria-label': '|ω| of the recording, walking parts and strides marked',
    }),
  );
}

// ---------------------------------------------------------------- importing

/** The importer's options: the user's answers. */
function importOptions() {
  /** @type {Record<string, any>} */
  const o = { ...answers };
  if (o.gyro_cols) o.gyro_cols = [...o.gyro_cols];
  return o;
}

/**
 * Imports with the accelerometer asked for (the vertical from its first
 * still second); a file without accelerometer columns imports all the same,
 * its `vertical_from` saying why there is no vertical. In a worker of its
 * own: cancelling stops it alone, and its memory goes with it. `onProgress`
 * is told the fraction of the file read (1: the rows are read, the typical
 * stride comes next).
 * @param {Uint8Array} bytes
 * @param {AbortSignal} signal
 * @param {(fraction: number) => void} onProgress
 */
function importRecording(bytes, signal, onProgress) {
  const options = { ...importOptions(), accelerometer: true };
  const msg = { op: 'import', bytes, options, strides: true };
  return hooks.pool().alone(msg, { signal, onProgress });
}

/**
 * Says that `name` (`size` bytes) is being read: the percentage of it read
 * (`progress`), then that its typical stride is being found, with the
 * seconds taken after the first, and shows Cancel, which aborts `ctl`.
 * `done` hides them again.
 * @param {string} name
 * @param {number} size
 * @param {AbortController} ctl
 */
function showReading(name, size, ctl) {
  const status = $('csv-status');
  const cancel = $('csv-cancel');
  const file = `${name} (${fmt(size / 1e6)} MB)`;
  const t0 = performance.now();
  let read = 0;
  const show = () => {
    const s = Math.floor((performance.now() - t0) / 1000);
    const what =
      read < 1
        ? `reading ${file}: ${Math.floor(100 * read)} % of it…`
        : `${file} read; finding its typical stride…`;
    status.textContent = s ? `${what} ${s} s` : what;
  };
  show();
  cancel.hidden = false;
  cancel.onclick = () => ctl.abort();
  const tick = setInterval(show, 1000);
  return {
    /** @param {number} fraction */
    progress(fraction) {
      read = fraction;
      show();
    },
    done() {
      clearInterval(tick);
      if (importing === ctl) {
        cancel.hidden = true;
        cancel.onclick = null;
      }
    },
  };
}

/**
 * Imports the chosen file with the answers; `focus`: the error (if any)
 * takes the focus (after the choice of a file, not while typing).
 * @param {boolean} focus
 */
async function load(focus) {
  if (!file) return;
  const { name, bytes } = file;
  const mine = ++requests;
  importing?.abort();
  const ctl = new AbortController();
  importing = ctl;
  const reading = showReading(name, bytes.length, ctl);
  let stopped = false;
  try {
    const r = await importRecording(bytes, ctl.signal, reading.progress);
    if (mine !== requests) return;
    const { report, fs, omega, strides, vertical, vertical_from } = r;
    loaded = { name, bytes, report, fs, omega, strides, vertical, vertical_from };
    layout = { columns: r.report.columns, sensors: r.report.sensors };
    failure = null;
  } catch (e) {
    if (mine !== requests) return;
    loaded = null;
    stopped = ctl.signal.aborted;
    failure = stopped ? null : e;
    if (!layout) {
      try {
        // in a worker of its own, as the import: not the pool's, whose memory would keep the file's size
        layout = await hooks.pool().alone({ op: 'columns', bytes }, { signal: ctl.signal });
      } catch (_) {
        layout = null; // the import's error says why
      }
    }
    if (mine !== requests) return;
  } finally {
    reading.done();
  }
  $('csv-status').textContent = stopped
    ? `Reading ${name} was cancelled: choose the file again, or change an answer below, to read it.`
    : '';
  render();
  hooks.onLoaded(); // shows the recording's part of the form
  showError(failure, focus);
}

/**
 * Shows error `e` in the panel ('' hides it) and marks the control that
 * answers it; `focus` moves the focus to it.
 * @param {unknown} e
 * @param {boolean} focus
 */
function showError(e, focus) {
  const box = $('csv-error');
  for (const c of document.querySelectorAll('#csv-panel [aria-invalid]'))
    c.removeAttribute('aria-invalid');
  if (!e) {
    box.textContent = '';
    box.hidden = true;
    return;
  }
  box.textContent = `${file?.name}: ${errorMessage(e)}`;
  box.hidden = false;
  const f = errorField(e);
  for (const c of document.querySelectorAll(`#csv-panel [data-answers="${f}"]`))
    c.setAttribute('aria-invalid', 'true');
  if (focus) box.focus();
}

// ---------------------------------------------------------------- showing

/** @type {Record<string, string>} */
const how = {
  explicit: 'as you set it',
  header: 'from the header',
  preamble: 'from the lines above the header',
  time_column: 'from the time column',
  heuristic: 'guessed — check it',
};

/**
 * `x` rounded for reading (6 significant digits, or `digits` decimals),
 * exact in `data-value`.
 * @param {number} x
 * @param {string} unit
 * @param {number} [digits]
 */
function num(x, unit = '', digits) {
  const text = digits === undefined ? String(Number(x.toPrecision(6))) : x.toFixed(digits);
  const s = h('span', { 'data-value': String(x) }, text);
  return unit ? [s, ` ${unit}`] : [s];
}

/** Fills the controls and the found table from the import (or its error). */
function render() {
  const r = loaded?.report;
  fillSensor(r);
  fillRate(r);
  fillUnits(r);
  fillGyro(r);
  fillSegment(r);
  fillStride();
  showFound();
  drawPlot();
  $('csv-panel').hidden = false;
}

/** @param {HTMLSelectElement} s @param {[string, string][]} opts @param {string} value */
function setOptions(s, opts, value) {
  s.replaceChildren(...opts.map(([v, text]) => new Option(text, v)));
  s.value = value;
}

/** @param {Record<string, any> | undefined} r */
function fillSensor(r) {
  const sensors = layout?.sensors || [];
  $('csv-sensor-field').hidden = sensors.length < 2;
  /** @type {[string, string][]} */
  const opts = sensors.map((s) => [s, s]);
  const value = answers.sensor ?? r?.sensor ?? '';
  if (!value) opts.unshift(['', 'choose a sensor…']);
  setOptions(/** @type {HTMLSelectElement} */ (control('csv-sensor')), opts, value);
}

/** @param {Record<string, any> | undefined} r */
function fillRate(r) {
  const fs = /** @type {HTMLInputElement} */ (control('csv-fs'));
  if (answers.fs === undefined) fs.value = r ? String(r.fs) : '';
  fs.required = !r && errorField(failure) === 'fs';
  fs.placeholder = fs.required ? 'required' : '';
  const help = fs.closest('label')?.querySelector('small');
  if (help)
    help.textContent = r
      ? `${how[r.fs_from] || r.fs_from}; type another to override.`
      : 'Required when the file states no rate and has no time column.';
}

/** @param {Record<string, any> | undefined} r */
function fillUnits(r) {
  const detected = r?.units;
  /** @type {[string, string][]} */
  const opts = [
    ['rad/s', 'rad/s'],
    ['deg/s', '°/s'],
    ['mdps', 'mdps'],
  ].map(([v, t]) => [
    v,
    v === detected ? `${t} (${r?.units_guessed ? 'guessed' : 'detected'})` : t,
  ]);
  if (!detected && !answers.units) opts.unshift(['', 'detect']);
  setOptions(
    /** @type {HTMLSelectElement} */ (control('csv-units')),
    opts,
    answers.units ?? detected ?? '',
  );
}

/** @param {Record<string, any> | undefined} r */
function fillGyro(r) {
  const cols = layout?.columns || [];
  const shown = choosingGyro || !!answers.gyro_cols || errorField(failure) === 'gyro_cols';
  $('csv-gyro').hidden = !shown;
  /** @type {HTMLInputElement} */ (control('csv-choose-gyro')).checked = shown;
  const used = r?.gyro_columns?.map((/** @type {{index: number}} */ c) => c.index) || [];
  ['x', 'y', 'z'].forEach((a, k) => {
    /** @type {[string, string][]} */
    const opts = cols.map((n, i) => [String(i + 1), `${i + 1}: ${n}`]);
    const v = answers.gyro_cols?.[k] ?? used[k];
    if (v === undefined) opts.unshift(['', 'choose a column…']);
    setOptions(
      /** @type {HTMLSelectElement} */ (control(`csv-gyro-${a}`)),
      opts,
      v === undefined ? '' : String(v),
    );
  });
}

/** @param {Record<string, any> | undefined} r */
function fillSegment(r) {
  const t = r?.timing;
  const segs = t?.segments || [];
  if (!r && answers.segment) return; // keep the list the last import gave
  $('csv-segment-field').hidden = segs.length < 2;
  const longest = Math.max(0, ...segs.map((/** @type {any} */ s) => s.duration));
  /** @type {[string, string][]} */
  const opts = segs.map((/** @type {any} */ s, /** @type {number} */ i) => [
    String(i + 1),
    `${i + 1}: ${s.duration.toFixed(2)} s from ${s.start.toFixed(2)} s, ${s.samples} samples${s.duration === longest ? ' (longest)' : ''}`,
  ]);
  setOptions(
    /** @type {HTMLSelectElement} */ (control('csv-segment')),
    opts,
    String(t?.segment ?? ''),
  );
}

/** The typical stride's line: strides found, stride time, what it is resynthesised at. */
function fillStride() {
  const box = /** @type {HTMLInputElement} */ (control('csv-stride-average'));
  const out = $('csv-stride-info');
  const st = loaded?.strides;
  box.disabled = !st?.report;
  if (!loaded) {
    out.replaceChildren();
    return;
  }
  if (!st?.report) {
    out.replaceChildren(`(not available: ${st?.error || 'no strides'})`);
    return;
  }
  const f = form();
  const rep = st.report;
  out.replaceChildren(
    `— ${rep.strides} steady strides, stride time `,
    ...num(rep.stride_time_mean, '', 3),
    ' ± ',
    ...num(rep.stride_time_sd, 's', 3),
    '; resynthesised for ',
    ...num(f.duration.valueAsNumber, 's'),
    ' at ',
    ...num(f.fs.valueAsNumber, 'Hz'),
    ' (Settings)',
  );
}

/** The table of what the importer found, and its warnings. */
function showFound() {
  const box = $('csv-preview');
  const r = loaded?.report;
  if (!r || !loaded) {
    box.replaceChildren();
    return;
  }
  const t = h('table');
  /** @param {string} k @param {(Node | string)[]} v */
  const row = (k, ...v) => t.append(h('tr', {}, h('th', { scope: 'row' }, k), h('td', {}, ...v)));
  const d = r.dialect;
  const delim =
    { '\t': 'tab', ' ': 'spaces' }[/** @type {string} */ (d.delimiter)] || `“${d.delimiter}”`;
  row('file', `${loaded.name} (`, ...num(r.rows), ' data rows)');
  row(
    'layout',
    `${delim}-separated${d.decimal_comma ? ', decimal comma' : ''}; header on line ${d.header_line ?? '–'}, data from line ${d.data_line}`,
  );
  if (d.facts.length)
    row(
      'recording',
      d.facts
        .map((/** @type {{key: string, value: string}} */ f) => `${f.key}: ${f.value}`)
        .join(' · '),
    );
  if (r.ignored_columns.length)
    row(
      'ignored columns',
      r.ignored_columns
        .map((/** @type {any} */ c) => `${c.name} (col ${c.index}): ${c.reason}`)
        .join('; '),
    );
  if (r.sensors.length > 1) row('sensors', `${r.sensors.join(', ')} — using ${r.sensor}`);
  row(
    'gyro columns',
    r.gyro_columns.map((/** @type {any} */ c) => `${c.name} (col ${c.index})`).join(', '),
  );
  row('rate unit', `${r.units} (${how[r.units_from] || r.units_from})`);
  row('time column', timeColumn(r));
  row('sampling rate', ...num(r.fs, 'Hz'), ` (${how[r.fs_from] || r.fs_from})`);
  row(
    'signal',
    ...num(r.samples),
    ' samples, ',
    ...num(r.duration, 's'),
    ', largest |ω| component ',
    ...num(r.max_abs, 'rad/s'),
  );
  if (r.timing) row('timing', ...timing(r));
  const parts = [t];
  if (r.warnings.length)
    parts.push(
      h('p', {}, 'Check:'),
      h(
        'ul',
        { class: 'warnings' },
        ...r.warnings.map((/** @type {string} */ w) => h('li', {}, w)),
      ),
    );
  box.replaceChildren(...parts);
}

/** The time column, its unit and origin. @param {Record<string, any>} r */
function timeColumn(r) {
  if (!r.time_column)
    return r.counter_column ? `none (packet counter ${r.counter_column.name})` : 'none';
  const unit =
    { s: 's', ms: 'ms', us: 'µs', ns: 'ns' }[/** @type {string} */ (r.time_unit)] || r.time_unit;
  const epoch =
    r.time_epoch_start != null
      ? `, since 1970 (starts ${new Date(r.time_epoch_start * 1000).toISOString()})`
      : '';
  return `${r.time_column.name} (col ${r.time_column.index}), ${unit}${r.time_unit_guessed ? ' (guessed)' : ''}${epoch}`;
}

/** The timing row: steps, gaps, dropped packets, segments. @param {Record<string, any>} r */
function timing(r) {
  const t = r.timing;
  /** @type {(Node | string)[]} */
  const out = [
    t.from_counter ? 'from the packet counter: ' : '',
    'median step ',
    ...num(1000 * t.median_dt, 'ms'),
    ', jitter ',
    ...num(100 * t.jitter, '%', 2),
    ', ',
    ...num(t.gaps),
    ' gap(s), ',
    ...num(t.long_gaps),
    ' longer than 0.1 s, longest step ',
    ...num(t.largest_step, 's', 3),
  ];
  if (r.dropped_packets != null) out.push(', ', ...num(r.dropped_packets), ' dropped packet(s)');
  if (t.segments.length) out.push(`; ${t.segments.length} segments, using segment ${t.segment}`);
  if (t.resampled) out.push('; resampled to a uniform grid');
  return out;
}

/** |ω| of the recording with its walking parts and steady strides. */
function drawPlot() {
  const el = $('csv-plot');
  el.hidden = !loaded;
  if (!loaded) {
    el.replaceChildren();
    return;
  }
  const { omega, fs } = loaded;
  const n = omega.length / 3;
  const t = new Float64Array(n);
  const norm = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    t[k] = k / fs;
    norm[k] = Math.hypot(omega[3 * k], omega[3 * k + 1], omega[3 * k + 2]);
  }
  const st = loaded.strides?.report ? loaded.strides : null;
  importChart(el, {
    t,
    norm,
    walking: st ? st.report.walking.map((/** @type {number[]} */ [a, b]) => [a / fs, b / fs]) : [],
    strides: st ? st.strides.map((/** @type {number[]} */ [a]) => a / fs) : [],
  });
}

// ---------------------------------------------------------------- wiring

/** Reads the answer of the control `e` changed into `answers`. @param {HTMLInputElement | HTMLSelectElement} e */
function answer(e) {
  const id = e.dataset.testid || '';
  if (id === 'csv-fs') {
    const v = /** @type {HTMLInputElement} */ (e).valueAsNumber;
    if (e.value === '') delete answers.fs;
    else answers.fs = Number.isFinite(v) ? v : NaN;
  } else if (id === 'csv-sensor') {
    if (e.value) answers.sensor = e.value;
    else delete answers.sensor;
  } else if (id === 'csv-units') answers.units = e.value;
  else if (id === 'csv-segment') answers.segment = Number(e.value);
  else if (id.startsWith('csv-gyro-')) {
    const v = ['x', 'y', 'z'].map((a) => Number(control(`csv-gyro-${a}`).value));
    if (v.every((c) => c > 0)) answers.gyro_cols = v;
    else return false; // wait for all three
  }
  return true;
}

/** Wires the file input, the drop zone and the import panel. @param {Hooks} hk */
export function wire(hk) {
  hooks = hk;
  const panel = $('csv-panel');
  build(panel);
  const input = form().csv_file;
  /** @param {File} f */
  const read = async (f) => {
    file = { name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) };
    answers = {};
    layout = null;
    choosingGyro = false;
    await load(true);
  };
  input.addEventListener('change', () => {
    if (input.files?.[0]) read(input.files[0]);
  });
  const drop = $('drop');
  // Keyboard: Enter or Space on the drop zone opens the file picker.
  drop.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      input.click();
    }
  });
  drop.addEventListener('dragover', (e) => {
    e.preventDefault();
    drop.classList.add('over');
  });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const f = e.dataTransfer?.files[0];
    if (f) read(f);
  });
  wireControls(panel);
}

/** Re-imports when an answer changes (the rate while it is typed). @param {HTMLElement} panel */
function wireControls(panel) {
  /** @param {Event} ev */
  const changed = (ev) => {
    const e = ev.target;
    if (!(e instanceof HTMLInputElement || e instanceof HTMLSelectElement) || !file) return;
    const id = e.dataset.testid;
    if (id === 'csv-choose-gyro') {
      choosingGyro = /** @type {HTMLInputElement} */ (e).checked;
      $('csv-gyro').hidden = !choosingGyro && !answers.gyro_cols;
      return;
    }
    if (id === 'csv-stride-average') {
      hooks.onLoaded();
      return;
    }
    const before = JSON.stringify(answers);
    if (e.dataset.answers && answer(e) && JSON.stringify(answers) !== before) load(false);
  };
  panel.addEventListener('change', changed);
  panel.addEventListener('input', (ev) => {
    if (ev.target instanceof HTMLInputElement && ev.target.dataset.testid === 'csv-fs') changed(ev);
  });
  // The typical stride is resynthesised at Settings' duration and fs: its line follows them.
  const f = form();
  for (const name of ['duration', 'fs'])
    f[name]?.addEventListener('input', () => loaded && fillStride());
}
