//! Column detection by name: which columns hold gyro x, y, z (and of which
//! sensor), which holds time, and the units their headers state.
//!
//! A name is read as `[sensor prefix] <gyro word> <axis> [unit]`: the unit
//! is the text in the last `(…)`/`[…]` or a trailing unit word (`dps`,
//! `rad/s`); the rest is lower-cased with every non-alphanumeric character
//! dropped; its last letter is the axis (x, y, z) and what comes before
//! must contain `gyr`, `angularvelocity`, `angularrate` or `rotationrate`,
//! or be exactly `g`, `w` or `omega`. So `Gyr_X`, `gyr_x`, `Gyroscope x
//! (rad/s)`, `gx`, `GYRO X`, `wx`, `rotationRate.x`, `Angular velocity X`
//! and `SI-000824/Gyroscope X` all match. Columns named only `x`, `y`, `z`
//! (Android "Sensor Logger" files) are used when nothing else matches, with
//! a warning. Time columns: `SampleTimeFine` (µs), `seconds_elapsed` (s),
//! names starting with `time`/`timestamp`, `t`, and names whose last word
//! is `time`/`timestamp` (`attr_time`, `EventTime`, `sensor time (ms)`).
//! Packet counters: `PacketCounter`, `SampleCounter`, `packet`, `frame`,
//! `sample_number` and other names containing `counter`.
//!
//! ```
//! use gyrodrift::signal::import::{gyro_axis, GyroUnit};
//! let c = gyro_axis("Gyroscope x (rad/s)").unwrap();
//! assert_eq!((c.axis, c.unit), (0, Some(GyroUnit::RadPerS)));
//! assert_eq!(gyro_axis("Acc_X"), None);
//! ```

use serde::{Deserialize, Serialize};

/// Gyro units the importer converts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GyroUnit {
    /// rad/s.
    #[serde(rename = "rad/s")]
    RadPerS,
    /// °/s (deg/s, dps).
    #[serde(rename = "deg/s")]
    DegPerS,
    /// m°/s (mdps).
    #[serde(rename = "mdps")]
    MilliDegPerS,
}

impl GyroUnit {
    /// Factor to rad/s.
    pub fn to_rad_per_s(self) -> f64 {
        match self {
            GyroUnit::RadPerS => 1.0,
            GyroUnit::DegPerS => std::f64::consts::PI / 180.0,
            GyroUnit::MilliDegPerS => std::f64::consts::PI / 180_000.0,
        }
    }

    /// The unit as written in reports.
    pub fn label(self) -> &'static str {
        match self {
            GyroUnit::RadPerS => "rad/s",
            GyroUnit::DegPerS => "deg/s",
            GyroUnit::MilliDegPerS => "mdps",
        }
    }

    /// Reads a unit written in a header or on the command line
    /// (`rad/s`, `deg/s`, `°/s`, `dps`, `mdps`, …).
    pub fn parse(text: &str) -> Option<GyroUnit> {
        let t: String = text
            .to_lowercase()
            .replace('°', "deg")
            .chars()
            .filter(|c| c.is_alphanumeric())
            .collect();
        match t.as_str() {
            "rads" | "rad" | "radps" | "radpers" | "radsec" | "radianspersecond" => {
                Some(GyroUnit::RadPerS)
            }
            "degs" | "deg" | "dps" | "degps" | "degpers" | "degsec" | "degreespersecond" => {
                Some(GyroUnit::DegPerS)
            }
            "mdps" | "mdegs" | "mdegps" | "millidegs" => Some(GyroUnit::MilliDegPerS),
            _ => None,
        }
    }
}

impl std::str::FromStr for GyroUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        GyroUnit::parse(s)
            .ok_or_else(|| format!("unknown gyro unit `{s}`; expected rad/s, deg/s or mdps"))
    }
}

/// Time units of a time column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeUnit {
    /// Seconds.
    S,
    /// Milliseconds.
    Ms,
    /// Microseconds.
    Us,
    /// Nanoseconds.
    Ns,
}

impl TimeUnit {
    /// Factor to seconds.
    pub fn to_s(self) -> f64 {
        match self {
            TimeUnit::S => 1.0,
            TimeUnit::Ms => 1e-3,
            TimeUnit::Us => 1e-6,
            TimeUnit::Ns => 1e-9,
        }
    }

    /// The unit as written in reports.
    pub fn label(self) -> &'static str {
        match self {
            TimeUnit::S => "s",
            TimeUnit::Ms => "ms",
            TimeUnit::Us => "µs",
            TimeUnit::Ns => "ns",
        }
    }

    fn parse(t: &str) -> Option<TimeUnit> {
        let t: String = t
            .to_lowercase()
            .chars()
            .filter(|c| c.is_alphanumeric())
            .collect();
        match t.as_str() {
            "s" | "sec" | "secs" | "second" | "seconds" => Some(TimeUnit::S),
            "ms" | "msec" | "millis" | "milliseconds" => Some(TimeUnit::Ms),
            "us" | "µs" | "μs" | "usec" | "micros" | "microseconds" => Some(TimeUnit::Us),
            "ns" | "nsec" | "nanos" | "nanoseconds" => Some(TimeUnit::Ns),
            _ => None,
        }
    }
}

