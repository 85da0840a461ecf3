// Tablets: at 1024×768 and 768×1024 with touch emulation the layout is the compact one, the
// Run/Pause button is a touch target, a tap pauses and resumes, a touch drag moves the ω slider
// with the finger, a vertical swipe on a slider scrolls the drawer instead, a tap on the map moves
// the set-point, the plots are redrawn while running (web/out/tablet-*.png). Each size's tests
// share the worker's page of that size and touch context (`app`); each test opens the run it needs.
import { test, expect, writeOut, MIN_CHANGED_PIXELS, STATE_MS } from './lab.mjs';

const layout = async (T) => JSON.parse(await T.call('layout'));

/** paper1 running at 1× with the drawer's Controls tab shown (where a drawer has tabs). */
async function controls(T) {
  await T.reset('preset=paper1&speed=1');
  const tab = ((await layout(T)).tabs || []).find(([name]) => name === 'tab Controls');
  if (tab) {
    const [tx, ty, tw, th] = tab[1];
    await T.page.touchscreen.tap(tx + tw / 2, ty + th / 2);
  }
  await T.waitFor(() => JSON.parse(window.dpLab.layout()).omega_slider, null, 'the ω slider drawn');
  return layout(T);
}

for (const [w, h, want] of [[1024, 768, 'landscape'], [768, 1024, 'portrait']]) {
  test.describe(`${w}×${h} touch`, () => {
    test.use({ appOptions: { viewport: { width: w, height: h }, hasTouch: true, isMobile: true } });

    test(`the ${want} layout`, async ({ app: T }) => {
      const lay = await layout(T);
      expect(lay.layout, JSON.stringify(lay)).toBe(want);
    });

    test('the Run/Pause button is a touch target ≥ 40 px', async ({ app: T }) => {
      const [, , bw, bh] = (await layout(T)).run_button || [0, 0, 0, 0];
      expect(bw >= 40 && bh >= 40, `${bw}×${bh}`).toBe(true);
    });

    test('the plots keep ≥ 500 px of width and ≥ 40 % of the height', async ({ app: T }) => {
      const [, , pw, ph] = (await layout(T)).plots || [0, 0, 0, 0];
      expect(pw >= 500 && ph >= 0.4 * h, `${pw}×${ph}`).toBe(true);
    });

    test('a touch tap on the button pauses, a second resumes', async ({ app: T }) => {
      const [bx, by, bw, bh] = (await controls(T)).run_button;
      expect((await T.state()).running, 'running before the tap').toBe(true);
      await T.page.touchscreen.tap(bx + bw / 2, by + bh / 2);
      await T.waitState((s) => s.running === false, 'paused after the first tap');
      await T.page.touchscreen.tap(bx + bw / 2, by + bh / 2);
      await T.waitState((s) => s.running === true, 'running after the second tap');
    });

    test('a touch drag of 40 px on the ω slider moves ω with the finger', async ({ app: T }) => {
      const [sx, sy, sw, sh] = (await controls(T)).omega_slider || [0, 0, 0, 0];
      // The rail 0.05 … 1.5 rad/s spans the slider's width less a handle radius (egui: height /
      // 2.5) at each end; the value follows the finger.
      const radius = sh / 2.5;
      expect(sw, `the slider's width against its handle radius ${radius}`).toBeGreaterThan(2 * radius);
      const omega = async () => Number(await T.call('get', 'wave.omega'));
      const w0 = await omega();
      const perPx = (1.5 - 0.05) / (sw - 2 * radius);
      const handle = sx + radius + (w0 - 0.05) / perPx;
      const DRAG_PX = 40;
      const at = (px) => Math.min(1.5, w0 + px * perPx);
      const cdp = await T.context.newCDPSession(T.page);
      const touch = (type, x) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: type === 'touchEnd' ? [] : [{ x, y: sy + sh / 2 }] });
      await touch('touchStart', handle);
      for (let k = 1; k <= 8; k++) await touch('touchMove', handle + (DRAG_PX * k) / 8);
      // The finger stays down at its last place until the app's value has followed it there.
      let seen = w0;
      await expect
        .poll(async () => (seen = await omega()), { message: `ω under the finger ${DRAG_PX} px along`, timeout: STATE_MS })
        .toBeCloseTo(at(DRAG_PX), 1)
        .catch((e) => {
          throw new Error(`ω stayed at ${seen} rad/s, not ${at(DRAG_PX).toFixed(3)} (from ${w0}): ${e.message.split('\n')[0]}`);
        });
      await touch('touchEnd', handle + DRAG_PX);
      const w1 = await omega();
      expect(w1 > w0 + 0.05 && Math.abs(w1 - at(DRAG_PX)) < 0.02, `${w0} → ${w1} rad/s (${at(DRAG_PX).toFixed(3)} ± 0.02 expected)`).toBe(true);
    });

    test('a vertical touch swipe on a slider scrolls the drawer and leaves every value as it was', async ({ app: T }) => {
      // Paused, so that no value moves with the run (the schedules); the run goes on afterwards.
      await controls(T);
      const speed = (await T.state()).speed;
      expect(await T.call('speed', 0)).toBe('');
      const cdp = await T.context.newCDPSession(T.page);
      const touch = (type, x, y) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: type === 'touchEnd' ? [] : [{ x, y }] });
      const lay0 = await layout(T);
      const [, top, , height] = lay0.drawer || [0, 0, 0, 0];
      const SWIPE = 80;
      // The sliders wholly in the drawer's view (each swipe starts on one).
      const inView = (lay0.sliders || []).filter(([, [, y, , h]]) => y >= top && y + h <= top + height);
      expect(inView.length, `sliders in the drawer ${JSON.stringify(lay0.drawer)}: ${JSON.stringify(lay0.sliders)}`).toBeGreaterThan(0);
      for (const [name] of inView) {
        const rail = async () => ((await layout(T)).sliders || []).find(([n]) => n === name)?.[1] || [0, 0, 0, 0];
        const [sx, sy, sw, sh] = await rail();
        const before = await T.allKeys();
        const [x, y] = [sx + sw / 2, sy + sh / 2];
        await touch('touchStart', x, y);
        for (let k = 1; k <= 8; k++) await touch('touchMove', x, y - (SWIPE * k) / 8);
        // The finger stays down until the drawer has followed it up.
        let seen = sy;
        await expect
          .poll(async () => sy - (seen = (await rail())[1]), { message: `${name}: the drawer follows a ${SWIPE} px swipe`, timeout: STATE_MS })
          .toBeGreaterThan(SWIPE - 2)
          .catch((e) => {
            throw new Error(`${name}: the rail moved from y = ${sy} to ${seen} px: ${e.message.split('\n')[0]}`);
          });
        await touch('touchEnd', x, y - SWIPE);
        const after = await T.allKeys();
        const changed = Object.keys(before).filter((k) => before[k] !== after[k]);
        expect(changed, `${name}: the swipe changed ${changed.map((k) => `${k}: ${before[k]} → ${after[k]}`).join(', ')}`).toEqual([]);
      }
      expect(await T.call('speed', speed ?? Infinity)).toBe('');
    });

    test('a touch tap on the vessel map (its drawer tab first) moves the set-point there', async ({ app: T }) => {
      await T.reset('preset=paper1&speed=1');
      const vesselTab = ((await layout(T)).tabs || []).find(([name]) => name.startsWith('tab Vessel'));
      expect(vesselTab, 'the Vessel tab in dpLab.layout().tabs').toBeTruthy();
      const [tx, ty, tw, th] = vesselTab[1];
      await T.page.touchscreen.tap(tx + tw / 2, ty + th / 2);
      // The map wholly inside the drawer, where two successive frames drew it: the first frame of
      // a tab may lay it out before its scroll state settles, and a tap there would miss.
      // (page.evaluate awaits the frames between the two reads; waitFor's predicate would not.)
      const settled = () =>
        T.page.evaluate(async () => {
          const inside = () => {
            const l = JSON.parse(window.dpLab.layout());
            const [, y, w, h] = l.map || [0, 0, 0, 0];
            const [, dy, , dh] = l.drawer || [0, 0, 0, 0];
            return w > 0 && y >= dy && y + h <= dy + dh ? JSON.stringify(l.map) : null;
          };
          const a = inside();
          if (!a) return false;
          await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
          return inside() === a;
        });
      await expect
        .poll(settled, { message: 'the map shown wholly in the drawer, still over two frames', timeout: STATE_MS })
        .toBe(true);
      const [mx, my, mw, mh] = (await layout(T)).map;
      const sp0 = await T.call('get', 'setpoint');
      await T.page.touchscreen.tap(mx + mw * 0.75, my + mh * 0.25);
      await T.waitFor((sp0) => window.dpLab.get('setpoint') !== sp0, sp0, `the set-point moves from ${sp0}`);
    });

    test('the plots are redrawn while running', async ({ app: T }) => {
      await T.reset('preset=paper1&speed=1');
      const [px, py, pw, ph] = (await layout(T)).plots;
      const clip = { x: px + 5, y: py + 5, width: Math.max(10, pw - 10), height: Math.max(10, ph - 10) };
      const alive = await T.expectAlive(`${w}×${h}`, clip);
      expect(alive.changed).toBeGreaterThanOrEqual(MIN_CHANGED_PIXELS);
      writeOut(`tablet-${w}x${h}.png`, await T.page.screenshot({ type: 'png' }), `screenshot-tablet-${w}x${h}.png`);
    });
  });
}
