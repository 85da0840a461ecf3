#!/usr/bin/env python3
"""Second check of the thruster measures of `dp-sim run --summary` (README, Thrusters): recomputes
wear, mean power and saturation per half-open window [FROM, TO) from the CSV's u1_N…u6_N columns,
independently of the Rust code. Usage: thruster-check.py run.csv 100:200 400:500"""
import csv
import math
import sys

RHO = 1025.0
DIAMETER_M = [2.0, 2.0, 2.0, 2.0, 4.0, 4.0]  # the documented defaults
MAX_N = [2e5, 2e5, 2e5, 2e5, 7.99e5, 7.99e5]


def main(path, windows):
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        it = header.index("t")
        iu = [header.index(f"u{i}_N") for i in range(1, 7)]
        data = [(float(r[it]), [float(r[i]) for i in iu]) for r in rows]
    coeff = [1.0 / math.sqrt(2.0 * RHO * math.pi * d * d / 4.0) for d in DIAMETER_M]
    out = []
    for a, b in windows:
        inside = [(t, u) for t, u in data if a <= t < b]
        wear = [sum(abs(q[1][i] - p[1][i]) for p, q in zip(inside, inside[1:])) / (b - a) for i in range(6)]
        power_kw = [sum(coeff[i] * abs(u[i]) ** 1.5 for _, u in inside) / len(inside) / 1e3 for i in range(6)]
        sat = [100.0 * sum(abs(u[i]) >= MAX_N[i] for _, u in inside) / len(inside) for i in range(6)]
        out.append((a, b, wear, power_kw, sat))
        print(f"[{a:g}, {b:g}): {len(inside)} samples")
        print("  wear N/s   ", " ".join(f"{w:.4g}" for w in wear), f" total {sum(wear):.5g}")
        print("  power kW   ", " ".join(f"{p:.4g}" for p in power_kw), f" total {sum(power_kw):.5g}")
        print("  saturated %", " ".join(f"{s:.3g}" for s in sat))
    if len(out) >= 2:
        (_, _, w0, p0, _), (_, _, w1, p1, _) = out[0], out[1]
        print(f"ratio first/second window: wear {sum(w0) / sum(w1):.4g}, mean power {sum(p0) / sum(p1):.4g}")


if __name__ == "__main__":
    main(sys.argv[1], [tuple(float(x) for x in w.split(":")) for w in sys.argv[2:]])
