/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: smoothed particle MHD in GDSPH / LESPH form (physics.md §4.3, §4.3b).
   Header-only pure functions: they sit in the pair loop of pair_style hypdiff/hydro (mhd yes)
   and are unit-tested without LAMMPS (unittest/test_mhd.cpp).

   Units: mu_0 = 1 (Heaviside-Lorentz-like code units: magnetic pressure B^2/2, Alfven speed
   |B|/sqrt(rho)). Conventions as in hypdiff_hydro.h: r_ij = x_i - x_j, v_ij = v_i - v_j,
   V_j = m_j/rho_j, gbar_ij the antisymmetric pair gradient of the hydro (SPH or LESPH),
   g_i = C_i grad_i W(r_ij, h_i), g_j = C_j grad_i W(r_ij, h_j) (so gbar = (g_i + g_j)/2).

   We evolve B itself, not B/rho (Phantom's choice): the field a user sets, dumps and aligns the
   diffusion with (fix hypdiff/diffusion align field B) is then the evolved variable, with no
   conversion, and the GDSPH induction below is written in volume form V_j, the same volume
   element as the GDSPH continuity equation. The forms are the ones for which the semi-discrete
   total energy  sum_i m_i (v_i^2/2 + u_i + B_i^2/(2 rho_i)) + sum_i V_i psit_i^2/2  is conserved
   exactly, given the GDSPH density rate (d rho/dt)_i = rho_i sum_j V_j v_ij.gbar_ij that the
   hydro's du/dt already assumes (derivation in doc/pair_hypdiff_hydro.rst, "MHD"):
     momentum  dv_i/dt  = -sum_j m_j (T_i + T_j).gbar_ij / (rho_i rho_j),
               T = (P + B^2/2) I - B B^T                         (total stress, with the hydro P)
     induction dB_i/dt  = -sum_j V_j [ v_ij (B_i.gbar_ij) - B_i (v_ij.gbar_ij) ]
   In a run the magnetic energy m B^2/(2 rho) takes the kernel-sum rho, whose own rate is not the
   GDSPH rate: pair_style hypdiff/hydro mhd_energy exact (the default) adds the difference
   -B^2/(2 rho^2) (drho^G/dt - drho/dt) to du/dt (pair_hypdiff_hydro.cpp, kernel_density_rate).
   Divergence cleaning (Tricco & Price 2012, 2016), psit = psi/c_h evolved (Phantom):
     dB_i/dt    -= sum_j V_j (psi_i g_i + psi_j g_j)            (symmetric grad psi)
     dpsit_i/dt  = -c_h,i (div B)_i - psit_i sigma c_h,i / h_i - psit_i (div v)_i / 2
     (div B)_i   = sum_j V_j (B_j - B_i).g_i                     (difference form)
   with psi = c_h psit and c_h the fast magnetosonic speed: the two operators are conjugate, so
   the exchange between magnetic and cleaning energy is exact and only the damping removes energy.
   Artificial resistivity (Price et al. 2018), always dissipative because it uses the plain kernel
   gradient average gk_ij = [grad_i W(h_i) + grad_i W(h_j)]/2 (r_ij.gk_ij < 0):
     dB_i/dt    += sum_j V_j alpha_B v_sig,B dB*_ij (rhat.gk_ij)
     du_i/dt    += -1/2 sum_j m_j/(rho_i rho_j) alpha_B v_sig,B (rhat.gk_ij) dB_ij.dB*_ij
   dB*_ij = B_i - B_j, or the midpoint-reconstructed jump (recon yes), componentwise limited so that
   dB_ij.dB*_ij >= 0 (the heating is never negative); v_sig,B = |v_ij x rhat_ij| (default) or the
   mean fast speed.
   Borve et al. (2001) tensile-instability correction (not momentum conserving, by design):
     dv_i/dt    -= f(beta_i) B_i sum_j m_j (B_i + B_j).gbar_ij / (rho_i rho_j)
     f(beta) = 1 (beta < 2), (10 - beta)/8 (2 <= beta < 10), 0 (beta >= 10), beta = 2P/B^2.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_MHD_H
#define LMP_HYPDIFF_MHD_H

#include "hypdiff_geometry.h"
#include "hypdiff_limiter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace HypDiff {

// ---- wave speeds (mu_0 = 1) ----
HYPDIFF_PAIR_INLINE double alfven_speed_sq(const Vec3 &B, double rho) { return B.squaredNorm() / rho; }
HYPDIFF_PAIR_INLINE double fast_speed(double cs, const Vec3 &B, double rho) { return std::sqrt(cs * cs + alfven_speed_sq(B, rho)); }
inline double magnetic_energy_density(const Vec3 &B) { return 0.5 * B.squaredNorm(); }

// ---- Borve correction factor f(beta), beta = 2P/B^2 (f = 0 where B = 0) ----
HYPDIFF_PAIR_INLINE double tensile_factor(double P, double B2)
{
  if (!(B2 > 0.0)) return 0.0;
  const double beta = 2.0 * P / B2;
  if (beta < 2.0) return 1.0;
  if (beta < 10.0) return 0.125 * (10.0 - beta);
  return 0.0;
}

// ---- the ideal-MHD pair terms, both sides of one pair (half list) ----
// They take the volumes V = m/rho (and 1/rho) of the two particles, which the pair loop has per
// atom: m_i m_j/(rho_i rho_j) = V_i V_j, and no division is left in the pair terms.
struct MHDPairBoth {
  Vec3 f_i = Vec3::Zero();            // magnetic stress force on i (on j: -f_i); without tensile part
  Vec3 dB_i = Vec3::Zero(), dB_j = Vec3::Zero();    // induction contributions to dB/dt
};
HYPDIFF_PAIR_INLINE MHDPairBoth mhd_pair_both(double Vi, double Vj, const Vec3 &Bi, const Vec3 &Bj, const Vec3 &vij,
                                 const Vec3 &gbar)
{
  MHDPairBoth out;
  const double Big = Bi.dot(gbar), Bjg = Bj.dot(gbar);
  // -(T_i + T_j).gbar for the magnetic part of T: -(B_i^2 + B_j^2)/2 gbar + B_i (B_i.g) + B_j (B_j.g)
  const Vec3 stress = -0.5 * (Bi.squaredNorm() + Bj.squaredNorm()) * gbar + Big * Bi + Bjg * Bj;
  out.f_i = (Vi * Vj) * stress;
  const double vg = vij.dot(gbar);
  // dB_i = -V_j [v_ij (B_i.g) - B_i (v_ij.g)];  j sees v_ji = -v_ij and gbar_ji = -gbar
  out.dB_i = (-Vj) * (Big * vij - vg * Bi);
  out.dB_j = (-Vi) * (Bjg * vij - vg * Bj);
  return out;
}

// Borve correction forces on i and j (to be added to f_i, f_j), from s = V_i V_j (B_i+B_j).gbar
struct TensilePair {
  Vec3 f_i = Vec3::Zero(), f_j = Vec3::Zero();
};
HYPDIFF_PAIR_INLINE TensilePair tensile_correction_both(double Vi, double Vj, const Vec3 &Bi, const Vec3 &Bj,
                                           const Vec3 &gbar, double fbeta_i, double fbeta_j)
{
  TensilePair out;
  const double s = Vi * Vj * (Bi + Bj).dot(gbar);
  out.f_i = (-fbeta_i * s) * Bi;
  out.f_j = (fbeta_j * s) * Bj;
  return out;
}

// ---- divergence cleaning, both sides: dB_i -= V_j (psi_i g_i + psi_j g_j), dB_j += V_i (...) ----
struct CleaningPair {
  Vec3 dB_i = Vec3::Zero(), dB_j = Vec3::Zero();
};
HYPDIFF_PAIR_INLINE CleaningPair cleaning_pair_both(double Vi, double Vj, double psi_i, double psi_j,
                                       const Vec3 &g_i, const Vec3 &g_j)
{
  CleaningPair out;
  const Vec3 s = psi_i * g_i + psi_j * g_j;
  out.dB_i = -Vj * s;
  out.dB_j = Vi * s;
  return out;
}

// dpsit/dt of one particle (psit = psi/c_h), from its difference div B and div v
inline double cleaning_rate(double psit, double ch, double divB, double divv, double h, double sigma)
{
  return -ch * divB - psit * sigma * ch / h - 0.5 * psit * divv;
}

// ---- the explicit decay rates in the step limit ----
// fix hypdiff/fluid integrates B and psit with its kick-drift-kick, which on a decaying mode
// dq/dt = -lambda q is Heun's method, stable for lambda dt <= 2. Two rates of the MHD terms are
// not in the pair Courant step:
//  - cleaning: the damping sigma c_h/h and, where the gas expands, (div v)/2 (a compression,
//    div v < 0, makes psit grow: the physical adiabatic term, not a decay). Coupled to the
//    cleaning wave it is stiffer than alone: the test glass (examples of unittest lammps_mhd)
//    becomes unstable at sigma c_h dt/h ~ 1.4 and is stable at 1.0;
//  - artificial resistivity: lambda_i = sum_j V_j rate_ij (ResistivityPair::rate); the operator's
//    eigenvalues lie in [-2 lambda_i, 0] (Gershgorin), and the glass becomes unstable at
//    lambda dt ~ 1 (alpha_B 10 and 100, both signal speeds) and is stable at 0.8.
// Both are held at lambda dt <= min(2 eta, 0.8), eta = courant (0.8 at the default 0.4; the
// cap keeps a larger courant inside the measured stable range).
inline double cleaning_decay_rate(double sigma, double ch, double h, double divv)
{
  return sigma * ch / h + 0.5 * std::max(divv, 0.0);
}
inline double explicit_decay_dt(double eta, double lambda)
{
  return lambda > 0.0 ? std::min(2.0 * eta, 0.8) / lambda : std::numeric_limits<double>::infinity();
}

// ---- artificial resistivity ----
// v_sig,B = |v_ij x rhat|
HYPDIFF_PAIR_INLINE double resistivity_speed_cross(const Vec3 &vij, const Vec3 &rij, double r)
{
  return vij.cross(rij).norm() / r;
}

// Reconstructed jump dB*_ij componentwise: slopes a = (M_i r)_c, b = (M_j r)_c (M = dB_c/dx_d of
// each side), van Leer limiter and the jump clamp (same sign as the raw jump, never larger),
// so dB.dB* >= 0.
HYPDIFF_PAIR_INLINE Vec3 reconstructed_field_jump(const Vec3 &Bi, const Vec3 &Bj, const Mat3 &Mi, const Mat3 &Mj,
                                     const Vec3 &rij)
{
  const Vec3 a = Mi * rij, b = Mj * rij;
  Vec3 out;
  for (int c = 0; c < 3; ++c) {
    const double phi = pair_limiter(a(c), b(c));
    const double d = Bi(c) - Bj(c);
    out(c) = clamp_jump(d, d - 0.5 * phi * (a(c) + b(c)));
  }
  return out;
}

struct ResistivityPair {
  Vec3 dB_i = Vec3::Zero(), dB_j = Vec3::Zero();
  double du_i = 0.0, du_j = 0.0;    // heating (>= 0)
  // the pair's coupling -alpha_B v_sig,B rhat.gk_ij (>= 0): dB_i/dt = -sum_j V_j rate (B_i - B_j)
  // without reconstruction, so the resistive operator on B has the diagonal -lambda_i,
  // lambda_i = sum_j V_j rate_ij, and its off-diagonal row sum is lambda_i: by Gershgorin every
  // eigenvalue lies in [-2 lambda_i, 0] (the reconstructed jump is never larger than the raw one,
  // so recon yes stays inside that bound); the step limit is explicit_decay_dt(eta, lambda_i)
  double rate = 0.0;
};
// gk_r = rhat.gk_ij (<= 0 for a monotonic kernel), vsig = v_sig,B, dB = B_i - B_j, dBs = dB* (or
// dB); V = m/rho and inv_rho = 1/rho of both particles
HYPDIFF_PAIR_INLINE ResistivityPair resistivity_pair_both(double Vi, double Vj, double inv_rhoi, double inv_rhoj,
                                             double alpha_B, double vsig, double gk_r,
                                             const Vec3 &dB, const Vec3 &dBs)
{
  ResistivityPair out;
  const double k = alpha_B * vsig * gk_r;
  out.rate = -k;
  out.dB_i = (k * Vj) * dBs;
  out.dB_j = (-k * Vi) * dBs;
  // m_j/(rho_i rho_j) = V_j/rho_i
  const double heat = -0.5 * k * dB.dot(dBs);
  out.du_i = heat * Vj * inv_rhoi;
  out.du_j = heat * Vi * inv_rhoj;
  return out;
}

}    // namespace HypDiff

#endif
