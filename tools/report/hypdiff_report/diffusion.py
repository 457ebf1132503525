"""What the ring and the pulse share: the neighbour set, the explicit parabolic baseline (its
courant scan, the choice of courant_parabolic, the baseline's runs and tables), the hyperbolic /
parabolic comparison at equal L1, and the size of the hyperbolic correction."""

import math

from .core import (BEST, STYLES, VARIANTS, diffusion_step_cost, finite, fmt, interp_loglog, module, read_dump,
                   run, vlabel)

NNGB_SET = [32, 64, 128]
# the parabolic courant scan of each mode (ring N = scan_N and pulse N = scan_N, LESPH + recon)
CPAR_SCAN = {"full": [0.05, 0.1, 0.2, 0.4, 0.8, 1.6], "quick": [0.05, 0.1, 0.2, 0.4, 0.8, 1.6],
             "issue": [0.05, 0.1, 0.2, 0.4, 0.8, 1.6], "smoke": [0.4, 1.6]}


# planning ---------------------------------------------------------------------------------------

def variant_runs(test, Ns, variants, **fixed):
    """One run per N and variant (N outer), the other parameters fixed, in the order given."""
    return [run(test, N=N, gradient=g, recon=r, **fixed) for N in Ns for g, r in variants]


def nngb_runs(test, Ns, hyp):
    """LESPH + recon at each neighbour number of NNGB_SET, per N."""
    return [r for N in Ns for n in NNGB_SET for r in variant_runs(test, [N], [BEST], **dict(hyp, nngb=n))]


def parabolic_runs(test, mode, scan_N, par_N, hyp):
    """The courant scan at scan_N and the parabolic baseline at each of par_N (cpar 'auto': the
    value the scan chooses), LESPH + recon with the hyperbolic runs' other parameters hyp."""
    runs = [run(test, scan=True, N=scan_N, gradient=BEST[0], recon=BEST[1],
                **dict(hyp, mode="parabolic", cpar="%g" % c)) for c in CPAR_SCAN[mode]]
    return runs + variant_runs(test, par_N, [BEST], **dict(hyp, mode="parabolic", cpar="auto"))


def cost(p, npart, N0, par_steps, cpar0, hyp_steps, tau0):
    """Rough single-core seconds of a ring or pulse run: par_steps steps at N0 and courant_parabolic
    cpar0 (parabolic), hyp_steps at N0 and tau0 (hyperbolic), at 64 neighbours."""
    per, par = diffusion_step_cost(p)
    nngb = float(p.get("nngb", 64))
    cpar = 0.4 if p.get("cpar") in (None, "auto") else float(p["cpar"])
    N = float(p["N"])
    if par:
        steps = par_steps * (cpar0 / cpar) * (N / N0) ** 2 * (64.0 / nngb) ** (2.0 / 3.0)
    else:
        steps = hyp_steps * (N / N0) * math.sqrt(tau0 / float(p["tau"])) * (64.0 / nngb) ** (1.0 / 3.0)
    return 0.5 + per * steps * npart


def choose_cpar(results, test):
    """Largest courant_parabolic of the scan that is stable. Returns (cpar, table rows, rule)."""
    scan = sorted([r for r in results if r["test"] == test and r["scan"]],
                  key=lambda r: float(r["params"]["cpar"]))
    ok = [r for r in scan if r["status"] == "ok" and finite(r.get("L1"))]
    lo, hi = module(test).INITIAL_RANGE
    rows = []
    ref = ok[0] if ok else None
    for r in scan:
        c = float(r["params"]["cpar"])
        row = {"cpar": c, "run": r}
        if r["status"] != "ok" or not finite(r.get("L1")):
            row["stable"] = False
            row["bounded"] = False
        else:
            row["bounded"] = r["umin"] >= lo - 1e-3 and r["umax"] <= hi
            over_ref = max(lo - ref["umin"], 0.0) + max(ref["umax"] - hi, 0.0)
            over = max(lo - r["umin"], 0.0) + max(r["umax"] - hi, 0.0)
            row["stable"] = (r["L1"] <= 1.1 * ref["L1"]) and (over <= 2.0 * over_ref + 1e-3)
        rows.append(row)
    # the stable set must be contiguous from the smallest value: stop at the first unstable one
    chosen = None
    for row in rows:
        if not row["stable"]:
            break
        chosen = row["cpar"]
    rule = ("a run counts as *unstable* if it failed, its L1 is not finite or exceeds 1.1x the L1 "
            "of the smallest courant_parabolic in the scan, or its excursion outside the initial "
            "range [%g, %g] exceeds twice that of the smallest-courant run (+1e-3); *bounded* means "
            "umin >= %g - 1e-3 and umax <= %g. The largest courant_parabolic below the first "
            "unstable one is used." % (lo, hi, lo, hi))
    return chosen, rows, rule


