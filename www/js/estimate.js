// @ts-check
// The cost of a run before it starts: run-steps and memory from the core
// (core.js cost: Scenario::cost, which follows the core's memory layout)
// and a time from the speed measured by this page session's last run (ns
// per run-step per worker), or the core's built-in figure per error type
// before any run. Above LIMIT_SECONDS or LIMIT_BYTES the page asks before
// running.
//
//   scenario ─ core.cost(sc, workers) ─► {run_steps, peak_bytes, seconds}
//            ─ estimate() ─► #cost text, and whether to ask (ask())

import * as core from './core.js';
import { numberSpan, sig3 } from './form.js';

/** Above this estimated time the page asks before running, s. */
export const LIMIT_SECONDS = 10;
/** Above this estimated peak memory the page asks before running, bytes. */
export const LIMIT_BYTES = 1e9;

/** ns per run-step per worker measured by the last run of this session (null before one). @type {number | null} */
let measured = null;

/**
 * Records the speed of a finished run: `steps` run-steps in `seconds` on `workers` workers.
 * @param {number} steps
 * @param {number} seconds
 * @param {number} workers
 */
export function measuredSpeed(steps, seconds, workers) {
  if (steps > 0 && seconds > 0) measured = (seconds * 1e9 * workers) / steps;
}

/**
 * Memory in readable units: 12.3 MB, 3.7 GB (decimal).
 * @param {number} bytes
 */
function bytesText(bytes) {
  const units = /** @type {const} */ ([
    ['GB', 1e9],
    ['MB', 1e6],
    ['kB', 1e3],
  ]);
  const [u, f] = units.find(([, f]) => bytes >= f) ?? ['B', 1];
  return { value: bytes / f, unit: u };
}

/**
 * The estimate of running `sc` on `workers` workers.
 * @param {Record<string, any>} sc
 * @param {number} workers
 */
export function estimate(sc, workers) {
  const c = core.cost(sc, workers);
  const seconds = measured === null ? c.seconds : (c.run_steps * measured * 1e-9) / workers;
  const from = measured === null ? 'built-in speed per error type' : 'speed of the last run';
  const mem = bytesText(c.peak_bytes);
  const memory = numberSpan(mem.value, mem.unit, 'cost-memory');
  memory.dataset.value = String(c.peak_bytes); // bytes
  memory.dataset.unit = 'B';
  /** @type {(Node | string)[]} */
  const text = [
    'Estimate: ',
    numberSpan(c.run_steps, '', 'cost-run-steps'),
    ` run-steps (${c.parts.length} part${c.parts.length > 1 ? 's' : ''} of ${sig3(c.samples)} samples), about `,
    numberSpan(seconds, 's', 'cost-seconds'),
    ` on ${workers} worker${workers > 1 ? 's' : ''} (${from}), about `,
    memory,
    ' of memory at the peak.',
  ];
  return {
    cost: c,
    seconds,
    text,
    large: seconds > LIMIT_SECONDS || c.peak_bytes > LIMIT_BYTES,
  };
}
