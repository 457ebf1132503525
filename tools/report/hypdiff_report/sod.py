"""Section 4: the Sod shock tube (examples/sod): four variants at three or more nx, L1 of rho, v
and P against the exact Riemann solution (the example's sod_compare.py and plot_sod.py)."""

import os

from .core import (BEST, STYLES, VARIANTS, dump_time, example_module, fit_slope, fmt, run,
                   vlabel)
from .markdown import legend

HEADLINE = ("L1_rho", "L1_rho")
COLS = [("particles", "particles", "%d"), ("steps", "steps", "%d"), ("t_end", "t_end", "%.4f"),
        ("loop_time", "wall (s)", "%.2f"), ("us_pps", "us/(particle step)", "%.2f"),
        ("L1_rho", "L1 rho", "%.3e"), ("L1_v", "L1 v", "%.3e"), ("L1_P", "L1 P", "%.3e"),
        ("dE_rel", "energy drift", "%.2e"), ("momentum_x", "momentum x", "%.1e")]
QUANTITIES = (("L1_rho", "rho"), ("L1_v", "v"), ("L1_P", "P"))
# Sod nx of all four variants in quick mode (three resolutions each, as tests.md asks; nx = 128
# costs 35-60 s a run since session 3), and extra nx for LESPH + recon only (none now)
SOD_NX_QUICK = [32, 64, 128]
SOD_NX_QUICK_BEST_EXTRA = []
# (nx of all four variants, extra nx of LESPH + recon) per mode; smoke: one run, nx = 16 (1.7 s)
NX = {"full": ([32, 64, 128, 256], []), "quick": (SOD_NX_QUICK, SOD_NX_QUICK_BEST_EXTRA),
      # issue: nx = 32, 64, 128 for all four variants
      "issue": (sorted(set(SOD_NX_QUICK) | set(SOD_NX_QUICK_BEST_EXTRA)), []), "smoke": ([], [16])}


def tag(p):
    return "sod_nx%s_%s_recon%s_n%s" % (p["nx"], p["gradient"], p["recon"], p["nngb"])


def npart(p):
    return 256 * int(p["nx"])                      # 16 x 16 x nx


def cost(p):
    """Rough single-core seconds (measured here, load average 2-3, Loop time against process
    wall: the set-up and the dump add about 0.5 s + 6e-5 s per particle)."""
    recon = 1.15 if p.get("recon") == "yes" else 1.0
    # steps ~ 0.82 nx (25-26 at nx = 32, 52 at 64), about 15 us per particle-step without
    # recon (nx = 32: 13-16 us; LESPH + recon nx = 32 / 64: 18 / 20 us under load)
    nx = float(p["nx"])
    return 0.5 + npart(p) * (6.0e-5 + 15.0e-6 * recon * 0.82 * nx)


def plan(mode):
    nx_all, nx_best = NX[mode]
    return [run("sod", nx=nx, gradient=g, recon=r, nngb=64)
            for nx in nx_all for g, r in (VARIANTS if mode != "smoke" else [BEST])] + \
        [run("sod", nx=nx, gradient=BEST[0], recon=BEST[1], nngb=64) for nx in nx_best]


def analyse(res):
    """L1 of rho, v and P against the exact Riemann solution at the time in <tag>.time
    (sod_compare.l1_errors)."""
    dump = res["dump"]
    t = dump_time(dump)
    res["t_end"] = t
    sc = example_module("sod", "sod_compare")
    (lr, lv, lp), n = sc.l1_errors(sc.read_dump(dump), t)
    res.update(L1_rho=lr, L1_v=lv, L1_P=lp, n_L1=n)


