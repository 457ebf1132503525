/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: smoothing length from a neighbour number, and the density sum.

   Two definitions of "N neighbours" (pair_style hypdiff keyword 'hdef'):
   - smooth (default): the kernel-weighted neighbour number
         N_eff(h) = (4 pi / 3) H^3 [ f_self W(0,h) + sum_{j != i} W(r_ij, h) ],   H = 2h,
     equals the target N. N_eff grows monotonically with H, so the root is bracketed and found by
     safeguarded Newton iteration (bisection whenever a Newton step leaves the bracket) to
     |N_eff - N| <= tol N. It is differentiable in the positions, so h varies smoothly in time.
     It depends on positions only (not on masses), so mass-seeded density perturbations do not
     change h. f_self is the Dehnen & Aly self-contribution factor (1 when switched off).
   - count (gasoline/ChaNGa, the paper's code): N neighbours j != i lie within H; H is
     the distance to the N-th nearest neighbour (gasoline fBall; that neighbour has W = 0).
   Both are purely local given the neighbour distances: no communication inside the iteration.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_DENSITY_H
#define LMP_HYPDIFF_DENSITY_H

#include "hypdiff_kernel.h"

namespace HypDiff {

enum class HStatus { CONVERGED, NEED_LARGER_CUTOFF, NOT_CONVERGED };

struct HResult {
  double h = 0.0;           // smoothing length (support H = 2h)
  double nngb = 0.0;        // achieved neighbour number (smooth: N_eff; count: exact count)
  int iterations = 0;       // number of N_eff evaluations
  bool bisected = false;    // a bisection step was needed
  HStatus status = HStatus::NOT_CONVERGED;
  double h_needed = 0.0;    // with NEED_LARGER_CUTOFF: an estimate of the h the particle needs
};

// (4 pi/3) H^3 [f_self W(0,h) + sum_j W(r_j,h)] for neighbour distances r[0..n).
double neighbour_number_smooth(const Kernel &k, const double *r, int n, double h, double f_self);

// Smooth definition. h_guess > 0 seeds the iteration (previous step's h); h_max = cutoff/2 is the
// largest h whose support the neighbour list holds completely.
HResult solve_h_smooth(const Kernel &k, const double *r, int n, double target, double tol,
                       double h_guess, double h_max, double f_self, int max_iter = 100);

// Count definition (reorders r). target is the integer neighbour number.
HResult solve_h_count(double *r, int n, int target, double h_max);

// rho_i = f_self m_i W(0,h) + sum_j m_j W(r_j,h). With slope (and w) given, also each
// member's W'(r_j,h)/r_j (and W(r_j,h)) from the same kernel evaluation: the engine's density
// pass keeps the slopes for its later passes (r_j > 0 then).
double density_sum(const Kernel &k, const double *r, const double *m, int n, double m_self,
                   double h, double f_self, double *slope = nullptr, double *w = nullptr);

}    // namespace HypDiff

#endif
