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
import concurrent.futures as cf
import csv
import datetime
import hashlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
DIFF_TESTS = ("slab", "ring", "pulse")              # diffusion (RESULT line with L1)
HYDRO_TESTS = ("sod", "sedov", "hydrostatic")       # hydro (RESULT line; errors from the dumps)
MHD_TESTS = ("alfven",)                             # SPMHD (RESULT line; errors from the dumps)
FLUID_TESTS = HYDRO_TESTS + MHD_TESTS               # fix hypdiff/fluid runs (segmented logs)
TESTS = DIFF_TESTS + HYDRO_TESTS + MHD_TESTS
GROUPS = {"diffusion": DIFF_TESTS, "hydro": HYDRO_TESTS, "mhd": MHD_TESTS}   # --only aliases
VARIANTS = [("sph", "no"), ("sph", "yes"), ("lesph", "no"), ("lesph", "yes")]
BEST = ("lesph", "yes")
# slab resolutions of the no-reconstruction variants in quick mode (the recon variants get 8, 16, 32)
SLAB_RES_QUICK_NO = [8, 16, 32]
# Sod nx of all four variants in quick mode (three resolutions each, as tests.md asks; nx = 128
# costs 35-60 s a run since session 3), and extra nx for LESPH + recon only (none now)
SOD_NX_QUICK = [32, 64, 128]
SOD_NX_QUICK_BEST_EXTRA = []
# Sedov variants (SPH, LESPH, LESPH + recon) and the fixed injection radius of the N = 32 runs
# (2 h0 at N = 16, the default radius there; the default 2 h0 at N = 32 costs >= 8 min a run)
SEDOV_VARIANTS = [("sph", "no"), ("lesph", "no"), ("lesph", "yes")]
SEDOV_RINJ_ABS = "0.155"
# hydrostatic atmosphere runs: (nx, gradient, recon, conduct, extra -var settings). A run to the
# input's tend (5 t_buoy, ~3700 steps at nx = 8) costs 38-55 s here since the half-list force pass
# (session 3), so quick runs all four variants to 5 t_buoy (tests.md §5; ~100 s wall on 2 cores);
# full adds conduction
HS_QUICK = [(8, g, r, "0", {}) for g, r in VARIANTS]
HS_FULL = [(8, g, r, "0", {}) for g, r in VARIANTS] + [(8, "lesph", "yes", "1", {})]
HS_SMOKE = [(8, "lesph", "yes", "0", {"tend": "1.7320508"})]
# Alfven wave runs: (geom, nx, gradient, recon). Aligned: nx x 6 x 6 particles, ~4.4 nx steps
# (0.8 / 1.9 / 5.5 / 22 s process wall at nx = 16 / 32 / 64 / 128); rotated: 12 round(nx sqrt(5)/2)^2
# particles (2.6 / 18 / 143 s at nx = 16 / 32 / 64), examples/alfven/README.md
ALFVEN_VARIANTS = [("lesph", "no"), ("sph", "no")]
ALFVEN_QUICK = [("aligned", nx, g, r) for g, r in ALFVEN_VARIANTS for nx in (16, 32, 64)] + \
    [("rotated", nx, "lesph", "no") for nx in (16, 32)]
ALFVEN_FULL = [("aligned", nx, g, r) for g, r in ALFVEN_VARIANTS for nx in (16, 32, 64, 128)] + \
    [("rotated", nx, "lesph", "no") for nx in (16, 32, 64)]
ALFVEN_SMOKE = [("aligned", 16, "lesph", "no")]


def slab_res(x):
    """Particles per unit length of a slab Run or result (absent from the parameters at 16)."""
    p = x.params if isinstance(x, Run) else x.get("params", {})
    return int(p.get("res", 16))


def hydrostatic_ready():
    """The hydrostatic example is used once its input and README are there."""
    d = os.path.join(REPO, "examples", "hydrostatic")
    return os.path.exists(os.path.join(d, "in.hydrostatic")) and os.path.exists(os.path.join(d, "README.md"))


def vlabel(gradient, recon):
    return "%s%s" % ("LESPH" if gradient == "lesph" else "SPH", " + recon" if recon == "yes" else "")


# ----------------------------------------------------------------------------------------------
# Defaults of the example inputs (parsed from the inputs, so the report states what was run)
# ----------------------------------------------------------------------------------------------

def input_defaults(test):
    path = os.path.join(REPO, "examples", test, "in." + test)
    d = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*variable\s+(\S+)\s+index\s+(\S+)", line)
            if m:
                d[m.group(1)] = m.group(2)
    return d


# ----------------------------------------------------------------------------------------------
# The run plan
# ----------------------------------------------------------------------------------------------

class Run:
    """One LAMMPS run: test, the -var parameters, and bookkeeping."""

    def __init__(self, test, params, scan=False):
        self.test = test
        self.params = dict(params)        # cpar may be 'auto' until the scan has run
        self.scan = scan                  # part of the parabolic courant scan
        self.result = None

    @property
    def ready(self):
        return self.params.get("cpar") != "auto"

    @property
    def tag(self):
        p = self.params
        if self.test == "slab":
            t = "slab_%s_%s_recon%s_n%s" % (p["orient"], p["gradient"], p["recon"], p["nngb"])
            if "res" in p:                # only set for res != 16, so the res 16 tags stay as before
                t += "_r%s" % p["res"]
        elif self.test == "sod":
            t = "sod_nx%s_%s_recon%s_n%s" % (p["nx"], p["gradient"], p["recon"], p["nngb"])
        elif self.test == "sedov":
            t = "sedov_N%s_%s_recon%s_n%s" % (p["N"], p["gradient"], p["recon"], p["nngb"])
            if "rinj_abs" in p:
                t += "_r%s" % p["rinj_abs"]
        elif self.test == "hydrostatic":
            t = "hs_nx%s_%s_recon%s_c%s_n%s" % (p["nx"], p["gradient"], p["recon"], p["conduct"], p["nngb"])
        elif self.test == "alfven":
            t = "alfven_%s_nx%s_%s_recon%s_n%s" % (p["geom"], p["nx"], p["gradient"], p["recon"], p["nngb"])
        elif self.test == "ring":
            t = "ring_N%s_%s_recon%s_%s_n%s_tau%s_%s" % (p["N"], p["gradient"], p["recon"],
                                                        p["dtensor"], p["nngb"], p["tau"], p["mode"])
        else:
            t = "pulse_N%s_%s_recon%s_n%s_tau%s_%s" % (p["N"], p["gradient"], p["recon"],
                                                      p["nngb"], p["tau"], p["mode"])
        if p.get("mode") == "parabolic":
            t += "_cpar%s" % p["cpar"]
        if self.test in FLUID_TESTS and "tend" in p:      # shortened runs (smoke; hydrostatic quick)
            t += "_t%s" % p["tend"]
        return t

    def npart(self):
        p = self.params
        if self.test == "slab":
            return int(p.get("nx", 8)) * slab_res(self) ** 3
        if self.test == "ring":
            return int(p["N"]) ** 2 * 16
        if self.test == "sod":
            return 256 * int(p["nx"])                      # 16 x 16 x nx
        if self.test == "hydrostatic":
            return 36 * int(p["nx"]) ** 2                  # nx x 9 x 4 nx (frozen layer included)
        if self.test == "alfven":
            if p["geom"] == "rotated":                     # 2 ny x ny x 6, ny = round(nx sqrt(5)/2)
                return 12 * int(round(int(p["nx"]) * math.sqrt(5.0) / 2.0)) ** 2
            return 36 * int(p["nx"])                       # nx x 6 x 6
        return int(p["N"]) ** 3

    def hydro_cost(self):
        """Rough single-core seconds of a hydro run (measured here, load average 2-3, Loop time
        against process wall: the set-up and the dump add about 0.5 s + 6e-5 s per particle)."""
        p = self.params
        recon = 1.15 if p.get("recon") == "yes" else 1.0
        if self.test == "sod":
            # steps ~ 0.82 nx (25-26 at nx = 32, 52 at 64), about 15 us per particle-step without
            # recon (nx = 32: 13-16 us; LESPH + recon nx = 32 / 64: 18 / 20 us under load)
            nx = float(p["nx"])
            return 0.5 + self.npart() * (6.0e-5 + 15.0e-6 * recon * 0.82 * nx)
        if self.test == "sedov":
            # N = 16: 7.6-8.4 s process wall (57-67 steps, the cutoff grows to 2.6 x); N = 32 with
            # rinj_abs 0.155: 112-142 s (75-91 steps, cutoff 3.5-3.9 x, ~45 us per particle-step)
            N = float(p["N"])
            t = 8.0 * (N / 16.0) ** 4
            if "tend" in p and float(p["tend"]) < 0.05:
                # tend 0.01 (the smoke run): 17 steps, 2.2 s against 7.6 s for tend 0.05
                t = 0.5 + (t - 0.5) * 0.25 * float(p["tend"]) / 0.01
            return t
        if self.test == "alfven":
            # ~4.4 nx steps to t = 1 (72 at nx = 16, 281 at 64), 8-8.5 us per particle-step with the
            # set-up and the dump (process wall, examples/alfven/README.md: aligned nx = 64 5.5 s,
            # rotated nx = 32 18 s, nx = 64 143 s)
            tend = float(p.get("tend", 1.0))
            return 0.5 + self.npart() * 4.4 * float(p["nx"]) * tend * 8.5e-6
        # hydrostatic
        nx = float(p["nx"])
        tend = float(p.get("tend", input_defaults("hydrostatic").get("tend", 8.66)))
        cond = 1.55 if p.get("conduct") == "1" else 1.0
        # nx = 8, 5 t_buoy: ~3700 steps, 111-132 s Loop time (13-15 us per particle-step), steps ~ nx
        steps = 3700.0 * (nx / 8.0) * tend / 8.660254
        return 1.0 + self.npart() * steps * 14.0e-6 * cond

    def est_cost(self, cpar_guess=0.4):
        """Rough single-core seconds, only for ordering the queue and the dry-run total."""
        if self.test in FLUID_TESTS:
            return self.hydro_cost()
        p = self.params
        nngb = float(p.get("nngb", 64))
        per = 1.0e-6 * (nngb / 64.0) * (2.0 if p.get("recon") == "yes" else 1.0)
        par = p.get("mode") == "parabolic"
        cpar = cpar_guess if p.get("cpar") in (None, "auto") else float(p["cpar"])
        if par:
            per *= 0.35
        if self.test == "slab":
            # 44 steps at res 16, steps ~ res; the set-up (replication, the first neighbour build,
            # the exact solution, the dump) costs about 1e-4 s per particle, and a step costs about
            # 1.4x a ring step per particle (measured here, 2 runs at a time: res 16 3.7 / 5.1 s,
            # res 32 70 / 89 s process wall without / with recon)
            return 0.5 + self.npart() * (1.0e-4 + 1.4 * per * 44.0 * slab_res(self) / 16.0)
        elif self.test == "ring":
            N = float(p["N"])
            if par:
                steps = 42.0 * (0.4 / cpar) * (N / 32.0) ** 2 * (64.0 / nngb) ** (2.0 / 3.0)
            else:
                steps = 137.0 * (N / 32.0) * math.sqrt(0.1 / float(p["tau"])) * (64.0 / nngb) ** (1.0 / 3.0)
        else:
            N = float(p["N"])
            if par:
                steps = 26.0 * (0.1 / cpar) * (N / 16.0) ** 2 * (64.0 / nngb) ** (2.0 / 3.0)
            else:
                steps = 65.0 * (N / 16.0) * math.sqrt(0.01 / float(p["tau"])) * (64.0 / nngb) ** (1.0 / 3.0)
        return 0.5 + per * steps * self.npart()


