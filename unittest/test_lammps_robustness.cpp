// Robustness tests inside a LAMMPS instance (issue 11 §1): deleted internal fixes end in a clear
// error (never a crash), pair_style hybrid/overlay with hypdiff/hydro, every unit style, and
// silent nonsense refused with errors that name the keyword or the atoms.
#include "atom.h"
#include "force.h"
#include "lmp_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

const std::vector<std::string> GLASS_SETUP = {"units lj", "atom_style atomic", "atom_modify map array",
                                              "boundary p p p", "read_data " + GLASS};

// the moving gas of test_lammps_hydro (u, v from formulas), total energy in c_et (ke + pe, in the
// energy units of the unit style) and the momentum in c_p
std::vector<std::string> hydro_commands(const std::vector<std::string> &pair,
                                        const std::string &fluid_args = "integrate yes")
{
  std::vector<std::string> c = {"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes",
                                "fix fl all hypdiff/fluid " + fluid_args};
  c.insert(c.end(), pair.begin(), pair.end());
  const std::vector<std::string> rest = {"variable u0 atom 1.0+0.5*sin(2*PI*x/10)*cos(2*PI*y/10)+(z>5)", "set group all d_u v_u0",
          "variable vx0 atom 0.3*sin(2*PI*y/10)", "variable vy0 atom 0.2*cos(2*PI*z/10)",
          "variable vz0 atom 0.1*sin(2*PI*x/10)", "velocity all set v_vx0 v_vy0 v_vz0 units box",
          "variable mvx atom mass*vx", "variable mvy atom mass*vy", "variable mvz atom mass*vz",
          "compute p all reduce sum v_mvx v_mvy v_mvz", "compute ke all ke", "compute pe all pe",
          "variable et equal c_ke+c_pe", "thermo_style custom step dt c_p[*] v_et", "run 0 post no"};
  c.insert(c.end(), rest.begin(), rest.end());
  return c;
}

const std::string HYDRO_ARGS = "recon no density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6";
const std::string HYDRO_PAIR = "pair_style hypdiff/hydro " + HYDRO_ARGS;
const std::vector<std::string> HYDRO = {HYDRO_PAIR, "pair_coeff * *"};
const std::vector<std::string> MHD = {HYDRO_PAIR + " mhd yes", "pair_coeff * *"};
// hybrid/overlay: the hydro and a soft repulsion of amplitude A on the same atoms
std::vector<std::string> overlay_soft(const std::string &A)
{
  return {"pair_style hybrid/overlay hypdiff/hydro " + HYDRO_ARGS + " soft 1.0", "pair_coeff * * hypdiff/hydro",
          "pair_coeff * * soft " + A};
}

std::vector<std::string> diffusion_commands()
{
  return {"fix fl all hypdiff/fluid static yes", "fix Bf all property/atom d2_B 3 ghost yes",
          "pair_style hypdiff neighbors 64", "pair_coeff * *", "set group all d_u 1.0",
          "set group all d2_B[1] 1.0",
          "fix diff all hypdiff/diffusion kappa_par 1.0 kappa_perp 0 tau 1.0 align field B"};
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string> &b)
{
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void expect_has(const std::string &msg, const std::string &what, const std::string &ctx = "")
{
  EXPECT_NE(msg.find(what), std::string::npos) << ctx << ": expected '" << what << "' in '" << msg << "'";
}

}    // namespace

/* ---------------------------------------------------------------------- 1. unfix of internal fixes */

struct UnfixCase {
  const char *name;
  const char *scene;     // hydro, mhd, diffusion
  const char *fix_id;    // the internal fix deleted
  bool between;          // after a first run (else before any run)
  const char *expect;
};
class UnfixInternal : public ::testing::TestWithParam<UnfixCase> {};

TEST_P(UnfixInternal, IsAClearErrorAtTheNextRun)
{
  const auto &c = GetParam();
  const std::string scene = c.scene;
  std::vector<std::string> setup;
  if (scene == "hydro") setup = hydro_commands(HYDRO);
  else if (scene == "mhd")
    setup = hydro_commands(MHD);
  else
    setup = diffusion_commands();
  std::vector<std::string> bad;
  if (c.between) bad.push_back("run 2 post no");
  bad.push_back(std::string("unfix ") + c.fix_id);
  bad.push_back("run 1 post no");
  const std::string msg = error_of(concat(GLASS_SETUP, setup), bad);
  expect_has(msg, c.expect, c.name);
  expect_has(msg, std::string(c.fix_id) + " ", c.name);    // the message names the deleted fix
}

