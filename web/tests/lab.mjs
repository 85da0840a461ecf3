// Shared fixtures and functions of the browser suite: the served page, a page's `window.dpLab`
// handle (src/web_api/), waits on the app's state, the PNG measures (pngjs).
//
// The fixtures of `test` (below): `app`, the worker's app page (opened once per Playwright worker
// and set of browser context options, the option `appOptions`, and shared by the tests that ask
// for them; a test that needs a fresh run opens one with `app.reset(fragment)`); `lab`, a fresh
// page of its own for one test; and `errorCheck`, automatic: at each test's end every page the worker opened (`openLab`, and so
// `app` and `lab`) must have logged no console or page error, no failed request and no HTTP error
// since the last test's end, except what the test allowed (the option `allowedErrors`, or
// `allowErrors(...)` inside the test). No test depends on another having run before it.
//
// Every wait here is a wait for a state of the page (dpLab.state(), the DOM, a redrawn picture)
// with a generous deadline: on a busy two-core machine one frame of software WebGL can take most
// of a second, and a deadline only stops a wait that would otherwise never end.
import { test as base, expect } from '@playwright/test';
import { PNG } from 'pngjs';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export { expect };

const HERE = path.dirname(fileURLToPath(import.meta.url));
export const ROOT = path.resolve(HERE, '..', '..');
export const OUT = path.join(ROOT, 'web', 'out');

/** Deadlines [ms]: a page load (wasm compile + the first frame), and any other awaited state. */
export const LOAD_MS = 240_000;
export const STATE_MS = 90_000;
/** The plot column of the 1280×800 page (left of the map, right of the controls). */
export const PLOT_CLIP = { x: 470, y: 60, width: 480, height: 670 };
/** Differing pixels that make two plot screenshots "different" (a moving trace changes thousands). */
export const MIN_CHANGED_PIXELS = 50;
/** The history ring: 65 536 samples; at dt = 0.05 s it is full at t = 3276.8 s. */
export const HISTORY_SAMPLES = 65536;

export const SOAK_S = Number(process.env.E2E_SOAK_S ?? 180);

/** The lesson the lesson checks run (tests/fixtures/lesson-locks.toml, shared with the native
 * lesson tests): two steps, controls locked. */
export const LESSON_LOCKS = fs.readFileSync(new URL('../../tests/fixtures/lesson-locks.toml', import.meta.url), 'utf8');

/** A lesson link's fragment with literal tokens only (src/lesson/pack.rs reads them as they are:
 * a byte L < 128, then L + 1 bytes), base64url. */
export function lessonFragment(text) {
  const bytes = Buffer.from(text, 'utf8');
  const out = [];
  for (let i = 0; i < bytes.length; i += 128) {
    const run = bytes.subarray(i, i + 128);
    out.push(run.length - 1, ...run);
  }
  return `lesson=${Buffer.from(out).toString('base64url')}`;
}

export function cut(s, n = 160) {
  s = String(s);
  return s.length > n ? `${s.slice(0, n)}… (${s.length} chars)` : s;
}

/** A figure the suite measured: printed at the end by tests/summary-reporter.mjs, never checked. */
export function measure(name, value) {
  test.info().annotations.push({ type: 'measured', description: `${name} = ${JSON.stringify(value)}` });
}

// --- pictures --------------------------------------------------------------------------------------

/** Distinct colours and the standard deviation of the luminance of a PNG. */
export function imageStats(buf) {
  const { width, height, data } = PNG.sync.read(buf);
  const colours = new Set();
  let sum = 0;
  let sum2 = 0;
  const n = width * height;
  for (let o = 0; o < data.length; o += 4) {
    const r = data[o];
    const g = data[o + 1];
    const b = data[o + 2];
    colours.add((r << 16) | (g << 8) | b);
    const l = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    sum += l;
    sum2 += l * l;
  }
  const mean = sum / n;
  return { width, height, colours: colours.size, mean, std: Math.sqrt(Math.max(0, sum2 / n - mean * mean)) };
}

