/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/error, a per-atom field against an exact solution of the
   diffusion tests (hypdiff_exact.h): L1, L2, Linf over the group, and the exact value per atom.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(hypdiff/error,ComputeHypDiffError);
// clang-format on
#else

#ifndef LMP_COMPUTE_HYPDIFF_ERROR_H
#define LMP_COMPUTE_HYPDIFF_ERROR_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeHypDiffError : public Compute {
 public:
  ComputeHypDiffError(class LAMMPS *, int, char **);
  ~ComputeHypDiffError() override;
  void init() override;
  void compute_vector() override;
  void compute_peratom() override;
  double memory_usage() override;

  enum class Problem { SLAB, RING, PULSE };

 private:
  std::string field_name;
  int index_field = -1;
  Problem problem = Problem::SLAB;
  bool parabolic = false;    // model parabolic: the tau -> 0 solution
  double kappa = -1.0, tau = 0.0, t0 = 0.0;
  // slab
  double uL = 2.0, uR = 1.0, x0 = 0.0;
  int axis = 0;
  // ring
  double u_bg = 10.0, u_hot = 12.0, r1 = 0.5, r2 = 0.7, dphi = 0.2617993877991494, phi0 = 0.0;
  double cx = 0.0, cy = 0.0;
  int images = 1;
  // pulse
  double u0 = 1.0, amp = 1.0, sigma0 = 0.1, center[3] = {0.5, 0.5, 0.5};

  int nmax = 0;
  double *exact = nullptr;
  void evaluate_exact();    // fills exact[] for local atoms at the current time
  double elapsed() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
