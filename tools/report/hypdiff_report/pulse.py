"""Section 3: the anisotropic Gaussian pulse (examples/pulse): four variants, the neighbour number
and the explicit parabolic baseline; the spreading across B."""

from . import diffusion
from .core import BEST, VARIANTS, binned, input_defaults, read_dump, vlabel
from .markdown import legend

HEADLINE = ("L1", "L1")
INITIAL_RANGE = (1.0, 2.0)              # u of the initial condition (the courant scan's bounds)
analyse = None                          # the RESULT line is the measurement
SETTINGS = {
    "full": dict(N=[16, 24, 32, 48, 64], nngb_N=[16, 24, 32], par_N=[16, 24, 32, 48, 64], scan_N=16),
    "quick": dict(N=[16, 24, 32, 48], nngb_N=[16, 24], par_N=[16, 24, 32, 48], scan_N=16),
    "issue": dict(N=[16, 24, 32, 48], nngb_N=[16, 24], par_N=[16, 24, 32, 48], scan_N=16),
    "smoke": dict(N=[8], nngb_N=[], par_N=[8], scan_N=8),
}


def tau():
    return input_defaults("pulse")["tau"]


def tag(p):
    return "pulse_N%s_%s_recon%s_n%s_tau%s_%s" % (p["N"], p["gradient"], p["recon"], p["nngb"], p["tau"], p["mode"])


def npart(p):
    return int(p["N"]) ** 3


def cost(p):
    return diffusion.cost(p, npart(p), 16.0, 26.0, 0.1, 65.0, 0.01)


def plan(mode):
    S = SETTINGS[mode]
    hyp = dict(nngb=64, tau=tau(), mode="hyperbolic")
    runs = diffusion.variant_runs("pulse", S["N"], VARIANTS if mode != "smoke" else [BEST], **hyp)
    runs += diffusion.nngb_runs("pulse", S["nngb_N"], hyp)
    return runs + diffusion.parabolic_runs("pulse", mode, S["scan_N"], S["par_N"], hyp)


def section(rep):
    rs, d = rep.begin("pulse", "## 3. Anisotropic Gaussian pulse")
    if not rs:
        return
    pt = tau()
    rep.w("N^3 glass in the unit periodic box, u = 1 + exp(-|x - x_c|^2 / (2 sigma0^2)), sigma0 = %s, "
          "B along x, kappa_par = %s, kappa_perp = 0, tau = %s, t_end = %s, courant %s. "
          "`sigma_perp` = transverse rms width of u - 1 over sigma0 (exact: 1)."
          % (d["sigma0"], d["kappa"], pt, d["tend"], d["courant"]))
    rep.w()
    base = dict(mode="hyperbolic", nngb=64, tau=pt)
    best = dict(gradient=BEST[0], recon=BEST[1], mode="hyperbolic", tau=pt)
    extra = [("sigma_perp", "sigma_perp", "%.4f"), ("dE_rel", "dE/E", "%.1e")]
    Ns = sorted({int(r["params"]["N"]) for r in rep.sel("pulse", scan=False)})
    rep.w("### Variants (64 neighbours)")
    rep.w()
    diffusion.variants_table(rep, "pulse", Ns, base, extra)
    par_all = diffusion.par_runs(rep, "pulse")
    groups = [(vlabel(g, rc), rep.sel("pulse", gradient=g, recon=rc, **base)) for g, rc in VARIANTS]
    nn = [r for r in rep.sel("pulse", **best) if r["params"]["nngb"] != "64"]
    ngroups = []
    for n in diffusion.NNGB_SET:
        if n == 64:
            continue
        rs = rep.sel("pulse", nngb=n, **best)
        if rs:
            ngroups.append(("LESPH + recon, %d neighbours" % n, rs))
    if nn:
        rep.w("### Neighbour number, LESPH + recon")
        rep.w()
        diffusion.compare_table(rep, "pulse", "neighbours", "nngb", diffusion.NNGB_SET,
                                sorted({int(r["params"]["N"]) for r in nn}), extra, **best)
    rep.w("Convergence:")
    rep.w()
    slopes = rep.conv_table("pulse", groups + ngroups + [("parabolic (LESPH + recon)", par_all)])
    if par_all:
        diffusion.baseline_section(rep, "pulse", par_all, base, extra, "64 neighbours")
    # findings
    facts = []
    full = diffusion.complete_Ns(rep, "pulse", Ns, base)
    if full:
        N = full[-1]
        vals = {(g, rc): rep.one("pulse", N=N, gradient=g, recon=rc, **base)["L1"] for g, rc in VARIANTS}
        k = min(vals, key=vals.get)
        facts.append("- At N = %d (largest N with all four variants) the smallest L1 is %s (%.3e)." % (
            N, vlabel(*k), vals[k]))
    for label, p in slopes.items():
        if p is not None:
            facts.append("- %s: fitted p = %.2f." % (label, p))
    for r in par_all:
        h = rep.one("pulse", N=r["params"]["N"], gradient=BEST[0], recon=BEST[1], **base)
        if rep.ok(h) and rep.ok(r):
            facts.append("- N = %s, LESPH + recon: sigma_perp hyperbolic %.4f, parabolic %.4f (exact 1; "
                         "spreading across B)." % (r["params"]["N"], h["sigma_perp"], r["sigma_perp"]))
    rep.facts(facts, "Observations (tests.md §3: LESPH + recon should converge with N, the others hit a "
                     "glass-noise floor):")
    cg = diffusion.variant_groups(rep, "pulse", base, par_all)
    for (label, rs), st in zip(ngroups, ("d:", "v:")):
        cg.append((label, rs, st))
    diffusion.figures(rep, "pulse", cg)
    profiles(rep, base, par_all, full)


