#!/usr/bin/env python3
"""L1 error of the Gresho-Chan vortex against the exact (stationary) profile.

    gresho_error.py DUMP ...            one line per dump
    gresho_error.py --plot DUMP ...     also DUMP.png: v_phi(r), every particle, bins, exact

L1 = mean over the particles with r < 0.5 of |v_phi - v_phi,exact(r)|, and of |v_r| (the
spurious radial velocity), with r the distance from (0.5, 0.5) in the x-y plane.
"""
import sys
import numpy as np


def vphi_exact(r):
    return np.where(r < 0.2, 5.0 * r, np.where(r < 0.4, 2.0 - 5.0 * r, 0.0))


def read_dump(path):
    with open(path) as f:
        lines = f.readlines()
    i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[i].split()[2:]
    data = np.loadtxt(lines[i + 1:])
    return {c: data[:, k] for k, c in enumerate(cols)}


def analyse(path):
    d = read_dump(path)
    dx, dy = d["x"] - 0.5, d["y"] - 0.5
    r = np.hypot(dx, dy)
    vphi = (-dy * d["vx"] + dx * d["vy"]) / np.maximum(r, 1e-300)
    vr = (dx * d["vx"] + dy * d["vy"]) / np.maximum(r, 1e-300)
    sel = r < 0.5
    err = np.abs(vphi - vphi_exact(r))[sel]
    out = dict(L1_vphi=err.mean(), L1_vr=np.abs(vr[sel]).mean(), peak=None)
    # the binned peak of v_phi (exact 1 at r = 0.2)
    edges = np.linspace(0, 0.5, 26)
    k = np.digitize(r, edges) - 1
    prof = np.array([vphi[k == b].mean() if np.any(k == b) else np.nan for b in range(25)])
    out["peak"] = np.nanmax(prof)
    alpha = d.get("d_alpha")
    if alpha is not None:
        out["alpha_mean"] = alpha[sel].mean()
        out["alpha_max"] = alpha[sel].max()
    return d, r, vphi, edges, prof, out


def main(argv):
    plot = "--plot" in argv
    paths = [a for a in argv if not a.startswith("--")]
    for p in paths:
        d, r, vphi, edges, prof, out = analyse(p)
        extra = "".join(f" {k}={v:.4e}" for k, v in out.items() if k.startswith("alpha"))
        print(f"GRESHO {p} n={len(r)} L1_vphi={out['L1_vphi']:.4e} L1_vr={out['L1_vr']:.4e} "
              f"peak={out['peak']:.4f}{extra}")
        if plot:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            fig, ax = plt.subplots(figsize=(6, 4))
            ax.plot(r, vphi, ",", color="0.6", label="particles")
            rc = 0.5 * (edges[1:] + edges[:-1])
            ax.plot(rc, prof, "o-", ms=3, label="binned mean")
            rr = np.linspace(0, 0.6, 601)
            ax.plot(rr, vphi_exact(rr), "k--", label="exact")
            ax.set_xlim(0, 0.6)
            ax.set_xlabel("r")
            ax.set_ylabel(r"$v_\phi$")
            ax.set_title(f"{p.split('/')[-1]}: L1 = {out['L1_vphi']:.3e}", fontsize=8)
            ax.legend(fontsize=8)
            fig.tight_layout()
            fig.savefig(p + ".png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1:])
