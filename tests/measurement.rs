//! Misalignment, saturation and quantisation (the measurement stage) against
//! independent expectations: closed forms of constant rates, and the
//! straightforward reference integrator of tests/util.rs.

use crate::util::*;
use gyrodrift::noise::{NoiseModel, ResidualBias};
use gyrodrift::scenario::Part;
use gyrodrift::signal::Signal;
use gyrodrift::sim::{run, Prepared};
use gyrodrift::Scenario;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

const FS: f64 = 128.0;
const T: f64 = 60.0;
const N: usize = 7680;

/// RMS over k = 1..N of the angle between rotations by ω1·t and ω2·t
/// (constant rates), each computed in one piece — no step accumulation.
fn two_constant_rates_rms(w1: Vector3<f64>, w2: Vector3<f64>) -> f64 {
    let s: f64 = (1..=N)
        .map(|k| {
            let t = k as f64 / FS;
            let d = UnitQuaternion::from_scaled_axis(w1 * t).inverse()
                * UnitQuaternion::from_scaled_axis(w2 * t);
            let q = d.quaternion();
            let th = 2.0 * q.imag().norm().atan2(q.w.abs());
            th * th
        })
        .sum();
    (s / N as f64).sqrt()
}

fn model(f: impl FnOnce(&mut NoiseModel)) -> NoiseModel {
    let mut m = NoiseModel::default();
    f(&mut m);
    m
}

#[test]
fn misalignment_rotating_a_constant_rate_matches_the_axis_error_closed_form() {
    // M = a rotation by α = 1° about x, ω = (0, 0, 1) rad/s: the gyro reads the same
    // rate about an axis tilted by α. δq = conj(exp(φu1/2))⊗exp(φu2/2), φ = |ω|t:
    // |vec|² = c²s²·2(1 − cos α) + s⁴ sin²α, w = c² + s² cos α (c, s = cos, sin φ/2).
    let alpha = 1f64.to_radians();
    let r = Rotation3::from_axis_angle(&Vector3::x_axis(), alpha);
    let m: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)]));
    let s = run(
        &Signal::constant(Vector3::z(), T, FS).unwrap(),
        &model(|n| n.misalignment = Some(m)),
        1,
        1,
        1000,
    )
    .unwrap();
    let closed: f64 = (1..=N)
        .map(|k| {
            let phi = k as f64 / FS;
            let (c, sn) = ((phi / 2.0).cos(), (phi / 2.0).sin());
            let v = (c * c * sn * sn * 2.0 * (1.0 - alpha.cos())
                + sn.powi(4) * alpha.sin().powi(2))
            .sqrt();
            let w = c * c + sn * sn * alpha.cos();
            let th = 2.0 * v.atan2(w.abs());
            th * th
        })
        .sum::<f64>()
        / N as f64;
    let closed = closed.sqrt();
    assert_close!(s.rms_deg.mean, deg(closed), rel = 1e-9);
}

