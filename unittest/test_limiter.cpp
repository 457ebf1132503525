/* ----------------------------------------------------------------------
   SPH-HYPDIFF: unit tests of the CRKSPH van Leer limiter, the midpoint reconstruction and the
   jump clamp (hypdiff_limiter.h, physics.md Eqs 11, 13-14). No LAMMPS instance needed.
------------------------------------------------------------------------- */

#include "hypdiff_limiter.h"

#include "gtest/gtest.h"

#include <cmath>
#include <limits>
#include <random>

using namespace HypDiff;

namespace {
constexpr double INF = std::numeric_limits<double>::infinity();
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}    // namespace

TEST(VanLeer, Values)
{
  EXPECT_EQ(van_leer(1.0), 1.0);
  EXPECT_EQ(van_leer(0.0), 0.0);
  EXPECT_EQ(van_leer(-0.5), 0.0);
  EXPECT_EQ(van_leer(-INF), 0.0);
  EXPECT_EQ(van_leer(NaN), 0.0);
  EXPECT_EQ(van_leer(INF), 0.0);
  for (double x : {1e-8, 0.1, 0.25, 0.5, 0.9, 2.0, 7.0, 1e6}) {
    EXPECT_NEAR(van_leer(x), 4.0 * x / ((1.0 + x) * (1.0 + x)), 1e-15) << x;
    EXPECT_NEAR(van_leer(x), van_leer(1.0 / x), 1e-15) << x;    // Phi(x) = Phi(1/x)
    EXPECT_LE(van_leer(x), 1.0);
    EXPECT_GT(van_leer(x), 0.0);
  }
  EXPECT_DOUBLE_EQ(van_leer(0.5), 8.0 / 9.0);
  // increasing on (0, 1]
  for (double x = 0.01; x < 1.0; x += 0.01) EXPECT_LT(van_leer(x), van_leer(x + 0.01));
}

TEST(PairLimiter, ValuesSymmetryAndSigns)
{
  EXPECT_EQ(pair_limiter(2.0, 2.0), 1.0);
  EXPECT_EQ(pair_limiter(-3.0, -3.0), 1.0);
  EXPECT_DOUBLE_EQ(pair_limiter(1.0, 2.0), 8.0 / 9.0);
  EXPECT_DOUBLE_EQ(pair_limiter(-4.0, -1.0), 4.0 * 0.25 / (1.25 * 1.25));
  // opposite signs, zeros, NaN: no reconstruction
  EXPECT_EQ(pair_limiter(1.0, -1.0), 0.0);
  EXPECT_EQ(pair_limiter(-1e-3, 5.0), 0.0);
  EXPECT_EQ(pair_limiter(0.0, 1.0), 0.0);
  EXPECT_EQ(pair_limiter(1.0, 0.0), 0.0);
  EXPECT_EQ(pair_limiter(0.0, 0.0), 0.0);
  EXPECT_EQ(pair_limiter(-0.0, 0.0), 0.0);
  EXPECT_EQ(pair_limiter(NaN, 1.0), 0.0);
  EXPECT_EQ(pair_limiter(1.0, NaN), 0.0);
  // extreme magnitudes stay finite and in [0, 1]
  EXPECT_EQ(pair_limiter(1e-300, 1e300), 0.0);
  EXPECT_DOUBLE_EQ(pair_limiter(1e-300, 1e-300), 1.0);
  EXPECT_DOUBLE_EQ(pair_limiter(1e300, 1e300), 1.0);
  EXPECT_EQ(pair_limiter(1.0, INF), 0.0);

  // exactly symmetric and equal to Phi(R) with R = a/b (the Spheral form)
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 2000; ++i) {
    const double a = std::pow(10.0, u(gen)) * (u(gen) > 0 ? 1 : -1);
    const double b = std::pow(10.0, u(gen)) * (u(gen) > 0 ? 1 : -1);
    const double p = pair_limiter(a, b);
    EXPECT_EQ(p, pair_limiter(b, a));
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
    if (a * b > 0.0) {
      const double R = a / b;
      EXPECT_NEAR(p, van_leer(std::min(R, 1.0 / R)), 1e-14);
      EXPECT_NEAR(p, 4.0 * R / ((1.0 + R) * (1.0 + R)), 1e-14);
    } else {
      EXPECT_EQ(p, 0.0);
    }
  }
}

