// Tests of the SPH-HYPDIFF styles inside a LAMMPS instance (one MPI rank; the rank-count and
// restart checks are script tests, see CMakeLists.txt).
#include "atom.h"
#include "compute.h"
#include "exceptions.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "pair_hypdiff.h"
#include "variable.h"
#include "lmp_fixture.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

// ---------------------------------------------------------------------------------------------
// Density of a uniform lattice, every kernel, 64 neighbours
// ---------------------------------------------------------------------------------------------

class LatticeDensity : public ::testing::TestWithParam<std::pair<const char *, double>> {};

TEST_P(LatticeDensity, WithinToleranceOfExact)
{
  const auto [kernel, tol] = GetParam();
  Lmp l;
  make_lattice(l, 10);
  l.cmds({"fix fl all hypdiff/fluid static yes",
          std::string("pair_style hypdiff kernel ") + kernel + " neighbors 64", "pair_coeff * *",
          "compute st all hypdiff/stats", "run 0"});
  const double err = l.stat(1) - 1.0;
  std::printf("[ MEASURE  ] lattice density error %-12s at 64 neighbours: %+.4f %%\n", kernel,
              100.0 * err);
  EXPECT_LT(std::fabs(err), tol);
  EXPECT_LT(l.stat(2), 1e-6);    // every lattice site is equivalent (up to htol = 1e-6)
}

// 0.5 % for all but Wendland C6, which measures +0.71 % at 64 neighbours with the Dehnen & Aly
// self-correction (C6 is the widest kernel: 64 neighbours under-resolve it); see the C6 test below.
INSTANTIATE_TEST_SUITE_P(Kernels, LatticeDensity,
                         ::testing::Values(std::make_pair("cubic", 0.005),
                                           std::make_pair("quintic", 0.005),
                                           std::make_pair("wendland/c2", 0.005),
                                           std::make_pair("wendland/c4", 0.005),
                                           std::make_pair("wendland/c6", 0.0075)));

TEST(LatticeDensity, WendlandC6ConvergesWithNeighbourNumber)
{
  double err[2];
  int k = 0;
  for (int n : {64, 200}) {
    Lmp l;
    make_lattice(l, 12);
    l.cmds({"fix fl all hypdiff/fluid static yes",
            "pair_style hypdiff kernel wendland/c6 neighbors " + std::to_string(n),
            "pair_coeff * *", "compute st all hypdiff/stats", "run 0"});
    err[k++] = std::fabs(l.stat(1) - 1.0);
  }
  std::printf("[ MEASURE  ] wendland/c6 lattice density error: 64 ngb %.4f %%, 200 ngb %.4f %%\n",
              100 * err[0], 100 * err[1]);
  EXPECT_LT(err[1], 0.005);
  EXPECT_LT(err[1], err[0]);
}

TEST(LatticeDensity, SelfCorrectionMattersForWendland)
{
  Lmp l;
  make_lattice(l, 10);
  l.cmds({"fix fl all hypdiff/fluid static yes",
          "pair_style hypdiff kernel wendland/c2 neighbors 64 selfcorr no", "pair_coeff * *",
          "compute st all hypdiff/stats", "run 0"});
  EXPECT_GT(l.stat(1) - 1.0, 0.01);    // uncorrected Wendland C2 overestimates by ~1.5 %
}

// ---------------------------------------------------------------------------------------------
// Neighbour numbers on a glass
// ---------------------------------------------------------------------------------------------

class GlassNeighbours : public ::testing::TestWithParam<int> {};

TEST_P(GlassNeighbours, SmoothDefinitionHitsTargetWithinTolerance)
{
  const int n = GetParam();
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid static yes",
          "pair_style hypdiff kernel wendland/c4 neighbors " + std::to_string(n) + " htol 1e-8",
          "pair_coeff * *", "compute st all hypdiff/stats", "run 0"});
  EXPECT_NEAR(l.stat(3), n, 1e-8 * n);
  EXPECT_NEAR(l.stat(4), n, 1e-8 * n);
  std::printf("[ MEASURE  ] glass %d neighbours: N_eff %.8g..%.8g, particles inside 2h %g..%g, "
              "std(rho)/rho %.3e, max h evaluations %g\n",
              n, l.stat(3), l.stat(4), l.stat(9), l.stat(10), l.stat(2), l.stat(13));
}

