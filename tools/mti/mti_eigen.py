#!/usr/bin/env python3
"""Exact linear theory of the MTI set-up of examples/mti: the layer's global eigenproblem in z and the
linear initial-value problem from any initial state.

The set-up (examples/mti/in.mti, physics.md §5.4): gravity g towards the frozen mid-plane z = 0, an
isothermal layer (T = 1) for 0 < z < L/2, the unstable band L/2 < z < 3L/2 with T = 1 - zeta/3 and
rho = (1 - zeta/3)^2 (zeta = z - L/2), an isothermal layer T1 = 1 - L/3 above it up to the mirror plane
z = 2L; u = T/(gamma - 1), P = rho T; a weak field B0 x-hat. Conduction of u with the flux
F = -rho D grad u, D = kappa_par b b + kappa_perp (I - b b): field-aligned (kappa_perp = 0) in the band
and isotropic (kappa_perp = kappa_par) outside it (`conduction aniso`), or isotropic everywhere
(`iso`, the paper's case 5, optionally with the isothermal layers' u held: `--hold`); the hyperbolic
closure tau dF/dt = -F - rho D grad u (tau = 0: Fourier). Linearised, fully compressible, ideal MHD
(the Lorentz force is kept; at beta ~ 2e8 it does not matter), perturbations with a definite phase in x:

  v_z = w(z) sin kx, v_x = U(z) cos kx, drho = R(z) sin kx, du = Th(z) sin kx,
  dB_x = X(z) sin kx, dB_z = Z(z) cos kx, F_x = Q(z) cos kx, F_z = P(z) sin kx

so that the system is real:

  dR/dt  = -(rho w)' + k rho U
  dU/dt  = -k dP/rho + nu (U'' - k^2 U)                  dP = (gamma - 1)(R u0 + rho Th)
  dw/dt  = [-dP' - g R - B0 X' - k B0 Z]/rho + nu (w'' - k^2 w)
  dTh/dt = -u0' w - (P0/rho)(w' - k U) - (P' - k Q)/rho
  dX/dt  = -B0 w',   dZ/dt = k B0 w
  tau dQ/dt = -Q - rho [kappa_par k Th + (kappa_par - kappa_perp) u0' Z/B0]
  tau dP/dt = -P - kappa_perp [R u0' + rho Th']

(the flux of the perturbed field line, (kappa_par - kappa_perp) u0' dB_z/B0, is what drives the MTI).
Boundaries: w = 0 and F_z = 0 at the wall z = zwall (the frozen layer: no flow, outside the
conduction's group, so insulating) and at the mirror plane z = 2L; F_z = 0 across the band's edges
in the aniso case (kappa_perp = 0 on the band side; the package's pair conductivity is the harmonic
mean). nu (a kinematic viscosity) and kiso (an isotropic diffusivity added everywhere) model
numerical dissipation for a damping budget; both default to 0. The background flux of the iso case
(-rho kappa u0' in the band) is not evolved: the background is held fixed (its own change is
~6 % of the contrast per 5 t_buoy).

Discretisation: second-order finite differences on a staggered grid (w, Z, P on faces; the rest at
cell centres), each layer uniformly gridded so that the band's edges are faces. Rates are given as
2 sigma t_buoy (the E_kin rate, t_buoy = sqrt(3)).

  /usr/bin/python3 tools/mti/mti_eigen.py selftest
  /usr/bin/python3 tools/mti/mti_eigen.py eigen [--nwave 1] [--kappa 1e-3] [--conduction aniso|iso] [--hold]
  /usr/bin/python3 tools/mti/mti_eigen.py table                  # the mti-linear.md §1 comparison
  /usr/bin/python3 tools/mti/mti_eigen.py ivp --seed velocity|eigen [--amp 1e-3] [--tend 3] [--out f]
  /usr/bin/python3 tools/mti/mti_eigen.py seedfile --out examples/mti/eigen/mode_nw1.lmp
  /usr/bin/python3 tools/mti/mti_eigen.py fit --target 0.5 --param nu|kiso   # the damping a rate means
"""
import argparse
import math
import sys

import numpy as np

GAMMA = 5.0 / 3.0
TBUOY = math.sqrt(3.0)
CS0 = math.sqrt(GAMMA)


