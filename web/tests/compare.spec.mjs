// Compare in the page: a link with compare= starts a second run of the same sea with one
// difference, which dpLab.state() reports and which advances with the session; the link of the
// page carries it, and a bad compare= is refused naming the key.
import { test, expect } from './lab.mjs';

test('a link with compare= runs the wave filter beside the corrector', async ({ app: T }) => {
  expect(await T.call('open', '#preset=jonswap&t=100&speed=10&compare=corrector.mode:wave_filter')).toBe('');
  const s = await T.waitState((x) => x.compare && x.compare.mode === 'wave_filter' && x.t > 110, 'both runs past 110 s');
  expect(s.compare.difference).toBe('corrector.mode = wave_filter');
  expect(Math.abs(s.compare.t - s.t), `the compared run at ${s.compare.t} s, the session at ${s.t} s`).toBeLessThan(0.06);
  expect(s.compare.tau.every(Number.isFinite)).toBe(true);
  expect(await T.call('link')).toContain('compare=corrector.mode:wave_filter');
});

test('a bad compare= is refused naming the key', async ({ app: T }) => {
  const notice = await T.call('open', '#preset=paper1&compare=corrector.mode:banana');
  expect(notice).toContain('compare');
  expect((await T.state()).compare ?? null).toBe(null);
});
