//! The answer a user reads first, from the summaries of a scenario's
//! parts (each error type alone, the measurement stage alone, then
//! combined: [`crate::Scenario::breakdown`]): the headline sentence, each
//! part's share of the combined error, and when θ(t) first passes a
//! threshold. The CLI prints and writes these and the page shows them, so
//! both say the same.
//!
//! ```text
//! [(Part, Summary)] ─ headline ─► Headline {median, p95 of the final θ, shares, segments, sentence}
//! Curve + threshold ─ crossings ─► Crossings {mean, median, p95: first time θ ≥ threshold}
//! ```
//!
//! The share of a type is its **mean-square share** of the final error:
//! s_i = E\[θ_i,N²\] / Σ_j E\[θ_j,N²\], with θ_i the type simulated alone. For
//! independent small error rotations the mean squares add (the combined
//! mean square is close to the sum), so the shares sum to 100 % and read
//! as "how much of the combined squared error comes from this type". The
//! ratio of each type's RMS to the root-sum-square does not sum to 100 %
//! (its squares do), which is why it is not used.
//!
//! Each type alone is simulated on an ideal measurement
//! ([`crate::noise::NoiseModel::components`]). A model's measurement stage
//! (misalignment, full scale, resolution) is a part of its own, simulated
//! alone ([`Part::MeasurementStage`]), and has its share by the same rule,
//! so a device's cross-axis sensitivity on a fast movement is named as
//! such instead of swelling every type's part.
//!
//! ```
//! use gyrodrift::{answer, scenario::Part, Scenario};
//! let sc = Scenario::from_json(r#"{"signal": {"constant": {"omega": [0, 0, 0]}},
//!     "noise": {"residual_bias": [0.004, 0, 0]}}"#).unwrap();
//! let s = sc.run().unwrap();
//! let h = answer::headline(&[(Part::Combined, &s)], &[]).unwrap();
//! assert_eq!(h.text, "After 60 s: 13.8° (one run: the errors are deterministic)");
//! let c = answer::crossings(&s.curve, 5.0).unwrap();
//! assert!((c.mean_s.unwrap() - 5f64.to_radians() / 0.004).abs() < 1e-9); // θ = |b|·t
//! ```

use crate::error::{Error, Result};
use crate::noise::units::round_significant;
use crate::noise::{NoiseKind, FULL_SCALE};
use crate::scenario::Part;
use crate::sim::{Curve, Summary};
use serde::{Deserialize, Serialize};

/// One type's share of the combined final error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Share {
    /// The error type.
    pub kind: NoiseKind,
    /// Mean square of the final θ with this type alone, degrees².
    pub mean_square_deg2: f64,
    /// Its share of the sum of the types' mean squares, fraction (0–1).
    pub share: f64,
}

/// The measurement stage's share of the combined final error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageShare {
    /// What the stage has (`misalignment`, `full scale`, `resolution`).
    pub names: Vec<String>,
    /// Mean square of the final θ with the stage alone, degrees².
    pub mean_square_deg2: f64,
    /// Its share of the sum of the parts' mean squares, fraction (0–1).
    pub share: f64,
}

/// One segment of the shares, in the order a reader meets them (largest
/// first): an error type alone or the measurement stage alone. The one
/// place that orders the types' shares and the stage's, so the sentence,
/// the page's bar, the device comparison's dominant part and the CLI's
/// `compare` say the same.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// The part: an error type alone or the measurement stage (in JSON
    /// its code: `rb`, `sf`, `wn`, `bi` or `ms`).
    pub part: Part,
    /// The error type (`part.kind()`, for JSON readers), None for the
    /// measurement stage.
    pub kind: Option<NoiseKind>,
    /// The part's name ([`Part::name`]).
    pub name: String,
    /// What the measurement stage has (`misalignment`, `full scale`,
    /// `resolution`); empty for a type.
    pub stage: Vec<String>,
    /// Its share of the sum of the parts' mean squares, fraction (0–1).
    pub share: f64,
}

/// A piece of the headline: words, or a number with its unit (a front end
/// rounds it for reading and keeps the full value beside it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Piece {
    /// A number, full precision, and its unit (`°`, `s`, `%`).
    Number {
        /// The value, in `unit`.
        value: f64,
        /// Its unit.
        unit: String,
        /// What it is: `duration`, `median`, `p95` or `share`.
        what: String,
    },
    /// Words.
    Text {
        /// The words.
        text: String,
    },
}

