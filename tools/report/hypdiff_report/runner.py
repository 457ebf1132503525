"""Running the planned LAMMPS processes: the command line, one run with `--reuse`, the log
parser, the queue (longest first, the parabolic runs after their courant scan, within a memory
budget), and the raw results (results.json, results.csv)."""

import concurrent.futures as cf
import csv
import datetime
import json
import os
import re
import subprocess
import time

from .core import (FLUID_TESTS, REPO, TESTS, binary_id, finite, input_id, module)
from .diffusion import choose_cpar

RESULT_RE = re.compile(r"^RESULT (.*)$", re.M)
LOOP_RE = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)


HIST_RE = re.compile(r"^HIST (.*)$", re.M)


def has_result(test, parsed):
    """Whether a parsed log has the test's RESULT line (the diffusion tests print L1 in it; the
    hydro and MHD tests' errors are computed from the dump afterwards)."""
    if test in FLUID_TESTS:
        return parsed.get("test") == test and "steps" in parsed
    return "L1" in parsed


def parse_fields(line, convert):
    """The key=value tokens of a RESULT or HIST line, each value through convert(key, value)
    (the text itself where that raises ValueError)."""
    out = {}
    for tok in line.split():
        if "=" in tok:
            k, v = tok.split("=", 1)
            try:
                out[k] = convert(k, v)
            except ValueError:
                out[k] = v
    return out


def result_value(k, v):
    if k in ("test", "tag"):
        return v
    if k in ("particles", "steps", "nngb", "stages", "growths", "fluid"):
        return int(v)
    return float(v)


def parse_log(text, test=None):
    """RESULT fields, the last Loop time line, and the first/last thermo row of the timed run.
    Hydro and MHD tests may run in several segments (the hydrostatic atmosphere's reports every buoyancy
    time; Sedov runs once, its cutoff growing inside the run; the Alfven wave has a `run 0` before
    and after its timed run): their loop_time / loop_steps are the sums over the runs with
    steps (for Sod, one run: its Loop time); their HIST lines are kept as the list `hist`."""
    out = {}
    m = RESULT_RE.findall(text)
    if m:
        out.update(parse_fields(m[-1], result_value))
    loops = LOOP_RE.findall(text)
    if loops:
        t, procs, steps, atoms = loops[-1]
        out["loop_time"] = float(t)
        out["procs"] = int(procs)
        out["loop_steps"] = int(steps)
        if test in FLUID_TESTS:
            timed = [l for l in loops if int(l[2]) > 0]
            out["loop_time"] = sum(float(l[0]) for l in timed)
            out["loop_steps"] = sum(int(l[2]) for l in timed)
            out["loop_runs"] = len(timed)
    if test in FLUID_TESTS:
        hist = [parse_fields(line, lambda k, v: v if k == "tag" else float(v)) for line in HIST_RE.findall(text)]
        if hist:
            out["hist"] = hist
        if finite(out.get("energy_drift")):
            out["dE_rel"] = out["energy_drift"]
    # thermo block of the timed run: header line starting with Step, rows until Loop time
    blocks = re.findall(r"^\s*Step\s+Time\s+f_diff\[1\].*?\n(.*?)^Loop time", text, re.M | re.S)
    if blocks:
        rows = [l.split() for l in blocks[-1].strip().splitlines() if l.strip()]
        rows = [r for r in rows if len(r) >= 4 and re.match(r"^-?\d", r[0])]
        if rows:
            try:
                e0, e1 = float(rows[0][3]), float(rows[-1][3])
                out["energy0"] = e0
                out["dE_rel"] = (e1 - e0) / e0 if e0 != 0 else float("nan")
            except ValueError:
                pass
    if finite(out.get("drift")):
        out["dE_rel"] = out["drift"]
    err = re.findall(r"^ERROR.*$", text, re.M)
    if err:
        out["error"] = err[-1][:300]
    return out


