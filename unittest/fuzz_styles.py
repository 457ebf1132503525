#!/usr/bin/env python3
"""Seeded fuzz test of the SPH-HYPDIFF styles (issue 11 §3).

usage: fuzz_styles.py LMP DATA_DIR [--seed S] [--runs N] [--timeout T] [--keep DIR] [--case I]
                      [--verbose]

Each case is a small input on the 10^3 test glass (DATA_DIR/glass_10.data) in one of four scenes
(static diffusion, hydro, MHD, glass relaxation; see unittest/inputs/*.in) in which one or two
command lines of the package (pair_style hypdiff, hypdiff/glass, hypdiff/hydro incl. its MHD
keywords, fix hypdiff/fluid, fix hypdiff/diffusion, compute hypdiff/atom, hypdiff/stats,
hypdiff/gradient, hypdiff/error) get random keyword values: valid ones, boundary ones (0, 1, -1,
1e-300, 1e300), absurd ones (nan, inf, -inf, 1e308), non-numeric ones (abc, yes, an empty value, a
missing value, a repeated or an unknown keyword) and wrong types (a float for an integer, ...).
Then `run 3`, for some cases followed by a second `run 2`, with an unfix, a redefinition of a
fuzzed command or an unfix of one of the package's internal fixes in between.

Each LAMMPS process is classified:
  ok       exit 0 and every thermo value finite (thermo_style step pe ke + a package compute,
           thermo_modify format float %.6g), or exit != 0 with "ERROR" in its output;
  FAILURE  a crash (signal, segfault, abort, exit != 0 without ERROR), a hang past --timeout, or
           exit 0 with a non-finite (nan, inf) thermo value that the documentation does not
           announce (a WARNING about it does not excuse it: the package must stop).
Failing inputs are written to --keep (default: a new temporary folder), one line per failure is
printed with the path, and a summary "N passed, M failed".  Exit status 1 on any failure.

Each case is generated from (seed, case number) alone, so `--case I` reruns case I of a seed.
Only the Python standard library is used.

Excluded on purpose (LAMMPS' own behaviour, not the package's):
- the core commands of the scenes (read_data, set, velocity, neighbor, timestep, run, thermo) are
  never fuzzed;
- a fixed pair cutoff between 20 and 1e200 (box length 10): LAMMPS' ghost-atom setup runs for ever
  with any pair style (pair_style lj/cut 1e8 too);
- when a compute read by the thermo's compute reduce is redefined between runs, the reduce is
  redefined too: LAMMPS' compute reduce segfaults if its input changed from a per-atom vector to
  an array (also with core computes, e.g. compute property/atom vx -> vx vy);
- subnormal numbers (1e-308, 4.9e-324): LAMMPS' number parser refuses them ("out of range").
"""
import argparse
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
POTENTIALS = os.path.join(os.path.dirname(HERE), "potentials")

# ------------------------------------------------------------------------------------------ values
BOUNDARY = ["0", "1", "-1", "1e-300", "1e300"]
ABSURD = ["nan", "inf", "-inf", "1e308", "-1e308", "NaN"]
NONNUM = ["abc", "yes", '""']
# extreme: finite values that the keyword checks may accept, to find overflows in the run
# (no subnormals: LAMMPS' own number parser refuses them as out of range)
EXTREME = ["1e300", "1e-300", "1e308", "2.3e-308", "1e-307", "1e-12", "1e12", "1e30", "1e6", "1e8"]
EXTREME_INT = ["1", "2", "4096", "2147483647", "1000000"]
CATEGORIES = ["valid", "valid", "valid", "boundary", "boundary", "boundary", "absurd", "absurd", "nonnum", "wrong"]
WRONG = {
    "float": ["1.0.0", "1,5", "2e", "--1", "0x1p3", "1/2"],
    "int": ["64.5", "2.5", "1e3", "0x10", "3.0", "99999999999"],
    "enum": ["1", "0", "SPH", "yes", "lesph2", "auto"],
    "bool": ["maybe", "2", "Y", "onn", "-1"],
    "name": ["1", "d_", "B[1]", "v_kap", "i_x"],
    "var": ["v_", "v_nope", "v_keq", "c_st", "1.0.0"],
}


class K:
    """a keyword: kind (float, int, enum, bool, name, var, or a custom generator) and valid values"""

    def __init__(self, kind, valid, gen=None):
        self.kind, self.valid, self.gen = kind, valid, gen


def value(rng, kw, cat=None):
    """a list of tokens for the value(s) of keyword spec kw in category cat"""
    cat = cat or rng.choice(CATEGORIES)
    if cat == "extreme" and kw.kind in ("enum", "bool", "name"):
        cat = "valid"
    if kw.gen:
        return kw.gen(rng, cat)
    if cat == "extreme":
        return [rng.choice(EXTREME_INT if kw.kind == "int" else EXTREME)]
    if cat == "valid":
        return [rng.choice(kw.valid)]
    if cat == "boundary":
        return [rng.choice(BOUNDARY)]
    if cat == "absurd":
        return [rng.choice(ABSURD)]
    if cat == "nonnum":
        return [rng.choice(NONNUM)]
    return [rng.choice(WRONG[kw.kind if kw.kind in WRONG else "float"])]


