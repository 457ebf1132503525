#!/usr/bin/python3
"""Circularly polarised Alfven wave: L1 errors of the transverse field against the exact solution,
and their convergence with resolution.

usage: /usr/bin/python3 alfven_error.py DUMP [DUMP ...] [-o SUMMARY.txt]

Each DUMP is a final dump of in.alfven (out/<tag>.dump, columns id x y z vx vy vz d_rho d_u
d2_B[1] d2_B[2] d2_B[3] v_psi d_h); the wave's parameters and the dump's time are read from the
file next to it, <tag>.info (time, dir, unit wave vector cx cy, wavelength, amplitude, B_par, rho,
spacing).

The exact solution is the initial profile translated by dir * v_A * t along the wave vector k
(v_A = B_par/sqrt(rho)):
    B_1 = A sin(2 pi (x_par - dir v_A t)/lambda),   B_z = A cos(2 pi (x_par - dir v_A t)/lambda)
with x_par = r.k and B_1 = B.e1 the in-plane transverse component (e1 = z x k; B_y when k = x).
For each dump it prints one line
    ALFVEN tag=... per_wavelength=... time=... L1_B1=... L1_Bz=... L1_Bperp=... amp_ratio=...
           phase_lag=... L1_Bpar=... L1_vperp=...
- L1_B1, L1_Bz: particle means of |B_1 - exact| and |B_z - exact|;
- L1_Bperp: particle mean of the length of the transverse error vector, |B_perp - exact|;
- amp_ratio: amplitude of the least-squares fit B_1 + i B_z ~ a exp(-i phase) over the initial
  amplitude A (< 1: the wave is damped);
- phase_lag: the phase of that fit behind the exact phase, as a fraction of a wavelength
  (> 0: the wave is slower than v_A);
- L1_Bpar: particle mean of |B.k - B_par| (exactly 0 in the exact solution);
- L1_vperp: as L1_Bperp for the transverse velocity (exact v_perp = -dir B_perp/sqrt(rho)).
Dumps of the same geometry (same k) with different resolutions are fitted together: the slope
of log L1 against log(particles per wavelength) (L1 ~ n^slope; -2 is second order).  The lines
and the slopes go to stdout and, with -o, to SUMMARY.txt.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from plotlib import read_dump, write_lines  # noqa: E402

BCOLS = ("d2_B[1]", "d2_B[2]", "d2_B[3]")


def read_info(path):
    ipath = path[:-5] + ".info" if path.endswith(".dump") else path + ".info"
    try:
        with open(ipath) as f:
            words = f.read().split()
    except OSError:
        raise SystemExit(f"{path}: cannot read {ipath} (written by in.alfven)")
    info = {}
    for w in words:
        k, _, v = w.partition("=")
        info[k] = float(v)
    return info


def analyse(path):
    """Dict of the errors of one dump (see the module docstring)."""
    d, box = read_dump(path, ("x", "y", "vx", "vy", "vz") + BCOLS)
    info = read_info(path)
    cx, cy, lam, amp = info["cx"], info["cy"], info["lambda"], info["amp"]
    bpar, rho, t, sgn = info["bpar"], info["rho"], info["time"], info["dir"]
    va = bpar / np.sqrt(rho)
    xpar = cx * d["x"] + cy * d["y"]
    phase = 2.0 * np.pi * (xpar - sgn * va * t) / lam
    b1 = -cy * d["d2_B[1]"] + cx * d["d2_B[2]"]
    bz = d["d2_B[3]"]
    bp = cx * d["d2_B[1]"] + cy * d["d2_B[2]"]
    e1 = b1 - amp * np.sin(phase)
    ez = bz - amp * np.cos(phase)
    v1 = -cy * d["vx"] + cx * d["vy"]
    fv1 = v1 + sgn * amp * np.sin(phase) / np.sqrt(rho)
    fvz = d["vz"] + sgn * amp * np.cos(phase) / np.sqrt(rho)
    # B_1 + i B_z = A (sin ph + i cos ph) = i A exp(-i ph): fit c in (B_1 + i B_z) = c i exp(-i ph)
    z = (b1 + 1j * bz) / (1j * np.exp(-1j * phase))
    c = np.mean(z)
    return {
        "tag": os.path.splitext(os.path.basename(path))[0],
        "n": lam / info["spacing"],
        "cx": cx, "cy": cy, "time": t, "particles": len(b1),
        "L1_B1": np.mean(np.abs(e1)), "L1_Bz": np.mean(np.abs(ez)),
        "L1_Bperp": np.mean(np.hypot(e1, ez)),
        "amp_ratio": abs(c) / amp,
        # c = |c| exp(i delta): the wave's phase is ph - delta, i.e. the wave sits delta/(2 pi)
        # wavelengths further along +k than the exact one: behind it by -sgn delta/(2 pi)
        "phase_lag": -sgn * np.angle(c) / (2.0 * np.pi),
        "L1_Bpar": np.mean(np.abs(bp - bpar)),
        "L1_vperp": np.mean(np.hypot(fv1, fvz)),
    }


def slope(ns, vals):
    return np.polyfit(np.log(ns), np.log(vals), 1)[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dumps", nargs="+", help="final dumps written by in.alfven")
    ap.add_argument("-o", "--out", help="also write the lines to this file")
    args = ap.parse_args()
    rows = [analyse(p) for p in args.dumps]
    lines = []
    for r in rows:
        lines.append(
            f"ALFVEN tag={r['tag']} particles={r['particles']} per_wavelength={r['n']:.4g} "
            f"time={r['time']:.6g} L1_B1={r['L1_B1']:.4e} L1_Bz={r['L1_Bz']:.4e} "
            f"L1_Bperp={r['L1_Bperp']:.4e} amp_ratio={r['amp_ratio']:.5f} "
            f"phase_lag={r['phase_lag']:+.5f} L1_Bpar={r['L1_Bpar']:.3e} "
            f"L1_vperp={r['L1_vperp']:.4e}")
    # group by geometry (wave vector) and by the rest of the tag (variant) without the resolution
    groups = {}
    for r in rows:
        variant = "_".join(w for w in r["tag"].split("_") if not w.startswith("nx"))
        groups.setdefault((round(r["cx"], 6), round(r["cy"], 6), variant), []).append(r)
    for (cx, cy, variant), g in sorted(groups.items()):
        g = sorted(g, key=lambda r: r["n"])
        if len(g) < 2:
            continue
        ns = [r["n"] for r in g]
        s = {q: slope(ns, [r[q] for r in g]) for q in ("L1_B1", "L1_Bz", "L1_Bperp")}
        lines.append(
            f"SLOPE variant={variant} k=({cx:.4f},{cy:.4f}) per_wavelength="
            + ",".join(f"{n:.4g}" for n in ns)
            + f" L1_B1={s['L1_B1']:.3f} L1_Bz={s['L1_Bz']:.3f} L1_Bperp={s['L1_Bperp']:.3f}")
    write_lines(lines, args.out)


if __name__ == "__main__":
    main()
