"""The report's Markdown writer: the Report object that the test modules' `section(rep)` write
into (selecting results, tables, convergence and work-precision figures), the header, the failed
runs and how to reproduce a run; the assembly of <out>/README.md and --publish."""

import json
import os
import shutil
import time
import traceback

from .core import DIFF_TESTS, FLUID_TESTS, REPO, TESTS, finite, fit_slope, fmt, git_commit, input_defaults, module


def legend(ax, **kw):
    """Legend if there is anything labelled; blank out an empty axis."""
    h, _ = ax.get_legend_handles_labels()
    if h:
        ax.legend(**kw)
    elif not ax.lines and not ax.collections and not ax.patches:
        ax.axis("off")


class Report:
    def __init__(self, results, cpar, args, outdir):
        self.R = results
        self.cpar = cpar                  # courant_parabolic chosen by each test's scan
        self.args = args
        self.out = outdir
        self.md = []
        self.figs = []
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        self.plt = plt

    # selection helpers ------------------------------------------------------------------------
    def sel(self, test, scan=None, **kw):
        out = []
        for r in self.R:
            if r.get("test") != test:
                continue
            if scan is not None and bool(r.get("scan")) != scan:
                continue
            p = r.get("params", {})
            if all(str(p.get(k)) == str(v) for k, v in kw.items()):
                out.append(r)
        return out

    def one(self, test, **kw):
        rs = self.sel(test, **kw)
        return rs[0] if rs else None

    @staticmethod
    def ok(r):
        return r is not None and r.get("status") == "ok"

    def w(self, s=""):
        self.md.append(s)

    def begin(self, test, title):
        """A section's results and its example input's defaults, after the section's title (no
        results: nothing written, and no defaults)."""
        rs = self.sel(test)
        if not rs:
            return rs, None
        self.w(title)
        self.w()
        return rs, input_defaults(test)

    def facts(self, facts, intro):
        """The observations of a section (a list of Markdown items), after their introduction."""
        if facts:
            self.w(intro)
            self.w()
            self.md.extend(facts)
            self.w()

    def savefig(self, fig, name):
        path = os.path.join(self.out, name)
        fig.savefig(path, dpi=110, bbox_inches="tight")
        self.plt.close(fig)
        self.figs.append(name)
        return name

    def image(self, alt, name):
        """The Markdown of a figure file (nothing where name is None: no figure was drawn)."""
        if name:
            self.w("![%s](%s)" % (alt, name))
            self.w()

    def figure(self, fig, drawn, alt, name):
        """Save and show the figure if anything was drawn on it, else close it."""
        if drawn:
            self.image(alt, self.savefig(fig, name))
        else:
            self.plt.close(fig)

    # tables -------------------------------------------------------------------------------------
    COLS = [("particles", "particles", "%d"), ("nngb", "ngb", "%d"), ("steps", "steps", "%d"),
            ("loop_time", "wall (s)", "%.2f"), ("us_pps", "us/(particle step)", "%.3f"),
            ("L1", "L1", "%.3e"), ("L2", "L2", "%.3e"), ("Linf", "Linf", "%.3e"),
            ("umin", "umin", "%.5f"), ("umax", "umax", "%.5f")]

    def table(self, lead_names, rows, extra=()):
        """The diffusion tests' table: COLS and the extra columns."""
        self.gtable(lead_names, rows, list(self.COLS) + list(extra))

    def gtable(self, lead_names, rows, cols):
        """A table with the given columns only: rows = (lead values, result), cols = (key, name,
        format); key 'us_pps' is wall / (particles x steps) in us."""
        names = list(lead_names) + [c[1] for c in cols]
        self.w("| " + " | ".join(names) + " |")
        self.w("|" + "---|" * len(names))
        for lead, r in rows:
            if not self.ok(r):
                why = (r or {}).get("why", "not run")
                vals = ["FAILED (%s)" % why.replace("|", "/")[:80]] + [""] * (len(cols) - 1)
            else:
                vals = []
                for key, _, f in cols:
                    if key == "us_pps":
                        v = 1e6 * r["loop_time"] / (r["particles"] * r["steps"]) if r.get("steps") else None
                    else:
                        v = r.get(key)
                    vals.append("%d" % v if f == "%d" and finite(v) else fmt(v, f))
            self.w("| " + " | ".join(list(lead) + vals) + " |")
        self.w()

    def conv_table(self, test, groups, y="L1", x=None, xname="N"):
        """groups: list of (label, list of results over N). Slopes table of the error y against
        x(result) (default: the parameter N), named xname."""
        x = x or (lambda r: int(r["params"]["N"]))
        self.w("| variant | %s values | points | p (%s ~ %s^-p, least squares) | p between the last two %s |"
               % (xname, y, xname, xname))
        self.w("|---|---|---|---|---|")
        slopes = {}
        for label, rs in groups:
            rs = [r for r in rs if self.ok(r)]
            rs.sort(key=x)
            Ns = [x(r) for r in rs]
            L1 = [r[y] for r in rs]
            p = fit_slope(Ns, L1)
            p2 = fit_slope(Ns[-2:], L1[-2:]) if len(Ns) >= 2 else None
            slopes[label] = p
            self.w("| %s | %s | %d | %s | %s |" % (label, ", ".join("%.4g" % n for n in Ns) or "-", len(Ns),
                                                 fmt(p, "%.2f"), fmt(p2, "%.2f")))
        self.w()
        return slopes

    # figures ------------------------------------------------------------------------------------
    def loglog_plot(self, groups, name, title, y, xkey, xlabel, annotate=None):
        """y against xkey(result) per group (label, results, style), log-log; points annotated with
        the parameter annotate. Returns the file name, None if nothing was drawn."""
        plt = self.plt
        fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
        any_ = False
        for label, rs, style in groups:
            rs = sorted([r for r in rs if self.ok(r) and finite(r[y])],
                        key=(lambda r: int(r["params"][annotate])) if annotate else xkey)
            if not rs:
                continue
            any_ = True
            xs, ys = [xkey(r) for r in rs], [r[y] for r in rs]
            if annotate:
                ax.loglog(xs, ys, style, label=label)
                for r in rs:
                    ax.annotate(str(r["params"][annotate]), (xkey(r), r[y]), fontsize=6,
                                xytext=(2, 2), textcoords="offset points")
            else:
                p = fit_slope(xs, ys)
                ax.loglog(xs, ys, style, label="%s%s" % (label, "" if p is None else " (p=%.2f)" % p))
        if not any_:
            plt.close(fig)
            return None
        ax.set_xlabel(xlabel)
        ax.set_ylabel(y)
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        legend(ax, fontsize=8)
        return self.savefig(fig, name)

    def conv_plot(self, test, groups, name, title, y="L1", x=None, xlabel=None):
        """L1 (or the error y) against N (or x(result), axis label xlabel) per group, log-log."""
        return self.loglog_plot(groups, name, title, y, x or (lambda r: int(r["params"]["N"])),
                                xlabel or ("N (particles per unit-cell side)" if test == "pulse"
                                           else "N (particles across [-1, 1])"))

    def wp_plot(self, groups, name, title, y="L1", n="N"):
        """L1 (or the error y) against the timed run's wall time, each point annotated with its
        parameter n."""
        return self.loglog_plot(groups, name, title, y, lambda r: r["loop_time"],
                                "wall time of the timed run (s)", annotate=n)

    # header ---------------------------------------------------------------------------------------
    def header(self, total_wall, t_begin, origin=None, t_runs=None):
        cpu = "unknown"
        try:
            with open("/proc/cpuinfo") as f:
                for l in f:
                    if l.startswith("model name"):
                        cpu = l.split(":", 1)[1].strip()
                        break
        except OSError:
            pass
        commit = self.args.commit          # taken when the invocation started
        now = git_commit()
        if now != commit:
            commit += "; at the end: %s" % now
        n_ok = sum(1 for r in self.R if r.get("status") == "ok")
        n_reused = sum(1 for r in self.R if r.get("reused"))
        mixed = origin is not None and 0 < n_reused < len(self.R)
        now_s = t_begin.strftime("%Y-%m-%d %H:%M:%S %Z").strip()
        n_fail = len(self.R) - n_ok
        cpu_sum = sum(r.get("wall", 0.0) or 0.0 for r in self.R if finite(r.get("wall")))
        self.w("# SPH-HYPDIFF error-versus-runtime report (%s mode)" % self.args.mode)
        self.w()
        self.w("Generated by `/usr/bin/python3 tools/report/report.py --mode %s`; every number and "
               "figure below comes from the runs of that invocation (tests.md §1-3, §5, §7)." % self.args.mode)
        self.w()
        self.w("| item | value |")
        self.w("|---|---|")
        self.w("| machine | %d logical CPUs (`nproc`), %s |" % (os.cpu_count() or 0, cpu))
        if mixed:
            self.w("| date | this invocation: %s; the %d reused runs: %s |" % (now_s, n_reused, origin["date"]))
            self.w("| git commit | this invocation: %s; the reused runs: %s |" % (commit, origin["commit"]))
        elif origin:
            self.w("| date | runs: %s; this report: %s |" % (origin["date"], now_s))
            self.w("| git commit | runs: %s; this report: %s |" % (origin["commit"], commit))
        else:
            self.w("| date | %s |" % t_begin.strftime("%Y-%m-%d %H:%M:%S %Z").strip())
            self.w("| git commit | %s |" % commit)
        self.w("| mode | %s (tests: %s%s) |" % (self.args.mode, ", ".join(self.args.only),
                                              "; N capped at %d" % self.args.max_N if self.args.max_N else ""))
        self.w("| concurrent runs | %d (one serial LAMMPS process each, OMP_NUM_THREADS=1) |" % self.args.jobs)
        self.w("| runs | %d ok, %d failed |" % (n_ok, n_fail))
        ids = sorted({r.get("lmp_id", "not recorded") for r in self.R if r.get("status") == "ok"})
        self.w("| LAMMPS binary (sha256 prefix, mtime) | %s |" % "; ".join(ids))
        if mixed:
            new_sum = sum(r.get("wall", 0.0) or 0.0 for r in self.R
                          if finite(r.get("wall")) and not r.get("reused"))
            self.w("| total wall time | %.1f s for this invocation (run phase %s s: %d runs made, %d reused "
                   "with `--reuse`/`--reuse-any`); the reused runs come from a `--mode %s` invocation of "
                   "%.1f s (run phase %.1f s)%s |"
                   % (total_wall, fmt(t_runs, "%.1f"), len(self.R) - n_reused, n_reused, origin["mode"],
                      origin["total_wall"], origin["run_wall"], self.origin_note(origin)))
            self.w("| sum of the runs' process wall times | %.1f s (runs made by this invocation: %.1f s) |"
                   % (cpu_sum, new_sum))
        elif origin:
            self.w("| total wall time | %.1f s for the invocation that made the runs (`--mode %s`, run phase "
                   "%.1f s%s); this report reused them (`--reuse`/`--reuse-any`, %.1f s) |"
                   % (origin["total_wall"], origin["mode"], origin["run_wall"], self.origin_note(origin),
                      total_wall))
            self.w("| sum of the runs' process wall times | %.1f s |" % cpu_sum)
        else:
            self.w("| total wall time | %.1f s (sum of the runs' process wall times: %.1f s) |" % (total_wall, cpu_sum))
        self.w()
        if len(ids) > 1:
            cnt = ", ".join("%d runs with %s" % (sum(1 for r in self.R if r.get("status") == "ok"
                                                     and r.get("lmp_id", "not recorded") == i), i.split()[0])
                            for i in ids)
            self.w("**Warning: the runs used %d different LAMMPS binaries (%s: the binary was rebuilt while "
                   "the report ran, or runs reused with `--reuse-any` were made with an earlier binary); "
                   "results.json records `lmp_id` and `start` per run. Timings of runs made with different "
                   "binaries are not comparable; rerun the report.**" % (len(ids), cnt))
            self.w()
        if self.args.mode == "issue":
            self.w("Issue mode: the quick set plus ring N = 128 for all four variants (with the parabolic "
                   "baseline at N = 128, as in quick), slab res = 32 for every variant and orientation and "
                   "Sod nx = 128 for every variant, so that every variant of the slab, the ring and the Sod "
                   "tube has at least three resolutions.")
            self.w()
        self.w("Wall time in the tables is LAMMPS' `Loop time` of the timed run (the diffusion, hydro or MHD "
               "steps only; set-up, glass replication and the dump are excluded; the hydrostatic "
               "atmosphere, which runs in segments (its reports), gives the sum over the segments; the whole-process wall time is in results.json/csv as `wall`). With %d runs at "
               "a time on a shared machine the timings include contention for cores and memory bandwidth. "
               "`us/(particle step)` = wall / (particles x steps) in microseconds.%s%s" % (
                   self.args.jobs,
                   " For the diffusion tests L1, L2, Linf are plain particle averages of |u - exact| "
                   "(compute hypdiff/error)." if any(t in DIFF_TESTS for t in self.args.only) else "",
                   " The hydro and MHD tests' errors are computed from their final dumps by the examples' "
                   "analysis scripts (see each section)." if any(t in FLUID_TESTS for t in self.args.only) else ""))
        self.w()

    @staticmethod
    def origin_note(origin):
        """Where the invocation recorded in timing.json itself reused runs of an earlier one."""
        if origin.get("n_reused"):
            prev = origin.get("reused_from") or {}
            return "; it reused %d runs of an earlier %s invocation" % (
                origin["n_reused"], "`--mode %s`" % prev["mode"] if prev.get("mode") else "")
        return ""

    # the end ----------------------------------------------------------------------------------
    def failures(self):
        bad = [r for r in self.R if r.get("status") != "ok"]
        if bad:
            self.w("## Failed runs")
            self.w()
            self.w("| tag | reason |")
            self.w("|---|---|")
            for r in bad:
                self.w("| %s | %s |" % (r.get("tag"), (r.get("why") or "").replace("|", "/")))
            self.w()

    def reproduce(self):
        self.w("## Reproduce")
        self.w()
        self.w("Each run is one serial LAMMPS process started in `examples/<test>/`; the exact command "
               "lines are in results.json (`cmd`) and `runs/<tag>.cmd`, the logs in `runs/<tag>.log`. "
               "Example:")
        self.w()
        ex = next((r for r in self.R if r.get("cmd")), None)
        if ex:
            self.w("    cd %s && %s" % (ex["cwd"], ex["cmd"].replace(REPO, "<repo>")))
            self.w()