class Setup:
    """Parameters of the layer and of the physics; lengths in code units (L = 0.1)."""

    def __init__(self, nwave=1.0, kappa=1e-3, taufac=1.0, tau=None, conduction="aniso", hold=False,
                 zwall=0.0, nu=0.0, kiso=0.0, B0=1e-4, L=0.1, g=1.0, mhd=True, domain="layer",
                 kappa_perp_band=0.0):
        self.L, self.g, self.B0, self.mhd = L, g, B0, mhd
        self.k = 2.0 * math.pi * nwave / L
        self.nwave = nwave
        self.kappa = kappa
        self.tau = taufac * kappa / (3.0 * CS0) ** 2 if tau is None else tau
        self.conduction, self.hold = conduction, hold
        self.zwall, self.nu, self.kiso = zwall, nu, kiso
        self.kappa_perp_band = kappa_perp_band
        # domain: "layer" = the real layer [zwall, 2L]; "band" = the band alone with walls at its edges
        self.domain = domain

    # ---- background (T0 = rho0 = 1 at the band's bottom, g = 1, H = 1) ----
    def zones(self, z):
        L = self.L
        return (z < 0.5 * L), (z > 1.5 * L)

    def T(self, z):
        z = np.asarray(z, float)
        L = self.L
        inner, outer = self.zones(z)
        band = 1.0 - (z - 0.5 * L) / 3.0
        return np.where(inner, 1.0, np.where(outer, 1.0 - L / 3.0, band))

    def dTdz(self, z):
        z = np.asarray(z, float)
        inner, outer = self.zones(z)
        return np.where(inner | outer, 0.0, -1.0 / 3.0)

    def rho(self, z):
        z = np.asarray(z, float)
        L = self.L
        inner, outer = self.zones(z)
        T1 = 1.0 - L / 3.0
        band = (1.0 - (z - 0.5 * L) / 3.0) ** 2
        return np.where(inner, np.exp(0.5 * L - z),
                        np.where(outer, T1 ** 2 * np.exp(-(z - 1.5 * L) / T1), band))

    def u0(self, z):
        return self.T(z) / (GAMMA - 1.0)

    def du0dz(self, z):
        return self.dTdz(z) / (GAMMA - 1.0)

    def kappas(self, z):
        """kappa_par, kappa_perp at z (the extra isotropic kiso included)."""
        z = np.asarray(z, float)
        inner, outer = self.zones(z)
        kpar = np.full_like(z, self.kappa)
        if self.conduction == "iso":
            kperp = np.full_like(z, self.kappa)
        else:
            kperp = np.where(inner | outer, self.kappa, self.kappa_perp_band)
        return kpar + self.kiso, kperp + self.kiso

    def held(self, z):
        inner, outer = self.zones(np.asarray(z, float))
        return (inner | outer) if self.hold else np.zeros_like(inner)

    def bounds(self):
        L = self.L
        if self.domain == "band":
            return [0.5 * L, 1.5 * L]
        return [self.zwall, 0.5 * L, 1.5 * L, 2.0 * L]


class Grid:
    """Faces zf[0..N] (each layer uniform, band edges on faces), centres zc[0..N-1]."""

    def __init__(self, setup, n):
        b = setup.bounds()
        total = b[-1] - b[0]
        zf = [b[0]]
        for a, c in zip(b[:-1], b[1:]):
            m = max(2, int(round(n * (c - a) / total)))
            zf.extend(list(np.linspace(a, c, m + 1)[1:]))
        self.zf = np.array(zf)
        self.zc = 0.5 * (self.zf[1:] + self.zf[:-1])
        self.dz = np.diff(self.zf)
        self.N = len(self.zc)


# unknowns: centre fields R, U, Th, X, Q (N each), then interior-face fields w, Z, P (N - 1 each)
CENTRE = ("R", "U", "Th", "X", "Q")
FACE = ("w", "Z", "P")