/** Pixels whose colour differs between two PNG screenshots (all of them if the sizes differ). */
export function changedPixels(a, b) {
  const A = PNG.sync.read(a);
  const B = PNG.sync.read(b);
  if (A.width !== B.width || A.height !== B.height) return A.width * A.height;
  let n = 0;
  for (let o = 0; o < A.data.length; o += 4) {
    if (A.data[o] !== B.data[o] || A.data[o + 1] !== B.data[o + 1] || A.data[o + 2] !== B.data[o + 2]) n += 1;
  }
  return n;
}

// --- the page --------------------------------------------------------------------------------------

/** Console errors (eframe's logger prints Rust's log::error! as a warning that starts with ERROR),
 * page errors, failed requests and HTTP errors of `page`, collected into `errors`. */
export function watchErrors(page, errors) {
  page.on('console', (msg) => {
    if (msg.type() === 'error' || /^ERROR\b|panicked at/.test(msg.text())) {
      errors.push(`console.${msg.type()}: ${cut(msg.text(), 400)}`);
    }
  });
  page.on('pageerror', (err) => errors.push(`page error: ${cut(err.message, 400)}`));
  page.on('requestfailed', (req) => errors.push(`request failed: ${req.url()} (${req.failure()?.errorText})`));
  page.on('response', (res) => {
    if (res.status() >= 400) errors.push(`HTTP ${res.status()}: ${res.url()}`);
  });
}

/** Every app page opened in this worker and not yet closed and judged: `errorCheck` judges each
 * one's errors at the end of every test (errors logged between two tests, in a `beforeAll`, go to
 * the next test's). */
const LABS = new Set();
/** The running test's allowed errors (patterns), or null between tests. */
let allowed = null;

/** Allows console or page errors that match `patterns` in the running test (a test that provokes
 * them: a panic, a blocked request). */
export function allowErrors(...patterns) {
  if (!allowed) throw new Error('allowErrors() is for the body of a test');
  allowed.push(...patterns);
}

/** A page of the app and its `window.dpLab`. */
export class Lab {
  constructor(context, page, errors, ownsContext) {
    this.context = context;
    this.page = page;
    this.errors = errors;
    this.ownsContext = ownsContext;
    /** How many of `errors` errorCheck has judged. */
    this.judged = 0;
    this.closed = false;
    LABS.add(this);
  }

  /** A fresh run on the link's `fragment` (dpLab.open: the preset, the run to its `t=`, its
   * `speed=`), with no notice; returns its state. What a test on the worker's page starts from
   * when it needs a known run. */
  async reset(fragment = 'preset=paper1&speed=1') {
    const notice = await this.call('open', `#${fragment}`);
    expect(notice, `dpLab.open('#${fragment}')`).toBe('');
    return this.state();
  }

  /** `dpLab[method](...args)` in the page. */
  call(method, ...args) {
    return this.page.evaluate(({ method, args }) => window.dpLab[method](...args), { method, args });
  }

  async state() {
    return JSON.parse(await this.page.evaluate(() => window.dpLab.state()));
  }

  /** Every key's value as dpLab.get answers it. */
  allKeys() {
    return this.page.evaluate(() => Object.fromEntries(JSON.parse(window.dpLab.keys()).map((k) => [k, window.dpLab.get(k)])));
  }

  /** Polls dpLab.state() until `pred(state)` holds; fails with the last state seen. */
  async waitState(pred, what, timeout = STATE_MS) {
    let last = null;
    await expect
      .poll(
        async () => {
          last = await this.state();
          return pred(last);
        },
        { message: `waiting for ${what}`, timeout },
      )
      .toBe(true)
      .catch((e) => {
        throw new Error(`${what}: not reached in ${timeout / 1000} s; last state ${cut(JSON.stringify(last), 600)}\n${e.message}`);
      });
    return last;
  }

