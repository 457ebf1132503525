#!/usr/bin/python3
"""Error-versus-runtime report for SPH-HYPDIFF (tests.md sections 1-3 and 7).

One command runs the slab, ring and pulse examples (and the hydro examples Sod, Sedov, the
hydrostatic atmosphere, and the SPMHD Alfven wave) over a set of variants and resolutions,
collects the RESULT lines, timings and dumps, and writes a Markdown report with PNG figures:

    /usr/bin/python3 tools/report/report.py --mode quick            # default, ~minutes on 2 cores
    /usr/bin/python3 tools/report/report.py --mode full             # paper-size sets
    /usr/bin/python3 tools/report/report.py --mode smoke            # a few tiny runs (code paths)
    /usr/bin/python3 tools/report/report.py --dry-run               # list the runs only

Output: <out>/README.md (the report), PNGs, results.json, results.csv, runs/<tag>.{log,out,dump}.
With --publish the report, PNGs, JSON and CSV are copied to report/<mode>/.
Every number in the report comes from the runs of this invocation (or, with --reuse, from the
logs of earlier identical runs in the same output folder).
"""

import argparse
import datetime
import os
import sys
import time

from hypdiff_report import core, diffusion, hydrostatic, markdown, runner
from hypdiff_report.core import GROUPS, MODES, PLAN_ORDER, REPO, TESTS


def build_plan(mode, only):
    """The runs of a mode, the tests in PLAN_ORDER, each run once (the same tag is the same
    command)."""
    if mode not in MODES:
        raise SystemExit("unknown mode %s" % mode)
    seen, runs = set(), []
    for test in PLAN_ORDER:
        for r in core.module(test).plan(mode) if test in only else []:
            if r.tag not in seen:
                seen.add(r.tag)
                runs.append(r)
    return runs


def dry_run(runs, args):
    tot = 0.0
    print("%d runs (%s mode, %s); parabolic runs with cpar=auto use the largest stable value of "
          "the scan (%s)" % (len(runs), args.mode, ",".join(args.only),
                             ", ".join("%g" % c for c in diffusion.CPAR_SCAN[args.mode])))
    for r in sorted(runs, key=lambda r: -r.est_cost()):
        c = r.est_cost()
        tot += c
        print("  %-64s %9d particles  est %7.1f s   cd examples/%s && %s" % (
            r.tag, r.npart(), c, r.test, " ".join(runner.command(r, args.lmp, "<out>/runs"))))
    print("estimated single-core total %.0f s, about %.0f s wall with %d jobs (rough)" % (
        tot, tot / args.jobs, args.jobs))


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mode", choices=["quick", "full", "smoke", "issue"], default="quick")
    ap.add_argument("--smoke", action="store_true", help="same as --mode smoke")
    ap.add_argument("--only", default=",".join(TESTS),
                    help="comma list of %s; 'hydro' = sod,sedov,hydrostatic, 'diffusion' = slab,ring,pulse, "
                         "'mhd' = alfven"
                    % ",".join(TESTS))
    ap.add_argument("--jobs", type=int, default=2, help="concurrent LAMMPS processes (default 2)")
    ap.add_argument("--lmp", default=os.path.join(REPO, "build", "lmp"))
    ap.add_argument("--out", default=None,
                    help="output folder (default report/out; report/out_issue in issue mode)")
    ap.add_argument("--publish", action="store_true",
                    help="copy README.md, PNGs, results.json/csv to report/<mode>/")
    ap.add_argument("--publish-to", default=None,
                    help="with --publish: the folder under report/ to publish to (default: the mode), "
                         "e.g. full_hydrostatic for a full-mode run of one test")
    ap.add_argument("--dry-run", action="store_true", help="list the runs and exit")
    ap.add_argument("--reuse", dest="reuse", action="store_const", const="strict", default=None,
                    help="reuse runs in <out>/runs whose command line, example input and LAMMPS binary are "
                         "unchanged and whose log has a RESULT line (others are rerun)")
    ap.add_argument("--reuse-any", dest="reuse", action="store_const", const="any",
                    help="as --reuse, but compare only the command line (to regenerate tables and plots "
                         "after editing this script, whatever the binary)")
    ap.add_argument("--max-N", type=int, default=0,
                    help="drop ring/pulse runs with N above this (a cheaper subset; 0: no cap)")
    ap.add_argument("--timeout", type=float, default=None,
                    help="per-run limit in seconds (default 1500 quick/smoke, none full)")
    args = ap.parse_args()
    if args.smoke:
        args.mode = "smoke"
    only = []
    for t in (t.strip() for t in args.only.split(",")):
        if not t:
            continue
        if t not in TESTS and t not in GROUPS:
            ap.error("unknown test %s" % t)
        for u in GROUPS.get(t, (t,)):
            if u not in only:
                only.append(u)
    args.only = [t for t in TESTS if t in only]
    if "hydrostatic" in args.only and not hydrostatic.ready():
        print("note: examples/hydrostatic has no in.hydrostatic or README.md yet; its runs are left out")
        args.only.remove("hydrostatic")
    if args.timeout is None:
        args.timeout = 0 if args.mode == "full" else 1500
    args.lmp = os.path.abspath(args.lmp)
    if args.out is None:
        args.out = os.path.join(REPO, "report", "out_issue" if args.mode == "issue" else "out")
    args.out = os.path.abspath(args.out)
    args.jobs = max(1, args.jobs)
    return args


def main():
    args = parse_args()
    runs = build_plan(args.mode, args.only)
    if args.max_N > 0:
        runs = [r for r in runs if r.test not in ("ring", "pulse") or int(r.params["N"]) <= args.max_N]
    if args.dry_run:
        dry_run(runs, args)
        return 0
    if not os.path.exists(args.lmp):
        print("warning: %s does not exist; every run will be reported as FAILED" % args.lmp)
    rundir = os.path.join(args.out, "runs")
    os.makedirs(rundir, exist_ok=True)
    for f in os.listdir(args.out):
        if f.endswith(".png") or f in ("README.md", "results.json", "results.csv"):
            os.remove(os.path.join(args.out, f))
    t_begin = datetime.datetime.now().astimezone()
    args.commit = core.git_commit()
    t0 = time.monotonic()
    print("report: %d runs, mode %s, %d jobs, lmp %s, out %s" % (len(runs), args.mode, args.jobs,
                                                                 args.lmp, args.out), flush=True)
    results, cpar = runner.run_all(runs, args, rundir)
    t_runs = time.monotonic() - t0
    runner.write_raw(results, args.out)
    rep, total = markdown.write_report(results, cpar, args, t0, t_begin, t_runs)
    print("report written: %s (%.1f s)" % (os.path.join(args.out, "README.md"), total))
    if args.publish:
        markdown.publish(rep, args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
