//! Arguments shared by the subcommands: the Monte Carlo options
//! ([`RunArgs`], flattened into `simulate`, `require`, `compare` and
//! `study`), a device preset as the noise ([`device_input`]), value parsers
//! for vectors `X,Y,Z` and pairs `A,B`, and the flag that answers an
//! import error ([`flag_hint`]).

/// How many runs, from which seed, on how many threads.
#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// Monte Carlo runs of the stochastic error types [default: 500; 1 when nothing is random].
    #[arg(long, value_name = "N")]
    pub runs: Option<u64>,
    /// Seed of the random streams [default: 1].
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Worker threads (0 = one per core). Results do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
}

impl RunArgs {
    /// Sets the scenario's runs and seed where they were given (the
    /// scenario's own values stand otherwise).
    pub fn apply(&self, sc: &mut gyrodrift::Scenario) {
        if let Some(r) = self.runs {
            sc.runs = r;
        }
        if let Some(s) = self.seed {
            sc.seed = s;
        }
    }
}

/// The calibration a device preset gets: a bias capture at rest unless
/// `--uncalibrated` keeps the datasheet's zero-rate offset as is.
pub fn calibration(uncalibrated: bool) -> gyrodrift::noise::presets::Calibration {
    use gyrodrift::noise::presets::Calibration;
    if uncalibrated {
        Calibration::Uncalibrated
    } else {
        Calibration::BiasCapture
    }
}

/// A device preset as a scenario's noise, as `--device NAME` means it in
/// every subcommand (the name checked against the presets first).
pub fn device_input(name: &str, uncalibrated: bool) -> anyhow::Result<gyrodrift::NoiseInput> {
    gyrodrift::noise::presets::get(name)?;
    Ok(gyrodrift::NoiseInput::Device {
        device: name.to_string(),
        spec: None,
        calibration: calibration(uncalibrated),
    })
}

/// Parses `X,Y,Z` (three numbers) or a single number (the same on every axis).
pub fn per_axis(s: &str) -> Result<[f64; 3], String> {
    let v = numbers(s)?;
    match v.len() {
        1 => Ok([v[0]; 3]),
        3 => Ok([v[0], v[1], v[2]]),
        n => Err(format!("expected one number or three (X,Y,Z), got {n}")),
    }
}

/// Parses `X,Y,Z` (exactly three numbers).
pub fn vector3(s: &str) -> Result<[f64; 3], String> {
    let v = numbers(s)?;
    match v.len() {
        3 => Ok([v[0], v[1], v[2]]),
        n => Err(format!("expected three numbers X,Y,Z, got {n}")),
    }
}

/// Parses `A,B` (exactly two numbers).
pub fn pair(s: &str) -> Result<[f64; 2], String> {
    let v = numbers(s)?;
    match v.len() {
        2 => Ok([v[0], v[1]]),
        n => Err(format!("expected two numbers A,B, got {n}")),
    }
}

fn numbers(s: &str) -> Result<Vec<f64>, String> {
    s.split(',')
        .enumerate()
        .map(|(i, t)| {
            let t = t.trim();
            let v: f64 = t
                .parse()
                .map_err(|_| format!("item {} `{t}` is not a number", i + 1))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("item {} `{t}` is not finite", i + 1))
            }
        })
        .collect()
}

/// Parses gyro columns `A,B,C`: names or 1-based numbers.
pub fn gyro_cols(s: &str) -> Result<[gyrodrift::signal::import::ColumnRef; 3], String> {
    use gyrodrift::signal::import::ColumnRef;
    let v: Vec<ColumnRef> = s.split(',').map(str::parse).collect::<Result<_, _>>()?;
    v.try_into()
        .map_err(|v: Vec<ColumnRef>| format!("expected three columns A,B,C, got {}", v.len()))
}

/// The flag that gives the import option an error's `field` names.
fn import_flag(field: &str) -> Option<&'static str> {
    Some(match field {
        "fs" => "--fs HZ",
        "sensor" => "--sensor NAME",
        "gyro_cols" => "--gyro-cols A,B,C",
        "units" => "--units UNIT",
        "segment" => "--segment N",
        _ => return None,
    })
}

/// An import error with the flag that would answer it after its message
/// (`…; give fs (--fs HZ)`): the core's messages name the import options
/// as words, the command line names them as flags.
pub fn flag_hint(mut e: gyrodrift::Error) -> anyhow::Error {
    if let Some(flag) = e.field.as_deref().and_then(import_flag) {
        e.message = format!("{} ({flag})", e.message);
    }
    e.into()
}
