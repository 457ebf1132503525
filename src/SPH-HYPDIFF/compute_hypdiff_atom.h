/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/atom, per-atom diagnostics of pair hypdiff's density and
   geometry passes (the fields u, rho, h themselves are the custom properties d_u, d_rho, d_h).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(hypdiff/atom,ComputeHypDiffAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_HYPDIFF_ATOM_H
#define LMP_COMPUTE_HYPDIFF_ATOM_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

class ComputeHypDiffAtom : public Compute {
 public:
  ComputeHypDiffAtom(class LAMMPS *, int, char **);
  ~ComputeHypDiffAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

  enum Field { NNGB, COUNT, COND, FALLBACK, HITER, C11, C22, C33, C12, C13, C23, DIVB, DIVB_RAW };

 private:
  std::vector<Field> fields;
  int nmax = 0;
  double *vec = nullptr;
  double **arr = nullptr;
  class PairHypDiff *pair = nullptr;
};

}    // namespace LAMMPS_NS

#endif
#endif
