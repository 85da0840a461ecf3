// Every text the page paints reads at ≥ 4.5:1 against what is behind it (WCAG 2.x, AA for
// normal text; the 3:1 that AA allows large text is not used: every text is held to 4.5:1),
// measured on screenshots at the classroom's five screen sizes: 1920×1080, 1280×800 in
// presentation mode, the 1024×768 and 768×1024 tablets and the 390×844 phone (touch), and in the
// dark theme (the system's preference, which the app follows) at 1280×800 and 390×844. At each,
// four screens: the run paused after 60 s (plots, ticks and legends drawn), the Experiments menu
// open, an experiment's guide open, and a lesson's first step (its strip, its question, the
// controls it locks greyed) from a lesson link.
//
// The app reports the text of its last frame (dpLab.texts(), src/app/text_report.rs): each row
// of each galley painted, its rectangle on the screen in points and its glyphs' colours as
// painted (premultiplied, after any fading). Plot lines and markers are shapes of other kinds,
// not text; tick labels and legends are text and are measured. The background of a row is the
// most frequent pixel colour of the screenshot inside the row's rectangle (its glyphs' box
// without the leading and trailing spaces): glyphs cover a minority of that box and their
// anti-aliased edges spread over many shades, while the surface behind is one colour, so the
// mode is that surface, even where a plot's grid line or trace crosses the box. (The pixel
// farthest from the text colour would be the most favourable colour in the box, not the one
// the text stands on.) The text colour is the reported one composited over that background, as
// WebGL blends it; a row of several colours is judged by its worst.
//
// A row without a letter or a digit ("■", "◠", "●→" beside a legend's names, "—") is a key or a
// mark, not words: its glyph fills its own box, so its background is the mode of a 2-pixel ring
// around the box. The legend keys are drawn in their series' colours, the colours of the plot
// lines they stand for, and are reported (the lowest ratio among them) but not held to the text
// rule; a mark in a text colour ("—" for no value) is.
//
// The coordinates are checked before any ratio: the Run button's label lies inside the Run
// button that dpLab.layout() reports, and in ≥ 90 % of the rows the screenshot has a pixel at
// least half-way from the background to the row's colour (a glyph drawn there).
import { PNG } from 'pngjs';
import { test, expect, openLab, writeOut, measure, cut, STATE_MS, LESSON_LOCKS as LESSON, lessonFragment } from './lab.mjs';

const AA = 4.5;

const SIZES = [
  { name: '1920x1080', w: 1920, h: 1080 },
  { name: '1280x800-presentation', w: 1280, h: 800, hash: 'zoom=1.5' },
  { name: '1024x768-touch', w: 1024, h: 768, touch: true },
  { name: '768x1024-touch', w: 768, h: 1024, touch: true },
  { name: '390x844-touch', w: 390, h: 844, touch: true },
  // The dark theme, which the app follows from the system's preference (egui's default).
  { name: '1280x800-dark', w: 1280, h: 800, dark: true },
  { name: '390x844-touch-dark', w: 390, h: 844, touch: true, dark: true },
];

/** The WCAG 2.x relative luminance of an sRGB colour [r, g, b] (0–255). */
function luminance([r, g, b]) {
  const lin = (v) => {
    const c = v / 255;
    return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
  };
  return 0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b);
}

export function contrast(a, b) {
  const [la, lb] = [luminance(a), luminance(b)];
  return (Math.max(la, lb) + 0.05) / (Math.min(la, lb) + 0.05);
}

/** A premultiplied [r, g, b, a] over an opaque background. */
function over([r, g, b, a], bg) {
  const k = 1 - a / 255;
  return [r, g, b].map((c, i) => Math.min(255, Math.round(c + bg[i] * k)));
}

const hex = (c) => `#${c.slice(0, 3).map((v) => v.toString(16).padStart(2, '0')).join('')}`;

/** Letters or digits: words, as opposed to a key or a mark. */
const WORDS = /[\p{L}\p{N}]/u;

/** The most frequent colour of the pixels of `img` for which `inBox(px, py)` holds, in the box
 * [x0, x1) × [y0, y1) grown by `ring` pixels, and the share of the pixels it has. */
function modeColour(img, [x0, y0, x1, y1], ring) {
  const counts = new Map();
  let n = 0;
  const [ax, ay] = [Math.max(0, x0 - ring), Math.max(0, y0 - ring)];
  const [bx, by] = [Math.min(img.width, x1 + ring), Math.min(img.height, y1 + ring)];
  for (let py = ay; py < by; py++) {
    for (let px = ax; px < bx; px++) {
      if (ring > 0 && px >= x0 && px < x1 && py >= y0 && py < y1) continue;
      const o = 4 * (py * img.width + px);
      const key = (img.data[o] << 16) | (img.data[o + 1] << 8) | img.data[o + 2];
      counts.set(key, (counts.get(key) || 0) + 1);
      n += 1;
    }
  }
  let mode = 0;
  let most = 0;
  for (const [k, c] of counts) {
    if (c > most) [mode, most] = [k, c];
  }
  return { bg: [(mode >> 16) & 255, (mode >> 8) & 255, mode & 255], share: n ? most / n : 0 };
}

