#!/usr/bin/env python3
"""Fit the entropy-mode decay rate of an in.thermal_mode run and compare it with the exact one.

usage: /usr/bin/python3 fit_mode.py out/<tag>.amp [more .amp files] [--plot out/thermal_mode.png]

The .amp file holds time and the mode projections R (drho, cos kx), V (v_x, sin kx), U (du, cos kx),
Phi (F_x, sin kx) of the run. The state q = (R, V, U[, Phi]) is projected on the left eigenvector
w of the entropy root of the run's own closure (Fourier for mode parabolic / rkl2, telegraph with
tau = kappa/(f c_s)^2 for hyperbolic; tools/thermal/thermal_mode.py): in linear theory
a(t) = w.q(t) = a(0) exp(sigma t) exactly, for any mixture of entropy and sound modes at the start.
The fitted rate is the slope of ln|a(t)| (least squares over the whole run). Also printed: the
rate the plain U(t) gives, and the largest deviation of U(t) from the exact linear solution
started from the run's own R(0), U(0) (V = Phi = 0).
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "thermal"))
import thermal_mode as tm  # noqa: E402


def read_amp(path):
    meta = {}
    with open(path) as fh:
        first = fh.readline()
    for kv in first[1:].split():
        k, v = kv.split("=", 1)
        try:
            meta[k] = float(v)
        except ValueError:
            meta[k] = v
    rows = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        rows.append([float(x) for x in line.split()])
    d = np.array(rows)
    # drop repeated lines (the print before the run and the first fix print)
    _, idx = np.unique(d[:, 0], return_index=True)
    return meta, d[np.sort(idx)]


def analyse(path):
    meta, d = read_amp(path)
    t, U, R, V, Phi = d[:, 0], d[:, 1], d[:, 2], d[:, 3], d[:, 4]
    k, kappa, u0, g = meta["k"], meta["kappa"], meta["u0"], meta["gamma"]
    c = math.sqrt(g * (g - 1.0) * u0)
    hyper = meta["method"] == "hyperbolic"
    tau = kappa / (meta["f"] * c) ** 2 if hyper else 0.0
    kw = dict(rho0=1.0, u0=u0, c=c, gamma=g)
    sig_own = tm.entropy_root(k, kappa, tau, c=c, gamma=g)
    sig_F = tm.entropy_root(k, kappa, 0.0, c=c, gamma=g)
    A = tm.system(k, kappa, tau, **kw)
    ev, W = np.linalg.eig(A.T)
    w = W[:, np.argmin(np.abs(ev - sig_own))]
    w = w / w[2]
    q = np.column_stack([R, V, U, Phi] if hyper else [R, V, U])
    a = q @ w
    la = np.log(np.abs(a))
    fit = np.polyfit(t, la, 1)
    s_fit = fit[0]
    ph = np.unwrap(np.angle(a))
    s_fit_im = np.polyfit(t, ph, 1)[0] if abs(sig_own.imag) > 0 else 0.0
    s_U = np.polyfit(t, np.log(np.abs(U)), 1)[0]
    # exact linear solution from the run's start (V = Phi = 0)
    q0 = [R[0], 0.0, U[0]] + ([0.0] if hyper else [])
    Uex = tm.solution(k, kappa, tau, q0, t, **kw)[:, 2]
    res = dict(tag=os.path.basename(path)[:-4], method=meta["method"], f=meta["f"], Dhat=meta["Dhat"],
               nlambda=meta["nlambda"], kappa=kappa, k=k, tau=tau, tend=float(t[-1]),
               efolds=float(-sig_F.real * t[-1]),
               sigma_fit=float(s_fit), sigma_fit_im=float(s_fit_im), sigma_U=float(s_U),
               sigma_own=float(sig_own.real), sigma_own_im=float(sig_own.imag), sigma_fourier=float(sig_F.real),
               err_own=float(s_fit / sig_own.real - 1.0), err_fourier=float(s_fit / sig_F.real - 1.0),
               U_maxdev=float(np.max(np.abs(U - Uex)) / abs(U[0])),
               fit_resid=float(np.std(la - np.polyval(fit, t))))
    return res, (t, U, Uex, a)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("amp", nargs="+")
    ap.add_argument("--plot", help="PNG: U(t)/U(0) of each run with the exact linear solution")
    a = ap.parse_args()
    series = []
    for p in a.amp:
        r, s = analyse(p)
        series.append((r, s))
        print(f"{r['tag']}: sigma_fit {r['sigma_fit']:.6g} (own closure {r['sigma_own']:.6g}"
              f"{'%+.3gi' % r['sigma_own_im'] if r['sigma_own_im'] else ''}, Fourier {r['sigma_fourier']:.6g}); "
              f"error vs own {r['err_own']:+.4f}, vs Fourier {r['err_fourier']:+.4f}; "
              f"U-only slope {r['sigma_U']:.6g}; max |U - U_exact|/U0 {r['U_maxdev']:.2e}; "
              f"{r['efolds']:.3f} Fourier e-folds")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for r, (t, U, Uex, _) in series:
            l, = ax.plot(t, U / U[0], lw=1.5, label=f"{r['method']} f={r['f']:g} D={r['Dhat']:g}")
            ax.plot(t, Uex / U[0], "--", color=l.get_color(), lw=1)
        ax.set_xlabel("t  [spacing / c_s]")
        ax.set_ylabel("U(t)/U(0)  (dashed: exact linear solution)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)
        print("wrote", a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