def build(setup, n):
    """The sparse matrix M of dx/dt = M x (tau > 0), the grid and the index map."""
    import scipy.sparse as sp
    gr = Grid(setup, n)
    N, Nf = gr.N, gr.N - 1
    off = {}
    o = 0
    for f in CENTRE:
        off[f] = o
        o += N
    for f in FACE:
        off[f] = o
        o += Nf
    size = o
    rows, cols, vals = [], [], []

    def add(fr, i, fc, j, v):
        if v != 0.0:
            rows.append(off[fr] + i), cols.append(off[fc] + j), vals.append(v)

    k, g, B0, tau = setup.k, setup.g, setup.B0, setup.tau
    zc, zf, dz = gr.zc, gr.zf, gr.dz
    zfi = zf[1:-1]                    # interior faces: face m (1..N-1) is index m-1, between cells m-1, m
    hc = zc[1:] - zc[:-1]             # centre spacing across interior face
    rc, rf = setup.rho(zc), setup.rho(zfi)
    uc, duc = setup.u0(zc), setup.du0dz(zc)
    Pc = rc * setup.T(zc)
    kpar_c, kperp_c = setup.kappas(zc)
    # faces: kappa_perp, u0' and rho at interior faces; the band's edges are insulating in the aniso case
    kpar_f, kperp_f = setup.kappas(zfi)
    duf = 0.5 * (setup.du0dz(zc[:-1]) + setup.du0dz(zc[1:]))
    if setup.conduction == "aniso":
        L = setup.L
        edge = (np.abs(zfi - 0.5 * L) < 1e-12) | (np.abs(zfi - 1.5 * L) < 1e-12)
        kperp_f = np.where(edge, setup.kappa_perp_band + setup.kiso, kperp_f)
    held = setup.held(zc)
    gm1 = GAMMA - 1.0
    # weights of the two cells at face m-1 (linear interpolation)
    wl = (zc[1:] - zfi) / hc
    wr = 1.0 - wl

    for i in range(N):
        # face indices below/above cell i: interior face index i-1 (below) and i (above)
        lo = i - 1 if i >= 1 else None
        hi = i if i <= N - 2 else None
        # R: -(rho w)'_i + k rho U
        if hi is not None:
            add("R", i, "w", hi, -rf[hi] / dz[i])
        if lo is not None:
            add("R", i, "w", lo, rf[lo] / dz[i])
        add("R", i, "U", i, k * rc[i])
        # U: -k dP/rho (dP = gm1 (R u0 + rho Th)) + nu (U'' - k^2 U), U' = 0 at the boundaries
        add("U", i, "R", i, -k * gm1 * uc[i] / rc[i])
        add("U", i, "Th", i, -k * gm1)
        if setup.nu > 0.0:
            d = -k * k
            if hi is not None:
                c = 1.0 / (dz[i] * hc[hi])
                add("U", i, "U", i + 1, setup.nu * c)
                d -= c
            if lo is not None:
                c = 1.0 / (dz[i] * hc[lo])
                add("U", i, "U", i - 1, setup.nu * c)
                d -= c
            add("U", i, "U", i, setup.nu * d)
        # Th: -u0' w_c - (P0/rho)(w' - k U) - (P' - k Q)/rho
        if not held[i]:
            for m, s in ((hi, 1.0), (lo, -1.0)):
                if m is None:
                    continue
                add("Th", i, "w", m, -0.5 * duc[i] - Pc[i] / rc[i] * s / dz[i])
                add("Th", i, "P", m, -s / (dz[i] * rc[i]))
            add("Th", i, "U", i, k * Pc[i] / rc[i])
            add("Th", i, "Q", i, k / rc[i])
        # X: -B0 w'
        for m, s in ((hi, 1.0), (lo, -1.0)):
            if m is not None:
                add("X", i, "w", m, -B0 * s / dz[i])
        # Q: (-Q - rho [kpar k Th + (kpar - kperp) u0' Z_c/B0])/tau
        add("Q", i, "Q", i, -1.0 / tau)
        add("Q", i, "Th", i, -rc[i] * kpar_c[i] * k / tau)
        for m in (hi, lo):
            if m is not None:
                add("Q", i, "Z", m, -rc[i] * (kpar_c[i] - kperp_c[i]) * duc[i] * 0.5 / (B0 * tau))

    for m in range(Nf):
        a, b = m, m + 1               # the cells below and above face m
        # w: [-dP' - g R_f - B0 X' - k B0 Z]/rho_f + nu (w'' - k^2 w), w = 0 at the boundaries
        for c, s in ((b, 1.0), (a, -1.0)):
            add("w", m, "R", c, -s * gm1 * uc[c] / (hc[m] * rf[m]))
            add("w", m, "Th", c, -s * gm1 * rc[c] / (hc[m] * rf[m]))
            if setup.mhd:
                add("w", m, "X", c, -s * B0 / (hc[m] * rf[m]))
        add("w", m, "R", a, -g * wl[m] / rf[m])
        add("w", m, "R", b, -g * wr[m] / rf[m])
        if setup.mhd:
            add("w", m, "Z", m, -k * B0 / rf[m])
        if setup.nu > 0.0:
            dm = 0.5 * (dz[a] + dz[b])
            d = -k * k - 1.0 / (dm * dz[b]) - 1.0 / (dm * dz[a])
            if m + 1 < Nf:
                add("w", m, "w", m + 1, setup.nu / (dm * dz[b]))
            if m - 1 >= 0:
                add("w", m, "w", m - 1, setup.nu / (dm * dz[a]))
            add("w", m, "w", m, setup.nu * d)
        # Z: k B0 w
        add("Z", m, "w", m, k * B0)
        # P: (-P - kperp_f [R_f u0'_f + rho_f Th'])/tau
        add("P", m, "P", m, -1.0 / tau)
        if kperp_f[m] != 0.0:
            add("P", m, "R", a, -kperp_f[m] * duf[m] * wl[m] / tau)
            add("P", m, "R", b, -kperp_f[m] * duf[m] * wr[m] / tau)
            add("P", m, "Th", b, -kperp_f[m] * rf[m] / (hc[m] * tau))
            add("P", m, "Th", a, kperp_f[m] * rf[m] / (hc[m] * tau))
    M = sp.csr_matrix((vals, (rows, cols)), shape=(size, size))
    return M, gr, off


def growing_mode(setup, n=400, guess=None, dense=None):
    """(sigma, eigenvector, grid, offsets) of the fastest-growing mode (largest real part): the whole
    spectrum (dense) for small grids, shift-invert around the guess (sparse) for large ones, with the
    dense solve as the fallback when the sparse one does not converge."""
    M, gr, off = build(setup, n)
    if dense is None:
        dense = M.shape[0] <= 900
    if not dense:
        import scipy.sparse.linalg as sla
        try:
            vals, vecs = sla.eigs(M, k=12, sigma=1.0 / TBUOY if guess is None else guess, which="LM",
                                  tol=1e-12, maxiter=5000)
        except sla.ArpackNoConvergence:
            dense = True
    if dense:
        vals, vecs = np.linalg.eig(M.toarray())
    # the mode we want: largest real part (a complex pair would be an overstable mode; none grows
    # in this layer)
    j = int(np.argmax(vals.real))
    s, v = vals[j], vecs[:, j]
    # a real eigenvalue has a real eigenvector up to a phase
    v = v * np.exp(-1j * np.angle(v[np.argmax(np.abs(v))]))
    return s, v, gr, off