def profiles(rep, base, par_all, full):
    """Profiles along and across B (full: the N with all four variants)."""
    import numpy as np
    plt = rep.plt
    fig, axs = plt.subplots(1, 3, figsize=(16, 4.3), constrained_layout=True)
    have = False

    def prof(r, ax, label, along, style=".-", exact=False, exact_label="exact"):
        dd = read_dump(r.get("dump")) if rep.ok(r) else None
        if dd is None:
            return False
        N = float(r["params"]["N"])
        a, b, c = ("x", "y", "z") if along == "x" else ("y", "x", "z")
        m = np.hypot(dd[b] - 0.5, dd[c] - 0.5) < 1.0 / N
        edges = np.linspace(0.0, 1.0, int(N) + 1)
        cc, u = binned(dd[a][m], dd["d_u"][m], edges)
        ax.plot(cc, u, style, lw=1, ms=3, label=label)
        if exact:
            cc, e = binned(dd[a][m], dd["c_err"][m], edges)
            ax.plot(cc, e, "k-", lw=1.3, label=exact_label)
        return True

    if full:
        N = full[-1]
        for k, (g, rc) in enumerate(VARIANTS):
            have |= prof(rep.one("pulse", N=N, gradient=g, recon=rc, **base), axs[0], vlabel(g, rc), "x",
                         exact=(k == 3))
            prof(rep.one("pulse", N=N, gradient=g, recon=rc, **base), axs[2], vlabel(g, rc), "y",
                 exact=(k == 3))
        rp = [r for r in par_all if int(r["params"]["N"]) == N]
        if rp:
            prof(rp[0], axs[0], "parabolic (LESPH + recon)", "x", style="k^:")
            prof(rp[0], axs[2], "parabolic (LESPH + recon)", "y", style="k^:")
        axs[0].set_title("along B (x), N = %d" % N)
        axs[2].set_title("across B (y), N = %d" % N)
    best = sorted(rep.sel("pulse", gradient=BEST[0], recon=BEST[1], **base), key=lambda r: int(r["params"]["N"]))
    for k, r in enumerate(best):
        have |= prof(r, axs[1], "N = %s" % r["params"]["N"], "x", exact=(k == len(best) - 1),
                     exact_label="exact (N = %s particles)" % r["params"]["N"])
    axs[1].set_title("LESPH + recon along x, resolution")
    for ax in axs:
        ax.set_ylabel("u (means in bins of 1/N, within 1/N of the axis)")
        legend(ax, fontsize=7)
        ax.grid(alpha=0.3)
    axs[0].set_xlabel("x")
    axs[1].set_xlabel("x")
    axs[2].set_xlabel("y")
    if have:
        rep.w("Profiles through the pulse centre (particles within 1/N of the axis), with the exact "
              "solution at the same particles:")
        rep.w()
    rep.figure(fig, have, "pulse profiles", "pulse_profiles.png")
