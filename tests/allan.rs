//! Allan deviation against allantools' recorded values (deviation, edf,
//! noise type, intervals), against the white-noise law σ(τ) = σ/√(τ·fs),
//! and the coverage of its confidence intervals.

use crate::util::assert_close;
use gyrodrift::allan::{edf_greenhall, edf_simple, oadev, oadev_at, NoiseId};
use gyrodrift::rng::{stream, Source};
use rand_distr::{Distribution, StandardNormal};
use serde_json::Value;

fn fixture(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/allan")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn oadev_matches_allantools_on_the_fixture() {
    // Values recorded by scripts/allantools_reference.py (allantools 2024.06).
    let rate: Vec<f64> = fixture("rate.txt")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.trim().parse().unwrap())
        .collect();
    let r: Value = serde_json::from_str(&fixture("oadev_reference.json")).unwrap();
    let ms: Vec<usize> = r["m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_u64().unwrap() as usize)
        .collect();
    let fs = r["fs"].as_f64().unwrap();
    let a = oadev_at(&rate, fs, &ms, r["confidence"].as_f64().unwrap()).unwrap();
    assert_eq!(a.points.len(), ms.len());
    let dev = f64s(&r["oadev"]);
    let tau = f64s(&r["tau"]);
    for (i, p) in a.points.iter().enumerate() {
        assert_close!(p.tau, tau[i], abs = 1e-12);
        assert_eq!(
            p.terms as u64,
            r["n"][i].as_u64().unwrap(),
            "terms at m = {}",
            p.m
        );
        // Summation order differs (numpy pairwise vs sequential): 1e-10 relative.
        assert_close!(p.adev, dev[i], rel = 1e-10, "m = {}", p.m);
        for alpha in [2, 1, 0, -1, -2] {
            let e = r["edf_simple"][alpha.to_string()][i].as_f64().unwrap();
            let got = edf_simple(rate.len() + 1, p.m, alpha);
            assert_close!(
                got,
                e,
                abs = 1e-12 * e.abs().max(1.0),
                "edf α={alpha} m={}",
                p.m
            );
        }
        // Greenhall's edf for every α (the paper's algorithm in both; float
        // summation order aside).
        for alpha in [2, 1, 0, -1, -2] {
            let e = r["edf_greenhall"][alpha.to_string()][i].as_f64().unwrap();
            let got = edf_greenhall(alpha, p.m, rate.len() + 1);
            assert_close!(got, e, rel = 1e-9, "Greenhall edf α={alpha} m={}", p.m);
        }
        // The noise type: allantools' autocorr_noise_id (lag-1 ACF) where it applies.
        if let Some(want) = r["autocorr_noise_id"][i].as_i64() {
            assert_eq!(p.noise_id, NoiseId::Lag1Acf, "m = {}", p.m);
            assert_eq!(p.alpha as i64, want, "noise type at m = {}", p.m);
        }
        // The interval at the identified α (Greenhall's edf, which the
        // intervals use), against scipy's chi-square quantiles.
        let ci = &r["confidence_interval_greenhall"][p.alpha.to_string()][i];
        let (lo, hi) = (ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap());
        assert_close!(p.ci_low, lo, rel = 1e-8, "CI low m={}", p.m);
        assert_close!(p.ci_high, hi, rel = 1e-8, "CI high m={}", p.m);
    }
}

fn white(seed: u64, run: u64, n: usize, sigma: f64) -> Vec<f64> {
    let mut g = stream(seed, run, Source::WhiteNoise);
    (0..n)
        .map(|_| {
            let z: f64 = StandardNormal.sample(&mut g);
            sigma * z
        })
        .collect()
}