def fastest(setup, n=400):
    """The largest real part over the spectrum near the MTI band (dense check for small n)."""
    return growing_mode(setup, n)[0]


def rate(setup, n=400):
    """2 sigma t_buoy of the growing mode, Richardson-extrapolated in the grid (second order)."""
    s1 = growing_mode(setup, n)[0].real
    s2 = growing_mode(setup, 2 * n)[0].real
    return 2.0 * TBUOY * (s2 + (s2 - s1) / 3.0), 2.0 * TBUOY * s2, 2.0 * TBUOY * s1


def local_cubic(kx, kz, kappa, g=1.0, T=1.0, dlnT_dz=-1.0 / 3.0, gamma=GAMMA):
    """The local Boussinesq cubic (tools/mti/mti_linear.py), largest real root (1/time)."""
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    import mti_linear
    return mti_linear.growth_rate(kx, kz, kappa, g, T, dlnT_dz, gamma)


# ---- projections and diagnostics (what in.mti writes: band means over |z| in (L/2, 3L/2)) ----
def band_weights(setup, gr, where="face"):
    """Trapezoid weights of the band mean over the faces (w, Z) or the centres."""
    L = setup.L
    if where == "face":
        z = gr.zf[1:-1]
        wts = np.zeros_like(z)
        # faces in the band including its edges (which are faces); trapezoid
        inb = (z >= 0.5 * L - 1e-12) & (z <= 1.5 * L + 1e-12)
        idx = np.where(inb)[0]
        for a, b in zip(idx[:-1], idx[1:]):
            h = z[b] - z[a]
            wts[a] += 0.5 * h
            wts[b] += 0.5 * h
        return wts / L
    z = gr.zc
    inb = (z > 0.5 * L) & (z < 1.5 * L)
    return np.where(inb, gr.dz, 0.0) / L


def diagnostics(setup, gr, off, x):
    """a (v_z projection, c_s0 units), b (B_z projection / B0), th (du projection), ekin band
    (rho0 c_s0^2), <B_z^2/B^2> band, for state vectors x (columns)."""
    N, Nf = gr.N, gr.N - 1
    x = np.atleast_2d(x.T).T if x.ndim == 1 else x
    w = x[off["w"]:off["w"] + Nf]
    Z = x[off["Z"]:off["Z"] + Nf]
    U = x[off["U"]:off["U"] + N]
    Th = x[off["Th"]:off["Th"] + N]
    wf = band_weights(setup, gr, "face")
    wc = band_weights(setup, gr, "centre")
    a = wf @ w / CS0
    b = wf @ Z / setup.B0
    th = wc @ Th
    rf = setup.rho(gr.zf[1:-1])
    rc = setup.rho(gr.zc)
    ek = (wf @ (0.25 * rf[:, None] * w ** 2) + wc @ (0.25 * rc[:, None] * U ** 2)) / CS0 ** 2
    bz2 = wf @ (0.5 * Z ** 2) / setup.B0 ** 2
    return a, b, th, ek, bz2


def seed_velocity(setup, gr, off, amp):
    """The paper's seed: v_z = amp c_s0 sin(kx) sgn(z) in the whole fluid (w = amp c_s0 on every
    interior face), nothing else."""
    x = np.zeros(gr.N * len(CENTRE) + (gr.N - 1) * len(FACE))
    x[off["w"]:off["w"] + gr.N - 1] = amp * CS0
    return x


def seed_full(setup, gr, off, amp):
    """The paper's case 2 (in.mti -var seed full): the velocity seed plus drho/rho = -sigma v_z/g in
    the band and dB_z = (k B0 amp c_s0/sigma) cos(kx) sgn(z) in the whole fluid, sigma = 1/t_buoy."""
    x = seed_velocity(setup, gr, off, amp)
    sigma = 1.0 / TBUOY
    inner, outer = setup.zones(gr.zc)
    band = ~(inner | outer)
    x[off["R"]:off["R"] + gr.N] = np.where(band, -setup.rho(gr.zc) * sigma * amp * CS0 / setup.g, 0.0)
    x[off["Z"]:off["Z"] + gr.N - 1] = setup.k * setup.B0 * amp * CS0 / sigma
    return x


def evolve(M, x0, times):
    """x(t) = exp(M t) x0 at the given times (dense eigen-decomposition; exact for the discrete
    system up to the conditioning of the eigenvectors, checked against a direct expm in selftest)."""
    A = M.toarray()
    lam, V = np.linalg.eig(A)
    c = np.linalg.solve(V, x0.astype(complex))
    out = np.array([(V * np.exp(lam * t)) @ c for t in times]).T
    return out.real, lam, V, c


def fit_rate(t, y, t1, t2):
    """d ln|y|/d(t/t_buoy) over [t1, t2] (t in t_buoy), least squares."""
    m = (t >= t1) & (t <= t2)
    return np.polyfit(t[m], np.log(np.abs(y[m])), 1)[0]


# ---- the seed as LAMMPS atom-style formulas ----
def poly_formula(coef, tvar):
    """Horner form of sum coef[i] t^i as a LAMMPS formula in the variable tvar."""
    s = f"{coef[-1]:.16e}"
    for c in coef[-2::-1]:
        s = f"{c:.16e}+{tvar}*({s})"
    return s


