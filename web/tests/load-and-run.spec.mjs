// Load and run: the page loads cleanly and starts running; at 100× paper1 reaches its dynamical
// phase; with the corrector off the wave-frequency thrust gets through (the paper's claim); the
// sea switches to JONSWAP and back; bad calls are refused and the page stays alive. The first
// test loads a page of its own (the load is what it measures); the others run on the worker's page
// (`app`), each from a run it opens.
import { test, expect, openLab, measure, imageStats, writeOut, cut, LOAD_MS } from './lab.mjs';

test('a fresh page loads, draws its first frame, hides its overlay and runs paper1 at 1×', async ({ browser, served }) => {
  const lab = await openLab(browser, served, { ready: false });
  try {
    const tNavigation = Date.now();
    await lab.page.goto(served, { waitUntil: 'load', timeout: LOAD_MS });
    await test.step('window.dpLab appears and the loading message goes away', () => appears(lab, tNavigation));
    await test.step('the first frame is drawn (performance.marks dp-lab-first-frame, dp-lab-first-paint)', () => firstFrame(lab));
    await test.step('the error overlay #dp_fault is in the page and hidden', async () => {
      const ov = await lab.overlay();
      expect(ov, JSON.stringify(ov)).toMatchObject({ exists: true, visible: false });
    });
    await test.step('the app starts on paper1, running at 1×', async () => {
      // A fresh browser profile: the default UI state runs at 1× (a paused start is a failure).
      const s = await lab.state();
      const seen = `scenario ${s.scenario}, running ${s.running}, speed ${s.speed}, error ${s.error}`;
      expect(s.scenario, seen).toBe('paper1');
      expect(s.running === true && s.speed === 1 && !s.error, seen).toBe(true);
    });
    await test.step('at start the app is alive: t advances and the plots are redrawn', () => aliveAtStart(lab));
  } finally {
    await lab.close();
  }
});

async function appears(lab, tNavigation) {
  await lab.waitFor(() => typeof window.dpLab === 'object' && window.dpLab !== null, null, 'window.dpLab', LOAD_MS);
  measure('load_s', (Date.now() - tNavigation) / 1000);
  await lab.waitFor(() => !document.getElementById('loading_text'), null, 'the loading message is removed', LOAD_MS);
}

async function firstFrame(lab) {
  // src/app/mod.rs marks the end of the first frame's ui(); startTime counts from the navigation.
  await lab.waitFor(() => performance.getEntriesByName('dp-lab-first-paint').length > 0, null, 'the first-paint mark', LOAD_MS);
  measure('first_frame_s', await lab.page.evaluate(() => performance.getEntriesByName('dp-lab-first-frame')[0].startTime / 1000));
  measure('first_paint_s', await lab.page.evaluate(() => performance.getEntriesByName('dp-lab-first-paint')[0].startTime / 1000));
  // The start-up's milestones [s since navigation]: the wasm's fetch (Resource Timing; compiled
  // as it streams in), `main` running (compiled and instantiated), eframe's WebGL painter made,
  // the app made (src/main.rs), the first frame's ui() done, the first frame handed to the
  // screen (src/app/frame.rs). Each is present and in that order.
  const marks = await lab.page.evaluate(() => {
    const wasm = performance.getEntriesByType('resource').find((e) => e.name.endsWith('_bg.wasm'));
    const at = (name) => performance.getEntriesByName(name)[0]?.startTime ?? null;
    return {
      wasm_fetch_start: wasm?.fetchStart ?? null,
      wasm_fetched: wasm?.responseEnd ?? null,
      main: at('dp-lab-main'),
      context: at('dp-lab-context'),
      app: at('dp-lab-app'),
      first_frame: at('dp-lab-first-frame'),
      first_paint: at('dp-lab-first-paint'),
    };
  });
  const order = Object.values(marks);
  expect(order.every((v) => typeof v === 'number') && order.every((v, i) => i === 0 || v >= order[i - 1]), JSON.stringify(marks)).toBe(true);
  measure('startup_s', Object.fromEntries(Object.entries(marks).map(([k, v]) => [k, Number((v / 1000).toFixed(3))])));
}

