#!/usr/bin/python3
"""Stability suite for the diffusion part of SPH-HYPDIFF (tests.md §6, prototype-findings §2, §6).

Runs each stiff / extreme case with build/lmp (one process at a time), one LAMMPS input per case
(written to out/inputs/), and writes out/results.md with one row per case. See README.md.

    /usr/bin/python3 tools/stability/stability.py [--lmp PATH] [--only NAME[,NAME...]]
"""
import argparse
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
GLASS = os.path.join(ROOT, "examples", "glass")
# where inputs, logs and dumps go (ctest points it into the build folder)
OUT = os.path.abspath(os.environ.get("HYPDIFF_STABILITY_OUT", os.path.join(HERE, "out")))

# ---------------------------------------------------------------- criteria (report header)
EXT_TOL = 1e-3        # new extrema, fraction of the initial range, pure-diffusion cases
EXT_TOL_ROUGH = 1e-2  # the same for discontinuous / grid-scale data (stated per case)
E_TOL = 1e-12         # |E - E0| / E0, E = sum m u (the scheme is conservative in every case)
FAIL_GROWTH = 0.1     # expected failures: detected when an extremum moves > 10 % of the range
TIMEOUT = 240         # seconds per case: beyond that the case is recorded as a hang (--timeout)


def set_timeout(seconds):
    global TIMEOUT
    TIMEOUT = seconds

# ---------------------------------------------------------------- LAMMPS input pieces

HEAD = """units lj
atom_style atomic
atom_modify map array
boundary p p p
"""


def glass(N, types=1):
    """an N^3 static glass in the unit box (tile glass_8 or glass_16, rescaled, replicated)"""
    tile = 16 if N % 16 == 0 else 8
    extra = f" extra/atom/types {types - 1}" if types > 1 else ""
    side = tile / N
    return (f"read_data {GLASS}/glass_{tile}.data{extra}\n"
            f"change_box all x final 0 {side!r} y final 0 {side!r} z final 0 {side!r} remap units box\n"
            f"replicate {N // tile} {N // tile} {N // tile}\n"
            f"mass * {1.0 / N**3!r}\n")


def random_box(n, seed):
    return (f"region box block 0 1 0 1 0 1\ncreate_box 1 box\n"
            f"create_atoms 1 random {n} {seed} NULL\n"
            f"mass * {1.0 / n!r}\n")


def pulse(cx=0.5, cy=0.5, cz=0.5, sigma=0.1, u0=1.0, amp=1.0):
    return (f"{u0!r}+{amp!r}*exp(-((x-{cx!r})^2+(y-{cy!r})^2+(z-{cz!r})^2)/(2.0*{sigma!r}^2))")


def make_hydro_input(c):
    """the LAMMPS input of a hydro case (moving particles, hypdiff/hydro + conduction on u):
    E is the total energy sum m (v^2/2 + u), the step is the fluid's (dt auto, every step)"""
    s = [HEAD, c["geometry"], "velocity all set 0 0 0\n", "neighbor 0.02 bin\n",
         "neigh_modify every 1 delay 0 check yes\n", "fix fluid all hypdiff/fluid integrate yes\n",
         f"pair_style hypdiff/hydro neighbors 64 gradient {c.get('gradient', 'lesph')} recon yes "
         f"density {c.get('density', 'number')} cutoff auto 1.4\n", "pair_coeff * *\n",
         f"variable uinit atom {c['u']}\nset group all d_u v_uinit\n",
         f"fix diff all hypdiff/diffusion {c['fix']}\n", "compute st all hypdiff/stats\n",
         "variable ke atom 0.5*mass*(vx*vx+vy*vy+vz*vz)\nvariable ie atom mass*d_u\n",
         "compute ke all reduce sum v_ke\ncompute ie all reduce sum v_ie\n",
         "variable etot equal c_ke+c_ie\n",
         "thermo_style custom step c_st[7] c_st[11] f_diff f_diff[5] v_etot f_fluid\n",
         "thermo_modify format float %.17e\n", "run 0 post no\n",
         'print "CASE0 E=$(v_etot:%.17e) umin=$(f_diff[3]:%.17e) umax=$(f_diff[4]:%.17e) '
         'dtlim=$(f_fluid:%.17e) vmax=$(f_diff[5]:%.17e) hmin=$(c_st[7]:%.17e) '
         'fallback=$(c_st[11]:%.0f) condmax=$(c_st[12]:%.4e) atoms=$(atoms)"\n',
         f'fix pr all print {c.get("every", 1)} "TRACE $(step) $(f_diff[3]:%.17e) $(f_diff[4]:%.17e) '
         '$(v_etot:%.17e) $(dt:%.17e) $(time:%.17e)" screen yes\n',
         f"variable done equal time>={c['tend']!r}\n",
         "fix halt all halt 1 v_done > 0.5 error continue\n",
         "thermo_style custom step f_diff[3] f_diff[4]\nthermo 0\n",
         f"run {c.get('nmax', 100000)} post no\n",
         'print "CASE1 E=$(v_etot:%.17e) umin=$(f_diff[3]:%.17e) umax=$(f_diff[4]:%.17e) '
         'dtlim=$(f_fluid:%.17e) dt=$(dt:%.17e) steps=$(step) time=$(time:%.17e)"\n']
    return "".join(s)


