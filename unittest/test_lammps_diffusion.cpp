// Tests of fix hypdiff/diffusion and compute hypdiff/error inside a LAMMPS instance (one rank;
// rank-count agreement and restart are in test_mpi_restart.sh): energy conservation to
// round-off, field alignment (perpendicular slab), the tau -> 0 limit, and bad inputs.
#include "atom.h"
#include "lmp_fixture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

// The 10^3 test glass (spacing 1), static, with a field d2_B and one diffusion channel.
void diffusion_scene(Lmp &l, const std::string &gradient, const std::string &uinit,
                     const std::string &bx, const std::string &by, const std::string &bz,
                     const std::string &fix_args, const std::vector<std::string> &after_read = {})
{
  read_glass(l);
  l.cmds(after_read);
  l.cmds({"neighbor 0.0 bin", "fix fl all hypdiff/fluid static yes",
          "fix Bf all property/atom d2_B 3 ghost yes",
          "pair_style hypdiff kernel wendland/c4 neighbors 64 gradient " + gradient, "pair_coeff * *",
          "variable u0 atom " + uinit, "set group all d_u v_u0", "variable bx atom " + bx,
          "variable by atom " + by, "variable bz atom " + bz, "set group all d2_B[1] v_bx",
          "set group all d2_B[2] v_by", "set group all d2_B[3] v_bz",
          "fix diff all hypdiff/diffusion " + fix_args, "run 0 post no"});
}

std::vector<double> field_u(Lmp &l)
{
  // by atom id (map array), so that runs can be compared atom by atom
  std::vector<double> out(l.lmp->atom->natoms);
  int flag, cols;
  const int iu = l.lmp->atom->find_custom("u", flag, cols);
  for (int i = 0; i < l.lmp->atom->nlocal; ++i) out[l.lmp->atom->tag[i] - 1] = l.lmp->atom->dvector[iu][i];
  return out;
}

double max_abs_diff(const std::vector<double> &a, const std::vector<double> &b)
{
  double m = 0.0;
  for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}

const std::string UINIT_SMOOTH = "1.0+0.5*sin(2*PI*x/10)+0.3*cos(2*PI*y/10)*sin(2*PI*z/10)+(x>5)";
const std::string RANDOM_B[3] = {"normal(0,1,11)", "normal(0,1,12)", "normal(0,1,13)"};

}    // namespace

// ---------------------------------------------------------------------------------------------
// Energy sum_i m_i u_i is conserved to round-off (Eqs 6 and 11 are antisymmetric pair terms)
// ---------------------------------------------------------------------------------------------

struct ConservationCase {
  const char *name, *gradient, *mode_args;
};
class Conservation : public ::testing::TestWithParam<ConservationCase> {};

TEST_P(Conservation, SumOfMassTimesUToRoundOff)
{
  const auto &c = GetParam();
  Lmp l;
  diffusion_scene(l, c.gradient, UINIT_SMOOTH, RANDOM_B[0], RANDOM_B[1], RANDOM_B[2],
                  std::string("kappa_par 1.0 kappa_perp 0.1 align field B ") + c.mode_args);
  const double e0 = l.eval("f_diff[2]");
  const std::vector<double> u0 = field_u(l);
  l.cmds({"timestep $(f_diff)", "run 50 post no"});
  const double e1 = l.eval("f_diff[2]");
  EXPECT_LT(std::fabs(e1 - e0) / e0, 2e-15 * 50) << c.name << ": E0 " << e0 << " E1 " << e1;
  // and the test is not trivial: u moved
  EXPECT_GT(max_abs_diff(field_u(l), u0), 1e-2) << c.name;
  EXPECT_EQ(l.eval("f_diff[8]"), 50.0);
}

INSTANTIATE_TEST_SUITE_P(
    Diffusion, Conservation,
    ::testing::Values(ConservationCase{"hyp_lesph_recon", "lesph", "tau 1.0 recon yes"},
                      ConservationCase{"hyp_sph_recon", "sph", "tau 1.0 recon yes"},
                      ConservationCase{"hyp_lesph_norecon", "lesph", "tau 1.0 recon no"},
                      ConservationCase{"hyp_sph_own_tensor", "sph", "tau 1.0 dtensor own volume rhoi"},
                      ConservationCase{"hyp_lesph_conjugate", "lesph", "tau 1.0 divergence conjugate diss_gradient lesph"},
                      ConservationCase{"hyp_lesph_diss_aligned", "lesph", "tau 1.0 recon yes diss_aligned yes"},
                      ConservationCase{"hyp_lesph_vdiss_kappa_extrema", "lesph", "tau 1.0 recon yes vdiss kappa diss_select extrema"},
                      ConservationCase{"par_lesph", "lesph", "mode parabolic courant_parabolic 0.05"},
                      ConservationCase{"par_sph_dissipation", "sph", "mode parabolic diss_alpha 0.5 recon yes"}),
    [](const auto &info) { return std::string(info.param.name); });

