#!/usr/bin/env python3
"""Shock radius and radial profile of a Sedov-Taylor dump (written by in.sedov) against the
similarity solution. Needs numpy; --plot needs matplotlib.

usage: sedov_analysis.py DUMP [--time T] [--E 1] [--rho0 1] [--gamma 5/3] [--centre 0.5 0.5 0.5]
                         [--dr 0.01] [--rmax 0.5] [--plot FILE.png]

The time is read from DUMP with .dump replaced by .time (in.sedov writes it) unless given.
Particles are binned in r = |x - centre| (minimum image) with width dr; a bin's density is the
mean of the particles' SPH density d_rho in it. Shock radius, two definitions:
  r_peak : radius of the maximum of the binned density (parabola through the highest bin and
           its two neighbours);
  r_half : going outwards from the peak, where the binned density first falls to
           (rho0 + rho_peak)/2 (linear interpolation between bin centres): the middle of the
           smoothed jump, the better estimate of where the shock is.
Both are compared with R(t) = xi0 (E t^2/rho0)^(1/5); xi0 is computed here from the similarity
solution (1.15167 for gamma 5/3), which also gives the exact rho(r) of the plot and
L1_rho = particle mean of |rho - rho_exact(r)| over r < rmax.
Prints one line:
  SEDOV time=... R_sim=... r_peak=... err_peak=... r_half=... err_half=... rho_peak=... ...
"""
import argparse
import math
import sys

import numpy as np


# ---------------------------------------------------------------------------------------------
# similarity solution (uniform medium, spherical, strong shock). With lambda = r/R(t),
# R = A t^(2/5): v = Rdot U, rho = rho0 G, p = rho0 Rdot^2 P; mass, momentum and entropy give
#   (U-l) G' + G U' = -2 G U / l
#   (U-l) U' + P'/G = -(d-1) U / d                  (d = 2/5)
#   (U-l) (P'/P - gamma G'/G) = -2 (d-1) / d
# from the Rankine-Hugoniot values at l = 1: U = 2/(g+1), G = (g+1)/(g-1), P = 2/(g+1).
# Energy: E = 4 pi rho0 d^2 A^5 I, I = int_0^1 (G U^2/2 + P/(g-1)) l^2 dl  ->  xi0 = (4 pi d^2 I)^(-1/5)
# ---------------------------------------------------------------------------------------------
def sedov_profile(gamma, n=4000, lmin=1e-4):
    d = 0.4

    def rhs(l, y):
        G, U, P = y
        a = U - l
        M = np.array([[a, G, 0.0], [0.0, a, 1.0 / G], [-gamma * a / G, 0.0, a / P]])
        b = np.array([-2.0 * G * U / l, -(d - 1.0) * U / d, -2.0 * (d - 1.0) / d])
        return np.linalg.solve(M, b)

    # steps uniform in s = ln(l), from l = 1 inwards (classical RK4)
    s = np.linspace(0.0, math.log(lmin), n)
    y = np.array([(gamma + 1) / (gamma - 1), 2 / (gamma + 1), 2 / (gamma + 1)])
    ls, ys = [1.0], [y.copy()]
    for k in range(n - 1):
        h = s[k + 1] - s[k]
        f = lambda ss, yy: math.exp(ss) * rhs(math.exp(ss), yy)  # dy/ds = l dy/dl
        k1 = f(s[k], y)
        k2 = f(s[k] + h / 2, y + h / 2 * k1)
        k3 = f(s[k] + h / 2, y + h / 2 * k2)
        k4 = f(s[k] + h, y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(y)) or y[0] <= 0.0:
            break
        ls.append(math.exp(s[k + 1]))
        ys.append(y.copy())
    l = np.array(ls[::-1])
    G, U, P = np.array(ys[::-1]).T
    integrand = (0.5 * G * U * U + P / (gamma - 1)) * l * l
    trapezoid = getattr(np, "trapezoid", None) or np.trapz  # numpy 2 renamed trapz
    I = trapezoid(integrand, l)
    xi0 = (4 * math.pi * d * d * I) ** -0.2
    return xi0, l, G, U, P


