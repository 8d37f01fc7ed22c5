//! Gyro recordings from text exports (CSV, TSV, whitespace) into a
//! [`Signal`], with a report of everything that was detected or guessed.
//!
//! [`import_bytes`] takes the file's bytes and [`ImportOptions`] (no
//! filesystem, so the browser calls the same function through wasm) and
//! returns an [`Imported`]: the signal in rad/s on a uniform grid, and an
//! [`ImportReport`] (serde) saying which columns, units and rate were used
//! and how each was found. Data flow:
//!
//! ```text
//! bytes ─► dialect::sniff_dialect (BOM, delimiter, decimal comma, preamble facts, header rows,
//!          blank columns)
//!       ─► columns (gyro x, y, z of one sensor; time candidates; packet counter; units in names)
//!       ─► clock::read_rows: rows::read, a csv::Reader over the data rows (only the used cells
//!          are parsed), with the first usable time column = Table (file units)  read_table
//!       ─► units (header | explicit | heuristic),
//!          rate (explicit | preamble | time column | increments: Xsens VelInc / Acc)
//!       ─► time axis (time column, or counter at a given or guessed rate) ─► segments (long gaps)
//!       ─► the segment on a uniform grid (short gaps, jitter ─► resample)
//!       ─► Signal + ImportReport                                            into_signal
//! ```
//!
//! Nothing unusable is fatal when something else answers: a blank column
//! is ignored (and listed), an unusable time column gives way to the next
//! candidate or to a given or stated rate, a gap longer than 0.1 s splits
//! the recording into segments (the longest used unless one is chosen)
//! instead of being interpolated across.
//!
//! With `accelerometer: true` the accelerometer columns are found too and
//! the report's `accelerometer` holds the world's vertical at the first
//! sample, from the recording's first still second carried back by its own
//! rotation ([`Accelerometer`]; the search and the still rule in the
//! `still` module's doc); nothing per row is kept of them.
//!
//! Units heuristic (when neither the header nor the options say it; the
//! report flags it and warns): if any |component| exceeds
//! [`DEG_HEURISTIC_LIMIT`] = 35 the values are deg/s (35 rad/s ≈ 2000 °/s
//! is beyond the range of body-worn gyros), otherwise rad/s.
//!
//! Every error says what was expected and carries where, as fields of
//! [`Error`]: the line (1-based) and, for a cell, the column and its name
//! (`Display` puts them before the message: ``line 12, column 3 (`gy`): …``).
//! Where an import option would fix it, `field` names that option as
//! [`ImportOptions`] serialises it (`fs`, `sensor`, `gyro_cols`,
//! `time_col`, `units`, `segment`, `accelerometer`), and the message names it as a word
//! (`give fs`, `choose one with sensor`), never as a command-line flag:
//! the page names its controls so, the CLI adds its flags when it prints.
//! No input makes the importer panic (see `fuzz/`).
//!
//! ```
//! use gyrodrift::signal::import::{import_bytes, ImportOptions, GyroUnit};
//! let text = "time,gx,gy,gz\n0.00,10,0,0\n0.01,10,0,0\n0.02,10,0,0\n0.03,10,0,0\n\
//!             0.04,10,0,0\n0.05,10,0,0\n0.06,10,0,0\n0.07,10,0,0\n";
//! let opts = ImportOptions { units: Some(GyroUnit::DegPerS), ..Default::default() };
//! let im = import_bytes(text.as_bytes(), &opts).unwrap();
//! assert_eq!(im.signal.fs(), 100.0); // Hz, from the time column
//! assert!((im.signal.sample(0).x - 10f64.to_radians()).abs() < 1e-15); // rad/s
//! assert_eq!(im.report.gyro_columns[0].name, "gx");
//! ```

mod accel;
mod clock;
mod columns;
mod dialect;
mod increments;
mod rows;
mod still;
pub mod timing;

pub use accel::{AccUnit, Accelerometer};
pub use columns::{gyro_axis, GyroName, GyroUnit, TimeUnit};
pub use dialect::{sniff_dialect, Dialect, Fact};
use still::RowClock;
pub use still::{STILL_MAX_DEVIATION, STILL_MAX_OMEGA};
pub use timing::{Segment, Timing};

