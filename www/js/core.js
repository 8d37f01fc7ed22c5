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
//   read('5 mdps/rtHz', '°/s/√Hz', ['noise_density']) → a value box with the unit box beside it
//   inUnit(x, '°/h', 'rate')         an SI value in a display unit
//   typical(field, si, dimension)    a datasheet-range warning, or undefined
//   headline(parts, scenario), crossings(curve, deg), cost(scenario, workers), columnLabel(id)
//   movementAt(scenario, at)         the scenario lasting at s, a recording cut to its first at s

import init, * as gd from '../pkg/gyrodrift.js';
import { wasmModule } from './pool.js';

/**
 * The core's facts (src/wasm/meta.rs).
 * @typedef {{code: string, name: string, field: string}} Kind an error type: `rb`, `residual bias`, `residual_bias`
 * @typedef {{si_unit: string, describe: string, units: string[]}} Dimension
 * @typedef {{name: string, label: string, dimensions: string[]}} SpecField a GyroSpec figure and the dimensions it takes
 * @typedef {{name: string, description: string, attribution: string, mean_magnitude: number, stride_time: number, harmonics: number, vertical?: number[] | null}} GaitModel
 * @typedef {{id: string, name: string, source: string, revision: string, spec: Record<string, any>, notes: string[], missing: string[]}} Preset
 * @typedef {{duration: number, fs: number, runs: number, seed: number, max_runs: number, max_samples: number,
 *   max_run_steps: number, device: string, calibration: {bias_capture: {samples?: number, duration?: string}, describe: string}}} Defaults
 * @typedef {{version: string, kinds: Kind[], parts: {code: string, name: string}[], dimensions: Record<string, Dimension>,
 *   spec_fields: SpecField[], gait_models: GaitModel[], presets: Preset[],
 *   studies: {name: string, about: string}[], defaults: Defaults}} Meta
 * @typedef {{si: number, dimension: string, si_unit: string}} Parsed
 * @typedef {Parsed & {value: number, unit: string, typed_unit: boolean}} Reading a value box read with its unit box
 * @typedef {{value: number, unit: string, what: string} | {text: string}} Piece a piece of the headline: a number with its unit, or words
 * @typedef {{kind: string, mean_square_deg2: number, share: number}} Share a type's mean-square share of the final error
 * @typedef {{names: string[], mean_square_deg2: number, share: number}} StageShare the measurement stage's share
 * @typedef {{part: string, kind: string | null, name: string, stage: string[], share: number}} Segment a share, as the core orders them
 * @typedef {{duration: number, runs: number, median_deg: number, p95_deg: number, shares: Share[],
 *   measurement_stage: StageShare | null, segments: Segment[], sentence: Piece[], text: string}} Headline src/answer.rs
 * @typedef {{threshold_deg: number, mean_s: number | null, median_s: number | null, p95_s: number | null}} Crossings
 * @typedef {{kind: string, runs: number, run_steps: number, ns_per_run_step: number}} PartCost
 * @typedef {{samples: number, fs: number, parts: PartCost[], run_steps: number, prepared_bytes: number,
 *   results_bytes: number, peak_bytes: number, seconds: number}} Cost src/cost.rs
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
  return gd.convertQuantity(`${value} ${unit}`, dimensions, undefined, undefined);
}

/**
 * The value box `text` ("5 mdps/rtHz", "0,005", "8") read with the unit
 * box `unit` beside it by the core (noise::units::read): a bare number is
 * in `unit`, a typed unit must be of its kind and of one of `dimensions`.
 * Throws the core's error, about `field`.
 * @param {string} text
 * @param {string} unit
 * @param {string[]} dimensions
 * @param {string} field
 * @returns {Reading}
 */
export function read(text, unit, dimensions, field) {
  meta();
  return gd.convertQuantity(text, dimensions, unit, field);
}

/**
 * The core's warning when `si` (of `dimension`) lies far outside what
 * datasheets give spec field `field`; undefined inside the usual range.
 * @param {string} field
 * @param {number} si
 * @param {string} dimension
 * @returns {string | undefined}
 */
export const typical = (field, si, dimension) => gd.checkTypical(field, si, dimension);

/**
 * The headline of a run's parts (the plan's kinds, their summaries) of `scenario`
 * (only its noise crosses to the core: a recording's samples stay here).
 * @param {{kind: string, summary: any}[]} parts @param {any} scenario @returns {Headline}
 */
export const headline = (parts, scenario) => gd.headline(parts, scenario.noise);

/** First crossings of `deg` by a summary's curve. @param {any} curve @param {number} deg @returns {Crossings} */
export const crossings = (curve, deg) => gd.crossings(curve, deg);

/** A scenario's cost on `workers` workers. @param {any} scenario @param {number} workers @returns {Cost} */
export const cost = (scenario, workers) => gd.cost(scenario, workers);

/**
 * The world's vertical read from text as the CLI's `--vertical` reads it:
 * an axis (`z`, `-x`, …) or `X,Y,Z` of any length; an error with field
 * `vertical` otherwise.
 * @param {string} text
 * @returns {number[]}
 */
export const vertical = (text) => Array.from(gd.parseVertical(text));

/**
 * `scenario` lasting `at` s as the requirements' movement is: a recording
 * cut to its first `at` seconds (samples), a synthetic signal made for
 * `at`; beyond a recording's length, the core's error with field `at`.
 * @param {Record<string, any>} scenario
 * @param {number} at
 * @returns {Record<string, any>}
 */
export const movementAt = (scenario, at) => gd.movementAt(scenario, at);

/** A study column's header in words with its unit. @param {string} id */
export const columnLabel = (id) => gd.columnLabel(id);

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
