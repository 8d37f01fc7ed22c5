//! Identities the simulation must satisfy exactly or to rounding: sign
//! symmetry, rotation invariance, determinism across threads and splits,
//! and that a type's draws are the same alone and combined.

use crate::util::*;
use gyrodrift::noise::{BiasInstability, NoiseModel, ResidualBias};
use gyrodrift::signal::{Signal, SignalSource};
use gyrodrift::sim::{parallel, run, Prepared, RunSet};
use gyrodrift::Scenario;
use nalgebra::{Rotation3, Vector3};
use std::sync::atomic::AtomicU64;

fn rb(b: Vector3<f64>) -> NoiseModel {
    NoiseModel {
        residual_bias: Some(ResidualBias::Fixed(b)),
        ..Default::default()
    }
}

#[test]
fn residual_bias_and_scale_factor_are_sign_symmetric_on_constant_signals() {
    // Exact where a symmetry maps b to −b and keeps ω: b ⊥ ω (a half turn
    // about ω) and b ∥ ω (θ_k = |b|·k·Δt for either sign). For a general b,
    // |ω + b∥| ≠ |ω − b∥| and the two differ slightly: no identity there.
    let w = Vector3::new(0.7, -0.4, 1.3);
    let signal = Signal::constant(w, 30.0, 128.0).unwrap();
    let perp1 = w.cross(&Vector3::x()).normalize() * 0.004;
    let perp2 = w.cross(&perp1).normalize() * 0.002;
    for b in [perp1, perp2, perp1 + perp2, w.normalize() * 0.004] {
        let plus = run(&signal, &rb(b), 1, 1, 100).unwrap();
        let minus = run(&signal, &rb(-b), 1, 1, 100).unwrap();
        assert_close!(plus.rms_deg.mean, minus.rms_deg.mean, rel = 1e-9, "b={b:?}");
    }
    for s in [0.025, 0.01] {
        let sf = |s: f64| NoiseModel {
            scale_factor: Some(s.into()),
            ..Default::default()
        };
        let plus = run(&signal, &sf(s), 1, 1, 100).unwrap();
        let minus = run(&signal, &sf(-s), 1, 1, 100).unwrap();
        assert_close!(plus.rms_deg.mean, minus.rms_deg.mean, rel = 1e-9);
    }
}

#[test]
fn rotating_omega_and_bias_together_leaves_the_error_unchanged() {
    let w = Vector3::new(0.2, 0.9, -0.5);
    let b = Vector3::new(0.003, -0.001, 0.002);
    let base = run(
        &Signal::constant(w, 60.0, 128.0).unwrap(),
        &rb(b),
        1,
        1,
        100,
    )
    .unwrap();
    for (axis, angle) in [
        (Vector3::z_axis(), 1.0),
        (Vector3::x_axis(), -2.2),
        (
            nalgebra::Unit::new_normalize(Vector3::new(1.0, 1.0, 1.0)),
            0.7,
        ),
    ] {
        let r = Rotation3::from_axis_angle(&axis, angle);
        let s = run(
            &Signal::constant(r * w, 60.0, 128.0).unwrap(),
            &rb(r * b),
            1,
            1,
            100,
        )
        .unwrap();
        for (a, c) in [
            (base.rms_deg.mean, s.rms_deg.mean),
            (base.final_deg.mean, s.final_deg.mean),
            (base.max_deg.mean, s.max_deg.mean),
        ] {
            assert_close!(a, c, rel = 1e-9);
        }
    }
    // And on a varying signal, rotating every sample and the bias.
    let sig = wiggly(20.0, 100.0);
    let r = Rotation3::from_axis_angle(&Vector3::y_axis(), 0.9);
    let rotated =
        Signal::from_samples(sig.fs(), sig.samples().iter().map(|w| r * w).collect()).unwrap();
    let a = run(&sig, &rb(b), 1, 1, 100).unwrap();
    let c = run(&rotated, &rb(r * b), 1, 1, 100).unwrap();
    assert_close!(a.rms_deg.mean, c.rms_deg.mean, rel = 1e-9);
}

fn combined() -> NoiseModel {
    NoiseModel {
        residual_bias: Some(ResidualBias::Drawn {
            per_run_sigma: 0.002.into(),
        }),
        scale_factor: Some([0.01, -0.02, 0.005].into()),
        white_noise: Some(0.05.into()),
        bias_instability: Some(BiasInstability::GaussMarkov {
            sigma: 1e-3.into(),
            tau: 50.0,
        }),
        ..Default::default()
    }
}

