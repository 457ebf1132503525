"""Section 6: the hydrostatic atmosphere (examples/hydrostatic): it should stay at rest; max |v|/c_s
at each buoyancy time from the input's HIST lines, the energy drift, and with conduction the
temperature contrast across the band."""

import os

from .core import REPO, VARIANTS, finite, fmt, input_defaults, run, vlabel
from .markdown import legend

HEADLINE = ("max|v|/cs", "mach_max")
analyse = None                          # the RESULT and HIST lines are the measurement
# hydrostatic atmosphere runs: (nx, gradient, recon, conduct, extra -var settings). A run to the
# input's tend (5 t_buoy, ~3700 steps at nx = 8) costs 38-55 s here since the half-list force pass
# (session 3), so quick runs all four variants to 5 t_buoy (tests.md §5; ~100 s wall on 2 cores);
# full adds conduction
HS_QUICK = [(8, g, r, "0", {}) for g, r in VARIANTS]
HS_FULL = [(8, g, r, "0", {}) for g, r in VARIANTS] + [(8, "lesph", "yes", "1", {})]
HS_SMOKE = [(8, "lesph", "yes", "0", {"tend": "1.7320508"})]      # to one buoyancy time
RUNS = {"full": HS_FULL, "quick": HS_QUICK, "issue": HS_QUICK, "smoke": HS_SMOKE}


def ready():
    """The hydrostatic example is used once its input and README are there."""
    d = os.path.join(REPO, "examples", "hydrostatic")
    return os.path.exists(os.path.join(d, "in.hydrostatic")) and os.path.exists(os.path.join(d, "README.md"))


def tag(p):
    return "hs_nx%s_%s_recon%s_c%s_n%s" % (p["nx"], p["gradient"], p["recon"], p["conduct"], p["nngb"])


def npart(p):
    return 36 * int(p["nx"]) ** 2                  # nx x 9 x 4 nx (frozen layer included)


def cost(p):
    """Rough single-core seconds: nx = 8, 5 t_buoy: ~3700 steps, 111-132 s Loop time (13-15 us per
    particle-step), steps ~ nx."""
    nx = float(p["nx"])
    tend = float(p.get("tend", input_defaults("hydrostatic").get("tend", 8.66)))
    cond = 1.55 if p.get("conduct") == "1" else 1.0
    steps = 3700.0 * (nx / 8.0) * tend / 8.660254
    return 1.0 + npart(p) * steps * 14.0e-6 * cond


def plan(mode):
    if not ready():
        return []
    return [run("hydrostatic", nx=nx, gradient=g, recon=r, conduct=c, nngb=64, **extra)
            for nx, g, r, c, extra in RUNS[mode]]


