/* ----------------------------------------------------------------------
   SPH-HYPDIFF: unit tests of the GDSPH/LESPH hydro pair terms (hypdiff_hydro.h): momentum and
   energy conservation per pair, the viscosity and Balsara switch, velocity reconstruction.
------------------------------------------------------------------------- */

#include "hypdiff_hydro.h"
#include "hypdiff_viscosity_ns.h"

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

TEST(Viscosity, Gasoline2ShockIndicator)
{
  // 1D compression along the pressure gradient: D = dv_x/dx (1.5 (d - d/3) = d), S = |d|, D/S = -1
  Mat3 M = Mat3::Zero();
  M(0, 0) = -2.0;
  ShockIndicator s = gasoline2_shock_indicator(M, Vec3(3.0, 0.0, 0.0));
  EXPECT_NEAR(s.D, -2.0, 1e-14);
  EXPECT_NEAR(s.ratio(), -1.0, 1e-14);
  // the same compression seen across the pressure gradient: D = 1.5 (0 - (-2)/3) = 1 (no shock)
  s = gasoline2_shock_indicator(M, Vec3(0.0, 1.0, 0.0));
  EXPECT_NEAR(s.D, 1.0, 1e-14);
  // a pure shear v_x = y: D = 0 along x or y, S = 1/sqrt(2)
  M = Mat3::Zero();
  M(0, 1) = 1.0;
  s = gasoline2_shock_indicator(M, Vec3(1.0, 0.0, 0.0));
  EXPECT_NEAR(s.D, 0.0, 1e-15);
  EXPECT_NEAR(s.S, std::sqrt(0.5), 1e-15);
  // a uniform pressure (no direction): D = 0 for expansion, -div v/2 for compression
  M = -Mat3::Identity();
  EXPECT_NEAR(gasoline2_shock_indicator(M, Vec3::Zero()).D, 1.5, 1e-14);
  EXPECT_NEAR(gasoline2_shock_indicator(-M, Vec3::Zero()).D, 0.0, 1e-15);
  // the softened direction: |grad P| = soft halves n, so D0 = n.M.n is a quarter
  M = Mat3::Zero();
  M(0, 0) = 2.0;    // expansion: D = D0
  EXPECT_NEAR(gasoline2_shock_indicator(M, Vec3(0.3, 0.0, 0.0), 0.3).D, 0.5, 1e-14);
}

TEST(Viscosity, Gasoline2LimiterAndAlpha)
{
  EXPECT_NEAR(gasoline2_limiter(-1.0), 1.0, 1e-15);          // pure compression around: xi = 1
  EXPECT_NEAR(gasoline2_limiter(0.0), 1.0 / 16.0, 1e-15);    // shear / noise: 1/16
  EXPECT_NEAR(gasoline2_limiter(1.0), 0.0, 1e-15);           // expansion: 0
  EXPECT_EQ(gasoline2_limiter(-3.0), 1.0);
  EXPECT_EQ(gasoline2_limiter(2.5), 0.0);
  EXPECT_NEAR(gasoline2_limiter_weight(0.0, 1.0), 1.0, 1e-15);
  EXPECT_NEAR(gasoline2_limiter_weight(1.0, 1.0), 1.0 - 1.0 / 16.0, 1e-15);
  EXPECT_EQ(gasoline2_limiter_weight(2.0, 1.0), 0.0);
  const double h = 0.5, vsig = 2.0, amax = 2.0, l = 0.1;
  // a steepening compression: A = 2 xi (2h)^2 |dD/dt| = 2 * 1 * 1 * 10 = 20, alpha = 2 * 20 / 24
  EXPECT_NEAR(gasoline2_alpha(0.0, -1.0, 0.0, 0.1, 1.0, h, vsig, amax, l), amax * 20.0 / 24.0, 1e-14);
  // the jump is immediate even from a larger old alpha below the target
  EXPECT_NEAR(gasoline2_alpha(0.5, -1.0, 0.0, 0.1, 1.0, h, vsig, amax, l), amax * 20.0 / 24.0, 1e-14);
  // a relaxing compression (dD/dt > 0) or an expansion: decay towards 0 on tau = h/(l vsig) = 2.5
  EXPECT_NEAR(gasoline2_alpha(1.0, -1.0, -2.0, 0.1, 1.0, h, vsig, amax, l), std::exp(-0.1 / 2.5), 1e-14);
  EXPECT_NEAR(gasoline2_alpha(1.0, 1.0, 2.0, 0.1, 1.0, h, vsig, amax, l), std::exp(-0.1 / 2.5), 1e-14);
  // a larger alpha than the target decays to it, not below
  const double target = amax * 20.0 / 24.0;
  EXPECT_NEAR(gasoline2_alpha(2.0, -1.0, 0.0, 0.1, 1.0, h, vsig, amax, l),
              target - (target - 2.0) * std::exp(-0.1 / 2.5), 1e-14);
  // the set-up evaluation of a run (dt = 0) keeps alpha
  EXPECT_EQ(gasoline2_alpha(0.7, -1.0, 0.0, 0.0, 1.0, h, vsig, amax, l), 0.7);
  // bounded by alpha_max for any steepening
  EXPECT_LE(gasoline2_alpha(0.0, -1e6, 0.0, 1e-6, 1.0, h, vsig, amax, l), amax);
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

// ---- the physical shear viscosity module (hypdiff_viscosity_ns.h) ----
namespace {
PairVisit random_visit(std::mt19937 &gen)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  PairVisit p;
  p.rij = Vec3(U(gen), U(gen), U(gen));
  p.r = p.rij.norm();
  p.wi = -0.5 * (1.0 + 0.5 * U(gen)), p.wj = -0.5 * (1.0 + 0.5 * U(gen));    // kernel slopes < 0
  p.gbar = (p.wi + p.wj) * p.rij, p.hbar = 1.0;
  p.vij = Vec3(U(gen), U(gen), U(gen));
  p.mi = 1 + 0.5 * U(gen), p.mj = 1 + 0.5 * U(gen), p.rhoi = 1 + 0.3 * U(gen), p.rhoj = 1 + 0.3 * U(gen);
  return p;
}
}    // namespace

