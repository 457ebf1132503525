#!/usr/bin/env python3
"""Compare the accuracy figures of two report runs (results.json of tools/report/report.py).

    /usr/bin/python3 tools/report/compare_results.py OLD/results.json NEW/results.json [--rtol 1e-9] [--strict]

For every run present in both (matched by tag) it compares the numeric RESULT fields (L1, L2,
Linf, energies, extrema, ...; not the timings, the command or the binary id) and prints the
largest relative difference per field, the runs that differ by more than --rtol, and the runs
present in only one of the files. Exit status 1 if any figure differs by more than --rtol.
Used to show that a restructuring leaves every published figure unchanged to round-off.

With --strict (for two reports made from the same run logs, e.g. with --reuse, where every
figure must be the same to the bit: use it with --rtol 0) it also fails on a run present in only
one file, on a field present in only one of a run's two records, and on any difference in the
other fields but the timings and provenance (status, why, params, the hydrostatic HIST list, the
Sedov profile, ...).
"""
import argparse
import json
import math
import sys

# fields that are not accuracy figures: timings, bookkeeping, provenance
SKIP = {"loop_time", "wall", "start", "cmd", "cwd", "dump", "lmp_id", "reused", "status", "tag",
        "test", "params", "procs", "scan", "commit", "input_id"}


def numeric_fields(run):
    out = {}
    for k, v in run.items():
        if k in SKIP or isinstance(v, bool):
            continue
        if isinstance(v, (int, float)) and math.isfinite(v):
            out[k] = float(v)
    return out


# the timings and provenance, which differ between two invocations on the same logs (--strict)
PROVENANCE = {"loop_time", "wall", "start", "cmd", "cwd", "dump", "lmp_id", "reused", "commit", "input_id",
              "rc"}       # rc: the exit status, recorded by the invocation that ran the process only


def other_fields(run):
    """Every field that is neither a numeric figure (compared with --rtol) nor provenance."""
    return {k: v for k, v in run.items() if k not in PROVENANCE and not
            (k not in SKIP and not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v))}


def rel_diff(a, b):
    scale = max(abs(a), abs(b))
    return 0.0 if scale == 0.0 else abs(a - b) / scale


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rtol", type=float, default=1e-9,
                    help="largest accepted relative difference of a figure (default 1e-9)")
    ap.add_argument("--strict", action="store_true",
                    help="also fail on runs or fields present in one file only and on any difference in the "
                         "non-numeric fields (status, why, params, lists)")
    args = ap.parse_args()
    old = {r["tag"]: r for r in json.load(open(args.old))}
    new = {r["tag"]: r for r in json.load(open(args.new))}
    common = sorted(set(old) & set(new))
    worst = {}    # field -> (rel diff, tag)
    bad = []
    for tag in common:
        fo, fn = numeric_fields(old[tag]), numeric_fields(new[tag])
        for k in sorted(set(fo) & set(fn)):
            d = rel_diff(fo[k], fn[k])
            if d > worst.get(k, (-1.0, ""))[0]:
                worst[k] = (d, tag)
            if d > args.rtol:
                bad.append((tag, k, fo[k], fn[k], d))
    print(f"{len(common)} runs in both ({len(old)} old, {len(new)} new)")
    for tag in sorted(set(old) - set(new)):
        print(f"  only in old: {tag}")
    for tag in sorted(set(new) - set(old)):
        print(f"  only in new: {tag}")
    print(f"{'field':<14} {'max rel diff':>13}  run")
    for k in sorted(worst):
        d, tag = worst[k]
        print(f"{k:<14} {d:13.3e}  {tag}")
    for tag, k, a, b, d in bad:
        print(f"DIFFERS {tag} {k}: {a!r} -> {b!r} (rel {d:.3e})")
    print(f"{len(bad)} figures differ by more than {args.rtol:g}")
    if not args.strict:
        return 1 if bad else 0
    strict = [f"run only in {'old' if tag in old else 'new'}: {tag}" for tag in sorted(set(old) ^ set(new))]
    for tag in common:
        a, b = old[tag], new[tag]
        for k in sorted((set(a) ^ set(b)) - PROVENANCE):
            strict.append(f"{tag}: field {k} only in {'old' if k in a else 'new'}")
        oa, ob = other_fields(a), other_fields(b)
        for k in sorted(set(oa) & set(ob)):
            if oa[k] != ob[k] and not (isinstance(oa[k], float) and math.isnan(oa[k]) and math.isnan(ob[k])):
                strict.append(f"{tag}: {k} differs: {oa[k]!r} -> {ob[k]!r}"[:300])
    for line in strict:
        print("STRICT " + line)
    print(f"--strict: {len(strict)} differences in the runs, fields and non-numeric values")
    return 1 if bad or strict else 0


if __name__ == "__main__":
    sys.exit(main())
