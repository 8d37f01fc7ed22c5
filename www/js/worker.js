// @ts-check
// One worker of the pool: instantiates the wasm module once (from the
// compiled WebAssembly.Module the page sends), then answers requests:
//
//   {id, op: 'plan',      key, scenario}                → plan (parts, runs, samples)
//   {id, op: 'preview',   key, scenario, points}        → signal for the chart
//   {id, op: 'load',      key, scenario}                → reads the scenario once (a Breakdown) under `key`
//   (plan and preview load it too: the worker that plans a scenario reads it once for all three)
//   {id, op: 'simulate',  key, part, start, end}        → partial runs (Float64Arrays, transferred;
//                                                          with a vertical also tilt's and heading's)
//   {id, op: 'summarize', key, part, partials}          → summary of one part (degrees)
//   {id, op: 'estimate',  key, part, partials}          → summary of the runs 0..r the partials cover
//   {id, op: 'import',    bytes, options, strides}      → a CSV recording: {report, fs, omega (Float64Array)[, strides]}
//   {id, op: 'columns',   bytes}                        → csvColumns: {columns, sensors, blank_columns} of a file
//   {id, op: 'spec',      request}                      → convertSpec (JSON string → parsed): {preset, conversion}
//   {id, op: 'checkSpec', request}                      → checkSpec: {conversion, report} (ADEV of the spec's simulated noise)
//   {id, op: 'allan',     fs, omega (Float64Array x y z …, rad/s)} → analyzeAllan: AllanReport
//   {id, op: 'require',   scenario, request}            → the inverse search (require): {kinds, device, …}
//   {id, op: 'panic',     message}                      → (tests) a deliberate Rust panic
//   {id, op: 'studyLoad', key, name, params}            → builds the study's plan: {jobs: [{runs, samples}], run_steps}
//   {id, op: 'studyRun',  key, tasks (Float64Array: job, start, end …)} → {metrics, curves} (transferred)
//   {id, op: 'studyReduce', key, parts: [{tasks, metrics, curves}]}     → {table, csv} (the CLI's --json and --csv)
//
// While simulating it posts {id, progress} at most every 50 ms: runs done
// ('simulate'), run-steps done ('studyRun') or simulations done ('require')
// of the request; while importing, the fraction of the file read ('import',
// 1 once its rows are read).
// Every failure is answered {id, error: message}; a Rust panic also sets
// `fatal` (the instance trapped, the pool replaces this worker).
import init, * as gd from '../pkg/gyrodrift.js';

/** @type {Promise<void> | null} */
let ready = null;
/** The scenario of the last 'load', read and its signal built. @type {{key: string | null, breakdown: gd.Breakdown | null}} */
let loaded = { key: null, breakdown: null };
/** @type {{key: string | null, part: number, sim: gd.Simulation | null}} */
let cached = { key: null, part: -1, sim: null };
/** The study of the last 'studyLoad'. @type {{key: string | null, study: gd.Study | null}} */
let study = { key: null, study: null };

/** @param {string} key */
function loadedStudy(key) {
  if (study.key !== key || !study.study) throw new Error(`study ${key} was not loaded`);
  return study.study;
}

/** @param {string} key */
function loadedBreakdown(key) {
  if (loaded.key !== key || !loaded.breakdown) throw new Error(`scenario ${key} was not loaded`);
  return loaded.breakdown;
}

/**
 * The scenario loaded under `key`: the one held, or `scenario` read in
 * its place (the last one's simulation freed).
 * @param {string} key
 * @param {any} scenario
 * @returns {gd.Breakdown}
 */
function load(key, scenario) {
  if (loaded.key === key && loaded.breakdown) return loaded.breakdown;
  if (cached.sim) cached.sim.free();
  cached = { key: null, part: -1, sim: null };
  if (loaded.breakdown) loaded.breakdown.free();
  loaded = { key: null, breakdown: null };
  const breakdown = new gd.Breakdown(scenario);
  loaded = { key, breakdown };
  return breakdown;
}

/**
 * One Simulation (prepared part) at a time, kept while the worker runs that part's ranges.
 * @param {string} key
 * @param {number} part
 */
function simulation(key, part) {
  const breakdown = loadedBreakdown(key);
  if (cached.key !== key || cached.part !== part || !cached.sim) {
    if (cached.sim) cached.sim.free();
    cached = { key, part, sim: null };
    cached.sim = breakdown.simulation(part);
  }
  return cached.sim;
}

/**
 * A progress callback for request `id` that posts at most every 50 ms.
 * @param {number} id
 * @returns {(done: number) => void}
 */
