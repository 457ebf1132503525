/* ----------------------------------------------------------------------
   SPH-HYPDIFF: unit tests of the smoothing kernels (hypdiff_kernel.h). No LAMMPS instance needed.

   Everything physical is checked against independent computations done here: normalisation by
   composite Gauss-Legendre quadrature (split at the breakpoints of the piecewise splines),
   derivatives by fourth-order central finite differences, and the shapes against the textbook
   forms of the kernels written in terms of h.

   The folder with the shipped kernel files comes from the compile definition
   SPH_HYPDIFF_POTENTIALS (a string literal).
------------------------------------------------------------------------- */

#include "hypdiff_kernel.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef SPH_HYPDIFF_POTENTIALS
#error "compile with -DSPH_HYPDIFF_POTENTIALS=\"\\\"/path/to/potentials\\\"\""
#endif

using HypDiff::Kernel;
using HypDiff::KernelBasis;

namespace {

constexpr double PI = 3.14159265358979323846;

const std::vector<std::string> kBasisNames = {"cubic", "quintic", "wendland/c2", "wendland/c4",
                                               "wendland/c6"};
const std::vector<double> kHValues = {0.3, 1.0, 1.7};

// ---------------------------------------------------------------- quadrature

struct GaussRule {
  std::vector<double> x, w;    // nodes and weights on [-1,1]
};

// n-point Gauss-Legendre rule by Newton iteration on P_n (exact for polynomials of degree 2n-1).
GaussRule gauss_legendre(int n)
{
  GaussRule g;
  g.x.resize(n);
  g.w.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(PI * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    g.x[i] = x;
    g.w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return g;
}

// Composite Gauss-Legendre integral of f over [a,b], split at the given interior breakpoints and
// then into 'nsub' equal sub-intervals per piece.
double integrate(const std::function<double(double)> &f, double a, double b,
                 std::vector<double> breaks = {}, int nsub = 16)
{
  static const GaussRule g = gauss_legendre(12);
  std::vector<double> edges = {a};
  std::sort(breaks.begin(), breaks.end());
  for (double x : breaks)
    if (x > a && x < b) edges.push_back(x);
  edges.push_back(b);
  double sum = 0.0;
  for (std::size_t p = 0; p + 1 < edges.size(); ++p) {
    const double step = (edges[p + 1] - edges[p]) / nsub;
    for (int s = 0; s < nsub; ++s) {
      const double lo = edges[p] + s * step;
      const double mid = lo + 0.5 * step, half = 0.5 * step;
      for (std::size_t i = 0; i < g.x.size(); ++i) sum += g.w[i] * half * f(mid + half * g.x[i]);
    }
  }
  return sum;
}

// Breakpoints in q = r/H of the piecewise basis splines.
std::vector<double> basis_breaks(KernelBasis b)
{
  switch (b) {
    case KernelBasis::CUBIC_M4:
      return {0.5};
    case KernelBasis::QUINTIC_M6:
      return {1.0 / 3.0, 2.0 / 3.0};
    default:
      return {};
  }
}

std::vector<double> kernel_breaks(const Kernel &k)
{
  std::vector<double> q;
  for (const auto &t : k.terms()) {
    const auto b = basis_breaks(t.basis);
    q.insert(q.end(), b.begin(), b.end());
  }
  return q;
}

// 4 pi int_0^{2h} W r^2 dr, numerically.
double norm_3d(const Kernel &k, double h)
{
  const double H = 2.0 * h;
  std::vector<double> rb;
  for (double q : kernel_breaks(k)) rb.push_back(q * H);
  return 4.0 * PI *
      integrate([&](double r) { return k.w(r, h) * r * r; }, 0.0, H, rb);
}

bool near_break(const Kernel &k, double q, double dist)
{
  if (q < dist || q > 1.0 - dist) return true;
  for (double b : kernel_breaks(k))
    if (std::fabs(q - b) < dist) return true;
  return false;
}

// Fourth-order central difference.
double fd4(const std::function<double(double)> &f, double x, double d)
{
  return (-f(x + 2 * d) + 8 * f(x + d) - 8 * f(x - d) + f(x - 2 * d)) / (12 * d);
}

// Expect the exception of 'fn' to be std::runtime_error-derived and to mention every word.
template <class F> void expect_error_mentions(F fn, const std::vector<std::string> &words)
{
  bool thrown = false;
  try {
    fn();
  } catch (const std::exception &e) {
    thrown = true;
    const std::string msg = e.what();
    for (const auto &w : words)
      EXPECT_NE(msg.find(w), std::string::npos) << "message '" << msg << "' lacks '" << w << "'";
  }
  EXPECT_TRUE(thrown) << "no exception thrown";
}

void expect_text_error(const std::string &text, const std::vector<std::string> &words)
{
  SCOPED_TRACE("kernel text:\n" + text);
  EXPECT_THROW(Kernel::from_text(text, "test"), std::runtime_error);
  expect_error_mentions([&] { Kernel::from_text(text, "test"); }, words);
}

}    // namespace

// =============================================================== basis kernels, parametrised

class BasisKernel : public ::testing::TestWithParam<std::string> {
 protected:
  Kernel k = Kernel::from_name(GetParam());
  KernelBasis b = HypDiff::kernel_basis_from_name(GetParam());
};

TEST_P(BasisKernel, NameAndSingleTerm)
{
  EXPECT_EQ(k.name(), GetParam());
  ASSERT_EQ(k.terms().size(), 1u);
  EXPECT_EQ(k.terms()[0].basis, b);
  EXPECT_EQ(k.terms()[0].coefficient, 1.0);
  EXPECT_EQ(HypDiff::kernel_basis_names()[static_cast<int>(b)], GetParam());
}

TEST_P(BasisKernel, NormalisedIn3D)
{
  for (double h : kHValues) {
    SCOPED_TRACE("h = " + std::to_string(h));
    EXPECT_NEAR(norm_3d(k, h), 1.0, 1e-6);
    // Quadrature is exact for these piecewise polynomials, so it should be much better than that.
    EXPECT_NEAR(norm_3d(k, h), 1.0, 1e-12);
  }
}

TEST_P(BasisKernel, AnalyticNormMatchesNumericalIntegralOfShape)
{
  // Independent of Kernel: integrate the unnormalised shape f(q) q^2 over [0,1].
  const double I = integrate([&](double q) { return HypDiff::basis_shape(b, q) * q * q; }, 0.0,
                             1.0, basis_breaks(b));
  const double sigma_num = 1.0 / (4.0 * PI * I);
  EXPECT_NEAR(HypDiff::basis_norm_3d(b) / sigma_num, 1.0, 1e-12)
      << "basis_norm_3d = " << HypDiff::basis_norm_3d(b) << ", numerical " << sigma_num;
  // And the same integral by composite Simpson's rule (a different method, looser tolerance).
  auto simpson = [&](double a, double c, int n) {
    const double d = (c - a) / n;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double q = a + i * d;
      const double wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      s += wgt * HypDiff::basis_shape(b, q) * q * q;
    }
    return s * d / 3.0;
  };
  std::vector<double> e = {0.0};
  for (double x : basis_breaks(b)) e.push_back(x);
  e.push_back(1.0);
  double Is = 0.0;
  for (std::size_t i = 0; i + 1 < e.size(); ++i) Is += simpson(e[i], e[i + 1], 2000);
  EXPECT_NEAR(4.0 * PI * HypDiff::basis_norm_3d(b) * Is, 1.0, 1e-9);
}

