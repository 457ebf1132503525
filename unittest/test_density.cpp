// Unit tests of the smoothing-length solvers and the density sum (no LAMMPS instance).
#include "hypdiff_density.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace HypDiff;

namespace {
// distances from the origin to the points of a jittered cubic lattice (spacing 1), origin excluded
std::vector<double> lattice_distances(int half, double jitter, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<double> r;
  for (int i = -half; i <= half; ++i)
    for (int j = -half; j <= half; ++j)
      for (int k = -half; k <= half; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const double x = i + u(gen), y = j + u(gen), z = k + u(gen);
        r.push_back(std::sqrt(x * x + y * y + z * z));
      }
  return r;
}
}    // namespace

class SmoothH : public ::testing::TestWithParam<int> {};

TEST_P(SmoothH, ConvergesToTargetFromAnyGuess)
{
  const Kernel k = Kernel::from_name("wendland/c4");
  const auto r = lattice_distances(5, 0.2, 7);
  const double target = GetParam(), tol = 1e-8;
  for (double guess : {0.0, 0.3, 1.2, 2.4, 50.0}) {
    HResult res = solve_h_smooth(k, r.data(), r.size(), target, tol, guess, 2.4, 1.0);
    ASSERT_EQ(res.status, HStatus::CONVERGED) << "guess " << guess;
    EXPECT_NEAR(neighbour_number_smooth(k, r.data(), r.size(), res.h, 1.0), target, tol * target);
    EXPECT_NEAR(res.nngb, target, tol * target);
    EXPECT_LT(res.iterations, 40);
  }
}

INSTANTIATE_TEST_SUITE_P(NeighbourNumbers, SmoothH, ::testing::Values(32, 64, 128));

TEST(SmoothH, NewtonNeedsFewEvaluationsFromAGoodGuess)
{
  const Kernel k = Kernel::from_name("cubic");
  const auto r = lattice_distances(5, 0.1, 3);
  const HResult first = solve_h_smooth(k, r.data(), r.size(), 64, 1e-10, 0.0, 2.4, 1.0);
  ASSERT_EQ(first.status, HStatus::CONVERGED);
  const HResult again =
      solve_h_smooth(k, r.data(), r.size(), 64, 1e-10, first.h * 1.001, 2.4, 1.0);
  ASSERT_EQ(again.status, HStatus::CONVERGED);
  EXPECT_LE(again.iterations, 4);
  EXPECT_FALSE(again.bisected);
}

TEST(SmoothH, BisectionRescuesAFlatNewtonStep)
{
  // one far neighbour cluster: N_eff is flat (dN/dH = 0) until H reaches it, Newton cannot start
  const Kernel k = Kernel::from_name("wendland/c2");
  std::vector<double> r(200, 3.0);
  const HResult res = solve_h_smooth(k, r.data(), r.size(), 64, 1e-8, 0.1, 5.0, 1.0);
  ASSERT_EQ(res.status, HStatus::CONVERGED);
  EXPECT_TRUE(res.bisected);
  EXPECT_NEAR(res.nngb, 64.0, 64e-8);
}

TEST(SmoothH, ReportsTheCutoffNeeded)
{
  const Kernel k = Kernel::from_name("wendland/c4");
  const auto r = lattice_distances(5, 0.0, 1);
  // a cutoff far too small for 64 neighbours
  const HResult res = solve_h_smooth(k, r.data(), r.size(), 64, 1e-6, 0.0, 0.6, 1.0);
  EXPECT_EQ(res.status, HStatus::NEED_LARGER_CUTOFF);
  EXPECT_GT(res.h_needed, 0.6);
  const HResult ok = solve_h_smooth(k, r.data(), r.size(), 64, 1e-6, 0.0, res.h_needed * 1.2, 1.0);
  EXPECT_EQ(ok.status, HStatus::CONVERGED);
  // no neighbours at all
  const HResult none = solve_h_smooth(k, nullptr, 0, 64, 1e-6, 0.0, 1.0, 1.0);
  EXPECT_EQ(none.status, HStatus::NEED_LARGER_CUTOFF);
}

