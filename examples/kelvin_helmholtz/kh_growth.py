#!/usr/bin/env python3
"""Growth rate of the KH mode amplitude of in.kh runs, against the linear rate (kh_linear.py).

    kh_growth.py RUN.txt ... [--t0 0.2] [--t1 0.9] [--sigma 1.659] [--png out/kh_growth.png]

For each file: the least-squares slope of ln M(t) over [t0, t1] (the measured growth rate), its
ratio to sigma, and M at the end. With --png: ln M against t for every file and the linear-theory
slope through the first point of the window.
"""
import sys
import numpy as np


def main(argv):
    opts = {"--t0": 0.2, "--t1": 0.9, "--sigma": 1.659, "--png": None}
    files = []
    i = 0
    while i < len(argv):
        if argv[i] in opts:
            opts[argv[i]] = argv[i + 1] if argv[i] == "--png" else float(argv[i + 1])
            i += 2
        else:
            files.append(argv[i])
            i += 1
    t0, t1, sig = opts["--t0"], opts["--t1"], opts["--sigma"]
    rows = []
    for f in files:
        a = np.loadtxt(f, comments="#", ndmin=2)
        t, M = a[:, 0], a[:, 1]
        sel = (t >= t0) & (t <= t1) & (M > 0)
        slope, icpt = np.polyfit(t[sel], np.log(M[sel]), 1)
        rows.append((f, t, M, slope, icpt))
        print(f"KH {f} sigma_fit={slope:.4f} ratio={slope / sig:.3f} M0={M[0]:.4e} M_end={M[-1]:.4e} t_end={t[-1]:.3f}")
    if opts["--png"]:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for f, t, M, slope, icpt in rows:
            ax.semilogy(t, M, label=f"{f.split('/')[-1][:-4]}: {slope:.2f}")
        f, t, M, slope, icpt = rows[0]
        tt = np.array([t0, t1])
        ax.semilogy(tt, np.exp(icpt + slope * t0) * np.exp(sig * (tt - t0)), "k--", label=f"linear theory {sig:.3f}")
        ax.axvspan(t0, t1, color="0.9")
        ax.set_xlabel("t")
        ax.set_ylabel("mode amplitude M")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(opts["--png"], dpi=120)


if __name__ == "__main__":
    main(sys.argv[1:])
