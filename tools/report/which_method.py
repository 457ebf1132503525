#!/usr/bin/env python3
"""The report's "which method when" section (issue 12 §2): hyperbolic diffusion (speed sound f)
against explicit parabolic and RKL2 super-time-stepping on the coupled test with an exact
answer, the isobaric thermal (entropy) mode with conduction along k (examples/thermal_mode).

It reads the crossover sweep of tools/thermal/sweep.py (examples/thermal_mode/results/sweep.json:
one run per method and D/(h c_s), its fitted decay rate against the Fourier closure's and the
closure's own exact rate, and LAMMPS' loop time) and writes

  <out>/README.md          error against wall time per method and D; the fastest method within
                           an error budget; the crossover in D/(h c_s); the speed-up at the
                           largest D; the issue's target, met or not, with the numbers and why
  <out>/which_method.png   |error vs Fourier| against loop time, one colour per D, one marker
                           per method

  /usr/bin/python3 tools/report/which_method.py                      # -> report/which_method
  /usr/bin/python3 tools/report/which_method.py --sweep other.json --out /tmp/wm

New runs come from tools/thermal/sweep.py (about 22 min of one core); this script only reads.
"""
import argparse
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
LABEL = {"hyp1": "hyperbolic, speed sound 1", "hyp3": "hyperbolic, speed sound 3",
         "parabolic": "explicit parabolic", "rkl2": "parabolic RKL2"}
BUDGETS = (0.01, 0.05, 0.2)    # |rate error against Fourier| budgets of the equal-error table


def fastest_within(rows, budget):
    ok = [r for r in rows if abs(r["err_fourier"]) <= budget]
    return min(ok, key=lambda r: r["loop_time"]) if ok else None


def analyse(rows):
    by_D = {}
    for r in rows:
        if not r.get("failed"):
            by_D.setdefault(r["D"], {})[r["name"]] = r
    return dict(sorted(by_D.items()))