use super::Signal;
use crate::error::{Error, Result};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Fewer samples than this cannot tell the rate or its regularity.
pub const MIN_SAMPLES: usize = 8;
/// Above this |component| the heuristic reads deg/s (see the module doc).
pub const DEG_HEURISTIC_LIMIT: f64 = 35.0;

/// A column chosen by the user: 1-based index or name (case-insensitive;
/// `sensor/axis` for two-row headers).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ColumnRef {
    /// 1-based column number.
    Index(usize),
    /// Column name.
    Name(String),
}

impl std::str::FromStr for ColumnRef {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let s = s.trim();
        match s.parse::<usize>() {
            Ok(0) => Err("column numbers start at 1".into()),
            Ok(i) => Ok(ColumnRef::Index(i)),
            Err(_) if s.is_empty() => Err("empty column name".into()),
            Err(_) => Ok(ColumnRef::Name(s.to_string())),
        }
    }
}

impl std::fmt::Display for ColumnRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ColumnRef::Index(i) => write!(f, "column {i}"),
            ColumnRef::Name(n) => write!(f, "`{n}`"),
        }
    }
}

/// What the user may say instead of letting the importer detect it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImportOptions {
    /// Sensor whose gyro columns to use (substring of the sensor name, case-insensitive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensor: Option<String>,
    /// Gyro x, y, z columns.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gyro_cols: Option<[ColumnRef; 3]>,
    /// Time column.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_col: Option<ColumnRef>,
    /// Gyro units of the file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub units: Option<GyroUnit>,
    /// Sampling rate of the file, Hz.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fs: Option<f64>,
    /// The segment to use (1-based) when long gaps split the recording.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub segment: Option<usize>,
    /// Read the accelerometer columns too, for the vertical at the first
    /// sample from the first still second (see [`Accelerometer`]).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub accelerometer: bool,
}

/// How a value was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Found {
    /// Given in the options.
    Explicit,
    /// Stated in the header (column names).
    Header,
    /// Stated in the preamble (lines above the header).
    Preamble,
    /// Read off the time column.
    TimeColumn,
    /// Chosen by a documented heuristic (see the warnings).
    Heuristic,
}

/// One column, as reported.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColumnInfo {
    /// 1-based column number.
    pub index: usize,
    /// Name (`sensor/axis` for two-row headers).
    pub name: String,
}

/// A column the importer did not use, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IgnoredColumn {
    /// 1-based column number.
    pub index: usize,
    /// Name (`sensor/axis` for two-row headers).
    pub name: String,
    /// Why: `empty`, or what made it unusable.
    pub reason: String,
}

/// Everything the importer detected, chose or guessed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImportReport {
    /// Delimiter, decimal comma, header and data lines, preamble.
    pub dialect: Dialect,
    /// Every column (`sensor/axis` for two-row headers).
    pub columns: Vec<String>,
    /// Sensors that have gyro x, y, z columns.
    pub sensors: Vec<String>,
    /// Sensor used, if the file names sensors.
    pub sensor: Option<String>,
    /// Gyro x, y, z columns used.
    pub gyro_columns: Vec<ColumnInfo>,
    /// Time column used, if any.
    pub time_column: Option<ColumnInfo>,
    /// Unit of the time column.
    pub time_unit: Option<TimeUnit>,
    /// That unit was read off the step size (see the warnings).
    #[serde(default)]
    pub time_unit_guessed: bool,
    /// When the time column counts from 1970-01-01 UTC: its first value, s since then.
    #[serde(default)]
    pub time_epoch_start: Option<f64>,
    /// The packet counter read, if any (the time axis at a given rate; dropped packets).
    #[serde(default)]
    pub counter_column: Option<ColumnInfo>,
    /// Packets missing by the counter, count.
    #[serde(default)]
    pub dropped_packets: Option<usize>,
    /// Columns not used: blank ones, time columns that could not be read.
    #[serde(default)]
    pub ignored_columns: Vec<IgnoredColumn>,
    /// Gyro units of the file (converted to rad/s).
    pub units: GyroUnit,
    /// How the units were found.
    pub units_from: Found,
    /// The units were guessed (heuristic): check them.
    pub units_guessed: bool,
    /// Sampling rate of the signal, Hz.
    pub fs: f64,
    /// How the rate was found.
    pub fs_from: Found,
    /// Data rows read.
    pub rows: usize,
    /// Samples of the signal (after resampling), N.
    pub samples: usize,
    /// Duration N/fs, s.
    pub duration: f64,
    /// Regularity of the time axis (time column or counter), its segments, if any.
    pub timing: Option<Timing>,
    /// Largest |ω| component, rad/s.
    pub max_abs: f64,
    /// The accelerometer's still second and the vertical, when the options ask.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accelerometer: Option<Accelerometer>,
    /// Things to check.
    pub warnings: Vec<String>,
}

