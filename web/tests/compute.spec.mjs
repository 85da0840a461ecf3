// The page's long computations on its pool of Web Workers (web/compute/, the core at opt-level 3
// in a module of its own): the dynamic capability rose through dpLab.startDynamicRose equals
// `dp-sim capability --dynamic --json` to the last bit, a new scenario cancels the old rose's
// jobs, and without Web Workers the app says so once and computes in its frames.
//
// Reported, never checked (a loaded two-core machine must pass): the rose's wall time against the
// CLI's with as many threads as the page has workers, the worker core's steps/s against native
// and the page module's, the frame rate with and without a rose running (the pool's default of a
// worker per core but one, and a worker per core), and the simulated time's rate at 1×.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test, expect, openLab, allowErrors, measure, OUT, ROOT, cut } from './lab.mjs';

const DP_SIM = path.join(ROOT, process.env.CARGO_TARGET_DIR || 'target', 'release', 'dp-sim');
// The rose's whole computation can take minutes on a loaded machine.
const ROSE_MS = 8 * 60_000;

/** `dp-sim capability --dynamic` of paper1 with `sets`, in `n` directions on `threads` threads:
 * its rows' dynamic_N and its wall time [s]. */
function cliRose(n, threads, sets = []) {
  const out = path.join(OUT, `capability-${n}-${sets.length}.json`);
  fs.mkdirSync(OUT, { recursive: true });
  const args = ['capability', '--scenario', 'paper1', '--dynamic', '--directions', String(n), '--json', out];
  for (const s of sets) args.push('--set', s);
  const t0 = performance.now();
  execFileSync(DP_SIM, args, { env: { ...process.env, RAYON_NUM_THREADS: String(threads) }, stdio: ['ignore', 'ignore', 'pipe'] });
  const s = (performance.now() - t0) / 1000;
  return { values: JSON.parse(fs.readFileSync(out, 'utf8')).rows.map((r) => r.dynamic_N), s };
}

const dynamic = async (lab) => JSON.parse(await lab.call('capability')).dynamic;

/** Waits until the page's rose has all its directions; returns its state. */
async function roseDone(lab, n, what) {
  let last = null;
  await expect
    .poll(async () => {
      last = await dynamic(lab);
      return last && last.done === n;
    }, { message: `${what}: ${n} directions done`, timeout: ROSE_MS, intervals: [250, 500, 1000] })
    .toBe(true)
    .catch((e) => {
      throw new Error(`${what}: last ${cut(JSON.stringify(last), 400)}\n${e.message}`);
    });
  return last;
}

/** The frame rate [fps]: the median of up to `windows` of the app's 2 s windows of frames
 * (dpLab.frameStats), each read once its line is new, after one skipped (it began before the
 * call). A window counts only if `still()` holds when it ends (the rose still running); at
 * least one is read. */
async function fps(lab, windows = 3, still = async () => true) {
  const read = [];
  let last = await lab.call('frameStats');
  for (let i = 0; i <= windows; i++) {
    let line = '';
    await expect
      .poll(async () => /fps=/.test((line = await lab.call('frameStats'))) && line !== last, {
        message: 'a new frame stats line',
        timeout: 90_000,
      })
      .toBe(true);
    last = line;
    if (i === 0) continue;
    if (read.length > 0 && !(await still())) break;
    read.push(Number(/fps=([0-9.]+)/.exec(line)[1]));
  }
  read.sort((a, b) => a - b);
  return read[Math.floor(read.length / 2)];
}

/** The pool's workers: one per core but one, 1–8 (web/compute/pool.js). */
const poolWorkers = (lab) => lab.page.evaluate(() => Math.max(1, Math.min(8, navigator.hardwareConcurrency - 1)));

