#!/usr/bin/python3
"""Reference for the wave-regime kappa cases (stability.py, cases 4w).

With kappa = kappa(x) (10^(-5+10x), or a jump 1e-5 | 1e5 at x = 1/2) (periodic x in [0,1]), tau constant and u = u_bg + A sin(2 pi y) sin(2 pi z) a(x,t),
the telegraph system  u_t = -div F,  tau F_t + F = -kappa grad u  reduces exactly to 1D:
    a_t = -f_x + 2k g,   tau f_t + f = -kappa a_x,   tau g_t + g = -kappa k a,   k = 2 pi,
with F = A (S f, C_y g, C_z g). This solves it on a fine staggered grid (forward-backward in time, the
relaxation semi-implicit; energy int a^2 + tau/kappa (f^2 + 2 g^2) dx is non-increasing) and returns the
largest |a| reached up to time T. The exact |a| exceeds 1: waves running from fast (large kappa) into
slow regions grow, as c^(-1/2), so new extrema are physical in this regime.
"""
import sys

import numpy as np


def kappa_decades(x, lo=-5.0, span=10.0):
    return 10.0 ** (lo + span * x)


def kappa_jump(x, k1=1e-5, k2=1e5):
    return np.where(x >= 0.5, k2, k1)


def max_amplitude(T, tau=1e-3, M=1000, courant=0.2, kappa=kappa_decades):
    """largest |a| up to time T for kappa(x) (a function of x in [0, 1))"""
    dx = 1.0 / M
    k = 2.0 * np.pi
    xc = (np.arange(M) + 0.5) * dx
    xh = (np.arange(M) + 1.0) * dx
    xh[xh >= 1.0] -= 1.0
    kc, kh = kappa(xc), kappa(xh)
    a, f, g = np.ones(M), np.zeros(M), np.zeros(M)
    dt = courant * dx / np.sqrt(max(kc.max(), kh.max()) / tau)
    n = int(np.ceil(T / dt))
    dt = T / n if n else 0.0
    s = dt / tau
    amax = 1.0
    for _ in range(n):
        f = (f - s * kh * (np.roll(a, -1) - a) / dx) / (1.0 + s)
        g = (g - s * kc * k * a) / (1.0 + s)
        a = a + dt * (-(f - np.roll(f, 1)) / dx + 2.0 * k * g)
        amax = max(amax, np.abs(a).max())
    return amax


if __name__ == "__main__":
    T = float(sys.argv[1]) if len(sys.argv) > 1 else 1.4e-3
    for name, kap in (("10 decades", kappa_decades), ("jump 1e10", kappa_jump)):
        for M in (16, 32, 1000):
            print(f"{name}, M = {M}: max |a| up to t = {T:g}: {max_amplitude(T, M=M, kappa=kap):.4f}")
