//! Column headers in words with units, for the identifiers of the studies'
//! tables (`rms_mean_deg`, `beta_at_min_deg`, `kruskal_p`). The CSV and
//! JSON keep the identifiers; a front end shows these labels beside them.
//!
//! A nested key (`fit.linear.r2`) is labelled part by part. An identifier
//! not named below is read word by word: a trailing unit (`_deg`, `_s`,
//! `_hz`, `_rad_s`) becomes ", °" etc., and `rms`, `sd`, `p5` … keep their
//! usual spelling.
//!
//! ```
//! use gyrodrift::study::columns::label;
//! assert_eq!(label("rms_mean_deg"), "RMS mean, °");
//! assert_eq!(label("beta_at_min_deg"), "β at the minimum, °");
//! assert_eq!(label("kruskal_p"), "Kruskal–Wallis p");
//! assert_eq!(label("first_deg"), "first, °");
//! assert_eq!(label("linear.r2"), "line · R²");
//! ```

/// Identifiers whose words are not their parts'.
const NAMED: &[(&str, &str)] = &[
    ("kind", "error type"),
    ("fs", "sampling rate, Hz"),
    ("reference_fs", "reference sampling rate, Hz"),
    ("magnitude", "|ω|, rad/s"),
    ("bias_magnitude", "|b|, rad/s"),
    ("beta_deg", "β (ω to b), °"),
    ("beta_at_min_deg", "β at the minimum, °"),
    ("beta_at_max_deg", "β at the maximum, °"),
    ("polar_deg", "polar angle, °"),
    ("azimuth_deg", "azimuth, °"),
    ("kruskal_p", "Kruskal–Wallis p"),
    ("shapiro_p", "Shapiro–Wilk p"),
    ("anova_p", "ANOVA p"),
    ("r2", "R²"),
    ("linear_r2", "R² of the line"),
    ("quadratic_r2", "R² of the parabola"),
    ("linear", "line"),
    ("quadratic", "parabola"),
    ("linear_slope", "slope of the line"),
    ("slope_deg_per_unit", "slope, ° per unit of level"),
    ("intercept_deg", "intercept, °"),
    ("a9_deg", "eq. A9, °"),
    ("exact_deg", "exact (closed form), °"),
    ("max_abs_diff_exact_deg", "largest |simulated − exact|, °"),
    ("max_abs_diff_a9_deg", "largest |simulated − eq. A9|, °"),
    ("rss_deg", "root-sum-square of the parts, °"),
    ("combined_over_rss", "combined / root-sum-square"),
    ("rms_runs_deg", "RMS over runs, °"),
    ("spread_deg", "spread (max − min), °"),
    ("level", "level"),
    ("unit", "unit of level"),
    ("x", "x"),
    ("y", "y"),
    ("z", "z"),
];

/// Words spelled otherwise than in the identifier.
fn word(w: &str) -> String {
    match w {
        "rms" => "RMS".into(),
        "sd" => "SD".into(),
        "min" => "the minimum".into(),
        "max" => "max".into(),
        "c0" | "c1" | "c2" | "p5" | "p50" | "p95" => w.into(),
        "bi" => "bias instability".into(),
        "rb" => "residual bias".into(),
        "sf" => "scale factor".into(),
        "wn" => "white noise".into(),
        _ => w.into(),
    }
}

/// The label of one identifier (no dots).
fn one(id: &str) -> String {
    if let Some((_, l)) = NAMED.iter().find(|(k, _)| *k == id) {
        return (*l).to_string();
    }
    let (stem, unit) = [
        ("_rad_s", "rad/s"),
        ("_deg", "°"),
        ("_hz", "Hz"),
        ("_s", "s"),
    ]
    .iter()
    .find_map(|(suffix, unit)| id.strip_suffix(suffix).map(|s| (s, Some(*unit))))
    .unwrap_or((id, None));
    let words: Vec<String> = stem.split('_').map(word).collect();
    let words = words.join(" ");
    match unit {
        Some(u) => format!("{words}, {u}"),
        None => words,
    }
}

/// The header of column `id` (a key of a study's table, possibly nested
/// with dots), in words with its unit.
pub fn label(id: &str) -> String {
    id.split('.').map(one).collect::<Vec<_>>().join(" · ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The identifiers of the studies' tables (their rows' and summaries'
    /// fields) all read as words: no underscore is left, and a `_deg`
    /// column says "°".
    #[test]
    fn the_studies_identifiers_read_as_words() {
        let ids = "runs signal kind seed rms_sd_deg rms_mean_deg fs duration unit rms_p95_deg \
            rms_p5_deg ring_step_deg polar_deg max_deg magnitude level equator_step_deg bias_magnitude \
            beta_deg azimuth_deg z y x spread_deg slope_deg_per_unit rms_deg min_deg mean_deg linear_r2 \
            kruskal_p final_deg exact_deg a9_deg share shapiro_p samples rss_deg rms_runs_deg reference_fs \
            quadratic_r2 quadratic_c2 quadratic_c1 quadratic_c0 part name max_abs_diff_exact_deg \
            max_abs_diff_a9_deg linear_slope last_deg intercept_deg first_deg final_mean_deg \
            combined_over_rss combined_deg beta_at_min_deg beta_at_max_deg best.rms_deg linear.r2";
        for id in ids.split_whitespace() {
            let l = label(id);
            assert!(!l.contains('_'), "{id}: {l}");
            if id.ends_with("_deg") {
                assert!(l.ends_with(", °") || l.contains('°'), "{id}: {l}");
            }
        }
        assert_eq!(label("duration_s"), "duration, s");
        assert_eq!(label("quadratic.c2"), "parabola · c2");
        assert_eq!(label("slope_deg_per_unit"), "slope, ° per unit of level");
    }
}
