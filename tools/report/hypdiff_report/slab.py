"""Section 1: the diffusing slab (examples/slab): the step u = 2 | 1 along B (telegraph step) and
across B (unchanged), four variants at several resolutions."""

from .core import STYLES, VARIANTS, binned, diffusion_step_cost, finite, fit_slope, fmt, read_dump, run, vlabel
from .markdown import legend

HEADLINE = ("L1", "L1")
# slab resolutions of the no-reconstruction variants in quick mode (the recon variants get 8, 16, 32)
SLAB_RES_QUICK_NO = [8, 16, 32]
# res per mode and reconstruction (res = 16 is the input's default)
RES = {"full": {"no": [8, 16, 32, 64], "yes": [8, 16, 32, 64]},
       "quick": {"no": SLAB_RES_QUICK_NO, "yes": [8, 16, 32]},
       # issue: slab res 32 for every variant and orientation
       "issue": {"no": [8, 16, 32], "yes": [8, 16, 32]},
       "smoke": {"no": [8, 16], "yes": [8, 16]}}
analyse = None                          # the RESULT line is the measurement


def res_of(p):
    """Particles per unit length of a slab run's parameters (absent from them at 16)."""
    return int(p.get("res", 16))


def tag(p):
    t = "slab_%s_%s_recon%s_n%s" % (p["orient"], p["gradient"], p["recon"], p["nngb"])
    if "res" in p:                # only set for res != 16, so the res 16 tags stay as before
        t += "_r%s" % p["res"]
    return t


def npart(p):
    return int(p.get("nx", 8)) * res_of(p) ** 3


def cost(p):
    # 44 steps at res 16, steps ~ res; the set-up (replication, the first neighbour build,
    # the exact solution, the dump) costs about 1e-4 s per particle, and a step costs about
    # 1.4x a ring step per particle (measured here, 2 runs at a time: res 16 3.7 / 5.1 s,
    # res 32 70 / 89 s process wall without / with recon)
    per, _ = diffusion_step_cost(p)
    return 0.5 + npart(p) * (1.0e-4 + 1.4 * per * 44.0 * res_of(p) / 16.0)


def plan(mode):
    # res = 16 (the input's default) is not passed, so its command line and tag are those of
    # the earlier single-resolution report and --reuse still finds those runs
    combos = [("par", "lesph", "no")] if mode == "smoke" else \
        [(o, g, r) for o in ("par", "perp") for g, r in VARIANTS]
    return [run("slab", orient=orient, gradient=g, recon=r, nngb=64, **({} if res == 16 else {"res": res}))
            for orient, g, r in combos for res in RES[mode][r]]


def one(rep, orient, g, rc, res=16):
    """The slab run of one orientation, variant and resolution (None if not in the plan)."""
    for r in rep.sel("slab", orient=orient, gradient=g, recon=rc):
        if res_of(r.get("params", {})) == int(res):
            return r
    return None


def tv(d, res=16):
    """TV(u)/TV(exact) of the profile binned in x at half the particle spacing, |x| < 2.5."""
    import numpy as np
    m = np.abs(d["x"]) < 2.5
    edges = np.arange(-2.5, 2.5 + 1e-9, 1.0 / (2.0 * res))
    _, u = binned(d["x"][m], d["d_u"][m], edges)
    _, e = binned(d["x"][m], d["c_err"][m], edges)
    te = float(np.sum(np.abs(np.diff(e))))
    return float(np.sum(np.abs(np.diff(u)))) / te if te > 0 else float("nan")