def write(sweep, out):
    by_D = analyse(sweep["rows"])
    L = []
    L.append("# Which method when: hyperbolic against parabolic conduction (issue 12 §2)\n")
    L.append("Command: `/usr/bin/python3 tools/report/which_method.py` on the sweep of "
             "`tools/thermal/sweep.py` (`examples/thermal_mode/results/sweep.json`; each run's command "
             "line is in it). The test: an isobaric temperature perturbation in a uniform gas with "
             "conduction along k (hydro on), the decay rate of the entropy mode against the exact root "
             "of the linearised Euler equations with Fourier conduction (`tools/thermal/thermal_mode.py`, "
             f"derived and unit-tested there). Wavelength {sweep['nlambda']} particle spacings, "
             "16384 particles, LESPH + recon, one serial process per run; wall time = LAMMPS' loop time. "
             "The sweep ran on the build of session 6 (before the half pair list, which made the "
             "hyperbolic and the parabolic step alike about 1.4x faster: bench/results/versions.md), "
             "so the ratios between methods stand.\n")
    L.append("## Error against wall time\n")
    L.append("| D/(h c_s) | method | error vs Fourier | error vs own closure | loop time [s] | steps | "
             "speed-up vs explicit |")
    L.append("|---|---|---|---|---|---|---|")
    for D, m in by_D.items():
        base = m.get("parabolic")
        for name in ("hyp1", "hyp3", "parabolic", "rkl2"):
            if name not in m:
                continue
            r = m[name]
            sp = base["loop_time"] / r["loop_time"] if base else float("nan")
            L.append(f"| {D:g} | {LABEL[name]} | {r['err_fourier']:+.4f} | {r['err_own']:+.4f} | "
                     f"{r['loop_time']:.1f} | {r['steps']} | {sp:.2f} |")
    L.append("")
    L.append("## At equal error: the fastest method within an error budget\n")
    L.append("| D/(h c_s) | " + " | ".join(f"|err| <= {b:g}" for b in BUDGETS) + " |")
    L.append("|---|" + "---|" * len(BUDGETS))
    for D, m in by_D.items():
        cells = []
        for b in BUDGETS:
            f = fastest_within(list(m.values()), b)
            cells.append(f"{LABEL[f['name']]} ({f['loop_time']:.1f} s)" if f else "none")
        L.append(f"| {D:g} | " + " | ".join(cells) + " |")
    L.append("")
    # crossover and the largest D
    L.append("## The crossover, and the largest D\n")
    cross = [D for D, m in by_D.items() if "hyp1" in m and "parabolic" in m
             and m["hyp1"]["loop_time"] < m["parabolic"]["loop_time"]]
    cross_rkl2 = [D for D, m in by_D.items() if "hyp1" in m and "rkl2" in m
                  and m["hyp1"]["loop_time"] < m["rkl2"]["loop_time"]]
    equal_err = [D for D, m in by_D.items() for h in ("hyp1", "hyp3") if h in m and "parabolic" in m
                 and m[h]["loop_time"] < m["parabolic"]["loop_time"]
                 and abs(m[h]["err_fourier"]) <= abs(m["parabolic"]["err_fourier"])]
    Dmax = max(by_D)
    m = by_D[Dmax]
    L.append(f"- Hyperbolic (speed sound 1) is faster than explicit parabolic from D/(h c_s) = "
             f"{min(cross):g} on (sweep points {', '.join(f'{d:g}' for d in cross)}), and faster than RKL2 "
             f"at {', '.join(f'{d:g}' for d in cross_rkl2) or 'no D'}." if cross else
             "- Hyperbolic is not faster than explicit parabolic at any D of the sweep.")
    L.append(f"- At equal or better error than explicit parabolic it is faster at: "
             f"{', '.join(f'{d:g}' for d in sorted(set(equal_err))) or 'no D of the sweep'}.")
    for name in ("hyp1", "hyp3", "rkl2"):
        if name in m:
            r = m[name]
            L.append(f"- At D/(h c_s) = {Dmax:g}: {LABEL[name]} {m['parabolic']['loop_time'] / r['loop_time']:.1f}x "
                     f"faster than explicit parabolic, error vs Fourier {r['err_fourier']:+.3f} "
                     f"(explicit: {m['parabolic']['err_fourier']:+.4f}).")
    L.append("")
    L.append("## The issue's target, and why it is not met\n")
    ten = [D for D in by_D if D >= 10]
    met = [D for D in ten for h in ("hyp1", "hyp3") if h in by_D[D] and "parabolic" in by_D[D]
           and by_D[D]["parabolic"]["loop_time"] / by_D[D][h]["loop_time"] >= 5
           and abs(by_D[D][h]["err_fourier"]) <= abs(by_D[D]["parabolic"]["err_fourier"])
           and ("rkl2" not in by_D[D] or by_D[D][h]["loop_time"] <= by_D[D]["rkl2"]["loop_time"])]
    L.append("Target: at D/(h c_s) >= 10, hyperbolic >= 5x faster than explicit parabolic at equal or "
             "better error, and not slower than RKL2. "
             + ("**Met** at D = " + ", ".join(f"{d:g}" for d in met) + "." if met else
                "**Not met** at any D >= 10 of the sweep."))
    if not met:
        D10 = min(ten) if ten else Dmax
        m10 = by_D[D10]

        def speedup(mm, n):
            return mm["parabolic"]["loop_time"] / mm[n]["loop_time"] if n in mm else float("nan")

        def gap(mm, n):    # closure gap: the closure's own exact rate against Fourier's
            r = mm[n]
            g = r["sigma_own"] / r["sigma_fourier"] - 1.0
            return f"{100 * g:+.1f} %" + (" (a damped heat wave)" if abs(r.get("sigma_own_im", 0.0)) > 0 else "")

        kh = sweep["rows"][0]["k"] * sweep["rows"][0]["h"]
        cap = {d: 0.75 * math.sqrt(5.0 / 3.0 * d) / kh for d in (0.01, 0.05)}
        L.append("")
        L.append(f"- The step is not the problem: with `speed sound 1` the hyperbolic run takes the hydro's "
                 f"step at every D, so its speed-up over explicit parabolic grows as D "
                 f"({speedup(m10, 'hyp1'):.1f}x at D = {D10:g}, {speedup(m, 'hyp1'):.1f}x at {Dmax:g}). RKL2 "
                 f"takes the same step with {m10['rkl2']['stages']:.0f} stages at D = {D10:g} and "
                 f"{m['rkl2']['stages']:.0f} at {Dmax:g} ({speedup(m10, 'rkl2'):.1f}x and {speedup(m, 'rkl2'):.1f}x).")
        L.append(f"- The error is: the telegraph closure with signal speed f c_s is not Fourier's. Its "
                 f"exact rate differs from Fourier's by the closure gap ({gap(m10, 'hyp1')} at D = {D10:g}, "
                 f"{gap(m, 'hyp1')} at {Dmax:g} with f = 1), which no resolution of the run removes; f = 3 "
                 f"shrinks it ({gap(m10, 'hyp3')}, {gap(m, 'hyp3')}) but takes a 3x smaller step "
                 f"({speedup(m10, 'hyp3'):.1f}x at D = {D10:g}, {speedup(m, 'hyp3'):.1f}x at {Dmax:g}). The "
                 "hyperbolic gain over explicit parabolic is the step ratio (0.3/f)/(0.4/D); holding the "
                 "closure within delta of Fourier needs D k h/f <~ sqrt(gamma delta), so the gain at a "
                 "given error is capped at ~0.75 sqrt(gamma delta)/(k h), whatever D "
                 f"(examples/thermal_mode/README.md): here (k h = {kh:.4f}) {cap[0.01]:.1f}x at delta = 1 % "
                 f"and {cap[0.05]:.1f}x at 5 %, while RKL2's cost grows only as sqrt(D) (its stages).")
        L.append("- RKL2 has no closure error: it is the parabolic equation, stable at the hydro step. "
                 "Where Fourier's law is the physics wanted, it is the method (the equal-error table). "
                 "Hyperbolic conduction is the method where the telegraph closure is itself wanted "
                 "(causal, flux-limited conduction: the paper's case), at wavelengths long enough that "
                 "k h D/f stays below the budget, or where its one evaluation per step beats RKL2's "
                 "stages and the closure error is acceptable.")
    L.append("")
    L.append("![error vs time](which_method.png)\n")
    # the MTI with strong conduction (tools/report/mti_methods.py writes mti_methods.md here)
    mti = os.path.join(out, "mti_methods.md")
    if os.path.exists(mti):
        with open(mti) as fh:
            body = fh.read().split("\n", 1)[1]
        L.append("## The MTI with strong conduction: the same three methods where the parabolic step is far "
                 "below the hydro's")
        L.append(body.strip() + "\n")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "README.md"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    plot(by_D, os.path.join(out, "which_method.png"))
    return met, cross


