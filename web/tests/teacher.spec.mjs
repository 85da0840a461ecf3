// The teacher's workflow: a share link opens the same set-up in a fresh browser context, the
// address bar follows an edit without new history entries, a link beats the saved settings, a bad
// link opens its preset with a notice naming the keys and a working page, a link typed into the
// address bar of the open page is opened; CSV, TOML and PNG exports arrive as downloads, the TOML
// imports back, a TOML file dropped on the canvas is imported. The links' checks open pages of their
// own (a page opened from a URL, a fresh browser context, saved settings); the exports run on the
// worker's page (`app`), each from the teacher's set-up opened there.
import fs from 'node:fs';
import { test, expect, openLab, measure, imageStats, writeOut, cut, STATE_MS } from './lab.mjs';

const FRAGMENT = 'preset=paper2&wave.omega=0.3&wave.noise=0.2&corrector.mode=fixed&corrector.fixed_omega=0.455&speed=10';

function sameKeys(a, b) {
  const diff = Object.keys(a).filter((k) => a[k] !== b[k]);
  return { ok: diff.length === 0 && Object.keys(a).length === Object.keys(b).length, diff: diff.map((k) => `${k}: ${cut(a[k], 40)} vs ${cut(b[k], 40)}`).slice(0, 5).join('; ') };
}

async function download(lab, kind) {
  const [dl, answer] = await Promise.all([lab.page.waitForEvent('download', { timeout: STATE_MS }), lab.call('export', kind)]);
  return { answer, name: dl.suggestedFilename(), bytes: fs.readFileSync(await dl.path()) };
}

async function reload(lab, url) {
  await lab.page.goto('about:blank');
  await lab.goto(url);
}

test('a link opens its set-up, follows an edit, opens the same in a fresh browser context, and beats the settings saved there', async ({ browser, served }) => {
  const A = await openLab(browser, `${served}#${FRAGMENT}`);
  let B = null;
  try {
    await test.step('a link opens its set-up: paper2 at 10×, running, no notice', async () => {
      const s = await A.state();
      expect(s.scenario === 'paper2' && s.speed === 10 && s.notice === '' && s.running, JSON.stringify({ scenario: s.scenario, speed: s.speed, notice: s.notice, running: s.running })).toBe(true);
      expect(await A.call('get', 'corrector.mode')).toBe('"fixed"');
      expect(await A.call('get', 'wave.omega')).toBe('0.3');
    });
    await test.step('the address bar follows an edit without new history entries', async () => {
      const hist0 = await A.page.evaluate(() => history.length);
      expect(await A.call('set', 'estimator.gain', '0.2')).toBe('');
      await A.waitFor(() => location.hash.includes('estimator.gain=0.2'), null, 'the address bar shows estimator.gain=0.2');
      const hist1 = await A.page.evaluate(() => history.length);
      expect(hist1, `history ${hist0} → ${hist1}`).toBe(hist0);
    });
    const link = await A.call('link');
    await test.step('dpLab.link() is the page address with the fragment, and short', async () => {
      measure('link_chars', link.length);
      expect(link.startsWith(served) && link.includes('#preset=paper2') && link.includes('estimator.gain=0.2'), cut(link, 300)).toBe(true);
      expect(link.length, cut(link, 300)).toBeLessThan(2000);
    });
    const keysA = await A.allKeys();
    await test.step('the link opens the same set-up and state in a fresh browser context, alive', async () => {
      const sA = await A.state();
      B = await openLab(browser, link);
      const same = sameKeys(keysA, await B.allKeys());
      expect(same.ok, `${Object.keys(keysA).length} keys compared: ${same.diff}`).toBe(true);
      const sB = await B.state();
      expect(sB.scenario === sA.scenario && sB.speed === sA.speed && sB.mode === sA.mode && sB.notice === '', JSON.stringify({ scenario: sB.scenario, speed: sB.speed, mode: sB.mode, notice: sB.notice })).toBe(true);
      await B.expectAlive('the page opened from the link');
    });
    await test.step('the app saves its settings (localStorage dp_lab.scenario)', async () => {
      expect(await B.call('preset', 'paper1')).toBe('');
      expect(await B.call('set', 'estimator.gain', '0.3')).toBe('');
      // The app saves every 5 s of its clock.
      await B.waitFor(() => /^gain = 0\.3$/m.test(localStorage.getItem('dp_lab.scenario') || ''), null, 'the saved settings have gain = 0.3');
    });
    await test.step('without a link the saved settings are restored, and the address bar shows their link', async () => {
      await reload(B, served);
      const s = await B.state();
      expect(s.scenario).toBe('paper1');
      expect(await B.call('get', 'estimator.gain')).toBe('0.3');
      await B.waitFor(() => location.hash.includes('preset=paper1') && location.hash.includes('estimator.gain=0.3'), null, 'the address bar shows the restored settings');
    });
    await test.step('a link beats the saved settings', async () => {
      await reload(B, link);
      const beats = sameKeys(keysA, await B.allKeys());
      expect(beats.ok, beats.diff).toBe(true);
    });
  } finally {
    await A.close();
    await B?.close();
  }
});