def command(run, lmp, rundir):
    cmd = [lmp, "-in", "in." + run.test, "-echo", "none", "-screen", "none",
           "-log", os.path.join(rundir, run.tag + ".log")]
    for k, v in run.params.items():
        cmd += ["-var", k, v]
    cmd += ["-var", "out", rundir, "-var", "tag", run.tag]
    return cmd


def analyse(res):
    """The test's own analysis of an ok run's dump (`analyse(res)` of its module, None where the
    RESULT line is the measurement). A failure marks the run FAILED with the reason (the LAMMPS
    run itself is kept: --reuse does not rerun it)."""
    test = res.get("test")
    if res.get("status") != "ok" or module(test).analyse is None:
        return
    try:
        if not res.get("dump"):
            raise RuntimeError("no dump written")
        module(test).analyse(res)
    except Exception as e:          # never lose the run: report the analysis failure
        res["status"] = "FAILED"
        res["why"] = "analysis: %s: %s" % (type(e).__name__, e)


def reused(run, lmp, rundir, reuse, res):
    """The result of an earlier identical run in rundir (see --reuse), or None."""
    logf = os.path.join(rundir, run.tag + ".log")
    cmdf = os.path.join(rundir, run.tag + ".cmd")
    if not (reuse and os.path.exists(logf) and os.path.exists(cmdf)):
        return None
    with open(cmdf) as f:
        prev = json.load(f)
    # compare with the run folder taken out, so a copied output folder (e.g. quick's report/out
    # copied to report/out_issue) is reused
    same = same_cmd(prev, res["cmd"], rundir)
    if reuse == "strict":
        same = same and prev.get("lmp_id") == binary_id(lmp) and \
            prev.get("input_id") == input_id(run.test)
    if not same:
        return None
    with open(logf, errors="replace") as f:
        parsed = parse_log(f.read(), run.test)
    if not has_result(run.test, parsed):
        return None
    res.update(parsed)
    res["status"] = "ok"
    res["wall"] = prev.get("wall", float("nan"))
    res["reused"] = True
    res["lmp_id"] = prev.get("lmp_id", "not recorded")
    res["start"] = prev.get("start", "not recorded")
    dump = os.path.join(rundir, run.tag + ".dump")
    res["dump"] = dump if os.path.exists(dump) else None
    analyse(res)
    return res


def execute(run, lmp, rundir, timeout, reuse):
    """Run one LAMMPS process; return the result dict (never raises)."""
    cmd = command(run, lmp, rundir)
    logf = os.path.join(rundir, run.tag + ".log")
    outf = os.path.join(rundir, run.tag + ".out")
    cmdf = os.path.join(rundir, run.tag + ".cmd")
    res = {"test": run.test, "tag": run.tag, "params": run.params, "scan": run.scan,
           "cmd": " ".join(cmd), "cwd": os.path.join("examples", run.test)}
    if reused(run, lmp, rundir, reuse, res):
        return res
    for f in [logf, outf] + [os.path.join(rundir, run.tag + e) for e in (".dump", ".time", ".hist", ".info")]:
        if os.path.exists(f):
            os.remove(f)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    res["lmp_id"] = binary_id(lmp)
    res["start"] = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M:%S")
    t0 = time.monotonic()
    rc = None
    try:
        with open(outf, "w") as fo:
            proc = subprocess.Popen(cmd, cwd=os.path.join(REPO, "examples", run.test), stdout=fo,
                                    stderr=subprocess.STDOUT, env=env)
            try:
                rc = proc.wait(timeout=timeout if timeout and timeout > 0 else None)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                rc = "timeout"
    except OSError as e:
        rc = "cannot start: %s" % e
    wall = time.monotonic() - t0
    res["wall"] = wall
    res["rc"] = rc
    text = ""
    for f in (logf, outf):
        if os.path.exists(f):
            with open(f, errors="replace") as fh:
                text += fh.read() + "\n"
    parsed = parse_log(text, run.test)
    res.update(parsed)
    if rc == 0 and has_result(run.test, parsed):
        res["status"] = "ok"
    else:
        why = []
        if rc != 0:
            why.append("exit %s" % rc)
        if not has_result(run.test, parsed):
            why.append("no RESULT line")
        if "error" in parsed:
            why.append(parsed["error"])
        res["status"] = "FAILED"
        res["why"] = "; ".join(why)
    dump = os.path.join(rundir, run.tag + ".dump")
    res["dump"] = dump if os.path.exists(dump) else None
    with open(cmdf, "w") as f:
        json.dump({"cmd": res["cmd"], "rundir": rundir, "wall": wall, "lmp_id": res["lmp_id"],
                   "start": res["start"], "input_id": input_id(run.test)}, f)
    analyse(res)
    return res


