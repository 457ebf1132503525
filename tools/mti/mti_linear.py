#!/usr/bin/env python3
"""Linear growth rate of the magneto-thermal instability for the set-up of examples/mti.

Local Boussinesq analysis (Balbus 2000; Quataert 2008, weak-field limit) of a mode
exp(sigma t + i k_x x + i k_z z) in a layer with gravity g, b-hat = x-hat, conduction of u along
b-hat with diffusivity kappa (the package's flux F = -rho kappa b (b.grad u), so the conductivity
is K = rho c_v kappa and the isobaric relaxation rate omega_c = kappa k_x^2 / gamma):

  heat    (sigma + omega_c) theta = -v_z [A + (omega_c/sigma) dlnT/dz],  theta = dT/T,
          A = dlnT/dz + g (gamma-1)/(gamma T)      (g A = N^2, the Brunt-Vaisala frequency^2;
          the second bracket term is conduction along the perturbed field line,
          db_z = i k_x v_z / sigma from the induction equation)
  motion  sigma v_z = (k_x^2/k^2) g theta          (isobaric: drho/rho = -theta)

  =>  sigma^3 + omega_c sigma^2 + f N^2 sigma + f g omega_c dlnT/dz = 0,   f = k_x^2/k^2.

omega_c -> infinity gives Balbus' sigma^2 = -f g dlnT/dz, i.e. sigma = sqrt(f)/t_buoy with
t_buoy = |g dlnT/dz|^(-1/2) (sqrt(3) for T0 = g = H = 1). The band's vertical extent L sets
k_z ~ pi/L (the mode vanishes at its edges); this is an estimate, not an eigenmode of the layer.

  /usr/bin/python3 tools/mti/mti_linear.py [--nwave 1] [--kappa 1e-3] [--L 0.1] [--kz-waves 0.5]
"""
import argparse
import math

import numpy as np


def growth_rate(kx, kz, kappa, g=1.0, T=1.0, dlnT_dz=-1.0 / 3.0, gamma=5.0 / 3.0):
    """Largest real part of the roots of the cubic above (1/time)."""
    A = dlnT_dz + g * (gamma - 1.0) / (gamma * T)
    wc = kappa * kx * kx / gamma
    f = kx * kx / (kx * kx + kz * kz)
    roots = np.roots([1.0, wc, f * g * A, f * g * wc * dlnT_dz])
    return max(r.real for r in roots)


def self_check():
    # fast conduction: Balbus
    s = growth_rate(4 * math.pi / 0.1, 0.0, 1e3)
    assert abs(s - math.sqrt(1.0 / 3.0)) < 1e-3 * math.sqrt(1.0 / 3.0), s
    # no conduction: a stable g-mode (N^2 > 0 here), no growth
    assert growth_rate(4 * math.pi / 0.1, math.pi / 0.1, 0.0) <= 1e-12
    # weak conduction: the slow real root of the cubic, sigma ~ g omega_c |dlnT/dz| / N^2 (the two
    # g-mode roots stay near +-i sqrt(f N^2)); here g |dlnT/dz| = 1/3, N^2 = -1/3 + 0.4 = 1/15
    kx = 4 * math.pi / 0.1
    kappa = 1e-9
    wc = kappa * kx * kx / (5.0 / 3.0)
    s = growth_rate(kx, math.pi / 0.1, kappa)
    assert abs(s / (wc * (1.0 / 3.0) / (1.0 / 15.0)) - 1.0) < 1e-3, s
    # growth falls monotonically with slower conduction
    a, b = growth_rate(20.0, 10.0, 1e-2), growth_rate(20.0, 10.0, 1e-3)
    assert a > b > 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--nwave", type=float, default=1.0, help="wavelengths per L (k_x = 2 pi nwave/L)")
    ap.add_argument("--kappa", type=float, default=1e-3)
    ap.add_argument("--L", type=float, default=0.1)
    ap.add_argument("--kz-waves", type=float, default=0.5,
                    help="vertical wavelengths across the band (0.5: k_z = pi/L)")
    args = ap.parse_args()
    self_check()
    tb = math.sqrt(3.0)
    kx = 2 * math.pi * args.nwave / args.L
    kz = 2 * math.pi * args.kz_waves / args.L
    s = growth_rate(kx, kz, args.kappa)
    wc = args.kappa * kx * kx / (5.0 / 3.0)
    print(f"MTI_LINEAR nwave={args.nwave} kappa={args.kappa} kz_waves={args.kz_waves} "
          f"omega_c*t_buoy={wc * tb:.3f} sigma*t_buoy={s * tb:.4f} "
          f"ekin_rate*t_buoy={2 * s * tb:.4f} (Balbus fast-conduction limit: sigma t_buoy = "
          f"{math.sqrt(kx * kx / (kx * kx + kz * kz)):.4f}, k_z = 0: 1)")


if __name__ == "__main__":
    main()
