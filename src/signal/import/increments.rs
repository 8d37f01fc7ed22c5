//! The sampling rate of an Xsens export that states none, read off its
//! velocity increments. An MT Manager export often has neither a time
//! column (`SampleTimeFine` left empty) nor a rate above the header, but
//! `VelInc_X/Y/Z` is the specific force integrated over one sample (m/s)
//! and `Acc_X/Y/Z` the specific force (m/s², both with gravity), so
//! |VelInc| / |Acc| is the sample interval, row by row.
//!
//! ```text
//! Acc_X/Y/Z (as accel::choose finds them) ─► rows::visit_cells ─► |a_k| per row
//! VelInc_X/Y/Z (those names, any case)    ─► rows::visit_cells ─► Δt_k = |v_k| / |a_k|, |a_k| ≥ 1 m/s²
//!   ─► median Δt; used only when the 5th and 95th percentiles are within 1 % of it
//!   ─► fs = 1 / median, taken as the whole number of Hz within 0.01 % (Xsens rates are whole Hz)
//! ```
//!
//! Only asked when nothing states the rate (options, preamble, time
//! column); the report then says the rate was found by heuristic, and
//! warns with the median interval, so a wrong guess can be seen and fixed
//! by giving fs. The rows are read twice more, keeping one number per row
//! for the length of the import.
//!
//! ```
//! use gyrodrift::signal::import::{import_bytes, Found, ImportOptions};
//! let mut text = String::from("PacketCounter\tAcc_X\tAcc_Y\tAcc_Z\tGyr_X\tGyr_Y\tGyr_Z\tVelInc_X\tVelInc_Y\tVelInc_Z\n");
//! for k in 0..200 {
//!     // 0.01 s of 9.8 m/s² along z: 0.098 m/s
//!     text += &format!("{k}\t0\t0\t9.8\t0.1\t0\t0\t0\t0\t0.098\n");
//! }
//! let im = import_bytes(text.as_bytes(), &ImportOptions::default()).unwrap();
//! assert_eq!((im.report.fs, im.report.fs_from), (100.0, Found::Heuristic)); // Hz
//! assert!(im.report.warnings.iter().any(|w| w.contains("VelInc")));
//! ```

use super::{accel, rows, AccUnit, Dialect};
use crate::noise::units::round_significant;
use crate::stats::percentile_sorted;

/// The least |Acc| of a row whose ratio is used, m/s²: at rest gravity
/// alone is 9.8, so only a falling sensor has less.
const MIN_ACC: f64 = 1.0;

/// How far the 5th and 95th percentiles of the ratios may be from their
/// median (relative) for the median to be the interval.
const SPREAD: f64 = 0.01;

/// How close (relative) 1/median must be to a whole number of Hz to be it:
/// MT Manager's six decimals leave the median ≈ 1e-5 from 1/fs.
const WHOLE_HZ: f64 = 1e-4;

/// The rate read off the increments.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct IncrementRate {
    pub fs: f64,        // Hz
    pub median_dt: f64, // s, of |VelInc| / |Acc|
    pub rows: usize,    // rows whose ratio was used
}

impl IncrementRate {
    /// The warning the report carries.
    pub fn warning(&self) -> String {
        format!(
            "sampling rate {} Hz read off VelInc / Acc (the velocity increment of one sample over \
             the acceleration: median {} s over {} rows{}); give fs if the export's rate was another",
            self.fs,
            // 7 significant digits: what was rounded to the whole Hz shows (0.009999948, not 0.0100000)
            round_significant(self.median_dt, 7),
            self.rows,
            if self.fs == 1.0 / self.median_dt {
                ""
            } else {
                ", taken as the whole Hz"
            }
        )
    }
}

/// The rate of the rows of `bytes`, when the file has the columns: `None`
/// without them (or with one that is not all numbers), `Err(why)` when
/// their ratio is not one interval.
pub(super) fn rate(
    bytes: &[u8],
    d: &Dialect,
    names: &[String],
    sensor: Option<&str>,
    header_line: usize,
) -> Option<Result<IncrementRate, String>> {
    let (acc, unit) = accel::choose(d, names, sensor, header_line).ok()?;
    if unit == Some(AccUnit::G) {
        return None; // VelInc is m/s: the ratio would not be seconds
    }
    let velinc = velinc_columns(d)?;
    let mut norms = Vec::new();
    rows::visit_cells(bytes, d, names, acc, 0, |_, _, a| {
        norms.push(a.norm());
        true
    })
    .ok()?;
    let mut ratios = Vec::with_capacity(norms.len());
    let mut row = 0;
    rows::visit_cells(bytes, d, names, velinc, 0, |_, _, v| {
        if let Some(&a) = norms.get(row).filter(|&&a| a >= MIN_ACC) {
            ratios.push(v.norm() / a);
        }
        row += 1;
        true
    })
    .ok()?;
    Some(interval(ratios))
}

/// The columns named VelInc_X, _Y, _Z (1-based), each once and not blank.
fn velinc_columns(d: &Dialect) -> Option<[usize; 3]> {
    let find = |axis: &str| {
        let mut found = (1..=d.names.len()).filter(|i| {
            d.names[i - 1].eq_ignore_ascii_case(&format!("VelInc_{axis}"))
                && !d.blank_columns.contains(i)
        });
        found.next().filter(|_| found.next().is_none())
    };
    Some([find("X")?, find("Y")?, find("Z")?])
}