TEST_P(BasisKernel, ZeroAtAndBeyondSupport)
{
  for (double h : kHValues) {
    SCOPED_TRACE("h = " + std::to_string(h));
    const double H = Kernel::support(h);
    EXPECT_EQ(H, 2.0 * h);
    EXPECT_EQ(k.w(H, h), 0.0);
    EXPECT_EQ(k.w(1.5 * H, h), 0.0);
    EXPECT_EQ(k.dw_dr(H, h), 0.0);
    EXPECT_EQ(k.dw_dr(3.0 * H, h), 0.0);
    EXPECT_EQ(k.dw_dh(1.01 * H, h), 0.0);
    // Continuous to zero at the edge: just inside, W is tiny compared with W(0).
    EXPECT_LT(k.w(H * (1.0 - 1e-4), h), 1e-10 * k.w(0.0, h));
    EXPECT_GT(k.w(H * (1.0 - 1e-4), h), 0.0);
  }
}

TEST_P(BasisKernel, NonNegativeAndMonotoneDecreasing)
{
  for (double h : kHValues) {
    SCOPED_TRACE("h = " + std::to_string(h));
    const double H = 2.0 * h;
    const int n = 5000;
    const double w0 = k.w(0.0, h);
    EXPECT_GT(w0, 0.0);
    double prev = w0;
    for (int i = 1; i <= n; ++i) {
      const double r = H * i / n;
      const double w = k.w(r, h);
      ASSERT_GE(w, 0.0) << "r = " << r;
      ASSERT_LE(w, prev) << "not decreasing at r = " << r;
      ASSERT_LE(k.dw_dr(r, h), 0.0) << "r = " << r;
      if (i < n) {
        ASSERT_LT(k.dw_dr(r, h), 0.0) << "flat at r = " << r;
      }
      prev = w;
    }
  }
}

