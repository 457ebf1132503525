/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: fix hypdiff/fluid declares the SPH fluid and owns its per-atom state.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(hypdiff/fluid,FixHypDiffFluid);
// clang-format on
#else

#ifndef LMP_FIX_HYPDIFF_FLUID_H
#define LMP_FIX_HYPDIFF_FLUID_H

#include "fix.h"

namespace LAMMPS_NS {

class FixHypDiffFluid : public Fix {
 public:
  FixHypDiffFluid(class LAMMPS *, int, char **);
  ~FixHypDiffFluid() override;
  int setmask() override;
  void post_constructor() override;
  void init() override;
  void setup(int) override;

  // Per-atom fields live in custom properties (d_u, d_rho, d_h) owned by an internal
  // fix property/atom, so that set, dump custom, variables, read_data/write_data, migration,
  // ghosts and restart files all see them. Pointers move when atoms grow: use these accessors.
  double *u() const;
  double *rho() const;
  double *h() const;
  int index_u = -1, index_rho = -1, index_h = -1;

  bool static_particles = false;    // positions never change: geometry is recomputed only when
                                    // the neighbour list is rebuilt (run setup)

 private:
  char *id_state = nullptr;    // ID of the internal fix property/atom
  bool owns_state = false;     // false when the user defined it (before read_data)
  void check_masses();
};

}    // namespace LAMMPS_NS

#endif
#endif