def section(rep):
    rs, d = rep.begin("slab", "## 1. Diffusing slab")
    if not rs:
        return
    import numpy as np
    plt = rep.plt
    res_all = sorted({res_of(r.get("params", {})) for r in rs})
    res0 = int(d.get("res", 16))          # tests.md's spacing 1/16: bar chart and profiles
    nx = float(d.get("nx", 8))
    rep.w("Step u = 2 | 1 at x = 0 on a static glass of spacing 1/res (`res` particles per unit length: "
          "the 16^3 glass tile scaled and replicated where res is a multiple of 16, else the 8^3 tile), "
          "1 x 1 in y and z, x in [%g, %g], periodic (%g res^3 particles); res = %s here (tests.md: "
          "spacing 1/16, the input's default res = %s). kappa = %s, tau = %s, t_end = %s, courant %s "
          "(steps ~ res), %s neighbours. `par`: B along x (telegraph step solution), `perp`: B along y "
          "(exact: u unchanged). Errors over |x| < 2.5. Overshoot = umax - 2, undershoot = 1 - umin (the "
          "initial range is [1, 2], so both are 0 for a monotone scheme). TV(u)/TV(exact) = total "
          "variation of the x-binned profile (bins of half the particle spacing, 1/(2 res), |x| < 2.5) "
          "over that of the exact solution binned the same way: 1 for a profile without spurious "
          "wiggles, > 1 with oscillations. dE/E: relative change of the total mass-weighted u over the "
          "run (the input's `drift` if it prints one, else from the thermo rows, 10 digits)."
          % (-nx / 2, nx / 2, nx, ", ".join(map(str, res_all)), res0, d.get("kappa"), d.get("tau"),
             d.get("tend"), d.get("courant"), d.get("nngb")))
    rep.w()
    rows = []
    for orient in ("par", "perp"):
        for g, rc in VARIANTS:
            for res in res_all:
                r = one(rep, orient, g, rc, res)
                if r is None:
                    continue
                if rep.ok(r):
                    r["overshoot"] = max(r["umax"] - 2.0, 0.0)
                    r["undershoot"] = max(1.0 - r["umin"], 0.0)
                    dd = read_dump(r.get("dump"))
                    if dd is not None:
                        r["tv_ratio"] = tv(dd, res)
                rows.append(([orient, vlabel(g, rc), str(res)], r))
    rep.table(["B", "variant", "res"], rows, extra=[("tv_ratio", "TV(u)/TV(exact)", "%.4f"),
                                                    ("overshoot", "overshoot", "%.2e"),
                                                    ("undershoot", "undershoot", "%.2e"),
                                                    ("dE_rel", "dE/E", "%.1e")])

    def L1(o, g, rc, res=res0):
        r = one(rep, o, g, rc, res)
        return r["L1"] if rep.ok(r) else None

    # L1 against resolution, with slopes
    slopes = {}
    if len(res_all) > 1:
        rep.w("L1 against resolution (L1 ~ res^-p; p by least squares in log-log over all res of a "
              "variant, and between its two largest res):")
        rep.w()
        rep.w("| B | variant | " + " | ".join("L1, res = %d" % k for k in res_all)
              + " | points | p (least squares) | p between the last two res |")
        rep.w("|" + "---|" * (len(res_all) + 5))
        for o in ("par", "perp"):
            for g, rc in VARIANTS:
                pts = [(k, L1(o, g, rc, k)) for k in res_all]
                if all(one(rep, o, g, rc, k) is None for k in res_all):
                    continue
                pts_ok = [(k, v) for k, v in pts if finite(v) and v > 0]
                p = fit_slope([k for k, _ in pts_ok], [v for _, v in pts_ok])
                p2 = fit_slope([k for k, _ in pts_ok[-2:]], [v for _, v in pts_ok[-2:]])
                slopes[(o, g, rc)] = (p, [k for k, _ in pts_ok])
                cells = []
                for k, v in pts:
                    r = one(rep, o, g, rc, k)
                    cells.append("-" if r is None else fmt(v, "%.3e") if rep.ok(r) else "FAILED")
                rep.w("| %s | %s | %s | %d | %s | %s |" % (o, vlabel(g, rc), " | ".join(cells),
                                                         len(pts_ok), fmt(p, "%.2f"), fmt(p2, "%.2f")))
        rep.w()
    # findings
    facts = []
    for o in ("par", "perp"):
        vals = {(g, rc): L1(o, g, rc) for g, rc in VARIANTS}
        vals = {k: v for k, v in vals.items() if finite(v)}
        if vals:
            k = min(vals, key=vals.get)
            facts.append("- `%s`, res = %d: smallest L1 is %s (%.3e)%s." % (
                o, res0, vlabel(*k), vals[k], "" if o == "par" else
                " (tests.md expects LESPH + recon to leak least across the field)"))
        # the largest resolution other than res0 at which all four variants ran
        full = [k for k in res_all if k != res0 and all(finite(L1(o, g, rc, k)) for g, rc in VARIANTS)]
        if full:
            kk = full[-1]
            v2 = {(g, rc): L1(o, g, rc, kk) for g, rc in VARIANTS}
            k = min(v2, key=v2.get)
            facts.append("- `%s`, res = %d (largest res with all four variants): smallest L1 is %s "
                         "(%.3e)." % (o, kk, vlabel(*k), v2[k]))
        sl = [(vlabel(g, rc), slopes[(o, g, rc)]) for g, rc in VARIANTS
              if (o, g, rc) in slopes and slopes[(o, g, rc)][0] is not None]
        if sl:
            facts.append("- `%s`: fitted p = %s." % (o, "; ".join(
                "%s %.2f (res %s)" % (lab, p, ", ".join(map(str, ks))) for lab, (p, ks) in sl)))
    for g in ("sph", "lesph"):
        a = one(rep, "par", g, "no", res0)
        b = one(rep, "par", g, "yes", res0)
        if rep.ok(a) and rep.ok(b):
            facts.append("- `par`, %s, res = %d: reconstruction changes TV(u)/TV(exact) from %s to %s, the "
                         "overshoot+undershoot from %.2e to %.2e and L1 from %.3e to %.3e (tests.md: "
                         "reconstruction should remove oscillations at the front without adding "
                         "diffusion)." % (vlabel(g, "no"), res0, fmt(a.get("tv_ratio"), "%.4f"),
                                          fmt(b.get("tv_ratio"), "%.4f"), a["overshoot"] + a["undershoot"],
                                          b["overshoot"] + b["undershoot"], a["L1"], b["L1"]))
    rep.facts(facts, "Observations (computed from the tables):")
    # L1 bar chart at res0
    if any(finite(L1(o, g, rc)) for o in ("par", "perp") for g, rc in VARIANTS):
        fig, ax = plt.subplots(figsize=(6.5, 3.2), constrained_layout=True)
        labels = [vlabel(g, rc) for g, rc in VARIANTS]
        xs = np.arange(len(VARIANTS))
        for k, o in enumerate(("par", "perp")):
            v = [L1(o, g, rc) or np.nan for g, rc in VARIANTS]
            ax.bar(xs + (k - 0.5) * 0.38, v, 0.38, label="B %s" % o)
        ax.set_xticks(xs)
        ax.set_xticklabels(labels)
        ax.set_yscale("log")
        ax.set_ylabel("L1")
        ax.set_title("slab: L1 at t_end, res = %d" % res0)
        legend(ax)
        rep.image("slab L1", rep.savefig(fig, "slab_L1.png"))
    # L1 against resolution
    if len(res_all) > 1 and slopes:
        fig, axs = plt.subplots(1, 2, figsize=(12, 4.3), constrained_layout=True)
        drawn = False
        for o, ax in (("par", axs[0]), ("perp", axs[1])):
            for (g, rc), st in zip(VARIANTS, STYLES):
                pts = [(k, L1(o, g, rc, k)) for k in res_all]
                pts = [(k, v) for k, v in pts if finite(v) and v > 0]
                if not pts:
                    continue
                drawn = True
                p = slopes.get((o, g, rc), (None,))[0]
                ax.loglog([k for k, _ in pts], [v for _, v in pts], st,
                          label="%s%s" % (vlabel(g, rc), "" if p is None else " (p=%.2f)" % p))
            ax.set_xscale("log", base=2)
            ax.set_xticks(res_all)
            ax.set_xticklabels([str(k) for k in res_all])
            ax.set_xlabel("res (particles per unit length)")
            ax.set_ylabel("L1 (|x| < 2.5)")
            ax.set_title("slab, B %s: L1 vs resolution" % o)
            ax.grid(True, which="both", alpha=0.3)
            legend(ax, fontsize=8)
        rep.figure(fig, drawn, "slab convergence", "slab_convergence.png")
    # profiles at res0
    fig, axs = plt.subplots(1, 3, figsize=(15, 4), constrained_layout=True)
    edges = np.arange(-nx / 2, nx / 2 + 1e-9, 1.0 / (2 * res0))
    have = False
    for o, ax, xr in (("par", axs[0], (-2.5, 2.5)), ("par", axs[1], (0.3, 1.5)),
                      ("perp", axs[2], (-0.5, 0.5))):
        exact_done = False
        for g, rc in VARIANTS:
            r = one(rep, o, g, rc, res0)
            dd = read_dump(r.get("dump")) if rep.ok(r) else None
            if dd is None:
                continue
            have = True
            c, m = binned(dd["x"], dd["d_u"], edges)
            ax.plot(c, m, ".-", ms=3, lw=0.8, label=vlabel(g, rc))
            if not exact_done:
                mm = np.abs(dd["x"]) < 2.5
                order = np.argsort(dd["x"][mm])
                ax.plot(dd["x"][mm][order], dd["c_err"][mm][order], "k-", lw=1.2, label="exact")
                exact_done = True
        ax.set_xlim(*xr)
        ax.set_ylim(0.9, 2.1)
        ax.set_xlabel("x")
        ax.set_ylabel("u (mean in x bins of 1/%d)" % (2 * res0))
        ax.set_title("B %s, res = %d%s" % (o, res0, " (zoom at the front)" if xr == (0.3, 1.5) else ""))
        legend(ax, fontsize=7)
    rep.figure(fig, have, "slab profiles", "slab_profiles.png")