/** Every row of `texts` measured on the decoded screenshot `img`. */
function measureRows(img, texts) {
  const ppp = texts.pixels_per_point;
  const out = [];
  for (const row of texts.rows) {
    const [x, y, w, h] = row.rect;
    const x0 = Math.max(0, Math.floor(x * ppp));
    const y0 = Math.max(0, Math.floor(y * ppp));
    const x1 = Math.min(img.width, Math.ceil((x + w) * ppp));
    const y1 = Math.min(img.height, Math.ceil((y + h) * ppp));
    if (x1 - x0 < 1 || y1 - y0 < 1) continue;
    const words = WORDS.test(row.text);
    const { bg, share } = modeColour(img, [x0, y0, x1, y1], words ? 0 : 2);
    let worst = null;
    for (const c of row.colors) {
      const fg = over(c, bg);
      const ratio = contrast(fg, bg);
      if (!worst || ratio < worst.ratio) worst = { ratio, fg };
    }
    // How far towards the text colour the screenshot gets inside the box (1 = a pixel of the
    // text colour itself): a glyph is drawn where the report says.
    const d = worst.fg.map((v, i) => v - bg[i]);
    const dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let reach = 0;
    if (dd > 0) {
      for (let py = y0; py < y1; py++) {
        for (let px = x0; px < x1; px++) {
          const o = 4 * (py * img.width + px);
          const t = ((img.data[o] - bg[0]) * d[0] + (img.data[o + 1] - bg[1]) * d[1] + (img.data[o + 2] - bg[2]) * d[2]) / dd;
          if (t > reach) reach = t;
        }
      }
    }
    // A key is a mark in a colour that is not a text colour of the theme (its worst colour is
    // not grey): a series' colour.
    const [r, g, b] = row.colors[0];
    const key = !words && Math.max(r, g, b) - Math.min(r, g, b) > 24;
    out.push({ text: row.text, rect: row.rect, size: row.size, fg: hex(worst.fg), bg: hex(bg), ratio: worst.ratio, reach, share, key });
  }
  return out;
}

/** The page's text report and a screenshot of the same frame: the report is read before and
 * after the screenshot, and taken when both agree (a still screen). */
async function still(T, what) {
  await T.call('texts');
  let shot;
  let texts;
  await expect
    .poll(
      async () => {
        const a = JSON.parse(await T.call('texts'));
        if (!(a.frame > 0)) return 'no report yet';
        shot = await T.page.screenshot({ type: 'png' });
        const b = JSON.parse(await T.call('texts'));
        texts = b;
        return JSON.stringify(a.rows) === JSON.stringify(b.rows) && a.pixels_per_point === b.pixels_per_point ? 'still' : 'changing';
      },
      { message: `${what}: the same text in two reports around a screenshot`, timeout: STATE_MS },
    )
    .toBe('still');
  return { shot, texts };
}

/** Waits until a row whose text starts with `start` is painted in the same place in two
 * reports in a row (a pop-up is placed once its size is known), and returns it. */
async function rowStarting(T, start, what) {
  let found = null;
  let last = null;
  let before = null;
  await expect
    .poll(
      async () => {
        last = JSON.parse(await T.call('texts'));
        const now = (last.rows || []).find((r) => r.text.trim().startsWith(start)) || null;
        const same = now && before && JSON.stringify(now.rect) === JSON.stringify(before.rect);
        before = now;
        found = now;
        return !!same;
      },
      { message: `${what}: a text "${start}…" is painted`, timeout: STATE_MS },
    )
    .toBe(true)
    .catch((e) => {
      throw new Error(`${what}: no "${start}" in ${cut((last?.rows || []).map((r) => r.text).join(' | '), 900)}\n${e.message}`);
    });
  return { row: found, ppp: last.pixels_per_point };
}

/** Taps (touch) or clicks the middle of the painted text `start`. */
async function press(T, touch, start, what) {
  const { row, ppp } = await rowStarting(T, start, what);
  const dpr = await T.page.evaluate(() => window.devicePixelRatio);
  const [x, y, w, h] = row.rect.map((v) => (v * ppp) / dpr);
  if (touch) await T.page.touchscreen.tap(x + w / 2, y + h / 2);
  else await T.page.mouse.click(x + w / 2, y + h / 2);
}