def make_input(c):
    """the LAMMPS input of case c (a dict, see CASES)"""
    if c.get("hydro"):
        return make_hydro_input(c)
    s = [HEAD, c["geometry"], "neighbor 0.0 bin\n", "fix fluid all hypdiff/fluid static yes\n"]
    if c.get("bfield"):
        s.append("fix Bfield all property/atom d2_B 3 ghost yes\n")
    s.append(f"pair_style hypdiff neighbors 64 gradient {c.get('gradient', 'lesph')}"
             f"{c.get('pair_extra', '')}\n")
    s.append("pair_coeff * *\n")
    s.append(c.get("pre", ""))
    s.append(f"variable uinit atom {c['u']}\nset group all d_u v_uinit\n")
    if c.get("bfield"):
        for d, comp in enumerate(c["bfield"]):
            s.append(f"variable b{d} atom {comp}\nset group all d2_B[{d + 1}] v_b{d}\n")
    s.append(c.get("vars", ""))
    s.append(f"fix diff all hypdiff/diffusion {c['fix']}\n")
    s.append("compute st all hypdiff/stats\n")
    s.append(c.get("computes", ""))
    # run 0: initial state, the fix's limit, h, and the extra quantities for the step choice
    s.append(f"thermo_style custom step c_st[7] c_st[11] f_diff f_diff[5] {c.get('thermo0', '')}\n")
    s.append("thermo_modify format float %.17e\n")
    s.append("run 0 post no\n")
    s.append('print "CASE0 E=$(f_diff[2]:%.17e) umin=$(f_diff[3]:%.17e) umax=$(f_diff[4]:%.17e) '
             'dtlim=$(f_diff:%.17e) vmax=$(f_diff[5]:%.17e) hmin=$(c_st[7]:%.17e) '
             'fallback=$(c_st[11]:%.0f) condmax=$(c_st[12]:%.4e) atoms=$(atoms)' + c.get("print0", "") + '"\n')
    s.append(c["timestep"])   # defines dt (timestep ...) and variable nsteps
    every = c.get("every", 1)
    s.append(f'fix pr all print {every} "TRACE $(step) $(f_diff[3]:%.17e) $(f_diff[4]:%.17e) '
             f'$(f_diff[2]:%.17e) $(dt:%.17e) $(time:%.17e)" screen yes\n')
    s.append("thermo_style custom step f_diff[3] f_diff[4]\nthermo 0\n")
    s.append("run ${nsteps} post no\n")
    s.append('print "CASE1 E=$(f_diff[2]:%.17e) umin=$(f_diff[3]:%.17e) umax=$(f_diff[4]:%.17e) '
             'dtlim=$(f_diff:%.17e) dt=$(dt:%.17e) steps=$(f_diff[8]:%.0f) time=$(time:%.17e)'
             + c.get("print1", "") + '"\n')
    if c.get("dump"):
        s.append(f"write_dump all custom {c['dump']} id d_u modify sort id format float %.17e\n")
    return "".join(s)


# step choices -----------------------------------------------------------------------------

def ts_limit_tend(tend):
    """the fix's limit at t = 0, rounded down so that an integer number of steps reaches tend"""
    return (f"variable nsteps equal ceil({tend!r}/f_diff)\n"
            f"variable dt equal {tend!r}/${{nsteps}}\ntimestep ${{dt}}\n")


def ts_dtreset(nsteps):
    """dtreset yes: the fix sets the step (its limit) every step; start from its t = 0 limit"""
    return f"timestep $(f_diff)\nvariable nsteps equal {nsteps}\n"


def ts_sound(tend, courant=0.3, gamma=5.0 / 3.0):
    """fixed dt = C h_min / c_s,max, c_s = sqrt(gamma (gamma - 1) u), rounded down to reach tend"""
    cs = f"sqrt({gamma * (gamma - 1.0)!r}*f_diff[4])"
    return (f"variable nsteps equal ceil({tend!r}/({courant!r}*c_st[7]/{cs}))\n"
            f"variable dt equal {tend!r}/${{nsteps}}\ntimestep ${{dt}}\n")


# ---------------------------------------------------------------- the cases

N = 16
PULSE = pulse()
PULSE_ERR = "compute err all hypdiff/error u pulse kappa_par {k} {model} sigma0 0.1 center 0.5 0.5 0.5\n"
L1 = " L1=$(c_err[1]:%.6e)"
DUMPS = os.path.join(OUT, "dumps")


def base(**kw):
    c = dict(geometry=glass(N), u=PULSE, group="diffusion", ext_tol=EXT_TOL, positive=True,
             e_tol=E_TOL, expect_fail=False, tau=None)
    c.update(kw)
    return c


CASES = []

# 1. tau -> 0 at a fixed dt ~ 0.3 h / c_s (dt/tau up to 1e6), against the parabolic solution
# and against the explicit parabolic scheme with the same (Eq. 12) dissipation
for tau in (1e-5, 1e-8):
    CASES.append(base(
        name=f"1 stiff tau={tau:g}", tau=tau,
        what="Gaussian pulse, kappa 0.01 along x, vdiss kappa (the default), fixed dt = 0.3 h/c_s,max to t = 1.5",
        fix=f"kappa_par 0.01 kappa_perp 0 tau {tau!r} align fixed 1 0 0 recon yes",
        computes=PULSE_ERR.format(k=0.01, model="mode parabolic"), print1=L1,
        timestep=ts_sound(1.5), dump=os.path.join(DUMPS, f"stiff_{tau:g}.dump"),
        compare="1 parabolic ref", l1_ref="1 parabolic ref"))
CASES.append(base(
    name="1 parabolic ref", tau=0.0,
    what="reference for 1: mode parabolic, diss_alpha 1 (same Eq. 12 dissipation), same dt",
    fix="kappa_par 0.01 kappa_perp 0 mode parabolic diss_alpha 1 align fixed 1 0 0 recon yes",
    computes=PULSE_ERR.format(k=0.01, model="mode parabolic"), print1=L1,
    timestep=ts_sound(1.5), dump=os.path.join(DUMPS, "parabolic_ref.dump")))

# 2. Paper 1's speed reading (vdiss signal) in the same stiff case: expected to blow up
for tau in (1e-5, 1e-8):
    CASES.append(base(
        name=f"2 vdiss signal tau={tau:g}", tau=tau, expect_fail=True,
        what="as 1 with vdiss signal (v = sqrt(kappa/tau), Paper 1), the same dt rule, run on to "
             "t = 4.5 (288 steps) so that the growth overflows: expected blow-up",
        fix=f"kappa_par 0.01 kappa_perp 0 tau {tau!r} align fixed 1 0 0 recon yes vdiss signal",
        timestep=ts_sound(4.5)))

# 3. tau huge: pure wave (kappa/tau = 1), along x: d'Alembert has no new extrema
CASES.append(base(
    name="3 wave tau=1e6", tau=1e6,
    what="pulse, kappa 1e6, tau 1e6 (v = 1) along x, fix limit, t = 0.4; L1 vs telegraph",
    fix="kappa_par 1e6 kappa_perp 0 tau 1e6 align fixed 1 0 0 recon yes",
    computes=PULSE_ERR.format(k=1e6, model="tau 1e6"), print1=L1,
    timestep=ts_limit_tend(0.4), group="wave", ext_tol=None))

