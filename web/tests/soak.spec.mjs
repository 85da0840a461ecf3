// Soak: E2E_SOAK_S seconds of wall time (default 180; 0 skips) at maximum speed, sampled every
// ~5 s once simulated time has moved on: once the history ring is full the wasm memory does not
// grow, the JS heap's maximum in the last third is at most 1.2 × that of the middle third (after
// a forced GC), and t advances with no error. Its page has a browser context (a renderer) of its
// own, so neither its wasm memory nor its JS heap is another test's. The soak runs once, before
// the tests that judge its samples; its console errors fail the first of them (lab.mjs, errorCheck).
import { test, expect, openLab, measure, cut, SOAK_S, HISTORY_SAMPLES } from './lab.mjs';

const DT = 0.05;
const FULL_AT = HISTORY_SAMPLES * DT;
const SAMPLE_EVERY_MS = 5000;
// The steady state needs samples with the ring full in the last two thirds of the soak.
const STEADY_MIN = 3;
// Longest time without any advance of t before the soak fails (a stalled app, not a slow one).
const STALL_MS = 120_000;

let lab;
const samples = [];
test.describe.configure({ mode: 'default' });
test.skip(!(SOAK_S > 0), 'E2E_SOAK_S=0');

const sample = () =>
  lab.page.evaluate(() => {
    if (typeof window.gc === 'function') window.gc();
    const st = JSON.parse(window.dpLab.state());
    return {
      t: st.t,
      error: st.error,
      fault: st.fault,
      wasm: window.dpLab.memory_bytes(),
      heap: performance.memory ? performance.memory.usedJSHeapSize : null,
      gc: typeof window.gc === 'function',
      now: performance.now(),
    };
  });
const steadyOf = (list) => list.filter((s, i) => i >= list.length / 3 && s.t > FULL_AT);

test.beforeAll(async ({ browser, served }) => {
  test.setTimeout((SOAK_S + 15 * 60) * 1000);
  lab = await openLab(browser, served);
  expect(await lab.call('preset', 'paper1')).toBe('');
  expect(await lab.call('speed', Infinity)).toBe('');
  const t0 = Date.now();
  samples.push({ wall: 0, ...(await sample()) });
  // Runs SOAK_S of wall time and on until the steady state has STEADY_MIN samples. Each sample
  // waits (in the page) for t to have moved on and for SAMPLE_EVERY_MS of the page's clock.
  while ((Date.now() - t0) / 1000 < SOAK_S || steadyOf(samples).length < STEADY_MIN) {
    const prev = samples[samples.length - 1];
    await lab.page
      .waitForFunction(
        ({ t, next }) => {
          const s = JSON.parse(window.dpLab.state());
          return s.error || s.fault || (s.t > t && performance.now() >= next);
        },
        { t: prev.t, next: prev.now + SAMPLE_EVERY_MS },
        { timeout: SAMPLE_EVERY_MS + STALL_MS, polling: 250 },
      )
      .catch(() => {
        throw new Error(`soak: t stayed at ${prev.t} s for ${STALL_MS / 1000} s and more (${samples.length} samples so far)`);
      });
    samples.push({ wall: (Date.now() - t0) / 1000, ...(await sample()) });
    if (samples[samples.length - 1].error || samples[samples.length - 1].fault) break;
  }
  await lab.call('speed', 1);
});
test.afterAll(async () => lab?.close());

test('soak: no error or fault in any sample, and t advances between every two', async () => {
  const first = samples[0];
  const last = samples[samples.length - 1];
  measure('soak', {
    samples: samples.length,
    wall_s: Number(last.wall.toFixed(1)),
    sim_s: Number((last.t - first.t).toFixed(0)),
    steps_per_s: Math.round((last.t - first.t) / DT / last.wall),
    wasm_bytes: [first.wasm, last.wasm],
    heap_mb: [first.heap, last.heap].map((h) => Number((h / 1e6).toFixed(2))),
    forced_gc: first.gc,
  });
  const errs = samples.filter((s) => s.error || s.fault);
  expect(errs, cut(errs[0]?.error)).toEqual([]);
  const stalls = samples.slice(1).filter((s, i) => !(s.t > samples[i].t));
  expect(stalls.length, `stalls: ${JSON.stringify(stalls.slice(0, 3))}`).toBe(0);
});

test('soak: the wasm memory does not grow once the history is full', async () => {
  const steady = steadyOf(samples);
  const seen = `${steady.length} samples with t > ${FULL_AT} s from t = ${steady[0]?.t?.toFixed(0)} s: ${steady.map((s) => s.wasm).join(', ')} bytes`;
  expect(steady.length, seen).toBeGreaterThanOrEqual(2);
  expect(Math.max(...steady.map((s) => s.wasm)) - steady[0].wasm, seen).toBe(0);
});

test('soak: the JS heap does not grow (last third ≤ 1.2 × middle third, after a forced GC)', async () => {
  const third = Math.floor(samples.length / 3);
  const mid = samples.slice(third, 2 * third).map((s) => s.heap).filter((x) => typeof x === 'number');
  const end = samples.slice(2 * third).map((s) => s.heap).filter((x) => typeof x === 'number');
  const midMax = Math.max(...mid);
  const endMax = Math.max(...end);
  const seen = `max ${(midMax / 1e6).toFixed(2)} MB in the middle third, ${(endMax / 1e6).toFixed(2)} MB in the last (forced GC ${samples[0].gc})`;
  measure('heap_max_mb', { middle: Number((midMax / 1e6).toFixed(2)), last: Number((endMax / 1e6).toFixed(2)) });
  expect(mid.length > 0 && end.length > 0, seen).toBe(true);
  expect(endMax, seen).toBeLessThanOrEqual(1.2 * midMax);
});
