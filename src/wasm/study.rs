//! The study page's studies in workers, with the split the CLI uses:
//! `configure(name, params)` → plan → jobs' runs in any worker → reduce.
//!
//! Every worker builds the plan from the same parameters
//! (`new Study(name, params)`), runs batches of tasks (a job's runs
//! start..end, cut anywhere: a run's numbers depend only on its job's seed
//! and its index), and one worker merges the parts of each job
//! (`RunSet::merge`) and reduces the study to its table — the numbers of
//! `gyrodrift study NAME --params FILE --json` for any number of workers.
//!
//! ```text
//! new Study(name, params)  ─► info(): {jobs: [{runs, samples}], run_steps}
//! study.run([job, start, end, …], progress) ─► {metrics, curves}   (any worker)
//! study.reduce([{tasks, metrics, curves}, …]) ─► {table, csv}       (one worker)
//! columnLabel("rms_mean_deg")                    ─► "RMS mean, °"   (a header in words, main thread)
//! ```

use super::marshal::{from_js, get_f64s, take_samples, to_js, usage, Obj, OrJs, Samples};
use super::simulation::{flat_metrics, metrics_from_flat};
use crate::error::{json_error, ErrorKind};
use crate::signal::{Signal, SignalSource};
use crate::sim::{Prepared, RunSet};
use crate::study::{configure, Configured, JobOutput, Overrides, Plan, SignalSpec};
use js_sys::{Array, Function, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// The header of a study table's column `id` (a CSV identifier, or a
/// nested key `a.b`) in words with its unit: `study::columns::label`.
#[wasm_bindgen(js_name = columnLabel)]
pub fn column_label(id: &str) -> String {
    crate::study::columns::label(id)
}

#[derive(Serialize)]
struct JobInfo {
    runs: u64,      // runs simulated (1 when the job draws nothing at random)
    samples: usize, // N of the job's signal
}

/// A study made ready in a worker: its parameters and plan, the last
/// signal built and the last job prepared (consecutive tasks on one signal
/// or one job reuse them).
#[wasm_bindgen]
pub struct Study {
    study: Box<dyn Configured>,
    plan: Plan,
    jobs: Vec<JobInfo>,
    signal: Option<(usize, Signal)>,
    prepared: Option<(usize, Prepared)>,
}

/// A job's runs start..end.
type Task = (usize, u64, u64);

/// Where a study's parameters may hold a signal whose recording's samples
/// are a Float64Array: its one signal, or a `levels` study's one signal.
const SIGNAL_AT: [&[&str]; 2] = [&["signal"], &["signals", "0"]];

/// A recording's samples taken out of a study's parameters.
struct Recording {
    at: &'static [&'static str], // the signal's path in the parameters (SIGNAL_AT)
    samples: Samples,
}

/// `params` with a recording's Float64Array replaced by `[]`, and the
/// recording; `params` itself and None when its signal holds none.
fn take_recording(params: JsValue) -> Result<(JsValue, Option<Recording>), JsValue> {
    let signals = Reflect::get(&params, &"signals".into()).unwrap_or(JsValue::UNDEFINED);
    let one_signal = !Array::is_array(&signals) || Array::from(&signals).length() == 1;
    let mut params = params;
    for at in SIGNAL_AT
        .into_iter()
        .filter(|at| at.len() == 1 || one_signal)
    {
        let path = [at, &["source", "samples", "omega"][..]].concat();
        let (rest, samples) = take_samples(params, &path)?;
        params = rest;
        if let Some(samples) = samples {
            return Ok((params, Some(Recording { at, samples })));
        }
    }
    Ok((params, None))
}

impl Recording {
    /// The signal at `self.at` in the parameters `json` (read with its
    /// samples left out), with its samples.
    fn spec(self, json: &serde_json::Value) -> Result<SignalSpec, JsValue> {
        let field = self.at.join(".");
        let value = json.pointer(&format!("/{}", self.at.join("/"))).cloned();
        let mut spec: SignalSpec = serde_path_to_error::deserialize(value.unwrap_or_default())
            .map_err(|e| {
                let mut e = json_error(e, ErrorKind::InvalidScenario);
                e.field = Some(
                    e.field
                        .take()
                        .map_or(field.clone(), |f| format!("{field}.{f}")),
                );
                e
            })
            .js()?;
        if let SignalSource::Samples { omega, .. } = &mut spec.source {
            *omega = self.samples;
        }
        Ok(spec)
    }
}