# the report ---------------------------------------------------------------------------------------

def complete_Ns(rep, test, Ns, base):
    """The N of Ns at which all four variants ran ok."""
    return [N for N in Ns if all(rep.ok(rep.one(test, N=N, gradient=g, recon=rc, **base))
                                 for g, rc in VARIANTS)]


def par_runs(rep, test):
    """The parabolic baseline: LESPH + recon parabolic runs at the chosen courant_parabolic
    (scan runs included where they coincide), one per N."""
    c = rep.cpar.get(test)
    byN = {}
    for r in rep.sel(test, mode="parabolic", gradient=BEST[0], recon=BEST[1], nngb=64):
        cp = r["params"].get("cpar")
        if (c is None and cp == "none") or (c is not None and cp not in ("none", "auto")
                                            and float(cp) == c):
            N = int(r["params"]["N"])
            if N not in byN or byN[N].get("scan"):
                byN[N] = r
    return [byN[N] for N in sorted(byN)]


def compare_table(rep, test, lead_name, key, values, Ns, extra, **fixed):
    """Table of the runs at each N and each value of the parameter key, the others fixed."""
    rows = []
    for N in Ns:
        for v in values:
            r = rep.one(test, N=N, **dict(fixed, **{key: v}))
            if r is not None:
                rows.append(([str(v), str(N)], r))
    rep.table([lead_name, "N"], rows, extra)


def variants_table(rep, test, Ns, base, extra):
    rows = []
    for g, rc in VARIANTS:
        for N in Ns:
            r = rep.one(test, N=N, gradient=g, recon=rc, **base)
            if r is not None:
                rows.append(([vlabel(g, rc), str(N)], r))
    rep.table(["variant", "N"], rows, extra)


def cpar_section(rep, test, name_N):
    scan = rep.sel(test, scan=True)
    if not scan:
        return
    c, rows, rule = choose_cpar(scan, test)
    rep.w("**Parabolic time-step scan** (%s = %s, LESPH + recon, explicit parabolic mode, "
          "dt = courant_parabolic h^2 / kappa): %s" % (name_N, scan[0]["params"]["N"], rule))
    rep.w()
    rep.w("| courant_parabolic | steps | wall (s) | L1 | umin | umax | bounded | stable |")
    rep.w("|---|---|---|---|---|---|---|---|")
    for row in rows:
        r = row["run"]
        if rep.ok(r):
            rep.w("| %g | %d | %.2f | %s | %.5f | %.5f | %s | %s |" % (
                row["cpar"], r["steps"], r["loop_time"], fmt(r["L1"]), r["umin"], r["umax"],
                "yes" if row["bounded"] else "no", "yes" if row["stable"] else "**no**"))
        else:
            rep.w("| %g | FAILED (%s) | | | | | no | **no** |" % (row["cpar"], r.get("why", "")[:60]))
    rep.w()
    rep.w("Chosen courant_parabolic for the %s baseline: **%s**." % (test, fmt(c, "%g")))
    rep.w()


def baseline_section(rep, test, par_all, base, extra, setting):
    """The explicit parabolic baseline's subsection (setting: its tensor and neighbours)."""
    rep.w("### Explicit parabolic baseline (LESPH + recon, %s)" % setting)
    rep.w()
    cpar_section(rep, test, "N")
    rows = [(["parabolic", r["params"]["cpar"], str(r["params"]["N"])], r) for r in par_all]
    rep.table(["mode", "courant_parabolic", "N"], rows, extra)
    hyp = rep.sel(test, gradient=BEST[0], recon=BEST[1], **base)
    ratio(rep, hyp, par_all, "%s, LESPH + recon, %s, wall = Loop time" % (test, setting))
    exact_gap(rep, hyp, par_all)