/// A recording: the signal (rad/s, uniform) and the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Imported {
    /// The reference signal.
    pub signal: Signal,
    /// What was detected.
    pub report: ImportReport,
}

/// Resolves a user-given column against the names (1-based); errors are
/// about the import option `field`.
pub(crate) fn resolve(
    c: &ColumnRef,
    names: &[String],
    what: &str,
    field: &str,
    header_line: usize,
) -> Result<usize> {
    let err = |msg: String| Error::input(msg).at_line(header_line).with_field(field);
    match c {
        ColumnRef::Index(i) if *i >= 1 && *i <= names.len() => Ok(*i),
        ColumnRef::Index(i) => Err(err(format!(
            "{what} column {i} does not exist; expected 1..={}",
            names.len()
        ))),
        ColumnRef::Name(n) => {
            let find = |f: &dyn Fn(&str) -> bool| names.iter().position(|x| f(x));
            find(&|x| x == n)
                .or_else(|| find(&|x| x.eq_ignore_ascii_case(n)))
                .or_else(|| {
                    find(&|x| {
                        x.rsplit('/')
                            .next()
                            .is_some_and(|a| a.eq_ignore_ascii_case(n))
                    })
                })
                .map(|i| i + 1)
                .ok_or_else(|| {
                    err(format!(
                        "no {what} column named `{n}`; the columns are {}",
                        list(names)
                    ))
                })
        }
    }
}

fn list(names: &[String]) -> String {
    let shown: Vec<String> = names.iter().take(40).map(|n| format!("`{n}`")).collect();
    let more = if names.len() > 40 {
        format!(" and {} more", names.len() - 40)
    } else {
        String::new()
    };
    shown.join(", ") + &more
}

/// The gyro columns chosen.
struct GyroChoice {
    cols: [usize; 3],       // gyro x, y, z, 1-based column numbers
    sensors: Vec<String>,   // sensors that have gyro x, y, z columns
    sensor: Option<String>, // the one used, if the file names sensors
    unit: Option<GyroUnit>, // the unit the three names state, if they agree
}

/// The unit the names of `cols` state, if all three state the same.
fn stated_unit(d: &Dialect, cols: &[usize; 3]) -> Option<GyroUnit> {
    let u: Vec<Option<GyroUnit>> = cols
        .iter()
        .map(|&c| {
            gyro_axis(&d.names[c - 1])
                .and_then(|g| g.unit)
                .or_else(|| columns::name_unit(&d.names[c - 1]))
        })
        .collect();
    u[0].filter(|_| u[0] == u[1] && u[1] == u[2])
}