  /** Resolves when the page's `fn(arg)` is truthy; fails naming `what`. */
  async waitFor(fn, arg, what, timeout = STATE_MS) {
    await this.page.waitForFunction(fn, arg, { timeout }).catch((e) => {
      throw new Error(`${what}: not reached in ${timeout / 1000} s (${cut(e.message, 300)})`);
    });
  }

  plotShot(clip = PLOT_CLIP) {
    return this.page.screenshot({ type: 'png', clip });
  }

  /** The app is alive: simulated time advances with no error and the plots are redrawn (two
   * screenshots differ by ≥ MIN_CHANGED_PIXELS). Waits for that state; returns what it saw. */
  async expectAlive(what, clip = PLOT_CLIP) {
    const s1 = await this.state();
    const shot1 = await this.plotShot(clip);
    let s2 = s1;
    let changed = 0;
    await expect
      .poll(
        async () => {
          s2 = await this.state();
          if (s2.error) return `error: ${s2.error}`;
          if (!(s2.t > s1.t)) return `t still ${s2.t} (running ${s2.running})`;
          changed = changedPixels(shot1, await this.plotShot(clip));
          return changed >= MIN_CHANGED_PIXELS ? 'alive' : `${changed} pixels changed`;
        },
        { message: `${what}: t advances and the plots are redrawn`, timeout: STATE_MS },
      )
      .toBe('alive');
    expect(s2.running, `${what}: state().running`).toBe(true);
    return { t: [s1.t, s2.t], changed };
  }

  async overlay() {
    return this.page.evaluate(() => {
      const el = document.getElementById('dp_fault');
      return {
        exists: !!el,
        visible: !!el && !el.hidden && el.getBoundingClientRect().height > 0,
        text: document.getElementById('dp_fault_text')?.textContent ?? '',
      };
    });
  }

  /** Navigates and waits until dpLab is there and the loading message is gone. */
  async goto(url) {
    await this.page.goto(url, { waitUntil: 'load', timeout: LOAD_MS });
    await this.waitFor(
      () => typeof window.dpLab === 'object' && window.dpLab !== null && !document.getElementById('loading_text'),
      null,
      `the app at ${url} is ready (window.dpLab, no loading message)`,
      LOAD_MS,
    );
  }

  /** Freezes the page (`frozen`: hidden, no frame, timer or task runs, as a frozen background
   * tab) or wakes it (`active`), through the DevTools protocol. */
  async lifecycle(state) {
    if (this.closed) return;
    this.cdp ??= await this.context.newCDPSession(this.page);
    await this.cdp.send('Page.setWebLifecycleState', { state });
  }

  async close() {
    this.closed = true;
    if (this.ownsContext) await this.context.close().catch(() => {});
    else await this.page.close().catch(() => {});
  }
}

/** A browser context of its own (a fresh profile: no saved settings) with the app at `url`.
 * With `ready: false` only the page is made (the caller navigates). */
export async function openLab(browser, url, { contextOptions = {}, ready = true } = {}) {
  const context = await browser.newContext({
    viewport: { width: 1280, height: 800 },
    deviceScaleFactor: 1,
    acceptDownloads: true,
    ...contextOptions,
  });
  const page = await context.newPage();
  const errors = [];
  watchErrors(page, errors);
  const lab = new Lab(context, page, errors, true);
  if (ready) await lab.goto(url);
  return lab;
}

/** The served page: web/tests/global-setup.mjs serves dist/ (or E2E_URL names a server). */
export function servedUrl() {
  const url = process.env.E2E_URL;
  if (!url) throw new Error('E2E_URL is not set: run the suite through web/run-e2e.sh or `npx playwright test` in web/');
  return url.split('#')[0];
}

/** The errors of every page in LABS since they were last judged, less the allowed ones. */
function unjudgedErrors(patterns) {
  const out = [];
  for (const lab of LABS) {
    const fresh = lab.errors.slice(lab.judged);
    lab.judged = lab.errors.length;
    out.push(...fresh.filter((e) => !patterns.some((re) => re.test(e))));
    if (lab.closed) LABS.delete(lab);
  }
  return out;
}

