/* ----------------------------------------------------------------------
   SPH-HYPDIFF: unit tests of the exact test-problem solutions and error norms (hypdiff_exact.h).
   No LAMMPS instance needed.

   The telegraph step, slab and ring solutions are compared with values from the project's pure
   python reference (shared/reference/telegraph_exact.py), tabulated by
   tools/make_telegraph_reference.py in data/telegraph_reference.txt. Independent checks made here:
   the Bessel functions against std::cyl_bessel_i, the telegraph PDE residual by finite
   differences, the front jumps, the tau -> 0 limit, and conservation by composite Gauss-Legendre
   quadrature split at the fronts.

   The data folder comes from the compile definition SPH_HYPDIFF_TEST_DATA (a string literal).
------------------------------------------------------------------------- */

#include "hypdiff_exact.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef SPH_HYPDIFF_TEST_DATA
#error "compile with -DSPH_HYPDIFF_TEST_DATA=\"\\\"/path/to/unittest/data\\\"\""
#endif

using namespace HypDiff;

namespace {

constexpr double PI = 3.14159265358979323846;

// ---------------------------------------------------------------- quadrature

// Composite 10-point Gauss-Legendre on [lo, hi], split at the given breakpoints (fronts, kinks),
// n panels per piece.
double integrate(const std::function<double(double)> &f, double lo, double hi,
                 std::vector<double> breaks = {}, int n = 200)
{
  static const double x10[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                                0.8650633666889845, 0.9739065285171717};
  static const double w10[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                                0.1494513491505806, 0.0666713443086881};
  breaks.push_back(lo);
  breaks.push_back(hi);
  std::sort(breaks.begin(), breaks.end());
  double s = 0.0;
  for (std::size_t b = 0; b + 1 < breaks.size(); ++b) {
    const double a0 = std::max(lo, breaks[b]), a1 = std::min(hi, breaks[b + 1]);
    if (!(a1 > a0)) continue;
    const double h = (a1 - a0) / n;
    for (int k = 0; k < n; ++k) {
      const double m = a0 + (k + 0.5) * h, hw = 0.5 * h;
      for (int i = 0; i < 5; ++i)
        s += hw * w10[i] * (f(m - hw * x10[i]) + f(m + hw * x10[i]));
    }
  }
  return s;
}

// ---------------------------------------------------------------- reference table

struct RefRow {
  std::string kind;
  std::vector<double> v;    // the columns after the kind; the last is the reference value
};

std::vector<RefRow> read_reference()
{
  const std::string path = std::string(SPH_HYPDIFF_TEST_DATA) + "/telegraph_reference.txt";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<RefRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    RefRow r;
    ss >> r.kind;
    double x;
    while (ss >> x) r.v.push_back(x);
    rows.push_back(r);
  }
  return rows;
}

}    // namespace

// ---------------------------------------------------------------- Bessel functions

TEST(Bessel, KnownValues)
{
  EXPECT_DOUBLE_EQ(bessel_i0e(0.0), 1.0);
  EXPECT_DOUBLE_EQ(bessel_i1e(0.0), 0.0);
  EXPECT_NEAR(bessel_i0e(1.0) * std::exp(1.0), 1.2660658777520082, 1e-15);
  EXPECT_NEAR(bessel_i1e(1.0) * std::exp(1.0), 0.5651591039924851, 1e-15);
  EXPECT_NEAR(bessel_i0e(10.0) * std::exp(10.0), 2815.716628466254, 1e-10);
  EXPECT_NEAR(bessel_i1e(10.0) * std::exp(10.0), 2670.988303701255, 1e-10);
  // large z: e^-z I_n(z) ~ 1/sqrt(2 pi z) (1 - (4n^2-1)/(8z) + ...)
  const double z = 1e6, pre = 1.0 / std::sqrt(2.0 * PI * z);
  EXPECT_NEAR(bessel_i0e(z) / pre, 1.0 + 1.0 / (8.0 * z), 1e-12);
  EXPECT_NEAR(bessel_i1e(z) / pre, 1.0 - 3.0 / (8.0 * z), 1e-12);
}

