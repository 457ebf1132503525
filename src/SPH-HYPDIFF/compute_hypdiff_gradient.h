/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/gradient, SPH or LESPH gradient of a per-atom field,
   or div v and curl v, with pair hypdiff's kernel, h and correction matrices.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(hypdiff/gradient,ComputeHypDiffGradient);
// clang-format on
#else

#ifndef LMP_COMPUTE_HYPDIFF_GRADIENT_H
#define LMP_COMPUTE_HYPDIFF_GRADIENT_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeHypDiffGradient : public Compute {
 public:
  ComputeHypDiffGradient(class LAMMPS *, int, char **);
  ~ComputeHypDiffGradient() override;
  void init() override;
  void compute_peratom() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

 private:
  enum class Op { PAIR, SPH, LESPH };    // PAIR: the pair style's gradient (keyword left out)
  Op op = Op::PAIR;
  bool velocity = false;    // field 'v': div v, curl v
  std::string name;         // custom property name (without d_)
  int index = -1;
  int nmax = 0;
  double **out = nullptr;
  double *field = nullptr;    // local copy of the scalar field with ghosts
  class PairHypDiff *pair = nullptr;
};

}    // namespace LAMMPS_NS

#endif
#endif
