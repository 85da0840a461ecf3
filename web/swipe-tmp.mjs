import { chromium } from 'playwright-core';
import { CHROMIUM, CHROMIUM_ARGS } from '/work/main/web/chromium.mjs';
const b = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS });
const ctx = await b.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
const p = await ctx.newPage();
await p.goto('http://127.0.0.1:8093/');
await p.waitForFunction(() => window.dpLab && JSON.parse(window.dpLab.state()).t > 1, null, { timeout: 60000 });
await p.evaluate(() => window.dpLab.speed(0));
const lay = async () => JSON.parse(await p.evaluate(() => window.dpLab.layout()));
const frame = () => p.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
await frame();
let L = await lay();
const box = L.numbers.find(([n]) => n === 'Wave amplitude x');
await p.screenshot({ path: '/tmp/phone.png' }); console.log('before', JSON.stringify(box), L.numbers.length);
const [, [x, y, bw, bh]] = box;
const cdp = await ctx.newCDPSession(p);
const sy = process.argv[3] ? Number(process.argv[3]) : y + bh / 2; const sx = process.argv[4] ? Number(process.argv[4]) : x + bw / 2; const at = (dy) => [{ x: sx, y: sy + dy }];
const mode = process.argv[2] || 'touch';
if (mode === 'touch') {
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) }); await frame();
  for (let k = 1; k <= 8; k++) { await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(-15 * k) }); await frame();
    const l = await lay(); const bb = l.numbers.find(([n]) => n === 'Wave amplitude x'); console.log(k, bb ? bb[1][1] : 'gone'); }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
} else {
  await p.mouse.move(x + bw / 2, y + bh / 2); await p.mouse.down(); await frame();
  for (let k = 1; k <= 8; k++) { await p.mouse.move(x + bw / 2, y + bh / 2 - 15 * k); await frame();
    const l = await lay(); const bb = l.numbers.find(([n]) => n === 'Wave amplitude x'); console.log(k, bb ? bb[1][1] : 'gone'); }
  await p.mouse.up();
}
await frame(); await frame();
L = await lay();
console.log('after', JSON.stringify(L.numbers.find(([n]) => n === 'Wave amplitude x')), await p.evaluate(() => window.dpLab.get('wave.amplitude')));
await b.close();