def layer_fits(setup, gr, off, v, deg=14):
    """Per layer Chebyshev-fit polynomials (in t mapped to [-1, 1]) of each field of v, with the
    largest fit error relative to the field's largest value."""
    from numpy.polynomial import chebyshev as C
    from numpy.polynomial import polynomial as P
    b = setup.bounds()
    fields = {}
    for f in CENTRE:
        fields[f] = (gr.zc, v[off[f]:off[f] + gr.N])
    for f in FACE:
        # faces with the boundary values (w = 0, Z = 0 at walls; P = 0 there too)
        fields[f] = (gr.zf, np.concatenate(([0.0], v[off[f]:off[f] + gr.N - 1], [0.0])))
    fits, errs = {}, {}
    for f, (z, y) in fields.items():
        scale = np.max(np.abs(y)) or 1.0
        layers = []
        err = 0.0
        for a, c in zip(b[:-1], b[1:]):
            m = (z >= a - 1e-12) & (z <= c + 1e-12)
            t = (2.0 * z[m] - (a + c)) / (c - a)
            d = min(deg, m.sum() - 1)
            cc = C.chebfit(t, y[m], d)
            err = max(err, np.max(np.abs(C.chebval(t, cc) - y[m])) / scale)
            layers.append((a, c, C.cheb2poly(cc)))
        fits[f], errs[f] = layers, err
    return fits, errs


def write_seedfile(setup, path, amp, n=400, deg=14):
    """A LAMMPS include defining the eigenmode seed as atom-style variables of the atoms' x, |z|:
    eig_vz, eig_vx, eig_drho (relative: drho/rho), eig_du, eig_bx, eig_bz, with max |v_z| = amp c_s0."""
    s, v, gr, off = growing_mode(setup, n)
    v = v.real
    Nf = gr.N - 1
    w = v[off["w"]:off["w"] + Nf]
    v = v * (amp * CS0 / w[np.argmax(np.abs(w))])
    fits, errs = layer_fits(setup, gr, off, v, deg)
    k = setup.k
    lines = [f"# MTI growing eigenmode (tools/mti/mti_eigen.py seedfile): nwave {setup.nwave:g}, kappa "
             f"{setup.kappa:g}, tau {setup.tau:.6e}, conduction {setup.conduction}, zwall {setup.zwall:g}, "
             f"grid {n}",
             f"# sigma = {s.real:.8e} (2 sigma t_buoy = {2 * TBUOY * s.real:.6f}); max |v_z| = {amp:g} c_s0;",
             "# v_z = sgn(z) w sin kx, v_x = U cos kx, drho = R sin kx (absolute), du = Th sin kx,",
             "# dB_x = X sin kx, dB_z = sgn(z) Z cos kx; per-layer polynomial fits, largest relative "
             "error " + ", ".join(f"{f} {e:.1e}" for f, e in errs.items()),
             f"variable eig_sigma equal {s.real:.12e}",
             f"variable eig_rate equal {2 * TBUOY * s.real:.10f}",
             f"variable eig_k equal {k:.12e}"]
    names = {"w": "eig_w", "U": "eig_U", "R": "eig_R", "Th": "eig_Th", "X": "eig_X", "Z": "eig_Z"}
    for f, name in names.items():
        terms = []
        for li, (a, c, coef) in enumerate(fits[f]):
            tv = f"v_eig_t{li}"
            terms.append(f"v_eig_in{li}*({poly_formula(coef, tv)})")
        lines.append(f'variable {name} atom "{"+".join(terms)}"')
    # the layers' masks and mapped coordinates (|z| of the atom)
    pre = []
    b = setup.bounds()
    for li, (a, c) in enumerate(zip(b[:-1], b[1:])):
        lo = "abs(z)>=" + f"{a:.12e}" if li > 0 else "1"
        hi = "abs(z)<" + f"{c:.12e}" if li < len(b) - 2 else "1"
        pre.append(f'variable eig_in{li} atom "({lo})*({hi})"')
        pre.append(f'variable eig_t{li} atom "(2.0*abs(z)-{a + c:.12e})/{c - a:.12e}"')
    sgn = "((z>0)-(z<0))"
    post = [f'variable eig_vz atom "{sgn}*v_eig_w*sin(v_eig_k*x)"',
            'variable eig_vx atom "v_eig_U*cos(v_eig_k*x)"',
            f'variable eig_drho atom "v_eig_R*sin(v_eig_k*x)"',
            'variable eig_du atom "v_eig_Th*sin(v_eig_k*x)"',
            'variable eig_bx atom "v_eig_X*sin(v_eig_k*x)"',
            f'variable eig_bz atom "{sgn}*v_eig_Z*cos(v_eig_k*x)"']
    with open(path, "w") as fh:
        fh.write("\n".join(lines[:7] + pre + lines[7:] + post) + "\n")
    return s, errs