def write_report(results, cpar, args, t0, t_begin, t_runs):
    """The sections, then the header (it states the total time), into <out>/README.md; returns
    the Report (its figures) and the total wall time."""
    rep = Report(results, cpar, args, args.out)
    for test in TESTS:
        try:
            module(test).section(rep)
        except Exception as e:      # an analysis/plot bug must not lose the raw results or the rest
            traceback.print_exc()
            rep.plt.close("all")
            rep.w()
            rep.w("**Report generation error in %s:** %r (raw results are in results.json)" % (test, e))
            rep.w()
    rep.failures()
    rep.reproduce()
    body, rep.md = rep.md, []
    total = time.monotonic() - t0
    n_reused = sum(1 for r in results if r.get("reused"))
    origin = None
    tfile = os.path.join(args.out, "timing.json")
    if n_reused and os.path.exists(tfile):
        with open(tfile) as f:
            origin = json.load(f)
    rep.header(total, t_begin, origin, t_runs)
    if n_reused:
        rep.w("%d of %d runs were reused from earlier invocations (`--reuse`/`--reuse-any`)%s." % (
            n_reused, len(results), "" if origin else "; their original timing is not recorded"))
        rep.w()
        if n_reused < len(results):
            rep.w("This invocation: time spent in runs %.1f s; analysis and plots: %.1f s." % (
                t_runs, total - t_runs))
            rep.w()
    else:
        rep.w("Time spent in runs: %.1f s; analysis and plots: %.1f s." % (t_runs, total - t_runs))
        rep.w()
    rep.md += body
    with open(os.path.join(args.out, "README.md"), "w") as f:
        f.write("\n".join(rep.md) + "\n")
    if n_reused < len(results):      # this invocation made runs: it is the origin of the next reuse
        with open(tfile, "w") as f:
            json.dump({"date": t_begin.strftime("%Y-%m-%d %H:%M:%S %Z").strip(), "commit": args.commit,
                       "mode": args.mode, "only": args.only, "max_N": args.max_N,
                       "total_wall": total, "run_wall": t_runs, "n_new": len(results) - n_reused,
                       "n_reused": n_reused, "reused_from": origin if n_reused else None}, f, indent=1)
    return rep, total


def publish(rep, args):
    dest = os.path.join(REPO, "report", args.publish_to or args.mode)
    os.makedirs(dest, exist_ok=True)
    for f in os.listdir(dest):
        if f.endswith(".png") or f in ("README.md", "results.json", "results.csv"):
            os.remove(os.path.join(dest, f))
    for f in rep.figs:
        shutil.copy(os.path.join(args.out, f), os.path.join(dest, f))
    # the committed copy names no machine paths: the checkout becomes <repo>
    for f in ["README.md", "results.json", "results.csv"]:
        with open(os.path.join(args.out, f)) as src:
            text = src.read().replace(os.path.abspath(args.out), "<out>").replace(REPO, "<repo>")
        with open(os.path.join(dest, f), "w") as out:
            out.write(text)
    print("published to %s" % dest)
