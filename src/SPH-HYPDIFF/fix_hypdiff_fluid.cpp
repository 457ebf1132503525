/* ----------------------------------------------------------------------
   SPH-HYPDIFF: fix hypdiff/fluid (see doc/fix_hypdiff_fluid.rst).
------------------------------------------------------------------------- */

#include "fix_hypdiff_fluid.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "hypdiff_lmp_util.h"
#include "modify.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixHypDiffFluid::FixHypDiffFluid(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (modify->get_fix_by_style("^hypdiff/fluid$").size() > 0)
    error->all(FLERR, "Only one fix hypdiff/fluid may be defined");

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "static") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix hypdiff/fluid static", error);
      static_particles = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else
      error->all(FLERR, "Unknown fix hypdiff/fluid keyword '{}' (allowed: static)", arg[iarg]);
  }
}

/* ---------------------------------------------------------------------- */

FixHypDiffFluid::~FixHypDiffFluid()
{
  if (owns_state && id_state && modify->get_fix_by_id(id_state)) modify->delete_fix(id_state);
  delete[] id_state;
}

/* ---------------------------------------------------------------------- */

int FixHypDiffFluid::setmask()
{
  return 0;
}

/* ----------------------------------------------------------------------
   the state fix has a fixed ID (<fix-ID>_STATE): after read_restart, re-issuing this fix
   re-creates it and LAMMPS restores its per-atom values from the restart file; a user may also
   define it before read_data (see below) so that a data file carries the fields
------------------------------------------------------------------------- */

void FixHypDiffFluid::post_constructor()
{
  int flag, cols;
  id_state = utils::strdup(std::string(id) + "_STATE");
  const int nfound = (atom->find_custom("u", flag, cols) >= 0) +
      (atom->find_custom("rho", flag, cols) >= 0) + (atom->find_custom("h", flag, cols) >= 0);
  auto *existing = modify->get_fix_by_id(id_state);
  if (existing && nfound == 3 && utils::strmatch(existing->style, "^property/atom$")) {
    // defined by the user before read_data, so that a data file can carry u, rho, h:
    //   fix <ID>_STATE all property/atom d_u d_rho d_h ghost yes
    //   read_data file fix <ID>_STATE NULL <ID>_STATE   (write_data names the section so)
    owns_state = false;
  } else if (nfound > 0) {
    error->all(FLERR, "fix hypdiff/fluid: custom per-atom property d_u, d_rho or d_h already exists "
               "(define them only as 'fix {} all property/atom d_u d_rho d_h ghost yes')", id_state);
  } else {
    modify->add_fix(fmt::format("{} all property/atom d_u d_rho d_h ghost yes", id_state));
    owns_state = true;
  }
  int *index[3] = {&index_u, &index_rho, &index_h};
  const char *names[3] = {"u", "rho", "h"};
  for (int k = 0; k < 3; ++k) {
    *index[k] = atom->find_custom(names[k], flag, cols);
    if (*index[k] < 0 || flag != 1 || cols != 0)
      error->all(FLERR, "fix hypdiff/fluid: d_{} must be a per-atom double vector (fix {})", names[k],
                 id_state);
  }
}

double *FixHypDiffFluid::u() const { return atom->dvector[index_u]; }
double *FixHypDiffFluid::rho() const { return atom->dvector[index_rho]; }
double *FixHypDiffFluid::h() const { return atom->dvector[index_h]; }

/* ---------------------------------------------------------------------- */

void FixHypDiffFluid::init()
{
  if (domain->dimension != 3)
    error->all(FLERR, "fix hypdiff/fluid requires dimension 3 (2d kernels are not implemented)");
  check_masses();
}

void FixHypDiffFluid::setup(int)
{
  check_masses();
}

/* ----------------------------------------------------------------------
   every particle needs a positive, finite mass (per-atom rmass if defined, else per type)
------------------------------------------------------------------------- */

void FixHypDiffFluid::check_masses()
{
  const int nlocal = atom->nlocal;
  tagint bad = 0;
  double badm = 0.0;
  for (int i = 0; i < nlocal && !bad; ++i) {
    const double m = atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
    if (!(m > 0.0) || !std::isfinite(m)) bad = atom->tag[i], badm = m;
  }
  HypDiffUtil::error_if_bad_atom(lmp, bad, badm, "fix hypdiff/fluid",
                                 "needs a positive finite mass, has");
}
