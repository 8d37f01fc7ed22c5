//! Study identities: thread-count determinism, white noise flat in |ω|
//! (Monte Carlo bound), scale factor linear in |ω| (R²), the residual-bias
//! sphere against its closed forms. Sized for two cores in release.

use crate::util::assert_close;
use gyrodrift::noise::NoiseKind;
use gyrodrift::study::Study;
use gyrodrift::study::{magnitude, run_plan, sphere};
use std::sync::atomic::AtomicU64;

fn short_sphere(kinds: Vec<NoiseKind>) -> sphere::Params {
    sphere::Params {
        kinds,
        ring_step_deg: 45.0,
        equator_step_deg: 45.0,
        duration: 5.0,
        runs: 40,
        seed: 9,
        ..Default::default()
    }
}

#[test]
fn study_results_identical_for_any_thread_count() {
    let p = short_sphere(NoiseKind::ALL.to_vec());
    let plan = sphere::Sphere::plan(&p).unwrap();
    let one = run_plan(&plan, 1, &AtomicU64::new(0)).unwrap();
    let two = run_plan(&plan, 2, &AtomicU64::new(0)).unwrap();
    let three = run_plan(&plan, 3, &AtomicU64::new(0)).unwrap();
    assert_eq!(one, two);
    assert_eq!(one, three);
    // and a worker-style run, job by job on this thread, agrees too
    let jobs: Vec<_> = plan
        .jobs
        .iter()
        .map(|j| gyrodrift::study::run_job(&plan, j).unwrap())
        .collect();
    assert_eq!(one, jobs);
    assert_eq!(
        sphere::Sphere::reduce(&p, &plan, &one).unwrap(),
        sphere::Sphere::reduce(&p, &plan, &two).unwrap()
    );
    // a different seed changes the stochastic jobs
    let other = sphere::Sphere::plan(&sphere::Params { seed: 10, ..p }).unwrap();
    assert_ne!(run_plan(&other, 2, &AtomicU64::new(0)).unwrap(), one);
}

/// White noise σ per sample: E[θ_k²] ≈ 3σ²Δt²k whatever ω (small angles), so
/// E[RMS²] = 3σ²Δt²(N+1)/2. Each |ω| must agree with it, and with the others,
/// within 4 standard errors of the Monte Carlo mean (seeded: deterministic).
#[test]
fn white_noise_error_is_flat_in_omega() {
    let (sigma, fs, dur, runs) = (0.05, 128.0, 10.0, 300);
    let p = magnitude::Params {
        kinds: vec![NoiseKind::WhiteNoise],
        magnitudes: vec![0.0, 1.0, 4.0, 10.0],
        duration: dur,
        fs,
        runs,
        seed: 3,
        ..Default::default()
    };
    let plan = magnitude::Magnitude::plan(&p).unwrap();
    let out = run_plan(&plan, 0, &AtomicU64::new(0)).unwrap();
    let n = dur * fs;
    let want_ms = 3.0 * sigma * sigma / (fs * fs) * (n + 1.0) / 2.0; // rad²
    let means: Vec<(f64, f64)> = out
        .iter()
        .map(|o| {
            let sq: Vec<f64> = o
                .rms_runs_deg
                .iter()
                .map(|d| d.to_radians().powi(2))
                .collect();
            let m = sq.iter().sum::<f64>() / sq.len() as f64;
            let sd =
                (sq.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (sq.len() as f64 - 1.0)).sqrt();
            (m, sd / (sq.len() as f64).sqrt())
        })
        .collect();
    for (i, (m, se)) in means.iter().enumerate() {
        assert_close!(
            *m,
            want_ms,
            abs = 4.0 * se,
            "|ω| = {}: mean RMS² vs theory (SE {se:e})",
            p.magnitudes[i]
        );
        for (m2, se2) in &means {
            assert_close!(*m, *m2, abs = 4.0 * (se * se + se2 * se2).sqrt());
        }
    }
    let t = magnitude::Magnitude::reduce(&p, &plan, &out).unwrap();
    assert!(
        t.summary[0].kruskal_p.unwrap() > 0.001,
        "Kruskal–Wallis rejects flatness: {:?}",
        t.summary[0]
    );
}

/// Scale factor s on a constant ω: θ_k = s|ω|kΔt exactly while s|ω|T < π,
/// so the RMS is linear in |ω| (R² = 1 to rounding) with slope
/// s·Δt·√((N+1)(2N+1)/6) per rad/s.
#[test]
fn scale_factor_error_is_linear_in_omega() {
    let p = magnitude::Params {
        kinds: vec![NoiseKind::ScaleFactor],
        magnitudes: vec![0.0, 0.25, 0.5, 1.0, 1.5, 2.0],
        ..Default::default()
    };
    let plan = magnitude::Magnitude::plan(&p).unwrap();
    let t =
        magnitude::Magnitude::reduce(&p, &plan, &run_plan(&plan, 2, &AtomicU64::new(0)).unwrap())
            .unwrap();
    let s = &t.summary[0];
    assert!(s.linear_r2 > 1.0 - 1e-12, "R² = {}", s.linear_r2);
    let n = 7680.0f64;
    let slope = (0.025 / 128.0 * ((n + 1.0) * (2.0 * n + 1.0) / 6.0).sqrt()).to_degrees();
    assert_close!(s.linear_slope, slope, rel = 1e-6, "slope");
    assert_close!(slope, 49.624, abs = 1e-3);
}

