//! Round trip: a datasheet spec → NoiseModel at 100 Hz → 2 h of simulated
//! static output (the simulation's own noise streams) → Allan deviation →
//! fitted N, B, K, compared with the spec. Tolerances (issue 5): N within
//! 5 %, B and K within 20 %, on every axis (three independent replicas),
//! seed 7, run 0.

use crate::util::assert_close;
use gyrodrift::allan::analyze;
use gyrodrift::noise::{spec::GyroSpec, static_output};

const FS: f64 = 100.0; // Hz
const SAMPLES: usize = 720_000; // 2 h

fn fitted(spec_json: &str) -> Vec<gyrodrift::allan::NoiseFit> {
    let spec = GyroSpec::from_json(spec_json).unwrap();
    let model = spec.convert(FS).unwrap().model;
    let y = static_output(&model, FS, SAMPLES, 7, 0).unwrap();
    analyze(&y, FS, 0.683)
        .unwrap()
        .axes
        .into_iter()
        .map(|a| a.fit)
        .collect()
}

#[track_caller]
fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert_close!(
        got,
        want,
        rel = tol,
        "{what}: fitted (left) vs spec (right)"
    );
}

#[test]
fn white_noise_and_bias_instability_are_recovered() {
    // ADIS16470-like: ARW 0.34 °/√h, B 8 °/h, Gauss–Markov τ = 100 s.
    for (i, fit) in fitted(r#"{"angle_random_walk": "0.34 deg/rth", "bias_instability": "8 deg/h", "correlation_time": "100 s"}"#)
        .iter()
        .enumerate()
    {
        let n = fit.n.as_ref().expect("N identified");
        close(&format!("axis {i} N (°/√h)"), n.datasheet, 0.34, 0.05);
        let b = fit.b.as_ref().expect("B identified");
        println!("axis {i}: N = {:.4} °/√h, B = {:.3} °/h", n.datasheet, b.datasheet);
        close(&format!("axis {i} B (°/h)"), b.datasheet, 8.0, 0.20);
    }
}

#[test]
fn white_noise_and_rate_random_walk_are_recovered() {
    // ND 0.005 °/s/√Hz (two-sided, MPU-6050), K 150 °/h/√h: white noise and
    // random walk cross at √3·N/K = 12.5 s. (With K = 40 °/h/√h they cross at
    // 47 s, where 2 h hold only a few dozen independent intervals: seed 7 then
    // gave −7 %, −26 %, −2 % on the three axes; K = 150 gives −4 %, −9 %, 0 %.
    // The 20 % tolerance needs the random walk to dominate from ~10 s on.)
    for (i, fit) in
        fitted(r#"{"noise_density": "0.005 dps/rtHz", "rate_random_walk": "150 deg/h/rth"}"#)
            .iter()
            .enumerate()
    {
        let n = fit.n.as_ref().expect("N identified");
        close(&format!("axis {i} N (°/√h)"), n.datasheet, 0.30, 0.05);
        let k = fit.k.as_ref().expect("K identified");
        println!(
            "axis {i}: N = {:.4} °/√h, K = {:.2} °/h/√h",
            n.datasheet, k.datasheet
        );
        close(&format!("axis {i} K (°/h/√h)"), k.datasheet, 150.0, 0.20);
    }
}

#[test]
fn white_noise_alone_gives_n_and_no_random_walk() {
    // White noise only: N within 5 %, and no point where σ² exceeds twice the
    // white-noise line (so K is not identified).
    for fit in fitted(r#"{"noise_density": "0.005 dps/rtHz"}"#) {
        close("N (°/√h)", fit.n.unwrap().datasheet, 0.30, 0.05);
        assert!(fit.k.is_none(), "{:?}", fit.k);
    }
}

/// N = 0.3 °/√h and K = 20 °/h/√h (white noise and rate random walk cross
/// at √3·N/K ≈ 94 s), the three axes (independent replicas) of `seed`, run 0.
fn n_and_k_axes(samples: usize, seed: u64) -> Vec<gyrodrift::allan::NoiseFit> {
    let spec = GyroSpec::from_json(
        r#"{"angle_random_walk": "0.3 deg/rth", "rate_random_walk": "20 deg/h/rth"}"#,
    )
    .unwrap();
    let model = spec.convert(FS).unwrap().model;
    let y = static_output(&model, FS, samples, seed, 0).unwrap();
    let r = analyze(&y, FS, 0.683).unwrap();
    r.axes.into_iter().map(|a| a.fit).collect()
}

/// Axis x of `seed`.
fn n_and_k(samples: usize, seed: u64) -> gyrodrift::allan::NoiseFit {
    n_and_k_axes(samples, seed).swap_remove(0)
}

/// The issue's coverage criterion — "the true values lie inside the
/// reported 95 % intervals of the fits for at least 9 of 10 seeds" — on
/// N = 0.3 °/√h, K = 20 °/h/√h, 2 h at 100 Hz, taken over 60 independent
/// fits (the three axes of seeds 1–20) with the same 90 % bar: ≥ 54 of 60
/// for each of N and K. Why 60 and not 10: were the intervals exact, the
/// misses are Binomial(n, 0.05); 10 fits miss twice or more with
/// probability 0.086 (axis x of seeds 1–10 does, on N), 60 fits miss seven
/// or more with probability 0.034, while an interval covering only 85 %
/// passes 60 fits with probability 0.21. It also checks the intervals'
/// width directly: with ν the reported edf of N² (ν ≈ 10⁶ here, so N̂² is
/// normal to within 10⁻³), z = ln(N̂²/N²)·√(ν/2) is a standard normal, and
/// Σ z² over the 60 fits must lie within χ²₆₀'s central 99.8 %
/// (31.7–99.6); an interval too narrow by a factor 1.3 gives Σ z² ≈ 100.
/// Every fit also has no flat part between −½ and +½: no B, and the
/// warning says so.
#[test]
fn fit_intervals_hold_the_true_n_and_k() {
    let (n_true, k_true) = (0.3, 20.0); // °/√h, °/h/√h
    let (mut n_held, mut k_held, mut fits) = (0, 0, 0);
    let (mut n_z2, mut k_z2) = (0.0, 0.0);
    for seed in 1..=20 {
        for (axis, fit) in n_and_k_axes(SAMPLES, seed).iter().enumerate() {
            let n = fit.n.as_ref().expect("N identified");
            let k = fit.k.as_ref().expect("K identified");
            let inside = |c: &gyrodrift::allan::Coefficient, t: f64| {
                c.datasheet_interval[0] <= t && t <= c.datasheet_interval[1]
            };
            let z = |c: &gyrodrift::allan::Coefficient, t: f64| {
                2.0 * (c.datasheet / t).ln() * (c.edf / 2.0).sqrt()
            };
            println!(
                "seed {seed} axis {axis}: N {:.5} {:?} z {:+.2} K {:.3} {:?} z {:+.2} (τ {:?} s)",
                n.datasheet,
                n.datasheet_interval,
                z(n, n_true),
                k.datasheet,
                k.datasheet_interval,
                z(k, k_true),
                k.tau_range
            );
            fits += 1;
            n_held += usize::from(inside(n, n_true));
            k_held += usize::from(inside(k, k_true));
            n_z2 += z(n, n_true).powi(2);
            k_z2 += z(k, k_true).powi(2);
            assert!(fit.b.is_none(), "seed {seed} axis {axis}: {:?}", fit.b);
            assert!(
                fit.warnings.iter().any(|w| w
                    .message
                    .starts_with("no flicker floor found (the curve goes from −½ to +½)")),
                "seed {seed} axis {axis}: {:?}",
                fit.warnings
            );
        }
    }
    assert_eq!(fits, 60);
    println!("N held on {n_held} of 60 fits, K on {k_held}; Σz² N {n_z2:.1}, K {k_z2:.1} (χ²₆₀: 31.7–99.6)");
    assert!(
        n_held >= 54,
        "true N inside the intervals for {n_held} of 60 fits"
    );
    assert!(
        k_held >= 54,
        "true K inside the intervals for {k_held} of 60 fits"
    );
    assert!(
        (31.7..=99.6).contains(&n_z2),
        "Σ z² of N over 60 fits {n_z2:.1}: its intervals are not as wide as its spread"
    );
}

/// 30 min of the same noise: a warning on every seed that K is poorly (or
/// not) resolved, saying how long a recording would resolve it.
#[test]
fn thirty_minutes_warn_that_k_is_poorly_resolved() {
    use gyrodrift::allan::WarningKind::{KNotResolved, KPoorlyResolved};
    for seed in 1..=10 {
        let fit = n_and_k(SAMPLES / 4, seed);
        let w = fit
            .warnings
            .iter()
            .find(|w| matches!(w.kind, KPoorlyResolved | KNotResolved))
            .unwrap_or_else(|| panic!("seed {seed}: no K warning in {:?}", fit.warnings));
        assert!(w.message.contains("record ≥"), "{}", w.message);
    }
}

/// A spec with only a Gauss–Markov bias (and white noise): no K, a
/// warning saying the rise is a correlated bias, and B with its convention
/// (B = peak / 0.664, the floor beside it) and correlation time.
#[test]
fn gauss_markov_bias_gives_b_with_its_convention_and_no_k() {
    use gyrodrift::allan::{BiasModel, WarningKind};
    for fit in fitted(
        r#"{"angle_random_walk": "0.34 deg/rth", "bias_instability": "8 deg/h", "correlation_time": "100 s"}"#,
    ) {
        assert!(fit.k.is_none(), "{:?}", fit.k);
        assert!(fit
            .warnings
            .iter()
            .any(|w| w.kind == WarningKind::GaussMarkov));
        let (b, floor) = (fit.b.as_ref().unwrap(), fit.floor.as_ref().unwrap());
        assert_close!(floor.value, 0.664 * b.value, rel = 1e-3);
        assert!(
            fit.convention.contains("peak / 0.664"),
            "{}",
            fit.convention
        );
        let Some(BiasModel::GaussMarkov { correlation_time }) = fit.bias_model else {
            panic!("{:?}", fit.bias_model)
        };
        assert!(
            (50.0..200.0).contains(&correlation_time),
            "{correlation_time}"
        );
    }
}