#[wasm_bindgen]
impl Study {
    /// Builds the plan of study `name` (see `crate::study::names`) from
    /// `params` (the fields of the library's `study::NAME::Params`; missing
    /// fields take their defaults). A recording's samples in its signal
    /// (`signal`, or a `levels` study's one signal `signals[0]`, at
    /// `source.samples.omega`) may be one Float64Array, x, y, z per sample
    /// in rad/s, as the page holds a recording.
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str, params: JsValue) -> Result<Study, JsValue> {
        let (params, recording) = take_recording(params)?;
        let json: serde_json::Value = from_js(params, "study parameters", true)?;
        // The recording is the study's signal as the CLI's `--signal` gives it.
        let overrides = Overrides {
            signal: recording.map(|r| r.spec(&json)).transpose()?,
            ..Overrides::default()
        };
        let study = configure(name, Some(json), &overrides).js()?;
        let plan = study.plan().js()?;
        let lens = plan
            .signals
            .iter()
            .map(|s| s.build().map(|s| s.len()))
            .collect::<crate::Result<Vec<usize>>>()
            .js()?;
        let jobs = plan
            .jobs
            .iter()
            .map(|j| JobInfo {
                runs: j.effective_runs(),
                samples: lens[j.signal],
            })
            .collect();
        Ok(Study {
            study,
            plan,
            jobs,
            signal: None,
            prepared: None,
        })
    }

    /// `{jobs: [{runs, samples}], run_steps}`: each job's runs and samples
    /// in plan order, and the run-steps of the whole study (Plan::run_steps).
    pub fn info(&self) -> Result<JsValue, JsValue> {
        #[derive(Serialize)]
        struct Info<'a> {
            jobs: &'a [JobInfo],
            run_steps: u64,
        }
        let run_steps = self.jobs.iter().map(|j| j.runs * j.samples as u64).sum();
        to_js(&Info {
            jobs: &self.jobs,
            run_steps,
        })
    }

    /// Simulates `tasks` (flat: job, start, end per task; runs start..end of
    /// that job) one after another; calls `progress(run_steps_done)` after
    /// each few blocks of samples when given. Returns `{metrics, curves}`: (rms,
    /// final, max) in rad and θ at the curve point per run, task order.
    pub fn run(&mut self, tasks: &[f64], progress: Option<Function>) -> Result<JsValue, JsValue> {
        let (mut metrics, mut curves) = (Vec::new(), Vec::new());
        let mut steps = 0u64;
        for (job, a, b) in self.tasks(tasks)? {
            let p = self.prepared(job)?;
            let n = p.samples() as u64;
            let set = p.simulate(a..b, &mut |done| {
                if let Some(f) = &progress {
                    let _ = f.call1(&JsValue::NULL, &JsValue::from_f64((steps + done) as f64));
                }
            });
            steps += (b - a) * n;
            metrics.extend(flat_metrics(&set.metrics));
            curves.extend_from_slice(&set.curves);
        }
        Ok(Obj::new()
            .f64s("metrics", &metrics)?
            .f64s("curves", &curves)?
            .done())
    }

    /// Merges the parts (`[{tasks, metrics, curves}]`, as given to and
    /// returned by [`Study::run`], any order) into one JobOutput per job and
    /// reduces the study: `{table, csv}` — the CLI's `--json` table and
    /// `--csv` rows.
    pub fn reduce(&self, parts: Array) -> Result<JsValue, JsValue> {
        let mut sets: Vec<Vec<RunSet>> = vec![Vec::new(); self.plan.jobs.len()];
        for (i, part) in parts.iter().enumerate() {
            for (job, set) in self.part_sets(i, &part)? {
                sets[job].push(set);
            }
        }
        let outputs = sets
            .into_iter()
            .enumerate()
            .map(|(job, parts)| self.job_output(job, parts))
            .collect::<Result<Vec<JobOutput>, JsValue>>()?;
        let r = self.study.reduce(&self.plan, &outputs).js()?;
        Ok(Obj::new()
            .set("table", to_js(&r.table)?)?
            .set("csv", r.csv)?
            .done())
    }
}

