#!/usr/bin/env python3
"""Linear thermal (entropy) mode of a uniform ideal gas with conduction along a fixed b-hat || k.

The package's equations with hydro on (pair_style hypdiff/hydro + fix hypdiff/diffusion field u):

  d rho/dt = -rho div v
  rho dv/dt = -grad P,                 P = (gamma-1) rho u
  rho du/dt = -P div v - div F         (fix hypdiff/diffusion: rho du/dt = -div F, Eq. 1)
  Fourier  (mode parabolic):  F = -rho kappa b (b . grad u)        (kappa: diffusivity of u, L^2/T)
  telegraph (hyperbolic):     tau dF/dt = -F - rho kappa b (b . grad u)   (Eq. 4)
                              speed sound f: tau = kappa/(f c_s)^2

Linearised about rho0, u0, v = 0, F = 0 (c^2 = gamma (gamma-1) u0, P0 = (gamma-1) rho0 u0), with
b = x-hat, k = k x-hat, and
  drho = R cos kx,  dv = V sin kx,  du = U cos kx,  dF = Phi sin kx
(tau's dependence on u multiplies F0 = 0 and drops out):

  R'   = -rho0 k V
  V'   = (gamma-1) k (u0 R/rho0 + U)
  U'   = -(P0/rho0) k V - k Phi/rho0
  tau Phi' = -Phi + rho0 kappa k U            (Fourier: Phi = rho0 kappa k U)

With exp(sigma t):
  Fourier (cubic):    sigma^3 + kappa k^2 sigma^2 + c^2 k^2 sigma + c^2 kappa k^4/gamma = 0
  telegraph (quartic): tau sigma^4 + sigma^3 + (kappa + tau c^2) k^2 sigma^2 + c^2 k^2 sigma
                       + c^2 kappa k^4/gamma = 0
(the telegraph relation is the Fourier one with kappa -> kappa/(1 + tau sigma)).

The entropy mode is the real root that goes to -kappa k^2/gamma for kappa k/c -> 0; it is found by
continuation in kappa from kappa k/c = 1e-6 (at large kappa k/c the Fourier entropy root tends to
-kappa k^2 while the sound pair becomes isothermal, +-i c k/sqrt(gamma)).
Limits checked by --selftest (all asserted):
  kappa -> 0: roots 0, +-i c k (adiabatic sound); telegraph also -1/tau
  kappa k/c << 1: entropy sigma = -kappa k^2/gamma (1 + O((kappa k/c)^2)), sound damping
                  -kappa k^2 (gamma-1)/(2 gamma) each
  kappa k/c >> 1 (Fourier): entropy -> -kappa k^2 + c^2 (gamma-1)/(gamma kappa), sound ->
                  +-i c k/sqrt(gamma) (isothermal) with damping -c^2 (gamma-1)/(2 gamma kappa)
  tau -> 0: telegraph -> Fourier; tau = kappa/(f c)^2 with f -> infinity, same
  small kappa k/c, telegraph with speed sound f: sigma_T/sigma_F - 1 = +(kappa k/c)^2/(gamma f^2)
                  to leading order (kappa_eff = kappa/(1 + tau sigma) > kappa: the telegraph mode
                  decays faster)
  polynomial roots == eigenvalues of the 3x3 / 4x4 system above; the entropy left eigenvector
  projects the full linear solution (any initial condition) onto one pure exponential.

  /usr/bin/python3 tools/thermal/thermal_mode.py --selftest
  /usr/bin/python3 tools/thermal/thermal_mode.py --Dhat 30 --h 1.2 --nlambda 128 --f 1
"""
import argparse
import math
import sys

import numpy as np

GAMMA = 5.0 / 3.0


def poly_fourier(k, kappa, c=1.0, gamma=GAMMA):
    return [1.0, kappa * k * k, c * c * k * k, c * c * kappa * k ** 4 / gamma]


def poly_telegraph(k, kappa, tau, c=1.0, gamma=GAMMA):
    return [tau, 1.0, (kappa + tau * c * c) * k * k, c * c * k * k, c * c * kappa * k ** 4 / gamma]


def roots(k, kappa, tau=0.0, c=1.0, gamma=GAMMA):
    """All roots sigma (1/time) of the closure's dispersion relation (tau = 0: Fourier)."""
    p = poly_fourier(k, kappa, c, gamma) if tau == 0.0 else poly_telegraph(k, kappa, tau, c, gamma)
    return np.roots(p)