// pairs full | compact: two layouts of the pair list, the same numbers to the bit (static runs,
// and a moving gas where auto picks compact)
TEST(PairLayouts, FullAndCompactAgreeToTheBit)
{
  for (const char *extra : {" recon yes", " recon yes divergence conjugate diss_gradient lesph",
                            " recon yes diss_aligned yes"}) {
    std::vector<double> u[2];
    for (int c = 0; c < 2; ++c) {
      Lmp l;
      diffusion_scene(l, "lesph", UINIT_SMOOTH, "1", "0.3", "0",
                      std::string("kappa_par 0.5 tau 1.0 align field B pairs ") + (c ? "compact" : "full") + extra);
      l.cmds({"timestep $(f_diff)", "run 20 post no"});
      u[c] = field_u(l);
    }
    EXPECT_EQ(max_abs_diff(u[0], u[1]), 0.0) << extra;
  }
  // a moving gas: full and compact (the fix's own half list) to the bit; shared and auto (the
  // hydro's pairs, newton on, side j of a ghost pair reverse-communicated) the same sums in
  // another order: to round-off. The channel on a subgroup: the shared list has every atom.
  for (const char *grp : {"all", "lower"}) {
    std::vector<double> um[4];
    const char *layouts[] = {"full", "compact", "shared", "auto"};
    for (int c = 0; c < 4; ++c) {
      Lmp l;
      read_glass(l);
      l.cmds({"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes", "region lower block INF INF INF INF INF 6",
              "group lower region lower", "fix fl all hypdiff/fluid integrate yes",
              "pair_style hypdiff/hydro density mass neighbors 64 recon yes", "pair_coeff * *",
              "variable u0 atom 1.0+0.5*sin(2*PI*x/10)", "set group all d_u v_u0",
              "velocity all set 0.02 0.01 0", std::string("fix d ") + grp + " hypdiff/diffusion kappa_par 0.3 tau 0.5 align "
              "isotropic pairs " + layouts[c], "run 20 post no"});
      um[c] = field_u(l);
    }
    EXPECT_EQ(max_abs_diff(um[0], um[1]), 0.0) << grp;
    EXPECT_EQ(max_abs_diff(um[2], um[3]), 0.0) << grp;
    EXPECT_LT(max_abs_diff(um[0], um[2]), 1e-13) << grp;
    EXPECT_GT(max_abs_diff(um[0], um[2]), 0.0) << grp << ": the shared list is not in use";
  }
}

// ---------------------------------------------------------------------------------------------
// Field alignment: a step across the field barely moves; reconstruction cuts the leak
// ---------------------------------------------------------------------------------------------

namespace {
// L1 of u(t) - u(0) for a step u = 2 | 1 in x; field along x (par) or y (perp). As in the
// slab example (spacing 1/16, kappa = tau = 1, t = 1) the front runs at v = 1 spacing per unit
// time and D_num/kappa = alpha h/(2 v tau) = 0.025: kappa = tau = 25, t = 2.5 (fronts from the
// two steps of the periodic box do not meet).
const char *SLAB_ARGS = "kappa_par 25 tau 25 align field B ";
double slab_change(bool parallel, const std::string &gradient, const std::string &extra,
                   double *max_change = nullptr)
{
  Lmp l;
  diffusion_scene(l, gradient, "2.0-(x>5)", parallel ? "1" : "0", parallel ? "0" : "1", "0",
                  SLAB_ARGS + extra);
  const std::vector<double> u0 = field_u(l);
  l.cmds({"variable n equal ceil(2.5/f_diff)", "timestep $(2.5/v_n)", "run ${n} post no"});
  const std::vector<double> u1 = field_u(l);
  double s = 0.0;
  for (size_t k = 0; k < u0.size(); ++k) s += std::fabs(u1[k] - u0[k]);
  if (max_change) *max_change = max_abs_diff(u1, u0);
  return s / u0.size();
}
}    // namespace

TEST(Alignment, PerpendicularSlabKeepsItsStep)
{
  const double par = slab_change(true, "lesph", "recon yes");
  const double perp_recon = slab_change(false, "lesph", "recon yes");
  const double perp_norecon = slab_change(false, "lesph", "recon no");
  const double perp_aligned = slab_change(false, "lesph", "recon yes diss_aligned yes");
  double max_noalpha = 0.0;
  const double perp_noalpha = slab_change(false, "lesph", "diss_alpha 0", &max_noalpha);
  std::printf("slab change L1: par %.4g, perp: recon %.4g, no recon %.4g, diss_aligned %.4g, alpha 0 %.4g (max %.3g)\n",
              par, perp_recon, perp_norecon, perp_aligned, perp_noalpha, max_noalpha);
  // On this small box (two steps 5 spacings apart) the leak fills a large part of the volume, so
  // the figures are not the slab example's (examples regression test: perpendicular L1 0.016).
  // Measured: par 0.489; perp 0.152 (recon), 0.196 (no recon), 0.043 (alpha 0, max 0.38). The
  // leak is mostly the isotropic Eq. 11 dissipation, the rest glass noise of the step's
  // difference gradient (prototype-findings §3.1); reconstruction reduces it.
  EXPECT_GT(par, 2.5 * perp_recon);
  EXPECT_LT(perp_recon, 0.85 * perp_norecon);
  // diss_aligned yes: the Eq. 11 speed of the pair direction (0 across the field): measured 0.103
  // against 0.151 isotropic; what is left comes from oblique pairs and the flux operator itself
  EXPECT_LT(perp_aligned, 0.8 * perp_recon);
  EXPECT_LT(perp_noalpha, 0.35 * perp_recon);
  EXPECT_GT(par, 8.0 * perp_noalpha);
}

