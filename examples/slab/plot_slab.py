#!/usr/bin/python3
"""Diffusing slab: u against x, with the exact telegraph solution.

usage: /usr/bin/python3 plot_slab.py DUMP [DUMP ...] [-o OUT.png] [--bins N] [--xlim A B]

Each DUMP is a file written by in.slab (out/<tag>.dump, columns id x y z d_u c_err, where c_err
is the exact value of compute hypdiff/error).  c_err is 0 for atoms outside the compute's group
(in.slab: |x| >= 2.5, near the periodic second step), so the exact curve and the error are drawn
only where c_err != 0.

Top panel: u of every particle (scatter, first dump only), the mean of u in slices of x
(binned over y and z), and the exact curve.  Bottom panel: the binned u - exact.  With several
dumps (e.g. the four variants) their binned profiles are overlaid.  The title gives the L1 error
recomputed from the dump, which should match the RESULT line of the run.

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
from plotlib import binned_mean as _binned_mean, read_dump as _read_dump  # noqa: E402


def binned_mean(x, v, edges):
    """Binned mean and the count per bin."""
    idx = np.digitize(x, edges) - 1
    ok = (idx >= 0) & (idx < len(edges) - 1)
    return _binned_mean(x, v, edges), np.bincount(idx[ok], minlength=len(edges) - 1)


def read_dump(path):
    return _read_dump(path, ("x", "y", "z", "d_u", "c_err"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dumps", nargs="+", help="dump file(s) written by in.slab")
    ap.add_argument("-o", "--out", help="output PNG (default: next to the first dump)")
    ap.add_argument("--bins", type=int, default=0,
                    help="number of x slices (default: one per mean particle spacing)")
    ap.add_argument("--xlim", type=float, nargs=2, metavar=("A", "B"), help="x range to show")
    args = ap.parse_args()
    out = args.out or os.path.splitext(args.dumps[0])[0] + ".png"

    fig, (ax, axe) = plt.subplots(2, 1, figsize=(9, 7), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1.4]})
    titles = []
    for k, path in enumerate(args.dumps):
        d, box = read_dump(path)
        x, u, ex = d["x"], d["d_u"], d["c_err"]
        lab = os.path.splitext(os.path.basename(path))[0]
        vol = np.prod(box[:, 1] - box[:, 0])
        spacing = (vol / len(x)) ** (1.0 / 3.0)
        nb = args.bins or max(10, int(round((box[0, 1] - box[0, 0]) / spacing)))
        edges = np.linspace(box[0, 0], box[0, 1], nb + 1)
        mid = 0.5 * (edges[1:] + edges[:-1])
        ub, _ = binned_mean(x, u, edges)
        grp = ex != 0.0
        color = f"C{k}"
        if k == 0:
            if len(args.dumps) == 1:
                ax.scatter(x, u, s=1, color="0.6", alpha=0.3, rasterized=True,
                           label="particles")
            o = np.argsort(x[grp])
            ax.plot(x[grp][o], ex[grp][o], color="k", lw=1.2, label="exact (c_err)")
        ax.plot(mid, ub, color=color, lw=1.4, drawstyle="steps-mid",
                label=f"{lab} (mean over y, z)")
        eb, cnt = binned_mean(x[grp], u[grp] - ex[grp], edges)
        eb[cnt == 0] = np.nan
        axe.plot(mid, eb, color=color, lw=1.2, drawstyle="steps-mid", label=lab)
        if grp.any():
            titles.append(f"{lab}: L1 = {np.mean(np.abs(u[grp] - ex[grp])):.3e} "
                          f"over {grp.sum()} atoms")
    ax.set_ylabel("u")
    ax.legend(fontsize=7, loc="best")
    ax.set_title("\n".join(titles), fontsize=8)
    axe.axhline(0.0, color="k", lw=0.6)
    axe.set_xlabel("x")
    axe.set_ylabel("binned u - exact")
    if args.xlim:
        axe.set_xlim(*args.xlim)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
