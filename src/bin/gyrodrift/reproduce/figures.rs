//! The paper's figures: the CSV data and SVG plots of Fig. 3–7 and eq. A9
//! ([`write`]) from the library's [`Tables`].

use super::write as write_file;
use crate::plots::{figure, sphere_map, Panel, Series, Style};
use anyhow::Result;
use gyrodrift::noise::NoiseKind;
use gyrodrift::study::grid::sensor_angles;
use gyrodrift::study::levels::FitRow;
use gyrodrift::study::paper::Tables;
use gyrodrift::study::{self, homogeneous, magnitude, max_level, sphere};
use nalgebra::Vector3;
use plotters::chart::SeriesLabelPosition;
use std::path::Path;

fn csv<R: serde::Serialize>(rows: &[R]) -> Result<String> {
    Ok(study::rows_csv(rows)?)
}

/// Writes every figure's CSV and SVG into `dir`.
pub fn write(dir: &Path, t: &Tables) -> Result<()> {
    fig3(dir, t)?;
    fig4(dir, t)?;
    fig5(dir, t)?;
    fig6(dir, t)?;
    appendix_a9(dir, t)?;
    fig7(dir, t)
}

/// Fig. 6: residual bias along the shank's direction centroid on the site signals.
fn fig6(dir: &Path, t: &Tables) -> Result<()> {
    write_file(dir, "fig6_sites.csv", &csv(&t.t6.rows)?)
}

/// Fig. 3: error vs noise level on the gait signals, and the fits.
fn fig3(dir: &Path, t: &Tables) -> Result<()> {
    write_file(dir, "fig3_levels.csv", &csv(&t.t3.rows)?)?;
    let fits: Vec<FitRow> = t.t3.fits.iter().map(FitRow::from).collect();
    write_file(dir, "fig3_fits.csv", &csv(&fits)?)?;
    let panel = |k: &NoiseKind| Panel {
        title: k.name().to_string(),
        x_label: format!("level ({})", study::level_unit(*k, Default::default())),
        y_label: "RMS error (deg)".into(),
        series: t
            .p3
            .signals
            .iter()
            .map(|s| Series {
                name: s.name.clone(),
                points: t
                    .t3
                    .rows
                    .iter()
                    .filter(|r| r.signal == s.name && r.kind == k.code())
                    .map(|r| (r.level, r.rms_mean_deg))
                    .collect(),
                style: Style::LinePoints,
                color: None,
            })
            .collect(),
        legend: SeriesLabelPosition::UpperMiddle,
    };
    let panels: Vec<Panel> = NoiseKind::ALL.iter().map(panel).collect();
    figure(
        &dir.join("fig3_levels.svg"),
        "Fig. 3: error vs noise level",
        2,
        &panels,
    )
}

/// (azimuth, polar, RMS mean) of each direction, degrees.
fn sphere_points<'a>(rows: impl Iterator<Item = &'a sphere::Row>) -> Vec<(f64, f64, f64)> {
    rows.map(|r| (r.azimuth_deg, r.polar_deg, r.rms_mean_deg))
        .collect()
}

/// Fig. 4: the sphere with a homogeneous residual bias, one map per type.
fn fig4(dir: &Path, t: &Tables) -> Result<()> {
    let rows: Vec<_> = t.t4d.rows.iter().chain(&t.t4s.rows).cloned().collect();
    write_file(dir, "fig4_sphere.csv", &csv(&rows)?)?;
    for k in NoiseKind::ALL {
        let pts = sphere_points(rows.iter().filter(|r| r.kind == k.code()));
        let marker = (k == NoiseKind::ResidualBias).then(|| sensor_angles(&homogeneous()));
        let title = format!(
            "Fig. 4: {}, |ω| = 1 rad/s, RMS error over directions of ω",
            k.name()
        );
        let path = dir.join(format!("fig4_sphere_{}.svg", k.code()));
        sphere_map(&path, &title, "deg", &pts, marker)?;
    }
    Ok(())
}

/// The simulation (points) and eq. A9 (line) of the residual-bias rows
/// `rows`, against `x` (|ω| or β), colour `color`.
fn with_a9(
    name: &str,
    rows: &[&magnitude::Row],
    x: fn(&magnitude::Row) -> f64,
    color: usize,
) -> [Series; 2] {
    [
        Series {
            name: format!("{name} simulation"),
            points: rows.iter().map(|r| (x(r), r.rms_mean_deg)).collect(),
            style: Style::Points,
            color: Some(color),
        },
        Series {
            name: format!("{name} eq. A9"),
            points: rows
                .iter()
                .map(|r| (x(r), r.a9_deg.unwrap_or(f64::NAN)))
                .collect(),
            style: Style::Line,
            color: Some(color),
        },
    ]
}

