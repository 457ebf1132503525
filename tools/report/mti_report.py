#!/usr/bin/python3
"""The MTI part of the error-versus-runtime report (issue 10): growth-rate error against wall time,
per variant and resolution.

  /usr/bin/python3 tools/report/mti_report.py [--mode quick|full] [--nx 8,16] [--jobs 2]
                                              [--lmp build/lmp] [--out report/out_mti]

Each run is examples/mti/in.mti on one core (LESPH + recon, SPH, SPH + recon, and the
isotropic-conduction control of case 5 that should not grow), to --tend t_buoy. The fitted rate is
2 sigma t_buoy from ln E_kin(band) over [--t1, tend] (examples/mti/fit_growth.py); its error is
against the local linear theory of tools/mti/mti_linear.py for the seed's k_x (k_z = pi/L),
2 sigma t_buoy = 1.60 for nwave 1. "aniso/iso" is the LESPH + recon run's final E_kin over the
control's: the instability's own signal (linear theory: exp(1.60 t/t_buoy) for a pure mode).
quick: nx 8 (and what --nx adds) to 0.6 t_buoy, ~1.5 min for nx 8 on 2 cores; full: nx 16, 32, 64
to 4 t_buoy (nx 64 is the paper's size: days here). Writes <out>/mti_report.md and mti_error.png.

long: runs nothing; reads the published long runs (examples/mti/results/long_runs.json: the
histories of runs too long for a report run here, made in pieces from restarts) and writes the same
table for them, with the growth measured two ways: the rate of E_kin(band) itself over [t1, end],
and the rate of E_kin over the isotropic control's (case 5), which takes out a damping common to
both. Wall time is the run's CPU time per t_buoy on one core (from its logs, in the manifest).
"""
import argparse
import math
import os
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

VARIANTS = [  # label, -var settings
    ("LESPH + recon", {"gradient": "lesph", "recon": "yes"}),
    ("SPH", {"gradient": "sph", "recon": "no"}),
    ("SPH + recon", {"gradient": "sph", "recon": "yes"}),
    ("LESPH + recon, iso control", {"gradient": "lesph", "recon": "yes", "conduction": "iso", "hold": 1}),
]


def run_one(lmp, out, nx, tend, label, settings):
    tag = "mti_nx%d_%s" % (nx, label.replace(" + ", "_").replace(", ", "_").replace(" ", "_"))
    glass = "../hydrostatic/glass_8x9x8.data" if nx % 16 else "../hydrostatic/glass_16x9x16.data"
    cmd = [lmp, "-in", "in.mti", "-var", "nx", str(nx), "-var", "glass", glass, "-var", "tend", str(tend),
           "-var", "out", out, "-var", "tag", tag, "-log", os.path.join(out, tag + ".log"), "-screen", "none"]
    for k, v in settings.items():
        cmd += ["-var", k, str(v)]
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=MTI, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        raise SystemExit("FAIL: %s\n%s" % (" ".join(cmd), p.stdout[-2000:] + p.stderr[-2000:]))
    return dict(label=label, nx=nx, tag=tag, wall=wall, hist=os.path.join(out, tag + ".hist"))


def write_report(path, lines):
    """The markdown lines to path, and to the screen."""
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print("wrote %s" % path)


def theory_rate():
    """2 sigma t_buoy of the seed's mode (k_x = 2 pi/L, k_z = pi/L, kappa 1e-3, L = 0.1)."""
    L = 0.1
    return 2.0 * growth_rate(2 * math.pi / L, math.pi / L, 1e-3) * math.sqrt(3.0)