impl Study {
    /// Job `job` prepared (one curve point, as `study::run_job`), reusing
    /// the last job's and the last signal's work.
    fn prepared(&mut self, job: usize) -> Result<&Prepared, JsValue> {
        if self.prepared.as_ref().map(|p| p.0) != Some(job) {
            self.prepared = None;
            let j = &self.plan.jobs[job];
            // jobs on one signal (mounting: all of them) build it once
            if self.signal.as_ref().map(|s| s.0) != Some(j.signal) {
                self.signal = None;
                self.signal = Some((j.signal, self.plan.signals[j.signal].build().js()?));
            }
            let signal = &self.signal.as_ref().expect("built above").1;
            let p = Prepared::new(signal, &j.noise, j.seed, 1).js()?;
            self.prepared = Some((job, p));
        }
        Ok(&self.prepared.as_ref().expect("prepared above").1)
    }

    /// The run sets of part `i`, each with its job.
    fn part_sets(&self, i: usize, part: &JsValue) -> Result<Vec<(usize, RunSet)>, JsValue> {
        let what = format!("part {i}");
        let tasks = self.tasks(&get_f64s(part, "tasks", &what)?)?;
        let m = get_f64s(part, "metrics", &what)?;
        let c = get_f64s(part, "curves", &what)?;
        let runs: u64 = tasks.iter().map(|t| t.2 - t.1).sum();
        if m.len() as u64 != 3 * runs || c.len() as u64 != runs {
            return Err(usage(format!(
                "part {i}: {runs} runs need {} metrics and {runs} curve values, got {} and {}",
                3 * runs,
                m.len(),
                c.len()
            )));
        }
        let mut at = 0usize;
        let mut out = Vec::with_capacity(tasks.len());
        for (job, a, b) in tasks {
            let k = (b - a) as usize;
            let set = RunSet {
                first_run: a,
                metrics: metrics_from_flat(&m[3 * at..3 * (at + k)]),
                curve_len: 1,
                curves: c[at..at + k].to_vec(),
                split: None,
            };
            out.push((job, set));
            at += k;
        }
        Ok(out)
    }

    /// The output of job `job` from its parts, which must cover its runs.
    fn job_output(&self, job: usize, parts: Vec<RunSet>) -> Result<JobOutput, JsValue> {
        let set = RunSet::merge(parts)
            .map_err(|e| e.context(format!("job {job}")))
            .js()?;
        let want = self.jobs[job].runs;
        if set.first_run != 0 || set.len() as u64 != want {
            return Err(usage(format!(
                "job {job}: parts cover runs {}..{}, expected 0..{want}",
                set.first_run,
                set.first_run + set.len() as u64
            )));
        }
        Ok(JobOutput::from_runs(&set))
    }

    /// Checks flat (job, start, end) triples against the plan.
    fn tasks(&self, flat: &[f64]) -> Result<Vec<Task>, JsValue> {
        if !flat.len().is_multiple_of(3) {
            return Err(usage(format!(
                "tasks: {} numbers is not a list of (job, start, end) triples",
                flat.len()
            )));
        }
        flat.chunks_exact(3)
            .enumerate()
            .map(|(i, t)| self.task(i, t))
            .collect()
    }

