// Fallbacks: with WebGL or WebAssembly taken away, or the wasm file blocked, the page says so in
// words; with WebGL 2 taken away (WebGL 1 left) eframe falls back by itself and the app runs.
// Each case allows the errors its fault logs (`errors`), and no other (lab.mjs, errorCheck).
import { test, expect, openLab, allowErrors, LOAD_MS, STATE_MS } from './lab.mjs';

function hideContexts(context, types) {
  return context.addInitScript((types) => {
    const orig = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
      return types.includes(type) ? null : orig.call(this, type, ...rest);
    };
  }, types);
}

const CASES = [
  { name: 'without WebGL', expect: /WebGL/, errors: /DP Lab failed to start: .*WebGL/, setup: (c) => hideContexts(c, ['webgl2', 'webgl', 'experimental-webgl']) },
  { name: 'without WebAssembly', expect: /needs WebAssembly/, errors: /^page error: WebAssembly is not defined$/, setup: (c) => c.addInitScript(() => delete window.WebAssembly) },
  {
    name: 'when the wasm fails to load',
    expect: /failed to load/i,
    errors: /_bg\.wasm \(net::ERR_FAILED\)|^console\.error: Failed to load resource: net::ERR_FAILED$|^page error: Failed to fetch$/,
    setup: (c) => c.route(/\.wasm$/, (route) => route.abort()),
  },
];

for (const c of CASES) {
  test(`${c.name}, the page says so`, async ({ browser, served }) => {
    allowErrors(c.errors);
    const lab = await openLab(browser, served, { ready: false });
    try {
      await c.setup(lab.context);
      await lab.page.goto(served, { waitUntil: 'load', timeout: LOAD_MS });
      const said = await lab.page
        .waitForFunction(
          (re) => {
            const el = document.getElementById('loading_text');
            return el && new RegExp(re, 'i').test(el.innerText);
          },
          c.expect.source,
          { timeout: STATE_MS },
        )
        .then(() => true, () => false);
      const text = await lab.page.evaluate(() => document.getElementById('loading_text')?.innerText ?? '(no #loading_text)');
      expect(said, `the page says: “${text.replace(/\s+/g, ' ').trim().slice(0, 200)}”`).toBe(true);
    } finally {
      await lab.close();
    }
  });
}

test('with WebGL 1 only, the app starts and runs', async ({ browser, served }) => {
  const lab = await openLab(browser, served, { ready: false });
  try {
    await hideContexts(lab.context, ['webgl2']);
    await lab.goto(served);
    const t1 = (await lab.state()).t;
    await lab.waitState((s) => s.t > t1, `t advances past ${t1} s`);
  } finally {
    await lab.close();
  }
});