def number(rng, cat, valid):
    if cat == "extreme":
        return rng.choice(EXTREME)
    if cat == "valid":
        return rng.choice(valid)
    if cat == "boundary":
        return rng.choice(BOUNDARY)
    if cat == "absurd":
        return rng.choice(ABSURD)
    if cat == "nonnum":
        return rng.choice(NONNUM)
    return rng.choice(WRONG["float"])


def numbers(n, valid):
    """n numbers, each in the category (mostly valid, sometimes one bad one)"""
    def gen(rng, cat):
        out = [rng.choice(valid) for _ in range(n)]
        if cat != "valid":
            out[rng.randrange(n)] = number(rng, cat, valid)
            if rng.random() < 0.3:    # too few values
                out = out[:rng.randrange(n)]
        return out
    return gen


def gen_kernel(rng, cat):
    cat = "valid" if cat == "extreme" else cat
    names = ["cubic", "quintic", "wendland/c2", "wendland/c4", "wendland/c6"]
    files = ["cubic.kernel", "wendland_c6.kernel", "example_mix.kernel", os.path.join(POTENTIALS, "quintic.kernel")]
    if cat == "valid":
        return [rng.choice(names)] if rng.random() < 0.7 else ["file", rng.choice(files)]
    bad_files = ["nope.kernel", os.path.join(POTENTIALS, "README.md"), "DATA_FILE", '""', "/dev/null", "/"]
    return rng.choice([[rng.choice(["Cubic", "wendland", "wendland/c8", "gauss", "1", '""'])],
                       ["file", rng.choice(bad_files)], ["file"]])


def gen_cutoff(rng, cat):
    if cat == "valid":
        return rng.choice([["auto"], ["auto", rng.choice(["1.3", "1.6", "2", "1.0", "10"])],
                           [rng.choice(["3.0", "3.5", "4.0", "5"])]])
    if rng.random() < 0.5:
        return ["auto", number(rng, cat, ["1.5"])]
    # a fixed cutoff far beyond the box (1e8 in a box of 10) makes LAMMPS' own ghost-atom setup run
    # for ever with any pair style (pair lj/cut 1e8 too): excluded, core behaviour; 1e300 and 1e308
    # stay (LAMMPS stops at once: "Cannot use neighbor bins - box size << cutoff")
    while True:
        rc = number(rng, cat, ["3.5"])
        try:
            if 20.0 < float(rc) < 1e200:
                continue
        except ValueError:
            pass
        return [rc]


def gen_align(rng, cat):
    if cat == "extreme":
        return ["fixed"] + [rng.choice(["1", "0", "-1"] + EXTREME) for _ in range(3)]
    if cat == "valid":
        return rng.choice([["field", "B"], ["field", "d2_B"], ["isotropic"],
                           ["fixed"] + rng.choice([["1", "0", "0"], ["0.3", "-2", "0.5"], ["0", "0", "1e-3"]])])
    return rng.choice([["fixed"] + numbers(3, ["1", "0.5", "0"])(rng, cat), ["fixed", "0", "0", "0"],
                       ["field", rng.choice(["nope", "u", "d_u", "B[1]", '""', "c"])], ["field"],
                       [rng.choice(["parallel", "1", '""'])]])


def gen_field_diff(rng, cat):
    cat = "valid" if cat == "extreme" else cat
    if cat == "valid":
        return [rng.choice(["u", "d_u", "c", "d_c"])]
    return [rng.choice(["rho", "h", "upred", "ulast", "d_rho", "nope", "B", "d2_B", "x", '""', "1", "flux_u"])]


def gen_kappa(rng, cat):
    if cat == "valid":
        return [rng.choice(["0.5", "1.0", "2", "0.01", "v_kap"])]
    if cat == "extreme":
        return [rng.choice(EXTREME + ["v_kbig", "v_ktiny", "v_kinf"])]
    if cat == "wrong" or rng.random() < 0.3:
        return [rng.choice(["v_keq", "v_nope", "v_kneg", "v_kinf", "v_", "c_st", "v_kzero"])]
    return [number(rng, cat, ["1"])]


