#!/usr/bin/env python3
"""Example-based regression tests of the diffusion, hydro and MHD examples at small N (tests.md §1-3).

usage: test_examples.py LMP EXAMPLES_DIR
Runs the slab (both orientations), ring (N = 32, 64) and pulse (N = 16, 32) examples with LESPH +
reconstruction (and the slab without), parses their RESULT lines and checks: L1 below thresholds
measured on this code (margins ~10 %, stated next to each), convergence (L1 at 2N clearly below
L1 at N), perpendicular leak reduced by reconstruction, and energy conservation to round-off.
Then the Sod shock tube (nx = 32, 64) and the SPMHD examples at their smallest sizes (~25 s on one
core): the Alfven wave (aligned nx = 16, 32 and rotated nx = 16: L1 of B_perp, convergence, energy
drift), the field loop on the lattice (exact transport without cleaning; what cleaning costs) and
the Orszag-Tang vortex to t = 0.5 (the divergence error, lower with cleaning). Then the MTI at
nx 8 (LESPH + recon against SPH, ~1 min), last the thermal mode with hydro + conduction (decay rate
against its dispersion relation, three methods, ~5 s).
"""
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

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
    print(f"{inp} {vars}: " + " ".join(f"{k}={res[k]}" for k in ("L1", "drift", "steps", "energy_drift", "time",
                                                                  "Emag_ratio", "divb_mean") if k in res))
    return {k: (number(v) if k not in ("test", "tag") else v) for k, v in res.items()}


def number(v):
    try:
        return float(v)
    except ValueError:    # words (the Alfven wave's geom=aligned)
        return v


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def mhd(lmp, ex):
    """SPMHD (pair_style hypdiff/hydro mhd yes) at the examples' smallest sizes, their defaults
    otherwise (LESPH, recon no, clean yes, resist_alpha 1 cross, 64 neighbours)."""
    t0 = time.monotonic()
    # Alfven wave, one period: L1 of B_perp against the exact (translated) wave, from the dump
    alfven = os.path.join(ex, "alfven")
    sys.path.insert(0, alfven)
    from alfven_error import analyse
    aw = {}
    for geom, nx in (("aligned", 16), ("aligned", 32), ("rotated", 16)):
        out = tempfile.mkdtemp(prefix="hypdiff_alfven_")
        r = run(lmp, alfven, "in.alfven", geom=geom, nx=nx, out=out)
        a = analyse(os.path.join(out, r["tag"] + ".dump"))
        print(f"alfven {geom} nx={nx}: L1_Bperp {a['L1_Bperp']:.4g} amp_ratio {a['amp_ratio']:.4f} "
              f"phase_lag {a['phase_lag']:+.4f} (t = {a['time']:.4f})")
        aw[geom, nx] = (r, a)
    # measured 1.568e-2 / 4.444e-3 (aligned nx = 16 / 32), 1.513e-2 (rotated nx = 16)
    check(aw["aligned", 16][1]["L1_Bperp"] < 0.0172,
          f"alfven aligned nx=16 L1_Bperp {aw['aligned', 16][1]['L1_Bperp']:.4g} < 0.0172")
    check(aw["aligned", 32][1]["L1_Bperp"] < 0.0049,
          f"alfven aligned nx=32 L1_Bperp {aw['aligned', 32][1]['L1_Bperp']:.4g} < 0.0049")
    check(aw["aligned", 32][1]["L1_Bperp"] < 0.4 * aw["aligned", 16][1]["L1_Bperp"],
          f"alfven converges: L1(32) {aw['aligned', 32][1]['L1_Bperp']:.4g} < 0.4 L1(16) (measured 0.28 L1(16))")
    check(aw["rotated", 16][1]["L1_Bperp"] < 0.0167,
          f"alfven rotated nx=16 L1_Bperp {aw['rotated', 16][1]['L1_Bperp']:.4g} < 0.0167")
    # measured 8.2e-5, 1.9e-5, 8.0e-5 (positive, ~dt^2: KDK with the adaptive step)
    for (geom, nx), lim in ((("aligned", 16), 1e-4), (("aligned", 32), 2.5e-5), (("rotated", 16), 1e-4)):
        dr = aw[geom, nx][0]["energy_drift"]
        check(abs(dr) < lim, f"alfven {geom} nx={nx}: energy drift {dr:.2e} below {lim:.1e}")
    # field loop on the lattice (n = 16: 32 x 16 x 4), one crossing: the uniform flow moves the
    # lattice rigidly, so without cleaning the field is carried exactly
    loop = os.path.join(ex, "field_loop")
    fno = run(lmp, loop, "in.field_loop", n=16, clean="no", tmid=1, tend=1)
    fyes = run(lmp, loop, "in.field_loop", n=16, clean="yes", tmid=1, tend=1)
    # measured 0.999997 (clean no), 0.979368 (clean yes: it removes the initial div B of the
    # discretised loop, mean h|div B|/|B| 4.95e-2 -> 1.00e-2, at the cost of 2 % of E_mag)
    check(fno["Emag_ratio"] > 0.9999, f"field loop, clean no: E_mag/E_mag(0) {fno['Emag_ratio']:.6f} > 0.9999 after one crossing")
    check(fyes["Emag_ratio"] > 0.975, f"field loop, clean yes: E_mag/E_mag(0) {fyes['Emag_ratio']:.6f} > 0.975 after one crossing")
    check(fyes["divb_mean"] < 0.011, f"field loop, clean yes: mean h|div B|/|B| {fyes['divb_mean']:.3e} < 0.011")
    check(fyes["divb_mean"] < 0.3 * fno["divb_mean"],
          f"field loop: cleaning cuts div B: {fyes['divb_mean']:.3e} < 0.3 x {fno['divb_mean']:.3e} (clean no)")
    # Orszag-Tang vortex, n = 16 (16 x 16 x 4), to t = 0.5 (the first RESULT line, at tmap)
    ot = os.path.join(ex, "orszag_tang")
    oyes = run(lmp, ot, "in.orszag_tang", n=16, clean="yes", tmap=0.5, tend=0.5)
    ono = run(lmp, ot, "in.orszag_tang", n=16, clean="no", tmap=0.5, tend=0.5)
    for r in (oyes, ono):
        check(r["time"] >= 0.5, f"{r['tag']}: reached t = {r['time']:.4g} >= 0.5")
    # measured 1.041e-1 (clean yes), 1.344e-1 (clean no)
    check(oyes["divb_mean"] < 0.115, f"orszag-tang n=16, clean yes: mean h|div B|/|B| {oyes['divb_mean']:.3e} < 0.115")
    check(ono["divb_mean"] < 0.148, f"orszag-tang n=16, clean no: mean h|div B|/|B| {ono['divb_mean']:.3e} < 0.148")
    check(oyes["divb_mean"] < ono["divb_mean"],
          f"orszag-tang n=16: cleaning lowers div B: {oyes['divb_mean']:.3e} < {ono['divb_mean']:.3e} (measured ratio 0.77)")
    print(f"MHD checks: {time.monotonic() - t0:.1f} s")


