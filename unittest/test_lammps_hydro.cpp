// Tests of pair_style hypdiff/hydro and the KDK integration of fix hypdiff/fluid inside a
// LAMMPS instance: momentum conservation to round-off, energy conservation with the adaptive
// step, a uniform state stays at rest, frozen particles, bad inputs.
#include "atom.h"
#include "domain.h"
#include "fix.h"
#include "group.h"
#include "force.h"
#include "pair_hypdiff.h"
#include "pair_hypdiff_hydro.h"
#include "lmp_fixture.h"
#include "modify.h"
#include "hypdiff_eos.h"
#include "hypdiff_hydro.h"
#include "hypdiff_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

// the 10^3 test glass as a gas: u from a formula, velocities from formulas, gamma 5/3
void hydro_scene(Lmp &l, const std::string &pair_args, const std::string &uinit,
                 const std::string &fluid_args = "integrate yes")
{
  read_glass(l);
  l.cmds({"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes",
          "fix fl all hypdiff/fluid " + fluid_args,
          "pair_style hypdiff/hydro recon no density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6 " + pair_args,
          "pair_coeff * *", "variable u0 atom " + uinit, "set group all d_u v_u0",
          "variable vx0 atom 0.3*sin(2*PI*y/10)", "variable vy0 atom 0.2*cos(2*PI*z/10)",
          "variable vz0 atom 0.1*sin(2*PI*x/10)", "velocity all set v_vx0 v_vy0 v_vz0",
          "variable mvx atom mass*vx", "variable mvy atom mass*vy", "variable mvz atom mass*vz",
          "variable e atom mass*(0.5*(vx*vx+vy*vy+vz*vz)+d_u)",
          "compute p all reduce sum v_mvx v_mvy v_mvz v_e", "thermo_style custom step dt c_p[*]",
          "run 0 post no"});
}

// the forces, v_x of every atom and the step after 5 steps of the LESPH + recon hydro scene with
// more pair keywords (comparisons to the bit)
std::vector<double> state_after_five_steps(const std::string &args)
{
  Lmp l;
  hydro_scene(l, "gradient lesph recon yes " + args, "1.0+0.5*sin(2*PI*x/10)");
  l.cmd("run 5 post no");
  std::vector<double> out;
  for (int i = 0; i < l.lmp->atom->nlocal; ++i) {
    for (int d = 0; d < 3; ++d) out.push_back(l.lmp->atom->f[i][d]);
    out.push_back(l.lmp->atom->v[i][0]);
  }
  out.push_back(l.eval("dt"));
  return out;
}

}    // namespace

// A GDSPH hydro whose channel reconstructs with the linear-exact gradient (recon_gradient lesph)
// takes C_i from its gradient pass (C_i^-1 = grad x, one traversal fewer; issue 12): the same
// matrices as the engine's geometry pass (the LESPH hydro's) on the same particles, to round-off;
// without the channel the GDSPH hydro keeps C_i = I.
TEST(Hydro, CorrectionFromTheGradientPassMatchesTheGeometryPass)
{
  auto matrices = [](const std::string &gradient, bool channel) {
    Lmp l;
    read_glass(l);
    l.cmds({"neighbor 0.5 bin", "fix fl all hypdiff/fluid integrate yes",
            "pair_style hypdiff/hydro recon no density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6 av_switch balsara gradient " + gradient,
            "pair_coeff * *", "variable u0 atom 1.0+0.3*sin(2*PI*x/10)", "set group all d_u v_u0",
            "variable vx0 atom 0.3*sin(2*PI*y/10)", "velocity all set v_vx0 0 0"});
    if (channel) l.cmds({"fix diff all hypdiff/diffusion kappa_par 0.1 tau 1 align isotropic"});
    l.cmds({"compute a all hypdiff/atom c11 c22 c33 c12 c13 c23 cond", "run 0 post no"});
    auto *c = l.compute("a");
    c->compute_peratom();
    std::vector<double> out;
    for (int i = 0; i < l.lmp->atom->nlocal; ++i)
      for (int k = 0; k < 7; ++k) out.push_back(c->array_atom[i][k]);
    return out;
  };
  const auto folded = matrices("sph", true), geometry = matrices("lesph", true), plain = matrices("sph", false);
  ASSERT_EQ(folded.size(), geometry.size());
  double worst = 0.0, farthest_from_identity = 0.0;
  for (size_t k = 0; k < folded.size(); ++k) {
    const bool diagonal = k % 7 < 3;
    worst = std::max(worst, std::fabs(folded[k] - geometry[k]) / (k % 7 == 6 ? geometry[k] : 1.0));
    if (k % 7 < 6) {
      farthest_from_identity = std::max(farthest_from_identity, std::fabs(folded[k] - (diagonal ? 1.0 : 0.0)));
      EXPECT_EQ(plain[k], diagonal ? 1.0 : 0.0) << k;
    }
  }
  std::printf("[ MEASURE  ] C_i from grad x vs the geometry pass: max difference %.2e (C_i - I up to %.3f)\n",
              worst, farthest_from_identity);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(farthest_from_identity, 0.01);    // a glass: C_i is not the identity
}

struct HydroCase {
  const char *name, *pair_args;
};
class HydroConservation : public ::testing::TestWithParam<HydroCase> {};

TEST_P(HydroConservation, MomentumToRoundOffEnergyToTimeError)
{
  const auto &c = GetParam();
  Lmp l;
  hydro_scene(l, c.pair_args, "1.0+0.5*sin(2*PI*x/10)*cos(2*PI*y/10)+(z>5)");
  const double p0[3] = {l.eval("c_p[1]"), l.eval("c_p[2]"), l.eval("c_p[3]")};
  const double e0 = l.eval("c_p[4]");
  l.cmd("run 40 post no");
  // momentum: pair forces are exact negatives; the total mass is 1000
  for (int d = 0; d < 3; ++d)
    EXPECT_NEAR(l.eval("c_p[" + std::to_string(d + 1) + "]"), p0[d], 1e-12) << c.name << " dim " << d;
  // energy: conserved by the pair terms, up to the time-integration error of the KDK
  const double e1 = l.eval("c_p[4]");
  EXPECT_LT(std::fabs(e1 - e0) / e0, 2e-3) << c.name;
  EXPECT_GT(l.eval("time"), 0.5) << c.name;    // the adaptive step moved on
  std::printf("%s: energy error %.3e over t = %.3f\n", c.name, (e1 - e0) / e0, l.eval("time"));
}

INSTANTIATE_TEST_SUITE_P(Hydro, HydroConservation,
                         ::testing::Values(HydroCase{"gdsph", "gradient sph"},
                                           HydroCase{"lesph", "gradient lesph"},
                                           HydroCase{"lesph_recon", "gradient lesph recon yes"},
                                           HydroCase{"sph_no_balsara", "gradient sph av_switch none"},
                                           HydroCase{"lesph_recon_gasoline2", "gradient lesph recon yes av_switch gasoline2"},
                                           HydroCase{"lesph_recon_nu", "gradient lesph recon yes nu 0.2"},
                                           HydroCase{"gdsph_nu", "gradient sph nu 0.2"}),
                         [](const auto &info) { return std::string(info.param.name); });

