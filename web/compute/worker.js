// One dedicated worker of the page's compute pool (pool.js): a module worker on the compute module
// (crates/dp-lab-compute, built at opt-level 3 by web/build-compute.sh). It runs one task at a
// time, in slices of SLICE_STEPS steps, and between two slices reads its messages (so a cancel
// stops a task within a slice) and reports progress.
//
// Messages in:  {kind: 'rose', task, toml, theta}   a direction of the dynamic capability rose
//               {kind: 'steps', task, toml, steps}  the core's speed: `steps` steps, timed here
//               {kind: 'catchup', task, toml, capacity, steps}  a run from t = 0 for `steps`
//                                   steps, sent back as its snapshot (transferred, not copied)
//               {kind: 'cancel', task}
// Messages out: {kind: 'ready'} | {kind: 'failed', error}  once, when the module is (not) loaded
//               {kind: 'progress', task, runs, steps}  {kind: 'done', task, value, runs, ms, snapshot}
//               {kind: 'cancelled', task}       {kind: 'error', task, error}
import init, { CatchUpJob, DirectionJob, run_steps } from './dp_lab_compute.js';

// About 20–40 ms of the core: short enough for a prompt cancel, long enough that the yields cost
// nothing measurable.
const SLICE_STEPS = 20000;

const cancelled = new Set();
const tasks = [];
let busy = false;

// A yield to the event loop that no timer clamp or background throttling slows down (a hidden
// tab's timers are throttled, its workers' messages are not).
function yieldNow() {
  return new Promise((resolve) => {
    const c = new MessageChannel();
    c.port1.onmessage = () => resolve();
    c.port2.postMessage(0);
  });
}

async function runRose(m) {
  const t0 = performance.now();
  const job = new DirectionJob(m.toml, m.theta);
  try {
    let runs = 0;
    while (!job.done()) {
      job.advance(SLICE_STEPS);
      if (job.runs() !== runs) {
        runs = job.runs();
        postMessage({ kind: 'progress', task: m.task, runs });
      }
      await yieldNow();
      if (cancelled.has(m.task)) return { kind: 'cancelled', task: m.task };
    }
    return { kind: 'done', task: m.task, value: job.result_n(), runs: job.runs(), ms: performance.now() - t0 };
  } finally {
    job.free();
  }
}

async function runCatchUp(m) {
  const t0 = performance.now();
  const job = new CatchUpJob(m.toml, m.capacity, m.steps);
  try {
    let steps = 0;
    while (!job.done()) {
      steps = job.advance(SLICE_STEPS);
      postMessage({ kind: 'progress', task: m.task, runs: 0, steps });
      await yieldNow();
      if (cancelled.has(m.task)) return { kind: 'cancelled', task: m.task };
    }
    steps = job.advance(0);
    const snapshot = job.snapshot();
    return { kind: 'done', task: m.task, value: steps, runs: 0, ms: performance.now() - t0, snapshot };
  } finally {
    job.free();
  }
}

function runSteps(m) {
  const t0 = performance.now();
  const steps = run_steps(m.toml, m.steps);
  return { kind: 'done', task: m.task, value: steps, runs: 0, ms: performance.now() - t0 };
}

async function pump() {
  if (busy) return;
  busy = true;
  while (tasks.length > 0) {
    const m = tasks.shift();
    let answer;
    try {
      if (cancelled.has(m.task)) answer = { kind: 'cancelled', task: m.task };
      else if (m.kind === 'rose') answer = await runRose(m);
      else if (m.kind === 'catchup') answer = await runCatchUp(m);
      else answer = runSteps(m);
    } catch (e) {
      answer = { kind: 'error', task: m.task, error: String(e && e.message ? e.message : e) };
    }
    cancelled.delete(m.task);
    postMessage(answer, answer.snapshot ? [answer.snapshot.buffer] : []);
  }
  busy = false;
}

const loaded = init({ module_or_path: new URL('dp_lab_compute_bg.wasm', import.meta.url) }).then(
  () => postMessage({ kind: 'ready' }),
  (e) => {
    postMessage({ kind: 'failed', error: String(e && e.message ? e.message : e) });
    throw e;
  },
);

onmessage = (ev) => {
  const m = ev.data;
  if (m.kind === 'cancel') {
    cancelled.add(m.task);
    return;
  }
  tasks.push(m);
  loaded.then(pump, () => {});
};
