// @ts-check
// The worker pool: `size` module workers, each instantiating the wasm module
// once from one compiled WebAssembly.Module. One scheduler serves the
// calculator and the study page: the work is cut into batches (ranges of
// runs of a scenario's parts, or of a study's jobs), idle workers take the
// next batch, and progress is counted in run-steps. The partial results
// are merged and summarised by the core (RunSet::merge + Summary::from_runs
// for a scenario, Study::reduce for a study), so the numbers equal the
// CLI's for any number of workers.
//
//   simulate: 'load' in every worker → 'simulate' per range (the first FIRST_RUNS runs of
//             every part first) → 'estimate' as a part's first runs come in → 'summarize' per part
//   study:    'studyLoad' in every worker → 'studyRun' per batch of ranges → 'studyReduce' once
//
// Progressive answers: runs are summarised in run order, so the runs 0..r
// of a part are a Monte Carlo estimate of it (standard error sd/√r); the
// pool reports one as soon as a part's first runs are in, and again as the
// done prefix doubles, and the final summary is the same bits as a one-shot
// run. A part's final summary is kept under its scenario (the plan's `key`:
// its JSON, runs and seed included, a recording's samples as their count and
// hash), so a change of inputs recomputes only the parts it changed.
//
// Cancel: callers pass {signal} (an AbortSignal); aborting terminates every
// worker at once (requests in flight reject with the signal's reason, an
// AbortError), and the pool restarts lazily on its next request. A worker
// whose instance trapped (Rust panic) is replaced the same way.

/**
 * @typedef {{runs: number, samples: number}} Job one job: its effective runs and the samples of each run
 * @typedef {{job: number, start: number, end: number, steps: number}} Task runs start..end of job `job` (`steps` run-steps)
 * @typedef {(done: number, total: number) => void} Progress run-steps done of the total
 * @typedef {{signal?: AbortSignal, onProgress?: Progress}} RunOptions
 * @typedef {{kind: string, name: string, runs: number, noise: any, key: string}} PlanPart `key`: the part's
 *   scenario for the cache (a recording's samples as their count and hash: src/wasm/simulation.rs part_key)
 * @typedef {{scenario: any, samples: number, fs: number, duration: number, parts: PlanPart[], load: string}} Plan
 *   the 'plan' answer, and the key the planning worker holds the scenario under (`load`)
 * @typedef {{first_run: number, count: number, curve_len: number, metrics: Float64Array, curves: Float64Array,
 *   tilt_metrics?: Float64Array, heading_metrics?: Float64Array, tilt_curves?: Float64Array,
 *   heading_curves?: Float64Array}} Partial runs of a part (rad); the split's fields only with a vertical
 * @typedef {{table: any, csv: string, jobs: Job[], run_steps: number, reduce_ms: number}} StudyResult
 */

/**
 * One message of the scheduler: `steps` run-steps of work, `scale`
 * run-steps per unit of the worker's progress reports, `onDone` called
 * with its answer when it is in.
 * @typedef {{message: Record<string, any>, transfer?: Transferable[], steps?: number, scale?: number, onDone?: (answer: any) => void}} Batch
 */

/**
 * A progressive answer: part `part`'s summary from its first `summary.runs`
 * runs (`final` when they are all of them).
 * @typedef {(part: number, summary: any, final: boolean) => void} Estimate
 */

/** A range has at least this many runs (or its whole job): smaller ones cost more in messages than they gain in balance. */
const MIN_RUNS = 16;
/** Runs of every part simulated first, for the first estimate. */
export const FIRST_RUNS = 32;
/** Final summaries kept by part scenario (JSON), most recent last. */
const CACHE_SIZE = 64;

/**
 * The buffers of a partial result, to transfer: every Float64Array in it
 * (θ's metrics and curves and, with a vertical, the tilt's and heading's).
 * @param {Partial} p
 * @returns {ArrayBuffer[]}
 */
const partialBuffers = (p) =>
  Object.values(p).flatMap((a) =>
    a instanceof Float64Array ? [/** @type {ArrayBuffer} */ (a.buffer)] : [],
  );

/** @type {Promise<WebAssembly.Module> | null} */
let compiled = null;
/** The compiled wasm module (fetched and compiled once per page). */
export function wasmModule() {
  if (!compiled) {
    compiled = WebAssembly.compileStreaming(
      fetch(new URL('../pkg/gyrodrift_bg.wasm', import.meta.url)),
    );
  }
  return compiled;
}

/** An AbortError (what an aborted request rejects with when the signal gives no reason). */
const abortError = () => new DOMException('cancelled', 'AbortError');