// The force pass visits every pair with 0 < r_ij < max(H_i, H_j) exactly once (issue 22: from the
// own-support lists, no half list): the GDSPH pressure forces of a gas at rest on random
// positions (h varies by tens of per cent: many pairs are inside one support only) equal a
// brute-force sum over all pairs of the box (minimum image) with the same pair function, to
// round-off; in an orthogonal and in a triclinic box (the half list's side rule of each). A
// pair missed or counted twice changes a force by a whole pair term (momentum stays conserved
// either way, so the conservation tests cannot see it).
TEST(Hydro, ForcePassVisitsEveryPairOnce)
{
  for (const bool tri : {false, true}) {
    Lmp l;
    l.cmds({"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
            tri ? "region box prism 0 8 0 8 0 8 1.5 -1.0 0.7" : "region box block 0 8 0 8 0 8",
            "create_box 1 box", "create_atoms 1 random 512 4781 box overlap 0.3", "mass 1 1.0",
            "neighbor 0.5 bin", "fix fl all hypdiff/fluid integrate yes",
            "pair_style hypdiff/hydro gradient sph recon no av_switch none density mass kernel wendland/c4 "
            "neighbors 32 cutoff auto 2.5",
            "pair_coeff * *", "variable u0 atom 1.0+0.5*sin(2*PI*x/8)", "set group all d_u v_u0",
            "run 0 post no"});
    auto *atom = l.lmp->atom;
    const int n = atom->nlocal;
    ASSERT_EQ(n, 512);
    int flag, col;
    const double *h = atom->dvector[atom->find_custom("h", flag, col)];
    const double *rho = atom->dvector[atom->find_custom("rho", flag, col)];
    const double *u = atom->dvector[atom->find_custom("u", flag, col)];
    const double gamma = 5.0 / 3.0;
    const HypDiff::Kernel k = HypDiff::Kernel::from_name("wendland/c4");
    std::vector<HypDiff::Vec3> f(n, HypDiff::Vec3::Zero());
    int pairs = 0, one_sided = 0;
    double hmin = 1e300, hmax = 0.0;
    for (int i = 0; i < n; ++i) {
      hmin = std::min(hmin, h[i]), hmax = std::max(hmax, h[i]);
      for (int j = i + 1; j < n; ++j) {
        double d[3] = {atom->x[i][0] - atom->x[j][0], atom->x[i][1] - atom->x[j][1], atom->x[i][2] - atom->x[j][2]};
        l.lmp->domain->minimum_image_big(d[0], d[1], d[2]);
        const HypDiff::Vec3 rij(d[0], d[1], d[2]);
        const double r = rij.norm(), Hpair = 2.0 * std::max(h[i], h[j]);
        if (!(r < Hpair)) continue;
        ++pairs;
        one_sided += (r < 2.0 * h[i]) != (r < 2.0 * h[j]);
        const double wi = 0.5 * k.dw_dr(r, h[i]) / r, wj = 0.5 * k.dw_dr(r, h[j]) / r;
        const HypDiff::HydroPairBoth p = HypDiff::hydro_pair_both(
            1.0, 1.0, rho[i], rho[j], HypDiff::ideal_gas_pressure(rho[i], u[i], gamma),
            HypDiff::ideal_gas_pressure(rho[j], u[j], gamma), HypDiff::Vec3::Zero(), (wi + wj) * rij, 0.0);
        f[i] += p.f_i;
        f[j] -= p.f_i;
      }
    }
    double worst = 0.0, fmax = 0.0;
    for (int i = 0; i < n; ++i) {
      const HypDiff::Vec3 fl(atom->f[i][0], atom->f[i][1], atom->f[i][2]);
      worst = std::max(worst, (fl - f[i]).norm());
      fmax = std::max(fmax, f[i].norm());
    }
    std::printf("[ MEASURE  ] %s box: %d pairs, %d inside one support only (h %.3f..%.3f); max |f - f_brute| "
                "%.2e of max |f| %.3e\n", tri ? "triclinic" : "orthogonal", pairs, one_sided, hmin, hmax, worst, fmax);
    EXPECT_GT(one_sided, pairs / 10);    // the case the side rule decides is common here
    EXPECT_GT(fmax, 0.0);
    EXPECT_LT(worst, 1e-12 * fmax) << (tri ? "triclinic" : "orthogonal");
  }
}

// av_switch none is the older balsara no (the same pair terms, to the bit); av_switch balsara the
// default; balsara yes|no is refused with the rename (issue 23 §4)
TEST(Hydro, AvSwitchNoneDiffersFromTheDefault)
{
  const auto forces = state_after_five_steps;
  EXPECT_EQ(forces("av_switch balsara"), forces(""));
  EXPECT_NE(forces("av_switch none"), forces(""));
}

// av_switch gasoline2 declares d_alpha and d_shock (fields of the fluid: restart, dump, ranks);
// no other choice does
TEST(Hydro, Gasoline2FieldsDeclaredOnlyWhenChosen)
{
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass neighbors 64", "pair_coeff * *"});
  int flag, cols;
  EXPECT_LT(l.lmp->atom->find_custom("alpha", flag, cols), 0);
  EXPECT_LT(l.lmp->atom->find_custom("shock", flag, cols), 0);
  l.cmd("pair_style hypdiff/hydro recon no density mass neighbors 64 av_switch gasoline2");
  EXPECT_GE(l.lmp->atom->find_custom("alpha", flag, cols), 0);
  EXPECT_GE(l.lmp->atom->find_custom("shock", flag, cols), 0);
  EXPECT_NE(l.lmp->modify->get_fix_by_id("fl_KDK_alpha"), nullptr);
}

// Gasoline2's switch: alpha stays near 0 in a gas at rest and in a pure shear (no compression),
// rises at once where the flow converges more and more (up to av_alpha_max), and decays where it
// stops converging
TEST(Hydro, Gasoline2AlphaOnlyWhereTheFlowConverges)
{
  auto alpha_stats = [](const std::string &vx, int steps, double &amax, double &amean) {
    Lmp l;
    hydro_scene(l, "gradient lesph recon yes av_switch gasoline2 av_alpha_max 2", "1.0");
    l.cmds({"variable vxa atom " + vx, "velocity all set v_vxa 0 0", "run " + std::to_string(steps) + " post no",
            "variable al atom d_alpha", "compute amax all reduce max v_al", "compute amean all reduce ave v_al", "run 0 post no"});
    amax = l.eval("c_amax"), amean = l.eval("c_amean");
  };
  double amax, amean;
  alpha_stats("0.0", 30, amax, amean);
  std::printf("[ MEASURE  ] gasoline2, gas at rest: alpha max %.3e mean %.3e\n", amax, amean);
  EXPECT_LT(amax, 0.05);
  alpha_stats("0.3*sin(2*PI*y/10)", 30, amax, amean);    // a shear wave: div v = 0
  std::printf("[ MEASURE  ] gasoline2, shear: alpha max %.3e mean %.3e\n", amax, amean);
  EXPECT_LT(amax, 0.05);
  alpha_stats("-0.8*sin(2*PI*x/10)", 10, amax, amean);    // converging towards x = 5 and 0
  std::printf("[ MEASURE  ] gasoline2, converging: alpha max %.3e mean %.3e\n", amax, amean);
  EXPECT_GT(amax, 0.5);
  EXPECT_LE(amax, 2.0);
}