def plot(by_D, png):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot")
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    marker = {"hyp1": "o", "hyp3": "s", "parabolic": "^", "rkl2": "D"}
    colours = plt.cm.viridis([i / max(1, len(by_D) - 1) for i in range(len(by_D))])
    for c, (D, m) in zip(colours, by_D.items()):
        for name, r in m.items():
            ax.loglog(r["loop_time"], max(abs(r["err_fourier"]), 1e-5), marker[name], color=c, ms=8)
        ax.plot([], [], "-", color=c, label=f"D/(h c_s) = {D:g}")
    for name, mk in marker.items():
        ax.plot([], [], mk, color="gray", label=LABEL[name])
    ax.set_xlabel("LAMMPS loop time [s] (one core)")
    ax.set_ylabel("|decay-rate error| against Fourier")
    ax.set_title("Thermal mode, 256 spacings per wavelength")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sweep", default=os.path.join(ROOT, "examples", "thermal_mode", "results", "sweep.json"))
    ap.add_argument("--out", default=os.path.join(ROOT, "report", "which_method"))
    a = ap.parse_args()
    with open(a.sweep) as fh:
        sweep = json.load(fh)
    met, cross = write(sweep, a.out)
    print(f"wrote {os.path.relpath(os.path.join(a.out, 'README.md'), ROOT)}; target met at D = {met or 'none'}; "
          f"hyperbolic faster than explicit from D = {min(cross) if cross else 'none'}")


if __name__ == "__main__":
    main()