/**
 * Cuts `jobs` into ranges of runs: about 3 per worker per job (load
 * balance), at least MIN_RUNS runs each, from run `from` of each job. A
 * range may start at any run: a run's numbers do not depend on the runs
 * that share its SIMD group in the kernel, nor on how many runs share it
 * (src/sim/kernel.rs, test a_run_does_not_depend_on_the_runs_beside_it).
 * @param {Job[]} jobs
 * @param {number} workers
 * @param {number} [from]
 * @returns {Task[]}
 */
function cut(jobs, workers, from = 0) {
  /** @type {Task[]} */
  const tasks = [];
  jobs.forEach((job, index) => {
    const chunk = Math.max(MIN_RUNS, Math.ceil(job.runs / (3 * workers)));
    for (let a = Math.min(from, job.runs); a < job.runs; a += chunk) {
      const end = Math.min(job.runs, a + chunk);
      tasks.push({ job: index, start: a, end, steps: (end - a) * job.samples });
    }
  });
  return tasks;
}

/**
 * Consecutive tasks grouped into batches of about `target` run-steps (so
 * small jobs, such as a sphere's directions, do not cost a message each).
 * @param {Task[]} tasks
 * @param {number} target
 * @returns {Task[][]}
 */
function group(tasks, target) {
  /** @type {{tasks: Task[], steps: number}[]} */
  const groups = [];
  /** @type {{tasks: Task[], steps: number} | null} */
  let cur = null;
  for (const t of tasks) {
    if (!cur || cur.steps >= target) groups.push((cur = { tasks: [], steps: 0 }));
    cur.tasks.push(t);
    cur.steps += t.steps;
  }
  return groups.map((g) => g.tasks);
}

/** Tasks as the worker takes them: a Float64Array of (job, start, end) triples. @param {Task[]} tasks */
const flat = (tasks) => new Float64Array(tasks.flatMap((t) => [t.job, t.start, t.end]));

/** @param {Task[]} tasks */
const steps = (tasks) => tasks.reduce((s, t) => s + t.steps, 0);

/** One worker and its requests in flight. */
class Member {
  /** @param {WebAssembly.Module} module */
  constructor(module) {
    this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    /** @type {Map<number, {resolve: (v: any) => void, reject: (e: unknown) => void, onProgress: ((done: number) => void) | null}>} */
    this.pending = new Map();
    this.next = 1;
    /** Why the worker stopped (null while it works). @type {unknown} */
    this.dead = null;
    this.worker.onmessage = (e) => this.receive(e.data);
    this.worker.onerror = (e) => {
      e.preventDefault();
      this.fail(new Error(`worker failed: ${e.message || 'script error'}`));
    };
    /** The crate version once the module is instantiated. @type {Promise<string>} */
    this.ready = this.request({ op: 'init', module });
  }

  /** @param {{id: number, progress?: number, result?: any, error?: string, detail?: object, fatal?: boolean}} m */
  receive(m) {
    const p = this.pending.get(m.id);
    if (!p) return;
    if (m.progress !== undefined) {
      if (p.onProgress) p.onProgress(m.progress);
      return;
    }
    this.pending.delete(m.id);
    if (m.error !== undefined) {
      if (m.fatal) this.dead = new Error(m.error);
      // The core's error parts (kind, field, line, column, …) ride on the Error.
      p.reject(Object.assign(new Error(m.error), m.detail || {}));
    } else p.resolve(m.result);
  }

  /** Rejects every request in flight (and every later one) with `reason`. @param {unknown} reason */
  fail(reason) {
    this.dead = reason;
    for (const p of this.pending.values()) p.reject(reason);
    this.pending.clear();
  }

  /**
   * @param {Record<string, any>} msg
   * @param {Transferable[]} [transfer]
   * @param {((done: number) => void) | null} [onProgress]
   * @returns {Promise<any>}
   */
  request(msg, transfer = [], onProgress = null) {
    if (this.dead) return Promise.reject(this.dead);
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      this.worker.postMessage({ ...msg, id }, transfer);
    });
  }

  /** @param {unknown} reason */
  terminate(reason) {
    this.worker.terminate();
    this.fail(reason);
  }
}

export class Pool {
  /** @param {number} size number of workers (≥ 1) */
  constructor(size) {
    this.size = Math.max(1, Math.floor(size));
    /** @type {Member[]} */
    this.members = [];
    this.loads = 0; // keys of the scenarios and studies loaded into the workers
    /** Final summaries by part scenario (JSON). @type {Map<string, any>} */
    this.cache = new Map();
  }