INSTANTIATE_TEST_SUITE_P(
    Robustness, UnfixInternal,
    ::testing::Values(
        UnfixCase{"state_before", "hydro", "fl_STATE", false, "its internal fix property/atom fl_STATE (holding d_u) was deleted"},
        UnfixCase{"state_between", "hydro", "fl_STATE", true, "its internal fix property/atom fl_STATE (holding d_u) was deleted"},
        UnfixCase{"kdk_before", "hydro", "fl_KDK", false, "fix property/atom fl_KDK (holding d_upred) was deleted"},
        UnfixCase{"kdk_between", "hydro", "fl_KDK", true, "fix property/atom fl_KDK (holding d_upred) was deleted"},
        UnfixCase{"B_before", "mhd", "fl_B", false, "fix property/atom fl_B (holding d2_B) was deleted"},
        UnfixCase{"B_between", "mhd", "fl_B", true, "fix property/atom fl_B (holding d2_B) was deleted"},
        UnfixCase{"kdk_B_between", "mhd", "fl_KDK_B", true, "fix property/atom fl_KDK_B (holding d2_Bpred) was deleted"},
        UnfixCase{"psi_between", "mhd", "fl_psi", true, "fix property/atom fl_psi (holding d_psi) was deleted"},
        UnfixCase{"kdk_psi_before", "mhd", "fl_KDK_psi", false, "fix property/atom fl_KDK_psi (holding d_psipred) was deleted"},
        UnfixCase{"flux_before", "diffusion", "diff_FLUX", false, "fix property/atom diff_FLUX (holding d2_flux_u) was deleted"},
        UnfixCase{"flux_between", "diffusion", "diff_FLUX", true, "fix property/atom diff_FLUX (holding d2_flux_u) was deleted"},
        UnfixCase{"static_state_between", "diffusion", "fl_STATE", true, "fix property/atom fl_STATE (holding d_u) was deleted"}),
    [](const auto &info) { return std::string(info.param.name); });

TEST(Robustness, ComputeAfterUnfixIsAnErrorNotACrash)
{
  // between runs a compute reads the state of the last run: the deleted fix is named
  const std::string msg = error_of(concat(GLASS_SETUP, hydro_commands(HYDRO)),
                                   {"compute st all hypdiff/stats", "run 1 post no", "unfix fl_STATE",
                                    "print \"$(c_st[1])\""});
  expect_has(msg, "fl_STATE (holding d_u) was deleted");
}

TEST(Robustness, FluidDefinedAgainAfterUnfixRuns)
{
  // the way out the message gives: unfix the fluid and define it again
  Lmp l;
  l.cmds(concat(GLASS_SETUP, hydro_commands(HYDRO)));
  l.cmds({"run 2 post no", "unfix fl_KDK", "unfix fl", "fix fl all hypdiff/fluid integrate yes",
          "set group all d_u 1.0"});
  // the new fluid runs: its run advances time (the old test asserted time > 0, already true after
  // the first run) and integrates u (uniform u = 1 heats and cools in the shear flow)
  const double t1 = l.eval("time");
  l.cmds({"variable du atom abs(d_u-1.0)", "compute du all reduce max v_du", "run 2 post no"});
  EXPECT_GT(l.eval("time"), t1);
  EXPECT_GT(l.eval("c_du"), 1e-8);
}

TEST(Robustness, DeletedUnrelatedPropertyKeepsTheOtherIndices)
{
  // a fix property/atom defined before the fluid and deleted between runs leaves its slot empty:
  // the fluid's indices stay valid and the run continues exactly as without it
  auto run = [](bool extra) {
    Lmp l;
    l.cmds(GLASS_SETUP);
    if (extra) l.cmd("fix extra all property/atom d_foo d2_bar 3 ghost yes");
    l.cmds(hydro_commands(HYDRO));
    l.cmd("run 3 post no");
    if (extra) l.cmd("unfix extra");
    l.cmd("run 3 post no");
    return std::vector<double>{l.eval("v_et"), l.eval("time"), l.lmp->atom->x[0][0]};
  };
  const auto a = run(false), b = run(true);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a[k], b[k]) << k;
}

/* ---------------------------------------------------------------------- 2. pair_style hybrid */