TEST_P(GlassNeighbours, CountDefinitionIsExact)
{
  const int n = GetParam();
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid static yes",
          "pair_style hypdiff kernel wendland/c4 hdef count neighbors " + std::to_string(n),
          "pair_coeff * *", "compute st all hypdiff/stats", "run 0"});
  EXPECT_EQ(l.stat(3), n);
  EXPECT_EQ(l.stat(4), n);
  EXPECT_EQ(l.stat(10), n - 1);    // the N-th neighbour sits on the support edge
}

INSTANTIATE_TEST_SUITE_P(Targets, GlassNeighbours, ::testing::Values(32, 64, 128));

TEST(Glass, QualityOfTheShippedGlass)
{
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid static yes", "pair_style hypdiff kernel wendland/c4 neighbors 64",
          "pair_coeff * *", "compute st all hypdiff/stats", "run 0"});
  std::printf("[ MEASURE  ] glass_10 std(rho)/mean(rho) = %.4e, mean rho = %.6f\n", l.stat(2),
              l.stat(1));
  EXPECT_LT(l.stat(2), 5e-3);
  EXPECT_NEAR(l.stat(1), 1.0, 0.01);
  EXPECT_EQ(l.stat(11), 0);    // no correction-matrix fallback on a glass
  EXPECT_LT(l.stat(12), 2.0);
}

// ---------------------------------------------------------------------------------------------
// Linear exactness of the LESPH gradient on a glass
// ---------------------------------------------------------------------------------------------

namespace {
// max relative error of the gradient of u = 2x - 3y + 0.5z over particles whose kernel support
// does not cross the periodic boundary (where the linear field is discontinuous)
double linear_gradient_error(const std::string &gradient, const std::string &op)
{
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid static yes",
          "pair_style hypdiff kernel wendland/c4 neighbors 64 gradient " + gradient,
          "pair_coeff * *", "variable lin atom 2*x-3*y+0.5*z+10", "set group all d_u v_lin",
          "region inner block 3 7 3 7 3 7", "group inner region inner",
          "compute g inner hypdiff/gradient d_u" + (op.empty() ? "" : " gradient " + op), "run 0"});
  auto *c = l.compute("g");
  c->compute_peratom();
  double worst = 0.0;
  const double g[3] = {2.0, -3.0, 0.5}, gn = std::sqrt(4 + 9 + 0.25);
  int counted = 0;
  for (int i = 0; i < l.lmp->atom->nlocal; ++i) {
    const double *x = l.lmp->atom->x[i];
    if (x[0] < 3 || x[0] > 7 || x[1] < 3 || x[1] > 7 || x[2] < 3 || x[2] > 7) continue;
    const double *d = c->array_atom[i];
    const double e = std::sqrt(std::pow(d[0] - g[0], 2) + std::pow(d[1] - g[1], 2) +
                               std::pow(d[2] - g[2], 2)) / gn;
    worst = std::fmax(worst, e);
    ++counted;
  }
  EXPECT_GT(counted, 30);
  return worst;
}
}    // namespace

TEST(LinearExactness, LesphGradientIsExactToRoundOff)
{
  const double e = linear_gradient_error("lesph", "");
  std::printf("[ MEASURE  ] LESPH gradient of a linear field on the glass: max rel error %.3e\n", e);
  EXPECT_LT(e, 1e-10);
}

TEST(LinearExactness, SphGradientErrorIsReported)
{
  const double e = linear_gradient_error("sph", "");
  std::printf("[ MEASURE  ] SPH difference gradient of a linear field on the glass: max rel error "
              "%.3e\n", e);
  EXPECT_GT(e, 1e-4);    // the plain SPH gradient is not exact on a glass
  EXPECT_LT(e, 0.2);
  // with LESPH geometry, the sph operator is still the uncorrected one
  EXPECT_NEAR(linear_gradient_error("lesph", "sph"), e, 1e-12);
}

