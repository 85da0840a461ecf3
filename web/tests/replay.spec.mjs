// A run brought from t = 0 to a time in the page's compute workers (src/catch_up.rs): a share
// link's t= and Compare's compared run. The worker steps the run and sends back its snapshot,
// which the page restores: the same run to the last bit as the page's frames make it without
// workers (the digest of both runs' snapshots, their histories included, and every number of
// dpLab.state()), with its progress reported while it runs, and cancelled by a new scenario.
//
// Reported, never checked: the wall time of a link's replay to 600 s and of Compare's catch-up at
// 300 s, in the worker (the pool's own time and from the call to the run arriving) and in the
// frames (the call that steps it at once).
import { test as base, expect, openLab, measure, STATE_MS } from './lab.mjs';

// The worker's page without Web Workers (the frames' path), beside its app page with them: made
// once per Playwright worker, and paused and frozen between its tests as the app pages are.
const test = base.extend({
  framesPage: [
    async ({ browser, served }, use) => {
      const F = await openLab(browser, served, { ready: false });
      await F.context.addInitScript(() => delete window.Worker);
      await F.goto(served);
      await use(F);
      await F.close();
    },
    { scope: 'worker' },
  ],
  frames: async ({ framesPage: F }, use) => {
    await F.lifecycle('active');
    await use(F);
    await F.call('speed', 0).catch(() => {});
    await F.lifecycle('frozen').catch(() => {});
  },
});

const LINK_600 = '#preset=paper1&t=600';
const LINK_300 = '#preset=paper1&t=300';
// 200 000 steps, the most a link's t= may cost (LINK_START_COST_MAX), and a full history ring.
const LINK_10000 = '#preset=paper1&t=10000';

/** `dpLab.open(link)` and the state right after it, in one task of the page (so nothing a worker
 * sends can have arrived in between), with the wall time of the call [ms]. */
function openNow(lab, link) {
  return lab.page.evaluate((link) => {
    const t0 = performance.now();
    const notice = window.dpLab.open(link);
    const ms = performance.now() - t0;
    return { notice, ms, state: JSON.parse(window.dpLab.state()) };
  }, link);
}

/** The newest catch-up job of the pool, as dpLabCompute.catchUp reports it (with its id). */
function lastCatchUp(lab) {
  return lab.page.evaluate(() => {
    const jobs = window.dpLabCompute.stats().jobs.filter((j) => j.kind === 'catchup');
    const id = jobs.length ? jobs[jobs.length - 1].id : null;
    return id === null ? null : { id, ...window.dpLabCompute.catchUp(id) };
  });
}

const compareNow = async (lab) => JSON.parse(await lab.call('compare'));

/** Waits until the link's replay has arrived: the run paused at `t`. */
function replayed(lab, t, what) {
  return lab.waitState((s) => s.replaying === null && Math.abs(s.t - t) < 1e-6 && !s.running, `${what}: the run paused at ${t} s`, 4 * STATE_MS);
}

/** Waits until the compared run has caught up; returns dpLab.compare(). */
async function caughtUp(lab, what) {
  let last = null;
  await expect
    .poll(async () => (last = await compareNow(lab)) && last.catching_up === null, { message: `${what}: caught up`, timeout: 4 * STATE_MS })
    .toBe(true);
  return last;
}