namespace {
struct HybridResult {
  std::vector<double> x, u;
  double time, et0, et1, p0[3], p[3], dtlim;
};
HybridResult hybrid_run(const std::vector<std::string> &pair_lines, int steps, const std::string &fluid_args = "integrate yes",
                        const std::string &dt = "")
{
  Lmp l;
  l.cmds(GLASS_SETUP);
  l.cmds(hydro_commands(pair_lines, fluid_args));
  HybridResult r;
  r.et0 = l.eval("v_et");
  for (int d = 0; d < 3; ++d) r.p0[d] = l.eval("c_p[" + std::to_string(d + 1) + "]");
  if (!dt.empty()) l.cmd("timestep " + dt);
  l.cmd("run " + std::to_string(steps) + " post no");
  r.et1 = l.eval("v_et");
  for (int d = 0; d < 3; ++d) r.p[d] = l.eval("c_p[" + std::to_string(d + 1) + "]");
  r.time = l.eval("time");
  r.dtlim = l.eval("f_fl");
  auto *a = l.lmp->atom;
  int flag, cols;
  const double *u = a->dvector[a->find_custom("u", flag, cols)];
  for (int i = 0; i < a->nlocal; ++i) {
    for (int d = 0; d < 3; ++d) r.x.push_back(a->x[i][d]);
    r.u.push_back(u[i]);
  }
  return r;
}
}    // namespace

TEST(Robustness, HybridOverlayWithAZeroPairIsThePlainHydro)
{
  // the hydro as a sub-style: u integrated, the Courant limit kept, the cutoff the same: the
  // trajectory is the plain style's bit for bit (a soft pair with A = 0 adds zero forces)
  const auto plain = hybrid_run(HYDRO, 20);
  const auto over = hybrid_run(overlay_soft("0.0"), 20);
  const auto hyb = hybrid_run({"pair_style hybrid hypdiff/hydro " + HYDRO_ARGS, "pair_coeff * * hypdiff/hydro"}, 20);
  ASSERT_EQ(plain.x.size(), over.x.size());
  EXPECT_EQ(plain.time, over.time);
  EXPECT_EQ(plain.time, hyb.time);
  EXPECT_EQ(plain.dtlim, over.dtlim);
  for (size_t k = 0; k < plain.x.size(); ++k) {
    ASSERT_EQ(plain.x[k], over.x[k]) << k;
    ASSERT_EQ(plain.x[k], hyb.x[k]) << k;
  }
  for (size_t k = 0; k < plain.u.size(); ++k) ASSERT_EQ(plain.u[k], over.u[k]) << k;
  EXPECT_EQ(plain.et1, over.et1);
}

TEST(Robustness, HybridOverlayWithASoftPairConserves)
{
  // hydro + a conservative soft repulsion on the same atoms: momentum to round-off, ke + thermal
  // + soft energy to the KDK's second-order time error, u evolves, the step limit is finite
  const auto pair = overlay_soft("0.5");
  const auto coarse = hybrid_run(pair, 40, "integrate yes dt fixed", "0.04");
  const auto fine = hybrid_run(pair, 80, "integrate yes dt fixed", "0.02");
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(coarse.p[d], coarse.p0[d], 1e-11) << d;
    EXPECT_NEAR(fine.p[d], fine.p0[d], 1e-11) << d;
  }
  const double e_coarse = std::fabs(coarse.et1 - coarse.et0) / coarse.et0;
  const double e_fine = std::fabs(fine.et1 - fine.et0) / fine.et0;
  std::printf("hybrid/overlay hydro + soft: energy error %.3e (dt 0.04), %.3e (dt 0.02), ratio %.2f\n",
              e_coarse, e_fine, e_coarse / e_fine);
  EXPECT_LT(e_fine, 1e-5);
  EXPECT_GT(e_coarse / e_fine, 3.0);    // second order in dt
  EXPECT_LT(e_coarse / e_fine, 5.5);
  double du = 0.0;
  const auto ref = hybrid_run(pair, 0, "integrate yes dt fixed", "0.02");
  for (size_t k = 0; k < fine.u.size(); ++k) du = std::max(du, std::fabs(fine.u[k] - ref.u[k]));
  EXPECT_GT(du, 1e-3);                           // u is integrated
  EXPECT_TRUE(std::isfinite(fine.dtlim));        // the Courant and force limits are there
  EXPECT_GT(fine.dtlim, 0.0);
  EXPECT_LT(fine.dtlim, 1.0);
}