def mti(lmp, ex):
    """The MTI at its smallest size (nx 8: 2304 particles, 128 neighbours, to 0.6 t_buoy, ~20 s each):
    LESPH + recon keeps the seed and turns the field towards vertical; SPH (with or without recon)
    loses half the seed's energy and leaves the field horizontal (examples/mti/README.md)."""
    t0 = time.monotonic()
    folder = os.path.join(ex, "mti")
    sys.path.insert(0, folder)
    from fit_growth import load
    res = {}
    for gradient, recon in (("lesph", "yes"), ("sph", "no"), ("sph", "yes")):
        out = tempfile.mkdtemp(prefix="hypdiff_mti_")
        extra = {"restart": 200} if gradient == "lesph" else {}
        r = run(lmp, folder, "in.mti", tend=0.6, gradient=gradient, recon=recon, out=out, tag="t", **extra)
        if extra:
            # a long run continues from its restart (step 200 of ~350) to the same state, to the
            # h solve's tolerance (htol 1e-6: h is not in the restart, its Newton start differs)
            rr = run(lmp, folder, "in.mti", tend=0.6, gradient=gradient, recon=recon, out=out, tag="t", resume="a")
            for k in ("ekin_band", "bz2", "dTband"):
                check(abs(rr[k] - r[k]) <= 1e-3 * abs(r[k]),
                      f"mti nx=8 resumed from its restart: {k} {rr[k]:.5g} vs {r[k]:.5g} (1e-3)")
            check(rr["steps"] == r["steps"], f"mti nx=8 resumed: {rr['steps']:.0f} steps as the run's {r['steps']:.0f}")
        d = load(os.path.join(out, "t.hist"))
        res[gradient + recon] = (d[-1, 2] / d[0, 2], d[-1, 4])
        print(f"mti nx=8 {gradient} recon {recon}: E_kin(0.6 t_b)/E_kin(0) {res[gradient + recon][0]:.3f}, "
              f"<B_z^2/B^2> {res[gradient + recon][1]:.4f}")
    (el, bl), (es, bs), (esr, bsr) = res["lesphyes"], res["sphno"], res["sphyes"]
    # The mean rate of E_kin(band) over the run, ln(E(0.6)/E(0))/0.6 t_buoy, held in bands around the
    # measured values (a least-squares rate is meaningless at this size: the particle sum is mostly
    # glass noise, and the seed is not the growing mode; the linear test below compares with the
    # exact solution instead). Measured with vdiss kappa (the default since issue 21): LESPH + recon
    # -0.41 (ratio 0.78, <B_z^2/B^2> 0.060), SPH -1.73 (0.35, 0.0015), SPH + recon -1.85 (0.33,
    # 0.0018). With vdiss min (sessions 1-9) they were +0.26, -0.97, -0.99: the isotropic Eq. 11 term
    # erased the band's contrast (0.24 left after 5 t_buoy at nx 8, 0.83 with kappa) and the layer's
    # adjustment to it fed E_kin. The ordering is the paper's: SPH's dissipation damps the seed.
    tspan = 0.6
    rl, rs, rsr = (math.log(e) / tspan for e in (el, es, esr))
    check(-0.7 < rl < -0.1, f"mti nx=8 LESPH + recon: mean E_kin rate {rl:+.3f}/t_buoy in (-0.7, -0.1)")
    check(bl > 0.045, f"mti nx=8 LESPH + recon turns the field: <B_z^2/B^2> {bl:.4f} > 0.045")
    for name, r, b in (("SPH", rs, bs), ("SPH + recon", rsr, bsr)):
        check(-2.2 < r < -1.3, f"mti nx=8 {name} damps the seed: mean E_kin rate {r:+.3f}/t_buoy in (-2.2, -1.3)")
        check(r < rl - 0.8, f"mti nx=8 {name} damps the seed faster than LESPH + recon: {r:+.3f} < {rl:+.3f} - 0.8")
        check(b < 0.2 * bl, f"mti nx=8 {name}: <B_z^2/B^2> {b:.4f} < 0.2 x LESPH's {bl:.4f}")
    print(f"MTI checks: {time.monotonic() - t0:.1f} s")


