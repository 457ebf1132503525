#!/usr/bin/env python3
"""Crossover sweep of the thermal-mode test (issue 12 §2): decay-rate error and wall time per
conduction method against D/(h c_s), at a fixed wavelength in particle spacings.

For each D/(h c_s) and each method (hyperbolic `speed sound f`, explicit `mode parabolic`,
`mode parabolic sts rkl2`) it runs examples/thermal_mode/in.thermal_mode (one serial LAMMPS
process at a time), fits the entropy-mode rate (examples/thermal_mode/fit_mode.py) and writes
  <results>/sweep.md    the table (rate error vs the closure's own exact rate and vs Fourier's,
                        LAMMPS loop time, steps, step sizes, RKL2 stages)
  <results>/sweep.json  every run's numbers and command line
  <results>/sweep.png   error against wall time per method; speed-up over explicit parabolic vs D
The run length is `efolds` Fourier e-folding times, capped at `tmax` (sound-crossing units of one
spacing), so that small D stay affordable.

  /usr/bin/python3 tools/thermal/sweep.py --lmp build/lmp                   # the committed sweep
  /usr/bin/python3 tools/thermal/sweep.py --reuse                           # re-fit/plot, no new runs
  /usr/bin/python3 tools/thermal/sweep.py --D 10 --methods parabolic,hyp1   # a subset
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
EX = os.path.join(ROOT, "examples", "thermal_mode")
sys.path.insert(0, EX)
sys.path.insert(0, HERE)
import fit_mode  # noqa: E402
import thermal_mode as tm  # noqa: E402

METHODS = {  # name: (in.thermal_mode method, f)
    "hyp1": ("hyperbolic", 1.0),
    "hyp3": ("hyperbolic", 3.0),
    "parabolic": ("parabolic", 1.0),
    "rkl2": ("rkl2", 1.0),
}
LABEL = {"hyp1": "hyperbolic, speed sound 1", "hyp3": "hyperbolic, speed sound 3",
         "parabolic": "explicit parabolic", "rkl2": "parabolic RKL2"}


def shown(cmd):
    """the command as recorded: no machine paths (the binary as lmp, the checkout as <repo>)"""
    return " ".join(["lmp"] + cmd[1:]).replace(ROOT, "<repo>")


def run_one(lmp, outdir, D, name, a):
    method, f = METHODS[name]
    tag = f"sw_D{D:g}_n{a.nlambda}_{name}"
    amp = os.path.join(outdir, tag + ".amp")
    log = os.path.join(outdir, tag + ".log")
    cmd = [lmp, "-in", "in.thermal_mode", "-log", log, "-echo", "none",
           "-var", "Dhat", f"{D:g}", "-var", "nlambda", str(a.nlambda), "-var", "method", method,
           "-var", "f", f"{f:g}", "-var", "efolds", f"{a.efolds:g}", "-var", "tmax", f"{a.tmax:g}",
           "-var", "out", outdir, "-var", "tag", tag]
    if not (a.reuse and os.path.exists(amp) and os.path.exists(log) and "RESULT" in open(log).read()):
        t0 = time.monotonic()
        p = subprocess.run(cmd, cwd=EX, capture_output=True, text=True)
        wall = time.monotonic() - t0
        if p.returncode != 0 or "RESULT" not in p.stdout:
            print(p.stdout[-2000:], p.stderr[-2000:])
            return dict(tag=tag, D=D, name=name, failed=True, cmd=shown(cmd))
        with open(os.path.join(outdir, tag + ".wall"), "w") as fh:
            fh.write(f"{wall:.3f}\n")
    text = open(log).read()
    res = dict(kv.split("=", 1) for kv in
               next(l for l in text.splitlines() if l.startswith("RESULT ")).split()[1:])
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", text)
    loop = float(loops[-1][0])
    wallf = os.path.join(outdir, tag + ".wall")
    wall = float(open(wallf).read()) if os.path.exists(wallf) else float("nan")
    fit, _ = fit_mode.analyse(amp)
    r = dict(tag=tag, D=D, name=name, method=method, f=f, cmd=shown(cmd), loop_time=loop, wall=wall,
             steps=int(res["steps"]), dt0=float(res["dt0"]), dtcond=float(res["dtcond"]),
             stages=float(res["stages"]), particles=int(res["particles"]), h=float(res["h"]),
             energy_drift=float(res["energy_drift"]))
    r.update({k: fit[k] for k in ("sigma_fit", "sigma_fit_im", "sigma_own", "sigma_own_im", "sigma_fourier",
                                  "err_own", "err_fourier", "U_maxdev", "fit_resid", "efolds", "tend", "kappa", "k")})
    print(f"D={D:g} {name:10s} loop {loop:8.2f} s  steps {r['steps']:6d}  dt {r['dt0']:.4g}"
          f"{'  stages %d' % r['stages'] if method == 'rkl2' else ''}  err own {r['err_own']:+.4f}"
          f"  err Fourier {r['err_fourier']:+.4f}  ({r['efolds']:.3f} e-folds)", flush=True)
    return r


def write_results(rows, a, resdir):
    os.makedirs(resdir, exist_ok=True)
    ok = [r for r in rows if not r.get("failed")]
    with open(os.path.join(resdir, "sweep.json"), "w") as fh:
        json.dump(dict(nlambda=a.nlambda, efolds=a.efolds, tmax=a.tmax, rows=rows), fh, indent=1)
    hydro_dt = {r["D"]: r["dt0"] for r in ok if r["name"] == "hyp1"}
    par = {r["D"]: r for r in ok if r["name"] == "parabolic"}
    k = ok[0]["k"] if ok else 2 * math.pi / a.nlambda
    h = ok[0]["h"] if ok else 1.24
    L = []
    L.append(f"# Thermal-mode crossover sweep (issue 12 §2)\n")
    L.append(f"Wavelength {a.nlambda} spacings (k h = {k * h:.4f}), {ok[0]['particles'] if ok else '?'} particles, "
             f"LESPH + recon, 64 neighbours, eps = 1e-2, gamma = 5/3, c_s = 1. Run length: "
             f"min({a.efolds:g} gamma/(kappa k^2), t = {a.tmax:g}) (the e-folds column of sweep.json: Fourier e-folds). One serial LAMMPS process "
             f"(/tmp copy of build/lmp), 2-core machine shared with a compiling session: wall times are noisy.\n")
    L.append("Errors are (sigma_fit/sigma_exact - 1) of the real part of the entropy root; `own` = the run's "
             "closure (telegraph with tau = kappa/(f c_s)^2 for hyperbolic, Fourier for the parabolic ones), "
             "`Fourier` = the Fourier closure. `closure gap` = telegraph/Fourier - 1 of the exact rates "
             "(c: the telegraph root is a complex pair, a damped heat wave). Loop time = LAMMPS' "
             "`Loop time` of the timed run. Speed-up = parabolic loop time / this loop time.\n")
    L.append("| D/(h c_s) | method | err vs own | err vs Fourier | closure gap | loop time [s] | steps | dt | dt/dt_hydro | RKL2 stages | speed-up vs explicit |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(ok, key=lambda r: (r["D"], list(METHODS).index(r["name"]))):
        gap = r["sigma_own"] / r["sigma_fourier"] - 1.0
        gaps = (("c" if r["sigma_own_im"] else "") + f"{gap:+.4f}") if r["method"] == "hyperbolic" else "0"
        hd = hydro_dt.get(r["D"], float("nan"))
        sp = par[r["D"]]["loop_time"] / r["loop_time"] if r["D"] in par else float("nan")
        L.append(f"| {r['D']:g} | {LABEL[r['name']]} | {r['err_own']:+.4f} | {r['err_fourier']:+.4f} | {gaps} | "
                 f"{r['loop_time']:.1f} | {r['steps']} | {r['dt0']:.4g} | {r['dt0'] / hd:.3f} | "
                 f"{int(r['stages']) if r['method'] == 'rkl2' else ''} | {sp:.2f} |")
    fails = [r for r in rows if r.get("failed")]
    if fails:
        L.append("\nFailed runs: " + ", ".join(r["tag"] for r in fails))
    L.append("\nCommand lines: `sweep.json` (`cmd`), run in examples/thermal_mode.\n")
    with open(os.path.join(resdir, "sweep.md"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    if not ok:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
    mk = {"hyp1": "o", "hyp3": "s", "parabolic": "^", "rkl2": "D"}
    for name in METHODS:
        rs = sorted([r for r in ok if r["name"] == name], key=lambda r: r["D"])
        if not rs:
            continue
        l, = ax[0].loglog([r["loop_time"] for r in rs], [abs(r["err_fourier"]) for r in rs], mk[name] + "-",
                          label=LABEL[name] + " (vs Fourier)")
        ax[0].loglog([r["loop_time"] for r in rs], [max(abs(r["err_own"]), 1e-5) for r in rs], mk[name] + ":",
                     color=l.get_color(), mfc="none", label=LABEL[name] + " (vs own closure)")
        for r in rs:
            ax[0].annotate(f"{r['D']:g}", (r["loop_time"], abs(r["err_fourier"])), fontsize=7,
                           textcoords="offset points", xytext=(3, 3))
        if name != "parabolic":
            ax[1].semilogx([r["D"] for r in rs if r["D"] in par],
                           [par[r["D"]]["loop_time"] / r["loop_time"] for r in rs if r["D"] in par],
                           mk[name] + "-", color=l.get_color(), label=LABEL[name])
        ax[2].loglog([r["D"] for r in rs], [r["steps"] * (r["stages"] if r["method"] == "rkl2" else 1) for r in rs],
                     mk[name] + "-", color=l.get_color(), label=LABEL[name] + (" (steps x stages)" if name == "rkl2" else ""))
    ax[0].set_xlabel("LAMMPS loop time [s]")
    ax[0].set_ylabel("|relative error of the decay rate|")
    ax[0].set_title("error vs wall time (labels: D/(h c_s))")
    ax[0].legend(fontsize=6)
    ax[1].axhline(1.0, color="k", lw=0.5)
    ax[1].axhline(5.0, color="gray", lw=0.5, ls="--")
    ax[1].set_xlabel("D/(h c_s)")
    ax[1].set_ylabel("speed-up over explicit parabolic")
    ax[1].set_title(f"speed-up (wavelength {a.nlambda} spacings)")
    ax[1].legend(fontsize=7)
    ax[2].set_xlabel("D/(h c_s)")
    ax[2].set_ylabel("steps (RKL2: operator stages)")
    ax[2].set_title("steps to the same physical time")
    ax[2].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(resdir, "sweep.png"), dpi=110)
    print("wrote", os.path.join(resdir, "sweep.md"), "and sweep.png")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"),
                    help="LAMMPS binary (a copy of it keeps a long sweep safe from rebuilds)")
    ap.add_argument("--D", default="30,10,3,1,0.3", help="comma list of D/(h c_s)")
    ap.add_argument("--methods", default="parabolic,hyp1,hyp3,rkl2")
    ap.add_argument("--hyp3-min-D", type=float, default=10.0, help="run hyp3 only at D >= this")
    ap.add_argument("--nlambda", type=int, default=256)
    ap.add_argument("--efolds", type=float, default=0.2)
    ap.add_argument("--tmax", type=float, default=100.0)
    ap.add_argument("--out", default=os.path.join(EX, "out", "sweep"))
    ap.add_argument("--results", default=os.path.join(EX, "results"))
    ap.add_argument("--reuse", action="store_true", help="reuse runs with a RESULT line in --out")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for D in [float(x) for x in a.D.split(",")]:
        for name in a.methods.split(","):
            if name == "hyp3" and D < a.hyp3_min_D:
                continue
            rows.append(run_one(os.path.abspath(a.lmp), os.path.abspath(a.out), D, name, a))
            write_results(rows, a, a.results)   # after every run: a partial sweep is still reported
    return 0


if __name__ == "__main__":
    sys.exit(main())