/// |b| = 0.004 rad/s, |ω| = 1 rad/s, 60 s at 128 Hz over the default sphere:
/// the largest error is at ω ∥ b and equals the drift closed form 7.9399°;
/// the smallest is at ω ⊥ b; every direction matches the exact closed form
/// to rounding and the first-order expression (eq. A9) to 1 % of the largest.
#[test]
fn residual_bias_sphere_matches_closed_forms() {
    let p = sphere::Params {
        kinds: vec![NoiseKind::ResidualBias],
        ..Default::default()
    };
    let plan = sphere::Sphere::plan(&p).unwrap();
    let t = sphere::Sphere::reduce(&p, &plan, &run_plan(&plan, 2, &AtomicU64::new(0)).unwrap())
        .unwrap();
    assert_eq!(t.directions, 412);
    let rb = &t.summary[0];
    let n = 7680.0f64;
    let drift = (0.004 / 128.0 * ((n + 1.0) * (2.0 * n + 1.0) / 6.0).sqrt()).to_degrees();
    assert_close!(drift, 7.9399, abs = 5e-5);
    assert_close!(rb.max_deg, drift, abs = 1e-9, "max");
    // ω ∥ b or ω antiparallel to b: the same drift
    assert!(
        rb.beta_at_max_deg < 1e-6 || rb.beta_at_max_deg > 180.0 - 1e-6,
        "β at max {}",
        rb.beta_at_max_deg
    );
    assert_close!(rb.beta_at_min_deg, 90.0, abs = 1e-6);
    assert!(
        rb.max_abs_diff_exact_deg.unwrap() < 1e-9,
        "{:?}",
        rb.max_abs_diff_exact_deg
    );
    assert!(
        rb.max_abs_diff_a9_deg.unwrap() < 0.01 * drift,
        "{:?}",
        rb.max_abs_diff_a9_deg
    );
    // the paper's "about 8°" spread between ω ∥ b and ω ⊥ b
    assert!(
        rb.spread_deg > 7.0 && rb.spread_deg < 8.0,
        "spread {}",
        rb.spread_deg
    );
}

/// No runs is an error naming `runs`, in every study that has runs (not a
/// panic in the summary of an empty sample).
#[test]
fn zero_runs_is_an_error_naming_runs() {
    use gyrodrift::study::{budget, levels, rate};
    let errors = [
        budget::Budget::plan(&budget::Params {
            runs: 0,
            ..Default::default()
        })
        .unwrap_err(),
        levels::Levels::plan(&levels::Params {
            runs: 0,
            ..Default::default()
        })
        .unwrap_err(),
        magnitude::Magnitude::plan(&magnitude::Params {
            runs: 0,
            ..Default::default()
        })
        .unwrap_err(),
        rate::Rate::plan(&rate::Params {
            runs: 0,
            ..Default::default()
        })
        .unwrap_err(),
        sphere::Sphere::plan(&sphere::Params {
            runs: 0,
            ..Default::default()
        })
        .unwrap_err(),
    ];
    for e in errors {
        assert!(e.to_string().contains("runs"), "{e}");
    }
}

/// The budget's parts are the breakdown's: with a misalignment M =
/// diag(1, 1, 1 + ε) on the constant ω = (0, 0, 1) rad/s, the measurement
/// stage alone (`ms`, one run) is a drift θ = ε·t about ω, so its RMS over
/// k = 1..N is ε·Δt·√((N+1)(2N+1)/6) (DESIGN's closed form), and it enters
/// the root-sum-square beside the types alone.
#[test]
fn the_budget_has_the_measurement_stage_as_a_part_of_its_own() {
    use gyrodrift::noise::NoiseModel;
    use gyrodrift::study::budget;
    use gyrodrift::study::SignalSpec;
    let eps = 1e-3;
    let p = budget::Params {
        signal: SignalSpec::constant("z", nalgebra::Vector3::new(0.0, 0.0, 1.0), 10.0, 100.0),
        noise: NoiseModel {
            white_noise: Some(0.01.into()),
            misalignment: Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0 + eps]]),
            ..Default::default()
        },
        runs: 16,
        seed: 1,
    };
    let plan = budget::Budget::plan(&p).unwrap();
    let t = budget::Budget::reduce(&p, &plan, &run_plan(&plan, 1, &Default::default()).unwrap())
        .unwrap();
    let parts: Vec<&str> = t.rows.iter().map(|r| r.part.as_str()).collect();
    assert_eq!(parts, ["wn", "ms", "combined"]);
    let ms = &t.rows[1];
    assert_eq!(ms.runs, 1);
    let n = 1000.0;
    let want = (eps * 0.01 * ((n + 1.0) * (2.0 * n + 1.0) / 6.0f64).sqrt()).to_degrees();
    assert_close!(ms.rms_mean_deg, want, rel = 1e-9);
    let rss = (t.rows[0].rms_mean_deg.powi(2) + want.powi(2)).sqrt();
    assert_close!(t.rss_deg, rss, rel = 1e-9);
}