// Eq. 12 as Owens's ChaNGa has it (vdiss kappa, the default: v capped at kappa/h) and the stabilising term only
// where the pair's slopes disagree (diss_select extrema): the perpendicular leak of a small-kappa
// step in the wave regime (sqrt(kappa/tau) = 3 > c_s = 1.29, kappa/h = 0.04), which is all the
// isotropic Eq. 11 term's. The numerical diffusivity alpha v h/2 drops from ~0.8 (v = c_s) to
// alpha kappa/2 = 0.025.
TEST(Alignment, Eq12KappaCapAndExtremaSelectionCutTheLeak)
{
  auto leak = [](const std::string &extra) {
    Lmp l;
    diffusion_scene(l, "lesph", "2.0-(x>5)", "0", "1", "0",
                    "kappa_par 0.05 tau " + std::to_string(0.05 / 9.0) + " align field B recon yes " + extra);
    const std::vector<double> u0 = field_u(l);
    l.cmds({"variable n equal ceil(2.0/f_diff)", "timestep $(2.0/v_n)", "run ${n} post no"});
    const std::vector<double> u1 = field_u(l);
    double s = 0.0;
    for (size_t k = 0; k < u0.size(); ++k) s += std::fabs(u1[k] - u0[k]);
    return s / u0.size();
  };
  const double lmin = leak("vdiss min"), lkappa = leak(""), lext = leak("vdiss min diss_select extrema"),
               lboth = leak("vdiss kappa diss_select extrema"), lnone = leak("diss_alpha 0");
  std::printf("perpendicular leak L1: vdiss min %.4g, kappa %.4g, extrema %.4g, both %.4g, alpha 0 %.4g\n",
              lmin, lkappa, lext, lboth, lnone);
  EXPECT_LT(lkappa, 0.25 * lmin);
  EXPECT_LT(lext, lmin);
  EXPECT_LT(lboth, lkappa);
  EXPECT_GE(lboth, lnone * 0.999);    // what is left is the flux operator's own leak (glass noise)
}

// ---------------------------------------------------------------------------------------------
// tau -> 0 reproduces the explicit parabolic scheme (Eqs 15-16 at dt/tau = 1e8)
// ---------------------------------------------------------------------------------------------

TEST(ParabolicLimit, TinyTauMatchesTheParabolicBaseline)
{
  const std::string u = "1.0+exp(-((x-5)^2+(y-5)^2+(z-5)^2)/4.5)";
  Lmp par, hyp;
  diffusion_scene(par, "lesph", u, "1", "0", "0", "kappa_par 1.0 mode parabolic align field B");
  diffusion_scene(hyp, "lesph", u, "1", "0", "0", "kappa_par 1.0 tau 1e-9 diss_alpha 0 align field B");
  const double dt = par.eval("f_diff");
  for (Lmp *l : {&par, &hyp}) l->cmds({"timestep " + std::to_string(dt), "run 40 post no"});
  const std::vector<double> up = field_u(par), uh = field_u(hyp), u0 = [&] {
    Lmp l0;
    diffusion_scene(l0, "lesph", u, "1", "0", "0", "kappa_par 1.0 mode parabolic align field B");
    return field_u(l0);
  }();
  EXPECT_GT(max_abs_diff(up, u0), 1e-2);       // it diffused
  EXPECT_LT(max_abs_diff(up, uh), 1e-6);       // relaxation error O(tau/dt) = 1e-8 per step
}

// ---------------------------------------------------------------------------------------------
// per-atom parameters from atom-style variables
// ---------------------------------------------------------------------------------------------

TEST(Parameters, AtomStyleKappaAndSpeedEqualConstantsWhenUniform)
{
  Lmp a, b;
  diffusion_scene(a, "lesph", UINIT_SMOOTH, "1", "0", "0", "kappa_par 0.5 tau 2.0 align field B");
  b.cmds({"variable kap atom 0.25+0.25", "variable spd atom sqrt(0.25)"});    // tau = 0.5/0.5^2
  diffusion_scene(b, "lesph", UINIT_SMOOTH, "1", "0", "0", "kappa_par v_kap speed v_spd align field B");
  EXPECT_DOUBLE_EQ(a.eval("f_diff"), b.eval("f_diff"));
  for (Lmp *l : {&a, &b}) l->cmds({"timestep 0.2", "run 20 post no"});
  EXPECT_LT(max_abs_diff(field_u(a), field_u(b)), 1e-13);
  EXPECT_GT(max_abs_diff(field_u(a), [&] {
              Lmp c;
              diffusion_scene(c, "lesph", UINIT_SMOOTH, "1", "0", "0", "kappa_par 0.5 tau 2.0 align field B");
              return field_u(c);
            }()),
            1e-3);
}

// speed sound f: v_i = f c_s,i from the gas's u, re-evaluated as u diffuses; the same as an
// atom-style speed variable f sqrt(gamma (gamma-1) d_u) evaluated every step
TEST(Parameters, SpeedSoundIsTheGasSoundSpeedAsUChanges)
{
  Lmp a, b, c;
  diffusion_scene(a, "lesph", UINIT_SMOOTH, "1", "0", "0",
                  "kappa_par 0.5 speed sound 0.7 gamma 1.6666666666666667 align field B");
  b.cmd("variable spd atom 0.7*sqrt(1.6666666666666667*(1.6666666666666667-1)*d_u)");
  diffusion_scene(b, "lesph", UINIT_SMOOTH, "1", "0", "0",
                  "kappa_par 0.5 speed v_spd every 1 gamma 1.6666666666666667 align field B");
  EXPECT_NEAR(a.eval("f_diff"), b.eval("f_diff"), 1e-14 * b.eval("f_diff"));
  for (Lmp *l : {&a, &b}) l->cmds({"timestep $(0.5*f_diff)", "run 20 post no"});
  EXPECT_LT(max_abs_diff(field_u(a), field_u(b)), 1e-12);
  // and not the same as a speed frozen at its initial values (u does change by O(1) here)
  c.cmd("variable spd atom 0.7*sqrt(1.6666666666666667*(1.6666666666666667-1)*d_u)");
  diffusion_scene(c, "lesph", UINIT_SMOOTH, "1", "0", "0",
                  "kappa_par 0.5 speed v_spd every 1000 gamma 1.6666666666666667 align field B");
  c.cmds({"timestep $(0.5*f_diff)", "run 20 post no"});
  EXPECT_GT(max_abs_diff(field_u(a), field_u(c)), 1e-6);
  // the hyperbolic step limit follows the gas, not kappa: 100 x kappa, the same step (with vdiss
  // min, whose Eq. 11 speed is the gas's too; vdiss kappa caps it at kappa/h, so at the small kappa
  // the dissipation's own limit C h/(alpha v) is longer there)
  Lmp d;
  diffusion_scene(d, "lesph", UINIT_SMOOTH, "1", "0", "0",
                  "kappa_par 50 speed sound 0.7 gamma 1.6666666666666667 align field B vdiss min");
  Lmp e;
  diffusion_scene(e, "lesph", UINIT_SMOOTH, "1", "0", "0",
                  "kappa_par 0.5 speed sound 0.7 gamma 1.6666666666666667 align field B vdiss min");
  EXPECT_NEAR(d.eval("f_diff"), e.eval("f_diff"), 1e-12 * e.eval("f_diff"));
}

