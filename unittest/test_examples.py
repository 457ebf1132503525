#!/usr/bin/env python3
"""Example-based regression tests of the diffusion examples at small N (tests.md §1-3).

usage: test_examples.py LMP EXAMPLES_DIR
Runs the slab (both orientations), ring (N = 32, 64) and pulse (N = 16, 32) examples with LESPH +
reconstruction (and the slab without), parses their RESULT lines and checks: L1 below thresholds
measured on this code (margins ~10 %, stated next to each), convergence (L1 at 2N clearly below
L1 at N), perpendicular leak reduced by reconstruction, and energy conservation to round-off.
"""
import os
import subprocess
import sys
import tempfile

failures = []


def run(lmp, folder, inp, **vars):
    out = tempfile.mkdtemp(prefix="hypdiff_ex_")
    cmd = [lmp, "-in", inp, "-log", "none", "-echo", "none"]
    if "out" not in vars:
        cmd += ["-var", "out", out]
    for k, v in vars.items():
        cmd += ["-var", k, str(v)]
    p = subprocess.run(cmd, cwd=folder, capture_output=True, text=True)
    line = next((l for l in p.stdout.splitlines() if l.startswith("RESULT ")), None)
    if p.returncode != 0 or line is None:
        print(p.stdout[-3000:], p.stderr[-3000:])
        raise SystemExit(f"FAIL: {inp} {vars} did not finish")
    res = dict(kv.split("=", 1) for kv in line.split()[1:])
    print(f"{inp} {vars}: " + " ".join(f"{k}={res[k]}" for k in ("L1", "drift", "steps", "energy_drift") if k in res))
    return {k: (float(v) if k not in ("test", "tag") else v) for k, v in res.items()}


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def main():
    lmp, ex = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    slab = os.path.join(ex, "slab")
    par = run(lmp, slab, "in.slab", orient="par")
    perp = run(lmp, slab, "in.slab", orient="perp")
    perp_norecon = run(lmp, slab, "in.slab", orient="perp", recon="no")
    # measured 1.43e-2 (prototype-findings §3.1: 1.46e-2)
    check(par["L1"] < 0.016, f"slab parallel L1 {par['L1']:.4g} < 0.016")
    # measured 1.63e-2 with recon, 3.12e-2 without (prototype: 1.61e-2 / 3.09e-2)
    check(perp["L1"] < 0.018, f"slab perpendicular L1 {perp['L1']:.4g} < 0.018 (u kept)")
    check(perp["L1"] < 0.7 * perp_norecon["L1"],
          f"reconstruction cuts the perpendicular leak: {perp['L1']:.4g} < 0.7 x {perp_norecon['L1']:.4g}")
    ring = os.path.join(ex, "ring")
    r32 = run(lmp, ring, "in.ring", N=32)
    r64 = run(lmp, ring, "in.ring", N=64)
    # measured 3.79e-2 at N = 32 (prototype 3.76e-2)
    check(r32["L1"] < 0.042, f"ring N=32 L1 {r32['L1']:.4g} < 0.042")
    check(r64["L1"] < 0.8 * r32["L1"], f"ring converges: L1(64) {r64['L1']:.4g} < 0.8 L1(32)")
    check(r64["umin"] > 10.0 - 1e-3, f"ring: no undershoot below 10 - 1e-3 (min {r64['umin']:.6f})")
    pulse = os.path.join(ex, "pulse")
    p16 = run(lmp, pulse, "in.pulse", N=16)
    p32 = run(lmp, pulse, "in.pulse", N=32)
    # measured 1.22e-2 at N = 16 (prototype 1.23e-2)
    check(p16["L1"] < 0.0135, f"pulse N=16 L1 {p16['L1']:.4g} < 0.0135")
    check(p32["L1"] < 0.5 * p16["L1"], f"pulse converges: L1(32) {p32['L1']:.4g} < 0.5 L1(16)")
    for r in (par, perp, perp_norecon, r32, r64, p16, p32):
        check(abs(r["drift"]) < 1e-13, f"{r['tag']}: energy drift {r['drift']:.2e} below 1e-13")
    # Sod shock tube (hydro, adaptive KDK): L1 of rho against the exact Riemann solution
    sod = os.path.join(ex, "sod")
    sys.path.insert(0, sod)
    from sod_compare import l1_errors, read_dump
    l1 = {}
    for nx in (32, 64):
        out = tempfile.mkdtemp(prefix="hypdiff_sod_")
        r = run(lmp, sod, "in.sod", nx=nx, recon="yes", out=out)
        with open(os.path.join(out, r["tag"] + ".time")) as f:
            t = float(f.read().split()[0])
        (lr, lv, lp), n = l1_errors(read_dump(os.path.join(out, r["tag"] + ".dump")), t)
        l1[nx] = lr
        print(f"sod nx={nx}: L1 rho {lr:.4g} v {lv:.4g} P {lp:.4g} (t = {t:.4f})")
        check(abs(r["energy_drift"]) < 1e-3, f"sod nx={nx}: energy drift {r['energy_drift']:.2e} below 1e-3 (KDK, adaptive step)")
        check(abs(r["momentum_x"] - r["momentum0"]) < 1e-14, f"sod nx={nx}: x momentum conserved to 1e-14")
    # measured 2.03e-2 / 1.31e-2 (LESPH + recon)
    check(l1[32] < 0.0225, f"sod nx=32 L1(rho) {l1[32]:.4g} < 0.0225")
    check(l1[64] < 0.75 * l1[32], f"sod converges: L1(64) {l1[64]:.4g} < 0.75 L1(32)")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
