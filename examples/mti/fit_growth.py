#!/usr/bin/env python3
"""Growth rate of the MTI runs: least-squares fit of ln E_kin(band) against t/t_buoy over a window.

  /usr/bin/python3 fit_growth.py out/*.hist [--t1 1] [--t2 4] [--png growth.png]

E_kin grows as exp(2 sigma t); the printed ekin_rate is 2 sigma t_buoy (Balbus, fast conduction: 2).
The window should sit in the linear phase: after the seed's transient (its sound waves and stable
g-modes), before saturation. Also printed: <B_z^2/B^2> (band) at the end and its maximum, the final
band temperature contrast dTband (1 = intact) and E_kin's maximum.
"""
import argparse
import os

import numpy as np


def load(path):
    d = np.loadtxt(path, comments="#", ndmin=2)
    # fix print writes the first line twice at a run's start, and a resumed run (-var resume)
    # appends rows from its restart on, which repeat times already there: keep each row whose
    # time is beyond every earlier row's
    t = d[:, 1]
    keep = np.concatenate(([True], t[1:] > np.maximum.accumulate(t)[:-1]))
    return d[keep]


def fit(d, t1, t2, col=2):
    t, e = d[:, 0], d[:, col]
    m = (t >= t1) & (t <= t2) & (e > 0)
    if m.sum() < 3:
        return float("nan"), float("nan")
    p, res, *_ = np.polyfit(t[m], np.log(e[m]), 1, full=True)
    y = np.log(e[m])
    r2 = 1.0 - (res[0] / ((y - y.mean()) ** 2).sum() if len(res) else 0.0)
    return p[0], r2


def plot_histories(series, png, refs=(), clip=False):
    """The three panels of an MTI history against t/t_buoy: E_kin(band) on a log axis (with the
    reference curves refs = [(t, E, style, label)]), <B_z^2/B^2> and the band's temperature
    contrast; series = [(label, history)]. Raises ImportError without matplotlib."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    for label, d in series:
        ax[0].semilogy(d[:, 0], d[:, 2], label=label)
        ax[1].plot(d[:, 0], d[:, 4], label=label)
        ax[2].plot(d[:, 0], d[:, 5], label=label)
    for t, e, style, label in refs:
        ax[0].semilogy(t, e, style, label=label)
    if clip:    # the references must not stretch the E_kin axis
        ax[0].set_ylim(min(d[:, 2].min() for _, d in series) / 3, max(d[:, 2].max() for _, d in series) * 3)
    ax[0].set_ylabel("<E_kin> band / (rho0 c_s0^2)")
    ax[1].set_ylabel("<B_z^2/B^2> band")
    ax[2].set_ylabel("band temperature contrast (1 = initial)")
    for a in ax:
        a.set_xlabel("t / t_buoy")
    ax[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("hist", nargs="+")
    ap.add_argument("--t1", type=float, default=1.0)
    ap.add_argument("--t2", type=float, default=4.0)
    ap.add_argument("--png", default=None)
    ap.add_argument("--linear", type=float, default=None,
                    help="also draw exp(R t/t_buoy) (R = 2 sigma t_buoy of tools/mti/mti_linear.py)")
    ap.add_argument("--control", default=None,
                    help="history of the isotropic control (case 5): print E_kin(band) of each run over "
                         "the control's at every --every t_buoy and fit ln(ratio) over [t1, t2] (the "
                         "conduction-driven part of the growth, under a damping common to both)")
    ap.add_argument("--every", type=float, default=0.25)
    args = ap.parse_args()
    rows = []
    for h in args.hist:
        d = load(h)
        rate, r2 = fit(d, args.t1, args.t2)
        tag = os.path.basename(h).replace(".hist", "")
        rows.append((tag, d, rate))
        print(f"GROWTH tag={tag} window={args.t1:g}-{args.t2:g} ekin_rate={rate:.4f} r2={r2:.4f} "
              f"t_end={d[-1, 0]:.3f} ekin0={d[0, 2]:.3e} ekin_end={d[-1, 2]:.3e} ekin_max={d[:, 2].max():.3e} "
              f"bz2_end={d[-1, 4]:.4f} bz2_max={d[:, 4].max():.4f} dTband_end={d[-1, 5]:.4f}")
    if args.control:
        c = load(args.control)
        for tag, d, _ in rows:
            t_end = min(d[-1, 0], c[-1, 0])
            ratio = lambda t: np.interp(t, d[:, 0], d[:, 2]) / np.interp(t, c[:, 0], c[:, 2])
            ts = np.arange(args.every, t_end + 1e-9, args.every)
            if len(ts) == 0 or ts[-1] < t_end - 1e-3:
                ts = np.append(ts, t_end)
            print(f"CONTROL tag={tag} control={os.path.basename(args.control).replace('.hist', '')}")
            print("| t/t_buoy | E_kin band | control | ratio | <B_z^2/B^2> run / control | dTband run / control |")
            print("|---|---|---|---|---|---|")
            for t in ts:
                print(f"| {t:.2f} | {np.interp(t, d[:, 0], d[:, 2]):.3e} | {np.interp(t, c[:, 0], c[:, 2]):.3e} | "
                      f"{ratio(t):.2f} | {np.interp(t, d[:, 0], d[:, 4]):.3f} / {np.interp(t, c[:, 0], c[:, 4]):.3f} | "
                      f"{np.interp(t, d[:, 0], d[:, 5]):.3f} / {np.interp(t, c[:, 0], c[:, 5]):.3f} |")
            tt = d[:, 0][(d[:, 0] >= args.t1) & (d[:, 0] <= min(args.t2, t_end))]
            if len(tt) >= 3:
                slope = np.polyfit(tt, np.log(ratio(tt)), 1)[0]
                print(f"RATIO tag={tag} window={args.t1:g}-{min(args.t2, t_end):.3f} ratio_rate={slope:.4f} "
                      f"(d ln(E/E_control)/d(t/t_buoy); linear theory 2 sigma t_buoy, tools/mti/mti_linear.py)")
    if args.png:
        t = np.linspace(0, max(r[1][-1, 0] for r in rows), 50)
        e0 = rows[0][1][0, 2]
        refs = [(t, e0 * np.exp(2 * t), "k--", "exp(2 t/t_buoy)")]
        if args.linear:
            refs.append((t, e0 * np.exp(args.linear * t), "k:", f"linear theory exp({args.linear:g} t/t_buoy)"))
        plot_histories([(f"{tag} ({rate:.2f})", d) for tag, d, rate in rows], args.png, refs, clip=True)
        print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