TEST(Bessel, ContinuousAtSeriesSwitch)
{
  // the power series is used up to z = 25, the asymptotic series above
  const double lo = 25.0, hi = std::nextafter(25.0, 100.0);
  EXPECT_NEAR(bessel_i0e(hi) / bessel_i0e(lo), 1.0, 1e-14);
  EXPECT_NEAR(bessel_i1e(hi) / bessel_i1e(lo), 1.0, 1e-14);
}

#if defined(__cpp_lib_math_special_functions) || defined(__STDCPP_MATH_SPEC_FUNCS__)
TEST(Bessel, AgreesWithStdCylBesselI)
{
  for (double z = 0.01; z < 700.0; z *= 1.17) {
    const double e = std::exp(-z);
    EXPECT_NEAR(bessel_i0e(z) / (std::cyl_bessel_i(0.0, z) * e), 1.0, 1e-13) << "z=" << z;
    EXPECT_NEAR(bessel_i1e(z) / (std::cyl_bessel_i(1.0, z) * e), 1.0, 1e-13) << "z=" << z;
  }
}
#endif

// ---------------------------------------------------------------- against the python reference

TEST(TelegraphReference, AgreesWithPython)
{
  const auto rows = read_reference();
  ASSERT_GE(rows.size(), 100u);
  std::map<std::string, double> worst;
  std::map<std::string, int> count;
  for (const auto &r : rows) {
    double got = 0.0, want = r.v.back();
    const auto &v = r.v;
    if (r.kind == "step") {
      ASSERT_EQ(v.size(), 5u);
      got = telegraph_step_response(v[0], v[1], v[2], v[3]);
    } else if (r.kind == "slab") {
      ASSERT_EQ(v.size(), 7u);
      got = slab_exact(v[0], v[1], v[2], v[3], v[4], v[5]);
    } else if (r.kind == "ring_hyp") {
      ASSERT_EQ(v.size(), 6u);
      got = ring_exact_hyperbolic(v[0], v[1], v[2], v[3], v[4]);
    } else if (r.kind == "ring_par") {
      ASSERT_EQ(v.size(), 5u);
      got = ring_exact_parabolic(v[0], v[1], v[2], v[3]);
    } else {
      FAIL() << "unknown kind " << r.kind;
    }
    const double err = std::fabs(got - want);
    // target 1e-6. What remains is the reference's own error: its 2000-interval Simpson sums
    // converge to our values (~5e-10 off at lambda t = 500, < 1e-11 at lambda t <= 50)
    EXPECT_LT(err, 1e-9) << r.kind << " row with value " << want << " got " << got;
    worst[r.kind] = std::max(worst[r.kind], err);
    ++count[r.kind];
  }
  EXPECT_EQ(count.size(), 4u);
  for (const auto &w : worst) {
    std::cout << "  " << w.first << ": " << count[w.first] << " rows, max |C++ - python| = "
              << w.second << "\n";
    RecordProperty("max_err_" + w.first, std::to_string(w.second));
  }
}

// ---------------------------------------------------------------- step response properties

