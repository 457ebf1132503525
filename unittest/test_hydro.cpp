/* ----------------------------------------------------------------------
   SPH-HYPDIFF: unit tests of the GDSPH/LESPH hydro pair terms (hypdiff_hydro.h): momentum and
   energy conservation per pair, the viscosity and Balsara switch, velocity reconstruction.
------------------------------------------------------------------------- */

#include "hypdiff_hydro.h"

#include "gtest/gtest.h"

#include <random>

using namespace HypDiff;

// The pair terms as the header writes them, one side at a time (the reference of the tests:
// the styles use hydro_pair_both only; issue 23 removed the one-sided hydro_pair, which only the
// tests called):
//   dv_i/dt += -m_j [(P_i + P_j)/(rho_i rho_j) + Pi_ij] gbar_ij,
//   du_i/dt +=  m_j [P_i/(rho_i rho_j) + Pi_ij/2] v_ij.gbar_ij
namespace {
struct OneSide {
  Vec3 dv;
  double du;
};
OneSide one_side(double mj, double rhoi, double rhoj, double Pi, double Pj, const Vec3 &vij, const Vec3 &gbar,
                 double visc)
{
  return {Vec3(-mj * ((Pi + Pj) / (rhoi * rhoj) + visc) * gbar), mj * (Pi / (rhoi * rhoj) + 0.5 * visc) * vij.dot(gbar)};
}
}    // namespace

TEST(HydroPair, MomentumAndEnergyConservedPerPair)
{
  // the force on j is -f_i exactly (momentum), and d/dt [m_i (v_i^2/2 + u_i) + m_j (v_j^2/2 + u_j)]
  // = v_ij.f_i + m_i du_i + m_j du_j = 0 (energy), for any pair
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double mi = 1 + 0.5 * U(gen), mj = 1 + 0.5 * U(gen), ri = 1 + 0.3 * U(gen), rj = 1 + 0.3 * U(gen);
    const double Pi = 1 + 0.5 * U(gen), Pj = 1 + 0.5 * U(gen), visc = 0.5 + 0.5 * U(gen);
    const Vec3 vi(U(gen), U(gen), U(gen)), vj(U(gen), U(gen), U(gen));
    const Vec3 gbar(U(gen), U(gen), U(gen));
    const HydroPairBoth p = hydro_pair_both(mi, mj, ri, rj, Pi, Pj, vi - vj, gbar, visc);
    const double dE = vi.dot(p.f_i) - vj.dot(p.f_i) + mi * p.du_i + mj * p.du_j;
    EXPECT_NEAR(dE, 0.0, 1e-13);
    EXPECT_GT(p.f_i.norm(), 0.1);    // not a trivially zero pair
  }
}

TEST(HydroPair, BothSidesAtOnceMatchTheTwoHalves)
{
  // the half-list form reproduces both one-sided halves: f_i = m_i dv_i, -f_i = m_j dv_j
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double mi = 1 + 0.5 * U(gen), mj = 1 + 0.5 * U(gen), ri = 1 + 0.3 * U(gen), rj = 1 + 0.3 * U(gen);
    const double Pi = 1 + 0.5 * U(gen), Pj = 1 + 0.5 * U(gen), visc = 0.5 + 0.5 * U(gen);
    const Vec3 vij(U(gen), U(gen), U(gen)), gbar(U(gen), U(gen), U(gen));
    const OneSide a = one_side(mj, ri, rj, Pi, Pj, vij, gbar, visc);
    const OneSide b = one_side(mi, rj, ri, Pj, Pi, Vec3(-vij), Vec3(-gbar), visc);
    const HydroPairBoth both = hydro_pair_both(mi, mj, ri, rj, Pi, Pj, vij, gbar, visc);
    EXPECT_NEAR((both.f_i - mi * a.dv).norm(), 0.0, 1e-13);
    EXPECT_NEAR((both.f_i + mj * b.dv).norm(), 0.0, 1e-13);
    EXPECT_NEAR(both.du_i, a.du, 1e-13);
    EXPECT_NEAR(both.du_j, b.du, 1e-13);
  }
}

TEST(Viscosity, OnlyForApproachingPairsAndPositive)
{
  EXPECT_EQ(av_mu(0.1, 0.3, 0.01), 0.0);    // receding
  const double mu = av_mu(0.1, -0.3, 0.01);
  EXPECT_LT(mu, 0.0);
  EXPECT_GT(av_pi(mu, 1.0, 1.0, 1.0, 2.0, 1.0), 0.0);
  EXPECT_EQ(av_pi(mu, 1.0, 1.0, 1.0, 2.0, 0.0), 0.0);    // Balsara f = 0: no viscosity
}

TEST(Viscosity, BalsaraSwitch)
{
  EXPECT_NEAR(balsara_switch(-2.0, 0.0, 1.0, 1.0), 2.0 / (2.0 + 1e-4), 1e-14);    // compression: ~1
  EXPECT_LT(balsara_switch(1e-6, 5.0, 1.0, 1.0), 1e-6);                         // pure shear: ~0
  // no divergence, no curl and c = 0 (the denominator 0): the full viscosity, f = 1
  EXPECT_EQ(balsara_switch(0.0, 0.0, 0.0, 1.0), 1.0);
  // no divergence, no curl, c > 0: f = 0 (a gas at rest needs no viscosity)
  EXPECT_EQ(balsara_switch(0.0, 0.0, 1.0, 1.0), 0.0);
}

TEST(Reconstruction, LinearVelocityFieldHasNoMidpointJump)
{
  // v = A x: the midpoint values agree, so a smooth compression carries no viscosity
  Mat3 A;
  A << -1.0, 0.2, 0.0, 0.1, -0.5, 0.3, 0.0, -0.2, -0.8;
  const Vec3 xi(0.1, 0.2, 0.3), xj(0.15, 0.18, 0.33);
  const Vec3 d = reconstructed_velocity_difference(A * xi, A * xj, A, A, xi - xj);
  EXPECT_NEAR(d.norm(), 0.0, 1e-15);
  // opposite-sign projections (a shock-like kink): no reconstruction, the raw difference
  Mat3 B = -A;
  const Vec3 raw = reconstructed_velocity_difference(A * xi, A * xj, A, B, xi - xj);
  EXPECT_NEAR((raw - (A * xi - A * xj)).norm(), 0.0, 1e-15);
}

TEST(Courant, PairStep)
{
  // receding: eta hbar / (2 c)
  EXPECT_NEAR(pair_courant_dt(0.4, 0.1, 1.0, 2.0, 0.0, 1.0, 2.0), 0.4 * 0.1 / 4.0, 1e-15);
  // approaching pairs get a smaller step
  EXPECT_LT(pair_courant_dt(0.4, 0.1, 1.0, 1.0, -1.0, 1.0, 2.0), pair_courant_dt(0.4, 0.1, 1.0, 1.0, 0.0, 1.0, 2.0));
}
