#!/usr/bin/env python3
"""The shear wave's viscous decay against its exact solution a(t) = exp(-nu k^2 t)
(pair_style hypdiff/hydro nu; in.shear). Runs the set below (or reads out/ with --no-run), fits the
decay rate of the projected amplitude, a(t) = exp(-s t) by least squares on ln a, and compares it
with nu k^2 at 8, 16 and 32 particles per wavelength; the inviscid control (nu 0, the same
wavelength and time) gives the scheme's own damping, s_0, which the table subtracts.

  /usr/bin/python3 shear_decay.py [--lmp LMP] [--no-run] [--out out]

Writes shear_decay.md (the table) and shear_decay.png (a(t) against the exact solution, and the
rate error against resolution)."""
import argparse
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

# label, particles per wavelength, in.shear variables
RES = (("8", 8, dict(nwave=2)), ("16", 16, dict(nwave=1)), ("32", 32, dict(nwave=1, repx=2)))
SCHEMES = (("lesph_recon", dict(gradient="lesph", recon="yes")),
           ("lesph_recon_av_off", dict(gradient="lesph", recon="yes", avswitch="none", alpha=0, beta=0)),
           ("lesph_recon_av_off_n128", dict(gradient="lesph", recon="yes", avswitch="none", alpha=0, beta=0, nngb=128)),
           ("sph", dict(gradient="sph", recon="no")))
NU = 0.5


def tag_of(scheme, res, nu):
    return f"{scheme}_{res}_nu{nu}"


def run(lmp, out, scheme, kw, res, rkw, nu, tcontrol=None):
    tag = tag_of(scheme, res, nu)
    cmd = [lmp, "-in", "in.shear", "-log", os.path.join(out, tag + ".log"), "-screen", "none"]
    v = dict(nu=nu, out=out, tag=tag, **kw, **rkw)
    if tcontrol is not None:
        v["tcontrol"] = tcontrol
    for k, x in v.items():
        cmd += ["-var", k, str(x)]
    p = subprocess.run(cmd, cwd=HERE, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"in.shear {tag} failed:\n{p.stdout[-2000:]}{p.stderr[-2000:]}")
    return tag


def load(out, tag):
    return np.loadtxt(os.path.join(out, tag + ".txt"), ndmin=2)


def rate(d):
    t, a = d[:, 0], d[:, 2]
    ok = a > 0
    # ln a = -s t through a(0) = 1
    return -np.sum(t[ok] * np.log(a[ok])) / np.sum(t[ok] ** 2)


def loop_time(out, tag):
    with open(os.path.join(out, tag + ".log")) as f:
        for line in f:
            if line.startswith("Loop time of"):
                return float(line.split()[3])
    return float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lmp", default=os.path.join(HERE, "..", "..", "build", "lmp"))
    ap.add_argument("--no-run", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "out"))
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    lmp = os.path.abspath(a.lmp)
    rows = []
    for scheme, kw in SCHEMES:
        for res, ppw, rkw in RES:
            if not a.no_run:
                run(lmp, out, scheme, kw, res, rkw, NU)
            d = load(out, tag_of(scheme, res, NU))
            s_exact = d[-1, 1] / d[-1, 0]    # nu k^2
            if not a.no_run:
                run(lmp, out, scheme, kw, res, rkw, 0, tcontrol=d[-1, 0])
            d0 = load(out, tag_of(scheme, res, 0))
            s, s0 = rate(d), rate(d0)
            e = d[:, 6]
            rows.append(dict(scheme=scheme, ppw=ppw, s=s, s0=s0, exact=s_exact, err=(s - s0) / s_exact - 1.0,
                             err_raw=s / s_exact - 1.0, a_end=d[-1, 2], exact_end=d[-1, 3],
                             de=abs(e[-1] - e[0]) / e[0], steps=len(d), loop=loop_time(out, tag_of(scheme, res, NU)),
                             t=d[:, 0], a=d[:, 2], a0=d0[:, 2], t0=d0[:, 0], nkt=d[:, 1]))
    lines = ["# Shear wave decay by the physical viscosity (nu = %g, in.shear)" % NU, "",
             "Command: `/usr/bin/python3 examples/shear_viscosity/shear_decay.py`. Exact: a(t) = exp(-nu k^2 t), "
             "run to nu k^2 t = 1. s: the fitted rate; s_0: the inviscid control's (nu 0) over the same time; "
             "error = (s - s_0)/(nu k^2) - 1 (the viscosity's operator against nu lap v); raw = s/(nu k^2) - 1.", "",
             "| scheme | per wavelength | nu k^2 | s | s_0 | error | raw error | a(t_end) | exact | energy drift | loop s |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scheme']} | {r['ppw']} | {r['exact']:.5f} | {r['s']:.5f} | {r['s0']:+.5f} | "
                     f"{100 * r['err']:+.2f} % | {100 * r['err_raw']:+.2f} % | {r['a_end']:.4f} | {r['exact_end']:.4f} | "
                     f"{r['de']:.1e} | {r['loop']:.1f} |")
    # the convergence of the operator's error (artificial viscosity off: the module alone)
    for scheme in ("lesph_recon_av_off", "lesph_recon_av_off_n128"):
        lr = [r for r in rows if r["scheme"] == scheme]
        if len(lr) == 3 and all(r["err"] != 0 for r in lr):
            sl = [np.log(abs(lr[k]["err"]) / abs(lr[k + 1]["err"])) / np.log(2.0) for k in (0, 1)]
            lines += ["", f"{scheme}: |error| {100 * abs(lr[0]['err']):.2f} %, {100 * abs(lr[1]['err']):.2f} %, "
                      f"{100 * abs(lr[2]['err']):.2f} % at 8, 16, 32 per wavelength (slopes {sl[0]:.2f}, {sl[1]:.2f})."]
    lines += ["", "SPH (gradient sph) is not a clean decay: its sheared glass pushes back (the restoring force of "
              "examples/mti/README.md), so its fitted rate is not the viscosity's."]
    with open(os.path.join(HERE, "shear_decay.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for r in rows:
        if r["scheme"] != "lesph_recon":
            continue
        ax[0].plot(r["nkt"], r["a"], label=f"{r['ppw']} per wavelength")
    x = np.linspace(0, 1, 50)
    ax[0].plot(x, np.exp(-x), "k--", label="exact exp(-nu k^2 t)")
    ax[0].set_xlabel("nu k^2 t")
    ax[0].set_ylabel("a(t)/A")
    ax[0].set_title("LESPH + recon, nu = %g" % NU)
    ax[0].legend(fontsize=8)
    for scheme, _ in SCHEMES:
        rs = [r for r in rows if r["scheme"] == scheme]
        ax[1].loglog([r["ppw"] for r in rs], [max(abs(r["err"]), 1e-5) for r in rs], "o-", label=scheme)
    p = np.array([8, 32])
    ax[1].loglog(p, 0.05 * (p / 8.0) ** -2, "k:", label="slope -2")
    ax[1].set_xlabel("particles per wavelength")
    ax[1].set_ylabel("|rate error| (control subtracted)")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "shear_decay.png"), dpi=110)


if __name__ == "__main__":
    main()
