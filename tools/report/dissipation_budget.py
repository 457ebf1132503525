#!/usr/bin/python3
"""Dissipation budget (issue 21 §4): the decay of an inviscid shear wave v_z = A sin(2 pi x/L_x) in a
uniform periodic box at rest (examples/noise/in.noise -var seed A; exact solution: no decay), at 16, 32
and 64 particles per wavelength, 64 and 128 neighbours, SPH and LESPH with and without the viscosity's
reconstruction, for each viscosity option; the decay rate expressed in the MTI's units.

The box: glass_16 (spacing 1, c_s = 1) replicated repx times along x, wavelength lambda = 16 repx
spacings. The projected amplitude a(t) = 2<v_z sin(2 pi x/L_x)> is fitted as a0 exp(-Gamma t). For the
MTI's mode (wavelength L = 0.1, c_s0 = sqrt(5/3)) at the same particles per wavelength the rate scales
as c_s/lambda, so the E_kin damping rate in units of 1/t_buoy (t_buoy = sqrt(3)) is

    R = 2 Gamma (lambda_box / c_box) (c_s0 / L) t_buoy = 2 Gamma lambda_box * 22.36

to compare with the MTI's growth 2 sigma t_buoy = 1.676 (tools/mti/mti_eigen.py). The run time is the
MTI-equivalent --tmti t_buoy (T_box = T_MTI lambda_box L^-1 c_s0 = 12.9 lambda_box T_MTI).

  /usr/bin/python3 tools/report/dissipation_budget.py [--lmp build/lmp] [--per-lambda 16,32,64]
      [--ngb 64,128] [--variants sph:no,sph:yes,lesph:no,lesph:yes] [--visc "av_switch balsara;av_switch none"]
      [--tmti 0.5] [--amp 0.01] [--jobs 1] [--out DIR] [--reuse] [--publish]
"""
import argparse
import concurrent.futures as cf
import glob
import json
import math
import os
import shutil
import subprocess

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
CS0, LMTI, TBUOY = math.sqrt(5.0 / 3.0), 0.1, math.sqrt(3.0)
TO_MTI = CS0 / LMTI * TBUOY    # R = 2 Gamma lambda_box TO_MTI


def slug(s):
    return "".join(c if c.isalnum() else "_" for c in s).strip("_") or "default"


def plan(args):
    runs = []
    for pl in [int(x) for x in args.per_lambda.split(",")]:
        repx = pl // 16
        for ngb in [int(x) for x in args.ngb.split(",")]:
            for var in args.variants.split(","):
                g, rc = var.split(":")
                for visc in args.visc.split(";"):
                    tag = f"shear_pl{pl}_n{ngb}_{g}_recon{rc}_{slug(visc)}"
                    lam = 16.0 * repx
                    # T_box = T_MTI lambda_box c_s0/L (T_MTI = tmti t_buoy), in t_cross = lambda_box (c = 1)
                    tend_cross = args.tmti * TBUOY * CS0 / LMTI
                    runs.append(dict(tag=tag, per_lambda=pl, repx=repx, ngb=ngb, gradient=g, recon=rc, visc=visc,
                                     lam=lam, tend=tend_cross))
    return runs


