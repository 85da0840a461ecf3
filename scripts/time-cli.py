#!/usr/bin/env python3
"""Times a whole command (process start to exit) N times; prints min / median / max in ms.

    scripts/time-cli.py 10 target/release/dp-sim run --scenario paper1 --csv target/out.csv
    scripts/time-cli.py 10 target/release/dp-sim run --scenario paper1 --summary target/s.json

What docs/PERFORMANCE.md reports for the CLI. Not a test: nothing here passes or fails.
"""
import statistics
import subprocess
import sys
import time

if len(sys.argv) < 3 or not sys.argv[1].isdigit():
    sys.exit(__doc__)
n, cmd = int(sys.argv[1]), sys.argv[2:]
ms = []
for _ in range(n):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ms.append(1e3 * (time.perf_counter() - t0))
print(f"{' '.join(cmd)}: min {min(ms):.1f} / median {statistics.median(ms):.1f} / max {max(ms):.1f} ms ({n} runs)")
