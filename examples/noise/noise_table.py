#!/usr/bin/env python3
"""rms |v|/c_s against t (box sound-crossing times) from in.noise's out/<tag>.txt files.
  python3 noise_table.py out/*.txt            # table: t = 0.6, 2, 5 and the saturated value
  python3 noise_table.py --series out/x.txt   # the whole series (t, rms, max, rms ds/s)
The saturated value is the mean of rms |v|/c_s over the last t_cross of the run (t in [tend-1, tend]).
"""
import sys
import numpy as np


def load(path):
    a = np.loadtxt(path, comments="#", ndmin=2)
    return a


def at(a, t):
    k = np.searchsorted(a[:, 0], t)
    if k >= len(a):
        return float("nan")
    return a[k, 1]


def main():
    args = sys.argv[1:]
    if args and args[0] == "--series":
        a = load(args[1])
        step = max(1, len(a) // 40)
        print("# t/t_cross  rms|v|/c_s  max|v|/c_s  rms(ds/s)  rms(du/u)")
        for row in a[::step]:
            print(f"{row[0]:8.3f}  {row[1]:.3e}  {row[2]:.3e}  {row[3]:.3e}  {row[4]:.3e}")
        return
    print(f"| {'run':42s} | t=0.6 | t=2 | t=5 | saturated (mean t in [tend-1,tend]) | max rms | rms ds/s at end | tend |")
    print("|---|---|---|---|---|---|---|---|")
    for p in args:
        a = load(p)
        tend = a[-1, 0]
        sat = a[a[:, 0] >= tend - 1.0, 1].mean()
        name = p.split("/")[-1].replace(".txt", "")
        print(f"| {name:42s} | {at(a, 0.6):.2e} | {at(a, 2.0):.2e} | {at(a, 4.999):.2e} | {sat:.2e} | "
              f"{a[:, 1].max():.2e} | {a[-1, 3]:.2e} | {tend:.2f} |")


if __name__ == "__main__":
    main()
