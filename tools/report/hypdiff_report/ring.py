"""Section 2: diffusion around a ring (examples/ring): a hot patch on circular field lines, four
variants, D_i against D̄ij, the neighbour number, tau and 10 tau, and the explicit parabolic
baseline."""

from . import diffusion
from .core import BEST, VARIANTS, binned, input_defaults, read_dump, vlabel
from .markdown import legend

HEADLINE = ("L1", "L1")
INITIAL_RANGE = (10.0, 12.0)            # u of the initial condition (the courant scan's bounds)
analyse = None                          # the RESULT line is the measurement
# N of each part of the plan per mode; quick runs N = 128 for LESPH + recon only (N_best_extra)
SETTINGS = {
    "full": dict(N=[32, 64, 128, 256], N_best_extra=[], dtensor_N=[32, 64, 128], nngb_N=[32, 64],
                 tau10_N=[32, 64, 128], par_N=[32, 64, 128, 256], scan_N=32),
    "quick": dict(N=[32, 64], N_best_extra=[128], dtensor_N=[32, 64], nngb_N=[32], tau10_N=[32, 64],
                  par_N=[32, 64, 128], scan_N=32),
    # issue: N = 128 for all four variants (the parabolic baseline already has N = 128 in quick);
    # the tags are those of quick, so --reuse with a copy of quick's output folder skips its runs
    "issue": dict(N=[32, 64, 128], N_best_extra=[], dtensor_N=[32, 64], nngb_N=[32], tau10_N=[32, 64],
                  par_N=[32, 64, 128], scan_N=32),
    "smoke": dict(N=[16], N_best_extra=[], dtensor_N=[], nngb_N=[], tau10_N=[], par_N=[16], scan_N=16),
}


def taus():
    """The input's tau and 10 tau (as the -var values)."""
    rt = input_defaults("ring")["tau"]
    return rt, "%g" % (10.0 * float(rt))


def tag(p):
    return "ring_N%s_%s_recon%s_%s_n%s_tau%s_%s" % (p["N"], p["gradient"], p["recon"], p["dtensor"], p["nngb"],
                                                   p["tau"], p["mode"])


def npart(p):
    return int(p["N"]) ** 2 * 16


def cost(p):
    return diffusion.cost(p, npart(p), 32.0, 42.0, 0.4, 137.0, 0.1)


def plan(mode):
    S = SETTINGS[mode]
    rt, rt10 = taus()
    hyp = dict(dtensor="harmonic", nngb=64, tau=rt, mode="hyperbolic")
    runs = diffusion.variant_runs("ring", S["N"], VARIANTS if mode != "smoke" else [BEST], **hyp)
    runs += diffusion.variant_runs("ring", S["N_best_extra"], [BEST], **hyp)
    runs += diffusion.variant_runs("ring", S["dtensor_N"], [BEST], **dict(hyp, dtensor="own"))
    runs += diffusion.nngb_runs("ring", S["nngb_N"], hyp)
    runs += diffusion.variant_runs("ring", S["tau10_N"], [BEST], **dict(hyp, tau=rt10))
    return runs + diffusion.parabolic_runs("ring", mode, S["scan_N"], S["par_N"], hyp)