# 4. kappa spanning 10 decades
KVAR = "variable kap atom 10.0^(-5.0+10.0*x)\ncompute kmax all reduce max v_kap\n"
CASES.append(base(
    name="4 kappa 1e-5..1e5 (x), tau=1e-8", tau=1e-8,
    what="isotropic, kappa = 10^(-5+10x) per particle (10 decades, a jump of 1e10 across the "
         "periodic x boundary), tau 1e-8 (t = 150 tau: diffusive everywhere), "
         "u = 1.5+0.5 sin(2pi y) sin(2pi z), dtreset, 200 steps",
    u="1.5+0.5*sin(2.0*PI*y)*sin(2.0*PI*z)", vars=KVAR,
    fix="kappa_par v_kap tau 1e-8 align isotropic recon yes dtreset yes",
    thermo0="c_kmax", print0=" kmax=$(c_kmax:%.17e)",
    timestep=ts_dtreset(200), check_dt="kappa_var"))
for dten in ("harmonic", "own"):
    CASES.append(base(
        name=f"4w kappa 1e-5..1e5, tau=1e-3, dtensor {dten}", tau=1e-3, ext_tol=None, group="wave",
        what="as the row above with tau 1e-3 (t < tau where kappa is large: wave regime), "
             f"u = 1000 + 0.5 sin(2pi y) sin(2pi z) a(x,t), dtensor {dten}, 600 steps; the exact "
             "amplitude |a| grows above 1 (waves entering slow regions), so the check is against "
             "the 1D reduction solved on 1000 cells (ref_kappa_decades.py)",
        u="1000.0+0.5*sin(2.0*PI*y)*sin(2.0*PI*z)", vars=KVAR,
        fix=f"kappa_par v_kap tau 1e-3 align isotropic recon yes dtensor {dten} dtreset yes",
        thermo0="c_kmax", print0=" kmax=$(c_kmax:%.17e)", every=5,
        timestep=ts_dtreset(600), amp_ref=(1000.0, 0.5, 1e-3, "kappa_decades")))
for dten in ("harmonic", "own"):
    CASES.append(base(
        name=f"4w kappa jump 1e10, tau=1e-3, dtensor {dten}", tau=1e-3, ext_tol=None, group="wave",
        what="kappa = 1e-5 (x < 1/2) | 1e5 (x >= 1/2), otherwise as the rows above: "
             f"dtensor {dten}, 600 steps; exact max|a| = 1 (1D reduction on 1000 cells)",
        u="1000.0+0.5*sin(2.0*PI*y)*sin(2.0*PI*z)",
        vars="variable kap atom 1.0e-5+(1.0e5-1.0e-5)*(x>=0.5)\ncompute kmax all reduce max v_kap\n",
        fix=f"kappa_par v_kap tau 1e-3 align isotropic recon yes dtensor {dten} dtreset yes",
        thermo0="c_kmax", print0=" kmax=$(c_kmax:%.17e)", every=5,
        timestep=ts_dtreset(600), amp_ref=(1000.0, 0.5, 1e-3, "kappa_jump")))
for kap in (1e-5, 1e5):
    CASES.append(base(
        name=f"4 kappa={kap:g} tau=1e-8", tau=1e-8,
        what=f"pulse, isotropic kappa {kap:g}, tau 1e-8, dtreset yes, 100 steps",
        fix=f"kappa_par {kap!r} tau 1e-8 align isotropic recon yes dtreset yes",
        timestep=ts_dtreset(100), check_dt=kap))

# 5. B = 0 in half the box
for rule in ("none", "isotropic"):
    CASES.append(base(
        name=f"5 B=0 half, bzero {rule}", tau=0.01,
        what=f"pulse on the interface, B = x-hat for x < 1/2, B = 0 above, bzero {rule}, "
             "kappa = tau = 0.01, dtreset, 64 steps (t ~ 1.5)",
        bfield=["1.0*(x<0.5)", "0.0", "0.0"],
        fix=f"kappa_par 0.01 kappa_perp 0 tau 0.01 align field B bzero {rule} recon yes dtreset yes",
        timestep=ts_dtreset(64)))

# 6. random b-hat per particle, discontinuous b-hat
CASES.append(base(
    name="6 random b per particle", tau=0.01, ext_tol=EXT_TOL_ROUGH, group="diffusion (rough b)",
    what="pulse, b = normal(0,1) components per particle, kappa_par = tau = 0.01, dtreset, 64 steps",
    bfield=["normal(0.0,1.0,11)", "normal(0.0,1.0,12)", "normal(0.0,1.0,13)"],
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align field B recon yes dtreset yes",
    timestep=ts_dtreset(64)))
CASES.append(base(
    name="6 discontinuous b", tau=0.01,
    what="pulse on the interface, b = x-hat for x < 1/2, y-hat above, dtreset, 64 steps",
    bfield=["1.0*(x<0.5)", "1.0*(x>=0.5)", "0.0"],
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align field B recon yes dtreset yes",
    timestep=ts_dtreset(64)))

# 7. density contrast 1e3, temperature contrast 1e6, both
TWO = glass(N, types=2) + "region right block 0.5 INF INF INF INF INF units box\nset region right type 2\n"
CASES.append(base(
    name="7 density contrast 1e3", tau=0.01,
    what="masses 1 : 1e-3 (x < 1/2 : above) on one glass, pulse on the interface, along x, 64 steps",
    geometry=TWO + f"mass 2 {1e-3 / N**3!r}\n",
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes",
    timestep=ts_dtreset(64)))
CASES.append(base(
    name="7 density contrast 1e3, sph", tau=0.01, gradient="sph",
    what="as the row above with gradient sph",
    geometry=TWO + f"mass 2 {1e-3 / N**3!r}\n",
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes",
    timestep=ts_dtreset(64)))