/// The gyro x, y, z columns: given in the options, else those of the one
/// sensor (chosen by the options when several have them), else columns
/// named x, y, z (with a warning).
fn choose_gyro(
    d: &Dialect,
    names: &[String],
    opts: &ImportOptions,
    header_line: usize,
    warnings: &mut Vec<String>,
) -> Result<GyroChoice> {
    let choice = |cols: [usize; 3], sensors, sensor| GyroChoice {
        cols,
        sensors,
        sensor,
        unit: stated_unit(d, &cols),
    };
    if let Some(given) = &opts.gyro_cols {
        let mut cols = [0; 3];
        for (k, c) in given.iter().enumerate() {
            let what = ["gyro x", "gyro y", "gyro z"][k];
            cols[k] = resolve(c, names, what, "gyro_cols", header_line)?;
            if d.blank_columns.contains(&cols[k]) {
                return Err(Error::input(format!(
                    "the {what} column {} (`{}`) is empty; expected angular rates in it",
                    cols[k],
                    names[cols[k] - 1]
                ))
                .at_line(header_line)
                .with_field("gyro_cols"));
            }
        }
        return Ok(choice(cols, vec![], None));
    }
    let complete = sensor_groups(d);
    let sensors: Vec<String> = complete
        .iter()
        .map(|(s, _)| s.clone())
        .filter(|s| !s.is_empty())
        .collect();
    let mut pick = match &opts.sensor {
        Some(want) => matching_sensors(&complete, want, &sensors, header_line)?,
        None => complete,
    };
    match pick.len() {
        1 => {
            let (s, cols) = pick.remove(0);
            Ok(choice(cols, sensors, (!s.is_empty()).then_some(s)))
        }
        0 => {
            let cols = bare_axes(d, names, header_line, warnings)?;
            Ok(choice(cols, sensors, None))
        }
        _ => Err(Error::input(format!(
            "{} sensors have gyro columns ({}); choose one with sensor",
            pick.len(),
            list(&pick.iter().map(|(s, _)| s.clone()).collect::<Vec<_>>())
        ))
        .at_line(header_line)
        .with_field("sensor")),
    }
}

/// The sensors with gyro x, y, z columns, in header order: the sensor row
/// names the sensor, else the prefix before the gyro word does.
fn sensor_groups(d: &Dialect) -> Vec<(String, [usize; 3])> {
    let mut groups: Vec<(String, [Option<usize>; 3])> = Vec::new();
    for (i, n) in d.names.iter().enumerate() {
        let Some(g) = gyro_axis(n).filter(|_| !d.blank_columns.contains(&(i + 1))) else {
            continue;
        };
        let sensor = match d.sensors.get(i) {
            Some(s) if !s.is_empty() => s.clone(),
            _ => g.prefix.clone(),
        };
        let slot = match groups.iter().position(|(s, _)| *s == sensor) {
            Some(p) => p,
            None => {
                groups.push((sensor, [None; 3]));
                groups.len() - 1
            }
        };
        groups[slot].1[g.axis].get_or_insert(i + 1);
    }
    groups
        .iter()
        .filter_map(|(s, c)| Some((s.clone(), [c[0]?, c[1]?, c[2]?])))
        .collect()
}

/// The sensors named `want` (case-insensitive), else those whose name
/// contains it; an error when none does.
fn matching_sensors(
    complete: &[(String, [usize; 3])],
    want: &str,
    sensors: &[String],
    header_line: usize,
) -> Result<Vec<(String, [usize; 3])>> {
    let w = want.to_lowercase();
    let named = |f: &dyn Fn(&str) -> bool| -> Vec<(String, [usize; 3])> {
        complete
            .iter()
            .filter(|(s, _)| f(&s.to_lowercase()))
            .cloned()
            .collect()
    };
    let mut pick = named(&|s| s == w);
    if pick.is_empty() {
        pick = named(&|s| s.contains(&w));
    }
    if pick.is_empty() {
        return Err(Error::input(format!(
            "no sensor matching `{want}` has gyro x, y, z columns; the sensors are {}",
            if sensors.is_empty() {
                "none (the header names no sensors)".into()
            } else {
                list(sensors)
            }
        ))
        .at_line(header_line)
        .with_field("sensor"));
    }
    Ok(pick)
}

/// Columns named bare x, y, z (Android Sensor Logger's Gyroscope.csv), as
/// the gyro columns when no column is named as a gyro axis.
fn bare_axes(
    d: &Dialect,
    names: &[String],
    header_line: usize,
    warnings: &mut Vec<String>,
) -> Result<[usize; 3]> {
    let mut c = [None; 3];
    for (i, n) in d.names.iter().enumerate() {
        if let Some(a) = columns::bare_axis(n).filter(|_| !d.blank_columns.contains(&(i + 1))) {
            c[a].get_or_insert(i + 1);
        }
    }
    if let [Some(x), Some(y), Some(z)] = c {
        warnings.push(format!(
            "no column is named as a gyro axis; using the columns named x, y, z ({x}, {y}, {z}) as gyro x, y, z"
        ));
        return Ok([x, y, z]);
    }
    Err(Error::input(format!(
        "no gyro columns found among {}; expected names like Gyr_X, gyro_x, gx, wx, \
         `Gyroscope x (rad/s)`, rotationRate.x, `Angular velocity X` (or choose the gyro columns)",
        list(names)
    ))
    .at_line(header_line)
    .with_field("gyro_cols"))
}

