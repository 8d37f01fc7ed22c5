// @ts-check
// Page helpers shared by the calculator (app.js) and the study page
// (study.js): elements by id, the state of every named input (what the
// share link in the URL's fragment carries), reading a number with an
// error that names the field, downloads, the number of workers, and the
// run controls (Run, Cancel, progress bar, status line with ETA, error box).
//
//   <form> ─ state(form) ─► {name: value}  (radios: the checked value; checkboxes: '1' / '0')
//   {name: value} ─ applyState(form, s) ─► <form>

import { Pool, defaultWorkers } from './pool.js';
import * as csv from './csv.js';
import * as core from './core.js';

/**
 * The element with id `id`, checked to be a `type`.
 * @template {Element} T
 * @param {string} id
 * @param {{new (): T, prototype: T}} type
 * @returns {T}
 */
export function byId(id, type) {
  const e = document.getElementById(id);
  if (!(e instanceof type)) throw new Error(`the page has no ${type.name} #${id}`);
  return e;
}

/** The HTML element with id `id`. @param {string} id */
export const $ = (id) => byId(id, HTMLElement);

/**
 * A form's named controls by name. Typed as inputs: the pages read value,
 * valueAsNumber, checked, placeholder, defaultValue… of inputs, and value
 * of selects and radio groups.
 * @typedef {Record<string, HTMLInputElement>} Fields
 */

/** The named controls of `form`. @param {HTMLFormElement} form @returns {Fields} */
export const fields = (form) => /** @type {any} */ (form.elements);

/** A form's state: every named input's value. @typedef {Record<string, string>} State */

/**
 * The named inputs of `form` (file inputs excluded: a file cannot be restored).
 * @param {HTMLFormElement} form
 * @returns {HTMLInputElement[]}
 */
const els = (form) =>
  /** @type {HTMLInputElement[]} */ (Array.from(form.elements)).filter(
    (e) => e.name && e.type !== 'file',
  );

/** Every named input's value. @param {HTMLFormElement} form */
export function state(form) {
  /** @type {State} */
  const s = {};
  for (const e of els(form)) {
    if (e.type === 'radio') {
      if (e.checked) s[e.name] = e.value;
    } else if (e.type === 'checkbox') s[e.name] = e.checked ? '1' : '0';
    else s[e.name] = e.value;
  }
  return s;
}

/** Sets the inputs named in `s`. @param {HTMLFormElement} form @param {State} s */
export function applyState(form, s) {
  for (const e of els(form)) {
    if (!(e.name in s)) continue;
    if (e.type === 'radio') e.checked = e.value === s[e.name];
    else if (e.type === 'checkbox') e.checked = s[e.name] === '1';
    else e.value = s[e.name];
  }
}

/**
 * Sets the calculator's vertical (the world's up in the sensor frame at
 * t = 0, any length) and turns "Split into tilt and heading" on, with a
 * note of where the vector came from beside the input ("the recording's
 * accelerometer at rest", "the built-in model gait:shank"); the page then
 * updates as after a typed change (the form's input event). The hook for
 * sources of the vertical other than typing; typing over it clears the note.
 * @param {HTMLFormElement} form the calculator's form
 * @param {number[]} v X, Y, Z
 * @param {string} source
 */
export function setVertical(form, v, source) {
  const f = fields(form);
  f.split_on.checked = true;
  f.vertical.value = v.map((x) => String(x)).join(', ');
  const note = $('vertical-source');
  note.textContent = `from ${source}`;
  note.hidden = false;
  f.vertical.dispatchEvent(new Event('input', { bubbles: true }));
}

/** A bad input: the message names the field and says what was expected. */
export class InputError extends Error {}

/**
 * The field path the core put on error `e` (src/wasm/marshal.rs: `runs`,
 * `spec.noise_density`, `white_noise[0]`), '' when it names none.
 * @param {unknown} e
 * @returns {string}
 */