def section(rep):
    rs, d = rep.begin("sod", "## 4. Sod shock tube")
    if not rs:
        return
    nx_all = sorted({int(r["params"]["nx"]) for r in rs})
    rep.w("`examples/sod/in.sod` (README there; tests.md §5): the Sod Riemann problem, rho = 1, P = 1 "
          "for x < 0 and rho = 0.125, P = 0.1 for 0 < x < 1, v = 0, gamma = 1.4, on a uniform glass of "
          "16 x 16 x nx particles (spacing 2/nx, periodic; the density jump is made with the particle "
          "masses), `pair_style hypdiff/hydro` with %s neighbours, courant %s, the adaptive KDK step of "
          "`fix hypdiff/fluid`; nx = %s here. The run stops at the first step with time >= tend = %s and "
          "the exact solution (examples/sod/sod_exact.py) is taken at that time (`t_end`, from "
          "`<tag>.time`). L1 of rho, v_x and P = (gamma - 1) rho u: particle means of |q - q_exact(x)| "
          "over |x| < 0.5 (`sod_compare.l1_errors`; the waves of the mirrored tube at x = +-1 stay "
          "outside). Energy drift: the RESULT line's relative change of sum m (v^2/2 + u); momentum: "
          "sum m v_x at the end (0 at the start). Wall time: `Loop time` of the timed run."
          % (d.get("nngb"), d.get("courant"), ", ".join(map(str, nx_all)), d.get("tend")))
    rep.w()
    rows = []

    def one(g, rc, nx):
        return rep.one("sod", gradient=g, recon=rc, nx=nx)

    for g, rc in VARIANTS:
        for nx in nx_all:
            r = one(g, rc, nx)
            if r is not None:
                rows.append(([vlabel(g, rc), str(nx)], r))
    rep.gtable(["variant", "nx"], rows, COLS)
    # slopes
    qs = QUANTITIES
    slopes = {}
    rep.w("Convergence (L1 ~ nx^-p; p by least squares in log-log over all nx of a variant, and between "
          "its two largest nx):")
    rep.w()
    rep.w("| variant | nx values | p rho | p v | p P | p rho, last two nx |")
    rep.w("|---|---|---|---|---|---|")
    for g, rc in VARIANTS:
        ok = sorted([r for r in rep.sel("sod", gradient=g, recon=rc) if rep.ok(r)],
                    key=lambda r: int(r["params"]["nx"]))
        if not rep.sel("sod", gradient=g, recon=rc):
            continue
        nxs = [int(r["params"]["nx"]) for r in ok]
        ps = [fit_slope(nxs, [r[k] for r in ok]) for k, _ in qs]
        p2 = fit_slope(nxs[-2:], [r["L1_rho"] for r in ok[-2:]])
        slopes[(g, rc)] = ps
        rep.w("| %s | %s | %s | %s | %s | %s |" % (vlabel(g, rc), ", ".join(map(str, nxs)) or "-",
                                                  fmt(ps[0], "%.2f"), fmt(ps[1], "%.2f"),
                                                  fmt(ps[2], "%.2f"), fmt(p2, "%.2f")))
    rep.w()
    # findings
    facts = []
    full = [nx for nx in nx_all if all(rep.ok(one(g, rc, nx)) for g, rc in VARIANTS)]
    if full:
        nx = full[-1]
        for k, name in qs:
            vals = {(g, rc): one(g, rc, nx)[k] for g, rc in VARIANTS}
            b = min(vals, key=vals.get)
            facts.append("- nx = %d (largest nx with all four variants): smallest L1 of %s is %s (%.3e; "
                         "largest %s, %.3e)." % (nx, name, vlabel(*b), vals[b],
                                                 vlabel(*max(vals, key=vals.get)), max(vals.values())))
        for g in ("sph", "lesph"):
            a, b = one(g, "no", nx), one(g, "yes", nx)
            facts.append("- nx = %d, %s: reconstruction changes L1 rho by %+.1f %%, L1 v by %+.1f %%, L1 P by "
                         "%+.1f %%." % (nx, vlabel(g, "no"), 100 * (b["L1_rho"] / a["L1_rho"] - 1),
                                        100 * (b["L1_v"] / a["L1_v"] - 1), 100 * (b["L1_P"] / a["L1_P"] - 1)))
    for (g, rc), ps in slopes.items():
        if ps[0] is not None:
            facts.append("- %s: p = %.2f (rho), %s (v), %s (P)." % (vlabel(g, rc), ps[0], fmt(ps[1], "%.2f"),
                                                                 fmt(ps[2], "%.2f")))
    good = [r for r in rs if rep.ok(r)]
    if good:
        facts.append("- Largest |energy drift| %.2e, largest |momentum x| %.1e over %d run(s)." % (
            max(abs(r["dE_rel"]) for r in good), max(abs(r.get("momentum_x", 0.0)) for r in good), len(good)))
    rep.facts(facts, "Observations (computed from the tables; the example's README expects L1 ~ nx^-0.6 to "
              "nx^-0.8, below first order because of the smeared shock and contact):")
    figures(rep, nx_all)


