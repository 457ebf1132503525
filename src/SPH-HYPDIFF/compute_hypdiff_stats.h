/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/stats, global density / neighbour / geometry statistics.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(hypdiff/stats,ComputeHypDiffStats);
// clang-format on
#else

#ifndef LMP_COMPUTE_HYPDIFF_STATS_H
#define LMP_COMPUTE_HYPDIFF_STATS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeHypDiffStats : public Compute {
 public:
  ComputeHypDiffStats(class LAMMPS *, int, char **);
  ~ComputeHypDiffStats() override;
  void init() override;
  void compute_vector() override;

  static constexpr int NVALUES = 14;

 private:
  class PairHypDiff *pair = nullptr;
  class FixHypDiffFluid *fluid = nullptr;
};

}    // namespace LAMMPS_NS

#endif
#endif
