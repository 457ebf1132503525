/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: exact solutions of the diffusion test problems (physics.md §5.1-5.3) and error
   norms. Pure functions, no LAMMPS; checked against shared/reference/telegraph_exact.py.

   Hyperbolic (telegraph / Cattaneo) diffusion in 1D, rho = 1:
       du/dt = -dF/dx,   tau dF/dt = -F - kappa du/dx,   F(x,0) = 0,
   signal speed v = sqrt(kappa/tau), lambda = 1/(2 tau). The normalised step response S(x,t)
   (S(x,0) = sign x, S_t(x,0) = 0) of the reference script is
       S = e^{-lambda t} { 1/2[sgn(x-vt)+sgn(x+vt)]
             + (t/2) int_{-pi/2}^{pi/2} sgn(x + vt sin p) lambda [cos p I0(lambda t cos p)
                                                                   + I1(lambda t cos p)] dp }.
   Because the integrand is even in p, for 0 <= x < vt this collapses to
       S(x,t) = t int_0^{q0} g(p) dp,   q0 = asin(x/(vt)),
       g(p)   = lambda e^{lambda t (cos p - 1)} [cos p I0e(lambda t cos p) + I1e(lambda t cos p)],
   with the exponentially scaled Bessel functions I_n e(z) = e^{-z} I_n(z). Every factor is <= 1,
   so nothing overflows for any lambda t (the unscaled series of the reference script overflows at
   lambda t ~ 700, prototype-findings.md §6). S is odd in x and S = sign x for |x| > vt; each front
   x = +-vt carries the jump e^{-lambda t} (in u: 0.5 |uR - uL| e^{-t/(2 tau)}).

   The integrand is a bump of width ~ 1/sqrt(lambda t) about p = 0 and is negligible once
   lambda t (1 - cos p) > 60 (e^-60 ~ 1e-26), so the integral is cut there and done by composite
   16-point Gauss-Legendre on panels no wider than min(pi/16, 1/sqrt(lambda t)): at most ~200
   Bessel evaluations (2-4 us) per call whatever lambda t is, converged to ~1e-14 (checked against
   a 64x finer quadrature).
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_EXACT_H
#define LMP_HYPDIFF_EXACT_H

#include <algorithm>
#include <cmath>
#include <vector>

namespace HypDiff {

// ---------------------------------------------------------------- Bessel functions

// e^{-z} I0(z) and e^{-z} I1(z) for z >= 0 (power series below z = 25, the large-z asymptotic
// series above, where its smallest term is ~e^{-2z} < 1e-21). Relative accuracy ~1e-15.
void bessel_i01e(double z, double &i0e, double &i1e);
double bessel_i0e(double z);
double bessel_i1e(double z);

// ---------------------------------------------------------------- telegraph step response

// Above this lambda t the step response is replaced by its parabolic limit erf(x/sqrt(4 kappa t)).
// The scaled evaluation never overflows, so this switch is not needed for safety; it is set where
// the hyperbolic correction itself is negligible. That correction is O(tau/t): the measured
// max_x |S - erf| is 0.081/(lambda t) (8e-6 at lambda t = 1e4, so switching there would miss a
// 1e-6 target; erf with the shifted time t - tau is no better), and at lambda t = 1e8 it is 8e-10.
// Below the switch the cost per call does not grow with lambda t.
constexpr double TELEGRAPH_PARABOLIC_LAMBDA_T = 1.0e8;

// Parabolic step response erf(x / sqrt(4 kappa t)); sign(x) for t <= 0 or kappa <= 0.
double parabolic_step_response(double x, double t, double kappa);

// Telegraph step response S(x,t) (see the top of the file). Conventions:
//  - t <= 0 or kappa <= 0: sign(x) (with sign(0) = 0);
//  - tau <= 0, or lambda t > TELEGRAPH_PARABOLIC_LAMBDA_T: parabolic_step_response;
//  - exactly on a front |x| = vt: the mean of the two one-sided limits, sign(x)(1 - e^{-lambda t}/2)
//    (the reference script gives the inner limit at x = +vt and -1 at x = -vt).
double telegraph_step_response(double x, double t, double kappa, double tau);

// S(x,t) at one time, tabulated for evaluating many particles (a ring test at 256^2 x 16 calls S
// ~2 million times). Tabulated against the angle q0 = asin(|x|/(vt)), in which S is analytic on
// [0, pi/2] (in x it has a (vt-|x|)^{3/2} term at the front), with the exact derivative
// dS/dq0 = t g(q0) for cubic Hermite interpolation; the front jump is applied exactly. The table
// covers q0 up to the same cut as the quadrature; beyond it S is constant to ~1e-26. With the
// default 1025 nodes it matches telegraph_step_response to 1e-14 (lambda t ~ 1) .. 4e-11
// (lambda t >~ 100); building it costs ~1 ms, a lookup ~10 ns (a direct call 2-4 us).
class TelegraphStepTable {
 public:
  TelegraphStepTable(double t, double kappa, double tau, int nodes = 1025);
  double operator()(double x) const;
  bool parabolic() const { return parabolic_; }

