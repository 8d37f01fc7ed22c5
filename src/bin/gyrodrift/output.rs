//! Human tables and JSON documents for CLI results.

use gyrodrift::answer::{self, Crossings, Headline};
use gyrodrift::noise::{BiasInstability, NoiseModel, ResidualBias};
use gyrodrift::scenario::Part;
use gyrodrift::sim::{Stats, Summary};
use gyrodrift::Scenario;
use serde_json::{json, Value};

fn vec3(v: &[f64; 3]) -> String {
    if v[0] == v[1] && v[1] == v[2] {
        format!("{}", v[0])
    } else {
        format!("({}, {}, {})", v[0], v[1], v[2])
    }
}

/// One line per error type in the model, with units.
pub fn describe_noise(n: &NoiseModel) -> Vec<String> {
    let mut out = Vec::new();
    match &n.residual_bias {
        Some(ResidualBias::Fixed(b)) => out.push(format!(
            "residual bias b = ({}, {}, {}) rad/s, |b| = {:.6} rad/s",
            b.x,
            b.y,
            b.z,
            b.norm()
        )),
        Some(ResidualBias::Drawn { per_run_sigma }) => out.push(format!(
            "residual bias drawn per run, σ = {} rad/s per axis",
            vec3(&per_run_sigma.0)
        )),
        None => {}
    }
    if let Some(s) = &n.scale_factor {
        out.push(format!("scale factor s = {} (fraction)", vec3(&s.0)));
    }
    if let Some(s) = &n.white_noise {
        out.push(format!("white noise σ = {} rad/s per sample", vec3(&s.0)));
    }
    match &n.bias_instability {
        Some(BiasInstability::RandomWalk { step }) => out.push(format!(
            "bias instability: random walk, step σ = {} rad/s per sample",
            vec3(&step.0)
        )),
        Some(BiasInstability::RateRandomWalk { k }) => out.push(format!(
            "bias instability: rate random walk K = {} rad/s/√s",
            vec3(&k.0)
        )),
        Some(BiasInstability::GaussMarkov { sigma, tau }) => out.push(format!(
            "bias instability: Gauss–Markov σ_B = {} rad/s, τ = {tau} s",
            vec3(&sigma.0)
        )),
        None => {}
    }
    if let Some(m) = &n.misalignment {
        out.push(format!("misalignment M = {m:?} (rows: sensor axes)"));
    }
    if let Some(f) = &n.full_scale {
        out.push(format!("saturation at full scale ±{} rad/s", vec3(&f.0)));
    }
    if let Some(q) = &n.resolution {
        out.push(format!(
            "quantisation, resolution {} rad/s per LSB",
            vec3(&q.0)
        ));
    }
    if out.is_empty() {
        out.push("no error".into());
    }
    out
}

/// The lines above a table: signal, duration, rate, runs, seed, noise.
pub fn header(sc: &Scenario) -> String {
    let mut s = format!("signal: {}\n", sc.signal.describe());
    if let (Ok(sig), true) = (sc.build_signal(), true) {
        s += &format!(
            "        {} s at {} Hz ({} samples), mean |ω| = {:.4} rad/s\n",
            sig.duration(),
            sig.fs(),
            sig.len(),
            sig.mean_magnitude()
        );
    }
    let model = sc
        .build_signal()
        .and_then(|sig| sc.noise_model(sig.fs()))
        .unwrap_or_default();
    let simulated = model.effective_runs(sc.runs);
    s += &format!(
        "runs:   {} requested ({simulated} simulated), seed {}\n",
        sc.runs, sc.seed
    );
    for (i, line) in describe_noise(&model).iter().enumerate() {
        s += &format!("{}{line}\n", if i == 0 { "noise:  " } else { "        " });
    }
    s
}

fn row(name: &str, st: &Stats) -> String {
    format!(
        "{name:<10} {:>11.5} {:>11.5} {:>11.5} {:>11.5} {:>11.5} {:>11.5} {:>11.5}\n",
        st.mean, st.sd, st.min, st.p5, st.p50, st.p95, st.max
    )
}

/// A table of the three metrics, degrees.
pub fn table(s: &Summary) -> String {
    let mut t = format!(
        "orientation error over {} run(s), degrees\n{:<10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}\n",
        s.runs, "metric", "mean", "SD", "min", "p5", "p50", "p95", "max"
    );
    t += &row("RMS θ", &s.rms_deg);
    t += &row("final θ", &s.final_deg);
    t += &row("max θ", &s.max_deg);
    for (what, part) in [
        (
            "tilt (between the true and the estimated vertical)",
            &s.tilt,
        ),
        ("heading (about the vertical)", &s.heading),
    ] {
        if let Some(p) = part {
            t += &format!("{what}, degrees\n");
            t += &row("RMS", &p.rms_deg);
            t += &row("final", &p.final_deg);
            t += &row("max", &p.max_deg);
        }
    }
    t
}