    fn task(&self, i: usize, t: &[f64]) -> Result<Task, JsValue> {
        let whole = t.iter().all(|v| *v >= 0.0 && v.fract() == 0.0);
        let job = t[0] as usize;
        let runs = self.jobs.get(job).map_or(0, |j| j.runs);
        if !whole || job >= self.jobs.len() || t[1] > t[2] || t[2] as u64 > runs {
            return Err(usage(format!(
                "task {i}: job {} runs {}..{} is not within the plan ({} jobs; this job has \
                 runs 0..{runs})",
                t[0],
                t[1],
                t[2],
                self.jobs.len()
            )));
        }
        Ok((job, t[1] as u64, t[2] as u64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{magnitude, names, rows_csv, run_job, Study as _};
    use wasm_bindgen_test::*;

    fn msg(e: JsValue) -> String {
        js_sys::Error::from(e).message().as_string().unwrap()
    }

    fn study_js(study: &Study, tasks: &[(usize, u64, u64)]) -> JsValue {
        let mut st = Study::new(study.study.name(), to_js(&study.study.params()).unwrap()).unwrap();
        run_js(&mut st, tasks)
    }

    /// `tasks` run in `st`, as a part for `reduce` (its tasks beside it).
    fn run_js(st: &mut Study, tasks: &[(usize, u64, u64)]) -> JsValue {
        let flat: Vec<f64> = tasks
            .iter()
            .flat_map(|t| [t.0 as f64, t.1 as f64, t.2 as f64])
            .collect();
        let r = st.run(&flat, None).unwrap();
        js_sys::Reflect::set(
            &r,
            &"tasks".into(),
            &js_sys::Float64Array::from(&flat[..]).into(),
        )
        .unwrap();
        r
    }

    /// A study run as the page does — the plan built from the params in each
    /// "worker" (two Study instances), jobs cut into ranges in a different
    /// way per worker (at no multiple of the kernel's lane count), parts
    /// merged out of order — gives the library's table from `run_job` per
    /// job (what `run_plan` does natively, for any thread count), row for
    /// row, and the CLI's CSV.
    #[wasm_bindgen_test]
    fn study_split_over_workers_equals_run_job_per_job() {
        let p = magnitude::Params {
            magnitudes: vec![0.0, 0.7, 2.0],
            betas_deg: vec![30.0, 90.0],
            duration: 2.0,
            fs: 64.0,
            runs: 37,
            seed: 5,
            ..Default::default()
        };
        let params = to_js(&p).unwrap();
        let a = Study::new("magnitude", params.clone()).unwrap();
        let b = Study::new("magnitude", params).unwrap();
        // rb (2 β) and sf are deterministic: 1 run; wn and bi: 37.
        let runs: Vec<u64> = a.jobs.iter().map(|j| j.runs).collect();
        assert_eq!(runs, [vec![1; 9], vec![37; 6]].concat());
        let (mut ta, mut tb) = (vec![], vec![]);
        for (j, &n) in runs.iter().enumerate() {
            if n == 1 {
                if j % 2 == 0 {
                    ta.push((j, 0, 1))
                } else {
                    tb.push((j, 0, 1))
                }
            } else {
                let cut = (7 * (1 + j % 2)) as u64; // 7 or 14
                ta.push((j, cut, n));
                tb.push((j, 0, 3));
                tb.push((j, 3, cut));
            }
        }
        let parts = Array::new();
        parts.push(&study_js(&b, &tb));
        parts.push(&study_js(&a, &ta));
        let got = a.reduce(parts).unwrap();
        let table: magnitude::Table =
            serde_wasm_bindgen::from_value(js_sys::Reflect::get(&got, &"table".into()).unwrap())
                .unwrap();
        let plan = magnitude::Magnitude::plan(&p).unwrap();
        let outs: Vec<_> = plan
            .jobs
            .iter()
            .map(|j| run_job(&plan, j).unwrap())
            .collect();
        let want = magnitude::Magnitude::reduce(&p, &plan, &outs).unwrap();
        assert_eq!(table, want);
        let csv = js_sys::Reflect::get(&got, &"csv".into())
            .unwrap()
            .as_string()
            .unwrap();
        assert_eq!(csv, rows_csv(&want.rows).unwrap());
        assert_eq!(csv.lines().count(), 1 + want.rows.len());
    }

    /// The CSV of study `name` run in one piece from `params`.
    fn csv_of(name: &str, params: JsValue) -> String {
        let mut st = Study::new(name, params).unwrap();
        let tasks: Vec<(usize, u64, u64)> = st
            .jobs
            .iter()
            .enumerate()
            .map(|(j, job)| (j, 0, job.runs))
            .collect();
        let part = run_js(&mut st, &tasks);
        let got = st.reduce(Array::of1(&part)).unwrap();
        js_sys::Reflect::get(&got, &"csv".into())
            .unwrap()
            .as_string()
            .unwrap()
    }

    /// A recording's samples as one Float64Array (x, y, z per sample, as
    /// the page holds them) give the study the rows give, the same CSV to
    /// the bit, for a study's `signal` and for `levels`' one `signals[0]`;
    /// the caller's array is kept; a length that is no whole number of
    /// samples is an error at its field.
    #[wasm_bindgen_test]
    fn a_recording_as_one_array_gives_the_rows_study() {
        let omega: Vec<[f64; 3]> = (0..400)
            .map(|k| [0.2, (k as f64 * 0.03).sin(), -0.05])
            .collect();
        let flat: Vec<f64> = omega.iter().flatten().copied().collect();
        let spec =
            serde_json::json!({"name": "rec", "source": {"samples": {"fs": 50, "omega": omega}}});
        let cases = [
            (
                "budget",
                serde_json::json!({"signal": spec, "runs": 5, "seed": 2}),
                "signal",
            ),
            (
                "levels",
                serde_json::json!({"signals": [spec], "runs": 3}),
                "signals.0",
            ),
        ];
        for (name, params, at) in cases {
            let with_flat = |values: &js_sys::Float64Array| {
                let v = to_js(&params).unwrap();
                let mut holder = v.clone();
                for key in at.split('.').chain(["source", "samples"]) {
                    holder = Reflect::get(&holder, &key.into()).unwrap();
                }
                Reflect::set(&holder, &"omega".into(), values).unwrap();
                (v, holder)
            };
            let (v, holder) = with_flat(&js_sys::Float64Array::from(&flat[..]));
            let want = csv_of(name, to_js(&params).unwrap());
            assert!(want.lines().count() > 1, "{name}: {want}");
            assert_eq!(csv_of(name, v), want, "{name}");
            let kept = Reflect::get(&holder, &"omega".into()).unwrap();
            assert_eq!(
                js_sys::Float64Array::from(kept).length(),
                1200,
                "{name}: the caller's array"
            );
            let (bad, _) = with_flat(&js_sys::Float64Array::new_with_length(1201));
            let e = Study::new(name, bad).err().unwrap();
            let field = Reflect::get(&e, &"field".into()).unwrap().as_string();
            assert_eq!(field, Some(format!("{at}.source.samples.omega")), "{name}");
            assert!(msg(e).contains("1201 values"), "{name}");
        }
    }

    /// Every study name builds from empty parameters (the library's
    /// defaults) with the plan's size; bad names, zero runs, tasks outside
    /// the plan and parts that leave runs out are errors naming what is wrong.
    #[wasm_bindgen_test]
    fn study_plans_and_bad_input() {
        for (name, _) in names() {
            let st = Study::new(name, JsValue::NULL).unwrap();
            let plan = st.study.plan().unwrap();
            assert_eq!(st.jobs.len(), plan.jobs.len(), "{name}");
            #[derive(serde::Deserialize)]
            struct Info {
                run_steps: u64,
            }
            let info: Info = serde_wasm_bindgen::from_value(st.info().unwrap()).unwrap();
            assert_eq!(info.run_steps, plan.run_steps().unwrap(), "{name}");
        }
        assert!(msg(Study::new("spheres", JsValue::NULL).err().unwrap())
            .contains("expected one of levels, sphere"));
        let zero = js_sys::JSON::parse(r#"{"runs": 0}"#).unwrap();
        assert!(msg(Study::new("budget", zero).err().unwrap()).contains("`runs`"));
        let bad = js_sys::JSON::parse(r#"{"magnitudes": [1, -2]}"#).unwrap();
        assert!(msg(Study::new("magnitude", bad).err().unwrap()).contains("magnitudes[1]"));
        let small = js_sys::JSON::parse(r#"{"runs": 8, "signal": {"name": "c", "source": {"constant": {"omega": [0, 0, 1]}}, "duration": 1, "fs": 32}}"#).unwrap();
        let mut st = Study::new("budget", small).unwrap();
        assert!(
            msg(st.run(&[0.0, 0.0, 9.0], None).err().unwrap()).contains("task 0: job 0 runs 0..9")
        );
        assert!(msg(st.run(&[5.0, 0.0, 1.0], None).err().unwrap()).contains("5 jobs"));
        // Every job but the last simulated: the reduction names the job left out.
        let tasks: Vec<(usize, u64, u64)> = (0..4).map(|j| (j, 0, st.jobs[j].runs)).collect();
        let parts = Array::new();
        parts.push(&study_js(&st, &tasks));
        assert!(msg(st.reduce(parts).err().unwrap()).contains("job 4"));
    }
}
