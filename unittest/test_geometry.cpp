// Unit tests of the LESPH geometry functions (no LAMMPS instance).
#include "hypdiff_geometry.h"
#include "hypdiff_kernel.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace HypDiff;

namespace {
struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> V;
};
// a disordered particle cloud around the origin (particle 0 at the origin)
Cloud random_cloud(int n, double box, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-box, box), v(0.5, 1.5);
  Cloud c;
  c.x.push_back(Vec3::Zero());
  c.V.push_back(1.0);
  for (int i = 0; i < n; ++i) {
    c.x.emplace_back(u(gen), u(gen), u(gen));
    c.V.push_back(v(gen));
  }
  return c;
}
Mat3 correction_inverse(const Cloud &c, const Kernel &k, double h)
{
  Mat3 Cinv = Mat3::Zero();
  for (std::size_t j = 1; j < c.x.size(); ++j) {
    const Vec3 rij = c.x[0] - c.x[j];
    const double r = rij.norm();
    if (r >= 2 * h) continue;
    add_correction_inverse(Cinv, c.V[j], k.dw_dr(r, h) / r, rij);
  }
  return Cinv;
}
}    // namespace

TEST(Geometry, CorrectedGradientIsExactForLinearFields)
{
  const Kernel k = Kernel::from_name("wendland/c4");
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Cloud c = random_cloud(400, 2.0, seed);
    const double h = 0.8;
    const Mat3 Cinv = correction_inverse(c, k, h);
    EXPECT_LT((Cinv - Cinv.transpose()).norm(), 1e-14 * Cinv.norm());
    const Correction corr = invert_correction(Cinv, 1e6);
    ASSERT_FALSE(corr.fallback);
    const Vec3 g(2.0, -3.0, 0.5);
    const double u0 = 7.0;
    Vec3 sph = Vec3::Zero();
    for (std::size_t j = 1; j < c.x.size(); ++j) {
      const Vec3 rij = c.x[0] - c.x[j];
      const double r = rij.norm();
      if (r >= 2 * h) continue;
      const double du = (u0 + g.dot(c.x[j])) - (u0 + g.dot(c.x[0]));
      add_difference_gradient(sph, c.V[j], du, k.dw_dr(r, h) / r, rij);
    }
    const Vec3 lesph = corr.C * sph;
    EXPECT_LT((lesph - g).norm() / g.norm(), 1e-12) << "seed " << seed;
    // the uncorrected gradient of a disordered cloud with arbitrary volumes is far off
    EXPECT_GT((sph - g).norm() / g.norm(), 1e-2);
  }
}

TEST(Geometry, VelocityGradientDivergenceAndCurl)
{
  const Kernel k = Kernel::from_name("cubic");
  const Cloud c = random_cloud(400, 2.0, 9);
  const double h = 0.8;
  const Correction corr = invert_correction(correction_inverse(c, k, h), 1e6);
  ASSERT_FALSE(corr.fallback);
  Mat3 A;    // v = A x, so M = A, div = trace A, curl from the antisymmetric part
  A << 0.3, -1.0, 0.2, 0.7, -0.1, 0.4, -0.5, 0.9, 0.6;
  Mat3 M = Mat3::Zero();
  for (std::size_t j = 1; j < c.x.size(); ++j) {
    const Vec3 rij = c.x[0] - c.x[j];
    const double r = rij.norm();
    if (r >= 2 * h) continue;
    add_difference_gradient(M, c.V[j], Vec3(A * c.x[j] - A * c.x[0]), k.dw_dr(r, h) / r, rij);
  }
  M = M * corr.C;
  EXPECT_LT((M - A).norm(), 1e-12);
  EXPECT_NEAR(divergence(M), 0.8, 1e-12);
  const Vec3 cv = curl(M);
  EXPECT_NEAR(cv(0), 0.9 - 0.4, 1e-12);
  EXPECT_NEAR(cv(1), 0.2 - (-0.5), 1e-12);
  EXPECT_NEAR(cv(2), 0.7 - (-1.0), 1e-12);
}

TEST(Geometry, DegenerateNeighbourhoodFallsBackToIdentity)
{
  const Kernel k = Kernel::from_name("wendland/c2");
  // all neighbours in the plane z = 0: C^-1 is singular in z
  Cloud c;
  c.x.push_back(Vec3::Zero());
  c.V.push_back(1.0);
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      if (i || j) {
        c.x.emplace_back(0.5 * i, 0.5 * j, 0.0);
        c.V.push_back(1.0);
      }
  const Correction corr = invert_correction(correction_inverse(c, k, 1.0), 1e3);
  EXPECT_TRUE(corr.fallback);
  EXPECT_GT(corr.cond, 1e3);
  EXPECT_EQ(corr.C, Mat3::Identity());
  // nearly planar: finite but above the threshold -> fallback; below a loose threshold -> used
  c.x.emplace_back(0.1, 0.2, 0.05);
  c.V.push_back(1.0);
  const Mat3 Cinv = correction_inverse(c, k, 1.0);
  const Correction strict = invert_correction(Cinv, 10.0);
  EXPECT_TRUE(strict.fallback);
  EXPECT_TRUE(std::isfinite(strict.cond));
  const Correction loose = invert_correction(Cinv, 1e12);
  EXPECT_FALSE(loose.fallback);
  EXPECT_LT((loose.C * Cinv - Mat3::Identity()).norm(), 1e-8);
  // not positive definite at all
  EXPECT_TRUE(invert_correction(-Mat3::Identity(), 1e3).fallback);
}

TEST(Geometry, SymmetricPackingRoundTrips)
{
  Mat3 C;
  C << 1.0, 0.2, -0.3, 0.2, 2.0, 0.5, -0.3, 0.5, 3.0;
  double p[6];
  pack_symmetric(C, p);
  EXPECT_EQ(unpack_symmetric(p), C);
}

TEST(Packing, SymmetricCombinationTimesMatchesDenseProduct)
{
  Mat3 A, B;
  A << 2.0, 0.3, -0.1, 0.3, 1.5, 0.2, -0.1, 0.2, 0.8;
  B << 1.1, -0.4, 0.5, -0.4, 0.9, 0.05, 0.5, 0.05, 1.7;
  double a6[6], b6[6];
  pack_symmetric(A, a6);
  pack_symmetric(B, b6);
  const Vec3 r(0.3, -1.2, 0.7);
  const Vec3 expect = (0.7 * A + -0.25 * B) * r;
  EXPECT_NEAR((symmetric_combination_times(0.7, a6, -0.25, b6, r) - expect).norm(), 0.0, 1e-15);
}