TEST(SmoothH, CutoffSuggestionGrowsForAHollowNeighbourhood)
{
  // 400 neighbours, all just inside the cutoff (a particle in the emptied centre of a blast):
  // the plain count exceeds 64 but the kernel-weighted number is far below it; the suggested
  // support must be larger than the current one (it was once smaller: sedov example)
  const Kernel k = Kernel::from_name("wendland/c4");
  const double h_max = 1.0;
  std::vector<double> r(400, 0.97 * 2.0 * h_max);
  const HResult res = solve_h_smooth(k, r.data(), r.size(), 64, 1e-6, 0.0, h_max, 1.0);
  ASSERT_EQ(res.status, HStatus::NEED_LARGER_CUTOFF);
  EXPECT_GE(res.h_needed, 1.1 * h_max);
}

TEST(CountH, PlacesTheNthNeighbourOnTheSupportEdge)
{
  auto r = lattice_distances(4, 0.25, 11);
  std::vector<double> sorted = r;
  std::sort(sorted.begin(), sorted.end());
  for (int target : {32, 64, 128}) {
    auto rr = r;
    const HResult res = solve_h_count(rr.data(), rr.size(), target, 3.0);
    ASSERT_EQ(res.status, HStatus::CONVERGED);
    EXPECT_DOUBLE_EQ(2.0 * res.h, sorted[target - 1]);
    EXPECT_EQ(res.nngb, target);    // jittered: no ties
  }
  auto rr = r;
  EXPECT_EQ(solve_h_count(rr.data(), rr.size(), 64, 0.5).status, HStatus::NEED_LARGER_CUTOFF);
  EXPECT_EQ(solve_h_count(rr.data(), 10, 64, 3.0).status, HStatus::NEED_LARGER_CUTOFF);
}

TEST(DensitySum, IsMassWeightedKernelSum)
{
  const Kernel k = Kernel::from_name("quintic");
  const std::vector<double> r = {0.1, 0.5, 0.9, 1.3, 2.5};
  const std::vector<double> m = {1.0, 2.0, 0.5, 3.0, 7.0};
  const double h = 0.7, fself = 0.97;
  double expect = fself * 1.5 * k.w(0.0, h);
  for (std::size_t j = 0; j < r.size(); ++j) expect += m[j] * k.w(r[j], h);
  EXPECT_NEAR(density_sum(k, r.data(), m.data(), r.size(), 1.5, h, fself), expect, 1e-14 * expect);
  // the smooth neighbour number is (4 pi/3) H^3 times the number-density sum
  const std::vector<double> ones(r.size(), 1.0);
  const double n = density_sum(k, r.data(), ones.data(), r.size(), 1.0, h, fself);
  const double H = 2 * h;
  EXPECT_NEAR(neighbour_number_smooth(k, r.data(), r.size(), h, fself), 4.0 * M_PI / 3.0 * H * H * H * n,
              1e-12);
}

// the engine's density pass takes each support member's slope W'/r and W from the density sum's
// own kernel evaluation: the same numbers, to the bit, as Kernel::dw_dr and Kernel::w, and the
// same sum as without them
TEST(DensitySum, SlopesFromTheSameEvaluationAreTheKernels)
{
  for (const char *name : {"wendland/c4", "wendland/c2", "cubic", "quintic"}) {
    const Kernel k = Kernel::from_name(name);
    const std::vector<double> r = {0.1, 0.5, 0.9, 1.3, 1.39};
    const std::vector<double> m = {1.0, 2.0, 0.5, 3.0, 7.0};
    const double h = 0.7, fself = 0.97;
    std::vector<double> slope(r.size()), w(r.size());
    const double with = density_sum(k, r.data(), m.data(), r.size(), 1.5, h, fself, slope.data(), w.data());
    EXPECT_EQ(with, density_sum(k, r.data(), m.data(), r.size(), 1.5, h, fself)) << name;
    for (std::size_t j = 0; j < r.size(); ++j) {
      EXPECT_EQ(slope[j], k.dw_dr(r[j], h) / r[j]) << name << " " << j;
      EXPECT_EQ(w[j], k.w(r[j], h)) << name << " " << j;
    }
  }
}
