//! The world's vertical at a recording's first sample, from its first
//! still second: the search over the accelerometer rows, the still rule,
//! and the carrying back of the readings by the recording's own rotation.
//!
//! Movement recordings rarely start still (a walk export starts
//! mid-stride), but most hold a still second somewhere: standing before or
//! between trials. So the rows are read in order, one second at a time
//! sliding by one row, and the first second that is still gives the
//! vertical:
//!
//! - **The still rule.** Over the signal's samples of that second (⌈fs⌉
//!   from the sample nearest its first row) the largest |ω| is at most
//!   [`STILL_MAX_OMEGA`] = 0.1 rad/s (the sensor turns by less than 0.1 rad
//!   ≈ 5.7° in the second), and every row's |a| is within
//!   [`STILL_MAX_DEVIATION`] = 10 % of g = 9.80665 m/s² (no acceleration
//!   but gravity worth a tenth of it). The rows of a second are those less
//!   than one second (less a quarter of a sample period) after its first.
//! - **Carried back.** At rest an accelerometer reads +g along up in its
//!   own frame at that moment. Each reading a_k (at sample k) is carried to
//!   the first sample's frame by the ideal orientation Q_k = Δq_0 ⊗ … ⊗
//!   Δq_{k−1} (exact quaternion steps of the recording's own ω, as the
//!   kernel integrates: `DESIGN.md` §5 has v_k = Q_kᵀ v₀, so v₀ = Q_k v_k),
//!   and the vertical is the mean of the carried readings, normalised. So
//!   the recording's own gyro errors from its start to the still second
//!   enter the vertical: the report gives that rotation (`carried_deg`)
//!   and the time, so the user can judge (a 0.1 °/s residual bias over 10 s
//!   tilts it by up to 1°). A first second that is still is carried by
//!   less than 0.1 rad.
//! - **Units** stated by the columns' names, else read off the mean
//!   magnitude of the first second that has a plausible one (0.5–2: g,
//!   4.9–19.6: m/s²; see the `accel` module).
//! - **No still second**, a signal shorter than one, or no second whose
//!   mean magnitude is about 1 (g) or about 9.81 (m/s²): no vertical, and
//!   the reason, with the first second's figures.
//!
//! Rows are visited once (a second pass over the bytes, which stops at
//! the still second) and only one second of them is held.
//!
//! ```
//! use gyrodrift::signal::import::{import_bytes, ImportOptions};
//! // 2 s turning about z at 1 rad/s, then still with up along the sensor's x
//! let mut text = String::from("time,gx,gy,gz,ax,ay,az\n");
//! for k in 0..400 {
//!     let (w, a) = if k < 200 { (1.0, [0.0, 9.8, 0.0]) } else { (0.0, [9.8, 0.0, 0.0]) };
//!     text += &format!("{:.2},0,0,{w},{},{},{}\n", k as f64 / 100.0, a[0], a[1], a[2]);
//! }
//! let opts = ImportOptions { accelerometer: true, ..Default::default() };
//! let acc = import_bytes(text.as_bytes(), &opts).unwrap().report.accelerometer.unwrap();
//! assert_eq!((acc.start, acc.lines[0]), (2.0, 202)); // the row at t = 2 s
//! let v = acc.vertical().unwrap(); // up at the first sample: the sensor's x, 2 rad back about z
//! assert!((v[0] - 2f64.cos()).abs() < 1e-12 && (v[1] - 2f64.sin()).abs() < 1e-12);
//! ```

use super::accel::{AccUnit, Accelerometer};
use super::{clock, rows, Dialect, Found};
use crate::error::Result;
use crate::quat;
use crate::signal::Signal;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::collections::VecDeque;

/// Largest |ω| over a still second, rad/s.
pub const STILL_MAX_OMEGA: f64 = 0.1;
/// Largest ||a| − g| / g over a still second, fraction.
pub const STILL_MAX_DEVIATION: f64 = 0.1;

