// The worker pool: `size` module workers, each instantiating the wasm module
// once from one compiled WebAssembly.Module. A scenario's parts (each error
// type alone, then combined — Scenario::breakdown) are cut into ranges of
// runs; idle workers take the next range; each part's partial results are
// merged and summarised by the core (RunSet::merge + Summary::from_runs),
// so the numbers equal the CLI's for any number of workers.
//
// Cancel = terminate every worker (immediate), then the pool restarts
// lazily. A worker whose instance trapped (Rust panic) is replaced.

// Runs the kernel integrates side by side (gyrodrift::sim::LANES). Ranges
// start at multiples of it, as the CLI's chunks (sim::parallel::CHUNK = 16)
// do, so every run shares its SIMD group with the same runs as in the CLI:
// the kernel picks its series tier per group, and the tiers may round one
// ulp apart.
const LANES = 4;

let compiled = null;
/** The compiled wasm module (fetched and compiled once per page). */
export function wasmModule() {
  if (!compiled) {
    compiled = WebAssembly.compileStreaming(fetch(new URL('../pkg/gyrodrift_bg.wasm', import.meta.url)));
  }
  return compiled;
}

class Member {
  constructor(module) {
    this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    this.pending = new Map();
    this.next = 1;
    this.dead = false;
    this.worker.onmessage = (e) => this.receive(e.data);
    this.worker.onerror = (e) => {
      e.preventDefault();
      this.fail(`worker failed: ${e.message || 'script error'}`);
    };
    this.ready = this.request({ op: 'init', module });
  }

  receive(m) {
    const p = this.pending.get(m.id);
    if (!p) return;
    if ('progress' in m) {
      if (p.onProgress) p.onProgress(m.progress);
      return;
    }
    this.pending.delete(m.id);
    if ('error' in m) {
      if (m.fatal) this.dead = true;
      p.reject(new Error(m.error));
    } else p.resolve(m.result);
  }

  fail(message) {
    this.dead = true;
    for (const p of this.pending.values()) p.reject(new Error(message));
    this.pending.clear();
  }

  request(msg, transfer = [], onProgress = null) {
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      this.worker.postMessage({ ...msg, id }, transfer);
    });
  }

  terminate(reason) {
    this.worker.terminate();
    this.fail(reason);
  }
}

export class Pool {
  /** @param {number} size number of workers (≥ 1) */
  constructor(size) {
    this.size = Math.max(1, Math.floor(size));
    this.members = [];
    this.generation = 0;
    this.runs = 0;
  }

  async members_() {
    const module = await wasmModule();
    for (const m of this.members) if (m.dead) m.worker.terminate();
    this.members = this.members.filter((m) => !m.dead);
    while (this.members.length < this.size) this.members.push(new Member(module));
    await Promise.all(this.members.map((m) => m.ready));
    return this.members;
  }

  /** One request on the first worker (plan, preview). */
  async one(msg) {
    const [m] = await this.members_();
    return m.request(msg);
  }

  /** Stops all work now; pending requests reject with `reason`. */
  cancel(reason = 'cancelled') {
    this.generation++;
    for (const m of this.members) m.terminate(reason);
    this.members = [];
  }

  /** Deliberately panics in a worker (tests of the error path). */
  async panic(message) {
    return this.one({ op: 'panic', message });
  }

  /**
   * Simulates every part of `plan` (from the 'plan' request).
   * @param scenario the scenario object
   * @param plan {samples, parts: [{kind, runs}]}
   * @param onProgress (runStepsDone, runStepsTotal) → void
   * @returns summaries, one per part, in plan order
   */
  async run(scenario, plan, onProgress) {
    const members = await this.members_();
    const generation = this.generation;
    const key = `${generation}:${++this.runs}`;
    const n = members.length;
    // The scenario goes to each worker once (a recording can be large).
    await Promise.all(members.map((m) => m.request({ op: 'load', key, scenario })));
    // Ranges: about 3 per worker per part (load balance), multiples of LANES runs.
    const tasks = [];
    plan.parts.forEach((part, index) => {
      const chunk = Math.max(LANES, Math.ceil(part.runs / (3 * n) / LANES) * LANES);
      for (let a = 0; a < part.runs; a += chunk) tasks.push({ part: index, start: a, end: Math.min(part.runs, a + chunk) });
    });
    const total = plan.parts.reduce((s, p) => s + p.runs, 0) * plan.samples;
    const running = new Map(); // task → runs done so far
    let finished = 0;
    const report = () => {
      let d = finished;
      for (const v of running.values()) d += v;
      onProgress(d * plan.samples, total);
    };
    const partials = plan.parts.map(() => []);
    let nextTask = 0;
    const loop = async (member) => {
      while (nextTask < tasks.length) {
        const t = tasks[nextTask++];
        running.set(t, 0);
        const r = await member.request({ op: 'simulate', key, part: t.part, start: t.start, end: t.end }, [], (done) => {
          running.set(t, done);
          report();
        });
        if (generation !== this.generation) throw new Error('cancelled');
        running.delete(t);
        finished += t.end - t.start;
        partials[t.part].push(r);
        report();
      }
    };
    await Promise.all(members.map(loop));
    // Summaries, one part per worker at a time.
    const summaries = new Array(plan.parts.length);
    let nextPart = 0;
    const summarize = async (member) => {
      while (nextPart < plan.parts.length) {
        const i = nextPart++;
        const transfer = partials[i].flatMap((p) => [p.metrics.buffer, p.curves.buffer]);
        summaries[i] = await member.request({ op: 'summarize', key, part: i, partials: partials[i] }, transfer);
      }
    };
    await Promise.all(members.map(summarize));
    if (generation !== this.generation) throw new Error('cancelled');
    return summaries;
  }
}

