"""Shared core of the report: the tests and variants, the example inputs' defaults, one LAMMPS
run (`Run`), the small numerics (slopes, interpolation, binning) and the dump reader.

Each test module (slab, ring, pulse, sod, sedov, hydrostatic, alfven) builds its runs with `run()`
and is found by `module(test)`; the modules import this one, never each other (ring and pulse
share `diffusion`)."""

import datetime
import hashlib
import importlib
import math
import os
import re
import subprocess
import sys

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
DIFF_TESTS = ("slab", "ring", "pulse")              # diffusion (RESULT line with L1)
HYDRO_TESTS = ("sod", "sedov", "hydrostatic")       # hydro (RESULT line; errors from the dumps)
MHD_TESTS = ("alfven",)                             # SPMHD (RESULT line; errors from the dumps)
FLUID_TESTS = HYDRO_TESTS + MHD_TESTS               # fix hypdiff/fluid runs (segmented logs)
TESTS = DIFF_TESTS + HYDRO_TESTS + MHD_TESTS        # the order of the report's sections
GROUPS = {"diffusion": DIFF_TESTS, "hydro": HYDRO_TESTS, "mhd": MHD_TESTS}   # --only aliases
# the order the runs are planned in: the queue breaks ties of the cost estimate in this order, and
# results.json lists the runs in the order they finish
PLAN_ORDER = ("slab", "ring", "sod", "sedov", "hydrostatic", "alfven", "pulse")
MODES = ("quick", "full", "smoke", "issue")
VARIANTS = [("sph", "no"), ("sph", "yes"), ("lesph", "no"), ("lesph", "yes")]
BEST = ("lesph", "yes")
STYLES = ("o--", "o-", "s--", "s-")                 # plot styles of the four VARIANTS


def module(test):
    """The module of a test (hypdiff_report.<test>)."""
    return importlib.import_module("." + test, __package__)


def vlabel(gradient, recon):
    return "%s%s" % ("LESPH" if gradient == "lesph" else "SPH", " + recon" if recon == "yes" else "")


def input_defaults(test):
    """The `variable ... index` defaults of examples/<test>/in.<test> (so the report states what
    was run)."""
    path = os.path.join(REPO, "examples", test, "in." + test)
    d = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*variable\s+(\S+)\s+index\s+(\S+)", line)
            if m:
                d[m.group(1)] = m.group(2)
    return d


# ----------------------------------------------------------------------------------------------
# One run
# ----------------------------------------------------------------------------------------------

class Run:
    """One LAMMPS run: test, the -var parameters, and bookkeeping. The test's module gives its
    tag (`tag(params)`), particle number (`npart(params)`) and rough cost (`cost(params)`)."""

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
        t = module(self.test).tag(p)
        if p.get("mode") == "parabolic":
            t += "_cpar%s" % p["cpar"]
        if self.test in FLUID_TESTS and "tend" in p:      # shortened runs (smoke; hydrostatic quick)
            t += "_t%s" % p["tend"]
        return t

    def npart(self):
        return module(self.test).npart(self.params)

    def est_cost(self):
        """Rough single-core seconds, only for ordering the queue and the dry-run total."""
        return module(self.test).cost(self.params)


def run(test, scan=False, **kw):
    """A Run with the keyword arguments as its -var parameters, in their order, as strings."""
    return Run(test, {k: str(v) for k, v in kw.items()}, scan)


def diffusion_step_cost(p):
    """The diffusion tests' rough cost per particle-step (s) and whether the run is parabolic."""
    nngb = float(p.get("nngb", 64))
    per = 1.0e-6 * (nngb / 64.0) * (2.0 if p.get("recon") == "yes" else 1.0)
    par = p.get("mode") == "parabolic"
    if par:
        per *= 0.35
    return per, par


# ----------------------------------------------------------------------------------------------
# Provenance
# ----------------------------------------------------------------------------------------------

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


# ----------------------------------------------------------------------------------------------
# Dumps and small numerics
# ----------------------------------------------------------------------------------------------

def example_module(test, name):
    """Import an analysis script of examples/<test>/ (sod_compare, plot_sod, sedov_analysis,
    alfven_error)."""
    d = os.path.join(REPO, "examples", test)
    if d not in sys.path:
        sys.path.insert(0, d)
    return importlib.import_module(name)


def dump_time(dump):
    """The end time in-files write next to the dump (<tag>.time)."""
    with open(dump[:-5] + ".time" if dump.endswith(".dump") else dump + ".time") as f:
        return float(f.read().split()[0])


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


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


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


def fmt(x, f="%.3e"):
    if isinstance(x, str):
        return x
    if x is None:
        return "-"
    if isinstance(x, float) and not math.isfinite(x):
        return "nan"
    return f % x
