import { chromium } from 'playwright-core';
import { CHROMIUM, CHROMIUM_ARGS } from '/work/main/web/chromium.mjs';
const b = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS });
const ctx = await b.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
const p = await ctx.newPage();
await p.goto('http://127.0.0.1:8093/');
await p.waitForFunction(() => window.dpLab && JSON.parse(window.dpLab.state()).t > 1, null, { timeout: 60000 });
const lay = async () => JSON.parse(await p.evaluate(() => window.dpLab.layout()));
const y = async () => (await lay()).numbers.find(([n]) => n === 'Wave amplitude x')?.[1][1];
console.log('running', await y());

await p.waitForTimeout(1000);
console.log('after wheel', await y());
const cdp = await ctx.newCDPSession(p);
for (const [k, dy] of [[0,0],[1,-30],[2,-60],[3,-90],[4,-120]]) {
  await cdp.send('Input.dispatchTouchEvent', { type: k === 0 ? 'touchStart' : 'touchMove', touchPoints: [{ x: Number(process.argv[2]), y: Number(process.argv[3]) + dy }] });
  await p.waitForTimeout(300);
  console.log('touch', k, await y());
}
await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
await p.waitForTimeout(500);
console.log('end', await y());
await b.close();
