#!/usr/bin/python3
"""Orszag-Tang vortex: the numbers of the README from the time series of in.orszag_tang.

usage: /usr/bin/python3 ot_summary.py SERIES.txt [SERIES.txt ...] [--tmap 0.5] [-o SUMMARY.txt]

Each SERIES.txt is out/<tag>.txt of in.orszag_tang (written by its fix print every `every` steps:
time dt E_kin E_th E_mag dE/E0 E_psi divb_mean divb_max, divb = h |div B|/|B|).  For each it
prints one line
    OT tag=... records=... t_end=... divb_mean_avg=... divb_mean_tmap=... divb_mean_end=...
       divb_max_max=... divb_max_tmap=... divb_max_end=... dE_tmap=... dE_end=... dE_absmax=...
       Emag_tmap=... Emag_end=... Ekin_end=...
- divb_mean_avg: the time average (over the records) of the particle mean of h|div B|/|B|;
- *_tmap, *_end: the record closest to t = tmap and the last record;
- divb_max_max: the largest particle value over all records;
- dE: the relative error of the total energy E_kin + E_th + E_mag against its initial value;
- Emag, Ekin: magnetic and kinetic energy relative to their values at the first record.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import plotlib  # noqa: E402

COLS = ("time", "dt", "E_kin", "E_th", "E_mag", "dE", "E_psi", "divb_mean", "divb_max")


def read_series(path):
    return plotlib.read_series(path, COLS)


def summary(path, tmap):
    s = read_series(path)
    t = s["time"]
    km = int(np.argmin(np.abs(t - tmap)))
    # time average with the trapezoidal rule over the records
    avg = np.trapz(s["divb_mean"], t) / (t[-1] - t[0]) if len(t) > 1 else s["divb_mean"][0]
    return {
        "tag": os.path.splitext(os.path.basename(path))[0], "records": len(t), "t_end": t[-1],
        "t_tmap": t[km],
        "divb_mean_avg": avg, "divb_mean_tmap": s["divb_mean"][km], "divb_mean_end": s["divb_mean"][-1],
        "divb_max_max": np.max(s["divb_max"]), "divb_max_tmap": s["divb_max"][km],
        "divb_max_end": s["divb_max"][-1],
        "dE_tmap": s["dE"][km], "dE_end": s["dE"][-1], "dE_absmax": np.max(np.abs(s["dE"])),
        "Emag_tmap": s["E_mag"][km] / s["E_mag"][0], "Emag_end": s["E_mag"][-1] / s["E_mag"][0],
        "Ekin_end": s["E_kin"][-1] / s["E_kin"][0],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("series", nargs="+", help="out/<tag>.txt written by in.orszag_tang")
    ap.add_argument("--tmap", type=float, default=0.5, help="time of the middle column")
    ap.add_argument("-o", "--out", help="also write the lines to this file")
    args = ap.parse_args()
    lines = []
    for p in args.series:
        r = summary(p, args.tmap)
        lines.append(
            f"OT tag={r['tag']} records={r['records']} t_tmap={r['t_tmap']:.4g} t_end={r['t_end']:.4g} "
            f"divb_mean_avg={r['divb_mean_avg']:.3e} divb_mean_tmap={r['divb_mean_tmap']:.3e} "
            f"divb_mean_end={r['divb_mean_end']:.3e} divb_max_max={r['divb_max_max']:.3e} "
            f"divb_max_tmap={r['divb_max_tmap']:.3e} divb_max_end={r['divb_max_end']:.3e} "
            f"dE_tmap={r['dE_tmap']:.3e} dE_end={r['dE_end']:.3e} dE_absmax={r['dE_absmax']:.3e} "
            f"Emag_tmap={r['Emag_tmap']:.4f} Emag_end={r['Emag_end']:.4f} Ekin_end={r['Ekin_end']:.4f}")
    plotlib.write_lines(lines, args.out)


if __name__ == "__main__":
    main()