def figures(rep, nx_all):
    """L1 against nx, and the profiles at each variant's largest nx."""
    import numpy as np
    plt = rep.plt
    qs = QUANTITIES
    # L1 against nx
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
    drawn = False
    for (k, name), ax in zip(qs, axs):
        for (g, rc), st in zip(VARIANTS, STYLES):
            ok = sorted([r for r in rep.sel("sod", gradient=g, recon=rc) if rep.ok(r)],
                        key=lambda r: int(r["params"]["nx"]))
            if not ok:
                continue
            drawn = True
            nxs = [int(r["params"]["nx"]) for r in ok]
            p = fit_slope(nxs, [r[k] for r in ok])
            ax.loglog(nxs, [r[k] for r in ok], st,
                      label="%s%s" % (vlabel(g, rc), "" if p is None else " (p=%.2f)" % p))
        ax.set_xscale("log", base=2)
        ax.set_xticks(nx_all)
        ax.set_xticklabels([str(k) for k in nx_all])
        ax.set_xlabel("nx (particles along x in [-1, 1])")
        ax.set_ylabel("L1 %s (|x| < 0.5)" % name)
        ax.set_title("Sod: L1 %s vs nx" % name)
        ax.grid(True, which="both", alpha=0.3)
        legend(ax, fontsize=8)
    rep.figure(fig, drawn, "sod convergence", "sod_convergence.png")
    # profiles at each variant's finest nx
    ps_mod = example_module("sod", "plot_sod")
    fig, axs = plt.subplots(3, 1, figsize=(9, 10), sharex=True, constrained_layout=True)
    have, t_ex = [], None
    for (g, rc), col in zip(VARIANTS, ("C0", "C1", "C2", "C3")):
        ok = sorted([r for r in rep.sel("sod", gradient=g, recon=rc) if rep.ok(r) and r.get("dump")
                     and os.path.exists(r["dump"])], key=lambda r: int(r["params"]["nx"]))
        if not ok:
            continue
        r = ok[-1]
        dd, _ = ps_mod.read_dump(r["dump"])
        nx = int(r["params"]["nx"])
        x = dd["x"]
        sel = np.abs(x) < 0.5
        q = (dd["d_rho"][sel], dd["vx"][sel], 0.4 * dd["d_rho"][sel] * dd["d_u"][sel])
        edges = np.linspace(-0.5, 0.5, nx // 2 + 1)          # one spacing (2/nx) per bin
        mid = 0.5 * (edges[1:] + edges[:-1])
        for c, ax in enumerate(axs):
            ax.plot(mid, ps_mod.binned_mean(x[sel], q[c], edges), color=col, lw=1.2, drawstyle="steps-mid",
                    label="%s, nx = %d (t = %.4f)" % (vlabel(g, rc), nx, r["t_end"]))
        have.append(nx)
        if t_ex is None or (g, rc) == BEST:
            t_ex = r["t_end"]
    if have:
        xf = np.linspace(-0.5, 0.5, 1001)
        ex = ps_mod.exact(xf, t_ex, 1.4)
        for c, (ax, name) in enumerate(zip(axs, ("density", "velocity v_x", "pressure"))):
            ax.plot(xf, ex[c], "k-", lw=1, label="exact, t = %.4f" % t_ex)
            ax.set_ylabel(name)
            ax.grid(alpha=0.3)
        axs[0].legend(fontsize=7)
        axs[-1].set_xlabel("x")
        axs[0].set_title("Sod: profiles at each variant's largest nx (means over y, z in slices one "
                         "spacing wide)", fontsize=9)
        rep.w("Profiles (slice means over y and z, one particle spacing wide) at each variant's largest nx, "
              "with the exact solution at the LESPH + recon run's end time:")
        rep.w()
    rep.figure(fig, have, "sod profiles", "sod_profiles.png")