#[test]
fn results_do_not_depend_on_threads_or_on_how_runs_are_split() {
    let signal = wiggly(10.0, 128.0);
    let p = Prepared::new(&signal, &combined(), 77, 200).unwrap();
    let done = AtomicU64::new(0);
    let one = parallel::simulate(&p, 0..101, 1, &done).unwrap();
    let two = parallel::simulate(&p, 0..101, 2, &done).unwrap();
    let three = parallel::simulate(&p, 0..101, 3, &done).unwrap();
    assert_eq!(one, two);
    assert_eq!(one, three);
    // Any split, merged in any order, gives the same bits.
    let parts = vec![
        p.simulate(50..101, &mut |_| {}),
        p.simulate(0..7, &mut |_| {}),
        p.simulate(7..50, &mut |_| {}),
    ];
    assert_eq!(RunSet::merge(parts).unwrap(), one);
    // A run computed alone equals the same run computed inside a group.
    let alone = p.simulate(42..43, &mut |_| {});
    assert_eq!(alone.metrics[0], one.metrics[42]);
    // Different seeds differ.
    let other = Prepared::new(&signal, &combined(), 78, 200)
        .unwrap()
        .simulate(0..4, &mut |_| {});
    assert_ne!(other.metrics, one.metrics[..4]);
}

#[test]
fn a_run_is_the_same_alone_and_combined_for_the_same_draws() {
    // White noise alone and white noise + a zero residual bias draw the same numbers.
    let signal = wiggly(5.0, 128.0);
    let wn = NoiseModel {
        white_noise: Some(0.05.into()),
        ..Default::default()
    };
    let with_zero_bias = NoiseModel {
        residual_bias: Some(ResidualBias::Fixed(Vector3::zeros())),
        ..wn.clone()
    };
    let a = Prepared::new(&signal, &wn, 4, 50)
        .unwrap()
        .simulate(0..8, &mut |_| {});
    let b = Prepared::new(&signal, &with_zero_bias, 4, 50)
        .unwrap()
        .simulate(0..8, &mut |_| {});
    assert_eq!(a, b);
}

#[test]
fn scenario_breakdown_lists_each_type_then_combined() {
    let sc = Scenario {
        noise: combined().into(),
        runs: 8,
        ..Scenario::new(SignalSource::Constant {
            omega: Vector3::new(0.0, 0.0, 1.0),
        })
    };
    let parts = sc.breakdown().unwrap();
    let codes: Vec<&str> = parts.iter().map(|(k, _)| k.code()).collect();
    assert_eq!(codes, ["rb", "sf", "wn", "bi", "combined"]);
    // Scenario JSON round-trips.
    let back = Scenario::from_json(&sc.to_json()).unwrap();
    assert_eq!(back, sc);
}

#[test]
fn invalid_parameters_are_named() {
    let base = Scenario::new(SignalSource::Constant {
        omega: Vector3::zeros(),
    });
    let cases: Vec<(&str, &str)> = vec![
        (r#"{"white_noise": -0.1}"#, "white_noise[0]"),
        (r#"{"white_noise": [0.1, -1, 0]}"#, "white_noise[1]"),
        (
            r#"{"bias_instability": {"gauss_markov": {"sigma": 0.1, "tau": 0}}}"#,
            "tau",
        ),
        (
            r#"{"bias_instability": {"gauss_markov": {"sigma": -0.1, "tau": 5}}}"#,
            "sigma",
        ),
        (
            r#"{"bias_instability": {"random_walk": {"step": -1}}}"#,
            "step",
        ),
        (r#"{"scale_factor": -1.5}"#, "scale_factor[0]"),
    ];
    for (noise, name) in cases {
        let json =
            format!(r#"{{"signal": {{"constant": {{"omega": [0,0,0]}}}}, "noise": {noise}}}"#);
        let err = Scenario::from_json(&json).unwrap_err().to_string();
        assert!(err.contains(name), "{noise}: {err}");
    }
    let mut sc = base.clone();
    sc.fs = Some(0.0);
    assert!(sc.run().unwrap_err().to_string().contains("`fs`"));
    sc.fs = Some(f64::NAN);
    assert!(sc.run().unwrap_err().to_string().contains("finite"));
    let mut sc = base.clone();
    sc.duration = Some(-1.0);
    assert!(sc.run().unwrap_err().to_string().contains("`duration`"));
    let mut sc = base;
    sc.runs = 0;
    assert!(sc.run().unwrap_err().to_string().contains("`runs`"));
    assert!(
        Scenario::from_json(r#"{"signal": {"constant": {"omega": [0,0,0]}}, "nosie": {}}"#)
            .unwrap_err()
            .to_string()
            .contains("nosie")
    );
}
