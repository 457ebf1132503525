#!/usr/bin/env python3
"""The MTI linear test: each run's projected amplitudes against the exact linear evolution of its own
initial state (tools/mti/mti_eigen.py), fitted over the same window.

  /usr/bin/python3 linear_test.py RUN.hist [RUN.hist ...] [--eigen eigen/mode_nw1_kappa1e-3.lmp]
        [--eps 1e-3] [--t1 0.2] [--t2 1.3] [--bz2max 0.1] [--png out/linear.png] [--json out/linear.json]

A run is in.mti with `-var seed eigen -var eps EPS` (or `-var seed velocity`: `--seed velocity`); a
history whose name contains `control` (or given with --control) is the isotropic control (case 5:
`-var conduction iso -var hold 1`), compared with the exact evolution under isotropic conduction
with the isothermal layers held. The window is [t1, min(t2, the first time <B_z^2/B^2>_band reaches
bz2max)], the same for the run and its exact solution. Rates are d ln|a|/d(t/t_buoy) times 2 (the
E_kin rate, 2 sigma t_buoy; the growing eigenmode's is 1.676 for nwave 1, kappa 1e-3), a = the
history's v_z projection 2<v_z sgn(z) sin kx>_band/c_s0 (column 9), b = the B_z projection (10).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "mti"))
import mti_eigen as me  # noqa: E402
from fit_growth import load  # noqa: E402

COL_T, COL_BZ2, COL_A, COL_B, COL_TH = 0, 4, 8, 9, 10


def exact(seed, eps, conduction, hold, tend, n=160, eigen=None, nwave=1.0, kappa=1e-3, taufac=1.0):
    """t (t_buoy), a, b, ekin, bz2 of the exact linear evolution of the run's initial state."""
    st = me.Setup(nwave=nwave, kappa=kappa, taufac=taufac, conduction=conduction, hold=hold)
    M, gr, off = me.build(st, n)
    if seed == "eigen":
        x0 = me.seed_from_fits(st, gr, off, eigen) * eps
    elif seed == "full":
        x0 = me.seed_full(st, gr, off, eps)
    else:
        x0 = me.seed_velocity(st, gr, off, eps)
    t = np.linspace(0.0, tend, int(round(tend / 0.005)) + 1)
    X, lam, *_ = me.evolve(M, x0, t * me.TBUOY)
    a, b, th, ek, bz2 = me.diagnostics(st, gr, off, X)
    return t, a, b, ek, bz2


def window(d, t1, t2, bz2max):
    t, bz2 = d[:, COL_T], d[:, COL_BZ2]
    over = np.where((t >= t1) & (bz2 >= bz2max))[0]
    t2w = min(t2, t[over[0]]) if len(over) else t2
    return t1, min(t2w, t[-1])


def rate(t, y, t1, t2):
    m = (t >= t1 - 1e-9) & (t <= t2 + 1e-9)
    if m.sum() < 3:
        return float("nan"), float("nan")
    ly = np.log(np.abs(y[m]))
    p, res, *_ = np.polyfit(t[m], ly, 1, full=True)
    r2 = 1.0 - (res[0] / ((ly - ly.mean()) ** 2).sum() if len(res) else 0.0)
    return 2.0 * p[0], r2