def same_cmd(prev, cmd, rundir):
    """Whether a recorded command line equals cmd up to the run folder (<out>/runs) it wrote to.
    Older .cmd files do not record the folder: it is the value of `-var out`."""
    old = prev.get("cmd")
    if not old:
        return False
    odir = prev.get("rundir")
    if not odir:
        tok = old.split()
        odir = next((tok[k + 2] for k in range(len(tok) - 2) if tok[k] == "-var" and tok[k + 1] == "out"),
                    None)
    if odir:
        old = old.replace(odir, "<rundir>")
    return old == cmd.replace(rundir, "<rundir>")


def mem_total():
    try:
        with open("/proc/meminfo") as f:
            for l in f:
                if l.startswith("MemTotal:"):
                    return float(l.split()[1]) * 1024.0
    except OSError:
        pass
    return float("inf")


def est_mem(run):
    """Bytes one run needs, from the logs here: about 8 kB per particle at 64 neighbours (Sod:
    5 kB); a test's module may give its own (`mem(params, npart)`: Sedov)."""
    mem = getattr(module(run.test), "mem", None)
    if mem is not None:
        return mem(run.params, run.npart())
    return 8.0e3 * run.npart() * max(1.0, float(run.params.get("nngb", 64)) / 64.0) + 2.0e8


def headline(res):
    """The one error figure printed per finished run (the module's HEADLINE: label, key)."""
    label, key = module(res["test"]).HEADLINE if res.get("test") in TESTS else ("L1", "L1")
    return label, res.get(key)


def failed(r, why):
    """The result of a run that was never started."""
    return {"test": r.test, "tag": r.tag, "params": r.params, "scan": r.scan, "status": "FAILED", "why": why}


