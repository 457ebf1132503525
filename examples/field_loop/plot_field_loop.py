#!/usr/bin/python3
"""Field-loop advection: maps of |B| and the magnetic energy against time.

usage: /usr/bin/python3 plot_field_loop.py RUN [RUN ...] [-o OUT.png] [--bins N]

Each RUN is the output prefix of one in.field_loop run, out/<tag>: its dumps <tag>_t0.dump,
<tag>_tmid.dump, <tag>_tend.dump (t = 0, one crossing, two crossings; columns id x y z vx vy vz
d_rho d_u d2_B[1] d2_B[2] d2_B[3] v_psi d_h) and its time series <tag>.txt (time E_mag/E_mag0
E_psi/E_mag0 divb_mean divb_max dE/E0).  Top row: |B| / A0 of the first RUN at the three times,
the mean over z and over the particles in cells of the x-y plane (one per particle spacing by
default), with the circle r = R of the initial loop moved with the flow (the exact position).
Bottom row: E_mag/E_mag(0) and h|div B|/|B| (mean over the particles with |B| > A0/10) against
time, one line per RUN.  It prints, per RUN, E_mag/E_mag(0) at the last record (t = 2, two
crossings) and at the record closest to t = 1.

The PNG is <first RUN>.png unless -o is given.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plotlib  # noqa: E402
from plotlib import label_axes, map_axes, read_dump, save_png  # noqa: E402

COLS = ("time", "Emag", "Epsi", "divb_mean", "divb_max", "dE")


def read_series(path):
    return plotlib.read_series(path, COLS)


def read_info(prefix):
    try:
        with open(prefix + ".info") as f:
            return {k: float(v) for k, _, v in (w.partition("=") for w in f.read().split())}
    except OSError:
        return {"vx0": 2.0, "vy0": 1.0, "A0": 1.0e-3, "R": 0.3}


def cell_mean(x, y, q, box, nb):
    lx, ly = box[0, 1] - box[0, 0], box[1, 1] - box[1, 0]
    nby = max(1, int(round(nb * ly / lx)))
    ex = np.linspace(box[0, 0], box[0, 1], nb + 1)
    ey = np.linspace(box[1, 0], box[1, 1], nby + 1)
    s, _, _ = np.histogram2d(x, y, bins=(ex, ey), weights=q)
    c, _, _ = np.histogram2d(x, y, bins=(ex, ey))
    with np.errstate(invalid="ignore", divide="ignore"):
        m = s / c
    m[c == 0] = np.nan
    return m.T, ex, ey


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", help="output prefixes out/<tag> of in.field_loop runs")
    ap.add_argument("-o", "--out", help="output PNG (default: <first RUN>.png)")
    ap.add_argument("--bins", type=int, default=0, help="cells along x (default: one per spacing)")
    args = ap.parse_args()
    runs = [r[:-4] if r.endswith(".txt") else r for r in args.runs]
    out = args.out or runs[0] + ".png"
    info = read_info(runs[0])
    s0 = read_series(runs[0] + ".txt")

    fig = plt.figure(figsize=(13, 7.5))
    gs = fig.add_gridspec(2, 3, height_ratios=(1.0, 1.1))
    stages = (("_t0.dump", 0.0), ("_tmid.dump", None), ("_tend.dump", None))
    maps = []
    for suffix, t in stages:
        path = runs[0] + suffix
        if not os.path.exists(path):
            continue
        d, box = read_dump(path, ("x", "y", "d2_B[1]", "d2_B[2]", "d2_B[3]"))
        b = np.sqrt(d["d2_B[1]"] ** 2 + d["d2_B[2]"] ** 2 + d["d2_B[3]"] ** 2) / info["A0"]
        vol = np.prod(box[:, 1] - box[:, 0])
        spacing = (vol / len(b)) ** (1.0 / 3.0)
        nb = args.bins or int(round((box[0, 1] - box[0, 0]) / spacing))
        m, ex, ey = cell_mean(d["x"], d["y"], b, box, nb)
        with open(path) as f:
            f.readline()
            step = int(f.readline())
        maps.append((path, m, ex, ey, b, box, step))
    vmax = max(np.nanmax(m) for _, m, _, _, _, _, _ in maps) if maps else 1.0
    # the times of the dumps (from <tag>.info; else 0, 1 and the last record)
    tdump = [0.0, info.get("tmid", 1.0), info.get("time", s0["time"][-1])]
    for k, (path, m, ex, ey, b, box, step) in enumerate(maps):
        ax = fig.add_subplot(gs[0, k])
        im = ax.pcolormesh(ex, ey, m, cmap="magma", vmin=0.0, vmax=vmax, shading="flat")
        t = tdump[k]
        # exact centre: the origin moved by v t, wrapped into the box
        lx, ly = box[0, 1] - box[0, 0], box[1, 1] - box[1, 0]
        cx = np.mod(info["vx0"] * t - box[0, 0], lx) + box[0, 0]
        cy = np.mod(info["vy0"] * t - box[1, 0], ly) + box[1, 0]
        ph = np.linspace(0, 2 * np.pi, 200)
        for ox in (-lx, 0.0, lx):
            for oy in (-ly, 0.0, ly):
                ax.plot(cx + ox + info["R"] * np.cos(ph), cy + oy + info["R"] * np.sin(ph),
                        color="c", lw=0.6, ls="--")
        map_axes(ax, box)
        ax.set_title(f"{os.path.basename(path)} (step {step}, t = {t:.4g})\n"
                     f"|B|/A0: max {np.max(b):.3f}", fontsize=7)
        fig.colorbar(im, ax=ax, fraction=0.024, pad=0.02)

    axm = fig.add_subplot(gs[1, 0:2])
    axd = fig.add_subplot(gs[1, 2])
    for k, r in enumerate(runs):
        s = read_series(r + ".txt")
        lab = os.path.basename(r)
        k1 = int(np.argmin(np.abs(s["time"] - 1.0)))
        print(f"LOOP run={lab} Emag_ratio_t{s['time'][k1]:.4g}={s['Emag'][k1]:.6f} "
              f"Emag_ratio_t{s['time'][-1]:.4g}={s['Emag'][-1]:.6f} "
              f"decay_end={1.0 - s['Emag'][-1]:.4e} dE_end={s['dE'][-1]:.3e} "
              f"divb_mean_end={s['divb_mean'][-1]:.3e} divb_max_end={s['divb_max'][-1]:.3e}")
        axm.plot(s["time"], s["Emag"], color=f"C{k}", lw=1.3, label=lab)
        axd.semilogy(s["time"], s["divb_mean"], color=f"C{k}", lw=1.3, label=f"{lab} mean")
        axd.semilogy(s["time"], s["divb_max"], color=f"C{k}", lw=0.8, ls="--", label="max")
    label_axes(axm, "t (one box crossing per unit time)", r"$E_{\rm mag}/E_{\rm mag}(0)$", 7)
    label_axes(axd, "t", r"$h|\nabla\cdot\mathbf{B}|/|\mathbf{B}|$ ($|B| > A_0/10$)", 6)
    save_png(fig, out)


if __name__ == "__main__":
    main()