def section(rep):
    rs, d = rep.begin("ring", "## 2. Diffusion around a ring")
    if not rs:
        return
    rt, rt10 = taus()
    rep.w("N x N x 16 planar glass over [-1, 1]^2, u = 12 in 0.5 < r < 0.7, |phi| < pi/12, 10 elsewhere; "
          "b = phi-hat for r < 0.95; kappa_par = %s, kappa_perp = 0, tau = %s, t_end = %s, courant %s. "
          "`outside` = heat outside 0.5 < r < 0.7 as a fraction of the initial excess (exact: 0)."
          % (d["kappa"], rt, d["tend"], d["courant"]))
    rep.w()
    base = dict(mode="hyperbolic", dtensor="harmonic", nngb=64, tau=rt)
    best = dict(gradient=BEST[0], recon=BEST[1], mode="hyperbolic")
    Ns = sorted({int(r["params"]["N"]) for r in rep.sel("ring", scan=False)})
    extra = [("outside", "outside", "%.4f"), ("dE_rel", "dE/E", "%.1e")]
    rep.w("### Variants (pair tensor D̄ij, 64 neighbours)")
    rep.w()
    diffusion.variants_table(rep, "ring", Ns, base, extra)
    groups = [(vlabel(g, rc), rep.sel("ring", gradient=g, recon=rc, **base)) for g, rc in VARIANTS]
    par_all = diffusion.par_runs(rep, "ring")
    rep.w("Convergence:")
    rep.w()
    slopes = rep.conv_table("ring", groups + [("parabolic (LESPH + recon)", par_all)])

    def Ns_of(rs):
        return sorted({int(r["params"]["N"]) for r in rs})

    # D_i vs Dbar
    own = rep.sel("ring", dtensor="own", nngb=64, tau=rt, **best)
    if own:
        rep.w("### Pair-averaged tensor D̄ij (`dtensor harmonic`) versus D_i (`dtensor own`), LESPH + recon")
        rep.w()
        diffusion.compare_table(rep, "ring", "dtensor", "dtensor", ("harmonic", "own"), Ns_of(own), extra,
                                nngb=64, tau=rt, **best)
    # neighbours
    nn = [r for r in rep.sel("ring", dtensor="harmonic", tau=rt, **best) if r["params"]["nngb"] != "64"]
    if nn:
        rep.w("### Neighbour number, LESPH + recon")
        rep.w()
        diffusion.compare_table(rep, "ring", "neighbours", "nngb", diffusion.NNGB_SET, Ns_of(nn), extra,
                                dtensor="harmonic", tau=rt, **best)
    # tau x 10
    t10 = rep.sel("ring", dtensor="harmonic", nngb=64, tau=rt10, **best)
    if t10:
        rep.w("### tau = %s versus 10 tau = %s, LESPH + recon (exact: the hyperbolic solution at "
              "each tau, signal front at arc length v t)" % (rt, rt10))
        rep.w()
        diffusion.compare_table(rep, "ring", "tau", "tau", (rt, rt10), Ns_of(t10), extra,
                                dtensor="harmonic", nngb=64, **best)
    # parabolic
    if par_all:
        diffusion.baseline_section(rep, "ring", par_all, base, extra, "pair tensor, 64 neighbours")
    findings(rep, base, slopes, rt)
    # figures
    cg = diffusion.variant_groups(rep, "ring", base, par_all)
    if own:
        cg.append(("LESPH + recon, D_i", own, "d:"))
    if t10:
        cg.append(("LESPH + recon, tau=%s" % rt10, t10, "v:"))
    diffusion.figures(rep, "ring", cg)
    profiles(rep, base, par_all, t10)


def findings(rep, base, slopes, rt):
    facts = []
    Ns = sorted({int(r["params"]["N"]) for r in rep.sel("ring", **base) if rep.ok(r)})
    # largest N where all four variants ran
    full = diffusion.complete_Ns(rep, "ring", Ns, base)
    if full:
        N = full[-1]
        vals = {(g, rc): rep.one("ring", N=N, gradient=g, recon=rc, **base)["L1"] for g, rc in VARIANTS}
        k = min(vals, key=vals.get)
        facts.append("- At N = %d (largest N with all four variants) the smallest L1 is %s (%.3e); "
                     "SPH + recon / LESPH + recon L1 ratio = %.3f." % (
                         N, vlabel(*k), vals[k], vals[("sph", "yes")] / vals[("lesph", "yes")]))
    if slopes:
        s = {k: v for k, v in slopes.items() if v is not None and not k.startswith("parabolic")}
        if s:
            k = max(s, key=s.get)
            facts.append("- Steepest fitted slope: %s, p = %.2f (tests.md: the AthenaPK grid anchor "
                         "has L1 order >= 0.53)." % (k, s[k]))
    ums = [r for r in rep.sel("ring", scan=False) if rep.ok(r) and r["params"]["mode"] == "hyperbolic"]
    if ums:
        worst = min(ums, key=lambda r: r["umin"])
        facts.append("- Lowest umin over the hyperbolic ring runs: %.6f (%s); initial minimum 10, "
                     "so the undershoot is %.2e." % (worst["umin"], worst["tag"], max(10.0 - worst["umin"], 0.0)))
        for r in diffusion.par_runs(rep, "ring"):
            h = rep.one("ring", N=r["params"]["N"], gradient=BEST[0], recon=BEST[1], mode="hyperbolic",
                        dtensor="harmonic", nngb=64, tau=rt)
            if rep.ok(h) and rep.ok(r):
                facts.append("- N = %s, LESPH + recon: heat outside the annulus hyperbolic %.4f, "
                             "parabolic %.4f; umin hyperbolic %.5f, parabolic %.5f." % (
                                 r["params"]["N"], h["outside"], r["outside"], h["umin"], r["umin"]))
        o = max(ums, key=lambda r: r.get("outside", -1))
        facts.append("- Largest heat fraction outside the annulus: %.4f (%s)." % (o.get("outside", float("nan")), o["tag"]))
    # D_i against D̄ij and 32 against 64 neighbours, LESPH + recon: (selection, the two runs' settings,
    # the text)
    for sel, (ka, kb), text in (
            (dict(dtensor="own"), (dict(dtensor="harmonic", nngb=64), dict(dtensor="own", nngb=64)),
             ("- N = %d: L1 with D̄ij %.3e, with D_i %.3e (%s by %.2f %%).", "D̄ij better", "D_i better")),
            (dict(nngb=32), (dict(dtensor="harmonic", nngb=32), dict(dtensor="harmonic", nngb=64)),
             ("- N = %d, LESPH + recon: L1 with 32 neighbours %.3e, with 64 %.3e (%s by %.1f %%).",
              "32 better", "64 better"))):
        for N in sorted({int(r["params"]["N"]) for r in rep.sel("ring", **sel)}):
            a = rep.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic", tau=rt, **ka)
            b = rep.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic", tau=rt, **kb)
            if rep.ok(a) and rep.ok(b):
                facts.append(text[0] % (N, a["L1"], b["L1"], text[1] if a["L1"] < b["L1"] else text[2],
                                        100.0 * abs(a["L1"] - b["L1"]) / max(a["L1"], b["L1"])))
    rep.facts(facts, "Observations (computed from the tables; the paper's claims are in tests.md §2):")