// The one gradient pass over any number of components at once (issue 22 §1): sets of fields whose
// counts have no unrolled instance (2, 5, 8, 13 in all) and fields given separately or packed give
// the LESPH gradient of linear fields exactly, and each component's tensor is the one a pass over
// that component alone gives, to the bit (the same sums in the same order)
TEST(LinearExactness, GradientPassOverAnyNumberOfComponents)
{
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid static no", "pair_style hypdiff kernel wendland/c4 neighbors 64 gradient lesph",
          "pair_coeff * *", "run 0 post no"});
  auto *pair = dynamic_cast<LAMMPS_NS::PairHypDiff *>(l.lmp->force->pair);
  ASSERT_NE(pair, nullptr);
  const int nlocal = l.lmp->atom->nlocal, nall = nlocal + l.lmp->atom->nghost;
  double **x = l.lmp->atom->x;
  // component c of every field: g_c . x + c, g_c = (1 + c, 2 - c, 0.5 c) (linear, valid for ghosts
  // in the interior, which sees no periodic image)
  auto grad_of = [](int c) { return std::vector<double>{1.0 + c, 2.0 - c, 0.5 * c}; };
  auto values = [&](int ncomp, int first) {
    std::vector<double> v(static_cast<size_t>(nall) * ncomp);
    for (int i = 0; i < nall; ++i)
      for (int a = 0; a < ncomp; ++a) {
        const auto g = grad_of(first + a);
        v[static_cast<size_t>(i) * ncomp + a] = g[0] * x[i][0] + g[1] * x[i][1] + g[2] * x[i][2] + (first + a);
      }
    return v;
  };
  auto interior = [&](int i) {
    return x[i][0] > 3 && x[i][0] < 7 && x[i][1] > 3 && x[i][1] < 7 && x[i][2] > 3 && x[i][2] < 7;
  };
  // single components, one pass each: the reference
  std::vector<std::vector<double>> single(13);
  for (int c = 0; c < 13; ++c) {
    const auto v = values(1, c);
    single[c].assign(3 * static_cast<size_t>(nlocal), 0.0);
    const LAMMPS_NS::PairHypDiff::GradientField f{v.data(), 1, single[c].data(), 3};
    pair->field_gradients(&f, 1, 0, true);
  }
  // packed sets: {2}, {5}, {8}, {13}, and {3, 2, 8} as three fields (13 components)
  const std::vector<std::vector<int>> sets = {{2}, {5}, {8}, {13}, {3, 2, 8}};
  int checked = 0;
  double worst = 0.0;
  for (const auto &set : sets) {
    std::vector<std::vector<double>> vals, grads;
    std::vector<LAMMPS_NS::PairHypDiff::GradientField> fields;
    int first = 0;
    for (int n : set) {
      vals.push_back(values(n, first));
      grads.emplace_back(static_cast<size_t>(nlocal) * 3 * n, 0.0);
      first += n;
    }
    for (size_t k = 0; k < set.size(); ++k) fields.push_back({vals[k].data(), set[k], grads[k].data(), 3 * set[k]});
    pair->field_gradients(fields.data(), static_cast<int>(fields.size()), 0, true);
    first = 0;
    for (size_t k = 0; k < set.size(); ++k) {
      for (int i = 0; i < nlocal; ++i)
        for (int a = 0; a < set[k]; ++a)
          for (int d = 0; d < 3; ++d) {
            const double got = grads[k][static_cast<size_t>(i) * 3 * set[k] + 3 * a + d];
            ASSERT_EQ(got, single[first + a][3 * static_cast<size_t>(i) + d]) << "set of " << set.size() << " atom " << i;
            if (interior(i)) {
              worst = std::max(worst, std::fabs(got - grad_of(first + a)[d]));
              ++checked;
            }
          }
      first += set[k];
    }
  }
  std::printf("[ MEASURE  ] gradient pass over 2, 5, 8, 13, 3+2+8 components: max error %.2e on linear fields\n", worst);
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 1e-10);
}