CASES.append(base(
    name="7 temperature contrast 1e6", tau=0.01, ext_tol=EXT_TOL_ROUGH, group="diffusion (step)",
    what="u = 1e-3 (x < 1/2), 1e3 above (two jumps, periodic), along x, kappa = tau = 0.01, 64 steps",
    u="1.0e-3+(1.0e3-1.0e-3)*(x>=0.5)",
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes",
    timestep=ts_dtreset(64)))
CASES.append(base(
    name="7 both: cold dense / hot dilute", tau=0.01, ext_tol=EXT_TOL_ROUGH, group="diffusion (step)",
    what="x < 1/2: m = 1, u = 1e-3; above: m = 1e-3, u = 1e3 (rho 1e3, u 1e6 contrast), 64 steps",
    geometry=TWO + f"mass 2 {1e-3 / N**3!r}\n",
    u="1.0e-3+(1.0e3-1.0e-3)*(x>=0.5)",
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes",
    timestep=ts_dtreset(64)))
CASES.append(base(
    name="7 both, sph", tau=0.01, ext_tol=EXT_TOL_ROUGH, group="diffusion (step)", gradient="sph",
    what="as the row above with gradient sph",
    geometry=TWO + f"mass 2 {1e-3 / N**3!r}\n",
    u="1.0e-3+(1.0e3-1.0e-3)*(x>=0.5)",
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes",
    timestep=ts_dtreset(64)))

# 7 with the dilute side's own mistakes made visible: each of the three defaults that the
# positivity needs, switched back (expected failures; doc/fix_hypdiff_diffusion.rst, the table)
BOTH = dict(tau=0.01, ext_tol=EXT_TOL_ROUGH, group="diffusion (step)", expect_fail=True,
            geometry=TWO + f"mass 2 {1e-3 / N**3!r}\n", u="1.0e-3+(1.0e3-1.0e-3)*(x>=0.5)")
BOTH_FIX = "kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes"
CASES.append(base(name="7 both, dtensor mean", what="as '7 both' with dtensor mean: expected u < 0",
                  fix=BOTH_FIX + " dtensor mean", timestep=ts_dtreset(64), **BOTH))
CASES.append(base(name="7 both, pair_density own",
                  what="as '7 both' with pair_density own: expected u < 0",
                  fix=BOTH_FIX + " pair_density own", timestep=ts_dtreset(64), **BOTH))
CASES.append(base(name="7 both, density mass",
                  what="as '7 both' with pair_style hypdiff density mass (the mass sum): expected u < 0",
                  fix=BOTH_FIX, timestep=ts_dtreset(64), pair_extra=" density mass", **BOTH))
for dten in ("mean",):
    CASES.append(base(
        name=f"4w kappa 1e-5..1e5, tau=1e-3, dtensor {dten}", tau=1e-3, ext_tol=None, group="wave",
        expect_fail=True,
        what="as the 4w rows with dtensor mean, the paper's literal pair average (D_i + D_j)/2: "
             "expected growth",
        u="1000.0+0.5*sin(2.0*PI*y)*sin(2.0*PI*z)", vars=KVAR,
        fix=f"kappa_par v_kap tau 1e-3 align isotropic recon yes dtensor {dten} dtreset yes",
        thermo0="c_kmax", print0=" kmax=$(c_kmax:%.17e)", every=5,
        timestep=ts_dtreset(600), amp_ref=(1000.0, 0.5, 1e-3, "kappa_decades")))

# H. the extreme contacts with the hydro on (moving particles, pair_style hypdiff/hydro, recon,
# conduction on the gas's u with the fluid's adaptive step); E = kinetic + thermal, conserved to
# the time integration's accuracy (not round-off): |E - E0|/E0 <= H_E_TOL; u must stay > 0
H_E_TOL = 1e-3
HYDRO = dict(hydro=True, ext_tol=None, e_tol=H_E_TOL, group="hydro", tau=0.01,
             geometry=TWO + f"mass 2 {1e-3 / N**3!r}\n",
             fix="kappa_par 0.01 tau 0.01 align isotropic recon yes")
for grad in ("lesph", "sph"):
    CASES.append(base(
        name=f"H1 isobaric contact rho 1e3 / T 1e3, hydro, {grad}",
        what="x < 1/2: m = 1, u = 1e-3; above: m = 1e-3, u = 1 (pressure equilibrium), hydro + "
             f"isotropic conduction kappa = tau = 0.01, gradient {grad}, density number, to t = 0.5",
        gradient=grad, u="1.0e-3+(1.0-1.0e-3)*(x>=0.5)", tend=0.5, **HYDRO))
    CASES.append(base(
        name=f"H2 cold dense / hot dilute rho 1e3 / T 1e6, hydro, {grad}",
        what="x < 1/2: m = 1, u = 1e-3; above: m = 1e-3, u = 1e3 (pressure ratio 1e3: a strong "
             f"shock into the cold gas), hydro + conduction, gradient {grad}, density number, to "
             "t = 0.06 (~2 sound crossings of the hot gas)",
        gradient=grad, u="1.0e-3+(1.0e3-1.0e-3)*(x>=0.5)", tend=0.06, **HYDRO))
CASES.append(base(
    name="H1 isobaric contact, hydro, lesph, density mass",
    what="as H1 lesph with density mass (the mass sum; number is the default of every hypdiff style); positive since vdiss kappa "
         "(issue 21: the Eq. 11 term no longer floods the dilute side)",
    u="1.0e-3+(1.0-1.0e-3)*(x>=0.5)", tend=0.5, density="mass", **HYDRO))
CASES.append(base(
    name="H1 isobaric contact, hydro, lesph, density mass, vdiss min", expect_fail=True,
    what="as the case above with vdiss min (the default before issue 21): expected u < 0",
    u="1.0e-3+(1.0-1.0e-3)*(x>=0.5)", tend=0.5, density="mass",
    **dict(HYDRO, fix=HYDRO["fix"] + " vdiss min")))

