#!/usr/bin/env python3
"""Energy drift of the MHD glass at rest (rest_drift.sh): for each log, the relative change of
sum m (v^2/2 + u + B^2/(2 rho)) against the step, its end value, and the kinetic energy at the end.
    rest_drift.py out/rest_*.log [--png out/rest_drift.png]"""
import sys
import numpy as np


def series(path):
    rows, cols = [], None
    for line in open(path):
        t = line.split()
        if t and t[0] == "Step":
            cols = t
            continue
        if cols and len(t) == len(cols):
            try:
                rows.append([float(x) for x in t])
            except ValueError:
                cols = None
    a = np.array(rows)
    _, idx = np.unique(a[:, 0], return_index=True)
    a = a[idx]
    return a[:, 0], a[:, 1], a[:, 6], a[:, 3]    # step, time, etot, ke


def main(argv):
    png = None
    if "--png" in argv:
        k = argv.index("--png")
        png = argv[k + 1]
        argv = argv[:k] + argv[k + 2:]
    print("| run | steps | t | energy drift | E_kin/E at the end |")
    print("|---|---|---|---|---|")
    data = []
    for p in argv:
        s, t, e, ke = series(p)
        d = (e - e[0]) / e[0]
        name = p.split("/")[-1].replace(".log", "")
        data.append((name, s, d))
        print(f"| {name} | {s[-1]:.0f} | {t[-1]:.3f} | {d[-1]:+.2e} | {ke[-1] / e[0]:.2e} |")
    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for name, s, d in data:
            ax.plot(s, d, label=name.replace("rest_", ""))
        ax.set_xlabel("step")
        ax.set_ylabel(r"$(E - E_0)/E_0$")
        ax.set_yscale("symlog", linthresh=1e-7)
        ax.axhline(1e-5, color="k", lw=0.5, ls=":")
        ax.axhline(-1e-5, color="k", lw=0.5, ls=":")
        ax.legend(fontsize=7)
        ax.set_title("MHD glass at rest, beta = 0.2: total energy")
        fig.tight_layout()
        fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1:])