def section(rep):
    rs, d = rep.begin("hydrostatic", "## 6. Hydrostatic atmosphere")
    if not rs:
        return
    plt = rep.plt
    rep.w("`examples/hydrostatic/in.hydrostatic` (README there; tests.md §5, the MTI background of §4 "
          "without a seed): two mirror-image stratified boxes about a frozen layer at z = 0 (gravity g = 1 "
          "towards it; isothermal below |z| = L/2, the unstable layer T = 1 - zeta/3 up to 3L/2, isothermal "
          "above; L = 0.1, nx particles along x, 9 along y, 4 nx along z, density by particle mass), "
          "gamma = 5/3, `pair_style hypdiff/hydro` with %s neighbours, courant %s, tend = %s (5 buoyancy "
          "times t_buoy = sqrt(3); runs with another tend say so in the table). It should stay at rest: the table gives max |v|/c_s over the fluid "
          "(c_s per particle) at each t_buoy as the input's HIST lines report it, the relative drift of the "
          "total energy (kinetic + thermal + potential), max |du|/u against the initial profile, and with "
          "conduction (`conduct 1`: fix hypdiff/diffusion on u, kappa_par = %s along x) the temperature "
          "contrast across the band over its initial value (dTband: 1 while the profile holds). Wall "
          "time: the sum of the segments' `Loop time`."
          % (d.get("nngb"), d.get("courant"), d.get("tend"), d.get("kappa")))
    rep.w()
    cols = [("particles", "particles", "%d"), ("fluid", "fluid", "%d"), ("steps", "steps", "%d"),
            ("loop_time", "wall (s)", "%.2f"), ("us_pps", "us/(particle step)", "%.2f"),
            ("mach_max", "max abs(v)/c_s at the end", "%.3e"), ("dE_rel", "energy drift", "%.2e"),
            ("ie_change", "thermal energy change", "%.2e"), ("dumax", "max abs(du)/u", "%.2e"),
            ("dTband", "dTband", "%.4f")]
    rows = []
    order = sorted(rs, key=lambda r: (int(r["params"]["nx"]), r["params"]["conduct"],
                                      VARIANTS.index((r["params"]["gradient"], r["params"]["recon"]))))
    for r in order:
        p = r["params"]
        rows.append(([vlabel(p["gradient"], p["recon"]), "yes" if p["conduct"] == "1" else "no", p["nx"],
                      p.get("tend", d.get("tend"))], r))
    rep.gtable(["variant", "conduction", "nx", "tend"], rows, cols)
    # max |v|/c_s against time
    ks = sorted({int(h["k"]) for r in rs if rep.ok(r) for h in r.get("hist", []) if "k" in h})
    if ks:
        rep.w("max |v|/c_s against time (HIST lines; t in units of t_buoy, the first step at or after "
              "each multiple):")
        rep.w()
        rep.w("| variant | conduction | nx | " + " | ".join("t = %d t_buoy" % k for k in ks) + " |")
        rep.w("|" + "---|" * (3 + len(ks)))
        for lead, r in rows:
            if not rep.ok(r):
                rep.w("| %s | FAILED |" % " | ".join(lead[:3]) + " |" * len(ks))
                continue
            byk = {int(h["k"]): h for h in r.get("hist", []) if "k" in h}
            rep.w("| %s | %s |" % (" | ".join(lead[:3]), " | ".join(
                fmt(byk[k].get("mach"), "%.3e") if k in byk else "-" for k in ks)))
        rep.w()
    good = [r for r in rs if rep.ok(r)]
    facts = []
    if good:
        hi = max(good, key=lambda r: r["mach_max"])
        lo = min(good, key=lambda r: r["mach_max"])
        facts.append("- max |v|/c_s at the end: %.2e (%s) to %.2e (%s); largest |energy drift| %.2e." % (
            lo["mach_max"], vlabel(lo["params"]["gradient"], lo["params"]["recon"]) +
            (" + conduction" if lo["params"]["conduct"] == "1" else ""), hi["mach_max"],
            vlabel(hi["params"]["gradient"], hi["params"]["recon"]) +
            (" + conduction" if hi["params"]["conduct"] == "1" else ""),
            max(abs(r["dE_rel"]) for r in good)))
        for r in good:
            m = [h["mach"] for h in r.get("hist", []) if "k" in h and finite(h.get("mach"))]
            if len(m) >= 3:
                facts.append("- %s%s, nx = %s: max |v|/c_s %s over t = 1..%d t_buoy (%s)." % (
                    vlabel(r["params"]["gradient"], r["params"]["recon"]),
                    " + conduction" if r["params"]["conduct"] == "1" else "", r["params"]["nx"],
                    "between %.2e and %.2e" % (min(m), max(m)), len(m),
                    "bounded: the last value is within 1.5x the first" if m[-1] <= 1.5 * m[0]
                    else "growing: the last is %.1fx the first" % (m[-1] / m[0])))
    rep.facts(facts, "Observations (computed from the tables):")
    fig, ax = plt.subplots(figsize=(7, 4.3), constrained_layout=True)
    drawn = False
    for lead, r in rows:
        h = [h for h in r.get("hist", []) if "k" in h and finite(h.get("mach"))] if rep.ok(r) else []
        if not h:
            continue
        drawn = True
        ax.semilogy([x["t/tbuoy"] for x in h], [x["mach"] for x in h], "o-",
                    label="%s%s, nx = %s" % (lead[0], " + conduction" if lead[1] == "yes" else "", lead[2]))
    if drawn:
        ax.set_xlabel("t / t_buoy")
        ax.set_ylabel("max |v| / c_s (fluid)")
        ax.set_title("hydrostatic atmosphere: velocity noise")
        ax.grid(True, which="both", alpha=0.3)
        legend(ax, fontsize=8)
    rep.figure(fig, drawn, "hydrostatic velocity noise", "hydrostatic_mach.png")
