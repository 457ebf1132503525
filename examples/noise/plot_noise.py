#!/usr/bin/env python3
"""rms |v|/c_s against t/t_cross for the runs of run.sh, before (balsara yes) and after (balsara no).
  /usr/bin/python3 plot_noise.py [out]     -> out/noise_vs_time.png
"""
import sys
import os
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1] if len(sys.argv) > 1 else "out"
fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
for ax, n in zip(axes, (64, 128)):
    for pre, ls in (("base", "-"), ("nobal", "--")):
        for g, col in (("sph", "C0"), ("lesph", "C3")):
            for recon, lw in (("no", 1.0), ("yes", 2.0)):
                p = f"{out}/{pre}_{g}_recon_{recon}_n{n}.txt"
                if n == 128 and pre == "nobal" and recon == "yes" and os.path.exists(p.replace(".txt", "_t10.txt")):
                    p = p.replace(".txt", "_t10.txt")
                if not os.path.exists(p):
                    continue
                a = np.loadtxt(p, comments="#", ndmin=2)
                lab = f"{g.upper()}{' + recon' if recon == 'yes' else ''}, balsara {'yes' if pre == 'base' else 'no'}"
                ax.semilogy(a[1:, 0], a[1:, 1], ls, color=col, lw=lw, label=lab)
    ax.axhline(1e-3, color="k", lw=0.8, ls=":")
    ax.set_title(f"uniform gas at rest on glass_16, {n} neighbours")
    ax.set_xlabel("t / t_cross  (t_cross = L/c_s = 16)")
    ax.grid(alpha=0.3)
axes[0].set_ylabel("rms |v| / c_s")
axes[1].legend(fontsize=7, loc="upper right")
fig.tight_layout()
fig.savefig(f"{out}/noise_vs_time.png", dpi=110)
print(f"wrote {out}/noise_vs_time.png")
