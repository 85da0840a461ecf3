// Browser end-to-end check of the DP Lab page: Playwright (playwright-core) drives Debian's
// headless Chromium, which draws eframe's WebGL2 canvas in software (SwiftShader).
//
//   node web/e2e.mjs http://127.0.0.1:PORT/      (web/run-e2e.sh builds, serves and calls this)
//
// Every check below can fail. What it checks, through the page's own API `window.dpLab`
// (src/web_api.rs):
//  1. the page loads with no console error or page error, the loading message goes away, the
//     error overlay is hidden, and the app starts RUNNING at 1× (a paused start is a failure):
//     simulated time t advances AND two screenshots of the plot area 2 s apart differ ("alive");
//  2. at 100× the run gets well into the dynamical phase of paper1 (t > 300 s; the corrector
//     switches from astatic to dynamical at 200 s);
//  3. switching the corrector off lets the wave-frequency thrust through: after 70 simulated s
//     its fitted amplitude is > 100× larger in surge (X) and yaw (N) — the paper's claim;
//  4. a bad key or value gives a non-empty error naming it, and the page stays alive;
//  5. a screenshot of the page is not blank (PNG decoded here: distinct colours, pixel spread);
//  6. fuzz: `dpLab.set(key, v)` for every key of `dpLab.keys()` × hostile values, and hostile
//     `get`, `speed`, `preset`, `step`, `set` calls: no call throws, every refusal names its key,
//     every accepted value is inside the core's bounds table (BOUNDS below) and leaves a finite
//     run without error, `dt = 1e-9` is refused; then the page is still alive;
//  7. recovery: `dpLab.__test_panic('api')` throws (the only throw allowed), the overlay shows the
//     message, every method answers "error: internal error: …" (never "busy"), `dpLab.restart()`
//     brings the app back alive with its settings and speed; `__test_panic('frame')` panics an
//     app frame and the overlay's button brings it back;
//  8. soak (E2E_SOAK_S wall seconds, default 180; 0 skips; beside 9–11, in its own context): at
//     maximum speed, sampled every ~5 s,
//     the wasm memory does not grow once the history ring is full, the JS heap's max in the last
//     third is ≤ 1.2 × that of the middle third (after a forced GC), t keeps advancing, no error;
//  9. with WebGL or WebAssembly taken away, or the wasm file blocked, the page says so in
//     words; with WebGL 2 taken away (WebGL 1 left) the app still runs;
// 10. the teacher's workflow (issue 11, `teacherChecks`): a share link opens the same set-up in a
//     fresh browser context (every key of dpLab.get and the state compared), the address bar
//     follows an edit without new history entries, a link beats the saved settings, a bad link
//     opens its preset with a notice naming the keys and a working page, a link typed into the
//     address bar of the open page is opened; CSV/TOML/PNG exports arrive as downloads (the CSV has
//     the spec §15 header, the TOML imports back, the PNG is a picture); a TOML file dropped on the
//     canvas is imported;
// 11. tablets (`tabletChecks`): at 1024×768 and 768×1024 with touch emulation the layout is the
//     compact one, the Run/Pause button is ≥ 40 px high and a touch tap on it pauses and resumes,
//     the plots are redrawn while running (web/out/tablet-*.png).
//
// Timings are reported, never checked (load_s: navigation to a working window.dpLab;
// first_frame_s: navigation to the end of the first frame, the app's performance.mark). Writes
// web/out/web.png, web/out/web-dynamical.png and web/out/e2e.json (every figure, the fuzz
// refusals and failures, the soak samples); with UPDATE_SCREENSHOTS=1 also copies web.png to
// assets/screenshot-web.png (the README's picture).
// Exit code 0 = all checks passed.

import { chromium } from 'playwright-core';
import { CHROMIUM, CHROMIUM_ARGS } from './chromium.mjs';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '..');
const OUT = path.join(HERE, 'out');
const URL_ = process.argv[2] || process.env.E2E_URL || 'http://127.0.0.1:8080/';
const SOAK_S = Number(process.env.E2E_SOAK_S ?? 180);
// Wall-clock limits [ms] (not checks: a limit only stops a wait). Software WebGL on 2 shared
// cores is slow; these are generous.
const LOAD_TIMEOUT = 90_000;
const RUN_TIMEOUT = 240_000;
// The plot column of the 1280×800 page (left of the map, right of the controls): it changes from
// frame to frame while the run advances, whatever the readouts do.
const PLOT_CLIP = { x: 470, y: 60, width: 480, height: 670 };
// Differing pixels that make two plot screenshots "different" (a moving trace changes thousands).
const MIN_CHANGED_PIXELS = 50;
// How long a check waits for what an input or a frame should bring about before it fails [ms]:
// a wait for a condition, never a fixed sleep (the tablet and teacher pages share two cores with
// the soak, and one of their frames can take most of a second).
const SETTLE_MS = 10_000;
// The history ring: 65 536 samples; at dt = 0.05 s it is full at t = 3276.8 s.
const HISTORY_SAMPLES = 65536;


const measured = { url: URL_ };
let failures = 0;
const failed = [];