 private:
  double t_, kappa_, vt_ = 0.0, front_ = 0.0, dq_ = 0.0;
  bool parabolic_ = false, frozen_ = false;
  std::vector<double> s_, ds_;    // S and dS/dq0 at q0 = k dq_
};

// ---------------------------------------------------------------- test-problem solutions

// Diffusing slab (physics.md §5.1): u = uL for x < 0, uR for x > 0 at t = 0, flux zero, B || x.
inline double slab_exact(double x, double t, double kappa, double tau, double uL, double uR)
{
  return 0.5 * (uL + uR) + 0.5 * (uR - uL) * telegraph_step_response(x, t, kappa, tau);
}

// Ring (physics.md §5.2): u_hot on r1 < r < r2, |phi - phi0| < dphi, u_bg elsewhere, diffusing
// only along phi-hat; arc length s = r (phi - phi0) with phi - phi0 wrapped into (-pi, pi].
//   hyperbolic: u_bg + (u_hot - u_bg)/2 [S(s + r dphi) - S(s - r dphi)]   (tau <= 0: parabolic)
//   parabolic : the same with erf (paper Eq. 17, the Athena++ AnalyticSolution).
// As in the reference script (images = 0) the patch diffuses along an infinite line, which is
// right while the spread (vt, or a few sqrt(4 kappa t)) plus r dphi stays below pi r. With
// images = K > 0 the patches at phi0 + 2 pi k, k = -K..K, are summed, which makes u periodic in
// phi and conserves heat on the circle; K = 1 is exact (hyperbolic) while vt + r dphi < 3 pi r.
// The ring solution for any step response S(s) at the wanted time (e.g. a TelegraphStepTable),
// so that a compute can evaluate many particles from one table.
template <class StepResponse>
double ring_exact_from_step(const StepResponse &S, double r, double phi, double phi0,
                            double dphi, double r1, double r2, double u_bg, double u_hot,
                            int images = 0)
{
  constexpr double TWO_PI = 2.0 * 3.14159265358979323846;
  if (!(r1 < r && r < r2)) return u_bg;
  double d = std::remainder(phi - phi0, TWO_PI);    // [-pi, pi]
  if (d <= -0.5 * TWO_PI) d += TWO_PI;              // (-pi, pi]
  const double a = r * dphi;
  double sum = 0.0;
  for (int k = -images; k <= images; ++k) {
    const double s = r * (d - TWO_PI * k);
    sum += S(s + a) - S(s - a);
  }
  return u_bg + 0.5 * (u_hot - u_bg) * sum;
}

double ring_exact_hyperbolic(double r, double phi, double t, double kappa, double tau,
                             double phi0 = 0.0, double dphi = 3.14159265358979323846 / 12.0,
                             double r1 = 0.5, double r2 = 0.7, double u_bg = 10.0,
                             double u_hot = 12.0, int images = 0);
double ring_exact_parabolic(double r, double phi, double t, double kappa, double phi0 = 0.0,
                            double dphi = 3.14159265358979323846 / 12.0, double r1 = 0.5,
                            double r2 = 0.7, double u_bg = 10.0, double u_hot = 12.0,
                            int images = 0);

// Anisotropic Gaussian pulse (physics.md §5.3, tests.md §3), parabolic, B || x:
//   u0 + A (sigma0/sigma_par) exp(-(x-xc)^2/(2 sigma_par^2)) exp(-((y-yc)^2+(z-zc)^2)/(2 sigma0^2)),
//   sigma_par^2 = sigma0^2 + 2 kappa t  (t < 0 is treated as 0).
// Its x-integral of u - u0 is A sigma0 sqrt(2 pi) at all times.
double gaussian_pulse_exact(double x, double y, double z, double t, double kappa, double sigma0,
                            double u0, double A, double xc, double yc, double zc);
// The same in a periodic box: in each direction with L > 0 the Gaussian is summed over all images
// (L <= 0: not periodic in that direction). Narrow Gaussians (sigma < 0.4 L) use the image sum,
// wide ones its Poisson-summed Fourier series; both are truncated below e^-40 relative.
double gaussian_pulse_exact_periodic(double x, double y, double z, double t, double kappa,
                                     double sigma0, double u0, double A, double xc, double yc,
                                     double zc, double Lx, double Ly, double Lz);
// Hyperbolic (telegraph) counterpart of the pulse along its field axis: the 1D profile g(d, t)
// that starts as exp(-d^2/(2 sigma0^2)) with zero flux. The step response S of a unit step at s
// is (1 + S(d - s))/2, so g = (1/2) int g0'(s) S(d - s, t) ds (int g0' = 0). Tabulated on
// `nodes` points over |d| < 8 sigma0 + vt (where g is non-zero) by 16-point Gauss-Legendre panels
// no wider than sigma0/2, split at the fronts s = d -+ vt where S jumps; read by linear
// interpolation (error ~1e-6 of the amplitude at the defaults). With L > 0 the images
// d + k L are summed. tau <= 0 (or lambda t beyond the parabolic switch) gives the exact
// parabolic profile (sigma0/sigma) exp(-d^2/(2 sigma^2)), sigma^2 = sigma0^2 + 2 kappa t.
class TelegraphGaussianProfile {
 public:
  TelegraphGaussianProfile(double t, double kappa, double tau, double sigma0, double L,
                           int nodes = 4097);
  double operator()(double d) const;

