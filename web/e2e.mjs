// Browser end-to-end check of the DP Lab page: Playwright (playwright-core) drives Debian's
// headless Chromium, which draws eframe's WebGL2 canvas in software (SwiftShader).
//
//   node web/e2e.mjs http://127.0.0.1:PORT/      (web/run-e2e.sh builds, serves and calls this)
//
// What it checks, through the page's own API `window.dpLab` (src/web_api.rs):
//  1. the page loads with no console error or page error, the loading message goes away, the
//     canvas is drawn (frames are requested) and simulated time t advances at 1×;
//  2. at 100× the run gets well into the dynamical phase of paper1 (t > 300 s; the corrector
//     switches from astatic to dynamical at 200 s);
//  3. switching the corrector off (`dpLab.set('corrector.mode', 'off')` returns "") lets the
//     wave-frequency thrust through: after 70 simulated s (≈ 5 wave periods) its fitted amplitude
//     is > 100× larger in surge (X) and yaw (N) — the paper's claim, seen on the page;
//  4. a bad key gives a non-empty error naming it and does not break the page;
//  5. a screenshot of the page is not blank (PNG decoded here: distinct colours, pixel spread);
//  6. with WebGL or WebAssembly taken away, or the wasm file blocked, the page says so in
//     words; with WebGL 2 taken away (WebGL 1 left) the app still runs.
//
// Writes web/out/web.png, web/out/web-dynamical.png and web/out/e2e.json; with
// UPDATE_SCREENSHOTS=1 also copies web.png to assets/screenshot-web.png (the README's picture).
// Exit code 0 = all checks passed.

import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '..');
const OUT = path.join(HERE, 'out');
const URL_ = process.argv[2] || process.env.E2E_URL || 'http://127.0.0.1:8080/';
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
// Wall-clock limits [ms]. Software WebGL on 2 shared cores is slow; these are generous.
const LOAD_TIMEOUT = 90_000;
const RUN_TIMEOUT = 240_000;

const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--enable-unsafe-swiftshader',
  '--use-angle=swiftshader',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-dev-shm-usage',
];

const measured = { url: URL_ };
let failures = 0;