/// Where each data row of the used segment falls on the signal.
pub(super) struct RowClock {
    lo: usize,      // first row of the segment (0-based data row)
    end: usize,     // one past its last row
    time: Vec<f64>, // s, per data row, when a time axis placed the samples (kept only if asked)
    timed: bool,    // a time axis placed the samples; else one row per sample
    fs: f64,        // Hz
}

impl RowClock {
    /// Rows `0..rows` are samples `0..rows` at `fs` (Hz).
    pub fn one_per_sample(rows: usize, fs: f64) -> RowClock {
        RowClock {
            lo: 0,
            end: rows,
            time: Vec::new(),
            timed: false,
            fs,
        }
    }

    /// Rows `[lo, end)` placed on the signal by their time `time` (s),
    /// the signal's first sample at `time[lo]`; `keep` false drops the
    /// times (the accelerometer was not asked).
    pub fn on_time_axis(time: Vec<f64>, [lo, end]: [usize; 2], fs: f64, keep: bool) -> RowClock {
        RowClock {
            lo,
            end,
            time: if keep { time } else { Vec::new() },
            timed: true,
            fs,
        }
    }

    /// Time of data row `row` after the signal's first sample, s.
    fn at(&self, row: usize) -> f64 {
        match self.timed {
            true => self.time[row] - self.time[self.lo],
            false => (row - self.lo) as f64 / self.fs,
        }
    }

    /// The sample nearest data row `row`.
    fn sample(&self, row: usize) -> usize {
        match self.timed {
            true => (self.at(row) * self.fs).round() as usize,
            false => row - self.lo,
        }
    }
}

/// The accelerometer columns of a file, to be read again.
pub(super) struct File<'a> {
    pub bytes: &'a [u8],
    pub dialect: &'a Dialect,
    pub names: &'a [String],
    pub cols: [usize; 3],        // accelerometer x, y, z, 1-based
    pub stated: Option<AccUnit>, // unit the names state
}

/// The vertical at the first sample from the file's first still second
/// (the module doc), with the figures that judged it.
pub(super) fn vertical(file: File, signal: &Signal, clock: &RowClock) -> Result<Accelerometer> {
    let mut search = Search::new(signal, clock, file.stated);
    rows::visit_cells(
        file.bytes,
        file.dialect,
        file.names,
        file.cols,
        clock.lo,
        |line, row, a| row < clock.end && search.push(line, row, a),
    )?;
    search.finish();
    Ok(search.into_report(&file))
}

/// One accelerometer row of the window.
struct Reading {
    line: usize,           // 1-based
    t: f64,                // s after the signal's first sample
    sample: usize,         // nearest sample
    raw: Vector3<f64>,     // file units
    carried: Vector3<f64>, // in the first sample's frame, file units
    turned: f64,           // the ideal rotation from the first sample to this one, rad
    off_g: bool,           // |a| more than STILL_MAX_DEVIATION off g (once the units are known)
}

/// What one second gave.
struct Second {
    lines: [usize; 2],
    rows: usize,
    start: f64,         // s
    mean: Vector3<f64>, // carried back, file units
    carried: f64,       // rad
    max_omega: f64,     // rad/s
    max_deviation: f64, // fraction
}

/// The search's state: the window of rows, the orientation as far as it
/// has been integrated, and what was found.
struct Search<'a> {
    signal: &'a Signal,
    clock: &'a RowClock,
    samples: usize, // per second, ⌈fs⌉ rounded
    span: f64,      // s: rows less than this after a window's first are in it
    stated: Option<AccUnit>,
    units: Option<(AccUnit, Found)>,
    window: VecDeque<Reading>,
    off_g: usize, // rows of the window with off_g
    orientation: Orientation,
    turning: Turning,
    first: Option<Second>,   // the first second's figures
    found: Option<Second>,   // the still second's
    no_gravity: Option<f64>, // the first second's mean magnitude, while no units fit one, file units
}