// Every line carries the wall seconds since the start: where a slow run spends its time.
const T_START = Date.now();
const stamp = () => `[e2e ${((Date.now() - T_START) / 1000).toFixed(1).padStart(5)} s]`;
function log(msg) {
  console.log(`${stamp()} ${msg}`);
}
function check(ok, what) {
  console.log(`${stamp()} ${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) {
    failures += 1;
    failed.push(what.slice(0, 300));
  }
  return ok;
}
function fmt(x) {
  return typeof x === 'number' ? x.toExponential(3) : String(x);
}
function cut(s, n = 160) {
  s = String(s);
  return s.length > n ? `${s.slice(0, n)}… (${s.length} chars)` : s;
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


// Pixels that differ between two PNG screenshots of the same size.
function changedPixels(a, b) {
  const A = decodePng(a), B = decodePng(b);
  if (A.width !== B.width || A.height !== B.height || A.channels !== B.channels) return A.width * A.height;
  let n = 0;
  for (let i = 0, c = A.channels; i < A.px.length; i += c) {
    for (let k = 0; k < Math.min(c, 3); k++) {
      if (A.px[i + k] !== B.px[i + k]) {
        n += 1;
        break;
      }
    }
  }
  return n;
}

// --- the core's bounds table (what `dpLab.set` may accept; see the task's table) ---------------
const BOUNDS = {
  dt: [0.001, 1],
  t_end: ['dt', 1e7],
  'setpoints rows': [1, 1000],
  'setpoints t': [0, 1e7],
  'setpoints x, y': [-1e4, 1e4],
  'setpoints ψ': [-360, 360],
  'wave.amplitude x, y': [0, 100],
  'wave.amplitude ψ': [0, 45],
  'wave.omega, wave.schedule ω': [0.01, 10],
  'wave.noise': [0, 10],
  'wave.noise_hold': ['(0', '1000]', 'multiple of dt'],
  'wave.gamma': [1, 10],
  'wave.components': [1, 1000],
  'wave.band': ['each in [0.1, 10]', 'lo < hi', 'lo ≤ 1 ≤ hi', 'jonswap: hi·max ω < π/dt'],
  'load.d0 |X|, |Y|': 1e8,
  'load.d0 |N|': 1e10,
  'corrector.switch_time': [0, 1e7],
  'corrector.fixed_omega': [0.01, 10],
  'corrector.retune_threshold': [0, 10],
  'estimator.h': ['(0', '100]', 'multiple of dt', 'h/dt ≤ 100000'],
  'estimator.gain': [1e-6, 1e3],
  'estimator.w_lo, w_hi': ['w_lo ∈ [0.01, 10)', 'w_hi ≤ 10', 'w_lo < w_hi', 'w_hi·h < π'],
  'estimator.w_init': ['w_lo', 'w_hi'],
  'estimator.tp': [0.01, 1e4],
  'estimator.eps': [0, 1],
  'estimator.prefilter_zeta': [0.01, 10],
  'controller.kp, kd': 'symmetric, eigenvalues in [1, 1e14]',
  'observer.k1': [1e-6, 1e12],
  'observer.k2': [1e-3, 100],
  all: 'finite',
};

const NON_FINITE = 'non-finite';
// A value of `dpLab.get` (TOML text) as JS: numbers, arrays of numbers, "text", booleans are JSON.
function parseValue(text) {
  try {
    return JSON.parse(text);
  } catch {
    return /\b(nan|inf)\b/i.test(text) ? NON_FINITE : text;
  }
}

function eigenSym3(m) {
  // Jacobi rotations on a copy of a symmetric 3×3 matrix.
  const a = m.map((r) => r.slice());
  for (let sweep = 0; sweep < 50; sweep++) {
    let off = 0;
    for (let p = 0; p < 3; p++) for (let q = p + 1; q < 3; q++) off += a[p][q] * a[p][q];
    if (off < 1e-30 * (a[0][0] ** 2 + a[1][1] ** 2 + a[2][2] ** 2 + 1e-300)) break;
    for (let p = 0; p < 3; p++) {
      for (let q = p + 1; q < 3; q++) {
        if (a[p][q] === 0) continue;
        const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1), s = t * c;
        for (let k = 0; k < 3; k++) {
          const akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (let k = 0; k < 3; k++) {
          const apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
    }
  }
  return [a[0][0], a[1][1], a[2][2]];
}

// Every rule of BOUNDS that the configuration `c` (key → parsed value) breaks.
function boundsViolations(c) {
  const v = [];
  const fin = (x) => typeof x === 'number' && Number.isFinite(x);
  const flat = (x) => (Array.isArray(x) ? x.flat(Infinity) : [x]);
  for (const [k, x] of Object.entries(c)) {
    if (x === NON_FINITE || flat(x).some((y) => typeof y === 'number' && !Number.isFinite(y))) v.push(`${k} is not finite`);
  }
  const inR = (name, x, lo, hi) => {
    if (!fin(x) || x < lo || x > hi) v.push(`${name} = ${x} is outside [${lo}, ${hi}]`);
  };
  const multiple = (name, x, dt) => {
    const q = x / dt;
    if (!(fin(q) && Math.round(q) >= 1 && Math.abs(q - Math.round(q)) <= 1e-6 * Math.max(1, q))) {
      v.push(`${name} = ${x} is not a positive multiple of dt = ${dt}`);
    }
  };
  const vec = (name, n) => {
    const x = c[name];
    if (!Array.isArray(x) || x.length !== n || !x.every(fin)) {
      v.push(`${name} = ${JSON.stringify(x)} is not ${n} finite numbers`);
      return null;
    }
    return x;
  };
  const dt = c.dt;
  inR('dt', dt, 0.001, 1);
  inR('t_end', c.t_end, dt, 1e7);
  const sp = c.setpoints;
  if (!Array.isArray(sp) || sp.length < 1 || sp.length > 1000) v.push(`setpoints has ${sp?.length} rows (1 to 1000)`);
  else {
    sp.forEach((r, i) => {
      if (!Array.isArray(r) || r.length !== 4) return v.push(`setpoints[${i}] = ${JSON.stringify(r)} is not [t, x, y, ψ]`);
      inR(`setpoints[${i}] t`, r[0], 0, 1e7);
      inR(`setpoints[${i}] x`, r[1], -1e4, 1e4);
      inR(`setpoints[${i}] y`, r[2], -1e4, 1e4);
      inR(`setpoints[${i}] ψ`, r[3], -360, 360);
    });
  }
  const A = vec('wave.amplitude', 3);
  if (A) {
    inR('wave.amplitude x', A[0], 0, 100);
    inR('wave.amplitude y', A[1], 0, 100);
    inR('wave.amplitude ψ', A[2], 0, 45);
  }
  inR('wave.omega', c['wave.omega'], 0.01, 10);
  const sched = c['wave.schedule'];
  if (!Array.isArray(sched) || sched.length < 1) v.push(`wave.schedule = ${JSON.stringify(sched)} has no rows`);
  else sched.forEach((r, i) => inR(`wave.schedule[${i}] ω`, Array.isArray(r) ? r[1] : NaN, 0.01, 10));
  inR('wave.noise', c['wave.noise'], 0, 10);
  const hold = c['wave.noise_hold'];
  if (!(fin(hold) && hold > 0 && hold <= 1000)) v.push(`wave.noise_hold = ${hold} is outside (0, 1000]`);
  else multiple('wave.noise_hold', hold, dt);
  if (!['regular', 'jonswap'].includes(String(c['wave.spectrum']).replace(/"/g, ''))) v.push(`wave.spectrum = ${c['wave.spectrum']}`);
  inR('wave.gamma', c['wave.gamma'], 1, 10);
  const nc = c['wave.components'];
  if (!(Number.isInteger(nc) && nc >= 1 && nc <= 1000)) v.push(`wave.components = ${nc} is not an integer in [1, 1000]`);
  const band = vec('wave.band', 2);
  if (band) {
    inR('wave.band lo', band[0], 0.1, 1);
    inR('wave.band hi', band[1], 1, 10);
    if (!(band[0] < band[1])) v.push(`wave.band = ${band} has lo ≥ hi`);
  }
  const d0 = vec('load.d0', 3);
  if (d0) {
    inR('load.d0 X', d0[0], -1e8, 1e8);
    inR('load.d0 Y', d0[1], -1e8, 1e8);
    inR('load.d0 N', d0[2], -1e10, 1e10);
  }
  inR('corrector.switch_time', c['corrector.switch_time'], 0, 1e7);
  inR('corrector.fixed_omega', c['corrector.fixed_omega'], 0.01, 10);
  inR('corrector.retune_threshold', c['corrector.retune_threshold'], 0, 10);
  const h = c['estimator.h'];
  if (!(fin(h) && h > 0 && h <= 100)) v.push(`estimator.h = ${h} is outside (0, 100]`);
  else {
    multiple('estimator.h', h, dt);
    if (h / dt > 100000) v.push(`estimator.h / dt = ${h / dt} > 100000`);
  }
  inR('estimator.gain', c['estimator.gain'], 1e-6, 1e3);
  const lo = c['estimator.w_lo'], hi = c['estimator.w_hi'];
  if (!(fin(lo) && lo >= 0.01 && lo < 10)) v.push(`estimator.w_lo = ${lo} is outside [0.01, 10)`);
  if (!(fin(hi) && hi <= 10)) v.push(`estimator.w_hi = ${hi} is > 10`);
  if (!(lo < hi)) v.push(`estimator.w_lo = ${lo} is not < w_hi = ${hi}`);
  if (!(hi * h < Math.PI)) v.push(`estimator.w_hi·h = ${hi * h} is not < π`);
  inR('estimator.w_init', c['estimator.w_init'], lo, hi);
  inR('estimator.tp', c['estimator.tp'], 0.01, 1e4);
  inR('estimator.eps', c['estimator.eps'], 0, 1);
  inR('estimator.prefilter_zeta', c['estimator.prefilter_zeta'], 0.01, 10);
  for (const k of ['controller.kp', 'controller.kd']) {
    const m = c[k];
    if (!Array.isArray(m) || m.length !== 3 || !m.every((r) => Array.isArray(r) && r.length === 3 && r.every(fin))) {
      v.push(`${k} = ${JSON.stringify(m)} is not a finite 3×3 matrix`);
      continue;
    }
    const scale = Math.max(...m.flat().map(Math.abs), 1e-300);
    let sym = true;
    for (let i = 0; i < 3; i++) for (let j = 0; j < i; j++) if (Math.abs(m[i][j] - m[j][i]) > 1e-9 * scale) sym = false;
    if (!sym) v.push(`${k} is not symmetric`);
    else {
      const ev = eigenSym3(m);
      if (!ev.every((e) => e >= 1 * (1 - 1e-9) && e <= 1e14 * (1 + 1e-9))) {
        v.push(`${k} has eigenvalues ${ev.map((e) => e.toExponential(3)).join(', ')} outside [1, 1e14]`);
      }
    }
  }
  const k1 = vec('observer.k1', 3);
  if (k1) k1.forEach((x, i) => inR(`observer.k1[${i}]`, x, 1e-6, 1e12));
  const k2 = vec('observer.k2', 3);
  if (k2) k2.forEach((x, i) => inR(`observer.k2[${i}]`, x, 1e-3, 100));
  return v;
}

// --- the page ------------------------------------------------------------------------------------
async function newContext(browser) {
  return browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
}

function watchErrors(page, errors) {
  page.on('console', (msg) => {
    // eframe's WebLogger prints Rust's log::error! as a console warning that starts with ERROR.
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

async function state(page) {
  const text = await page.evaluate(() => window.dpLab.state());
  return JSON.parse(text);
}

const api = (page, method, ...args) => page.evaluate(({ method, args }) => window.dpLab[method](...args), { method, args });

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

const plotShot = (page) => page.screenshot({ type: 'png', clip: PLOT_CLIP });

// The app is alive: over `ms` of wall time simulated time advances, with no error, and the plot
// area is redrawn (two screenshots differ).
// One second: a frame or two is enough to see t advance and the plots move (thousands of pixels
// change in a second at 1×), and the browser check waits here eight times.
async function checkAlive(page, what, ms = 1000) {
  const s1 = await state(page);
  const shot1 = await plotShot(page);
  await page.waitForTimeout(ms);
  let s2 = await state(page);
  let shot2 = await plotShot(page);
  let changed = changedPixels(shot1, shot2);
  // Beside the soak and the other contexts' pages, one frame of this page can take longer than
  // `ms`: it is looked at again, up to SETTLE_MS in all; a page that stays still still fails.
  for (const t0 = Date.now(); !(s2.t > s1.t && changed >= MIN_CHANGED_PIXELS) && Date.now() - t0 < SETTLE_MS; ) {
    await page.waitForTimeout(500);
    s2 = await state(page);
    shot2 = await plotShot(page);
    changed = changedPixels(shot1, shot2);
  }
  const ok1 = check(
    !s1.error && !s2.error && s2.running === true && s2.t > s1.t,
    `${what}: running, t advances ${s1.t?.toFixed?.(2)} → ${s2.t?.toFixed?.(2)} s in ${ms / 1000} s or a little more (error ${JSON.stringify(s2.error ?? null)})`,
  );
  const ok2 = check(
    changed >= MIN_CHANGED_PIXELS,
    `${what}: the plots are redrawn (${changed} of ${PLOT_CLIP.width * PLOT_CLIP.height} pixels changed)`,
  );
  return { ok: ok1 && ok2, t: [s1.t, s2.t], changed };
}

async function overlay(page) {
  return page.evaluate(() => {
    const el = document.getElementById('dp_fault');
    return {
      exists: !!el,
      visible: !!el && !el.hidden && el.getBoundingClientRect().height > 0,
      text: document.getElementById('dp_fault_text')?.textContent ?? '',
    };
  });
}

async function mainCheck(browser) {
  const context = await newContext(browser);
  const page = await context.newPage();
  const errors = [];
  // Errors that the recovery section provokes on purpose (and only those), removed from `errors`.
  const provoked = [];
  watchErrors(page, errors);

  const tLoad0 = Date.now();
  await page.goto(URL_, { waitUntil: 'load' });
  await page.waitForFunction(() => typeof window.dpLab === 'object' && window.dpLab !== null, null, {
    timeout: LOAD_TIMEOUT,
  });
  measured.load_s = (Date.now() - tLoad0) / 1000;
  log(`window.dpLab is there after ${measured.load_s.toFixed(1)} s`);
  const gone = await page
    .waitForFunction(() => !document.getElementById('loading_text'), null, { timeout: LOAD_TIMEOUT })
    .then(() => true, () => false);
  check(gone, 'the loading message was removed');
  // The first drawn frame: src/app/mod.rs marks the end of the first frame's ui() (eframe paints
  // it in the same animation frame); its startTime counts from the navigation.
  const firstFrame = await page
    .waitForFunction(() => performance.getEntriesByName('dp-lab-first-frame').length > 0, null, { timeout: LOAD_TIMEOUT })
    .then(() => page.evaluate(() => performance.getEntriesByName('dp-lab-first-frame')[0].startTime / 1000), () => null);
  if (check(firstFrame !== null, `the first frame is drawn ${firstFrame?.toFixed?.(2)} s after navigation (performance.mark dp-lab-first-frame)`)) {
    measured.first_frame_s = firstFrame;
  }
  const ov0 = await overlay(page);
  check(ov0.exists && !ov0.visible, `the error overlay #dp_fault is in the page and hidden (${JSON.stringify(ov0)})`);

  // 1. The app starts running (fresh browser profile: the default UI state runs at 1×).
  const s0 = await state(page);
  check(s0.scenario === 'paper1', `starts on paper1 (scenario ${s0.scenario}, mode ${s0.mode})`);
  check(s0.running === true && s0.speed === 1 && !s0.error, `starts running at 1× (running ${s0.running}, speed ${s0.speed})`);
  const alive0 = await checkAlive(page, 'at start, 1×');
  measured.t_advance = alive0.t;
  measured.start_changed_pixels = alive0.changed;

  // Frame rate (reported, not checked).
  measured.raf_per_s = await page.evaluate(
    () =>
      new Promise((resolve) => {
        let n = 0;
        const t0 = performance.now();
        const tick = () => {
          n += 1;
          if (performance.now() - t0 < 1000) requestAnimationFrame(tick);
          else resolve(n / ((performance.now() - t0) / 1000));
        };
        requestAnimationFrame(tick);
      }),
  );

  // The core's speed in this browser, on separate sessions (trunk exposes the wasm-bindgen
  // exports as window.wasmBindings): whole paper1 runs of 20 000 steps (speed reported only, never
  // checked). The first run is partly in V8's baseline compiler (Liftoff) until its optimising
  // tier has compiled the hot functions; the figure compared with native (criterion, warmed up
  // too) is the median of the runs after it.
  const BENCH_RUNS = 7;
  // The app is paused meanwhile: its frames would be drawn (by software WebGL, in the GPU
  // process, on the other core) between the runs.
  const bench = await page.evaluate((runs) => {
    const B = window.wasmBindings;
    if (!B || typeof B.DpLab !== 'function') return null;
    window.dpLab.speed(0);
    const out = [];
    for (let i = 0; i < runs; i++) {
      const lab = new B.DpLab();
      const t0 = performance.now();
      const n = lab.step(20000);
      const ms = performance.now() - t0;
      const st = JSON.parse(lab.state());
      lab.free();
      out.push({ steps: n, ms, t: st.t, error: st.error });
    }
    window.dpLab.speed(1);
    return out;
  }, BENCH_RUNS);
  if (check(bench !== null, 'window.wasmBindings.DpLab is there (a stand-alone API)')) {
    const rate = (r) => (r.steps / r.ms) * 1000;
    const warm = bench.slice(1).map(rate).sort((a, b) => a - b);
    measured.wasm_steps_per_s_first = rate(bench[0]);
    measured.wasm_steps_per_s = warm[Math.floor(warm.length / 2)];
    measured.wasm_run_ms = bench.map((r) => Number(r.ms.toFixed(1)));
    check(
      bench.every((r) => r.steps === 20000 && Math.abs(r.t - 1000) < 1e-6 && !r.error),
      `${BENCH_RUNS} stand-alone paper1 runs take 20 000 steps each to t = 1000 s ` +
        `(${measured.wasm_run_ms.join(', ')} ms: first ${measured.wasm_steps_per_s_first.toFixed(0)} ` +
        `steps/s, then a median of ${measured.wasm_steps_per_s.toFixed(0)} steps/s)`,
    );
  }

  // 2. 100× to the dynamical phase. The run is paused (speed 0) while the state is read and a
  // screenshot is taken, so that what is read is what the picture shows.
  const speed = (x) => api(page, 'speed', x);
  check((await speed(100)) === '', 'dpLab.speed(100) returns ""');
  const tRun0 = Date.now();
  await waitState(page, (s) => s.t > 320, 't > 320 s', RUN_TIMEOUT);
  check((await speed(0)) === '', 'dpLab.speed(0) pauses');
  measured.wall_s_to_320 = (Date.now() - tRun0) / 1000;
  // At 100× one slow frame (software WebGL, two shared cores) advances tens of seconds, so the run
  // stops somewhere past 320 s. paper1's second set-point at 500 s is a step the PD law answers
  // for about 100 s: the fit over the last four periods is the wave's response again only from
  // about 650 s (`dp-sim run --window 595:650`: 42 N, 147 N·m in surge and yaw; 545:600: 425 N, 9 560 N·m).
  // When the 70 s of step 3 would reach 500 s, or the run stopped before 650 s, it is first
  // stepped (deterministic) to 650 s. (A run here failed so: paused at 388.9 s, the 70 s run at
  // 100× then 10× overshot to 514.5 s, and the fit was still waiting; perhaps stop 19's failure.)
  const tPaused = (await state(page)).t;
  const SETPOINT_CHANGE_S = 500;
  const SETTLED_S = 650;
  if (tPaused + 70 >= SETPOINT_CHANGE_S && tPaused < SETTLED_S) {
    const n = Math.ceil((SETTLED_S - tPaused) / 0.05);
    log(`paused at t = ${tPaused.toFixed(1)} s, within 70 s of the set-point change at 500 s: ${n} steps to ${SETTLED_S} s`);
    await api(page, 'step', n);
  }
  const on = await state(page);
  log(`t = ${on.t.toFixed(1)} s after ${measured.wall_s_to_320.toFixed(1)} s of wall time at 100×`);
  check(on.running === false, 'paused: state().running is false');
  check(on.mode === 'dynamical', `the corrector is dynamical at t = ${on.t.toFixed(1)} s (mode ${on.mode}, ω̂ = ${on.omega_hat.toFixed(4)} rad/s, ω = ${on.omega} rad/s)`);
  check(Array.isArray(on.wave_thrust_amp), `wave_thrust_amp is reported (${JSON.stringify(on.wave_thrust_amp)})`);
  measured.on = { t: on.t, mode: on.mode, omega_hat: on.omega_hat, wave_thrust_amp: on.wave_thrust_amp };
  fs.writeFileSync(path.join(OUT, 'web-dynamical.png'), await page.screenshot({ type: 'png' }));

  // 3. Corrector off, then 70 simulated s (≈ 5 wave periods of 13.8 s; the amplitude is fitted
  // over the last 4).
  const setOff = await api(page, 'set', 'corrector.mode', 'off');
  check(setOff === '', `dpLab.set('corrector.mode', 'off') returns "" (got ${JSON.stringify(setOff)})`);
  const tOff = (await state(page)).t;
  // Exactly 70 s, stepped while paused: at a speed the run could overshoot into the next event.
  check((await api(page, 'step', 1400)) === 1400, 'dpLab.step(1400): 70 s with the corrector off');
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

  // 4a. The sea switches to JONSWAP and back while running, without a restart (issue 9).
  {
    const before = await state(page);
    const toIrregular = await api(page, 'set', 'wave.spectrum', 'jonswap');
    check(toIrregular === '', `dpLab.set('wave.spectrum', 'jonswap') returns "" (got ${JSON.stringify(toIrregular)})`);
    await api(page, 'step', 400);
    const irregular = await state(page);
    check(
      irregular.spectrum === 'jonswap' && irregular.t > before.t && irregular.error === null,
      `the sea is JONSWAP and the run went on without a restart (t ${before.t.toFixed(1)} → ${irregular.t.toFixed(1)} s)`,
    );
    const aw = irregular.sample.eta_w_x / JSON.parse(await api(page, 'get', 'wave.amplitude'))[0];
    check(Number.isFinite(aw), `the irregular wave is finite (η_w,x/A = ${aw})`);
    const back = await api(page, 'set', 'wave.spectrum', 'regular');
    await api(page, 'step', 1);
    check(back === '' && (await state(page)).spectrum === 'regular', 'and back to the regular sea');
  }

  // 4. A bad key and a bad value; the page stays alive.
  const bad = await api(page, 'set', 'no.such.key', '1');
  check(bad !== '' && bad.includes('no.such.key'), `a bad key is refused with a message naming it: ${cut(bad, 80)}`);
  const badValue = await api(page, 'set', 'estimator.h', '4.01');
  check(badValue.includes('estimator.h'), `a bad value is refused: ${badValue}`);
  check((await speed(1)) === '', 'dpLab.speed(1) resumes');
  await checkAlive(page, 'after the bad calls');

  const nErrorsBeforeFuzz = errors.length;
  await fuzz(page);
  // Checked here, and taken out of the final check (which would count them twice).
  const fuzzErrors = errors.splice(nErrorsBeforeFuzz);
  measured.fuzz.errors = fuzzErrors;
  check(fuzzErrors.length === 0, `no console or page error during the fuzz${fuzzErrors.length ? ` (${fuzzErrors.length}):\n  ` + fuzzErrors.slice(0, 10).join('\n  ') : ''}`);

  const nErrorsBeforeRecovery = errors.length;
  await recovery(page);
  // The recovery section's panics log to the console (eframe's and DP Lab's hooks) and the frame
  // panic is an uncaught RuntimeError: those, and only those, are expected.
  const expected = /__test_panic|internal error|RuntimeError|unreachable|panicked at/;
  const fromRecovery = errors.splice(nErrorsBeforeRecovery);
  provoked.push(...fromRecovery.filter((e) => expected.test(e)));
  errors.push(...fromRecovery.filter((e) => !expected.test(e)));
  measured.provoked_errors = provoked.length;
  check(provoked.length >= 2, `the provoked panics were logged to the console (${provoked.length} lines)`);

  // The soak is a minute of wall time that needs no attention: it runs on this page while the
  // teacher, tablet and fallback checks run in browser contexts of their own (renderer processes
  // of their own, so neither their wasm memory nor their JS heap is the soak's). The caller
  // awaits `soaking` (wrapped in an object: an async function's returned promise would be
  // awaited with it).
  const soaking = (async () => {
    await soak(page);
    measured.errors = errors.slice();
    check(errors.length === 0, `no unexpected console error, page error or failed request${errors.length ? ':\n  ' + errors.slice(0, 20).join('\n  ') : ''}`);
    await context.close();
  })();
  return { soaking };
}

// --- 6. fuzz --------------------------------------------------------------------------------------
const FUZZ_NAMES = [
  'NaN', "'nan'", 'Infinity', "'-inf'", "'1e308'", "'-1e308'", "'1e-320'", "'5e-324'", "''", "' '",
  "'x'.repeat(1e6)", "'[1,2]'", "'[[1,2,3]]'", "'{a=1}'", "'true'", "'0'", "'-1'", "'1e9'", 'Symbol()',
  '10n', '{}', 'null', 'undefined', "'1e-9'",
];

async function installFuzzValues(page) {
  await page.evaluate(() => {
    window.__fuzz = [
      NaN, 'nan', Infinity, '-inf', '1e308', '-1e308', '1e-320', '5e-324', '', ' ',
      'x'.repeat(1e6), '[1,2]', '[[1,2,3]]', '{a=1}', 'true', '0', '-1', '1e9', Symbol('fuzz'),
      10n, {}, null, undefined, '1e-9',
    ];
  });
}

// Hostile calls in the page, one round trip for the lot: each is `dpLab[method](...args)` where
// each arg is a fuzz value index (a number) or a literal in `{lit: x}`, then what `after` asks
// (`key`: read it back; `step`: if accepted, 20 steps and every key read; `reset`: if accepted,
// back to paper1 for the next call). Never throws out of the page. Stops after a call that threw
// or answered an internal error, which the caller recovers from before it sends the rest: the
// results are those of the calls made, in order. (One round trip a call took 16 ms with the
// window check beside the browser's: 20 s for the fuzz.)
async function hostileCalls(page, calls) {
  return page.evaluate((calls) => {
    const lab = window.dpLab;
    const cutS = (s) => (typeof s === 'string' && s.length > 600 ? s.slice(0, 600) + `… (${s.length} chars)` : s);
    const results = [];
    for (const { method, args, after = {} } of calls) {
      const vals = args.map((a) => (typeof a === 'number' ? window.__fuzz[a] : a.lit));
      const out = { threw: null };
      try {
        const r = lab[method](...vals);
        out.type = typeof r;
        out.len = typeof r === 'string' ? r.length : null;
        out.r = cutS(r);
      } catch (e) {
        out.threw = String(e);
      }
      try {
        if (after.key) out.get = cutS(lab.get(after.key));
        if (out.r === '' && after.step) {
          out.steps = lab.step(20);
          out.cfg = Object.fromEntries(JSON.parse(lab.keys()).map((k) => [k, lab.get(k)]));
        }
        out.state = JSON.parse(lab.state());
      } catch (e) {
        out.threw_after = String(e);
      }
      results.push(out);
      if (out.threw || out.threw_after || (typeof out.r === 'string' && out.r.startsWith('error: internal error'))) break;
      if (out.r === '' && after.reset) lab.preset('paper1');
    }
    return results;
  }, calls);
}

function finiteState(s) {
  const nums = [s.t, s.omega, s.omega_hat, s.w_tuned, ...(s.eta || []), ...(s.tau || []), ...(s.eta_star || [])];
  return nums.length >= 13 && nums.every((x) => typeof x === 'number' && Number.isFinite(x));
}

async function fuzz(page) {
  log('fuzz: hostile calls to every dpLab method');
  await installFuzzValues(page);
  const tFuzz0 = Date.now();
  check((await api(page, 'speed', 0)) === '', 'fuzz: paused for the fuzz');
  const keysText = await api(page, 'keys');
  let keys = [];
  try {
    keys = JSON.parse(keysText);
  } catch {}
  check(Array.isArray(keys) && keys.length >= 20 && keys.includes('dt') && keys.includes('estimator.h'), `dpLab.keys() lists the keys (${keys.length}: ${cut(keys.join(', '), 120)})`);

  // The bounds table itself against the presets (else every accepted value would "fail").
  for (const p of ['paper1', 'paper2']) {
    await api(page, 'preset', p);
    const cfg = await page.evaluate(() => Object.fromEntries(JSON.parse(window.dpLab.keys()).map((k) => [k, window.dpLab.get(k)])));
    const v = boundsViolations(Object.fromEntries(Object.entries(cfg).map(([k, x]) => [k, parseValue(x)])));
    check(v.length === 0, `the bounds table holds for ${p}${v.length ? ': ' + v.join('; ') : ''}`);
  }
  await api(page, 'preset', 'paper1');

  const problems = { threw: [], unnamed: [], out_of_bounds: [], bad_run: [], internal: [] };
  const accepted = [];
  let calls = 0, refusals = 0, restarts = 0;
  const recover = async (why) => {
    restarts += 1;
    const r = await page.evaluate(() => window.dpLab.restart('paper1'));
    if (r !== '') log(`fuzz: restart after ${why} answered ${cut(r)}`);
    await page.waitForTimeout(1500);
    await api(page, 'speed', 0);
  };
  const note = (list, line) => {
    list.push(line);
    if (list.length <= 25) log(`fuzz FAIL ${line}`);
  };

  // set(key, v) for every key × every value (and 1e-9 for dt); after an accepted value, paper1
  // again. Judged call by call: `judgeSet` returns the call when the app must be recovered
  // before the next one, else null.
  let dtTiny = null;
  const judgeSet = (key, i, o) => {
    const what = `set(${JSON.stringify(key)}, ${FUZZ_NAMES[i]})`;
    calls += 1;
    if (key === 'dt' && FUZZ_NAMES[i] === "'1e-9'") dtTiny = o;
    if (o.threw || o.threw_after) {
      note(problems.threw, `${what} threw: ${cut(o.threw || o.threw_after, 120)}`);
      return what;
    }
    if (o.type !== 'string') {
      note(problems.threw, `${what} returned a ${o.type}, not text`);
      return null;
    }
    if (o.r !== '') {
      refusals += 1;
      if (o.r.startsWith('error: internal error')) {
        note(problems.internal, `${what}: ${cut(o.r, 160)}`);
        return what;
      } else if (!o.r.includes(key)) {
        note(problems.unnamed, `${what} was refused without naming the key: ${cut(o.r, 160)}`);
      } else if (o.len > 3000) {
        note(problems.unnamed, `${what} was refused with a ${o.len}-char message`);
      }
      return null;
    }
    // Accepted: inside the bounds table, and the run goes on, finite, with no error.
    const cfg = Object.fromEntries(Object.entries(o.cfg || {}).map(([k, x]) => [k, parseValue(x)]));
    const v = boundsViolations(cfg);
    accepted.push({ call: what, value: cut(o.get, 100), violations: v });
    if (v.length) note(problems.out_of_bounds, `${what} was accepted (now ${cut(o.get, 80)}): ${v.join('; ')}`);
    if (o.steps !== 20 || o.state?.error || !finiteState(o.state || {})) {
      note(problems.bad_run, `${what} was accepted (now ${cut(o.get, 80)}) and then the run ${o.state?.error ? 'failed: ' + cut(o.state.error, 120) : `took ${o.steps} of 20 steps / is not finite (t ${o.state?.t})`}`);
    }
    return null;
  };
  for (const key of keys) {
    let todo = FUZZ_NAMES.map((_, i) => i).filter((i) => FUZZ_NAMES[i] !== "'1e-9'" || key === 'dt');
    while (todo.length) {
      const results = await hostileCalls(page, todo.map((i) => ({ method: 'set', args: [{ lit: key }, i], after: { key, step: true, reset: true } })));
      let recoverFrom = null;
      results.forEach((o, j) => {
        recoverFrom = judgeSet(key, todo[j], o);
      });
      if (recoverFrom) await recover(recoverFrom);
      todo = todo.slice(results.length);
    }
  }

  // Hostile get / speed / preset / step / set-key calls: refused with a message naming the
  // method (or key); never a throw.
  const lit = (x) => ({ lit: x });
  const S = { sym: 18, big: 19, obj: 20, nul: 21, und: 22, long: 10, nan: 0, inf: 2 };
  const hostile = [
    ['get', [S.sym], 'get'], ['get', [S.big], 'get'], ['get', [S.obj], 'get'], ['get', [S.nul], 'get'],
    ['get', [S.und], 'get'], ['get', [lit('')], ''], ['get', [S.long], 'xxxx'], ['get', [lit('dt.x')], 'dt.x'],
    ['get', [S.nan], 'get'], ['get', [lit(1)], 'get'],
    ['speed', [S.nan], 'speed'], ['speed', [lit(-1)], 'speed'], ['speed', [lit(-0.001)], 'speed'],
    ['speed', [lit('10')], 'speed'], ['speed', [S.sym], 'speed'], ['speed', [S.big], 'speed'],
    ['speed', [S.obj], 'speed'], ['speed', [S.nul], 'speed'], ['speed', [S.und], 'speed'],
    ['speed', [lit(1e7)], 'speed'], ['speed', [lit(1e308)], 'speed'], ['speed', [lit(-Infinity)], 'speed'],
    ['preset', [lit('paper3')], 'paper3'], ['preset', [lit('')], 'preset'], ['preset', [S.long], 'xxxx'],
    ['preset', [S.sym], 'preset'], ['preset', [S.big], 'preset'], ['preset', [S.obj], 'preset'],
    ['preset', [S.nul], 'preset'], ['preset', [S.und], 'preset'], ['preset', [lit(1)], 'preset'],
    ['step', [lit(-1)], 'step'], ['step', [lit(1.5)], 'step'], ['step', [S.nan], 'step'], ['step', [S.inf], 'step'],
    ['step', [lit(1e6)], 'step'], ['step', [lit(100001)], 'step'], ['step', [lit('10')], 'step'],
    ['step', [S.sym], 'step'], ['step', [S.big], 'step'], ['step', [S.obj], 'step'], ['step', [S.nul], 'step'],
    ['step', [S.und], 'step'],
    ['set', [S.sym, lit('1')], 'key'], ['set', [lit(''), lit('1')], 'unknown key'], ['set', [S.long, lit('1')], 'xxxx'],
    ['set', [S.nul, lit('1')], 'key'], ['set', [S.und, S.und], 'key'], ['set', [lit(5), lit('1')], 'key'],
    ['restart', [S.sym], 'restart'], ['restart', [lit('paper3')], 'paper3'],
    ['__test_panic', [lit('nowhere')], '__test_panic'], ['__test_panic', [S.sym], '__test_panic'],
  ];
  for (const [method, args, mustName] of hostile) {
    const what = `${method}(${args.map((a) => (typeof a === 'number' ? FUZZ_NAMES[a] : JSON.stringify(a.lit) ?? String(a.lit))).join(', ')})`;
    const [o] = await hostileCalls(page, [{ method, args }]);
    calls += 1;
    if (o.threw || o.threw_after) {
      note(problems.threw, `${what} threw: ${cut(o.threw || o.threw_after, 120)}`);
      await recover(what);
      continue;
    }
    refusals += 1;
    if (typeof o.r === 'string' && o.r.startsWith('error: internal error')) {
      note(problems.internal, `${what}: ${cut(o.r, 160)}`);
      await recover(what);
    } else if (o.type !== 'string' || o.r === '' || !o.r.includes(mustName) || o.len > 3000) {
      note(problems.unnamed, `${what} was not refused with a message naming ${JSON.stringify(mustName)}: ${o.type} ${cut(o.r, 160)}`);
    }
  }
  // The accepted speeds and step counts.
  for (const [method, arg, want] of [['speed', Infinity, ''], ['speed', 1e6, ''], ['speed', 0, ''], ['step', 0, 0], ['step', 100000, 100000]]) {
    const r = await api(page, method, arg);
    calls += 1;
    check(r === want, `fuzz: ${method}(${arg}) is accepted (${JSON.stringify(r)})`);
  }
  const afterSteps = await state(page);
  check(!afterSteps.error && finiteState(afterSteps), `fuzz: 100 000 steps in one call leave a finite run (t = ${afterSteps.t} s)`);

  measured.fuzz = {
    calls,
    refusals,
    accepted: accepted.length,
    restarts,
    wall_s: (Date.now() - tFuzz0) / 1000,
    accepted_values: accepted,
    problems,
  };
  log(`fuzz: ${calls} calls, ${refusals} refusals, ${accepted.length} accepted, ${restarts} restarts, in ${measured.fuzz.wall_s.toFixed(1)} s`);
  check(problems.threw.length === 0, `fuzz: no call threw (${problems.threw.length} did${problems.threw.length ? ': ' + problems.threw.slice(0, 5).join(' | ') : ''})`);
  check(problems.internal.length === 0, `fuzz: no call led to an internal error (${problems.internal.length})`);
  check(problems.unnamed.length === 0, `fuzz: every refusal is a message naming its key or method (${problems.unnamed.length} did not)`);
  check(problems.out_of_bounds.length === 0, `fuzz: every accepted value is inside the bounds table (${problems.out_of_bounds.length} outside${problems.out_of_bounds.length ? ': ' + problems.out_of_bounds.slice(0, 5).join(' | ') : ''})`);
  check(problems.bad_run.length === 0, `fuzz: every accepted value leaves a finite run with no error (${problems.bad_run.length} did not)`);
  check(
    dtTiny !== null && !dtTiny.threw && typeof dtTiny.r === 'string' && dtTiny.r !== '' && dtTiny.r.includes('dt') && !dtTiny.r.includes('internal error'),
    `fuzz: set('dt', '1e-9') is refused (${dtTiny ? cut(dtTiny.threw || dtTiny.r, 160) : 'not run'})`,
  );

  // Afterwards: back to paper1 at 1×, alive.
  check((await api(page, 'preset', 'paper1')) === '', "fuzz: dpLab.preset('paper1') restores paper1");
  check((await api(page, 'speed', 1)) === '', 'fuzz: dpLab.speed(1)');
  await checkAlive(page, 'after the fuzz');
  await page.evaluate(() => delete window.__fuzz);
}

// --- 7. recovery from an internal error -----------------------------------------------------------
async function recovery(page) {
  log('recovery: a panic inside a dpLab call, then one inside an app frame');
  check((await api(page, 'set', 'estimator.gain', '0.2')) === '', "recovery: set('estimator.gain', '0.2') before the panic");
  check((await api(page, 'speed', 10)) === '', 'recovery: speed(10) before the panic');
  const mem0 = await api(page, 'memory_bytes');

  let thrown = null;
  try {
    await page.evaluate(() => window.dpLab.__test_panic('api'));
  } catch (e) {
    thrown = String(e.message || e);
  }
  check(thrown !== null && /RuntimeError|unreachable/.test(thrown), `__test_panic('api') throws a RuntimeError (${cut(thrown, 120)})`);
  const ov = await overlay(page);
  check(ov.visible && ov.text.includes("__test_panic('api')") && ov.text.includes('internal error'), `the overlay shows the panic: “${cut(ov.text, 160)}”`);
  const answers = await page.evaluate(() => {
    const lab = window.dpLab;
    const out = {};
    for (const [name, f] of Object.entries({
      state: () => lab.state(),
      set: () => lab.set('estimator.gain', '0.3'),
      get: () => lab.get('estimator.gain'),
      speed: () => lab.speed(1),
      preset: () => lab.preset('paper2'),
      step: () => lab.step(1),
      reset: () => lab.reset(),
      test_panic: () => lab.__test_panic('api'),
    })) {
      try {
        out[name] = f();
      } catch (e) {
        out[name] = `THREW ${e}`;
      }
    }
    return out;
  });
  const st = (() => {
    try {
      return JSON.parse(answers.state);
    } catch {
      return {};
    }
  })();
  check(
    typeof st.error === 'string' && st.error.startsWith('error: internal error: ') && st.error.includes('dpLab.restart()') && st.fault === true,
    `after the panic, state() answers the internal error: ${cut(answers.state, 160)}`,
  );
  const others = Object.entries(answers).filter(([k]) => k !== 'state');
  const notFault = others.filter(([, v]) => typeof v !== 'string' || !v.startsWith('error: internal error: ') || /busy/.test(v));
  check(notFault.length === 0, `after the panic, set/get/speed/preset/step/reset/__test_panic answer the internal error, never "busy"${notFault.length ? ': ' + JSON.stringify(notFault).slice(0, 300) : ''}`);

  const r = await api(page, 'restart');
  check(r === '', `dpLab.restart() returns "" (${cut(r)})`);
  const ov2 = await overlay(page);
  check(!ov2.visible, 'the overlay is hidden after the restart');
  await page.waitForTimeout(1500);
  const s1 = await state(page);
  check(!s1.error && !s1.fault && s1.speed === 10 && s1.scenario === 'paper1', `after the restart: no error, speed 10 kept, paper1 (${cut(JSON.stringify({ t: s1.t, speed: s1.speed, error: s1.error, scenario: s1.scenario }))})`);
  const gain = await api(page, 'get', 'estimator.gain');
  check(gain === '0.2', `after the restart the last valid settings are kept (estimator.gain = ${gain})`);
  await checkAlive(page, 'after dpLab.restart()');

  // A panic inside an app frame; the overlay's button restarts.
  check((await api(page, '__test_panic', 'frame')) === '', "__test_panic('frame') arms the next frame");
  const shown = await page
    .waitForFunction(() => !document.getElementById('dp_fault').hidden, null, { timeout: 15_000 })
    .then(() => true, () => false);
  const ov3 = await overlay(page);
  check(shown && ov3.text.includes("__test_panic('frame')"), `the frame panic shows the overlay: “${cut(ov3.text, 160)}”`);
  const st3 = await state(page);
  check(typeof st3.error === 'string' && st3.error.startsWith('error: internal error') && !/busy/.test(st3.error), `after the frame panic, state() answers the internal error (${cut(st3.error, 120)})`);
  await page.waitForTimeout(500);
  check((await state(page)).fault === true, 'the fault stays until a restart (nothing runs on by itself)');
  let clicked = true;
  await page.click('#dp_fault_restart', { timeout: 5000 }).catch(() => {
    clicked = false;
  });
  check(clicked, 'the overlay button “Restart from the last valid settings” can be clicked');
  await page.waitForFunction(() => document.getElementById('dp_fault').hidden, null, { timeout: SETTLE_MS }).catch(() => {});
  const ov4 = await overlay(page);
  check(!ov4.visible, 'the overlay is hidden after the button restart');
  const s4 = await state(page);
  check(!s4.error && !s4.fault && s4.speed === 10, `after the button restart: no error, speed 10 kept (${cut(JSON.stringify({ t: s4.t, speed: s4.speed, error: s4.error }))})`);
  await checkAlive(page, 'after the overlay button restart');
  measured.recovery = {
    api_throw: cut(thrown, 200),
    overlay_text: cut(ov.text, 300),
    wasm_bytes_before: mem0,
    wasm_bytes_after: await api(page, 'memory_bytes'),
  };
  check((await api(page, 'preset', 'paper1')) === '' && (await api(page, 'speed', 1)) === '', 'recovery: back to paper1 at 1×');
}

// --- 8. soak ---------------------------------------------------------------------------------------
async function soak(page) {
  if (!(SOAK_S > 0)) {
    log('soak: skipped (E2E_SOAK_S=0)');
    return;
  }
  log(`soak: ${SOAK_S} s of wall time at maximum speed`);
  check((await api(page, 'preset', 'paper1')) === '' && (await api(page, 'speed', Infinity)) === '', 'soak: paper1 at speed Infinity');
  const sample = () =>
    page.evaluate(() => {
      if (typeof window.gc === 'function') window.gc();
      const st = JSON.parse(window.dpLab.state());
      return {
        t: st.t,
        error: st.error,
        fault: st.fault,
        wasm: window.dpLab.memory_bytes(),
        heap: performance.memory ? performance.memory.usedJSHeapSize : null,
        gc: typeof window.gc === 'function',
      };
    });
  const t0 = Date.now();
  const samples = [];
  const first = await sample();
  samples.push({ wall: 0, ...first });
  while (Date.now() - t0 < SOAK_S * 1000) {
    await page.waitForTimeout(Math.min(5000, Math.max(100, SOAK_S * 1000 - (Date.now() - t0))));
    samples.push({ wall: (Date.now() - t0) / 1000, ...(await sample()) });
  }
  const n = samples.length;
  const last = samples[n - 1];
  const wall = last.wall;
  const dt = 0.05;
  const fullAt = HISTORY_SAMPLES * dt;
  const errs = samples.filter((s) => s.error || s.fault);
  check(errs.length === 0, `soak: no error in ${n} samples${errs.length ? ': ' + cut(errs[0].error, 160) : ''}`);
  const stalls = samples.slice(1).filter((s, i) => !(s.t > samples[i].t));
  check(stalls.length === 0, `soak: t advances between every two samples (${stalls.length} stalls)`);
  const steady = samples.filter((s, i) => i >= n / 3 && s.t > fullAt);
  const wasmGrowth = steady.length ? Math.max(...steady.map((s) => s.wasm)) - steady[0].wasm : NaN;
  check(
    steady.length >= 2 && wasmGrowth === 0,
    `soak: the wasm memory does not grow once the history is full (t > ${fullAt} s; ${steady.length} samples from t = ${steady[0]?.t?.toFixed(0)} s: ${steady[0]?.wasm} → ${steady[steady.length - 1]?.wasm} bytes)`,
  );
  const third = Math.floor(n / 3);
  const mid = samples.slice(third, 2 * third).map((s) => s.heap).filter((x) => typeof x === 'number');
  const end = samples.slice(2 * third).map((s) => s.heap).filter((x) => typeof x === 'number');
  const midMax = Math.max(...mid), endMax = Math.max(...end);
  check(
    mid.length > 0 && end.length > 0 && endMax <= 1.2 * midMax,
    `soak: the JS heap does not grow (max ${(midMax / 1e6).toFixed(2)} MB in the middle third, ${(endMax / 1e6).toFixed(2)} MB in the last; ≤ +20 %; forced GC ${first.gc})`,
  );
  const heaps = samples.map((s) => s.heap).filter((x) => typeof x === 'number');
  measured.soak = {
    wall_s: wall,
    sim_s: last.t - first.t,
    t_last: last.t,
    steps_per_s: (last.t - first.t) / dt / wall,
    wasm_bytes_first: first.wasm,
    wasm_bytes_last: last.wasm,
    wasm_bytes_steady_first: steady[0]?.wasm ?? null,
    heap_first: first.heap,
    heap_last: last.heap,
    heap_max: Math.max(...heaps),
    heap_max_middle_third: midMax,
    heap_max_last_third: endMax,
    forced_gc: first.gc,
    samples,
  };
  log(`soak: ${wall.toFixed(0)} s wall, ${(last.t - first.t).toFixed(0)} simulated s (${measured.soak.steps_per_s.toFixed(0)} steps/s); wasm ${first.wasm} → ${last.wasm} bytes; JS heap ${(first.heap / 1e6).toFixed(2)} → ${(last.heap / 1e6).toFixed(2)} MB (max ${(measured.soak.heap_max / 1e6).toFixed(2)})`);
  check((await api(page, 'speed', 1)) === '', 'soak: back to 1×');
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
    const advanced = await page
      .waitForFunction((t1) => JSON.parse(window.dpLab.state()).t > t1, t1, { timeout: SETTLE_MS })
      .then(() => true, () => false);
    ok = advanced && errors.length === 0;
  } catch (e) {
    errors.push(String(e));
  }
  check(ok, `with WebGL 1 only, the app starts and runs${errors.length ? ': ' + errors.join('; ') : ''}`);
  await context.close();
}