TEST(LinearExactness, VelocityDivergenceAndCurl)
{
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid static yes", "pair_style hypdiff kernel wendland/c4 neighbors 64",
          "pair_coeff * *", "variable vx atom 0.3*x-1.0*y+0.2*z", "variable vy atom 0.7*x-0.1*y+0.4*z",
          "variable vz atom -0.5*x+0.9*y+0.6*z", "velocity all set v_vx v_vy v_vz",
          "region inner block 3 7 3 7 3 7", "group inner region inner",
          "compute dv inner hypdiff/gradient v", "run 0"});
  auto *c = l.compute("dv");
  c->compute_peratom();
  const double expect[4] = {0.8, 0.9 - 0.4, 0.2 + 0.5, 0.7 + 1.0};
  double worst = 0.0;
  for (int i = 0; i < l.lmp->atom->nlocal; ++i) {
    const double *x = l.lmp->atom->x[i];
    if (x[0] < 3 || x[0] > 7 || x[1] < 3 || x[1] > 7 || x[2] < 3 || x[2] > 7) continue;
    for (int k = 0; k < 4; ++k) worst = std::fmax(worst, std::fabs(c->array_atom[i][k] - expect[k]));
  }
  EXPECT_LT(worst, 1e-10);
}

// ---------------------------------------------------------------------------------------------
// Masses, static mode, per-atom state
// ---------------------------------------------------------------------------------------------

TEST(Masses, PerAtomMassesScaleDensityButNotH)
{
  Lmp a, b;
  read_glass(a);
  read_glass(b, "fix rm all property/atom rmass ghost yes");
  for (Lmp *l : {&a, &b})
    l->cmds({"fix fl all hypdiff/fluid static yes",
             "pair_style hypdiff kernel wendland/c4 neighbors 64", "pair_coeff * *",
             "compute st all hypdiff/stats"});
  b.cmds({"set group all mass 1.0", "set atom 1*500 mass 3.0", "run 0"});
  a.cmd("run 0");
  // h depends on positions only; rho_b = rho_a where all neighbours are light, larger elsewhere
  EXPECT_NEAR(a.stat(7), b.stat(7), 1e-14);
  EXPECT_NEAR(a.stat(8), b.stat(8), 1e-14);
  EXPECT_GT(b.stat(1), 1.5 * a.stat(1));
  // uniform scaling of all masses scales rho exactly
  b.cmds({"set group all mass 2.0", "run 0"});
  EXPECT_NEAR(b.stat(1), 2.0 * a.stat(1), 1e-12);
  EXPECT_NEAR(b.stat(2), a.stat(2), 1e-12);
}

// issue 23: compute hypdiff/stats summed rho and rho^2: with masses of 1e306 (or rho^2 beyond
// 1e308 from 1e200) it printed inf for the mean and 0 for the spread (inf - inf clamped at 0),
// and with 1e-300 (rho^2 underflows) a zero spread, without a word. The mean and the relative
// spread scale with the masses exactly (to round-off) over the whole range.
TEST(Masses, StatsOfExtremeButFiniteMasses)
{
  auto stats = [](const std::string &mass) {
    Lmp l;
    read_glass(l);
    l.cmds({"mass 1 " + mass, "fix fl all hypdiff/fluid static yes",
            "pair_style hypdiff kernel wendland/c4 neighbors 64", "pair_coeff * *", "compute st all hypdiff/stats",
            "run 0 post no"});
    return std::make_pair(l.stat(1), l.stat(2));
  };
  const auto ref = stats("1.0");
  ASSERT_GT(ref.second, 1e-4);    // the glass has a spread to keep
  for (double m : {1e306, 1e200, 1e-300, 1e-307}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", m);
    const auto s = stats(buf);
    EXPECT_NEAR(s.first / m, ref.first, 1e-12 * ref.first) << m;
    EXPECT_NEAR(s.second, ref.second, 1e-10 * ref.second) << m;
  }
}