# 8. particles nearly on top of each other (1e-6 of the spacing)
D = 1e-6 / N
CASES.append(base(
    name="8 near-coincident pairs", tau=0.01,
    what="two particle pairs 1e-6 spacing apart (one 0.05 from the pulse centre), isotropic, 64 steps",
    geometry=glass(N) + "displace_atoms all move $(0.45-x[1]) $(0.5-y[1]) $(0.5-z[1]) units box\n"
             f"set atom 2 x $(x[1]+{D!r}) y $(y[1]) z $(z[1])\n"
             f"set atom 4 x $(x[3]+{D / math.sqrt(3)!r}) y $(y[3]+{D / math.sqrt(3)!r}) "
             f"z $(z[3]+{D / math.sqrt(3)!r})\n",
    print0=" sep12=$(sqrt((x[1]-x[2])^2+(y[1]-y[2])^2+(z[1]-z[2])^2):%.3e)",
    fix="kappa_par 0.01 tau 0.01 align isotropic recon yes dtreset yes",
    timestep=ts_dtreset(64)))

# 9. disordered (random) positions. The anisotropic LESPH operator is not monotone on a random
# set (C_i condition numbers up to 17): it needs the Eq. 11 term at the sound/signal speed (vdiss
# min) to keep the range. With vdiss kappa (the default since issue 21: v capped at kappa/h, here
# 8x smaller) it makes new extrema (1.4e-3 of the range at courant_parabolic 0.1) and at the
# default step, which the capped term no longer limits, u < 0 (the fix stops the run): a known
# limitation (doc/fix_hypdiff_diffusion.rst), not a silent failure.
CASES.append(base(
    name="9 random positions sph", tau=0.01, gradient="sph",
    what="4096 uniformly random particles (create_atoms random), gradient sph, pulse, along x, 64 steps",
    geometry=random_box(4096, 4711),
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes",
    timestep=ts_dtreset(64)))
CASES.append(base(
    name="9 random positions lesph, vdiss min", tau=0.01, gradient="lesph",
    what="as above with gradient lesph and vdiss min (the robust choice on disordered sets), 64 steps",
    geometry=random_box(4096, 4711),
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes vdiss min",
    timestep=ts_dtreset(64)))
CASES.append(base(
    name="9 random positions lesph, vdiss min, courant 0.1", tau=0.01,
    what="as '9 random positions lesph, vdiss min' with courant 0.1 (a third of the default step), 192 steps",
    geometry=random_box(4096, 4711),
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes courant 0.1 dtreset yes vdiss min",
    timestep=ts_dtreset(192)))
CASES.append(base(
    name="9 random positions lesph (default vdiss kappa)", tau=0.01, gradient="lesph", expect_fail=True,
    what="as above with the default vdiss kappa: the known limitation, expected u < 0 (caught)",
    geometry=random_box(4096, 4711),
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes dtreset yes",
    timestep=ts_dtreset(64)))

# 10. long runs (1e4 steps; 1e5, issue 11 §2, about 2 min, left out by --skip-long), 512
# particles, toroidal field, noisy data
for nsteps, every in ((10000, 10), (100000, 100)):
    CASES.append(base(
        name=f"10 long run 1e{len(str(nsteps)) - 1} steps", tau=0.01, every=every, long=nsteps > 10000,
        what="512 particles, u = 10 + 2 pulse(0.75,0.5,0.5) + 0.1 noise, b = phi-hat about the box "
             f"axis, kappa = tau = 0.01, dtreset, {nsteps} steps",
        geometry=glass(8),
        u=pulse(0.75, 0.5, 0.5, 0.1, 10.0, 2.0) + "+0.1*random(0.0,1.0,4321)",
        bfield=["-(y-0.5)/(sqrt((x-0.5)^2+(y-0.5)^2)+1.0e-30)",
                "(x-0.5)/(sqrt((x-0.5)^2+(y-0.5)^2)+1.0e-30)", "0.0"],
        fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align field B recon yes dtreset yes",
        timestep=ts_dtreset(nsteps)))

# 11. explicit parabolic mode: stable courant_parabolic and a too large one
CASES.append(base(
    name="11 parabolic C_par=0.1", tau=0.0,
    what="mode parabolic (alpha 0), pulse along x, courant_parabolic 0.1 (default), dtreset, "
         "t ~ 1.5 (25 steps)",
    fix="kappa_par 0.01 kappa_perp 0 mode parabolic align fixed 1 0 0 courant_parabolic 0.1 dtreset yes",
    computes=PULSE_ERR.format(k=0.01, model="mode parabolic"), print1=L1,
    timestep=ts_dtreset(25)))
CASES.append(base(
    name="11 parabolic C_par=2 (too large)", tau=0.0, expect_fail=True,
    what="as above with courant_parabolic 2 (20x): expected growth, 100 steps",
    fix="kappa_par 0.01 kappa_perp 0 mode parabolic align fixed 1 0 0 courant_parabolic 2 dtreset yes",
    timestep=ts_dtreset(100)))

# 12. (extra) hyperbolic courant too large: prototype-findings §2 (alpha C v_diss/v >~ 0.6 grows)
# With vdiss kappa (the default since issue 21) the Eq. 11 term (v = kappa/h = 0.16 here) no longer
# sets that limit: courant 0.8 is stable and bounded
CASES.append(base(
    name="12 hyperbolic C=0.8, vdiss min (too large)", tau=0.01, expect_fail=True,
    what="pulse along x, recon yes (alpha 1), vdiss min, courant 0.8: expected growth, 200 steps",
    u=PULSE + "+0.01*random(0.0,1.0,99)",
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes courant 0.8 dtreset yes vdiss min",
    timestep=ts_dtreset(200)))
CASES.append(base(
    name="12 hyperbolic C=0.8, vdiss kappa", tau=0.01,
    what="as above with the default vdiss kappa: stable and bounded, 200 steps",
    u=PULSE + "+0.01*random(0.0,1.0,99)",
    fix="kappa_par 0.01 kappa_perp 0 tau 0.01 align fixed 1 0 0 recon yes courant 0.8 dtreset yes",
    timestep=ts_dtreset(200)))


# ---------------------------------------------------------------- running and parsing