TEST(Hydro, UniformGasAtRestStaysAtRest)
{
  // a glass at uniform u: pressure forces are glass noise only; LESPH removes most of it
  for (const char *g : {"sph", "lesph"}) {
    Lmp l;
    hydro_scene(l, std::string("gradient ") + g, "1.0");
    l.cmds({"velocity all set 0 0 0", "run 20 post no"});
    double vmax = 0.0;
    for (int i = 0; i < l.lmp->atom->nlocal; ++i)
      for (int d = 0; d < 3; ++d) vmax = std::max(vmax, std::fabs(l.lmp->atom->v[i][d]));
    const double cs = std::sqrt(5.0 / 3.0 * 2.0 / 3.0);
    std::printf("uniform gas, %s: max |v|/c_s = %.3e after t = %.3f\n", g, vmax / cs, l.eval("time"));
    EXPECT_LT(vmax / cs, 0.05) << g;
  }
}

TEST(Hydro, ThermoPressureAndEnergy)
{
  // a uniform gas at rest: the pair virial gives thermo press = P = (gamma - 1) rho u up to
  // glass noise (no kinetic part at T = 0); pe is the thermal energy sum m u, so etotal is the
  // conserved total energy
  for (const char *g : {"sph", "lesph"}) {
    Lmp l;
    hydro_scene(l, std::string("gradient ") + g, "1.0");
    l.cmds({"velocity all set 0 0 0", "variable rho atom d_rho", "compute rhomean all reduce ave v_rho",
            "thermo_style custom step press pe etotal c_rhomean", "run 0 post no"});
    const double P = (5.0 / 3.0 - 1.0) * l.eval("c_rhomean") * 1.0;
    const double press = l.eval("press");
    std::printf("uniform gas, %s: thermo press %.5f, (gamma-1) rho u %.5f\n", g, press, P);
    EXPECT_NEAR(press / P, 1.0, 0.03) << g;
    // pe is per atom in lj units (thermo_modify norm yes): sum m u / N = 1 here
    EXPECT_NEAR(l.eval("pe"), 1.0, 1e-12) << g;
  }
  // moving gas: etotal (normalised) tracks sum m (v^2/2 + u) / N, the KDK's energy, up to the
  // O(dt^2) difference of the predicted u^{n+1} of the force pass (measured 1.8e-4)
  Lmp l;
  hydro_scene(l, "gradient sph", "1.0+0.5*sin(2*PI*x/10)");
  l.cmds({"thermo_style custom step etotal c_p[4]", "run 20 post no"});
  EXPECT_NEAR(l.eval("etotal"), l.eval("c_p[4]") / 1000.0, 1e-3 * l.eval("etotal"));
}

TEST(Hydro, FixGravityIsAUniformBoost)
{
  // SPH forces depend on relative positions and velocities only: with fix gravity every particle
  // gets x_g = x + g t^2/2, v_g = v + g t (the KDK is exact for a constant acceleration)
  auto run = [](bool gravity) {
    Lmp l;
    hydro_scene(l, "gradient lesph recon yes", "1.0+0.5*sin(2*PI*x/10)", "integrate yes dt fixed");
    if (gravity) l.cmd("fix g all gravity 0.5 vector 0 0 -1");
    l.cmds({"timestep 0.02", "run 30 post no"});
    const int n = l.lmp->atom->nlocal;
    std::vector<double> xv(6 * n);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        xv[6 * (l.lmp->atom->tag[i] - 1) + d] = l.lmp->atom->x[i][d];
        xv[6 * (l.lmp->atom->tag[i] - 1) + 3 + d] = l.lmp->atom->v[i][d];
      }
    return xv;
  };
  const std::vector<double> a = run(false), b = run(true);
  const double t = 0.6, g = -0.5;
  double dx = 0.0, dv = 0.0;
  for (std::size_t k = 0; k < a.size() / 6; ++k)
    for (int d = 0; d < 3; ++d) {
      double sx = b[6 * k + d] - a[6 * k + d] - (d == 2 ? 0.5 * g * t * t : 0.0);
      sx -= 10.0 * std::round(sx / 10.0);    // periodic box of side 10
      dx = std::max(dx, std::fabs(sx));
      dv = std::max(dv, std::fabs(b[6 * k + 3 + d] - a[6 * k + 3 + d] - (d == 2 ? g * t : 0.0)));
    }
  std::printf("fix gravity: max |x_g - x - g t^2/2| = %.2e, max |v_g - v - g t| = %.2e\n", dx, dv);
  EXPECT_LT(dx, 1e-9);
  EXPECT_LT(dv, 1e-9);
}

TEST(Hydro, FixedBoundaryWithFrozenWallsHoldsTheGas)
{
  // boundary p p f with two frozen layers thicker than a support as walls: a uniform gas stays
  // at rest between them, and under fix gravity it settles on the floor without losing atoms
  for (const bool gravity : {false, true}) {
    Lmp l;
    read_glass(l);
    l.cmds({"change_box all boundary p p f", "region wall block INF INF INF INF 2.6 7.4 side out units box",
            "group wall region wall", "group gas subtract all wall", "neighbor 0.5 bin",
            "neigh_modify every 1 delay 0 check yes", "fix fl gas hypdiff/fluid integrate yes",
            "pair_style hypdiff/hydro recon no density mass neighbors 64 gradient lesph cutoff auto 1.6", "pair_coeff * *",
            "set group all d_u 1.0", "velocity all set 0 0 0", "variable zg atom z",
            "compute zmin gas reduce min v_zg", "compute zcm gas com", "thermo_modify lost error",
            "run 0 post no"});
    if (gravity) l.cmd("fix g gas gravity 0.05 vector 0 0 -1");
    const double zcm0 = l.eval("c_zcm[3]");
    l.cmd("run 60 post no");
    double vmax = 0.0;
    const int gasbit = l.lmp->group->bitmask[l.lmp->group->find("gas")];
    for (int i = 0; i < l.lmp->atom->nlocal; ++i)
      if (l.lmp->atom->mask[i] & gasbit)
        for (int d = 0; d < 3; ++d) vmax = std::max(vmax, std::fabs(l.lmp->atom->v[i][d]));
    const double cs = std::sqrt(5.0 / 3.0 * 2.0 / 3.0);
    std::printf("walls%s: t = %.3f, max |v|/c_s = %.3e, gas z_min %.3f, z_cm %.4f -> %.4f\n",
                gravity ? " + gravity" : "", l.eval("time"), vmax / cs, l.eval("c_zmin"), zcm0,
                l.eval("c_zcm[3]"));
    EXPECT_EQ(l.lmp->atom->natoms, 1000);
    EXPECT_GT(l.eval("c_zmin"), 2.0);    // no gas particle deep in the floor
    if (gravity) {
      EXPECT_LT(l.eval("c_zcm[3]"), zcm0);
    } else {
      EXPECT_LT(vmax / cs, 0.05);
    }
  }
}