def entropy_root(k, kappa, tau=0.0, c=1.0, gamma=GAMMA, f=None, nstep=400):
    """The entropy-mode root, followed from kappa k/c = 1e-6 up to kappa by continuation.
    f given: tau = kappa/(f c)^2 along the path (speed sound f); else tau/kappa fixed along the path."""
    if kappa == 0.0:
        return 0.0 + 0.0j
    ratio = (tau / kappa) if f is None else 1.0 / (f * c) ** 2
    k0 = 1e-6 * c / k
    path = np.geomspace(min(k0, kappa), kappa, nstep) if kappa > k0 else np.array([kappa])
    s = -path[0] * k * k / gamma
    for kap in path:
        r = roots(k, kap, ratio * kap, c, gamma)
        s = r[np.argmin(np.abs(r - s))]
    return s


def system(k, kappa, tau=0.0, rho0=1.0, u0=None, c=1.0, gamma=GAMMA):
    """The real linear system q' = A q, q = (R, V, U[, Phi]) as in the docstring."""
    if u0 is None:
        u0 = c * c / (gamma * (gamma - 1.0))
    P0 = (gamma - 1.0) * rho0 * u0
    if tau == 0.0:
        return np.array([[0.0, -rho0 * k, 0.0],
                         [(gamma - 1.0) * k * u0 / rho0, 0.0, (gamma - 1.0) * k],
                         [0.0, -P0 / rho0 * k, -kappa * k * k]])
    return np.array([[0.0, -rho0 * k, 0.0, 0.0],
                     [(gamma - 1.0) * k * u0 / rho0, 0.0, (gamma - 1.0) * k, 0.0],
                     [0.0, -P0 / rho0 * k, 0.0, -k / rho0],
                     [0.0, 0.0, rho0 * kappa * k / tau, -1.0 / tau]])


def entropy_projector(k, kappa, tau=0.0, **kw):
    """(sigma, w): w . q(t) = w . q(0) exp(sigma t) exactly in linear theory (w: left eigenvector
    of the entropy root, normalised so that w . (0, 0, 1[, 0]) = 1, i.e. a(t) ~ U for a pure mode)."""
    A = system(k, kappa, tau, **kw)
    s = entropy_root(k, kappa, tau, c=kw.get("c", 1.0), gamma=kw.get("gamma", GAMMA))
    ev, W = np.linalg.eig(A.T)
    i = np.argmin(np.abs(ev - s))
    w = np.real_if_close(W[:, i], tol=1e6)
    w = np.real(w) / np.real(w[2])
    return float(np.real(ev[i])), w


def solution(k, kappa, tau, q0, t, **kw):
    """Exact linear solution q(t) for the initial state q0 (rows: times)."""
    A = system(k, kappa, tau, **kw)
    ev, V = np.linalg.eig(A)
    a = np.linalg.solve(V, np.asarray(q0, dtype=complex))
    return np.real(np.array([V @ (a * np.exp(ev * tt)) for tt in np.atleast_1d(t)]))


def _close(a, b, rtol, what):
    assert abs(a - b) <= rtol * abs(b), f"{what}: {a} vs {b} (rtol {rtol})"
    print(f"ok  {what}: {a:.10g} vs {b:.10g}")