/**
 * Runs study `name` with `params` (the library's study::NAME::Params) on the
 * pool: every worker builds the plan ('studyLoad'); jobs are cut into tasks
 * (a job whole when it has few runs, else ranges of runs starting at
 * multiples of LANES, as the CLI's chunks); consecutive tasks are batched
 * to about 1/(4·workers) of the run-steps so small jobs (a sphere's
 * directions) do not cost a message each; idle workers take the next
 * batch; one worker merges and reduces ('studyReduce'). Numbers do not
 * depend on the number of workers.
 * @param onProgress (runStepsDone, runStepsTotal, jobsDone, jobsTotal) → void
 * @returns {table, csv, jobs, run_steps, reduce_ms (the merge and reduction in a worker, ms)}
 */
Pool.prototype.runStudy = async function runStudy(name, params, onProgress) {
  const members = await this.members_();
  const generation = this.generation;
  const key = `study ${generation}:${++this.runs}`;
  const infos = await Promise.all(members.map((m) => m.request({ op: 'studyLoad', key, name, params })));
  const { jobs, run_steps: total } = infos[0];
  const n = members.length;
  const tasks = [];
  jobs.forEach((job, index) => {
    const chunk = job.runs <= 4 * LANES ? job.runs : Math.max(LANES, Math.ceil(job.runs / (3 * n) / LANES) * LANES);
    for (let a = 0; a < job.runs; a += chunk) tasks.push({ job: index, start: a, end: Math.min(job.runs, a + chunk), steps: (Math.min(job.runs, a + chunk) - a) * job.samples });
  });
  const target = Math.max(1, total / (4 * n));
  const batches = [];
  let cur = null;
  for (const t of tasks) {
    if (!cur || cur.steps >= target) batches.push((cur = { tasks: [], steps: 0 }));
    cur.tasks.push(t);
    cur.steps += t.steps;
  }
  const running = new Map(); // batch → run-steps done so far
  let finished = 0;
  let jobsDone = 0;
  const remaining = jobs.map((j) => j.runs); // runs still to come per job
  const report = () => {
    let d = finished;
    for (const v of running.values()) d += v;
    onProgress(d, total, jobsDone, jobs.length);
  };
  const parts = [];
  let next = 0;
  const loop = async (member) => {
    while (next < batches.length) {
      const b = batches[next++];
      running.set(b, 0);
      const flat = new Float64Array(b.tasks.flatMap((t) => [t.job, t.start, t.end]));
      const r = await member.request({ op: 'studyRun', key, tasks: flat }, [], (done) => {
        running.set(b, done);
        report();
      });
      if (generation !== this.generation) throw new Error('cancelled');
      running.delete(b);
      finished += b.steps;
      for (const t of b.tasks) if ((remaining[t.job] -= t.end - t.start) === 0) jobsDone++;
      parts.push({ tasks: new Float64Array(b.tasks.flatMap((t) => [t.job, t.start, t.end])), metrics: r.metrics, curves: r.curves });
      report();
    }
  };
  await Promise.all(members.map(loop));
  const transfer = parts.flatMap((p) => [p.tasks.buffer, p.metrics.buffer, p.curves.buffer]);
  const t0 = performance.now();
  const out = await members[0].request({ op: 'studyReduce', key, parts }, transfer);
  if (generation !== this.generation) throw new Error('cancelled');
  return { ...out, jobs, run_steps: total, reduce_ms: performance.now() - t0 };
};

/** Default pool size: one worker per logical core, capped. */
export function defaultWorkers() {
  return Math.max(1, Math.min(navigator.hardwareConcurrency || 2, 16));
}
