#!/usr/bin/python3
"""The paper's MTI cases beside the exact linear evolution of the same initial state: band E_kin,
<B_z^2/B^2> and the projected amplitude a(t) against time, with the exact linear solution of each
run's own seed (tools/mti/mti_eigen.py; velocity seed for cases 1, 3, SPH; case 2's full seed; case 4
with tau x 10; case 5 isotropic with the isothermal layers held).

  /usr/bin/python3 plot_cases.py case1=out/case1.hist sph=out/sph.hist case5=out/case5.hist ... \
      [--eps 0.01] [--png out/cases.png] [--tend 4]

Each argument is PRESET=HIST or PRESET:LABEL=HIST; the preset picks the exact solution:
case1 | case3 | sph | sphrecon (velocity seed, field-aligned), case2 (full seed), case4 (taufac 10),
case5 (isotropic, held). A table of E_kin (band) at 0, 1, 2, 3, 4 t_buoy, run / exact linear, goes to
stdout; the exact linear solution is linear: past <B_z^2/B^2> ~ 0.1 the run is nonlinear and the
comparison is with saturation, not with the line.
"""
import argparse
import sys

import numpy as np

from fit_growth import load  # noqa: E402
import linear_test  # noqa: E402
from linear_test import finish_figure  # noqa: E402

PRESETS = {
    "case1": dict(seed="velocity"), "case3": dict(seed="velocity"), "sph": dict(seed="velocity"),
    "sphrecon": dict(seed="velocity"), "case2": dict(seed="full"), "case4": dict(seed="velocity", taufac=10.0),
    "case5": dict(seed="velocity", conduction="iso", hold=True),
}
COL_T, COL_EK, COL_BZ2, COL_A = 0, 2, 4, 8


def exact(preset, eps, tend, n=160):
    """t, a, ekin, bz2 of the exact linear evolution of the preset's seed (linear_test.exact)."""
    p = PRESETS[preset]
    t, a, b, ek, bz2 = linear_test.exact(p["seed"], eps, p.get("conduction", "aniso"), p.get("hold", False), tend, n,
                                         taufac=p.get("taufac", 1.0))
    return t, a, ek, bz2


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="PRESET[:LABEL]=HIST")
    ap.add_argument("--eps", type=float, default=0.01)
    ap.add_argument("--tend", type=float, default=None)
    ap.add_argument("--png", default=None)
    args = ap.parse_args()
    runs = []
    for spec in args.runs:
        key, hist = spec.split("=", 1)
        preset, _, label = key.partition(":")
        if preset not in PRESETS:
            sys.exit(f"unknown preset {preset} (allowed: {', '.join(PRESETS)})")
        runs.append((preset, label or preset, load(hist)))
    tend = args.tend or max(d[-1, COL_T] for _, _, d in runs)
    ex = {p: exact(p, args.eps, tend) for p in sorted({p for p, _, _ in runs})}
    times = [t for t in (0.0, 1.0, 2.0, 3.0, 4.0) if t <= tend + 0.05]
    print("| run | " + " | ".join(f"E_kin band at {t:g} t_b: run / exact linear" for t in times)
          + " | a(t_end)/a(1 t_b): run / exact | <B_z^2/B^2> at the end | t_end |")
    print("|---|" + "---|" * (len(times) + 3))
    for preset, label, d in runs:
        te, ae, eke, bze = ex[preset]
        cells = []
        for t in times:
            if t <= d[-1, COL_T] + 0.05:
                cells.append(f"{np.interp(t, d[:, COL_T], d[:, COL_EK]):.2e} / {np.interp(t, te, eke):.2e}")
            else:
                cells.append("—")
        growth = "—"
        if d.shape[1] > COL_A and d[-1, COL_T] > 1.0:
            g_run = d[-1, COL_A] / np.interp(1.0, d[:, COL_T], d[:, COL_A])
            g_ex = np.interp(d[-1, COL_T], te, ae) / np.interp(1.0, te, ae)
            growth = f"{g_run:+.2f} / {g_ex:.2f}"
        print(f"| {label} | " + " | ".join(cells) + f" | {growth} | {d[-1, COL_BZ2]:.3f} | {d[-1, COL_T]:.2f} |")
    if args.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        done = set()
        for i, (preset, label, d) in enumerate(runs):
            c = colours[i % len(colours)]
            te, ae, eke, bze = ex[preset]
            ax[0].semilogy(d[:, COL_T], d[:, COL_EK], color=c, label=label)
            ax[1].semilogy(d[:, COL_T], d[:, COL_BZ2], color=c)
            if d.shape[1] > COL_A:
                ax[2].semilogy(d[:, COL_T], np.abs(d[:, COL_A]), color=c)
            key = (PRESETS[preset].get("seed"), PRESETS[preset].get("taufac", 1.0), PRESETS[preset].get("hold", False))
            ls = "--" if key not in done else ":"
            lab = f"exact linear ({preset})" if key not in done else None
            done.add(key)
            ax[0].semilogy(te, eke, ls, color=c, lw=0.9, label=lab)
            lin = bze / (1.0 + bze)
            ax[1].semilogy(te[lin < 0.5], lin[lin < 0.5], ls, color=c, lw=0.9)
            ax[2].semilogy(te, np.abs(ae), ls, color=c, lw=0.9)
        ax[0].set_ylabel("E_kin of the band (rho0 c_s0^2)")
        ax[1].set_ylabel("<B_z^2/B^2> over the band")
        ax[2].set_ylabel("|a| = |2<v_z sgn(z) sin kx>_band| / c_s0")
        ax[1].axhline(0.1, color="grey", lw=0.6)
        ax[1].set_ylim(1e-4, 1.5)
        finish_figure(fig, ax, ("band E_kin: run (solid), exact linear of the same seed (dashed)",
                                "field turning; line: the linear regime's limit 0.1", "projection on the seed mode"),
                      args.png)


if __name__ == "__main__":
    main()