def selftest():
    g, c, k = GAMMA, 1.0, 2.0 * math.pi / 64.0
    # kappa -> 0: adiabatic sound pair and a zero root; telegraph: also -1/tau
    r = roots(k, 1e-14)
    assert np.min(np.abs(r)) < 1e-12, r
    assert np.min(np.abs(r - 1j * c * k)) < 1e-10 and np.min(np.abs(r + 1j * c * k)) < 1e-10, r
    print(f"ok  kappa->0 Fourier roots {r}")
    tau = 0.37
    r = roots(k, 1e-14, tau)
    assert np.min(np.abs(r + 1.0 / tau)) < 1e-9 and np.min(np.abs(r)) < 1e-9
    assert np.min(np.abs(r - 1j * c * k)) < 1e-9 and np.min(np.abs(r + 1j * c * k)) < 1e-9, r
    print(f"ok  kappa->0 telegraph roots {np.sort_complex(r)}")
    # weak conduction: entropy -kappa k^2/gamma, sound damping -kappa k^2 (gamma-1)/(2 gamma)
    kap = 1e-4 * c / k
    s = entropy_root(k, kap)
    _close(s.real, -kap * k * k / g, 1e-7, "weak conduction: entropy rate = -kappa k^2/gamma")
    assert abs(s.imag) == 0.0
    rs = [x for x in roots(k, kap) if abs(x.imag) > 0.5 * c * k]
    _close(rs[0].real, -kap * k * k * (g - 1.0) / (2.0 * g), 1e-6, "weak conduction: sound damping")
    # strong conduction (Fourier): entropy -> -kappa k^2, isothermal sound c/sqrt(gamma)
    kap = 1e4 * c / k
    s = entropy_root(k, kap)
    _close(s.real, -kap * k * k + c * c * (g - 1.0) / (g * kap), 1e-12, "strong conduction: entropy rate -> -kappa k^2 + c^2 (gamma-1)/(gamma kappa)")
    rs = [x for x in roots(k, kap) if abs(x.imag) > 0.1 * c * k]
    _close(abs(rs[0].imag), c * k / math.sqrt(g), 1e-7, "strong conduction: isothermal sound c k/sqrt(gamma)")
    _close(rs[0].real, -c * c * (g - 1.0) / (2.0 * g * kap), 1e-3, "strong conduction: sound damping")
    # the entropy root is continuous and monotone in kappa through the crossover kappa k ~ c
    kaps = np.geomspace(1e-3, 1e3, 61) * c / k
    ss = np.array([entropy_root(k, x).real for x in kaps])
    assert np.all(np.diff(ss) < 0.0), ss
    assert np.all(ss / (-kaps * k * k) > 1.0 / g - 1e-12) and np.all(ss / (-kaps * k * k) < 1.0 + 1e-12)
    print("ok  Fourier entropy rate/(kappa k^2) rises monotonically from 1/gamma to 1 across kappa k/c = 1e-3..1e3")
    # telegraph -> Fourier as tau -> 0 (fixed kappa), and for speed sound f -> infinity
    kap = 3.0 * c / k
    sF = entropy_root(k, kap)
    for tau in (1e-6, 1e-8):
        _close(entropy_root(k, kap, tau).real, sF.real, 20.0 * tau * abs(sF.real), f"telegraph tau={tau:g} -> Fourier")
    _close(entropy_root(k, kap, f=1e4).real, sF.real, 1e-6, "telegraph speed sound f=1e4 -> Fourier")
    # small kappa k/c: relative telegraph shift (kappa k/c)^2/(gamma f^2), from kappa/(1 + tau sigma)
    for f in (1.0, 3.0):
        kap = 1e-3 * c / k
        sT, sF = entropy_root(k, kap, f=f).real, entropy_root(k, kap).real
        _close(sT / sF - 1.0, (kap * k / c) ** 2 / (g * f * f), 2e-3, f"telegraph shift at kappa k/c=1e-3, f={f:g}")
    # polynomial roots == eigenvalues of the linear system (Fourier and telegraph)
    for tau in (0.0, 2.0):
        kap = 5.0
        ev = np.sort_complex(np.linalg.eigvals(system(k, kap, tau)))
        rr = np.sort_complex(roots(k, kap, tau))
        assert np.max(np.abs(ev - rr)) < 1e-10 * np.max(np.abs(rr)), (ev, rr)
        print(f"ok  roots == eigenvalues of the {3 if tau == 0 else 4}x{3 if tau == 0 else 4} system (tau = {tau})")
    # the projector: w.q(t) of the exact solution from an isobaric start is one exponential
    for tau in (0.0, 4.0):
        kap = 2.0
        s, w = entropy_projector(k, kap, tau)
        u0 = c * c / (g * (g - 1.0))
        q0 = [-1e-2, 0.0, 1e-2 * u0] + ([0.0] if tau else [])
        t = np.linspace(0.0, 3.0 / abs(s), 7)
        q = solution(k, kap, tau, q0, t)
        a = q @ w
        assert np.max(np.abs(a / (a[0] * np.exp(s * t)) - 1.0)) < 1e-9, a
        print(f"ok  entropy projection of the exact solution is a pure exponential (tau = {tau}), sigma = {s:.6g}")
    print("thermal_mode selftest passed")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--selftest", action="store_true")
    ap.add_argument("--Dhat", type=float, default=10.0, help="kappa/(h c_s)")
    ap.add_argument("--h", type=float, default=1.2, help="smoothing length in particle spacings")
    ap.add_argument("--nlambda", type=float, default=128.0, help="wavelength in particle spacings")
    ap.add_argument("--f", type=float, default=1.0, help="speed sound f: tau = kappa/(f c)^2")
    a = ap.parse_args()
    if a.selftest:
        selftest()
        return 0
    k = 2.0 * math.pi / a.nlambda
    kap = a.Dhat * a.h
    sF = entropy_root(k, kap).real
    sT = entropy_root(k, kap, f=a.f).real
    print(f"k = {k:.6g}/s, kappa = {kap:.6g} s c, kappa k/c = {kap * k:.4g}")
    print(f"Fourier entropy rate {sF:.6g} c/s  (kappa k^2/gamma = {kap * k * k / GAMMA:.6g})")
    print(f"telegraph (f = {a.f:g}) {sT:.6g} c/s,  sigma_T/sigma_F - 1 = {sT / sF - 1.0:+.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