FLOAT_POS = ["0.5", "1.0", "2.0", "0.1"]
# ----------------------------------------------------------------------------------------- styles
ENGINE = {
    "kernel": K("enum", None, gen_kernel),
    "neighbors": K("int", ["8", "11", "16", "32", "48", "64", "100", "128"]),
    "hdef": K("enum", ["smooth", "count"]),
    "htol": K("float", ["1e-6", "1e-10", "1e-14", "0.1", "1e-3"]),
    "gradient": K("enum", ["sph", "lesph"]),
    "cutoff": K("float", None, gen_cutoff),
    "selfcorr": K("bool", ["yes", "no", "true", "off"]),
    "cond_max": K("float", ["1", "10", "1000", "1e6"]),
    "density": K("enum", ["number", "mass"]),
}
GLASS = dict(ENGINE, csound=K("float", ["1.0", "0.5", "2.0", "1e-3"]))
HYDRO = dict(ENGINE,
             gamma=K("float", ["1.4", "1.6666667", "2.0", "1.01", "3"]),
             av_alpha=K("float", ["0", "0.5", "1", "2"]),
             av_beta=K("float", ["0", "1", "2", "4"]),
             av_switch=K("enum", ["balsara", "none", "gasoline2"]),
             av_alpha_max=K("float", ["0.5", "1", "2"]),
             av_decay=K("float", ["0.05", "0.1", "1"]),
             av_soft=K("float", ["0", "0.05", "1"]),
             recon=K("bool", ["yes", "no"]),
             courant=K("float", ["0.1", "0.4", "0.8", "1"]),
             mhd=K("bool", ["yes", "no"]),
             clean=K("bool", ["yes", "no"]),
             clean_sigma=K("float", ["0", "0.8", "1", "1.2"]),
             resist_alpha=K("float", ["0", "0.5", "1"]),
             resist_speed=K("enum", ["cross", "fast"]),
             tensile=K("bool", ["yes", "no"]),
             mhd_energy=K("enum", ["exact", "gdsph"]))
FLUID = {
    "static": K("bool", ["yes", "no"]),
    "integrate": K("bool", ["yes", "no"]),
    "dt": K("enum", ["auto", "fixed"]),
    "courant_force": K("float", ["0.25", "0.1", "1", "0.01"]),
}
DIFFUSION = {
    "field": K("name", None, gen_field_diff),
    "kappa_par": K("var", None, gen_kappa),
    "kappa_perp": K("var", None, gen_kappa),
    "tau": K("var", None, gen_kappa),
    "speed": K("var", None, gen_kappa),
    "mode": K("enum", ["hyperbolic", "parabolic"]),
    "align": K("enum", None, gen_align),
    "bzero": K("enum", ["none", "isotropic"]),
    "bmin": K("float", ["0", "0.1", "1e-8", "0.5"]),
    "every": K("int", ["1", "2", "10", "1000"]),
    "recon": K("bool", ["yes", "no"]),
    "recon_gradient": K("enum", ["sph", "lesph"]),
    "dtensor": K("enum", ["harmonic", "mean", "own"]),
    "pair_density": K("enum", ["harmonic", "own"]),
    "pairs": K("enum", ["auto", "full", "compact", "shared"]),
    "volume": K("enum", ["rhoj", "rhoi"]),
    "divergence": K("enum", ["sum", "conjugate"]),
    "diss_gradient": K("enum", ["sph", "lesph"]),
    "diss_alpha": K("float", ["0", "0.5", "1", "2"]),
    "diss_beta": K("float", ["0", "0.5", "1", "2"]),
    "vdiss": K("enum", ["min", "sound", "signal", "kappa"]),
    "diss_select": K("enum", ["all", "extrema"]),
    "gamma": K("float", ["1.4", "1.6666667", "2"]),
    "epsilon": K("float", ["0.01", "0.1", "1e-4", "1"]),
    "courant": K("float", ["0.1", "0.3", "0.5", "1"]),
    "courant_parabolic": K("float", ["0.1", "0.3", "0.5"]),
    "dtreset": K("bool", ["yes", "no"]),
}
GRADIENT = {"gradient": K("enum", ["sph", "lesph"])}
ERR_COMMON = {"kappa_par": K("float", ["0", "0.01", "1", "2"]), "tau": K("float", ["0", "0.1", "1", "2"]),
              "mode": K("enum", ["hyperbolic", "parabolic"]), "t0": K("float", ["0", "0.5", "-1", "10"])}
ERROR_PROBLEMS = {
    "slab": dict(ERR_COMMON, uL=K("float", ["2", "1", "0"]), uR=K("float", ["1", "2", "-1"]),
                 x0=K("float", ["0", "5", "2.5"]), axis=K("enum", ["x", "y", "z"])),
    "ring": dict(ERR_COMMON, ubg=K("float", ["10", "1"]), uhot=K("float", ["12", "2"]),
                 r1=K("float", ["0.5", "0", "1"]), r2=K("float", ["0.7", "3", "5"]),
                 dphi=K("float", ["0.2617993877991494", "0.5", "3.14"]),
                 phi0=K("float", ["0", "1", "-3"]), center=K("float", None, numbers(2, ["0", "5", "2.5"])),
                 images=K("int", ["0", "1", "3"])),
    "pulse": dict(ERR_COMMON, u0=K("float", ["1", "0", "5"]), A=K("float", ["1", "0.5", "-1"]),
                  sigma0=K("float", ["0.1", "1", "2"]), center=K("float", None, numbers(3, ["0.5", "5", "2"])),
                  axis=K("enum", ["x", "y", "z"])),
}
ATOM_FIELDS = ["nngb", "count", "cond", "fallback", "hiter", "c11", "c22", "c33", "c12", "c13", "c23"]
MHD_FIELDS = ["divb", "divb_raw"]