// sts rkl2: the parabolic baseline with RKL2 super-time-stepping. Against the explicit baseline
// at dt_expl/16 (first-order: its own error ~1.5e-4 here), at the same end time 24 dt_expl:
// RKL2 at 2 dt_expl (3 stages) is 3.8x more accurate than the explicit scheme at its limit
// dt_expl, at 4 dt_expl (4 stages) as accurate (measured max |du| 6.1e-4 and 2.1e-3 against
// 2.3e-3; at 8 dt_expl 1.4e-2: the error grows faster than dt^2 once the glass-scale modes have
// |lambda dt| >> 1, where RKL2 is stable but not accurate). sum m u is conserved to round-off and
// the step limit is (s^2 + s - 2)/4 explicit limits at s = sts_max.
TEST(SuperTimeStepping, RKL2AgainstTheExplicitBaseline)
{
  // a smooth field (a jump excites the stiffest modes, which RKL2 keeps stable but does not
  // damp like the exact solution: it is not L-stable)
  const std::string uinit = "1.0+0.5*sin(2*PI*x/10)+0.3*cos(2*PI*y/10)*sin(2*PI*z/10)";
  const std::string args = "kappa_par 0.5 mode parabolic align field B";
  auto run = [&](const std::string &extra, double mult, int steps, double *stages = nullptr,
                 double *econs = nullptr, double *limit = nullptr, double *dte_out = nullptr) {
    Lmp l;
    diffusion_scene(l, "lesph", uinit, "1", "0.3", "0", args + extra);
    const double lim = l.eval("f_diff");
    const double dte = extra.empty() ? lim : lim / ((10 * 10 + 10 - 2) / 4.0);
    const double e0 = l.eval("f_diff[2]");
    l.cmds({"timestep " + std::to_string(mult * dte), "run " + std::to_string(steps) + " post no"});
    if (stages) *stages = l.eval("f_diff[9]");
    if (econs) *econs = std::fabs(l.eval("f_diff[2]") - e0) / e0;
    if (limit) *limit = lim;
    if (dte_out) *dte_out = dte;
    return field_u(l);
  };
  double dte = 0.0, lim = 0.0, s2 = 0.0, s4 = 0.0, e4 = 1.0, dte_b = 0.0;
  const auto ref = run("", 1.0 / 16.0, 384, nullptr, nullptr, nullptr, &dte);
  const double err_expl = max_abs_diff(ref, run("", 1.0, 24));
  const double err2 = max_abs_diff(ref, run(" sts rkl2 sts_max 10", 2.0, 12, &s2));
  const double err4 = max_abs_diff(ref, run(" sts rkl2 sts_max 10", 4.0, 6, &s4, &e4, &lim, &dte_b));
  std::printf("max |u - u_ref|: explicit at dt_expl %.3e, RKL2 at 2 dt_expl %.3e (%g stages), at 4 dt_expl "
              "%.3e (%g stages)\n", err_expl, err2, s2, err4, s4);
  EXPECT_NEAR(dte_b, dte, 1e-12 * dte);
  EXPECT_NEAR(lim, dte * (10 * 10 + 10 - 2) / 4.0, 1e-12 * dte);
  EXPECT_EQ(s2, 3.0);    // (3^2 + 3 - 2)/4 = 2.5 >= 2
  EXPECT_EQ(s4, 4.0);    // (4^2 + 4 - 2)/4 = 4.5 >= 4 > (3^2 + 3 - 2)/4
  EXPECT_LT(e4, 1e-13);
  EXPECT_LT(err2, 0.4 * err_expl);
  EXPECT_LT(err4, 1.2 * err_expl);
  // within the explicit limit sts rkl2 takes one forward-Euler stage: the explicit run, to the bit
  double s_half = 0.0;
  const auto half_rkl2 = run(" sts rkl2 sts_max 10", 0.5, 8, &s_half);
  EXPECT_EQ(s_half, 1.0);
  EXPECT_EQ(max_abs_diff(half_rkl2, run("", 0.5, 8)), 0.0);
}

