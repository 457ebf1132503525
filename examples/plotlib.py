"""Helpers shared by the examples' plot scripts (run them with /usr/bin/python3: numpy)."""
import numpy as np


def read_dump(path, need=("x", "y", "z", "d_u")):
    """Columns (dict name -> array) and box bounds (3x2) of the last snapshot of a LAMMPS text
    dump; stops with a message if a column in `need` is missing."""
    with open(path) as f:
        lines = f.read().splitlines()
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise SystemExit(f"{path}: not a LAMMPS text dump")
    lines = lines[starts[-1]:]
    n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    kb = next(i for i, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS"))
    box = np.array([list(map(float, lines[kb + 1 + d].split()[:2])) for d in range(3)])
    ka = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[ka].split()[2:]
    data = np.loadtxt(lines[ka + 1:ka + 1 + n], ndmin=2)
    for c in need:
        if c not in names:
            raise SystemExit(f"{path}: column {c} missing (has {' '.join(names)})")
    return {c: data[:, k] for k, c in enumerate(names)}, box


def binned_mean(x, v, edges):
    """Mean of v in the bins of x given by edges (NaN where a bin is empty)."""
    idx = np.digitize(x, edges) - 1
    ok = (idx >= 0) & (idx < len(edges) - 1)
    s = np.bincount(idx[ok], weights=v[ok], minlength=len(edges) - 1)
    c = np.bincount(idx[ok], minlength=len(edges) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        m = s / c
    m[c == 0] = np.nan
    return m
