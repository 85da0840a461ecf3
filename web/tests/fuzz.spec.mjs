// Fuzz: `dpLab.set(key, v)` for every key of `dpLab.keys()` × hostile values, and hostile `get`,
// `speed`, `preset`, `step`, `set`, `restart` and `__test_panic` calls. No call throws; every
// refusal is a message naming its key or method; every accepted value is inside the core's own
// bounds (`dp-sim bounds --json`, written to web/out/bounds.json by web/run-e2e.sh) and leaves a
// finite run with no error. Rules the exported bounds do not decide (the conditioning of the
// gain matrices, multiples of dt) are the core's to judge: for those the page must answer
// (accepted or refused with a message) and go on with a finite state.
import fs from 'node:fs';
import path from 'node:path';
import { test, expect, measure, cut, finiteState, OUT } from './lab.mjs';

// What a value is called in a test's output, and the value itself (built in the page).
const FUZZ_NAMES = [
  'NaN', "'nan'", 'Infinity', "'-inf'", "'1e308'", "'-1e308'", "'1e-320'", "'5e-324'", "''", "' '",
  "'x'.repeat(1e6)", "'[1,2]'", "'[[1,2,3]]'", "'{a=1}'", "'true'", "'0'", "'-1'", "'1e9'", 'Symbol()',
  '10n', '{}', 'null', 'undefined', "'1e-9'",
];
const TINY = FUZZ_NAMES.indexOf("'1e-9'");
const installFuzzValues = (page) =>
  page.evaluate(() => {
    window.__fuzz = [
      NaN, 'nan', Infinity, '-inf', '1e308', '-1e308', '1e-320', '5e-324', '', ' ',
      'x'.repeat(1e6), '[1,2]', '[[1,2,3]]', '{a=1}', 'true', '0', '-1', '1e9', Symbol('fuzz'),
      10n, {}, null, undefined, '1e-9',
    ];
  });

// --- the core's bounds -----------------------------------------------------------------------------
// web/out/bounds.json: {"bounds": {NAME: {min, max, unit, meaning}}, "keys": {dotted key: NAME or
// [NAME, …]}}; a missing min or max is no bound on that side. A key's numbers are judged against
// its bounds: with several names, component i against name i (cyclically, for rows such as
// [t, x, y, ψ]), else against any of them. Keys that the table does not name (their rules
// combine several values: w_lo < w_hi, multiples of dt) are judged by the core alone.
const BOUNDS_FILE = path.join(OUT, 'bounds.json');
// Bounds on a property of the whole value, not on each of its numbers: the eigenvalues of Kp and
// Kd (the matrices' conditioning). The core decides those; the fuzz checks that the page answers
// and stays finite.
const WHOLE_VALUE_BOUNDS = new Set(['GAIN_EIGEN']);
function loadBounds() {
  if (!fs.existsSync(BOUNDS_FILE)) throw new Error(`${BOUNDS_FILE} is missing: web/run-e2e.sh writes it with \`dp-sim bounds --json\``);
  const b = JSON.parse(fs.readFileSync(BOUNDS_FILE, 'utf8'));
  if (!b || typeof b.bounds !== 'object' || typeof b.keys !== 'object') throw new Error(`${BOUNDS_FILE} has no "bounds" and "keys" objects`);
  return b;
}
const numbersIn = (x) => (Array.isArray(x) ? x.flat(Infinity) : [x]).filter((y) => typeof y === 'number');
const parseValue = (text) => {
  try {
    return JSON.parse(text);
  } catch {
    return text;
  }
};
function range(bound) {
  return [typeof bound?.min === 'number' ? bound.min : -Infinity, typeof bound?.max === 'number' ? bound.max : Infinity];
}
/** Every number of `cfg` (key → dpLab.get text) outside its exported bounds, and every
 * non-finite value, as lines naming the key, the value and the bound. */
function boundsViolations(cfg, bounds) {
  const out = [];
  for (const [key, text] of Object.entries(cfg)) {
    if (/\b(nan|inf|infinity)\b/i.test(text)) out.push(`${key} = ${cut(text, 60)} is not finite`);
    const names = bounds.keys[key];
    if (names === undefined) continue;
    const list = (Array.isArray(names) ? names : [names]).filter((n) => bounds.bounds[n] && !WHOLE_VALUE_BOUNDS.has(n));
    const nums = numbersIn(parseValue(text));
    if (!list.length || !nums.length) continue;
    nums.forEach((x, i) => {
      const cyclic = nums.length % list.length === 0;
      const candidates = cyclic ? [list[i % list.length]] : list;
      const inside = candidates.some((n) => {
        const [lo, hi] = range(bounds.bounds[n]);
        return x >= lo - 1e-12 * Math.abs(lo) && x <= hi + 1e-12 * Math.abs(hi);
      });
      if (!inside) {
        const shown = candidates.map((n) => `${n} [${range(bounds.bounds[n]).join(', ')}]${bounds.bounds[n].unit ? ' ' + bounds.bounds[n].unit : ''}`);
        out.push(`${key}${nums.length > 1 ? `[${i}]` : ''} = ${x} is outside ${shown.join(' or ')}`);
      }
    });
  }
  return out;
}