/// A name split into its compact base (lower-case alphanumerics) and unit text.
fn base_and_unit(name: &str) -> (String, Option<String>) {
    let mut base = name.to_string();
    let mut unit = None;
    for (open, close) in [('(', ')'), ('[', ']')] {
        if let (Some(a), Some(b)) = (base.rfind(open), base.rfind(close)) {
            if a < b {
                unit = Some(base[a + 1..b].trim().to_string());
                base.replace_range(a..=b, " ");
                break;
            }
        }
    }
    let lower = base.to_lowercase().replace('°', "deg");
    let mut tokens: Vec<&str> = lower
        .split(|c: char| !c.is_alphanumeric())
        .filter(|t| !t.is_empty())
        .collect();
    if unit.is_none() && tokens.len() >= 2 {
        // trailing unit words: `gyro_x_dps`, `time_ms`, `Gyr X rad/s`
        let n = tokens.len();
        if n >= 3 && tokens[n - 1] == "s" && ["rad", "deg", "mdeg"].contains(&tokens[n - 2]) {
            unit = Some(format!("{}/s", tokens[n - 2]));
            tokens.truncate(n - 2);
        } else if GyroUnit::parse(tokens[n - 1]).is_some()
            && tokens[n - 1] != "deg"
            && tokens[n - 1] != "rad"
            || TimeUnit::parse(tokens[n - 1]).is_some() && tokens[n - 1] != "s"
        {
            unit = Some(tokens[n - 1].to_string());
            tokens.truncate(n - 1);
        }
    }
    (tokens.concat(), unit)
}

/// A gyro-axis column name, read.
#[derive(Debug, Clone, PartialEq)]
pub struct GyroName {
    /// 0, 1, 2 for x, y, z.
    pub axis: usize,
    /// Unit stated in the name.
    pub unit: Option<GyroUnit>,
    /// Sensor prefix before the gyro word (`SI-000824` in `SI-000824/Gyroscope X`), may be empty.
    pub prefix: String,
}

/// Reads `name` as a gyro axis column, or `None`.
pub fn gyro_axis(name: &str) -> Option<GyroName> {
    let (base, unit) = base_and_unit(name);
    let axis = match base.chars().last()? {
        'x' => 0,
        'y' => 1,
        'z' => 2,
        _ => return None,
    };
    let head = &base[..base.len() - 1];
    let words = ["gyr", "angularvelocity", "angularrate", "rotationrate"];
    let at = words.iter().filter_map(|w| head.find(w)).min();
    if at.is_none() && !["g", "w", "omega"].contains(&head) {
        return None;
    }
    // the raw prefix before the gyro word, for multi-sensor single-row headers
    let lower = name.to_lowercase();
    let raw_at = ["gyr", "angular", "rotation"]
        .iter()
        .filter_map(|w| lower.find(w))
        .min()
        .unwrap_or(0);
    let prefix = name[..raw_at]
        .trim_end_matches(|c: char| !c.is_alphanumeric())
        .to_string();
    Some(GyroName {
        axis,
        unit: unit.as_deref().and_then(GyroUnit::parse),
        prefix,
    })
}

/// Bare `x`, `y`, `z` column names (axis only).
pub(crate) fn bare_axis(name: &str) -> Option<usize> {
    match base_and_unit(name).0.as_str() {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    }
}

/// Unit stated in a bare axis name (`x (rad/s)`).
pub(crate) fn name_unit(name: &str) -> Option<GyroUnit> {
    base_and_unit(name).1.as_deref().and_then(GyroUnit::parse)
}

/// A time column name, read: (preference, unit stated or implied).
/// Lower preference wins: `SampleTimeFine`, then names that state their
/// unit, then `time…`, then `…_time` without a unit.
pub(crate) fn time_column(name: &str) -> Option<(u8, Option<TimeUnit>)> {
    let (base, unit) = base_and_unit(name);
    let unit = unit.as_deref().and_then(TimeUnit::parse);
    if base == "sampletimefine" {
        return Some((0, Some(TimeUnit::Us)));
    }
    if base == "secondselapsed" || base == "elapsedtime" || base == "elapsed" {
        return Some((1, unit.or(Some(TimeUnit::S))));
    }
    if base.starts_with("timezone") || base.contains("utc") {
        return None;
    }
    if base == "t" || base.starts_with("time") || base.starts_with("timestamp") {
        // `time_ms`, `timestamp_us`: unit glued to the name
        let glued = ["time", "timestamp", "timestamps"]
            .iter()
            .find_map(|p| base.strip_prefix(p))
            .and_then(TimeUnit::parse);
        let unit = unit.or(glued);
        return Some((if unit.is_some() { 1 } else { 2 }, unit));
    }
    let w = words(name);
    let last = w.iter().rposition(|x| TimeUnit::parse(x).is_none())?;
    let trailing = w[last + 1..].first().and_then(|u| TimeUnit::parse(u));
    let unit = unit.or(trailing);
    ["time", "timestamp", "timestamps"]
        .contains(&w[last].as_str())
        .then_some((if unit.is_some() { 1 } else { 3 }, unit))
}