export function errorField(e) {
  const f = e && typeof e === 'object' ? /** @type {{field?: unknown}} */ (e).field : null;
  return typeof f === 'string' ? f : '';
}

/**
 * Error `e`'s message `msg` after its control's `label`. A parameter out of
 * its domain reads as the label, the core's bare reason and the value given
 * ("Monte Carlo runs: must be in 1..=1000000 (got 2000000)"), not as the
 * core's "invalid parameter `runs` = …", which names the field for a reader
 * of the CLI.
 * @param {string} label @param {unknown} e @param {string} msg
 */
function labelled(label, e, msg) {
  const err = /** @type {{kind?: unknown, reason?: unknown, value?: unknown}} */ (e);
  if (err.kind === 'invalid_parameter' && typeof err.reason === 'string') {
    const got = typeof err.value === 'string' ? ` (got ${err.value})` : '';
    return `${label}: ${err.reason}${got}`;
  }
  return msg.startsWith(label) ? msg : `${label}: ${msg}`;
}

/**
 * A control's name in messages: its data-label, else the text its label
 * starts with ("Monte Carlo runs", "rate noise density ND").
 * @param {Element} el
 */
export function labelText(el) {
  if (el instanceof HTMLElement && el.dataset.label) return el.dataset.label;
  const t = el.closest('label')?.firstChild?.textContent;
  return t ? t.replace(/\s+/g, ' ').trim() : '';
}

/**
 * An error's field path without a leading `noise.` or `spec.`: the spec
 * form's controls name the GyroSpec field (`noise_density`), which plan()
 * and convertSpec() report with and without them.
 * @param {string} field
 */
export const formField = (field) => field.replace(/^(noise\.)?(spec\.)?/, '');

/**
 * The shown controls under `root` behind the core's error field `field`
 * (formField): those whose data-field (one path or several,
 * space-separated) is `field`, contains it or lies within it
 * (`residual_bias` ~ `residual_bias[2]`).
 * @param {ParentNode} root
 * @param {string} field
 * @returns {HTMLElement[]}
 */