TEST(Hydro, FrozenParticlesNeitherMoveNorHeat)
{
  Lmp l;
  read_glass(l);
  l.cmds({"region slab block INF INF INF INF 4 6 units box", "group frozen region slab",
          "group mobile subtract all frozen", "neighbor 0.5 bin",
          "fix fl mobile hypdiff/fluid integrate yes",
          "pair_style hypdiff/hydro recon no density mass neighbors 64 cutoff auto 1.6", "pair_coeff * *",
          "variable u0 atom 1.0+(x>5)", "set group all d_u v_u0", "velocity all set 0 0 0",
          "variable fx atom x", "variable fu atom d_u", "fix keep frozen store/state 0 x y z d_u",
          "run 20 post no"});
  double dmax = 0.0;
  auto *keep = l.lmp->modify->get_fix_by_id("keep");
  ASSERT_NE(keep, nullptr);
  int moved = 0;
  int flag, cols;
  const int iu = l.lmp->atom->find_custom("u", flag, cols);
  const int groupbit = l.lmp->group->bitmask[l.lmp->group->find("frozen")];
  double **stored = keep->array_atom;
  for (int i = 0; i < l.lmp->atom->nlocal; ++i) {
    if (!(l.lmp->atom->mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; ++d) dmax = std::max(dmax, std::fabs(l.lmp->atom->x[i][d] - stored[i][d]));
    dmax = std::max(dmax, std::fabs(l.lmp->atom->dvector[iu][i] - stored[i][3]));
    ++moved;
  }
  EXPECT_GT(moved, 0);
  EXPECT_EQ(dmax, 0.0);
}

// hold u GROUP on the test glass: a slab 4 < z < 6 held while a shear moves it through a jump of
// u at x = 5, 20 steps (with the extra commands, e.g. a conduction channel); the largest change
// of u of the held and of the free atoms and the largest x move of the held ones
namespace {
struct HoldResult {
  double held_du = 0.0, held_dx = 0.0, free_du = 0.0;
};
HoldResult run_hold(const std::vector<std::string> &extra)
{
  Lmp l;
  read_glass(l);
  l.cmds({"region slab block INF INF INF INF 4 6 units box", "group res region slab", "neighbor 0.5 bin",
          "fix fl all hypdiff/fluid integrate yes hold u res",
          "pair_style hypdiff/hydro recon no density mass neighbors 64 cutoff auto 1.6", "pair_coeff * *",
          "variable u0 atom 1.0+(x>5)", "set group all d_u v_u0",
          "variable vx0 atom 0.3*sin(2*PI*y/10)", "velocity all set v_vx0 0 0"});
  l.cmds(extra);
  l.cmds({"fix keep all store/state 0 x d_u", "run 20 post no"});
  HoldResult r;
  auto *keep = l.lmp->modify->get_fix_by_id("keep");
  if (!keep) return r;
  int flag, cols;
  const int iu = l.lmp->atom->find_custom("u", flag, cols);
  const int bit = l.lmp->group->bitmask[l.lmp->group->find("res")];
  for (int i = 0; i < l.lmp->atom->nlocal; ++i) {
    const double du = std::fabs(l.lmp->atom->dvector[iu][i] - keep->array_atom[i][1]);
    if (l.lmp->atom->mask[i] & bit) {
      r.held_du = std::max(r.held_du, du);
      r.held_dx = std::max(r.held_dx, std::fabs(l.lmp->atom->x[i][0] - keep->array_atom[i][0]));
    } else
      r.free_du = std::max(r.free_du, du);
  }
  return r;
}
}    // namespace

// the group's atoms move but keep u (a heat reservoir: examples/mti case 5); the other atoms
// heat and cool as before
TEST(Hydro, HoldKeepsTheFieldOfAGroupWhileItMoves)
{
  const HoldResult r = run_hold({});
  EXPECT_EQ(r.held_du, 0.0);
  EXPECT_GT(r.held_dx, 1e-3);    // they move
  EXPECT_GT(r.free_du, 1e-4);    // the others do heat and cool
}

// issue 23: hold finds its group by name at every init. Before, the fix kept the group's index:
// after "group res delete" the next group defined took the slot and was held in its place, and
// the atoms of res (defined again) were not.
TEST(Hydro, HoldFindsItsGroupByNameAtEveryInit)
{
  auto scene = [](Lmp &l) {
    read_glass(l);
    l.cmds({"region slab block INF INF INF INF 4 6 units box", "region low block INF INF INF INF 0 2 units box",
            "region high block INF INF INF INF 7 9 units box", "group res region slab", "neighbor 0.5 bin",
            "fix fl all hypdiff/fluid integrate yes hold u res", "pair_style hypdiff/hydro recon no density mass neighbors 64 cutoff auto 1.6",
            "pair_coeff * *", "variable u0 atom 1.0+(x>5)", "set group all d_u v_u0",
            "variable vx0 atom 0.3*sin(2*PI*y/10)", "velocity all set v_vx0 0 0", "run 0 post no"});
  };
  {
    // deleted and not defined again: an error naming the hold and the group
    Lmp l;
    scene(l);
    l.cmds({"group res delete", "group other region low"});
    std::string msg = "(no error)";
    try {
      l.cmd("run 2 post no");
    } catch (LAMMPS_NS::LAMMPSException &e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find("fix hypdiff/fluid fl hold u: group 'res' does not exist"), std::string::npos) << msg;
  }
  {
    // defined again (another region) after a new group took its slot: the new res is held
    Lmp l;
    scene(l);
    l.cmds({"group res delete", "group other region low", "group res region high",
            "fix keep all store/state 0 d_u", "run 20 post no"});
    auto *keep = l.lmp->modify->get_fix_by_id("keep");
    int flag, cols;
    const int iu = l.lmp->atom->find_custom("u", flag, cols);
    const int res = l.lmp->group->bitmask[l.lmp->group->find("res")];
    const int other = l.lmp->group->bitmask[l.lmp->group->find("other")];
    double res_du = 0.0, other_du = 0.0;
    for (int i = 0; i < l.lmp->atom->nlocal; ++i) {
      const double du = std::fabs(l.lmp->atom->dvector[iu][i] - keep->vector_atom[i]);
      if (l.lmp->atom->mask[i] & res) res_du = std::max(res_du, du);
      if (l.lmp->atom->mask[i] & other) other_du = std::max(other_du, du);
    }
    EXPECT_EQ(res_du, 0.0);
    EXPECT_GT(other_du, 1e-4);
  }
}

// the held u stays against the conduction of a diffusion channel too (the channel changes u
// itself, outside the fluid's KDK: before session 8 it diffused the reservoir of mti case 5, by
// 0.55 here), hyperbolic and parabolic with RKL2 stages; the free atoms still conduct
class HoldWithChannel : public ::testing::TestWithParam<const char *> {};
TEST_P(HoldWithChannel, ReservoirKeepsItsValueAgainstTheDiffusion)
{
  const HoldResult r = run_hold({std::string("fix cond all hypdiff/diffusion kappa_par 0.5 align isotropic ") + GetParam()});
  EXPECT_EQ(r.held_du, 0.0);
  EXPECT_GT(r.held_dx, 1e-3);
  EXPECT_GT(r.free_du, 1e-3);    // the jump conducts in the free atoms
}
INSTANTIATE_TEST_SUITE_P(Closures, HoldWithChannel,
                         ::testing::Values("tau 0.1", "mode parabolic sts rkl2", "tau 0.1 pairs fused"));

// a point blast on the test glass: the hot centre empties and its h grows past the first
// cutoff; returns the final positions (by tag) and the cutoff reached
namespace {
struct BlastResult {
  std::vector<double> x;
  double cutoff0 = 0.0, cutoff = 0.0;
};
BlastResult run_blast(const std::string &cutoff_args, const std::vector<std::string> &extra = {})
{
  Lmp l;
  read_glass(l);
  l.cmds({"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes",
          "fix fl all hypdiff/fluid integrate yes"});
  l.cmds(extra);
  l.cmds({"pair_style hypdiff/hydro recon no density mass neighbors 64 gradient sph " + cutoff_args, "pair_coeff * *",
          "variable u0 atom 1e-4+50*exp(-((x-5)^2+(y-5)^2+(z-5)^2)/2)", "set group all d_u v_u0",
          "velocity all set 0 0 0", "run 0 post no"});
  auto *pair = dynamic_cast<LAMMPS_NS::PairHypDiff *>(l.lmp->force->pair);
  BlastResult res;
  res.cutoff0 = pair->cutoff();
  l.cmd("run 60 post no");
  res.cutoff = pair->cutoff();
  const int n = l.lmp->atom->nlocal;
  res.x.assign(3 * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) res.x[3 * (l.lmp->atom->tag[i] - 1) + d] = l.lmp->atom->x[i][d];
  return res;
}
}    // namespace

TEST(Hydro, CutoffAutoGrowsDuringARun)
{
  const BlastResult grown = run_blast("cutoff auto 1.15");
  EXPECT_GT(grown.cutoff, 1.3 * grown.cutoff0) << "the blast centre's support outgrows the first cutoff";
  // the same run with a cutoff that is large enough from the start: the same pairs interact,
  // the h solves differ by their tolerance (1e-6) only
  const BlastResult fixed = run_blast("cutoff " + std::to_string(1.2 * grown.cutoff));
  double dmax = 0.0;
  for (std::size_t k = 0; k < grown.x.size(); ++k) {
    const double d = std::fabs(grown.x[k] - fixed.x[k]);
    dmax = std::max(dmax, std::min(d, 10.0 - d));    // periodic box of side 10
  }
  std::printf("cutoff auto grew %.4f -> %.4f; max |x_grown - x_fixed| = %.3e\n", grown.cutoff0,
              grown.cutoff, dmax);
  EXPECT_LT(dmax, 1e-6);
}

TEST(Hydro, CutoffGrowthRefusedWithForeignListsThenClearError)
{
  // another style's neighbour list (compute coord/atom): the cutoff cannot grow in the run, the
  // run stops with the error naming the atom and the cutoff to set
  const std::vector<std::string> setup = {"units lj", "atom_style atomic", "atom_modify map array",
                                          "boundary p p p", "read_data " + GLASS};
  const std::string msg = error_of(
      setup, {"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes",
              "fix fl all hypdiff/fluid integrate yes", "compute cn all coord/atom cutoff 1.0",
              "dump d all custom 1 /dev/null id c_cn", "pair_style hypdiff/hydro recon no density mass neighbors 64 gradient sph cutoff auto 1.15",
              "pair_coeff * *", "variable u0 atom 1e-4+50*exp(-((x-5)^2+(y-5)^2+(z-5)^2)/2)",
              "set group all d_u v_u0", "run 60 post no"});
  EXPECT_NE(msg.find("beyond the neighbour cutoff"), std::string::npos) << msg;
  std::printf("%s\n", msg.c_str());
}

// ---- the physical shear viscosity module (nu, hypdiff_viscosity_ns.h) ----

// nu 0 is no module: the loop instance without it, the same forces and rates to the bit as a
// pair style without the keyword; nu > 0 changes them
TEST(ShearViscosity, NuZeroIsTheHydroWithoutTheModule)
{
  const auto forces = state_after_five_steps;
  EXPECT_EQ(forces("nu 0"), forces(""));
  EXPECT_NE(forces("nu 0.1"), forces(""));
}

// A shear wave v_z = A sin(k x) on the 10^3 test glass (10 per wavelength), u uniform: the
// projected amplitude decays at nu k^2 (exact), with the inviscid control's own rate subtracted;
// the rate is within 8 % (the glass's error of the Brookshaw Laplacian at 64 neighbours and 10
// per wavelength; examples/shear_viscosity measures it against resolution and neighbour number)
namespace {
double shear_rate(double nu, double t_end, double *dt_out = nullptr)
{
  Lmp l;
  read_glass(l);
  l.cmds({"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes", "fix fl all hypdiff/fluid integrate yes",
          "pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 gradient lesph recon yes nu " +
              std::to_string(nu),
          "pair_coeff * *", "set group all d_u 0.9", "variable vz0 atom 1e-3*sin(2*PI*x/10)",
          "velocity all set 0 0 v_vz0", "variable proj atom 2*vz*sin(2*PI*x/10)/1e-3",
          "compute a all reduce ave v_proj", "thermo_style custom step time dt c_a", "run 0 post no"});
  if (dt_out) *dt_out = l.eval("dt");
  double st = 0.0, stt = 0.0;
  while (l.eval("time") < t_end) {
    l.cmd("run 2 post no");
    const double t = l.eval("time"), a = l.eval("c_a");
    st += t * std::log(a), stt += t * t;
  }
  return -st / stt;
}
}    // namespace

TEST(ShearViscosity, ShearWaveDecaysAtNuKSquared)
{
  const double nu = 0.5, k = 2.0 * M_PI / 10.0, t_end = 1.0 / (nu * k * k);
  const double s = shear_rate(nu, t_end), s0 = shear_rate(0.0, t_end);
  const double err = (s - s0) / (nu * k * k) - 1.0;
  std::printf("[ MEASURE  ] shear wave, nu %.2f, 10 per wavelength: rate %.5f, control %.5f, nu k^2 %.5f: "
              "error %+.2f %%\n", nu, s, s0, nu * k * k, 100.0 * err);
  EXPECT_LT(std::fabs(err), 0.08);
  EXPECT_LT(std::fabs(s0), 0.1 * nu * k * k);    // the scheme's own damping is small beside it
}

// the viscosity's explicit rate is in the step limit: with nu large the step is set by it and
// halves when nu doubles (lambda dt = 0.8 at the default courant 0.4)
TEST(ShearViscosity, ExplicitRateIsInTheStepLimit)
{
  double dt1 = 0.0, dt2 = 0.0, dt0 = 0.0;
  shear_rate(50.0, 0.0, &dt1);
  shear_rate(100.0, 0.0, &dt2);
  shear_rate(0.0, 0.0, &dt0);
  std::printf("[ MEASURE  ] step: nu 0 %.4e, nu 50 %.4e, nu 100 %.4e\n", dt0, dt1, dt2);
  EXPECT_LT(dt1, 0.1 * dt0);
  EXPECT_NEAR(dt1 / dt2, 2.0, 1e-6);
}

struct BadHydro {
  const char *name;
  std::vector<std::string> commands;
  const char *expect;
};
class HydroBadInputs : public ::testing::TestWithParam<BadHydro> {};

TEST_P(HydroBadInputs, GiveAClearError)
{
  const auto &b = GetParam();
  const std::vector<std::string> setup = {"units lj", "atom_style atomic", "atom_modify map array",
                                          "boundary p p p", "read_data " + GLASS};
  const std::string msg = error_of(setup, b.commands);
  EXPECT_NE(msg.find(b.expect), std::string::npos) << b.name << ": got '" << msg << "'";
}

INSTANTIATE_TEST_SUITE_P(
    Hydro, HydroBadInputs,
    ::testing::Values(
        BadHydro{"gamma", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass gamma 1"},
                 "gamma must be > 1"},
        BadHydro{"av_alpha", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass av_alpha -1"},
                 "av_alpha must be >= 0"},
        BadHydro{"av_beta", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass av_beta -1"},
                 "av_beta must be >= 0"},
        BadHydro{"courant_force", {"fix f all hypdiff/fluid integrate yes courant_force 0"},
                 "courant_force must be > 0"},
        BadHydro{"respa",
                 {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass", "pair_coeff * *",
                  "set group all d_u 1", "run_style respa 2 2", "run 0"},
                 "does not support run_style respa"},
        BadHydro{"courant", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass courant 0"},
                 "courant must be > 0"},
        BadHydro{"av_switch", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass av_switch cullen"},
                 "av_switch: unknown value 'cullen' (allowed: balsara, none, gasoline2)"},
        BadHydro{"av_alpha_max", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass av_alpha_max 0"},
                 "av_alpha_max must be > 0, got 0"},
        BadHydro{"av_decay", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass av_decay -0.1"},
                 "av_decay must be > 0, got -0.1"},
        BadHydro{"gasoline2_before_fluid", {"pair_style hypdiff/hydro recon no density mass av_switch gasoline2"},
                 "av_switch gasoline2: define fix hypdiff/fluid before the pair style"},
        BadHydro{"nu", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass nu -0.5"},
                 "nu must be >= 0, got -0.5"},
        BadHydro{"nu_overflow",
                 {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass nu 1e308",
                  "pair_coeff * *", "set group all d_u 1", "variable vz atom 0.1*sin(2*PI*x/10)",
                  "velocity all set 0 0 v_vz", "run 1"},
                 "has a non-finite physical viscosity rate sum_j c_ij = inf (nu = 1e+308 is too large"},
        // fix hypdiff/diffusion pairs fused: a hyperbolic channel of u in a moving gas of the hydro only
        BadHydro{"fused_static",
                 {"fix f all hypdiff/fluid static yes", "pair_style hypdiff neighbors 64", "pair_coeff * *",
                  "set group all d_u 1", "fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic pairs fused",
                  "run 0 post no"},
                 "pairs fused: the particles are static"},
        BadHydro{"fused_parabolic", {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic align isotropic pairs fused"},
                 "pairs fused needs mode hyperbolic"},
        BadHydro{"fused_sts", {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic sts rkl2 align isotropic pairs fused"},
                 "pairs fused needs mode hyperbolic"},
        BadHydro{"fused_field",
                 {"fix c all property/atom d_c ghost yes",
                  "fix d all hypdiff/diffusion field c kappa_par 1 tau 1 align isotropic pairs fused"},
                 "pairs fused needs field u"},
        BadHydro{"fused_no_module",
                 {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff neighbors 64", "pair_coeff * *",
                  "set group all d_u 1", "fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic pairs fused",
                  "run 0 post no"},
                 "pairs fused: pair_style hypdiff cannot run the channel: it has no pair loop with modules"},
        BadHydro{"unknown_keyword", {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass viscosity 1"},
                 "gamma, av_alpha, av_beta, av_switch, av_soft, av_alpha_max, av_decay, recon, courant"},
        BadHydro{"static_hydro",
                 {"fix f all hypdiff/fluid static yes", "pair_style hypdiff/hydro recon no density mass", "pair_coeff * *",
                  "set group all d_u 1", "run 0"},
                 "needs moving particles"},
        BadHydro{"hydro_without_integrate",
                 {"fix f all hypdiff/fluid", "pair_style hypdiff/hydro recon no density mass", "pair_coeff * *",
                  "set group all d_u 1", "fix nve all nve", "run 0"},
                 "needs fix hypdiff/fluid integrate yes"},
        BadHydro{"integrate_static", {"fix f all hypdiff/fluid static yes integrate yes"},
                 "integrate yes moves particles and needs static no"},
        BadHydro{"dt_value", {"fix f all hypdiff/fluid integrate yes dt sometimes"},
                 "dt: unknown value 'sometimes' (allowed: auto, fixed)"},
        BadHydro{"hold_group", {"fix f all hypdiff/fluid integrate yes hold u nosuchgroup"},
                 "hold u: group 'nosuchgroup' does not exist"},
        BadHydro{"hold_needs_integrate", {"fix f all hypdiff/fluid hold u all"}, "hold needs integrate yes"},
        BadHydro{"hold_field",
                 {"fix f all hypdiff/fluid integrate yes hold B all", "pair_style hypdiff/hydro recon no density mass", "pair_coeff * *",
                  "set group all d_u 1", "run 0"},
                 "hold B: not a field this fluid evolves (declared: u)"},
        BadHydro{"u_zero",
                 {"fix f all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass", "pair_coeff * *",
                  "set group all d_u 1", "set atom 77 d_u 0", "run 0"},
                 "atom 77 needs u > 0"}),
    [](const auto &info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------------
// issue 23: a bad or absurd value on one atom is named on that atom (hydro without MHD). Before,
// each named its neighbour 234 or 663: "the artificial viscosity overflows: av_alpha = 1 or
// av_beta = 2 is too large" for a velocity of 1e150, "non-finite force or du/dt (u or B too
// large?)" for u = 1e300, a mass of 1e300 or (density number) of 1e-300.
// ---------------------------------------------------------------------------------------------

namespace {
std::vector<std::string> shear_gas(const std::string &pair_extra)
{
  return {"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
          "fix m all property/atom rmass ghost yes", "read_data " + GLASS, "set group all mass 1.0",
          "neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes", "fix fl all hypdiff/fluid integrate yes",
          "pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 gradient lesph recon yes cutoff auto 1.6 " +
              pair_extra,
          "pair_coeff * *", "variable u0 atom 1.0+0.5*sin(2*PI*x/lx)*cos(2*PI*y/ly)", "set group all d_u v_u0",
          "variable vx0 atom 0.3*sin(2*PI*y/ly)", "velocity all set v_vx0 0 0"};
}
}    // namespace

struct HydroBadValue {
  const char *name, *pair_extra;
  std::vector<std::string> cmds;
  std::vector<std::string> expect;
};
class HydroBadValues : public ::testing::TestWithParam<HydroBadValue> {};
TEST_P(HydroBadValues, AreNamedOnTheirAtom)
{
  const auto &c = GetParam();
  const std::string msg = error_of(shear_gas(c.pair_extra), c.cmds);
  for (const auto &e : c.expect) EXPECT_NE(msg.find(e), std::string::npos) << c.name << ": '" << e << "' in " << msg;
}
INSTANTIATE_TEST_SUITE_P(
    Hydro, HydroBadValues,
    ::testing::Values(
        HydroBadValue{"huge_velocity", "", {"set atom 17 vx 1e150", "run 5 post no"},
                      {"atom 17 has a velocity v = (1e+150, 0, 0) for which the artificial viscosity with atom"}},
        HydroBadValue{"huge_u", "", {"set atom 17 d_u 1e300", "run 5 post no"},
                      {"atom 17 has u = 1e+300", "the pressure force"}},
        HydroBadValue{"huge_mass", "", {"set atom 17 mass 1e300", "run 5 post no"}, {"atom 17 has a mass m = 1e+300"}},
        HydroBadValue{"tiny_mass_number_density", "density number", {"set atom 17 mass 1e-300", "run 5 post no"},
                      {"atom 17 has a density d_rho = ", "(mass 1e-300) for which the artificial viscosity"}},
        HydroBadValue{"huge_av_beta_is_still_the_keyword", "av_beta 1e300",
                      {"velocity all create 1.0 4928", "run 5 post no"},
                      {"the artificial viscosity overflows: av_alpha = 1 or av_beta = 1e+300 is too large"}}),
    [](const auto &info) { return std::string(info.param.name); });

TEST(Hydro, NonFiniteVelocityIsNamedOnItsAtom)
{
  Lmp l;
  l.cmds(shear_gas(""));
  l.cmd("run 0 post no");
  const int i = l.lmp->atom->map(17);
  ASSERT_GE(i, 0);
  l.lmp->atom->v[i][2] = std::nan("");
  std::string msg = "(no error)";
  try {
    l.cmd("run 1 post no");
  } catch (LAMMPS_NS::LAMMPSException &e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("pair_style hypdiff/hydro: atom 17 has a non-finite velocity v = ("), std::string::npos) << msg;
}

// ---------------------------------------------------------------------------------------------
// fix hypdiff/diffusion pairs fused (issue 22): the channel as a module of the hydro's pair loop
// ---------------------------------------------------------------------------------------------

namespace {
const std::string FUSED = "fix d all hypdiff/diffusion kappa_par 0.3 tau 0.5 align isotropic";
struct FusedCase {
  const char *name, *pair_args, *fix_args;
};
}    // namespace

// the pair terms conserve momentum to round-off and the energy sum m (v^2/2 + u) to the KDK's
// time error (the channel's du/dt is antisymmetric per pair; the fluid integrates it), as the
// hydro alone (HydroConservation) and as pairs shared
class FusedConservation : public ::testing::TestWithParam<FusedCase> {};
TEST_P(FusedConservation, MomentumToRoundOffEnergyToTimeError)
{
  const auto &c = GetParam();
  double err[2];
  for (int k = 0; k < 2; ++k) {
    Lmp l;
    read_glass(l);
    l.cmds({"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes", "fix fl all hypdiff/fluid integrate yes",
            std::string("pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6 ") + c.pair_args,
            "pair_coeff * *", "variable u0 atom 1.0+0.5*sin(2*PI*x/10)*cos(2*PI*y/10)+(z>5)", "set group all d_u v_u0",
            "variable vx0 atom 0.3*sin(2*PI*y/10)", "variable vy0 atom 0.2*cos(2*PI*z/10)",
            "variable vz0 atom 0.1*sin(2*PI*x/10)", "velocity all set v_vx0 v_vy0 v_vz0",
            FUSED + " " + c.fix_args + (k ? " pairs fused" : " pairs shared"),
            "variable mvx atom mass*vx", "variable mvy atom mass*vy", "variable mvz atom mass*vz",
            "variable e atom mass*(0.5*(vx*vx+vy*vy+vz*vz)+d_u)", "compute p all reduce sum v_mvx v_mvy v_mvz v_e",
            "thermo_style custom step dt c_p[*]", "run 0 post no"});
    const double p0[3] = {l.eval("c_p[1]"), l.eval("c_p[2]"), l.eval("c_p[3]")};
    const double e0 = l.eval("c_p[4]");
    l.cmd("run 40 post no");
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(l.eval("c_p[" + std::to_string(d + 1) + "]"), p0[d], 1e-12) << c.name << " dim " << d;
    err[k] = (l.eval("c_p[4]") - e0) / e0;
    EXPECT_GT(l.eval("time"), 0.5) << c.name;
    EXPECT_GT(l.eval("f_d[8]"), 39.0) << c.name;    // the channel ran (steps done)
  }
  std::printf("[ MEASURE  ] %s: energy error over 40 steps: shared %.3e, fused %.3e\n", c.name, err[0], err[1]);
  EXPECT_LT(std::fabs(err[1]), 2e-3) << c.name;
  EXPECT_LT(std::fabs(err[1]), 3.0 * std::fabs(err[0]) + 1e-6) << c.name;
}
INSTANTIATE_TEST_SUITE_P(
    Fused, FusedConservation,
    ::testing::Values(FusedCase{"lesph_recon", "gradient lesph recon yes", ""},
                      FusedCase{"gdsph", "gradient sph recon no", ""},
                      FusedCase{"lesph_recon_sph_slopes", "gradient lesph recon yes", "recon_gradient sph"},
                      FusedCase{"lesph_conjugate_extrema", "gradient lesph recon no", "divergence conjugate diss_select extrema"},
                      FusedCase{"gdsph_aligned_own", "gradient sph recon yes", "diss_aligned yes dtensor own volume rhoi pair_density own"},
                      FusedCase{"lesph_recon_nu", "gradient lesph recon yes nu 0.2", ""}),
    [](const auto &info) { return std::string(info.param.name); });

// Two modules in one visit (ModulePack: nu and a fused channel): the channel adds no force, so
// the forces are those of the viscosity alone (to round-off: a pack with the channel forms gbar
// from its one-sided parts); du/dt is the viscosity run's plus the channel run's minus the plain
// hydro's, to round-off; the step limit is the smaller of the two (nu 2: the viscosity's binds)
TEST(FusedChannel, ViscosityAndChannelInOneVisit)
{
  struct Out {
    std::vector<double> f, du;
    double dt;
  };
  auto run = [](bool nu, bool channel) {
    Lmp l;
    read_glass(l);
    l.cmds({"neighbor 0.5 bin", "fix fl all hypdiff/fluid integrate yes",
            std::string("pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6 "
                        "gradient lesph recon yes") + (nu ? " nu 2.0" : ""),
            "pair_coeff * *", "variable u0 atom 1.0+0.5*sin(2*PI*x/10)+(z>5)", "set group all d_u v_u0",
            "variable vx0 atom 0.3*sin(2*PI*y/10)", "velocity all set v_vx0 0 0"});
    if (channel) l.cmd(FUSED + " pairs fused");
    l.cmd("run 0 post no");
    auto *pair = dynamic_cast<LAMMPS_NS::PairHypDiffHydro *>(l.lmp->force->pair);
    Out o;
    for (int i = 0; i < l.lmp->atom->nlocal; ++i) {
      for (int d = 0; d < 3; ++d) o.f.push_back(l.lmp->atom->f[i][d]);
      o.du.push_back(pair->dudt_hydro[i]);
    }
    o.dt = l.eval("dt");
    return o;
  };
  const Out both = run(true, true), visc = run(true, false), chan = run(false, true), plain = run(false, false);
  double fworst = 0.0, fscale = 0.0, visc_part = 0.0;
  for (size_t k = 0; k < both.f.size(); ++k) {
    fworst = std::max(fworst, std::fabs(both.f[k] - visc.f[k]));
    fscale = std::max(fscale, std::fabs(visc.f[k]));
    visc_part = std::max(visc_part, std::fabs(visc.f[k] - plain.f[k]));
  }
  EXPECT_LT(fworst, 1e-13 * fscale);
  EXPECT_GT(visc_part, 1e-3 * fscale);    // the viscosity acts
  double worst = 0.0, scale = 0.0, chan_part = 0.0;
  for (size_t i = 0; i < both.du.size(); ++i) {
    worst = std::max(worst, std::fabs(both.du[i] - (visc.du[i] + chan.du[i] - plain.du[i])));
    scale = std::max(scale, std::fabs(both.du[i]));
    chan_part = std::max(chan_part, std::fabs(chan.du[i] - plain.du[i]));
  }
  std::printf("[ MEASURE  ] nu + fused channel: forces vs nu alone %.2e of %.3e; du/dt vs the sum of the single "
              "modules: %.2e of %.3e (channel part up to %.3e); dt %.6g (nu alone %.6g, channel alone %.6g)\n",
              fworst, fscale, worst, scale, chan_part, both.dt, visc.dt, chan.dt);
  EXPECT_GT(chan_part, 1e-3 * scale);    // the channel acts
  EXPECT_LT(worst, 1e-12 * scale);
  EXPECT_DOUBLE_EQ(both.dt, std::min(visc.dt, chan.dt));
  EXPECT_LT(visc.dt, 0.9 * plain.dt);    // the viscosity's explicit limit binds: the pack applies it
}

// the jump clamp's statistics (output elements 6, 7) are counted with pairs fused too: over five
// steps of the same scene the fractions agree with pairs shared's (the two schemes differ by
// O(dt) in u, and fused also counts the set-up evaluation) to a few per cent
TEST(FusedChannel, ClampStatisticsCounted)
{
  auto fractions = [](const std::string &pairs) {
    Lmp l;
    read_glass(l);
    l.cmds({"neighbor 0.5 bin", "fix fl all hypdiff/fluid integrate yes",
            "pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6 gradient lesph recon yes",
            "pair_coeff * *", "variable u0 atom 1.0+0.5*sin(2*PI*x/10)+(z>5)", "set group all d_u v_u0",
            "variable vx0 atom 0.3*sin(2*PI*y/10)", "velocity all set v_vx0 0 0", FUSED + " pairs " + pairs,
            "run 5 post no"});
    return std::vector<double>{l.eval("f_d[6]"), l.eval("f_d[7]")};
  };
  const auto shared = fractions("shared"), fused = fractions("fused");
  std::printf("[ MEASURE  ] clamp fractions zeroed / capped: shared %.4f / %.4f, fused %.4f / %.4f\n", shared[0],
              shared[1], fused[0], fused[1]);
  EXPECT_GT(shared[0] + shared[1], 0.01);    // the clamp acts on this field
  EXPECT_NEAR(fused[0], shared[0], 0.05 * shared[0]);
  EXPECT_NEAR(fused[1], shared[1], 0.05 * shared[1] + 0.002);
}

// in a gas at rest the hydro's pair terms vanish (v_ij = 0): the pair loop's du/dt is the
// channel's alone, and sum m du/dt = 0 to round-off (sum m u kept by the channel)
TEST(FusedChannel, SumOfMassTimesUKeptAtRest)
{
  Lmp l;
  read_glass(l);
  l.cmds({"neighbor 0.5 bin", "fix fl all hypdiff/fluid integrate yes",
          "pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6", "pair_coeff * *",
          "variable u0 atom 1.0+0.5*sin(2*PI*x/10)+(z>5)", "set group all d_u v_u0", "velocity all set 0 0 0",
          FUSED + " pairs fused", "run 0 post no"});
  auto *pair = dynamic_cast<LAMMPS_NS::PairHypDiffHydro *>(l.lmp->force->pair);
  ASSERT_NE(pair, nullptr);
  double s = 0.0, sabs = 0.0;
  for (int i = 0; i < l.lmp->atom->nlocal; ++i) {
    const double m = pair->mass_of(i);
    s += m * pair->dudt_hydro[i];
    sabs += std::fabs(m * pair->dudt_hydro[i]);
  }
  std::printf("[ MEASURE  ] at rest: sum m du/dt = %.3e of sum |m du/dt| = %.3e\n", s, sabs);
  EXPECT_GT(sabs, 1e-3);
  EXPECT_LT(std::fabs(s), 1e-13 * sabs);
}

// the same scene with pairs shared and pairs fused at a fixed step: their difference is O(dt)
// (pairs shared updates u by forward Euler in post_force, pairs fused through the fluid's KDK
// with the predicted flux), at rest and in a moving gas; halving the step halves it
TEST(FusedChannel, AgreesWithSharedToFirstOrderInTheStep)
{
  auto run = [](const std::string &pairs, double vel, double dt) {
    Lmp l;
    read_glass(l);
    l.cmds({"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes", "fix fl all hypdiff/fluid integrate yes dt fixed",
            "timestep " + std::to_string(dt),
            "pair_style hypdiff/hydro recon no density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6", "pair_coeff * *",
            "variable u0 atom 1.0+0.5*sin(2*PI*x/10)", "set group all d_u v_u0",
            "variable vx0 atom " + std::to_string(vel) + "*sin(2*PI*y/10)", "velocity all set v_vx0 0 0",
            FUSED + " pairs " + pairs, "run " + std::to_string(static_cast<int>(std::lround(2.0 / dt))) + " post no"});
    std::vector<double> u(l.lmp->atom->natoms);
    int flag, cols;
    const int iu = l.lmp->atom->find_custom("u", flag, cols);
    for (int i = 0; i < l.lmp->atom->nlocal; ++i) u[l.lmp->atom->tag[i] - 1] = l.lmp->atom->dvector[iu][i];
    return u;
  };
  for (double vel : {0.0, 0.3}) {
    double diff[2];
    for (int k = 0; k < 2; ++k) {
      const double dt = k ? 0.05 : 0.1;
      const auto a = run("shared", vel, dt), b = run("fused", vel, dt);
      diff[k] = 0.0;
      for (size_t i = 0; i < a.size(); ++i) diff[k] = std::max(diff[k], std::fabs(a[i] - b[i]));
    }
    std::printf("[ MEASURE  ] v %.1f: max |u_fused - u_shared| dt 0.1 %.3e, dt 0.05 %.3e (ratio %.2f)\n", vel, diff[0],
                diff[1], diff[0] / diff[1]);
    EXPECT_GT(diff[1], 0.0);
    EXPECT_LT(diff[1], 3e-3);
    EXPECT_GT(diff[0] / diff[1], 1.7);
  }
}

// a run continued (run 10, run 10) is the run of 20 steps to round-off: the set-up evaluation of
// the second run keeps the predicted flux of the last step (as the fluid keeps its predicted
// state). Measured: 4e-16 (the hydro alone 1.8e-15, from the set-up's rebuilt lists; pairs
// shared 9e-5, its set-up recomputes G from u^n)
TEST(FusedChannel, ContinuedRunIsTheSameRun)
{
  auto run = [](const std::vector<std::string> &runs) {
    Lmp l;
    read_glass(l);
    l.cmds({"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes", "fix fl all hypdiff/fluid integrate yes",
            "pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6", "pair_coeff * *",
            "variable u0 atom 1.0+0.5*sin(2*PI*x/10)", "set group all d_u v_u0",
            "variable vx0 atom 0.3*sin(2*PI*y/10)", "velocity all set v_vx0 0 0", FUSED + " pairs fused"});
    l.cmds(runs);
    std::vector<double> u(l.lmp->atom->natoms);
    int flag, cols;
    const int iu = l.lmp->atom->find_custom("u", flag, cols);
    for (int i = 0; i < l.lmp->atom->nlocal; ++i) u[l.lmp->atom->tag[i] - 1] = l.lmp->atom->dvector[iu][i];
    return u;
  };
  const auto one = run({"run 20 post no"}), two = run({"run 10 post no", "run 10 post no"});
  double diff = 0.0;
  for (size_t i = 0; i < one.size(); ++i) diff = std::max(diff, std::fabs(one[i] - two[i]));
  EXPECT_LT(diff, 1e-13);
}

// unfix of a fused channel: the hydro's loop runs without it (no call into the deleted fix), and
// the hydro alone is then the hydro without a channel
TEST(FusedChannel, UnfixLeavesTheHydroAlone)
{
  Lmp l;
  read_glass(l);
  l.cmds({"neighbor 0.5 bin", "fix fl all hypdiff/fluid integrate yes",
          "pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6", "pair_coeff * *",
          "variable u0 atom 1.0+0.5*sin(2*PI*x/10)", "set group all d_u v_u0", FUSED + " pairs fused",
          "run 5 post no", "unfix d"});
  EXPECT_NO_THROW(l.cmd("run 5 post no"));
  EXPECT_GT(l.eval("time"), 0.0);
}
