#!/usr/bin/python3
"""Anisotropic Gaussian pulse: u along the field axis x and across it, with the exact solution.

usage: /usr/bin/python3 plot_pulse.py DUMP [DUMP ...] [-o OUT.png] [--center XC YC ZC]
                                       [--width W] [--bins N]

Each DUMP is a file written by in.pulse (out/<tag>.dump, columns id x y z d_u c_err, where c_err
is the exact value of compute hypdiff/error).

Left: u against x for the particles near the axis through the centre, |y - yc| < W and
|z - zc| < W (W defaults to one mean particle spacing, (V/N)^(1/3)).  Right: the transverse
profile, u against y for the particles with |x - xc| < W and |z - zc| < W (the exact profile
keeps its initial width sigma0 there).  Each panel shows the particles (scatter, first dump
only), their mean in bins, and the exact solution at the same particles, averaged in the same
bins: the exact value changes by a factor of up to exp(-W^2/sigma0^2) across the selection
window, so the data are compared with the exact values at their own positions, not with the
on-axis curve.  With several dumps (e.g. several N or variants) their binned profiles are
overlaid.  The title gives the L1 error over all particles recomputed from the dump (it should
match the RESULT line).

The PNG is written next to the first dump (<dump without .dump>.png) unless -o is given.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from plotlib import binned_mean, read_dump as _read_dump  # noqa: E402


def read_dump(path):
    return _read_dump(path, ("x", "y", "z", "d_u", "c_err"))


def wrap(d, length):
    """Minimum-image offset in a periodic box."""
    return d - length * np.round(d / length)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dumps", nargs="+", help="dump file(s) written by in.pulse")
    ap.add_argument("-o", "--out", help="output PNG (default: next to the first dump)")
    ap.add_argument("--center", type=float, nargs=3, default=[0.5, 0.5, 0.5],
                    metavar=("XC", "YC", "ZC"), help="centre of the pulse (0.5 0.5 0.5)")
    ap.add_argument("--width", type=float, default=0.0,
                    help="half-width W of the selection window (default: one mean spacing)")
    ap.add_argument("--bins", type=int, default=0,
                    help="bins along each profile (default: one per mean spacing)")
    args = ap.parse_args()
    out = args.out or os.path.splitext(args.dumps[0])[0] + ".png"
    c = np.array(args.center)

    fig, (ax, ay) = plt.subplots(1, 2, figsize=(12, 4.8))
    titles = []
    for k, path in enumerate(args.dumps):
        d, box = read_dump(path)
        L = box[:, 1] - box[:, 0]
        pos = np.stack([d["x"], d["y"], d["z"]], axis=1)
        off = wrap(pos - c, L)    # offsets from the centre, minimum image
        u, ex = d["d_u"], d["c_err"]
        lab = os.path.splitext(os.path.basename(path))[0]
        spacing = (np.prod(L) / len(u)) ** (1.0 / 3.0)
        w = args.width or spacing
        for a, axis, others in ((ax, 0, (1, 2)), (ay, 1, (0, 2))):
            sel = (np.abs(off[:, others[0]]) < w) & (np.abs(off[:, others[1]]) < w)
            nb = args.bins or max(10, int(round(L[axis] / spacing)))
            edges = np.linspace(-0.5 * L[axis], 0.5 * L[axis], nb + 1)
            mid = c[axis] + 0.5 * (edges[1:] + edges[:-1])
            s = off[sel, axis]
            if k == 0:
                if len(args.dumps) == 1:
                    a.scatter(c[axis] + s, u[sel], s=4, color="0.6", alpha=0.6,
                              label=f"particles ({sel.sum()})")
                a.plot(mid, binned_mean(s, ex[sel], edges), color="k", lw=1.3,
                       label="exact (c_err, same particles)")
            a.plot(mid, binned_mean(s, u[sel], edges), color=f"C{k}", lw=1.3,
                   drawstyle="steps-mid", label=f"{lab} (bin mean)")
        titles.append(f"{lab}: L1 = {np.mean(np.abs(u - ex)):.3e} over {len(u)} atoms, "
                      f"window |.| < {w:.4g}")
    ax.set_xlabel("x (along the field)")
    ax.set_ylabel("u")
    ax.set_title(f"near the axis: |y - {c[1]:g}| < W, |z - {c[2]:g}| < W", fontsize=9)
    ay.set_xlabel("y (across the field)")
    ay.set_ylabel("u")
    ay.set_title(f"transverse: |x - {c[0]:g}| < W, |z - {c[2]:g}| < W", fontsize=9)
    for a in (ax, ay):
        a.legend(fontsize=7, loc="best")
    fig.suptitle("\n".join(titles), fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
