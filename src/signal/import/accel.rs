//! The accelerometer columns of a recording, read when the import options
//! ask (`accelerometer: true`), and the one thing kept of them: the world's
//! vertical (up) in the sensor frame at the signal's first sample, the
//! mean accelerometer over the signal's first second when that second is
//! still.
//!
//! Columns are found by name as the gyro columns are (`[sensor prefix]
//! <acc word> <axis> [unit]`, lower-cased alphanumerics): the head before
//! the axis letter contains `acc` (`Acc_X`, `acc_x`, `accel_x`,
//! `Accelerometer x (m/s^2)`, `acceleration X`, `SI-000824/Accelerometer
//! X`) or is exactly `a` (`ax`); names with `free`, `lin`, `user` or
//! `grav` are not used (Xsens `FreeAcc_E` and phones' linear or user
//! acceleration have gravity removed). Of several sensors, those of the
//! gyro's sensor are used.
//!
//! Units: stated in the name (`(m/s^2)`, `[m/s²]`, `(g)`, `_g`), else the
//! magnitude of the mean over the first second says it: 0.5–2 is g,
//! 4.9–19.6 is m/s² (the report says it was guessed); anything else is not
//! a gravity reading and no vertical is given.
//!
//! The still rule, over the signal's first second (its first ⌈fs⌉ samples
//! after any resampling, for ω; the file's rows of the same second, from
//! the first row of the segment used, for the accelerometer): the largest
//! |ω| is at most [`STILL_MAX_OMEGA`] = 0.1 rad/s (the sensor turns by less
//! than 0.1 rad ≈ 5.7° over the second) and every |a| is within
//! [`STILL_MAX_DEVIATION`] = 10 % of g = 9.80665 m/s² (no acceleration but
//! gravity worth a tenth of it). Then the vertical is the mean of the rows'
//! accelerometer, normalised: at rest an accelerometer reads +g along up.
//! A recording whose first second moves gives no vertical and says why
//! ([`Accelerometer::vertical`]).
//!
//! Only the rows of the first second are parsed for it, in a second pass
//! over the bytes once the segment and the rate are known: nothing per row
//! is kept.
//!
//! ```
//! use gyrodrift::signal::import::{import_bytes, ImportOptions};
//! let mut text = String::from("time,gx,gy,gz,ax,ay,az\n");
//! for k in 0..150 {
//!     text += &format!("{:.2},0,0,0,0,0.5,9.8\n", k as f64 / 100.0);
//! }
//! let opts = ImportOptions { accelerometer: true, ..Default::default() };
//! let im = import_bytes(text.as_bytes(), &opts).unwrap();
//! let acc = im.report.accelerometer.unwrap();
//! assert_eq!(acc.rows, 100); // the first second at 100 Hz
//! let v = acc.vertical().unwrap(); // unit vector, sensor frame
//! assert!((v[1] - 0.5 / (0.25f64 + 9.8 * 9.8).sqrt()).abs() < 1e-15);
//! ```

use super::{list, ColumnInfo, Dialect, Found};
use crate::error::{Error, Result};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Largest |ω| over a still first second, rad/s.
pub const STILL_MAX_OMEGA: f64 = 0.1;
/// Largest ||a| − g| / g over a still first second, fraction.
pub const STILL_MAX_DEVIATION: f64 = 0.1;
/// Standard gravity, m/s².
pub const G: f64 = 9.80665;

/// Accelerometer units the importer reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum AccUnit {
    /// m/s².
    #[serde(rename = "m/s^2")]
    MPerS2,
    /// Standard gravities, g.
    #[serde(rename = "g")]
    G,
}

impl AccUnit {
    /// Standard gravity in this unit.
    pub fn g(self) -> f64 {
        match self {
            AccUnit::MPerS2 => G,
            AccUnit::G => 1.0,
        }
    }

    fn parse(text: &str) -> Option<AccUnit> {
        let t: String = text
            .to_lowercase()
            .replace('²', "2")
            .chars()
            .filter(|c| c.is_alphanumeric())
            .collect();
        match t.as_str() {
            "ms2" | "mps2" | "ms" => Some(AccUnit::MPerS2),
            "g" | "gs" | "gravity" => Some(AccUnit::G),
            _ => None,
        }
    }
}