def seed_from_fits(setup, gr, off, path):
    """The state vector of a seed file evaluated on grid gr (the exact initial state of a run seeded
    with it, up to the glass): reads the per-layer polynomials back from the file."""
    import re
    txt = open(path).read()
    b = setup.bounds()
    x = np.zeros(gr.N * len(CENTRE) + (gr.N - 1) * len(FACE))

    def evalf(name, z):
        m = re.search(rf'variable {name} atom "(.*)"', txt)
        expr = m.group(1)
        out = np.zeros_like(z)
        for li, (a, c) in enumerate(zip(b[:-1], b[1:])):
            t = (2.0 * z - (a + c)) / (c - a)
            inl = (z >= a if li > 0 else np.ones_like(z, bool)) & (z < c if li < len(b) - 2 else np.ones_like(z, bool))
            # pull this layer's polynomial out of the sum (terms are v_eig_inI*(...))
            part = expr.split(f"v_eig_in{li}*(", 1)[1]
            depth, end = 1, 0
            for end, ch in enumerate(part):
                depth += (ch == "(") - (ch == ")")
                if depth == 0:
                    break
            poly = part[:end].replace(f"v_eig_t{li}", "t")
            out = np.where(inl, eval(poly, {"t": t}), out)
        return out

    for f, name in (("R", "eig_R"), ("U", "eig_U"), ("Th", "eig_Th"), ("X", "eig_X")):
        x[off[f]:off[f] + gr.N] = evalf(name, gr.zc)
    for f, name in (("w", "eig_w"), ("Z", "eig_Z")):
        x[off[f]:off[f] + gr.N - 1] = evalf(name, gr.zf[1:-1])
    return x


# ---- commands ----
def cmd_eigen(args):
    st = setup_from(args)
    r, r2, r1 = rate(st, args.n)
    s = growing_mode(st, args.n)[0]
    print(f"MTI_EIGEN nwave={args.nwave:g} kappa={args.kappa:g} tau={st.tau:.4e} conduction={args.conduction} "
          f"hold={int(args.hold)} zwall={args.zwall:g} nu={args.nu:g} kiso={args.kiso:g} "
          f"ekin_rate(2 sigma t_buoy)={r:.4f} (grid {args.n}: {r1:.4f}, {2 * args.n}: {r2:.4f}) "
          f"imag={s.imag:.2e}")


def setup_from(args):
    return Setup(nwave=args.nwave, kappa=args.kappa, taufac=args.taufac, conduction=args.conduction,
                 hold=args.hold, zwall=args.zwall, nu=args.nu, kiso=args.kiso)


def cmd_table(args):
    print("| nwave | set-up | kappa = 1e-3 | kappa = 1e-2 | mti-linear.md §1 |")
    print("|---|---|---|---|---|")
    ref = {(1, "local kz=0"): "1.774 / 1.972", (1, "local kz=pi/L"): "1.604 / 1.766",
           (2, "local kz=pi/L"): "1.876 / 1.934", (1, "global"): "1.676 / 1.857",
           (2, "global"): "1.906 / 1.965", (1, "band walls"): "(= local kz=pi/L)"}
    for nw in (1, 2):
        k = 2 * math.pi * nw / 0.1
        for label in ("local kz=0", "local kz=pi/L", "band walls", "global"):
            vals = []
            for kap in (1e-3, 1e-2):
                if label.startswith("local"):
                    kz = 0.0 if "kz=0" in label else math.pi / 0.1
                    vals.append(2 * TBUOY * local_cubic(k, kz, kap))
                else:
                    st = Setup(nwave=nw, kappa=kap, domain="band" if label == "band walls" else "layer")
                    vals.append(rate(st, args.n)[0])
            print(f"| {nw} | {label} | {vals[0]:.3f} | {vals[1]:.3f} | {ref.get((nw, label), '')} |")
    print()
    print("isotropic diffusivity kiso added everywhere (nwave 1, kappa 1e-3; mti-linear.md §1: "
          "1e-4 -> 1.53, 3e-4 -> 1.41, 1e-3 -> 1.14, 3e-3 -> 0.80):")
    for kiso in (1e-4, 3e-4, 1e-3, 3e-3):
        print(f"  kiso {kiso:g}: {rate(Setup(kiso=kiso), args.n)[0]:.3f}")
    print("kinematic viscosity nu (nwave 1, kappa 1e-3):")
    for nu in (1e-5, 3e-5, 1e-4, 3e-4):
        print(f"  nu {nu:g}: {rate(Setup(nu=nu), args.n)[0]:.3f}")