def mutate_keywords(rng, spec, base, mode="harsh"):
    """base: list of (kw, [tokens]); returns the token list with 1-4 mutations and their labels.
    mode harsh: any category and structural damage; extreme: valid or extreme values only"""
    args = [list(a) for a in base]
    labels = []
    kws = list(spec)
    nmut = rng.choice([1, 1, 2, 2, 3]) if mode == "harsh" else rng.choice([1, 2, 3, 4])
    missing = None
    for _ in range(nmut):
        r = rng.random() if mode == "harsh" else 0.0
        kw = rng.choice(kws)
        if r < 0.70:                       # set (or add) a keyword with a value of some category
            cat = rng.choice(CATEGORIES) if mode == "harsh" else rng.choice(["valid", "extreme", "extreme"])
            val = value(rng, spec[kw], cat)
            for a in args:
                if a[0] == kw:
                    a[1] = val
                    break
            else:
                args.append([kw, val])
            labels.append(f"{kw}={cat}")
        elif r < 0.80:                     # repeated keyword (the last value counts)
            args.append([kw, value(rng, spec[kw])])
            labels.append(f"{kw}=repeated")
        elif r < 0.88:                     # missing value: the keyword ends the line
            missing = kw
            labels.append(f"{kw}=missing")
        else:                              # unknown keyword
            bad = rng.choice(["bogus", kw + "s", kw.upper(), "1.0", "-" + kw, "''"])
            args.append([bad, [rng.choice(["1", "yes", "abc"])] if rng.random() < 0.7 else []])
            labels.append(f"unknown:{bad}")
    rng.shuffle(args)
    toks = [t for a in args for t in [a[0]] + a[1]]
    if missing:
        toks = [t for t in toks] + [missing]
    return toks, labels


# ----------------------------------------------------------------------------------------- scenes
def base(rng, data):
    return ["units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
            f"read_data {data}"]


def kv(s):
    """'a 1 b 2' -> [(a, [1]), (b, [2])] (only for the simple bases below)"""
    t = s.split()
    return [(t[i], [t[i + 1]]) for i in range(0, len(t), 2)]


class Cmd:
    """a package command line: a fixed head, keyword spec and a valid base; fuzzed or not.
    positional(rng) gives the positional part: (tokens, labels), the valid one for rng None"""

    def __init__(self, name, head, spec, base_kv, extra_base=(), positional=None):
        self.name, self.head, self.spec, self.base_kv = name, head, spec, base_kv
        self.extra_base = list(extra_base)    # tokens placed before the keywords (e.g. cutoff auto 1.6)
        self.positional = positional
        self.fuzzed, self.labels, self.group = False, [], None
        pos = positional(None)[0] if positional else []
        self.toks = pos + self.extra_base + [t for k, v in self.base_kv for t in [k] + v]

    def clone(self):
        return Cmd(self.name, self.head, self.spec, self.base_kv, self.extra_base, self.positional)

    def fuzz(self, rng, mode="harsh"):
        self.fuzzed = True
        if self.head.split()[0] in ("fix", "compute") and rng.random() < 0.15:
            # the group of a fix or compute: half the atoms, none, or a group that does not exist
            self.group = rng.choice(["half", "empty", "empty", "nope"])
        self._fuzz(rng, mode)
        if self.group:
            self.labels.append(f"group={self.group}")
        return self

    def _fuzz(self, rng, mode):
        if mode == "extreme" and self.spec:
            toks, labels = mutate_keywords(rng, self.spec, self.base_kv, mode)
            pos = self.positional(None)[0] if self.positional else []
            self.toks, self.labels = pos + self.extra_base + toks, labels
            return self
        # the positional part, the keywords, or both
        part = rng.choice(["pos", "kw", "both"]) if self.positional and self.spec else (
            "pos" if self.positional else "kw")
        pos, plabels = self.positional(rng if part != "kw" else None) if self.positional else ([], [])
        toks, labels = [], []
        if part != "pos":
            toks, labels = mutate_keywords(rng, self.spec, self.base_kv)
            if self.extra_base and rng.random() < 0.7:
                toks = self.extra_base + toks
        else:
            toks = self.extra_base + [t for k, v in self.base_kv for t in [k] + v]
        self.toks, self.labels = pos + toks, plabels + labels
        return self

    def line(self):
        head = self.head.split()
        if self.group:
            head[2] = self.group
        return " ".join(head + self.toks)