TEST(Midpoint, ExactForLinearField)
{
  // u = g.x + c: a = b = g.r_ij, so phi = 1 and both reconstructions give u at the midpoint
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const double g[3] = {U(gen), U(gen), U(gen)}, c = 5.0 * U(gen);
    const double xi[3] = {U(gen), U(gen), U(gen)}, xj[3] = {U(gen), U(gen), U(gen)};
    const double rij[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};    // r_ij = x_i - x_j
    const double mid[3] = {0.5 * (xi[0] + xj[0]), 0.5 * (xi[1] + xj[1]), 0.5 * (xi[2] + xj[2])};
    const double ui = dot(g, xi) + c, uj = dot(g, xj) + c, um = dot(g, mid) + c;
    const double a = dot(g, rij), b = dot(g, rij);
    const double phi = pair_limiter(a, b);
    if (a != 0.0) {
      EXPECT_EQ(phi, 1.0);
    }
    double si, sj;
    midpoint_values(ui, uj, a, b, phi, si, sj);
    EXPECT_NEAR(si, um, 1e-14);
    EXPECT_NEAR(sj, um, 1e-14);
    // so the reconstructed jump vanishes and the clamp switches the dissipation off
    EXPECT_NEAR(si - sj, 0.0, 1e-14);
    EXPECT_EQ(clamp_jump(ui - uj, 0.0), 0.0);
  }
}

TEST(Midpoint, LimitedAndUnlimited)
{
  double si, sj;
  midpoint_values(3.0, 1.0, 2.0, 2.0, 0.0, si, sj);    // phi = 0: first order, raw values
  EXPECT_EQ(si, 3.0);
  EXPECT_EQ(sj, 1.0);
  midpoint_values(3.0, 1.0, 2.0, 1.0, 0.5, si, sj);
  EXPECT_DOUBLE_EQ(si, 3.0 - 0.5 * 0.5 * 2.0);
  EXPECT_DOUBLE_EQ(sj, 1.0 + 0.5 * 0.5 * 1.0);
  // a kink (gradients 2 and 1 along r_ij, i on the steep side): limited, reduced jump keeps sign
  const double phi = pair_limiter(2.0, 1.0);
  midpoint_values(3.0, 1.0, 2.0, 1.0, phi, si, sj);
  EXPECT_GT(si - sj, 0.0);
  EXPECT_LT(si - sj, 2.0);
}

TEST(ClampJump, Cases)
{
  EXPECT_EQ(clamp_jump(1.0, 0.4), 0.4);      // smaller, same sign: kept
  EXPECT_EQ(clamp_jump(-1.0, -0.4), -0.4);
  EXPECT_EQ(clamp_jump(1.0, 1.0), 1.0);
  EXPECT_EQ(clamp_jump(1.0, 3.0), 1.0);      // larger: capped at the raw jump
  EXPECT_EQ(clamp_jump(-1.0, -3.0), -1.0);
  EXPECT_EQ(clamp_jump(1.0, -0.2), 0.0);     // wrong sign: zeroed
  EXPECT_EQ(clamp_jump(-1.0, 0.2), 0.0);
  EXPECT_EQ(clamp_jump(1.0, 0.0), 0.0);
  EXPECT_EQ(clamp_jump(0.0, 0.5), 0.0);
  EXPECT_EQ(clamp_jump(0.0, 0.0), 0.0);
  EXPECT_EQ(clamp_jump(1.0, NaN), 0.0);
  // antisymmetric: swapping i and j flips both jumps and the result
  for (double d : {-2.0, -0.5, 0.3, 1.0})
    for (double ds : {-3.0, -0.1, 0.0, 0.2, 1.5}) EXPECT_EQ(clamp_jump(-d, -ds), -clamp_jump(d, ds));
}
