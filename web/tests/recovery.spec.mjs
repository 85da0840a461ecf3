// Recovery from an internal error: `dpLab.__test_panic('api')` throws (the only throw allowed),
// the overlay shows the message, every method answers "error: internal error: …" (never "busy"),
// `dpLab.restart()` brings the app back alive with its settings and speed; `__test_panic('frame')`
// panics an app frame and the overlay's button brings it back.
import { test, expect, openLab, measure, cut } from './lab.mjs';

test.describe.configure({ mode: 'serial' });

let lab;
test.beforeAll(async ({ browser, served }) => {
  lab = await openLab(browser, served);
});
test.afterAll(async () => lab?.close());

let thrown = null;
let wasmBefore = 0;
test("before the panic: estimator.gain 0.2 at 10×", async () => {
  expect(await lab.call('set', 'estimator.gain', '0.2')).toBe('');
  expect(await lab.call('speed', 10)).toBe('');
  wasmBefore = await lab.call('memory_bytes');
});

test("__test_panic('api') throws a RuntimeError", async () => {
  try {
    await lab.page.evaluate(() => window.dpLab.__test_panic('api'));
  } catch (e) {
    thrown = String(e.message || e);
  }
  expect(thrown, 'the call threw').not.toBeNull();
  expect(thrown).toMatch(/RuntimeError|unreachable/);
  measure('api_throw', cut(thrown, 200));
});

test('the overlay shows the panic', async () => {
  const ov = await lab.overlay();
  const seen = `overlay ${JSON.stringify(ov)}`;
  expect(ov.visible && ov.text.includes("__test_panic('api')") && ov.text.includes('internal error'), seen).toBe(true);
});

let answers;
test('after the panic state() answers the internal error', async () => {
  answers = await lab.page.evaluate(() => {
    const d = window.dpLab;
    const out = {};
    for (const [name, f] of Object.entries({
      state: () => d.state(),
      set: () => d.set('estimator.gain', '0.3'),
      get: () => d.get('estimator.gain'),
      speed: () => d.speed(1),
      preset: () => d.preset('paper2'),
      step: () => d.step(1),
      reset: () => d.reset(),
      test_panic: () => d.__test_panic('api'),
    })) {
      try {
        out[name] = f();
      } catch (e) {
        out[name] = `THREW ${e}`;
      }
    }
    return out;
  });
  let st = {};
  try {
    st = JSON.parse(answers.state);
  } catch {}
  const ok = typeof st.error === 'string' && st.error.startsWith('error: internal error: ') && st.error.includes('dpLab.restart()') && st.fault === true;
  expect(ok, cut(answers.state, 300)).toBe(true);
});

test('after the panic every other method answers the internal error, never "busy"', async () => {
  const notFault = Object.entries(answers)
    .filter(([k]) => k !== 'state')
    .filter(([, v]) => typeof v !== 'string' || !v.startsWith('error: internal error: ') || /busy/.test(v));
  expect(notFault, JSON.stringify(notFault).slice(0, 400)).toEqual([]);
});

test('dpLab.restart() returns "" and hides the overlay', async () => {
  expect(await lab.call('restart')).toBe('');
  const ov = await lab.overlay();
  expect(ov.visible, JSON.stringify(ov)).toBe(false);
});

test('after the restart: no error, paper1, the speed 10 and the last valid settings kept', async () => {
  const s = await lab.waitState((x) => !x.error && !x.fault, 'the restarted app answers without an error');
  const seen = JSON.stringify({ t: s.t, speed: s.speed, error: s.error, scenario: s.scenario });
  expect(s.speed === 10 && s.scenario === 'paper1', seen).toBe(true);
  expect(await lab.call('get', 'estimator.gain')).toBe('0.2');
});

test('after dpLab.restart() the app is alive', async () => {
  await lab.expectAlive('after dpLab.restart()');
});

test("__test_panic('frame') panics the next frame and the overlay shows it", async () => {
  expect(await lab.call('__test_panic', 'frame')).toBe('');
  await lab.waitFor(() => !document.getElementById('dp_fault').hidden, null, 'the overlay after the frame panic');
  const ov = await lab.overlay();
  expect(ov.text, cut(ov.text, 200)).toContain("__test_panic('frame')");
});

test('after the frame panic state() answers the internal error', async () => {
  const s = await lab.state();
  expect(typeof s.error === 'string' && s.error.startsWith('error: internal error') && !/busy/.test(s.error), cut(s.error)).toBe(true);
});

test('the overlay button restarts the app, which had stayed in its fault until then', async () => {
  // Nothing restarts by itself: the fault is still there when the button is clicked, after the
  // round trips of the tests above.
  expect((await lab.state()).fault, 'the fault before the click').toBe(true);
  await lab.page.click('#dp_fault_restart');
  await lab.waitFor(() => document.getElementById('dp_fault').hidden, null, 'the overlay hidden after the button restart');
  const ov = await lab.overlay();
  expect(ov.visible).toBe(false);
  const s = await lab.waitState((x) => !x.error && !x.fault, 'the app after the button restart');
  expect(s.speed, JSON.stringify({ t: s.t, speed: s.speed, error: s.error })).toBe(10);
});

test('after the overlay button restart the app is alive', async () => {
  await lab.expectAlive('after the overlay button restart');
  measure('wasm_bytes', { before: wasmBefore, after: await lab.call('memory_bytes') });
  expect(await lab.call('preset', 'paper1')).toBe('');
  expect(await lab.call('speed', 1)).toBe('');
});

test('the provoked panics, and nothing else, were logged as errors', async () => {
  // DP Lab's and eframe's panic hooks log to the console, and the frame panic is an uncaught
  // RuntimeError: those lines are expected, any other error is not.
  const expected = /__test_panic|internal error|RuntimeError|unreachable|panicked at/;
  const provoked = lab.errors.filter((e) => expected.test(e));
  const other = lab.errors.filter((e) => !expected.test(e));
  measure('provoked_error_lines', provoked.length);
  expect(provoked.length, 'lines that the two panics logged').toBeGreaterThanOrEqual(2);
  expect(other, other.slice(0, 10).join('\n')).toEqual([]);
});
