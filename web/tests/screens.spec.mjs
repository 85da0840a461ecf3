// The classroom's screen sizes not covered by the tablet suite: a projector's 1920×1080 and a
// phone's 390×844 (touch). Each is laid out and running, and is photographed for the README
// (web/out/screen-*.png; UPDATE_SCREENSHOTS=1 copies them to assets/). On the phone a vertical
// swipe that starts on a number scrolls the drawer and leaves the scenario as it was. Each size's
// tests share the worker's page of that size (`app`); each test opens the run it needs.
import { test, expect, writeOut } from './lab.mjs';

for (const [w, h, touch] of [[1920, 1080, false], [390, 844, true]]) {
  test.describe(`${w}×${h}`, () => {
    test.use({ appOptions: { viewport: { width: w, height: h }, ...(touch ? { hasTouch: true, isMobile: true } : {}) } });
    const layout = async (T) => JSON.parse(await T.call('layout'));

    test('it runs and is photographed', async ({ app: T }) => {
      await T.reset('preset=paper1&speed=10');
      await T.waitState((s) => s.t >= 60, 'simulated time at 60 s');
      const lay = await layout(T);
      expect(lay.window[0] > 0.9 * w, JSON.stringify(lay.window)).toBe(true);
      writeOut(`screen-${w}x${h}.png`, await T.page.screenshot({ type: 'png' }), `screenshot-${w}x${h}.png`);
    });

    if (touch) {
      test('a vertical swipe on a number scrolls and edits nothing', async ({ app: T }) => {
        await T.reset('preset=paper1&t=10&speed=0');
        const lay = await layout(T);
        const box = (lay.numbers || []).find(([name]) => name === 'Wave amplitude x');
        expect(box, JSON.stringify(lay.numbers)).toBeTruthy();
        const [, [x, y, bw, bh]] = box;
        const before = await T.call('link');
        const cdp = await T.context.newCDPSession(T.page);
        const at = (dy) => [{ x: x + bw / 2, y: y + bh / 2 + dy }];
        // A frame of the page between two moves, as a finger gives it (a state: two animation frames).
        const frame = () => T.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
        await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
        await frame();
        for (let k = 1; k <= 8; k++) {
          await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(-15 * k) });
          await frame();
        }
        await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
        await frame();
        await frame();
        // The swipe edited nothing, and the drawer followed the finger: the number moved up with
        // it by most of the 120 px (less egui's few points before a press is decidedly a drag).
        expect(await T.call('link')).toBe(before);
        const after = (await layout(T)).numbers?.find(([name]) => name === 'Wave amplitude x');
        expect(after, 'the number is still on screen').toBeTruthy();
        const moved = y - after[1][1];
        expect(moved >= 90 && moved <= 125, `the drawer scrolled ${moved} px for a 120 px swipe`).toBe(true);
      });
    }
  });
}