impl<'a> Search<'a> {
    fn new(signal: &'a Signal, clock: &'a RowClock, stated: Option<AccUnit>) -> Search<'a> {
        Search {
            signal,
            clock,
            samples: (signal.fs().round() as usize).max(1),
            span: 1.0 - 0.25 / signal.fs(),
            stated,
            units: None,
            window: VecDeque::new(),
            off_g: 0,
            orientation: Orientation::new(signal),
            turning: Turning::default(),
            first: None,
            found: None,
            no_gravity: None,
        }
    }

    /// Takes data row `row` (line `line`, reading `a`, file units): false
    /// when the search is over.
    fn push(&mut self, line: usize, row: usize, a: Vector3<f64>) -> bool {
        let (t, sample) = (self.clock.at(row), self.clock.sample(row));
        if sample >= self.signal.len() {
            return false;
        }
        while self.window.front().is_some_and(|f| t >= f.t + self.span) {
            if self.judge() {
                return false;
            }
            self.pop();
        }
        let q = self.orientation.at(self.signal, sample);
        let off_g = self
            .units
            .is_some_and(|(u, _)| deviation(a, u) > STILL_MAX_DEVIATION);
        self.off_g += off_g as usize;
        self.window.push_back(Reading {
            line,
            t,
            sample,
            raw: a,
            carried: q * a,
            turned: q.angle(),
            off_g,
        });
        true
    }

    /// After the last row: the windows still held, in order.
    fn finish(&mut self) {
        while self.found.is_none() && !self.window.is_empty() {
            if self.judge() {
                return;
            }
            self.pop();
        }
    }

    fn pop(&mut self) {
        if let Some(r) = self.window.pop_front() {
            self.off_g -= r.off_g as usize;
        }
    }

    /// Judges the second that starts at the window's first row: true when
    /// it is still.
    fn judge(&mut self) -> bool {
        let s0 = self.window[0].sample;
        if s0 + self.samples > self.signal.len() {
            return false;
        }
        if self.units.is_none() && !self.choose_units() {
            if self.first.is_none() {
                self.first = Some(self.second());
            }
            return false;
        }
        let turns = self.turning.any(self.signal, s0, s0 + self.samples);
        let still = self.off_g == 0 && !turns;
        if self.first.is_none() || still {
            let second = self.second();
            match still {
                true => self.found = Some(second),
                false => self.first = Some(second),
            }
        }
        still
    }

    /// The units (stated, else from this second's mean magnitude), and
    /// the rows' deviation from g in them: false when the magnitude fits
    /// neither unit.
    fn choose_units(&mut self) -> bool {
        let n = self.window.len() as f64;
        let norm = (self.window.iter().map(|r| r.raw).sum::<Vector3<f64>>() / n).norm();
        let plausible = |lo: f64, hi: f64| (lo..=hi).contains(&norm);
        let units = match self.stated {
            Some(u) => (u, Found::Header),
            None if plausible(0.5, 2.0) => (AccUnit::G, Found::Heuristic),
            None if plausible(4.9, 19.6) => (AccUnit::MPerS2, Found::Heuristic),
            None => {
                self.no_gravity.get_or_insert(norm);
                return false;
            }
        };
        self.units = Some(units);
        for r in self.window.iter_mut() {
            r.off_g = deviation(r.raw, units.0) > STILL_MAX_DEVIATION;
        }
        self.off_g = self.window.iter().filter(|r| r.off_g).count();
        true
    }

    /// The figures of the window's second.
    fn second(&self) -> Second {
        let (first, last) = (&self.window[0], &self.window[self.window.len() - 1]);
        let u = self.units.map_or(AccUnit::MPerS2, |u| u.0);
        let n = self.window.len() as f64;
        let end = (first.sample + self.samples).min(self.signal.len());
        Second {
            lines: [first.line, last.line],
            rows: self.window.len(),
            start: first.t,
            mean: self.window.iter().map(|r| r.carried).sum::<Vector3<f64>>() / n,
            carried: first.turned,
            max_omega: (first.sample..end)
                .map(|k| self.signal.sample(k).norm())
                .fold(0.0, f64::max),
            max_deviation: self
                .window
                .iter()
                .map(|r| deviation(r.raw, u))
                .fold(0.0, f64::max),
        }
    }

    fn into_report(self, file: &File) -> Accelerometer {
        let (units, units_from) = self
            .units
            .or(self.stated.map(|u| (u, Found::Header)))
            .unwrap_or((AccUnit::MPerS2, Found::Heuristic));
        let no_vertical = match (&self.found, &self.first) {
            (Some(_), _) => None,
            (None, Some(_)) if self.units.is_none() => Some(format!(
                "the mean reading's magnitude {:.4} is neither about 1 (g) nor about 9.81 \
                 (m/s^2) in any second: not a gravity reading",
                self.no_gravity.unwrap_or(0.0)
            )),
            (None, None) => Some("the signal is shorter than one second".to_string()),
            (None, Some(f)) => Some(format!(
                "no second of the recording is still (|ω| at most {STILL_MAX_OMEGA} rad/s and \
                 |a| within {:.0} % of g throughout one second); over the first second |ω| \
                 reaches {:.4} rad/s and |a| is up to {:.1} % off g",
                100.0 * STILL_MAX_DEVIATION,
                f.max_omega,
                100.0 * f.max_deviation
            )),
        };
        let s = self.found.or(self.first);
        let vertical = no_vertical
            .is_none()
            .then(|| s.as_ref().map(|s| s.mean.normalize().into()))
            .flatten();
        Accelerometer {
            columns: file
                .cols
                .iter()
                .map(|&i| clock::column(file.names, i))
                .collect(),
            units,
            units_from,
            lines: s.as_ref().map_or([0, 0], |s| s.lines),
            rows: s.as_ref().map_or(0, |s| s.rows),
            start: s.as_ref().map_or(0.0, |s| s.start),
            mean: s.as_ref().map_or([0.0; 3], |s| s.mean.into()),
            carried_deg: s.as_ref().map_or(0.0, |s| s.carried.to_degrees()),
            max_omega: s.as_ref().map_or(0.0, |s| s.max_omega),
            max_deviation: s.as_ref().map_or(0.0, |s| s.max_deviation),
            vertical,
            no_vertical,
        }
    }
}

