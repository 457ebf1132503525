"""Section 5: the Sedov-Taylor blast (examples/sedov): SPH, LESPH and LESPH + recon, the shock
radius, the peak density and L1 of rho against the similarity solution (the example's
sedov_analysis.py)."""

from .core import BEST, VARIANTS, dump_time, example_module, finite, run, vlabel
from .markdown import legend

HEADLINE = ("L1_rho", "L1_rho")
COLS = [("particles", "particles", "%d"), ("steps", "steps", "%d"), ("growths", "cutoff growths", "%d"),
        ("cutoff_factor", "cutoff factor", "%.2f"), ("loop_time", "wall (s)", "%.2f"),
        ("us_pps", "us/(particle step)", "%.1f"), ("R_sim", "R(t)", "%.4f"),
        ("err_peak", "err r_peak", "%+.3f"), ("err_half", "err r_half", "%+.3f"),
        ("rho_peak", "rho_peak (exact 4)", "%.3f"), ("L1_rho", "L1 rho", "%.3e"),
        ("dE_rel", "energy drift", "%.2e"), ("momentum", "abs(momentum)", "%.1e")]
# Sedov variants (SPH, LESPH, LESPH + recon) and the fixed injection radius of the N = 32 runs
# (2 h0 at N = 16, the default radius there; the default 2 h0 at N = 32 costs >= 8 min a run)
SEDOV_VARIANTS = [("sph", "no"), ("lesph", "no"), ("lesph", "yes")]
RINJ_ABS = "0.155"
# (N, extra -var settings) per mode; smoke: N = 16 to t = 0.01 (2.2 s)
RUNS = {"full": [(16, {}), (32, {"rinj_abs": RINJ_ABS})], "quick": [(16, {})], "issue": [(16, {})],
        "smoke": [(16, {"tend": "0.01"})]}


def tag(p):
    t = "sedov_N%s_%s_recon%s_n%s" % (p["N"], p["gradient"], p["recon"], p["nngb"])
    if "rinj_abs" in p:
        t += "_r%s" % p["rinj_abs"]
    return t


def npart(p):
    return int(p["N"]) ** 3


def cost(p):
    """Rough single-core seconds. N = 16: 7.6-8.4 s process wall (57-67 steps, the cutoff grows to
    2.6 x); N = 32 with rinj_abs 0.155: 112-142 s (75-91 steps, cutoff 3.5-3.9 x, ~45 us per
    particle-step)."""
    N = float(p["N"])
    t = 8.0 * (N / 16.0) ** 4
    if "tend" in p and float(p["tend"]) < 0.05:
        # tend 0.01 (the smoke run): 17 steps, 2.2 s against 7.6 s for tend 0.05
        t = 0.5 + (t - 0.5) * 0.25 * float(p["tend"]) / 0.01
    return t


def mem(p, npart):
    """Bytes a run needs: the cutoff grows to 2.6-3.9 mean-density supports, so the neighbour lists
    hold thousands of candidates a particle (17 kB per particle at N = 16, allowed 60 kB)."""
    return 6.0e4 * npart + 2.0e8


def plan(mode):
    return [run("sedov", N=N, gradient=g, recon=r, nngb=64, **extra)
            for N, extra in RUNS[mode] for g, r in (SEDOV_VARIANTS if mode != "smoke" else [BEST])]


def analyse(res):
    """sedov_analysis.analyse at the time in <tag>.time: the shock radii, the peak density, L1_rho
    and the binned profile."""
    dump = res["dump"]
    t = dump_time(dump)
    res["t_end"] = t
    sa = example_module("sedov", "sedov_analysis")
    a, prof = sa.analyse(dump, t)
    for k in ("R_sim", "r_peak", "err_peak", "r_half", "err_half", "rho_peak", "rho_peak_exact",
              "L1_rho", "xi0", "dr"):
        res[k] = float(a[k])
    res["profile"] = {"rc": [float(x) for x in prof["rc"]], "rb": [float(x) for x in prof["rb"]]}