// --- 10. the teacher's workflow: links, exports, imports ------------------------------------------
const BASE = URL_.split('#')[0];

async function openPage(browser, url, options = {}) {
  const context = options.context || (await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, acceptDownloads: true, ...options.contextOptions }));
  const page = await context.newPage();
  const errors = [];
  watchErrors(page, errors);
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => typeof window.dpLab === 'object' && window.dpLab !== null && !document.getElementById('loading_text'), null, { timeout: LOAD_TIMEOUT });
  return { context, page, errors };
}

// Every key's value as dpLab.get answers it.
const allKeys = (page) => page.evaluate(() => Object.fromEntries(JSON.parse(window.dpLab.keys()).map((k) => [k, window.dpLab.get(k)])));

function sameKeys(a, b) {
  const diff = Object.keys(a).filter((k) => a[k] !== b[k]);
  return { ok: diff.length === 0 && Object.keys(a).length === Object.keys(b).length, diff: diff.map((k) => `${k}: ${cut(a[k], 40)} vs ${cut(b[k], 40)}`) };
}

async function download(page, kind) {
  const [dl, answer] = await Promise.all([page.waitForEvent('download', { timeout: 20_000 }), api(page, 'export', kind)]);
  const file = await dl.path();
  return { answer, name: dl.suggestedFilename(), bytes: fs.readFileSync(file) };
}