def run_one(r, args, rundir):
    txt = os.path.join(rundir, r["tag"] + ".txt")
    if not (args.reuse and os.path.exists(txt)) and not args.no_run:
        extra = r["visc"]
        cmd = [args.lmp, "-in", "in.noise", "-var", "gradient", r["gradient"], "-var", "recon", r["recon"],
               "-var", "nngb", str(r["ngb"]), "-var", "seed", str(args.amp), "-var", "repx", str(r["repx"]),
               "-var", "tend", f"{r['tend']:.6g}", "-var", "out", rundir, "-var", "tag", r["tag"],
               "-var", "every", "8", "-var", "extra", extra, "-log", os.path.join(rundir, r["tag"] + ".log"),
               "-screen", "none"]
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        subprocess.run(cmd, cwd=os.path.join(REPO, "examples", "noise"), env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return r, analyse(txt, r, args.amp)


def analyse(path, r, amp):
    if not os.path.exists(path):
        return None
    rows = [list(map(float, l.split())) for l in open(path) if l.strip() and not l.startswith("#")]
    if len(rows) < 5:
        return None
    t = [x[0] * r["lam"] for x in rows]    # box time (t_cross = L_x = lambda)
    a = [x[10] for x in rows]
    # fit ln a over the run after the first 10 % (the glass's own start-up)
    i0 = len(t) // 10
    ts, ls = t[i0:], [math.log(abs(x)) for x in a[i0:]]
    n = len(ts)
    mt, ml = sum(ts) / n, sum(ls) / n
    slope = sum((x - mt) * (y - ml) for x, y in zip(ts, ls)) / sum((x - mt) ** 2 for x in ts)
    gamma = -slope
    res = dict(gamma=gamma, R=2.0 * gamma * r["lam"] * TO_MTI, a_end=a[-1] / amp, rms_end=rows[-1][1],
               t_end_mti=t[-1] / r["lam"] * LMTI / CS0 / TBUOY, omega=0.0, R_env=2.0 * gamma * r["lam"] * TO_MTI)
    if min(a) < 0.0 < max(a):
        # the mode oscillates (the sheared glass pushes back): fit a damped oscillation
        # a = exp(-G t) (A cos w t + B sin w t); report the envelope's E_kin rate and w in MTI units
        try:
            import numpy as np
            from scipy.optimize import curve_fit
            tt, aa = np.array(t), np.array(a) / amp

            def f(x, g, w, A, B):
                return np.exp(-g * x) * (A * np.cos(w * x) + B * np.sin(w * x))
            best = None
            for w0 in np.linspace(0.5, 6.0, 12) * math.pi / tt[-1]:
                try:
                    p, _ = curve_fit(f, tt, aa, p0=(0.0, w0, 1.0, 0.0), maxfev=4000)
                except RuntimeError:
                    continue
                err = float(np.sum((f(tt, *p) - aa) ** 2))
                if best is None or err < best[0]:
                    best = (err, p)
            if best is not None:
                g, w = best[1][0], abs(best[1][1])
                res.update(omega=w * r["lam"] * TO_MTI, R_env=2.0 * g * r["lam"] * TO_MTI,
                           fit_rms=math.sqrt(best[0] / len(tt)))
        except ImportError:
            pass
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lmp", default=os.path.join(REPO, "build", "lmp"))
    ap.add_argument("--per-lambda", default="16,32,64")
    ap.add_argument("--ngb", default="64,128")
    ap.add_argument("--variants", default="sph:no,sph:yes,lesph:no,lesph:yes")
    ap.add_argument("--visc", default="av_switch balsara;av_switch none;av_switch gasoline2")
    ap.add_argument("--tmti", type=float, default=0.5, help="run length in MTI t_buoy")
    ap.add_argument("--amp", type=float, default=1e-3,
                    help="shear amplitude in c_s (1e-3: the MTI seed's, so that the particles' shear "
                         "displacement in spacings is the MTI's at the same particles per wavelength)")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(REPO, "build", "dissipation_budget"))
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--no-run", action="store_true", help="only analyse the runs already in --out")
    ap.add_argument("--publish", action="store_true")
    ap.add_argument("--mti", default=os.path.join(REPO, "examples", "mti", "results"),
                    help="published MTI histories: budget/*.hist (nx 16 budget) and linear/*control*.hist")
    args = ap.parse_args()
    rundir = os.path.join(os.path.abspath(args.out), "runs")
    os.makedirs(rundir, exist_ok=True)
    runs = plan(args)
    print(f"{len(runs)} runs")
    res = []
    with cf.ThreadPoolExecutor(args.jobs) as ex:
        for r, a in ex.map(lambda r: run_one(r, args, rundir), runs):
            res.append(dict(r, result=a))
            print(f"  {r['tag']}: " + ("FAILED" if a is None else f"R = {a['R']:.3f} /t_buoy (E_kin), a_end/a0 {a['a_end']:.4f}"),
                  flush=True)
    write(res, os.path.abspath(args.out), mti_section(args))
    if args.publish:
        dest = os.path.join(REPO, "report", "dissipation")
        os.makedirs(dest, exist_ok=True)
        for f in ("budget.md", "budget.json", "budget.png"):
            shutil.copy(os.path.join(args.out, f), dest)


def mti_section(args):
    """The MTI's own budget (the nx 16 linear test with one term off at a time) and the isotropic
    control's decay against its exact solution, from the published histories (examples/mti/results),
    through examples/mti/linear_test.py."""
    lt = os.path.join(REPO, "examples", "mti", "linear_test.py")
    bud = sorted(glob.glob(os.path.join(args.mti, "budget", "*.hist")))
    ctl = sorted(glob.glob(os.path.join(args.mti, "linear", "*control*.hist")))
    lines = []
    if bud:
        out = subprocess.run(["/usr/bin/python3", lt, "--t2", "0.66"] + bud, capture_output=True, text=True).stdout
        lines += ["", "## The MTI's own budget (nx 16, 16 particles per wavelength)", "",
                  "The linear test (examples/mti README §1: eigenmode seed 1e-3 c_s0, rate of the projection a) with one "
                  "dissipative term changed at a time, window 0.2-0.66 t_buoy; histories in "
                  "examples/mti/results/budget (`linear_test.py --t2 0.66 results/budget/*.hist`; the tag says "
                  "what was changed: budget/README.md).", "", out.strip()]
    if ctl:
        out = subprocess.run(["/usr/bin/python3", lt, "--t2", "1.0"] + ctl, capture_output=True, text=True).stdout
        lines += ["", "## The isotropic control's decay (issue 21 §4 targets: <= 0.5 /t_buoy at nx 16, <= 0.1 at nx 32)", "",
                  "Case 5 (isotropic conduction, held reservoirs) with the eigenmode seed; error = measured - exact "
                  "(`linear_test.py --t2 1.0 results/linear/*control*.hist`).", "", out.strip()]
    return lines