/// A recording as read: its dialect, the columns chosen and the used
/// cells of its rows, in the file's units (time in s).
struct Table {
    dialect: Dialect,
    names: Vec<String>, // every column, `sensor/axis` for two-row headers
    gyro: GyroChoice,   // the gyro columns
    acc: Option<Result<([usize; 3], Option<AccUnit>)>>, // when asked: accelerometer x, y, z (1-based) and their stated unit, or why the file has none
    read: clock::Read,     // the rows, the time column used, the counter
    header_line: usize,    // line of the header (of the first row without one)
    warnings: Vec<String>, // things to check, so far
}

/// Imports a recording from its bytes. See the module documentation.
pub fn import_bytes(bytes: &[u8], opts: &ImportOptions) -> Result<Imported> {
    import_bytes_telling(bytes, opts, &|_| {})
}

/// [`import_bytes`], telling `progress` the fraction of the file's bytes
/// whose rows are read (0 to 1, every 65,536 rows; a file whose time
/// column proves unusable is read again, from 0) and 1 when the rows are
/// read; what follows (the signal, the accelerometer's still second)
/// takes a fraction of that time.
///
/// # Example
///
/// ```
/// use gyrodrift::signal::import::{import_bytes_telling, GyroUnit, ImportOptions};
/// use std::cell::RefCell;
/// let rows = (0..200_000).map(|k| format!("{},0.1,0,0\n", k as f64 / 100.0));
/// let text: String = std::iter::once("time,gx,gy,gz\n".to_string()).chain(rows).collect();
/// let opts = ImportOptions { units: Some(GyroUnit::RadPerS), ..Default::default() };
/// let told = RefCell::new(Vec::new());
/// let im = import_bytes_telling(text.as_bytes(), &opts, &|f| told.borrow_mut().push(f));
/// assert_eq!(im.unwrap().signal.len(), 200_000);
/// let told = told.into_inner();
/// assert_eq!(told.len(), 3 + 1); // every 65,536 rows, then the end
/// assert!(told.windows(2).all(|w| w[0] < w[1]) && told[3] == 1.0);
/// ```
pub fn import_bytes_telling(
    bytes: &[u8],
    opts: &ImportOptions,
    progress: &dyn Fn(f64),
) -> Result<Imported> {
    if let Some(fs) = opts.fs {
        crate::error::positive("fs", fs)?;
    }
    if opts.segment == Some(0) {
        return Err(Error::param("segment", 0, "segments count from 1"));
    }
    let table = read_table(bytes, opts, progress)?;
    progress(1.0);
    into_signal(bytes, table, opts)
}

/// Every column's name: `sensor/axis` under a sensor row.
fn full_names(d: &Dialect) -> Vec<String> {
    d.names
        .iter()
        .enumerate()
        .map(|(i, n)| match d.sensors.get(i) {
            Some(s) if !s.is_empty() => format!("{s}/{n}"),
            _ => n.clone(),
        })
        .collect()
}

/// The dialect, the columns and the data rows of `bytes`.
fn read_table(bytes: &[u8], opts: &ImportOptions, progress: &dyn Fn(f64)) -> Result<Table> {
    let d = sniff_dialect(bytes)?;
    let mut warnings = Vec::new();
    let header_line = d.header_line.unwrap_or(d.data_line);
    let names = full_names(&d);
    let gyro = choose_gyro(&d, &names, opts, header_line, &mut warnings)?;
    let acc = opts
        .accelerometer
        .then(|| accel::choose(&d, &names, gyro.sensor.as_deref(), header_line));
    let ask = clock::Ask {
        d: &d,
        names: &names,
        gyro: gyro.cols,
        opts,
        header_line,
        progress,
    };
    let read = clock::read_rows(bytes, &ask, &mut warnings)?;
    if read.rows.omega.len() < MIN_SAMPLES {
        return Err(Error::input(format!(
            "only {} data row(s) (from line {}); too little data, expected at least {MIN_SAMPLES} samples",
            read.rows.omega.len(),
            d.data_line
        ))
        .at_line(read.rows.last_line));
    }
    Ok(Table {
        dialect: d,
        names,
        gyro,
        acc,
        read,
        header_line,
        warnings,
    })
}

