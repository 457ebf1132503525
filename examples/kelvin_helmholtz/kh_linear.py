#!/usr/bin/env python3
"""Linear growth rate of the Kelvin-Helmholtz mode of in.kh (compressible, uniform rho and P).

The base flow is one layer U(y) = (dU/2) tanh(y/a) of the double layer of in.kh (the layers are
0.5 apart: their coupling ~ exp(-k 0.5) = 0.04 at k = 2 pi is neglected). For a uniform density
and sound speed c the pressure perturbation p(y) exp(i k (x - c_ph t)) obeys the compressible
Rayleigh equation (Lees & Lin 1946; Blumen 1970)
    d/dy [ p' / (U - c_ph)^2 ] - k^2 [ 1/(U - c_ph)^2 - 1/c^2 ] p = 0,
with p decaying away from the layer (p ~ exp(-q |y|), q^2 = k^2 [1 - (U_inf - c_ph)^2/c^2]). By
symmetry of the tanh layer the unstable mode has Re(c_ph) = 0; the growth rate of the amplitude
is sigma = k Im(c_ph), and of the kinetic energy of the perturbation 2 sigma. Found by shooting
from both sides to y = 0 and matching p'/p (Newton's method on c_ph = i c_i).
    kh_linear.py [--du 1] [--a 0.05] [--k 6.2832] [--cs 2.041] [--selftest]
The self-test checks the vortex-sheet limit (a -> 0, incompressible: sigma = k dU/2) and Michalke's
(1964) incompressible tanh result: the fastest mode k a = 0.4446 grows at sigma = 0.1897 U0/a,
U0 = dU/2.
"""
import argparse
import numpy as np
from scipy.integrate import solve_ivp


def rhs(y, z, k, cph, du, a, cs):
    U = 0.5 * du * np.tanh(y / a)
    w = U - cph
    p, g = z[0], z[1]    # g = p' / w^2
    dp = g * w * w
    dg = k * k * (1.0 / (w * w) - (0.0 if cs is None else 1.0 / cs**2)) * p
    return [dp, dg]


def mismatch(cph, k, du, a, cs, L):
    out = []
    for side in (+1, -1):
        Uinf = side * 0.5 * du
        w = Uinf - cph
        q2 = k * k * (1.0 - (0.0 if cs is None else (w * w) / cs**2))
        q = np.sqrt(q2 + 0j)
        if q.real < 0:
            q = -q
        y0 = side * L
        p0 = 1.0 + 0j
        dp0 = -side * q * p0
        sol = solve_ivp(rhs, (y0, 0.0), [p0, dp0 / (w * w)], args=(k, cph, du, a, cs), rtol=1e-10,
                        atol=1e-12, method="DOP853")
        p, g = sol.y[0, -1], sol.y[1, -1]
        w0 = 0.0 - cph
        out.append((g * w0 * w0) / p)
    return out[0] - out[1]


def growth_rate(du=1.0, a=0.05, k=4 * np.pi, cs=None, ci0=None):
    L = max(12 * a, 6.0 / k)
    ci = ci0 if ci0 is not None else 0.3 * du
    for _ in range(60):
        f = mismatch(1j * ci, k, du, a, cs, L)
        h = 1e-7 * max(ci, 1e-3)
        fp = (mismatch(1j * (ci + h), k, du, a, cs, L) - f) / h
        step = (f / fp).real if abs(fp) > 0 else 0.0
        ci -= step
        if abs(step) < 1e-12:
            break
    return k * ci


def selftest():
    s = growth_rate(du=1.0, a=1e-4, k=2 * np.pi, cs=None, ci0=0.5)
    assert abs(s - np.pi) < 2e-3 * np.pi, s
    a = 0.4446 / (4 * np.pi)
    s = growth_rate(du=1.0, a=a, k=4 * np.pi, cs=None, ci0=0.2)
    assert abs(s * a / 0.5 - 0.1897) < 1e-3, s * a / 0.5
    print(f"kh_linear selftest ok: vortex sheet sigma = k dU/2, Michalke sigma_max a/U0 = {s * a / 0.5:.4f} (0.1897)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--du", type=float, default=1.0)
    ap.add_argument("--a", type=float, default=0.05)
    ap.add_argument("--k", type=float, default=2 * np.pi)
    ap.add_argument("--cs", type=float, default=np.sqrt(5.0 / 3.0 * 2.5))
    ap.add_argument("--selftest", action="store_true")
    o = ap.parse_args()
    if o.selftest:
        selftest()
        return
    s_inc = growth_rate(o.du, o.a, o.k, None)
    s = growth_rate(o.du, o.a, o.k, o.cs, ci0=s_inc / o.k)
    print(f"KH_LINEAR du={o.du} a={o.a} k={o.k:.6g} cs={o.cs:.6g}: sigma={s:.5f} "
          f"(incompressible {s_inc:.5f}, vortex sheet {o.k * o.du / 2:.5f})")


if __name__ == "__main__":
    main()