function throttledProgress(id) {
  let last = 0;
  return (done) => {
    const now = performance.now();
    if (now - last > 50) {
      last = now;
      postMessage({ id, progress: done });
    }
  };
}

/**
 * The answer to request `m` and the buffers to transfer with it.
 * @param {Record<string, any>} m
 * @returns {[any, Transferable[]]}
 */
function handle(m) {
  switch (m.op) {
    case 'plan':
      return [load(m.key, m.scenario).plan(), []];
    case 'preview': {
      const p = load(m.key, m.scenario).preview(m.points);
      return [p, [p.t.buffer, p.x.buffer, p.y.buffer, p.z.buffer, p.norm.buffer]];
    }
    case 'load':
      load(m.key, m.scenario);
      return [null, []];
    case 'simulate': {
      const r = simulation(m.key, m.part).simulate(m.start, m.end, throttledProgress(m.id));
      // every Float64Array of the partial: θ's and, with a vertical, tilt's and heading's
      const buffers = Object.values(r).flatMap((a) =>
        a instanceof Float64Array ? [a.buffer] : [],
      );
      return [r, buffers];
    }
    case 'summarize':
      return [loadedBreakdown(m.key).summarize(m.part, m.partials), []];
    case 'estimate':
      return [loadedBreakdown(m.key).estimate(m.part, m.partials), []];
    case 'import': {
      // the fraction of the bytes read, at most every 50 ms, and always its end (1: the rows are read)
      const tell = throttledProgress(m.id);
      const progress = (/** @type {number} */ f) =>
        f < 1 ? tell(f) : postMessage({ id: m.id, progress: f });
      const r = gd.importCsv(m.bytes, m.options, m.strides === true, progress);
      return [r, [r.omega.buffer]];
    }
    case 'columns':
      return [gd.csvColumns(m.bytes), []];
    case 'studyLoad': {
      if (study.study) study.study.free();
      study = { key: null, study: null };
      const st = new gd.Study(m.name, m.params);
      study = { key: m.key, study: st };
      return [st.info(), []];
    }
    case 'studyRun': {
      const r = loadedStudy(m.key).run(m.tasks, throttledProgress(m.id));
      return [r, [r.metrics.buffer, r.curves.buffer]];
    }
    case 'studyReduce':
      return [loadedStudy(m.key).reduce(m.parts), []];
    case 'spec':
      return [gd.convertSpec(m.request), []];
    case 'checkSpec':
      return [gd.checkSpec(m.request), []];
    case 'allan': {
      const w = m.omega;
      const samples = new Array(w.length / 3);
      for (let k = 0; k < samples.length; k++) samples[k] = [w[3 * k], w[3 * k + 1], w[3 * k + 2]];
      return [gd.analyzeAllan(JSON.stringify({ fs: m.fs, samples })), []];
    }
    case 'require':
      return [gd.requirements(m.scenario, m.request, throttledProgress(m.id)), []];
    case 'panic':
      gd.debugPanic(m.message);
      return [null, []];
    default:
      throw new Error(`unknown request ${m.op}`);
  }
}

/**
 * The parts the core puts on its errors (see src/wasm/marshal.rs), so the
 * page can mark the control named by `field`.
 * @param {unknown} err
 */
function errorDetail(err) {
  /** @type {Record<string, unknown>} */
  const out = {};
  if (err && typeof err === 'object') {
    for (const k of ['kind', 'reason', 'field', 'value', 'file', 'line', 'column', 'columnName']) {
      const v = /** @type {Record<string, unknown>} */ (err)[k];
      if (v !== undefined && v !== null) out[k] = v;
    }
  }
  return out;
}

onmessage = async (e) => {
  const m = e.data;
  if (m.op === 'init') {
    ready = init({ module_or_path: m.module }).then(
      () => postMessage({ id: m.id, result: gd.version() }),
      (err) =>
        postMessage({
          id: m.id,
          error: `cannot start the WebAssembly module: ${err instanceof Error ? err.message : err}`,
          fatal: true,
        }),
    );
    return;
  }
  await ready;
  try {
    const [result, transfer] = handle(m);
    postMessage({ id: m.id, result }, transfer);
  } catch (err) {
    const trapped = err instanceof WebAssembly.RuntimeError;
    let message = err instanceof Error ? err.message : String(err);
    if (trapped) {
      let panic = null;
      try {
        panic = gd.takePanicMessage();
      } catch (_) {
        /* the instance is gone; keep the trap's message */
      }
      message = `internal error (Rust panic): ${panic || message}`;
    }
    postMessage({ id: m.id, error: message, detail: errorDetail(err), fatal: trapped });
  }
};