/// ||a| − g| / g, fraction, for a reading `a` in units `u`.
fn deviation(a: Vector3<f64>, u: AccUnit) -> f64 {
    (a.norm() - u.g()).abs() / u.g()
}

/// The ideal orientation Q_k of the signal, integrated forward as far as asked.
struct Orientation {
    q: [f64; 4],    // (w, x, y, z): Δq_0 ⊗ … ⊗ Δq_{k−1}
    k: usize,       // its sample
    half_step: f64, // Δt/2, s
}

impl Orientation {
    fn new(signal: &Signal) -> Orientation {
        Orientation {
            q: [1.0, 0.0, 0.0, 0.0],
            k: 0,
            half_step: 0.5 * signal.dt(),
        }
    }

    /// Q at sample `k` (not before the last asked), as a rotation from the
    /// sensor's frame at `k` to its frame at the first sample.
    fn at(&mut self, signal: &Signal, k: usize) -> UnitQuaternion<f64> {
        while self.k < k {
            let h = signal.sample(self.k) * self.half_step;
            self.q = quat::mul(self.q, quat::exp_half(h.into()));
            self.k += 1;
        }
        let [w, x, y, z] = self.q;
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
    }
}

/// Which samples turn faster than [`STILL_MAX_OMEGA`], scanned forward once.
#[derive(Default)]
struct Turning {
    scanned: usize,      // samples 0..scanned looked at
    last: Option<usize>, // the last of them that turns
}

impl Turning {
    /// Whether any sample of `from..to` turns (`to` not below the last asked).
    fn any(&mut self, signal: &Signal, from: usize, to: usize) -> bool {
        while self.scanned < to {
            if signal.sample(self.scanned).norm() > STILL_MAX_OMEGA {
                self.last = Some(self.scanned);
            }
            self.scanned += 1;
        }
        self.last.is_some_and(|l| l >= from)
    }
}