TEST(ShearViscosity, PairConservesEnergyHeatsAndDamps)
{
  // v_ij.f_i + m_i du_i + m_j du_j = 0 for any pair (total energy exact with the pair terms), the
  // heating is >= 0 on both sides, the force opposes v_ij, and the Gershgorin sums are the pair's
  // coefficient m_j nu (1/rho_i + 1/rho_j) |F_ij| on each side
  std::mt19937 gen(5);
  ShearViscosity m;
  m.nu = 0.3;
  for (int trial = 0; trial < 500; ++trial) {
    const PairVisit p = random_visit(gen);
    PairTerms t;
    double ai = 0.0, aj = 0.0;
    m.pair(p, t, &ai, &aj);
    EXPECT_NEAR(p.vij.dot(t.f_i) + p.mi * t.du_i + p.mj * t.du_j, 0.0, 1e-14);
    EXPECT_GT(t.du_i, 0.0);
    EXPECT_GT(t.du_j, 0.0);
    EXPECT_LT(t.f_i.dot(p.vij), 0.0);
    const double c = m.nu * (1.0 / p.rhoi + 1.0 / p.rhoj) * -(p.wi + p.wj);
    EXPECT_NEAR(ai, p.mj * c, 1e-14);
    EXPECT_NEAR(aj, p.mi * c, 1e-14);
    // the force is that coefficient times v_ij, and linear in nu
    EXPECT_NEAR((t.f_i + p.mi * p.mj * c * p.vij).norm(), 0.0, 1e-14);
  }
  // the step: lambda dt = min(2 courant, 0.8), no step limit without a sum
  const double a = 2.5;
  EXPECT_DOUBLE_EQ(m.step_limit(&a, 1.0, 0.4), 0.8 / 2.5);
  EXPECT_DOUBLE_EQ(m.step_limit(&a, 1.0, 0.1), 0.2 / 2.5);
  const double zero = 0.0;
  EXPECT_TRUE(std::isinf(m.step_limit(&zero, 1.0, 0.4)));
}

TEST(ShearViscosity, BrookshawLaplacianOfASineOnALattice)
{
  // on a simple cubic lattice (spacing 1, V_j = 1) with a Gaussian W = exp(-r^2/h^2)/(pi^1.5 h^3)
  // (W'/r = -2 W/h^2), the module's acceleration of v_z = sin(k x) is the kernel-smoothed
  // Laplacian: 2 sum_j V_j (f_i - f_j) W'/r -> -(4/h^2) (1 - exp(-k^2 h^2/4)) sin(k x) in the
  // continuum, which is -k^2 sin(k x) (1 - k^2 h^2/8 + ...): nu lap v to second order in k h.
  // The lattice sum reproduces the continuum operator (h = 1.5 spacings) to 1e-4, and the
  // smoothing error at k h = 0.5 is the predicted -3.05 %.
  const double h = 1.5, k = 0.5 / h, nu = 1.0;
  ShearViscosity m;
  m.nu = nu;
  const double x0 = 0.3;    // the particle i at (x0, 0, 0)
  Vec3 f = Vec3::Zero();
  double acc = 0.0, acc_j = 0.0;
  const int n = static_cast<int>(std::ceil(4.0 * h));
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      for (int c = -n; c <= n; ++c) {
        if (!a && !b && !c) continue;
        PairVisit p;
        p.rij = Vec3(-a, -b, -c);    // x_i - x_j
        p.r = p.rij.norm();
        const double W = std::exp(-p.r * p.r / (h * h)) / (std::pow(M_PI, 1.5) * h * h * h);
        p.wi = p.wj = 0.5 * (-2.0 / (h * h)) * W;    // W'(r)/(2r)
        p.vij = Vec3(0.0, 0.0, std::sin(k * x0) - std::sin(k * (x0 + a)));
        p.mi = p.mj = p.rhoi = p.rhoj = 1.0;
        PairTerms t;
        m.pair(p, t, &acc, &acc_j);
        f += t.f_i;
      }
  const double exact = -nu * k * k * std::sin(k * x0);
  const double smoothed = -nu * (4.0 / (h * h)) * (1.0 - std::exp(-k * k * h * h / 4.0)) * std::sin(k * x0);
  std::printf("[ MEASURE  ] Brookshaw Laplacian of sin(kx), k h = 0.5: %.6e, smoothed continuum %.6e, exact "
              "%.6e (%.2f %%)\n", f(2), smoothed, exact, 100.0 * (f(2) / exact - 1.0));
  EXPECT_NEAR(f(2) / smoothed, 1.0, 1e-4);
  EXPECT_NEAR(f(2) / exact, 1.0 - 0.0305, 1e-3);
  EXPECT_NEAR(f(0), 0.0, 1e-14);
}
