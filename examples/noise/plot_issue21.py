#!/usr/bin/env python3
"""rms |v|/c_s against t/t_cross for run_issue21.sh: before (the defaults: av_switch balsara,
Wendland C4, the shipped SPH glass) and after (the LESPH glass with the LESPH-optimised kernel,
and the other switches), SPH + recon and LESPH + recon, 64 and 128 neighbours.
  /usr/bin/python3 plot_issue21.py [out]     -> out/noise_issue21.png
"""
import sys
import os
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1] if len(sys.argv) > 1 else "out"
fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
styles = {"balsara": "-", "none": "--", "gasoline2": ":"}
for ax, n in zip(axes, (64, 128)):
    runs = [(f"sph_c4_{{}}_n{n}", "C0", "SPH + recon, C4, SPH glass"),
            (f"lesph_c4_{{}}_n{n}", "C3", "LESPH + recon, C4, SPH glass")]
    if n == 64:
        runs += [("lesph_w64lg_{}_n64", "C2", "LESPH + recon, Wissing n64, LESPH glass"),
                 ("sph_c4lg_{}_n64", "C1", "SPH + recon, C4, LESPH glass")]
    else:
        runs += [("lesph_w128_{}_n128", "C2", "LESPH + recon, Wissing n128, SPH glass")]
    for pat, col, lab in runs:
        for sw, ls in styles.items():
            p = f"{out}/m_{pat.format(sw)}.txt"
            if not os.path.exists(p):
                continue
            a = np.loadtxt(p, comments="#", ndmin=2)
            ax.semilogy(a[1:, 0], a[1:, 1], ls, color=col, lw=1.4, label=f"{lab}, {sw}")
    ax.axhline(1e-3, color="k", lw=0.8, ls=":")
    ax.set_title(f"uniform gas at rest, {n} neighbours (before: C4/SPH glass, balsara)", fontsize=9)
    ax.set_xlabel("t / t_cross")
    ax.grid(alpha=0.3)
axes[0].set_ylabel("rms |v| / c_s")
for ax in axes:
    ax.legend(fontsize=6, loc="lower right")
fig.tight_layout()
fig.savefig(f"{out}/noise_issue21.png", dpi=110)
print(f"wrote {out}/noise_issue21.png")