TEST(TelegraphStep, LimitsAndConventions)
{
  EXPECT_EQ(telegraph_step_response(0.3, 0.0, 1.0, 1.0), 1.0);
  EXPECT_EQ(telegraph_step_response(-0.3, -1.0, 1.0, 1.0), -1.0);
  EXPECT_EQ(telegraph_step_response(0.0, 0.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(telegraph_step_response(0.0, 1.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(telegraph_step_response(-0.2, 1.0, 0.0, 1.0), -1.0);    // kappa = 0: frozen
  // outside the light cone the initial state is untouched
  EXPECT_EQ(telegraph_step_response(1.5, 1.0, 1.0, 1.0), 1.0);
  EXPECT_EQ(telegraph_step_response(-1.5, 1.0, 1.0, 1.0), -1.0);
  // tau <= 0 is exactly the parabolic solution
  for (double x : {-0.7, 0.1, 2.0}) {
    EXPECT_DOUBLE_EQ(telegraph_step_response(x, 0.5, 2.0, 0.0), std::erf(x / std::sqrt(4.0)));
    EXPECT_DOUBLE_EQ(telegraph_step_response(x, 0.5, 2.0, -1.0), std::erf(x / std::sqrt(4.0)));
  }
  // odd in x
  for (double x : {0.01, 0.3, 0.77, 0.999})
    EXPECT_DOUBLE_EQ(telegraph_step_response(-x, 1.0, 1.0, 1.0),
                     -telegraph_step_response(x, 1.0, 1.0, 1.0));
  // exactly on the front: the mean of the two one-sided limits
  EXPECT_DOUBLE_EQ(telegraph_step_response(1.0, 1.0, 1.0, 1.0), 1.0 - 0.5 * std::exp(-0.5));
}

TEST(TelegraphStep, ParabolicLimit)
{
  // kappa = 1, t = 1: max_x |S - erf| ~ 0.08 / (lambda t) = 0.16 tau
  auto maxdev = [](double tau) {
    double m = 0.0;
    for (double x = -6.0; x <= 6.0; x += 0.01)
      m = std::max(m, std::fabs(telegraph_step_response(x, 1.0, 1.0, tau) - std::erf(x / 2.0)));
    return m;
  };
  const double d3 = maxdev(1e-3), d4 = maxdev(1e-4), d5 = maxdev(1e-5);
  EXPECT_LT(d4, 1e-4);
  EXPECT_LT(d5, 1e-5);
  EXPECT_NEAR(d3 / d4, 10.0, 1.0);    // first order in tau
  EXPECT_NEAR(d4 / d5, 10.0, 1.0);
  // the switch to erf above TELEGRAPH_PARABOLIC_LAMBDA_T is invisible at the 1e-9 level
  const double tau_sw = 0.5 / TELEGRAPH_PARABOLIC_LAMBDA_T;
  for (double x : {0.1, 0.5, 1.0, 2.0, 3.0}) {
    const double below = telegraph_step_response(x, 1.0, 1.0, tau_sw * 1.0001);
    const double above = telegraph_step_response(x, 1.0, 1.0, tau_sw * 0.9999);
    EXPECT_NEAR(below, above, 1e-9) << "x=" << x;
  }
}

TEST(TelegraphStep, FrontJump)
{
  const double uL = 2.0, uR = 1.0, eps = 1e-9;
  for (double kappa : {1.0, 0.01})
    for (double tau : {1.0, 0.1, 0.5})
      for (double t : {0.2, 1.0, 3.0}) {
        const double vt = std::sqrt(kappa / tau) * t;
        const double expect = 0.5 * std::fabs(uR - uL) * std::exp(-t / (2.0 * tau));
        const double jr = slab_exact(vt + eps, t, kappa, tau, uL, uR) -
            slab_exact(vt - eps, t, kappa, tau, uL, uR);
        const double jl = slab_exact(-vt + eps, t, kappa, tau, uL, uR) -
            slab_exact(-vt - eps, t, kappa, tau, uL, uR);
        EXPECT_NEAR(std::fabs(jr), expect, 1e-8) << "kappa=" << kappa << " tau=" << tau << " t=" << t;
        EXPECT_NEAR(std::fabs(jl), expect, 1e-8) << "kappa=" << kappa << " tau=" << tau << " t=" << t;
        EXPECT_LT(jr, 0.0);    // u decreases from uL to uR across both fronts
        EXPECT_LT(jl, 0.0);
      }
}

TEST(TelegraphStep, FiniteBoundedMonotoneAtLargeLambdaT)
{
  // the reference's unscaled Bessel series overflows near lambda t = 700
  for (double lt : {1e2, 1e3, 1e4, 1e6, 1e9}) {
    const double kappa = 1.0, t = 1.0, tau = 0.5 * t / lt;
    const double vt = std::sqrt(kappa / tau) * t, w = std::sqrt(4.0 * kappa * t);
    std::vector<double> xs;
    for (int i = -400; i <= 400; ++i) xs.push_back(i * 0.02 * w);    // the diffusion zone
    for (int i = -100; i <= 100; ++i) xs.push_back(i * 0.012 * vt);   // out to and past the fronts
    std::sort(xs.begin(), xs.end());
    double prev = -2.0;
    for (double x : xs) {
      const double S = telegraph_step_response(x, t, kappa, tau);
      ASSERT_TRUE(std::isfinite(S)) << "lambda t=" << lt << " x=" << x;
      EXPECT_LE(std::fabs(S), 1.0 + 1e-14);
      EXPECT_GE(S, prev - 1e-14) << "not monotone, lambda t=" << lt << " x=" << x;
      prev = S;
    }
    EXPECT_NEAR(telegraph_step_response(0.3 * w, t, kappa, tau), std::erf(0.3), 0.1 / lt);
  }
}

TEST(TelegraphStep, SatisfiesTelegraphEquation)
{
  // tau S_tt + S_t = kappa S_xx inside the light cone, by central differences (h^2 error ~1e-7)
  const double kappa = 0.7, tau = 0.4, h = 2e-3;
  const double v = std::sqrt(kappa / tau);
  for (double t : {0.5, 1.0, 2.5})
    for (double xi : {0.05, 0.3, -0.6, 0.85}) {
      const double x = xi * v * t;
      auto S = [&](double xx, double tt) { return telegraph_step_response(xx, tt, kappa, tau); };
      const double s0 = S(x, t);
      const double stt = (S(x, t + h) - 2.0 * s0 + S(x, t - h)) / (h * h);
      const double st = (S(x, t + h) - S(x, t - h)) / (2.0 * h);
      const double sxx = (S(x + h, t) - 2.0 * s0 + S(x - h, t)) / (h * h);
      const double scale = std::fabs(st) + std::fabs(kappa * sxx);    // ~0.02-0.3 here
      EXPECT_NEAR(tau * stt + st - kappa * sxx, 0.0, 2e-6 * scale)
          << "t=" << t << " x=" << x;
    }
}

TEST(TelegraphStep, ConservesHeat)
{
  // int (u - u_initial) dx = 0: what leaves the hot side enters the cold side
  const double kappa = 1.0, tau = 1.0, uL = 2.0, uR = 1.0;
  for (double t : {0.3, 1.0, 4.0}) {
    const double vt = std::sqrt(kappa / tau) * t, L = vt + 1.0;
    auto du = [&](double x) {
      return slab_exact(x, t, kappa, tau, uL, uR) - (x < 0.0 ? uL : uR);
    };
    const double total = integrate(du, -L, L, {-vt, 0.0, vt}, 50);
    const double half = integrate(du, 0.0, L, {vt}, 50);
    EXPECT_NEAR(total, 0.0, 1e-12) << "t=" << t;
    EXPECT_GT(half, 1e-3);    // heat did cross x = 0
  }
  // parabolic check of the half-integral: int_0^inf (1 - erf(x/D)) dx = D / sqrt(pi)
  const double t = 1.0, kappa2 = 1.0, D = std::sqrt(4.0 * kappa2 * t);
  const double half = integrate([&](double x) { return 1.0 - telegraph_step_response(x, t, kappa2, 0.0); },
                                0.0, 12.0 * D, {}, 100);
  EXPECT_NEAR(half, D / std::sqrt(PI), 1e-12);
}

TEST(TelegraphStepTable, MatchesDirectEvaluation)
{
  for (double tau : {3.0, 1.0, 0.1, 0.01, 1e-4, 1e-6}) {
    const double t = 1.3, kappa = 0.8, vt = std::sqrt(kappa / tau) * t;
    const TelegraphStepTable T(t, kappa, tau);
    EXPECT_FALSE(T.parabolic());
    const double w = std::sqrt(4.0 * kappa * t), span = std::min(1.2 * vt, 8.0 * w);
    double m = 0.0;
    for (int i = -1000; i <= 1000; ++i) {
      const double x = span * i / 1000.0 + 1e-7;
      m = std::max(m, std::fabs(T(x) - telegraph_step_response(x, t, kappa, tau)));
    }
    EXPECT_LT(m, 1e-10) << "tau=" << tau;
    // fronts exactly
    EXPECT_NEAR(T(vt * (1.0 - 1e-12)) - T(vt * (1.0 + 1e-12)), -std::exp(-0.5 * t / tau), 1e-10);
    EXPECT_EQ(T(1.01 * vt), 1.0);
    EXPECT_EQ(T(-1.01 * vt), -1.0);
  }
  const TelegraphStepTable P(1.0, 1.0, 0.0);
  EXPECT_TRUE(P.parabolic());
  EXPECT_DOUBLE_EQ(P(0.4), std::erf(0.2));
  EXPECT_THROW(TelegraphStepTable(1.0, 1.0, 1.0, 1), std::invalid_argument);
}

// ---------------------------------------------------------------- slab

TEST(Slab, InitialAndFarField)
{
  EXPECT_EQ(slab_exact(-0.1, 0.0, 1.0, 1.0, 2.0, 1.0), 2.0);
  EXPECT_EQ(slab_exact(0.1, 0.0, 1.0, 1.0, 2.0, 1.0), 1.0);
  EXPECT_EQ(slab_exact(-1.1, 1.0, 1.0, 1.0, 2.0, 1.0), 2.0);
  EXPECT_EQ(slab_exact(1.1, 1.0, 1.0, 1.0, 2.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(slab_exact(0.0, 1.0, 1.0, 1.0, 2.0, 1.0), 1.5);
}

// ---------------------------------------------------------------- ring

TEST(Ring, BandAndParabolicLimit)
{
  EXPECT_EQ(ring_exact_hyperbolic(0.45, 0.0, 10.0, 0.01, 0.1), 10.0);
  EXPECT_EQ(ring_exact_hyperbolic(0.7, 0.0, 10.0, 0.01, 0.1), 10.0);    // r2 itself is outside
  EXPECT_EQ(ring_exact_parabolic(0.75, 0.0, 10.0, 0.01), 10.0);
  // t = 0: the initial patch
  EXPECT_EQ(ring_exact_hyperbolic(0.6, 0.1, 0.0, 0.01, 0.1), 12.0);
  EXPECT_EQ(ring_exact_hyperbolic(0.6, 0.4, 0.0, 0.01, 0.1), 10.0);
  EXPECT_EQ(ring_exact_parabolic(0.6, 0.1, 0.0, 0.01), 12.0);
  for (double phi : {-2.0, -0.3, 0.0, 0.2, 0.9, 3.0})
    EXPECT_DOUBLE_EQ(ring_exact_hyperbolic(0.6, phi, 10.0, 0.01, 0.0),
                     ring_exact_parabolic(0.6, phi, 10.0, 0.01));
  // small tau approaches the parabolic solution
  for (double phi : {0.0, 0.3, 0.6})
    EXPECT_NEAR(ring_exact_hyperbolic(0.6, phi, 10.0, 0.01, 1e-4),
                ring_exact_parabolic(0.6, phi, 10.0, 0.01), 1e-4);
}

TEST(Ring, WrapsAngle)
{
  // phi - phi0 is wrapped into (-pi, pi]: a patch at phi0 = 3 seen from phi = -3
  const double a = ring_exact_hyperbolic(0.6, -3.0, 10.0, 0.01, 1.0, 3.0);
  const double b = ring_exact_hyperbolic(0.6, 2.0 * PI - 6.0, 10.0, 0.01, 1.0, 0.0);
  EXPECT_NEAR(a, b, 1e-13);
  EXPECT_NEAR(ring_exact_parabolic(0.6, 0.3 + 2.0 * PI, 10.0, 0.01),
              ring_exact_parabolic(0.6, 0.3, 10.0, 0.01), 1e-13);
  EXPECT_GT(a, 10.0 + 1e-3);
}

TEST(Ring, PeriodicImagesConserveHeatOnTheCircle)
{
  const double r = 0.6, dphi = PI / 12.0, heat0 = 2.0 * 2.0 * r * dphi;    // (u_hot-u_bg) 2 r dphi
  // parabolic, sqrt(4 kappa t) = 2 > pi r: the spread wraps round the ring
  {
    auto du = [&](double phi) {
      return ring_exact_parabolic(r, phi, 100.0, 0.01, 0.0, dphi, 0.5, 0.7, 10.0, 12.0, 3) - 10.0;
    };
    EXPECT_NEAR(integrate(du, -PI, PI, {}, 200) * r, heat0, 1e-10);
    // without images heat is lost round the back
    auto du0 = [&](double phi) { return ring_exact_parabolic(r, phi, 100.0, 0.01) - 10.0; };
    EXPECT_LT(integrate(du0, -PI, PI, {}, 200) * r, 0.9 * heat0);
    // periodic and continuous at phi = +-pi
    EXPECT_NEAR(du(PI), du(-PI + 1e-12), 1e-10);
  }
  // hyperbolic, tau = 1 (v = 0.1), t = 30: the fronts at arc vt + r dphi = 3.16 > pi r
  {
    const double t = 30.0, kappa = 0.01, tau = 1.0, vt = std::sqrt(kappa / tau) * t;
    auto du = [&](double phi) {
      return ring_exact_hyperbolic(r, phi, t, kappa, tau, 0.0, dphi, 0.5, 0.7, 10.0, 12.0, 1) -
          10.0;
    };
    std::vector<double> br;    // front angles of all images, in (-pi, pi]
    for (int k = -2; k <= 2; ++k)
      for (double sgn1 : {-1.0, 1.0})
        for (double sgn2 : {-1.0, 1.0}) br.push_back((sgn1 * vt + sgn2 * r * dphi) / r + 2.0 * PI * k);
    EXPECT_NEAR(integrate(du, -PI, PI, br, 100) * r, heat0, 1e-10);
  }
}

TEST(Ring, FromStepTableMatches)
{
  const double t = 10.0, kappa = 0.01;
  for (double tau : {0.1, 1.0}) {
    const TelegraphStepTable T(t, kappa, tau);
    for (double r : {0.52, 0.6, 0.68})
      for (double phi = -3.1; phi < 3.1; phi += 0.1)
        EXPECT_NEAR(ring_exact_from_step(T, r, phi, 0.0, PI / 12.0, 0.5, 0.7, 10.0, 12.0),
                    ring_exact_hyperbolic(r, phi, t, kappa, tau), 1e-10);
  }
}

// ---------------------------------------------------------------- Gaussian pulse

TEST(GaussianPulse, ShapeAndConservation)
{
  const double kappa = 0.01, s0 = 0.1, u0 = 1.0, A = 1.0, xc = 0.5, yc = 0.4, zc = 0.3;
  // initial state and peak
  EXPECT_DOUBLE_EQ(gaussian_pulse_exact(xc, yc, zc, 0.0, kappa, s0, u0, A, xc, yc, zc), 2.0);
  EXPECT_DOUBLE_EQ(gaussian_pulse_exact(xc + 0.1, yc, zc, -1.0, kappa, s0, u0, A, xc, yc, zc),
                   1.0 + std::exp(-0.5));
  for (double t : {0.0, 0.3, 1.5, 10.0}) {
    const double sp = std::sqrt(s0 * s0 + 2.0 * kappa * t);
    EXPECT_NEAR(gaussian_pulse_exact(xc, yc, zc, t, kappa, s0, u0, A, xc, yc, zc),
                u0 + A * s0 / sp, 1e-15);
    // transverse profile unchanged (relative to the peak)
    EXPECT_NEAR((gaussian_pulse_exact(xc, yc + s0, zc, t, kappa, s0, u0, A, xc, yc, zc) - u0) /
                    (A * s0 / sp),
                std::exp(-0.5), 1e-14);
    auto du = [&](double x) {
      return gaussian_pulse_exact(x, yc, zc, t, kappa, s0, u0, A, xc, yc, zc) - u0;
    };
    EXPECT_NEAR(integrate(du, xc - 14.0 * sp, xc + 14.0 * sp, {xc}, 100),
                A * s0 * std::sqrt(2.0 * PI), 1e-13)
        << "t=" << t;
  }
}

TEST(GaussianPulse, PeriodicImageSum)
{
  // against a brute-force image sum, in both the image (sigma < 0.4 L) and Fourier regimes
  for (double sigma : {0.01, 0.1, 0.39, 0.41, 0.8, 3.0})
    for (double d : {-2.3, -0.5, 0.0, 0.17, 0.49, 7.9}) {
      const double L = 1.0;
      double brute = 0.0;
      for (int k = -300; k <= 300; ++k) brute += std::exp(-std::pow(d + k * L, 2) / (2.0 * sigma * sigma));
      EXPECT_NEAR(periodic_gaussian_1d(d, sigma, L), brute, 1e-13 * brute + 1e-300)
          << "sigma=" << sigma << " d=" << d;
    }
  EXPECT_DOUBLE_EQ(periodic_gaussian_1d(0.3, 0.2, 0.0), std::exp(-0.3 * 0.3 / 0.08));

  // tests.md §3: unit periodic box, sigma0 = 0.1, kappa = 0.01, t = 1.5 (sigma_par = 0.2)
  const double kappa = 0.01, s0 = 0.1, u0 = 1.0, A = 1.0, xc = 0.5, yc = 0.5, zc = 0.5, t = 1.5;
  auto u = [&](double x, double y, double z) {
    return gaussian_pulse_exact_periodic(x, y, z, t, kappa, s0, u0, A, xc, yc, zc, 1.0, 1.0, 1.0);
  };
  // periodic in every direction
  EXPECT_NEAR(u(0.1, 0.2, 0.3), u(1.1, -0.8, 2.3), 1e-14);
  // narrow in y, z: the images add nothing there; at the x-centre the images add ~e^-12.5
  EXPECT_NEAR(u(xc, yc, zc), gaussian_pulse_exact(xc, yc, zc, t, kappa, s0, u0, A, xc, yc, zc),
              1e-5);
  // heat per period is the non-periodic integral: A sigma0 sqrt(2 pi) (times the y,z profiles = 1)
  const double sp = std::sqrt(s0 * s0 + 2.0 * kappa * 10.0);    // t = 10: sigma_par 0.46 > 0.4 L
  auto duw = [&](double x) {
    return gaussian_pulse_exact_periodic(x, yc, zc, 10.0, kappa, s0, u0, A, xc, yc, zc, 1.0, 1.0,
                                         1.0) -
        u0;
  };
  EXPECT_GT(sp, 0.4);
  EXPECT_NEAR(integrate(duw, 0.0, 1.0, {}, 50), A * s0 * std::sqrt(2.0 * PI), 1e-13);
  auto du = [&](double x) { return u(x, yc, zc) - u0; };
  EXPECT_NEAR(integrate(du, 0.0, 1.0, {xc}, 50), A * s0 * std::sqrt(2.0 * PI), 1e-13);
  // y, z directions can be left non-periodic
  EXPECT_DOUBLE_EQ(
      gaussian_pulse_exact_periodic(xc, yc + 0.3, zc, 0.0, kappa, s0, u0, A, xc, yc, zc, 1.0, 0.0, 0.0),
      1.0 + std::exp(-4.5) * periodic_gaussian_1d(0.0, s0, 1.0));
}

// ---------------------------------------------------------------- error norms

TEST(ErrorNorms, KnownVectors)
{
  const std::vector<double> val = {1.0, 2.0, 3.0, 4.0}, ex = {1.0, 0.0, 3.0, 8.0};
  ErrorNorms n;
  EXPECT_EQ(n.l1(), 0.0);
  EXPECT_EQ(n.l2(), 0.0);
  EXPECT_EQ(n.linf(), 0.0);
  for (std::size_t i = 0; i < val.size(); ++i) n.add(val[i], ex[i]);
  EXPECT_EQ(n.count, 4);
  EXPECT_DOUBLE_EQ(n.l1(), 1.5);
  EXPECT_DOUBLE_EQ(n.l2(), std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(n.linf(), 4.0);

  // split over two "ranks" and merged: the same norms
  ErrorNorms a, b;
  a.add(val[0], ex[0]);
  a.add(val[3], ex[3]);
  b.add(val[1], ex[1]);
  b.add(val[2], ex[2]);
  ErrorNorms m;
  m.merge(b);
  m.merge(a);
  EXPECT_EQ(m.count, 4);
  EXPECT_DOUBLE_EQ(m.l1(), n.l1());
  EXPECT_DOUBLE_EQ(m.l2(), n.l2());
  EXPECT_DOUBLE_EQ(m.linf(), n.linf());

  // weighted (volume-weighted norm)
  ErrorNorms w;
  w.add(3.0, 1.0, 3.0);    // |d| = 2, weight 3
  w.add(0.0, 1.0, 1.0);    // |d| = 1, weight 1
  EXPECT_DOUBLE_EQ(w.l1(), 7.0 / 4.0);
  EXPECT_DOUBLE_EQ(w.l2(), std::sqrt(13.0 / 4.0));
  EXPECT_DOUBLE_EQ(w.linf(), 2.0);

  // a NaN is never hidden
  ErrorNorms bad;
  bad.add(1.0, 0.0);
  bad.add(std::numeric_limits<double>::quiet_NaN(), 0.0);
  bad.add(5.0, 0.0);
  EXPECT_TRUE(std::isnan(bad.l1()));
  EXPECT_TRUE(std::isnan(bad.linf()));
  ErrorNorms good;
  good.add(1.0, 0.0);
  good.merge(bad);
  EXPECT_TRUE(std::isnan(good.linf()));
}