def write(res, out, mti_lines=()):
    pls = sorted({r["per_lambda"] for r in res})
    lines = ["# Dissipation budget: shear-wave decay in the MTI's units (issue 21 §4)", "",
             "Generated by `tools/report/dissipation_budget.py`. An inviscid shear wave v_z = A sin(2 pi x/L_x) "
             "(A = 1e-3 c_s, the MTI seed's amplitude: the particles' shear displacement in spacings is then the "
             "MTI's at the same particles per wavelength) in a uniform periodic gas at rest (examples/noise, glass_16 replicated along x); "
             "exact solution: no decay. R = the E_kin damping rate of its projected amplitude scaled to the "
             "MTI's mode at the same particles per wavelength, in 1/t_buoy (the MTI grows at 2 sigma t_buoy "
             "= 1.676); the run lasts 0.5 MTI t_buoy. Where the amplitude changes sign the mode oscillates: "
             "a damped oscillation exp(-R t/2) cos(omega t) is fitted and R is its envelope's rate, omega in "
             "1/t_buoy (a restoring force: a shear of the particle arrangement pushes back, which the "
             "MTI's growth sigma t_buoy = 0.84 cannot overcome when omega >> sigma). a(T)/a0 = the amplitude left at the end (1 = "
             "inviscid; < 0: the mode oscillates, the sheared glass pushing back).", "",
             "| neighbours | variant | viscosity | " + " | ".join(f"R, {p}/lambda" for p in pls) + " |",
             "|---|---|---|" + "---|" * len(pls)]
    keys = sorted({(r["ngb"], r["gradient"], r["recon"], r["visc"]) for r in res})
    for k in keys:
        vals = []
        for p in pls:
            m = [r for r in res if (r["ngb"], r["gradient"], r["recon"], r["visc"]) == k and r["per_lambda"] == p]
            if m and m[0]["result"]:
                res_ = m[0]["result"]
                om = res_.get("omega", 0.0)
                vals.append(f"{res_.get('R_env', res_['R']):.3f}" + (f" (oscillates, omega t_b {om:.1f})" if om else ""))
            else:
                vals.append("-")
        lines.append(f"| {k[0]} | {k[1]}{' + recon' if k[2] == 'yes' else ''} | {k[3]} | " + " | ".join(vals) + " |")
    lines += ["", "a(T)/a0 at the end of each run:", "",
              "| neighbours | variant | viscosity | " + " | ".join(f"{p}/lambda" for p in pls) + " |",
              "|---|---|---|" + "---|" * len(pls)]
    for k in keys:
        vals = []
        for p in pls:
            m = [r for r in res if (r["ngb"], r["gradient"], r["recon"], r["visc"]) == k and r["per_lambda"] == p]
            vals.append(f"{m[0]['result']['a_end']:+.3f}" if m and m[0]["result"] else "-")
        lines.append(f"| {k[0]} | {k[1]}{' + recon' if k[2] == 'yes' else ''} | {k[3]} | " + " | ".join(vals) + " |")
    lines += list(mti_lines)
    with open(os.path.join(out, "budget.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    with open(os.path.join(out, "budget.json"), "w") as fh:
        json.dump(res, fh, indent=1)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
        for i, ngb in enumerate(sorted({k[0] for k in keys})):
            for k in [k for k in keys if k[0] == ngb]:
                pts = sorted((r["per_lambda"], r["result"].get("R_env", r["result"]["R"])) for r in res
                             if (r["ngb"], r["gradient"], r["recon"], r["visc"]) == k and r["result"]
                             and r["result"].get("R_env", r["result"]["R"]) > 0)
                if pts:
                    ax[i].loglog(*zip(*pts), "o-", label=f"{k[1]}{'+recon' if k[2] == 'yes' else ''}, {k[3]}")
            ax[i].axhline(1.676, color="k", ls="--", lw=0.8, label="MTI growth 1.676")
            ax[i].set_title(f"{ngb} neighbours", fontsize=9)
            ax[i].set_xlabel("particles per wavelength")
        ax[0].set_ylabel("E_kin damping rate R (1/t_buoy, MTI units)")
        ax[0].legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "budget.png"), dpi=110)
    except ImportError:
        pass
    print(f"wrote {out}/budget.md")


if __name__ == "__main__":
    main()