def atom_positional(mhd):
    fields = ATOM_FIELDS + (MHD_FIELDS if mhd else [])

    def gen(rng):
        if rng is None:
            return ["nngb", "count"], []
        if rng.random() < 0.5:
            f = rng.sample(fields, rng.randint(1, 4))
        else:
            f = rng.choice([[], ["nope"], ["nngb", "nngb"], ["divb"], ["divb_raw", "cond"], ["1"], ['""'],
                            ["c11", "c99"], ["NNGB"], ATOM_FIELDS + MHD_FIELDS])
        return f, [f"fields={'+'.join(f) or 'none'}"]
    return gen


def gradient_pos(rng):
    if rng is None:
        return ["d_u"], []
    if rng.random() < 0.5:
        f = rng.choice(["d_u", "v", "d_rho", "d_h", "d_c"])
    else:
        f = rng.choice(["u", "d_nope", "d2_B", "i_x", "x", '""', "v_kap", "c_st", "d_", "B", "nan"])
    return [f], [f"field={f}"]


def stats_pos(rng):
    if rng is None:
        return [], []
    extra = rng.choice([[], [], [], ["1"], ["all"], ["nngb"], ['""'], ["nan"], ["1", "2"]])
    return extra, [f"args={' '.join(extra) or 'none'}"]


class ErrorCompute(Cmd):
    """compute hypdiff/error: field, problem, then the keywords of that problem"""

    def __init__(self, cid="err"):
        super().__init__("compute hypdiff/error", f"compute {cid} all hypdiff/error", None, [])
        self.toks = ["u", "slab", "kappa_par", "1", "tau", "1", "uL", "2", "uR", "1"]

    def clone(self):
        return ErrorCompute()

    def _fuzz(self, rng, mode="harsh"):
        if mode == "extreme":
            problem = rng.choice(list(ERROR_PROBLEMS))
            toks, labels = mutate_keywords(rng, ERROR_PROBLEMS[problem], [("kappa_par", ["1"]), ("tau", ["1"])], mode)
            self.toks, self.labels = ["u", problem] + toks, [f"problem={problem}"] + labels
            return self
        field = rng.choice(["u", "d_u", "c"]) if rng.random() < 0.8 else rng.choice(["nope", "d2_B", '""', "rho"])
        problem = rng.choice(list(ERROR_PROBLEMS)) if rng.random() < 0.9 else rng.choice(["wave", '""', "1"])
        spec = ERROR_PROBLEMS.get(problem, ERROR_PROBLEMS["slab"])
        basekv = [("kappa_par", ["1"]), ("tau", ["1"])] if rng.random() < 0.85 else []
        if rng.random() < 0.2:    # a keyword of another problem
            other = rng.choice([p for p in ERROR_PROBLEMS if p != problem])
            spec = dict(spec, **ERROR_PROBLEMS[other])
        toks, labels = mutate_keywords(rng, spec, basekv)
        self.toks = [field, problem] + toks
        self.labels = [f"field={field}", f"problem={problem}"] + labels + ([] if basekv else ["no kappa/tau"])
        return self


