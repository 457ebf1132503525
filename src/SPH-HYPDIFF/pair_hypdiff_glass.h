/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: pair_style hypdiff/glass, the engine plus an isothermal SPH pressure force
   used to relax particles into a glass (see tools/glass and doc/pair_hypdiff.rst).
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(hypdiff/glass,PairHypDiffGlass);
// clang-format on
#else

#ifndef LMP_PAIR_HYPDIFF_GLASS_H
#define LMP_PAIR_HYPDIFF_GLASS_H

#include "pair_hypdiff.h"

namespace LAMMPS_NS {

class PairHypDiffGlass : public PairHypDiff {
 public:
  PairHypDiffGlass(class LAMMPS *lmp) : PairHypDiff(lmp) {}
  void settings(int, char **) override;

 protected:
  double csound = 1.0;
  void force_pass(int, int) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