TEST_P(BasisKernel, SmoothAtOriginAndAcrossBreakpoints)
{
  // f'(0) = 0 (a cusp at the origin would be unphysical).
  EXPECT_NEAR(HypDiff::basis_shape_derivative(b, 0.0), 0.0, 1e-13);
  EXPECT_EQ(HypDiff::basis_shape(b, 1.0), 0.0);
  EXPECT_EQ(HypDiff::basis_shape_derivative(b, 1.0), 0.0);
  // The splines are C^1 (M4: C^2 in fact) at their internal breakpoints.
  const double e = 1e-9;
  for (double q : basis_breaks(b)) {
    SCOPED_TRACE("breakpoint q = " + std::to_string(q));
    EXPECT_NEAR(HypDiff::basis_shape(b, q - e), HypDiff::basis_shape(b, q + e), 1e-8);
    EXPECT_NEAR(HypDiff::basis_shape_derivative(b, q - e),
                HypDiff::basis_shape_derivative(b, q + e), 1e-7);
  }
}

TEST_P(BasisKernel, ShapeDerivativeMatchesFiniteDifference)
{
  const double d = 1e-4;
  for (int i = 0; i < 400; ++i) {
    const double q = (i + 0.5) / 400.0;
    if (near_break(k, q, 5 * d)) continue;
    const double fd = fd4([&](double x) { return HypDiff::basis_shape(b, x); }, q, d);
    const double an = HypDiff::basis_shape_derivative(b, q);
    EXPECT_NEAR(an, fd, 1e-6 * std::fabs(an) + 1e-11) << "q = " << q;
  }
}

TEST_P(BasisKernel, DwDrMatchesFiniteDifference)
{
  for (double h : kHValues) {
    SCOPED_TRACE("h = " + std::to_string(h));
    const double H = 2.0 * h;
    const double d = 1e-4 * H;
    const double scale = k.w(0.0, h) / H;    // typical size of dW/dr
    int checked = 0;
    for (int i = 0; i < 397; ++i) {
      const double q = (i + 0.5) / 397.0;
      if (near_break(k, q, 5e-4)) continue;
      const double r = q * H;
      const double fd = fd4([&](double x) { return k.w(x, h); }, r, d);
      const double an = k.dw_dr(r, h);
      EXPECT_NEAR(an, fd, 1e-6 * std::fabs(an) + 1e-12 * scale) << "r = " << r;
      ++checked;
    }
    EXPECT_GT(checked, 380);
  }
}

TEST_P(BasisKernel, DwDhMatchesFiniteDifference)
{
  for (double h : kHValues) {
    SCOPED_TRACE("h = " + std::to_string(h));
    const double H = 2.0 * h;
    const double d = 1e-4 * h;
    const double scale = k.w(0.0, h) / h;
    for (int i = 0; i < 397; ++i) {
      const double q = i / 397.0 + 0.3 / 397.0;
      if (near_break(k, q, 5e-4)) continue;
      const double r = q * H;
      const double fd = fd4([&](double x) { return k.w(r, x); }, h, d);
      const double an = k.dw_dh(r, h);
      EXPECT_NEAR(an, fd, 1e-6 * std::fabs(an) + 1e-12 * scale) << "r = " << r;
    }
    // At the centre W = W(0) ~ h^-3, so dW/dh = -3 W(0)/h.
    EXPECT_NEAR(k.dw_dh(0.0, h), -3.0 * k.w(0.0, h) / h, 1e-13 * scale);
  }
}

TEST_P(BasisKernel, WAndDwDrAgreesWithSeparateCalls)
{
  for (double h : kHValues) {
    const double H = 2.0 * h;
    for (int i = 0; i <= 220; ++i) {
      const double r = H * i / 200.0;    // includes r = 0, r = H and beyond
      double w = -1.0, dw = -1.0;
      k.w_and_dw_dr(r, h, w, dw);
      EXPECT_NEAR(w, k.w(r, h), 1e-14 * k.w(0.0, h)) << "r = " << r << " h = " << h;
      EXPECT_NEAR(dw, k.dw_dr(r, h), 1e-14 * k.w(0.0, h) / H) << "r = " << r << " h = " << h;
    }
  }
}

