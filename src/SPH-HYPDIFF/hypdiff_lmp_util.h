/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: small LAMMPS plumbing helpers shared by the styles.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_LMP_UTIL_H
#define LMP_HYPDIFF_LMP_UTIL_H

#include "error.h"
#include "lammps.h"
#include "lmptype.h"
#include "pointers.h"

#include <mpi.h>
#include <string>

namespace HypDiff {
class FluidPhysics;
class NeighbourEngine;
}    // namespace HypDiff

namespace LAMMPS_NS {
class PairHypDiff;
namespace HypDiffUtil {

  // Collective. Every rank passes the id of the first bad atom it owns (0 if none) and the value
  // that made it bad. If any rank found one, all ranks stop with an error naming the smallest such
  // atom id and its value: "<what>: atom <id> <detail> <value><hint>".
  inline void error_if_bad_atom(LAMMPS *lmp, tagint bad, double value, const std::string &what,
                                const std::string &detail, const std::string &hint = "")
  {
    const tagint none = MAXTAGINT;
    tagint mine = bad > 0 ? bad : none, first;
    MPI_Allreduce(&mine, &first, 1, MPI_LMP_TAGINT, MPI_MIN, lmp->world);
    if (first == none) return;
    double v = (mine == first) ? value : 0.0, vall;
    MPI_Allreduce(&v, &vall, 1, MPI_DOUBLE, MPI_SUM, lmp->world);
    lmp->error->all(FLERR, "{}: atom {} {} {}{}", what, first, detail, vall, hint);
  }

  // The same with a detail text of the owning rank (several values, vectors): every rank passes
  // the id of the first bad atom it owns (0 if none) and the text that describes it; all ranks
  // stop with "<what>: atom <id> <text>" of the smallest such id.
  inline void error_if_bad_atom_text(LAMMPS *lmp, tagint bad, const std::string &text, const std::string &what)
  {
    const tagint none = MAXTAGINT;
    tagint mine = bad > 0 ? bad : none, first;
    MPI_Allreduce(&mine, &first, 1, MPI_LMP_TAGINT, MPI_MIN, lmp->world);
    if (first == none) return;
    int me, root;
    MPI_Comm_rank(lmp->world, &me);
    int cand = (mine == first) ? me : MAXSMALLINT;
    MPI_Allreduce(&cand, &root, 1, MPI_INT, MPI_MIN, lmp->world);
    int n = (me == root) ? static_cast<int>(text.size()) : 0;
    MPI_Bcast(&n, 1, MPI_INT, root, lmp->world);
    std::string msg(n, ' ');
    if (me == root) msg = text;
    if (n > 0) MPI_Bcast(&msg[0], n, MPI_CHAR, root, lmp->world);
    lmp->error->all(FLERR, "{}: atom {} {}", what, first, msg);
  }

  // The active pair hypdiff engine (pair_style hypdiff or a derived style), also as the one
  // hypdiff sub-style of pair_style hybrid or hybrid/overlay; nullptr if none.
  PairHypDiff *engine(LAMMPS *lmp);
  // The engine as the interfaces the fluid uses (no engine header needed); nullptr if none.
  HypDiff::NeighbourEngine *engine_control(LAMMPS *lmp);
  HypDiff::FluidPhysics *engine_physics(LAMMPS *lmp);
  // The same; error if none (or if a hybrid pair style holds more than one hypdiff sub-style).
  PairHypDiff *find_engine(LAMMPS *lmp, const std::string &who);
  // Set the global timestep to dt (finite, > 0, changed) the way fix dt/reset does.
  void reset_timestep(LAMMPS *lmp, double dt);
  // Error unless the engine's per-atom results belong to the current timestep.
  void require_current(LAMMPS *lmp, const PairHypDiff *pair, const std::string &who);

}    // namespace HypDiffUtil
}    // namespace LAMMPS_NS

#endif