async function teacherChecks(browser) {
  log('teacher: share links, exports, imports');
  const fragment = 'preset=paper2&wave.omega=0.3&wave.noise=0.2&corrector.mode=fixed&corrector.fixed_omega=0.455&speed=10';
  const A = await openPage(browser, `${BASE}#${fragment}`);
  const sA = await state(A.page);
  check(sA.scenario === 'paper2' && sA.speed === 10 && sA.notice === '' && sA.running, `a link opens its set-up: paper2 at 10×, no notice (scenario ${sA.scenario}, speed ${sA.speed}, notice ${JSON.stringify(sA.notice)})`);
  const modeA = await api(A.page, 'get', 'corrector.mode');
  const omegaA = await api(A.page, 'get', 'wave.omega');
  check(modeA === '"fixed"' && omegaA === '0.3', `the link's keys are set (corrector.mode ${modeA}, wave.omega ${omegaA})`);
  const histLen0 = await A.page.evaluate(() => history.length);
  check((await api(A.page, 'set', 'estimator.gain', '0.2')) === '', "an edit: set('estimator.gain', '0.2')");
  const followed = await A.page.waitForFunction(() => location.hash.includes('estimator.gain=0.2'), null, { timeout: 10_000 }).then(() => true, () => false);
  const hashA = await A.page.evaluate(() => location.hash);
  const histLen1 = await A.page.evaluate(() => history.length);
  check(followed && histLen1 === histLen0, `the address bar follows the edit without new history entries (${cut(hashA, 200)}; history ${histLen0} → ${histLen1})`);
  const link = await api(A.page, 'link');
  check(link.startsWith(BASE) && link.includes('#preset=paper2') && link.includes('estimator.gain=0.2'), `dpLab.link() is the page address with the fragment: ${cut(link, 200)}`);
  measured.link = link;
  check(link.length < 2000, `the link is short (${link.length} characters)`);
  const keysA = await allKeys(A.page);

  // The same link in a fresh context (another browser profile: no saved settings).
  const B = await openPage(browser, link);
  const sB = await state(B.page);
  const keysB = await allKeys(B.page);
  const same = sameKeys(keysA, keysB);
  check(same.ok, `the link opens the same set-up in a fresh browser context (${Object.keys(keysB).length} keys compared${same.diff.length ? ': ' + same.diff.slice(0, 5).join('; ') : ''})`);
  check(sB.scenario === sA.scenario && sB.speed === sA.speed && sB.mode === sA.mode && sB.notice === '', `… and the same state (scenario ${sB.scenario}, speed ${sB.speed}, mode ${sB.mode})`);
  await checkAlive(B.page, 'the page opened from the link');

  // Saved settings come back without a link, and a link beats them. The app saves every 5 s.
  check((await api(B.page, 'preset', 'paper1')) === '' && (await api(B.page, 'set', 'estimator.gain', '0.3')) === '', 'other settings: paper1 with estimator.gain 0.3');
  const saved = await B.page
    .waitForFunction(() => /^gain = 0\.3$/m.test(localStorage.getItem('dp_lab.scenario') || ''), null, { timeout: 50_000, polling: 1000 })
    .then(() => true, () => false);
  check(saved, 'the app saved those settings (localStorage dp_lab.scenario)');
  const reload = async (url) => {
    await B.page.goto('about:blank');
    await B.page.goto(url, { waitUntil: 'load' });
    await B.page.waitForFunction(() => window.dpLab && !document.getElementById('loading_text'), null, { timeout: LOAD_TIMEOUT });
  };
  await reload(BASE);
  const restored = await state(B.page);
  const gain = await api(B.page, 'get', 'estimator.gain');
  const hashB = await B.page.waitForFunction(() => location.hash.length > 1, null, { timeout: 10_000 }).then(() => B.page.evaluate(() => location.hash), () => '');
  check(saved && restored.scenario === 'paper1' && gain === '0.3', `without a link the saved settings are restored (scenario ${restored.scenario}, gain ${gain})`);
  check(hashB.includes('preset=paper1') && hashB.includes('estimator.gain=0.3'), `… and the address bar shows their link (${cut(hashB, 120)})`);
  await reload(link);
  const keysB2 = await allKeys(B.page);
  const beats = sameKeys(keysA, keysB2);
  check(beats.ok, `a link beats the saved settings${beats.diff.length ? ': ' + beats.diff.slice(0, 3).join('; ') : ''}`);
  check(B.errors.length === 0, `no console error in the link pages${B.errors.length ? ': ' + B.errors.slice(0, 5).join('; ') : ''}`);
  await B.context.close();

  // A bad link: the preset, a notice naming each bad key, a working page; the link stays in the bar.
  const bad = 'preset=paper2&wave.omega=99&corrector.mode=sideways';
  const C = await openPage(browser, `${BASE}#${bad}`);
  const sC = await state(C.page);
  check(sC.scenario === 'paper2' && sC.notice.includes('wave.omega') && sC.notice.includes('corrector.mode'), `a bad link opens paper2 with a notice naming the keys: “${cut(sC.notice, 200)}”`);
  const keysC = await allKeys(C.page);
  check((await api(C.page, 'preset', 'paper2')) === '', 'preset paper2 (to compare)');
  const p2 = sameKeys(keysC, await allKeys(C.page));
  check(p2.ok, `… it is paper2 as it is${p2.diff.length ? ': ' + p2.diff.slice(0, 3).join('; ') : ''}`);
  const alive = await checkAlive(C.page, 'the page opened from a bad link');
  check(alive.ok, 'a bad link leaves a working page');
  // A link typed into the address bar of the open page.
  await C.page.evaluate(() => (location.hash = '#preset=paper1&wave.noise=0.1&speed=100'));
  const opened = await C.page.waitForFunction(() => JSON.parse(window.dpLab.state()).speed === 100, null, { timeout: 10_000 }).then(() => true, () => false);
  const noise = await api(C.page, 'get', 'wave.noise');
  const sC2 = await state(C.page);
  check(opened && sC2.scenario === 'paper1' && noise === '0.1' && sC2.notice === '', `a link typed into the address bar is opened (scenario ${sC2.scenario}, noise ${noise}, speed ${sC2.speed})`);
  check(C.errors.length === 0, `no console error after the bad link${C.errors.length ? ': ' + C.errors.slice(0, 5).join('; ') : ''}`);
  await C.context.close();

  // Exports: downloads through a Blob, as the Share menu does them.
  check((await api(A.page, 'speed', 0)) === '', 'exports: paused');
  const csv = await download(A.page, 'csv');
  const csvText = csv.bytes.toString('utf8');
  const csvLines = csvText.trim().split('\n');
  check(csv.answer === '' && csv.name.endsWith('.csv') && csvLines[0].startsWith('t,eta_x_m,eta_y_m,eta_psi_rad') && csvLines[0].includes(',w_tuned,mode,') && csvLines[0].endsWith(',u6_N') && csvLines.length > 10, `the CSV export downloads ${csv.name}: ${csvLines.length - 1} rows, the spec §15 header then the thrusts u1_N … u6_N`);
  const cols = csvLines[0].split(',').length;
  check(csvLines.slice(1).every((l) => l.split(',').length === cols), `every CSV row has the ${cols} columns`);
  const toml = await download(A.page, 'toml');
  const tomlText = toml.bytes.toString('utf8');
  check(toml.name.endsWith('.toml') && tomlText.includes('dp-sim run --config') && tomlText.includes('[wave]'), `the TOML export downloads ${toml.name} (${tomlText.length} bytes)`);
  const png = await download(A.page, 'png');
  let pngOk = false;
  let pngInfo = '';
  try {
    const st = imageStats(png.bytes);
    pngOk = st.width > 200 && st.height > 200 && st.colours >= 16;
    pngInfo = `${st.width}×${st.height}, ${st.colours} colours`;
  } catch (e) {
    pngInfo = String(e);
  }
  check(png.name.endsWith('.png') && pngOk && png.bytes.includes(Buffer.from('Description')), `the PNG export downloads ${png.name}, a captioned picture of the plots (${pngInfo})`);
  fs.writeFileSync(path.join(OUT, 'export-plots.png'), png.bytes);
  check((await api(A.page, 'export', 'pdf')).includes('csv, csv_all, toml, png'), 'export("pdf") is refused naming the kinds');
  // The TOML imports back: the same keys.
  check((await api(A.page, 'preset', 'paper1')) === '', 'paper1 before the import');
  const imported = await api(A.page, 'import_toml', tomlText);
  const keysImported = await allKeys(A.page);
  const back = sameKeys(Object.fromEntries(Object.entries(keysA).filter(([k]) => k !== 'estimator.gain')), Object.fromEntries(Object.entries(keysImported).filter(([k]) => k !== 'estimator.gain')));
  check(imported === '' && back.ok && keysImported['estimator.gain'] === '0.2', `the exported TOML imports back to the same set-up (${imported || 'ok'}${back.diff.length ? ': ' + back.diff.slice(0, 3).join('; ') : ''})`);
  const badImport = await api(A.page, 'import_toml', '[wave]\nnoise = 0.1\namplitude = [1, 2]\n');
  check(badImport.includes('line 3') && badImport.includes('wave.amplitude'), `a bad TOML is refused naming key and line: ${cut(badImport, 160)}`);
  // A file dropped on the canvas (the drag-and-drop path of eframe and the app).
  const dropped = tomlText.replace(/^name = .*$/m, 'name = "dropped-lab"');
  await A.page.evaluate((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'lab.toml', { type: 'application/toml' }));
    const canvas = document.getElementById('the_canvas_id');
    canvas.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
    canvas.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, dropped);
  const droppedOk = await A.page.waitForFunction(() => JSON.parse(window.dpLab.state()).scenario === 'dropped-lab', null, { timeout: 10_000 }).then(() => true, () => false);
  check(droppedOk, `a TOML file dropped on the canvas is imported (scenario ${(await state(A.page)).scenario})`);
  check(A.errors.length === 0, `no console error in the teacher checks${A.errors.length ? ': ' + A.errors.slice(0, 5).join('; ') : ''}`);
  await A.context.close();
}

