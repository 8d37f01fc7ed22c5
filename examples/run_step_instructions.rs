//! Runs the `gyrodrift bench` workload (60 s at 128 Hz, constant ω) for one
//! error type on one thread, for counting instructions per run-step under
//! callgrind, which is repeatable on a loaded machine. The difference of
//! two counts, 16 runs and 8 runs, is 8 × 7680 run-steps of the step loop
//! alone (process start, tables and setup cancel):
//!
//! ```text
//! cargo build --release --example run_step_instructions
//! for n in 8 16; do
//!     valgrind --tool=callgrind --dump-instr=yes --compress-pos=no \
//!         --callgrind-out-file=cg.$n \
//!         target/release/examples/run_step_instructions wn $n avx2
//! done
//! # instructions per run-step = (Ir of 16 runs − Ir of 8 runs) / (8 × 7680)
//! python3 scripts/run-step-stages.py target/release/examples/run_step_instructions cg.8 cg.16
//! ```
//! (the script prints that difference split by stage of the kernel).
//! Error types: wn (white noise), rb (residual bias), sf (scale factor),
//! bi (bias instability), all (combined) — the models of `gyrodrift bench`.
//! A third argument names the kernel's instruction set (avx512, avx2,
//! portable; default: the best this CPU has). Callgrind cannot run AVX-512
//! code: use `avx2` or `portable` under it. On a loaded machine the
//! process's CPU time (`/usr/bin/time -f %U`) of 520 runs minus 8 runs,
//! over 512 × 7680, is the run-step cost without the other processes'
//! share of the cores.

use gyrodrift::sim::{workload, Isa, Prepared};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map(String::as_str).unwrap_or("wn");
    let runs: u64 = args.get(2).and_then(|r| r.parse().ok()).unwrap_or(16);
    let model = workload::models()
        .into_iter()
        .find(|w| w.code == kind)
        .unwrap_or_else(|| panic!("unknown error type {kind:?}: expected wn, rb, sf, bi or all"))
        .noise;
    let signal = workload::signal();
    let isa = match args.get(3) {
        Some(name) => Isa::from_name(name).unwrap_or_else(|| panic!("unknown isa {name:?}")),
        None => Isa::detect(),
    };
    let p = Prepared::new(&signal, &model, 1, 1000)
        .and_then(|p| p.with_isa(isa))
        .expect("model");
    let set = std::hint::black_box(p.simulate(0..runs, &mut |_| {}));
    println!(
        "{kind}: {} runs × {} samples, first rms {:e} rad",
        runs,
        p.samples(),
        set.metrics[0].rms
    );
}
