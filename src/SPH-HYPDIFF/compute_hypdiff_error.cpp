/* ----------------------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/error (see doc/compute_hypdiff_error.rst).
   Time is the simulation time (LAMMPS' elapsed time, 'time' in thermo) minus t0.
------------------------------------------------------------------------- */

#include "compute_hypdiff_error.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "hypdiff_exact.h"
#include "hypdiff_keywords.h"
#include "hypdiff_lmp_util.h"
#include "memory.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace HypDiff;

ComputeHypDiffError::ComputeHypDiffError(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "compute hypdiff/error", error);
  using namespace HypDiffKeywords;
  field_name = HypDiffKeywords::field_name(arg[3], "d_");
  if (strcmp(arg[4], "slab") == 0) problem = Problem::SLAB;
  else if (strcmp(arg[4], "ring") == 0) problem = Problem::RING;
  else if (strcmp(arg[4], "pulse") == 0) problem = Problem::PULSE;
  else error->all(FLERR, "compute hypdiff/error: unknown problem '{}' (allowed: slab, ring, pulse)", arg[4]);
  if (problem == Problem::PULSE) axis = 0;

  const Range any = {-INFINITY, INFINITY, true, true};
  Parser p(lmp, std::string("compute hypdiff/error ") + arg[4], narg, arg, 5);
  while (p.more()) {
    // the keywords of every problem, then the problem's own
    if (p.is("kappa_par")) kappa = p.number(at_least(0.0));
    else if (p.is("tau")) tau = p.number(at_least(0.0));
    else if (p.is("t0")) t0 = p.number(any);
    else if (p.is("mode")) parabolic = p.choice() == 1;
    else if (problem == Problem::SLAB && p.is("uL")) uL = p.number(any);
    else if (problem == Problem::SLAB && p.is("uR")) uR = p.number(any);
    else if (problem == Problem::SLAB && p.is("x0")) x0 = p.number(any);
    else if (problem != Problem::RING && p.is("axis")) axis = p.choice();
    else if (problem == Problem::RING && p.is("ubg")) u_bg = p.number(any);
    else if (problem == Problem::RING && p.is("uhot")) u_hot = p.number(any);
    else if (problem == Problem::RING && p.is("r1")) r1 = p.number(any);
    else if (problem == Problem::RING && p.is("r2")) r2 = p.number(any);
    else if (problem == Problem::RING && p.is("dphi")) dphi = p.number(any);
    else if (problem == Problem::RING && p.is("phi0")) phi0 = p.number(any);
    // each image is one more term per atom and step: a few suffice (the patch spreads over
    // 2 pi sqrt(kappa t)/r per image); a huge count would hang the run
    else if (problem == Problem::RING && p.is("images")) images = p.integer(0, 1000);
    else if (problem == Problem::RING && p.is("center")) {
      cx = utils::numeric(FLERR, p.value(1), false, lmp);
      cy = utils::numeric(FLERR, p.value(2), false, lmp);
      p.skip(2);
    } else if (problem == Problem::PULSE && p.is("u0")) u0 = p.number(any);
    else if (problem == Problem::PULSE && p.is("A")) amp = p.number(any);
    else if (problem == Problem::PULSE && p.is("sigma0")) sigma0 = p.number(any);
    else if (problem == Problem::PULSE && p.is("center")) {
      for (int d = 0; d < 3; ++d) center[d] = utils::numeric(FLERR, p.value(1 + d), false, lmp);
      p.skip(3);
    } else
      p.unknown();
  }
  if (!(kappa >= 0.0)) error->all(FLERR, "compute hypdiff/error: keyword kappa_par is required and must be >= 0");
  if (!(tau >= 0.0)) error->all(FLERR, "compute hypdiff/error tau must be >= 0");
  if (!parabolic && !(tau > 0.0))
    error->all(FLERR, "compute hypdiff/error: mode hyperbolic needs tau > 0 (or use mode parabolic)");
  if (problem == Problem::RING && !(0.0 <= r1 && r1 < r2 && dphi > 0.0 && images >= 0))
    error->all(FLERR, "compute hypdiff/error ring needs 0 <= r1 < r2, dphi > 0, images >= 0");
  if (problem == Problem::PULSE && !(sigma0 > 0.0))
    error->all(FLERR, "compute hypdiff/error pulse needs sigma0 > 0");

  vector_flag = 1;
  size_vector = 5;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  vector = new double[5];
}

ComputeHypDiffError::~ComputeHypDiffError()
{
  memory->destroy(exact);
  delete[] vector;
}

void ComputeHypDiffError::init()
{
  int flag, cols;
  index_field = atom->find_custom(field_name.c_str(), flag, cols);
  if (index_field < 0 || flag != 1 || cols != 0)
    error->all(FLERR, "compute hypdiff/error: d_{} is not a per-atom double vector", field_name);
}

