// The browser suite of the DP Lab page (web/tests/*.spec.mjs): Playwright Test driving Debian's
// headless Chromium (web/chromium.mjs), which draws eframe's WebGL2 canvas in software.
//
//   web/run-e2e.sh                          build the page, then the suite (what check.sh runs)
//   cd web && npx playwright test fuzz      one area (a file name filter), serving ../dist/
//   E2E_URL=http://127.0.0.1:8080/ npx playwright test    against a running server
//
// Two workers at most (two cores): the soak's page runs beside the teacher's, tablet and
// fallback pages. Every timeout is a deadline on a state, generous because the machine may be
// busy with other CPU-bound work; the suite reports timings, it never checks one.
import { defineConfig } from '@playwright/test';
import { CHROMIUM, CHROMIUM_ARGS } from './chromium.mjs';

const SOAK_S = Number(process.env.E2E_SOAK_S ?? 180);

export default defineConfig({
  testDir: 'tests',
  testMatch: /.*\.spec\.mjs$/,
  outputDir: 'out/test-results',
  globalSetup: './tests/global-setup.mjs',
  workers: Number(process.env.E2E_WORKERS ?? 2),
  fullyParallel: false,
  retries: 0,
  // A test's deadline; the soak's grows with E2E_SOAK_S (its own test.setTimeout).
  timeout: 10 * 60_000,
  globalTimeout: (60 + 2 * Math.max(0, SOAK_S) / 60) * 60_000,
  expect: { timeout: 90_000 },
  reporter: [
    ['list'],
    ['json', { outputFile: 'out/e2e-report.json' }],
    ['./tests/summary-reporter.mjs'],
  ],
  use: {
    browserName: 'chromium',
    headless: true,
    viewport: { width: 1280, height: 800 },
    deviceScaleFactor: 1,
    acceptDownloads: true,
    actionTimeout: 60_000,
    navigationTimeout: 240_000,
    launchOptions: { executablePath: CHROMIUM, args: CHROMIUM_ARGS },
    trace: 'off',
    screenshot: 'only-on-failure',
  },
});