test('a bad link opens its preset with a notice naming the bad keys, and its page works and opens a typed link', async ({ browser, served }) => {
  const C = await openLab(browser, `${served}#preset=paper2&wave.omega=99&corrector.mode=sideways`);
  try {
    await test.step('a bad link opens its preset as it is, with a notice naming the bad keys', async () => {
      const s = await C.state();
      expect(s.scenario === 'paper2' && s.notice.includes('wave.omega') && s.notice.includes('corrector.mode'), `scenario ${s.scenario}, notice “${cut(s.notice, 200)}”`).toBe(true);
      const keysC = await C.allKeys();
      expect(await C.call('preset', 'paper2')).toBe('');
      const p2 = sameKeys(keysC, await C.allKeys());
      expect(p2.ok, p2.diff).toBe(true);
    });
    await test.step('a bad link leaves a working page', () => C.expectAlive('the page opened from a bad link'));
    await test.step('a link typed into the address bar of the open page is opened', async () => {
      await C.page.evaluate(() => (location.hash = '#preset=paper1&wave.noise=0.1&speed=100'));
      const s = await C.waitState((x) => x.speed === 100, 'the typed link’s speed 100');
      expect(s.scenario === 'paper1' && s.notice === '', `scenario ${s.scenario}, notice ${s.notice}`).toBe(true);
      expect(await C.call('get', 'wave.noise')).toBe('0.1');
    });
  } finally {
    await C.close();
  }
});

// --- the exports, on the worker's page ------------------------------------------------------------

/** The teacher's set-up on `app`, run to 5 s and paused: the exports' run. */
async function exportsRun(app) {
  await app.reset(`${FRAGMENT.replace('&speed=10', '')}&estimator.gain=0.2&t=5&speed=0`);
  return app.allKeys();
}

test('the CSV export downloads the spec §15 header and rows of equal width', async ({ app: A }) => {
  await exportsRun(A);
  const csv = await download(A, 'csv');
  const rows = csv.bytes.toString('utf8').trim().split('\n');
  const head = rows[0];
  expect(csv.answer).toBe('');
  expect(csv.name).toMatch(/\.csv$/);
  expect(head.startsWith('t,eta_x_m,eta_y_m,eta_psi_rad') && head.includes(',w_tuned,mode,') && head.endsWith(',u6_N'), cut(head, 300)).toBe(true);
  expect(rows.length).toBeGreaterThan(10);
  const cols = head.split(',').length;
  const ragged = rows.slice(1).findIndex((l) => l.split(',').length !== cols);
  expect(ragged, `row ${ragged + 1} of ${rows.length - 1} has not the ${cols} columns`).toBe(-1);
  measure('csv', { rows: rows.length - 1, columns: cols });
});

test('the TOML export downloads a config for dp-sim', async ({ app: A }) => {
  await exportsRun(A);
  const toml = await download(A, 'toml');
  const tomlText = toml.bytes.toString('utf8');
  expect(toml.name).toMatch(/\.toml$/);
  expect(tomlText.includes('dp-sim run --config') && tomlText.includes('[wave]'), cut(tomlText, 300)).toBe(true);
});

test('the PNG export downloads a captioned picture of the plots alone, larger than on screen', async ({ app: A }) => {
  await exportsRun(A);
  const plotsBefore = JSON.parse(await A.call('layout')).plots;
  const png = await download(A, 'png');
  writeOut('export-plots.png', png.bytes);
  const st = imageStats(png.bytes);
  measure('export_png', { size: `${st.width}x${st.height}`, colours: st.colours, plots_on_screen: plotsBefore.slice(2) });
  expect(png.name).toMatch(/\.png$/);
  // The plots alone fill the window, drawn 1.29 times as large (the five plots at their readable
  // height in 800 px): the picture is about the whole canvas, twice as wide as the plots on screen.
  expect(st.width > 2 * plotsBefore[2] && st.height > 700 && st.colours >= 16, JSON.stringify(st)).toBe(true);
  await A.waitFor((w) => JSON.parse(window.dpLab.layout()).plots[2] === w, plotsBefore[2], 'the layout back after the export');
  expect(png.bytes.includes(Buffer.from('Description')), 'a Description text chunk').toBe(true);
});

test('export("pdf") is refused naming the kinds', async ({ app: A }) => {
  const r = await A.call('export', 'pdf');
  expect(r, r).toContain('csv, csv_all, toml, png');
});

test('the exported TOML imports back to the same set-up', async ({ app: A }) => {
  const keysA = await exportsRun(A);
  const tomlText = (await download(A, 'toml')).bytes.toString('utf8');
  expect(await A.call('preset', 'paper1')).toBe('');
  expect(await A.call('import_toml', tomlText)).toBe('');
  const keysImported = await A.allKeys();
  const without = (o) => Object.fromEntries(Object.entries(o).filter(([k]) => k !== 'estimator.gain'));
  const back = sameKeys(without(keysA), without(keysImported));
  expect(back.ok, back.diff).toBe(true);
  expect(keysImported['estimator.gain']).toBe('0.2');
});

test('a bad TOML is refused naming the key and the line', async ({ app: A }) => {
  const r = await A.call('import_toml', '[wave]\nnoise = 0.1\namplitude = [1, 2]\n');
  expect(r.includes('line 3') && r.includes('wave.amplitude'), cut(r)).toBe(true);
});

test('a TOML file dropped on the canvas is imported', async ({ app: A }) => {
  await exportsRun(A);
  const tomlText = (await download(A, 'toml')).bytes.toString('utf8');
  const dropped = tomlText.replace(/^name = .*$/m, 'name = "dropped-lab"');
  await A.page.evaluate((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'lab.toml', { type: 'application/toml' }));
    const canvas = document.getElementById('the_canvas_id');
    canvas.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
    canvas.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, dropped);
  await A.waitState((s) => s.scenario === 'dropped-lab', 'the scenario named dropped-lab');
});
