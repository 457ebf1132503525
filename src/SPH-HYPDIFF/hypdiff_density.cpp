/* ----------------------------------------------------------------------
   SPH-HYPDIFF: smoothing length from a neighbour number, and the density sum.
------------------------------------------------------------------------- */

#include "hypdiff_density.h"

#include <algorithm>
#include <cmath>

namespace HypDiff {

namespace {
constexpr double FOUR_PI_3 = 4.18879020478639098462;    // 4 pi / 3
}

double neighbour_number_smooth(const Kernel &k, const double *r, int n, double h, double f_self)
{
  const double iH = 0.5 / h;
  double s = f_self * k.shape(0.0);
  for (int j = 0; j < n; ++j) s += k.shape(r[j] * iH);
  return FOUR_PI_3 * s;
}

HResult solve_h_smooth(const Kernel &k, const double *r, int n, double target, double tol,
                       double h_guess, double h_max, double f_self, int max_iter)
{
  HResult res;
  // N_eff(H) = (4pi/3) [f_self s(0) + sum_j s(r_j/H)]; dN/dH = -(4pi/3) sum_j s'(q_j) q_j / H
  auto eval = [&](double H, double &N, double &dNdH) {
    const double iH = 1.0 / H;
    double s = f_self * k.shape(0.0), ds = 0.0;
    for (int j = 0; j < n; ++j) {
      const double q = r[j] * iH;
      if (q < 1.0) {
        double f, df;
        k.shape_and_derivative(q, f, df);
        s += f;
        ds -= df * q * iH;
      }
    }
    N = FOUR_PI_3 * s;
    dNdH = FOUR_PI_3 * ds;
    ++res.iterations;
  };

  const double Hmax = 2.0 * h_max;
  double N = 0.0, dN = 0.0;
  // bracket: N(lo) < target <= N(hi); hi = Hmax is assumed until evaluated (saves one pass)
  double lo = 0.0, hi = Hmax;
  bool hi_checked = false;
  double H = (h_guess > 0.0 && 2.0 * h_guess < Hmax) ? 2.0 * h_guess : 0.5 * Hmax;
  for (int it = 0; it < max_iter; ++it) {
    eval(H, N, dN);
    const double f = N - target;
    if (std::fabs(f) <= tol * target) {
      res.status = HStatus::CONVERGED;
      res.h = 0.5 * H;
      res.nngb = N;
      return res;
    }
    if (f < 0.0) {
      if (H >= Hmax) {
        res.status = HStatus::NEED_LARGER_CUTOFF;
        res.nngb = N;
        // N ~ H^3, two estimates, the larger wins: from the plain count inside the cutoff (right
        // when the self term dominates N at a small cutoff) and from the kernel-weighted N
        // reached there (right when the count already exceeds the target while N does not,
        // e.g. a hollow centre with its neighbours near the cutoff); at least 10 % more
        int inside = 0;
        for (int j = 0; j < n; ++j) inside += (r[j] < Hmax);
        res.h_needed = h_max * std::max({1.1, std::cbrt((target + 1.0) / std::max(inside, 1)),
                                         std::cbrt(target / std::max(N, 1e-300))});
        res.h = h_max;
        return res;
      }
      lo = H;
    } else {
      hi = H;
      hi_checked = true;
    }
    double Hn = (dN > 0.0) ? H - f / dN : -1.0;
    if (!(Hn > lo && Hn < hi)) {
      // a Newton step outside the bracket: bisect, or test the cutoff itself if the upper end
      // has not been evaluated yet and the root may lie beyond it
      if (!hi_checked && (Hn >= hi || dN <= 0.0)) {
        Hn = Hmax;
      } else {
        Hn = 0.5 * (lo + hi);
        res.bisected = true;
      }
    }
    H = Hn;
  }
  res.status = HStatus::NOT_CONVERGED;
  res.h = 0.5 * H;
  res.nngb = N;
  return res;
}

HResult solve_h_count(double *r, int n, int target, double h_max)
{
  // gasoline's fBall convention: H is the distance to the N-th nearest neighbour, which sits on
  // the edge of the support (W = 0 there); ties at that distance are all counted.
  HResult res;
  res.iterations = 1;
  const double Hmax = 2.0 * h_max;
  if (target < 1 || n < target) {
    res.status = HStatus::NEED_LARGER_CUTOFF;
    res.nngb = n;
    res.h = h_max;
    res.h_needed = h_max * std::cbrt(double(target + 1) / std::max(n, 1));
    return res;
  }
  std::nth_element(r, r + target - 1, r + n);
  const double H = r[target - 1];
  if (!(H <= Hmax)) {
    res.status = HStatus::NEED_LARGER_CUTOFF;
    res.h = h_max;
    res.nngb = n;
    res.h_needed = 0.5 * H;
    return res;
  }
  int inside = 0;
  for (int j = 0; j < n; ++j) inside += (r[j] <= H);
  res.h = 0.5 * H;
  res.nngb = inside;
  res.status = HStatus::CONVERGED;
  return res;
}

double density_sum(const Kernel &k, const double *r, const double *m, int n, double m_self,
                   double h, double f_self, double *slope, double *w)
{
  const double H = 2.0 * h;
  const double iH = 1.0 / H;    // = 0.5/h to the bit (the same real number, rounded once)
  double s = f_self * m_self * k.shape(0.0);
  if (!slope) {
    for (int j = 0; j < n; ++j) s += m[j] * k.shape(r[j] * iH);
    return s * iH * iH * iH;
  }
  // one evaluation per member (shape_and_derivative equals shape and shape_derivative to the
  // bit): the same numbers as Kernel::dw_dr_ih and Kernel::w
  for (int j = 0; j < n; ++j) {
    double f, df;
    k.shape_and_derivative(r[j] * iH, f, df);
    slope[j] = df * (iH * iH) * (iH * iH) / r[j];
    if (w) w[j] = f * iH * iH * iH;
    s += m[j] * f;
  }
  return s * iH * iH * iH;
}

}    // namespace HypDiff