/// The mean, p5 and p95 of the RMS error of `rows` against |ω|.
fn band(rows: &[&magnitude::Row]) -> Vec<Series> {
    let line = |name: &str, y: fn(&magnitude::Row) -> f64, style| Series {
        name: name.into(),
        points: rows.iter().map(|r| (r.magnitude, y(r))).collect(),
        style,
        color: None,
    };
    vec![
        line("mean", |r| r.rms_mean_deg, Style::LinePoints),
        line("p5", |r| r.rms_p5_deg, Style::Line),
        line("p95", |r| r.rms_p95_deg, Style::Line),
    ]
}

/// Fig. 5: error vs |ω| for the paradigmatic directions.
fn fig5(dir: &Path, t: &Tables) -> Result<()> {
    let rows: Vec<_> = t.t5d.rows.iter().chain(&t.t5s.rows).cloned().collect();
    write_file(dir, "fig5_magnitude.csv", &csv(&rows)?)?;
    let mut rb = Vec::new();
    for (i, b) in t.p5d.betas_deg.iter().enumerate() {
        let r: Vec<_> = rows
            .iter()
            .filter(|r| r.kind == "rb" && r.beta_deg == Some(*b))
            .collect();
        rb.extend(with_a9(&format!("β = {b}°"), &r, |r| r.magnitude, i));
    }
    let mut panels = vec![Panel {
        title: "residual bias |b| = 0.004 rad/s".into(),
        x_label: "|ω| (rad/s)".into(),
        y_label: "RMS error (deg)".into(),
        series: rb,
        legend: SeriesLabelPosition::MiddleRight,
    }];
    for k in [
        NoiseKind::ScaleFactor,
        NoiseKind::WhiteNoise,
        NoiseKind::BiasInstability,
    ] {
        let r: Vec<_> = rows
            .iter()
            .filter(|r| r.kind == k.code() && r.beta_deg == Some(0.0))
            .collect();
        panels.push(Panel {
            title: format!("{} (level {}, β = 0°)", k.name(), max_level(k)),
            x_label: "|ω| (rad/s)".into(),
            y_label: "RMS error (deg)".into(),
            series: band(&r),
            legend: SeriesLabelPosition::LowerRight,
        });
    }
    figure(
        &dir.join("fig5_magnitude.svg"),
        "Fig. 5: error vs |ω|",
        2,
        &panels,
    )
}

/// Eq. A9 beside the simulation: residual bias vs β.
fn appendix_a9(dir: &Path, t: &Tables) -> Result<()> {
    write_file(dir, "appendix_a9.csv", &csv(&t.ta9.rows)?)?;
    let mut series = Vec::new();
    for (i, m) in t.pa9.magnitudes.iter().enumerate() {
        let r: Vec<_> = t.ta9.rows.iter().filter(|r| r.magnitude == *m).collect();
        let beta = |r: &magnitude::Row| r.beta_deg.unwrap_or(f64::NAN);
        series.extend(with_a9(&format!("|ω| = {m} rad/s"), &r, beta, i));
    }
    figure(
        &dir.join("appendix_a9.svg"),
        "Eq. A9: residual bias vs β (angle ω–b), simulation and first order",
        1,
        &[Panel {
            title: "|b| = 0.004 rad/s, 60 s at 128 Hz".into(),
            x_label: "β (deg)".into(),
            y_label: "RMS error (deg)".into(),
            series,
            legend: SeriesLabelPosition::UpperMiddle,
        }],
    )
}

/// Fig. 7: the sphere with a residual bias along sensor x.
fn fig7(dir: &Path, t: &Tables) -> Result<()> {
    write_file(dir, "fig7_sphere_directional.csv", &csv(&t.t7.rows)?)?;
    sphere_map(
        &dir.join("fig7_sphere_rb.svg"),
        "Fig. 7: residual bias along x, |ω| = 1 rad/s",
        "deg",
        &sphere_points(t.t7.rows.iter()),
        Some(sensor_angles(&Vector3::x())),
    )
}