TEST_P(BasisKernel, ScalesSelfSimilarlyWithH)
{
  // W(r,h) = h^-3 W(r/h, 1): the kernel has no length scale other than h.
  for (double h : kHValues)
    for (int i = 0; i < 50; ++i) {
      const double x = 2.0 * (i + 0.37) / 50.0;
      EXPECT_NEAR(k.w(x * h, h) * h * h * h, k.w(x, 1.0), 1e-13 * k.w(0.0, 1.0));
      EXPECT_NEAR(k.dw_dr(x * h, h) * h * h * h * h, k.dw_dr(x, 1.0), 1e-13 * k.w(0.0, 1.0));
    }
}

INSTANTIATE_TEST_SUITE_P(AllBases, BasisKernel, ::testing::ValuesIn(kBasisNames),
                         [](const ::testing::TestParamInfo<std::string> &info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '/', '_');
                           return s;
                         });

// =============================================================== literature forms

TEST(KernelLiterature, CubicIsMonaghanLattanzioM4)
{
  // Monaghan & Lattanzio (1985), s = r/h, support 2h:
  // W = 1/(pi h^3) { 1 - 3/2 s^2 + 3/4 s^3 (s<1); 1/4 (2-s)^3 (1<=s<2) }.
  const Kernel k = Kernel::from_name("cubic");
  for (double h : kHValues)
    for (int i = 0; i <= 240; ++i) {
      const double r = 2.4 * h * i / 240.0, s = r / h;
      double ref = 0.0;
      if (s < 1.0)
        ref = 1.0 - 1.5 * s * s + 0.75 * s * s * s;
      else if (s < 2.0)
        ref = 0.25 * (2.0 - s) * (2.0 - s) * (2.0 - s);
      ref /= PI * h * h * h;
      EXPECT_NEAR(k.w(r, h), ref, 1e-13 * k.w(0.0, h)) << "r = " << r << " h = " << h;
    }
}

TEST(KernelLiterature, QuinticIsM6)
{
  // Quintic M6 spline (Morris 1996; ChaNGa kernelM6), support 3 h6 = 2h, s = r/h6:
  // W = 1/(120 pi h6^3) [ (3-s)^5 - 6 (2-s)_+^5 + 15 (1-s)_+^5 ].
  const Kernel k = Kernel::from_name("quintic");
  auto p5 = [](double x) { return x > 0.0 ? x * x * x * x * x : 0.0; };
  for (double h : kHValues)
    for (int i = 0; i <= 240; ++i) {
      const double h6 = 2.0 * h / 3.0;
      const double r = 2.4 * h * i / 240.0, s = r / h6;
      const double ref = (p5(3.0 - s) - 6.0 * p5(2.0 - s) + 15.0 * p5(1.0 - s)) /
          (120.0 * PI * h6 * h6 * h6);
      EXPECT_NEAR(k.w(r, h), ref, 1e-13 * k.w(0.0, h)) << "r = " << r << " h = " << h;
    }
}

TEST(KernelLiterature, WendlandKernels)
{
  // Wendland (1995) functions with the 3D normalisations of Dehnen & Aly (2012), q = r/H.
  struct Ref {
    const char *name;
    std::function<double(double)> f;
    double sigma;
  };
  const std::vector<Ref> refs = {
      {"wendland/c2", [](double q) { return std::pow(1 - q, 4) * (1 + 4 * q); }, 21 / (2 * PI)},
      {"wendland/c4",
       [](double q) { return std::pow(1 - q, 6) * (1 + 6 * q + 35.0 / 3.0 * q * q); },
       495 / (32 * PI)},
      {"wendland/c6",
       [](double q) { return std::pow(1 - q, 8) * (1 + 8 * q + 25 * q * q + 32 * q * q * q); },
       1365 / (64 * PI)},
  };
  for (const auto &ref : refs) {
    const Kernel k = Kernel::from_name(ref.name);
    for (double h : kHValues)
      for (int i = 0; i < 200; ++i) {
        const double H = 2.0 * h, q = (i + 0.5) / 200.0;
        EXPECT_NEAR(k.w(q * H, h), ref.sigma * ref.f(q) / (H * H * H), 1e-13 * k.w(0.0, h))
            << ref.name << " q = " << q;
      }
  }
}

// =============================================================== self-contribution correction

TEST(KernelSelfFactor, WendlandC2MatchesGasoline)
{
  // gasoline: "1-0.0454684 at Ns=64" for the Wendland C2 kernel.
  const Kernel k = Kernel::from_name("wendland/c2");
  EXPECT_TRUE(k.has_self_correction());
  EXPECT_NEAR(k.self_factor(64.0) / (1.0 - 0.0454684), 1.0, 1e-4);
  EXPECT_NEAR(k.self_factor(64.0), 1.0 - 0.0454684, 1e-6);
}