def profiles(rep, base, par_all, t10):
    import numpy as np
    plt = rep.plt
    edges = np.linspace(-np.pi, np.pi, 145)

    def prof(r, ax, label, style="-", exact=False, exact_label="exact", exact_style="k-"):
        d = read_dump(r.get("dump")) if rep.ok(r) else None
        if d is None:
            return False
        rr = np.hypot(d["x"], d["y"])
        m = (rr > 0.55) & (rr < 0.65)
        phi = np.arctan2(d["y"][m], d["x"][m])
        c, u = binned(phi, d["d_u"][m], edges)
        ax.plot(c, u, style, lw=1, ms=2, label=label)
        if exact:
            c, e = binned(phi, d["c_err"][m], edges)
            ax.plot(c, e, exact_style, lw=1.3, label=exact_label)
        return True

    Ns = sorted({int(r["params"]["N"]) for r in rep.sel("ring", **base) if rep.ok(r)})
    full = diffusion.complete_Ns(rep, "ring", Ns, base)
    fig, axs = plt.subplots(2, 2, figsize=(13, 8), constrained_layout=True)
    have = False
    if full:
        N = full[-1]
        for k, (g, rc) in enumerate(VARIANTS):
            have |= prof(rep.one("ring", N=N, gradient=g, recon=rc, **base), axs[0, 0], vlabel(g, rc),
                         exact=(k == len(VARIANTS) - 1))
        axs[0, 0].set_title("variants at N = %d" % N)
    best = sorted(rep.sel("ring", gradient=BEST[0], recon=BEST[1], **base), key=lambda r: int(r["params"]["N"]))
    for k, r in enumerate(best):
        have |= prof(r, axs[0, 1], "N = %s" % r["params"]["N"], exact=(k == len(best) - 1),
                     exact_label="exact (N = %s particles)" % r["params"]["N"])
    axs[0, 1].set_title("LESPH + recon, resolution")
    if t10:
        r = sorted(t10, key=lambda r: int(r["params"]["N"]))[-1]
        have |= prof(r, axs[1, 0], "tau = %s, N = %s" % (r["params"]["tau"], r["params"]["N"]), exact=True,
                     exact_label="exact, tau = %s" % r["params"]["tau"])
        r2 = rep.one("ring", N=r["params"]["N"], gradient=BEST[0], recon=BEST[1], **base)
        if r2:
            prof(r2, axs[1, 0], "tau = %s, N = %s" % (r2["params"]["tau"], r2["params"]["N"]), style="--",
                 exact=True, exact_label="exact, tau = %s" % r2["params"]["tau"], exact_style="k:")
        axs[1, 0].set_title("LESPH + recon, tau and 10 tau")
    if par_all:
        Np = sorted({int(r["params"]["N"]) for r in par_all if rep.ok(r)})
        if Np:
            Nc = [N for N in Np if rep.ok(rep.one("ring", N=N, gradient=BEST[0], recon=BEST[1], **base))]
            N = (Nc or Np)[-1]
            rp = [r for r in par_all if int(r["params"]["N"]) == N][0]
            have |= prof(rp, axs[1, 1], "parabolic, N = %d" % N, exact=True, exact_label="exact parabolic")
            rh = rep.one("ring", N=N, gradient=BEST[0], recon=BEST[1], **base)
            if rh:
                prof(rh, axs[1, 1], "hyperbolic, N = %d" % N, style="--")
            axs[1, 1].set_title("LESPH + recon, parabolic baseline")
    for ax in axs.flat:
        ax.set_xlabel("azimuth phi (rad), particles with 0.55 < r < 0.65")
        ax.set_ylabel("u")
        legend(ax, fontsize=7)
        ax.grid(alpha=0.3)
    if have:
        rep.w("Profiles: u against azimuth in 0.55 < r < 0.65 (means in 144 phi bins), with the exact "
              "solution evaluated at the same particles:")
        rep.w()
    rep.figure(fig, have, "ring profiles", "ring_profiles.png")
    # maps and radial confinement: LESPH + recon hyperbolic at its largest N and the parabolic
    # baseline at the same N where it exists
    if best and rep.ok(best[-1]):
        maps(rep, best[-1], par_all)