// --- 11. tablets ------------------------------------------------------------------------------------
async function tabletChecks(browser) {
  for (const [w, h, want] of [[1024, 768, 'landscape'], [768, 1024, 'portrait']]) {
    const T = await openPage(browser, BASE, { contextOptions: { viewport: { width: w, height: h }, hasTouch: true, isMobile: true } });
    const lay = JSON.parse(await api(T.page, 'layout'));
    check(lay.layout === want, `${w}×${h} (touch): the ${want} layout (${JSON.stringify(lay)})`);
    const [bx, by, bw, bh] = lay.run_button || [0, 0, 0, 0];
    check(bh >= 40 && bw >= 40, `${w}×${h}: the Run/Pause button is a touch target ≥ 40 px (${bw.toFixed(0)}×${bh.toFixed(0)})`);
    const [px, py, pw, ph] = lay.plots || [0, 0, 0, 0];
    check(pw >= 500 && ph >= 0.4 * h, `${w}×${h}: the plots keep ${pw.toFixed(0)}×${ph.toFixed(0)} px (≥ 500 wide, ≥ 40 % of the height)`);
    const s0 = await state(T.page);
    await T.page.touchscreen.tap(bx + bw / 2, by + bh / 2);
    const paused = await T.page.waitForFunction(() => JSON.parse(window.dpLab.state()).running === false, null, { timeout: SETTLE_MS }).then(() => true, () => false);
    await T.page.touchscreen.tap(bx + bw / 2, by + bh / 2);
    const resumed = await T.page.waitForFunction(() => JSON.parse(window.dpLab.state()).running === true, null, { timeout: SETTLE_MS }).then(() => true, () => false);
    check(s0.running && paused && resumed, `${w}×${h}: a touch tap on the button pauses and a second resumes (${s0.running} → ${paused} → ${resumed})`);
    // A touch drag on the wave-frequency slider (the Controls tab) moves ω, as a finger would.
    const lay2 = JSON.parse(await api(T.page, 'layout'));
    const [sx, sy, sw, sh] = lay2.omega_slider || [0, 0, 0, 0];
    // The rail 0.05 … 1.5 rad/s spans the slider's width less a handle radius (egui: height / 2.5)
    // at each end; the value follows the finger.
    const w0 = Number(await api(T.page, 'get', 'wave.omega'));
    const radius = sh / 2.5;
    const perPx = (1.5 - 0.05) / (sw - 2 * radius);
    const handle = sx + radius + (w0 - 0.05) / perPx;
    const DRAG_PX = 40;
    const expected = Math.min(1.5, w0 + DRAG_PX * perPx);
    const cdp = await T.context.newCDPSession(T.page);
    const touch = (type, x) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: type === 'touchEnd' ? [] : [{ x, y: sy + sh / 2 }] });
    await touch('touchStart', handle);
    for (let k = 1; k <= 8; k++) {
      await touch('touchMove', handle + (DRAG_PX * k) / 8);
      await T.page.waitForTimeout(50);
    }
    await touch('touchEnd', handle + DRAG_PX);
    await T.page
      .waitForFunction((e) => Math.abs(Number(window.dpLab.get('wave.omega')) - e) < 0.02, expected, { timeout: SETTLE_MS })
      .catch(() => {});
    const w1 = Number(await api(T.page, 'get', 'wave.omega'));
    check(
      sw > 2 * radius && w1 > w0 + 0.05 && Math.abs(w1 - expected) < 0.02,
      `${w}×${h}: a touch drag of ${DRAG_PX} px on the ω slider (rail ${sw.toFixed(0)} px) moves ω with the finger: ${w0} → ${w1} rad/s (${expected.toFixed(3)} ± 0.02 expected)`,
    );
    // A touch tap on the vessel map (its drawer tab first) moves the set-point there.
    const vesselTab = (lay2.tabs || []).find(([name]) => name.startsWith('tab Vessel'));
    if (vesselTab) {
      const [tx, ty, tw, th] = vesselTab[1];
      await T.page.touchscreen.tap(tx + tw / 2, ty + th / 2);
      await T.page
        .waitForFunction(() => (JSON.parse(window.dpLab.layout()).map || [0, 0, 0, 0])[2] > 0, null, { timeout: SETTLE_MS })
        .catch(() => {});
    }
    const [mx, my, mw, mh] = JSON.parse(await api(T.page, 'layout')).map || [0, 0, 0, 0];
    const sp0 = await api(T.page, 'get', 'setpoint');
    await T.page.touchscreen.tap(mx + mw * 0.75, my + mh * 0.25);
    await T.page.waitForFunction((sp0) => window.dpLab.get('setpoint') !== sp0, sp0, { timeout: SETTLE_MS }).catch(() => {});
    const sp1 = await api(T.page, 'get', 'setpoint');
    check(Boolean(vesselTab) && mw > 0 && sp1 !== sp0, `${w}×${h}: a touch tap on the map (tab ${vesselTab ? vesselTab[0] : 'missing'}) moves the set-point ${sp0} → ${sp1}`);
    const clip = { x: px + 5, y: py + 5, width: Math.max(10, pw - 10), height: Math.max(10, ph - 10) };
    const shot1 = await T.page.screenshot({ type: 'png', clip });
    await T.page.waitForTimeout(2000);
    const shot2 = await T.page.screenshot({ type: 'png', clip });
    const changed = changedPixels(shot1, shot2);
    check(changed >= MIN_CHANGED_PIXELS, `${w}×${h}: the plots are redrawn while running (${changed} pixels changed)`);
    const file = path.join(OUT, `tablet-${w}x${h}.png`);
    fs.writeFileSync(file, await T.page.screenshot({ type: 'png' }));
    if (process.env.UPDATE_SCREENSHOTS === '1') fs.copyFileSync(file, path.join(ROOT, 'assets', `screenshot-tablet-${w}x${h}.png`));
    check(T.errors.length === 0, `${w}×${h}: no console error${T.errors.length ? ': ' + T.errors.slice(0, 5).join('; ') : ''}`);
    await T.context.close();
  }
}

