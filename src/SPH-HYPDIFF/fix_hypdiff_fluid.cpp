/* ----------------------------------------------------------------------
   SPH-HYPDIFF: fix hypdiff/fluid (see doc/fix_hypdiff_fluid.rst).
------------------------------------------------------------------------- */

#include "fix_hypdiff_fluid.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "hypdiff_lmp_util.h"
#include "fix_hypdiff_diffusion.h"
#include "force.h"
#include "modify.h"
#include "output.h"
#include "pair_hypdiff_hydro.h"
#include "update.h"

#include <limits>

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixHypDiffFluid::FixHypDiffFluid(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (modify->get_fix_by_style("^hypdiff/fluid$").size() > 0)
    error->all(FLERR, "Only one fix hypdiff/fluid may be defined");
  // a reneighbouring is forced when pair_style hypdiff's cutoff auto must grow
  force_reneighbor = 1;
  next_reneighbor = -1;
  // global vector: step limit, the pair's neighbour cutoff, its growths (cutoff auto)
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "static") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix hypdiff/fluid static", error);
      static_particles = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(arg[iarg], "integrate") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix hypdiff/fluid integrate", error);
      integrate = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(arg[iarg], "dt") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix hypdiff/fluid dt", error);
      if (strcmp(arg[iarg + 1], "auto") == 0) dt_auto = true;
      else if (strcmp(arg[iarg + 1], "fixed") == 0) dt_auto = false;
      else error->all(FLERR, "fix hypdiff/fluid dt: unknown value '{}' (allowed: auto, fixed)", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "courant_force") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix hypdiff/fluid courant_force", error);
      courant_force = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(courant_force > 0.0)) error->all(FLERR, "fix hypdiff/fluid courant_force must be > 0");
      iarg += 2;
    } else
      error->all(FLERR, "Unknown fix hypdiff/fluid keyword '{}' (allowed: static, integrate, dt, courant_force)",
                 arg[iarg]);
  }
  if (integrate && static_particles)
    error->all(FLERR, "fix hypdiff/fluid: integrate yes moves particles and needs static no");
  if (integrate) {
    time_integrate = 1;
    scalar_flag = 1;
    global_freq = 1;
    extscalar = 0;
  }
}

/* ---------------------------------------------------------------------- */

FixHypDiffFluid::~FixHypDiffFluid()
{
  if (owns_state && id_state && modify->get_fix_by_id(id_state)) modify->delete_fix(id_state);
  if (id_kdk && modify->get_fix_by_id(id_kdk)) modify->delete_fix(id_kdk);
  delete[] id_state;
  delete[] id_kdk;
}

/* ---------------------------------------------------------------------- */

int FixHypDiffFluid::setmask()
{
  // pre_exchange and end_of_step: the growth of pair_style hypdiff's cutoff auto
  return (integrate ? (INITIAL_INTEGRATE | FINAL_INTEGRATE) : 0) | END_OF_STEP | PRE_EXCHANGE;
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
  if (integrate) {
    // the predicted values are made in initial_integrate and used after the atoms migrate:
    // they travel with the atoms in a property/atom (re-created with the same ID on restart)
    id_kdk = utils::strdup(std::string(id) + "_KDK");
    if (!modify->get_fix_by_id(id_kdk))
      modify->add_fix(fmt::format("{} all property/atom d_upred d2_vpred 3 d_ulast d2_vlast 3 ghost yes",
                                  id_kdk));
    index_upred = atom->find_custom("upred", flag, cols);
    index_vpred = atom->find_custom("vpred", flag, cols);
    index_ulast = atom->find_custom("ulast", flag, cols);
    index_vlast = atom->find_custom("vlast", flag, cols);
    if (index_upred < 0 || index_vpred < 0 || index_ulast < 0 || index_vlast < 0)
      error->all(FLERR, "fix hypdiff/fluid integrate: could not create d_upred, d2_vpred, d_ulast, d2_vlast");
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
double **FixHypDiffFluid::vpred() const { return atom->darray[index_vpred]; }
double *FixHypDiffFluid::upred() const { return atom->dvector[index_upred]; }
double *FixHypDiffFluid::rho() const { return atom->dvector[index_rho]; }
double *FixHypDiffFluid::h() const { return atom->dvector[index_h]; }

/* ---------------------------------------------------------------------- */

void FixHypDiffFluid::init()
{
  if (domain->dimension != 3)
    error->all(FLERR, "fix hypdiff/fluid requires dimension 3 (2d kernels are not implemented)");
  check_masses();
  if (integrate && utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix hypdiff/fluid integrate yes does not support run_style respa");
  if (integrate) {
    // The force pass uses the predicted v, u of the step. At the start of a run they are kept
    // where v and u are still exactly what the last step left (a continued run, or a restart:
    // the property/atom restores them), so that runs continue exactly; anywhere else (new
    // atoms, velocity or set commands since) they start from the current v and u.
    double **v = atom->v, **vp = vpred(), **vl = atom->darray[index_vlast];
    double *uu = u(), *up = upred(), *ul = atom->dvector[index_ulast];
    for (int i = 0; i < atom->nlocal; ++i) {
      const bool same = v[i][0] == vl[i][0] && v[i][1] == vl[i][1] && v[i][2] == vl[i][2] && uu[i] == ul[i];
      if (same) continue;
      for (int d = 0; d < 3; ++d) vp[i][d] = v[i][d];
      up[i] = uu[i];
    }
  }
}

void FixHypDiffFluid::setup(int)
{
  check_masses();
  if (integrate && dt_auto) reset_timestep(step_limit());
}

/* ----------------------------------------------------------------------
   KDK leapfrog (physics.md §3/§4.2). The force pass of this step sees x^{n+1} and the
   predicted v^{n+1} = v^{n+1/2} + dt/2 a^n, u^{n+1} = u^{n+1/2} + dt/2 (du/dt)^n.
------------------------------------------------------------------------- */

namespace {
const double *hydro_dudt(LAMMPS *lmp)
{
  auto *pair = dynamic_cast<PairHypDiffHydro *>(lmp->force->pair);
  return pair ? pair->dudt_hydro : nullptr;
}
}    // namespace

void FixHypDiffFluid::initial_integrate(int)
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double *uu = u(), *up = upred();
  double **vp = vpred();
  const double *dudt = hydro_dudt(lmp);
  const int *mask = atom->mask;
  const double dt = update->dt, dth = 0.5 * dt;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (mask[i] & groupbit) {
      const double dtfm = dth / (atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]]);
      const double du = dudt ? dth * dudt[i] : 0.0;
      for (int d = 0; d < 3; ++d) {
        v[i][d] += dtfm * f[i][d];
        x[i][d] += dt * v[i][d];
        vp[i][d] = v[i][d] + dtfm * f[i][d];
      }
      uu[i] += du;
      up[i] = uu[i] + du;
    } else {
      for (int d = 0; d < 3; ++d) vp[i][d] = v[i][d];
      up[i] = uu[i];
    }
  }
}

