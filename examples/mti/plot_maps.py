#!/usr/bin/env python3
"""Maps of the MTI as the paper shows them: temperature with field lines in the x-z plane (averaged
through the thin y direction), upper box (z > 0), at chosen times, one row per run.

  /usr/bin/python3 plot_maps.py out/RUN.maps.dump [out/RUN2.maps.dump ...] --times 0,1,2,3 \
        [--label LESPH+recon --label SPH] [--what dT|T] [--png out/maps.png]

The dumps come from in.mti -var mapdt D (every D t_buoy). --what dT (default) shows T - <T>_x(z), the
temperature's departure from its horizontal mean at that height (the mode; the slow change of the
layer's mean profile is taken out); --what T shows T itself. Field lines: streamlines of (B_x, B_z) interpolated to a grid.
"""
import argparse
import math
import os

import numpy as np

GAMMA = 5.0 / 3.0
TBUOY = math.sqrt(3.0)
L = 0.1


def read_dump(path):
    """[(time, dict of columns)] of a LAMMPS custom dump with ITEM: TIME."""
    frames = []
    with open(path) as fh:
        lines = fh.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIME") and not lines[i].startswith("ITEM: TIMESTEP"):
            t = float(lines[i + 1])
            i += 2
            continue
        if lines[i].startswith("ITEM: NUMBER OF ATOMS"):
            n = int(lines[i + 1])
            i += 2
            continue
        if lines[i].startswith("ITEM: ATOMS"):
            cols = lines[i].split()[2:]
            data = np.array([list(map(float, l.split())) for l in lines[i + 1:i + 1 + n]])
            frames.append((t, {c: data[:, k] for k, c in enumerate(cols)}))
            i += 1 + n
            continue
        i += 1
    return frames


def t0(z):
    a = np.abs(z)
    return np.where(a < 0.5 * L, 1.0, np.where(a > 1.5 * L, 1.0 - L / 3.0, 1.0 - (a - 0.5 * L) / 3.0))


def grid_mean(x, z, q, xe, ze):
    s, _, _ = np.histogram2d(x, z, bins=(xe, ze), weights=q)
    c, _, _ = np.histogram2d(x, z, bins=(xe, ze))
    return s / np.maximum(c, 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dumps", nargs="+")
    ap.add_argument("--times", default="0,1,2,3", help="t/t_buoy of the panels (nearest frame)")
    ap.add_argument("--label", action="append", default=[])
    ap.add_argument("--what", choices=("dT", "T"), default="dT")
    ap.add_argument("--png", default="out/maps.png")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    times = [float(t) for t in args.times.split(",")]
    runs = [read_dump(d) for d in args.dumps]
    fig, axs = plt.subplots(len(runs), len(times), figsize=(2.6 * len(times), 4.4 * len(runs)), squeeze=False)
    for r, frames in enumerate(runs):
        label = args.label[r] if r < len(args.label) else os.path.basename(args.dumps[r]).replace(".maps.dump", "")
        for c, tb in enumerate(times):
            t, f = min(frames, key=lambda fr: abs(fr[0] / TBUOY - tb))
            ax = axs[r][c]
            up = f["z"] > 0
            x, z = np.mod(f["x"][up], L), f["z"][up]
            T = (GAMMA - 1.0) * f["d_u"][up]
            # cells of about 1.5 particle spacings (nx particles per L, 9 through y, 2 nx up)
            nx = max(6, int(round(np.sqrt(up.sum() / 18.0) / 1.5)))
            xe = np.linspace(0, L, nx + 1)
            ze = np.linspace(0, 2 * L, 2 * nx + 1)
            qm = grid_mean(x, z, T, xe, ze)
            if args.what == "dT":
                qm = qm - qm.mean(axis=0, keepdims=True)
            if args.what == "dT":
                # each panel on its own scale (the mode grows by orders of magnitude), given in its title
                vmax = max(np.percentile(np.abs(qm), 99), 1e-12)
            shown = qm / vmax if args.what == "dT" else qm
            im = ax.pcolormesh(xe, ze, shown.T, cmap="RdBu_r", shading="flat",
                               vmin=-1.0 if args.what == "dT" else None, vmax=1.0 if args.what == "dT" else None)
            bx = grid_mean(x, z, f["d2_B[1]"][up], xe, ze)
            bz = grid_mean(x, z, f["d2_B[3]"][up], xe, ze)
            xc, zc = 0.5 * (xe[1:] + xe[:-1]), 0.5 * (ze[1:] + ze[:-1])
            ax.streamplot(xc, zc, bx.T, bz.T, color="k", linewidth=0.5, density=0.8, arrowsize=0.4)
            for zz in (0.5 * L, 1.5 * L):
                ax.axhline(zz, color="0.5", lw=0.6, ls=":")
            scale = f", colour ±{vmax:.1e}" if args.what == "dT" else ""
            ax.set_title(f"{label}\nt = {t / TBUOY:.2f} t_buoy{scale}", fontsize=7)
            ax.set_xlim(0, L)
            ax.set_ylim(0, 2 * L)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
            if c == len(times) - 1:
                cb = fig.colorbar(im, ax=ax, fraction=0.08)
                cb.ax.tick_params(labelsize=6)
                cb.set_label("(T - <T>_x(z)) / panel scale" if args.what == "dT" else "T", fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.png)), exist_ok=True)
    fig.savefig(args.png, dpi=120)
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
