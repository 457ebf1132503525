#!/usr/bin/python3
"""Profiles of a hydrostatic-atmosphere dump (in.hydrostatic's write_dump) against the initial
state, binned in |z| (both mirror boxes together):
    /usr/bin/python3 profile.py out/<tag>.dump [out/<tag2>.dump ...]
Prints, per |z| bin, u/u_exact - 1 (temperature change), rho/rho_exact - 1 (SPH density
against the imposed profile), <sgn(z) vz>/c_s0 (mean vertical drift, > 0 away from the
mid-plane) and max |v|/c_s, and the band temperature contrast dTband (1 at the start, 0 when
the layer is isothermal)."""
import sys
import numpy as np

L, GAMMA = 0.1, 5.0 / 3.0
CS0 = np.sqrt(GAMMA)


def exact(a):
    T1 = 1.0 - L / 3.0
    T = np.where(a < L / 2, 1.0, np.where(a < 1.5 * L, 1.0 - (a - L / 2) / 3.0, T1))
    rho = np.where(a < L / 2, np.exp(L / 2 - a),
                   np.where(a < 1.5 * L, (1.0 - (a - L / 2) / 3.0) ** 2,
                            T1 ** 2 * np.exp(-(a - 1.5 * L) / T1)))
    return T / (GAMMA - 1.0), rho


for f in sys.argv[1:]:
    d = np.loadtxt(f, skiprows=9)    # id type x y z vx vy vz mass d_rho d_u d_h
    z, v, rho, u = d[:, 4], d[:, 5:8], d[:, 9], d[:, 10]
    a = np.abs(z)
    ue, rhoe = exact(a)
    cs = np.sqrt(GAMMA * (GAMMA - 1.0) * u)
    mach = np.sqrt((v ** 2).sum(1)) / cs
    lo, hi = (a > 0.3 * L) & (a < 0.5 * L), (a > 1.5 * L) & (a < 1.7 * L)
    print(f"# {f}: dTband = {(u[lo].mean() - u[hi].mean()) / (1.5 * L / 3.0):.4f}")
    print("# |z|_lo   |z|_hi    du/u      drho/rho   <vz>/cs0   max|v|/cs")
    edges = np.linspace(0.0, 2 * L, 17)
    for b0, b1 in zip(edges[:-1], edges[1:]):
        s = (a >= b0) & (a < b1)
        print(f"{b0:8.4f} {b1:8.4f} {np.mean(u[s] / ue[s] - 1):+.2e} {np.mean(rho[s] / rhoe[s] - 1):+.2e} "
              f"{np.mean(np.sign(z[s]) * v[s, 2]) / CS0:+.2e} {mach[s].max():.2e}")