def maps(rep, hyp, par_all):
    """Maps of u (the hyperbolic run hyp and the parabolic baseline at its N) and the radial profile."""
    import numpy as np
    plt = rep.plt
    Nm = hyp["params"]["N"]
    rp = [r for r in par_all if r["params"]["N"] == Nm and rep.ok(r)]
    panels = [("hyperbolic", hyp)] + ([("parabolic", rp[0])] if rp else [])
    fig, axs = plt.subplots(1, len(panels) + 1, figsize=(6.2 * (len(panels) + 1), 5.2),
                            constrained_layout=True)
    Nb = int(Nm)
    redges = np.linspace(0.0, 1.0, 81)
    drawn = False
    for k, (label, r) in enumerate(panels):
        d = read_dump(r.get("dump"))
        if d is None:
            axs[k].axis("off")
            continue
        drawn = True
        H, _, _ = np.histogram2d(d["x"], d["y"], bins=Nb, range=[[-1, 1], [-1, 1]], weights=d["d_u"])
        C, _, _ = np.histogram2d(d["x"], d["y"], bins=Nb, range=[[-1, 1], [-1, 1]])
        with np.errstate(invalid="ignore", divide="ignore"):
            M = H / C
        im = axs[k].imshow(M.T, origin="lower", extent=[-1, 1, -1, 1], cmap="inferno")
        fig.colorbar(im, ax=axs[k], label="u (mean over z in %d x %d cells)" % (Nb, Nb))
        axs[k].set_aspect("equal")
        axs[k].set_title("LESPH + recon %s, N = %s: u at t_end" % (label, Nm))
        rr = np.hypot(d["x"], d["y"])
        phi = np.abs(np.arctan2(d["y"], d["x"]))
        mm = phi < np.pi / 12
        c, u = binned(rr[mm], d["d_u"][mm], redges)
        c, e = binned(rr[mm], d["c_err"][mm], redges)
        axs[-1].plot(c, u, ".-", ms=3, lw=1, label="%s" % label)
        axs[-1].plot(c, e, "k--" if k == 0 else "k:", lw=1, label="exact (%s)" % label)
    axs[-1].axvspan(0.5, 0.7, color="0.9")
    axs[-1].set_xlabel("r")
    axs[-1].set_ylabel("u (means in r bins of 1/80, |phi| < pi/12)")
    axs[-1].set_title("radial confinement (grey: initial annulus)")
    legend(axs[-1], fontsize=7)
    if drawn:
        rep.w("Maps of u at t_end (hyperbolic and parabolic, LESPH + recon) and the radial profile "
              "through the initial hot patch:")
        rep.w()
    rep.figure(fig, drawn, "ring map", "ring_map.png")