// a spatially varying kappa (Spitzer-like kappa(u) would be the same mechanism): the step limit
// follows the largest kappa
TEST(Parameters, VaryingKappaSetsTheStepLimit)
{
  Lmp a, b;
  a.cmd("variable kap atom 10^(-3+4*x/10)");
  diffusion_scene(a, "lesph", UINIT_SMOOTH, "1", "0", "0", "kappa_par v_kap tau 1.0 align field B");
  diffusion_scene(b, "lesph", UINIT_SMOOTH, "1", "0", "0", "kappa_par 10 tau 1.0 align field B");
  EXPECT_GT(a.eval("f_diff"), b.eval("f_diff"));
  EXPECT_LT(a.eval("f_diff"), 1.5 * b.eval("f_diff"));
  const double e0 = a.eval("f_diff[2]");
  a.cmds({"timestep $(f_diff)", "run 30 post no"});
  EXPECT_LT(std::fabs(a.eval("f_diff[2]") - e0) / e0, 1e-13);
}

// issue 23: dtensor harmonic with conductivities near 1e160 stopped with a NaN (the harmonic mean's
// products overflow) where dtensor own ran. The parabolic equation is scale-free: kappa x s over
// a step dt/s is the same run, to round-off (s = 1e160), with either tensor rule.
TEST(Parameters, HugeFiniteKappaIsTheScaledRun)
{
  for (const char *rule : {"harmonic", "own"}) {
    struct Result {
      std::vector<double> u0, u;
      double limit;
    };
    auto run = [&](const std::string &scale, double dt) {
      Lmp l;
      l.cmd("variable kap atom " + scale + "*(1.0+0.5*sin(2*PI*x/10))");
      diffusion_scene(l, "lesph", UINIT_SMOOTH, "1", "0.3", "0",
                      std::string("kappa_par v_kap mode parabolic align field B dtensor ") + rule);
      Result r;
      r.limit = l.eval("f_diff");
      r.u0 = field_u(l);
      char ts[64];
      std::snprintf(ts, sizeof ts, "timestep %.17g", dt > 0.0 ? dt : 0.5 * r.limit);
      l.cmds({ts, "run 10 post no"});
      r.u = field_u(l);
      return r;
    };
    const Result ref = run("1.0", 0.0);
    const Result big = run("1e160", 0.5 * ref.limit * 1e-160);
    EXPECT_NEAR(big.limit, ref.limit * 1e-160, 1e-12 * ref.limit * 1e-160) << rule;
    EXPECT_LT(max_abs_diff(big.u, ref.u), 1e-12) << rule;
    EXPECT_GT(max_abs_diff(ref.u, ref.u0), 1e-2) << rule;    // and u did diffuse
  }
}

// issue 23: doc/fix_hypdiff_diffusion.rst said dtensor own (and pair) "stay bounded" in the
// wave regime with kappa over decades; own leaves the initial range there (tools/stability 4w:
// 0.18 / 0.26 of it above / below, 0.40 / 0.37 across a kappa jump of 1e10 where the exact
// amplitude stays 1), and pair grows without bound across such a jump on this glass. The doc
// now gives those numbers; this pins own's: across kappa 1e-3 | 1e7 at x = 5 (tau 1e-3, the
// wave regime on the fast side) u leaves [999.5, 1000.5] by 0.30 of the range in the first
// 100 steps (measured), then relaxes back inside it: bounded, but not by the initial range.
TEST(Parameters, DtensorOwnLeavesItsRangeAcrossAKappaJumpWaveThenRelaxes)
{
  Lmp l;
  l.cmd("variable kap atom 1.0e-3+(1.0e7-1.0e-3)*(x>=5)");
  diffusion_scene(l, "lesph", "1000.0+0.5*sin(2*PI*y/10)*sin(2*PI*z/10)", "1", "0", "0",
                  "kappa_par v_kap tau 1e-3 align isotropic recon yes dtensor own dtreset yes");
  l.cmds({"variable uu atom d_u", "compute umax all reduce max v_uu", "compute umin all reduce min v_uu"});
  const auto excursion = [&] { return std::max(l.eval("c_umax") - 1000.5, 999.5 - l.eval("c_umin")); };
  double early = 0.0;
  for (int chunk = 0; chunk < 20; ++chunk) {
    l.cmd("run 10 post no");
    early = std::max(early, excursion());
  }
  l.cmd("run 600 post no");
  const double late = excursion();
  std::printf("dtensor own across a kappa jump 1e10, wave regime: excursion %.3e of the range in the first 200 "
              "steps, %.3e at step 800\n", early, late);
  EXPECT_GT(early, 0.1);    // it does leave the initial range
  EXPECT_LT(early, 0.5);    // by a bounded amount
  EXPECT_LT(late, 0.0);     // and is back inside it
}

// ---------------------------------------------------------------------------------------------
// several channels coexist; the exact-solution compute; step control
// ---------------------------------------------------------------------------------------------

TEST(Channels, SecondFieldDiffusesIndependentlyOfTheFirst)
{
  // channel 2 (a cosmic-ray-like d_ecr, isotropic) in a run that also diffuses u must evolve
  // exactly as in a run where it is the only channel
  const std::vector<std::string> ecr = {"fix E all property/atom d_ecr ghost yes",
                                        "variable e0 atom 1.0+(y>5)", "set group all d_ecr v_e0"};
  auto ecr_field = [](Lmp &l) {
    std::vector<double> out(l.lmp->atom->natoms);
    int flag, cols;
    const int k = l.lmp->atom->find_custom("ecr", flag, cols);
    for (int i = 0; i < l.lmp->atom->nlocal; ++i) out[l.lmp->atom->tag[i] - 1] = l.lmp->atom->dvector[k][i];
    return out;
  };
  Lmp both, alone;
  diffusion_scene(both, "lesph", UINIT_SMOOTH, "1", "0", "0", "kappa_par 1.0 tau 1.0 align field B", ecr);
  both.cmds({"fix diff2 all hypdiff/diffusion field ecr kappa_par 0.3 tau 0.5 align isotropic",
             "timestep 0.1", "run 20 post no"});
  diffusion_scene(alone, "lesph", UINIT_SMOOTH, "1", "0", "0",
                  "field ecr kappa_par 0.3 tau 0.5 align isotropic", ecr);
  alone.cmds({"timestep 0.1", "run 20 post no"});
  EXPECT_LT(max_abs_diff(ecr_field(both), ecr_field(alone)), 1e-14);
  EXPECT_GT(max_abs_diff(ecr_field(both), [&] {
              std::vector<double> e0(both.lmp->atom->natoms);
              for (int i = 0; i < both.lmp->atom->nlocal; ++i)
                e0[both.lmp->atom->tag[i] - 1] = 1.0 + (both.lmp->atom->x[i][1] > 5 ? 1.0 : 0.0);
              return e0;
            }()),
            1e-2);
  // each channel has its own flux array
  int flag, cols;
  EXPECT_GE(both.lmp->atom->find_custom("flux_u", flag, cols), 0);
  EXPECT_GE(both.lmp->atom->find_custom("flux_ecr", flag, cols), 0);
}

