#!/usr/bin/python3
"""The MTI with strong conduction, three ways (issue 12 §2): hyperbolic against explicit parabolic
and RKL2 where the parabolic step falls far below the hydro step.

  /usr/bin/python3 tools/report/mti_methods.py [--nx 8] [--kappa 0.6] [--tend 5] [--jobs 2]
                                               [--lmp build/lmp] [--out report/out_mti_methods]

examples/mti/in.mti (LESPH + recon, case 1, velocity seed) with kappa_par raised from the paper's
1e-3 to --kappa, so that the explicit parabolic step h^2/kappa is >= 10x below the hydro's Courant
step (at nx 8: kappa 0.6 gives ~11x). Each run is one core:

- hyperbolic, `speed sound 1` (tau_i = kappa/c_s,i^2: the paper's and ChaNGa's choice, the
  diffusion's signal speed is the sound speed and conduction never shortens the hydro step);
- hyperbolic, in.mti's default tau = kappa/(3 c_s0)^2 (signal speed 3 c_s0: the step is ~3x below
  the hydro's, the closure is closer to Fourier);
- explicit parabolic (`mode parabolic`: the Fourier closure, at its own step limit);
- RKL2 (`mode parabolic sts rkl2`: super-steps of the hydro's step);
the parabolic two with `alpha 1`, the same Eq. 11 dissipation as the hyperbolic runs (its speed is
min(sqrt(kappa/tau), c_s) = c_s for tau = 0 and for speed sound 1), so that only the closure and
the integrator differ; and explicit parabolic and hyperbolic without it (`alpha 0`, the parabolic
mode's default), which may stop (u < 0: the table says where).

The growth rate is the fit of ln E_kin(band) over [--t1, --t2] (examples/mti/fit_growth.py); its
error is against the local linear theory (tools/mti/mti_linear.py at this kappa: near Balbus'
fast-conduction rate) and against the explicit parabolic run (the same physics and resolution with
the Fourier closure, converged in time: the method's own error). Writes <out>/mti_methods.md and
mti_methods.png.
"""
import argparse
import math
import shutil
import os
import re
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MTI = os.path.join(REPO, "examples", "mti")
sys.path.insert(0, MTI)
sys.path.insert(0, os.path.join(REPO, "tools", "mti"))
from fit_growth import fit, load, plot_histories    # noqa: E402
from mti_linear import growth_rate        # noqa: E402
import numpy as np                        # noqa: E402
from mti_report import write_report       # noqa: E402  (tools/report, this script's folder)

METHODS = [  # label, tag, -var settings, may stop (a finding, not a failure of the report)
    ("hyperbolic, speed sound 1", "hyp_sound1", {"method": "hyperbolic", "speed": 1}, False),
    ("hyperbolic, tau = kappa/(3 c_s0)^2", "hyp_tau3", {"method": "hyperbolic"}, False),
    # the parabolic runs with the same Eq. 11 dissipation as the hyperbolic ones (alpha 1, speed
    # min(sqrt(kappa/tau), c_s) = c_s for tau = 0): only the closure and the integrator differ
    ("explicit parabolic, alpha 1", "parabolic", {"method": "parabolic", "alpha": 1}, False),
    ("parabolic RKL2, alpha 1", "rkl2", {"method": "rkl2", "alpha": 1}, False),
    # the hyperbolic run of the first row at about the explicit run's step (every step limit x
    # 1/12, the ratio of their steps at nx 8, kappa 0.6): against the first row it measures the
    # step's error, against the explicit run the closure's
    ("hyperbolic, speed sound 1, at the explicit step (step limits x 1/12)", "hyp_sound1_dtexpl",
     {"method": "hyperbolic", "speed": 1, "stepfac": 1.0 / 12.0}, False),
    # without the Eq. 11 dissipation (alpha 0: the parabolic mode's default)
    ("explicit parabolic, alpha 0", "parabolic_alpha0", {"method": "parabolic"}, True),
    ("hyperbolic, speed sound 1, alpha 0", "hyp_sound1_alpha0", {"method": "hyperbolic", "speed": 1, "alpha": 0}, True),
]