#[test]
fn misalignment_on_the_diagonal_is_a_scale_factor() {
    // M = diag(1.025, 1, 1), ω ∥ x with |ω| = 1: θ_k = 0.025·k·Δt (the paper's SF value 49.624°).
    let m = [[1.025, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let s = run(
        &Signal::constant(Vector3::x(), T, FS).unwrap(),
        &model(|n| n.misalignment = Some(m)),
        1,
        1,
        1000,
    )
    .unwrap();
    let exact = deg(linear_rms(0.025, N, FS));
    assert_close!(s.rms_deg.mean, exact, rel = 1e-9);
    assert_close!(s.rms_deg.mean, 49.624, abs = 5e-4);
}

#[test]
fn cross_axis_sensitivity_then_scale_factor_match_two_constant_rates() {
    // 2 % cross-axis (M = I + 0.02(J − I)), then s = 1 %: ω = (0.7, −0.2, 0.4) reads (1+s)·M·ω.
    let c = 0.02;
    let m = [[1.0, c, c], [c, 1.0, c], [c, c, 1.0]];
    let w = Vector3::new(0.7, -0.2, 0.4);
    let measured = nalgebra::Matrix3::new(1.0, c, c, c, 1.0, c, c, c, 1.0) * w * 1.01;
    let noise = model(|n| {
        n.misalignment = Some(m);
        n.scale_factor = Some(0.01.into());
    });
    let s = run(&Signal::constant(w, T, FS).unwrap(), &noise, 1, 1, 1000).unwrap();
    let exact = deg(two_constant_rates_rms(w, measured));
    assert_close!(s.rms_deg.mean, exact, rel = 1e-8);
}

#[test]
fn saturation_of_a_constant_rate_above_full_scale_grows_linearly() {
    // |ω_z| = FS + d: the gyro reads FS, so θ_k = d·k·Δt, like a scale factor error d/|ω|.
    let (fs_rate, d) = (2.0, 0.03); // θ_N = d·T = 1.8 rad < π
    let noise = model(|n| n.full_scale = Some(fs_rate.into()));
    for sign in [1.0, -1.0] {
        let s = run(
            &Signal::constant(Vector3::z() * sign * (fs_rate + d), T, FS).unwrap(),
            &noise,
            1,
            1,
            1000,
        )
        .unwrap();
        let exact = deg(linear_rms(d, N, FS));
        assert_close!(s.rms_deg.mean, exact, rel = 1e-9, "sign {sign}");
    }
    // Below full scale nothing happens.
    let s = run(
        &Signal::constant(Vector3::new(1.9, -1.0, 0.5), T, FS).unwrap(),
        &noise,
        1,
        1,
        1000,
    )
    .unwrap();
    assert!(s.rms_deg.mean < 1e-9, "{}", s.rms_deg.mean);
    // Per-axis clipping of a vector rate: (3, −3, 0.5) reads (2, −2, 0.5).
    let w = Vector3::new(3.0, -3.0, 0.5);
    let s = run(&Signal::constant(w, T, FS).unwrap(), &noise, 1, 1, 1000).unwrap();
    let exact = deg(two_constant_rates_rms(w, Vector3::new(2.0, -2.0, 0.5)));
    assert_close!(s.rms_deg.mean, exact, rel = 1e-8);
}

#[test]
fn quantisation_of_a_constant_rate_leaves_the_rounding_error_as_a_bias() {
    // ω = 0.3 rad/s about x, q = 0.007 rad/s: the gyro reads 43·0.007 = 0.301, θ_k = 0.001·k·Δt.
    let noise = model(|n| n.resolution = Some(0.007.into()));
    let s = run(
        &Signal::constant(Vector3::x() * 0.3, T, FS).unwrap(),
        &noise,
        1,
        1,
        1000,
    )
    .unwrap();
    let exact = deg(linear_rms((43.0 * 0.007 - 0.3f64).abs(), N, FS));
    assert_close!(s.rms_deg.mean, exact, rel = 1e-6);
}

#[test]
fn a_time_varying_signal_matches_the_reference_integrator() {
    // All three on a gait-like signal, with a residual bias: the kernel against
    // the straightforward nalgebra integration of Q(clip((1+s)⊙(Mω) + b)).
    let signal = wiggly(20.0, FS);
    let c = 0.015;
    let m = [[1.0, c, -c], [c, 1.0, c], [-c, c, 1.0]];
    let (fs_rate, q, s_f, b) = (1.2, 0.001, 0.02, [0.003, -0.002, 0.001]);
    let noise = model(|n| {
        n.misalignment = Some(m);
        n.scale_factor = Some(s_f.into());
        n.full_scale = Some(fs_rate.into());
        n.resolution = Some(q.into());
        n.residual_bias = Some(ResidualBias::Fixed(b.into()));
    });
    let mm = nalgebra::Matrix3::new(1.0, c, -c, c, 1.0, c, -c, c, 1.0);
    let (rms, last, max) = reference_metrics(&signal, |_, w| {
        let v = mm * w * (1.0 + s_f) + Vector3::from(b);
        v.map(|x| q * (x.clamp(-fs_rate, fs_rate) / q).round())
    });
    let s = run(&signal, &noise, 1, 1, 1000).unwrap();
    assert!(s.samples == signal.len() && s.runs == 1);
    for (got, want) in [
        (s.rms_deg.mean, rms),
        (s.final_deg.mean, last),
        (s.max_deg.mean, max),
    ] {
        assert_close!(got, deg(want), rel = 1e-8);
    }
}

#[test]
fn the_measured_path_draws_the_same_noise_as_the_fast_path() {
    // White noise with a full scale never reached and identity misalignment: the
    // MEASURED kernel variant must give the fast path's numbers (same streams), up
    // to rounding from the different operation order.
    let signal = wiggly(10.0, FS);
    let fast = NoiseModel {
        white_noise: Some(0.05.into()),
        residual_bias: Some(ResidualBias::Drawn {
            per_run_sigma: 0.002.into(),
        }),
        ..Default::default()
    };
    let mut measured = fast.clone();
    measured.full_scale = Some(1e3.into());
    measured.misalignment = Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let a = Prepared::new(&signal, &fast, 9, 100)
        .unwrap()
        .simulate(0..13, &mut |_| {});
    let b = Prepared::new(&signal, &measured, 9, 100)
        .unwrap()
        .simulate(0..13, &mut |_| {});
    for (x, y) in a.metrics.iter().zip(&b.metrics) {
        // relative to the fast path's value, x
        assert_close!(y.rms, x.rms, rel = 1e-10, "{x:?} vs {y:?}");
        assert_close!(x.last, y.last, abs = 1e-9 * x.last.max(1e-3));
    }
}

#[test]
fn invalid_sensor_parameters_are_rejected_by_name() {
    let e = model(|n| n.full_scale = Some((-1.0).into()))
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("full_scale[0]"), "{e}");
    let e = model(|n| {
        n.full_scale = Some(1.0.into());
        n.resolution = Some(2.0.into());
    })
    .validate()
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("resolution[0]") && e.contains("full_scale"),
        "{e}"
    );
    let e = model(|n| n.misalignment = Some([[0.0; 3]; 3]))
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("misalignment") && e.contains("identity"), "{e}");
    let e: Result<NoiseModel, _> = serde_json::from_str(r#"{"misalignment": [[1, 0], [0, 1]]}"#);
    assert!(e.is_err());
}

