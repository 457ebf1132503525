/* ----------------------------------------------------------------------
   SPH-HYPDIFF: small LAMMPS plumbing helpers shared by the styles.
------------------------------------------------------------------------- */

#include "hypdiff_lmp_util.h"

#include "fix.h"
#include "fix_hypdiff_fluid.h"
#include "force.h"
#include "modify.h"
#include "output.h"
#include "pair_hypdiff.h"
#include "update.h"

#include <cmath>

namespace LAMMPS_NS {
namespace HypDiffUtil {

  PairHypDiff *engine(LAMMPS *lmp)
  {
    // pair_match: the pair style itself, or the one sub-style of a hybrid style that matches
    return dynamic_cast<PairHypDiff *>(lmp->force->pair_match("^hypdiff", 0));
  }

  HypDiff::NeighbourEngine *engine_control(LAMMPS *lmp) { return engine(lmp); }
  HypDiff::FluidPhysics *engine_physics(LAMMPS *lmp) { return dynamic_cast<HypDiff::FluidPhysics *>(engine(lmp)); }

  PairHypDiff *find_engine(LAMMPS *lmp, const std::string &who)
  {
    auto *pair = engine(lmp);
    if (!pair && lmp->force->pair_match("^hypdiff", 0, 2))
      lmp->error->all(FLERR, "{}: pair_style {} holds more than one hypdiff sub-style (at most one "
                      "SPH engine per scene)", who, lmp->force->pair_style);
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
    // between runs the fluid or one of its internal fixes may have been deleted (unfix)
    auto fluids = lmp->modify->get_fix_by_style("^hypdiff/fluid$");
    if (fluids.empty() || fluids[0] != static_cast<Fix *>(pair->fluid))
      lmp->error->all(FLERR, "{}: the fix hypdiff/fluid pair hypdiff last ran with was deleted; run "
                      "again first", who);
    pair->fluid->resolve_state();
  }

  void reset_timestep(LAMMPS *lmp, double dt)
  {
    Update *update = lmp->update;
    if (!std::isfinite(dt) || !(dt > 0.0) || dt == update->dt) return;
    // as fix dt/reset does: the elapsed time stays consistent, and styles that cache dt hear of it
    update->update_time();
    update->dt = dt;
    update->dt_default = 0;
    if (lmp->force->pair) lmp->force->pair->reset_dt();
    for (auto &ifix : lmp->modify->get_fix_list()) ifix->reset_dt();
    lmp->output->reset_dt();
  }

}    // namespace HypDiffUtil
}    // namespace LAMMPS_NS