def read_dump(path):
    with open(path) as f:
        lines = f.read().splitlines()
    k_box = next(i for i, s in enumerate(lines) if s.startswith("ITEM: BOX BOUNDS"))
    lo = np.array([float(lines[k_box + 1 + a].split()[0]) for a in range(3)])
    hi = np.array([float(lines[k_box + 1 + a].split()[1]) for a in range(3)])
    k = next(i for i, s in enumerate(lines) if s.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    data = np.loadtxt(lines[k + 1:], ndmin=2)
    return {c: data[:, i] for i, c in enumerate(cols)}, lo, hi


def analyse(dump, t, E=1.0, rho0=1.0, gamma=5.0 / 3.0, centre=(0.5, 0.5, 0.5), dr=0.01,
            rmax=0.5):
    a, lo, hi = read_dump(dump)
    L = hi - lo
    dx = np.stack([a["x"], a["y"], a["z"]], axis=1) - np.asarray(centre)
    dx -= L * np.round(dx / L)
    r = np.sqrt((dx * dx).sum(axis=1))
    rho = a["d_rho"]
    vr = (dx * np.stack([a["vx"], a["vy"], a["vz"]], axis=1)).sum(axis=1) / np.maximum(r, 1e-300)

    nb = int(round(rmax / dr))
    edges = np.linspace(0.0, nb * dr, nb + 1)
    idx = np.digitize(r, edges) - 1
    ok = (idx >= 0) & (idx < nb)
    cnt = np.bincount(idx[ok], minlength=nb)
    rsum = np.bincount(idx[ok], weights=rho[ok], minlength=nb)
    rc = 0.5 * (edges[1:] + edges[:-1])
    filled = cnt > 0
    rc, rb, cnt = rc[filled], rsum[filled] / cnt[filled], cnt[filled]

    k = int(np.argmax(rb))
    r_peak = rc[k]
    if 0 < k < len(rb) - 1:  # vertex of the parabola through three (equally spaced) bins
        y0, y1, y2 = rb[k - 1], rb[k], rb[k + 1]
        den = y0 - 2 * y1 + y2
        if den < 0:
            r_peak = rc[k] + 0.5 * (rc[k + 1] - rc[k]) * (y0 - y2) / den
    rho_peak = rb[k]
    half = 0.5 * (rho0 + rho_peak)
    r_half = float("nan")
    for j in range(k, len(rb) - 1):
        if rb[j + 1] <= half < rb[j] or rb[j + 1] <= half <= rb[j]:
            r_half = rc[j] + (rc[j + 1] - rc[j]) * (rb[j] - half) / (rb[j] - rb[j + 1])
            break

    xi0, lam, G, U, P = sedov_profile(gamma)
    R = xi0 * (E * t * t / rho0) ** 0.2
    # exact density at each particle (rho0 outside the shock)
    lp = r / R
    rho_ex = np.where(lp < 1.0, rho0 * np.interp(lp, lam, G), rho0)
    sel = r < rmax
    l1 = float(np.mean(np.abs(rho[sel] - rho_ex[sel])))
    res = dict(time=t, xi0=xi0, R_sim=R, r_peak=r_peak, err_peak=(r_peak - R) / R, r_half=r_half,
               err_half=(r_half - R) / R, rho_peak=rho_peak, rho_peak_exact=rho0 * G[-1],
               L1_rho=l1, n=int(r.size), dr=dr)
    prof = dict(r=r, rho=rho, vr=vr, rc=rc, rb=rb, lam=lam, G=G, U=U, R=R)
    return res, prof


def plot(prof, res, path, title=""):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    R = prof["R"]
    t = res["time"]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    sub = slice(None, None, max(1, prof["r"].size // 20000))
    ax[0].plot(prof["r"][sub], prof["rho"][sub], ".", ms=1.5, color="0.6", label="particles")
    ax[0].plot(prof["rc"], prof["rb"], "-", color="C0", lw=1.5, label=f"binned (dr={res['dr']:g})")
    le = np.concatenate([prof["lam"], [1.0, 1.6]])
    ge = np.concatenate([prof["G"], [1.0, 1.0]])
    ax[0].plot(le * R, ge, "k-", lw=1, label="Sedov (exact)")
    ax[0].axvline(R, color="k", ls=":", lw=1)
    ax[0].axvline(res["r_peak"], color="C3", ls="--", lw=1, label=f"r_peak ({res['err_peak']:+.1%})")
    if math.isfinite(res["r_half"]):
        ax[0].axvline(res["r_half"], color="C2", ls="--", lw=1, label=f"r_half ({res['err_half']:+.1%})")
    ax[0].set_xlabel("r")
    ax[0].set_ylabel("rho")
    ax[0].set_xlim(0, 0.5)
    ax[0].legend(fontsize=8, loc="upper left")
    ax[0].set_title(f"{title} t={t:.4g}, R_sim={R:.4f}", fontsize=9)
    Rdot = 0.4 * R / t
    ax[1].plot(prof["r"][sub], prof["vr"][sub], ".", ms=1.5, color="0.6", label="particles")
    ax[1].plot(np.concatenate([prof["lam"], [1.0, 1.6]]) * R,
               np.concatenate([prof["U"], [0.0, 0.0]]) * Rdot, "k-", lw=1, label="Sedov (exact)")
    ax[1].axvline(R, color="k", ls=":", lw=1)
    ax[1].set_xlabel("r")
    ax[1].set_ylabel("v_r")
    ax[1].set_xlim(0, 0.5)
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dump")
    ap.add_argument("--time", type=float)
    ap.add_argument("--E", type=float, default=1.0)
    ap.add_argument("--rho0", type=float, default=1.0)
    ap.add_argument("--gamma", type=float, default=5.0 / 3.0)
    ap.add_argument("--centre", type=float, nargs=3, default=(0.5, 0.5, 0.5))
    ap.add_argument("--dr", type=float, default=0.01)
    ap.add_argument("--rmax", type=float, default=0.5)
    ap.add_argument("--plot")
    a = ap.parse_args()
    t = a.time
    if t is None:
        tf = a.dump[:-5] + ".time" if a.dump.endswith(".dump") else a.dump + ".time"
        with open(tf) as f:
            t = float(f.read().split()[0])
    res, prof = analyse(a.dump, t, a.E, a.rho0, a.gamma, a.centre, a.dr, a.rmax)
    print("SEDOV time={time:.6g} R_sim={R_sim:.5f} r_peak={r_peak:.5f} err_peak={err_peak:+.4f} "
          "r_half={r_half:.5f} err_half={err_half:+.4f} rho_peak={rho_peak:.4f} "
          "rho_peak_exact={rho_peak_exact:.4f} L1_rho={L1_rho:.4e} xi0={xi0:.5f} n={n}".format(**res))
    if a.plot:
        title = a.dump.rsplit("/", 1)[-1].replace(".dump", "")
        plot(prof, res, a.plot, title)


if __name__ == "__main__":
    sys.exit(main())