TEST(ExactCompute, PulseSetToTheExactSolutionHasZeroError)
{
  // u set to the parabolic pulse at t = 0.5 (kappa 0.2, sigma0 0.7: images in the 10-box are
  // below ~1e-8 there and the compute, which sums them, must agree with the formula to that);
  // with t0 = -0.5 the compute evaluates the same solution at the same time
  Lmp l;
  read_glass(l);
  l.cmds({"neighbor 0.0 bin", "fix fl all hypdiff/fluid static yes", "pair_style hypdiff neighbors 64",
          "pair_coeff * *", "variable s2 equal 0.49+2*0.2*0.5",
          // (LAMMPS: unary minus binds tighter than ^, so -(x-5)^2 would be +(x-5)^2)
          "variable u0 atom 1.0+2.0*0.7/sqrt(v_s2)*exp(-((x-5)^2)/(2*v_s2))*exp(-((y-5)^2+(z-5)^2)/0.98)",
          "set group all d_u v_u0",
          "compute e all hypdiff/error u pulse kappa_par 0.2 mode parabolic sigma0 0.7 u0 1.0 A 2.0 "
          "center 5 5 5 t0 -0.5",
          "compute f all hypdiff/error u pulse kappa_par 0.2 mode parabolic sigma0 0.7 u0 1.0 A 2.0 "
          "center 5 5 5",
          "thermo_style custom step c_e[1] c_f[1]", "run 0 post no"});
  EXPECT_LT(l.eval("c_e[3]"), 1e-8);    // measured 2.4e-9 (the x images)
  EXPECT_NEAR(l.eval("c_e[4]"), 1000.0, 0.0);
  EXPECT_NEAR(l.eval("c_e[5]"), 0.5, 1e-15);
  EXPECT_GT(l.eval("c_f[1]"), 1e-3);    // the same field against t = 0 is clearly off
}

TEST(StepControl, DtresetTakesTheSmallestLimitOfAllChannels)
{
  // the channel with dtreset yes is defined first, the faster one second: the step must still
  // be the smaller limit from the first step on
  Lmp l;
  diffusion_scene(l, "lesph", UINIT_SMOOTH, "1", "0", "0",
                  "kappa_par 1.0 tau 1.0 align field B dtreset yes",
                  {"fix E all property/atom d_ecr ghost yes"});
  l.cmds({"set group all d_ecr 1.0", "fix diff2 all hypdiff/diffusion field ecr kappa_par 16 tau 1 align isotropic",
          "timestep 100.0", "run 1 post no"});
  const double lim1 = l.eval("f_diff"), lim2 = l.eval("f_diff2");
  EXPECT_LT(lim2, lim1);
  EXPECT_DOUBLE_EQ(l.eval("dt"), lim2);
  EXPECT_NEAR(l.eval("time"), lim2, 1e-14);    // the first step already used it
}

TEST(StepControl, ValuesBeforeTheFirstRunAreZeroNotACrash)
{
  Lmp l;
  read_glass(l);
  l.cmds({"neighbor 0.0 bin", "fix fl all hypdiff/fluid static yes", "pair_style hypdiff neighbors 64",
          "pair_coeff * *", "set group all d_u 1.0",
          "fix diff all hypdiff/diffusion kappa_par 1 tau 1 align isotropic"});
  for (int k = 1; k <= 8; ++k) EXPECT_EQ(l.eval("f_diff[" + std::to_string(k) + "]"), 0.0);
  EXPECT_EQ(l.eval("f_diff"), 0.0);
}