def section(rep):
    rs, d = rep.begin("sedov", "## 5. Sedov-Taylor blast")
    if not rs:
        return
    Ns = sorted({int(r["params"]["N"]) for r in rs})
    rep.w("`examples/sedov/in.sedov` (README there; tests.md §5): unit periodic box of N^3 glass particles, "
          "rho0 = 1, v = 0, gamma = 5/3, background u = %s, blast energy E = %s deposited at the centre with "
          "kernel weights (`inject %s`) within r_inj (default %s h0 = one mean-density support, 0.155 at "
          "N = 16; the N = 32 runs use the fixed `rinj_abs %s`, the same radius, since 2 h0 at N = 32 "
          "costs >= 8 min a run); %s neighbours, courant %s, tend = %s (similarity radius R = 0.348; the "
          "run stops at the first step with time >= tend and the analysis uses that time). The neighbour "
          "cutoff grows during the run as the centre empties (`cutoff auto 1.5`: `growths`, final `cutoff "
          "factor` = cutoff / mean-density support 2 h0). Analysis: `examples/sedov/sedov_analysis.py` (`analyse`): the particles' density "
          "binned in r (dr = 0.01); **r_peak** = radius of the binned density maximum (parabola through "
          "the top three bins), **r_half** = outwards from the peak, where the binned density falls to "
          "(rho0 + rho_peak)/2 (the middle of the smoothed jump); errors (r - R)/R against R(t) = xi0 "
          "(E t^2/rho0)^(1/5), xi0 = 1.15167; L1_rho = particle mean of |rho - rho_exact(r)| over r < 0.5 "
          "(similarity profile; exact peak density 4). Wall time: the run's `Loop time`."
          % (d.get("ubg"), d.get("E"), d.get("inject"), d.get("rinj"), RINJ_ABS, d.get("nngb"),
             d.get("courant"), d.get("tend")))
    rep.w()
    rows = []
    for N in Ns:
        for g, rc in SEDOV_VARIANTS + [v for v in VARIANTS if v not in SEDOV_VARIANTS]:
            for r in rep.sel("sedov", N=N, gradient=g, recon=rc):
                rinj = r["params"].get("rinj_abs", "%s h0" % d.get("rinj"))
                rows.append(([vlabel(g, rc), str(N), rinj, r["params"].get("tend", d.get("tend"))], r))
    rep.gtable(["variant", "N", "r_inj", "tend"], rows, COLS)
    facts = []
    for N in Ns:
        ok = [r for r in rep.sel("sedov", N=N) if rep.ok(r)]
        if len(ok) > 1:
            b = min(ok, key=lambda r: abs(r["err_half"]) if finite(r["err_half"]) else 1e9)
            c = min(ok, key=lambda r: r["L1_rho"])
            facts.append("- N = %d: smallest |err r_half| %s (%+.1f %%), smallest L1 rho %s (%.3e); r_peak "
                         "errors %s." % (N, vlabel(b["params"]["gradient"], b["params"]["recon"]),
                                         100 * b["err_half"], vlabel(c["params"]["gradient"],
                                                                     c["params"]["recon"]), c["L1_rho"],
                                         ", ".join("%s %+.1f %%" % (vlabel(r["params"]["gradient"],
                                                                         r["params"]["recon"]),
                                                                  100 * r["err_peak"]) for r in ok)))
    for g, rc in SEDOV_VARIANTS:
        ok = sorted([r for r in rep.sel("sedov", gradient=g, recon=rc) if rep.ok(r)],
                    key=lambda r: int(r["params"]["N"]))
        if len(ok) > 1:
            facts.append("- %s, N = %s: peak density %s, L1 rho %s, err r_half %s." % (
                vlabel(g, rc), " -> ".join(r["params"]["N"] for r in ok),
                " -> ".join("%.2f" % r["rho_peak"] for r in ok),
                " -> ".join("%.3f" % r["L1_rho"] for r in ok),
                " -> ".join("%+.1f %%" % (100 * r["err_half"]) for r in ok)))
    good = [r for r in rs if rep.ok(r)]
    if good:
        facts.append("- Largest |energy drift| %.2e (the KDK truncation error of the first steps, second "
                     "order in dt per the example's README), largest |momentum| %.1e over %d run(s)." % (
                         max(abs(r["dE_rel"]) for r in good), max(abs(r.get("momentum", 0.0)) for r in good),
                         len(good)))
    rep.facts(facts, "Observations (computed from the table):")
    if any(r.get("profile") for r in good):
        profiles(rep, Ns)


def profiles(rep, Ns):
    """The binned density profiles against the similarity solution."""
    import numpy as np
    plt = rep.plt
    sa = example_module("sedov", "sedov_analysis")
    _, lam, G, _, _ = sa.sedov_profile(5.0 / 3.0)
    fig, axs = plt.subplots(1, len(Ns), figsize=(6.5 * len(Ns), 4.3), constrained_layout=True,
                            squeeze=False)
    for N, ax in zip(Ns, axs[0]):
        R = None
        for (g, rc), col in zip(SEDOV_VARIANTS, ("C0", "C2", "C3")):
            for r in rep.sel("sedov", N=N, gradient=g, recon=rc):
                if not (rep.ok(r) and r.get("profile")):
                    continue
                ax.plot(r["profile"]["rc"], r["profile"]["rb"], "-", color=col, lw=1.3,
                        label="%s (r_half %+.1f %%)" % (vlabel(g, rc), 100 * r["err_half"]))
                ax.axvline(r["r_half"], color=col, ls="--", lw=0.8)
                R = r["R_sim"]
        if R is not None:
            ax.plot(np.concatenate([lam, [1.0, max(1.6, 0.5 / R)]]) * R, np.concatenate([G, [1.0, 1.0]]),
                    "k-", lw=1,
                    label="similarity solution, R = %.4f" % R)
            ax.axvline(R, color="k", ls=":", lw=1)
        ax.set_xlim(0, 0.5)
        ax.set_xlabel("r")
        ax.set_ylabel("binned density (dr = 0.01)")
        ax.set_title("Sedov, N = %d (dashed: r_half)" % N)
        ax.grid(alpha=0.3)
        legend(ax, fontsize=7, loc="upper left")
    rep.image("sedov profiles", rep.savefig(fig, "sedov_profiles.png"))