def build_plan(mode, only):
    """The runs of a mode. Returns (runs, settings)."""
    S = {}
    if mode == "full":
        S["ring_N"] = [32, 64, 128, 256]
        S["ring_N_best_extra"] = []
        S["ring_dtensor_N"] = [32, 64, 128]
        S["ring_nngb_N"] = [32, 64]
        S["ring_tau10_N"] = [32, 64, 128]
        S["ring_par_N"] = [32, 64, 128, 256]
        S["pulse_N"] = [16, 24, 32, 48, 64]
        S["pulse_nngb_N"] = [16, 24, 32]
        S["pulse_par_N"] = [16, 24, 32, 48, 64]
        S["cpar_scan"] = [0.05, 0.1, 0.2, 0.4, 0.8, 1.6]
        S["ring_scan_N"], S["pulse_scan_N"] = 32, 16
        S["slab_res"] = {"no": [8, 16, 32, 64], "yes": [8, 16, 32, 64]}
        S["sod_nx"], S["sod_nx_best_extra"] = [32, 64, 128, 256], []
        S["sedov"] = [(16, {}), (32, {"rinj_abs": SEDOV_RINJ_ABS})]
        S["hs"] = HS_FULL
        S["alfven"] = ALFVEN_FULL
    elif mode in ("quick", "issue"):
        S["ring_N"] = [32, 64]
        S["ring_N_best_extra"] = [128]       # LESPH + recon only
        S["ring_dtensor_N"] = [32, 64]
        S["ring_nngb_N"] = [32]
        S["ring_tau10_N"] = [32, 64]
        S["ring_par_N"] = [32, 64, 128]
        S["pulse_N"] = [16, 24, 32, 48]
        S["pulse_nngb_N"] = [16, 24]
        S["pulse_par_N"] = [16, 24, 32, 48]
        S["cpar_scan"] = [0.05, 0.1, 0.2, 0.4, 0.8, 1.6]
        S["ring_scan_N"], S["pulse_scan_N"] = 32, 16
        S["slab_res"] = {"no": SLAB_RES_QUICK_NO, "yes": [8, 16, 32]}
        S["sod_nx"], S["sod_nx_best_extra"] = SOD_NX_QUICK, SOD_NX_QUICK_BEST_EXTRA
        S["sedov"] = [(16, {})]
        S["hs"] = HS_QUICK
        S["alfven"] = ALFVEN_QUICK
        if mode == "issue":
            # quick's set plus what tests.md's ">= 3 resolutions for every variant" needs: ring
            # N = 128 for all four variants (the parabolic baseline already has N = 128 in quick)
            # and slab res 32 for every variant and orientation. Tags are those of quick, so
            # --reuse with a copy of quick's output folder skips quick's runs.
            S["ring_N"] = [32, 64, 128]
            S["ring_N_best_extra"] = []
            S["slab_res"] = {"no": [8, 16, 32], "yes": [8, 16, 32]}
            # and Sod nx = 32, 64, 128 for all four variants
            S["sod_nx"] = sorted(set(SOD_NX_QUICK) | set(SOD_NX_QUICK_BEST_EXTRA))
            S["sod_nx_best_extra"] = []
    elif mode == "smoke":
        S["ring_N"] = [16]
        S["ring_N_best_extra"] = []
        S["ring_dtensor_N"] = []
        S["ring_nngb_N"] = []
        S["ring_tau10_N"] = []
        S["ring_par_N"] = [16]
        S["pulse_N"] = [8]
        S["pulse_nngb_N"] = []
        S["pulse_par_N"] = [8]
        S["cpar_scan"] = [0.4, 1.6]
        S["ring_scan_N"], S["pulse_scan_N"] = 16, 8
        S["slab_res"] = {"no": [8, 16], "yes": [8, 16]}
        # one tiny run each: Sod nx = 16 (1.7 s), Sedov N = 16 to t = 0.01 (2.2 s), hydrostatic
        # to one buoyancy time
        S["sod_nx"], S["sod_nx_best_extra"] = [], [16]
        S["sedov"] = [(16, {"tend": "0.01"})]
        S["hs"] = HS_SMOKE
        S["alfven"] = ALFVEN_SMOKE         # aligned nx = 16, LESPH (about 1 s)
    else:
        raise SystemExit("unknown mode %s" % mode)
    S["nngb_set"] = [32, 64, 128]
    tau_ring = float(input_defaults("ring")["tau"])
    S["ring_tau"] = input_defaults("ring")["tau"]
    S["ring_tau10"] = "%g" % (10.0 * tau_ring)
    S["pulse_tau"] = input_defaults("pulse")["tau"]

    runs = []

    def add(test, scan=False, **kw):
        params = {k: str(v) for k, v in kw.items()}
        runs.append(Run(test, params, scan))

    if "slab" in only:
        # res = 16 (the input's default) is not passed, so its command line and tag are those of
        # the earlier single-resolution report and --reuse still finds those runs
        combos = [("par", "lesph", "no")] if mode == "smoke" else \
            [(o, g, r) for o in ("par", "perp") for g, r in VARIANTS]
        for orient, g, r in combos:
            for res in S["slab_res"][r]:
                add("slab", orient=orient, gradient=g, recon=r, nngb=64,
                    **({} if res == 16 else {"res": res}))

    if "ring" in only:
        rt = S["ring_tau"]
        hyp = dict(dtensor="pair", nngb=64, tau=rt, mode="hyperbolic")
        variants = VARIANTS if mode != "smoke" else [BEST]
        for N in S["ring_N"]:
            for g, r in variants:
                add("ring", N=N, gradient=g, recon=r, **hyp)
        for N in S["ring_N_best_extra"]:
            add("ring", N=N, gradient=BEST[0], recon=BEST[1], **hyp)
        for N in S["ring_dtensor_N"]:
            add("ring", N=N, gradient=BEST[0], recon=BEST[1], dtensor="own", nngb=64, tau=rt,
                mode="hyperbolic")
        for N in S["ring_nngb_N"]:
            for n in S["nngb_set"]:
                add("ring", N=N, gradient=BEST[0], recon=BEST[1], dtensor="pair", nngb=n, tau=rt,
                    mode="hyperbolic")
        for N in S["ring_tau10_N"]:
            add("ring", N=N, gradient=BEST[0], recon=BEST[1], dtensor="pair", nngb=64,
                tau=S["ring_tau10"], mode="hyperbolic")
        for c in S["cpar_scan"]:
            add("ring", scan=True, N=S["ring_scan_N"], gradient=BEST[0], recon=BEST[1], dtensor="pair",
                nngb=64, tau=rt, mode="parabolic", cpar="%g" % c)
        for N in S["ring_par_N"]:
            add("ring", N=N, gradient=BEST[0], recon=BEST[1], dtensor="pair", nngb=64, tau=rt,
                mode="parabolic", cpar="auto")

    if "sod" in only:
        for nx in S["sod_nx"]:
            for g, r in (VARIANTS if mode != "smoke" else [BEST]):
                add("sod", nx=nx, gradient=g, recon=r, nngb=64)
        for nx in S["sod_nx_best_extra"]:
            add("sod", nx=nx, gradient=BEST[0], recon=BEST[1], nngb=64)

    if "sedov" in only:
        for N, extra in S["sedov"]:
            for g, r in (SEDOV_VARIANTS if mode != "smoke" else [BEST]):
                add("sedov", N=N, gradient=g, recon=r, nngb=64, **extra)

    if "hydrostatic" in only and hydrostatic_ready():
        for nx, g, r, c, extra in S["hs"]:
            add("hydrostatic", nx=nx, gradient=g, recon=r, conduct=c, nngb=64, **extra)

    if "alfven" in only:
        for geom, nx, g, r in S["alfven"]:
            add("alfven", geom=geom, nx=nx, gradient=g, recon=r, nngb=64)

    if "pulse" in only:
        pt = S["pulse_tau"]
        variants = VARIANTS if mode != "smoke" else [BEST]
        for N in S["pulse_N"]:
            for g, r in variants:
                add("pulse", N=N, gradient=g, recon=r, nngb=64, tau=pt, mode="hyperbolic")
        for N in S["pulse_nngb_N"]:
            for n in S["nngb_set"]:
                add("pulse", N=N, gradient=BEST[0], recon=BEST[1], nngb=n, tau=pt, mode="hyperbolic")
        for c in S["cpar_scan"]:
            add("pulse", scan=True, N=S["pulse_scan_N"], gradient=BEST[0], recon=BEST[1], nngb=64,
                tau=pt, mode="parabolic", cpar="%g" % c)
        for N in S["pulse_par_N"]:
            add("pulse", N=N, gradient=BEST[0], recon=BEST[1], nngb=64, tau=pt, mode="parabolic",
                cpar="auto")
    return runs, S


# ----------------------------------------------------------------------------------------------
# Running and parsing
# ----------------------------------------------------------------------------------------------

RESULT_RE = re.compile(r"^RESULT (.*)$", re.M)
LOOP_RE = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)


HIST_RE = re.compile(r"^HIST (.*)$", re.M)


def has_result(test, parsed):
    """Whether a parsed log has the test's RESULT line (the diffusion tests print L1 in it; the
    hydro and MHD tests' errors are computed from the dump afterwards)."""
    if test in FLUID_TESTS:
        return parsed.get("test") == test and "steps" in parsed
    return "L1" in parsed


def parse_log(text, test=None):
    """RESULT fields, the last Loop time line, and the first/last thermo row of the timed run.
    Hydro and MHD tests may run in several segments (the hydrostatic atmosphere's reports every buoyancy
    time; Sedov runs once, its cutoff growing inside the run; the Alfven wave has a `run 0` before
    and after its timed run): their loop_time / loop_steps are the sums over the runs with
    steps (for Sod, one run: its Loop time); their HIST lines are kept as the list `hist`."""
    out = {}
    m = RESULT_RE.findall(text)
    if m:
        for tok in m[-1].split():
            if "=" in tok:
                k, v = tok.split("=", 1)
                try:
                    if k in ("test", "tag"):
                        out[k] = v
                    elif k in ("particles", "steps", "nngb", "stages", "growths", "fluid"):
                        out[k] = int(v)
                    else:
                        out[k] = float(v)
                except ValueError:
                    out[k] = v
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
        hist = []
        for line in HIST_RE.findall(text):
            h = {}
            for tok in line.split():
                if "=" in tok:
                    k, v = tok.split("=", 1)
                    try:
                        h[k] = v if k == "tag" else float(v)
                    except ValueError:
                        h[k] = v
            hist.append(h)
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


def execute(run, lmp, rundir, timeout, reuse):
    """Run one LAMMPS process; return the result dict (never raises)."""
    cmd = command(run, lmp, rundir)
    logf = os.path.join(rundir, run.tag + ".log")
    outf = os.path.join(rundir, run.tag + ".out")
    cmdf = os.path.join(rundir, run.tag + ".cmd")
    res = {"test": run.test, "tag": run.tag, "params": run.params, "scan": run.scan,
           "cmd": " ".join(cmd), "cwd": os.path.join("examples", run.test)}
    if reuse and os.path.exists(logf) and os.path.exists(cmdf):
        with open(cmdf) as f:
            prev = json.load(f)
        # compare with the run folder taken out, so a copied output folder (e.g. quick's report/out
        # copied to report/out_issue) is reused
        same = same_cmd(prev, res["cmd"], rundir)
        if reuse == "strict":
            same = same and prev.get("lmp_id") == binary_id(lmp) and \
                prev.get("input_id") == input_id(run.test)
        if same:
            with open(logf, errors="replace") as f:
                parsed = parse_log(f.read(), run.test)
            if has_result(run.test, parsed):
                res.update(parsed)
                res["status"] = "ok"
                res["wall"] = prev.get("wall", float("nan"))
                res["reused"] = True
                res["lmp_id"] = prev.get("lmp_id", "not recorded")
                res["start"] = prev.get("start", "not recorded")
                dump = os.path.join(rundir, run.tag + ".dump")
                res["dump"] = dump if os.path.exists(dump) else None
                analyse_hydro(res)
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
    analyse_hydro(res)
    return res


def example_module(test, name):
    """Import an analysis script of examples/<test>/ (sod_compare, plot_sod, sedov_analysis,
    alfven_error)."""
    import importlib
    d = os.path.join(REPO, "examples", test)
    if d not in sys.path:
        sys.path.insert(0, d)
    return importlib.import_module(name)


def dump_time(dump):
    """The end time in-files write next to the dump (<tag>.time)."""
    with open(dump[:-5] + ".time" if dump.endswith(".dump") else dump + ".time") as f:
        return float(f.read().split()[0])


def analyse_hydro(res):
    """Errors of an ok hydro run from its dump, with the examples' own analysis scripts: Sod:
    sod_compare.l1_errors against the exact Riemann solution at the time in <dump>.time; Sedov:
    sedov_analysis.analyse (shock radius, peak density, L1_rho); Alfven wave: alfven_error.analyse
    (L1 of B_perp, amplitude ratio and phase lag against the exact wave at the time in <dump>.info).
    The hydrostatic atmosphere needs none (its HIST/RESULT lines are the measurement). A failure
    marks the run FAILED with the reason (the LAMMPS run itself is kept: --reuse does not rerun it)."""
    test = res.get("test")
    if res.get("status") != "ok" or test not in ("sod", "sedov", "alfven"):
        return
    try:
        dump = res.get("dump")
        if not dump:
            raise RuntimeError("no dump written")
        if test == "alfven":
            a = example_module("alfven", "alfven_error").analyse(dump)
            res["t_end"] = float(a["time"])
            res["per_wavelength"] = float(a["n"])
            for k in ("L1_B1", "L1_Bz", "L1_Bperp", "amp_ratio", "phase_lag", "L1_Bpar", "L1_vperp"):
                res[k] = float(a[k])
            return
        t = dump_time(dump)
        res["t_end"] = t
        if test == "sod":
            sc = example_module("sod", "sod_compare")
            (lr, lv, lp), n = sc.l1_errors(sc.read_dump(dump), t)
            res.update(L1_rho=lr, L1_v=lv, L1_P=lp, n_L1=n)
        else:
            sa = example_module("sedov", "sedov_analysis")
            a, prof = sa.analyse(dump, t)
            for k in ("R_sim", "r_peak", "err_peak", "r_half", "err_half", "rho_peak", "rho_peak_exact",
                      "L1_rho", "xi0", "dr"):
                res[k] = float(a[k])
            res["profile"] = {"rc": [float(x) for x in prof["rc"]], "rb": [float(x) for x in prof["rb"]]}
    except Exception as e:          # never lose the run: report the analysis failure
        res["status"] = "FAILED"
        res["why"] = "analysis: %s: %s" % (type(e).__name__, e)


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


def git_commit():
    try:
        c = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO,
                           capture_output=True, text=True).stdout.strip() or "unknown"
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=REPO, capture_output=True, text=True).stdout.strip()
        return c + (" (with uncommitted changes to tracked files)" if dirty else "")
    except OSError:
        return "unknown"


def input_id(test):
    """sha256 prefix of the example input a run reads (its glass files are committed data)."""
    try:
        with open(os.path.join(REPO, "examples", test, "in." + test), "rb") as f:
            return hashlib.sha256(f.read()).hexdigest()[:12]
    except OSError:
        return "unreadable"