 private:
  double t_, kappa_, sigma0_, L_, range_ = 0.0, dx_ = 0.0;
  bool parabolic_ = false;
  std::vector<double> g_;
  double single(double d) const;    // no images
};

// sum_k exp(-(d + k L)^2 / (2 sigma^2)) over all integers k (exp(-d^2/(2 sigma^2)) if L <= 0).
double periodic_gaussian_1d(double d, double sigma, double L);

// ---------------------------------------------------------------- error norms

// L1/L2/Linf of value - exact, optionally weighted (e.g. by particle volume; weight 1 gives
// the plain particle average of physics.md §5.2). Only sums, a count and a maximum are kept, so
// partial norms from several MPI ranks combine exactly: MPI_SUM over sum_abs, sum_sq, sum_weight
// and count, MPI_MAX over max_abs (or merge() on gathered copies). A NaN value poisons the norms
// (it is never silently skipped).
struct ErrorNorms {
  double sum_abs = 0.0;       // sum w |value - exact|
  double sum_sq = 0.0;        // sum w (value - exact)^2
  double sum_weight = 0.0;    // sum w
  double max_abs = 0.0;       // max |value - exact|
  long long count = 0;

  void add(double value, double exact, double weight = 1.0)
  {
    const double d = std::fabs(value - exact);
    sum_abs += weight * d;
    sum_sq += weight * d * d;
    sum_weight += weight;
    if (d > max_abs || std::isnan(d)) max_abs = d;    // a NaN, once in, stays
    ++count;
  }
  void merge(const ErrorNorms &o)
  {
    sum_abs += o.sum_abs;
    sum_sq += o.sum_sq;
    sum_weight += o.sum_weight;
    if (o.max_abs > max_abs || std::isnan(o.max_abs)) max_abs = o.max_abs;
    count += o.count;
  }
  double l1() const { return sum_weight > 0.0 ? sum_abs / sum_weight : 0.0; }
  double l2() const { return sum_weight > 0.0 ? std::sqrt(sum_sq / sum_weight) : 0.0; }
  double linf() const { return max_abs; }
};

}    // namespace HypDiff

#endif