TEST(KernelSelfFactor, FormulaAndParameters)
{
  struct P {
    const char *name;
    double a, b;
  };
  for (const P &p : {P{"wendland/c2", 0.0294, 0.977}, P{"wendland/c4", 0.01342, 1.579},
                     P{"wendland/c6", 0.0116, 2.236}}) {
    const Kernel k = Kernel::from_name(p.name);
    EXPECT_EQ(k.self_a(), p.a) << p.name;
    EXPECT_EQ(k.self_b(), p.b) << p.name;
    EXPECT_NEAR(k.self_factor(100.0), 1.0 - p.a, 1e-15) << p.name;
    for (double n : {32.0, 64.0, 200.0, 400.0})
      EXPECT_NEAR(k.self_factor(n), 1.0 - p.a * std::pow(n / 100.0, -p.b), 1e-15) << p.name;
    // More neighbours -> smaller correction.
    EXPECT_LT(k.self_factor(50.0), k.self_factor(200.0)) << p.name;
    EXPECT_LT(k.self_factor(200.0), 1.0) << p.name;
  }
}

TEST(KernelSelfFactor, SplinesHaveNone)
{
  for (const char *name : {"cubic", "quintic"}) {
    const Kernel k = Kernel::from_name(name);
    EXPECT_FALSE(k.has_self_correction()) << name;
    EXPECT_EQ(k.self_factor(64.0), 1.0) << name;
    EXPECT_EQ(k.self_factor(10.0), 1.0) << name;
  }
}

// =============================================================== kernel text parsing

TEST(KernelText, TwoTermCombination)
{
  const std::string text = "# an illustrative mixture\n"
                           "name mix37   # trailing comment\n"
                           "\n"
                           "   basis wendland/c2 0.3\n"
                           "#basis cubic 1.0   (commented out, must be ignored)\n"
                           "basis wendland/c4 0.7 # another comment\n";
  const Kernel k = Kernel::from_text(text, "mix");
  EXPECT_EQ(k.name(), "mix37");
  ASSERT_EQ(k.terms().size(), 2u);
  EXPECT_EQ(k.terms()[0].basis, KernelBasis::WENDLAND_C2);
  EXPECT_EQ(k.terms()[0].coefficient, 0.3);
  EXPECT_EQ(k.terms()[1].basis, KernelBasis::WENDLAND_C4);
  EXPECT_EQ(k.terms()[1].coefficient, 0.7);
  // No self_correction line and several terms: no correction.
  EXPECT_FALSE(k.has_self_correction());
  EXPECT_EQ(k.self_factor(64.0), 1.0);

  const Kernel c2 = Kernel::from_name("wendland/c2"), c4 = Kernel::from_name("wendland/c4");
  for (double h : {0.3, 1.7}) {
    EXPECT_NEAR(norm_3d(k, h), 1.0, 1e-12) << "h = " << h;
    for (int i = 0; i <= 20; ++i) {
      const double r = 2.0 * h * i / 20.0 * 0.999;
      const double ref = 0.3 * c2.w(r, h) + 0.7 * c4.w(r, h);
      EXPECT_NEAR(k.w(r, h), ref, 1e-14 * k.w(0.0, h)) << "r = " << r;
      const double dref = 0.3 * c2.dw_dr(r, h) + 0.7 * c4.dw_dr(r, h);
      EXPECT_NEAR(k.dw_dr(r, h), dref, 1e-14 * k.w(0.0, h) / h) << "r = " << r;
      const double href = 0.3 * c2.dw_dh(r, h) + 0.7 * c4.dw_dh(r, h);
      EXPECT_NEAR(k.dw_dh(r, h), href, 1e-14 * k.w(0.0, h) / h) << "r = " << r;
    }
    // Derivative of the combination against finite differences too.
    for (int i = 1; i < 50; ++i) {
      const double r = 2.0 * h * (i + 0.1) / 50.0;
      const double fd = fd4([&](double x) { return k.w(x, h); }, r, 1e-4 * h);
      EXPECT_NEAR(k.dw_dr(r, h), fd, 1e-6 * std::fabs(fd) + 1e-12 * k.w(0.0, h) / h);
    }
  }
}

TEST(KernelText, NegativeCoefficientAllowedIfStillValid)
{
  // 1.2 C4 - 0.2 C6 is still positive and monotone; it must be accepted and normalised.
  const Kernel k =
      Kernel::from_text("basis wendland/c4 1.2\nbasis wendland/c6 -0.2\n", "negmix");
  EXPECT_EQ(k.name(), "negmix");    // no name line: the source is used
  EXPECT_NEAR(norm_3d(k, 0.7), 1.0, 1e-12);
}

