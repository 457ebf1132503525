/* ----------------------------------------------------------------------
   SPH-HYPDIFF: small LAMMPS plumbing helpers shared by the styles.
------------------------------------------------------------------------- */

#include "hypdiff_lmp_util.h"

#include "force.h"
#include "pair_hypdiff.h"
#include "update.h"

namespace LAMMPS_NS {
namespace HypDiffUtil {

  PairHypDiff *find_engine(LAMMPS *lmp, const std::string &who)
  {
    auto *pair = dynamic_cast<PairHypDiff *>(lmp->force->pair);
    if (!pair)
      lmp->error->all(FLERR, "{} requires pair_style hypdiff (or hypdiff/glass, hypdiff/hydro)", who);
    return pair;
  }

  void require_current(LAMMPS *lmp, const PairHypDiff *pair, const std::string &who)
  {
    if (pair->last_compute_step != lmp->update->ntimestep)
      lmp->error->all(FLERR, "{} was invoked on step {}, but pair hypdiff last ran on step {}; "
                      "invoke it on steps where forces are computed (e.g. in thermo or dump output)",
                      who, lmp->update->ntimestep, pair->last_compute_step);
  }

}    // namespace HypDiffUtil
}    // namespace LAMMPS_NS