def run_all(runs, args, rundir):
    """Schedule the runs on args.jobs workers, longest first; parabolic runs wait for the scan."""
    results = {}
    pending = list(runs)
    running = {}
    cpar = {}
    ex = cf.ThreadPoolExecutor(max_workers=args.jobs)
    count = 0
    t_start = time.monotonic()
    by_tag = {}
    mem_budget = 0.8 * mem_total()

    def resolve():
        for test in TESTS:
            if test in cpar:
                continue
            scan = [r for r in runs if r.test == test and r.scan]
            waiting = [r for r in pending if r.test == test and not r.ready]
            if not waiting:
                continue
            if all(r.tag in results for r in scan):
                c, _, _ = choose_cpar([results[r.tag] for r in scan], test)
                cpar[test] = c
                for r in waiting:
                    if c is None:
                        r.params["cpar"] = "none"
                    else:
                        r.params["cpar"] = "%g" % c
                print("  [%s] courant_parabolic from the scan: %s" % (test, c), flush=True)

    while pending or running:
        resolve()
        # drop runs whose cpar could not be chosen, and duplicates of finished/running runs
        for r in list(pending):
            if r.params.get("cpar") == "none":
                pending.remove(r)
                results.setdefault(r.tag, failed(r, "no stable courant_parabolic in the scan"))
            elif r.ready and (r.tag in results or r.tag in running.values()):
                pending.remove(r)
        ready = [r for r in pending if r.ready]
        ready.sort(key=lambda r: (not r.scan, -r.est_cost()))
        while ready and len(running) < args.jobs:
            # memory: about 8 kB per particle per process (neighbour pages); start a run only if
            # it fits next to the running ones (a lone run always starts)
            used = sum(est_mem(by_tag[t]) for t in running.values())
            fits = [r for r in ready if not running or used + est_mem(r) <= mem_budget]
            if not fits:
                break
            r = fits[0]
            ready.remove(r)
            if r.tag in running.values():
                pending.remove(r)
                continue
            pending.remove(r)
            fut = ex.submit(execute, r, args.lmp, rundir, args.timeout, args.reuse)
            running[fut] = r.tag
            by_tag[r.tag] = r
        if not running:
            if pending:   # nothing can become ready
                for r in pending:
                    results[r.tag] = failed(r, "not scheduled")
                pending = []
            break
        done, _ = cf.wait(list(running), return_when=cf.FIRST_COMPLETED)
        for fut in done:
            tag = running.pop(fut)
            try:
                res = fut.result()
            except Exception as e:       # the runner itself never should, but never crash
                res = {"tag": tag, "status": "FAILED", "why": "runner: %r" % e}
            results[tag] = res
            count += 1
            key, val = headline(res)
            print("  [%3d] %-62s %-6s %s=%-12s wall=%6.1fs  (t=%5.0fs)%s" % (
                count, tag, res["status"], key, "%.4e" % val if finite(val) else "-",
                res.get("wall", float("nan")), time.monotonic() - t_start,
                " reused" if res.get("reused") else (" " + res.get("why", ""))
                if res["status"] != "ok" else ""), flush=True)
    ex.shutdown()
    return list(results.values()), cpar


# the RESULT fields results.csv lists after the parameters
CSV_KEYS = ["particles", "steps", "dt", "loop_time", "wall", "L1", "L2", "Linf", "energy",
            "dE_rel", "umin", "umax", "outside", "sigma_perp",
            # hydro: Sod, Sedov, hydrostatic atmosphere
            "time", "t_end", "L1_rho", "L1_v", "L1_P", "momentum_x", "momentum", "R_sim", "r_peak",
            "err_peak", "r_half", "err_half", "rho_peak", "growths", "cutoff_factor", "max_h_over_h0",
            "fluid", "mach_max", "Ekin", "ie_change", "dumax", "dTband",
            # MHD: Alfven wave
            "per_wavelength", "L1_Bperp", "L1_B1", "L1_Bz", "amp_ratio", "phase_lag", "L1_Bpar",
            "L1_vperp", "divb_mean", "divb_max", "lmp_id", "start"]


def write_raw(results, outdir):
    keep = [dict(r) for r in results]
    with open(os.path.join(outdir, "results.json"), "w") as f:
        json.dump(keep, f, indent=1, sort_keys=True, default=str)
    pkeys = sorted({k for r in results for k in r.get("params", {})})
    rkeys = CSV_KEYS
    with open(os.path.join(outdir, "results.csv"), "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["test", "tag", "status", "scan"] + pkeys + rkeys + ["us_per_particle_step", "why"])
        for r in sorted(results, key=lambda r: (r.get("test", ""), r.get("tag", ""))):
            p = r.get("params", {})
            ups = ""
            if r.get("status") == "ok" and r.get("steps"):
                ups = "%.4f" % (1e6 * r["loop_time"] / (r["particles"] * r["steps"]))
            wr.writerow([r.get("test"), r.get("tag"), r.get("status"), int(bool(r.get("scan")))]
                        + [p.get(k, "") for k in pkeys] + [r.get(k, "") for k in rkeys]
                        + [ups, r.get("why", "")])