def make_case(seed, i, data):
    """the input of case i of a seed: (text, description, fuzzed command lines, the thermo column
    whose inf the documentation announces or None)"""
    rng = random.Random(f"hypdiff-fuzz:{seed}:{i}")
    scene = rng.choice(["diffusion", "diffusion", "hydro", "hydro", "mhd", "glass"])
    mhd = scene == "mhd"
    L = base(rng, data)
    cmds = {}
    if scene == "diffusion":
        cmds["fluid"] = Cmd("fix hypdiff/fluid", "fix fl all hypdiff/fluid", FLUID, kv("static yes"))
        cmds["pair"] = Cmd("pair_style hypdiff", "pair_style hypdiff", ENGINE,
                           kv("kernel wendland/c4 neighbors 64 gradient lesph"))
    elif scene == "glass":
        cmds["fluid"] = Cmd("fix hypdiff/fluid", "fix fl all hypdiff/fluid", FLUID, [])
        cmds["pair"] = Cmd("pair_style hypdiff/glass", "pair_style hypdiff/glass", GLASS,
                           kv("kernel wendland/c4 neighbors 64 gradient lesph csound 1.0"))
    else:
        cmds["fluid"] = Cmd("fix hypdiff/fluid", "fix fl all hypdiff/fluid", FLUID, kv("integrate yes"))
        cmds["pair"] = Cmd("pair_style hypdiff/hydro", "pair_style hypdiff/hydro", HYDRO,
                           kv("kernel wendland/c4 neighbors 64 gradient lesph recon yes" + (" mhd yes" if mhd else "")),
                           extra_base=["cutoff", "auto", "1.6"])
    with_diff = scene == "diffusion" or (scene == "hydro" and rng.random() < 0.3)
    if with_diff:
        d = (kv("kappa_par 2.0 kappa_perp 0.1 tau 1.0 recon yes") + [("align", ["field", "B"])]
             if scene == "diffusion" else kv("kappa_par 0.1 tau 1.0") + [("align", ["isotropic"])])
        cmds["diff"] = Cmd("fix hypdiff/diffusion", "fix diff all hypdiff/diffusion", DIFFUSION, d)
    # the package compute of the thermo output, and maybe another one
    mon = rng.choice(["atom", "stats", "gradient", "error"])
    comps = {mon}
    if rng.random() < 0.3:
        comps.add(rng.choice(["atom", "stats", "gradient", "error"]))
    if "atom" in comps:
        cmds["atom"] = Cmd("compute hypdiff/atom", "compute ha all hypdiff/atom", None, [],
                           positional=atom_positional(mhd))
    if "stats" in comps:
        cmds["stats"] = Cmd("compute hypdiff/stats", "compute st all hypdiff/stats", None, [],
                            positional=stats_pos)
    if "gradient" in comps:
        cmds["gradient"] = Cmd("compute hypdiff/gradient", "compute g all hypdiff/gradient", GRADIENT, [],
                               positional=gradient_pos)
    if "error" in comps:
        cmds["error"] = ErrorCompute()
    # fuzz one or two of the command lines (the pair style and the diffusion fix more often), in
    # half the cases with extreme values the keyword checks may accept
    mode = rng.choice(["harsh", "extreme"])
    weight = {"pair": 4, "diff": 4, "fluid": 1, "atom": 1, "stats": 0.5, "gradient": 1, "error": 1}
    if mode == "extreme":
        weight.update(atom=0, stats=0, gradient=0)
    pool = [k for k in cmds if weight[k] > 0]
    targets = []
    for _ in range(rng.choice([1, 1, 1, 2])):
        left = [k for k in pool if k not in targets]
        if left:
            targets.append(rng.choices(left, [weight[k] for k in left])[0])
    for t in targets:
        cmds[t].fuzz(rng, mode)

    # ---- the input
    if scene == "diffusion":
        L += ["neighbor 0.0 bin"]
    elif scene == "glass":
        L += ["neighbor 0.3 bin", "neigh_modify every 1 delay 0 check yes"]
    else:
        L += ["neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes"]
    L.append(cmds["fluid"].line())
    L += ["fix Bf all property/atom d2_B 3 ghost yes"] if scene == "diffusion" else []
    L += ["fix cf all property/atom d_c ghost yes", "region left block INF 5 INF INF INF INF units box",
          "group half region left", "group empty subtract all all"]
    # the pair style alone, or as a sub-style of hybrid/overlay (or plain hybrid) with a soft potential
    wrap = rng.random() < 0.12
    if wrap:
        hyb = rng.choice(["hybrid/overlay", "hybrid/overlay", "hybrid"])
        sub = cmds["pair"].line().split()[1]
        L.append(f"pair_style {hyb} " + " ".join(cmds["pair"].line().split()[1:]) + " soft 1.0")
        L += [f"pair_coeff * * {sub}", f"pair_coeff * * soft {rng.choice(['0.5', '0', '1e-3'])}"]
    else:
        L.append(cmds["pair"].line())
        L.append("pair_coeff * *")
    L += ["variable u0 atom 1.0+0.5*sin(2*PI*x/lx)*cos(2*PI*y/ly)+(z>5)", "set group all d_u v_u0",
          "set group all d_c v_u0",
          "variable kap atom 0.5+0.25*sin(2*PI*x/lx)", "variable keq equal 1.0",
          "variable kneg atom 1.0-2*(x>5)", "variable kinf atom 1e308*(10+x)",
          "variable kbig atom 1e300*(1+x)", "variable ktiny atom 1e-300*(1+x)", "variable kzero atom 0.0"]
    if scene == "diffusion" or mhd:
        L += ["variable bx atom 0.8+0.2*sin(2*PI*z/lz)", "variable by atom 0.3*cos(2*PI*x/lx)",
              "set group all d2_B[1] v_bx", "set group all d2_B[2] v_by"]
    if scene in ("hydro", "mhd"):
        L += ["variable vx0 atom 0.3*sin(2*PI*y/ly)", "velocity all set v_vx0 0 0"]
    if scene == "glass":
        L += ["velocity all create 0.01 4928 loop geom", "fix nve all nve", "timestep 0.05"]
    if scene == "diffusion":
        L += ["timestep 0.2"]
    if "diff" in cmds:
        L.append(cmds["diff"].line())
    for c in ("atom", "stats", "gradient", "error"):
        if c in cmds:
            L.append(cmds[c].line())
    # the monitored column (and whether a non-finite value of it is documented)
    nonfinite_ok = False
    if mon == "atom":
        toks = cmds["atom"].toks
        col = "c_ha" if len(toks) == 1 else "c_ha[1]"
        L.append(f"compute mon all reduce max {col}")
        monitor = "c_mon"
        nonfinite_ok = bool(toks) and toks[0] == "cond"   # documented: inf if C^-1 is not positive definite
    elif mon == "stats":
        k = rng.randint(1, 14)
        monitor = f"c_st[{k}]"
        nonfinite_ok = k == 12                              # documented: inf if one is not positive definite
    elif mon == "gradient":
        L.append("compute mon all reduce max c_g[1]")
        monitor = "c_mon"
    else:
        monitor = f"c_err[{rng.randint(1, 5)}]"
    cols = ["step", "pe", "ke", monitor]
    if "diff" in cmds:
        cols.append(f"f_diff[{rng.choice([2, 3, 4, 5])}]")
    cols.append(f"f_fl[{rng.randint(1, 3)}]")
    L += ["thermo_style custom " + " ".join(cols), "thermo_modify format float %.6g", "thermo 1"]
    L.append("run 3")
    # ---- maybe a second run, with something in between
    tail = []
    r = rng.random()
    if r < 0.35:
        what = rng.random()
        if what < 0.35:
            tail = []
        elif what < 0.65:    # redefine a fuzzed (or any) command with fresh random values
            t = rng.choice(targets)
            c = cmds[t]
            c2 = c.clone().fuzz(rng, mode)
            if t == "pair":
                tail = [c2.line(), "pair_coeff * *"]
            elif t in ("atom", "stats", "gradient", "error"):
                tail = ["uncompute " + c.head.split()[1], c2.line()]
                if mon == t and t in ("atom", "gradient"):
                    # LAMMPS' compute reduce does not check again at init whether the compute it
                    # reads is a vector or an array, and segfaults if a redefinition changed that
                    # (core behaviour, also with core computes): define the reduction again too
                    col = "c_ha" if (t == "atom" and len(c2.toks) == 1) else f"c_{c.head.split()[1]}[1]"
                    tail = ["uncompute mon"] + tail + [f"compute mon all reduce max {col}"]
                    nonfinite_ok = nonfinite_ok or (t == "atom" and c2.toks[:1] == ["cond"])
            else:
                tail = [c2.line()] if rng.random() < 0.5 else ["unfix " + c.head.split()[1], c2.line()]
            targets.append(t + "(redefined)")
            cmds[t + "2"] = c2
        elif what < 0.85:    # unfix of a user fix
            ids = [c.head.split()[1] for k, c in cmds.items() if k in ("fluid", "diff")]
            tail = ["unfix " + rng.choice(ids)]
        else:                # unfix of an internal fix of the package
            internal = ["fl_STATE"]
            if "integrate" in cmds["fluid"].toks:
                internal += ["fl_KDK"]
            if mhd:
                internal += ["fl_B", "fl_psi", "fl_KDK_B", "fl_KDK_psi"]
            if "diff" in cmds:
                internal += ["diff_FLUX"]
            tail = ["unfix " + rng.choice(internal)]
        L += tail + ["run 2"]
    desc = f"scene {scene} ({mode}{', ' + hyb if wrap else ''}); " + "; ".join(f"{cmds[t.split('(')[0]].name} [{', '.join(cmds[t.split('(')[0]].labels)}]"
                                         for t in targets if "(" not in t)
    if tail:
        desc += "; then " + " / ".join(tail) + " / run 2"
    elif r < 0.35:
        desc += "; then run 2"
    fuzzed = [cmds[k].line() for k in cmds if cmds[k].fuzzed]
    # the thermo column whose inf the documentation announces (or None)
    return "\n".join(L) + "\n", desc, fuzzed, (monitor if nonfinite_ok else None)