TEST(KernelText, SingleBasisInheritsStandardSelfCorrection)
{
  const Kernel k = Kernel::from_text("name c4\nbasis wendland/c4 1.0\n");
  EXPECT_EQ(k.self_a(), 0.01342);
  EXPECT_EQ(k.self_b(), 1.579);
  const Kernel c = Kernel::from_text("basis cubic 1\n");
  EXPECT_FALSE(c.has_self_correction());
}

TEST(KernelText, ExplicitSelfCorrection)
{
  const Kernel k =
      Kernel::from_text("basis wendland/c2 0.5\nbasis wendland/c6 0.5\nself_correction 0.02 1.5\n");
  EXPECT_TRUE(k.has_self_correction());
  EXPECT_EQ(k.self_a(), 0.02);
  EXPECT_EQ(k.self_b(), 1.5);
  EXPECT_NEAR(k.self_factor(100.0), 0.98, 1e-15);
  EXPECT_NEAR(k.self_factor(64.0), 1.0 - 0.02 * std::pow(0.64, -1.5), 1e-15);
  // An explicit line overrides the standard value of a single basis, including switching it off.
  const Kernel off = Kernel::from_text("basis wendland/c2 1.0\nself_correction 0 0\n");
  EXPECT_FALSE(off.has_self_correction());
  EXPECT_EQ(off.self_factor(64.0), 1.0);
}

// =============================================================== bad input

TEST(KernelTextErrors, UnknownBasisListsAllowedNames)
{
  expect_text_error("basis gaussian 1.0\n",
                    {"gaussian", "cubic", "quintic", "wendland/c2", "wendland/c4", "wendland/c6"});
  EXPECT_THROW(Kernel::from_name("gaussian"), std::invalid_argument);
  expect_error_mentions([] { Kernel::from_name("wendland/c8"); },
                        {"wendland/c8", "cubic", "wendland/c6"});
}

TEST(KernelTextErrors, CoefficientsMustSumToOne)
{
  expect_text_error("basis wendland/c2 0.5\nbasis wendland/c4 0.4\n", {"sum", "1"});
  expect_text_error("basis cubic 2.0\n", {"sum"});
}

TEST(KernelTextErrors, MissingCoefficient)
{
  expect_text_error("name x\nbasis cubic\n", {"missing", "coefficient", ":2:"});
  expect_text_error("basis\n", {"missing", "basis"});
}

TEST(KernelTextErrors, NonNumericCoefficient)
{
  expect_text_error("basis cubic abc\n", {"coefficient", "abc"});
  expect_text_error("basis cubic 1.0x\n", {"coefficient", "1.0x"});
  expect_text_error("basis cubic nan\n", {"coefficient", "nan"});
  expect_text_error("basis cubic 1e999\n", {"coefficient", "1e999"});
  expect_text_error("basis cubic 1\nself_correction 0.1 b\n", {"self_correction", "'b'"});
}

TEST(KernelTextErrors, UnknownKeyword)
{
  expect_text_error("name x\n\nkernel cubic 1.0\n", {"kernel", "keyword", ":3:"});
}

TEST(KernelTextErrors, NoBasisLine)
{
  expect_text_error("name lonely\n", {"basis"});
  expect_text_error("", {"basis"});
  expect_text_error("# only a comment\n", {"basis"});
}

TEST(KernelTextErrors, TrailingJunk)
{
  expect_text_error("basis cubic 1.0 extra\n", {"extra"});
  expect_text_error("name two words\nbasis cubic 1.0\n", {"words", ":1:"});
  expect_text_error("basis cubic 1.0\nself_correction 0.1 1.0 9\n", {"'9'", ":2:"});
}

TEST(KernelTextErrors, NonMonotoneCombination)
{
  // 2 C2 - M4 is positive at the centre but goes negative near the edge of the support.
  expect_text_error("basis wendland/c2 2.0\nbasis cubic -1.0\n", {"monoton"});
  // 1.5 M4 - 0.5 C6 is positive at the centre but rises away from it (W''(0) > 0).
  expect_text_error("basis cubic 1.5\nbasis wendland/c6 -0.5\n", {"monoton"});
  // 2 C2 - C6 is negative at the centre.
  expect_text_error("basis wendland/c6 -1.0\nbasis wendland/c2 2.0\n", {"positive"});
}

