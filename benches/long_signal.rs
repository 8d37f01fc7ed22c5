//! Peak memory of a long simulation: 10 h at 1000 Hz (3.6·10⁷ samples),
//! white noise only, for a constant signal and for the built-in gait
//! `lower-back`, measured with a counting global allocator and printed;
//! then criterion times a short wave of runs of the same scenario.
//! Target (issue 13): peak resident memory ≤ 150 MB for 500 runs (the CLI's
//! `/usr/bin/time -v` figure is in the note; what is allocated here
//! is the library's share: ≈ 8 KB of results per run plus the waves' state,
//! whatever the duration).
//!
//! `cargo bench --bench long_signal` simulates 16 runs of the 10 h signal
//! (≈ 6·10⁸ run-steps per signal); under `cargo test --bench` (criterion's
//! test mode) the same code runs on 60 s, so the suite stays quick.

#![allow(missing_docs)] // criterion_group! defines an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gyrodrift::noise::NoiseModel;
use gyrodrift::signal::SignalSource;
use gyrodrift::Scenario;

mod peak;

#[global_allocator]
static A: peak::Counting = peak::Counting;

fn scenario(source: SignalSource, duration: f64, runs: u64) -> Scenario {
    let mut sc = Scenario::new(source);
    sc.duration = Some(duration);
    sc.fs = Some(1000.0);
    sc.runs = runs;
    sc.noise = NoiseModel {
        white_noise: Some(0.05.into()),
        ..Default::default()
    }
    .into();
    sc
}

fn sources() -> [(&'static str, SignalSource); 2] {
    [
        (
            "constant",
            SignalSource::Constant {
                omega: [0.3, 0.2, 0.1].into(),
            },
        ),
        (
            "gait:lower-back",
            SignalSource::Gait {
                model: "lower-back".into(),
            },
        ),
    ]
}

fn long_signal(c: &mut Criterion) {
    let bench = std::env::args().any(|a| a == "--bench");
    let duration = if bench { 36_000.0 } else { 60.0 }; // s
    let runs = 16;
    for (name, source) in sources() {
        let sc = scenario(source, duration, runs);
        let (peak, (p, set)) = peak::peak_of(|| {
            let p = sc.prepare().unwrap();
            let set = p.simulate(0..runs, &mut |_| {});
            (p, set)
        });
        println!(
            "{name}, {duration} s at 1000 Hz ({} samples), {runs} runs of white noise: \
             peak allocation {:.2} MB ({:.1} KB per run; RMS of run 0 {:.4}°)",
            p.samples(),
            peak as f64 / 1e6,
            peak as f64 / runs as f64 / 1e3,
            set.metrics[0].rms.to_degrees()
        );
    }
    let mut g = c.benchmark_group("long_signal");
    g.sample_size(10);
    for (name, source) in sources() {
        let p = scenario(source, 60.0, 32).prepare().unwrap();
        g.throughput(Throughput::Elements(32 * p.samples() as u64));
        g.bench_function(name, |b| {
            b.iter(|| std::hint::black_box(p.simulate(0..32, &mut |_| {})))
        });
    }
    g.finish();
}

criterion_group!(benches, long_signal);
criterion_main!(benches);