TEST(Parameters, SpeedWithZeroKappaMeansNoDiffusionThere)
{
  // kappa = 1 for x < 3, 0 elsewhere, speed 1 (tau = kappa/v^2: 0 where kappa = 0), u with a
  // jump in y everywhere. A kappa = 0 atom gets no flux of its own (the harmonic conductance and
  // the Eq. 12 speed are 0 there) and changes only through a pair with a conducting neighbour:
  // the atoms farther than the largest support from every kappa > 0 atom keep u to the bit,
  // while the conducting half diffuses. (Before issue 23 the test checked only that u changed
  // somewhere: it would have passed had the kappa = 0 atoms diffused.)
  Lmp l;
  l.cmd("variable kap atom 1.0*(x<3)");
  diffusion_scene(l, "lesph", "1.0+(y>5)", "1", "0", "0", "kappa_par v_kap speed 1.0 align isotropic");
  const std::vector<double> u0 = field_u(l);
  l.cmds({"timestep $(f_diff)", "run 10 post no"});
  const std::vector<double> u1 = field_u(l);
  auto *atom = l.lmp->atom;
  int flag, cols;
  const double *h = atom->dvector[atom->find_custom("h", flag, cols)];
  double hmax = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) hmax = std::max(hmax, h[i]);
  const double H = 2.0 * hmax;    // the largest support; pairs reach max(H_i, H_j)
  int far = 0;
  double far_du = 0.0, hot_du = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    const double x = atom->x[i][0], du = std::fabs(u1[atom->tag[i] - 1] - u0[atom->tag[i] - 1]);
    if (x < 3.0) hot_du = std::max(hot_du, du);
    else if (x > 3.0 + H && x < 10.0 - H) {    // periodic: the conducting slab is also at x < 0
      ++far;
      far_du = std::max(far_du, du);
    }
  }
  std::printf("kappa = 0 beyond one support (%d atoms): max |du| = %g; conducting slab: %g\n", far, far_du, hot_du);
  EXPECT_GT(far, 50);
  EXPECT_EQ(far_du, 0.0);
  EXPECT_GT(hot_du, 1e-2);
}

// ---------------------------------------------------------------------------------------------
// bad inputs and invalid states give clear errors
// ---------------------------------------------------------------------------------------------

struct BadDiffusion {
  const char *name;
  std::vector<std::string> commands;
  const char *expect;
};
class DiffusionBadInputs : public ::testing::TestWithParam<BadDiffusion> {};

TEST_P(DiffusionBadInputs, GiveAClearError)
{
  const auto &b = GetParam();
  const std::vector<std::string> setup = {
      "units lj", "atom_style atomic", "atom_modify map array", "boundary p p p", "read_data " + GLASS,
      "neighbor 0.0 bin", "fix fl all hypdiff/fluid static yes", "set group all d_u 1.0",
      "pair_style hypdiff neighbors 64", "pair_coeff * *"};
  const std::string msg = error_of(setup, b.commands);
  EXPECT_NE(msg.find(b.expect), std::string::npos) << b.name << ": got '" << msg << "'";
}