/// The headline of a scenario: the final θ over runs of the combined part
/// (or of the only part), and what it mostly comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Headline {
    /// Duration of the runs, s.
    pub duration: f64,
    /// Runs summarised.
    pub runs: u64,
    /// Median of the final θ over runs, degrees.
    pub median_deg: f64,
    /// 95th percentile of the final θ over runs, degrees.
    pub p95_deg: f64,
    /// Each type's mean-square share, largest first (empty without the
    /// types alone, or when every type is error-free).
    pub shares: Vec<Share>,
    /// The measurement stage's share, when the parts have the stage alone
    /// ([`Part::MeasurementStage`]; with `shares`, the shares sum to 1).
    pub measurement_stage: Option<StageShare>,
    /// The types' shares and the stage's (when it adds anything), largest
    /// first: what the sentence names first, what a share bar shows.
    pub segments: Vec<Segment>,
    /// The sentence, in pieces.
    pub sentence: Vec<Piece>,
    /// The sentence with its numbers rounded to 3 significant digits.
    pub text: String,
}

/// The headline of the parts `(part, summary)` of a scenario whose model's
/// measurement stage has `stage`
/// ([`crate::noise::NoiseModel::measurement_stage_names`]; for its words).
/// None when there is no part.
pub fn headline(parts: &[(Part, &Summary)], stage: &[&str]) -> Option<Headline> {
    let main = parts
        .iter()
        .find(|(p, _)| *p == Part::Combined)
        .or_else(|| parts.last())?
        .1;
    let (shares, measurement_stage) = shares(parts, stage);
    let segments = segments(&shares, measurement_stage.as_ref());
    let sentence = sentence(main, &segments);
    Some(Headline {
        duration: main.duration,
        runs: main.runs,
        median_deg: main.final_deg.p50,
        p95_deg: main.final_deg.p95,
        text: text(&sentence),
        shares,
        measurement_stage,
        segments,
        sentence,
    })
}

/// The mean-square share of the final θ of each type alone, largest
/// first, and the measurement stage's, over the sum of all of them.
fn shares(parts: &[(Part, &Summary)], stage: &[&str]) -> (Vec<Share>, Option<StageShare>) {
    let alone: Vec<(NoiseKind, f64)> = parts
        .iter()
        .filter_map(|(p, s)| p.kind().map(|k| (k, mean_square(s))))
        .collect();
    let stage_part = parts
        .iter()
        .find(|(p, _)| *p == Part::MeasurementStage)
        .map(|(_, s)| *s);
    let stage_ms = stage_part.map(mean_square);
    let total = alone.iter().map(|(_, m)| m).sum::<f64>() + stage_ms.unwrap_or(0.0);
    if total.is_nan() || total <= 0.0 {
        return (Vec::new(), None);
    }
    let mut out: Vec<Share> = alone
        .into_iter()
        .map(|(kind, m)| Share {
            kind,
            mean_square_deg2: m,
            share: m / total,
        })
        .collect();
    out.sort_by(|a, b| b.share.total_cmp(&a.share));
    let stage_share = stage_part.zip(stage_ms).map(|(s, m)| StageShare {
        names: acting(stage, s),
        mean_square_deg2: m,
        share: m / total,
    });
    (out, stage_share)
}

/// The names of what in the stage acts on the stage part `s`: all of
/// `stage` but a full scale the movement never passes (nothing clipped,
/// so it adds nothing and naming it would send a reader after a larger
/// range for no gain).
fn acting(stage: &[&str], s: &Summary) -> Vec<String> {
    stage
        .iter()
        .filter(|n| !(**n == FULL_SCALE && s.clipped_samples == Some(0)))
        .map(|n| n.to_string())
        .collect()
}

/// E\[θ_N²\] over the runs of `s`, degrees²: mean² + the population variance.
fn mean_square(s: &Summary) -> f64 {
    let f = &s.final_deg;
    let n = s.runs as f64;
    f.mean * f.mean + f.sd * f.sd * (n - 1.0) / n
}