export function fieldControls(root, field) {
  const f = formField(field);
  /** @param {string} a @param {string} b whether path `b` is `a` or lies within it */
  const within = (a, b) => b.startsWith(a) && /^$|^[.[]/.test(b.slice(a.length));
  return /** @type {HTMLElement[]} */ (Array.from(root.querySelectorAll('[data-field]'))).filter(
    (el) =>
      !el.closest('[hidden]') &&
      (el.dataset.field || '').split(' ').some((d) => within(d, f) || within(f, d)),
  );
}

/**
 * A result as the page shows it: 3 significant digits (the downloads, the
 * scenario JSON and each number's data-value keep full precision).
 * @param {number} x
 */
export function sig3(x) {
  return Number.isFinite(x) ? String(Number(x.toPrecision(3))) : String(x);
}

/**
 * A displayed number: its rounded text (sig3) and unit, with the full value
 * in `data-value` (what tests and other pages read).
 * @param {number} value
 * @param {string} [unit] '°' is written without a space
 * @param {string} [testid]
 */
export function numberSpan(value, unit = '', testid = '') {
  const e = document.createElement('span');
  e.className = 'num';
  e.dataset.value = String(value);
  if (testid) e.dataset.testid = testid;
  e.textContent = `${sig3(value)}${unit === '°' || unit === '' ? unit : ` ${unit}`}`;
  return e;
}

/**
 * Gives every control whose label is only "unit" or "given as" an
 * accessible name that says what it is ("residual bias unit", "white noise
 * given as"): the name of its spec field, of the value beside it
 * (data-label), or of its fieldset.
 * @param {ParentNode} root
 */
export function nameControls(root) {
  for (const el of root.querySelectorAll('select, input')) {
    if (!(el instanceof HTMLElement) || el.hasAttribute('aria-label')) continue;
    const own = labelText(el);
    if (!/^(unit|given as)$/i.test(own)) continue;
    const field = el.closest('.specfield')?.querySelector('label');
    const beside = el.closest('.row')?.querySelector('[data-label]');
    const legend = el.closest('fieldset')?.querySelector('legend');
    const context =
      (field && labelText(field)) ||
      (beside instanceof HTMLElement && beside.dataset.label) ||
      legend?.textContent?.replace(/\s+/g, ' ').trim() ||
      '';
    if (!context) continue;
    const name = context.replace(/^[A-Z](?=[a-z])/, (c) => c.toLowerCase());
    el.setAttribute('aria-label', `${name} ${own.toLowerCase()}`);
  }
}

/**
 * Asks `question` in the modal `dialog` (its buttons: value "run" and
 * "cancel"); resolves true for "run", false for anything else (Cancel,
 * Escape).
 * @param {HTMLDialogElement} dialog
 * @param {(Node | string)[]} question
 * @returns {Promise<boolean>}
 */
export function ask(dialog, question) {
  const body = dialog.querySelector('[data-question]');
  body?.replaceChildren(...question);
  dialog.returnValue = '';
  dialog.showModal();
  return new Promise((resolve) =>
    dialog.addEventListener('close', () => resolve(dialog.returnValue === 'run'), { once: true }),
  );
}

/** Short number for explanations (4 significant digits). @param {number} x */
export function fmt(x) {
  if (!Number.isFinite(x)) return String(x);
  if (x === 0) return '0';
  const a = Math.abs(x);
  return a >= 1e-3 && a < 1e5 ? String(Number(x.toPrecision(4))) : x.toExponential(3);
}

/**
 * The core on this thread (core.js load()): its facts once it is in; a
 * failure is shown in the page's error box (the page cannot work without it).
 */
export async function loadCore() {
  try {
    return await core.load();
  } catch (e) {
    const box = document.getElementById('error');
    if (box) {
      box.textContent = `cannot load the WebAssembly module: ${errorMessage(e)}`;
      box.hidden = false;
    }
    throw e;
  }
}

/**
 * Sets the default values of the form's `duration`, `fs`, `runs` and
 * `seed` inputs to the core's (before the share link is applied).
 * @param {HTMLFormElement} form
 * @param {import('./core.js').Defaults} d
 */
export function applyDefaults(form, d) {
  const f = fields(form);
  for (const k of /** @type {const} */ (['duration', 'fs', 'runs', 'seed'])) {
    if (f[k]) f[k].defaultValue = f[k].value = String(d[k]);
  }
}

/**
 * Fills `select` with the core's built-in gait models (value: the model's
 * name), keeping its value when it is one of them, else its data-default.
 * @param {HTMLSelectElement} select
 * @param {import('./core.js').GaitModel[]} models
 */
export function gaitOptions(select, models) {
  const keep = select.value || select.dataset.default || '';
  select.replaceChildren(...models.map((g) => new Option(g.name, g.name)));
  if (models.some((g) => g.name === keep)) select.value = keep;
}

/**
 * The number in input `name` (described as `what` in errors), checked;
 * marks the field invalid otherwise.
 * @param {HTMLFormElement} form
 * @param {string} name
 * @param {string} what
 * @param {{min?: number, positive?: boolean, integer?: boolean}} [limits]
 */
export function num(form, name, what, { min = -Infinity, positive = false, integer = false } = {}) {
  const e = fields(form)[name];
  const v = e.valueAsNumber;
  /** @param {string} why @returns {never} */
  const fail = (why) => {
    e.setAttribute('aria-invalid', 'true');
    throw new InputError(`${what}: ${why} (got "${e.value}")`);
  };
  e.removeAttribute('aria-invalid');
  if (!Number.isFinite(v)) fail('enter a number');
  if (positive && !(v > 0)) fail('must be > 0');
  if (v < min) fail(`must be ≥ ${min}`);
  if (integer && !Number.isSafeInteger(v)) fail('must be a whole number');
  return v;
}

/**
 * `samples.omega` of a recording as the page holds it (one Float64Array,
 * x, y, z per sample) or as JSON holds it (rows [x, y, z]): rows.
 * @param {unknown} omega
 */
const isSamples = (omega) =>
  omega instanceof Float64Array || (Array.isArray(omega) && Array.isArray(omega[0]));

/** The number of samples of a recording's `omega` (see isSamples). @param {Float64Array | number[][]} omega */
export const sampleCount = (omega) =>
  omega instanceof Float64Array ? omega.length / 3 : omega.length;

/**
 * `value` (a scenario, a study's parameters, a result holding one) as the
 * CLI's JSON: a recording's samples as rows [x, y, z], every digit.
 * @param {unknown} value
 */
export function jsonText(value) {
  return JSON.stringify(
    value,
    (key, v) => (key === 'omega' && v instanceof Float64Array ? rowsOf(v) : v),
    2,
  );
}

/** @param {Float64Array} flat */
function rowsOf(flat) {
  const rows = new Array(flat.length / 3);
  for (let k = 0; k < rows.length; k++) rows[k] = [flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]];
  return rows;
}

