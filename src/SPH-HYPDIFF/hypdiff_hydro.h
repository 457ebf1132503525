/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: GDSPH / LESPH hydrodynamics, physics.md §4.2 (Gasoline2, Wadsley et al. 2017)
   with the reconstructed artificial viscosity of §2 (Eqs 13-14 applied to velocity).
   Header-only pure functions: they sit in the pair loop of pair_style hypdiff/hydro and are
   unit-tested without LAMMPS (unittest/test_hydro.cpp).

   Conventions: r_ij = x_i - x_j, v_ij = v_i - v_j, gbar_ij the antisymmetric pair gradient
   (SPH: [grad_i W(h_i) + grad_i W(h_j)]/2; LESPH: [C_i grad_i W(h_i) + C_j grad_i W(h_j)]/2).
   Per pair (each side computes its own half; the two halves are exact negatives):
     dv_i/dt += -m_j [ (P_i + P_j)/(rho_i rho_j) + Pi_ij ] gbar_ij
     du_i/dt +=  m_j [ P_i/(rho_i rho_j) + Pi_ij/2 ] v_ij . gbar_ij
   which conserve momentum exactly and total energy sum m (v^2/2 + u) in the time-continuous
   limit.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_HYDRO_H
#define LMP_HYPDIFF_HYDRO_H

#include "hypdiff_eos.h"
#include "hypdiff_geometry.h"
#include "hypdiff_limiter.h"

#include <algorithm>
#include <cmath>