export const test = base.extend({
  // The page's address, worker-wide.
  served: [async ({}, use) => use(servedUrl()), { scope: 'worker' }],
  // The browser context options of the test's page `app` (a viewport, touch, a colour scheme;
  // `test.use({ appOptions })`); {} is the configuration's 1280×800.
  appOptions: [{}, { option: true }],
  // The worker's app pages, one per set of context options: the default page for the worker's
  // whole life, and the page of the last other options asked for (a describe block's tests run
  // one after the other, so a block of one size keeps its page while it runs). `idle()` pauses
  // and freezes them all at each test's end (errorCheck), and `get` wakes the one it gives: a page
  // waiting for its next test draws no frames beside the pages of the tests between (a paused
  // app still repaints every 250 ms; a frozen page, as a hidden tab, runs nothing).
  appPages: [
    async ({ browser, served }, use) => {
      const pages = new Map();
      await use({
        async idle() {
          for (const lab of pages.values()) {
            await lab.call('speed', 0).catch(() => {});
            await lab.lifecycle('frozen').catch(() => {});
          }
        },
        async get(options) {
          const key = JSON.stringify(options);
          const open = pages.get(key);
          if (open) {
            await open.lifecycle('active');
            return open;
          }
          for (const [k, lab] of pages) {
            if (k !== '{}') {
              pages.delete(k);
              await lab.close();
            }
          }
          const lab = await openLab(browser, served, { contextOptions: options });
          pages.set(key, lab);
          return lab;
        },
      });
      for (const lab of pages.values()) await lab.close();
    },
    { scope: 'worker' },
  ],
  // The worker's page of the test's `appOptions`, as the last test on it left it but not in a
  // fault (an internal error left by an earlier test is restarted away).
  app: async ({ appPages, appOptions }, use) => {
    const lab = await appPages.get(appOptions);
    if ((await lab.state()).fault) {
      expect(await lab.call('restart')).toBe('');
      await lab.waitState((s) => !s.fault && !s.error, 'the worker page restarted');
    }
    await use(lab);
  },
  // A fresh app page (its own context) for one test, closed after it.
  lab: async ({ browser, served }, use) => {
    const lab = await openLab(browser, served);
    await use(lab);
    await lab.close();
  },
  // Patterns of the console or page errors a test expects (`test.use({ allowedErrors: [...] })`).
  allowedErrors: [[], { option: true }],
  // At each test's end: no unexpected console or page error, failed request or HTTP error in any
  // page of the worker since the last test's end.
  errorCheck: [
    async ({ allowedErrors, appPages }, use) => {
      allowed = [...allowedErrors];
      try {
        await use();
      } finally {
        await appPages.idle();
        const patterns = allowed;
        allowed = null;
        const errors = unjudgedErrors(patterns);
        expect(errors, `console or page errors in the test's pages:\n${errors.slice(0, 10).join('\n')}`).toEqual([]);
      }
    },
    { auto: true },
  ],
});

/** Writes a file into web/out/ (and, with UPDATE_SCREENSHOTS=1, a copy into assets/). */
export function writeOut(name, bytes, assetName = null) {
  fs.mkdirSync(OUT, { recursive: true });
  fs.writeFileSync(path.join(OUT, name), bytes);
  if (assetName && process.env.UPDATE_SCREENSHOTS === '1') fs.copyFileSync(path.join(OUT, name), path.join(ROOT, 'assets', assetName));
}

/** The state's numbers are all finite. */
export function finiteState(s) {
  const nums = [s.t, s.omega, s.omega_hat, s.w_tuned, ...(s.eta || []), ...(s.tau || []), ...(s.eta_star || [])];
  return nums.length >= 13 && nums.every((x) => typeof x === 'number' && Number.isFinite(x));
}