TEST(KernelTextErrors, SelfCorrectionOutOfRange)
{
  expect_text_error("basis cubic 1.0\nself_correction 1.5 1.0\n", {"self_correction"});
  expect_text_error("basis cubic 1.0\nself_correction -0.1 1.0\n", {"self_correction"});
}

TEST(KernelTextErrors, NonexistentFile)
{
  const std::string path = "/nonexistent/dir/none.kernel";
  EXPECT_THROW(Kernel::from_file(path), std::runtime_error);
  expect_error_mentions([&] { Kernel::from_file(path); }, {path});
}

// =============================================================== shipped kernel files

namespace {
std::vector<std::filesystem::path> shipped_kernel_files()
{
  std::vector<std::filesystem::path> files;
  for (const auto &e : std::filesystem::directory_iterator(SPH_HYPDIFF_POTENTIALS))
    if (e.is_regular_file() && e.path().extension() == ".kernel") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}
}    // namespace

TEST(ShippedKernelFiles, AllLoadAndAreNormalised)
{
  const auto files = shipped_kernel_files();
  ASSERT_GE(files.size(), 6u) << "in " << SPH_HYPDIFF_POTENTIALS;
  for (const auto &f : files) {
    SCOPED_TRACE(f.string());
    Kernel k;
    ASSERT_NO_THROW(k = Kernel::from_file(f.string()));
    EXPECT_FALSE(k.name().empty());
    EXPECT_NE(k.name(), f.string()) << "file has no 'name' line";
    for (double h : {0.3, 1.7}) {
      EXPECT_NEAR(norm_3d(k, h), 1.0, 1e-6) << "h = " << h;
      double prev = k.w(0.0, h);
      const double tol = 1e-11 * prev;    // fitted polynomials vanish at q = 1 to ~1e-13
      for (int i = 1; i <= 2000; ++i) {
        const double w = k.w(2.0 * h * i / 2000.0, h);
        ASSERT_GE(w, -tol);
        ASSERT_LE(w, prev + tol);
        prev = w;
      }
    }
    if (k.terms().size() == 1 && k.terms()[0].coefficient == 1.0 &&
        k.terms()[0].basis != HypDiff::KernelBasis::POLYNOMIAL) {
      const std::string bname =
          HypDiff::kernel_basis_names()[static_cast<int>(k.terms()[0].basis)];
      const Kernel ref = Kernel::from_name(bname);
      EXPECT_EQ(k.name(), bname);
      EXPECT_EQ(k.self_a(), ref.self_a());
      EXPECT_EQ(k.self_b(), ref.self_b());
      for (double h : {0.3, 1.7})
        for (int i = 0; i <= 100; ++i) {
          const double r = 2.0 * h * i / 100.0;
          EXPECT_NEAR(k.w(r, h), ref.w(r, h), 1e-14 * ref.w(0.0, h)) << "r = " << r;
          EXPECT_NEAR(k.dw_dr(r, h), ref.dw_dr(r, h), 1e-14 * ref.w(0.0, h) / h) << "r = " << r;
        }
    }
  }
}

TEST(ShippedKernelFiles, StandardSetIsPresent)
{
  const std::string dir = SPH_HYPDIFF_POTENTIALS;
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"cubic.kernel", "cubic"},
      {"quintic.kernel", "quintic"},
      {"wendland_c2.kernel", "wendland/c2"},
      {"wendland_c4.kernel", "wendland/c4"},
      {"wendland_c6.kernel", "wendland/c6"}};
  for (const auto &[file, basis] : expected) {
    SCOPED_TRACE(file);
    const Kernel k = Kernel::from_file(dir + "/" + file);
    ASSERT_EQ(k.terms().size(), 1u);
    EXPECT_EQ(k.terms()[0].basis, HypDiff::kernel_basis_from_name(basis));
    EXPECT_EQ(k.terms()[0].coefficient, 1.0);
    EXPECT_EQ(k.name(), basis);
    const Kernel ref = Kernel::from_name(basis);
    EXPECT_EQ(k.has_self_correction(), ref.has_self_correction());
    EXPECT_EQ(k.self_factor(64.0), ref.self_factor(64.0));
  }
  // The illustrative mixture.
  const Kernel mix = Kernel::from_file(dir + "/example_mix.kernel");
  ASSERT_EQ(mix.terms().size(), 2u);
  const Kernel c2 = Kernel::from_name("wendland/c2"), c4 = Kernel::from_name("wendland/c4");
  for (int i = 0; i <= 20; ++i) {
    const double r = 2.0 * i / 20.0;
    EXPECT_NEAR(mix.w(r, 1.0), 0.5 * c2.w(r, 1.0) + 0.5 * c4.w(r, 1.0), 1e-14 * mix.w(0.0, 1.0));
  }
}

