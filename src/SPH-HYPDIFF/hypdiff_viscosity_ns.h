/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: physical (Navier-Stokes) shear viscosity with a constant kinematic viscosity nu,
   a module of the hydro's pair loop (hypdiff_module.h; pair_style hypdiff/hydro keyword nu).
   No LAMMPS header; unit-tested in unittest/test_hydro.cpp.

   The SPH form of Morris, Fox & Zhu (1997, J. Comput. Phys. 136, 214), eq. (8), with
   mu = rho nu: the pair's kernel slope is the symmetric mean F_ij = (wi + wj) (<= 0),
     m_i dv_i/dt += m_i m_j nu (1/rho_i + 1/rho_j) F_ij v_ij
     du_i/dt     += -1/2 m_j nu (1/rho_i + 1/rho_j) F_ij |v_ij|^2     (>= 0, and the same for j
                                                                       with m_i)
   Brookshaw's Laplacian, 2 sum_j V_j (f_i - f_j) W'_ij/r ~ lap f: dv/dt = nu lap v (the shear
   part of the viscous stress; no bulk or div-v term, exact for a divergence-free shear wave,
   whose amplitude decays as exp(-nu k^2 t)). Momentum is exact (pairwise antisymmetric force)
   and total energy sum m (v^2/2 + u) is conserved by the pair terms to round-off: for each pair
   v_i.f_i - v_j.f_i + m_i du_i + m_j du_j = m_i m_j s (|v_ij|^2 - |v_ij|^2) = 0, s the coefficient.
   The force is along v_ij, not r_ij: angular momentum is not exact (as in Morris's form).

   Step limit: dv_i/dt = -sum_j c_ij (v_i - v_j), c_ij = -m_j nu (1/rho_i + 1/rho_j) F_ij >= 0:
   by Gershgorin the operator's eigenvalues lie in [-2 lambda_i, 0], lambda_i = sum_j c_ij, and
   the explicit step is held at lambda dt <= min(2 eta, 0.8) (explicit_decay_dt, as the
   artificial resistivity).
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_VISCOSITY_NS_H
#define LMP_HYPDIFF_VISCOSITY_NS_H

#include "hypdiff_mhd.h"
#include "hypdiff_module.h"

namespace HypDiff {

struct ShearViscosity {
  static constexpr int NACC = 1;    // lambda_i = sum_j c_ij (the step limit's rate)
  static constexpr bool PARTS = false;
  double nu = 0.0;                  // kinematic viscosity (length^2/time), constant

  HYPDIFF_PAIR_INLINE void pair(const PairVisit &p, PairTerms &t, double *acc_i, double *acc_j) const
  {
    const double s = nu * (1.0 / p.rhoi + 1.0 / p.rhoj) * (p.wi + p.wj);    // <= 0
    t.f_i += (p.mi * p.mj * s) * p.vij;
    const double heat = -0.5 * s * p.vij.squaredNorm();
    t.du_i += p.mj * heat;
    t.du_j += p.mi * heat;
    acc_i[0] -= p.mj * s;
    acc_j[0] -= p.mi * s;
  }
  double step_limit(const double *acc_i, double /*h_i*/, double courant) const
  {
    return explicit_decay_dt(courant, acc_i[0]);
  }
};

}    // namespace HypDiff

#endif