  /**
   * The workers, started (dead ones replaced) and ready.
   * @param {AbortSignal} [signal]
   */
  async start(signal) {
    const module = await wasmModule();
    signal?.throwIfAborted();
    for (const m of this.members) if (m.dead) m.worker.terminate();
    this.members = this.members.filter((m) => !m.dead);
    while (this.members.length < this.size) this.members.push(new Member(module));
    const members = this.members;
    await Promise.all(members.map((m) => m.ready));
    signal?.throwIfAborted();
    return members;
  }

  /** The crate version (starts the workers). */
  async version() {
    const [m] = await this.start();
    return m.ready;
  }

  /** Stops every worker now; requests in flight reject with `reason`. @param {unknown} [reason] */
  terminate(reason = abortError()) {
    for (const m of this.members) m.terminate(reason);
    this.members = [];
  }

  /**
   * Runs `work` so that aborting `signal` terminates the workers and
   * rejects at once with the signal's reason.
   * @template T
   * @param {AbortSignal | undefined} signal
   * @param {() => Promise<T>} work
   * @returns {Promise<T>}
   */
  async #abortable(signal, work) {
    if (!signal) return work();
    signal.throwIfAborted();
    /** @type {() => void} */
    let onAbort = () => {};
    /** @type {Promise<never>} */
    const aborted = new Promise((_, reject) => {
      onAbort = () => {
        const reason = signal.reason ?? abortError();
        this.terminate(reason);
        reject(reason);
      };
      signal.addEventListener('abort', onAbort, { once: true });
    });
    const running = work();
    running.catch(() => {}); // after an abort its rejection is the abort's, already reported
    try {
      return await Promise.race([running, aborted]);
    } finally {
      signal.removeEventListener('abort', onAbort);
    }
  }

  /**
   * The scheduler: hands `batches` to the idle workers of `members`, one
   * at a time each, and reports progress in run-steps. After a failure no
   * further batch starts.
   * @param {Member[]} members
   * @param {Batch[]} batches
   * @param {Progress} [onProgress]
   * @returns {Promise<any[]>} the answers, in batch order
   */
  async #schedule(members, batches, onProgress) {
    const total = batches.reduce((s, b) => s + (b.steps || 0), 0);
    /** @type {Map<number, number>} batch → run-steps done so far */
    const running = new Map();
    let finished = 0;
    const report = () => {
      if (!onProgress) return;
      let d = finished;
      for (const v of running.values()) d += v;
      onProgress(d, total);
    };
    /** @type {any[]} */
    const answers = new Array(batches.length);
    let next = 0;
    let failed = false;
    /** @param {Member} member */
    const loop = async (member) => {
      while (!failed && next < batches.length) {
        const i = next++;
        const b = batches[i];
        running.set(i, 0);
        try {
          answers[i] = await member.request(b.message, b.transfer, (done) => {
            running.set(i, done * (b.scale ?? 1));
            report();
          });
        } catch (e) {
          failed = true;
          throw e;
        }
        running.delete(i);
        finished += b.steps || 0;
        b.onDone?.(answers[i]);
        report();
      }
    };
    await Promise.all(members.map(loop));
    return answers;
  }

  /**
   * One request on the first worker (plan, preview, import, spec …).
   * @param {Record<string, any>} msg
   * @param {{signal?: AbortSignal}} [options]
   */
  one(msg, { signal } = {}) {
    return this.#abortable(signal, async () => {
      const [m] = await this.start(signal);
      return m.request(msg);
    });
  }

  /**
   * One request in a worker of its own, stopped once it answers: a large
   * import grows a worker's memory (which never shrinks) to a few times the
   * file, and aborting `signal` stops that worker alone, not the pool's
   * runs.
   * @param {Record<string, any>} msg
   * @param {{signal?: AbortSignal, onProgress?: (done: number) => void}} [options]
   *   `onProgress`: what the worker posts as progress (an import: the fraction read)
   */
  async alone(msg, { signal, onProgress } = {}) {
    signal?.throwIfAborted();
    const member = new Member(await wasmModule());
    const onAbort = () => member.terminate(signal?.reason ?? abortError());
    signal?.addEventListener('abort', onAbort, { once: true });
    try {
      await member.ready;
      return await member.request(msg, [], onProgress);
    } finally {
      signal?.removeEventListener('abort', onAbort);
      member.terminate(abortError());
    }
  }

  /**
   * The plan of `scenario` (src/wasm/simulation.rs, Breakdown.plan): its
   * parts, and the scenario as read with the defaults filled in, holding
   * the recording's samples again (the core leaves them out of its
   * answer). The worker that plans keeps the scenario read under the
   * plan's `load` key, for `preview` and its share of `simulate`: a long
   * recording is read once there, not three times.
   * @param {any} scenario
   * @param {{signal?: AbortSignal}} [options]
   * @returns {Promise<Plan>}
   */
  async plan(scenario, options = {}) {
    const key = `scenario ${++this.loads}`;
    /** @type {Plan} */
    const plan = await this.one({ op: 'plan', key, scenario }, options);
    const samples = plan.scenario.signal.samples;
    if (samples) samples.omega = scenario.signal.samples.omega;
    return { ...plan, load: key };
  }

  /**
   * The reference signal of `scenario` (planned as `plan`) for the chart,
   * thinned to `points` points (src/wasm/simulation.rs, Breakdown.preview).
   * @param {any} scenario
   * @param {Plan} plan
   * @param {number} points
   * @param {{signal?: AbortSignal}} [options]
   */
  preview(scenario, plan, points, options = {}) {
    return this.one({ op: 'preview', key: plan.load, scenario, points }, options);
  }

  /**
   * The inverse search of "What spec do I need?" (src/wasm/require.rs) in
   * one worker: the core runs the search's simulations one after another
   * (each a whole evaluation), so one worker does what the CLI does.
   * `onProgress` hears the simulations done.
   * @param {any} scenario the movement (signal, fs, runs, seed)
   * @param {Record<string, any>} request {target, kinds, random_walk?, tau?, rb_direction?, nd?, device?, calibration?}
   * @param {{signal?: AbortSignal, onProgress?: (evaluations: number) => void}} [options]
   * @returns {Promise<import('./require.js').Answer>}
   */
  require(scenario, request, { signal, onProgress } = {}) {
    return this.#abortable(signal, async () => {
      const [m] = await this.start(signal);
      return m.request({ op: 'require', scenario, request }, [], onProgress ?? null);
    });
  }

  /** Deliberately panics in a worker (tests of the error path). @param {string} message */
  panic(message) {
    return this.one({ op: 'panic', message });
  }

  /**
   * Simulates every part of `plan` (the 'plan' answer for `scenario`).
   * Parts whose scenario was simulated before come from the cache.
   * `onEstimate` hears each part's progressive estimates and its final
   * summary.
   * @param {any} scenario
   * @param {Plan} plan
   * @param {RunOptions & {onEstimate?: Estimate}} [options]
   * @returns {Promise<any[]>} the summaries, one per part, in plan order
   */
  simulate(scenario, plan, { signal, onProgress, onEstimate } = {}) {
    return this.#abortable(signal, async () => {
      const keys = plan.parts.map((p) => p.key);
      /** @type {any[]} */
      const out = keys.map((k) => this.cache.get(k));
      out.forEach((s, i) => s && onEstimate?.(i, s, true));
      const todo = plan.parts.flatMap((p, i) => (out[i] ? [] : [i]));
      if (todo.length) {
        const members = await this.start(signal);
        const key = plan.load;
        // The scenario goes to each worker once (a recording can be large);
        // the worker that planned it holds it already.
        await Promise.all(members.map((m) => m.request({ op: 'load', key, scenario })));
        const done = await this.#parts(members, key, plan, todo, { onProgress, onEstimate });
        todo.forEach((i, j) => {
          out[i] = done[j];
          this.#keep(keys[i], done[j]);
          onEstimate?.(i, done[j], true);
        });
      }
      return out;
    });
  }

  /** @param {string} key @param {any} summary */
  #keep(key, summary) {
    this.cache.delete(key);
    this.cache.set(key, summary);
    for (const old of this.cache.keys()) {
      if (this.cache.size <= CACHE_SIZE) break;
      this.cache.delete(old);
    }
  }

  /**
   * Simulates parts `todo` of `plan`: the first FIRST_RUNS runs of every
   * part, then the rest; an estimate of a part each time its done prefix of
   * runs has doubled; one final summary per part.
   * @param {Member[]} members
   * @param {string} key
   * @param {Plan} plan
   * @param {number[]} todo
   * @param {{onProgress?: Progress, onEstimate?: Estimate}} options
   * @returns {Promise<any[]>} the final summaries, in `todo` order
   */
  async #parts(members, key, plan, todo, { onProgress, onEstimate }) {
    const jobs = todo.map((i) => ({ runs: plan.parts[i].runs, samples: plan.samples }));
    const first = jobs.map((j, job) => {
      const end = Math.min(FIRST_RUNS, j.runs);
      return { job, start: 0, end, steps: end * j.samples };
    });
    const tasks = [...first, ...cut(jobs, members.length, FIRST_RUNS)];
    /** @type {Partial[][]} per job, the partials in */
    const got = jobs.map(() => []);
    const shown = jobs.map(() => 0); // runs of the last estimate asked for
    /** @type {Promise<void>[]} */
    const estimates = [];
    /** @param {number} job */
    const progress = (job) => {
      const parts = got[job].slice().sort((a, b) => a.first_run - b.first_run);
      let r = 0;
      for (const p of parts) if (p.first_run === r) r += p.count;
      // (a part done in its first runs, like a deterministic one, is estimated
      // from all of them: its final summary comes with the others')
      if (!onEstimate || r < 2 * shown[job] || r === 0) return;
      shown[job] = r;
      const prefix = parts.filter((p) => p.first_run < r);
      const m = members[job % members.length];
      estimates.push(
        m.request({ op: 'estimate', key, part: todo[job], partials: prefix }).then(
          (s) => onEstimate(todo[job], s, false),
          () => {}, // an estimate lost to a cancel or a failure: the final answer reports it
        ),
      );
    };
    /** @type {Partial[]} */
    const partials = await this.#schedule(
      members,
      tasks.map((t) => ({
        message: { op: 'simulate', key, part: todo[t.job], start: t.start, end: t.end },
        steps: t.steps,
        scale: plan.samples, // the worker reports runs done
        onDone: (/** @type {Partial} */ p) => {
          got[t.job].push(p);
          progress(t.job);
        },
      })),
      onProgress,
    );
    await Promise.all(estimates);
    const byJob = jobs.map((_, j) => partials.filter((_, k) => tasks[k].job === j));
    return this.#schedule(
      members,
      byJob.map((parts, j) => ({
        message: { op: 'summarize', key, part: todo[j], partials: parts },
        transfer: parts.flatMap(partialBuffers),
      })),
    );
  }

  /**
   * Runs study `name` with `params` (the library's study::NAME::Params):
   * every worker builds the plan ('studyLoad'); the jobs are cut into
   * ranges, grouped into batches of about 1/(4·workers) of the run-steps;
   * one worker merges and reduces ('studyReduce'). The numbers do not
   * depend on the number of workers.
   * @param {string} name
   * @param {any} params
   * @param {{signal?: AbortSignal, onProgress?: (done: number, total: number, jobsDone: number, jobs: number) => void}} [options]
   * @returns {Promise<StudyResult>} the table and CSV, the plan's jobs and
   *   run-steps, and reduce_ms (the merge and reduction in a worker, ms)
   */
  study(name, params, { signal, onProgress } = {}) {
    return this.#abortable(signal, async () => {
      const members = await this.start(signal);
      const key = `study ${++this.loads}`;
      const infos = await Promise.all(
        members.map((m) => m.request({ op: 'studyLoad', key, name, params })),
      );
      /** @type {{jobs: Job[], run_steps: number}} */
      const { jobs, run_steps: total } = infos[0];
      const n = members.length;
      const groups = group(cut(jobs, n), Math.max(1, total / (4 * n)));
      const remaining = jobs.map((j) => j.runs); // runs still to come per job
      let jobsDone = 0;
      const answers = await this.#schedule(
        members,
        groups.map((tasks) => ({
          message: { op: 'studyRun', key, tasks: flat(tasks) },
          steps: steps(tasks),
          onDone: () => {
            for (const t of tasks) if ((remaining[t.job] -= t.end - t.start) === 0) jobsDone++;
          },
        })),
        onProgress && ((d, all) => onProgress(d, all, jobsDone, jobs.length)),
      );
      const parts = answers.map((r, i) => ({
        tasks: flat(groups[i]),
        metrics: r.metrics,
        curves: r.curves,
      }));
      const t0 = performance.now();
      const [out] = await this.#schedule(
        [members[0]],
        [
          {
            message: { op: 'studyReduce', key, parts },
            transfer: parts.flatMap((p) => [p.tasks.buffer, p.metrics.buffer, p.curves.buffer]),
          },
        ],
      );
      return { ...out, jobs, run_steps: total, reduce_ms: performance.now() - t0 };
    });
  }
}

/** Default pool size: one worker per logical core, capped. */
export function defaultWorkers() {
  return Math.max(1, Math.min(navigator.hardwareConcurrency || 2, 16));
}
