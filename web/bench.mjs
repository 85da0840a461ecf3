// The core's speed in the page, warmed: loads the page at URL in headless Chromium, pauses the app,
// and times RUNS stand-alone paper1 runs (`new DpLab(); lab.step(20000)`, the exports trunk puts on
// window.wasmBindings). Prints each run's ms, the first run's steps/s and the median of the others.
// A measurement, not a check (docs/PERFORMANCE.md):
//
//   python3 web/serve.py dist 0 --port-file /tmp/port & node web/bench.mjs http://127.0.0.1:$(cat /tmp/port)/ 40
import { chromium } from 'playwright-core';
import { CHROMIUM, CHROMIUM_ARGS } from './chromium.mjs';

const url = process.argv[2];
const runs = Number(process.argv[3] ?? 9);
if (!url || !(runs >= 2)) {
  console.error('usage: node web/bench.mjs URL [RUNS ≥ 2]');
  process.exit(2);
}
const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.dpLab && typeof window.wasmBindings?.DpLab === 'function', null, { timeout: 90_000 });
  const ms = await page.evaluate((n) => {
    window.dpLab.speed(0);
    const out = [];
    for (let i = 0; i < n; i++) {
      const lab = new window.wasmBindings.DpLab();
      const t0 = performance.now();
      lab.step(20000);
      out.push(performance.now() - t0);
      lab.free();
    }
    return out;
  }, runs);
  const rate = (m) => (20000 / m) * 1000;
  const warm = ms.slice(1).map(rate).sort((a, b) => a - b);
  console.log(JSON.stringify({
    run_ms: ms.map((m) => Number(m.toFixed(1))),
    first_steps_per_s: Math.round(rate(ms[0])),
    warm_median_steps_per_s: Math.round(warm[Math.floor(warm.length / 2)]),
    last5_median_steps_per_s: Math.round(ms.slice(-5).map(rate).sort((a, b) => a - b)[2]),
  }));
} finally {
  await browser.close();
}
