#!/usr/bin/python3
"""Histogram of rho/rho_exact (exact: 1) and of the neighbour count of a glass dump.

usage: /usr/bin/python3 plot_density.py out/glass_64.dump [out.png]
The dump has columns id x y z d_rho d_h c_ha[1] c_ha[2] c_ha[3] (written by run.sh).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

path = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else path.rsplit(".", 1)[0] + "_density.png"
with open(path) as f:
    lines = f.read().splitlines()
k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
cols = lines[k].split()[2:]
data = np.array([list(map(float, l.split())) for l in lines[k + 1:]])
rho = data[:, cols.index("d_rho")]
count = data[:, cols.index("c_ha[2]")]
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
ax[0].hist(rho, bins=60, color="C0")
ax[0].axvline(1.0, color="k", lw=1, label="exact rho = 1")
ax[0].set_xlabel("rho")
ax[0].set_title(f"std/mean = {rho.std() / rho.mean():.2e}, mean-1 = {rho.mean() - 1:+.2e}")
ax[0].legend()
ax[1].hist(count, bins=np.arange(count.min() - 0.5, count.max() + 1.5), color="C1")
ax[1].set_xlabel("particles inside 2h")
ax[1].set_title("neighbour count")
fig.tight_layout()
fig.savefig(out, dpi=110)
print("wrote", out)
