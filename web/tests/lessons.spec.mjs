// A lesson in the page (docs/LESSONS.md, "In the app"): a link `#lesson=…` opens it with its
// controls locked, the run pauses at the step's pause, a number answer is graded wrong then
// right, the answers download as CSV, Next sets up step 2, and a dropped invalid lesson file is
// refused naming its line, and hostile lessons are refused with a clear message. Every wait is for
// a state: dpLab.state() or dpLab.layout(). The lesson's walk-through runs on a page opened from
// its link; the dropped files on the worker's page (`app`), which the good lesson dropped last
// leaves again.
import fs from 'node:fs';
import { test, expect, openLab, cut, STATE_MS, LESSON_LOCKS as LESSON, lessonFragment } from './lab.mjs';

const layout = async (L) => JSON.parse(await L.call('layout'));
const widget = async (L, name) => ((await layout(L)).lesson_widgets || []).find(([n]) => n === name)?.[1];

/** Clicks the strip's widget `name` at its centre, once it is drawn. */
async function tap(L, name) {
  let rect;
  await expect
    .poll(async () => !!(rect = await widget(L, name)), { message: `the strip's ${name} is drawn`, timeout: STATE_MS })
    .toBe(true);
  const [x, y, w, h] = rect;
  await L.page.mouse.click(x + w / 2, y + h / 2);
}

async function waitLayout(L, pred, what) {
  let last;
  await expect
    .poll(async () => pred((last = await layout(L))), { message: what, timeout: STATE_MS })
    .toBe(true)
    .catch((e) => {
      throw new Error(`${what}: last layout ${cut(JSON.stringify(last), 600)}\n${e.message}`);
    });
  return last;
}

test('a lesson link opens its lesson, locked, and its steps run, grade, export the answers and lead on', async ({ browser, served }) => {
  const L = await openLab(browser, `${served}#${lessonFragment(LESSON)}`);
  try {
    await test.step('a lesson link opens its lesson at step 1, paused at its start, with its controls locked', async () => {
      const lay = await waitLayout(L, (l) => JSON.stringify(l.lesson_step) === '[1,2]', 'the strip at step 1 of 2');
      expect(lay.locked, JSON.stringify(lay.locked)).toEqual(expect.arrayContaining(['wave.omega', 'corrector.mode']));
      const s = await L.state();
      expect([s.t, s.running], JSON.stringify(s)).toEqual([20, false]);
      // A drag along the locked ω slider changes nothing.
      const [sx, sy, sw, sh] = lay.omega_slider || [0, 0, 0, 0];
      if (sw > 0) {
        await L.page.mouse.move(sx + 4, sy + sh / 2);
        await L.page.mouse.down();
        await L.page.mouse.move(sx + sw - 4, sy + sh / 2, { steps: 8 });
        await L.page.mouse.up();
      }
      await waitLayout(L, (l) => (l.locked || []).includes('wave.omega'), 'a frame after the drag');
      expect(await L.call('get', 'wave.omega')).toBe('0.455');
      // Nor does the browser API: dpLab.set answers why.
      expect(await L.call('set', 'wave.omega', 0.3)).toContain('locks it');
      expect(await L.call('get', 'wave.omega')).toBe('0.455');
    });

    await test.step('Start runs the step to its pause, and a number answer is graded wrong, then right', async () => {
      await tap(L, 'Start lesson step');
      await L.waitState((s) => s.t === 60 && !s.running, 'paused at the step’s pause, t = 60 s');
      await tap(L, 'Your answer');
      await L.page.keyboard.type('0.3');
      await tap(L, 'Check my answer');
      await waitLayout(L, (l) => l.lesson_grade === 'wrong', 'graded wrong');
      await tap(L, 'Your answer');
      await L.page.keyboard.press('Control+A');
      await L.page.keyboard.type('0.455');
      await tap(L, 'Check my answer');
      await waitLayout(L, (l) => l.lesson_grade === 'right', 'graded right');
    });

    await test.step('the answers download as CSV, one row each', async () => {
      await tap(L, 'Share and answers');
      const download = L.page.waitForEvent('download', { timeout: STATE_MS });
      await tap(L, 'Export my answers (CSV)');
      const file = await (await download).path();
      const csv = fs.readFileSync(file, 'utf8').trim().split('\n');
      expect(csv[0]).toBe('lesson,step,question,answer,result,time');
      expect(csv.slice(1).map((r) => r.split(',').slice(0, 5).join(','))).toEqual([
        "Locks,1,What is the sea's ω?,0.3,wrong",
        "Locks,1,What is the sea's ω?,0.455,right",
      ]);
    });

    await test.step('Next sets up step 2 from the pause, with its edit', async () => {
      await tap(L, 'Lesson next');
      await waitLayout(L, (l) => JSON.stringify(l.lesson_step) === '[2,2]', 'the strip at step 2 of 2');
      const s = await L.state();
      expect(s.t).toBe(60);
      expect(await L.call('get', 'setpoint')).toContain('5');
      // The step's edit changed the run, and the address bar still holds the lesson: a reload
      // opens the lesson, not the step's set-up.
      expect(await L.page.evaluate(() => location.hash.startsWith('#lesson='))).toBe(true);
    });

    await test.step('leaving the lesson gives the address bar back to the run’s link', async () => {
      await tap(L, 'Leave the lesson');
      await L.waitFor(() => location.hash.includes('preset='), null, 'the run’s link in the address bar');
    });
  } finally {
    await L.close();
  }
});

