// Recovery from an internal error: `dpLab.__test_panic('api')` throws (the only throw allowed),
// the overlay shows the message, every method answers "error: internal error: …" (never "busy"),
// `dpLab.restart()` brings the app back alive with its settings and speed; `__test_panic('frame')`
// panics an app frame and the overlay's button brings it back. The API's panic runs on the
// worker's page (`app`: the restart keeps its runner, and the page runs on for the next test); the
// frame's panic on a page of its own (`lab`), since it leaves its runner dead.
import { test, expect, allowErrors, measure, cut } from './lab.mjs';

// DP Lab's and eframe's panic hooks log to the console, and the frame panic is an uncaught
// RuntimeError: those lines are expected (errorCheck fails the test on any other error).
const PROVOKED = /__test_panic|internal error|RuntimeError|unreachable|panicked at/;

/** The set-up the restarts must keep: estimator.gain 0.2 at 10×. */
async function setUp(lab) {
  expect(await lab.call('set', 'estimator.gain', '0.2')).toBe('');
  expect(await lab.call('speed', 10)).toBe('');
}

/** The provoked panics were logged as errors (at least `n` lines since the `from`th). */
function expectLogged(lab, n, from = 0) {
  const provoked = lab.errors.slice(from).filter((e) => PROVOKED.test(e));
  measure('provoked_error_lines', provoked.length);
  expect(provoked.length, 'lines that the panics logged').toBeGreaterThanOrEqual(n);
}

test("after __test_panic('api') every method answers the internal error and dpLab.restart() brings the app back", async ({ app: lab }) => {
  allowErrors(PROVOKED);
  await lab.reset('preset=paper1&speed=1');
  const logged = lab.errors.length;
  await setUp(lab);
  const wasmBefore = await lab.call('memory_bytes');

  await test.step('the call throws a RuntimeError and the overlay shows the panic', async () => {
    let thrown = null;
    try {
      await lab.page.evaluate(() => window.dpLab.__test_panic('api'));
    } catch (e) {
      thrown = String(e.message || e);
    }
    expect(thrown, 'the call threw').not.toBeNull();
    expect(thrown).toMatch(/RuntimeError|unreachable/);
    measure('api_throw', cut(thrown, 200));
    const ov = await lab.overlay();
    expect(ov.visible && ov.text.includes("__test_panic('api')") && ov.text.includes('internal error'), `overlay ${JSON.stringify(ov)}`).toBe(true);
  });

  await test.step('state() and every other method answer the internal error, never "busy"', async () => {
    const answers = await lab.page.evaluate(() => {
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
    const notFault = Object.entries(answers)
      .filter(([k]) => k !== 'state')
      .filter(([, v]) => typeof v !== 'string' || !v.startsWith('error: internal error: ') || /busy/.test(v));
    expect(notFault, JSON.stringify(notFault).slice(0, 400)).toEqual([]);
  });

  await test.step('dpLab.restart() returns "", hides the overlay and keeps paper1, the speed 10 and the last valid settings', async () => {
    expect(await lab.call('restart')).toBe('');
    const ov = await lab.overlay();
    expect(ov.visible, JSON.stringify(ov)).toBe(false);
    const s = await lab.waitState((x) => !x.error && !x.fault, 'the restarted app answers without an error');
    const seen = JSON.stringify({ t: s.t, speed: s.speed, error: s.error, scenario: s.scenario });
    expect(s.speed === 10 && s.scenario === 'paper1', seen).toBe(true);
    expect(await lab.call('get', 'estimator.gain')).toBe('0.2');
  });

  await test.step('after dpLab.restart() the app is alive', async () => {
    await lab.expectAlive('after dpLab.restart()');
    measure('wasm_bytes_api', { before: wasmBefore, after: await lab.call('memory_bytes') });
  });
  expectLogged(lab, 1, logged);
});

test("after __test_panic('frame') the app stays in its fault until the overlay's button restarts it", async ({ lab }) => {
  allowErrors(PROVOKED);
  await setUp(lab);
  const wasmBefore = await lab.call('memory_bytes');

  await test.step('the next frame panics, the overlay shows it and state() answers the internal error', async () => {
    expect(await lab.call('__test_panic', 'frame')).toBe('');
    await lab.waitFor(() => !document.getElementById('dp_fault').hidden, null, 'the overlay after the frame panic');
    const ov = await lab.overlay();
    expect(ov.text, cut(ov.text, 200)).toContain("__test_panic('frame')");
    const s = await lab.state();
    expect(typeof s.error === 'string' && s.error.startsWith('error: internal error') && !/busy/.test(s.error), cut(s.error)).toBe(true);
  });

  await test.step('the overlay button restarts the app, which had stayed in its fault until then', async () => {
    // Nothing restarts by itself: the fault is still there when the button is clicked.
    expect((await lab.state()).fault, 'the fault before the click').toBe(true);
    await lab.page.click('#dp_fault_restart');
    await lab.waitFor(() => document.getElementById('dp_fault').hidden, null, 'the overlay hidden after the button restart');
    const ov = await lab.overlay();
    expect(ov.visible).toBe(false);
    const s = await lab.waitState((x) => !x.error && !x.fault, 'the app after the button restart');
    expect(s.speed, JSON.stringify({ t: s.t, speed: s.speed, error: s.error })).toBe(10);
    expect(await lab.call('get', 'estimator.gain')).toBe('0.2');
  });

  await test.step('after the overlay button restart the app is alive', async () => {
    await lab.expectAlive('after the overlay button restart');
    measure('wasm_bytes_frame', { before: wasmBefore, after: await lab.call('memory_bytes') });
  });
  expectLogged(lab, 1);
});
