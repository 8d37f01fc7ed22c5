//! The accelerometer columns of a recording, read when the import options
//! ask (`accelerometer: true`), and what is kept of them: the world's
//! vertical (up) in the sensor frame at the signal's first sample, found
//! by the `still` module from the first still second.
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
use serde::{Deserialize, Serialize};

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

    pub(super) fn parse(text: &str) -> Option<AccUnit> {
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

/// What the importer read of the accelerometer (see the module doc and
/// the `still` module's). A file without accelerometer columns imports
/// all the same: `columns` is empty and `no_vertical` says so.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Accelerometer {
    /// Accelerometer x, y, z columns used.
    pub columns: Vec<ColumnInfo>,
    /// Units of the file.
    pub units: AccUnit,
    /// How the units were found (`header` or `heuristic`).
    pub units_from: Found,
    /// First and last line of the rows averaged (1-based): the still
    /// second's, else the first second's.
    pub lines: [usize; 2],
    /// Rows averaged, count.
    pub rows: usize,
    /// Start of the still second (else of the first), s from the signal's first sample.
    pub start: f64,
    /// Their mean carried back to the first sample's frame, file units (`units`).
    pub mean: [f64; 3],
    /// The recording's own rotation from its first sample to the still
    /// second, by which the readings were carried back, deg.
    pub carried_deg: f64,
    /// Largest |ω| over that second, rad/s.
    pub max_omega: f64,
    /// Largest ||a| − g| / g over its rows, fraction.
    pub max_deviation: f64,
    /// The world's up in the sensor frame at the first sample (unit
    /// vector), when a second is still.
    pub vertical: Option<[f64; 3]>,
    /// Why there is no vertical, when there is none (no still second, no
    /// accelerometer columns, …).
    pub no_vertical: Option<String>,
}

impl Accelerometer {
    /// The report of a file whose accelerometer gives no vertical because
    /// of `why` (no such columns, a cell that does not read): its message,
    /// with its column, at its line.
    pub(super) fn absent(why: Error) -> Accelerometer {
        let line = why.line.unwrap_or(0);
        let message = match (why.column, &why.column_name) {
            (Some(c), Some(n)) => format!("column {c} (`{n}`): {}", why.message),
            (Some(c), None) => format!("column {c}: {}", why.message),
            _ => why.message.clone(),
        };
        Accelerometer {
            columns: Vec::new(),
            units: AccUnit::MPerS2,
            units_from: Found::Heuristic,
            lines: [line, line],
            rows: 0,
            start: 0.0,
            mean: [0.0; 3],
            carried_deg: 0.0,
            max_omega: 0.0,
            max_deviation: 0.0,
            vertical: None,
            no_vertical: Some(message),
        }
    }

    /// Where the vertical comes from — "the mean accelerometer over the
    /// first still second, at 1.34 s (lines 137–236, 100 rows), carried
    /// back to the first sample by the recording's rotation of 3.9°" — or
    /// why there is none: what the CLI prints and the page offers.
    pub fn describe(&self) -> String {
        match &self.no_vertical {
            None => format!(
                "the mean accelerometer over the first still second, at {:.2} s (lines {}–{}, {} rows), \
                 carried back to the first sample by the recording's rotation of {:.1}°",
                self.start, self.lines[0], self.lines[1], self.rows, self.carried_deg
            ),
            Some(why) => why.clone(),
        }
    }

    /// The vertical (unit vector, sensor frame at the signal's first
    /// sample), or an error saying why the recording gives none
    /// (`field`: `accelerometer`).
    pub fn vertical(&self) -> Result<[f64; 3]> {
        self.vertical.ok_or_else(|| {
            Error::input(format!(
                "no vertical from the accelerometer: {}",
                self.no_vertical.as_deref().unwrap_or("not read")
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