// On the worker's page (`app`), each test from paper1 opened afresh.
test.describe('on the workers', () => {
  for (const n of [12, 36]) {
    test(`the rose of ${n} directions equals dp-sim capability --dynamic to the last bit`, async ({ app: T }) => {
      test.setTimeout(ROSE_MS + 5 * 60_000);
      await T.reset('preset=paper1&speed=1');
      const before = await fps(T);
      const s0 = await T.state();
      const t0 = Date.now();
      expect(await T.call('startDynamicRose', n)).toBe('');
      const first = await dynamic(T);
      expect(first.on, 'on the workers').toBe('workers');
      expect(first.total).toBe(n);
      // The frame rate while it runs, from its start.
      const during = await fps(T, 3, async () => (await dynamic(T)).done < n);
      const s1 = await T.state();
      const wall1 = (Date.now() - t0) / 1000;
      const done = await roseDone(T, n, `the rose of ${n}`);
      const pageS = await T.page.evaluate(() => {
        const jobs = window.dpLabCompute.stats().jobs.filter((j) => j.kind === 'rose');
        return window.dpLabCompute.rose(jobs[jobs.length - 1].id).ms / 1000;
      });
      const workers = done.workers;
      expect(workers, 'one worker per core but one').toBe(await poolWorkers(T));
      // The CLI after the page, so that neither slows the other, with as many threads as workers.
      const cli = cliRose(n, workers);
      expect(done.values_n, 'the page\'s rose [N] against the CLI\'s').toEqual(cli.values);
      expect(done.values_kn).toEqual(cli.values.map((v) => v / 1e3));
      expect(done.theta_deg).toEqual(Array.from({ length: n }, (_, k) => (360 * k) / n));
      measure(`rose_${n}_page_s`, Number(pageS.toFixed(2)));
      measure(`rose_${n}_cli_s`, Number(cli.s.toFixed(2)));
      measure(`rose_${n}_workers_and_cli_threads`, workers);
      measure(`rose_${n}_page_over_cli`, Number((pageS / cli.s).toFixed(2)));
      measure(`fps_without_rose_${n}`, before);
      measure(`fps_with_rose_${n}`, during);
      measure(`fps_ratio_with_rose_${n}`, Number((during / before).toFixed(2)));
      measure(`sim_s_per_wall_s_at_1x_with_rose_${n}`, Number(((s1.t - s0.t) / wall1).toFixed(2)));
    });
  }

  test('the worker core\'s steps/s against native and the page module\'s', async ({ app: T }) => {
    // paper1's first 200 000 steps ("" is paper1; 10 000 s, long enough that a loaded machine's
    // preemptions average out) on a worker and natively (dp-sim's own steps/s; it keeps a history
    // of every sample, the worker one), one after the other 9 times, so that both see the same
    // load: the median of the last 7 ratios (the first runs warm the worker up).
    fs.mkdirSync(OUT, { recursive: true });
    const summary = path.join(OUT, 'steps-summary.json');
    const worker = [];
    const native = [];
    for (let i = 0; i < 9; i++) {
      const r = await T.page.evaluate(() => window.dpLabCompute.benchSteps('', 200000));
      expect(r.steps, 'the steps taken').toBe(200000);
      worker.push((r.steps / r.ms) * 1000);
      execFileSync(DP_SIM, ['run', '--scenario', 'paper1', '--set', 't_end=10000', '--summary', summary], {
        stdio: ['ignore', 'ignore', 'pipe'],
      });
      native.push(JSON.parse(fs.readFileSync(summary, 'utf8')).steps_per_second);
    }
    const page = await T.page.evaluate(() => {
      window.dpLab.speed(0);
      const out = [];
      for (let i = 0; i < 9; i++) {
        const lab = new window.wasmBindings.DpLab();
        const t0 = performance.now();
        lab.step(20000);
        out.push((20000 / (performance.now() - t0)) * 1000);
        lab.free();
      }
      return out;
    });
    const median = (xs) => xs.slice(2).sort((a, b) => a - b)[3];
    measure('worker_steps_per_s', Math.round(median(worker)));
    measure('native_steps_per_s', Math.round(median(native)));
    measure('worker_over_native', Number(median(worker.map((w, i) => w / native[i])).toFixed(2)));
    measure('worker_over_native_spread', [Math.min, Math.max].map((f) => Number(f(...worker.slice(2).map((w, i) => w / native[i + 2])).toFixed(2))));
    measure('page_module_steps_per_s', Math.round(median(page)));
    expect(await T.call('speed', 1)).toBe('');
  });

  test('a new scenario cancels the old rose\'s jobs, and the new rose is of the new scenario', async ({ app: T }) => {
    test.setTimeout(ROSE_MS + 5 * 60_000);
    const sets = ['capability.ramp_s=0', 'capability.run_s=10'];
    const cli = cliRose(12, await poolWorkers(T), sets);
    await T.reset('preset=paper1&speed=1');
    expect(await T.call('startDynamicRose', 36)).toBe('');
    await T.waitFor(() => window.dpLabCompute.stats().busy > 0, null, 'the workers busy with the rose');
    const oldId = await T.page.evaluate(() => window.dpLabCompute.stats().jobs.filter((j) => j.kind === 'rose').pop().id);
    for (const s of sets) {
      const [k, v] = s.split('=');
      expect(await T.call('set', k, v)).toBe('');
    }
    expect(await dynamic(T), 'the old scenario\'s rose is gone').toBeNull();
    // Its tasks stop: none queued, none running once the workers read the cancel.
    await T.waitFor((id) => {
      const j = window.dpLabCompute.stats().jobs.find((x) => x.id === id);
      return j && j.state === 'cancelled' && j.running === 0 && j.queued === 0;
    }, oldId, 'the old rose\'s jobs stopped');
    const old = await T.page.evaluate((id) => window.dpLabCompute.stats().jobs.find((x) => x.id === id), oldId);
    expect(old.done, 'cancelled before it finished').toBeLessThan(36);
    expect(await T.call('startDynamicRose', 12)).toBe('');
    const fresh = await T.page.evaluate(() => window.dpLabCompute.stats().jobs.filter((j) => j.kind === 'rose').pop());
    expect(fresh.id, 'a job of its own').not.toBe(oldId);
    const done = await roseDone(T, 12, 'the new rose');
    expect(done.values_n, 'the new scenario\'s numbers, as the CLI computes them').toEqual(cli.values);
  });

  // A hidden tab stops the page's frames (requestAnimationFrame) and throttles its timers; headless
  // Chromium does not hide a tab behind another, so the frames are stopped here as a hidden tab
  // stops them: requestAnimationFrame holds its callbacks (given back at the end). The simulated
  // time, which only frames advance, shows that no frame ran while the rose went on.
  test('the rose goes on while the page draws no frames, as in a hidden tab', async ({ app: T }) => {
    test.setTimeout(ROSE_MS + 60_000);
    await T.reset('preset=paper1&speed=1');
    for (const [k, v] of [['capability.ramp_s', '0'], ['capability.run_s', '600']]) expect(await T.call('set', k, v)).toBe('');
    expect(await T.call('startDynamicRose', 36)).toBe('');
    await T.page.evaluate(() => {
      window.__dpRaf = window.requestAnimationFrame;
      window.__dpHeld = [];
      window.requestAnimationFrame = (cb) => window.__dpHeld.push(cb);
    });
    try {
      // Once a frame's callback is held, no frame runs.
      await T.waitFor(() => window.__dpHeld.length > 0, null, 'the frames stopped');
      const t0 = (await T.state()).t;
      const atStop = (await dynamic(T)).done;
      expect(atStop, 'stopped before the rose was done').toBeLessThan(36);
      await roseDone(T, 36, 'the rose without frames');
      expect((await T.state()).t, 'no frame ran meanwhile (the simulated time stood still)').toBe(t0);
      measure('rose_directions_done_without_frames', 36 - atStop);
    } finally {
      await T.page.evaluate(() => {
        window.requestAnimationFrame = window.__dpRaf;
        for (const cb of window.__dpHeld.splice(0)) window.requestAnimationFrame(cb);
      });
    }
    const tEnd = (await T.state()).t;
    await T.waitState((s) => s.t > tEnd, 'the frames again');
  });
});

