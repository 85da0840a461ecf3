// The page's compute pool: `window.dpLabCompute`, dedicated Web Workers (worker.js, one per core
// that navigator.hardwareConcurrency reports but one, 1 to 8, or window.dpLabComputeWorkers) on the compute module (the simulation core
// at opt-level 3, crates/dp-lab-compute). A classic script of a few KB: the workers, and with them
// the compute module, start at the first job, so the page's first paint waits for neither.
//
// The app (src/compute_pool.rs) starts a job, polls its state each frame and cancels it when its
// scenario changes; everything else happens in the workers' message handlers, so a job goes on
// while the tab is hidden (its frames stop, its workers and their messages do not).
//
//   dpLabCompute.available()            false where workers cannot run (no Worker, file://, or
//                                       they failed to load: a Content-Security-Policy)
//   dpLabCompute.startRose(toml, theta) a job: one task per direction θ [deg]; cancels the roses
//                                       before it; returns its id
//   dpLabCompute.rose(id)               {state: running|done|cancelled|failed, done, total,
//                                       values: [N or null by direction], runs, error, ms}
//   dpLabCompute.cancel(id)             stops its queued and running tasks
//   dpLabCompute.startCatchUp(toml, capacity, steps)
//                                       a job: the scenario run from t = 0 for `steps` steps (a
//                                       history of `capacity` samples) on a worker, which sends the
//                                       run's snapshot back; returns its id
//   dpLabCompute.catchUp(id)            {state, steps (taken), target, reports (progress messages
//                                       received), error, ms, bytes (of the snapshot, once done)}
//   dpLabCompute.takeSnapshot(id)       the done job's snapshot (a Uint8Array), handed over once
//   dpLabCompute.benchSteps(toml, n)    a Promise of {steps, ms}: n steps of the core on a worker
//   dpLabCompute.stats()                {workers, ready, busy, failed, jobs: [{id, state, done,
//                                       total, running, queued}]}
(function () {
  'use strict';
  const MAX_WORKERS = 8;
  // Jobs kept for rose(id) and stats() once over: the newest few.
  const KEEP_JOBS = 8;
  const script = document.currentScript;
  const base = new URL('.', script && script.src ? script.src : new URL('compute/', document.baseURI));

  const slots = []; // {worker, ready, task}
  const jobs = new Map(); // id -> job
  const tasks = new Map(); // task id -> {job, index, id, slot}
  let started = false;
  let failed = null; // why workers cannot run here, once known
  let nextId = 1;

  const text = (e) => String(e && e.message ? e.message : e);

  function fail(why) {
    if (failed) return;
    failed = why;
    console.warn(`DP Lab: ${why}; long computations run in the page's frames instead`);
    for (const s of slots) s.worker.terminate();
    slots.length = 0;
    tasks.clear();
    for (const job of jobs.values()) {
      if (job.state === 'running') {
        job.state = 'failed';
        job.error = why;
        if (job.reject) job.reject(new Error(why));
      }
    }
  }

  function start() {
    if (started || failed) return;
    started = true;
    if (typeof Worker !== 'function') return fail('this browser gives the page no Web Workers');
    if (location.protocol === 'file:') return fail('a page opened from the file system cannot start Web Workers');
    // One core is left to the page: its main thread and the browser's compositor (software WebGL
    // where there is no GPU) draw the frames, and a worker on every core took up to two thirds of
    // their frame rate on two cores. window.dpLabComputeWorkers, if a page sets it before the
    // first job, overrides the count (the suite measures a worker on every core too).
    const asked = Math.floor(window.dpLabComputeWorkers || navigator.hardwareConcurrency - 1) || 1;
    const n = Math.max(1, Math.min(MAX_WORKERS, asked));
    for (let i = 0; i < n; i++) {
      let worker;
      try {
        worker = new Worker(new URL('worker.js', base), { type: 'module', name: `dp-lab-compute-${i + 1}` });
      } catch (e) {
        return fail(`Web Workers cannot start here (${text(e)})`);
      }
      const slot = { worker, ready: false, task: null };
      worker.onmessage = (ev) => onMessage(slot, ev.data);
      worker.onerror = (ev) => {
        ev.preventDefault();
        fail(`the compute worker did not start (${ev.message || 'its script did not load: a Content-Security-Policy may forbid workers'})`);
      };
      slots.push(slot);
    }
  }

  function newJob(kind, total) {
    const job = { id: nextId++, kind, state: 'running', total, done: 0, queue: [], error: '', t0: performance.now(), ms: 0 };
    jobs.set(job.id, job);
    const old = [...jobs.values()].filter((j) => j.state !== 'running' && !running(j));
    for (const j of old.slice(0, Math.max(0, old.length - KEEP_JOBS))) jobs.delete(j.id);
    if (failed) {
      job.state = 'failed';
      job.error = failed;
    }
    return job;
  }

  const running = (job) => slots.filter((s) => s.task && s.task.job === job).length;

  function dispatch() {
    for (const slot of slots) {
      if (!slot.ready || slot.task) continue;
      const job = [...jobs.values()].find((j) => j.state === 'running' && j.queue.length > 0);
      if (!job) return;
      const m = job.queue.shift();
      const id = nextId++;
      slot.task = { job, index: m.index, id, slot };
      tasks.set(id, slot.task);
      slot.worker.postMessage({ ...m.message, task: id });
    }
  }

  function finish(job) {
    job.state = 'done';
    job.ms = performance.now() - job.t0;
  }

  function onMessage(slot, m) {
    if (m.kind === 'ready') {
      slot.ready = true;
      return dispatch();
    }
    if (m.kind === 'failed') return fail(`the compute module did not load (${m.error})`);
    const task = tasks.get(m.task);
    if (!task) return;
    const job = task.job;
    if (m.kind === 'progress') {
      if (job.runs) job.runs[task.index] = m.runs;
      if (job.kind === 'catchup') {
        job.steps = m.steps;
        job.reports += 1;
      }
      return;
    }
    tasks.delete(m.task);
    slot.task = null;
    if (job.state === 'running') {
      if (m.kind === 'done') {
        if (job.values) {
          job.values[task.index] = m.value;
          job.runs[task.index] = m.runs;
        } else if (job.kind === 'catchup') {
          job.steps = m.value;
          job.snapshot = m.snapshot;
          job.bytes = m.snapshot ? m.snapshot.byteLength : 0;
        } else {
          job.resolve({ steps: m.value, ms: m.ms });
        }
        job.done += 1;
        if (job.done === job.total) finish(job);
      } else if (m.kind === 'error') {
        job.state = 'failed';
        job.error = m.error;
        if (job.reject) job.reject(new Error(m.error));
      }
    }
    dispatch();
  }

  function cancel(id) {
    const job = jobs.get(id);
    if (!job || job.state !== 'running') return;
    job.state = 'cancelled';
    job.queue = [];
    job.snapshot = null;
    for (const [taskId, task] of tasks) {
      if (task.job === job) task.slot.worker.postMessage({ kind: 'cancel', task: taskId });
    }
  }

  function startRose(toml, theta) {
    for (const j of jobs.values()) if (j.kind === 'rose') cancel(j.id);
    const list = Array.from(theta, Number);
    const job = newJob('rose', list.length);
    job.values = list.map(() => null);
    job.runs = list.map(() => 0);
    job.queue = list.map((t, index) => ({ index, message: { kind: 'rose', toml: String(toml), theta: t } }));
    if (job.state === 'running') {
      start();
      dispatch();
      if (list.length === 0) finish(job);
    }
    return job.id;
  }

  function rose(id) {
    const job = jobs.get(id);
    if (!job || !job.values) return null;
    return {
      state: job.state,
      done: job.done,
      total: job.total,
      values: job.values.slice(),
      runs: job.runs.slice(),
      error: job.error,
      ms: job.state === 'done' ? job.ms : performance.now() - job.t0,
      workers: slots.length,
    };
  }

  function startCatchUp(toml, capacity, steps) {
    const job = newJob('catchup', 1);
    job.steps = 0;
    job.reports = 0;
    job.target = Number(steps);
    job.bytes = 0;
    job.snapshot = null;
    job.queue = [{ index: 0, message: { kind: 'catchup', toml: String(toml), capacity: Number(capacity), steps: job.target } }];
    if (job.state === 'running') {
      start();
      dispatch();
    }
    return job.id;
  }

  function catchUp(id) {
    const job = jobs.get(id);
    if (!job || job.kind !== 'catchup') return null;
    return {
      state: job.state,
      steps: job.steps,
      target: job.target,
      reports: job.reports,
      error: job.error,
      ms: job.state === 'done' ? job.ms : performance.now() - job.t0,
      bytes: job.bytes,
      workers: slots.length,
    };
  }

  function takeSnapshot(id) {
    const job = jobs.get(id);
    if (!job || job.kind !== 'catchup' || !job.snapshot) return null;
    const out = job.snapshot;
    job.snapshot = null;
    return out;
  }

  function benchSteps(toml, steps) {
    const job = newJob('steps', 1);
    if (job.state !== 'running') return Promise.reject(new Error(job.error));
    const p = new Promise((resolve, reject) => {
      job.resolve = resolve;
      job.reject = reject;
    });
    job.queue = [{ index: 0, message: { kind: 'steps', toml: String(toml), steps: Number(steps) } }];
    start();
    dispatch();
    return p;
  }

  function stats() {
    return {
      workers: slots.length,
      ready: slots.filter((s) => s.ready).length,
      busy: slots.filter((s) => s.task).length,
      failed,
      jobs: [...jobs.values()].map((j) => ({
        id: j.id,
        kind: j.kind,
        state: j.state,
        done: j.done,
        total: j.total,
        running: running(j),
        queued: j.queue.length,
      })),
    };
  }

  const available = () => !failed && typeof Worker === 'function' && location.protocol !== 'file:';

  window.dpLabCompute = { available, startRose, rose, startCatchUp, catchUp, takeSnapshot, cancel, benchSteps, stats };
})();