test.describe('in the workers and in the frames', () => {
  test("a link's t= replayed in a worker is the run the frames replay, to the last bit", async ({ app: W, frames: F }) => {
    test.setTimeout(6 * STATE_MS);
    const t0 = Date.now();
    const w = await openNow(W, LINK_600);
    expect(w.notice).toBe('');
    expect(w.state.replaying, 'the replay pending, at t = 0').toMatchObject({ steps: 0, target_steps: 12000, target_t: 600 });
    expect(w.state.t).toBe(0);
    const ws = await replayed(W, 600, 'in the worker');
    const wallMs = Date.now() - t0;
    const job = await lastCatchUp(W);
    expect(job).toMatchObject({ state: 'done', steps: 12000, target: 12000 });
    const f = await openNow(F, LINK_600);
    expect(f.state.replaying, 'without workers: at once, in the call').toBeNull();
    expect(f.state.t).toBeCloseTo(600, 6);
    expect(await W.call('digest'), 'the runs, their histories included, bit for bit').toBe(await F.call('digest'));
    expect(ws).toEqual(await F.state());
    measure('link_600s_replay_worker_job_ms', Math.round(job.ms));
    measure('link_600s_replay_worker_call_to_arrival_ms', wallMs);
    measure('link_600s_replay_frames_call_ms', Math.round(f.ms));
    measure('link_600s_snapshot_bytes', job.bytes);
  });

  test("Compare's run from t = 0 to now in a worker: pending, then the frames' run to the last bit, and in step", async ({ app: W, frames: F }) => {
    test.setTimeout(6 * STATE_MS);
    await openNow(W, LINK_300);
    await replayed(W, 300, 'in the worker');
    await openNow(F, LINK_300);
    const started = await W.page.evaluate(() => {
      const t0 = performance.now();
      const e = window.dpLab.startCompare('corrector.mode', 'wave_filter');
      return { e, ms: performance.now() - t0, compare: JSON.parse(window.dpLab.compare()) };
    });
    expect(started.e).toBe('');
    expect(started.compare.catching_up, 'the pending state').toMatchObject({ steps: 0, target_steps: 6000, target_t: 300 });
    expect(started.compare.difference).toBe('corrector.mode = wave_filter');
    const t0 = Date.now();
    const w = await caughtUp(W, 'in the worker');
    const wallMs = Date.now() - t0;
    expect(w.t).toBeCloseTo(300, 6);
    const job = await lastCatchUp(W);
    expect(job).toMatchObject({ state: 'done', steps: 6000, target: 6000 });
    const f = await F.page.evaluate(() => {
      const t0 = performance.now();
      const e = window.dpLab.startCompare('corrector.mode', 'wave_filter');
      return { e, ms: performance.now() - t0, compare: JSON.parse(window.dpLab.compare()) };
    });
    expect(f.e).toBe('');
    expect(f.compare.catching_up, 'without workers: at once').toBeNull();
    expect(w, 'the compared runs, digests of their snapshots included').toEqual(f.compare);
    // Then in step with the session, as a run caught up in the frames.
    for (const lab of [W, F]) expect(await lab.call('step', 400)).toBe(400);
    expect(await compareNow(W)).toEqual(await compareNow(F));
    expect(await W.state()).toEqual(await F.state());
    measure('compare_300s_catch_up_worker_job_ms', Math.round(job.ms));
    measure('compare_300s_catch_up_worker_call_to_arrival_ms', wallMs);
    measure('compare_300s_catch_up_frames_call_ms', Math.round(f.ms));
  });

  test('a long replay reports its progress, and a full history crosses whole', async ({ app: W, frames: F }) => {
    test.setTimeout(8 * STATE_MS);
    const t0 = Date.now();
    const w = await openNow(W, LINK_10000);
    expect(w.state.replaying).toMatchObject({ steps: 0, target_steps: 200000 });
    const seen = [];
    await expect
      .poll(
        async () => {
          const s = await W.state();
          if (s.replaying) seen.push(s.replaying.fraction);
          return s.replaying === null && Math.abs(s.t - 10000) < 1e-6;
        },
        { message: 'the replay of 200 000 steps arrived', timeout: 6 * STATE_MS },
      )
      .toBe(true);
    const wallMs = Date.now() - t0;
    expect(seen.every((x, i) => x >= 0 && x <= 1 && (i === 0 || x >= seen[i - 1])), `fractions ${seen}`).toBe(true);
    const job = await lastCatchUp(W);
    expect(job.reports, 'progress messages from the worker, one a slice').toBeGreaterThanOrEqual(2);
    expect(job).toMatchObject({ state: 'done', steps: 200000 });
    const f = await openNow(F, LINK_10000);
    expect(f.state.t).toBeCloseTo(10000, 6);
    expect(await W.call('digest'), 'the full ring of 65 536 samples, bit for bit').toBe(await F.call('digest'));
    measure('link_10000s_replay_worker_job_ms', Math.round(job.ms));
    measure('link_10000s_replay_worker_call_to_arrival_ms', wallMs);
    measure('link_10000s_replay_frames_call_ms', Math.round(f.ms));
    measure('link_10000s_snapshot_bytes', job.bytes);
  });

  test("a speed chosen while a link's run is replayed is the one it runs at when it lands", async ({ app: W }) => {
    test.setTimeout(6 * STATE_MS);
    const w = await openNow(W, `${LINK_600}&speed=0`);
    expect(w.state.replaying, 'the replay pending').not.toBeNull();
    expect(await W.call('speed', 10)).toBe('');
    const landed = await W.waitState((s) => s.replaying === null && s.t >= 600, 'the replay landed', 4 * STATE_MS);
    expect(landed.speed, "the student's speed, not the link's speed=0").toBe(10);
    await W.waitState((s) => s.t > 601, 'the run goes on from 600 s');
  });

  test("a new scenario cancels Compare's catch-up and a link's replay", async ({ app: W, frames: F }) => {
    test.setTimeout(6 * STATE_MS);
    await openNow(W, '#preset=paper1&t=3000');
    await replayed(W, 3000, 'in the worker');
    for (const start of ['compare', 'link']) {
      const id = await W.page.evaluate((start) => {
        const e = start === 'compare' ? window.dpLab.startCompare('corrector.mode', 'wave_filter') : window.dpLab.open('#preset=paper1&t=10000');
        if (e !== '') throw new Error(e);
        const jobs = window.dpLabCompute.stats().jobs.filter((j) => j.kind === 'catchup');
        const id = jobs[jobs.length - 1].id;
        if (window.dpLabCompute.catchUp(id).state !== 'running') throw new Error('the job is not running');
        window.dpLab.preset('paper2');
        return id;
      }, start);
      await W.waitFor(
        (id) => {
          const j = window.dpLabCompute.stats().jobs.find((x) => x.id === id);
          return j && j.state === 'cancelled' && j.running === 0 && j.queued === 0;
        },
        id,
        `${start}: its job stopped`,
      );
      expect(await W.call('compare')).toBe('null');
      const s = await W.state();
      expect(s.scenario).toBe('paper2');
      expect(s.replaying).toBeNull();
      expect(s.t, `${start}: paper2 from t = 0`).toBeLessThan(100);
    }
  });
});
