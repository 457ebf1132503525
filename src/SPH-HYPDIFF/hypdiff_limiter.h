/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: midpoint reconstruction with the CRKSPH van Leer limiter (physics.md Eqs 13-14)
   and the jump clamp of the Eq. 11 dissipation. Header-only: these sit in the pair loop.

   Convention (as everywhere in the package): r_ij = x_i - x_j. With a = (grad u)_i . r_ij and
   b = (grad u)_j . r_ij the reconstructed values at the pair midpoint are
       u_i* = u_i - phi a / 2,     u_j* = u_j + phi b / 2,
   so for a linear field u = g.x + c (a = b = g.r_ij, phi = 1) both equal u((x_i + x_j)/2):
   u_i - g.(x_i - x_j)/2 = g.(x_i + x_j)/2 + c. (Spheral writes the same with x_ij = (x_i - x_j)/2
   and no factor 1/2.)
       phi_ij = Phi(min(R, 1/R)),  R = a / b,   Phi(x) = 4x/(1+x)^2 for x > 0, else 0.
   min(R, 1/R) = min(|a|,|b|)/max(|a|,|b|) when a b > 0, which is symmetric in i <-> j, so the
   pair term of Eq. 11 stays antisymmetric (energy conserving).
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_LIMITER_H
#define LMP_HYPDIFF_LIMITER_H

#include "hypdiff_inline.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace HypDiff {

// van Leer limiter 4x/(1+x)^2 for x > 0, else 0; written as 4/(x + 2 + 1/x), which is the same
// number, makes Phi(x) = Phi(1/x) manifest and gives 0 (not inf/inf) at x = inf. Phi(1) = 1.
HYPDIFF_PAIR_INLINE double van_leer(double x)
{
  return x > 0.0 ? 4.0 / (x + 2.0 + 1.0 / x) : 0.0;
}

// phi_ij from the two projected gradients a = (grad u)_i . r_ij, b = (grad u)_j . r_ij.
// 0 unless a and b have the same strict sign (also 0 for a NaN); exactly symmetric in (a, b).
// With lo = min(|a|,|b|), hi = max(|a|,|b|) and t = lo/(lo + hi), Phi(lo/hi) = 4 lo hi/(lo + hi)^2
// = 4 t (1 - t): one division (the pair loops call it per component), no overflow for any finite
// magnitudes, and t = 0 (Phi = 0) when hi is inf or lo underflows against hi.
HYPDIFF_PAIR_INLINE double pair_limiter(double a, double b)
{
  const double fa = std::fabs(a), fb = std::fabs(b);
  const double lo = std::min(fa, fb), hi = std::max(fa, fb);
  const double t = lo / (lo + hi);    // NaN only when both are 0: then same_sign is false
  const bool same_sign = (a > 0.0 && b > 0.0) || (a < 0.0 && b < 0.0);
  return same_sign ? 4.0 * t * (1.0 - t) : 0.0;
}

// Midpoint values u_i*, u_j* (Eq. 13) for a given phi_ij.
HYPDIFF_PAIR_INLINE void midpoint_values(double u_i, double u_j, double a, double b, double phi,
                            double &ui_star, double &uj_star)
{
  ui_star = u_i - 0.5 * phi * a;
  uj_star = u_j + 0.5 * phi * b;
}

// Jump clamp of the Eq. 11 dissipation, delta = u_i - u_j, delta_star = u_i* - u_j*:
// 0 if the reconstructed jump has the wrong sign (or either is 0: heat flows only from hot to
// cold), delta if it is larger than the raw jump, else delta_star.
HYPDIFF_PAIR_INLINE double clamp_jump(double delta, double delta_star)
{
  if (!(delta_star * delta > 0.0)) return 0.0;
  return std::fabs(delta_star) > std::fabs(delta) ? delta : delta_star;
}

}    // namespace HypDiff

#endif
