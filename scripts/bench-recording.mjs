// What a long recording costs a page worker outside the runs, in the wasm
// module (Node, one thread): a walk-like recording of --samples samples at
// 500 Hz (3 axes of a few stride harmonics, stride 1.1 s), best of
// --repeat, ms per step of the page's path:
//
//   clone       structuredClone of the scenario, its samples one Float64Array as the
//               page holds them (what each postMessage costs)
//   cost        cost (the page's main thread, on every input)
//   breakdown   new Breakdown (each worker, once per scenario)
//   plan        breakdown.plan() (in the worker that plans)
//   simulation  breakdown.simulation(part): a part made ready
//   simulate    simulation.simulate(0, --runs) of the combined part
//   estimate    breakdown.estimate and summarize of those runs
//   preview     breakdown.preview(2000)
//   import      importCsv of its CSV text with the typical stride (the panel)
//
// and the module's linear memory (it only grows: its peak) after the steps
// a simulating worker takes, then after the import too.
//
//   node scripts/bench-recording.mjs [--samples 900000] [--runs 20] [--repeat 3]
//
// Needs www/pkg (scripts/build-web.sh).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const opt = (name, def) => (args.includes(name) ? Number(args[args.indexOf(name) + 1]) : def);
const n = opt('--samples', 900000);
const runs = opt('--runs', 20);
const repeat = opt('--repeat', 3);
const fs = 500; // Hz

const gd = await import(path.join(root, 'www/pkg/gyrodrift.js'));
const wasm = gd.initSync({ module: readFileSync(path.join(root, 'www/pkg/gyrodrift_bg.wasm')) });

/** Sample k of the walk, rad/s: harmonics 1–3 of a 1.1 s stride per axis. */
function omega(k) {
  const p = (2 * Math.PI * k) / fs / 1.1;
  return [
    0.6 * Math.sin(p) + 0.2 * Math.sin(2 * p + 0.3),
    0.1 + 0.8 * Math.sin(2 * p + 1.0) + 0.1 * Math.sin(3 * p),
    0.4 * Math.sin(p + 2.0) + 0.3 * Math.sin(3 * p + 0.7),
  ];
}
const rows = Array.from({ length: n }, (_, k) => omega(k));
const csv = new TextEncoder().encode(
  ['t,wx,wy,wz', ...rows.map((w, k) => `${k / fs},${w.join(',')}`)].join('\n'),
);
const scenario = {
  signal: { samples: { fs, omega: new Float64Array(rows.flat()) } },
  noise: { device: 'mpu-6050' },
  runs,
  seed: 1,
};

/** @type {Record<string, number>} best ms per step */
const best = {};
/** Runs `f`, keeping its best time under `label`. */
function time(label, f) {
  const t = performance.now();
  const r = f();
  best[label] = Math.min(best[label] ?? Infinity, performance.now() - t);
  return r;
}

/** The module's linear memory after the first repetition's runs and after its import, MB. */
const memory = { runs: 0, import: 0 };
const mb = () => wasm.memory.buffer.byteLength / 1e6;
for (let i = 0; i < repeat; i++) {
  const sc = time('clone', () => structuredClone(scenario));
  time('cost', () => gd.cost(sc, 2));
  const b = time('breakdown', () => new gd.Breakdown(sc));
  const plan = time('plan', () => b.plan());
  const last = plan.parts.length - 1;
  const sim = time('simulation', () => b.simulation(last));
  const partial = time('simulate', () => sim.simulate(0, plan.parts[last].runs));
  time('estimate', () => b.estimate(last, [partial]));
  time('summarize', () => b.summarize(last, [partial]));
  time('preview', () => b.preview(2000));
  sim.free();
  b.free();
  if (i === 0) memory.runs = mb();
  time('import', () => gd.importCsv(csv, {}, true));
  if (i === 0) memory.import = mb();
}
console.log(`recording of ${n} samples at ${fs} Hz, ${runs} runs, best of ${repeat} (ms):`);
for (const [k, v] of Object.entries(best)) console.log(`  ${k.padEnd(10)} ${v.toFixed(1)}`);
console.log(
  `wasm memory: ${memory.runs.toFixed(1)} MB after the steps before import (a worker that simulates), ` +
    `${memory.import.toFixed(1)} MB after the import too (the worker that imported)`,
);
