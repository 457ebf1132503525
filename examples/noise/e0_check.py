#!/usr/bin/env python3
"""E0 error of the pair gradient on a particle set (issue 10 §1, hypothesis a).

Reads a LAMMPS dump (columns id x y z d_h d_rho fx fy fz, mass 1, cubic periodic box) written at
t = 0 of a gas at rest (in.noise with -var dump0 1), and evaluates for every particle
    E0_i = sum_j V_j gbar_ij,   V_j = m_j / rho_j,
for the pair gradients
    sph        gbar = (w_i + w_j) r_ij
    lesph      gbar = (w_i C_i + w_j C_j) r_ij              (the package's)
    lesph_mean gbar = (C_i + C_j)/2 (w_i + w_j) r_ij         (the alternative of hypothesis e)
    lesph_rad  gbar = rhat rhat . (w_i C_i + w_j C_j) r_ij   (the central part of lesph)
with w = W'(r, h)/(2 r) of the Wendland C4 kernel, support H = 2h, and C_i from the dump's h and rho.
In a uniform gas at rest the pressure acceleration is a_i = -sum_j m_j (P_i+P_j)/(rho_i rho_j) gbar_ij
~ -2 P E0_i: the script also compares the dump's force with that (checks the reconstruction).
Prints rms |E0| (in units of 1/h) for each.
  python3 e0_check.py out/noise_lesph_reconyes_n64_t0.dump [P]
"""
import sys
import numpy as np
from scipy.spatial import cKDTree

SIGMA = 495.0 / (32.0 * np.pi)   # Wendland C4, 3D, support H


def dwdr(r, H):
    q = r / H
    t = np.clip(1.0 - q, 0.0, None)
    return SIGMA / H**4 * (-56.0 / 3.0) * q * t**5 * (1.0 + 5.0 * q)


def read_dump(path):
    with open(path) as f:
        lines = f.readlines()
    i = lines.index(next(l for l in lines if l.startswith("ITEM: BOX BOUNDS")))
    lo, hi = map(float, lines[i + 1].split()[:2])
    j = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS")))
    cols = lines[j].split()[2:]
    data = np.array([l.split() for l in lines[j + 1:]], dtype=float)
    d = {c: data[:, k] for k, c in enumerate(cols)}
    return d, hi - lo


def main():
    d, L = read_dump(sys.argv[1])
    P = float(sys.argv[2]) if len(sys.argv) > 2 else 0.6   # (gamma-1) rho u = 2/3 * 0.9
    x = np.stack([d["x"], d["y"], d["z"]], 1) % L
    h, rho = d["d_h"], d["d_rho"]
    n = len(x)
    V = 1.0 / rho
    H = 2.0 * h
    tree = cKDTree(x, boxsize=L)
    pairs = tree.query_pairs(H.max() * 1.0001, output_type="ndarray")
    I = np.concatenate([pairs[:, 0], pairs[:, 1]])
    J = np.concatenate([pairs[:, 1], pairs[:, 0]])
    rij = x[I] - x[J]
    rij -= L * np.round(rij / L)
    r = np.linalg.norm(rij, axis=1)
    wi = 0.5 * dwdr(r, H[I]) / r
    wj = 0.5 * dwdr(r, H[J]) / r
    # C_i^-1 = - sum_j V_j (W'(h_i)/r) r r^T  (W'/r = 2 w_i)
    outer = rij[:, :, None] * rij[:, None, :]
    Cinv = np.zeros((n, 3, 3))
    np.add.at(Cinv, I, -(V[J] * 2.0 * wi)[:, None, None] * outer)
    C = np.linalg.inv(Cinv)
    CI, CJ = C[I], C[J]
    Cir = np.einsum("kab,kb->ka", CI, rij)
    Cjr = np.einsum("kab,kb->ka", CJ, rij)
    g = {
        "sph": (wi + wj)[:, None] * rij,
        "lesph": wi[:, None] * Cir + wj[:, None] * Cjr,
        "lesph_mean": 0.5 * (wi + wj)[:, None] * (Cir + Cjr),
    }
    rhat = rij / r[:, None]
    g["lesph_rad"] = np.sum(rhat * g["lesph"], 1)[:, None] * rhat
    hm = h.mean()
    print(f"n={n} L={L} mean h={hm:.4f} std h/h={h.std()/hm:.3e} std rho={rho.std():.3e} "
          f"rms |C - I| (Frobenius)={np.sqrt(np.mean(np.sum((C - np.eye(3))**2, axis=(1, 2)))):.3e}")
    cs2 = P   # isothermal c^2 = P/rho = (gamma-1) u
    for name, gb in g.items():
        E0 = np.zeros((n, 3))
        np.add.at(E0, I, V[J][:, None] * gb)
        A = np.zeros((n, 3))   # the pressure acceleration of this gradient: -c^2 sum_j m_j (1/rho_i + 1/rho_j) gbar
        np.add.at(A, I, -cs2 * (1.0 / rho[I] + 1.0 / rho[J])[:, None] * gb)
        print(f"  {name:11s} rms|E0| h = {np.sqrt(np.mean(np.sum(E0**2, 1))) * hm:.4e}   "
              f"rms|a| h/c^2 = {np.sqrt(np.mean(np.sum(A**2, 1))) * hm / cs2:.4e}")
    if "fx" in d:
        f = np.stack([d["fx"], d["fy"], d["fz"]], 1)
        print(f"  dump: rms|a| h/c^2 = {np.sqrt(np.mean(np.sum(f**2, 1))) * hm / P:.4e}  (the run's own force)")
        for name in ("sph", "lesph"):
            E0 = np.zeros((n, 3))
            Pi = P * rho   # P = (gamma-1) rho u with the given (gamma-1) u at rho = 1
            m = ((Pi[I] + Pi[J]) / (rho[I] * rho[J]))[:, None]
            np.add.at(E0, I, -m * g[name])
            err = np.sqrt(np.mean(np.sum((E0 - f)**2, 1)) / np.mean(np.sum(f**2, 1)))
            print(f"  reconstructed force with {name:5s}: relative rms difference to the dump {err:.3e}")


if __name__ == "__main__":
    main()