function log(msg) {
  console.log(`[e2e] ${msg}`);
}
function check(ok, what) {
  console.log(`[e2e] ${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
  return ok;
}
function fmt(x) {
  return typeof x === 'number' ? x.toExponential(3) : String(x);
}

// --- a small PNG decoder (8-bit grey/RGB/RGBA, not interlaced: what Chromium writes) -----------
function decodePng(buf) {
  const sig = Buffer.from([137, 80, 78, 71, 13, 10, 26, 10]);
  if (!buf.subarray(0, 8).equals(sig)) throw new Error('not a PNG');
  let off = 8;
  let width = 0, height = 0, depth = 0, colorType = 0, interlace = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off);
    const type = buf.toString('ascii', off + 4, off + 8);
    const data = buf.subarray(off + 8, off + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      depth = data[8];
      colorType = data[9];
      interlace = data[12];
    } else if (type === 'IDAT') {
      idat.push(data);
    } else if (type === 'IEND') {
      break;
    }
    off += 12 + len;
  }
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[colorType];
  if (depth !== 8 || !channels || interlace !== 0) {
    throw new Error(`unsupported PNG (depth ${depth}, colour type ${colorType}, interlace ${interlace})`);
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const px = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = px.subarray(y * stride, (y + 1) * stride);
    const prev = y > 0 ? px.subarray((y - 1) * stride, y * stride) : Buffer.alloc(stride);
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? row[i - channels] : 0;
      const b = prev[i];
      const c = i >= channels ? prev[i - channels] : 0;
      let v = src[i];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      } else if (filter !== 0) throw new Error(`bad PNG filter ${filter}`);
      row[i] = v & 255;
    }
  }
  return { width, height, channels, px };
}

// Distinct colours and the standard deviation of the luminance, over the whole image.
function imageStats(png) {
  const { width, height, channels, px } = decodePng(png);
  const colours = new Set();
  let sum = 0, sum2 = 0;
  const n = width * height;
  for (let i = 0; i < n; i++) {
    const o = i * channels;
    const r = px[o], g = channels >= 3 ? px[o + 1] : r, b = channels >= 3 ? px[o + 2] : r;
    colours.add((r << 16) | (g << 8) | b);
    const l = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    sum += l;
    sum2 += l * l;
  }
  const mean = sum / n;
  return { width, height, colours: colours.size, mean, std: Math.sqrt(Math.max(0, sum2 / n - mean * mean)) };
}

// --- the page ------------------------------------------------------------------------------------
async function newContext(browser) {
  return browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
}

function watchErrors(page, errors) {
  page.on('console', (msg) => {
    // eframe's WebLogger prints Rust's log::error! as a console warning that starts with ERROR.
    if (msg.type() === 'error' || /^ERROR\b|panicked at/.test(msg.text())) {
      errors.push(`console.${msg.type()}: ${msg.text()}`);
    }
  });
  page.on('pageerror', (err) => errors.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => errors.push(`request failed: ${req.url()} (${req.failure()?.errorText})`));
  page.on('response', (res) => {
    if (res.status() >= 400) errors.push(`HTTP ${res.status()}: ${res.url()}`);
  });
}

async function state(page) {
  const text = await page.evaluate(() => window.dpLab.state());
  return JSON.parse(text);
}

// Polls `dpLab.state()` until `pred(state)` holds; returns that state.
async function waitState(page, pred, what, timeoutMs) {
  const t0 = Date.now();
  let s = null;
  while (Date.now() - t0 < timeoutMs) {
    s = await state(page);
    if (s.error) throw new Error(`the simulation stopped: ${s.error}`);
    if (pred(s)) return s;
    await page.waitForTimeout(100);
  }
  throw new Error(`timed out after ${timeoutMs / 1000} s waiting for ${what}; last state ${JSON.stringify(s)}`);
}

async function mainCheck(browser) {
  const context = await newContext(browser);
  const page = await context.newPage();
  const errors = [];
  watchErrors(page, errors);

  const tLoad0 = Date.now();
  await page.goto(URL_, { waitUntil: 'load' });
  await page.waitForFunction(() => typeof window.dpLab === 'object' && window.dpLab !== null, null, {
    timeout: LOAD_TIMEOUT,
  });
  measured.load_s = (Date.now() - tLoad0) / 1000;
  log(`window.dpLab is there after ${measured.load_s.toFixed(1)} s`);
  await page.waitForFunction(() => !document.getElementById('loading_text'), null, { timeout: LOAD_TIMEOUT });
  check(true, 'the loading message was removed');

  // Frames: count requestAnimationFrame callbacks for 2 s (eframe repaints continuously while
  // the simulation runs).
  const frames = await page.evaluate(
    () =>
      new Promise((resolve) => {
        let n = 0;
        const t0 = performance.now();
        const tick = () => {
          n += 1;
          if (performance.now() - t0 < 2000) requestAnimationFrame(tick);
          else resolve(n / ((performance.now() - t0) / 1000));
        };
        requestAnimationFrame(tick);
      }),
  );
  measured.fps = frames;
  check(frames > 1, `frames are drawn (${frames.toFixed(1)} frames/s in headless software WebGL)`);

  // The core's speed in this browser, on a separate session (trunk exposes the wasm-bindgen
  // exports as window.wasmBindings): a whole paper1 run of 20 000 steps. Reported, not checked
  // beyond being far above what 100× needs (2 000 steps/s).
  const bench = await page.evaluate(() => {
    const B = window.wasmBindings;
    if (!B || typeof B.DpLab !== 'function') return null;
    const api = new B.DpLab();
    const t0 = performance.now();
    const n = api.step(20000);
    const ms = performance.now() - t0;
    api.free();
    return { steps: n, ms };
  });
  if (bench) {
    measured.wasm_steps_per_s = (bench.steps / bench.ms) * 1000;
    check(
      bench.steps === 20000 && measured.wasm_steps_per_s > 20000,
      `a standalone paper1 run (20 000 steps) takes ${bench.ms.toFixed(0)} ms in the page: ${measured.wasm_steps_per_s.toFixed(0)} steps/s`,
    );
  } else {
    log('window.wasmBindings.DpLab is not there: the core speed is not measured');
  }

  // 1. t advances at 1×.
  const s0 = await state(page);
  check(s0.scenario === 'paper1', `starts on paper1 (scenario ${s0.scenario}, mode ${s0.mode})`);
  if (!s0.running) {
    log('the app started paused: setting speed 1');
    check((await page.evaluate(() => window.dpLab.speed(1))) === '', 'dpLab.speed(1) returns ""');
  }
  const t1 = (await state(page)).t;
  await page.waitForTimeout(2000);
  const t2 = (await state(page)).t;
  measured.t_advance = [t1, t2];
  check(t2 > t1, `simulated time advances at 1×: t ${t1.toFixed(2)} s → ${t2.toFixed(2)} s in 2 s of wall time`);

  // 2. 100× to the dynamical phase. The run is paused (speed 0) while the state is read and a
  // screenshot is taken, so that what is read is what the picture shows.
  const speed = (x) => page.evaluate((x) => window.dpLab.speed(x), x);
  check((await speed(100)) === '', 'dpLab.speed(100) returns ""');
  const tRun0 = Date.now();
  await waitState(page, (s) => s.t > 320, 't > 320 s', RUN_TIMEOUT);
  check((await speed(0)) === '', 'dpLab.speed(0) pauses');
  measured.wall_s_to_320 = (Date.now() - tRun0) / 1000;
  const on = await state(page);
  log(`t = ${on.t.toFixed(1)} s after ${measured.wall_s_to_320.toFixed(1)} s of wall time at 100×`);
  check(on.mode === 'dynamical', `the corrector is dynamical at t = ${on.t.toFixed(1)} s (mode ${on.mode}, ω̂ = ${on.omega_hat.toFixed(4)} rad/s, ω = ${on.omega} rad/s)`);
  check(Array.isArray(on.wave_thrust_amp), `wave_thrust_amp is reported (${JSON.stringify(on.wave_thrust_amp)})`);
  measured.on = { t: on.t, mode: on.mode, omega_hat: on.omega_hat, wave_thrust_amp: on.wave_thrust_amp };
  fs.writeFileSync(path.join(OUT, 'web-dynamical.png'), await page.screenshot({ type: 'png' }));

  // 3. Corrector off, then 70 simulated s (≈ 5 wave periods of 13.8 s; the amplitude is fitted
  // over the last 4).
  const setOff = await page.evaluate(() => window.dpLab.set('corrector.mode', 'off'));
  check(setOff === '', `dpLab.set('corrector.mode', 'off') returns "" (got ${JSON.stringify(setOff)})`);
  const tOff = (await state(page)).t;
  // 100× for 45 s, then 10× so that the pause lands just after tOff + 70 s (a poll takes a few
  // hundred ms of wall time) and the 100 s plot window in the screenshot shows the switch.
  await speed(100);
  await waitState(page, (s) => s.t > tOff + 45, `t > ${(tOff + 45).toFixed(0)} s`, RUN_TIMEOUT);
  await speed(10);
  await waitState(page, (s) => s.t > tOff + 70, `t > ${(tOff + 70).toFixed(0)} s`, RUN_TIMEOUT);
  await speed(0);
  const off = await state(page);
  check(off.mode === 'off', `the corrector is off at t = ${off.t.toFixed(1)} s, ${(off.t - tOff).toFixed(1)} s after the switch (mode ${off.mode})`);
  measured.off = { t_switch: tOff, t: off.t, mode: off.mode, wave_thrust_amp: off.wave_thrust_amp };
  if (Array.isArray(on.wave_thrust_amp) && Array.isArray(off.wave_thrust_amp)) {
    const ratio = off.wave_thrust_amp.map((a, i) => a / on.wave_thrust_amp[i]);
    measured.ratio = ratio;
    for (const [i, axis] of [[0, 'X (surge)'], [1, 'Y (sway)'], [2, 'N (yaw)']]) {
      const line = `${axis}: ${fmt(on.wave_thrust_amp[i])} → ${fmt(off.wave_thrust_amp[i])}, ×${ratio[i].toFixed(1)}`;
      if (i === 1) log(`wave-frequency thrust amplitude ${line} (not checked)`);
      else check(ratio[i] > 100, `wave-frequency thrust amplitude ${line} (> ×100)`);
    }
  } else {
    check(false, 'wave_thrust_amp is reported after switching off');
  }

  // 5. Screenshot (paused: the plots show the switch), not blank.
  const shot = await page.screenshot({ type: 'png' });
  fs.writeFileSync(path.join(OUT, 'web.png'), shot);
  const st = imageStats(shot);
  measured.screenshot = st;
  check(
    st.colours >= 64 && st.std >= 8,
    `the screenshot is not blank (${st.width}×${st.height}, ${st.colours} colours, luminance std ${st.std.toFixed(1)})`,
  );
  if (process.env.UPDATE_SCREENSHOTS === '1') {
    fs.copyFileSync(path.join(OUT, 'web.png'), path.join(ROOT, 'assets', 'screenshot-web.png'));
    log('updated assets/screenshot-web.png');
  }
  check((await speed(100)) === '', 'dpLab.speed(100) resumes');

  // 4. A bad key.
  const bad = await page.evaluate(() => window.dpLab.set('no.such.key', '1'));
  check(bad !== '' && bad.includes('no.such.key'), `a bad key is refused with a message naming it: ${bad.slice(0, 80)}…`);
  const badValue = await page.evaluate(() => window.dpLab.set('estimator.h', '4.01'));
  check(badValue.includes('estimator.h'), `a bad value is refused: ${badValue}`);
  const tb1 = (await state(page)).t;
  await page.waitForTimeout(1000);
  const after = await state(page);
  check(after.t > tb1 && !after.error, `the page still runs after the bad calls (t ${tb1.toFixed(1)} → ${after.t.toFixed(1)} s)`);

  measured.errors = errors.slice();
  check(errors.length === 0, `no console error, page error or failed request${errors.length ? ':\n  ' + errors.join('\n  ') : ''}`);
  await context.close();
}

// 6. The page explains itself when it cannot run, and runs on WebGL 1 when WebGL 2 is missing
// (eframe falls back by itself).
function hideContexts(ctx, types) {
  return ctx.addInitScript((types) => {
    const orig = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
      return types.includes(type) ? null : orig.call(this, type, ...rest);
    };
  }, types);
}

async function fallbackChecks(browser) {
  const cases = [
    {
      name: 'without WebGL',
      expect: /WebGL/,
      setup: (ctx) => hideContexts(ctx, ['webgl2', 'webgl', 'experimental-webgl']),
    },
    {
      name: 'without WebAssembly',
      expect: /needs WebAssembly/,
      setup: (ctx) => ctx.addInitScript(() => delete window.WebAssembly),
    },
    {
      name: 'when the wasm fails to load',
      expect: /failed to load/i,
      setup: (ctx) => ctx.route(/\.wasm$/, (route) => route.abort()),
    },
  ];
  for (const c of cases) {
    const context = await newContext(browser);
    await c.setup(context);
    const page = await context.newPage();
    await page.goto(URL_, { waitUntil: 'load' });
    let text = '';
    try {
      await page.waitForFunction(
        (re) => {
          const el = document.getElementById('loading_text');
          return el && new RegExp(re, 'i').test(el.innerText);
        },
        c.expect.source,
        { timeout: 30_000 },
      );
      text = await page.evaluate(() => document.getElementById('loading_text').innerText);
    } catch {
      text = await page.evaluate(() => document.getElementById('loading_text')?.innerText ?? '(no #loading_text)');
    }
    const oneLine = text.replace(/\s+/g, ' ').trim();
    check(c.expect.test(text), `${c.name}, the page says so: “${oneLine.slice(0, 120)}”`);
    await context.close();
  }

  // WebGL 1 only: the app starts and runs.
  const context = await newContext(browser);
  await hideContexts(context, ['webgl2']);
  const page = await context.newPage();
  const errors = [];
  watchErrors(page, errors);
  await page.goto(URL_, { waitUntil: 'load' });
  let ok = false;
  try {
    await page.waitForFunction(() => window.dpLab && !document.getElementById('loading_text'), null, {
      timeout: LOAD_TIMEOUT,
    });
    const t1 = (await state(page)).t;
    await page.waitForTimeout(1000);
    ok = (await state(page)).t > t1 && errors.length === 0;
  } catch (e) {
    errors.push(String(e));
  }
  check(ok, `with WebGL 1 only, the app starts and runs${errors.length ? ': ' + errors.join('; ') : ''}`);
  await context.close();
}

async function main() {
  fs.mkdirSync(OUT, { recursive: true });
  log(`${URL_} in ${CHROMIUM}`);
  // Playwright's launch() starts Chromium on a fresh, empty temporary --user-data-dir of its own
  // (it refuses one in args) and deletes it on close; each check gets its own browser context.
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  log(`Chromium ${browser.version()}`);
  const t0 = Date.now();
  try {
    await mainCheck(browser);
    await fallbackChecks(browser);
  } catch (e) {
    check(false, `unexpected: ${e.stack || e}`);
  } finally {
    await browser.close().catch(() => {});
  }
  measured.wall_s = (Date.now() - t0) / 1000;
  measured.failures = failures;
  fs.writeFileSync(path.join(OUT, 'e2e.json'), JSON.stringify(measured, null, 2) + '\n');
  log(`measured: ${JSON.stringify({ load_s: measured.load_s, fps: measured.fps, wasm_steps_per_s: measured.wasm_steps_per_s, t_advance: measured.t_advance, ratio: measured.ratio })}`);
  log(failures === 0 ? `all checks passed in ${measured.wall_s.toFixed(1)} s` : `${failures} check(s) FAILED`);
  process.exit(failures === 0 ? 0 : 1);
}

main();