# --------------------------------------------------------------------------------------- classify
NONFINITE = re.compile(r"^[-+]?(nan|inf|infinity)$", re.I)
CRASH = re.compile(r"Segmentation|Process received signal|terminate called|Assertion .* failed|"
                   r"AddressSanitizer|runtime error:|Floating point exception|core dumped|Bus error")


def thermo_rows(out):
    rows, header = [], None
    for line in out.splitlines():
        s = line.split()
        if s and s[0] == "Step":
            header = s
            continue
        if header is not None:
            if line.startswith("Loop time") or line.startswith("ERROR") or line.startswith("WARNING"):
                if line.startswith("Loop time"):
                    header = None
                continue
            if len(s) == len(header) and re.match(r"^-?\d+$", s[0]):
                rows.append(dict(zip(header, s)))
    return rows


def classify(rc, out, timed_out, may_be_inf):
    """(ok, kind, detail)"""
    if timed_out:
        return False, "hang", "no end within the timeout"
    m = CRASH.search(out)
    if m:
        return False, "crash", m.group(0)
    if rc < 0:
        return False, "crash", f"signal {-rc} ({signal.Signals(-rc).name})"
    if rc != 0:
        if "ERROR" in out:
            return True, "error", next(l for l in out.splitlines() if "ERROR" in l)[:200]
        return False, "crash", f"exit {rc} without ERROR"
    rows = thermo_rows(out)
    if not rows:
        return False, "crash", "exit 0 without thermo output"
    for r in rows:
        for k, v in r.items():
            if NONFINITE.match(v):
                if k == may_be_inf and v.lstrip("+").lower() in ("inf", "infinity"):
                    continue
                warn = " (after a WARNING)" if "WARNING" in out else ""
                return False, "nonfinite", f"step {r.get('Step')}: {k} = {v}{warn}"
    return True, "finite", ""