// The optimised kernels of Wissing et al. (2025) as polynomial kernel files: the normalisation
// recomputed from the coefficients is the constant their gasoline carries, the derivative is the
// polynomial's, and f, f' vanish at the support radius.
TEST(ShippedKernelFiles, WissingPolynomialKernels)
{
  const std::string dir = SPH_HYPDIFF_POTENTIALS;
  const std::vector<std::pair<std::string, double>> files = {
      {"wissing_n64_lesph.kernel", 3.4318494020523547}, {"wissing_n64_gdsph.kernel", 3.1160348893350283},
      {"wissing_n128_lesph.kernel", 3.2796080864800374}, {"wissing_n128_gdsph.kernel", 3.279024374031148}};
  for (const auto &[file, sigma] : files) {
    SCOPED_TRACE(file);
    const Kernel k = Kernel::from_file(dir + "/" + file);
    ASSERT_EQ(k.terms().size(), 1u);
    ASSERT_EQ(k.terms()[0].basis, HypDiff::KernelBasis::POLYNOMIAL);
    EXPECT_FALSE(k.has_self_correction());
    EXPECT_NEAR(k.shape(0.0), sigma, 1e-11 * sigma);    // sigma f(0), f(0) = 1
    EXPECT_NEAR(norm_3d(k, 0.7), 1.0, 1e-10);
    EXPECT_NEAR(k.shape(1.0 - 1e-12), 0.0, 1e-11 * sigma);
    EXPECT_NEAR(k.shape_derivative(1.0 - 1e-12), 0.0, 1e-10 * sigma);
    EXPECT_EQ(k.shape_derivative(0.0), 0.0);    // c1 = 0: smooth at the origin
    EXPECT_EQ(k.shape(1.0), 0.0);
    for (double q : {0.1, 0.37, 0.62, 0.9}) {
      const double e = 1e-5;
      EXPECT_NEAR(k.shape_derivative(q), (k.shape(q + e) - k.shape(q - e)) / (2 * e), 1e-7 * sigma);
      double f, df;
      k.shape_and_derivative(q, f, df);
      EXPECT_EQ(f, k.shape(q));
      EXPECT_EQ(df, k.shape_derivative(q));
    }
  }
}

TEST(KernelTextErrors, PolynomialMustVanishAtTheSupport)
{
  // f = 1 - q^2 is monotone and positive but 0 only at q = 1 exactly with a kink: fine; f = 1 - q/2
  // does not vanish at q = 1
  EXPECT_NO_THROW(Kernel::from_text("polynomial 1.0 1 0 -1"));
  try {
    Kernel::from_text("polynomial 1.0 1 -0.5", "k");
    FAIL() << "accepted a kernel that does not vanish at q = 1";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("does not vanish at the support radius"), std::string::npos) << e.what();
  }
  try {
    Kernel::from_text("polynomial 1.0 1", "k");
    FAIL();
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("at least c0 c1"), std::string::npos) << e.what();
  }
}

// to the bit: the density pass takes W' and W of a support member from one call, and the later
// passes' kernel values must be the same numbers
TEST(KernelBasis, ShapeAndDerivativeTogetherMatchSeparate)
{
  for (const auto &name : HypDiff::kernel_basis_names()) {
    const HypDiff::KernelBasis b = HypDiff::kernel_basis_from_name(name);
    for (int k = 0; k <= 1000; ++k) {
      const double q = 1.05 * k / 1000.0;
      double f, df;
      basis_shape_and_derivative(b, q, f, df);
      EXPECT_EQ(f, basis_shape(b, q)) << name << " q=" << q;
      EXPECT_EQ(df, basis_shape_derivative(b, q)) << name << " q=" << q;
    }
    const Kernel one = Kernel::from_name(name);    // the one-basis fast path
    for (double q : {0.0, 0.13, 0.5, 0.77, 0.999}) {
      double s, ds;
      one.shape_and_derivative(q, s, ds);
      EXPECT_EQ(s, one.shape(q)) << name;
      EXPECT_EQ(ds, one.shape_derivative(q)) << name;
    }
  }
  const Kernel k = Kernel::from_text("basis wendland/c2 0.25\nbasis wendland/c6 0.75\n");
  for (double q : {0.0, 0.4, 0.9}) {
    double s, ds;
    k.shape_and_derivative(q, s, ds);
    EXPECT_EQ(s, k.shape(q));
    EXPECT_EQ(ds, k.shape_derivative(q));
  }
}