namespace HypDiff {

// ---- ideal gas: hypdiff_eos.h ----

// ---- Balsara (1995) switch: f = |div v| / (|div v| + |curl v| + 1e-4 c/h) ----
inline double balsara_switch(double divv, double curlv, double c, double h)
{
  const double a = std::fabs(divv);
  const double d = a + std::fabs(curlv) + 1e-4 * c / h;
  return d > 0.0 ? a / d : 1.0;
}

// ---- Gasoline2's time-dependent shock detector (Wadsley et al. 2017 after Cullen & Dehnen 2010;
// physics.md §4.3c, as ChaNGa's CULLENALPHA implements it; pair_style hypdiff/hydro av_switch
// gasoline2). Per particle, from the velocity-gradient tensor M (dv_a/dx_b) and grad P:
//   n = grad P / (|grad P| + soft)  (soft = av_soft P/h; 0 where grad P = 0),   D0 = n.M.n,
// the softening is ours: with soft = 0 the direction of a pressure gradient that is only glass
// noise (|grad P| h/P ~ 1e-3) turns from step to step, and a pure shear flow gets D ~ |M| and
// |dD/dt| large enough to raise alpha to 0.5 (10^3 glass, 64 neighbours; 0.02 with av_soft 0.05);
//   D = 1.5 (D0 - div v / 3) where div v < 0, else D0          (the shock indicator)
//   S = |sym M|_F                                              (the full strain, for the limiter)
struct ShockIndicator {
  double D = 0.0;    // shock indicator (velocity gradient along the pressure gradient)
  double S = 0.0;    // Frobenius norm of the symmetric part of M
  double ratio() const { return S > 0.0 ? D / S : 0.0; }
};
inline ShockIndicator gasoline2_shock_indicator(const Mat3 &M, const Vec3 &gradP, double soft = 0.0)
{
  ShockIndicator out;
  const double gn = gradP.norm() + soft;
  const Vec3 n = gn > 0.0 ? Vec3(gradP / gn) : Vec3::Zero();
  const double d0 = n.dot(M * n);
  const double divv = M.trace();
  out.D = divv < 0.0 ? 1.5 * (d0 - divv / 3.0) : d0;
  out.S = (0.5 * (M + M.transpose())).norm();
  return out;
}
// The limiter xi(R) of the neighbours' kernel-weighted mean R of D/S: ((1 - R)/2)^4, 1 where
// 1 - R > 2 (pure compression everywhere around: R = -1), 0 where 1 - R < -1 (ChaNGa's clamps).
inline double gasoline2_limiter(double R)
{
  const double a = 1.0 - R;
  if (a < -1.0) return 0.0;
  if (a > 2.0) return 1.0;
  const double q = 0.5 * a;
  return (q * q) * (q * q);
}
// One update of the particle's alpha (the viscosity coefficient, in units of av_alpha, av_beta)
// over dt since the last force evaluation. Where the flow converges more and more (D < 0 and
// dD/dt < 0) the target is alpha_loc = alpha_max A/(A + v_sig^2), A = 2 xi (2h)^2 |dD/dt|, else 0;
// alpha jumps up to alpha_loc at once and otherwise decays towards it on tau = h/(decay v_sig).
// dt <= 0 (the set-up evaluation of a run): alpha is kept.
inline double gasoline2_alpha(double alpha, double D, double D_old, double dt, double xi, double h,
                              double vsig, double alpha_max, double decay)
{
  if (!(dt > 0.0)) return alpha;
  const double dDdt = (D - D_old) / dt;
  double alpha_loc = 0.0;
  if (D < 0.0 && dDdt < 0.0) {
    const double A = 2.0 * xi * (4.0 * h * h) * std::fabs(dDdt);
    const double v2 = vsig * vsig;
    alpha_loc = A + v2 > 0.0 ? alpha_max * A / (A + v2) : 0.0;
  }
  if (alpha_loc >= alpha) return alpha_loc;
  if (!(vsig > 0.0) || !(decay > 0.0)) return alpha;
  const double tau = h / (decay * vsig);
  return alpha_loc - (alpha_loc - alpha) * std::exp(-dt / tau);
}
// The kernel-weighted mean of the neighbours' D/S uses ChaNGa's weight m_j (1 - (r/2h)^4)
// (the particle itself included with weight m_i).
inline double gasoline2_limiter_weight(double r, double h)
{
  const double q = r / (2.0 * h);
  const double q2 = q * q;
  return q < 1.0 ? 1.0 - q2 * q2 : 0.0;
}

// ---- Monaghan viscosity (gasoline form) ----
// mu_ij = hbar v_ij.r_ij / (r^2 + 0.01 hbar^2) for approaching pairs (v.r < 0), else 0.
HYPDIFF_PAIR_INLINE double av_mu(double hbar, double vr, double rsq)
{
  return vr < 0.0 ? hbar * vr / (rsq + 0.01 * hbar * hbar) : 0.0;
}
// Pi_ij = fbar (-alpha cbar mu + beta mu^2) / rhobar   (>= 0; 0 when receding)
HYPDIFF_PAIR_INLINE double av_pi(double mu, double cbar, double rhobar, double alpha, double beta, double fbar)
{
  return fbar * (-alpha * cbar * mu + beta * mu * mu) / rhobar;
}

// ---- velocity reconstruction for the viscosity (CRKSPH limiter, physics.md §2) ----
// With the velocity-gradient tensors M_a = dv_a/dx_b of both particles, the limiter ratio uses
// the projections a = r.M_i.r, b = r.M_j.r, and the midpoint velocities are
//   v_i* = v_i - phi M_i r / 2,   v_j* = v_j + phi M_j r / 2;
// for a linear velocity field both equal the midpoint velocity and v_ij* = 0 (no viscosity in
// a smooth shear or expansion). Returns v_i* - v_j*.
HYPDIFF_PAIR_INLINE Vec3 reconstructed_velocity_difference(const Vec3 &vi, const Vec3 &vj, const Mat3 &Mi,
                                              const Mat3 &Mj, const Vec3 &rij)
{
  const Vec3 Mir = Mi * rij, Mjr = Mj * rij;
  const double phi = pair_limiter(rij.dot(Mir), rij.dot(Mjr));
  return (vi - 0.5 * phi * Mir) - (vj + 0.5 * phi * Mjr);
}

// ---- the pair terms ----
// Both sides of one pair at once, for a half neighbour list: the force on i, m_i dv_i/dt (the
// force on j is its exact negative), and du/dt of each side: the equations above for (i, j) and
// for (j, i) with r_ji = -r_ij, v_ji = -v_ij, gbar_ji = -gbar_ij.
struct HydroPairBoth {
  Vec3 f_i;
  double du_i = 0.0, du_j = 0.0;
};
HYPDIFF_PAIR_INLINE HydroPairBoth hydro_pair_both(double mi, double mj, double rhoi, double rhoj, double Pi,
                                     double Pj, const Vec3 &vij, const Vec3 &gbar, double Pi_visc)
{
  HydroPairBoth out;
  const double inv = 1.0 / (rhoi * rhoj);
  const double vg = vij.dot(gbar);
  out.f_i = (-mi * mj * ((Pi + Pj) * inv + Pi_visc)) * gbar;
  out.du_i = mj * (Pi * inv + 0.5 * Pi_visc) * vg;
  out.du_j = mi * (Pj * inv + 0.5 * Pi_visc) * vg;
  return out;
}

// ---- Courant step of one pair (gasoline, physics.md §4.2) ----
// approaching: eta hbar / [0.625 (c_i + c_j) + 0.375 (alpha (c_i + c_j) + 2 beta |mu|)]
// receding   : eta h_i / (2 max(c_i, c_j))   [written with hbar for symmetry]
HYPDIFF_PAIR_INLINE double pair_courant_dt(double eta, double hbar, double ci, double cj, double mu,
                              double alpha, double beta)
{
  if (mu < 0.0) {
    const double s = 0.625 * (ci + cj) + 0.375 * (alpha * (ci + cj) + 2.0 * beta * std::fabs(mu));
    return s > 0.0 ? eta * hbar / s : 1e300;
  }
  const double c = std::max(ci, cj);
  return c > 0.0 ? eta * hbar / (2.0 * c) : 1e300;
}

}    // namespace HypDiff

#endif