// Hostile calls in the page, one round trip for the lot: each is `dpLab[method](...args)` where
// an arg is a fuzz value index (a number) or a literal `{lit: x}`; then what `after` asks (`key`:
// read it back; `step`: if accepted, 20 steps and every key read; `reset`: if accepted, paper1
// again for the next call). Never throws out of the page; stops after a call that threw or
// answered an internal error, which the caller recovers from before sending the rest.
function hostileCalls(page, calls) {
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

const lit = (x) => ({ lit: x });
const S = { sym: 18, big: 19, obj: 20, nul: 21, und: 22, long: 10, nan: 0, inf: 2 };
// [method, args, what the refusal must name]
const HOSTILE = [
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
const callName = (method, args) =>
  `${method}(${args.map((a) => (typeof a === 'number' ? FUZZ_NAMES[a] : JSON.stringify(a.lit) ?? String(a.lit))).join(', ')})`;

// --- the sweep (once, on the worker's page), judged by the tests below ---------------------------------------
let lab;
let bounds;
let keys = [];
const sweep = { set: [], hostile: [], restarts: 0, wall_s: 0 };

async function recover(why) {
  sweep.restarts += 1;
  const r = await lab.page.evaluate(() => window.dpLab.restart('paper1'));
  if (r !== '') throw new Error(`restart after ${why} answered ${cut(r)}`);
  // The restarted app is there when its state answers without a fault; then it is paused again.
  await lab.waitState((s) => !s.fault && !s.error, `the app restarted after ${why}`);
  expect(await lab.call('speed', 0)).toBe('');
  await lab.waitState((s) => s.running === false, `paused after the restart (${why})`);
}

test.beforeAll(async ({ appPages }) => {
  test.setTimeout(20 * 60_000);
  bounds = loadBounds();
  lab = await appPages.get({});
  await installFuzzValues(lab.page);
  const t0 = Date.now();
  expect(await lab.call('speed', 0)).toBe('');
  keys = JSON.parse(await lab.call('keys'));
  for (const key of keys) {
    let todo = FUZZ_NAMES.map((_, i) => i).filter((i) => i !== TINY || key === 'dt');
    while (todo.length) {
      const results = await hostileCalls(lab.page, todo.map((i) => ({ method: 'set', args: [lit(key), i], after: { key, step: true, reset: true } })));
      results.forEach((o, j) => sweep.set.push({ key, value: FUZZ_NAMES[todo[j]], what: `set(${JSON.stringify(key)}, ${FUZZ_NAMES[todo[j]]})`, ...o }));
      const last = results[results.length - 1];
      if (last && (last.threw || last.threw_after || String(last.r).startsWith('error: internal error'))) await recover(sweep.set[sweep.set.length - 1].what);
      todo = todo.slice(results.length);
    }
  }
  for (const [method, args, mustName] of HOSTILE) {
    const [o] = await hostileCalls(lab.page, [{ method, args }]);
    sweep.hostile.push({ what: callName(method, args), mustName, ...o });
    if (o.threw || o.threw_after || String(o.r).startsWith('error: internal error')) await recover(callName(method, args));
  }
  sweep.wall_s = (Date.now() - t0) / 1000;
});

const accepted = () => sweep.set.filter((o) => !o.threw && !o.threw_after && o.r === '');
const refused = () => sweep.set.filter((o) => !o.threw && !o.threw_after && o.r !== '');
const lines = (list) => list.slice(0, 15).join('\n');

test('dpLab.keys() lists the keys', async ({ app: lab }) => {
  measure('keys', keys.length);
  expect(keys.length, cut(keys.join(', '), 300)).toBeGreaterThanOrEqual(20);
  expect(keys).toContain('dt');
  expect(keys).toContain('estimator.h');
});

test('the exported bounds name keys of the page and hold for paper1 and paper2', async ({ app: lab }) => {
  const unknown = Object.keys(bounds.keys).filter((k) => !keys.includes(k));
  const dangling = Object.entries(bounds.keys).filter(([, n]) => (Array.isArray(n) ? n : [n]).some((x) => !bounds.bounds[x]));
  measure('bounded_keys', Object.keys(bounds.keys).filter((k) => keys.includes(k)).length);
  expect(unknown, `keys of bounds.json that dpLab.keys() lacks: ${unknown.join(', ')}`).toEqual([]);
  expect(dangling, `keys naming no bound: ${JSON.stringify(dangling)}`).toEqual([]);
  expect(Object.keys(bounds.keys)).toContain('dt');
  for (const p of ['paper1', 'paper2']) {
    expect(await lab.call('preset', p)).toBe('');
    const v = boundsViolations(await lab.allKeys(), bounds);
    expect(v, `${p}: ${lines(v)}`).toEqual([]);
  }
  expect(await lab.call('preset', 'paper1')).toBe('');
});

test('fuzz: no set(key, hostile value) throws or answers something other than text', async ({ app: lab }) => {
  measure('fuzz', { set_calls: sweep.set.length, accepted: accepted().length, refused: refused().length, hostile_calls: sweep.hostile.length, restarts: sweep.restarts, wall_s: sweep.wall_s });
  const bad = sweep.set.filter((o) => o.threw || o.threw_after || o.type !== 'string').map((o) => `${o.what}: ${o.threw || o.threw_after ? 'threw ' + cut(o.threw || o.threw_after, 120) : 'returned a ' + o.type}`);
  expect(bad, lines(bad)).toEqual([]);
});

test('fuzz: no set call leads to an internal error', async ({ app: lab }) => {
  const bad = refused().filter((o) => o.r.startsWith('error: internal error')).map((o) => `${o.what}: ${cut(o.r)}`);
  expect(bad, lines(bad)).toEqual([]);
});

test('fuzz: every refusal of set is a short message naming its key', async ({ app: lab }) => {
  const bad = refused()
    .filter((o) => !o.r.includes(o.key) || o.len > 3000)
    .map((o) => `${o.what} → (${o.len} chars) ${cut(o.r)}`);
  expect(bad, lines(bad)).toEqual([]);
});

test('fuzz: every accepted value is finite and inside the core’s exported bounds', async ({ app: lab }) => {
  const bad = accepted().flatMap((o) => boundsViolations(o.cfg || {}, bounds).map((v) => `${o.what} (now ${cut(o.get, 80)}): ${v}`));
  expect(bad, lines(bad)).toEqual([]);
});

test('fuzz: every accepted value leaves a finite run with no error', async ({ app: lab }) => {
  const bad = accepted()
    .filter((o) => o.steps !== 20 || o.state?.error || !finiteState(o.state || {}))
    .map((o) => `${o.what} (now ${cut(o.get, 80)}): ${o.state?.error ? 'failed: ' + cut(o.state.error, 120) : `took ${o.steps} of 20 steps, t ${o.state?.t}`}`);
  expect(bad, lines(bad)).toEqual([]);
});

test("fuzz: set('dt', '1e-9') is refused naming dt", async ({ app: lab }) => {
  const o = sweep.set.find((x) => x.key === 'dt' && x.value === FUZZ_NAMES[TINY]);
  expect(o, 'the call was made').toBeTruthy();
  const seen = cut(o.threw || o.r);
  expect(!o.threw && typeof o.r === 'string' && o.r !== '' && o.r.includes('dt') && !o.r.includes('internal error'), seen).toBe(true);
});

test('fuzz: hostile get/speed/preset/step/set/restart/__test_panic calls are refused naming the method or key', async ({ app: lab }) => {
  const bad = sweep.hostile
    .filter((o) => o.threw || o.threw_after || o.type !== 'string' || o.r === '' || !o.r.includes(o.mustName) || o.len > 3000 || o.r.startsWith('error: internal error'))
    .map((o) => `${o.what} (must name ${JSON.stringify(o.mustName)}): ${o.threw || o.threw_after ? 'threw ' + cut(o.threw || o.threw_after, 120) : `${o.type} ${cut(o.r)}`}`);
  expect(bad, lines(bad)).toEqual([]);
});

test('fuzz: the accepted speeds and step counts are accepted, and 100 000 steps leave a finite run', async ({ app: lab }) => {
  await lab.reset('preset=paper1&speed=0');
  for (const [method, arg, want] of [['speed', Infinity, ''], ['speed', 1e6, ''], ['speed', 0, ''], ['step', 0, 0], ['step', 100000, 100000]]) {
    expect(await lab.call(method, arg), `${method}(${arg})`).toBe(want);
  }
  const s = await lab.state();
  expect(!s.error && finiteState(s), `t ${s.t}, error ${s.error}`).toBe(true);
});

test('fuzz: afterwards paper1 at 1× is alive', async ({ app: lab }) => {
  expect(await lab.call('preset', 'paper1')).toBe('');
  expect(await lab.call('speed', 1)).toBe('');
  await lab.expectAlive('after the fuzz');
});