def kv(line):
    return {k: v for k, v in re.findall(r"(\w+)=(\S+)", line)}


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def run_case(lmp, c):
    os.makedirs(os.path.join(OUT, "inputs"), exist_ok=True)
    os.makedirs(os.path.join(OUT, "logs"), exist_ok=True)
    os.makedirs(DUMPS, exist_ok=True)
    slug = re.sub(r"[^A-Za-z0-9.]+", "_", c["name"]).strip("_")
    inp = os.path.join(OUT, "inputs", f"in.{slug}")
    with open(inp, "w") as f:
        f.write(make_input(c))
    t0 = time.time()
    status = "ok"
    try:
        p = subprocess.run([lmp, "-in", inp, "-log", "none", "-echo", "none"],
                           cwd=OUT, capture_output=True, text=True, timeout=TIMEOUT)
        text, rc = p.stdout + p.stderr, p.returncode
    except subprocess.TimeoutExpired as e:
        text = (e.stdout or b"").decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        rc, status = None, "timeout"
    wall = time.time() - t0
    with open(os.path.join(OUT, "logs", f"{slug}.log"), "w") as f:
        f.write(text)
    r = dict(case=c, wall=wall, rc=rc, log=os.path.join("logs", f"{slug}.log"))
    errors = [l for l in text.splitlines() if "ERROR" in l]
    boring = ("New thermo_style command", "No fixes with time integration")
    r["warnings"] = sorted({re.sub(r"\(src/.*?\)", "", l).strip()[:200] for l in text.splitlines()
                            if l.startswith("WARNING") and not any(b in l for b in boring)})
    if status == "timeout":
        r["status"] = f"timeout ({TIMEOUT} s)"
    elif rc is not None and rc < 0:
        r["status"] = f"crash (signal {-rc})"
    elif errors:
        r["status"] = "error"
    elif rc != 0:
        r["status"] = f"exit {rc}"
    else:
        r["status"] = "ok"
    r["error"] = errors[0].strip() if errors else ""
    c0 = c1 = None
    trace = []
    for l in text.splitlines():
        if l.startswith("CASE0"):
            c0 = kv(l)
        elif l.startswith("CASE1"):
            c1 = kv(l)
        elif l.startswith("TRACE"):
            f = l.split()
            if len(f) >= 7:
                trace.append([fnum(x) for x in f[1:7]])
    r["c0"], r["c1"], r["trace"] = c0, c1, np.array(trace) if trace else np.zeros((0, 6))
    return r


def read_dump(path):
    with open(path) as f:
        lines = f.readlines()
    i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    a = np.loadtxt(lines[i + 1:])
    return a[np.argsort(a[:, 0]), 1]