/**
 * `value` as jsonText, for reading on the page: a recording's samples as
 * their count (the text of a long recording's rows would be hundreds of
 * megabytes; the download holds them).
 * @param {unknown} value
 */
export function shownJson(value) {
  return JSON.stringify(
    value,
    (key, v) =>
      key === 'omega' && isSamples(v)
        ? `${sampleCount(v)} samples [x, y, z] in rad/s: in the downloaded file`
        : v,
    2,
  );
}

/** Offers `text` as a file download named `name`. @param {string} name @param {string} type @param {string} text */
export function download(name, type, text) {
  downloadBlob(name, new Blob([text], { type }));
}

/** Offers `blob` as a file download named `name`. @param {string} name @param {Blob} blob */
export function downloadBlob(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** The state in the URL's fragment (the share link), or null when it has none. */
export function linkState() {
  return location.hash.length > 1
    ? Object.fromEntries(new URLSearchParams(location.hash.slice(1)))
    : null;
}

/** The fragment that carries `s` where it differs from `defaults`. @param {State} s @param {State} defaults */
export function fragment(s, defaults) {
  const diff = new URLSearchParams();
  for (const [k, v] of Object.entries(s)) if (defaults[k] !== v) diff.set(k, v);
  return `#${diff}`;
}

/** The number of workers the form's `workers` input asks for (empty: one per core). @param {HTMLFormElement} form */
export function workers(form) {
  const v = fields(form).workers.valueAsNumber;
  return Number.isFinite(v) && v >= 1 ? Math.min(16, Math.floor(v)) : defaultWorkers();
}

/**
 * The page's worker pool: `pool()` is the current one (started with the
 * number of workers the form asks for); `pool(true)` is one of the number
 * the form asks for now (the old pool terminated when that differs).
 * @param {HTMLFormElement} form
 * @returns {(resize?: boolean) => Pool}
 */
export function pagePool(form) {
  /** @type {Pool | null} */
  let pool = null;
  return (resize = false) => {
    const n = workers(form);
    if (pool && resize && pool.size !== n) {
      pool.terminate();
      pool = null;
    }
    return (pool ||= new Pool(n));
  };
}

/** Whether the page was opened for tests (`?test` in its URL): only then it exposes its test hooks. */
export const testing = () => new URLSearchParams(location.search).has('test');

/** An error's message. @param {unknown} e */
export const errorMessage = (e) => (e instanceof Error ? e.message : String(e));

/** Whether `e` is the rejection of an aborted request. @param {unknown} e */
export const isAbort = (e) => e instanceof DOMException && e.name === 'AbortError';

/** Seconds as an ETA: '< 1 s', '4.2 s', '37 s'; '…' while unknown. @param {number} s */
export const eta = (s) =>
  !Number.isFinite(s) ? '…' : s < 1 ? '< 1 s' : `${s.toFixed(s < 10 ? 1 : 0)} s`;

/** `progress(done, total, detail)`: shows "P % detail · elapsed · ETA". @typedef {(done: number, total: number, detail?: string) => void} ShowProgress */

/**
 * The run controls of a page: the Run and Cancel buttons, the progress
 * bar, the status line and the error box (ids run, cancel, progress,
 * status and error on both pages). One run at a time; Cancel (the button,
 * Escape) aborts the run's AbortSignal.
 */
export class RunControls {
  /**
   * @param {HTMLFormElement} form the page's form: an error's field marks its controls (fieldControls)
   * @param {string} [prefix] the ids' prefix: '' for the page's run, cancel, progress, status and
   *   error; 'rq-' for a section's rq-run, rq-cancel, …
   */
  constructor(form, prefix = '') {
    this.form = form;
    /** The controls the last error marked. @type {Element[]} */
    this.marked = [];
    this.runButton = byId(`${prefix}run`, HTMLButtonElement);
    this.cancelButton = byId(`${prefix}cancel`, HTMLButtonElement);
    this.bar = byId(`${prefix}progress`, HTMLProgressElement);
    this.status = $(`${prefix}status`);
    this.error = $(`${prefix}error`);
    /** The running work's controller, null when idle. @type {AbortController | null} */
    this.controller = null;
    /** When the current run started, ms (performance.now()). */
    this.t0 = 0;
    /** The ticker of the current phase (phase()), null when progress is counted. @type {ReturnType<typeof setInterval> | null} */
    this.ticker = null;
    this.cancelButton.addEventListener('click', () => this.cancel());
    document.addEventListener('keydown', (e) => {
      if (e.key === 'Escape') this.cancel();
    });
  }

  get busy() {
    return this.controller !== null;
  }

  /**
   * Shows error `e` (an Error or a message) in the error box, hides the box
   * when empty. The controls behind the core's field (errorField,
   * fieldControls) are marked invalid until the next error or input, and
   * the first one's label goes before the message.
   * @param {unknown} [e]
   */
  setError(e) {
    for (const el of this.marked) el.removeAttribute('aria-invalid');
    this.marked = [];
    let msg = e ? errorMessage(e) : '';
    const field = errorField(e);
    if (field) {
      const inputs = fieldControls(this.form, field);
      for (const el of inputs) el.setAttribute('aria-invalid', 'true');
      this.marked = inputs;
      const label = inputs.length ? labelText(inputs[0]) : '';
      if (label) msg = labelled(label, e, msg);
    }
    this.error.textContent = msg;
    this.error.hidden = !msg;
  }

  /**
   * The page's input as `read()` gives it, or null after showing its
   * error (a bad input) in the error box.
   * @template T
   * @param {() => T} read
   * @returns {T | null}
   */
  input(read) {
    this.setError('');
    try {
      return read();
    } catch (e) {
      this.setError(e);
      return null;
    }
  }

  /** Aborts the running work (nothing when idle). */
  cancel() {
    this.controller?.abort();
  }

  /**
   * Shows a phase of the work that counts no run-steps (planning, making
   * the signal ready): the bar moves without a value and the status says
   * `text` with the time since the run started, until progress() is called.
   * @param {string} text
   */
  phase(text) {
    this.stopTicker();
    this.bar.removeAttribute('value');
    const show = () => {
      this.status.textContent = `${text} · ${((performance.now() - this.t0) / 1000).toFixed(1)} s`;
    };
    show();
    this.ticker = setInterval(show, 250);
  }

  stopTicker() {
    if (this.ticker !== null) clearInterval(this.ticker);
    this.ticker = null;
  }

  /**
   * Runs `work(progress, signal)` with the progress bar and status line; a
   * cancel (an AbortError) or a failure is shown, not thrown. Returns
   * {out, seconds}, or null when cancelled, failed or already busy.
   * @template T
   * @param {(progress: ShowProgress, signal: AbortSignal) => Promise<T>} work
   * @param {string} [start] the first status text
   * @returns {Promise<{out: T, seconds: number} | null>}
   */
  async run(work, start = 'starting…') {
    if (this.controller) return null;
    const controller = (this.controller = new AbortController());
    this.setError('');
    this.runButton.disabled = true;
    this.cancelButton.disabled = false;
    this.bar.value = 0;
    this.status.textContent = start;
    const t0 = (this.t0 = performance.now());
    /** @type {ShowProgress} */
    const progress = (done, total, detail = '') => {
      this.stopTicker();
      this.bar.value = total > 0 ? done / total : 0;
      const el = (performance.now() - t0) / 1000;
      const left = eta(done > 0 ? (el * (total - done)) / done : NaN);
      this.status.textContent = `${Math.round((100 * done) / total)} %${detail} · ${el.toFixed(1)} s · ETA ${left}`;
    };
    try {
      const out = await work(progress, controller.signal);
      this.bar.value = 1;
      return { out, seconds: (performance.now() - t0) / 1000 };
    } catch (e) {
      if (isAbort(e)) {
        this.status.textContent = 'cancelled';
        this.bar.value = 0;
      } else {
        this.status.textContent = 'failed';
        this.setError(e);
      }
      return null;
    } finally {
      this.stopTicker();
      if (!this.bar.hasAttribute('value')) this.bar.value = 0;
      this.controller = null;
      this.runButton.disabled = false;
      this.cancelButton.disabled = true;
    }
  }

  /**
   * Wires a section's form to `run`: submit (its Run button, Enter) runs
   * it, any input clears the error. Returns the section's handle: `run`
   * and `last` (its last answer, null before one).
   * @template T
   * @param {() => Promise<T | null>} run
   * @param {() => T | null} last
   * @returns {{run: () => Promise<T | null>, last: () => T | null}}
   */
  section(run, last) {
    this.form.addEventListener('submit', (e) => {
      e.preventDefault();
      run();
    });
    this.form.addEventListener('input', () => this.setError(''));
    return { run, last };
  }
}

/**
 * Wires what both pages do alike: restores the share link's state into
 * `form`, calls `onChange` on every edit and `run` on submit (Run, Enter),
 * `onResize` once the window's size settles, wires the CSV recording input
 * and its import panel (csv.js) on `pool()`, starts the workers (the crate version goes into
 * #version) and registers the service worker (offline use). Returns the
 * share link's state (null without one).
 * @param {HTMLFormElement} form
 * @param {{onChange: () => void, run: () => void, onResize: () => void, pool: () => Pool, controls: RunControls}} page
 */
export function wirePage(form, { onChange, run, onResize, pool, controls }) {
  const link = linkState();
  if (link) applyState(form, link);
  fields(form).workers.placeholder = String(defaultWorkers());
  form.addEventListener('input', onChange);
  form.addEventListener('change', onChange);
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    run();
  });
  /** @type {ReturnType<typeof setTimeout> | undefined} */
  let resize;
  addEventListener('resize', () => {
    clearTimeout(resize);
    resize = setTimeout(onResize, 150);
  });
  csv.wire({
    onLoaded: () => {
      fields(form).sig_kind.value = 'csv';
      onChange();
    },
    pool: () => pool(),
  });
  // Start the workers while the user reads the form.
  pool()
    .version()
    .then(
      (v) => {
        $('version').textContent = v;
      },
      (e) => isAbort(e) || controls.setError(`cannot load the WebAssembly module: ${e.message}`),
    );
  if ('serviceWorker' in navigator) navigator.serviceWorker.register('sw.js').catch(() => {});
  return link;
}
