//! Memory of a run does not grow with the signal: the step loop allocates
//! nothing, and what `simulate` allocates (result vectors, the decimated
//! curve) is the same for a 10 s and a 1000 s signal. Nor does a whole
//! scenario — building the signal, preparing it, simulating — for a
//! constant signal or a built-in gait (which store no samples), or for a
//! recording beyond its own samples. Measured with a counting global
//! allocator (this test binary only, see Cargo.toml).
//!
//! The counters are per thread (every measured call runs on the test's own
//! thread), so neither the other tests nor the harness starting them add
//! to a measurement; the tests also hold `SERIAL`, so they never run side
//! by side. A comparison that must be exact stays within one test.

use gyrodrift::noise::{BiasInstability, NoiseModel};
use gyrodrift::signal::{Signal, SignalSource};
use gyrodrift::sim::Prepared;
use gyrodrift::Scenario;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::{Mutex, MutexGuard};

struct Counting;

thread_local! {
    /// Bytes and calls allocated by this thread (a const-initialised Cell:
    /// reading it allocates nothing).
    static MINE: Cell<(usize, usize)> = const { Cell::new((0, 0)) };
}

// SAFETY: every call is passed on unchanged to the system allocator; the
// counters are thread-local cells and never touch the memory handed out.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // (a thread being torn down has no counters left: not counted)
        let _ = MINE.try_with(|c| {
            let (b, n) = c.get();
            c.set((b + layout.size(), n + 1));
        });
        // SAFETY: the caller's contract for `alloc` is the system allocator's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this `layout` (above).
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// (bytes, calls) allocated so far by this thread.
fn counters() -> (usize, usize) {
    MINE.with(|c| c.get())
}

#[global_allocator]
static A: Counting = Counting;

static SERIAL: Mutex<()> = Mutex::new(());

/// Held for the whole of a test: no other test of this binary allocates meanwhile.
fn serial() -> MutexGuard<'static, ()> {
    // a failed test poisons the lock; the others still measure correctly
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn allocated_by_simulate(duration: f64) -> (usize, usize) {
    let signal = Signal::constant([0.3, 0.2, 0.1].into(), duration, 128.0).unwrap();
    let noise = NoiseModel {
        white_noise: Some(0.05.into()),
        bias_instability: Some(BiasInstability::GaussMarkov {
            sigma: 1e-3.into(),
            tau: 30.0,
        }),
        ..Default::default()
    };
    let p = Prepared::new(&signal, &noise, 1, 1000).unwrap();
    let (b0, c0) = counters();
    let set = p.simulate(0..8, &mut |_| {});
    let (b1, c1) = counters();
    let out = (b1 - b0, c1 - c0);
    assert_eq!(set.len(), 8);
    out
}

#[test]
fn run_memory_is_independent_of_signal_length() {
    let _serial = serial();
    let short = allocated_by_simulate(10.0); // 1 280 samples
    let long = allocated_by_simulate(1000.0); // 128 000 samples
    assert_eq!(
        short, long,
        "(bytes, allocations) of simulate() for 10 s vs 1000 s"
    );
    // What is allocated is per run, not per sample: each run's results
    // (3 metrics + 1000 curve points, f64), its id, and its lane's share of
    // the group state the wave keeps on the heap (512 B a lane with 4
    // lanes: the 8 runs are two groups with AVX2 or portable code, one with
    // AVX-512, so the bound is per run, with room for the state to grow).
    let per_run = (3 + 1000) * 8 + 8 + 1024;
    assert!(short.0 <= 8 * per_run, "{short:?}");
}

/// Bytes allocated (and not counting frees) by `f`.
fn allocated_by<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let b0 = counters().0;
    let out = f();
    (counters().0 - b0, out)
}

/// Bytes a whole scenario allocates (signal, preparation, 8 runs of white
/// noise with their results) from `source` for `duration` s at 128 Hz.
fn allocated_by_scenario(source: SignalSource, duration: f64) -> usize {
    // Once before measuring: what is parsed or built on first use (the
    // shipped gait models, the normal tables) is not per scenario.
    Scenario::new(source.clone()).build_signal().unwrap();
    let mut sc = Scenario::new(source);
    sc.duration = Some(duration);
    sc.fs = Some(128.0);
    sc.runs = 8;
    sc.noise = NoiseModel {
        white_noise: Some(0.05.into()),
        ..Default::default()
    }
    .into();
    let (bytes, runs) = allocated_by(|| {
        let p = sc.prepare().unwrap();
        p.simulate(0..8, &mut |_| {}).len()
    });
    assert_eq!(runs, 8);
    bytes
}

#[test]
fn a_constant_signal_or_a_gait_allocates_the_same_for_a_minute_or_ten_hours() {
    let _serial = serial();
    let constant = SignalSource::Constant {
        omega: [0.3, 0.2, 0.1].into(),
    };
    let minute = allocated_by_scenario(constant.clone(), 60.0); // 7 680 samples
    let long = allocated_by_scenario(constant, 36_000.0); // 4.6 M samples
    assert_eq!(minute, long, "constant: bytes for 1 min vs 10 h");
    // Results (8 × (3 + 1000) f64), the wave's state.
    assert!(minute < 80_000, "constant: {minute} bytes");
    // A gait keeps its samples up to KEEP_SYNTHESIZED (2^18: 34 min at
    // 128 Hz) and makes them block by block beyond: 1 h costs what 10 h costs.
    let gait = SignalSource::Gait {
        model: "lower-back".into(),
    };
    let minute = allocated_by_scenario(gait.clone(), 60.0);
    let hour = allocated_by_scenario(gait.clone(), 3_600.0); // 460 800 samples
    let long = allocated_by_scenario(gait, 36_000.0);
    assert_eq!(hour, long, "gait: bytes for 1 h vs 10 h");
    assert!(hour < 80_000, "gait: {hour} bytes");
    let kept = 7680 * 24;
    assert!(
        minute >= kept && minute < kept + 80_000,
        "gait, 1 min: {minute} bytes"
    );
    const { assert!(gyrodrift::signal::KEEP_SYNTHESIZED * 24 <= 6_300_000) };
}

#[test]
fn a_recording_costs_its_samples_and_nothing_per_sample_beyond() {
    let _serial = serial();
    let noise = NoiseModel {
        white_noise: Some(0.05.into()),
        ..Default::default()
    };
    let beyond = |n: usize| {
        let omega = (0..n)
            .map(|k| [0.3 * (k as f64 * 0.01).sin(), 0.2, 0.1].into())
            .collect();
        let signal = Signal::from_samples(128.0, omega).unwrap();
        let (bytes, _) = allocated_by(|| {
            let p = Prepared::new(&signal, &noise, 1, 1000).unwrap();
            p.simulate(0..8, &mut |_| {}).len()
        });
        bytes
    };
    let short = beyond(10_000);
    let long = beyond(1_000_000);
    assert_eq!(
        short, long,
        "bytes beyond the recording's samples, 10⁴ vs 10⁶ samples"
    );
}