#[test]
fn white_noise_has_slope_minus_half_and_the_expected_level() {
    // 2^20 samples of σ = 0.01 rad/s at 100 Hz, seed 11.
    let (fs, sigma) = (100.0, 0.01);
    let y = white(11, 0, 1 << 20, sigma);
    let a = oadev(&y, fs, 0.99).unwrap();
    // Weighted least squares of ln σ on ln τ, weights = edf (var ln σ ≈ 1/(2 edf)).
    let (mut sw, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in &a.points {
        let (x, v, w) = (p.tau.ln(), p.adev.ln(), p.edf);
        sw += w;
        sx += w * x;
        sy += w * v;
        sxx += w * x * x;
        sxy += w * x * v;
    }
    let slope = (sw * sxy - sx * sy) / (sw * sxx - sx * sx);
    assert_close!(slope, -0.5, abs = 0.02, "slope");
    // Every τ: σ/√(τ·fs) inside its 99 % interval (19 points, so by the union
    // bound at most ~19 % chance of one miss for a correct interval; seed fixed).
    for p in &a.points {
        let expected = sigma / (p.tau * fs).sqrt();
        assert!(
            p.ci_low <= expected && expected <= p.ci_high,
            "τ = {}: {} not in [{}, {}]",
            p.tau,
            expected,
            p.ci_low,
            p.ci_high
        );
        assert_eq!(p.alpha, 0, "white noise identified at τ = {}", p.tau);
    }
}

#[test]
fn confidence_intervals_cover_at_their_level() {
    // 400 independent series (seed 3, runs 0..400) of 4096 samples: the 90 %
    // interval must contain the true σ/√(τ·fs) in 90 % of them; binomial SD
    // √(0.9·0.1/400) = 1.5 %, accepted band 85–95 % (±3.3 SD), at m = 1, 8, 64, 256.
    let (fs, sigma, n) = (100.0, 1.0, 4096);
    let ms = [1usize, 8, 64, 256];
    let mut hits = [0usize; 4];
    for run in 0..400 {
        let y = white(3, run, n, sigma);
        let a = oadev(&y, fs, 0.90).unwrap();
        for (j, m) in ms.iter().enumerate() {
            let p = a.points.iter().find(|p| p.m == *m).unwrap();
            let expected = sigma / (p.tau * fs).sqrt();
            if p.ci_low <= expected && expected <= p.ci_high {
                hits[j] += 1;
            }
        }
    }
    for (j, m) in ms.iter().enumerate() {
        let cover = hits[j] as f64 / 400.0;
        assert!((0.85..=0.95).contains(&cover), "m = {m}: coverage {cover}");
    }
}

/// The chi-square quantiles of the intervals against scipy's (recorded by
/// scripts/allantools_reference.py) from ν = 0.7 to 2.5·10⁶.
#[test]
fn chi_square_quantiles_match_scipy() {
    let r: Value = serde_json::from_str(&fixture("oadev_reference.json")).unwrap();
    for c in r["chi2_ppf"].as_array().unwrap() {
        let (nu, p, q) = (
            c["nu"].as_f64().unwrap(),
            c["p"].as_f64().unwrap(),
            c["q"].as_f64().unwrap(),
        );
        let got = gyrodrift::allan::chi_square_quantile(nu, p).unwrap();
        assert_close!(got, q, rel = 1e-12, "ν = {nu}, p = {p}");
    }
}

/// A recording with a constant 5 °/s (above the 3 °/s limit) is flagged as
/// not static; the same noise at 1 °/s is not, and has no step warning.
#[test]
fn a_moving_recording_is_flagged_not_static() {
    use gyrodrift::allan::{analyze, WarningKind};
    let fs = 100.0;
    let noise = white(13, 0, 60_000, 0.01);
    let at = |deg_s: f64| {
        let r = deg_s.to_radians();
        let y: Vec<[f64; 3]> = noise.iter().map(|v| [r + v, *v, -v]).collect();
        analyze(&y, fs, 0.683).unwrap().warnings
    };
    let moving = at(5.0);
    assert!(
        moving.iter().any(|w| w.kind == WarningKind::NotStatic),
        "{moving:?}"
    );
    assert_eq!(at(1.0), vec![], "1 °/s is static");
}

/// The exact Allan variance of `h`-filtered unit white noise at averaging
/// factor `m` (samples, τ0 = 1): ½ Σ_i (d ∗ h)_i² with d the difference of
/// two adjacent m-sample means — independent of the estimator in src/allan.
fn filtered_avar(h: &[f64], m: usize) -> f64 {
    let d: Vec<f64> = (0..2 * m)
        .map(|i| if i < m { -1.0 } else { 1.0 } / m as f64)
        .collect();
    let mut c = vec![0.0; d.len() + h.len() - 1];
    for (i, di) in d.iter().enumerate() {
        for (j, hj) in h.iter().enumerate() {
            c[i + j] += di * hj;
        }
    }
    0.5 * c.iter().map(|v| v * v).sum::<f64>()
}

/// The first octave's slope of the Allan deviation of `h`-filtered white noise.
fn filtered_first_slope(h: &[f64]) -> f64 {
    0.5 * (filtered_avar(h, 2) / filtered_avar(h, 1)).log2()
}

/// The filters of the band-limited tests: moving averages of 2 and 4
/// samples, and y_k = 0.7·y_{k−1} + 0.3·x_k (its impulse response to 10⁻¹⁶).
fn filters() -> Vec<(&'static str, Vec<f64>)> {
    let lp: Vec<f64> = (0..104).map(|k| 0.3 * 0.7f64.powi(k)).collect();
    vec![
        ("MA2", vec![0.5; 2]),
        ("MA4", vec![0.25; 4]),
        ("low-pass a = 0.7", lp),
    ]
}

/// White noise through a moving average (2, 4 samples) or a first-order
/// low-pass (a = 0.7), 200 000 samples at 100 Hz, seeds 1–10: every fit
/// warns that the data look band-limited, and the slope it quotes is the
/// closed form's (`filtered_first_slope`: MA2 +0.16, MA4 +0.29, low-pass
/// +0.10) within ±0.02 (the quoted slope is rounded to 0.01; its sd at
/// 200 000 samples is ≈ 0.003, so ±0.02 is > 3 sd beyond the rounding).
#[test]
fn filtered_white_noise_is_flagged_band_limited() {
    use gyrodrift::allan::WarningKind;
    let (fs, n) = (100.0, 200_000);
    for (name, h) in filters() {
        let want = filtered_first_slope(&h);
        println!("{name}: closed-form first-octave slope {want:+.4}");
        for seed in 1..=10 {
            let x = white(seed, 0, n + h.len(), 0.01);
            let y: Vec<f64> = (0..n)
                .map(|k| {
                    h.iter()
                        .enumerate()
                        .map(|(j, hj)| hj * x[k + h.len() - 1 - j])
                        .sum()
                })
                .collect();
            let fit = oadev(&y, fs, 0.683).unwrap().fit();
            let w = fit
                .warnings
                .iter()
                .find(|w| w.kind == WarningKind::BandLimited)
                .unwrap_or_else(|| {
                    panic!(
                        "{name} seed {seed}: no band-limited warning in {:?}",
                        fit.warnings
                    )
                });
            if seed == 1 {
                println!("  {}", w.message);
            }
            let slope: f64 = w
                .message
                .split("slope ")
                .nth(1)
                .and_then(|s| s.split(' ').next())
                .and_then(|s| s.parse().ok())
                .unwrap_or_else(|| panic!("{name}: no slope in {}", w.message));
            assert_close!(slope, want, abs = 0.02, "{name} seed {seed}: quoted slope");
            assert!(w.message.contains("τ = 0.01–0.02 s"), "{}", w.message);
        }
    }
}

/// Unfiltered noise, 200 000 samples at 100 Hz, seeds 1–10 × 3 axes (30
/// fits each): white noise alone, white noise + rate random walk, white
/// noise + a Gauss–Markov bias of correlation time 10 s (a datasheet's bias
/// instability): no band-limited warning on any fit. The rule's false-alarm
/// probability is ≤ 5·10⁻⁴ per fit by its z alone (src/allan/band.rs), so
/// 90 fits pass a correct rule with probability ≥ 0.955; at this length
/// the 5 % margin decides and a false alarm is far rarer. The largest
/// first-octave slope seen is printed, with its margin to the threshold.
#[test]
fn unfiltered_noise_is_not_flagged_band_limited() {
    use gyrodrift::allan::{analyze, WarningKind, BAND_MARGIN};
    use gyrodrift::noise::{spec::GyroSpec, static_output};
    let fs = 100.0;
    let specs = [
        ("white", r#"{"angle_random_walk": "0.3 deg/rth"}"#),
        (
            "white + RRW",
            r#"{"angle_random_walk": "0.3 deg/rth", "rate_random_walk": "20 deg/h/rth"}"#,
        ),
        (
            "white + GM 10 s",
            r#"{"angle_random_walk": "0.34 deg/rth", "bias_instability": "8 deg/h", "correlation_time": "10 s"}"#,
        ),
    ];
    for (name, json) in specs {
        let model = GyroSpec::from_json(json)
            .unwrap()
            .convert(fs)
            .unwrap()
            .model;
        let mut steepest = f64::NEG_INFINITY;
        for seed in 1..=10 {
            let y = static_output(&model, fs, 200_000, seed, 0).unwrap();
            for a in analyze(&y, fs, 0.683).unwrap().axes {
                let p = &a.adev.points;
                steepest = steepest.max((p[1].adev / p[0].adev).log2());
                let w: Vec<_> = a
                    .fit
                    .warnings
                    .iter()
                    .filter(|w| w.kind == WarningKind::BandLimited)
                    .collect();
                assert!(w.is_empty(), "{name} seed {seed} axis {}: {w:?}", a.axis);
            }
        }
        println!(
            "{name}: largest first-octave slope {steepest:+.4} (fires above {:+.3})",
            -0.5 + BAND_MARGIN
        );
    }
}
