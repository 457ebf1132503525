#!/usr/bin/python3
"""Diffusion around a ring: u against azimuth in the annulus, and maps of u in the x-y plane.

usage: /usr/bin/python3 plot_ring.py DUMP [DUMP ...] [-o OUT.png] [--rmin R] [--rmax R] [--bins N]

Each DUMP is a file written by in.ring (out/<tag>.dump, columns id x y z d_u c_err, where c_err
is the exact value of compute hypdiff/error; u does not depend on z).

Top panel: u against the azimuth phi = atan2(y, x) for the particles with rmin < r < rmax
(default 0.55 < r < 0.65, the middle of the hot annulus 0.5 < r < 0.7): the particles (scatter,
first dump only), their mean in phi bins, and the exact solution at the same particles (mean in
the same bins, since the exact value depends on r as well as phi).  With several dumps their
binned profiles are overlaid.  Below, for each dump: the map of u in x-y (mean over z in square
cells) and the map of u - exact, with the annulus r = 0.5, 0.7 and the field edge r = 0.95 drawn.
The titles give the L1 error over all particles recomputed from the dump (it should match the
RESULT line) and the fraction of the initial excess heat found outside the annulus.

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

U_BG, U_HOT, R1, R2, DPHI, RB = 10.0, 12.0, 0.5, 0.7, np.pi / 12.0, 0.95


def xy_map(x, y, v, box, n):
    ex = np.linspace(box[0, 0], box[0, 1], n + 1)
    ey = np.linspace(box[1, 0], box[1, 1], n + 1)
    s, _, _ = np.histogram2d(x, y, bins=[ex, ey], weights=v)
    c, _, _ = np.histogram2d(x, y, bins=[ex, ey])
    with np.errstate(invalid="ignore", divide="ignore"):
        m = s / c
    return m.T, (ex[0], ex[-1], ey[0], ey[-1])


def circles(ax):
    t = np.linspace(0.0, 2.0 * np.pi, 400)
    for r, ls in ((R1, "-"), (R2, "-"), (RB, ":")):
        ax.plot(r * np.cos(t), r * np.sin(t), color="k", lw=0.6, ls=ls)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dumps", nargs="+", help="dump file(s) written by in.ring")
    ap.add_argument("-o", "--out", help="output PNG (default: next to the first dump)")
    ap.add_argument("--rmin", type=float, default=0.55, help="inner radius of the band (0.55)")
    ap.add_argument("--rmax", type=float, default=0.65, help="outer radius of the band (0.65)")
    ap.add_argument("--bins", type=int, default=180, help="number of phi bins (180)")
    args = ap.parse_args()
    out = args.out or os.path.splitext(args.dumps[0])[0] + ".png"

    nd = len(args.dumps)
    fig = plt.figure(figsize=(11, 4.2 + 4.4 * nd))
    gs = fig.add_gridspec(1 + nd, 2, height_ratios=[1.0] + [1.15] * nd)
    ax = fig.add_subplot(gs[0, :])
    edges = np.linspace(-np.pi, np.pi, args.bins + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    for k, path in enumerate(args.dumps):
        d, box = read_dump(path)
        x, y, u, ex = d["x"], d["y"], d["d_u"], d["c_err"]
        lab = os.path.splitext(os.path.basename(path))[0]
        r = np.hypot(x, y)
        phi = np.arctan2(y, x)
        band = (r > args.rmin) & (r < args.rmax)
        if k == 0:
            if nd == 1:
                ax.scatter(phi[band], u[band], s=2, color="0.6", alpha=0.4, rasterized=True,
                           label=f"particles, {args.rmin} < r < {args.rmax}")
            ax.plot(mid, binned_mean(phi[band], ex[band], edges), color="k", lw=1.2,
                    label="exact (c_err, same particles)")
        ax.plot(mid, binned_mean(phi[band], u[band], edges), color=f"C{k}", lw=1.2,
                label=f"{lab} (bin mean)")

        # maps: one row per dump
        ncell = max(8, int(round(np.sqrt(len(x) / 16.0))))    # the glass is 16 particles thick
        mu, ext = xy_map(x, y, u, box, ncell)
        me, _ = xy_map(x, y, u - ex, box, ncell)
        a1 = fig.add_subplot(gs[1 + k, 0])
        im = a1.imshow(mu, origin="lower", extent=ext, cmap="inferno", vmin=U_BG,
                       vmax=max(U_BG + 1e-6, np.nanmax(mu)), interpolation="nearest")
        circles(a1)
        fig.colorbar(im, ax=a1, shrink=0.85, label="u")
        # heat outside the annulus over the total excess sum(u - u_bg), which the scheme
        # conserves, so it equals the initial excess (all particles have the same mass)
        excess = u - U_BG
        outside = (r <= R1) | (r >= R2)
        tot = excess.sum()
        frac = excess[outside].sum() / tot if tot != 0 else np.nan
        l1 = np.mean(np.abs(u - ex))
        a1.set_title(f"{lab}\nu (mean over z); L1 = {l1:.3e}, outside annulus = {frac:.3f}",
                     fontsize=8)
        a1.set_xlabel("x")
        a1.set_ylabel("y")
        a2 = fig.add_subplot(gs[1 + k, 1])
        lim = np.nanmax(np.abs(me)) or 1.0
        im2 = a2.imshow(me, origin="lower", extent=ext, cmap="RdBu_r", vmin=-lim, vmax=lim,
                        interpolation="nearest")
        circles(a2)
        fig.colorbar(im2, ax=a2, shrink=0.85, label="u - exact")
        a2.set_title("u - exact (mean over z)", fontsize=8)
        a2.set_xlabel("x")
    for s in (-DPHI, DPHI):
        ax.axvline(s, color="0.4", lw=0.6, ls=":")
    ax.set_xlim(-np.pi, np.pi)
    ax.set_xlabel("azimuth phi [rad] (initial patch |phi| < pi/12, dotted)")
    ax.set_ylabel("u")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print("wrote", out)


if __name__ == "__main__":
    main()
