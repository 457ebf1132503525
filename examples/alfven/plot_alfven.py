#!/usr/bin/python3
"""Circularly polarised Alfven wave: the transverse field against x_par, with the exact solution.

usage: /usr/bin/python3 plot_alfven.py DUMP [DUMP ...] [-o OUT.png] [--bins N]

Each DUMP is a final dump of in.alfven (out/<tag>.dump); the time and the wave's parameters are
read from <tag>.info next to it.  Two panels, B_1 = B.e1 (B_y for the aligned wave) and B_z,
against x_par = r.k folded into one wavelength [0, lambda).  A single dump shows every particle
(scatter); every dump is drawn as its mean in bins of x_par (one per particle spacing along k by
default), at the mean x_par of each bin.  The black curve is the exact solution at the first dump's time (the initial profile
translated by dir v_A t); a dump whose time differs draws its own exact curve dashed.  The title
gives L1 of B_1, B_z and |B_perp - exact| per dump (as alfven_error.py prints them).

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
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotlib import binned_mean, plot_exact, read_dump, save_png, scatter_particles  # noqa: E402
from alfven_error import BCOLS, analyse, read_info  # noqa: E402


def exact(xpar, info, t):
    va = info["bpar"] / np.sqrt(info["rho"])
    ph = 2.0 * np.pi * (xpar - info["dir"] * va * t) / info["lambda"]
    return info["amp"] * np.sin(ph), info["amp"] * np.cos(ph)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dumps", nargs="+", help="final dump(s) written by in.alfven")
    ap.add_argument("-o", "--out", help="output PNG (default: next to the first dump)")
    ap.add_argument("--bins", type=int, default=0,
                    help="bins over one wavelength (default: one per particle spacing)")
    args = ap.parse_args()
    out = args.out or os.path.splitext(args.dumps[0])[0] + ".png"

    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    single = len(args.dumps) == 1
    titles = []
    t0 = None
    for k, path in enumerate(args.dumps):
        d, _ = read_dump(path, ("x", "y") + BCOLS)
        info = read_info(path)
        r = analyse(path)
        cx, cy, lam, t = info["cx"], info["cy"], info["lambda"], info["time"]
        xpar = np.mod(cx * d["x"] + cy * d["y"], lam)
        q = (-cy * d["d2_B[1]"] + cx * d["d2_B[2]"], d["d2_B[3]"])
        lab = r["tag"]
        color = f"C{k}"
        nb = args.bins or max(8, int(round(r["n"])))
        edges = np.linspace(0.0, lam, nb + 1)
        xm = binned_mean(xpar, xpar, edges)    # drawn at the mean x_par of each bin
        titles.append(f"{lab} (t = {t:.4g}, {r['n']:.3g} per wavelength): L1 B1 {r['L1_B1']:.3e}, "
                      f"Bz {r['L1_Bz']:.3e}, Bperp {r['L1_Bperp']:.3e}")
        xf = np.linspace(0.0, lam, 801)
        t0 = plot_exact(axes, xf, lambda tt: exact(xf, info, tt), t, t0, color)
        if single:
            scatter_particles(axes, xpar, q)
        for c, ax in enumerate(axes):
            ax.plot(xm, binned_mean(xpar, q[c], edges), color=color, lw=1.2, marker="o", ms=2.5,
                    zorder=4, label=f"{lab} (binned)")
    axes[0].set_ylabel(r"$B_1 = \mathbf{B}\cdot\hat e_1$")
    axes[1].set_ylabel(r"$B_z$")
    axes[-1].set_xlabel(r"$x_\parallel = \mathbf{r}\cdot\hat k$ (mod $\lambda$)")
    axes[-1].set_xlim(0.0, lam)
    axes[0].legend(fontsize=7, loc="best")
    axes[0].set_title("\n".join(titles), fontsize=7)
    save_png(fig, out)


if __name__ == "__main__":
    main()