fn sentence(main: &Summary, segments: &[Segment]) -> Vec<Piece> {
    let words = |t: &str| Piece::Text { text: t.into() };
    let number = |value: f64, unit: &str, what: &str| Piece::Number {
        value,
        unit: unit.into(),
        what: what.into(),
    };
    let mut p = vec![
        words("After "),
        number(main.duration, "s", "duration"),
        words(": "),
    ];
    if main.runs == 1 {
        p.extend([
            number(main.final_deg.p50, "°", "median"),
            words(" (one run: the errors are deterministic)"),
        ]);
    } else {
        p.extend([
            words("typically "),
            number(main.final_deg.p50, "°", "median"),
            words(" (median), 95 % of runs below "),
            number(main.final_deg.p95, "°", "p95"),
        ]);
    }
    match segments {
        [] => {}
        [only] => p.push(words(&format!("; {} alone", in_words(only)))),
        [first, ..] => {
            let lead = if first.share >= 0.5 {
                "; mostly "
            } else {
                "; largest share: "
            };
            p.extend([
                words(&format!("{lead}{} (", in_words(first))),
                number(100.0 * first.share, "%", "share"),
                words(")"),
            ]);
        }
    }
    p
}

/// A segment in the sentence: the type's name, or "the measurement stage:
/// misalignment, resolution" ("the measurement stage" when nothing in it
/// is named).
fn in_words(s: &Segment) -> String {
    match (s.kind, s.stage.is_empty()) {
        (Some(_), _) => s.name.clone(),
        (None, true) => format!("the {}", s.name),
        (None, false) => format!("the {}: {}", s.name, s.stage.join(", ")),
    }
}

/// The types' shares and the measurement stage's when it adds anything,
/// largest first (a type before the stage on a tie).
fn segments(shares: &[Share], stage: Option<&StageShare>) -> Vec<Segment> {
    let mut out: Vec<Segment> = shares
        .iter()
        .map(|s| Segment {
            part: Part::Alone(s.kind),
            kind: Some(s.kind),
            name: s.kind.name().into(),
            stage: Vec::new(),
            share: s.share,
        })
        .collect();
    if let Some(st) = stage.filter(|st| st.share > 0.0) {
        out.push(Segment {
            part: Part::MeasurementStage,
            kind: None,
            name: Part::MeasurementStage.name().into(),
            stage: st.names.clone(),
            share: st.share,
        });
    }
    out.sort_by(|a, b| b.share.total_cmp(&a.share));
    out
}

/// The pieces as one line, numbers to 3 significant digits ("3.9°", "60 s", "71.4 %").
fn text(pieces: &[Piece]) -> String {
    pieces
        .iter()
        .map(|p| match p {
            Piece::Text { text } => text.clone(),
            Piece::Number { value, unit, .. } => {
                let v = round_significant(*value, 3);
                match unit.as_str() {
                    "°" => format!("{v}°"),
                    u => format!("{v} {u}"),
                }
            }
        })
        .collect()
}

/// When the mean, the median and the 95th percentile of θ(t) first reach
/// a threshold (None: not within the duration).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Crossings {
    /// The threshold, degrees.
    pub threshold_deg: f64,
    /// First time the mean θ reaches it, s.
    pub mean_s: Option<f64>,
    /// First time the median θ reaches it, s.
    pub median_s: Option<f64>,
    /// First time the 95th percentile of θ reaches it, s.
    pub p95_s: Option<f64>,
}

/// The first crossings of `threshold_deg` (> 0) by the curve's mean,
/// median and p95 ([`first_crossing`]).
pub fn crossings(curve: &Curve, threshold_deg: f64) -> Result<Crossings> {
    if !(threshold_deg.is_finite() && threshold_deg > 0.0) {
        return Err(Error::param(
            "threshold_deg",
            threshold_deg,
            "must be a number of degrees > 0",
        ));
    }
    let at = |y: &[f64]| first_crossing(&curve.t, y, threshold_deg);
    Ok(Crossings {
        threshold_deg,
        mean_s: at(&curve.mean_deg),
        median_s: at(&curve.p50_deg),
        p95_s: at(&curve.p95_deg),
    })
}