def mti_linear(lmp, ex):
    """The MTI linear test at its smallest size (nx 8, to 0.3 t_buoy, ~10 s each): the layer's growing
    eigenmode as the seed (in.mti -var seed eigen), the run's projected amplitudes a (v_z) and b (B_z)
    against the exact linear evolution of the same initial state (tools/mti/mti_eigen.py via
    examples/mti/linear_test.py). At 8 particles per wavelength the scheme damps the mode far faster
    than it grows, so what is held is the comparison, not a rate: the seed is the exact state, and the
    ratios run/exact at 0.2 t_buoy in bands around the measured values, with SPH below LESPH + recon."""
    t0 = time.monotonic()
    folder = os.path.join(ex, "mti")
    sys.path.insert(0, folder)
    from fit_growth import load
    import linear_test
    te, ae, be, _, _ = linear_test.exact("eigen", 1e-3, "aniso", False, 0.35, 120,
                                         os.path.join(folder, "eigen", "mode_nw1_kappa1e-3.lmp"))
    ratio = {}
    for gradient, recon in (("lesph", "yes"), ("sph", "no")):
        out = tempfile.mkdtemp(prefix="hypdiff_mtilin_")
        run(lmp, folder, "in.mti", tend=0.3, gradient=gradient, recon=recon, seed="eigen", eps=1e-3, every=5,
            out=out, tag="t")
        d = load(os.path.join(out, "t.hist"))
        name = f"{gradient} recon {recon}"
        # the seed is the exact initial state up to the glass (measured 3e-4 for a, b)
        for col, ex_, q in ((8, ae, "a"), (9, be, "b")):
            check(abs(d[0, col] / ex_[0] - 1.0) < 2e-3,
                  f"mti linear nx=8 {name}: {q}(0) {d[0, col]:.5e} = exact {ex_[0]:.5e} to 2e-3")
        i = int(abs(d[:, 0] - 0.2).argmin())
        ratio[gradient] = (d[i, 8] / float(np.interp(d[i, 0], te, ae)), d[i, 9] / float(np.interp(d[i, 0], te, be)))
        print(f"mti linear nx=8 {name}: at {d[i, 0]:.3f} t_buoy a/exact {ratio[gradient][0]:.3f}, "
              f"b/exact {ratio[gradient][1]:.3f}")
    (al, bl), (as_, bs) = ratio["lesph"], ratio["sph"]
    # measured: LESPH + recon a 0.70, b 0.93; SPH a 0.17, b 0.86 (at 0.2 t_buoy; vdiss min: 0.65 /
    # 0.93 and 0.10 / 0.86)
    check(0.55 < al < 0.85, f"mti linear nx=8 LESPH + recon: a/exact {al:.3f} in (0.55, 0.85) at 0.2 t_buoy")
    check(0.88 < bl < 0.96, f"mti linear nx=8 LESPH + recon: b/exact {bl:.3f} in (0.88, 0.96) at 0.2 t_buoy")
    check(as_ < 0.5 * al and bs < bl, f"mti linear nx=8: SPH keeps less of the mode than LESPH + recon "
          f"(a/exact {as_:.3f} < 0.5 x {al:.3f}, b/exact {bs:.3f} < {bl:.3f})")
    print(f"MTI linear checks: {time.monotonic() - t0:.1f} s")