/** Drops a file named `name` with `text` on the page's canvas. */
async function drop(L, name, text) {
  await L.page.evaluate(
    ([n, t]) => {
      const dt = new DataTransfer();
      dt.items.add(new File([t], n, { type: 'application/toml' }));
      const canvas = document.getElementById('the_canvas_id');
      canvas.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
      canvas.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    },
    [name, text],
  );
}

test('a dropped invalid lesson file is refused naming its line', async ({ app: L }) => {
  const bad = LESSON.replace('plot = "plot_position"', 'colour = "red"\nplot = "plot_position"');
  const line = bad.split('\n').findIndex((l) => l.startsWith('colour')) + 1;
  await drop(L, 'bad-lesson.toml', bad);
  const s = await L.waitState((st) => st.notice.includes('bad-lesson.toml'), 'the refusal of bad-lesson.toml');
  expect(s.notice, s.notice).toContain(`line ${line}`);
  expect(s.notice).toContain('colour');
});

test('hostile lessons are refused with a clear message and the page runs on', async ({ app: L }) => {
  await L.reset('preset=paper1&speed=1');
  // The same hostile files as the native lesson test (tests/native/lesson_app.rs).
  const step = '[[steps]]\nlink = "preset=paper1"\nfirst = "a"\nwhy = "b"\nplot = "plot_thrust"\n';
  const head = 'title = "t"\naudience = "a"\n';
  const kp = 'controller.kp=%5B%5B2.13e11,0,0%5D,%5B0,9.9e10,0%5D,%5B0,0,4.49e13%5D%5D';
  const hostile = [
    [head + step.repeat(10000), 'at most 50 steps'],
    [`title = "t"\naudience = "${'x'.repeat(3 << 20)}"\n${step}`, 'larger than'],
    [`${head}${step}colour = "red"\n`, 'line 8'],
    [`${head}${step}pause_s = 31557600\n`, 'pause_s'],
    [`${head}${step}checks = ["mean(no_such_signal) over [0, 10) below 1 m"]\n`, 'not a signal'],
    [step.replace('preset=paper1', `preset=paper1&${kp}`).replace('[[steps]]\n', `${head}[[steps]]\nstart_s = 190\n`), 'diverged'],
  ];
  // The app's notices are logged (warnings for refusals); a lesson's own error is the session's
  // notice, which dpLab.state() reports.
  const logged = [];
  const onConsole = (m) => logged.push(m.text());
  L.page.on('console', onConsole);
  try {
    for (const [i, [text, needle]] of hostile.entries()) {
      const name = `h${i}.toml`;
      await drop(L, name, text);
      const said = () => [L.lastState?.notice || '', ...logged].find((m) => m.includes(needle) && (m.includes(name) || m.includes('not started')));
      await expect
        .poll(async () => {
          L.lastState = await L.state();
          return !!said();
        }, { message: `${name}: a message with "${needle}"`, timeout: STATE_MS })
        .toBe(true);
      expect((await layout(L)).lesson_step ?? null, `${name}: no lesson started`).toBeNull();
    }
  } finally {
    L.page.off('console', onConsole);
  }
  // The page runs on: the run steps, and a good lesson opens the same way.
  const t0 = (await L.state()).t;
  await L.call('step', 20);
  await L.waitState((st) => st.t > t0, 'the run steps after the hostile files');
  await drop(L, 'good.toml', LESSON);
  await waitLayout(L, (l) => Array.isArray(l.lesson_step) && l.lesson_step[0] === 1, 'the good lesson opens at step 1');
  await tap(L, 'Leave the lesson');
  await waitLayout(L, (l) => (l.lesson_step ?? null) === null, 'the lesson left');
});