// density number: rho_i = m_i n_i, so the volume m/rho = 1/n depends on the positions only
TEST(Masses, NumberDensityKeepsVolumesAcrossAMassJump)
{
  auto make = [](Lmp &l, const char *density, bool jump) {
    read_glass(l, "fix rm all property/atom rmass ghost yes");
    l.cmds({"fix fl all hypdiff/fluid static yes",
            std::string("pair_style hypdiff kernel wendland/c4 neighbors 64 density ") + density,
            "pair_coeff * *", "set group all mass 1.0"});
    if (jump) l.cmds({"region dilute block 5 INF INF INF INF INF units box",
                      "set region dilute mass 1.0e-3"});
    l.cmds({"variable n atom d_rho/mass", "compute nr all reduce min v_n", "compute nR all reduce max v_n",
            "variable rm atom d_rho", "compute rr all reduce max v_rm", "run 0"});
  };
  Lmp equal_number, jump_number, jump_mass, equal_mass;
  make(equal_number, "number", false);
  make(jump_number, "number", true);
  make(jump_mass, "mass", true);
  make(equal_mass, "mass", false);
  // equal masses: the two definitions agree (m sum W = sum m W) to round-off
  EXPECT_NEAR(equal_number.eval("c_rr"), equal_mass.eval("c_rr"), 1e-14 * equal_mass.eval("c_rr"));
  // number: n_i = rho_i/m_i is the same with and without the mass jump
  EXPECT_NEAR(jump_number.eval("c_nr"), equal_number.eval("c_nr"), 1e-13 * equal_number.eval("c_nr"));
  EXPECT_NEAR(jump_number.eval("c_nR"), equal_number.eval("c_nR"), 1e-13 * equal_number.eval("c_nR"));
  // mass: a dilute particle next to the jump gets the dense side's mass in its density, so its
  // volume m/rho shrinks by orders of magnitude
  EXPECT_GT(jump_mass.eval("c_nR"), 100.0 * equal_number.eval("c_nR"));
}

TEST(StaticMode, GeometryComputedOncePerRun)
{
  for (const char *stat : {"yes", "no"}) {
    Lmp l;
    read_glass(l);
    l.cmds({std::string("fix fl all hypdiff/fluid static ") + stat,
            "pair_style hypdiff kernel wendland/c4 neighbors 64", "pair_coeff * *", "run 10",
            "run 5"});
    auto *pair = dynamic_cast<LAMMPS_NS::PairHypDiff *>(l.lmp->force->pair);
    ASSERT_NE(pair, nullptr);
    // static: once in each run's setup; dynamic: setup + every step
    EXPECT_EQ(pair->geometry_evaluations, std::string(stat) == "yes" ? 2 : 17) << stat;
  }
}

// Static runs release the engine's own-support list after the geometry pass (issue 12: a third
// of a static diffusion run's memory) unless a gradient compute asks for it; a compute defined
// later gets the same gradients to the bit (the next setup evaluates the supports again).
TEST(StaticMode, SupportListReleasedUnlessAGradientAsks)
{
  auto scene = [](Lmp &l) {
    read_glass(l);
    l.cmds({"fix fl all hypdiff/fluid static yes",
            "pair_style hypdiff kernel wendland/c4 neighbors 64 gradient lesph", "pair_coeff * *",
            "variable lin atom 2*x-3*y+0.5*z+10+sin(x)", "set group all d_u v_lin"});
  };
  auto gradients = [](Lmp &l) {
    auto *c = l.compute("g");
    c->compute_peratom();
    std::vector<double> out;
    for (int i = 0; i < l.lmp->atom->nlocal; ++i)
      for (int d = 0; d < 3; ++d) out.push_back(c->array_atom[i][d]);
    return out;
  };
  Lmp early, late;
  scene(early);
  early.cmds({"compute g all hypdiff/gradient d_u gradient lesph", "run 5"});
  scene(late);
  late.cmds({"run 5"});
  auto *pe = dynamic_cast<LAMMPS_NS::PairHypDiff *>(early.lmp->force->pair);
  auto *pl = dynamic_cast<LAMMPS_NS::PairHypDiff *>(late.lmp->force->pair);
  ASSERT_NE(pe, nullptr);
  ASSERT_NE(pl, nullptr);
  double support_entries = 0.0;
  for (int i = 0; i < early.lmp->atom->nlocal; ++i) support_entries += pe->ncount[i];
  ASSERT_GT(support_entries, 40.0 * early.lmp->atom->nlocal);
  // the pages hold at least the entries (j and r: 12 bytes each); released: none of them
  EXPECT_GE(pe->memory_usage() - pl->memory_usage(), 12.0 * support_entries);
  const auto g_early = gradients(early);
  late.cmds({"compute g all hypdiff/gradient d_u gradient lesph", "run 0"});
  const auto g_late = gradients(late);
  ASSERT_EQ(g_early.size(), g_late.size());
  for (size_t k = 0; k < g_early.size(); ++k) ASSERT_EQ(g_early[k], g_late[k]) << k;
}

