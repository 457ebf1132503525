"""Section 7: the circularly polarised Alfvén wave (examples/alfven, SPMHD): LESPH and SPH
gradients, the wave along x and off the lattice axes; L1 of B_perp, the amplitude ratio and the
phase lag against the exact wave (the example's alfven_error.py)."""

import math

from .core import VARIANTS, example_module, fmt, run, vlabel

HEADLINE = ("L1_Bperp", "L1_Bperp")
# Alfven wave runs: (geom, nx, gradient, recon). Aligned: nx x 6 x 6 particles, ~4.4 nx steps
# (0.8 / 1.9 / 5.5 / 22 s process wall at nx = 16 / 32 / 64 / 128); rotated: 12 round(nx sqrt(5)/2)^2
# particles (2.6 / 18 / 143 s at nx = 16 / 32 / 64), examples/alfven/README.md
ALFVEN_VARIANTS = [("lesph", "no"), ("sph", "no")]
ALFVEN_QUICK = [("aligned", nx, g, r) for g, r in ALFVEN_VARIANTS for nx in (16, 32, 64)] + \
    [("rotated", nx, "lesph", "no") for nx in (16, 32)]
ALFVEN_FULL = [("aligned", nx, g, r) for g, r in ALFVEN_VARIANTS for nx in (16, 32, 64, 128)] + \
    [("rotated", nx, "lesph", "no") for nx in (16, 32, 64)]
ALFVEN_SMOKE = [("aligned", 16, "lesph", "no")]         # about 1 s
RUNS = {"full": ALFVEN_FULL, "quick": ALFVEN_QUICK, "issue": ALFVEN_QUICK, "smoke": ALFVEN_SMOKE}


def tag(p):
    return "alfven_%s_nx%s_%s_recon%s_n%s" % (p["geom"], p["nx"], p["gradient"], p["recon"], p["nngb"])


def npart(p):
    if p["geom"] == "rotated":                     # 2 ny x ny x 6, ny = round(nx sqrt(5)/2)
        return 12 * int(round(int(p["nx"]) * math.sqrt(5.0) / 2.0)) ** 2
    return 36 * int(p["nx"])                       # nx x 6 x 6


def cost(p):
    """Rough single-core seconds: ~4.4 nx steps to t = 1 (72 at nx = 16, 281 at 64), 8-8.5 us per
    particle-step with the set-up and the dump (process wall, examples/alfven/README.md: aligned
    nx = 64 5.5 s, rotated nx = 32 18 s, nx = 64 143 s)."""
    tend = float(p.get("tend", 1.0))
    return 0.5 + npart(p) * 4.4 * float(p["nx"]) * tend * 8.5e-6


def plan(mode):
    return [run("alfven", geom=geom, nx=nx, gradient=g, recon=r, nngb=64) for geom, nx, g, r in RUNS[mode]]


def analyse(res):
    """alfven_error.analyse: L1 of B_perp, the amplitude ratio and the phase lag against the exact
    wave at the time in <tag>.info."""
    a = example_module("alfven", "alfven_error").analyse(res["dump"])
    res["t_end"] = float(a["time"])
    res["per_wavelength"] = float(a["n"])
    for k in ("L1_B1", "L1_Bz", "L1_Bperp", "amp_ratio", "phase_lag", "L1_Bpar", "L1_vperp"):
        res[k] = float(a[k])


