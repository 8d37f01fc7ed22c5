// @ts-check
// The core on the page's main thread: one instance of the wasm module,
// instantiated from the pool's compiled module (no second fetch or
// compile), for what the forms need synchronously while they are built and
// read — the core's facts (meta(): error kinds, units, spec fields, gait
// models, presets, studies, defaults) and its unit parser (convertQuantity,
// the parser of `gyrodrift spec`). Nothing heavy runs here: simulations,
// studies, spec conversions and Allan deviations stay in the workers.
//
//   await load()                     once per page, before the form is built
//   meta()                           the facts, read once and kept
//   si(0.5, '°/√h', ['noise_density']) → rad/√s (the core's number)
//   inUnit(x, '°/h', 'rate')         an SI value in a display unit

import init, * as gd from '../pkg/gyrodrift.js';
import { wasmModule } from './pool.js';

/**
 * The core's facts (src/wasm/meta.rs).
 * @typedef {{code: string, name: string, field: string}} Kind an error type: `rb`, `residual bias`, `residual_bias`
 * @typedef {{si_unit: string, describe: string, units: string[]}} Dimension
 * @typedef {{name: string, label: string, dimensions: string[]}} SpecField a GyroSpec figure and the dimensions it takes
 * @typedef {{name: string, description: string, attribution: string, mean_magnitude: number, stride_time: number, harmonics: number}} GaitModel
 * @typedef {{id: string, name: string, source: string, revision: string, spec: Record<string, any>, notes: string[], missing: string[]}} Preset
 * @typedef {{duration: number, fs: number, runs: number, seed: number, max_runs: number, max_samples: number}} Defaults
 * @typedef {{version: string, lanes: number, kinds: Kind[], dimensions: Record<string, Dimension>,
 *   spec_fields: SpecField[], gait_models: GaitModel[], presets: Preset[],
 *   studies: {name: string, about: string}[], defaults: Defaults}} Meta
 * @typedef {{si: number, dimension: string, si_unit: string}} Parsed
 */

/** @type {Promise<Meta> | null} */
let loading = null;
/** @type {Meta | null} */
let facts = null;

/** Instantiates the module on this thread (once) and reads its facts. */
export function load() {
  return (loading ||= wasmModule()
    .then((module) => init({ module_or_path: module }))
    .then(() => (facts = /** @type {Meta} */ (gd.meta()))));
}

/** The core's facts (after load()). */
export function meta() {
  if (!facts) throw new Error('the WebAssembly module is not loaded yet');
  return facts;
}

/**
 * `value` in `unit` parsed by the core, checked to have one of `dimensions`
 * (serde names: `rate`, `noise_density`, …). Throws the core's error.
 * @param {number} value
 * @param {string} unit
 * @param {string[]} dimensions
 * @returns {Parsed}
 */
export function quantity(value, unit, dimensions) {
  meta();
  return gd.convertQuantity(`${value} ${unit}`, dimensions);
}

/** `value` in `unit`, in SI. @param {number} value @param {string} unit @param {string[]} dimensions */
export const si = (value, unit, dimensions) => quantity(value, unit, dimensions).si;

/** @type {Map<string, number>} */
const scales = new Map();

/**
 * An SI value `x` of dimension `dimension` expressed in `unit` (x / the
 * core's value of 1 `unit`).
 * @param {number} x
 * @param {string} unit
 * @param {string} dimension
 */
export function inUnit(x, unit, dimension) {
  const key = `${dimension} ${unit}`;
  let s = scales.get(key);
  if (s === undefined) scales.set(key, (s = si(1, unit, [dimension])));
  return x / s;
}

/**
 * The parts of an error's field path (src/wasm/marshal.rs):
 * `bias_instability.gauss_markov.tau` → [bias_instability, gauss_markov, tau],
 * `spec.residual_bias[2]` → [spec, residual_bias, 2].
 * @param {string} field
 */
export const fieldPath = (field) => field.split(/[.[\]]+/).filter(Boolean);

/** The error type whose scenario key (`white_noise`) a field path starts with. @param {string[]} path */
export const kindOf = (path) => meta().kinds.find((k) => k.field === path[0]);
