/* ----------------------------------------------------------------------
   SPH-HYPDIFF: unit tests of the diffusion pair terms, flux update, speeds and step limits
   (hypdiff_diffusion.h, physics.md Eqs 3, 6, 8, 11-12, 15-16) and of the hyperbolic Gaussian
   pulse profile (hypdiff_exact.h). No LAMMPS instance needed.
------------------------------------------------------------------------- */

#include "hypdiff_diffusion.h"
#include "hypdiff_exact.h"
#include "hypdiff_limiter.h"

#include "gtest/gtest.h"

#include <cmath>
#include <limits>
#include <random>

using namespace HypDiff;

namespace {
constexpr double PI = 3.14159265358979323846;
}

TEST(DiffusionTensor, AlignedProjectsOntoTheField)
{
  const Vec3 B(0.0, 3.0, 4.0);    // |B| = 5, b = (0, 0.6, 0.8)
  const DiffusionTensor D = aligned_tensor(B, 2.0, 0.5, 0.0, ZeroFieldRule::NONE);
  const Vec3 b = B / 5.0;
  EXPECT_NEAR((D.apply(b) - 2.0 * b).norm(), 0.0, 1e-15);    // along b: kappa_par
  const Vec3 p(1.0, 0.0, 0.0);                               // across b: kappa_perp
  EXPECT_NEAR((D.apply(p) - 0.5 * p).norm(), 0.0, 1e-15);
  // symmetric: x.(D y) = y.(D x)
  const Vec3 x(0.3, -1.2, 0.7), y(-0.4, 0.1, 2.0);
  EXPECT_NEAR(x.dot(D.apply(y)), y.dot(D.apply(x)), 1e-14);
  // only the direction of B matters
  const DiffusionTensor D2 = aligned_tensor(1e-8 * B, 2.0, 0.5, 0.0, ZeroFieldRule::NONE);
  EXPECT_NEAR((D2.apply(x) - D.apply(x)).norm(), 0.0, 1e-14);
}

TEST(DiffusionTensor, ZeroFieldRules)
{
  const Vec3 g(1.0, 2.0, 3.0);
  const DiffusionTensor none = aligned_tensor(Vec3::Zero(), 2.0, 0.0, 0.0, ZeroFieldRule::NONE);
  EXPECT_EQ(none.apply(g).norm(), 0.0);
  const DiffusionTensor iso = aligned_tensor(Vec3::Zero(), 2.0, 0.0, 0.0, ZeroFieldRule::ISOTROPIC);
  EXPECT_NEAR((iso.apply(g) - 2.0 * g).norm(), 0.0, 1e-15);
  // below bmin counts as zero
  const DiffusionTensor weak = aligned_tensor(Vec3(1e-9, 0, 0), 2.0, 0.0, 1e-6, ZeroFieldRule::NONE);
  EXPECT_EQ(weak.apply(g).norm(), 0.0);
}