def shear_restoring(lmp, ex):
    """A shear wave v_z = 1e-3 c_s sin(2 pi x/L) in a uniform periodic box at rest (examples/noise, 16
    particles per wavelength, 64 neighbours, ~10 s each; exact inviscid solution: no change). Plain SPH
    with the viscosity off does not keep it: its projected amplitude changes sign within ~4.5 t_cross
    and reaches about -0.5 by 7.5 (the sheared particle arrangement pushes back: the restoring force
    that stops SPH's MTI mode, examples/mti/README.md), while LESPH + recon with the default viscosity
    keeps 0.95 of it (tools/report/dissipation_budget.py has the full table)."""
    t0 = time.monotonic()
    folder = os.path.join(ex, "noise")
    amp = {}
    for name, kw in (("sph", dict(gradient="sph", recon="no", alpha=0, beta=0)),
                     ("lesph_recon", dict(gradient="lesph", recon="yes"))):
        out = tempfile.mkdtemp(prefix="hypdiff_shear_")
        # in.noise's RESULT line is not key=value throughout: run it here, not through run()
        cmd = [lmp, "-in", "in.noise", "-log", "none", "-echo", "none", "-screen", "none"]
        for k, v in dict(nngb=64, seed=1e-3, tend=7.5, out=out, tag="t", **kw).items():
            cmd += ["-var", k, str(v)]
        p = subprocess.run(cmd, cwd=folder, capture_output=True, text=True)
        if p.returncode != 0 or not os.path.exists(os.path.join(out, "t.txt")):
            print(p.stdout[-3000:], p.stderr[-3000:])
            raise SystemExit(f"FAIL: in.noise shear wave {name} did not finish")
        d = np.loadtxt(os.path.join(out, "t.txt"), ndmin=2)
        print(f"in.noise shear wave {name}: a(t_end)/a0 {d[-1, 10] / 1e-3:+.4f} at t = {d[-1, 0]:.3f} t_cross")
        amp[name] = (d[-1, 10] / 1e-3, d[:, 10].min() / 1e-3)
    # measured: SPH (no viscosity) a(7.5)/a0 -0.475; LESPH + recon 0.953, never below 0.952
    check(amp["sph"][0] < -0.25, f"shear wave, SPH without viscosity: a(7.5 t_cross)/a0 {amp['sph'][0]:+.3f} < -0.25 "
          "(the mode reverses: a restoring force, not damping)")
    check(amp["lesph_recon"][1] > 0.9, f"shear wave, LESPH + recon: a/a0 stays above 0.9 (min {amp['lesph_recon'][1]:.3f})")
    print(f"shear wave checks: {time.monotonic() - t0:.1f} s")


def thermal_mode(lmp, ex):
    """The linear thermal (entropy) mode with hydro + conduction (examples/thermal_mode, issue 12 §2) at
    nlambda 64 (4096 particles), D/(h c_s) = 10, 0.3 e-folds, one run per method (~5 s in all): the
    fitted entropy rate against the run's own closure's exact rate (tools/thermal/thermal_mode.py)."""
    t0 = time.monotonic()
    folder = os.path.join(ex, "thermal_mode")
    sys.path.insert(0, folder)
    from fit_mode import analyse
    # measured: parabolic -0.0014, rkl2 (5 stages) -0.0084, hyperbolic speed sound 1 +0.0087, the same
    # with pairs fused (the channel in the hydro's pair loop, issue 22) +0.0123
    for method, tol, fextra in (("parabolic", 0.01, ""), ("rkl2", 0.025, ""), ("hyperbolic", 0.025, ""),
                                ("hyperbolic", 0.025, "pairs fused")):
        out = tempfile.mkdtemp(prefix="hypdiff_tm_")
        extra = {"fextra": fextra} if fextra else {}
        r = run(lmp, folder, "in.thermal_mode", Dhat=10, nlambda=64, method=method, efolds=0.3, out=out, tag="t", **extra)
        if fextra:
            method += " " + fextra
        fit, _ = analyse(os.path.join(out, "t.amp"))
        check(abs(fit["err_own"]) < tol, f"thermal mode D=10 {method}: entropy rate {fit['sigma_fit']:.5g} vs exact "
              f"{fit['sigma_own']:.5g} (error {fit['err_own']:+.4f}, |.| < {tol})")
        check(abs(r["energy_drift"]) < 1e-6, f"thermal mode D=10 {method}: energy drift {r['energy_drift']:.2e} below 1e-6")
    print(f"thermal mode checks: {time.monotonic() - t0:.1f} s")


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
    mhd(lmp, ex)
    mti(lmp, ex)
    mti_linear(lmp, ex)
    shear_restoring(lmp, ex)
    thermal_mode(lmp, ex)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
