// The headless Chromium that the browser suite (playwright.config.mjs) and the page bench (bench.mjs) launch:
// Debian's, software WebGL (this machine has no GPU), none of Chromium's background networking
// (the closed network refuses it).
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--enable-unsafe-swiftshader',
  '--use-angle=swiftshader',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-dev-shm-usage',
  // performance.memory with exact figures, and window.gc() for the soak.
  '--enable-precise-memory-info',
  '--js-flags=--expose-gc',
];