// The pool's count overridden (window.dpLabComputeWorkers): a worker on every core, for the frame
// rate and the time against the CLI on as many threads, beside the default's. Figures only.
test('the rose of 12 directions on a worker per core: its time and the frame rate', async ({ browser, served }) => {
  test.setTimeout(ROSE_MS + 5 * 60_000);
  const lab = await openLab(browser, served, { ready: false });
  await lab.context.addInitScript(() => (window.dpLabComputeWorkers = navigator.hardwareConcurrency));
  await lab.goto(served);
  try {
    const cores = await lab.page.evaluate(() => Math.max(1, Math.min(8, navigator.hardwareConcurrency)));
    const before = await fps(lab);
    expect(await lab.call('startDynamicRose', 12)).toBe('');
    const during = await fps(lab, 3, async () => (await dynamic(lab)).done < 12);
    const done = await roseDone(lab, 12, 'the rose on a worker per core');
    expect(done.workers, 'the count asked for').toBe(cores);
    const pageS = await lab.page.evaluate(() => {
      const jobs = window.dpLabCompute.stats().jobs.filter((j) => j.kind === 'rose');
      return window.dpLabCompute.rose(jobs[jobs.length - 1].id).ms / 1000;
    });
    const cli = cliRose(12, cores);
    expect(done.values_n).toEqual(cli.values);
    measure('rose_12_worker_per_core_page_s', Number(pageS.toFixed(2)));
    measure('rose_12_worker_per_core_cli_s', Number(cli.s.toFixed(2)));
    measure('fps_without_rose_worker_per_core', before);
    measure('fps_with_rose_worker_per_core', during);
    measure('fps_ratio_with_rose_worker_per_core', Number((during / before).toFixed(2)));
  } finally {
    await lab.close();
  }
});