async function main() {
  fs.mkdirSync(OUT, { recursive: true });
  log(`${URL_} in ${CHROMIUM}; soak ${SOAK_S} s`);
  // Playwright's launch() starts Chromium on a fresh, empty temporary --user-data-dir of its own
  // (it refuses one in args) and deletes it on close; each check gets its own browser context.
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  log(`Chromium ${browser.version()}`);
  const t0 = Date.now();
  try {
    // mainCheck resolves when its checks before the soak are done; `soaking`, when the soak is.
    const { soaking } = (await mainCheck(browser)) ?? {};
    // The teacher checks (share links: pages opened one after the other, each waited for) and
    // the tablet and fallback checks are independent, each in browser contexts of its own: they
    // run side by side too (mostly waiting on page loads and the app's 5 s save, not the CPU).
    try {
      const done = await Promise.allSettled([
        teacherChecks(browser),
        (async () => {
          await tabletChecks(browser);
          await fallbackChecks(browser);
        })(),
      ]);
      for (const d of done) if (d.status === 'rejected') check(false, `unexpected: ${d.reason?.stack || d.reason}`);
    } finally {
      await soaking;
    }
  } catch (e) {
    check(false, `unexpected: ${e.stack || e}`);
  } finally {
    await browser.close().catch(() => {});
  }
  measured.wall_s = (Date.now() - t0) / 1000;
  measured.failures = failures;
  measured.failed = failed;
  fs.writeFileSync(path.join(OUT, 'e2e.json'), JSON.stringify(measured, null, 2) + '\n');
  const soak = measured.soak && { ...measured.soak, samples: measured.soak.samples.length };
  log(`measured: ${JSON.stringify({ load_s: measured.load_s, first_frame_s: measured.first_frame_s, raf_per_s: measured.raf_per_s, wasm_steps_per_s_first: measured.wasm_steps_per_s_first, wasm_steps_per_s: measured.wasm_steps_per_s, t_advance: measured.t_advance, ratio: measured.ratio })}`);
  if (measured.fuzz) {
    const f = measured.fuzz;
    log(`fuzz: ${JSON.stringify({ calls: f.calls, refusals: f.refusals, accepted: f.accepted, restarts: f.restarts, wall_s: f.wall_s, problems: Object.fromEntries(Object.entries(f.problems).map(([k, v]) => [k, v.length])) })}`);
  }
  if (measured.recovery) log(`recovery: ${JSON.stringify(measured.recovery)}`);
  if (soak) log(`soak: ${JSON.stringify(soak)}`);
  log(failures === 0 ? `all checks passed in ${measured.wall_s.toFixed(1)} s` : `${failures} check(s) FAILED in ${measured.wall_s.toFixed(1)} s:\n  ${failed.join('\n  ')}`);
  process.exit(failures === 0 ? 0 : 1);
}

main();
