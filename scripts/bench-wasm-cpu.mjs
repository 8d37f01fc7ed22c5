// The wasm core's run-step cost in CPU time (this process's user time), for
// a loaded machine where wall-clock figures (scripts/bench-wasm.mjs) count
// the other processes' share of the cores: for each error type of
// `gyrodrift bench`, (t(--runs) − t(8)) / ((--runs − 8) · 7680), best of
// --repeat. Compare with the native path's CPU time from
// examples/run_step_instructions.rs (its doc comment gives the command).
//
//   node scripts/bench-wasm-cpu.mjs [--runs 1032] [--repeat 5]
//
// Needs www/pkg (scripts/build-web.sh).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const opt = (name, def) => (args.includes(name) ? Number(args[args.indexOf(name) + 1]) : def);
const runs = opt('--runs', 1032);
const repeat = opt('--repeat', 5);
const gd = await import(path.join(root, 'www/pkg/gyrodrift.js'));
gd.initSync({ module: readFileSync(path.join(root, 'www/pkg/gyrodrift_bg.wasm')) });

// The five models of `gyrodrift bench` (src/sim/workload.rs), as in bench-wasm.mjs.
const models = {
  wn: { white_noise: 0.05 },
  rb: { residual_bias: [0.0023, 0.0023, 0.0023] },
  sf: { scale_factor: 0.025 },
  bi: { bias_instability: { random_walk: { step: 0.002 } } },
  all: {
    residual_bias: [0.0023, 0.0023, 0.0023],
    scale_factor: 0.025,
    white_noise: 0.05,
    bias_instability: { random_walk: { step: 0.002 } },
  },
};
/** Best user CPU time (ms) of `n` runs of `noise`. */
const cpu = (noise, n) => {
  let best = Infinity;
  for (let r = 0; r < repeat; r++) {
    const sc = { signal: { constant: { omega: [0.3, 0.2, 0.1] } }, duration: 60, fs: 128 };
    const t0 = process.cpuUsage().user;
    gd.benchRunSteps({ ...sc, noise, runs: n, seed: 1 }, n);
    best = Math.min(best, (process.cpuUsage().user - t0) / 1000);
  }
  return best;
};
console.log(`wasm run-step cost, CPU time, (${runs} − 8 runs) × 7680, best of ${repeat}`);
for (const [name, noise] of Object.entries(models)) {
  const ns = ((cpu(noise, runs) - cpu(noise, 8)) * 1e6) / ((runs - 8) * 7680);
  console.log(`${name.padEnd(4)} ${ns.toFixed(2)} ns/run-step`);
}