async function aliveAtStart(lab) {
  const alive = await lab.expectAlive('at start, 1×');
  measure('t_advance', alive.t);
  measure('start_changed_pixels', alive.changed);
  // Animation frames per second over one second of the page's clock: a figure, not a condition.
  measure(
    'raf_per_s',
    await lab.page.evaluate(
      () =>
        new Promise((resolve) => {
          let n = 0;
          const t0 = performance.now();
          const tick = () => {
            n += 1;
            if (performance.now() - t0 < 1000) requestAnimationFrame(tick);
            else resolve(Number((n / ((performance.now() - t0) / 1000)).toFixed(1)));
          };
          requestAnimationFrame(tick);
        }),
    ),
  );
}

test('a click on Pause takes effect in the next frame; at 1× the run keeps up with the clock', async ({ app: lab }) => {
  await lab.reset('preset=paper1&speed=1');
  // Frames counted in the page: from the click's pointerup on the canvas to the first frame
  // whose state is paused. eframe reads the click in its next frame; a counter called before
  // eframe's callback in that frame sees it one frame later, hence ≤ 2.
  const [bx, by, bw, bh] = JSON.parse(await lab.call('layout')).run_button;
  await lab.page.evaluate(() => {
    const w = window;
    w.__clickFrames = { frame: 0, up: null, upMs: 0, seen: null, seenMs: 0 };
    const c = w.__clickFrames;
    document.getElementById('the_canvas_id').addEventListener('pointerup', () => {
      if (c.up === null) Object.assign(c, { up: c.frame, upMs: performance.now() });
    }, { capture: true, once: true });
    const tick = () => {
      c.frame += 1;
      if (c.up !== null && c.seen === null && JSON.parse(w.dpLab.state()).running === false) {
        Object.assign(c, { seen: c.frame, seenMs: performance.now() });
      }
      if (c.seen === null) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  await lab.page.mouse.click(bx + bw / 2, by + bh / 2);
  await lab.waitFor(() => window.__clickFrames.seen !== null, null, 'the click on Pause seen in a frame');
  const c = await lab.page.evaluate(() => window.__clickFrames);
  measure('click_to_effect', { frames: c.seen - c.up, ms: Math.round(c.seenMs - c.upMs) });
  expect(c.seen - c.up, `frames from the click to the paused state: ${JSON.stringify(c)}`).toBeLessThanOrEqual(2);
  await lab.page.mouse.click(bx + bw / 2, by + bh / 2);
  await lab.waitState((s) => s.running === true && s.speed === 1, 'running at 1× again after a second click');
  // Simulated seconds per wall second at 1× over 5 s of the page's clock: a figure.
  const ratio = await lab.page.evaluate(
    () =>
      new Promise((resolve) => {
        const t0 = JSON.parse(window.dpLab.state()).t;
        const w0 = performance.now();
        setTimeout(() => resolve((JSON.parse(window.dpLab.state()).t - t0) / ((performance.now() - w0) / 1000)), 5000);
      }),
  );
  measure('realtime_at_1x', Number(ratio.toFixed(3)));
});

test('dpLab.frameStats() reports the frames of the last 2 s, as the native window prints them', async ({ app: lab }) => {
  await lab.reset('preset=paper1&speed=1');
  // The app's part of a frame (ui(), the steps in it, eframe's CPU time with tessellation and the
  // WebGL calls); what the browser then spends drawing is in web/trace.mjs's trace.
  let line = '';
  await expect
    .poll(async () => (line = await lab.call('frameStats')).startsWith('frame stats: '), { message: 'a frame stats line', timeout: 90_000 })
    .toBe(true);
  const f = Object.fromEntries(line.slice('frame stats: '.length).split(' ').map((kv) => kv.split('=')));
  for (const k of ['frames', 'fps', 'ui_ms_mean', 'advance_ms_mean', 'plots_ms_mean', 'cpu_ms_mean', 'frame_ms_mean']) {
    expect(Number.isFinite(Number(f[k])), `${k} in ${line}`).toBe(true);
  }
  expect(Number(f.frames) > 0 && Number(f.ui_ms_mean) >= Number(f.plots_ms_mean) && Number(f.plots_ms_mean) > 0 && Number(f.cpu_ms_mean) >= Number(f.advance_ms_mean), line).toBe(true);
  measure('frame_stats', line.slice('frame stats: '.length));
});

test('stand-alone paper1 runs (window.wasmBindings.DpLab) take 20 000 steps each to t = 1000 s', async ({ app: lab }) => {
  // The core's speed in this browser on stand-alone instances (reported, never checked). The app is
  // paused meanwhile so that its frames are not drawn between the runs. The first run is partly
  // in V8's baseline compiler; the figure to compare with native is the median of the others.
  const bench = await lab.page.evaluate((runs) => {
    const B = window.wasmBindings;
    if (!B || typeof B.DpLab !== 'function') return null;
    window.dpLab.speed(0);
    const out = [];
    for (let i = 0; i < runs; i++) {
      const one = new B.DpLab();
      const t0 = performance.now();
      const n = one.step(20000);
      const ms = performance.now() - t0;
      const st = JSON.parse(one.state());
      one.free();
      out.push({ steps: n, ms, t: st.t, error: st.error });
    }
    window.dpLab.speed(1);
    return out;
  }, 7);
  expect(bench, 'window.wasmBindings.DpLab is a function').not.toBeNull();
  const rate = (r) => (r.steps / r.ms) * 1000;
  const warm = bench.slice(1).map(rate).sort((a, b) => a - b);
  measure('wasm_run_ms', bench.map((r) => Number(r.ms.toFixed(1))));
  measure('wasm_steps_per_s_first', Math.round(rate(bench[0])));
  measure('wasm_steps_per_s', Math.round(warm[Math.floor(warm.length / 2)]));
  for (const r of bench) expect(r.steps === 20000 && Math.abs(r.t - 1000) < 1e-6 && !r.error, JSON.stringify(r)).toBe(true);
});

test('at 100× paper1 reaches its dynamical phase, where the corrector off for 70 s lets the wave-frequency thrust through', async ({ app: lab }) => {
  const on = await test.step('at 100× paper1 reaches its dynamical phase (t > 320 s)', async () => {
    await lab.reset('preset=paper1&speed=0');
    return dynamicalPhase(lab);
  });
  await test.step('with the corrector off for 70 s the wave-frequency thrust in surge and yaw grows > 100×', () => correctorOff(lab, on));
  // The README's picture of the page: paper1 with the corrector switched off.
  await test.step('a screenshot of the page is not blank', async () => {
    const shot = await lab.page.screenshot({ type: 'png' });
    writeOut('web.png', shot, 'screenshot-web.png');
    const st = imageStats(shot);
    measure('screenshot', { size: `${st.width}x${st.height}`, colours: st.colours, std: Number(st.std.toFixed(1)) });
    expect(st.colours, JSON.stringify(st)).toBeGreaterThanOrEqual(64);
    expect(st.std, JSON.stringify(st)).toBeGreaterThanOrEqual(8);
  });
});

/** Runs the open paper1 run past 320 s and pauses it in its dynamical phase; returns that state. */
async function dynamicalPhase(lab) {
  expect(await lab.call('speed', 100)).toBe('');
  const t0 = Date.now();
  await lab.waitState((s) => s.t > 320, 't > 320 s at 100×', 10 * 60_000);
  expect(await lab.call('speed', 0), 'dpLab.speed(0) pauses').toBe('');
  measure('wall_s_to_320', (Date.now() - t0) / 1000);
  // One slow frame at 100× advances tens of seconds, so the run stops somewhere past 320 s.
  // paper1's set-point steps at 500 s, and the PD law answers it for about 100 s: the fit over
  // the last four wave periods is the wave's response again only from about 650 s. When the
  // 70 s of the next step would reach 500 s, or the run stopped before 650 s, it is first
  // stepped (deterministically) to 650 s.
  const tPaused = (await lab.state()).t;
  if (tPaused + 70 >= 500 && tPaused < 650) await lab.call('step', Math.ceil((650 - tPaused) / 0.05));
  const on = await lab.state();
  const seen = `t ${on.t}, mode ${on.mode}, running ${on.running}, ω̂ ${on.omega_hat}, ω ${on.omega}, wave_thrust_amp ${JSON.stringify(on.wave_thrust_amp)}`;
  expect(on.running, seen).toBe(false);
  expect(on.mode, seen).toBe('dynamical');
  expect(Array.isArray(on.wave_thrust_amp), seen).toBe(true);
  measure('dynamical', { t: on.t, omega_hat: on.omega_hat, wave_thrust_amp: on.wave_thrust_amp });
  writeOut('web-dynamical.png', await lab.page.screenshot({ type: 'png' }));
  return on;
}

/** Switches the corrector off in the paused dynamical phase `on` for exactly 70 s. */
async function correctorOff(lab, on) {
  const r = await lab.call('set', 'corrector.mode', 'off');
  expect(r, "dpLab.set('corrector.mode', 'off')").toBe('');
  const tOff = (await lab.state()).t;
  // Exactly 70 s (≈ 5 wave periods of 13.8 s; the amplitude is fitted over the last 4), stepped
  // while paused: at a speed the run could overshoot into the next event.
  expect(await lab.call('step', 1400)).toBe(1400);
  const off = await lab.state();
  expect(off.mode, `mode at t = ${off.t} s, ${off.t - tOff} s after the switch`).toBe('off');
  const ratio = off.wave_thrust_amp.map((a, i) => a / on.wave_thrust_amp[i]);
  measure('wave_thrust_ratio_off_on', ratio.map((x) => Number(x.toFixed(1))));
  const seen = `${JSON.stringify(on.wave_thrust_amp)} → ${JSON.stringify(off.wave_thrust_amp)}`;
  expect(ratio[0], `X (surge) ${seen}`).toBeGreaterThan(100);
  expect(ratio[2], `N (yaw) ${seen}`).toBeGreaterThan(100);
}

test('the sea switches to JONSWAP and back while running, without a restart', async ({ app: lab }) => {
  await lab.reset('preset=paper1&t=10&speed=1');
  const before = await lab.state();
  expect(await lab.call('set', 'wave.spectrum', 'jonswap')).toBe('');
  await lab.call('step', 400);
  const irregular = await lab.state();
  const seen = `spectrum ${irregular.spectrum}, t ${before.t} → ${irregular.t}, error ${irregular.error}`;
  expect(irregular.spectrum === 'jonswap' && irregular.t > before.t && irregular.error === null, seen).toBe(true);
  const aw = irregular.sample.eta_w_x / JSON.parse(await lab.call('get', 'wave.amplitude'))[0];
  expect(Number.isFinite(aw), `η_w,x/A = ${aw}`).toBe(true);
  expect(await lab.call('set', 'wave.spectrum', 'regular')).toBe('');
  await lab.call('step', 1);
  expect((await lab.state()).spectrum).toBe('regular');
});

test('a bad key and a bad value are refused with a message naming them, and the page runs on at 1×', async ({ app: lab }) => {
  await lab.reset('preset=paper1&speed=0');
  const bad = await lab.call('set', 'no.such.key', '1');
  expect(bad, cut(bad)).toContain('no.such.key');
  const badValue = await lab.call('set', 'estimator.h', '4.01');
  expect(badValue, cut(badValue)).toContain('estimator.h');
  // After the bad calls the page resumes at 1× and is alive.
  expect(await lab.call('speed', 1)).toBe('');
  await lab.expectAlive('after the bad calls');
});