TEST(State, SetDumpVariablesOnCustomProperties)
{
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid static yes", "pair_style hypdiff kernel wendland/c4 neighbors 64",
          "pair_coeff * *", "variable uinit atom 1.0+0.1*x", "set group all d_u v_uinit",
          "compute up all property/atom d_u d_rho d_h", "compute su all reduce sum c_up[1]",
          "compute rr all reduce max c_up[2]", "run 0"});
  double sumx = 0.0;
  for (int i = 0; i < l.lmp->atom->nlocal; ++i) sumx += 1.0 + 0.1 * l.lmp->atom->x[i][0];
  EXPECT_NEAR(l.eval("c_su"), sumx, 1e-9);
  EXPECT_GT(l.eval("c_rr"), 0.99);
  // atom-style variables see d_rho
  l.cmds({"variable r atom d_rho*2", "compute rs all reduce sum v_r",
          "compute rsum all reduce sum c_up[2]", "run 0"});
  EXPECT_NEAR(l.eval("c_rs"), 2.0 * l.eval("c_rsum"), 1e-9);
  EXPECT_NEAR(l.eval("c_rsum") / l.lmp->atom->natoms, 1.0, 0.01);
}

TEST(State, DataFileRoundTripOfFluidFields)
{
  const std::string file = "hypdiff_state_roundtrip.data";
  double sum_u = 0.0;
  {
    Lmp w;
    read_glass(w);
    w.cmds({"fix fl all hypdiff/fluid static yes", PAIR_OK, "pair_coeff * *",
            "variable uu atom 1.0+x*x", "set group all d_u v_uu", "run 0",
            "compute p all property/atom d_u", "compute s all reduce sum c_p", "run 0",
            "write_data " + file});
    sum_u = w.eval("c_s");
  }
  Lmp r;
  r.cmds({"units lj", "atom_style atomic",
          "fix fl_STATE all property/atom d_u d_rho d_h ghost yes",
          "read_data " + file + " fix fl_STATE NULL fl_STATE", "fix fl all hypdiff/fluid static yes",
          PAIR_OK, "pair_coeff * *", "compute p all property/atom d_u",
          "compute s all reduce sum c_p", "run 0"});
  EXPECT_DOUBLE_EQ(r.eval("c_s"), sum_u);
  std::remove(file.c_str());
}

// ---------------------------------------------------------------------------------------------
// Bad input: each gives a clear error naming the keyword and the allowed values
// ---------------------------------------------------------------------------------------------

struct BadInput {
  const char *name;
  std::vector<std::string> commands;
  const char *expect;    // substring of the error message
};

class BadInputs : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputs, GiveAClearError)
{
  const BadInput &b = GetParam();
  const std::vector<std::string> setup = {"units lj", "atom_style atomic", "atom_modify map array",
                                          "boundary p p p", "read_data " + GLASS};
  const std::string msg = error_of(setup, b.commands);
  EXPECT_NE(msg.find(b.expect), std::string::npos) << b.name << ": got '" << msg << "'";
}