def section(rep):
    rs, d = rep.begin("alfven", "## 7. Circularly polarised Alfvén wave (SPMHD)")
    if not rs:
        return
    rep.w("`examples/alfven/in.alfven` (README there; physics.md §4.3b, after Tóth 2000): a circularly "
          "polarised Alfvén wave, an exact nonlinear solution of ideal MHD, on a cubic lattice (periodic; "
          "rho = 1, P = 0.1, gamma = 5/3, B_par = 1, amplitude 0.1, wavelength 1, so v_A = 1 and the period "
          "is 1). Geometry `aligned`: the wave vector along x, nx x 6 x 6 particles (nx per wavelength); "
          "`rotated`: wave vector (1, 2)/sqrt(5), off the lattice axes, 2 ny x ny x 6 particles with "
          "ny = round(nx sqrt(5)/2) (1/spacing per wavelength: the `per wavelength` column). `pair_style "
          "hypdiff/hydro ... mhd yes` with %s neighbours, courant %s, clean %s, resist_alpha %s, "
          "resist_speed %s (the input's defaults), gradient and recon as in the table; the run stops at "
          "the first step with time >= tend = %s (one period), where the exact solution is the initial "
          "profile moved by v_A t_end (`t_end`, from `<tag>.info`). From the final dump, "
          "`examples/alfven/alfven_error.py` (`analyse`): **L1_Bperp** = particle mean of |B_perp - "
          "B_perp,exact|, and the least-squares fit of B.e1 + i B_z to a circularly polarised wave: its "
          "amplitude over the initial one (**amp ratio**, < 1: damped) and its lag behind the exact wave "
          "(**phase lag**, in wavelengths, > 0: slower than v_A). Energy drift: the RESULT line's relative "
          "change of sum m (v^2/2 + u + B^2/(2 rho)); h abs(div B)/abs(B): the RESULT line's mean over "
          "the particles at the end. Wall time: `Loop time` of the timed run."
          % (d.get("nngb"), d.get("courant"), d.get("clean"), d.get("resist"), d.get("rspeed"),
             d.get("tend")))
    rep.w()
    cols = [("particles", "particles", "%d"), ("per_wavelength", "per wavelength", "%.2f"),
            ("steps", "steps", "%d"), ("t_end", "t_end", "%.4f"), ("loop_time", "wall (s)", "%.2f"),
            ("us_pps", "us/(particle step)", "%.2f"), ("L1_Bperp", "L1_Bperp", "%.3e"),
            ("amp_ratio", "amp ratio", "%.4f"), ("phase_lag", "phase lag", "%+.4f"),
            ("dE_rel", "energy drift", "%.2e"), ("divb_mean", "h abs(div B)/abs(B)", "%.1e")]
    geoms = [g for g in ("aligned", "rotated") if rep.sel("alfven", geom=g)]
    groups = []                                          # (label, geometry, variant, results)
    for geom in geoms:
        for g, rc in ALFVEN_VARIANTS + [v for v in VARIANTS if v not in ALFVEN_VARIANTS]:
            sel = sorted(rep.sel("alfven", geom=geom, gradient=g, recon=rc), key=lambda r: int(r["params"]["nx"]))
            if sel:
                groups.append(("%s, %s" % (vlabel(g, rc), geom), geom, (g, rc), sel))
    rows = [([vlabel(*v), geom, r["params"]["nx"]], r) for _, geom, v, sel in groups for r in sel]
    rep.gtable(["variant", "geometry", "nx"], rows, cols)
    rep.w("Convergence (L1_Bperp ~ n^-p, n = particles per wavelength; p by least squares in log-log over "
          "all resolutions of a variant and geometry, and between its two largest):")
    rep.w()
    ppw = lambda r: r["per_wavelength"]   # noqa: E731
    slopes = rep.conv_table("alfven", [(lab, sel) for lab, _, _, sel in groups], y="L1_Bperp", x=ppw,
                            xname="n")
    # findings, all from the runs above
    facts = []
    okg = [(lab, geom, v, [r for r in sel if rep.ok(r)]) for lab, geom, v, sel in groups]
    for lab, geom, v, ok in okg:
        if len(ok) < 2:
            continue
        p = slopes.get(lab)
        order = ("about second order" if p >= 1.8 else "between first and second order" if p >= 1.2
                 else "about first order" if p >= 0.8 else "below first order") if p is not None else "-"
        a, b = ok[0], ok[-1]
        facts.append("- %s: L1_Bperp %.3e at %.4g per wavelength -> %.3e at %.4g (p = %s, %s); amp ratio "
                     "%.4f -> %.4f, phase lag %+.4f -> %+.4f wavelengths. At the finest of these the phase "
                     "part of the error, 2 pi abs(lag) = %.2e, is %.1fx the damping part 1 - amp ratio = %.2e."
                     % (lab, a["L1_Bperp"], a["per_wavelength"], b["L1_Bperp"], b["per_wavelength"],
                        fmt(p, "%.2f"), order, a["amp_ratio"], b["amp_ratio"], a["phase_lag"], b["phase_lag"],
                        2 * math.pi * abs(b["phase_lag"]),
                        2 * math.pi * abs(b["phase_lag"]) / max(abs(1 - b["amp_ratio"]), 1e-300),
                        1 - b["amp_ratio"]))
    byv = {(geom, v): {int(r["params"]["nx"]): r for r in ok} for _, geom, v, ok in okg}
    les, sph = byv.get(("aligned", ("lesph", "no")), {}), byv.get(("aligned", ("sph", "no")), {})
    common = sorted(set(les) & set(sph))
    if common:
        facts.append("- Aligned, SPH against LESPH gradients at equal nx: L1_Bperp ratio SPH / LESPH %s."
                     % ", ".join("%.2f (nx = %d)" % (sph[n]["L1_Bperp"] / les[n]["L1_Bperp"], n) for n in common))
    rot = byv.get(("rotated", ("lesph", "no")), {})
    both = sorted(set(les) & set(rot))
    if both:
        facts.append("- LESPH, rotated against aligned at equal nx: L1_Bperp ratio %s (the rotated runs have "
                     "1/spacing = %s per wavelength, and %s times the particles, which sets their place on "
                     "the wall-time axis)." % (
                         ", ".join("%.3f (nx = %d)" % (rot[n]["L1_Bperp"] / les[n]["L1_Bperp"], n) for n in both),
                         ", ".join("%.2f" % rot[n]["per_wavelength"] for n in both),
                         ", ".join("%.2f" % (rot[n]["particles"] / les[n]["particles"]) for n in both)))
    if sph and les:
        best = min(sph.values(), key=lambda r: r["L1_Bperp"])
        cheaper = sorted([r for r in les.values() if r["L1_Bperp"] <= best["L1_Bperp"]],
                         key=lambda r: r["loop_time"])
        if cheaper:
            c = cheaper[0]
            facts.append("- Work-precision (aligned): SPH's smallest L1_Bperp, %.3e (nx = %s, %.2f s), is beaten "
                         "by LESPH at nx = %s (%.3e) in %.2f s, %.1fx less wall time." % (
                             best["L1_Bperp"], best["params"]["nx"], best["loop_time"], c["params"]["nx"],
                             c["L1_Bperp"], c["loop_time"], best["loop_time"] / max(c["loop_time"], 1e-300)))
        else:
            facts.append("- Work-precision (aligned): no LESPH run reaches SPH's smallest L1_Bperp (%.3e, nx = %s)."
                         % (best["L1_Bperp"], best["params"]["nx"]))
    good = [r for r in rs if rep.ok(r)]
    # one sentence of what the section shows, from the same numbers
    short = []
    if slopes.get("LESPH, aligned") is not None:
        short.append("with LESPH gradients the aligned wave's L1_Bperp falls as n^-%.2f" % slopes["LESPH, aligned"])
    if both:
        dev = max(abs(rot[n]["L1_Bperp"] / les[n]["L1_Bperp"] - 1) for n in both)
        short.append("the wave off the lattice axes has the same error to within %.1f %%" % (100 * dev))
    if slopes.get("SPH, aligned") is not None and common:
        n = common[-1]
        short.append("with plain SPH gradients it falls only as n^-%.2f, so at nx = %d SPH's error is %.1fx "
                     "LESPH's" % (slopes["SPH, aligned"], n, sph[n]["L1_Bperp"] / les[n]["L1_Bperp"]))
    if good:
        ph = sum(1 for r in good if 2 * math.pi * abs(r["phase_lag"]) > abs(1 - r["amp_ratio"]))
        short.append("the error is mostly a phase error (2 pi abs(phase lag) > 1 - amp ratio) in %s %d "
                     "run(s)%s" % ("all" if ph == len(good) else "%d of the" % ph, len(good),
                                 ", the wave lagging behind v_A" if all(r["phase_lag"] > 0 for r in good) else ""))
    if short:
        facts.insert(0, "- In short: " + "; ".join(short) + ".")
    if good:
        facts.append("- Largest abs(energy drift) %.2e, largest mean h abs(div B)/abs(B) %.1e over %d run(s)." % (
            max(abs(r["dE_rel"]) for r in good), max(r.get("divb_mean", float("nan")) for r in good), len(good)))
    rep.facts(facts, "Observations (computed from the tables):")
    styles = {("aligned", ("lesph", "no")): "s-", ("aligned", ("sph", "no")): "o--",
              ("rotated", ("lesph", "no")): "^-", ("rotated", ("sph", "no")): "v--"}
    cg = [(lab, sel, styles.get((geom, v), "x:")) for lab, geom, v, sel in groups]
    rep.image("alfven convergence",
              rep.conv_plot("alfven", cg, "alfven_convergence.png", "Alfvén wave: L1 of B_perp vs resolution",
                            y="L1_Bperp", x=ppw, xlabel="particles per wavelength"))
    rep.image("alfven work-precision",
              rep.wp_plot(cg, "alfven_work_precision.png", "Alfvén wave: L1 of B_perp vs wall time (labels: nx)",
                          y="L1_Bperp", n="nx"))
