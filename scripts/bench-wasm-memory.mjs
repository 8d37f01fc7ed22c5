// Peak memory of the wasm core in a long simulation, as a page worker runs
// it: 10 h at 1000 Hz (3.6·10⁷ samples), white noise only, runs 0..--runs
// of one part through `new Breakdown(scenario).simulation(part).simulate(0,
// runs)`, for a constant signal and for the built-in gait `lower-back`; and
// a recording of --recording samples at 500 Hz, sent as the page sends one
// (one Float64Array), whose samples the module holds once (24 bytes each).
// A wasm instance's linear memory only grows, so its size after the run is
// the module's peak (the worker's JavaScript heap adds the results' arrays:
// 8 KB per run).
//
//   node scripts/bench-wasm-memory.mjs [--runs 16] [--duration 36000] [--recording 900000]
//
// Needs www/pkg (scripts/build-web.sh).
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const opt = (name, def) => (args.includes(name) ? Number(args[args.indexOf(name) + 1]) : def);
const runs = opt('--runs', 16);
const duration = opt('--duration', 36000);
const bytes = readFileSync(path.join(root, 'www/pkg/gyrodrift_bg.wasm'));
const gd = await import(path.join(root, 'www/pkg/gyrodrift.js'));

const recording = opt('--recording', 900000);
/** A recording's samples: x, y, z per sample (rad/s), a slow turn. */
function samples(n) {
  const omega = new Float64Array(3 * n);
  for (let k = 0; k < n; k++) omega.set([Math.sin(k * 1e-3), Math.cos(k * 1e-3), 0.1], 3 * k);
  return omega;
}
const signals = {
  constant: () => ({ constant: { omega: [0.3, 0.2, 0.1] } }),
  gait: () => ({ gait: { model: 'lower-back' } }),
  recording: () => ({ samples: { fs: 500, omega: samples(recording) } }),
};
const which = args.includes('--signal') ? args[args.indexOf('--signal') + 1] : null;
if (!which) {
  // One process per signal: a fresh instance, as a fresh worker.
  for (const name of Object.keys(signals))
    process.stdout.write(
      execFileSync(process.execPath, [fileURLToPath(import.meta.url), ...args, '--signal', name], {
        encoding: 'utf8',
      }),
    );
} else {
  const wasm = gd.initSync({ module: bytes });
  const before = wasm.memory.buffer.byteLength;
  const sc = {
    signal: signals[which](),
    duration,
    fs: 1000,
    noise: { white_noise: 0.05 },
    runs,
    seed: 1,
  };
  const t0 = performance.now();
  const sim = new gd.Breakdown(sc).simulation(0);
  const r = sim.simulate(0, runs);
  const s = (performance.now() - t0) / 1000;
  const peak = wasm.memory.buffer.byteLength;
  const what =
    which === 'recording' ? `${recording} samples at 500 Hz` : `${duration} s at 1000 Hz`;
  console.log(
    `${which}: ${what}, ${runs} runs: wasm memory ${(before / 1e6).toFixed(1)} MB at start, ` +
      `${(peak / 1e6).toFixed(1)} MB after (peak); results ${((r.metrics.byteLength + r.curves.byteLength) / 1e6).toFixed(2)} MB; ${s.toFixed(1)} s`,
  );
}