/// What the importer read of the accelerometer (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Accelerometer {
    /// Accelerometer x, y, z columns used.
    pub columns: Vec<ColumnInfo>,
    /// Units of the file.
    pub units: AccUnit,
    /// How the units were found (`header` or `heuristic`).
    pub units_from: Found,
    /// First and last line of the rows averaged (1-based).
    pub lines: [usize; 2],
    /// Rows averaged, count.
    pub rows: usize,
    /// Their mean, file units (`units`).
    pub mean: [f64; 3],
    /// Largest |ω| over the signal's first second, rad/s.
    pub max_omega: f64,
    /// Largest ||a| − g| / g over the rows, fraction.
    pub max_deviation: f64,
    /// The world's up in the sensor frame at the first sample (unit vector), when the
    /// first second is still.
    pub vertical: Option<[f64; 3]>,
    /// Why there is no vertical, when there is none.
    pub not_still: Option<String>,
}

impl Accelerometer {
    /// The vertical (unit vector, sensor frame at the signal's first
    /// sample), or an error saying why the first second gives none
    /// (`field`: `accelerometer`).
    pub fn vertical(&self) -> Result<[f64; 3]> {
        self.vertical.ok_or_else(|| {
            Error::input(format!(
                "no vertical from the accelerometer: {}",
                self.not_still.as_deref().unwrap_or("not read")
            ))
            .at_line(self.lines[0])
            .with_field("accelerometer")
        })
    }
}

/// An accelerometer-axis column name, read: (axis, unit stated, sensor prefix).
pub(super) fn acc_axis(name: &str) -> Option<(usize, Option<AccUnit>, String)> {
    let (mut head, mut unit) = match (name.rfind(['(', '[']), name.rfind([')', ']'])) {
        (Some(a), Some(b)) if a < b => (
            format!("{}{}", &name[..a], &name[b + 1..]),
            AccUnit::parse(&name[a + 1..b]),
        ),
        _ => (name.to_string(), None),
    };
    let lower = head.to_lowercase();
    for (suffix, u) in [("_g", AccUnit::G), ("_ms2", AccUnit::MPerS2)] {
        if let Some(h) = lower.strip_suffix(suffix) {
            head = head[..h.len()].to_string();
            unit = unit.or(Some(u));
        }
    }
    let base: String = head
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric())
        .collect();
    let axis = match base.chars().last()? {
        'x' => 0,
        'y' => 1,
        'z' => 2,
        _ => return None,
    };
    let h = &base[..base.len() - 1];
    if ["free", "lin", "user", "grav", "gyr", "velinc"]
        .iter()
        .any(|w| h.contains(w))
    {
        return None;
    }
    if !(h.contains("acc") || h == "a") {
        return None;
    }
    let raw_at = head.to_lowercase().find("acc").unwrap_or(0);
    let prefix = head[..raw_at]
        .trim_end_matches(|c: char| !c.is_alphanumeric())
        .to_string();
    Some((axis, unit, prefix))
}

/// The accelerometer x, y, z columns (1-based) of the gyro's sensor
/// `sensor` (or of the only accelerometer), with the unit their names state.
pub(super) fn choose(
    d: &Dialect,
    names: &[String],
    sensor: Option<&str>,
    header_line: usize,
) -> Result<([usize; 3], Option<AccUnit>)> {
    let mut groups: Vec<(String, [Option<usize>; 3], Option<AccUnit>)> = Vec::new();
    for (i, n) in d.names.iter().enumerate() {
        let Some((axis, unit, prefix)) =
            acc_axis(n).filter(|_| !d.blank_columns.contains(&(i + 1)))
        else {
            continue;
        };
        let s = match d.sensors.get(i) {
            Some(s) if !s.is_empty() => s.clone(),
            _ => prefix,
        };
        let slot = match groups.iter().position(|g| g.0 == s) {
            Some(p) => p,
            None => {
                groups.push((s, [None; 3], unit));
                groups.len() - 1
            }
        };
        groups[slot].1[axis].get_or_insert(i + 1);
        if groups[slot].2 != unit {
            groups[slot].2 = None;
        }
    }
    let complete: Vec<([usize; 3], Option<AccUnit>, String)> = groups
        .into_iter()
        .filter_map(|(s, c, u)| Some(([c[0]?, c[1]?, c[2]?], u, s)))
        .collect();
    let want = sensor.unwrap_or("");
    let pick =
        complete
            .iter()
            .find(|c| c.2.eq_ignore_ascii_case(want))
            .or(if complete.len() == 1 {
                complete.first()
            } else {
                None
            });
    match pick {
        Some((cols, unit, _)) => Ok((*cols, *unit)),
        None => Err(Error::input(format!(
            "no accelerometer x, y, z columns{} among {}; expected names like Acc_X, acc_x, ax, \
             `Accelerometer x (m/s^2)` (gravity included: not FreeAcc or linear acceleration)",
            sensor.map_or(String::new(), |s| format!(" of sensor `{s}`")),
            list(names)
        ))
        .at_line(header_line)
        .with_field("accelerometer")),
    }
}

