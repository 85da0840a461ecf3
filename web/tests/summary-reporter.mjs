// The end of the suite's output, where check.sh's failure tail shows it: each failed test's name
// and what it saw (its error's first lines), the figures the tests measured, and one line with
// the counts. Nothing here decides a result.
const clip = (s, n) => (s.length > n ? `${s.slice(0, n)}…` : s);
const strip = (s) => String(s ?? '').replace(/\u001b\[[0-9;]*m/g, '');

export default class SummaryReporter {
  constructor() {
    this.failed = [];
    this.measured = [];
    this.counts = { passed: 0, failed: 0, skipped: 0, flaky: 0 };
    this.t0 = Date.now();
  }

  printsToStdio() {
    return true;
  }

  onTestEnd(test, result) {
    const name = test.titlePath().filter(Boolean).slice(1).join(' › ');
    // A test's annotations are in its result (and, in some versions, on the test too): once each.
    for (const a of new Set([...(result.annotations ?? []), ...test.annotations].map((x) => `${x.type}\u0000${x.description}`))) {
      const [type, description] = a.split('\u0000');
      if (type === 'measured') this.measured.push(`${name}: ${description}`);
    }
    if (result.status === 'passed') this.counts.passed += 1;
    else if (result.status === 'skipped') this.counts.skipped += 1;
    else {
      this.counts.failed += 1;
      const err = strip(result.error?.message || result.errors?.[0]?.message || result.status);
      const lines = err.split('\n').filter((l) => l.trim() !== '').slice(0, 6).map((l) => clip(l, 300));
      this.failed.push({ name, lines });
    }
  }

  onEnd(result) {
    const out = [];
    if (this.measured.length) {
      out.push('', 'measured (figures, not checks):');
      for (const m of this.measured) out.push(`  ${clip(m, 400)}`);
    }
    if (this.failed.length) {
      out.push('', `FAILED tests (${this.failed.length}):`);
      for (const f of this.failed) {
        out.push(`  ✘ ${f.name}`);
        for (const l of f.lines) out.push(`      ${l}`);
      }
    }
    const c = this.counts;
    const s = ((Date.now() - this.t0) / 1000).toFixed(0);
    out.push('', `browser suite: ${result.status}: ${c.passed} passed, ${c.failed} failed, ${c.skipped} skipped in ${s} s` +
      (this.failed.length ? `; failed: ${this.failed.map((f) => f.name).join(' | ')}` : ''));
    console.log(out.join('\n'));
  }
}