def cmd_ivp(args):
    st = setup_from(args)
    M, gr, off = build(st, args.n)
    if args.seed == "velocity":
        x0 = seed_velocity(st, gr, off, args.amp)
    elif args.seed == "full":
        x0 = seed_full(st, gr, off, args.amp)
    elif args.seed == "eigen":
        s, v, g2, o2 = growing_mode(st, args.n)
        v = v.real
        w = v[off["w"]:off["w"] + gr.N - 1]
        x0 = v * (args.amp * CS0 / w[np.argmax(np.abs(w))])
    else:
        x0 = seed_from_fits(st, gr, off, args.seed)
    tb = np.linspace(0.0, args.tend, int(round(args.tend / args.dt)) + 1)
    X, lam, V, c = evolve(M, x0, tb * TBUOY)
    a, b, th, ek, bz2 = diagnostics(st, gr, off, X)
    # the modes that carry the seed's v_z projection
    j = int(np.argmax(lam.real))
    contrib = []
    for i in np.argsort(-np.abs(c)):
        contrib.append(i)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(f"# mti_eigen.py ivp seed={args.seed} amp={args.amp:g} nwave={args.nwave:g} kappa={args.kappa:g} "
                     f"conduction={args.conduction} hold={int(args.hold)} zwall={args.zwall:g} n={args.n}\n")
            fh.write("# t/t_buoy a(v_z proj, c_s0) b(B_z proj/B0) th(du proj) ekin_band <Bz^2/B^2>_band\n")
            for row in zip(tb, a, b, th, ek, bz2):
                fh.write(" ".join(f"{v:.8e}" for v in row) + "\n")
    print(f"MTI_IVP seed={args.seed} amp={args.amp:g} growing 2 sigma t_buoy={2 * TBUOY * lam[j].real:.4f}")
    for t1, t2 in ((0.17, 0.6), (0.17, 0.9), (0.2, 1.3), (0.75, 1.69), (1.25, 2.7)):
        if t2 <= args.tend:
            print(f"  window {t1:g}-{t2:g}: a rate (x2) {2 * fit_rate(tb, a, t1, t2):.3f}, "
                  f"E_kin rate {fit_rate(tb, ek, t1, t2):.3f}")


def cmd_fit(args):
    """The kinematic viscosity nu (or isotropic diffusivity kiso) that gives the layer's growing mode a
    target E_kin rate (a damping budget: the dissipation a measured rate corresponds to)."""
    from scipy.optimize import brentq

    def r(v):
        st = setup_from(args)
        setattr(st, args.param, v)
        return rate(st, args.n)[0]

    base = r(getattr(setup_from(args), args.param))
    if args.target >= base:
        print(f"MTI_FIT target {args.target} >= the rate without extra {args.param} ({base:.4f})")
        return
    hi = 1e-5
    while r(hi) > args.target:
        hi *= 3.0
        if hi > 1.0:
            print("MTI_FIT no value up to 1 reaches the target")
            return
    v = brentq(lambda x: r(x) - args.target, hi / 3.0 if hi > 1e-5 else 0.0, hi, xtol=1e-9, rtol=1e-4)
    print(f"MTI_FIT param={args.param} target={args.target:.4f} value={v:.4e} (with nu={args.nu:g} "
          f"kiso={args.kiso:g} as the base; rate without it {base:.4f})")


def cmd_seedfile(args):
    st = setup_from(args)
    s, errs = write_seedfile(st, args.out, args.amp, args.n, args.deg)
    print(f"wrote {args.out}: 2 sigma t_buoy = {2 * TBUOY * s.real:.5f}, fit errors "
          + ", ".join(f"{f} {e:.1e}" for f, e in errs.items()))