TEST(DiffusionTensor, PairAverageVersusOwn)
{
  const DiffusionTensor Di = aligned_tensor(Vec3::UnitX(), 1.0, 0.0, 0.0, ZeroFieldRule::NONE);
  const DiffusionTensor Dj = aligned_tensor(Vec3::UnitY(), 1.0, 0.0, 0.0, ZeroFieldRule::NONE);
  const Vec3 g(1.0, 1.0, 0.0);
  EXPECT_NEAR((pair_conductivity_apply(Di, Dj, 1.0, 1.0, g, PairTensorRule::MEAN) - Vec3(0.5, 0.5, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((pair_conductivity_apply(Di, Dj, 1.0, 1.0, g, PairTensorRule::OWN) - Vec3(1.0, 0.0, 0.0)).norm(), 0.0, 1e-15);
}

TEST(FluxKick, ParabolicLimitAndPureWave)
{
  // tau = 0: the flux is the target flux -G, whatever the old flux
  EXPECT_EQ(flux_kick(7.0, 2.0, 0.1, 0.0), -2.0);
  // dt/tau = 1e6: within 1e-6 of -G
  EXPECT_NEAR(flux_kick(7.0, 2.0, 1.0, 1e-6), -2.0, 1e-5);
  // tau huge: the flux only changes by -(dt/tau) (F + G) (pure wave)
  EXPECT_NEAR(flux_kick(7.0, 2.0, 1.0, 1e12), 7.0 - 1e-12 * 9.0, 1e-15);
}

TEST(FluxKick, UnconditionallyStableAndExactRelaxationFixedPoint)
{
  // for any dt/tau, |F' + G| = |F + G| / (1 + dt/tau): monotone relaxation to -G, no overshoot
  for (double s : {1e-6, 0.1, 1.0, 10.0, 1e3, 1e8}) {
    const double F = 3.0, G = -1.5, Fp = flux_kick(F, G, s, 1.0);
    EXPECT_NEAR(Fp + G, (F + G) / (1.0 + s), 1e-12 * std::fabs(F + G));
  }
  // repeated kicks converge to -G
  double F = 0.0;
  for (int k = 0; k < 200; ++k) F = flux_kick(F, 4.0, 0.5, 1.0);
  EXPECT_NEAR(F, -4.0, 1e-12);
}

TEST(Speeds, Eq12Readings)
{
  const double cs = ideal_gas_sound_speed(0.9, 5.0 / 3.0);    // gamma (gamma-1) u = 1
  EXPECT_NEAR(cs, 1.0, 1e-15);
  // (a) min: the signal speed when slower, the capped sound speed when the signal is faster
  EXPECT_NEAR(dissipation_speed(0.01, 0.1, cs, 1.0, SpeedRule::MIN), std::sqrt(0.1), 1e-15);
  EXPECT_NEAR(dissipation_speed(1.0, 1e-8, cs, 0.5, SpeedRule::MIN), 0.5, 1e-15);
  // tau = 0 (parabolic): infinite signal speed, so (a) is beta c_s
  EXPECT_NEAR(dissipation_speed(1.0, 0.0, cs, 0.5, SpeedRule::MIN), 0.5, 1e-15);
  EXPECT_NEAR(dissipation_speed(0.01, 0.1, cs, 2.0, SpeedRule::SOUND), 2.0, 1e-15);
  EXPECT_NEAR(dissipation_speed(1.0, 1e-8, cs, 0.5, SpeedRule::SIGNAL), 1e4, 1e-9);
  EXPECT_EQ(dissipation_speed(0.0, 0.1, cs, 1.0, SpeedRule::MIN), 0.0);
  // (d) kappa: (a) capped at kappa/h (ChaNGa hypcond), so alpha v h/2 <= alpha kappa/2
  EXPECT_NEAR(dissipation_speed(1e-3, 1e-4, cs, 1.0, SpeedRule::KAPPA, 5e-3), 0.2, 1e-15);     // kappa/h
  EXPECT_NEAR(dissipation_speed(1.0, 1e-8, cs, 0.5, SpeedRule::KAPPA, 0.1), 0.5, 1e-15);       // beta c_s
  EXPECT_NEAR(dissipation_speed(0.01, 0.1, cs, 1.0, SpeedRule::KAPPA, 1e-3), std::sqrt(0.1), 1e-15);
  EXPECT_NEAR(dissipation_speed(1e-3, 0.0, cs, 1.0, SpeedRule::KAPPA, 5e-3), 0.2, 1e-15);      // parabolic
  EXPECT_EQ(dissipation_speed(0.0, 0.1, cs, 1.0, SpeedRule::KAPPA, 5e-3), 0.0);
  EXPECT_EQ(dissipation_speed(1.0, 0.1, cs, 1.0, SpeedRule::KAPPA, 0.0), 0.0);                 // no h: no term
}

// diss_aligned yes: the Kurganov-Tadmor speed of the pair direction, sqrt(r.D.r/(r^2 tau)), capped
// at the isotropic Eq. 12 speed; zero across a field with kappa_perp = 0.
TEST(Speeds, AlignedDissipationSpeedFollowsTheTensor)
{
  DiffusionTensor D;
  D.b = Vec3(1.0, 0.0, 0.0), D.kpar = 4.0, D.kperp = 0.0;
  const double tau = 1.0, viso = 10.0;
  EXPECT_DOUBLE_EQ(aligned_dissipation_speed(D, Vec3(0.3, 0.0, 0.0), 0.09, tau, viso), 2.0);
  EXPECT_DOUBLE_EQ(aligned_dissipation_speed(D, Vec3(0.0, 0.0, 0.5), 0.25, tau, viso), 0.0);
  // 60 degrees from the field: r.D.r/r^2 = kpar cos^2 = 1
  const Vec3 r(0.5, 0.0, std::sqrt(3.0) / 2.0);
  EXPECT_NEAR(aligned_dissipation_speed(D, r, r.squaredNorm(), tau, viso), 1.0, 1e-14);
  // the cap (the particle's isotropic speed) and the parabolic limit
  EXPECT_DOUBLE_EQ(aligned_dissipation_speed(D, Vec3(1.0, 0.0, 0.0), 1.0, tau, 1.5), 1.5);
  EXPECT_DOUBLE_EQ(aligned_dissipation_speed(D, r, r.squaredNorm(), 0.0, 1.5), 1.5);
  // isotropic tensor: the pair speed is the particle's speed whatever the direction
  const DiffusionTensor I = isotropic_tensor(4.0);
  EXPECT_DOUBLE_EQ(aligned_dissipation_speed(I, Vec3(0.0, 0.2, 0.0), 0.04, tau, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(aligned_dissipation_speed(I, Vec3(0.0, 0.2, 0.0), 0.04, tau, 3.0), 2.0);
}

TEST(StepLimits, HyperbolicAndParabolic)
{
  // signal speed 1 dominates alpha v = 0.5 (wave regime: C h/v = 0.03 > C_par h^2/kappa = 0.004)
  EXPECT_NEAR(hyperbolic_dt_limit(0.1, 1.0, 1.0, 1.0, 0.5, 0.3, 0.4), 0.03, 1e-15);
  // the dissipation speed dominates (prototype-findings §6 pitfall)
  EXPECT_NEAR(hyperbolic_dt_limit(0.1, 1.0, 1.0, 2.0, 1.0, 0.3, 0.4), 0.015, 1e-15);
  // stiff regime (v tau = 1e-4 < h): the parabolic limit, not h/v = 3e-5
  EXPECT_NEAR(hyperbolic_dt_limit(0.1, 1.0, 1e-8, 0.0, 0.0, 0.3, 0.4), 0.004, 1e-15);
  EXPECT_NEAR(parabolic_dt_limit(0.1, 0.01, 0.0, 0.0, 0.3, 0.1), 0.1, 1e-15);
  EXPECT_NEAR(parabolic_dt_limit(0.1, 0.01, 1.0, 10.0, 0.3, 0.1), 0.003, 1e-15);
  EXPECT_TRUE(std::isinf(hyperbolic_dt_limit(0.1, 0.0, 1.0, 0.0, 0.0, 0.3, 0.4)));
}

// The pair terms of Eqs 6 and 11 evaluated from i's and from j's side cancel exactly, which is
// what makes sum_i m_i u_i conserved to round-off.
TEST(PairTerms, AntisymmetricFromBothSides)
{
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const double mi = 1.0 + 0.5 * U(gen), mj = 1.0 + 0.5 * U(gen);
    const double rhoi = 1.0 + 0.3 * U(gen), rhoj = 1.0 + 0.3 * U(gen);
    const double ui = 2.0 + U(gen), uj = 2.0 + U(gen);
    const Vec3 Fi(U(gen), U(gen), U(gen)), Fj(U(gen), U(gen), U(gen));
    const Vec3 gui(U(gen), U(gen), U(gen)), guj(U(gen), U(gen), U(gen));
    const Vec3 rij(U(gen), U(gen), U(gen));
    const Vec3 gbar = -0.7 * rij + 0.05 * Vec3(U(gen), U(gen), U(gen));    // ~ along -r_ij
    const double hbar = 0.8, vbar = 0.6, alpha = 1.0;
    const double geom_i = dissipation_geometry(rij, gbar, hbar, 0.01);
    const double geom_j = dissipation_geometry(-rij, -gbar, hbar, 0.01);
    EXPECT_EQ(geom_i, geom_j);
    auto side = [&](double ua, double ub, const Vec3 &ga, const Vec3 &gb, const Vec3 &r, const Vec3 &Fa,
                    const Vec3 &Fb, const Vec3 &gb_bar, double ma_other, double rhoa, double rhob,
                    double geom) {
      const double a = ga.dot(r), b = gb.dot(r);
      const double phi = pair_limiter(a, b);
      double sa, sb;
      midpoint_values(ua, ub, a, b, phi, sa, sb);
      const double jump = clamp_jump(ua - ub, sa - sb);
      return flux_divergence_pair(ma_other, rhoa, rhob, Fa, Fb, gb_bar) +
          dissipation_pair(ma_other, 0.5 * (rhoa + rhob), alpha, vbar, jump, geom);
    };
    const double dui = side(ui, uj, gui, guj, rij, Fi, Fj, gbar, mj, rhoi, rhoj, geom_i);
    const double duj = side(uj, ui, guj, gui, -rij, Fj, Fi, -gbar, mi, rhoj, rhoi, geom_j);
    EXPECT_NEAR(mi * dui + mj * duj, 0.0, 1e-15 * (std::fabs(mi * dui) + 1.0));
  }
}

// the pair terms with reciprocal densities (the pair loops' form) agree with the reference forms
TEST(DiffusionPair, PairTermsReciprocal)
{
  const Vec3 Fi(0.4, -1.3, 0.2), Fj(-0.7, 0.5, 1.1), gbar(0.11, -0.07, 0.31), gi(0.2, 0.1, -0.3), gj(-0.05, 0.4, 0.2);
  for (const double rhoj : {1.0, 0.37, 2.9e3}) {
    const double rhoi = 1.3, mj = 0.8;
    const PairDensities d = pair_densities(rhoi, rhoj, 1.0 / rhoi, 1.0 / rhoj);
    auto close = [](double a, double b) { EXPECT_NEAR(a, b, 2e-15 * (std::fabs(b) + 1e-300)) << a << " " << b; };
    close(flux_divergence_pair(mj, d, Fi, Fj, gbar), flux_divergence_pair(mj, rhoi, rhoj, Fi, Fj, gbar));
    close(flux_divergence_pair_harmonic(mj, d, Fi, Fj, gbar),
          flux_divergence_pair_harmonic(mj, rhoi, rhoj, Fi, Fj, gbar));
    close(flux_divergence_pair_conjugate(mj, d, Fi, Fj, gi, gj),
          flux_divergence_pair_conjugate(mj, rhoi, rhoj, Fi, Fj, gi, gj));
    close(flux_divergence_pair_conjugate_harmonic(mj, d, Fi, Fj, gi, gj),
          flux_divergence_pair_conjugate_harmonic(mj, rhoi, rhoj, Fi, Fj, gi, gj));
    close(dissipation_pair(mj, d, 0.9, 1.7, -0.03, -0.4), dissipation_pair(mj, 0.5 * (rhoi + rhoj), 0.9, 1.7, -0.03, -0.4));
  }
}

// the half pair list evaluates both sides at once: the same numbers as two one-sided calls
TEST(DiffusionTensor, PairConductivityBothSides)
{
  const Vec3 gi(0.3, -1.1, 0.7), gj(-0.2, 0.9, -0.75);
  const DiffusionTensor Dx = aligned_tensor(Vec3::UnitX(), 2.0, 0.1, 0.0, ZeroFieldRule::NONE);
  const DiffusionTensor Dy = aligned_tensor(Vec3(1.0, 1.0, 0.3), 0.5, 0.02, 0.0, ZeroFieldRule::NONE);
  const DiffusionTensor none = aligned_tensor(Vec3::Zero(), 2.0, 0.0, 0.0, ZeroFieldRule::NONE);
  for (PairTensorRule rule : {PairTensorRule::HARMONIC, PairTensorRule::MEAN, PairTensorRule::OWN}) {
    for (const auto &Dj : {Dy, none}) {
      Vec3 a, b;
      pair_conductivity_apply_both(Dx, Dj, 0.7, 3.1, gi, gj, rule, a, b);
      EXPECT_EQ(a, pair_conductivity_apply(Dx, Dj, 0.7, 3.1, gi, rule));
      EXPECT_EQ(b, pair_conductivity_apply(Dj, Dx, 3.1, 0.7, gj, rule));
    }
  }
}

// dtensor harmonic: the series conductance of the pair (harmonic mean of K = rho k)
TEST(DiffusionTensor, HarmonicPairConductivity)
{
  const Vec3 g(0.3, -1.1, 0.7);
  const DiffusionTensor Dx = aligned_tensor(Vec3::UnitX(), 2.0, 0.1, 0.0, ZeroFieldRule::NONE);
  const DiffusionTensor Dy = aligned_tensor(Vec3(1.0, 1.0, 0.0), 2.0, 0.1, 0.0, ZeroFieldRule::NONE);
  // equal density and magnitude: the paper's pair average rho (D_i + D_j)/2
  const Vec3 h = pair_conductivity_apply(Dx, Dy, 1.7, 1.7, g, PairTensorRule::HARMONIC);
  const Vec3 m = pair_conductivity_apply(Dx, Dy, 1.7, 1.7, g, PairTensorRule::MEAN);
  EXPECT_NEAR((h - m).norm(), 0.0, 1e-15 * m.norm());
  // symmetric in i <-> j (one conductance per pair)
  EXPECT_NEAR((pair_conductivity_apply(Dx, Dy, 0.3, 5.0, g, PairTensorRule::HARMONIC) -
               pair_conductivity_apply(Dy, Dx, 5.0, 0.3, g, PairTensorRule::HARMONIC)).norm(), 0.0, 1e-15);
  // bounded by twice the smaller conductivity, however large the other side's (k and rho)
  const DiffusionTensor weak = isotropic_tensor(1e-5), strong = isotropic_tensor(1e5);
  for (double rhoj : {1e-3, 1.0, 1e3}) {
    const Vec3 k = pair_conductivity_apply(weak, strong, 1.0, rhoj, g, PairTensorRule::HARMONIC);
    EXPECT_LE(k.norm(), 2.0 * 1e-5 * g.norm() * (1.0 + 1e-12));
    EXPECT_GT(k.norm(), 0.99 * 1e-5 * g.norm());    // and not below the smaller one
    // MEAN: rho_i (k_i + k_j)/2, unbounded against particle i's own
    const Vec3 km = pair_conductivity_apply(weak, strong, 1.0, rhoj, g, PairTensorRule::MEAN);
    EXPECT_GT(km.norm(), 1e9 * k.norm());
  }
  // dense cold (rho 1) against dilute (rho 1e-3), same k: about 2 rho_dilute k, not rho_dense k
  const DiffusionTensor D = isotropic_tensor(0.01);
  const Vec3 kd = pair_conductivity_apply(D, D, 1.0, 1e-3, g, PairTensorRule::HARMONIC);
  EXPECT_NEAR(kd.norm(), 2.0 * 1.0 * 1e-3 / (1.0 + 1e-3) * 0.01 * g.norm(), 1e-15);
  // an insulating neighbour (D = 0, bzero none) conducts nothing
  const DiffusionTensor none = aligned_tensor(Vec3::Zero(), 2.0, 0.0, 0.0, ZeroFieldRule::NONE);
  EXPECT_EQ(pair_conductivity_apply(Dx, none, 1.0, 1.0, g, PairTensorRule::HARMONIC).norm(), 0.0);
  EXPECT_EQ(pair_conductivity_apply(none, none, 1.0, 1.0, g, PairTensorRule::HARMONIC).norm(), 0.0);
  // OWN: rho_i D_i
  EXPECT_NEAR((pair_conductivity_apply(Dx, Dy, 2.0, 9.0, g, PairTensorRule::OWN) - 2.0 * Dx.apply(g)).norm(),
              0.0, 1e-15);
}

// issue 23: the harmonic conductance of conductivities near 1e160 overflowed (rho_i K_j D_i.g ~
// 1e320) and the run stopped with a NaN where dtensor own ran. It is now finite and scales with
// kappa; below the overflow it is the old expression to the bit.
TEST(DiffusionTensor, HarmonicPairConductivityDoesNotOverflow)
{
  const Vec3 g(0.3, -1.1, 0.7), gj(-0.2, 0.5, 0.9);
  const DiffusionTensor Dx = aligned_tensor(Vec3::UnitX(), 2.0, 0.1, 0.0, ZeroFieldRule::NONE);
  const DiffusionTensor Dy = aligned_tensor(Vec3(1.0, 1.0, 0.0), 0.7, 0.3, 0.0, ZeroFieldRule::NONE);
  for (double scale : {1e150, 1e160, 1e200, 1e300}) {
    DiffusionTensor Sx = Dx, Sy = Dy;
    Sx.kpar *= scale, Sx.kperp *= scale, Sy.kpar *= scale, Sy.kperp *= scale;
    const Vec3 ref = pair_conductivity_apply(Dx, Dy, 0.8, 1.9, g, PairTensorRule::HARMONIC);
    const Vec3 big = pair_conductivity_apply(Sx, Sy, 0.8, 1.9, g, PairTensorRule::HARMONIC);
    ASSERT_TRUE(big.allFinite()) << scale;
    EXPECT_NEAR((big / scale - ref).norm(), 0.0, 1e-14 * ref.norm()) << scale;
    Vec3 a, b;
    pair_conductivity_apply_both(Sx, Sy, 0.8, 1.9, g, gj, PairTensorRule::HARMONIC, a, b);
    ASSERT_TRUE(a.allFinite() && b.allFinite()) << scale;
    EXPECT_NEAR((a - big).norm(), 0.0, 1e-14 * big.norm()) << scale;
    EXPECT_NEAR((b / scale - pair_conductivity_apply(Dy, Dx, 1.9, 0.8, gj, PairTensorRule::HARMONIC)).norm(), 0.0,
                1e-14 * ref.norm())
        << scale;
    // as finite as dtensor own of the same tensors
    EXPECT_TRUE(pair_conductivity_apply(Sx, Sy, 0.8, 1.9, g, PairTensorRule::OWN).allFinite());
  }
  // one side 1e160, the other 1: the smaller conductance (twice it at most), finite
  DiffusionTensor huge = isotropic_tensor(1e160);
  const Vec3 k = pair_conductivity_apply(isotropic_tensor(1.0), huge, 1.0, 1.0, g, PairTensorRule::HARMONIC);
  EXPECT_NEAR(k.norm(), 2.0 * g.norm(), 1e-12);
  // below the overflow: the expression of before, to the bit
  const double Ki = 0.8 * 2.0, Kj = 1.9 * 0.7;
  const Vec3 old = ((0.8 * Kj) * Dx.apply(g) + (1.9 * Ki) * Dy.apply(g)) * (1.0 / (Ki + Kj));
  EXPECT_EQ(pair_conductivity_apply(Dx, Dy, 0.8, 1.9, g, PairTensorRule::HARMONIC), old);
}

// pair_density harmonic: antisymmetric, Eq. 6 where the densities agree, and a neighbour's weight
// bounded by 2 m_j/rho_j whatever the density ratio
TEST(PairTerms, HarmonicDensityDivergence)
{
  const Vec3 Fi(0.3, -0.2, 0.5), Fj(-0.1, 0.4, 0.2), gbar(-0.7, 0.1, 0.05), gi(-0.6, 0.1, 0.0);
  const Vec3 gj(2.0 * gbar - gi);
  for (double rhoj : {0.9, 1e-3, 1e3}) {
    const double mi = 1.3, mj = 0.7 * rhoj, rhoi = 1.1;
    const double a = flux_divergence_pair_harmonic(mj, rhoi, rhoj, Fi, Fj, gbar);
    const double b = flux_divergence_pair_harmonic(mi, rhoj, rhoi, Fj, Fi, Vec3(-gbar));
    EXPECT_NEAR(mi * a + mj * b, 0.0, 1e-15 * (std::fabs(mi * a) + 1e-300));
    const double ca = flux_divergence_pair_conjugate_harmonic(mj, rhoi, rhoj, Fi, Fj, gi, gj);
    const double cb = flux_divergence_pair_conjugate_harmonic(mi, rhoj, rhoi, Fj, Fi, Vec3(-gj), Vec3(-gi));
    EXPECT_NEAR(mi * ca + mj * cb, 0.0, 1e-15 * (std::fabs(mi * ca) + 1e-300));
    // the weight of j's flux per unit density F_j/rho_j in du_i/dt is at most 2 V_j = 2 m_j/rho_j
    const Vec3 f(0.0, 0.0, 0.0);
    const double wj = std::fabs(flux_divergence_pair_harmonic(mj, rhoi, rhoj, f, Vec3(rhoj * Vec3::UnitX()),
                                                              Vec3::UnitX()));
    EXPECT_LE(wj, 2.0 * mj / rhoj * (1.0 + 1e-12));
  }
  // equal densities: Eq. 6 as written
  EXPECT_NEAR(flux_divergence_pair_harmonic(0.7, 1.2, 1.2, Fi, Fj, gbar),
              flux_divergence_pair(0.7, 1.2, 1.2, Fi, Fj, gbar), 1e-15);
  EXPECT_NEAR(flux_divergence_pair_conjugate_harmonic(0.7, 1.2, 1.2, Fi, Fj, gi, gj),
              flux_divergence_pair_conjugate(0.7, 1.2, 1.2, Fi, Fj, gi, gj), 1e-15);
}

TEST(PairTerms, ConjugateDivergenceIsAntisymmetricAndAdjoint)
{
  const Vec3 Fi(0.3, -0.2, 0.5), Fj(-0.1, 0.4, 0.2), gi(-0.7, 0.1, 0.05), gj(-0.6, -0.05, 0.1);
  const double from_i = flux_divergence_pair_conjugate(1.3, 1.1, 0.9, Fi, Fj, gi, gj);
  // j's side: its own gradient is -gj (grad_j W(h_j) = -grad_i W(h_j)), i's is -gi
  const double from_j = flux_divergence_pair_conjugate(0.7, 0.9, 1.1, Fj, Fi, Vec3(-gj), Vec3(-gi));
  EXPECT_NEAR(0.7 * from_i + 1.3 * from_j, 0.0, 1e-16);
  // equals the sum form when both gradients are the same
  EXPECT_NEAR(flux_divergence_pair_conjugate(1.0, 1.0, 1.0, Fi, Fj, gi, gi),
              flux_divergence_pair(1.0, 1.0, 1.0, Fi, Fj, gi), 1e-16);
}

TEST(PairTerms, DissipationFlowsFromHotToCold)
{
  const Vec3 rij(0.5, 0.0, 0.0), gbar(-1.0, 0.0, 0.0);    // grad_i W points from i to j
  const double geom = dissipation_geometry(rij, gbar, 1.0, 0.01);
  EXPECT_LT(geom, 0.0);
  // i hotter: i loses
  EXPECT_LT(dissipation_pair(1.0, 1.0, 1.0, 1.0, clamp_jump(1.0, 0.5), geom), 0.0);
  // a reconstructed jump of the wrong sign is dropped: no anti-diffusion
  EXPECT_EQ(clamp_jump(1.0, -0.2), 0.0);
}

TEST(PulseProfile, ParabolicLimitAndConservation)
{
  const double sigma0 = 0.1, kappa = 0.01, t = 1.5;
  // tau small: lambda t = 7.5e3, the hyperbolic correction is O(tau/t) ~ 1e-4
  const TelegraphGaussianProfile hyp(t, kappa, 1e-4, sigma0, 0.0);
  const TelegraphGaussianProfile par(t, kappa, 0.0, sigma0, 0.0);
  double maxdiff = 0.0, integral = 0.0;
  const double dx = 1e-3;
  for (double d = -1.0; d <= 1.0; d += dx) {
    maxdiff = std::max(maxdiff, std::fabs(hyp(d) - par(d)));
    integral += hyp(d) * dx;
  }
  EXPECT_LT(maxdiff, 2e-4);
  // the telegraph evolution conserves the integral sigma0 sqrt(2 pi)
  EXPECT_NEAR(integral, sigma0 * std::sqrt(2.0 * PI), 1e-5);
  // parabolic profile: exact Gaussian of variance sigma0^2 + 2 kappa t
  const double s2 = sigma0 * sigma0 + 2.0 * kappa * t;
  EXPECT_NEAR(par(0.1), sigma0 / std::sqrt(s2) * std::exp(-0.005 / s2), 1e-15);
}

TEST(PulseProfile, HyperbolicFrontsAndDirectQuadrature)
{
  // tau large: a pure wave splits the pulse into two halves moving at v = 1
  const double sigma0 = 0.05, kappa = 1.0, tau = 1.0, t = 0.5;
  const TelegraphGaussianProfile g(t, kappa, tau, sigma0, 0.0);
  EXPECT_GT(g(0.5), 0.25);           // the half-pulses sit at +-vt
  EXPECT_GT(g(0.5), 3.0 * g(0.0));   // and little is left at the centre
  EXPECT_NEAR(g(0.5), g(-0.5), 1e-12);
  EXPECT_EQ(g(1.0), 0.0);            // nothing beyond vt + 8 sigma0
  // agrees with a direct quadrature of (1/2) int g0'(s) S(d - s) ds
  for (double d : {0.0, 0.2, 0.47, 0.52}) {
    double sum = 0.0;
    const int n = 40000;
    const double a = -8 * sigma0, h = 16 * sigma0 / n;
    for (int k = 0; k < n; ++k) {
      const double s = a + (k + 0.5) * h;
      sum += -s / (sigma0 * sigma0) * std::exp(-0.5 * s * s / (sigma0 * sigma0)) *
          telegraph_step_response(d - s, t, kappa, tau) * h;
    }
    EXPECT_NEAR(g(d), 0.5 * sum, 2e-4) << "d = " << d;
  }
}

TEST(PulseProfile, PeriodicImagesSum)
{
  const TelegraphGaussianProfile open(1.5, 0.01, 0.01, 0.1, 0.0);
  const TelegraphGaussianProfile per(1.5, 0.01, 0.01, 0.1, 1.0);
  EXPECT_NEAR(per(0.4), open(0.4) + open(-0.6) + open(1.4), 1e-12);
  EXPECT_NEAR(per(0.4), per(-0.6), 1e-12);
}

// ---- RKL2 super-time-stepping (Meyer, Balsara & Aslam 2014) ----
TEST(RKL2, StableOverTheWholeRangeAndSecondOrder)
{
  for (int s : {2, 3, 5, 10, 20, 40}) {
    const double zmax = -2.0 * rkl2_max_ratio(s);    // dt = dt_expl (s^2+s-2)/4, dt_expl = 2/|lambda|
    double worst = 0.0;
    for (int k = 0; k <= 4000; ++k) worst = std::max(worst, std::fabs(rkl2_amplification(zmax * k / 4000.0, s)));
    EXPECT_LE(worst, 1.0 + 1e-12) << s;
    // the local error of one step is O(z^3): halving z divides it by 8
    const double e1 = rkl2_amplification(-1e-2, s) - std::exp(-1e-2);
    const double e2 = rkl2_amplification(-5e-3, s) - std::exp(-5e-3);
    EXPECT_NEAR(e1 / e2, 8.0, 0.1) << s;
  }
  // beyond the range it is not stable (the range is not a loose bound)
  EXPECT_GT(std::fabs(rkl2_amplification(-2.0 * rkl2_max_ratio(20) * 1.05, 20)), 1.0);
}

TEST(RKL2, StagesAndWeights)
{
  EXPECT_EQ(rkl2_stages(0.5), 2);
  EXPECT_EQ(rkl2_stages(1.0), 2);
  EXPECT_EQ(rkl2_stages(2.0), 3);
  EXPECT_EQ(rkl2_stages(2.5), 3);
  EXPECT_EQ(rkl2_stages(2.5000001), 4);
  for (double r : {1.7, 10.0, 123.4, 1e4}) {
    const int s = rkl2_stages(r);
    EXPECT_GE(rkl2_max_ratio(s), r);
    EXPECT_LT(rkl2_max_ratio(s - 1), r);
  }
  // R(0) = 1 (to round-off): a field with L = 0 (a linear one) and sum m u are kept
  for (int s : {2, 7, 33}) EXPECT_NEAR(rkl2_amplification(0.0, s), 1.0, 1e-14);
}

// issue 23: a step far beyond the explicit limit needed more stages than an int holds; the int
// cast of the root (2e16 at ratio 1e32) and the search after it never ended. Beyond the cap the
// count is cap + 1 (the fix's sts_max error), with no int overflow anywhere.
TEST(RKL2, StageCountBeyondTheCapDoesNotOverflow)
{
  EXPECT_EQ(rkl2_stages(1e32, 40), 41);
  EXPECT_EQ(rkl2_stages(1e300, 40), 41);
  EXPECT_EQ(rkl2_stages(std::numeric_limits<double>::infinity(), 40), 41);
  EXPECT_EQ(rkl2_stages(std::nan(""), 40), 41);
  EXPECT_EQ(rkl2_stages(1e32), (1 << 20) + 1);    // the default cap
  // at the cap itself: the cap
  EXPECT_EQ(rkl2_stages(rkl2_max_ratio(40), 40), 40);
  EXPECT_EQ(rkl2_stages(rkl2_max_ratio(40) * (1 + 1e-12), 40), 41);
  EXPECT_EQ(rkl2_stages(123.4, 40), rkl2_stages(123.4));
  // the real count for the message, and the largest ratio in double (no int s * s)
  EXPECT_DOUBLE_EQ(rkl2_stages_needed(1e32), std::ceil(0.5 * (-1.0 + std::sqrt(9.0 + 1.6e33))));
  EXPECT_DOUBLE_EQ(rkl2_max_ratio(100000), (1e10 + 1e5 - 2.0) / 4.0);
}