TEST(Robustness, HybridThatStarvesTheSphSumsIsRefused)
{
  const std::vector<std::string> two_types = {"units lj", "atom_style atomic", "atom_modify map array",
                                              "boundary p p p", "read_data " + GLASS + " extra/atom/types 1",
                                              "mass 2 1.0", "set atom 1*100 type 2",
                                              "fix fl all hypdiff/fluid integrate yes", "set group all d_u 1.0"};
  // plain hybrid: type pair 1-2 goes to soft only, the SPH sums would miss those neighbours
  std::string msg = error_of(two_types, {"pair_style hybrid hypdiff/hydro " + HYDRO_ARGS + " soft 1.0",
                                         "pair_coeff * * hypdiff/hydro", "pair_coeff 1 2 soft 1.0", "run 1"});
  expect_has(msg, "the hypdiff sub-style must act on every pair of atom types", "hybrid");
  expect_has(msg, "types 1 2 are assigned to another sub-style or to none", "hybrid");
  // hybrid/overlay with a type pair taken away (none)
  msg = error_of(two_types, {"pair_style hybrid/overlay hypdiff/hydro " + HYDRO_ARGS + " soft 1.0",
                             "pair_coeff * * hypdiff/hydro", "pair_coeff * * soft 1.0", "pair_coeff 2 2 none",
                             "run 1"});
  expect_has(msg, "types 2 2 are assigned to another sub-style or to none", "overlay none");
  // two engines
  msg = error_of(two_types, {"pair_style hybrid/overlay hypdiff/hydro " + HYDRO_ARGS + " hypdiff neighbors 64",
                             "pair_coeff * * hypdiff/hydro", "pair_coeff * * hypdiff", "run 1"});
  expect_has(msg, "at most one hypdiff style", "two engines");
}

TEST(Robustness, DiffusionFindsTheEngineInAHybridStyle)
{
  Lmp l;
  l.cmds(GLASS_SETUP);
  l.cmds(hydro_commands(overlay_soft("0.1")));
  l.cmds({"fix d all hypdiff/diffusion kappa_par 0.05 tau 0.5 align isotropic", "run 5 post no"});
  EXPECT_EQ(l.eval("f_d[8]"), 5.0);    // steps done by the channel
  // it diffuses with the engine's geometry: with a zero soft pair the hybrid run is the plain
  // hydro's with the same channel (the old test asserted steps > 0 only)
  auto u_after = [](const std::vector<std::string> &pair, bool channel) {
    Lmp m;
    m.cmds(GLASS_SETUP);
    m.cmds(hydro_commands(pair));
    if (channel) m.cmd("fix d all hypdiff/diffusion kappa_par 0.05 tau 0.5 align isotropic");
    m.cmd("run 5 post no");
    std::vector<double> u(m.lmp->atom->natoms);
    int flag, cols;
    const int iu = m.lmp->atom->find_custom("u", flag, cols);
    for (int i = 0; i < m.lmp->atom->nlocal; ++i) u[m.lmp->atom->tag[i] - 1] = m.lmp->atom->dvector[iu][i];
    return u;
  };
  const auto hyb = u_after(overlay_soft("0.0"), true), plain = u_after(HYDRO, true), none = u_after(HYDRO, false);
  double same = 0.0, effect = 0.0;
  for (size_t k = 0; k < hyb.size(); ++k) {
    same = std::max(same, std::fabs(hyb[k] - plain[k]));
    effect = std::max(effect, std::fabs(plain[k] - none[k]));
  }
  EXPECT_LT(same, 1e-12);
  EXPECT_GT(effect, 1e-4);
}

/* ---------------------------------------------------------------------- 3. unit styles */

namespace {
struct UnitResult {
  double et0, et1, time, x0;
  double mvv2e;
};
UnitResult unit_run(const std::string &units)
{
  Lmp l;
  l.cmds({"units " + units, "atom_style atomic", "atom_modify map array", "boundary p p p", "read_data " + GLASS,
          "mass 1 1.0"});
  l.cmds(hydro_commands(HYDRO));
  UnitResult r;
  r.mvv2e = l.lmp->force->mvv2e;
  r.et0 = l.eval("v_et");
  l.cmd("run 30 post no");
  r.et1 = l.eval("v_et");
  r.time = l.eval("time");
  r.x0 = l.lmp->atom->x[0][0] + l.lmp->atom->x[0][1] + l.lmp->atom->x[0][2];
  return r;
}
}    // namespace