/// The table's signal (rad/s, uniform at fs) and the report.
fn into_signal(bytes: &[u8], table: Table, opts: &ImportOptions) -> Result<Imported> {
    let (d, names, mut warnings) = (table.dialect, table.names, table.warnings);
    let clock::Read {
        rows,
        time: axis,
        counter,
        skipped,
    } = table.read;
    let rows::Rows {
        mut omega,
        time,
        counter: counts,
        ..
    } = rows;
    let rows_read = omega.len();
    let (units, units_from) = in_rad_per_s(&mut omega, opts.units, table.gyro.unit, &mut warnings);
    let ignored = ignored_columns(&d, &names, skipped);
    let rate = sampling_rate(
        bytes,
        (&d, &names),
        &table.gyro,
        axis.as_ref(),
        (opts, table.header_line),
        &ignored,
        &mut warnings,
    )?;
    let counter = counter.map(|c| (c, counts));
    let Grid {
        omega,
        timing,
        dropped,
        row_clock,
    } = time_grid(
        axis.as_ref(),
        time,
        counter.as_ref(),
        omega,
        rate,
        opts,
        &mut warnings,
    )?;
    drop(counter);
    let max_abs = omega.iter().map(|w| w.amax()).fold(0.0, f64::max);
    let signal = Signal::from_samples(rate.0, omega)?;
    let acc = |found| accelerometer(bytes, (&d, &names), found, &signal, &row_clock);
    let accelerometer = table.acc.map(acc).transpose()?;
    let column = |i: usize| clock::column(&names, i);
    let report = ImportReport {
        gyro_columns: table.gyro.cols.iter().map(|&i| column(i)).collect(),
        time_column: axis.as_ref().map(|a| column(a.col)),
        time_unit: axis.as_ref().map(|a| a.unit),
        time_unit_guessed: axis.as_ref().is_some_and(|a| a.unit_guessed),
        time_epoch_start: axis.as_ref().and_then(|a| a.epoch_start),
        counter_column: dropped.map(|(c, _)| column(c)),
        dropped_packets: dropped.map(|(_, n)| n),
        ignored_columns: ignored,
        columns: names.clone(),
        sensors: table.gyro.sensors,
        sensor: table.gyro.sensor,
        units,
        units_from,
        units_guessed: units_from == Found::Heuristic,
        fs: rate.0,
        fs_from: rate.1,
        rows: rows_read,
        samples: signal.len(),
        duration: signal.duration(),
        timing,
        max_abs,
        accelerometer,
        warnings,
        dialect: d,
    };
    Ok(Imported { signal, report })
}

/// The sampling rate ([`clock::choose_rate`]): an Xsens export's
/// increments are read only when nothing states one (a warning says so).
fn sampling_rate(
    bytes: &[u8],
    (d, names): (&Dialect, &[String]),
    gyro: &GyroChoice,
    axis: Option<&clock::TimeAxis>,
    (opts, header_line): (&ImportOptions, usize),
    ignored: &[IgnoredColumn],
    warnings: &mut Vec<String>,
) -> Result<(f64, Found)> {
    let stated = opts.fs.or(d.preamble_fs).is_some() || axis.is_some();
    let sensor = gyro.sensor.as_deref();
    let increments = (!stated)
        .then(|| increments::rate(bytes, d, names, sensor, header_line))
        .flatten();
    if let Some(Ok(r)) = &increments {
        warnings.push(r.warning());
    }
    let sources = clock::RateSources {
        given: opts.fs,
        preamble: d.preamble_fs,
        timing: axis.map(|a| &a.timing),
        increments: increments.map(|r| r.map(|r| r.fs)),
    };
    clock::choose_rate(sources, header_line, ignored)
}