void FixHypDiffFluid::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  double *uu = u();
  const double *dudt = hydro_dudt(lmp);
  const int *mask = atom->mask;
  const double dth = 0.5 * update->dt;
  double **vl = atom->darray[index_vlast];
  double *ul = atom->dvector[index_ulast];
  for (int i = 0; i < atom->nlocal; ++i) {
    if (mask[i] & groupbit) {
      const double dtfm = dth / (atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]]);
      for (int d = 0; d < 3; ++d) v[i][d] += dtfm * f[i][d];
      if (dudt) uu[i] += dth * dudt[i];
    }
    for (int d = 0; d < 3; ++d) vl[i][d] = v[i][d];
    ul[i] = uu[i];
  }
}

void FixHypDiffFluid::end_of_step()
{
  // a cutoff near its limit: reneighbour at the next step and grow it first (pre_exchange)
  auto *pair = dynamic_cast<PairHypDiff *>(force->pair);
  if (pair && pair->grow_pending) next_reneighbor = update->ntimestep + 1;
  if (!integrate) return;
  if (dt_auto) {
    reset_timestep(step_limit());
  } else if (step_limit() < update->dt && !warned_dt) {
    // dt fixed: the limit is still computed (global scalar) and a too large step is reported
    if (comm->me == 0)
      error->warning(FLERR, "fix hypdiff/fluid {}: timestep {} exceeds the step limit {} at step {} "
                     "(use dt auto)", id, update->dt, dt_last, update->ntimestep);
    warned_dt = true;
  }
}

void FixHypDiffFluid::pre_exchange()
{
  if (next_reneighbor != update->ntimestep) return;
  auto *pair = dynamic_cast<PairHypDiff *>(force->pair);
  if (!pair || !pair->grow_pending) return;
  if (!pair->grow_cutoff() && !warned_grow) {
    if (comm->me == 0)
      error->warning(FLERR, "pair_style {} cutoff auto: cannot grow the cutoff during the run while "
                     "other styles hold neighbour lists (largest support 2h = {}, cutoff {}); it grows "
                     "at the next run, or set a larger cutoff", force->pair_style, pair->support_max,
                     pair->cutoff());
    warned_grow = true;
  }
  pair->grow_pending = false;
}

/* ----------------------------------------------------------------------
   global step limit: the pair Courant step, courant_force sqrt(h m/|f|) over the moving atoms,
   and every fix hypdiff/diffusion's limit
------------------------------------------------------------------------- */

double FixHypDiffFluid::step_limit()
{
  double dt = std::numeric_limits<double>::infinity();
  if (auto *pair = dynamic_cast<PairHypDiffHydro *>(force->pair)) dt = pair->dt_courant_local;
  double **f = atom->f;
  const double *hh = h();
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double fn = std::sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]);
    const double m = atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
    if (fn > 0.0) dt = std::min(dt, courant_force * std::sqrt(hh[i] * m / fn));
  }
  double all;
  MPI_Allreduce(&dt, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  for (auto *fx : modify->get_fix_by_style("^hypdiff/diffusion$"))
    all = std::min(all, dynamic_cast<FixHypDiffDiffusion *>(fx)->dt_limit());
  dt_last = all;
  return all;
}

void FixHypDiffFluid::reset_timestep(double dt)
{
  HypDiffUtil::reset_timestep(lmp, dt);
}

double FixHypDiffFluid::compute_scalar()
{
  return dt_last;
}

double FixHypDiffFluid::compute_vector(int k)
{
  auto *pair = dynamic_cast<PairHypDiff *>(force->pair);
  if (k == 0) return dt_last;
  if (k == 1) return pair ? pair->cutoff() : 0.0;
  return pair ? pair->cutoff_growths : 0;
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
