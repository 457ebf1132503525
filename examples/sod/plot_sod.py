#!/usr/bin/python3
"""Sod shock tube: density, velocity and pressure against x, with the exact Riemann solution.

usage: /usr/bin/python3 plot_sod.py DUMP [DUMP ...] [-o OUT.png] [--time T] [--xmax 0.5]
                                    [--bins N] [--gamma 1.4]

Each DUMP is a file written by in.sod (out/<tag>.dump, columns id type x y z vx vy vz d_rho d_u
d_h).  The time of a dump is read from the file next to it with .dump replaced by .time (in.sod
writes it), unless --time is given.  The pressure is P = (gamma - 1) rho u.

Three panels (rho, v_x, P) over |x| < xmax, the part of the tube that the waves of the mirrored
interface at x = +-1 do not reach by t = 0.2.  A single dump shows every particle (scatter), the
mean in slices of x one particle spacing wide (binned over y and z), and the exact solution
(sod_exact.riemann) at the dump's time.  With several dumps (e.g. the four variants) their binned
profiles are overlaid; the exact curve is drawn at the first dump's time (black) and, for a dump
whose time differs from it, at its own time (dashed, in the dump's colour).  The title gives L1
of rho, v and P for each dump (the particle average of |q - q_exact| over |x| < xmax, as
sod_compare.py prints it).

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
from plotlib import binned_mean, plot_exact, scatter_particles, read_dump as _read_dump  # noqa: E402


def read_dump(path):
    return _read_dump(path, ("x", "vx", "d_rho", "d_u"))

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sod_exact import riemann  # noqa: E402

LEFT, RIGHT = (1.0, 0.0, 1.0), (0.125, 0.0, 0.1)    # (rho, v, P) for x < 0 and x > 0


def dump_time(path):
    tpath = path[:-5] + ".time" if path.endswith(".dump") else path + ".time"
    try:
        with open(tpath) as f:
            return float(f.read().split()[0])
    except (OSError, IndexError, ValueError):
        raise SystemExit(f"{path}: cannot read the time from {tpath}; give --time T")


def exact(x, t, gamma):
    """(rho, v, P) arrays of the exact solution at the positions x."""
    return np.array([riemann(float(xi), t, LEFT, RIGHT, gamma) for xi in x]).T


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dumps", nargs="+", help="dump file(s) written by in.sod")
    ap.add_argument("-o", "--out", help="output PNG (default: next to the first dump)")
    ap.add_argument("--time", type=float,
                    help="time of the dumps (default: read from <dump>.time)")
    ap.add_argument("--xmax", type=float, default=0.5, help="show and measure |x| < xmax")
    ap.add_argument("--bins", type=int, default=0,
                    help="number of x slices over |x| < xmax (default: one per particle spacing)")
    ap.add_argument("--gamma", type=float, default=1.4, help="adiabatic index of the run")
    args = ap.parse_args()
    out = args.out or os.path.splitext(args.dumps[0])[0] + ".png"

    fig, axes = plt.subplots(3, 1, figsize=(8, 9.5), sharex=True)
    labels = ("density", "velocity $v_x$", "pressure")
    xfine = np.linspace(-args.xmax, args.xmax, 1001)
    titles = []
    t0 = None
    single = len(args.dumps) == 1
    for k, path in enumerate(args.dumps):
        d, box = read_dump(path)
        t = args.time if args.time is not None else dump_time(path)
        x = d["x"]
        sel = np.abs(x) < args.xmax
        x = x[sel]
        q = (d["d_rho"][sel], d["vx"][sel], (args.gamma - 1.0) * d["d_rho"][sel] * d["d_u"][sel])
        lab = os.path.splitext(os.path.basename(path))[0]
        color = f"C{k}"
        vol = np.prod(box[:, 1] - box[:, 0])
        spacing = (vol / len(d["x"])) ** (1.0 / 3.0)
        nb = args.bins or max(10, int(round(2.0 * args.xmax / spacing)))
        edges = np.linspace(-args.xmax, args.xmax, nb + 1)
        mid = 0.5 * (edges[1:] + edges[:-1])

        ex_p = exact(x, t, args.gamma)    # at the particles, for L1
        l1 = [np.mean(np.abs(q[c] - ex_p[c])) for c in range(3)]
        titles.append(f"{lab} (t = {t:.4g}, {len(x)} particles): L1 rho {l1[0]:.3e}, "
                      f"v {l1[1]:.3e}, P {l1[2]:.3e}")

        t0 = plot_exact(axes, xfine, lambda tt: exact(xfine, tt, args.gamma), t, t0, color)
        if single:
            scatter_particles(axes, x, q)
        for c, ax in enumerate(axes):
            ax.plot(mid, binned_mean(x, q[c], edges), color=color, lw=1.4,
                    drawstyle="steps-mid", zorder=4, label=f"{lab} (mean over y, z)")

    for ax, name in zip(axes, labels):
        ax.set_ylabel(name)
    axes[0].legend(fontsize=7, loc="best")
    axes[-1].set_xlabel("x")
    axes[-1].set_xlim(-args.xmax, args.xmax)
    axes[0].set_title("\n".join(titles), fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