INSTANTIATE_TEST_SUITE_P(
    Errors, BadInputs,
    ::testing::Values(
        BadInput{"unknown_kernel", {"fix fl all hypdiff/fluid", "pair_style hypdiff kernel gauss"},
                 "unknown kernel 'gauss' (allowed: cubic, quintic, wendland/c2, wendland/c4, wendland/c6)"},
        BadInput{"missing_kernel_file",
                 {"fix fl all hypdiff/fluid", "pair_style hypdiff kernel file nosuch.kernel"},
                 "cannot find 'nosuch.kernel'"},
        BadInput{"neighbors_too_small",
                 {"fix fl all hypdiff/fluid", "pair_style hypdiff neighbors 3"},
                 "neighbors must be an integer in [8, 4096], got 3"},
        BadInput{"neighbors_not_integer",
                 {"fix fl all hypdiff/fluid", "pair_style hypdiff neighbors 6.5"},
                 "pair_style hypdiff neighbors must be an integer in [8, 4096], got 6.5"},
        BadInput{"missing_argument", {"fix fl all hypdiff/fluid", "pair_style hypdiff neighbors"},
                 "Illegal pair_style hypdiff neighbors command: missing argument"},
        BadInput{"unknown_pair_keyword", {"fix fl all hypdiff/fluid", "pair_style hypdiff smooth 3"},
                 "Unknown pair_style hypdiff keyword 'smooth' (allowed: kernel, neighbors, hdef"},
        BadInput{"bad_density", {"fix fl all hypdiff/fluid", "pair_style hypdiff density volume"},
                 "pair_style hypdiff density: unknown value 'volume' (allowed: number, mass)"},
        BadInput{"bad_hdef", {"fix fl all hypdiff/fluid", "pair_style hypdiff hdef exact"},
                 "pair_style hypdiff hdef: unknown value 'exact' (allowed: smooth, count)"},
        BadInput{"bad_gradient", {"fix fl all hypdiff/fluid", "pair_style hypdiff gradient isph"},
                 "pair_style hypdiff gradient: unknown value 'isph' (allowed: sph, lesph)"},
        BadInput{"negative_cutoff", {"fix fl all hypdiff/fluid", "pair_style hypdiff cutoff -1"},
                 "pair_style hypdiff cutoff must be > 0, got -1"},
        BadInput{"bad_htol", {"fix fl all hypdiff/fluid", "pair_style hypdiff htol 0.5"},
                 "htol must be in [1e-14, 0.1], got 0.5"},
        BadInput{"bad_cond_max", {"fix fl all hypdiff/fluid", "pair_style hypdiff cond_max 0.1"},
                 "cond_max must be >= 1, got 0.1"},
        BadInput{"pair_without_fix", {PAIR_OK, "pair_coeff * *", "run 0"},
                 "requires fix hypdiff/fluid to be defined first"},
        BadInput{"pair_coeff_not_star", {"fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff 1 1"},
                 "must start with * *"},
        BadInput{"cutoff_too_small",
                 {"fix fl all hypdiff/fluid", "pair_style hypdiff neighbors 64 cutoff 1.5",
                  "pair_coeff * *", "run 0"},
                 "needs kernel support 2h beyond the neighbour cutoff 1.5"},
        BadInput{"negative_mass",
                 {"fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff * *", "mass 1 -1.0", "run 0"},
                 "mass"},
        BadInput{"lesph_operator_without_lesph",
                 {"fix fl all hypdiff/fluid", "pair_style hypdiff gradient sph", "pair_coeff * *",
                  "compute g all hypdiff/gradient d_u gradient lesph", "run 0"},
                 "gradient lesph needs pair_style hypdiff gradient lesph"},
        BadInput{"unknown_fix_keyword", {"fix fl all hypdiff/fluid moving yes"},
                 "Unknown fix hypdiff/fluid keyword 'moving' (allowed: static, integrate, dt, courant_force, hold)"},
        BadInput{"two_fluid_fixes", {"fix fl all hypdiff/fluid", "fix f2 all hypdiff/fluid"},
                 "Only one fix hypdiff/fluid may be defined"},
        BadInput{"unknown_atom_field", {"fix fl all hypdiff/fluid", "compute a all hypdiff/atom foo"},
                 "Unknown compute hypdiff/atom field 'foo' (allowed: nngb, count"},
        BadInput{"gradient_bad_field",
                 {"fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff * *", "compute g all hypdiff/gradient x", "run 0"},
                 "d_x is not a custom per-atom double vector"},
        BadInput{"gradient_missing_property",
                 {"fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff * *",
                  "compute g all hypdiff/gradient d_nothere", "run 0"},
                 "d_nothere is not a custom per-atom double vector"},
        BadInput{"state_property_wrong_type",
                 {"fix fl_STATE all property/atom i_u d_rho d_h", "fix fl all hypdiff/fluid"},
                 "d_u must be a per-atom double vector (fix fl_STATE)"},
        BadInput{"state_property_taken",
                 {"fix other all property/atom d_rho", "fix fl all hypdiff/fluid"},
                 "custom per-atom property d_u, d_rho or d_h already exists"},
        BadInput{"self_factor_not_positive",
                 {"fix fl all hypdiff/fluid", "pair_style hypdiff kernel wendland/c6 neighbors 8"},
                 "self-contribution factor"},
        BadInput{"cutoff_auto_factor_too_small",
                 {"fix fl all hypdiff/fluid", "pair_style hypdiff cutoff auto 0.5"},
                 "pair_style hypdiff: the value 0.5 must be in [1, 10]"},
        BadInput{"glass_negative_csound",
                 {"fix fl all hypdiff/fluid", "pair_style hypdiff/glass csound -1"},
                 "pair_style hypdiff/glass csound must be > 0"},
        BadInput{"newton_pair_off",
                 {"newton off on", "fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff * *", "run 0"},
                 "requires newton pair on"},
        BadInput{"stats_takes_no_args", {"compute st all hypdiff/stats rho"},
                 "compute hypdiff/stats takes no arguments"},
        BadInput{"gradient_bad_operator",
                 {"fix fl all hypdiff/fluid", "compute g all hypdiff/gradient d_u gradient isph"},
                 "compute hypdiff/gradient gradient: unknown value 'isph' (allowed: sph, lesph)"},
        BadInput{"atom_compute_no_fields", {"compute a all hypdiff/atom"},
                 "Illegal compute hypdiff/atom command: missing argument"},
        BadInput{"compute_invoked_on_stale_step",
                 {"fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff * *",
                  "compute st all hypdiff/stats", "run 0", "reset_timestep 5",
                  "variable q equal c_st[1]", "print $q"},
                 "invoked on step 5, but pair hypdiff last ran on step 0"},
        BadInput{"compute_without_engine",
                 {"fix fl all hypdiff/fluid", "pair_style zero 2.0", "pair_coeff * *",
                  "compute st all hypdiff/stats", "run 0"},
                 "requires pair_style hypdiff"}),
    [](const ::testing::TestParamInfo<BadInput> &info) { return std::string(info.param.name); });

