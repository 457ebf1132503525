#!/usr/bin/env python3
"""Write unittest/data/telegraph_reference.txt: values of the exact hyperbolic (telegraph) step,
slab and ring solutions computed by the project's pure-python reference,
shared/reference/telegraph_exact.py (imported by path), for unittest/test_exact.cpp.

Usage:  python3 tools/make_telegraph_reference.py [--reference PATH] [--out PATH]
(defaults: ../shared/reference/telegraph_exact.py beside the checkout, unittest/data/telegraph_reference.txt next to
this script's tools/ folder). Takes ~1 minute (the reference uses 2000-interval Simpson sums).

Points are chosen near, never on, the fronts x = +-vt (where the solution jumps) and at
lambda t = t/(2 tau) up to 500 (the reference's unscaled Bessel series overflows near 700).
"""
import argparse
import importlib.util
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_REF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "reference", "telegraph_exact.py")
DEFAULT_OUT = os.path.join(HERE, "..", "unittest", "data", "telegraph_reference.txt")


def load(path):
    spec = importlib.util.spec_from_file_location("telegraph_exact", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", default=DEFAULT_REF)
    ap.add_argument("--out", default=DEFAULT_OUT)
    args = ap.parse_args()
    te = load(args.reference)
    rows = []

    # step response S(x,t), kappa = tau = 1 (v = 1) at several t, incl. just inside/outside fronts
    for t in (0.1, 0.5, 1.0, 2.0, 5.0):
        vt = t
        for x in (0.0, 0.05 * vt, 0.3 * vt, -0.5 * vt, 0.9 * vt, vt - 1e-3, -(vt - 1e-3),
                  vt + 1e-3, -(vt + 1e-3)):
            rows.append(("step", x, t, 1.0, 1.0, te.step_response(x, t, 1.0, 1.0)))
    # larger lambda t (nearly parabolic): kappa = 1, t = 1, tau = 0.01 / 0.001 (lambda t = 50 / 500)
    for tau in (0.01, 0.001):
        for x in (0.05, 0.3, 0.8, -1.5, 2.5, 4.0):
            rows.append(("step", x, 1.0, 1.0, tau, te.step_response(x, 1.0, 1.0, tau)))

    # slab (tests.md §1): uL = 2, uR = 1, kappa = tau = 1, t = 0.5 and 1
    for t in (0.5, 1.0):
        for x in (-1.2, -(t + 1e-4), -(t - 1e-4), -0.6 * t, -0.1, 0.0, 0.1, 0.25 * t, 0.7 * t,
                  t - 1e-4, t + 1e-4, 1.3):
            rows.append(("slab", x, t, 1.0, 1.0, 2.0, 1.0, te.slab(x, t, 1.0, 1.0, 2.0, 1.0)))

    # ring (tests.md §2): kappa = 0.01, t = 10, tau = 0.1 and 1 (the "10 tau" run, front at arc vt = 1)
    pts = [(0.6, 0.0), (0.6, 0.1), (0.6, 0.25), (0.6, 0.3), (0.6, -0.45), (0.6, 0.8), (0.6, 1.5),
           (0.6, 1.9), (0.6, 1.98), (0.6, 2.3), (0.55, 0.2), (0.55, -1.0), (0.65, 0.5),
           (0.65, -2.0), (0.69, 1.0), (0.45, 0.1), (0.75, 0.0)]
    for tau in (0.1, 1.0):
        for r, phi in pts:
            rows.append(("ring_hyp", r, phi, 10.0, 0.01, tau,
                         te.ring_hyperbolic(r, phi, 10.0, 0.01, tau)))
    for r, phi in pts:
        rows.append(("ring_par", r, phi, 10.0, 0.01, te.ring_parabolic(r, phi, 10.0, 0.01)))

    with open(args.out, "w") as f:
        f.write("# Reference values from shared/reference/telegraph_exact.py, written by\n"
                "# tools/make_telegraph_reference.py; read by unittest/test_exact.cpp.\n"
                "# Columns by kind (ring: phi0 = 0, dphi = pi/12, r1 = 0.5, r2 = 0.7, u_bg = 10, u_hot = 12):\n"
                "#   step     x t kappa tau S\n"
                "#   slab     x t kappa tau uL uR u\n"
                "#   ring_hyp r phi t kappa tau u\n"
                "#   ring_par r phi t kappa u\n")
        for row in rows:
            f.write(row[0] + " " + " ".join("%.17g" % v for v in row[1:]) + "\n")
    print("wrote %d rows to %s" % (len(rows), os.path.normpath(args.out)))


if __name__ == "__main__":
    main()
