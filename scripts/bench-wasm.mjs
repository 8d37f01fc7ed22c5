// Benchmarks the wasm core against the native one on this machine, in the
// same run: ns per run-step for each error type on the `gyrodrift bench`
// signal (constant ω = (0.3, 0.2, 0.1) rad/s, 60 s at 128 Hz), one thread,
// best of --repeat, native and wasm alternating. Native figures come from
// `gyrodrift bench --json --repeat 1 --isa avx2` (its one-thread column):
// wasm's simd128 path is 4 lanes, so it is compared with the 4-lane AVX2
// path, not with AVX-512 (--native-isa avx512 to see that one).
//
//   node scripts/bench-wasm.mjs [--runs 500] [--repeat 5] [--no-native] [--native-isa avx2]
//
// Needs www/pkg (built by scripts/run.sh or `wasm-pack build --release
// --target web --out-dir www/pkg --no-typescript --no-pack`) and
// target/release/gyrodrift.
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const opt = (name, def) => {
  const i = args.indexOf(name);
  return i >= 0 ? Number(args[i + 1]) : def;
};
const runs = opt('--runs', 500);
const nativeIsa = args.includes('--native-isa') ? args[args.indexOf('--native-isa') + 1] : 'avx2';
const repeat = opt('--repeat', 5);

const gd = await import(path.join(root, 'www/pkg/gyrodrift.js'));
gd.initSync({ module: readFileSync(path.join(root, 'www/pkg/gyrodrift_bg.wasm')) });

// The same five models as `gyrodrift bench` (src/bin/gyrodrift/bench.rs).
const models = {
  'white noise': { white_noise: 0.05 },
  'residual bias': { residual_bias: [0.0023, 0.0023, 0.0023] },
  'scale factor': { scale_factor: 0.025 },
  'bias instability': { bias_instability: { random_walk: { step: 0.002 } } },
  combined: {
    residual_bias: [0.0023, 0.0023, 0.0023],
    scale_factor: 0.025,
    white_noise: 0.05,
    bias_instability: { random_walk: { step: 0.002 } },
  },
};

// Native and wasm measurements alternate (one repetition of each at a time)
// so both see the same machine load; the best of --repeat is kept for each.
const native = {};
const wasm = {};
for (let r = 0; r < repeat; r++) {
  if (!args.includes('--no-native')) {
    const out = execFileSync(
      path.join(root, 'target/release/gyrodrift'),
      ['bench', '--json', '--runs', String(runs), '--repeat', '1', '--isa', nativeIsa],
      { encoding: 'utf8' },
    );
    for (const row of JSON.parse(out))
      native[row.noise] = Math.min(native[row.noise] ?? Infinity, row.ns_per_run_step_1_thread);
  }
  for (const [name, noise] of Object.entries(models)) {
    const sc = {
      signal: { constant: { omega: [0.3, 0.2, 0.1] } },
      duration: 60,
      fs: 128,
      noise,
      runs,
      seed: 1,
    };
    // The whole model on runs 0..runs, deterministic or not, as `gyrodrift bench`.
    const t0 = performance.now();
    const steps = gd.benchRunSteps(sc, runs);
    const ns = ((performance.now() - t0) * 1e6) / steps;
    wasm[name] = Math.min(wasm[name] ?? Infinity, ns);
  }
}
const rows = Object.keys(models).map((name) => ({
  noise: name,
  wasm_ns_per_run_step: wasm[name],
  native_ns_per_run_step: native[name] ?? null,
  ratio: native[name] ? wasm[name] / native[name] : null,
}));
if (args.includes('--json')) console.log(JSON.stringify(rows, null, 2));
else {
  console.log(
    `run-step cost, 60 s at 128 Hz, ${runs} runs, best of ${repeat}, one thread (Node ${process.version}; native: ${nativeIsa})`,
  );
  console.log(
    'noise'.padEnd(18) +
      'wasm ns/step'.padStart(14) +
      'native ns/step'.padStart(16) +
      'wasm/native'.padStart(13),
  );
  for (const r of rows)
    console.log(
      r.noise.padEnd(18) +
        r.wasm_ns_per_run_step.toFixed(2).padStart(14) +
        (r.native_ns_per_run_step?.toFixed(2) ?? '-').padStart(16) +
        (r.ratio?.toFixed(2) ?? '-').padStart(13),
    );
}