/// The accelerometer's vertical from the columns `found` (x, y, z, 1-based,
/// and their stated unit); when the file has none, or a cell of them does
/// not read, the report says why and the gyro signal imports all the same.
fn accelerometer(
    bytes: &[u8],
    (dialect, names): (&Dialect, &[String]),
    found: Result<([usize; 3], Option<AccUnit>)>,
    signal: &Signal,
    row_clock: &RowClock,
) -> Result<Accelerometer> {
    let read = |(cols, stated)| {
        let file = still::File {
            bytes,
            dialect,
            names,
            cols,
            stated,
        };
        still::vertical(file, signal, row_clock)
    };
    match found.and_then(read) {
        Err(e) if e.field.as_deref() == Some("accelerometer") => Ok(Accelerometer::absent(e)),
        read => read,
    }
}

/// The blank columns, then the time columns `skipped`.
fn ignored_columns(
    d: &Dialect,
    names: &[String],
    skipped: Vec<IgnoredColumn>,
) -> Vec<IgnoredColumn> {
    let blank = d.blank_columns.iter().map(|&i| IgnoredColumn {
        index: i,
        name: names[i - 1].clone(),
        reason: "empty".into(),
    });
    blank.chain(skipped).collect()
}

/// The samples on a uniform grid.
struct Grid {
    omega: Vec<Vector3<f64>>,        // rad/s, uniform at the rate
    row_clock: RowClock,             // where each row of the used segment falls on the signal
    timing: Option<Timing>,          // of the time axis, if any
    dropped: Option<(usize, usize)>, // the counter read (1-based) and the packets it misses
}

/// The samples on a uniform grid at the rate: on the time column's axis,
/// else on the counter's at a given or guessed rate, else the rows one per sample.
fn time_grid(
    axis: Option<&clock::TimeAxis>,
    time: Vec<f64>,
    counter: Option<&(usize, Vec<f64>)>,
    omega: Vec<Vector3<f64>>,
    rate: (f64, Found),
    opts: &ImportOptions,
    warnings: &mut Vec<String>,
) -> Result<Grid> {
    let one_per_sample = RowClock::one_per_sample(omega.len(), rate.0);
    let grid = |omega, timing, dropped, row_clock| Grid {
        omega,
        timing,
        dropped,
        row_clock,
    };
    let keep = opts.accelerometer;
    if let Some(a) = axis {
        let mut t = a.timing.clone();
        let (omega, used) =
            clock::on_uniform_grid(&mut t, &time, omega, rate, opts.segment, warnings)?;
        let rows = RowClock::on_time_axis(time, used, rate.0, keep);
        return Ok(grid(omega, Some(t), None, rows));
    }
    let Some((col, counts)) = counter else {
        clock::one_segment(opts.segment)?;
        return Ok(grid(omega, None, None, one_per_sample));
    };
    let lost = clock::dropped(counts);
    // A stated rate keeps the rows one per sample; one given, or read off
    // the increments (the rate the user would type), lets the counter place them.
    let placed = match rate.1 {
        Found::Explicit => "given",
        Found::Heuristic => "guessed",
        _ => "",
    };
    if placed.is_empty() {
        clock::one_segment(opts.segment)?;
        if lost > 0 {
            warnings.push(format!(
                "the packet counter shows {lost} dropped packet(s); the rows are used one per sample at {} Hz ({:?}): give fs to place them by the counter",
                rate.0, rate.1
            ));
        }
        return Ok(grid(omega, None, Some((*col, lost)), one_per_sample));
    }
    let (time, mut t, _) = clock::counter_axis(counts, rate.0);
    if lost > 0 {
        warnings.push(format!(
            "the packet counter places the samples at the {placed} {} Hz: {lost} dropped packet(s) in {} gap(s)",
            rate.0, t.gaps
        ));
    }
    let (omega, used) = clock::on_uniform_grid(&mut t, &time, omega, rate, opts.segment, warnings)?;
    let rows = RowClock::on_time_axis(time, used, rate.0, keep);
    Ok(grid(omega, Some(t), Some((*col, lost)), rows))
}