def ratio(rep, hyp, par, what):
    """Wall-time ratio hyperbolic / parabolic at equal L1 (see the text written)."""
    hyp = {int(r["params"]["N"]): r for r in hyp if rep.ok(r) and finite(r["L1"])}
    par = {int(r["params"]["N"]): r for r in par if rep.ok(r) and finite(r["L1"])}
    common = sorted(set(hyp) & set(par))
    if not common:
        rep.w("Hyperbolic/parabolic wall-time ratio at equal L1: not available (no N with both a "
              "hyperbolic and a parabolic run).")
        rep.w()
        return None
    N = common[-1]
    h = hyp[N]
    pts = sorted(par.values(), key=lambda r: r["L1"])
    L1s = [r["L1"] for r in pts]
    head = ("**Hyperbolic vs parabolic at equal L1** (%s). Method: take the largest N with both a "
            "hyperbolic and a parabolic run (N = %d; hyperbolic L1 = %.3e in %.2f s) and find the "
            "parabolic wall time at that L1 by linear interpolation of log(wall time) against log(L1) "
            "between the two parabolic runs that bracket it (parabolic runs at N = %s). "
            % (what, N, h["L1"], h["loop_time"], ", ".join(str(k) for k in sorted(par))))
    equal_N = "At equal N (N = %d) the ratio is %.3g, with parabolic L1 = %.3e." % (
        N, h["loop_time"] / par[N]["loop_time"], par[N]["L1"])
    if h["L1"] > L1s[-1]:
        c = max(pts, key=lambda r: r["L1"])
        ratio = h["loop_time"] / c["loop_time"]
        rep.w(head + "Here every parabolic run is more accurate than the hyperbolic one (the coarsest, "
              "N = %s, has L1 = %.3e in %.2f s), so no interpolation is possible without extrapolating; "
              "the parabolic method reaches a smaller error in %.2f s, which bounds the ratio: "
              "hyperbolic / parabolic wall time at equal L1 **>= %.3g**. "
              % (c["params"]["N"], c["L1"], c["loop_time"], c["loop_time"], ratio) + equal_N)
    elif h["L1"] < L1s[0]:
        c = min(pts, key=lambda r: r["L1"])
        ratio = h["loop_time"] / c["loop_time"]
        rep.w(head + "Here the hyperbolic run is more accurate than every parabolic run (the finest, "
              "N = %s, has L1 = %.3e in %.2f s), so the parabolic method needs more than %.2f s: "
              "hyperbolic / parabolic wall time at equal L1 **<= %.3g**. "
              % (c["params"]["N"], c["L1"], c["loop_time"], c["loop_time"], ratio) + equal_N)
    else:
        t_par, how = interp_loglog(L1s, [r["loop_time"] for r in pts], h["L1"])
        ratio = h["loop_time"] / t_par if t_par else None
        rep.w(head + "Interpolated parabolic wall time: %s s; hyperbolic / parabolic wall time at equal "
              "L1 = **%s**. " % (fmt(t_par, "%.3g"), fmt(ratio, "%.3g")) + equal_N)
    rep.w()
    return ratio


def exact_gap(rep, hyp, par):
    """Size of the hyperbolic correction: L1 between the two exact solutions on the same particles."""
    import numpy as np
    hyp = {int(r["params"]["N"]): r for r in hyp if rep.ok(r)}
    par = {int(r["params"]["N"]): r for r in par if rep.ok(r)}
    rows = []
    for N in sorted(set(hyp) & set(par)):
        a, b = read_dump(hyp[N].get("dump")), None
        if a is None:
            continue
        ea, ia = a["c_err"].copy(), a["id"].copy()
        b = read_dump(par[N].get("dump"))
        if b is None or len(b["id"]) != len(ia) or not np.array_equal(b["id"], ia):
            continue
        gap = float(np.mean(np.abs(ea - b["c_err"])))
        rows.append((N, gap, hyp[N]["L1"], par[N]["L1"]))
    if rows:
        rep.w("Size of the hyperbolic correction to the exact solution: L1 distance between the "
              "hyperbolic (tau = %s) and parabolic exact solutions on the same particles at t_end, "
              "next to the schemes' own errors:" % hyp[rows[0][0]]["params"]["tau"])
        rep.w()
        rep.w("| N | L1(exact_hyp - exact_par) | L1 hyperbolic run | L1 parabolic run |")
        rep.w("|---|---|---|---|")
        for N, gap, lh, lp in rows:
            rep.w("| %d | %.3e | %.3e | %.3e |" % (N, gap, lh, lp))
        rep.w()


def figures(rep, test, cg):
    """The convergence and work-precision figures (cg: (label, results, style); the first five,
    the variants and the parabolic baseline, go on the work-precision plot)."""
    rep.image("%s convergence" % test, rep.conv_plot(test, cg, "%s_convergence.png" % test, "%s: L1 vs N" % test))
    rep.image("%s work-precision" % test,
              rep.wp_plot(cg[:5], "%s_work_precision.png" % test,
                          "%s: L1 vs wall time (labels: N), hyperbolic and explicit parabolic" % test))


def variant_groups(rep, test, base, par_all):
    """The plot groups of the four variants and the parabolic baseline."""
    cg = [(vlabel(g, rc), rep.sel(test, gradient=g, recon=rc, **base), st) for (g, rc), st in zip(VARIANTS, STYLES)]
    cg.append(("parabolic", par_all, "k^-"))
    return cg