TEST(Robustness, EveryUnitStyleConservesEnergyInItsUnits)
{
  // u is a specific energy in velocity^2 units of the unit style: pair forces and energies are
  // converted with mvv2e, the KDK with ftm2v. The same numbers give the same motion in every
  // style, ke + pe (compute ke + compute pe, energy units) is conserved, and it is the lj value
  // times mvv2e.
  const UnitResult lj = unit_run("lj");
  for (const char *u : {"si", "cgs", "real", "metal", "electron", "micro", "nano"}) {
    const UnitResult r = unit_run(u);
    const double err = std::fabs(r.et1 - r.et0) / r.et0;
    std::printf("units %-8s: mvv2e %.6g, energy error %.3e over t = %.3f\n", u, r.mvv2e, err, r.time);
    EXPECT_LT(err, 2e-4) << u;
    // electron: mvv2e ftm2v = 1 + 5e-9 in LAMMPS' constants
    EXPECT_NEAR(r.time, lj.time, 1e-7 * lj.time) << u;
    EXPECT_NEAR(r.x0, lj.x0, 1e-7 * std::fabs(lj.x0)) << u;
    EXPECT_NEAR(r.et0 / r.mvv2e, lj.et0, 1e-10 * lj.et0) << u;
  }
}

/* ---------------------------------------------------------------------- 4. silent nonsense */

struct Nonsense {
  const char *name;
  std::vector<std::string> setup;    // after the glass
  std::vector<std::string> bad;
  const char *expect;
};
class SilentNonsense : public ::testing::TestWithParam<Nonsense> {};

TEST_P(SilentNonsense, IsRefusedClearly)
{
  const auto &c = GetParam();
  const std::string msg = error_of(concat(GLASS_SETUP, c.setup), c.bad);
  expect_has(msg, c.expect, c.name);
}

namespace {
const std::vector<std::string> FLUID_FIXED = {"fix fl all hypdiff/fluid integrate yes dt fixed", HYDRO_PAIR,
                                              "pair_coeff * *", "set group all d_u 1.0"};
const std::vector<std::string> FLUID_AUTO = {"fix fl all hypdiff/fluid integrate yes", "set group all d_u 1.0"};
const std::vector<std::string> STATIC = {"fix fl all hypdiff/fluid static yes", "pair_style hypdiff neighbors 64",
                                         "pair_coeff * *", "set group all d_u 1.0"};
}    // namespace