def long_report(args):
    import json
    import numpy as np
    manifest = os.path.join(MTI, "results", "long_runs.json")
    with open(manifest) as f:
        man = json.load(f)
    folder = os.path.dirname(manifest)
    theory = theory_rate()
    ctrl = load(os.path.join(folder, man["control"]))
    t1 = man.get("t1", 1.25)
    rows = []
    for r in man["runs"]:
        d = load(os.path.join(folder, r["hist"]))
        t_end = d[-1, 0]
        # a run that ended before t1 (SPH: its seed is gone by then) is fitted over what it ran
        w1 = t1 if t_end > t1 + 0.25 else 0.0
        rate, r2 = fit(d, w1, t_end)
        tc = min(t_end, ctrl[-1, 0])
        tt = d[:, 0][(d[:, 0] >= man.get("ratio_t1", 0.75)) & (d[:, 0] <= tc)]
        ratio_rate = float("nan")
        is_control = r["hist"] == man["control"] or r.get("control", False)
        if len(tt) >= 3 and not is_control:
            ratio = np.interp(tt, d[:, 0], d[:, 2]) / np.interp(tt, ctrl[:, 0], ctrl[:, 2])
            ratio_rate = np.polyfit(tt, np.log(ratio), 1)[0]
        rows.append(dict(r, t_end=t_end, w1=w1, rate=rate, r2=r2, ratio_rate=ratio_rate, tc=tc, e0=d[0, 2],
                         is_control=is_control,
                         e_end=d[-1, 2], bz2=d[-1, 4], bz2_max=d[:, 4].max(), dT=d[-1, 5], d=d))
    lines = ["# MTI: the long runs (nx %s), growth rate against wall time" % ", ".join(sorted({str(r["nx"]) for r in rows})), "",
             "Produced by `/usr/bin/python3 tools/report/mti_report.py --mode long` from the histories in "
             "examples/mti/results/ (manifest long_runs.json; %s). Linear theory for the seed (k_x = 2 pi/L, "
             "k_z = pi/L, kappa 1e-3): 2 sigma t_buoy = %.3f (tools/mti/mti_linear.py). E_kin rate: fit of "
             "ln E_kin(band) over %.2f t_buoy to the run's end; ratio rate: fit of ln(E_kin/E_kin of the "
             "isotropic control) over %.2f t_buoy to the end of the shorter run." % (
                 man.get("note", ""), theory, t1, man.get("ratio_t1", 0.75)), "",
             "| run | nx | particles | t_end (t_buoy) | core time per t_buoy (s) | E_kin rate (window) | error vs theory | "
             "ratio rate (to) | error vs theory | E_kin end / start | <B_z^2/B^2> end (max) | band contrast end |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        has = r["ratio_rate"] == r["ratio_rate"]
        rr = ("%.2f (%.2f)" % (r["ratio_rate"], r["tc"])) if has else ("control" if r["is_control"] else "ends before %.2f" % man.get("ratio_t1", 0.75))
        re = ("%.2f" % (abs(r["ratio_rate"] - theory) / theory)) if has else "-"
        lines.append("| %s | %d | %d | %.2f | %.0f | %+.2f (%.2f-%.2f) | %.2f | %s | %s | %.3g | %.3f (%.3f) | %.3f |" % (
            r["label"], r["nx"], 16 * r["nx"] * r["nx"] * 9 // 4, r["t_end"], r["core_s_per_tbuoy"], r["rate"],
            r["w1"], r["t_end"], abs(r["rate"] - theory) / theory, rr, re, r["e_end"] / r["e0"], r["bz2"],
            r["bz2_max"], r["dT"]))
    lines += ["", "What the numbers mean: examples/mti/results/HISTORY.md (\"nx 32\" paragraphs; E_kin fits of the "
              "velocity seed, superseded by the linear test of examples/mti/README.md)."]
    try:
        t = np.linspace(0, max(r["t_end"] for r in rows), 50)
        e1 = np.interp(1.0, rows[0]["d"][:, 0], rows[0]["d"][:, 2])
        plot_histories([(r["label"], r["d"]) for r in rows], os.path.join(args.out, "mti_long.png"),
                       [(t, e1 * np.exp(theory * (t - 1.0)), "k:", "linear theory exp(%.2f t/t_buoy)" % theory)])
        lines += ["", "![E_kin, <B_z^2/B^2> and the band contrast of the long runs](mti_long.png)"]
    except ImportError:
        pass
    write_report(os.path.join(args.out, "mti_report.md"), lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mode", choices=("quick", "full", "long"), default="quick")
    ap.add_argument("--nx", default=None, help="comma list (default: quick 8, full 16,32,64)")
    ap.add_argument("--tend", type=float, default=None, help="t_buoy (default: quick 0.6, full 4)")
    ap.add_argument("--t1", type=float, default=0.17)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--lmp", default=os.path.join(REPO, "build", "lmp"))
    ap.add_argument("--out", default=os.path.join(REPO, "report", "out_mti"))
    args = ap.parse_args()
    args.out = os.path.abspath(args.out)    # the runs' working folder is examples/mti
    if args.mode == "long":
        os.makedirs(args.out, exist_ok=True)
        return long_report(args)
    nxs = [int(x) for x in (args.nx or ("8" if args.mode == "quick" else "16,32,64")).split(",")]
    tend = args.tend or (0.6 if args.mode == "quick" else 4.0)
    os.makedirs(args.out, exist_ok=True)
    lmp = os.path.abspath(args.lmp)
    theory = theory_rate()
    t0 = time.monotonic()
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futs = [pool.submit(run_one, lmp, args.out, nx, tend, lab, st) for nx in nxs for lab, st in VARIANTS]
        runs = [f.result() for f in futs]
    rows = []
    for r in runs:
        d = load(r["hist"])
        rate, _ = fit(d, args.t1, tend)
        r.update(rate=rate, err=abs(rate - theory) / theory, e_end=d[-1, 2], bz2=d[-1, 4], dT=d[-1, 5],
                 particles=16 * r["nx"] * r["nx"] * 9 // 4)
        rows.append(r)
    lines = ["# MTI: growth-rate error against wall time", "",
             "Produced by `/usr/bin/python3 tools/report/mti_report.py --mode %s%s` (%d runs, %.0f s on %d cores, "
             "one core per run). Linear theory for the seed (k_x = 2 pi/L, k_z = pi/L, kappa 1e-3): "
             "2 sigma t_buoy = %.3f (tools/mti/mti_linear.py). Fit over %.2f-%.2f t_buoy." % (
                 args.mode, "" if args.nx is None else " --nx " + args.nx, len(rows), time.monotonic() - t0,
                 os.cpu_count(), theory, args.t1, tend), "",
             "| variant | nx | particles | wall (s) | 2 sigma t_buoy | error vs theory | E_kin end | <B_z^2/B^2> end | band contrast end |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %d | %d | %.0f | %.3f | %.2f | %.3e | %.4f | %.3f |" % (
            r["label"], r["nx"], r["particles"], r["wall"], r["rate"], r["err"], r["e_end"], r["bz2"], r["dT"]))
    lines.append("")
    for nx in nxs:
        a = next(r for r in rows if r["nx"] == nx and r["label"] == "LESPH + recon")
        c = next(r for r in rows if r["nx"] == nx and "iso" in r["label"])
        lines.append("nx %d: aniso/iso E_kin at %.2f t_buoy = %.2f (a pure linear mode against a stable one: "
                     "exp(%.2f t/t_buoy) = %.1f)" % (nx, tend, a["e_end"] / c["e_end"], theory,
                                                    math.exp(theory * tend)))
    lines.append("")
    lines.append("What the numbers mean, and why the rate is not the linear one at these sizes: "
                 "examples/mti/README.md (the linear test) and examples/mti/results/HISTORY.md.")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for lab, _ in VARIANTS:
            rs = [r for r in rows if r["label"] == lab]
            ax.loglog([r["wall"] for r in rs], [max(r["err"], 1e-3) for r in rs], "o-", label=lab)
        ax.set_xlabel("wall time (s, one core)")
        ax.set_ylabel("|2 sigma t_b - theory| / theory")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, "mti_error.png"), dpi=110)
        lines.append("")
        lines.append("![growth-rate error against wall time](mti_error.png)")
    except ImportError:
        pass
    write_report(os.path.join(args.out, "mti_report.md"), lines)


if __name__ == "__main__":
    main()
