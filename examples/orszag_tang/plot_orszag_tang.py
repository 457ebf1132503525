#!/usr/bin/python3
"""Orszag-Tang vortex: density maps and the div B / energy history.

usage: /usr/bin/python3 plot_orszag_tang.py DUMP [DUMP ...] [--series S.txt ...] [-o OUT.png]
                                            [--field d_rho|P|Bmag|divb]

Each DUMP is a dump of in.orszag_tang (out/<tag>_tmap.dump at t = 0.5, or out/<tag>_tend.dump),
columns id x y z vx vy vz d_rho d_u d2_B[1] d2_B[2] d2_B[3] v_psi d_h c_db.  Top row: one map per
dump of the density (or of --field: the pressure P = (gamma - 1) rho u, |B|, or h|div B|/|B|),
the particle values of one lattice layer in z (the flow does not depend on z) interpolated
linearly on the Delaunay triangles of their x-y positions.  Bottom row: the mean and the maximum of h |div B|/|B| against time (log
scale) and the relative error of the total energy E_kin + E_th + E_mag, from the time series
out/<tag>.txt (found next to each dump, or given with --series).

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
from plotlib import label_axes, map_axes, read_dump, save_png  # noqa: E402
from ot_summary import read_series  # noqa: E402

GAMMA = 5.0 / 3.0
LABELS = {"d_rho": r"density $\rho$", "P": r"pressure $P$", "Bmag": r"$|\mathbf{B}|$",
          "divb": r"$h|\nabla\cdot\mathbf{B}|/|\mathbf{B}|$"}


def series_of(dump):
    base = os.path.splitext(dump)[0]
    for suffix in ("_tmap", "_tend"):
        if base.endswith(suffix):
            base = base[: -len(suffix)]
    return base + ".txt"


def field(d, name):
    if name == "d_rho":
        return d["d_rho"]
    if name == "P":
        return (GAMMA - 1.0) * d["d_rho"] * d["d_u"]
    if name == "Bmag":
        return np.sqrt(d["d2_B[1]"] ** 2 + d["d2_B[2]"] ** 2 + d["d2_B[3]"] ** 2)
    if name == "divb":
        if "c_db" not in d:
            raise SystemExit("the dump has no c_db column")
        return d["c_db"]
    raise SystemExit(f"unknown field {name}")


def one_layer(d, spacing):
    """Indices of the particles of one lattice layer in z (the problem does not depend on z, and
    the layers stay apart: v_z = 0), so that their x-y positions can be triangulated."""
    z = d["z"]
    return np.nonzero(z < np.min(z) + 0.5 * spacing)[0]


def periodic_pad(x, y, q, box, margin):
    """The points plus their periodic images within `margin` of the box edges in x and y (so
    that the triangulation covers the whole box)."""
    lx, ly = box[0, 1] - box[0, 0], box[1, 1] - box[1, 0]
    xs, ys, qs = [x], [y], [q]
    for ox in (-lx, 0.0, lx):
        for oy in (-ly, 0.0, ly):
            if ox == 0.0 and oy == 0.0:
                continue
            xx, yy = x + ox, y + oy
            ok = ((xx > box[0, 0] - margin) & (xx < box[0, 1] + margin)
                  & (yy > box[1, 0] - margin) & (yy < box[1, 1] + margin))
            xs.append(xx[ok])
            ys.append(yy[ok])
            qs.append(q[ok])
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(qs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dumps", nargs="+", help="dumps written by in.orszag_tang")
    ap.add_argument("--series", nargs="*", help="time series (default: <tag>.txt of each dump)")
    ap.add_argument("-o", "--out", help="output PNG (default: next to the first dump)")
    ap.add_argument("--field", default="d_rho", choices=sorted(LABELS), help="mapped quantity")
    args = ap.parse_args()
    out = args.out or os.path.splitext(args.dumps[0])[0] + ".png"
    series = args.series if args.series is not None else [series_of(p) for p in args.dumps]
    series = [p for k, p in enumerate(series) if os.path.exists(p) and p not in series[:k]]

    nd = len(args.dumps)
    ncol = max(nd, 2)
    fig = plt.figure(figsize=(4.2 * ncol, 8.4))
    gs = fig.add_gridspec(2, ncol, height_ratios=(1.15, 1.0))
    maps = []
    for k, path in enumerate(args.dumps):
        d, box = read_dump(path, ("x", "y", "z", "d_rho", "d_u", "d2_B[1]", "d2_B[2]", "d2_B[3]"))
        q = field(d, args.field)
        vol = np.prod(box[:, 1] - box[:, 0])
        spacing = (vol / len(q)) ** (1.0 / 3.0)
        sel = one_layer(d, spacing)
        x, y, m = periodic_pad(d["x"][sel], d["y"][sel], q[sel], box, 2.0 * spacing)
        maps.append((path, x, y, m, q, box))
    vmin = min(np.min(m) for _, _, _, m, _, _ in maps)
    vmax = max(np.max(m) for _, _, _, m, _, _ in maps)
    for k, (path, x, y, m, q, box) in enumerate(maps):
        ax = fig.add_subplot(gs[0, k])
        im = ax.tripcolor(x, y, m, cmap="viridis", vmin=vmin, vmax=vmax, shading="gouraud")
        map_axes(ax, box)
        ax.set_title(f"{os.path.basename(path)}\n{LABELS[args.field]}: min {np.min(q):.3f}, "
                     f"max {np.max(q):.3f}", fontsize=7)
        fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04)

    axd = fig.add_subplot(gs[1, 0])
    axe = fig.add_subplot(gs[1, 1])
    for k, p in enumerate(series):
        s = read_series(p)
        lab = os.path.splitext(os.path.basename(p))[0]
        axd.semilogy(s["time"], s["divb_mean"], color=f"C{k}", lw=1.3, label=f"{lab} mean")
        axd.semilogy(s["time"], s["divb_max"], color=f"C{k}", lw=0.9, ls="--", label=f"{lab} max")
        axe.plot(s["time"], s["dE"], color=f"C{k}", lw=1.3, label=lab)
    if series:    # the initial field is divergence-free: start the axis at the values of t > 0.05
        lows = [np.min(s["divb_mean"][s["time"] > 0.05]) for s in map(read_series, series)
                if np.any(s["time"] > 0.05)]
        if lows and min(lows) > 0:
            axd.set_ylim(bottom=0.3 * min(lows))
    label_axes(axd, "t", r"$h|\nabla\cdot\mathbf{B}|/|\mathbf{B}|$", 6)
    label_axes(axe, "t", r"$(E - E_0)/E_0$", 6)
    save_png(fig, out)


if __name__ == "__main__":
    main()