/// The first time the series `y` at times `t` reaches `threshold`, by
/// linear interpolation between the point before and the first point at
/// or above it; the curve starts from θ = 0 at t = 0 (θ_0 = 0 exactly).
///
/// ```
/// use gyrodrift::answer::first_crossing;
/// assert_eq!(first_crossing(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0], 2.0), Some(1.5));
/// assert_eq!(first_crossing(&[1.0, 2.0], &[4.0, 5.0], 2.0), Some(0.5)); // from (0, 0)
/// assert_eq!(first_crossing(&[1.0, 2.0], &[1.0, 1.5], 2.0), None);
/// ```
pub fn first_crossing(t: &[f64], y: &[f64], threshold: f64) -> Option<f64> {
    let (mut t0, mut y0) = (0.0, 0.0);
    for (&t1, &y1) in t.iter().zip(y) {
        if y1 >= threshold {
            return Some(t0 + (threshold - y0) / (y1 - y0) * (t1 - t0));
        }
        (t0, y0) = (t1, y1);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    fn parts(noise: &str, runs: u64) -> Vec<(Part, Summary)> {
        let sc = Scenario::from_json(&format!(
            r#"{{"signal": {{"constant": {{"omega": [0.3, 0.2, 0.1]}}}}, "duration": 10, "fs": 100,
                "noise": {noise}, "runs": {runs}, "seed": 3}}"#
        ))
        .unwrap();
        sc.breakdown()
            .unwrap()
            .into_iter()
            .map(|(k, s)| (k, s.run().unwrap()))
            .collect()
    }

    /// Shares are the mean squares of the final θ of each type alone
    /// (recomputed here from mean and SD), they sum to 1, and the
    /// headline's numbers are the combined part's median and p95.
    #[test]
    fn shares_are_mean_square_shares_and_sum_to_one() {
        let p = parts(
            r#"{"white_noise": 0.05, "bias_instability": {"random_walk": {"step": 0.0005}}}"#,
            64,
        );
        let refs: Vec<(Part, &Summary)> = p.iter().map(|(k, s)| (*k, s)).collect();
        let h = headline(&refs, &[]).unwrap();
        let combined = &p.last().unwrap().1;
        assert_eq!(
            (h.median_deg, h.p95_deg),
            (combined.final_deg.p50, combined.final_deg.p95)
        );
        assert_eq!(h.shares.len(), 2);
        assert!((h.shares.iter().map(|s| s.share).sum::<f64>() - 1.0).abs() < 1e-12);
        for s in &h.shares {
            let alone = &p.iter().find(|(k, _)| *k == Part::Alone(s.kind)).unwrap().1;
            let f = &alone.final_deg;
            let want = f.mean * f.mean + f.sd * f.sd * 63.0 / 64.0;
            assert!((s.mean_square_deg2 - want).abs() < 1e-12 * want);
        }
        assert!(h.text.starts_with("After 10 s: typically "), "{}", h.text);
        assert!(
            h.text.contains("(median), 95 % of runs below "),
            "{}",
            h.text
        );
        let lead = h.shares[0].kind.name();
        assert!(h.text.contains(lead), "{}", h.text);
        // The numbers in the text are the pieces' values to 3 significant digits.
        let shown = format!("{}°", round_significant(h.median_deg, 3));
        assert!(h.text.contains(&shown), "{} lacks {shown}", h.text);
    }

    /// Residual bias at rest: θ = |b|·t exactly, so each crossing of the
    /// deterministic curve is at threshold/|b| (between curve points, by
    /// linear interpolation of a straight line: exact).
    #[test]
    fn crossings_of_a_straight_line_are_exact() {
        let sc = Scenario::from_json(
            r#"{"signal": {"constant": {"omega": [0, 0, 0]}}, "duration": 20, "fs": 128,
                "noise": {"residual_bias": [0, 0.01, 0]}, "curve_points": 37}"#,
        )
        .unwrap();
        let s = sc.run().unwrap();
        for deg in [0.001, 1.0, 7.77, 11.459] {
            let c = crossings(&s.curve, deg).unwrap();
            let want = deg.to_radians() / 0.01;
            for got in [c.mean_s, c.median_s, c.p95_s] {
                assert!(
                    (got.unwrap() - want).abs() < 1e-9,
                    "{deg}: {got:?} vs {want}"
                );
            }
        }
        // 20 s·0.01 rad/s = 11.46°: 12° is not reached.
        assert_eq!(crossings(&s.curve, 12.0).unwrap().mean_s, None);
        assert!(crossings(&s.curve, 0.0).is_err());
        assert!(crossings(&s.curve, f64::NAN).is_err());
    }
}