def evaluate(r, results):
    c = r["case"]
    out = dict(name=c["name"], wall=r["wall"], notes=[])
    c0, c1, tr = r["c0"], r["c1"], r["trace"]
    out["particles"] = int(fnum(c0["atoms"])) if c0 else None
    # a run stopped by an error stopped in the step after the last sampled one
    ev = c.get("every", 1)
    last = int(tr[-1, 0]) if len(tr) else 0
    out["steps"] = (f"{last + 1} (stopped)" if ev == 1 else f"{last + 1}-{last + ev} (stopped)")
    if c1:
        out["steps"] = str(int(fnum(c1["steps"])))
    out["dt"] = (np.nanmin(tr[:, 4]), np.nanmax(tr[:, 4])) if len(tr) else (float("nan"),) * 2
    tau = c.get("tau")
    out["dt_tau"] = out["dt"][1] / tau if tau else None
    finite_trace = bool(np.all(np.isfinite(tr[:, 1:4]))) if len(tr) else True
    # extrema over the run (every sampled step, and the end state)
    if c0:
        u0min, u0max, E0 = fnum(c0["umin"]), fnum(c0["umax"]), fnum(c0["E"])
        rng = u0max - u0min
        mins = list(tr[:, 1]) + ([fnum(c1["umin"])] if c1 else [])
        maxs = list(tr[:, 2]) + ([fnum(c1["umax"])] if c1 else [])
        Es = list(tr[:, 3]) + ([fnum(c1["E"])] if c1 else [])
        with np.errstate(invalid="ignore"):
            umin, umax = (np.min(mins), np.max(maxs)) if mins else (u0min, u0max)
            out["over"] = (umax - u0max) / rng if rng > 0 else float("nan")
            out["under"] = (u0min - umin) / rng if rng > 0 else float("nan")
            # a run stopped by the fix's u > 0 check reports the offending value
            m = re.search(r"needs u > 0 .* has u = (\S+)", r["error"])
            if m:
                umin = min(umin, fnum(m.group(1)))
            out["umin"] = umin
            out["Eerr"] = float(np.max(np.abs(np.array(Es) - E0)) / abs(E0)) if Es else float("nan")
        out["u0range"] = (u0min, u0max)
    else:
        out.update(over=float("nan"), under=float("nan"), umin=float("nan"), Eerr=float("nan"))
    # NaN / Inf outcome
    nonfinite_msg = "not finite" in r["error"]
    if r["status"].startswith("crash") or r["status"].startswith("timeout"):
        out["nan"] = r["status"].upper()
    elif nonfinite_msg:
        m = re.search(r"atom (\d+)", r["error"])
        out["nan"] = f"caught by fix (atom {m.group(1)})" if m else "caught by fix"
    elif r["status"] == "error":
        out["nan"] = "none (stopped)"
    elif not finite_trace or (c1 and not all(math.isfinite(fnum(c1[k])) for k in ("umin", "umax", "E"))):
        out["nan"] = "SILENT NaN/Inf"
    else:
        out["nan"] = "none"
    # extra checks
    checks = []   # (label, ok)
    if c1 and "L1" in c1:
        out["L1"] = fnum(c1["L1"])
    ref = c.get("compare")
    if ref and c.get("dump") and r["status"] == "ok":
        rr = results.get(ref)
        if rr and rr["raw"]["status"] == "ok":
            du = np.max(np.abs(read_dump(c["dump"]) - read_dump(rr["raw"]["case"]["dump"])))
            out["dmax_ref"] = du
            checks.append((f"max|u - u_parabolic-scheme| = {du:.2e} <= 1e-5", du <= 1e-5))
            l1r = rr.get("L1")
            if l1r is not None and "L1" in out:
                ok = out["L1"] <= 1.05 * l1r + 1e-6
                checks.append((f"L1 vs parabolic exact {out['L1']:.3e} <= 1.05 x reference "
                               f"{l1r:.3e}", ok))
    if "check_dt" in c and c0 and r["status"] == "ok":
        h = fnum(c0["hmin"])
        tau_ = c["tau"]
        kmax = fnum(c0["kmax"]) if c["check_dt"] == "kappa_var" else c["check_dt"]
        # the fix's rule (hypdiff_diffusion.h): the flux part is stable with the resolved wave
        # (C h/v) or the explicit parabolic step (C_par h^2/kappa), the larger; the explicit
        # dissipation needs C h/(alpha v_diss) (alpha = 1 with recon). C = 0.3, C_par = 0.4.
        flux = max(0.3 * h / math.sqrt(kmax / tau_), 0.4 * h * h / kmax)
        vd = fnum(c0["vmax"])
        expect = min(flux, 0.3 * h / vd) if vd > 0 else flux
        got = out["dt"][0]
        # h_min and the largest kappa need not sit on the same particle: expected <= chosen
        ok = expect * (1 - 1e-9) <= got <= 1.5 * expect
        checks.append((f"dt chosen {got:.3e} vs min(max(0.3 h/v, 0.4 h^2/kappa), 0.3 h/v_diss) = "
                       f"{expect:.3e} (kappa_max {kmax:.3g}): within [1, 1.5]x", ok))
    if c.get("amp_ref") and c0 and len(tr):
        import ref_kappa_decades
        bg, amp, tau_, kname = c["amp_ref"]
        T = float(tr[-1, 5])
        ref = ref_kappa_decades.max_amplitude(T, tau=tau_, kappa=getattr(ref_kappa_decades, kname))
        with np.errstate(invalid="ignore"):
            got = float(np.nanmax(np.abs(np.concatenate([tr[:, 1], tr[:, 2]]) - bg)) / amp)
        out["amp"] = (got, ref, T)
        checks.append((f"max|a| = {got:.3g} up to t = {T:.3g} vs exact (1D, 1000 cells) {ref:.3g}: "
                       f"<= 2x exact", got <= 2.0 * ref))
    if c0 and fnum(c0.get("fallback", "0")) > 0:
        out["notes"].append(f"{int(fnum(c0['fallback']))} particles use the LESPH fallback C = I")
    if c0 and "condmax" in c0:
        out["notes"].append(f"largest LESPH cond(C^-1) at t = 0: {c0['condmax']}")
    if "sep12" in (c0 or {}):
        out["notes"].append(f"separation of pair 1-2: {c0['sep12']}")
    # verdict
    m = re.search(r"atom (\d+) needs u > 0 .* has u = (\S+)", r["error"])
    short_err = (f"stopped by the fix's u > 0 check (atom {m.group(1)}, u = {fnum(m.group(2)):.3g})"
                 if m else r["error"] or r["status"])
    if c["expect_fail"]:
        detected = out["nan"].startswith("caught") or (r["status"] == "error") or \
            max(out["over"], out["under"]) > FAIL_GROWTH or out["umin"] <= 0 or out["nan"] != "none"
        crash = out["nan"].startswith(("TIMEOUT", "CRASH", "SILENT"))
        out["pass"] = detected and not crash
        how = ("non-finite u caught by the fix" if out["nan"].startswith("caught") else
               short_err if r["status"] == "error" else
               f"growth: new max {out['over']:.3g}, new min {out['under']:.3g} of the range")
        out["verdict"] = ("PASS (expected failure detected: " + how + ")") if out["pass"] else \
            ("FAIL (expected failure NOT detected)" if not crash else f"FAIL ({out['nan']})")
    else:
        fails = []
        if r["status"] != "ok":
            fails.append(f"run {short_err}")
        if out["nan"] not in ("none", "none (stopped)"):
            fails.append(f"NaN/Inf: {out['nan']}")
        if c["positive"] and not (out["umin"] > 0):
            fails.append(f"min u = {out['umin']:.3g} <= 0")
        tol = c["ext_tol"]
        if tol is not None and not (max(out["over"], out["under"]) <= tol):
            fails.append(f"new extrema {max(out['over'], out['under']):.2e} > {tol:g}")
        if c["e_tol"] is not None and not (out["Eerr"] <= c["e_tol"]):
            fails.append(f"energy error {out['Eerr']:.2e} > {c['e_tol']:g}")
        for label, ok in checks:
            if not ok:
                fails.append("check failed: " + label)
        out["pass"] = not fails
        out["verdict"] = "PASS" if not fails else "FAIL (" + "; ".join(fails) + ")"
    out["checks"] = checks
    out["raw"] = r
    return out


def fmt(x, f="{:.2e}"):
    if x is None:
        return "-"
    if isinstance(x, float) and math.isnan(x):
        return "n/a"
    return f.format(x)