def from_log(out, tag):
    """steps, loop wall and loop CPU time (LAMMPS' loop time x its CPU use) of a finished run."""
    with open(os.path.join(out, tag + ".log")) as f:
        text = f.read()
    loop = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", text)
    pct = re.findall(r"([0-9.]+)% CPU use", text)
    res = [ln for ln in text.splitlines() if ln.startswith("RESULT")]
    err = [ln for ln in text.splitlines() if ln.startswith("ERROR")]
    if err:
        return dict(tag=tag, failed=err[-1], wall=float("nan"), cpu=float("nan"), steps=0,
                    hist=os.path.join(out, tag + ".hist"))
    if not loop or not pct or not res:
        raise SystemExit("--reuse: %s has no finished run" % os.path.join(out, tag + ".log"))
    wall = float(loop[-1][0])
    return dict(tag=tag, wall=wall, cpu=wall * float(pct[-1]) / 100.0,
                steps=int(re.search(r"steps=(\d+)", res[-1]).group(1)), hist=os.path.join(out, tag + ".hist"))


def run_one(args, out, tag, settings, may_fail):
    if args.reuse:
        return from_log(out, tag)
    glass = "../hydrostatic/glass_8x9x8.data" if args.nx % 16 else "../hydrostatic/glass_16x9x16.data"
    cmd = [os.path.abspath(args.lmp), "-in", "in.mti", "-var", "nx", str(args.nx), "-var", "glass", glass,
           "-var", "kappa", str(args.kappa), "-var", "tend", str(args.tend), "-var", "out", out,
           "-var", "tag", tag, "-log", os.path.join(out, tag + ".log"), "-screen", "none"]
    for k, v in settings.items():
        cmd += ["-var", k, str(v)]
    t0 = time.monotonic()
    # the run's own CPU time (os.wait4's rusage of this child): on a shared machine the wall time
    # of one run depends on what runs beside it, its CPU time much less
    screen = os.path.join(out, tag + ".screen")
    with open(screen, "w") as so:
        p = subprocess.Popen(cmd, cwd=MTI, stdout=so, stderr=subprocess.STDOUT)
        _, status, ru = os.wait4(p.pid, 0)
    wall = time.monotonic() - t0
    cpu = ru.ru_utime + ru.ru_stime
    if os.waitstatus_to_exitcode(status) != 0:
        r = from_log(out, tag)
        if may_fail and "failed" in r:
            return dict(r, wall=wall, cpu=cpu)
        with open(screen) as f:
            raise SystemExit("FAIL: %s\n%s" % (" ".join(cmd), f.read()[-3000:]))
    with open(os.path.join(out, tag + ".log")) as f:
        res = [ln for ln in f if ln.startswith("RESULT")][-1]
    steps = int(re.search(r"steps=(\d+)", res).group(1))
    return dict(tag=tag, wall=wall, cpu=cpu, steps=steps, hist=os.path.join(out, tag + ".hist"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--nx", type=int, default=8)
    ap.add_argument("--kappa", type=float, default=0.6)
    ap.add_argument("--tend", type=float, default=5.0)
    ap.add_argument("--t1", type=float, default=0.1)
    ap.add_argument("--t2", type=float, default=0.5,
                    help="end of the rate's fit window: at kappa 0.6 the growth erases the band's "
                         "temperature contrast within ~1 t_buoy, after which nothing drives it")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--lmp", default=os.path.join(REPO, "build", "lmp"))
    ap.add_argument("--out", default=os.path.join(REPO, "report", "out_mti_methods"))
    ap.add_argument("--reuse", action="store_true",
                    help="run nothing: analyse the runs already in --out (CPU time from their logs: "
                         "LAMMPS' loop time x its CPU use)")
    ap.add_argument("--copy-to", default=None,
                    help="also write the table and the plot here (e.g. report/which_method)")
    args = ap.parse_args()
    args.out = os.path.abspath(args.out)    # the runs' working folder is examples/mti
    os.makedirs(args.out, exist_ok=True)
    L = 0.1
    theory = 2.0 * growth_rate(2 * math.pi / L, math.pi / L, args.kappa) * math.sqrt(3.0)
    t0 = time.monotonic()
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futs = [(lab, pool.submit(run_one, args, args.out, tag, st, mf)) for lab, tag, st, mf in METHODS]
        runs = [dict(f.result(), label=lab) for lab, f in futs]
    for r in runs:
        d = load(r["hist"])
        r["rate"], r["r2"] = fit(d, args.t1, args.t2)
        k = int(np.argmax(d[:, 2]))
        r.update(d=d, e_end=d[-1, 2], bz2=d[-1, 4], dT=d[-1, 5], e_max=d[k, 2], t_max=d[k, 0],
                 dTh=float(np.interp(args.t2, d[:, 0], d[:, 5])))
    ref = next(r for r in runs if r["tag"] == "parabolic")
    # the trajectory's error: rms over the run of ln(E_kin / E_kin of the explicit parabolic run)
    # (a run that stopped: over the part it ran)
    for r in runs:
        ts = np.linspace(0.0, min(r["d"][-1, 0], ref["d"][-1, 0]), 200)
        lref = np.log(np.interp(ts, ref["d"][:, 0], ref["d"][:, 2]))
        r["traj"] = float(np.sqrt(np.mean((np.log(np.interp(ts, r["d"][:, 0], r["d"][:, 2])) - lref) ** 2)))
    lines = ["# MTI with strong conduction: hyperbolic against explicit parabolic and RKL2", "",
             "Produced by `/usr/bin/python3 tools/report/mti_methods.py --nx %d --kappa %g --tend %g` (%d runs, %.0f s%s, "
             "one core per run, %s; CPU time: the run's own user + system time). examples/mti/in.mti, LESPH + recon, case 1 (velocity seed), kappa_par = %g "
             "(the paper's: 1e-3). Linear theory at this kappa (k_x = 2 pi/L, k_z = pi/L): 2 sigma t_buoy = %.3f "
             "(tools/mti/mti_linear.py). Rate: fit of ln E_kin(band) over %.2f-%.2f t_buoy (the growth phase: at this kappa "
             "the growth erases the band's temperature contrast within ~1 t_buoy, then E_kin decays)." % (
                 args.nx, args.kappa, args.tend, len(runs),
                 np.nansum([r["wall"] for r in runs]) if args.reuse else time.monotonic() - t0,
                 " of loop time, analysed from the logs with --reuse" if args.reuse else "",
                 "made beside other runs" if args.reuse else "%d at a time" % args.jobs, args.kappa, theory,
                 args.t1, args.t2), "",
             "| method | steps | CPU time (s) | wall (s) | CPU time / hyperbolic speed sound 1 | 2 sigma t_buoy (r^2) | vs theory | "
             "vs explicit parabolic | E_kin max (at t/t_buoy) | rms ln(E_kin/E_kin explicit) over the run | "
             "band contrast at %.2f t_buoy (vs explicit) | E_kin end | <B_z^2/B^2> end |" % args.t2,
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    base = runs[0]["cpu"]
    for r in runs:
        if "failed" in r:
            msg = r["failed"].split("(src/")[0].replace("ERROR: ", "").strip()
            lines.append("| %s | stopped at %.2f t_buoy: %s | | | | %+.3f (%.2f) | | | %.3e (%.2f) | %.3f (to %.2f) | %.3f | | |" % (
                r["label"], r["d"][-1, 0], msg, r["rate"], r["r2"], r["e_max"], r["t_max"], r["traj"], r["d"][-1, 0],
                r["dTh"]))
            continue
        lines.append("| %s | %d | %.0f | %.0f | %.2f | %+.3f (%.2f) | %+.3f | %+.3f | %.3e (%.2f) | %.3f | %.3f (%+.3f) | %.3e | %.4f |" % (
            r["label"], r["steps"], r["cpu"], r["wall"], r["cpu"] / base, r["rate"], r["r2"], r["rate"] - theory,
            r["rate"] - ref["rate"], r["e_max"], r["t_max"], r["traj"], r["dTh"], r["dTh"] - ref["dTh"], r["e_end"],
            r["bz2"]))
    lines += ["", "Steps: the explicit parabolic run's steps over the hyperbolic (speed sound 1) run's are the "
              "ratio of the hydro step to the parabolic limit (>= 10 is the regime issue 12 asks for)."]
    by = {r["tag"]: r for r in runs}
    if all(k in by and "failed" not in by[k] for k in ("hyp_sound1", "parabolic", "rkl2")):
        h, p, k = by["hyp_sound1"], by["parabolic"], by["rkl2"]
        lines += ["", "Reading: explicit parabolic costs %.1fx and RKL2 %.1fx the CPU time of hyperbolic (speed "
                  "sound 1). RKL2 solves the explicit run's equation at the hydro's step (%d steps against %d) and "
                  "departs from it as far as the hyperbolic run does (growth rate %+.2f and %+.2f against the "
                  "explicit run's; rms ln E_kin ratio %.2f and %.2f): RKL2 has no closure error, so its departure "
                  "is the step's (the hydro and the conduction advanced together 12x less often, and RKL2's weak "
                  "damping of stiff grid-scale temperature modes). No method reaches the linear theory: nx %d "
                  "resolves no MTI (the seed's wavelength is %d spacings)." % (
                      p["cpu"] / h["cpu"], k["cpu"] / h["cpu"], k["steps"], p["steps"], h["rate"] - p["rate"],
                      k["rate"] - p["rate"], h["traj"], k["traj"], args.nx, args.nx)]
    if all(k in by and "failed" not in by[k] for k in ("hyp_sound1", "hyp_sound1_dtexpl", "parabolic", "rkl2")):
        h, hs, p, k = by["hyp_sound1"], by["hyp_sound1_dtexpl"], by["parabolic"], by["rkl2"]

        def rms(a, b):    # rms ln(E_kin a / E_kin b) over the common time
            ts = np.linspace(0.0, min(a["d"][-1, 0], b["d"][-1, 0]), 200)
            return float(np.sqrt(np.mean((np.log(np.interp(ts, a["d"][:, 0], a["d"][:, 2])) -
                                          np.log(np.interp(ts, b["d"][:, 0], b["d"][:, 2]))) ** 2)))
        step_rms, hk, hsk = rms(h, hs), rms(h, k), rms(hs, k)
        lines += ["", "Step against closure: hyperbolic (speed sound 1) at about the explicit run's step (%d steps "
                  "against its %d, every step limit x 1/12, the hydro's too) departs from the explicit run by %+.2f "
                  "in the growth rate and %.2f in rms ln E_kin, as far as at the hydro's step, and from itself at "
                  "the hydro's step by only %+.2f and %.2f: the hyperbolic run's step error is small, its "
                  "difference from the explicit run is the closure's. It agrees with RKL2 at either step (rms %.2f "
                  "and %.2f): the explicit run is the outlier. Its Fourier conduction damps a grid-scale "
                  "temperature mode at kappa k^2 within its step; the telegraph closure caps that decay at "
                  "1/(2 tau) = c_s^2/(2 kappa), and RKL2's super-steps damp stiff modes only weakly (its stability "
                  "polynomial at 7 stages is ~0.5 over most of the stiff range, where exp(dt lambda) is 1e-4 "
                  "and below), so in both the grid-scale modes are left to the Eq. 11 dissipation that all the "
                  "runs share, and their buoyancy keeps E_kin higher (%.1e and %.1e at the end against %.1e). "
                  "For Fourier's law the explicit run is the reference: RKL2's departure from it is RKL2's time "
                  "error on the stiff modes, the hyperbolic run's is its closure; at nx %d both are of the "
                  "grid scale, which resolves no MTI." % (
                      hs["steps"], p["steps"], hs["rate"] - p["rate"], hs["traj"], h["rate"] - hs["rate"], step_rms,
                      hk, hsk, h["e_end"], k["e_end"], p["e_end"], args.nx)]
    lines += ["", "What the numbers mean: report/which_method/README.md."]
    try:
        plot_histories([("%s (%s)" % (r["label"], ("stopped at %.2f" % r["d"][-1, 0]) if "failed" in r
                                      else ("%.0f s CPU" % r["cpu"])), r["d"]) for r in runs],
                       os.path.join(args.out, "mti_methods.png"))
        lines += ["", "![E_kin, <B_z^2/B^2> and the band contrast of the runs](mti_methods.png)"]
    except ImportError:
        pass
    write_report(os.path.join(args.out, "mti_methods.md"), lines)
    if args.copy_to:
        os.makedirs(args.copy_to, exist_ok=True)
        for name in ("mti_methods.md", "mti_methods.png"):
            if os.path.exists(os.path.join(args.out, name)):
                shutil.copy(os.path.join(args.out, name), os.path.join(args.copy_to, name))
        print("copied to %s" % args.copy_to)


if __name__ == "__main__":
    main()
