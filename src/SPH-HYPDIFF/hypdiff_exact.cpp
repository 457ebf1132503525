/* ----------------------------------------------------------------------
   SPH-HYPDIFF: exact solutions of the diffusion tests (see hypdiff_exact.h for the formulas).
------------------------------------------------------------------------- */

#include "hypdiff_exact.h"

#include <array>
#include <cmath>
#include <stdexcept>

namespace HypDiff {

namespace {

constexpr double PI = 3.14159265358979323846;

// Below this z the power series of I0, I1 is used (at most ~45 terms, all positive, so no
// cancellation); above it the asymptotic series, whose smallest term ~e^{-2z} is far below
// double precision and which needs <= ~25 terms.
constexpr double BESSEL_SERIES_MAX = 25.0;

// The quadrature and the table stop where lambda t (1 - cos p) reaches this value: the integrand
// is below lambda e^-60 there, so the rest of the integral adds < pi lambda t e^-60 ~ 1e-26 lambda t.
constexpr double CUT_EXPONENT = 60.0;

inline double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// 16-point Gauss-Legendre nodes and weights on [-1, 1], by Newton iteration on P_16 (computed
// once; a table typed in by hand is easier to get wrong than this).
struct GaussLegendre16 {
  static constexpr int N = 16;
  std::array<double, N> x{}, w{};
  GaussLegendre16()
  {
    for (int i = 0; i < N; ++i) {
      double z = std::cos(PI * (i + 0.75) / (N + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = 0.0;
        for (int k = 1; k <= N; ++k) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
        }
        dp = N * (z * p0 - p1) / (z * z - 1.0);
        const double dz = p0 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

const GaussLegendre16 &gauss16()
{
  static const GaussLegendre16 g;
  return g;
}

// Integrand g(p) of S = t int_0^{q0} g dp (hypdiff_exact.h), all factors scaled to <= 1.
inline double step_integrand(double p, double lam, double lt)
{
  const double sh = std::sin(0.5 * p);
  const double cm1 = -2.0 * sh * sh;    // cos p - 1 without cancellation near p = 0
  const double c = 1.0 + cm1;
  double i0e, i1e;
  bessel_i01e(lt * c, i0e, i1e);
  return lam * std::exp(lt * cm1) * (c * i0e + i1e);
}

inline double gauss_panel(double lo, double hi, double lam, double lt)
{
  const auto &g = gauss16();
  const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  double s = 0.0;
  for (int i = 0; i < GaussLegendre16::N; ++i)
    s += g.w[i] * step_integrand(mid + half * g.x[i], lam, lt);
  return s * half;
}

// Angle beyond which the integrand is negligible (see CUT_EXPONENT).
inline double quadrature_cut(double lt)
{
  if (lt <= CUT_EXPONENT) return 0.5 * PI;
  return 2.0 * std::asin(std::sqrt(0.5 * CUT_EXPONENT / lt));
}

// int_0^{qend} g dp by composite 16-point Gauss-Legendre. Panels are at most one bump width
// 1/sqrt(lambda t) wide (and pi/16 at small lambda t), where 16 points integrate the smooth
// integrand to rounding.
double integrate_step(double qend, double lam, double lt)
{
  if (qend <= 0.0) return 0.0;
  const double hmax = std::min(PI / 16.0, 1.0 / std::sqrt(lt));
  const int n = std::max(1, static_cast<int>(std::ceil(qend / hmax)));
  const double h = qend / n;
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += gauss_panel(k * h, (k + 1) * h, lam, lt);
  return s;
}

// Whether S(., t) is the parabolic limit (or frozen) rather than the telegraph solution.
inline bool use_parabolic(double t, double kappa, double tau)
{
  return t <= 0.0 || kappa <= 0.0 || tau <= 0.0 || 0.5 * t / tau > TELEGRAPH_PARABOLIC_LAMBDA_T;
}

}    // namespace

// ---------------------------------------------------------------- Bessel functions

void bessel_i01e(double z, double &i0e, double &i1e)
{
  z = std::fabs(z);    // only z >= 0 is used here; I0 is even (I1 would be odd)
  if (z <= BESSEL_SERIES_MAX) {
    const double q = 0.25 * z * z;
    double t0 = 1.0, s0 = 1.0, t1 = 0.5 * z, s1 = t1;
    for (int k = 1; k < 200; ++k) {
      t0 *= q / (double(k) * k);
      t1 *= q / (double(k) * (k + 1));
      s0 += t0;
      s1 += t1;
      if (t0 < 1e-17 * s0) break;    // t1/s1 < t0/s0, so I1 has converged too
    }
    const double e = std::exp(-z);
    i0e = s0 * e;
    i1e = s1 * e;
    return;
  }
  // I_nu(z) ~ e^z / sqrt(2 pi z) sum_k (-1)^k a_k(nu) / z^k, a_k = prod_{j<=k} (4nu^2-(2j-1)^2)/(8 j)
  const double pre = 1.0 / std::sqrt(2.0 * PI * z);
  double t0 = 1.0, s0 = 1.0, t1 = 1.0, s1 = 1.0;
  for (int k = 1; k < 100; ++k) {
    const double m = (2.0 * k - 1.0) * (2.0 * k - 1.0);
    t0 *= m / (8.0 * k * z);
    t1 *= -(4.0 - m) / (8.0 * k * z);
    s0 += t0;
    s1 += t1;
    if (t0 < 1e-17 * s0 && std::fabs(t1) < 1e-17 * std::fabs(s1)) break;
  }
  i0e = pre * s0;
  i1e = pre * s1;
}

double bessel_i0e(double z)
{
  double a, b;
  bessel_i01e(z, a, b);
  return a;
}

double bessel_i1e(double z)
{
  double a, b;
  bessel_i01e(z, a, b);
  return z < 0.0 ? -b : b;
}

// ---------------------------------------------------------------- step responses

double parabolic_step_response(double x, double t, double kappa)
{
  if (t <= 0.0 || kappa <= 0.0) return sign(x);
  return std::erf(x / std::sqrt(4.0 * kappa * t));
}

double telegraph_step_response(double x, double t, double kappa, double tau)
{
  if (use_parabolic(t, kappa, tau)) return parabolic_step_response(x, t, kappa);
  const double lam = 0.5 / tau, lt = lam * t;
  const double vt = std::sqrt(kappa / tau) * t;
  const double ax = std::fabs(x), sg = sign(x);
  if (ax > vt) return sg;
  if (ax == vt) return sg * (1.0 - 0.5 * std::exp(-lt));
  const double q0 = std::asin(ax / vt);
  return sg * t * integrate_step(std::min(q0, quadrature_cut(lt)), lam, lt);
}

TelegraphStepTable::TelegraphStepTable(double t, double kappa, double tau, int nodes) :
    t_(t), kappa_(kappa)
{
  if (nodes < 2) throw std::invalid_argument("TelegraphStepTable needs at least 2 nodes");
  parabolic_ = use_parabolic(t, kappa, tau);
  if (parabolic_) return;
  const double lam = 0.5 / tau, lt = lam * t;
  vt_ = std::sqrt(kappa / tau) * t;
  front_ = 1.0 - 0.5 * std::exp(-lt);
  const double qmax = quadrature_cut(lt);
  dq_ = qmax / (nodes - 1);
  s_.resize(nodes);
  ds_.resize(nodes);
  // Cumulative integral node to node; each step is one Gauss panel much narrower than the bump.
  s_[0] = 0.0;
  for (int k = 0; k < nodes; ++k) {
    if (k > 0) s_[k] = s_[k - 1] + t * gauss_panel((k - 1) * dq_, k * dq_, lam, lt);
    ds_[k] = t * step_integrand(k * dq_, lam, lt);
  }
}

double TelegraphStepTable::operator()(double x) const
{
  if (parabolic_) return parabolic_step_response(x, t_, kappa_);
  const double ax = std::fabs(x), sg = sign(x);
  if (ax > vt_) return sg;
  if (ax == vt_) return sg * front_;
  const double q = std::asin(ax / vt_);
  const int n = static_cast<int>(s_.size());
  const double fk = q / dq_;
  if (fk >= n - 1) return sg * s_[n - 1];
  const int k = static_cast<int>(fk);
  const double u = fk - k, u2 = u * u, u3 = u2 * u;
  // cubic Hermite with the exact slopes dS/dq0
  const double v = (2.0 * u3 - 3.0 * u2 + 1.0) * s_[k] + (u3 - 2.0 * u2 + u) * dq_ * ds_[k] +
      (-2.0 * u3 + 3.0 * u2) * s_[k + 1] + (u3 - u2) * dq_ * ds_[k + 1];
  return sg * v;
}

// ---------------------------------------------------------------- ring

double ring_exact_hyperbolic(double r, double phi, double t, double kappa, double tau, double phi0,
                             double dphi, double r1, double r2, double u_bg, double u_hot,
                             int images)
{
  const auto S = [=](double s) { return telegraph_step_response(s, t, kappa, tau); };
  return ring_exact_from_step(S, r, phi, phi0, dphi, r1, r2, u_bg, u_hot, images);
}

double ring_exact_parabolic(double r, double phi, double t, double kappa, double phi0, double dphi,
                            double r1, double r2, double u_bg, double u_hot, int images)
{
  const auto S = [=](double s) { return parabolic_step_response(s, t, kappa); };
  return ring_exact_from_step(S, r, phi, phi0, dphi, r1, r2, u_bg, u_hot, images);
}

// ---------------------------------------------------------------- Gaussian pulse

double periodic_gaussian_1d(double d, double sigma, double L)
{
  if (!(L > 0.0)) return std::exp(-d * d / (2.0 * sigma * sigma));
  d = std::remainder(d, L);    // [-L/2, L/2]
  if (sigma < 0.4 * L) {
    // image sum: the first omitted image is > (K + 1/2) L > sqrt(80) sigma away, below e^-40
    const int K = static_cast<int>(std::ceil(std::sqrt(80.0) * sigma / L));
    double s = 0.0;
    for (int k = -K; k <= K; ++k) {
      const double e = d + k * L;
      s += std::exp(-e * e / (2.0 * sigma * sigma));
    }
    return s;
  }
  // Poisson summation: (sqrt(2 pi) sigma / L) [1 + 2 sum_m e^{-2 pi^2 m^2 sigma^2/L^2} cos(2 pi m d/L)],
  // truncated where the exponent passes 40.
  const double a = 2.0 * PI * PI * sigma * sigma / (L * L);
  const int M = static_cast<int>(std::ceil(std::sqrt(40.0 / a)));
  double s = 1.0;
  for (int m = 1; m <= M; ++m) s += 2.0 * std::exp(-a * m * m) * std::cos(2.0 * PI * m * d / L);
  return std::sqrt(2.0 * PI) * sigma / L * s;
}

double gaussian_pulse_exact(double x, double y, double z, double t, double kappa, double sigma0,
                            double u0, double A, double xc, double yc, double zc)
{
  const double sp2 = sigma0 * sigma0 + 2.0 * kappa * std::max(t, 0.0);
  const double dx = x - xc, dy = y - yc, dz = z - zc;
  return u0 + A * sigma0 / std::sqrt(sp2) * std::exp(-dx * dx / (2.0 * sp2)) *
      std::exp(-(dy * dy + dz * dz) / (2.0 * sigma0 * sigma0));
}

double gaussian_pulse_exact_periodic(double x, double y, double z, double t, double kappa,
                                     double sigma0, double u0, double A, double xc, double yc,
                                     double zc, double Lx, double Ly, double Lz)
{
  const double sp = std::sqrt(sigma0 * sigma0 + 2.0 * kappa * std::max(t, 0.0));
  return u0 + A * sigma0 / sp * periodic_gaussian_1d(x - xc, sp, Lx) *
      periodic_gaussian_1d(y - yc, sigma0, Ly) * periodic_gaussian_1d(z - zc, sigma0, Lz);
}

// ---------------------------------------------------------------- hyperbolic pulse profile

TelegraphGaussianProfile::TelegraphGaussianProfile(double t, double kappa, double tau,
                                                   double sigma0, double L, int nodes) :
    t_(t), kappa_(kappa), sigma0_(sigma0), L_(L)
{
  if (nodes < 3) throw std::invalid_argument("TelegraphGaussianProfile needs at least 3 nodes");
  if (!(sigma0 > 0.0)) throw std::invalid_argument("TelegraphGaussianProfile needs sigma0 > 0");
  const TelegraphStepTable S(t, kappa, tau);
  parabolic_ = S.parabolic() || !(t > 0.0) || !(kappa > 0.0);
  if (parabolic_) return;
  const double vt = std::sqrt(kappa / tau) * t;
  range_ = 8.0 * sigma0 + vt;
  // once lambda t > 40 the fronts carry e^{-lambda t} < 4e-18 of the pulse: the profile lives
  // within a few diffusive widths, and a grid over +-vt would be far too coarse
  if (0.5 * t / tau > 40.0)
    range_ = std::min(range_, 12.0 * std::sqrt(sigma0 * sigma0 + 2.0 * kappa * t));
  dx_ = 2.0 * range_ / (nodes - 1);
  g_.resize(nodes);
  const double smax = 8.0 * sigma0, s2 = sigma0 * sigma0;
  auto integrate = [&](double a, double b, double d) {
    // 16-point Gauss-Legendre on panels no wider than sigma0/2
    static const double x16[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                  0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                  0.9445750230732326, 0.9894009349916499};
    static const double w16[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                  0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                  0.0622535239386479, 0.0271524594117541};
    if (!(b > a)) return 0.0;
    const int panels = std::max(1, static_cast<int>(std::ceil((b - a) / (0.5 * sigma0))));
    const double w = (b - a) / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
      const double c = a + (p + 0.5) * w, hw = 0.5 * w;
      for (int k = 0; k < 8; ++k)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          const double s = c + sgn * hw * x16[k];
          const double dg0 = -s / s2 * std::exp(-0.5 * s * s / s2);
          sum += hw * w16[k] * dg0 * S(d - s);
        }
    }
    return sum;
  };
  for (int n = 0; n < nodes; ++n) {
    const double d = -range_ + n * dx_;
    // split [-smax, smax] at the two fronts
    double cuts[4] = {-smax, d - vt, d + vt, smax};
    std::sort(cuts + 1, cuts + 3);
    double sum = 0.0;
    double lo = -smax;
    for (int k = 1; k < 4; ++k) {
      const double hi = std::min(std::max(cuts[k], -smax), smax);
      sum += integrate(lo, hi, d);
      lo = std::max(lo, hi);
    }
    g_[n] = 0.5 * sum;
  }
}

double TelegraphGaussianProfile::single(double d) const
{
  if (parabolic_) {
    const double s2 = sigma0_ * sigma0_ + 2.0 * std::max(kappa_, 0.0) * std::max(t_, 0.0);
    return sigma0_ / std::sqrt(s2) * std::exp(-0.5 * d * d / s2);
  }
  if (!(std::fabs(d) < range_)) return 0.0;
  const double f = (d + range_) / dx_;
  const int k = std::min(static_cast<int>(f), static_cast<int>(g_.size()) - 2);
  const double w = f - k;
  return (1.0 - w) * g_[k] + w * g_[k + 1];
}

double TelegraphGaussianProfile::operator()(double d) const
{
  if (!(L_ > 0.0)) return single(d);
  // all images within reach of the profile (parabolic: within 40 widths)
  const double reach = parabolic_
      ? 40.0 * std::sqrt(sigma0_ * sigma0_ + 2.0 * std::max(kappa_, 0.0) * std::max(t_, 0.0))
      : range_;
  const double d0 = std::remainder(d, L_);
  double sum = 0.0;
  const int kmax = static_cast<int>(std::ceil(reach / L_)) + 1;
  for (int k = -kmax; k <= kmax; ++k) {
    const double dk = d0 + k * L_;
    if (std::fabs(dk) < reach) sum += single(dk);
  }
  return sum;
}

}    // namespace HypDiff