def run_lammps(lmp, inp, cwd, timeout):
    env = dict(os.environ)
    # a singleton Open MPI start takes 0.5 s by default, 0.15 s with these (user settings win)
    for k, v in (("OMPI_MCA_pml", "ob1"), ("OMPI_MCA_btl", "self"), ("OMPI_MCA_ess_singleton_isolated", "1"),
                 ("OMP_NUM_THREADS", "1")):
        env.setdefault(k, v)
    env.setdefault("LAMMPS_POTENTIALS", POTENTIALS)
    p = subprocess.Popen([lmp, "-in", inp, "-log", "none", "-echo", "screen", "-nocite"], cwd=cwd,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True, env=env)
    try:
        out, _ = p.communicate(timeout=timeout)
        return p.returncode, out.decode(errors="replace"), False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
        return p.returncode, out.decode(errors="replace"), True


def snapshot(lmp, work):
    """a private copy of the executable, so that a rebuild during the fuzz run does not change it
    (retried while the copy does not start, e.g. while it is being linked)"""
    copy = os.path.join(work, "lmp")
    for _ in range(30):
        try:
            shutil.copy2(lmp, copy)
            p = subprocess.run([copy, "-h"], capture_output=True, timeout=60)
            if p.returncode == 0:
                return copy
        except (OSError, subprocess.SubprocessError):
            pass
        time.sleep(2)
    sys.exit(f"cannot run {lmp}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("lmp")
    ap.add_argument("data_dir")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--runs", type=int, default=300)
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--keep", default=None, help="folder for the failing inputs (default: a new temp folder)")
    ap.add_argument("--case", type=int, action="append", help="run only this case number (repeatable)")
    ap.add_argument("--verbose", action="store_true", help="one line per case")
    a = ap.parse_args()
    data = os.path.join(os.path.abspath(a.data_dir), "glass_10.data")
    if not os.path.isfile(data):
        sys.exit(f"no {data}")
    lmp = os.path.abspath(a.lmp)
    keep = a.keep or tempfile.mkdtemp(prefix="hypdiff_fuzz_")
    os.makedirs(keep, exist_ok=True)
    work = tempfile.mkdtemp(prefix="hypdiff_fuzz_run_")
    lmp = snapshot(lmp, work)
    cases = a.case or range(a.runs)
    t0 = time.monotonic()
    npass, nfail = 0, 0
    kinds = {"error": 0, "finite": 0, "crash": 0, "hang": 0, "nonfinite": 0}
    for i in cases:
        text, desc, fuzzed, may_be_inf = make_case(a.seed, i, data)
        text = text.replace("DATA_FILE", data)
        inp = os.path.join(work, f"case{i:04d}.in")
        with open(inp, "w") as f:
            f.write(text)
        t1 = time.monotonic()
        rc, out, to = run_lammps(lmp, inp, work, a.timeout)
        ok, kind, detail = classify(rc, out, to, may_be_inf)
        kinds[kind] += 1
        if ok:
            npass += 1
        else:
            nfail += 1
            path = os.path.join(keep, f"seed{a.seed}_case{i:04d}.in")
            with open(path, "w") as f:
                f.write(f"# fuzz_styles.py --seed {a.seed} --case {i}: {kind}: {detail}\n# {desc}\n" + text)
            with open(path[:-3] + ".out", "w") as f:
                f.write(out)
            print(f"FAIL seed {a.seed} case {i} {kind}: {detail} | {' | '.join(fuzzed)} | {desc} | {path}",
                  flush=True)
        if a.verbose:
            print(f"case {i:4d} {time.monotonic() - t1:5.2f}s {kind:9s} {desc} :: {detail}", flush=True)
    el = time.monotonic() - t0
    shutil.rmtree(work, ignore_errors=True)
    print(f"{npass} passed, {nfail} failed (seed {a.seed}, {len(cases)} runs in {el:.0f} s: "
          f"{kinds['error']} ERROR, {kinds['finite']} finite runs, {kinds['crash']} crashes, "
          f"{kinds['hang']} hangs, {kinds['nonfinite']} non-finite)" + (f"; failing inputs in {keep}" if nfail else ""))
    if not nfail and not a.keep:
        try:
            os.rmdir(keep)
        except OSError:
            pass
    sys.exit(1 if nfail else 0)


if __name__ == "__main__":
    main()