def cpu_seconds(hist):
    """Loop time x procs of the run's LAMMPS log (<tag>.log beside the history; summed over the
    pieces of a resumed run), or nan."""
    import re
    log = hist[:-len(".hist")] + ".log" if hist.endswith(".hist") else hist + ".log"
    if not os.path.exists(log):
        return float("nan")
    tot = 0.0
    for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on ([0-9]+) procs", open(log).read()):
        tot += float(m.group(1)) * int(m.group(2))
    return tot if tot > 0 else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("hist", nargs="+")
    ap.add_argument("--control", action="append", default=[], help="a history of the isotropic control")
    ap.add_argument("--seed", choices=("eigen", "velocity", "full"), default="eigen")
    ap.add_argument("--eigen", default=os.path.join(HERE, "eigen", "mode_nw1_kappa1e-3.lmp"))
    ap.add_argument("--eps", type=float, default=1e-3)
    ap.add_argument("--t1", type=float, default=0.2)
    ap.add_argument("--t2", type=float, default=1.3)
    ap.add_argument("--bz2max", type=float, default=0.1)
    ap.add_argument("--n", type=int, default=160, help="grid of the exact solution")
    ap.add_argument("--png", default=None)
    ap.add_argument("--json", default=None)
    ap.add_argument("--label", action="append", default=[], help="label per history, in order")
    args = ap.parse_args()
    runs = [(h, "control" in os.path.basename(h)) for h in args.hist] + [(h, True) for h in args.control]
    tend = max(load(h)[-1, COL_T] for h, _ in runs) + 0.05
    ex = {}
    for ctrl in sorted({c for _, c in runs}):
        ex[ctrl] = exact(args.seed, args.eps, "iso" if ctrl else "aniso", ctrl, tend, args.n, args.eigen)
    rows = []
    print("| run | window (t_buoy) | measured 2 sigma t_buoy (r2) | exact | error | b: measured / exact "
          "| a(t2)/a(t1): run / exact | <B_z^2/B^2> at window end | t_end | CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for i, (h, ctrl) in enumerate(runs):
        d = load(h)
        if d.shape[1] <= COL_TH:
            sys.exit(f"{h}: no projection columns (in.mti before the linear test)")
        te, ae, be, eke, bze = ex[ctrl]
        t1, t2 = window(d, args.t1, args.t2, args.bz2max)
        rm, r2 = rate(d[:, COL_T], d[:, COL_A], t1, t2)
        re_, _ = rate(te, ae, t1, t2)
        bm, _ = rate(d[:, COL_T], d[:, COL_B], t1, t2)
        be_, _ = rate(te, be, t1, t2)
        bz_end = float(np.interp(t2, d[:, COL_T], d[:, COL_BZ2]))
        # the amplitude's growth factor over the window (robust where a changes sign: SPH)
        g_run = float(np.interp(t2, d[:, COL_T], d[:, COL_A]) / np.interp(t1, d[:, COL_T], d[:, COL_A]))
        g_ex = float(np.interp(t2, te, ae) / np.interp(t1, te, ae))
        cpu = cpu_seconds(h)
        label = args.label[i] if i < len(args.label) else os.path.basename(h).replace(".hist", "")
        row = dict(run=label, hist=os.path.basename(h), control=ctrl, t1=t1, t2=t2, rate=rm, r2=r2,
                   exact=re_, error=rm - re_, rel_error=(rm - re_) / abs(re_), b_rate=bm, b_exact=be_,
                   a0=float(d[0, COL_A]), a0_exact=float(ae[0]), bz2_end=bz_end, t_end=float(d[-1, COL_T]),
                   growth=g_run, growth_exact=g_ex, cpu=cpu)
        rows.append(row)
        rel = f" ({100 * row['rel_error']:+.0f} %)" if abs(re_) > 0.1 else ""
        # a changes sign inside the window: the mode oscillates (SPH's sheared arrangement pushes
        # back), a fitted rate of ln|a| means nothing; say so and keep the growth factor
        m = (d[:, COL_T] >= t1) & (d[:, COL_T] <= t2)
        row["oscillates"] = bool(np.any(d[m, COL_A] < 0) and np.any(d[m, COL_A] > 0))
        if row["oscillates"]:
            print(f"| {label} | {t1:.2f}-{t2:.2f} | oscillates (a changes sign) | {re_:+.3f} | — | {bm:+.3f} / {be_:+.3f} | {g_run:+.3f} / {g_ex:.3f} "
                  f"| {bz_end:.3f} | {row['t_end']:.2f} | {cpu:.0f} |")
            continue
        print(f"| {label} | {t1:.2f}-{t2:.2f} | {rm:+.3f} ({r2:.3f}) | {re_:+.3f} | {rm - re_:+.3f}{rel} | {bm:+.3f} / {be_:+.3f} | {g_run:+.3f} / {g_ex:.3f} "
              f"| {bz_end:.3f} | {row['t_end']:.2f} | {cpu:.0f} |")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    if args.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(12, 4.4))
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for i, ((h, ctrl), row) in enumerate(zip(runs, rows)):
            d = load(h)
            c = colours[i % len(colours)]
            ax[0].semilogy(d[:, COL_T], np.abs(d[:, COL_A]), color=c, label=f"{row['run']} ({row['rate']:+.2f})")
            ax[1].semilogy(d[:, COL_T], np.abs(d[:, COL_B]), color=c)
            for a_ in ax:
                a_.axvspan(row["t1"], row["t2"], color=c, alpha=0.04)
        for ctrl, (te, ae, be, eke, bze) in ex.items():
            lab = "exact, isotropic + held" if ctrl else "exact, field-aligned"
            r = [rw["exact"] for rw in rows if rw["control"] == ctrl][0]
            ax[0].semilogy(te, np.abs(ae), "k--" if not ctrl else "k:", label=f"{lab} ({r:+.2f})")
            ax[1].semilogy(te, np.abs(be), "k--" if not ctrl else "k:")
        ax[0].set_ylabel("|a| = |2<v_z sgn(z) sin kx>_band| / c_s0")
        ax[1].set_ylabel("|b| = |2<B_z sgn(z) cos kx>_band| / B0")
        finish_figure(fig, ax, ("v_z projection (rate = 2 sigma t_buoy over the shaded window)", "B_z projection"),
                      args.png)


def finish_figure(fig, ax, titles, png):
    """Time axes, the legend on the first panel, a title per panel, and the PNG."""
    for a_, title in zip(ax, titles):
        a_.set_xlabel("t / t_buoy")
        a_.set_title(title, fontsize=9)
    ax[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"wrote {png}", file=sys.stderr)


if __name__ == "__main__":
    main()