for (const size of SIZES) {
  test.describe(`contrast at ${size.name}`, () => {
    const contextOptions = {
      viewport: { width: size.w, height: size.h },
      colorScheme: size.dark ? 'dark' : 'light',
      ...(size.touch ? { hasTouch: true, isMobile: true } : {}),
    };
    // The size's page of the worker (`app`), shared by the tests below.
    test.use({ appOptions: contextOptions });
    // The lowest ratio of each view judged in this worker.
    const worst = [];

    /** paper1 paused at 60 s (every plot has its lines, ticks and legends), at the size's zoom. */
    async function pausedAt60(T) {
      const s = await T.reset(`${size.hash ? `${size.hash}&` : ''}preset=paper1&t=60&speed=0`);
      expect(s.t >= 59.9 && s.running === false, `paused at 60 s: t ${s.t}, running ${s.running}`).toBe(true);
    }

    /** Measures the screen of `lab` now as `view`: every row at ≥ AA. */
    async function judge(view, lab) {
      const { shot, texts } = await still(lab, `${size.name} ${view}`);
      writeOut(`contrast-${size.name}-${view}.png`, shot);
      const img = PNG.sync.read(shot);
      const all = measureRows(img, texts);
      const keys = all.filter((r) => r.key);
      const rows = all.filter((r) => !r.key);
      const drawn = rows.filter((r) => r.reach >= 0.5 || r.ratio < AA).length;
      const low = rows.filter((r) => r.ratio < AA);
      const lowest = (list) => list.reduce((m, r) => (r.ratio < m.ratio ? r : m), { ratio: Infinity, text: '', fg: '', bg: '' });
      const min = lowest(rows);
      const keyMin = lowest(keys);
      measure(`contrast ${size.name} ${view}`, {
        rows: rows.length,
        lowest: Number(min.ratio.toFixed(2)),
        at: `${cut(min.text, 30)} ${min.fg} on ${min.bg}`,
        legend_keys: keys.length,
        keys_lowest: Number(keyMin.ratio.toFixed(2)),
      });
      worst.push(min.ratio);
      expect(rows.length, `${view}: text rows measured`).toBeGreaterThan(20);
      expect(drawn / rows.length, `${view}: rows whose glyphs are on the screenshot where reported: ${drawn} of ${rows.length}`).toBeGreaterThanOrEqual(0.9);
      const show = (r) => `"${cut(r.text, 40)}" ${r.fg} on ${r.bg} = ${r.ratio.toFixed(2)}:1 at [${r.rect.map((v) => Math.round(v))}] (${r.size} pt)`;
      expect(low.map(show), `${view}: texts below ${AA}:1`).toEqual([]);
      return texts;
    }

    test('the paused run', async ({ app: T }) => {
      await pausedAt60(T);
      const texts = await judge('run', T);
      // The known widget: the Run button's label lies inside the button dpLab.layout() reports.
      const [bx, by, bw, bh] = JSON.parse(await T.call('layout')).run_button;
      const label = texts.rows.find((r) => {
        const [x, y, w, h] = r.rect;
        return x >= bx - 1 && y >= by - 1 && x + w <= bx + bw + 1 && y + h <= by + bh + 1;
      });
      expect(label, `a text inside the Run button [${[bx, by, bw, bh]}]`).toBeTruthy();
    });

    test('the Experiments menu open, and a guide opened from it', async ({ app: T }) => {
      await pausedAt60(T);
      // Narrow toolbars (below 1100 points) keep the menus in "≡ More".
      if ((JSON.parse(await T.call('texts')).rows || []).some((r) => r.text.startsWith('≡ More'))) await press(T, size.touch, '≡ More', 'the toolbar');
      await press(T, size.touch, 'Experiments', 'the toolbar');
      await rowStarting(T, 'The switch at 200', 'the Experiments menu');
      await judge('menu', T);
      await press(T, size.touch, 'The switch at 200', 'the Experiments menu');
      await T.waitFor(() => JSON.parse(window.dpLab.layout()).watched_plot, null, 'the guide open over its plot');
      if ((JSON.parse(await T.call('texts')).rows || []).some((r) => r.text.startsWith('≡ More'))) await press(T, size.touch, '≡ More', 'the toolbar (closing its panel)');
      await judge('guide', T);
    });

    test('a lesson open', async ({ browser, served }) => {
      const L = await openLab(browser, `${served}#${lessonFragment(LESSON)}`, { contextOptions });
      try {
        await L.waitFor(() => JSON.parse(window.dpLab.layout()).lesson_step, null, 'the lesson strip at its first step');
        if (size.hash) {
          // A lesson link carries no zoom: presentation mode from the View menu.
          await press(L, size.touch, 'View', 'the toolbar');
          await press(L, size.touch, 'Presentation mode', 'the View menu');
          await L.page.keyboard.press('Escape');
          await expect.poll(async () => JSON.parse(await L.call('texts')).pixels_per_point, { message: 'the presentation zoom', timeout: STATE_MS }).toBeGreaterThan(1.05);
        }
        await judge('lesson', L);
      } finally {
        await L.close();
      }
      measure(`contrast ${size.name} lowest`, Number(Math.min(...worst).toFixed(2)));
    });
  });
}