/// What the still rule is judged on.
pub(super) struct FirstSecond<'a> {
    pub cols: [usize; 3],                 // accelerometer x, y, z, 1-based
    pub stated: Option<AccUnit>,          // unit the names state
    pub acc: &'a [(usize, Vector3<f64>)], // (line, reading in file units) of the rows of the first second
    pub max_omega: f64,                   // rad/s, largest |ω| over the signal's first second
    pub short: bool,                      // the signal is shorter than a second
}

/// The summary of the first second: units, mean, the still rule and the vertical.
pub(super) fn summarize(f: FirstSecond, names: &[String]) -> Accelerometer {
    let n = f.acc.len().max(1) as f64;
    let mean = f.acc.iter().fold(Vector3::zeros(), |s, (_, a)| s + a) / n;
    let norm = mean.norm();
    let plausible = |lo: f64, hi: f64| (lo..=hi).contains(&norm);
    let (u, units_from) = match f.stated {
        Some(u) => (u, Found::Header),
        None if plausible(0.5, 2.0) => (AccUnit::G, Found::Heuristic),
        None => (AccUnit::MPerS2, Found::Heuristic),
    };
    let max_deviation = f
        .acc
        .iter()
        .map(|(_, a)| (a.norm() - u.g()).abs() / u.g())
        .fold(0.0, f64::max);
    let not_still = if f.short || f.acc.is_empty() {
        Some("the signal is shorter than one second".to_string())
    } else if f.stated.is_none() && !plausible(0.5, 2.0) && !plausible(4.9, 19.6) {
        Some(format!(
            "the mean reading's magnitude {norm:.4} is neither about 1 (g) nor about 9.81 (m/s^2): \
             not a gravity reading"
        ))
    } else if f.max_omega > STILL_MAX_OMEGA {
        Some(format!(
            "the first second is not still: |ω| reaches {:.4} rad/s, expected at most {STILL_MAX_OMEGA} rad/s",
            f.max_omega
        ))
    } else if max_deviation > STILL_MAX_DEVIATION {
        Some(format!(
            "the first second is not still: |a| is {:.1} % off g, expected within {:.0} %",
            100.0 * max_deviation,
            100.0 * STILL_MAX_DEVIATION
        ))
    } else {
        None
    };
    let vertical = not_still.is_none().then(|| (mean / norm).into());
    Accelerometer {
        columns: f
            .cols
            .iter()
            .map(|&i| super::clock::column(names, i))
            .collect(),
        units: u,
        units_from,
        lines: [
            f.acc.first().map_or(0, |r| r.0),
            f.acc.last().map_or(0, |r| r.0),
        ],
        rows: f.acc.len(),
        mean: mean.into(),
        max_omega: f.max_omega,
        max_deviation,
        vertical,
        not_still,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acc_names() {
        for (name, axis) in [
            ("Acc_X", 0),
            ("acc_y", 1),
            ("Accelerometer z (m/s^2)", 2),
            ("ax", 0),
            ("accel_y", 1),
            ("acceleration Z", 2),
            ("SI-000824/Accelerometer X", 0),
            ("acc_x_g", 0),
        ] {
            assert_eq!(acc_axis(name).map(|a| a.0), Some(axis), "{name}");
        }
        for name in [
            "FreeAcc_E",
            "FreeAcc_U",
            "userAcceleration.x",
            "linear_acc_x",
            "Gyr_X",
            "VelInc_X",
            "x",
            "Mag_Z",
        ] {
            assert_eq!(acc_axis(name), None, "{name}");
        }
        assert_eq!(acc_axis("acc_x_g").unwrap().1, Some(AccUnit::G));
        assert_eq!(acc_axis("Acc X [m/s²]").unwrap().1, Some(AccUnit::MPerS2));
        assert_eq!(acc_axis("Acc_X").unwrap().1, None);
    }
}