/// The words of a name, lower-cased: split at every non-alphanumeric
/// character and where lower case turns upper (`EventTime` → event, time);
/// a `(…)`/`[…]` unit is dropped.
fn words(name: &str) -> Vec<String> {
    let bare = match (name.find(['(', '[']), name.rfind([')', ']'])) {
        (Some(a), Some(b)) if a < b => format!("{} {}", &name[..a], &name[b + 1..]),
        _ => name.to_string(),
    };
    let mut out: Vec<String> = Vec::new();
    let mut prev_lower = false;
    for c in bare.chars() {
        if !c.is_alphanumeric() {
            prev_lower = false;
            out.push(String::new());
            continue;
        }
        if c.is_uppercase() && prev_lower || out.is_empty() {
            out.push(String::new());
        }
        prev_lower = c.is_lowercase();
        out.last_mut().expect("pushed").extend(c.to_lowercase());
    }
    out.retain(|w| !w.is_empty());
    out
}

/// A packet or sample counter column (`PacketCounter`, `SampleCounter`,
/// `frame`, `sample_number`): whole numbers that count up by one per sample.
pub(crate) fn counter_column(name: &str) -> bool {
    let (base, _) = base_and_unit(name);
    base.contains("counter")
        || [
            "packet",
            "packetnumber",
            "packetno",
            "packetnr",
            "frame",
            "framenumber",
            "samplenumber",
            "sampleno",
            "sampleindex",
        ]
        .contains(&base.as_str())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gyro_names_from_the_issue() {
        for (name, axis) in [
            ("Gyr_X", 0),
            ("gyr_y", 1),
            ("Gyroscope z (rad/s)", 2),
            ("gx", 0),
            ("GYRO Y", 1),
            ("wz", 2),
            ("rotationRate.x", 0),
            ("Angular velocity Y", 1),
            ("gyro_z_dps", 2),
            ("Lumbar Gyr_X", 0),
        ] {
            assert_eq!(gyro_axis(name).map(|g| g.axis), Some(axis), "{name}");
        }
        for name in [
            "Acc_X",
            "Mag_Z",
            "Absolute (rad/s)",
            "Euler_X",
            "time",
            "x",
            "FreeAcc_E",
            "dq_X",
        ] {
            assert_eq!(gyro_axis(name), None, "{name}");
        }
        assert_eq!(
            gyro_axis("gyro_z_dps").unwrap().unit,
            Some(GyroUnit::DegPerS)
        );
        assert_eq!(
            gyro_axis("Gyr_X [°/s]").unwrap().unit,
            Some(GyroUnit::DegPerS)
        );
        assert_eq!(
            gyro_axis("gyr_x (mdps)").unwrap().unit,
            Some(GyroUnit::MilliDegPerS)
        );
        assert_eq!(
            gyro_axis("SI-000824/Gyroscope X").unwrap().prefix,
            "SI-000824"
        );
    }

    #[test]
    fn time_names() {
        assert_eq!(time_column("SampleTimeFine"), Some((0, Some(TimeUnit::Us))));
        assert_eq!(time_column("Time (s)"), Some((1, Some(TimeUnit::S))));
        assert_eq!(time_column("time_ms"), Some((1, Some(TimeUnit::Ms))));
        assert_eq!(time_column("timestamp"), Some((2, None)));
        assert_eq!(time_column("seconds_elapsed"), Some((1, Some(TimeUnit::S))));
        assert_eq!(time_column("PacketCounter"), None);
        assert_eq!(time_column("UTC_Time"), None);
        assert_eq!(time_column("attr_time"), Some((3, None)));
        assert_eq!(time_column("EventTime"), Some((3, None)));
        assert_eq!(time_column("sensor_time_ms"), Some((1, Some(TimeUnit::Ms))));
        assert_eq!(time_column("time (ms)"), Some((1, Some(TimeUnit::Ms))));
        assert_eq!(time_column("Lifetime"), None);
        assert_eq!(time_column("attr_x"), None);
    }

    #[test]
    fn counter_names() {
        for n in [
            "PacketCounter",
            "SampleCounter",
            "packet_counter",
            "Frame",
            "sample_number",
        ] {
            assert!(counter_column(n), "{n}");
        }
        for n in ["id", "time", "Gyr_X", "SampleTimeFine"] {
            assert!(!counter_column(n), "{n}");
        }
    }
}