/// The rate of the ratios Δt_k (s), when they are one interval.
fn interval(mut ratios: Vec<f64>) -> Result<IncrementRate, String> {
    if ratios.len() < super::MIN_SAMPLES {
        return Err(format!(
            "only {} rows with |Acc| ≥ {MIN_ACC} m/s² to read VelInc / Acc from",
            ratios.len()
        ));
    }
    ratios.sort_by(f64::total_cmp);
    let median = percentile_sorted(&ratios, 50.0);
    let (p5, p95) = (
        percentile_sorted(&ratios, 5.0),
        percentile_sorted(&ratios, 95.0),
    );
    if !(median > 1e-6 && p5 >= median * (1.0 - SPREAD) && p95 <= median * (1.0 + SPREAD)) {
        return Err(format!(
            "VelInc / Acc is not one sample interval (5th, 50th, 95th percentiles {p5:.3e}, \
             {median:.3e}, {p95:.3e} s; expected within {}% of the median)",
            SPREAD * 100.0
        ));
    }
    let fs = 1.0 / median;
    let whole = fs.round();
    Ok(IncrementRate {
        fs: if whole >= 1.0 && (fs - whole).abs() <= WHOLE_HZ * whole {
            whole
        } else {
            fs
        },
        median_dt: median,
        rows: ratios.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::import::sniff_dialect;

    /// An export's text: rows of Acc (m/s²) and VelInc (m/s) from `row(k)`.
    fn export(unit: &str, rows: usize, row: impl Fn(usize) -> (f64, f64)) -> String {
        let mut t = format!("Gyr_X\tGyr_Y\tGyr_Z\tAcc_X{unit}\tAcc_Y{unit}\tAcc_Z{unit}\tVelInc_X\tVelInc_Y\tVelInc_Z\n");
        for k in 0..rows {
            let (a, v) = row(k);
            t += &format!(
                "0.1\t0\t0\t{:.6}\t0\t{:.6}\t{:.8}\t0\t{:.8}\n",
                0.6 * a,
                0.8 * a,
                0.6 * v,
                0.8 * v
            );
        }
        t
    }

    fn rate_of(text: &str) -> Option<Result<IncrementRate, String>> {
        let d = sniff_dialect(text.as_bytes()).unwrap();
        let names = d.names.clone();
        rate(text.as_bytes(), &d, &names, None, 1)
    }

    #[test]
    fn the_interval_is_the_median_ratio_and_a_near_whole_rate_is_whole() {
        // 9.81 m/s² ± 30 % over 1/100 s, the increments rounded as MT Manager writes them
        let text = export("", 500, |k| {
            let a = 9.81 * (1.0 + 0.3 * (k as f64 * 0.7).sin());
            (a, a * 0.0099999)
        });
        let r = rate_of(&text).unwrap().unwrap();
        assert_eq!((r.fs, r.rows), (100.0, 500));
        assert!((r.median_dt - 0.0099999).abs() < 1e-9, "{r:?}");
        assert!(
            r.warning().contains("taken as the whole Hz"),
            "{}",
            r.warning()
        );
        // the median as read, to 7 significant digits (not rounded to 0.0100000)
        assert!(
            r.warning().contains("median 0.0099999 s"),
            "{}",
            r.warning()
        );
        // 1/0.00999 s = 100.1 Hz is 0.1 % from 100: kept as read
        let r = rate_of(&export("", 500, |_| (9.81, 9.81 * 0.00999)))
            .unwrap()
            .unwrap();
        assert!((r.fs - 1.0 / 0.00999).abs() < 1e-6 * r.fs, "{r:?}");
        assert!(!r.warning().contains("whole Hz"));
    }

    #[test]
    fn rows_without_acceleration_are_left_out_and_a_spread_is_refused() {
        // a tenth of the rows in free fall (|Acc| < 1 m/s²) with any increment
        let text = export("", 400, |k| {
            if k % 10 == 0 {
                (0.5, 0.3)
            } else {
                (9.8, 0.098)
            }
        });
        let r = rate_of(&text).unwrap().unwrap();
        assert_eq!((r.fs, r.rows), (100.0, 360));
        // increments that are not one interval: no rate, and why
        let text = export("", 400, |k| (9.8, 0.098 * (1.0 + 0.05 * (k % 3) as f64)));
        let why = rate_of(&text).unwrap().unwrap_err();
        assert!(why.contains("not one sample interval"), "{why}");
    }

    #[test]
    fn without_the_columns_or_in_g_there_is_nothing_to_read() {
        let text = export("", 100, |_| (9.8, 0.098));
        assert!(rate_of(&text.replace("VelInc_Z", "Mag_Z")).is_none());
        assert!(rate_of(&text.replace("VelInc_Y", "VelInc_X")).is_none());
        assert!(rate_of(&export("_g", 100, |_| (1.0, 0.098))).is_none());
        assert!(rate_of(&text.replacen("0.07840000", "x", 1)).is_none());
    }
}