def table(res):
    hdr = ("| case | particles | steps | dt (min..max) | dt/tau | NaN/Inf | min u > 0 | new max | "
           "new min | \\|E-E0\\|/E0 | L1 | wall (s) | verdict |")
    lines = [hdr, "|" + "---|" * 13]
    for o in res:
        dt = o["dt"]
        dts = fmt(dt[0], "{:.3g}") if dt[0] == dt[1] or not math.isfinite(dt[0]) else \
            f"{dt[0]:.3g}..{dt[1]:.3g}"
        minu = fmt(o["umin"], "{:.3g}")
        pos = ("yes" if o["umin"] > 0 else "NO") + f" ({minu})" if math.isfinite(o["umin"]) else "n/a"
        lines.append("| " + " | ".join([
            o["name"], str(o["particles"] or "-"), o["steps"], dts,
            fmt(o["dt_tau"], "{:.2g}"), o["nan"], pos, fmt(o["over"]), fmt(o["under"]),
            fmt(o["Eerr"]), fmt(o.get("L1"), "{:.3e}"), f"{o['wall']:.1f}", o["verdict"]]) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    ap.add_argument("--only", default="", help="comma-separated case-name prefixes")
    ap.add_argument("--skip-long", action="store_true", help="leave out the 1e5-step run (ctest)")
    ap.add_argument("--timeout", type=float, default=TIMEOUT,
                    help="seconds per case before it counts as a hang (240; more on a loaded machine)")
    a = ap.parse_args()
    set_timeout(a.timeout)
    lmp = os.path.abspath(a.lmp)
    os.makedirs(OUT, exist_ok=True)
    cases = CASES
    if a.only:
        pre = [p for p in a.only.split(",") if p]
        cases = [c for c in CASES if any(c["name"].startswith(p) for p in pre)]
        # a compared case needs its reference
        names = {c["name"] for c in cases}
        for c in list(cases):
            if c.get("compare") and c["compare"] not in names:
                cases.append(next(x for x in CASES if x["name"] == c["compare"]))
                names.add(c["compare"])
        # references first
        refs = {x.get("compare") for x in cases}
        cases.sort(key=lambda c: 0 if c["name"] in refs else 1)
    else:
        cases = sorted(CASES, key=lambda c: 0 if c["name"] == "1 parabolic ref" else 1)
    if a.skip_long:
        cases = [c for c in cases if not c.get("long")]
    t_all = time.time()
    results = {}
    for c in cases:
        r = run_case(lmp, c)
        o = evaluate(r, results)
        results[c["name"]] = o
        print(f"[{o['wall']:6.1f} s] {c['name']}: {o['verdict']}", flush=True)
    total = time.time() - t_all
    order = [results[c["name"]] for c in CASES if c["name"] in results]
    md = report(order, total)
    with open(os.path.join(OUT, "results.md"), "w") as f:
        f.write(md)
    print()
    print(table(order))
    print(f"\ntotal wall time {total:.0f} s; {sum(o['pass'] for o in order)}/{len(order)} PASS; "
          f"written {os.path.relpath(os.path.join(OUT, 'results.md'), ROOT)}")
    return 0 if all(o["pass"] for o in order) else 1


def report(order, total):
    s = ["# SPH-HYPDIFF diffusion stability suite (tests.md §6)", "",
         f"Generated by `bash tools/stability/run.sh` with `build/lmp`; total wall time {total:.0f} s "
         "(one lmp process at a time).", "",
         "## Criteria", "",
         "- **NaN/Inf**: none may appear. The fix stops with an error naming the atom when u becomes "
         "non-finite (\"caught by fix\"); a NaN/Inf reaching the output unnoticed is a bug "
         "(\"SILENT\").",
         "- **min u > 0**: the smallest u over all sampled steps must stay positive.",
         f"- **new max / new min**: (max_t max u - max u0) / (max u0 - min u0) and "
         "(min u0 - min_t min u) / range, over every sampled step (every step, every 10th in the "
         f"long run) and the end state; step 0 is a sample, so 0 means no new extremum. Tolerance {EXT_TOL:g} of the initial range for pure "
         f"diffusion of smooth data; {EXT_TOL_ROUGH:g} where the initial data or b-hat is "
         "discontinuous at the grid scale (temperature steps, random b-hat), since the hyperbolic "
         "scheme has small transient over/undershoots (prototype-findings §6). Not a criterion in "
         "the wave regime (t < tau; rows marked 'reported only'): the telegraph equation has no "
         "maximum principle there (multi-dimensional waves, and waves entering slower regions grow; "
         "see 4w).",
         f"- **|E-E0|/E0**: largest relative change of E = sum m u (f_diff[2], Kahan-summed) over "
         f"the sampled steps; must be <= {E_TOL:g} (the pair terms are antisymmetric, so the "
         "scheme is conservative in every case here). 0 means E did not change in its 17th "
         "significant digit.",
         "- **L1** (where given): particle-averaged |u - exact| at the end (compute hypdiff/error; "
         "the parabolic solution in 1 and 11, the telegraph one in 3).",
         "- **Extra checks** (listed per case below): 1, the stiff runs must match the explicit "
         "parabolic scheme with the same dissipation (alpha 1, same dt) to max|u - u_ref| <= 1e-5 "
         "(the O(tau/dt) lag of the semi-implicit flux; the amplitude is 1), and their L1 against "
         "the parabolic solution must be <= 1.05 x the reference's; 4, the step chosen by dtreset "
         "must be within [1, 1.5] x min(max(0.3 h_min/sqrt(kappa_max/tau), 0.4 h_min^2/kappa_max), "
         "0.3 h_min/v_diss,max) (the fix's rule); 4w, the "
         "largest |a| (u = u_bg + 0.5 sin sin a) must stay <= 2 x that of the exact 1D reduction "
         "(ref_kappa_decades.py, 1000 cells).",
         "- **dt**: the step used (fixed, the fix's limit at t = 0, or dtreset yes: the limit "
         "every step); dt/tau uses the largest dt.",
         f"- **Expected failures** (vdiss signal in the stiff limit, steps above the stable limit) "
         "PASS when the failure is detected: a non-finite u caught by the fix, a run error, u <= 0, "
         f"or new extrema > {FAIL_GROWTH:g} of the range. A crash, hang or silent NaN is a FAIL.",
         "", "## Results", "", table(order), "", "## Per case", ""]
    for o in order:
        c = o["case"] if "case" in o else o["raw"]["case"]
        s.append(f"- **{o['name']}** ({c['group']}): {c['what']}.")
        s.append(f"  `fix diff all hypdiff/diffusion {c['fix']}`; input `out/inputs/`, log `out/"
                 f"{o['raw']['log']}`.")
        if "u0range" in o:
            s.append(f"  Initial u in [{o['u0range'][0]:.6g}, {o['u0range'][1]:.6g}]; "
                     f"new max {fmt(o['over'])}, new min {fmt(o['under'])} (tolerance "
                     f"{'expected failure: detected above ' + format(FAIL_GROWTH, 'g') if c['expect_fail'] else 'reported only' if c['ext_tol'] is None else format(c['ext_tol'], 'g')}).")
        for label, ok in o["checks"]:
            s.append(f"  Check: {label}: {'ok' if ok else 'FAILED'}.")
        for n in o["notes"]:
            s.append(f"  Note: {n}.")
        if o["raw"]["error"]:
            s.append(f"  LAMMPS: `{o['raw']['error']}`")
        for w in o["raw"]["warnings"]:
            s.append(f"  Warning: `{w}`")
        s.append(f"  Verdict: {o['verdict']}.")
    return "\n".join(s) + "\n"


if __name__ == "__main__":
    sys.exit(main())