/// A run's results, as the CLI prints and writes them: the scenario, its
/// parts (with `--breakdown` each type alone, the measurement stage alone
/// and combined, else one combined part) and the threshold asked for.
pub struct Results<'a> {
    /// The scenario as given.
    pub scenario: &'a Scenario,
    /// (part, the part's scenario, its summary).
    pub parts: &'a [(Part, Scenario, Summary)],
    /// `--threshold-deg`, degrees.
    pub threshold_deg: Option<f64>,
}

impl Results<'_> {
    fn headline(&self) -> Option<Headline> {
        let refs: Vec<(Part, &Summary)> = self.parts.iter().map(|(k, _, s)| (*k, s)).collect();
        let (_, whole, s) = self.parts.last()?;
        let model = whole
            .noise_model(s.fs)
            .expect("the run resolved this noise at this rate");
        answer::headline(&refs, &model.measurement_stage_names())
    }

    fn crossings(&self, s: &Summary) -> Option<Crossings> {
        self.threshold_deg
            .map(|t| answer::crossings(&s.curve, t).expect("checked by the caller"))
    }

    /// One part's summary (degrees) as JSON, with its noise model and its crossings.
    fn summary_value(&self, sc: &Scenario, s: &Summary, curve: bool) -> Value {
        let mut v = serde_json::to_value(s).expect("summary serialises");
        let obj = v.as_object_mut().expect("object");
        if !curve {
            obj.remove("curve");
            for part in ["tilt", "heading"] {
                if let Some(p) = obj.get_mut(part).and_then(Value::as_object_mut) {
                    p.remove("curve");
                }
            }
        }
        if let Ok(model) = sc.build_signal().and_then(|sig| sc.noise_model(sig.fs())) {
            obj.insert("noise".into(), serde_json::to_value(&model).expect("noise"));
        }
        if let Some(c) = self.crossings(s) {
            obj.insert(
                "threshold".into(),
                serde_json::to_value(c).expect("crossings"),
            );
        }
        v
    }

    /// One JSON object: the only part's summary (degrees), the scenario it
    /// came from and the headline.
    pub fn summary_json(&self, curve: bool) -> String {
        serde_json::to_string_pretty(&self.summary_doc(curve)).expect("json")
    }

    /// The document [`Results::summary_json`] prints, as a JSON value.
    pub fn summary_doc(&self, curve: bool) -> Value {
        let (_, part, s) = &self.parts[0];
        let mut v = self.summary_value(part, s, curve);
        let obj = v.as_object_mut().expect("object");
        obj.insert(
            "scenario".into(),
            serde_json::to_value(self.scenario).expect("scenario"),
        );
        obj.insert("headline".into(), json!(self.headline()));
        v
    }

    /// `{scenario, headline, parts: {rb: summary, …, ms: summary, combined: summary}}`;
    /// each part carries its own noise model.
    pub fn breakdown_json(&self, curve: bool) -> String {
        let mut map = serde_json::Map::new();
        for (k, part, s) in self.parts {
            map.insert(k.code().into(), self.summary_value(part, s, curve));
        }
        let v = json!({ "scenario": self.scenario, "headline": self.headline(), "parts": map });
        serde_json::to_string_pretty(&v).expect("json")
    }

    /// The header, the headline, then each part's table with its threshold
    /// crossings and warnings.
    pub fn text(&self) -> String {
        let mut out = header(self.scenario);
        if let Some(h) = self.headline() {
            out += &format!("\n{}\n", h.text);
        }
        for (kind, _, s) in self.parts {
            if self.parts.len() > 1 {
                out += &format!("\n{}\n", kind.name());
            } else {
                out += "\n";
            }
            out += &table(s);
            if let Some(c) = self.crossings(s) {
                out += &crossing_line(&c);
            }
            for w in &s.warnings {
                out += &format!("warning: {w}\n");
            }
        }
        out
    }
}

/// "θ first reaches 5°: mean at 12.3 s, median at 11.9 s, p95 not within the duration".
fn crossing_line(c: &Crossings) -> String {
    let at = |t: Option<f64>| {
        t.map_or("not within the duration".to_string(), |t| {
            format!("at {t:.6} s")
        })
    };
    format!(
        "θ first reaches {}°: mean {}, median {}, p95 {}\n",
        c.threshold_deg,
        at(c.mean_s),
        at(c.median_s),
        at(c.p95_s)
    )
}