// invalid states set behind LAMMPS' back (a corrupted data file would do the same)
TEST(InvalidState, NonPositivePerAtomMassNamesTheAtom)
{
  Lmp l;
  read_glass(l, "fix rm all property/atom rmass ghost yes");
  l.cmds({"set group all mass 1.0", "fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff * *"});
  const int i = l.lmp->atom->map(42);
  ASSERT_GE(i, 0);
  l.lmp->atom->rmass[i] = -2.0;
  std::string msg = "(no error)";
  try {
    l.cmd("run 0");
  } catch (LAMMPS_NS::LAMMPSException &e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("atom 42 needs a positive finite mass, has -2"), std::string::npos) << msg;
}

TEST(InvalidState, NonFiniteDensityNamesTheAtom)
{
  Lmp l;
  read_glass(l, "fix rm all property/atom rmass ghost yes");
  l.cmds({"set group all mass 1.0", "fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff * *",
          "run 0"});
  // a NaN mass on a neighbour poisons the density sums of the particles around it
  const int i = l.lmp->atom->map(7);
  l.lmp->atom->rmass[i] = std::nan("");
  std::string msg = "(no error)";
  try {
    l.cmd("run 0");
  } catch (LAMMPS_NS::LAMMPSException &e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("atom 7"), std::string::npos) << msg;
}

TEST(InvalidState, TwoDimensionsAreRefused)
{
  const std::string msg = error_of(
      {"units lj", "dimension 2", "atom_style atomic", "boundary p p p", "region b block 0 4 0 4 -0.5 0.5",
       "create_box 1 b", "create_atoms 1 random 16 1 b", "mass 1 1.0"},
      {"fix fl all hypdiff/fluid", PAIR_OK, "pair_coeff * *", "run 0"});
  EXPECT_NE(msg.find("requires dimension 3"), std::string::npos) << msg;
}