#[test]
fn each_part_of_a_breakdown_is_its_type_alone_and_the_combined_keeps_the_measurement_stage() {
    // A part measures what its error source does; misalignment, saturation
    // and quantisation act in the combined part (and in `measurement_stage`,
    // which holds nothing else).
    let noise = model(|n| {
        n.white_noise = Some(0.01.into());
        n.residual_bias = Some(ResidualBias::Fixed([0.001, 0.0, 0.0].into()));
        n.full_scale = Some(5.0.into());
        n.resolution = Some(1e-3.into());
    });
    let parts = noise.components();
    assert_eq!(parts.len(), 2);
    for (_, p) in &parts {
        assert!(!p.has_measurement_stage(), "{p:?}");
    }
    let stage = noise.measurement_stage();
    assert!(stage.components().is_empty());
    assert_eq!(
        (stage.misalignment, stage.full_scale, stage.resolution),
        (None, noise.full_scale, noise.resolution)
    );
    assert_eq!(
        noise.measurement_stage_names(),
        ["full scale", "resolution"]
    );
    // One type and a stage: the stage alone, then the combined part (the sensor).
    let sc = Scenario::from_json(
        r#"{"signal": {"constant": {"omega": [0, 0, 1]}}, "duration": 2,
            "noise": {"white_noise": 0.01, "resolution": 0.001}}"#,
    )
    .unwrap();
    let parts = sc.breakdown().unwrap();
    let codes: Vec<&str> = parts.iter().map(|(p, _)| p.code()).collect();
    assert_eq!(codes, ["wn", "ms", "combined"]);
    let fs = sc.build_signal().unwrap().fs();
    let stage = parts[1].1.noise_model(fs).unwrap();
    assert_eq!(stage, sc.noise_model(fs).unwrap().measurement_stage());
    assert_eq!(parts[1].0, Part::MeasurementStage);
    assert!(
        !model(|n| n.misalignment = Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))
            .is_empty()
    );
}