INSTANTIATE_TEST_SUITE_P(
    Robustness, SilentNonsense,
    ::testing::Values(
        // units lj's default skin 0.3 on a glass of spacing 0.01: ~6e5 candidates per atom would
        // overflow LAMMPS' neighbour page before its own check (a heap overflow, helper's ASan run)
        Nonsense{"skin_beyond_cutoff",
                 {"change_box all x scale 0.01 y scale 0.01 z scale 0.01 remap", "fix fl all hypdiff/fluid static yes",
                  "pair_style hypdiff neighbors 64", "pair_coeff * *", "set group all d_u 1.0"},
                 {"run 1"}, "use a skin of a fraction of the cutoff"},
        Nonsense{"negative_timestep", FLUID_FIXED, {"timestep -0.01", "run 2"},
                 "fix hypdiff/fluid fl: the timestep must be finite and > 0, is -0.01 (dt fixed"},
        Nonsense{"zero_timestep", FLUID_FIXED, {"timestep 0", "run 2"},
                 "fix hypdiff/fluid fl: the timestep must be finite and > 0, is 0"},
        Nonsense{"negative_timestep_diffusion", STATIC,
                 {"fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic", "timestep -0.01", "run 2"},
                 "fix hypdiff/diffusion d: the timestep must be finite and > 0, is -0.01"},
        Nonsense{"empty_group_fluid", {"group none empty", "fix fl none hypdiff/fluid integrate yes",
                                       HYDRO_PAIR, "pair_coeff * *"},
                 {"run 1"}, "fix hypdiff/fluid fl: group none has no atoms"},
        Nonsense{"empty_group_diffusion", STATIC,
                 {"group none empty", "fix d none hypdiff/diffusion kappa_par 1 tau 1 align isotropic", "run 1"},
                 "fix hypdiff/diffusion d: group none has no atoms"},
        Nonsense{"diffuse_rho", STATIC, {"fix d all hypdiff/diffusion field rho kappa_par 1 tau 1 align isotropic"},
                 "fix hypdiff/diffusion field rho: d_rho is the density computed by pair hypdiff"},
        Nonsense{"diffuse_h", STATIC, {"fix d all hypdiff/diffusion field d_h kappa_par 1 tau 1 align isotropic"},
                 "d_h is the smoothing length computed by pair hypdiff"},
        Nonsense{"diffuse_upred", FLUID_AUTO,
                 {"fix d all hypdiff/diffusion field upred kappa_par 1 tau 1 align isotropic"},
                 "d_upred is a copy of u kept by fix hypdiff/fluid's integrator"},
        Nonsense{"huge_gamma", FLUID_AUTO, {HYDRO_PAIR + " gamma 1e200", "pair_coeff * *", "run 1"},
                 "has a non-finite signal speed (gamma = 1e+200); gamma (or u) is too large"},
        Nonsense{"huge_av_alpha", FLUID_AUTO,
                 {HYDRO_PAIR + " av_alpha 1e300", "pair_coeff * *", "velocity all create 1.0 4928", "run 1"},
                 "the artificial viscosity overflows: av_alpha = 1e+300 or av_beta = 2 is too large"},
        Nonsense{"huge_av_beta", FLUID_AUTO,
                 {HYDRO_PAIR + " av_beta 1e307", "pair_coeff * *", "velocity all create 1.0 4928", "run 1"},
                 "the artificial viscosity overflows: av_alpha = 1 or av_beta = 1e+307 is too large"},
        // two finite pushes whose sum overflows, set up before the fluid: the step limit is 0
        Nonsense{"overflowing_fix_force",
                 {"fix push all addforce 1e308 0 0", "fix push2 all addforce 1e308 0 0",
                  "fix fl all hypdiff/fluid integrate yes", "set group all d_u 1.0"},
                 {HYDRO_PAIR, "pair_coeff * *", "run 2"},
                 "has a non-finite force (from a pair style or fix with an overflowing parameter)"},
        Nonsense{"neighbors_below_self_cubic", {"fix fl all hypdiff/fluid static yes"},
                 {"pair_style hypdiff kernel cubic neighbors 8"},
                 "below the minimum of the cubic kernel, whose self-contribution alone gives a neighbour "
                 "number of 10.67 (selfcorr yes); use neighbors >= 11"},
        Nonsense{"neighbors_below_self_c6", {"fix fl all hypdiff/fluid static yes"},
                 {"pair_style hypdiff kernel wendland/c6 neighbors 16 selfcorr no"},
                 "whose self-contribution alone gives a neighbour number of 28.44 (selfcorr no); use neighbors >= 29"},
        Nonsense{"coincident_atoms", STATIC,
                 {"create_atoms 1 single 5.05 5.05 5.05 units box", "create_atoms 1 single 5.05 5.05 5.05 units box",
                  "run 0"},
                 "pair hypdiff: atoms 1001 and 1002 are at the same position"},
        Nonsense{"minimize", STATIC, {"minimize 1e-4 1e-4 10 10"}, "pair_style hypdiff: minimize is not supported"}),
    [](const auto &info) { return std::string(info.param.name); });

TEST(Robustness, PerAtomMassesReachGhostsWithoutGhostYes)
{
  // fix property/atom rmass without 'ghost yes': no atom style sends rmass to ghosts; the engine
  // does, so the densities are those with ghost yes (they were wrong by 11 % in the mean before)
  auto mean_rho = [](const std::string &ghost) {
    Lmp l;
    l.cmds({"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
            "fix m all property/atom rmass" + ghost, "read_data " + GLASS,
            "variable mm atom 1.0+0.5*sin(2*PI*x/10)", "set group all mass v_mm"});
    l.cmds(STATIC);
    l.cmds({"variable r atom d_rho", "compute rs all reduce sum v_r", "compute rx all reduce max v_r",
            "run 0 post no"});
    return std::vector<double>{l.eval("c_rs"), l.eval("c_rx")};
  };
  const auto with = mean_rho(" ghost yes"), without = mean_rho("");
  EXPECT_NEAR(without[0], with[0], 1e-12 * with[0]);
  EXPECT_NEAR(without[1], with[1], 1e-12 * with[1]);
}