INSTANTIATE_TEST_SUITE_P(
    Diffusion, DiffusionBadInputs,
    ::testing::Values(
        BadDiffusion{"negative_kappa", {"fix d all hypdiff/diffusion kappa_par -1 tau 1 align isotropic"},
                     "kappa_par must be >= 0"},
        BadDiffusion{"negative_tau", {"fix d all hypdiff/diffusion kappa_par 1 tau -1 align isotropic"},
                     "tau must be > 0"},
        BadDiffusion{"zero_speed", {"fix d all hypdiff/diffusion kappa_par 1 speed 0 align isotropic"},
                     "speed must be > 0"},
        BadDiffusion{"speed_sound_no_factor", {"fix d all hypdiff/diffusion kappa_par 1 speed sound"},
                     "speed sound"},
        BadDiffusion{"speed_sound_zero", {"fix d all hypdiff/diffusion kappa_par 1 speed sound 0 align isotropic"},
                     "speed sound must be > 0, got 0"},
        BadDiffusion{"speed_sound_cold", {"set group all d_u 0.0",
                                          "fix d all hypdiff/diffusion kappa_par 1 speed sound 1 align isotropic",
                                          "run 0 post no"},
                     "needs u > 0 for speed sound"},
        BadDiffusion{"bad_pairs", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic pairs half"},
                     "auto, full, compact, shared"},
        BadDiffusion{"pairs_shared_no_hydro", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic pairs shared",
                                               "run 0 post no"},
                     "pairs shared: pair_style hypdiff has no force pass"},
        BadDiffusion{"bad_pair_density", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic pair_density mean"},
                     "harmonic, own"},
        BadDiffusion{"bad_dtensor", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic dtensor series"},
                     "dtensor: unknown value 'series' (allowed: harmonic, mean, own)"},
        BadDiffusion{"sts_hyperbolic", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 sts rkl2 align isotropic"},
                     "sts rkl2 needs mode parabolic"},
        BadDiffusion{"sts_unknown", {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic sts rk4 align isotropic"},
                     "none, rkl2"},
        BadDiffusion{"sts_max_one", {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic sts rkl2 sts_max 1 align isotropic"},
                     "sts_max must be an integer in [2, 10000], got 1"},
        BadDiffusion{"sts_too_many_stages",
                     {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic sts rkl2 sts_max 2 align isotropic",
                      "run 0 post no", "timestep 1000", "run 1 post no"},
                     "more than sts_max"},
        // issue 23: far beyond the explicit limit the stage count overflowed an int and the run hung
        BadDiffusion{"sts_far_beyond_the_limit",
                     {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic sts rkl2 sts_max 40 align isotropic",
                      "run 0 post no", "timestep 1e30", "run 1 post no"},
                     "stages, more than sts_max 40"},
        BadDiffusion{"missing_kappa", {"fix d all hypdiff/diffusion tau 1 align isotropic"},
                     "kappa_par is required"},
        BadDiffusion{"tau_and_speed", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 speed 1"},
                     "exactly one of tau or speed"},
        BadDiffusion{"no_tau", {"fix d all hypdiff/diffusion kappa_par 1"}, "exactly one of tau or speed"},
        BadDiffusion{"parabolic_with_tau", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 mode parabolic"},
                     "mode parabolic takes no tau"},
        BadDiffusion{"unknown_mode", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 mode elliptic"},
                     "mode: unknown value 'elliptic' (allowed: hyperbolic, parabolic)"},
        BadDiffusion{"unknown_align", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 align sideways"},
                     "align: unknown value 'sideways' (allowed: field, fixed, isotropic)"},
        BadDiffusion{"zero_fixed_dir", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 align fixed 0 0 0"},
                     "direction must be non-zero"},
        BadDiffusion{"unknown_bzero", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 bzero maybe"},
                     "bzero: unknown value 'maybe' (allowed: none, isotropic)"},
        BadDiffusion{"unknown_vdiss", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 vdiss fast"},
                     "vdiss: unknown value 'fast' (allowed: min, sound, signal, kappa)"},
        BadDiffusion{"extrema_without_recon", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 recon no diss_select extrema"},
                     "diss_select extrema needs recon yes"},
        BadDiffusion{"unknown_diss_select", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 diss_select some"},
                     "diss_select: unknown value 'some' (allowed: all, extrema)"},
        BadDiffusion{"unknown_diss_aligned", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 diss_aligned maybe"},
                     "Expected boolean parameter instead of 'maybe'"},
        BadDiffusion{"parabolic_signal_speed",
                     {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic vdiss signal diss_alpha 1"},
                     "vdiss signal needs mode hyperbolic"},
        BadDiffusion{"unknown_divergence", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 divergence mean"},
                     "divergence: unknown value 'mean' (allowed: sum, conjugate)"},
        BadDiffusion{"unknown_diss_gradient", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 diss_gradient c"},
                     "diss_gradient: unknown value 'c' (allowed: sph, lesph)"},
        BadDiffusion{"negative_alpha", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 diss_alpha -1"}, "diss_alpha must be >= 0"},
        BadDiffusion{"negative_beta", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 diss_beta -1"}, "diss_beta must be >= 0"},
        BadDiffusion{"negative_bmin", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 bmin -1"}, "bmin must be >= 0"},
        BadDiffusion{"gamma_one", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 gamma 1"}, "gamma must be > 1"},
        BadDiffusion{"zero_epsilon", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 epsilon 0"}, "epsilon must be > 0"},
        BadDiffusion{"zero_courant", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 courant 0"}, "courant must be > 0"},
        BadDiffusion{"zero_courant_par", {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic courant_parabolic 0"},
                     "courant_parabolic must be > 0"},
        BadDiffusion{"zero_every", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 every 0"}, "every must be an integer in [1, 2147483647], got 0"},
        BadDiffusion{"error_ring_radii", {"compute e all hypdiff/error u ring kappa_par 1 tau 1 r1 0.8 r2 0.7"},
                     "ring needs 0 <= r1 < r2"},
        BadDiffusion{"error_pulse_sigma", {"compute e all hypdiff/error u pulse kappa_par 1 tau 1 sigma0 0"},
                     "pulse needs sigma0 > 0"},
        BadDiffusion{"unknown_keyword", {"fix d all hypdiff/diffusion kappa_par 1 tau 1 flux yes"},
                     "Unknown fix hypdiff/diffusion keyword 'flux' (allowed: field, kappa_par"},
        BadDiffusion{"iso_with_kperp",
                     {"fix d all hypdiff/diffusion kappa_par 1 kappa_perp 1 tau 1 align isotropic"},
                     "kappa_perp is not used"},
        BadDiffusion{"missing_bfield",
                     {"fix d all hypdiff/diffusion kappa_par 1 tau 1 align field B", "run 0"},
                     "d2_B is not a per-atom double array with 3 columns"},
        BadDiffusion{"missing_field",
                     {"fix d all hypdiff/diffusion field ecr kappa_par 1 tau 1 align isotropic", "run 0"},
                     "d_ecr is not a per-atom double vector"},
        BadDiffusion{"missing_variable",
                     {"fix d all hypdiff/diffusion kappa_par v_nope tau 1 align isotropic", "run 0"},
                     "variable nope does not exist"},
        BadDiffusion{"equal_style_variable",
                     {"variable k equal 1.0",
                      "fix d all hypdiff/diffusion kappa_par v_k tau 1 align isotropic", "run 0"},
                     "variable k is not atom-style"},
        BadDiffusion{"negative_kappa_atom",
                     {"variable k atom 1.0-2.0*(id==17)",
                      "fix d all hypdiff/diffusion kappa_par v_k tau 1 align isotropic", "run 0"},
                     "atom 17 has an invalid kappa_par"},
        BadDiffusion{"u_not_positive",
                     {"set atom 42 d_u -1.0", "fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic",
                      "run 0"},
                     "atom 42 needs u > 0"},
        BadDiffusion{"no_fluid_pair_first",
                     {"pair_style lj/cut 1.0", "pair_coeff * * 1 1",
                      "fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic", "run 0"},
                     "pair_style hypdiff"},
        BadDiffusion{"error_unknown_problem", {"compute e all hypdiff/error u sphere kappa_par 1"},
                     "unknown problem 'sphere' (allowed: slab, ring, pulse)"},
        BadDiffusion{"error_missing_kappa", {"compute e all hypdiff/error u slab tau 1"},
                     "keyword kappa_par is required"},
        BadDiffusion{"error_hyperbolic_no_tau", {"compute e all hypdiff/error u ring kappa_par 1"},
                     "mode hyperbolic needs tau > 0"},
        BadDiffusion{"error_unknown_keyword", {"compute e all hypdiff/error u ring kappa_par 1 tau 1 uL 3"},
                     "Unknown compute hypdiff/error ring keyword 'uL' (allowed: kappa_par, tau, t0, mode, ubg"},
        BadDiffusion{"error_bad_axis", {"compute e all hypdiff/error u slab kappa_par 1 tau 1 axis w"},
                     "axis: unknown value 'w' (allowed: x, y, z)"}),
    [](const auto &info) { return std::string(info.param.name); });