def binary_id(path):
    """sha256 prefix and modification time of the LAMMPS binary a run starts with."""
    try:
        h = hashlib.sha256()
        with open(path, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                h.update(chunk)
        mt = datetime.datetime.fromtimestamp(os.path.getmtime(path)).strftime("%Y-%m-%d %H:%M:%S")
        return "%s (%s)" % (h.hexdigest()[:12], mt)
    except OSError:
        return "unreadable"


def choose_cpar(results, test):
    """Largest courant_parabolic of the scan that is stable. Returns (cpar, table rows, rule)."""
    scan = sorted([r for r in results if r["test"] == test and r["scan"]],
                  key=lambda r: float(r["params"]["cpar"]))
    ok = [r for r in scan if r["status"] == "ok" and finite(r.get("L1"))]
    lo, hi = (10.0, 12.0) if test == "ring" else (1.0, 2.0)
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


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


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
    5 kB; Sedov: its cutoff grows to 2.6-3.9 mean-density supports, so the neighbour lists hold
    thousands of candidates a particle: 17 kB per particle at N = 16, allowed 60 kB)."""
    if run.test == "sedov":
        return 6.0e4 * run.npart() + 2.0e8
    return 8.0e3 * run.npart() * max(1.0, float(run.params.get("nngb", 64)) / 64.0) + 2.0e8


def headline(res):
    """The one error figure printed per finished run."""
    if res.get("test") in ("sod", "sedov"):
        return "L1_rho", res.get("L1_rho")
    if res.get("test") == "hydrostatic":
        return "max|v|/cs", res.get("mach_max")
    if res.get("test") == "alfven":
        return "L1_Bperp", res.get("L1_Bperp")
    return "L1", res.get("L1")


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
                results.setdefault(r.tag, {"test": r.test, "tag": r.tag, "params": r.params,
                                           "scan": r.scan, "status": "FAILED",
                                           "why": "no stable courant_parabolic in the scan"})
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
                    results[r.tag] = {"test": r.test, "tag": r.tag, "params": r.params,
                                      "scan": r.scan, "status": "FAILED", "why": "not scheduled"}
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


# ----------------------------------------------------------------------------------------------
# Dumps and small numerics
# ----------------------------------------------------------------------------------------------

_dump_cache = {}


def read_dump(path):
    """Columns id x y z d_u c_err as a dict of numpy arrays (None if missing)."""
    import numpy as np
    if not path or not os.path.exists(path):
        return None
    if path in _dump_cache:
        return _dump_cache[path]
    with open(path) as f:
        lines = f.readlines()
    i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[i].split()[2:]
    data = np.array(" ".join(lines[i + 1:]).split(), dtype=float).reshape(-1, len(cols))
    d = {c: data[:, k] for k, c in enumerate(cols)}
    _dump_cache.clear()            # keep one dump in memory at a time
    _dump_cache[path] = d
    return d


def binned(x, y, edges):
    import numpy as np
    idx = np.digitize(x, edges) - 1
    n = len(edges) - 1
    ok = (idx >= 0) & (idx < n)
    s = np.bincount(idx[ok], weights=y[ok], minlength=n)
    c = np.bincount(idx[ok], minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        m = s / c
    centres = 0.5 * (edges[1:] + edges[:-1])
    return centres[c > 0], m[c > 0]


def fit_slope(Ns, L1s):
    """p of L1 ~ N^-p by least squares in log-log; None for < 2 points."""
    pts = [(n, l) for n, l in zip(Ns, L1s) if finite(l) and l > 0]
    if len(pts) < 2:
        return None
    lx = [math.log(n) for n, _ in pts]
    ly = [math.log(l) for _, l in pts]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    if sxx == 0:
        return None
    sxy = sum((a - mx) * (b - my) for a, b in zip(lx, ly))
    return -sxy / sxx


def interp_loglog(xs, ys, x0):
    """log-log linear interpolation of y(x) at x0 from points sorted by x; extrapolates with the
    two nearest points. Returns (y0, how)."""
    pts = sorted([(x, y) for x, y in zip(xs, ys) if finite(x) and finite(y) and x > 0 and y > 0])
    if len(pts) < 2:
        return None, "fewer than two points"
    lx = [math.log(x) for x, _ in pts]
    ly = [math.log(y) for _, y in pts]
    l0 = math.log(x0)
    if l0 < lx[0]:
        i, how = 0, "extrapolated below the parabolic range"
    elif l0 > lx[-1]:
        i, how = len(pts) - 2, "extrapolated above the parabolic range"
    else:
        i = max(k for k in range(len(pts) - 1) if lx[k] <= l0)
        how = "interpolated"
    if lx[i + 1] == lx[i]:
        return None, "degenerate"
    y = ly[i] + (ly[i + 1] - ly[i]) * (l0 - lx[i]) / (lx[i + 1] - lx[i])
    return math.exp(y), how


# ----------------------------------------------------------------------------------------------
# Report
# ----------------------------------------------------------------------------------------------

def legend(ax, **kw):
    """Legend if there is anything labelled; blank out an empty axis."""
    h, _ = ax.get_legend_handles_labels()
    if h:
        ax.legend(**kw)
    elif not ax.lines and not ax.collections and not ax.patches:
        ax.axis("off")


def fmt(x, f="%.3e"):
    if isinstance(x, str):
        return x
    if x is None:
        return "-"
    if isinstance(x, float) and not math.isfinite(x):
        return "nan"
    return f % x


class Report:
    def __init__(self, results, settings, args, outdir):
        self.R = results
        self.S = settings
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

    def par_runs(self, test):
        """The parabolic baseline: LESPH + recon parabolic runs at the chosen courant_parabolic
        (scan runs included where they coincide), one per N."""
        c = self.S.get("cpar_chosen", {}).get(test)
        byN = {}
        for r in self.sel(test, mode="parabolic", gradient=BEST[0], recon=BEST[1], nngb=64):
            cp = r["params"].get("cpar")
            if (c is None and cp == "none") or (c is not None and cp not in ("none", "auto")
                                                 and float(cp) == c):
                N = int(r["params"]["N"])
                if N not in byN or byN[N].get("scan"):
                    byN[N] = r
        return [byN[N] for N in sorted(byN)]

    def one(self, test, **kw):
        rs = self.sel(test, **kw)
        return rs[0] if rs else None

    @staticmethod
    def ok(r):
        return r is not None and r.get("status") == "ok"

    def w(self, s=""):
        self.md.append(s)

    def savefig(self, fig, name):
        path = os.path.join(self.out, name)
        fig.savefig(path, dpi=110, bbox_inches="tight")
        self.plt.close(fig)
        self.figs.append(name)
        return name

    # tables -------------------------------------------------------------------------------------
    COLS = [("particles", "particles", "%d"), ("nngb", "ngb", "%d"), ("steps", "steps", "%d"),
            ("loop_time", "wall (s)", "%.2f"), ("us_pps", "us/(particle step)", "%.3f"),
            ("L1", "L1", "%.3e"), ("L2", "L2", "%.3e"), ("Linf", "Linf", "%.3e"),
            ("umin", "umin", "%.5f"), ("umax", "umax", "%.5f")]

    def row_vals(self, r, extra=()):
        if not self.ok(r):
            why = (r or {}).get("why", "not run")
            return ["FAILED (%s)" % why.replace("|", "/")[:80]] + [""] * (len(self.COLS) + len(extra) - 1)
        vals = []
        for key, _, f in list(self.COLS) + list(extra):
            if key == "us_pps":
                v = 1e6 * r["loop_time"] / (r["particles"] * r["steps"]) if r.get("steps") else None
            else:
                v = r.get(key)
            vals.append(fmt(v, f) if not (f == "%d" and finite(v)) else "%d" % v)
        return vals

    def table(self, lead_names, rows, extra=()):
        """rows: list of (lead values list, result)."""
        names = list(lead_names) + [c[1] for c in self.COLS] + [c[1] for c in extra]
        self.w("| " + " | ".join(names) + " |")
        self.w("|" + "---|" * len(names))
        for lead, r in rows:
            self.w("| " + " | ".join(list(lead) + self.row_vals(r, extra)) + " |")
        self.w()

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

    # slab -----------------------------------------------------------------------------------------
    def slab_one(self, orient, g, rc, res=16):
        """The slab run of one orientation, variant and resolution (None if not in the plan)."""
        for r in self.sel("slab", orient=orient, gradient=g, recon=rc):
            if slab_res(r) == int(res):
                return r
        return None

    def slab(self):
        d = input_defaults("slab")
        rs = self.sel("slab")
        if not rs:
            return
        import numpy as np
        plt = self.plt
        res_all = sorted({slab_res(r) for r in rs})
        res0 = int(d.get("res", 16))          # tests.md's spacing 1/16: bar chart and profiles
        nx = float(d.get("nx", 8))
        self.w("## 1. Diffusing slab")
        self.w()
        self.w("Step u = 2 | 1 at x = 0 on a static glass of spacing 1/res (`res` particles per unit length: "
               "the 16^3 glass tile scaled and replicated where res is a multiple of 16, else the 8^3 tile), "
               "1 x 1 in y and z, x in [%g, %g], periodic (%g res^3 particles); res = %s here (tests.md: "
               "spacing 1/16, the input's default res = %s). kappa = %s, tau = %s, t_end = %s, courant %s "
               "(steps ~ res), %s neighbours. `par`: B along x (telegraph step solution), `perp`: B along y "
               "(exact: u unchanged). Errors over |x| < 2.5. Overshoot = umax - 2, undershoot = 1 - umin (the "
               "initial range is [1, 2], so both are 0 for a monotone scheme). TV(u)/TV(exact) = total "
               "variation of the x-binned profile (bins of half the particle spacing, 1/(2 res), |x| < 2.5) "
               "over that of the exact solution binned the same way: 1 for a profile without spurious "
               "wiggles, > 1 with oscillations. dE/E: relative change of the total mass-weighted u over the "
               "run (the input's `drift` if it prints one, else from the thermo rows, 10 digits)."
               % (-nx / 2, nx / 2, nx, ", ".join(map(str, res_all)), res0, d.get("kappa"), d.get("tau"),
                  d.get("tend"), d.get("courant"), d.get("nngb")))
        self.w()
        rows = []
        for orient in ("par", "perp"):
            for g, rc in VARIANTS:
                for res in res_all:
                    r = self.slab_one(orient, g, rc, res)
                    if r is None:
                        continue
                    if self.ok(r):
                        r["overshoot"] = max(r["umax"] - 2.0, 0.0)
                        r["undershoot"] = max(1.0 - r["umin"], 0.0)
                        dd = read_dump(r.get("dump"))
                        if dd is not None:
                            r["tv_ratio"] = self.slab_tv(dd, res)
                    rows.append(([orient, vlabel(g, rc), str(res)], r))
        self.table(["B", "variant", "res"], rows, extra=[("tv_ratio", "TV(u)/TV(exact)", "%.4f"),
                                                         ("overshoot", "overshoot", "%.2e"),
                                                         ("undershoot", "undershoot", "%.2e"),
                                                         ("dE_rel", "dE/E", "%.1e")])

        def L1(o, g, rc, res=res0):
            r = self.slab_one(o, g, rc, res)
            return r["L1"] if self.ok(r) else None

        # L1 against resolution, with slopes
        slopes = {}
        if len(res_all) > 1:
            self.w("L1 against resolution (L1 ~ res^-p; p by least squares in log-log over all res of a "
                   "variant, and between its two largest res):")
            self.w()
            self.w("| B | variant | " + " | ".join("L1, res = %d" % k for k in res_all)
                   + " | points | p (least squares) | p between the last two res |")
            self.w("|" + "---|" * (len(res_all) + 5))
            for o in ("par", "perp"):
                for g, rc in VARIANTS:
                    pts = [(k, L1(o, g, rc, k)) for k in res_all]
                    if all(self.slab_one(o, g, rc, k) is None for k in res_all):
                        continue
                    pts_ok = [(k, v) for k, v in pts if finite(v) and v > 0]
                    p = fit_slope([k for k, _ in pts_ok], [v for _, v in pts_ok])
                    p2 = fit_slope([k for k, _ in pts_ok[-2:]], [v for _, v in pts_ok[-2:]])
                    slopes[(o, g, rc)] = (p, [k for k, _ in pts_ok])
                    cells = []
                    for k, v in pts:
                        r = self.slab_one(o, g, rc, k)
                        cells.append("-" if r is None else fmt(v, "%.3e") if self.ok(r) else "FAILED")
                    self.w("| %s | %s | %s | %d | %s | %s |" % (o, vlabel(g, rc), " | ".join(cells),
                                                              len(pts_ok), fmt(p, "%.2f"), fmt(p2, "%.2f")))
            self.w()
        # findings
        facts = []
        for o in ("par", "perp"):
            vals = {(g, rc): L1(o, g, rc) for g, rc in VARIANTS}
            vals = {k: v for k, v in vals.items() if finite(v)}
            if vals:
                k = min(vals, key=vals.get)
                facts.append("- `%s`, res = %d: smallest L1 is %s (%.3e)%s." % (
                    o, res0, vlabel(*k), vals[k], "" if o == "par" else
                    " (tests.md expects LESPH + recon to leak least across the field)"))
            # the largest resolution other than res0 at which all four variants ran
            full = [k for k in res_all if k != res0 and all(finite(L1(o, g, rc, k)) for g, rc in VARIANTS)]
            if full:
                kk = full[-1]
                v2 = {(g, rc): L1(o, g, rc, kk) for g, rc in VARIANTS}
                k = min(v2, key=v2.get)
                facts.append("- `%s`, res = %d (largest res with all four variants): smallest L1 is %s "
                             "(%.3e)." % (o, kk, vlabel(*k), v2[k]))
            sl = [(vlabel(g, rc), slopes[(o, g, rc)]) for g, rc in VARIANTS
                  if (o, g, rc) in slopes and slopes[(o, g, rc)][0] is not None]
            if sl:
                facts.append("- `%s`: fitted p = %s." % (o, "; ".join(
                    "%s %.2f (res %s)" % (lab, p, ", ".join(map(str, ks))) for lab, (p, ks) in sl)))
        for g in ("sph", "lesph"):
            a = self.slab_one("par", g, "no", res0)
            b = self.slab_one("par", g, "yes", res0)
            if self.ok(a) and self.ok(b):
                facts.append("- `par`, %s, res = %d: reconstruction changes TV(u)/TV(exact) from %s to %s, the "
                             "overshoot+undershoot from %.2e to %.2e and L1 from %.3e to %.3e (tests.md: "
                             "reconstruction should remove oscillations at the front without adding "
                             "diffusion)." % (vlabel(g, "no"), res0, fmt(a.get("tv_ratio"), "%.4f"),
                                              fmt(b.get("tv_ratio"), "%.4f"), a["overshoot"] + a["undershoot"],
                                              b["overshoot"] + b["undershoot"], a["L1"], b["L1"]))
        if facts:
            self.w("Observations (computed from the tables):")
            self.w()
            self.md.extend(facts)
            self.w()
        # L1 bar chart at res0
        if any(finite(L1(o, g, rc)) for o in ("par", "perp") for g, rc in VARIANTS):
            fig, ax = plt.subplots(figsize=(6.5, 3.2), constrained_layout=True)
            labels = [vlabel(g, rc) for g, rc in VARIANTS]
            xs = np.arange(len(VARIANTS))
            for k, o in enumerate(("par", "perp")):
                v = [L1(o, g, rc) or np.nan for g, rc in VARIANTS]
                ax.bar(xs + (k - 0.5) * 0.38, v, 0.38, label="B %s" % o)
            ax.set_xticks(xs)
            ax.set_xticklabels(labels)
            ax.set_yscale("log")
            ax.set_ylabel("L1")
            ax.set_title("slab: L1 at t_end, res = %d" % res0)
            legend(ax)
            self.w("![slab L1](%s)" % self.savefig(fig, "slab_L1.png"))
            self.w()
        # L1 against resolution
        if len(res_all) > 1 and slopes:
            fig, axs = plt.subplots(1, 2, figsize=(12, 4.3), constrained_layout=True)
            drawn = False
            for o, ax in (("par", axs[0]), ("perp", axs[1])):
                for (g, rc), st in zip(VARIANTS, ("o--", "o-", "s--", "s-")):
                    pts = [(k, L1(o, g, rc, k)) for k in res_all]
                    pts = [(k, v) for k, v in pts if finite(v) and v > 0]
                    if not pts:
                        continue
                    drawn = True
                    p = slopes.get((o, g, rc), (None,))[0]
                    ax.loglog([k for k, _ in pts], [v for _, v in pts], st,
                              label="%s%s" % (vlabel(g, rc), "" if p is None else " (p=%.2f)" % p))
                ax.set_xscale("log", base=2)
                ax.set_xticks(res_all)
                ax.set_xticklabels([str(k) for k in res_all])
                ax.set_xlabel("res (particles per unit length)")
                ax.set_ylabel("L1 (|x| < 2.5)")
                ax.set_title("slab, B %s: L1 vs resolution" % o)
                ax.grid(True, which="both", alpha=0.3)
                legend(ax, fontsize=8)
            if drawn:
                self.w("![slab convergence](%s)" % self.savefig(fig, "slab_convergence.png"))
                self.w()
            else:
                plt.close(fig)
        # profiles at res0
        fig, axs = plt.subplots(1, 3, figsize=(15, 4), constrained_layout=True)
        edges = np.arange(-nx / 2, nx / 2 + 1e-9, 1.0 / (2 * res0))
        have = False
        for o, ax, xr in (("par", axs[0], (-2.5, 2.5)), ("par", axs[1], (0.3, 1.5)),
                          ("perp", axs[2], (-0.5, 0.5))):
            exact_done = False
            for g, rc in VARIANTS:
                r = self.slab_one(o, g, rc, res0)
                dd = read_dump(r.get("dump")) if self.ok(r) else None
                if dd is None:
                    continue
                have = True
                c, m = binned(dd["x"], dd["d_u"], edges)
                ax.plot(c, m, ".-", ms=3, lw=0.8, label=vlabel(g, rc))
                if not exact_done:
                    mm = np.abs(dd["x"]) < 2.5
                    order = np.argsort(dd["x"][mm])
                    ax.plot(dd["x"][mm][order], dd["c_err"][mm][order], "k-", lw=1.2, label="exact")
                    exact_done = True
            ax.set_xlim(*xr)
            ax.set_ylim(0.9, 2.1)
            ax.set_xlabel("x")
            ax.set_ylabel("u (mean in x bins of 1/%d)" % (2 * res0))
            ax.set_title("B %s, res = %d%s" % (o, res0, " (zoom at the front)" if xr == (0.3, 1.5) else ""))
            legend(ax, fontsize=7)
        if have:
            self.w("![slab profiles](%s)" % self.savefig(fig, "slab_profiles.png"))
            self.w()
        else:
            plt.close(fig)

    @staticmethod
    def slab_tv(d, res=16):
        import numpy as np
        m = np.abs(d["x"]) < 2.5
        edges = np.arange(-2.5, 2.5 + 1e-9, 1.0 / (2.0 * res))
        _, u = binned(d["x"][m], d["d_u"][m], edges)
        _, e = binned(d["x"][m], d["c_err"][m], edges)
        te = float(np.sum(np.abs(np.diff(e))))
        return float(np.sum(np.abs(np.diff(u)))) / te if te > 0 else float("nan")

    # ring / pulse shared pieces -----------------------------------------------------------------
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

    def conv_plot(self, test, groups, name, title, y="L1", x=None, xlabel=None):
        """L1 (or the error y) against N (or x(result), axis label xlabel) per group, log-log."""
        plt = self.plt
        x = x or (lambda r: int(r["params"]["N"]))
        fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
        any_ = False
        for label, rs, style in groups:
            rs = sorted([r for r in rs if self.ok(r) and finite(r[y])], key=x)
            if not rs:
                continue
            any_ = True
            Ns = [x(r) for r in rs]
            L1 = [r[y] for r in rs]
            p = fit_slope(Ns, L1)
            ax.loglog(Ns, L1, style, label="%s%s" % (label, "" if p is None else " (p=%.2f)" % p))
        if not any_:
            plt.close(fig)
            return None
        ax.set_xlabel(xlabel or ("N (particles per unit-cell side)" if test == "pulse"
                                 else "N (particles across [-1, 1])"))
        ax.set_ylabel(y)
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        legend(ax, fontsize=8)
        return self.savefig(fig, name)

    def wp_plot(self, groups, name, title, y="L1", n="N"):
        """L1 (or the error y) against the timed run's wall time, each point annotated with its
        parameter n."""
        plt = self.plt
        fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
        any_ = False
        for label, rs, style in groups:
            rs = sorted([r for r in rs if self.ok(r) and finite(r[y])], key=lambda r: int(r["params"][n]))
            if not rs:
                continue
            any_ = True
            ax.loglog([r["loop_time"] for r in rs], [r[y] for r in rs], style, label=label)
            for r in rs:
                ax.annotate(str(r["params"][n]), (r["loop_time"], r[y]), fontsize=6,
                            xytext=(2, 2), textcoords="offset points")
        if not any_:
            plt.close(fig)
            return None
        ax.set_xlabel("wall time of the timed run (s)")
        ax.set_ylabel(y)
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        legend(ax, fontsize=8)
        return self.savefig(fig, name)

    def ratio(self, hyp, par, what):
        """Wall-time ratio hyperbolic / parabolic at equal L1 (see the text written)."""
        hyp = {int(r["params"]["N"]): r for r in hyp if self.ok(r) and finite(r["L1"])}
        par = {int(r["params"]["N"]): r for r in par if self.ok(r) and finite(r["L1"])}
        common = sorted(set(hyp) & set(par))
        if not common:
            self.w("Hyperbolic/parabolic wall-time ratio at equal L1: not available (no N with both a "
                   "hyperbolic and a parabolic run).")
            self.w()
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
        if h["L1"] > L1s[-1]:
            c = max(pts, key=lambda r: r["L1"])
            ratio = h["loop_time"] / c["loop_time"]
            self.w(head + "Here every parabolic run is more accurate than the hyperbolic one (the coarsest, "
                   "N = %s, has L1 = %.3e in %.2f s), so no interpolation is possible without extrapolating; "
                   "the parabolic method reaches a smaller error in %.2f s, which bounds the ratio: "
                   "hyperbolic / parabolic wall time at equal L1 **>= %.3g**. At equal N (N = %d) the "
                   "ratio is %.3g, with parabolic L1 = %.3e."
                   % (c["params"]["N"], c["L1"], c["loop_time"], c["loop_time"], ratio, N,
                      h["loop_time"] / par[N]["loop_time"], par[N]["L1"]))
        elif h["L1"] < L1s[0]:
            c = min(pts, key=lambda r: r["L1"])
            ratio = h["loop_time"] / c["loop_time"]
            self.w(head + "Here the hyperbolic run is more accurate than every parabolic run (the finest, "
                   "N = %s, has L1 = %.3e in %.2f s), so the parabolic method needs more than %.2f s: "
                   "hyperbolic / parabolic wall time at equal L1 **<= %.3g**. At equal N (N = %d) the "
                   "ratio is %.3g, with parabolic L1 = %.3e."
                   % (c["params"]["N"], c["L1"], c["loop_time"], c["loop_time"], ratio, N,
                      h["loop_time"] / par[N]["loop_time"], par[N]["L1"]))
        else:
            t_par, how = interp_loglog(L1s, [r["loop_time"] for r in pts], h["L1"])
            ratio = h["loop_time"] / t_par if t_par else None
            self.w(head + "Interpolated parabolic wall time: %s s; hyperbolic / parabolic wall time at equal "
                   "L1 = **%s**. At equal N (N = %d) the ratio is %.3g, with parabolic L1 = %.3e."
                   % (fmt(t_par, "%.3g"), fmt(ratio, "%.3g"), N, h["loop_time"] / par[N]["loop_time"],
                      par[N]["L1"]))
        self.w()
        return ratio

    def cpar_section(self, test, name_N):
        scan = self.sel(test, scan=True)
        if not scan:
            return
        c, rows, rule = choose_cpar(scan, test)
        self.w("**Parabolic time-step scan** (%s = %s, LESPH + recon, explicit parabolic mode, "
               "dt = courant_parabolic h^2 / kappa): %s" % (name_N, scan[0]["params"]["N"], rule))
        self.w()
        self.w("| courant_parabolic | steps | wall (s) | L1 | umin | umax | bounded | stable |")
        self.w("|---|---|---|---|---|---|---|---|")
        for row in rows:
            r = row["run"]
            if self.ok(r):
                self.w("| %g | %d | %.2f | %s | %.5f | %.5f | %s | %s |" % (
                    row["cpar"], r["steps"], r["loop_time"], fmt(r["L1"]), r["umin"], r["umax"],
                    "yes" if row["bounded"] else "no", "yes" if row["stable"] else "**no**"))
            else:
                self.w("| %g | FAILED (%s) | | | | | no | **no** |" % (row["cpar"], r.get("why", "")[:60]))
        self.w()
        self.w("Chosen courant_parabolic for the %s baseline: **%s**." % (test, fmt(c, "%g")))
        self.w()

    # ring -------------------------------------------------------------------------------------------
    def ring(self):
        if not self.sel("ring"):
            return
        d = input_defaults("ring")
        S = self.S
        rt, rt10 = S["ring_tau"], S["ring_tau10"]
        self.w("## 2. Diffusion around a ring")
        self.w()
        self.w("N x N x 16 planar glass over [-1, 1]^2, u = 12 in 0.5 < r < 0.7, |phi| < pi/12, 10 elsewhere; "
               "b = phi-hat for r < 0.95; kappa_par = %s, kappa_perp = 0, tau = %s, t_end = %s, courant %s. "
               "`outside` = heat outside 0.5 < r < 0.7 as a fraction of the initial excess (exact: 0)."
               % (d["kappa"], rt, d["tend"], d["courant"]))
        self.w()
        base = dict(mode="hyperbolic", dtensor="pair", nngb=64, tau=rt)
        Ns = sorted({int(r["params"]["N"]) for r in self.sel("ring", scan=False)})
        extra = [("outside", "outside", "%.4f"), ("dE_rel", "dE/E", "%.1e")]
        self.w("### Variants (pair tensor D̄ij, 64 neighbours)")
        self.w()
        rows = []
        for g, rc in VARIANTS:
            for N in Ns:
                r = self.one("ring", N=N, gradient=g, recon=rc, **base)
                if r is not None:
                    rows.append(([vlabel(g, rc), str(N)], r))
        self.table(["variant", "N"], rows, extra)
        groups = [(vlabel(g, rc), self.sel("ring", gradient=g, recon=rc, **base)) for g, rc in VARIANTS]
        par_all = self.par_runs("ring")
        self.w("Convergence:")
        self.w()
        slopes = self.conv_table("ring", groups + [("parabolic (LESPH + recon)", par_all)])

        # D_i vs Dbar
        own = self.sel("ring", gradient=BEST[0], recon=BEST[1], mode="hyperbolic", dtensor="own", nngb=64, tau=rt)
        if own:
            self.w("### Pair-averaged tensor D̄ij (`dtensor pair`) versus D_i (`dtensor own`), LESPH + recon")
            self.w()
            rows = []
            for N in sorted({int(r["params"]["N"]) for r in own}):
                for dt_ in ("pair", "own"):
                    r = self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic",
                                 dtensor=dt_, nngb=64, tau=rt)
                    if r is not None:
                        rows.append(([dt_, str(N)], r))
            self.table(["dtensor", "N"], rows, extra)
        # neighbours
        nn = [r for r in self.sel("ring", gradient=BEST[0], recon=BEST[1], mode="hyperbolic",
                                  dtensor="pair", tau=rt) if r["params"]["nngb"] != "64"]
        if nn:
            self.w("### Neighbour number, LESPH + recon")
            self.w()
            rows = []
            for N in sorted({int(r["params"]["N"]) for r in nn}):
                for n in S["nngb_set"]:
                    r = self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic",
                                 dtensor="pair", tau=rt, nngb=n)
                    if r is not None:
                        rows.append(([str(n), str(N)], r))
            self.table(["neighbours", "N"], rows, extra)
        # tau x 10
        t10 = self.sel("ring", gradient=BEST[0], recon=BEST[1], mode="hyperbolic", dtensor="pair",
                       nngb=64, tau=rt10)
        if t10:
            self.w("### tau = %s versus 10 tau = %s, LESPH + recon (exact: the hyperbolic solution at "
                   "each tau, signal front at arc length v t)" % (rt, rt10))
            self.w()
            rows = []
            for N in sorted({int(r["params"]["N"]) for r in t10}):
                for t in (rt, rt10):
                    r = self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic",
                                 dtensor="pair", nngb=64, tau=t)
                    if r is not None:
                        rows.append(([t, str(N)], r))
            self.table(["tau", "N"], rows, extra)
        # parabolic
        if par_all:
            self.w("### Explicit parabolic baseline (LESPH + recon, pair tensor, 64 neighbours)")
            self.w()
            self.cpar_section("ring", "N")
            rows = [(["parabolic", r["params"]["cpar"], str(r["params"]["N"])], r) for r in par_all]
            self.table(["mode", "courant_parabolic", "N"], rows, extra)
            self.ratio(self.sel("ring", gradient=BEST[0], recon=BEST[1], **base), par_all,
                       "ring, LESPH + recon, pair tensor, 64 neighbours, wall = Loop time")
            self.exact_gap("ring", self.sel("ring", gradient=BEST[0], recon=BEST[1], **base), par_all)
        # findings
        self.ring_findings(base, slopes)
        # figures
        cg = [(vlabel(g, rc), self.sel("ring", gradient=g, recon=rc, **base), st)
              for (g, rc), st in zip(VARIANTS, ("o--", "o-", "s--", "s-"))]
        cg.append(("parabolic", par_all, "k^-"))
        if own:
            cg.append(("LESPH + recon, D_i", own, "d:"))
        if t10:
            cg.append(("LESPH + recon, tau=%s" % rt10, t10, "v:"))
        f = self.conv_plot("ring", cg, "ring_convergence.png", "ring: L1 vs N")
        if f:
            self.w("![ring convergence](%s)" % f)
            self.w()
        f = self.wp_plot(cg[:5], "ring_work_precision.png",
                         "ring: L1 vs wall time (labels: N), hyperbolic and explicit parabolic")
        if f:
            self.w("![ring work-precision](%s)" % f)
            self.w()
        self.ring_profiles(base, par_all, t10)

    def exact_gap(self, test, hyp, par):
        """Size of the hyperbolic correction: L1 between the two exact solutions on the same particles."""
        import numpy as np
        hyp = {int(r["params"]["N"]): r for r in hyp if self.ok(r)}
        par = {int(r["params"]["N"]): r for r in par if self.ok(r)}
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
            self.w("Size of the hyperbolic correction to the exact solution: L1 distance between the "
                   "hyperbolic (tau = %s) and parabolic exact solutions on the same particles at t_end, "
                   "next to the schemes' own errors:" % hyp[rows[0][0]]["params"]["tau"])
            self.w()
            self.w("| N | L1(exact_hyp - exact_par) | L1 hyperbolic run | L1 parabolic run |")
            self.w("|---|---|---|---|")
            for N, gap, lh, lp in rows:
                self.w("| %d | %.3e | %.3e | %.3e |" % (N, gap, lh, lp))
            self.w()

    def ring_findings(self, base, slopes):
        facts = []
        Ns = sorted({int(r["params"]["N"]) for r in self.sel("ring", **base) if self.ok(r)})
        # largest N where all four variants ran
        full = [N for N in Ns if all(self.ok(self.one("ring", N=N, gradient=g, recon=rc, **base))
                                     for g, rc in VARIANTS)]
        if full:
            N = full[-1]
            vals = {(g, rc): self.one("ring", N=N, gradient=g, recon=rc, **base)["L1"] for g, rc in VARIANTS}
            k = min(vals, key=vals.get)
            facts.append("- At N = %d (largest N with all four variants) the smallest L1 is %s (%.3e); "
                         "SPH + recon / LESPH + recon L1 ratio = %.3f." % (
                             N, vlabel(*k), vals[k], vals[("sph", "yes")] / vals[("lesph", "yes")]))
        if slopes:
            s = {k: v for k, v in slopes.items() if v is not None and not k.startswith("parabolic")}
            if s:
                k = max(s, key=s.get)
                facts.append("- Steepest fitted slope: %s, p = %.2f (tests.md: the AthenaPK grid anchor "
                             "has L1 order >= 0.53)." % (k, s[k]))
        ums = [r for r in self.sel("ring", scan=False) if self.ok(r) and r["params"]["mode"] == "hyperbolic"]
        if ums:
            worst = min(ums, key=lambda r: r["umin"])
            facts.append("- Lowest umin over the hyperbolic ring runs: %.6f (%s); initial minimum 10, "
                         "so the undershoot is %.2e." % (worst["umin"], worst["tag"], max(10.0 - worst["umin"], 0.0)))
            for r in self.par_runs("ring"):
                h = self.one("ring", N=r["params"]["N"], gradient=BEST[0], recon=BEST[1], mode="hyperbolic",
                             dtensor="pair", nngb=64, tau=self.S["ring_tau"])
                if self.ok(h) and self.ok(r):
                    facts.append("- N = %s, LESPH + recon: heat outside the annulus hyperbolic %.4f, "
                                 "parabolic %.4f; umin hyperbolic %.5f, parabolic %.5f." % (
                                     r["params"]["N"], h["outside"], r["outside"], h["umin"], r["umin"]))
            o = max(ums, key=lambda r: r.get("outside", -1))
            facts.append("- Largest heat fraction outside the annulus: %.4f (%s)." % (o.get("outside", float("nan")), o["tag"]))
        rt = self.S["ring_tau"]
        for N in sorted({int(r["params"]["N"]) for r in self.sel("ring", dtensor="own")}):
            a = self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic", dtensor="pair", nngb=64, tau=rt)
            b = self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic", dtensor="own", nngb=64, tau=rt)
            if self.ok(a) and self.ok(b):
                facts.append("- N = %d: L1 with D̄ij %.3e, with D_i %.3e (%s by %.2f %%)." % (
                    N, a["L1"], b["L1"], "D̄ij better" if a["L1"] < b["L1"] else "D_i better",
                    100.0 * abs(a["L1"] - b["L1"]) / max(a["L1"], b["L1"])))
        for N in sorted({int(r["params"]["N"]) for r in self.sel("ring", nngb=32)}):
            a = self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic", dtensor="pair", nngb=32, tau=rt)
            b = self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic", dtensor="pair", nngb=64, tau=rt)
            if self.ok(a) and self.ok(b):
                facts.append("- N = %d, LESPH + recon: L1 with 32 neighbours %.3e, with 64 %.3e (%s by %.1f %%)." % (
                    N, a["L1"], b["L1"], "32 better" if a["L1"] < b["L1"] else "64 better",
                    100.0 * abs(a["L1"] - b["L1"]) / max(a["L1"], b["L1"])))
        if facts:
            self.w("Observations (computed from the tables; the paper's claims are in tests.md §2):")
            self.w()
            self.md.extend(facts)
            self.w()

    def ring_profiles(self, base, par_all, t10):
        import numpy as np
        plt = self.plt
        edges = np.linspace(-np.pi, np.pi, 145)

        def prof(r, ax, label, style="-", exact=False, exact_label="exact", exact_style="k-"):
            d = read_dump(r.get("dump")) if self.ok(r) else None
            if d is None:
                return False
            rr = np.hypot(d["x"], d["y"])
            m = (rr > 0.55) & (rr < 0.65)
            phi = np.arctan2(d["y"][m], d["x"][m])
            c, u = binned(phi, d["d_u"][m], edges)
            ax.plot(c, u, style, lw=1, ms=2, label=label)
            if exact:
                c, e = binned(phi, d["c_err"][m], edges)
                ax.plot(c, e, exact_style, lw=1.3, label=exact_label)
            return True

        Ns = sorted({int(r["params"]["N"]) for r in self.sel("ring", **base) if self.ok(r)})
        full = [N for N in Ns if all(self.ok(self.one("ring", N=N, gradient=g, recon=rc, **base))
                                     for g, rc in VARIANTS)]
        fig, axs = plt.subplots(2, 2, figsize=(13, 8), constrained_layout=True)
        have = False
        if full:
            N = full[-1]
            for k, (g, rc) in enumerate(VARIANTS):
                have |= prof(self.one("ring", N=N, gradient=g, recon=rc, **base), axs[0, 0], vlabel(g, rc),
                             exact=(k == len(VARIANTS) - 1))
            axs[0, 0].set_title("variants at N = %d" % N)
        best = sorted(self.sel("ring", gradient=BEST[0], recon=BEST[1], **base), key=lambda r: int(r["params"]["N"]))
        for k, r in enumerate(best):
            have |= prof(r, axs[0, 1], "N = %s" % r["params"]["N"], exact=(k == len(best) - 1),
                         exact_label="exact (N = %s particles)" % r["params"]["N"])
        axs[0, 1].set_title("LESPH + recon, resolution")
        if t10:
            r = sorted(t10, key=lambda r: int(r["params"]["N"]))[-1]
            have |= prof(r, axs[1, 0], "tau = %s, N = %s" % (r["params"]["tau"], r["params"]["N"]), exact=True,
                         exact_label="exact, tau = %s" % r["params"]["tau"])
            r2 = self.one("ring", N=r["params"]["N"], gradient=BEST[0], recon=BEST[1], **base)
            if r2:
                prof(r2, axs[1, 0], "tau = %s, N = %s" % (r2["params"]["tau"], r2["params"]["N"]), style="--",
                     exact=True, exact_label="exact, tau = %s" % r2["params"]["tau"], exact_style="k:")
            axs[1, 0].set_title("LESPH + recon, tau and 10 tau")
        if par_all:
            Np = sorted({int(r["params"]["N"]) for r in par_all if self.ok(r)})
            if Np:
                Nc = [N for N in Np if self.ok(self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], **base))]
                N = (Nc or Np)[-1]
                rp = [r for r in par_all if int(r["params"]["N"]) == N][0]
                have |= prof(rp, axs[1, 1], "parabolic, N = %d" % N, exact=True, exact_label="exact parabolic")
                rh = self.one("ring", N=N, gradient=BEST[0], recon=BEST[1], **base)
                if rh:
                    prof(rh, axs[1, 1], "hyperbolic, N = %d" % N, style="--")
                axs[1, 1].set_title("LESPH + recon, parabolic baseline")
        for ax in axs.flat:
            ax.set_xlabel("azimuth phi (rad), particles with 0.55 < r < 0.65")
            ax.set_ylabel("u")
            legend(ax, fontsize=7)
            ax.grid(alpha=0.3)
        if have:
            self.w("Profiles: u against azimuth in 0.55 < r < 0.65 (means in 144 phi bins), with the exact "
                   "solution evaluated at the same particles:")
            self.w()
            self.w("![ring profiles](%s)" % self.savefig(fig, "ring_profiles.png"))
            self.w()
        else:
            plt.close(fig)
        # maps and radial confinement: LESPH + recon hyperbolic at its largest N and the parabolic
        # baseline at the same N where it exists
        if best and self.ok(best[-1]):
            Nm = best[-1]["params"]["N"]
            rp = [r for r in par_all if r["params"]["N"] == Nm and self.ok(r)]
            panels = [("hyperbolic", best[-1])] + ([("parabolic", rp[0])] if rp else [])
            fig, axs = plt.subplots(1, len(panels) + 1, figsize=(6.2 * (len(panels) + 1), 5.2),
                                    constrained_layout=True)
            Nb = int(Nm)
            redges = np.linspace(0.0, 1.0, 81)
            drawn = False
            for k, (label, r) in enumerate(panels):
                d = read_dump(r.get("dump"))
                if d is None:
                    axs[k].axis("off")
                    continue
                drawn = True
                H, _, _ = np.histogram2d(d["x"], d["y"], bins=Nb, range=[[-1, 1], [-1, 1]], weights=d["d_u"])
                C, _, _ = np.histogram2d(d["x"], d["y"], bins=Nb, range=[[-1, 1], [-1, 1]])
                with np.errstate(invalid="ignore", divide="ignore"):
                    M = H / C
                im = axs[k].imshow(M.T, origin="lower", extent=[-1, 1, -1, 1], cmap="inferno")
                fig.colorbar(im, ax=axs[k], label="u (mean over z in %d x %d cells)" % (Nb, Nb))
                axs[k].set_aspect("equal")
                axs[k].set_title("LESPH + recon %s, N = %s: u at t_end" % (label, Nm))
                rr = np.hypot(d["x"], d["y"])
                phi = np.abs(np.arctan2(d["y"], d["x"]))
                mm = phi < np.pi / 12
                c, u = binned(rr[mm], d["d_u"][mm], redges)
                c, e = binned(rr[mm], d["c_err"][mm], redges)
                axs[-1].plot(c, u, ".-", ms=3, lw=1, label="%s" % label)
                axs[-1].plot(c, e, "k--" if k == 0 else "k:", lw=1, label="exact (%s)" % label)
            axs[-1].axvspan(0.5, 0.7, color="0.9")
            axs[-1].set_xlabel("r")
            axs[-1].set_ylabel("u (means in r bins of 1/80, |phi| < pi/12)")
            axs[-1].set_title("radial confinement (grey: initial annulus)")
            legend(axs[-1], fontsize=7)
            if drawn:
                self.w("Maps of u at t_end (hyperbolic and parabolic, LESPH + recon) and the radial profile "
                       "through the initial hot patch:")
                self.w()
                self.w("![ring map](%s)" % self.savefig(fig, "ring_map.png"))
                self.w()
            else:
                plt.close(fig)

    # pulse ------------------------------------------------------------------------------------------
    def pulse(self):
        if not self.sel("pulse"):
            return
        import numpy as np
        plt = self.plt
        d = input_defaults("pulse")
        pt = self.S["pulse_tau"]
        self.w("## 3. Anisotropic Gaussian pulse")
        self.w()
        self.w("N^3 glass in the unit periodic box, u = 1 + exp(-|x - x_c|^2 / (2 sigma0^2)), sigma0 = %s, "
               "B along x, kappa_par = %s, kappa_perp = 0, tau = %s, t_end = %s, courant %s. "
               "`sigma_perp` = transverse rms width of u - 1 over sigma0 (exact: 1)."
               % (d["sigma0"], d["kappa"], pt, d["tend"], d["courant"]))
        self.w()
        base = dict(mode="hyperbolic", nngb=64, tau=pt)
        extra = [("sigma_perp", "sigma_perp", "%.4f"), ("dE_rel", "dE/E", "%.1e")]
        Ns = sorted({int(r["params"]["N"]) for r in self.sel("pulse", scan=False)})
        self.w("### Variants (64 neighbours)")
        self.w()
        rows = []
        for g, rc in VARIANTS:
            for N in Ns:
                r = self.one("pulse", N=N, gradient=g, recon=rc, **base)
                if r is not None:
                    rows.append(([vlabel(g, rc), str(N)], r))
        self.table(["variant", "N"], rows, extra)
        par_all = self.par_runs("pulse")
        groups = [(vlabel(g, rc), self.sel("pulse", gradient=g, recon=rc, **base)) for g, rc in VARIANTS]
        nn = [r for r in self.sel("pulse", gradient=BEST[0], recon=BEST[1], mode="hyperbolic", tau=pt)
              if r["params"]["nngb"] != "64"]
        ngroups = []
        for n in self.S["nngb_set"]:
            if n == 64:
                continue
            rs = self.sel("pulse", gradient=BEST[0], recon=BEST[1], mode="hyperbolic", tau=pt, nngb=n)
            if rs:
                ngroups.append(("LESPH + recon, %d neighbours" % n, rs))
        if nn:
            self.w("### Neighbour number, LESPH + recon")
            self.w()
            rows = []
            for N in sorted({int(r["params"]["N"]) for r in nn}):
                for n in self.S["nngb_set"]:
                    r = self.one("pulse", N=N, gradient=BEST[0], recon=BEST[1], mode="hyperbolic", tau=pt, nngb=n)
                    if r is not None:
                        rows.append(([str(n), str(N)], r))
            self.table(["neighbours", "N"], rows, extra)
        self.w("Convergence:")
        self.w()
        slopes = self.conv_table("pulse", groups + ngroups + [("parabolic (LESPH + recon)", par_all)])
        if par_all:
            self.w("### Explicit parabolic baseline (LESPH + recon, 64 neighbours)")
            self.w()
            self.cpar_section("pulse", "N")
            rows = [(["parabolic", r["params"]["cpar"], str(r["params"]["N"])], r) for r in par_all]
            self.table(["mode", "courant_parabolic", "N"], rows, extra)
            self.ratio(self.sel("pulse", gradient=BEST[0], recon=BEST[1], **base), par_all,
                       "pulse, LESPH + recon, 64 neighbours, wall = Loop time")
            self.exact_gap("pulse", self.sel("pulse", gradient=BEST[0], recon=BEST[1], **base), par_all)
        # findings
        facts = []
        full = [N for N in Ns if all(self.ok(self.one("pulse", N=N, gradient=g, recon=rc, **base))
                                     for g, rc in VARIANTS)]
        if full:
            N = full[-1]
            vals = {(g, rc): self.one("pulse", N=N, gradient=g, recon=rc, **base)["L1"] for g, rc in VARIANTS}
            k = min(vals, key=vals.get)
            facts.append("- At N = %d (largest N with all four variants) the smallest L1 is %s (%.3e)." % (
                N, vlabel(*k), vals[k]))
        for label, p in slopes.items():
            if p is not None:
                facts.append("- %s: fitted p = %.2f." % (label, p))
        for r in par_all:
            h = self.one("pulse", N=r["params"]["N"], gradient=BEST[0], recon=BEST[1], **base)
            if self.ok(h) and self.ok(r):
                facts.append("- N = %s, LESPH + recon: sigma_perp hyperbolic %.4f, parabolic %.4f (exact 1; "
                             "spreading across B)." % (r["params"]["N"], h["sigma_perp"], r["sigma_perp"]))
        if facts:
            self.w("Observations (tests.md §3: LESPH + recon should converge with N, the others hit a "
                   "glass-noise floor):")
            self.w()
            self.md.extend(facts)
            self.w()
        cg = [(vlabel(g, rc), self.sel("pulse", gradient=g, recon=rc, **base), st)
              for (g, rc), st in zip(VARIANTS, ("o--", "o-", "s--", "s-"))]
        cg.append(("parabolic", par_all, "k^-"))
        for (label, rs), st in zip(ngroups, ("d:", "v:")):
            cg.append((label, rs, st))
        f = self.conv_plot("pulse", cg, "pulse_convergence.png", "pulse: L1 vs N")
        if f:
            self.w("![pulse convergence](%s)" % f)
            self.w()
        f = self.wp_plot(cg[:5], "pulse_work_precision.png",
                         "pulse: L1 vs wall time (labels: N), hyperbolic and explicit parabolic")
        if f:
            self.w("![pulse work-precision](%s)" % f)
            self.w()
        # profiles
        fig, axs = plt.subplots(1, 3, figsize=(16, 4.3), constrained_layout=True)
        have = False

        def prof(r, ax, label, along, style=".-", exact=False, exact_label="exact"):
            dd = read_dump(r.get("dump")) if self.ok(r) else None
            if dd is None:
                return False
            N = float(r["params"]["N"])
            a, b, c = ("x", "y", "z") if along == "x" else ("y", "x", "z")
            m = np.hypot(dd[b] - 0.5, dd[c] - 0.5) < 1.0 / N
            edges = np.linspace(0.0, 1.0, int(N) + 1)
            cc, u = binned(dd[a][m], dd["d_u"][m], edges)
            ax.plot(cc, u, style, lw=1, ms=3, label=label)
            if exact:
                cc, e = binned(dd[a][m], dd["c_err"][m], edges)
                ax.plot(cc, e, "k-", lw=1.3, label=exact_label)
            return True

        if full:
            N = full[-1]
            for k, (g, rc) in enumerate(VARIANTS):
                have |= prof(self.one("pulse", N=N, gradient=g, recon=rc, **base), axs[0], vlabel(g, rc), "x",
                             exact=(k == 3))
                prof(self.one("pulse", N=N, gradient=g, recon=rc, **base), axs[2], vlabel(g, rc), "y",
                     exact=(k == 3))
            rp = [r for r in par_all if int(r["params"]["N"]) == N]
            if rp:
                prof(rp[0], axs[0], "parabolic (LESPH + recon)", "x", style="k^:")
                prof(rp[0], axs[2], "parabolic (LESPH + recon)", "y", style="k^:")
            axs[0].set_title("along B (x), N = %d" % N)
            axs[2].set_title("across B (y), N = %d" % N)
        best = sorted(self.sel("pulse", gradient=BEST[0], recon=BEST[1], **base), key=lambda r: int(r["params"]["N"]))
        for k, r in enumerate(best):
            have |= prof(r, axs[1], "N = %s" % r["params"]["N"], "x", exact=(k == len(best) - 1),
                         exact_label="exact (N = %s particles)" % r["params"]["N"])
        axs[1].set_title("LESPH + recon along x, resolution")
        for ax in axs:
            ax.set_ylabel("u (means in bins of 1/N, within 1/N of the axis)")
            legend(ax, fontsize=7)
            ax.grid(alpha=0.3)
        axs[0].set_xlabel("x")
        axs[1].set_xlabel("x")
        axs[2].set_xlabel("y")
        if have:
            self.w("Profiles through the pulse centre (particles within 1/N of the axis), with the exact "
                   "solution at the same particles:")
            self.w()
            self.w("![pulse profiles](%s)" % self.savefig(fig, "pulse_profiles.png"))
            self.w()
        else:
            plt.close(fig)

    # hydro: shared pieces ---------------------------------------------------------------------------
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

    # Sod ------------------------------------------------------------------------------------------
    def sod(self):
        rs = self.sel("sod")
        if not rs:
            return
        import numpy as np
        plt = self.plt
        d = input_defaults("sod")
        nx_all = sorted({int(r["params"]["nx"]) for r in rs})
        self.w("## 4. Sod shock tube")
        self.w()
        self.w("`examples/sod/in.sod` (README there; tests.md §5): the Sod Riemann problem, rho = 1, P = 1 "
               "for x < 0 and rho = 0.125, P = 0.1 for 0 < x < 1, v = 0, gamma = 1.4, on a uniform glass of "
               "16 x 16 x nx particles (spacing 2/nx, periodic; the density jump is made with the particle "
               "masses), `pair_style hypdiff/hydro` with %s neighbours, courant %s, the adaptive KDK step of "
               "`fix hypdiff/fluid`; nx = %s here. The run stops at the first step with time >= tend = %s and "
               "the exact solution (examples/sod/sod_exact.py) is taken at that time (`t_end`, from "
               "`<tag>.time`). L1 of rho, v_x and P = (gamma - 1) rho u: particle means of |q - q_exact(x)| "
               "over |x| < 0.5 (`sod_compare.l1_errors`; the waves of the mirrored tube at x = +-1 stay "
               "outside). Energy drift: the RESULT line's relative change of sum m (v^2/2 + u); momentum: "
               "sum m v_x at the end (0 at the start). Wall time: `Loop time` of the timed run."
               % (d.get("nngb"), d.get("courant"), ", ".join(map(str, nx_all)), d.get("tend")))
        self.w()
        cols = [("particles", "particles", "%d"), ("steps", "steps", "%d"), ("t_end", "t_end", "%.4f"),
                ("loop_time", "wall (s)", "%.2f"), ("us_pps", "us/(particle step)", "%.2f"),
                ("L1_rho", "L1 rho", "%.3e"), ("L1_v", "L1 v", "%.3e"), ("L1_P", "L1 P", "%.3e"),
                ("dE_rel", "energy drift", "%.2e"), ("momentum_x", "momentum x", "%.1e")]
        rows = []

        def one(g, rc, nx):
            return self.one("sod", gradient=g, recon=rc, nx=nx)

        for g, rc in VARIANTS:
            for nx in nx_all:
                r = one(g, rc, nx)
                if r is not None:
                    rows.append(([vlabel(g, rc), str(nx)], r))
        self.gtable(["variant", "nx"], rows, cols)
        # slopes
        qs = (("L1_rho", "rho"), ("L1_v", "v"), ("L1_P", "P"))
        slopes = {}
        self.w("Convergence (L1 ~ nx^-p; p by least squares in log-log over all nx of a variant, and between "
               "its two largest nx):")
        self.w()
        self.w("| variant | nx values | p rho | p v | p P | p rho, last two nx |")
        self.w("|---|---|---|---|---|---|")
        for g, rc in VARIANTS:
            ok = sorted([r for r in self.sel("sod", gradient=g, recon=rc) if self.ok(r)],
                        key=lambda r: int(r["params"]["nx"]))
            if not self.sel("sod", gradient=g, recon=rc):
                continue
            nxs = [int(r["params"]["nx"]) for r in ok]
            ps = [fit_slope(nxs, [r[k] for r in ok]) for k, _ in qs]
            p2 = fit_slope(nxs[-2:], [r["L1_rho"] for r in ok[-2:]])
            slopes[(g, rc)] = ps
            self.w("| %s | %s | %s | %s | %s | %s |" % (vlabel(g, rc), ", ".join(map(str, nxs)) or "-",
                                                      fmt(ps[0], "%.2f"), fmt(ps[1], "%.2f"),
                                                      fmt(ps[2], "%.2f"), fmt(p2, "%.2f")))
        self.w()
        # findings
        facts = []
        full = [nx for nx in nx_all if all(self.ok(one(g, rc, nx)) for g, rc in VARIANTS)]
        if full:
            nx = full[-1]
            for k, name in qs:
                vals = {(g, rc): one(g, rc, nx)[k] for g, rc in VARIANTS}
                b = min(vals, key=vals.get)
                facts.append("- nx = %d (largest nx with all four variants): smallest L1 of %s is %s (%.3e; "
                             "largest %s, %.3e)." % (nx, name, vlabel(*b), vals[b],
                                                     vlabel(*max(vals, key=vals.get)), max(vals.values())))
            for g in ("sph", "lesph"):
                a, b = one(g, "no", nx), one(g, "yes", nx)
                facts.append("- nx = %d, %s: reconstruction changes L1 rho by %+.1f %%, L1 v by %+.1f %%, L1 P by "
                             "%+.1f %%." % (nx, vlabel(g, "no"), 100 * (b["L1_rho"] / a["L1_rho"] - 1),
                                            100 * (b["L1_v"] / a["L1_v"] - 1), 100 * (b["L1_P"] / a["L1_P"] - 1)))
        for (g, rc), ps in slopes.items():
            if ps[0] is not None:
                facts.append("- %s: p = %.2f (rho), %s (v), %s (P)." % (vlabel(g, rc), ps[0], fmt(ps[1], "%.2f"),
                                                                     fmt(ps[2], "%.2f")))
        good = [r for r in rs if self.ok(r)]
        if good:
            facts.append("- Largest |energy drift| %.2e, largest |momentum x| %.1e over %d run(s)." % (
                max(abs(r["dE_rel"]) for r in good), max(abs(r.get("momentum_x", 0.0)) for r in good), len(good)))
        if facts:
            self.w("Observations (computed from the tables; the example's README expects L1 ~ nx^-0.6 to "
                   "nx^-0.8, below first order because of the smeared shock and contact):")
            self.w()
            self.md.extend(facts)
            self.w()
        # L1 against nx
        fig, axs = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
        drawn = False
        for (k, name), ax in zip(qs, axs):
            for (g, rc), st in zip(VARIANTS, ("o--", "o-", "s--", "s-")):
                ok = sorted([r for r in self.sel("sod", gradient=g, recon=rc) if self.ok(r)],
                            key=lambda r: int(r["params"]["nx"]))
                if not ok:
                    continue
                drawn = True
                nxs = [int(r["params"]["nx"]) for r in ok]
                p = fit_slope(nxs, [r[k] for r in ok])
                ax.loglog(nxs, [r[k] for r in ok], st,
                          label="%s%s" % (vlabel(g, rc), "" if p is None else " (p=%.2f)" % p))
            ax.set_xscale("log", base=2)
            ax.set_xticks(nx_all)
            ax.set_xticklabels([str(k) for k in nx_all])
            ax.set_xlabel("nx (particles along x in [-1, 1])")
            ax.set_ylabel("L1 %s (|x| < 0.5)" % name)
            ax.set_title("Sod: L1 %s vs nx" % name)
            ax.grid(True, which="both", alpha=0.3)
            legend(ax, fontsize=8)
        if drawn:
            self.w("![sod convergence](%s)" % self.savefig(fig, "sod_convergence.png"))
            self.w()
        else:
            plt.close(fig)
        # profiles at each variant's finest nx
        ps_mod = example_module("sod", "plot_sod")
        fig, axs = plt.subplots(3, 1, figsize=(9, 10), sharex=True, constrained_layout=True)
        have, t_ex = [], None
        for (g, rc), col in zip(VARIANTS, ("C0", "C1", "C2", "C3")):
            ok = sorted([r for r in self.sel("sod", gradient=g, recon=rc) if self.ok(r) and r.get("dump")
                         and os.path.exists(r["dump"])], key=lambda r: int(r["params"]["nx"]))
            if not ok:
                continue
            r = ok[-1]
            dd, _ = ps_mod.read_dump(r["dump"])
            nx = int(r["params"]["nx"])
            x = dd["x"]
            sel = np.abs(x) < 0.5
            q = (dd["d_rho"][sel], dd["vx"][sel], 0.4 * dd["d_rho"][sel] * dd["d_u"][sel])
            edges = np.linspace(-0.5, 0.5, nx // 2 + 1)          # one spacing (2/nx) per bin
            mid = 0.5 * (edges[1:] + edges[:-1])
            for c, ax in enumerate(axs):
                ax.plot(mid, ps_mod.binned_mean(x[sel], q[c], edges), color=col, lw=1.2, drawstyle="steps-mid",
                        label="%s, nx = %d (t = %.4f)" % (vlabel(g, rc), nx, r["t_end"]))
            have.append(nx)
            if t_ex is None or (g, rc) == BEST:
                t_ex = r["t_end"]
        if have:
            xf = np.linspace(-0.5, 0.5, 1001)
            ex = ps_mod.exact(xf, t_ex, 1.4)
            for c, (ax, name) in enumerate(zip(axs, ("density", "velocity v_x", "pressure"))):
                ax.plot(xf, ex[c], "k-", lw=1, label="exact, t = %.4f" % t_ex)
                ax.set_ylabel(name)
                ax.grid(alpha=0.3)
            axs[0].legend(fontsize=7)
            axs[-1].set_xlabel("x")
            axs[0].set_title("Sod: profiles at each variant's largest nx (means over y, z in slices one "
                             "spacing wide)", fontsize=9)
            self.w("Profiles (slice means over y and z, one particle spacing wide) at each variant's largest nx, "
                   "with the exact solution at the LESPH + recon run's end time:")
            self.w()
            self.w("![sod profiles](%s)" % self.savefig(fig, "sod_profiles.png"))
            self.w()
        else:
            plt.close(fig)

    # Sedov ----------------------------------------------------------------------------------------
    def sedov(self):
        rs = self.sel("sedov")
        if not rs:
            return
        import numpy as np
        plt = self.plt
        d = input_defaults("sedov")
        Ns = sorted({int(r["params"]["N"]) for r in rs})
        self.w("## 5. Sedov-Taylor blast")
        self.w()
        self.w("`examples/sedov/in.sedov` (README there; tests.md §5): unit periodic box of N^3 glass particles, "
               "rho0 = 1, v = 0, gamma = 5/3, background u = %s, blast energy E = %s deposited at the centre with "
               "kernel weights (`inject %s`) within r_inj (default %s h0 = one mean-density support, 0.155 at "
               "N = 16; the N = 32 runs use the fixed `rinj_abs %s`, the same radius, since 2 h0 at N = 32 "
               "costs >= 8 min a run); %s neighbours, courant %s, tend = %s (similarity radius R = 0.348; the "
               "run stops at the first step with time >= tend and the analysis uses that time). The neighbour "
               "cutoff grows during the run as the centre empties (`cutoff auto 1.5`: `growths`, final `cutoff "
               "factor` = cutoff / mean-density support 2 h0). Analysis: `examples/sedov/sedov_analysis.py` (`analyse`): the particles' density "
               "binned in r (dr = 0.01); **r_peak** = radius of the binned density maximum (parabola through "
               "the top three bins), **r_half** = outwards from the peak, where the binned density falls to "
               "(rho0 + rho_peak)/2 (the middle of the smoothed jump); errors (r - R)/R against R(t) = xi0 "
               "(E t^2/rho0)^(1/5), xi0 = 1.15167; L1_rho = particle mean of |rho - rho_exact(r)| over r < 0.5 "
               "(similarity profile; exact peak density 4). Wall time: the run's `Loop time`."
               % (d.get("ubg"), d.get("E"), d.get("inject"), d.get("rinj"), SEDOV_RINJ_ABS, d.get("nngb"),
                  d.get("courant"), d.get("tend")))
        self.w()
        cols = [("particles", "particles", "%d"), ("steps", "steps", "%d"), ("growths", "cutoff growths", "%d"),
                ("cutoff_factor", "cutoff factor", "%.2f"), ("loop_time", "wall (s)", "%.2f"),
                ("us_pps", "us/(particle step)", "%.1f"), ("R_sim", "R(t)", "%.4f"),
                ("err_peak", "err r_peak", "%+.3f"), ("err_half", "err r_half", "%+.3f"),
                ("rho_peak", "rho_peak (exact 4)", "%.3f"), ("L1_rho", "L1 rho", "%.3e"),
                ("dE_rel", "energy drift", "%.2e"), ("momentum", "abs(momentum)", "%.1e")]
        rows = []
        for N in Ns:
            for g, rc in SEDOV_VARIANTS + [v for v in VARIANTS if v not in SEDOV_VARIANTS]:
                for r in self.sel("sedov", N=N, gradient=g, recon=rc):
                    rinj = r["params"].get("rinj_abs", "%s h0" % d.get("rinj"))
                    rows.append(([vlabel(g, rc), str(N), rinj, r["params"].get("tend", d.get("tend"))], r))
        self.gtable(["variant", "N", "r_inj", "tend"], rows, cols)
        facts = []
        for N in Ns:
            ok = [r for r in self.sel("sedov", N=N) if self.ok(r)]
            if len(ok) > 1:
                b = min(ok, key=lambda r: abs(r["err_half"]) if finite(r["err_half"]) else 1e9)
                c = min(ok, key=lambda r: r["L1_rho"])
                facts.append("- N = %d: smallest |err r_half| %s (%+.1f %%), smallest L1 rho %s (%.3e); r_peak "
                             "errors %s." % (N, vlabel(b["params"]["gradient"], b["params"]["recon"]),
                                             100 * b["err_half"], vlabel(c["params"]["gradient"],
                                                                          c["params"]["recon"]), c["L1_rho"],
                                             ", ".join("%s %+.1f %%" % (vlabel(r["params"]["gradient"],
                                                                             r["params"]["recon"]),
                                                                      100 * r["err_peak"]) for r in ok)))
        for g, rc in SEDOV_VARIANTS:
            ok = sorted([r for r in self.sel("sedov", gradient=g, recon=rc) if self.ok(r)],
                        key=lambda r: int(r["params"]["N"]))
            if len(ok) > 1:
                facts.append("- %s, N = %s: peak density %s, L1 rho %s, err r_half %s." % (
                    vlabel(g, rc), " -> ".join(r["params"]["N"] for r in ok),
                    " -> ".join("%.2f" % r["rho_peak"] for r in ok),
                    " -> ".join("%.3f" % r["L1_rho"] for r in ok),
                    " -> ".join("%+.1f %%" % (100 * r["err_half"]) for r in ok)))
        good = [r for r in rs if self.ok(r)]
        if good:
            facts.append("- Largest |energy drift| %.2e (the KDK truncation error of the first steps, second "
                         "order in dt per the example's README), largest |momentum| %.1e over %d run(s)." % (
                             max(abs(r["dE_rel"]) for r in good), max(abs(r.get("momentum", 0.0)) for r in good),
                             len(good)))
        if facts:
            self.w("Observations (computed from the table):")
            self.w()
            self.md.extend(facts)
            self.w()
        # binned density profiles against the similarity solution
        withprof = [r for r in good if r.get("profile")]
        if withprof:
            sa = example_module("sedov", "sedov_analysis")
            _, lam, G, _, _ = sa.sedov_profile(5.0 / 3.0)
            fig, axs = plt.subplots(1, len(Ns), figsize=(6.5 * len(Ns), 4.3), constrained_layout=True,
                                    squeeze=False)
            for N, ax in zip(Ns, axs[0]):
                R = None
                for (g, rc), col in zip(SEDOV_VARIANTS, ("C0", "C2", "C3")):
                    for r in self.sel("sedov", N=N, gradient=g, recon=rc):
                        if not (self.ok(r) and r.get("profile")):
                            continue
                        ax.plot(r["profile"]["rc"], r["profile"]["rb"], "-", color=col, lw=1.3,
                                label="%s (r_half %+.1f %%)" % (vlabel(g, rc), 100 * r["err_half"]))
                        ax.axvline(r["r_half"], color=col, ls="--", lw=0.8)
                        R = r["R_sim"]
                if R is not None:
                    ax.plot(np.concatenate([lam, [1.0, max(1.6, 0.5 / R)]]) * R, np.concatenate([G, [1.0, 1.0]]),
                            "k-", lw=1,
                            label="similarity solution, R = %.4f" % R)
                    ax.axvline(R, color="k", ls=":", lw=1)
                ax.set_xlim(0, 0.5)
                ax.set_xlabel("r")
                ax.set_ylabel("binned density (dr = 0.01)")
                ax.set_title("Sedov, N = %d (dashed: r_half)" % N)
                ax.grid(alpha=0.3)
                legend(ax, fontsize=7, loc="upper left")
            self.w("![sedov profiles](%s)" % self.savefig(fig, "sedov_profiles.png"))
            self.w()

    # hydrostatic atmosphere ------------------------------------------------------------------------
    def hydrostatic(self):
        rs = self.sel("hydrostatic")
        if not rs:
            return
        plt = self.plt
        d = input_defaults("hydrostatic")
        self.w("## 6. Hydrostatic atmosphere")
        self.w()
        self.w("`examples/hydrostatic/in.hydrostatic` (README there; tests.md §5, the MTI background of §4 "
               "without a seed): two mirror-image stratified boxes about a frozen layer at z = 0 (gravity g = 1 "
               "towards it; isothermal below |z| = L/2, the unstable layer T = 1 - zeta/3 up to 3L/2, isothermal "
               "above; L = 0.1, nx particles along x, 9 along y, 4 nx along z, density by particle mass), "
               "gamma = 5/3, `pair_style hypdiff/hydro` with %s neighbours, courant %s, tend = %s (5 buoyancy "
               "times t_buoy = sqrt(3); runs with another tend say so in the table). It should stay at rest: the table gives max |v|/c_s over the fluid "
               "(c_s per particle) at each t_buoy as the input's HIST lines report it, the relative drift of the "
               "total energy (kinetic + thermal + potential), max |du|/u against the initial profile, and with "
               "conduction (`conduct 1`: fix hypdiff/diffusion on u, kappa_par = %s along x) the temperature "
               "contrast across the band over its initial value (dTband: 1 while the profile holds). Wall "
               "time: the sum of the segments' `Loop time`."
               % (d.get("nngb"), d.get("courant"), d.get("tend"), d.get("kappa")))
        self.w()
        cols = [("particles", "particles", "%d"), ("fluid", "fluid", "%d"), ("steps", "steps", "%d"),
                ("loop_time", "wall (s)", "%.2f"), ("us_pps", "us/(particle step)", "%.2f"),
                ("mach_max", "max abs(v)/c_s at the end", "%.3e"), ("dE_rel", "energy drift", "%.2e"),
                ("ie_change", "thermal energy change", "%.2e"), ("dumax", "max abs(du)/u", "%.2e"),
                ("dTband", "dTband", "%.4f")]
        rows = []
        order = sorted(rs, key=lambda r: (int(r["params"]["nx"]), r["params"]["conduct"],
                                          VARIANTS.index((r["params"]["gradient"], r["params"]["recon"]))))
        for r in order:
            p = r["params"]
            rows.append(([vlabel(p["gradient"], p["recon"]), "yes" if p["conduct"] == "1" else "no", p["nx"],
                          p.get("tend", d.get("tend"))], r))
        self.gtable(["variant", "conduction", "nx", "tend"], rows, cols)
        # max |v|/c_s against time
        ks = sorted({int(h["k"]) for r in rs if self.ok(r) for h in r.get("hist", []) if "k" in h})
        if ks:
            self.w("max |v|/c_s against time (HIST lines; t in units of t_buoy, the first step at or after "
                   "each multiple):")
            self.w()
            self.w("| variant | conduction | nx | " + " | ".join("t = %d t_buoy" % k for k in ks) + " |")
            self.w("|" + "---|" * (3 + len(ks)))
            for lead, r in rows:
                if not self.ok(r):
                    self.w("| %s | FAILED |" % " | ".join(lead[:3]) + " |" * len(ks))
                    continue
                byk = {int(h["k"]): h for h in r.get("hist", []) if "k" in h}
                self.w("| %s | %s |" % (" | ".join(lead[:3]), " | ".join(
                    fmt(byk[k].get("mach"), "%.3e") if k in byk else "-" for k in ks)))
            self.w()
        good = [r for r in rs if self.ok(r)]
        facts = []
        if good:
            hi = max(good, key=lambda r: r["mach_max"])
            lo = min(good, key=lambda r: r["mach_max"])
            facts.append("- max |v|/c_s at the end: %.2e (%s) to %.2e (%s); largest |energy drift| %.2e." % (
                lo["mach_max"], vlabel(lo["params"]["gradient"], lo["params"]["recon"]) +
                (" + conduction" if lo["params"]["conduct"] == "1" else ""), hi["mach_max"],
                vlabel(hi["params"]["gradient"], hi["params"]["recon"]) +
                (" + conduction" if hi["params"]["conduct"] == "1" else ""),
                max(abs(r["dE_rel"]) for r in good)))
            for r in good:
                m = [h["mach"] for h in r.get("hist", []) if "k" in h and finite(h.get("mach"))]
                if len(m) >= 3:
                    facts.append("- %s%s, nx = %s: max |v|/c_s %s over t = 1..%d t_buoy (%s)." % (
                        vlabel(r["params"]["gradient"], r["params"]["recon"]),
                        " + conduction" if r["params"]["conduct"] == "1" else "", r["params"]["nx"],
                        "between %.2e and %.2e" % (min(m), max(m)), len(m),
                        "bounded: the last value is within 1.5x the first" if m[-1] <= 1.5 * m[0]
                        else "growing: the last is %.1fx the first" % (m[-1] / m[0])))
        if facts:
            self.w("Observations (computed from the tables):")
            self.w()
            self.md.extend(facts)
            self.w()
        fig, ax = plt.subplots(figsize=(7, 4.3), constrained_layout=True)
        drawn = False
        for lead, r in rows:
            h = [h for h in r.get("hist", []) if "k" in h and finite(h.get("mach"))] if self.ok(r) else []
            if not h:
                continue
            drawn = True
            ax.semilogy([x["t/tbuoy"] for x in h], [x["mach"] for x in h], "o-",
                        label="%s%s, nx = %s" % (lead[0], " + conduction" if lead[1] == "yes" else "", lead[2]))
        if drawn:
            ax.set_xlabel("t / t_buoy")
            ax.set_ylabel("max |v| / c_s (fluid)")
            ax.set_title("hydrostatic atmosphere: velocity noise")
            ax.grid(True, which="both", alpha=0.3)
            legend(ax, fontsize=8)
            self.w("![hydrostatic velocity noise](%s)" % self.savefig(fig, "hydrostatic_mach.png"))
            self.w()
        else:
            plt.close(fig)

    # Alfven wave ----------------------------------------------------------------------------------
    def alfven(self):
        rs = self.sel("alfven")
        if not rs:
            return
        d = input_defaults("alfven")
        self.w("## 7. Circularly polarised Alfvén wave (SPMHD)")
        self.w()
        self.w("`examples/alfven/in.alfven` (README there; physics.md §4.3b, after Tóth 2000): a circularly "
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
        self.w()
        cols = [("particles", "particles", "%d"), ("per_wavelength", "per wavelength", "%.2f"),
                ("steps", "steps", "%d"), ("t_end", "t_end", "%.4f"), ("loop_time", "wall (s)", "%.2f"),
                ("us_pps", "us/(particle step)", "%.2f"), ("L1_Bperp", "L1_Bperp", "%.3e"),
                ("amp_ratio", "amp ratio", "%.4f"), ("phase_lag", "phase lag", "%+.4f"),
                ("dE_rel", "energy drift", "%.2e"), ("divb_mean", "h abs(div B)/abs(B)", "%.1e")]
        geoms = [g for g in ("aligned", "rotated") if self.sel("alfven", geom=g)]
        groups = []                                          # (label, geometry, variant, results)
        for geom in geoms:
            for g, rc in ALFVEN_VARIANTS + [v for v in VARIANTS if v not in ALFVEN_VARIANTS]:
                sel = sorted(self.sel("alfven", geom=geom, gradient=g, recon=rc), key=lambda r: int(r["params"]["nx"]))
                if sel:
                    groups.append(("%s, %s" % (vlabel(g, rc), geom), geom, (g, rc), sel))
        rows = [([vlabel(*v), geom, r["params"]["nx"]], r) for _, geom, v, sel in groups for r in sel]
        self.gtable(["variant", "geometry", "nx"], rows, cols)
        self.w("Convergence (L1_Bperp ~ n^-p, n = particles per wavelength; p by least squares in log-log over "
               "all resolutions of a variant and geometry, and between its two largest):")
        self.w()
        ppw = lambda r: r["per_wavelength"]   # noqa: E731
        slopes = self.conv_table("alfven", [(lab, sel) for lab, _, _, sel in groups], y="L1_Bperp", x=ppw,
                                 xname="n")
        # findings, all from the runs above
        facts = []
        okg = [(lab, geom, v, [r for r in sel if self.ok(r)]) for lab, geom, v, sel in groups]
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
        good = [r for r in rs if self.ok(r)]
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
        if facts:
            self.w("Observations (computed from the tables):")
            self.w()
            self.md.extend(facts)
            self.w()
        styles = {("aligned", ("lesph", "no")): "s-", ("aligned", ("sph", "no")): "o--",
                  ("rotated", ("lesph", "no")): "^-", ("rotated", ("sph", "no")): "v--"}
        cg = [(lab, sel, styles.get((geom, v), "x:")) for lab, geom, v, sel in groups]
        f = self.conv_plot("alfven", cg, "alfven_convergence.png", "Alfvén wave: L1 of B_perp vs resolution",
                           y="L1_Bperp", x=ppw, xlabel="particles per wavelength")
        if f:
            self.w("![alfven convergence](%s)" % f)
            self.w()
        f = self.wp_plot(cg, "alfven_work_precision.png", "Alfvén wave: L1 of B_perp vs wall time (labels: nx)",
                         y="L1_Bperp", n="nx")
        if f:
            self.w("![alfven work-precision](%s)" % f)
            self.w()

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


def write_raw(results, outdir):
    keep = [dict(r) for r in results]
    with open(os.path.join(outdir, "results.json"), "w") as f:
        json.dump(keep, f, indent=1, sort_keys=True, default=str)
    pkeys = sorted({k for r in results for k in r.get("params", {})})
    rkeys = ["particles", "steps", "dt", "loop_time", "wall", "L1", "L2", "Linf", "energy",
             "dE_rel", "umin", "umax", "outside", "sigma_perp",
             # hydro: Sod, Sedov, hydrostatic atmosphere
             "time", "t_end", "L1_rho", "L1_v", "L1_P", "momentum_x", "momentum", "R_sim", "r_peak",
             "err_peak", "r_half", "err_half", "rho_peak", "growths", "cutoff_factor", "max_h_over_h0",
             "fluid", "mach_max", "Ekin", "ie_change", "dumax", "dTband",
             # MHD: Alfven wave
             "per_wavelength", "L1_Bperp", "L1_B1", "L1_Bz", "amp_ratio", "phase_lag", "L1_Bpar",
             "L1_vperp", "divb_mean", "divb_max", "lmp_id", "start"]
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


def main():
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
    if "hydrostatic" in args.only and not hydrostatic_ready():
        print("note: examples/hydrostatic has no in.hydrostatic or README.md yet; its runs are left out")
        args.only.remove("hydrostatic")
    if args.timeout is None:
        args.timeout = 0 if args.mode == "full" else 1500
    args.lmp = os.path.abspath(args.lmp)
    if args.out is None:
        args.out = os.path.join(REPO, "report", "out_issue" if args.mode == "issue" else "out")
    args.out = os.path.abspath(args.out)
    args.jobs = max(1, args.jobs)

    runs, S = build_plan(args.mode, args.only)
    # dedupe identical runs (the same tag is the same command)
    seen, uniq = set(), []
    for r in runs:
        key = r.tag
        if key in seen:
            continue
        seen.add(key)
        uniq.append(r)
    runs = uniq
    if args.max_N > 0:
        runs = [r for r in runs if r.test not in ("ring", "pulse") or int(r.params["N"]) <= args.max_N]

    if args.dry_run:
        tot = 0.0
        print("%d runs (%s mode, %s); parabolic runs with cpar=auto use the largest stable value of "
              "the scan (%s)" % (len(runs), args.mode, ",".join(args.only),
                                 ", ".join("%g" % c for c in S["cpar_scan"])))
        for r in sorted(runs, key=lambda r: -r.est_cost()):
            c = r.est_cost()
            tot += c
            print("  %-64s %9d particles  est %7.1f s   cd examples/%s && %s" % (
                r.tag, r.npart(), c, r.test, " ".join(command(r, args.lmp, "<out>/runs"))))
        print("estimated single-core total %.0f s, about %.0f s wall with %d jobs (rough)" % (
            tot, tot / args.jobs, args.jobs))
        return 0

    if not os.path.exists(args.lmp):
        print("warning: %s does not exist; every run will be reported as FAILED" % args.lmp)
    rundir = os.path.join(args.out, "runs")
    os.makedirs(rundir, exist_ok=True)
    for f in os.listdir(args.out):
        if f.endswith(".png") or f in ("README.md", "results.json", "results.csv"):
            os.remove(os.path.join(args.out, f))
    t_begin = datetime.datetime.now().astimezone()
    args.commit = git_commit()
    t0 = time.monotonic()
    print("report: %d runs, mode %s, %d jobs, lmp %s, out %s" % (len(runs), args.mode, args.jobs,
                                                                 args.lmp, args.out), flush=True)
    results, cpar = run_all(runs, args, rundir)
    S["cpar_chosen"] = cpar
    t_runs = time.monotonic() - t0
    write_raw(results, args.out)
    rep = Report(results, S, args, args.out)
    body_start = len(rep.md)
    for section in (rep.slab, rep.ring, rep.pulse, rep.sod, rep.sedov, rep.hydrostatic, rep.alfven):
        try:
            section()
        except Exception as e:      # an analysis/plot bug must not lose the raw results or the rest
            import traceback
            traceback.print_exc()
            rep.plt.close("all")
            rep.w()
            rep.w("**Report generation error in %s:** %r (raw results are in results.json)"
                  % (section.__name__, e))
            rep.w()
    rep.failures()
    rep.reproduce()
    body = rep.md[body_start:]
    rep.md = []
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
    print("report written: %s (%.1f s)" % (os.path.join(args.out, "README.md"), total))
    if args.publish:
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
    return 0


if __name__ == "__main__":
    sys.exit(main())