double ComputeHypDiffError::elapsed() const
{
  return update->atime + (update->ntimestep - update->atimestep) * update->dt - t0;
}

/* ---------------------------------------------------------------------- */

void ComputeHypDiffError::evaluate_exact()
{
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(exact);
    memory->create(exact, nmax, "hypdiff/error:exact");
    vector_atom = exact;
  }
  const double t = elapsed();
  const double tau_eff = parabolic ? 0.0 : tau;
  double **x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  if (problem == Problem::SLAB) {
    const TelegraphStepTable S(t, kappa, tau_eff);
    for (int i = 0; i < nlocal; ++i)
      if (mask[i] & groupbit) exact[i] = 0.5 * (uL + uR) + 0.5 * (uR - uL) * S(x[i][axis] - x0);
  } else if (problem == Problem::RING) {
    const TelegraphStepTable S(t, kappa, tau_eff);
    for (int i = 0; i < nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      const double dx = x[i][0] - cx, dy = x[i][1] - cy;
      exact[i] = ring_exact_from_step(S, std::sqrt(dx * dx + dy * dy), std::atan2(dy, dx), phi0,
                                      dphi, r1, r2, u_bg, u_hot, images);
    }
  } else {
    const double prd[3] = {domain->xprd, domain->yprd, domain->zprd};
    const int per[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
    // the periodic profiles sum the images within ~40 widths: a pulse wider than a few hundred
    // box lengths (huge sigma0, kappa or time) would sum millions of images per atom (a hang)
    // or overflow the image count; refuse it
    const double front = parabolic ? std::sqrt(2.0 * kappa * std::max(t, 0.0))
                                   : std::sqrt(kappa / tau) * std::max(t, 0.0);
    const double width = sigma0 + front;
    for (int d = 0; d < 3; ++d)
      if (per[d] && !(40.0 * width <= 1e4 * prd[d]))
        error->all(FLERR, "compute hypdiff/error pulse: the pulse (width sigma0 + front = {}) is wider than "
                   "250 box lengths ({}) at t = {}: sigma0, kappa or the time is out of range", width, prd[d], t);
    const TelegraphGaussianProfile along(t, kappa, tau_eff, sigma0, per[axis] ? prd[axis] : 0.0);
    for (int i = 0; i < nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      double value = amp * along(x[i][axis] - center[axis]);
      for (int d = 0; d < 3; ++d)
        if (d != axis)
          value *= periodic_gaussian_1d(x[i][d] - center[d], sigma0, per[d] ? prd[d] : 0.0);
      exact[i] = u0 + value;
    }
  }
  // parameters whose exact solution over- or underflows (e.g. sigma0 = 1e308, whose square is inf)
  // give NaN: stop, naming the atom and the problem's parameters, rather than print NaN norms
  tagint bad = 0;
  double badv = 0.0;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) exact[i] = 0.0;
    else if (!bad && !std::isfinite(exact[i])) bad = atom->tag[i], badv = exact[i];
  }
  HypDiffUtil::error_if_bad_atom(lmp, bad, badv, "compute hypdiff/error",
                                 fmt::format("has a non-finite exact solution (kappa {}, tau {}, t {}: a "
                                             "parameter out of range?):", kappa, tau, t));
}

void ComputeHypDiffError::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  evaluate_exact();
}

// 1 L1, 2 L2, 3 Linf of field - exact over the group (plain particle averages), 4 number of
// atoms, 5 the time the exact solution was evaluated at
void ComputeHypDiffError::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluate_exact();
  const double *u = atom->dvector[index_field];
  const int *mask = atom->mask;
  ErrorNorms norms;
  for (int i = 0; i < atom->nlocal; ++i)
    if (mask[i] & groupbit) norms.add(u[i], exact[i]);
  double loc[3] = {norms.sum_abs, norms.sum_sq, norms.sum_weight}, all[3];
  MPI_Allreduce(loc, all, 3, MPI_DOUBLE, MPI_SUM, world);
  double mx;
  MPI_Allreduce(&norms.max_abs, &mx, 1, MPI_DOUBLE, MPI_MAX, world);
  vector[0] = all[2] > 0.0 ? all[0] / all[2] : 0.0;
  vector[1] = all[2] > 0.0 ? std::sqrt(all[1] / all[2]) : 0.0;
  vector[2] = mx;
  // differences beyond ~1e154 overflow the sum of squares: say so instead of printing inf
  if (!std::isfinite(vector[0]) || !std::isfinite(vector[1]) || !std::isfinite(vector[2]))
    error->all(FLERR, "compute hypdiff/error: the error norms overflow (largest difference {}): the field "
               "or the exact solution's values are out of range", mx);
  vector[3] = all[2];
  vector[4] = elapsed();
}

double ComputeHypDiffError::memory_usage()
{
  return static_cast<double>(nmax) * sizeof(double);
}