/// `omega` (file units) in rad/s, and the units it was in (as [`choose_units`]).
fn in_rad_per_s(
    omega: &mut [Vector3<f64>],
    given: Option<GyroUnit>,
    stated: Option<GyroUnit>,
    warnings: &mut Vec<String>,
) -> (GyroUnit, Found) {
    let (units, from) = choose_units(given, stated, omega, warnings);
    let k = units.to_rad_per_s();
    if k != 1.0 {
        omega.iter_mut().for_each(|w| *w *= k);
    }
    (units, from)
}

/// The gyro units: given (with a warning when the header says otherwise),
/// else stated in the header, else by the heuristic of the module doc on
/// the largest |component| of `omega` (file units), with a warning.
fn choose_units(
    given: Option<GyroUnit>,
    stated: Option<GyroUnit>,
    omega: &[Vector3<f64>],
    warnings: &mut Vec<String>,
) -> (GyroUnit, Found) {
    match (given, stated) {
        (Some(u), h) => {
            if let Some(h) = h.filter(|h| *h != u) {
                warnings.push(format!(
                    "the header says {}, the options say {}; using {}",
                    h.label(),
                    u.label(),
                    u.label()
                ));
            }
            (u, Found::Explicit)
        }
        (None, Some(h)) => (h, Found::Header),
        (None, None) => {
            let max_raw = omega.iter().map(|w| w.amax()).fold(0.0, f64::max);
            let u = if max_raw > DEG_HEURISTIC_LIMIT {
                GyroUnit::DegPerS
            } else {
                GyroUnit::RadPerS
            };
            warnings.push(format!(
                "gyro units guessed: {} (largest |component| {max_raw:.4} is {} {DEG_HEURISTIC_LIMIT}); give units if wrong",
                u.label(),
                if u == GyroUnit::DegPerS { "above" } else { "at most" },
            ));
            (u, Found::Heuristic)
        }
    }
}

/// What a page needs to ask the user before a file imports: every column,
/// the sensors that have gyro x, y, z columns, the blank columns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileColumns {
    /// Every column (`sensor/axis` for two-row headers).
    pub columns: Vec<String>,
    /// Sensors that have gyro x, y, z columns.
    pub sensors: Vec<String>,
    /// Blank columns, 1-based.
    pub blank_columns: Vec<usize>,
}

/// The columns of `bytes` as the importer sees them (the dialect only: no
/// row is read past the first lines).
pub fn file_columns(bytes: &[u8]) -> Result<FileColumns> {
    let d = sniff_dialect(bytes)?;
    Ok(FileColumns {
        columns: full_names(&d),
        sensors: sensor_groups(&d)
            .into_iter()
            .map(|(s, _)| s)
            .filter(|s| !s.is_empty())
            .collect(),
        blank_columns: d.blank_columns,
    })
}

/// The accelerometer readings of every data row (file units, one per row,
/// the columns found as the `accelerometer` option finds them): for the
/// built-in models' vertical (`gait::models`), whose recordings have one row
/// per sample. The import itself keeps only the first second's mean.
pub fn accelerometer_rows(bytes: &[u8], opts: &ImportOptions) -> Result<Vec<Vector3<f64>>> {
    let d = sniff_dialect(bytes)?;
    let header_line = d.header_line.unwrap_or(d.data_line);
    let names = full_names(&d);
    let gyro = choose_gyro(&d, &names, opts, header_line, &mut Vec::new())?;
    let (cols, _) = accel::choose(&d, &names, gyro.sensor.as_deref(), header_line)?;
    let mut rows = Vec::new();
    rows::visit_cells(bytes, &d, &names, cols, 0, |_, _, a| {
        rows.push(a);
        true
    })?;
    Ok(rows)
}

/// Reads and imports a file (native only).
#[cfg(not(target_arch = "wasm32"))]
pub fn import_file(path: &std::path::Path, opts: &ImportOptions) -> Result<Imported> {
    let bytes = std::fs::read(path)
        .map_err(|e| Error::input(format!("cannot read {}: {e}", path.display())))?;
    import_bytes(&bytes, opts).map_err(|e| match e.kind {
        crate::error::ErrorKind::Input => e.in_file(path.display().to_string()),
        _ => e,
    })
}