// Where workers cannot start: no `Worker` at all, a Content-Security-Policy that forbids them (the
// pool finds out only when it tries, so the rose starts on the workers and moves to the frames), or
// a page whose pool script did not load (the page itself starts without it).
const FALLBACKS = [
  { name: 'without Web Workers', setup: (lab) => lab.context.addInitScript(() => delete window.Worker) },
  {
    name: 'under a Content-Security-Policy that forbids workers',
    setup: (lab) =>
      lab.page.route(/\/(index\.html)?(#.*)?$/, async (route) => {
        const res = await route.fetch();
        await route.fulfill({ response: res, headers: { ...res.headers(), 'content-security-policy': "worker-src 'none'" } });
      }),
    consoleErrors: /worker-src|Refused to create a worker|compute worker/,
  },
  {
    name: 'without the compute pool\'s script',
    setup: (lab) => lab.page.route('**/compute/pool.js', (route) => route.abort()),
    consoleErrors: /compute\/pool\.js|Failed to load resource: net::ERR_FAILED/,
  },
];

for (const f of FALLBACKS) {
  test(`${f.name} the app says so once and computes the rose in its frames`, async ({ browser, served }) => {
    test.setTimeout(ROSE_MS + 5 * 60_000);
    const sets = ['capability.ramp_s=0', 'capability.run_s=10'];
    const cli = cliRose(12, 1, sets);
    const lab = await openLab(browser, served, { ready: false });
    // The errors the set-up provokes (a blocked worker or script), and no other (errorCheck).
    if (f.consoleErrors) allowErrors(f.consoleErrors);
    const notices = [];
    lab.page.on('console', (m) => {
      if (/Long computations run in the page's frames/.test(m.text())) notices.push(m.text());
    });
    await f.setup(lab);
    await lab.goto(served);
    try {
      for (const s of sets) {
        const [k, v] = s.split('=');
        expect(await lab.call('set', k, v)).toBe('');
      }
      expect(await lab.call('startDynamicRose', 12)).toBe('');
      await expect.poll(async () => (await dynamic(lab)).on, { message: 'in the frames', timeout: 90_000 }).toBe('frames');
      const done = await roseDone(lab, 12, 'the rose in the frames');
      expect(done.values_n, 'the same numbers as the CLI').toEqual(cli.values);
      // A second rose: no second notice.
      expect(await lab.call('startDynamicRose', 12)).toBe('');
      expect((await dynamic(lab)).on, 'straight to the frames').toBe('frames');
      await roseDone(lab, 12, 'the second rose in the frames');
      expect(notices.length, `the app's notice, once: ${notices.join(' | ')}`).toBe(1);
    } finally {
      await lab.close();
    }
  });
}
