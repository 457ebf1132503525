#!/usr/bin/env python3
"""Compare two LAMMPS text dumps of the same atoms (sorted by id) column by column.

usage: compare_dumps.py A B RELTOL [ABSTOL]
Exit 0 if every value agrees to max(RELTOL*scale, ABSTOL), where scale is the column's largest
magnitude; prints the worst relative difference per column either way.
"""
import sys


def read(path):
    with open(path) as f:
        lines = f.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    rows = [list(map(float, l.split())) for l in lines[k + 1:] if l.strip()]
    return cols, rows


def main():
    a, b, rtol = sys.argv[1], sys.argv[2], float(sys.argv[3])
    atol = float(sys.argv[4]) if len(sys.argv) > 4 else 0.0
    ca, ra = read(a)
    cb, rb = read(b)
    if ca != cb or len(ra) != len(rb):
        print(f"FAIL: {a} and {b} differ in columns or atom count")
        return 1
    ok = True
    for c, name in enumerate(ca):
        scale = max(max(abs(r[c]) for r in ra), 1e-300)
        worst = max(abs(x[c] - y[c]) for x, y in zip(ra, rb))
        good = worst <= max(rtol * scale, atol)
        ok &= good
        print(f"  {name:10s} max|diff|/max|value| = {worst / scale:.3e} {'ok' if good else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
