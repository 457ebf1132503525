/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: linear-exact (LESPH) geometry, physics.md Eqs 9-10.

   Notation: r_ij = x_i - x_j, grad_i W_ij(h_i) = W'(r_ij,h_i) r_ij / r_ij (points from i to j,
   since W' < 0), V_j = m_j / rho_j.
     (C_i^-1)_ab = sum_j V_j d_a W_ij(h_i) (x_j - x_i)_b = - sum_j V_j (W'/r) r_ij,a r_ij,b
   which is symmetric (a radial kernel with particle i's own h), and positive definite for any
   non-degenerate neighbourhood. With it
     (grad u)_i = C_i sum_j V_j (u_j - u_i) grad_i W_ij(h_i)
   is exact for every linear u. The plain SPH difference gradient is the same sum with C_i = I.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_GEOMETRY_H
#define LMP_HYPDIFF_GEOMETRY_H

#include "hypdiff_inline.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace HypDiff {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// One neighbour's contribution to C_i^-1; w_r = W'(r_ij, h_i)/r_ij.
inline void add_correction_inverse(Mat3 &Cinv, double Vj, double w_r, const Vec3 &rij)
{
  Cinv.noalias() -= (Vj * w_r) * (rij * rij.transpose());
}

// One neighbour's contribution to the SPH difference gradient sum_j V_j (f_j - f_i) grad_i W_ij.
inline void add_difference_gradient(Vec3 &grad, double Vj, double df, double w_r, const Vec3 &rij)
{
  grad.noalias() += (Vj * df * w_r) * rij;
}

// ... and to the velocity-gradient tensor M_ab = d v_a / d x_b.
inline void add_difference_gradient(Mat3 &M, double Vj, const Vec3 &dv, double w_r, const Vec3 &rij)
{
  M.noalias() += (Vj * w_r) * (dv * rij.transpose());
}

struct Correction {
  Mat3 C = Mat3::Identity();
  double cond = 1.0;        // condition number of C^-1 (inf when not positive definite)
  bool fallback = false;    // C = I was used instead of the inverse
};

// Invert C^-1 (symmetric). If it is not positive definite or its condition number exceeds
// cond_max, the documented fallback is C = I: that particle uses the plain SPH gradient.
inline Correction invert_correction(const Mat3 &Cinv, double cond_max)
{
  Correction out;
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(Cinv);
  const Vec3 &ev = es.eigenvalues();    // ascending
  const double lmin = ev(0), lmax = ev(2);
  if (!(lmin > 0.0) || !std::isfinite(lmax)) {
    out.cond = std::numeric_limits<double>::infinity();
    out.fallback = true;
    return out;
  }
  out.cond = lmax / lmin;
  if (!(out.cond <= cond_max)) {
    out.fallback = true;
    return out;
  }
  out.C = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  return out;
}

// div v and curl v from M_ab = d v_a / d x_b.
inline double divergence(const Mat3 &M) { return M.trace(); }
inline Vec3 curl(const Mat3 &M) { return Vec3(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1)); }

// Packing of the symmetric C into 6 doubles (xx yy zz xy xz yz), for per-atom storage and comm.
inline void pack_symmetric(const Mat3 &C, double *c6)
{
  c6[0] = C(0, 0), c6[1] = C(1, 1), c6[2] = C(2, 2), c6[3] = C(0, 1), c6[4] = C(0, 2), c6[5] = C(1, 2);
}
inline Mat3 unpack_symmetric(const double *c6)
{
  Mat3 C;
  C << c6[0], c6[3], c6[4], c6[3], c6[1], c6[5], c6[4], c6[5], c6[2];
  return C;
}
// A r for a packed symmetric A
HYPDIFF_PAIR_INLINE Vec3 symmetric_times(const double *A, const Vec3 &r)
{
  return Vec3(A[0] * r(0) + A[3] * r(1) + A[4] * r(2), A[3] * r(0) + A[1] * r(1) + A[5] * r(2),
              A[4] * r(0) + A[5] * r(1) + A[2] * r(2));
}
// (a A + b B) r for packed symmetric A, B: the LESPH pair gradient with one mat-vec per pair
HYPDIFF_PAIR_INLINE Vec3 symmetric_combination_times(double a, const double *A, double b, const double *B, const Vec3 &r)
{
  const double xx = a * A[0] + b * B[0], yy = a * A[1] + b * B[1], zz = a * A[2] + b * B[2];
  const double xy = a * A[3] + b * B[3], xz = a * A[4] + b * B[4], yz = a * A[5] + b * B[5];
  return Vec3(xx * r(0) + xy * r(1) + xz * r(2), xy * r(0) + yy * r(1) + yz * r(2),
              xz * r(0) + yz * r(1) + zz * r(2));
}

// The antisymmetric pair gradient gbar_ij of every pair term of the package (hydro forces and
// du/dt, the diffusion divergence, the MHD induction and stress), one function for all:
//   SPH  : gbar = [grad_i W(h_i) + grad_i W(h_j)]/2            = (w_i + w_j) r_ij
//   LESPH: gbar = [C_i grad_i W(h_i) + C_j grad_i W(h_j)]/2    = (w_i C_i + w_j C_j) r_ij
// with w_i = W'(r_ij, h_i)/(2 r_ij), w_j = W'(r_ij, h_j)/(2 r_ij) and C packed symmetric. Written
// symmetrically in (i, j), so the pair (j, i) gets exactly -gbar (momentum conserved to round-off).
template <bool LESPH>
HYPDIFF_PAIR_INLINE Vec3 pair_gradient(double w_i, const double *C_i, double w_j, const double *C_j, const Vec3 &rij)
{
  if constexpr (LESPH) return symmetric_combination_times(w_i, C_i, w_j, C_j, rij);
  else return Vec3((w_i + w_j) * rij);
}
// The same pair gradient with its two one-sided parts kept, for the terms that need them apart
// (the MHD cleaning uses g_i = C_i grad_i W(h_i) and g_j = C_j grad_i W(h_j) separately):
// Ci_r = C_i r_ij, Cj_r = C_j r_ij (r_ij itself for SPH); gbar = w_i Ci_r + w_j Cj_r, g_i = 2 w_i Ci_r,
// g_j = 2 w_j Cj_r. Also exactly antisymmetric in (i, j).
struct PairGradientParts {
  Vec3 Ci_r, Cj_r;
  Vec3 gbar(double w_i, double w_j) const { return w_i * Ci_r + w_j * Cj_r; }
};
template <bool LESPH>
HYPDIFF_PAIR_INLINE PairGradientParts pair_gradient_parts(const double *C_i, const double *C_j, const Vec3 &rij)
{
  if constexpr (LESPH)
    return {symmetric_times(C_i, rij), symmetric_times(C_j, rij)};
  else
    return {rij, rij};
}
HYPDIFF_PAIR_INLINE Vec3 pair_gradient(bool lesph, double w_i, const double *C_i, double w_j, const double *C_j,
                          const Vec3 &rij)
{
  return lesph ? pair_gradient<true>(w_i, C_i, w_j, C_j, rij) : pair_gradient<false>(w_i, C_i, w_j, C_j, rij);
}

}    // namespace HypDiff

#endif