def selftest(n=120, verbose=True):
    """Checks the solver against limits it must reproduce; returns the list of (name, value, ok)."""
    out = []

    def check(name, value, ok):
        out.append((name, value, ok))
        if verbose:
            print(f"{'ok  ' if ok else 'FAIL'} {name}: {value}")

    # 1. the band alone with walls at its edges is the local problem with k_z = pi/L, up to the
    # band's stratification (T 3 %, rho 7 % across it): the difference must shrink in the
    # Boussinesq limit, a thinner band at the same k L and kappa k^2 (L -> L/4: kappa -> kappa/16)
    for nw in (1, 2):
        diffs = []
        for f in (1.0, 0.25):
            L = 0.1 * f
            st = Setup(nwave=nw, kappa=1e-3 * f * f, L=L, domain="band")
            kx = 2 * math.pi * nw / L
            g_rate = rate(st, n)[0]
            loc = 2 * TBUOY * local_cubic(kx, math.pi / L, 1e-3 * f * f)
            diffs.append(abs(g_rate / loc - 1.0))
        check(f"band walls = local cubic k_z = pi/L, nwave {nw}: relative difference L = 0.1 / 0.025",
              f"{diffs[0]:.2e} / {diffs[1]:.2e}", diffs[0] < 0.02 and diffs[1] < 0.3 * diffs[0])
    # 2. fast conduction: the band-walls rate tends to Balbus' sqrt(f) (sigma^2 = f g |dlnT/dz|)
    st = Setup(nwave=1, kappa=1.0, domain="band")
    kx, kz = 2 * math.pi / 0.1, math.pi / 0.1
    balbus = 2 * math.sqrt(kx * kx / (kx * kx + kz * kz))
    r = rate(st, n)[0]
    check("fast conduction (kappa 1): band walls -> 2 sqrt(kx^2/k^2)", f"{r:.4f} vs {balbus:.4f}",
          abs(r / balbus - 1) < 0.02)
    # 3. slow conduction: the growth vanishes with kappa; what is left is the cubic's slow real root
    # sigma = omega_c g |dlnT/dz| / N^2 (f cancels; the band's N^2 = 1/15, g |dlnT/dz| = 1/3)
    kap = 1e-7
    r = rate(Setup(nwave=1, kappa=kap), n)[0]
    slow = 2 * TBUOY * (kap * (2 * math.pi / 0.1) ** 2 / GAMMA) * (1.0 / 3.0) / (1.0 / 15.0)
    check("slow conduction (kappa 1e-7): the slow root omega_c g|dlnT/dz|/N^2", f"{r:.4e} vs {slow:.4e}",
          abs(r / slow - 1) < 0.05)
    # 4. no conduction anisotropy (case 5, iso, reservoirs held): no growing mode
    s = growing_mode(Setup(conduction="iso", hold=True), n)[0]
    check("isotropic conduction, reservoirs held: largest real part <= 0", f"{2 * TBUOY * s.real:.4f}",
          s.real <= 1e-6)
    # 5. second-order grid convergence
    st = Setup()
    s1, s2, s3 = (growing_mode(st, m)[0].real for m in (n // 2, n, 2 * n))
    order = math.log(abs(s1 - s2) / abs(s2 - s3), 2)
    check("grid convergence order of sigma (n/2, n, 2n)", f"{order:.2f}", 1.7 < order < 2.3)
    # 6. the global mode (mti-linear.md §1: 1.676 for nwave 1, kappa 1e-3)
    r = rate(st, n)[0]
    check("global eigenmode nwave 1, kappa 1e-3 (mti-linear.md: 1.676)", f"{r:.4f}", abs(r - 1.676) < 0.01)
    # 7. the evolution of the eigenvector is its eigenvalue, and the eigen-decomposition agrees with
    # a direct matrix exponential
    from scipy.linalg import expm
    M, gr, off = build(st, 60)
    s, v, _, _ = growing_mode(st, 60)
    v = v.real / np.max(np.abs(v.real))
    X, *_ = evolve(M, v, [0.0, TBUOY])
    a = diagnostics(st, gr, off, X)[0]
    grow = math.log(a[1] / a[0])
    check("an eigenvector seed grows at sigma (one t_buoy)", f"{grow:.6f} vs {s.real * TBUOY:.6f}",
          abs(grow - s.real * TBUOY) < 1e-6)
    x0 = seed_velocity(st, gr, off, 1e-2)
    X, *_ = evolve(M, x0, [TBUOY])
    Xe = expm(M.toarray() * TBUOY) @ x0
    err = np.max(np.abs(X[:, 0] - Xe)) / np.max(np.abs(Xe))
    check("eigen-decomposition = expm for the velocity seed (one t_buoy)", f"{err:.1e}", err < 1e-7)
    # case 2's seed: b(0) = k eps c_s0 t_buoy (in.mti's dB_z = k B0 eps c_s0/sigma), and it is nearer
    # the growing mode than the velocity seed (a grows more over one t_buoy)
    xf = seed_full(st, gr, off, 1e-2)
    Xf, *_ = evolve(M, xf, [0.0, TBUOY])
    af, bf = diagnostics(st, gr, off, Xf)[:2]
    av = diagnostics(st, gr, off, X)[0]
    bexp = st.k * 1e-2 * CS0 * TBUOY
    check("case 2 seed: b(0) = k eps c_s0 t_buoy, and a grows more than the velocity seed's in 1 t_buoy",
          f"b(0) {bf[0]:.6f} vs {bexp:.6f}; a(1)/a(0) {af[1] / af[0]:.3f} vs {av[0] / 1e-2:.3f}",
          abs(bf[0] / bexp - 1.0) < 1e-9 and af[1] / af[0] > av[0] / 1e-2)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("eigen", "table", "ivp", "seedfile", "selftest", "fit"):
        p = sub.add_parser(name)
        p.add_argument("--nwave", type=float, default=1.0)
        p.add_argument("--kappa", type=float, default=1e-3)
        p.add_argument("--taufac", type=float, default=1.0)
        p.add_argument("--conduction", choices=("aniso", "iso"), default="aniso")
        p.add_argument("--hold", action="store_true")
        p.add_argument("--zwall", type=float, default=0.0, help="the frozen layer's top (code units)")
        p.add_argument("--nu", type=float, default=0.0, help="kinematic viscosity (a damping model)")
        p.add_argument("--kiso", type=float, default=0.0, help="isotropic diffusivity added everywhere")
        p.add_argument("--n", type=int, default=200, help="grid cells over the layer")
        if name == "ivp":
            p.add_argument("--seed", default="velocity", help="velocity | full | eigen | a seed file")
            p.add_argument("--amp", type=float, default=1e-2)
            p.add_argument("--tend", type=float, default=3.0)
            p.add_argument("--dt", type=float, default=0.01)
            p.add_argument("--out", default=None)
        if name == "fit":
            p.add_argument("--target", type=float, required=True, help="the E_kin rate 2 sigma t_buoy to match")
            p.add_argument("--param", choices=("nu", "kiso"), default="nu")
        if name == "seedfile":
            p.add_argument("--out", required=True)
            p.add_argument("--amp", type=float, default=1e-3)
            p.add_argument("--deg", type=int, default=14)
    args = ap.parse_args()
    if args.cmd == "selftest":
        res = selftest(min(args.n, 120) if args.n == 200 else args.n)
        sys.exit(0 if all(ok for *_, ok in res) else 1)
    {"eigen": cmd_eigen, "table": cmd_table, "ivp": cmd_ivp, "seedfile": cmd_seedfile, "fit": cmd_fit}[args.cmd](args)


if __name__ == "__main__":
    main()
