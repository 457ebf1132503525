#!/usr/bin/env python3
"""L1 errors of a Sod dump against the exact Riemann solution (pure Python; no numpy needed).

usage: sod_compare.py DUMP [--time T] [--xmax 0.5] [--gamma 1.4]
The time is read from DUMP with .dump replaced by .time (written by in.sod) unless given.
Prints one line: SOD L1_rho=... L1_v=... L1_P=... n=... time=...
L1 is the particle average of |q - q_exact(x)| over |x| < xmax (away from the mirrored tube's
interface at x = +-1, whose waves do not reach |x| < 0.5 by t = 0.2).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sod_exact import riemann  # noqa: E402

LEFT, RIGHT = (1.0, 0.0, 1.0), (0.125, 0.0, 0.1)


def read_dump(path):
    with open(path) as f:
        lines = f.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    rows = [dict(zip(cols, map(float, l.split()))) for l in lines[k + 1:] if l.strip()]
    return rows


def l1_errors(rows, t, gamma=1.4, xmax=0.5):
    s = [0.0, 0.0, 0.0]
    n = 0
    for r in rows:
        x = r["x"]
        if abs(x) >= xmax:
            continue
        re, ve, pe = riemann(x, t, LEFT, RIGHT, gamma)
        p = (gamma - 1.0) * r["d_rho"] * r["d_u"]
        s[0] += abs(r["d_rho"] - re)
        s[1] += abs(r["vx"] - ve)
        s[2] += abs(p - pe)
        n += 1
    return [v / n for v in s], n


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dump")
    ap.add_argument("--time", type=float)
    ap.add_argument("--xmax", type=float, default=0.5)
    ap.add_argument("--gamma", type=float, default=1.4)
    a = ap.parse_args()
    t = a.time
    if t is None:
        with open(a.dump[:-5] + ".time" if a.dump.endswith(".dump") else a.dump + ".time") as f:
            t = float(f.read().split()[0])
    (lr, lv, lp), n = l1_errors(read_dump(a.dump), t, a.gamma, a.xmax)
    print(f"SOD L1_rho={lr:.6e} L1_v={lv:.6e} L1_P={lp:.6e} n={n} time={t:.10g}")


if __name__ == "__main__":
    main()
