/* ----------------------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/error (see doc/compute_hypdiff_error.rst).
   Time is the simulation time (LAMMPS' elapsed time, 'time' in thermo) minus t0.
------------------------------------------------------------------------- */

#include "compute_hypdiff_error.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "hypdiff_exact.h"
#include "hypdiff_lmp_util.h"
#include "memory.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace HypDiff;

static constexpr const char *KEYWORDS_COMMON = "kappa, tau, model, t0";
static constexpr const char *KEYWORDS_SLAB = "uL, uR, x0, axis";
static constexpr const char *KEYWORDS_RING = "ubg, uhot, r1, r2, dphi, phi0, center, images";
static constexpr const char *KEYWORDS_PULSE = "u0, A, sigma0, center, axis";

ComputeHypDiffError::ComputeHypDiffError(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "compute hypdiff/error", error);
  field_name = utils::strmatch(arg[3], "^d_") ? arg[3] + 2 : arg[3];
  if (strcmp(arg[4], "slab") == 0) problem = Problem::SLAB;
  else if (strcmp(arg[4], "ring") == 0) problem = Problem::RING;
  else if (strcmp(arg[4], "pulse") == 0) problem = Problem::PULSE;
  else error->all(FLERR, "compute hypdiff/error: unknown problem '{}' (allowed: slab, ring, pulse)", arg[4]);
  if (problem == Problem::PULSE) axis = 0;

  auto num = [&](int iarg) {
    if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, std::string("compute hypdiff/error ") + arg[iarg], error);
    return utils::numeric(FLERR, arg[iarg + 1], false, lmp);
  };
  auto parse_axis = [&](int iarg) {
    if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "compute hypdiff/error axis", error);
    const char *a = arg[iarg + 1];
    if (strcmp(a, "x") == 0) return 0;
    if (strcmp(a, "y") == 0) return 1;
    if (strcmp(a, "z") == 0) return 2;
    error->all(FLERR, "compute hypdiff/error axis: unknown value '{}' (allowed: x, y, z)", a);
    return 0;
  };
  int iarg = 5;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    bool ok = true;
    if (kw == "kappa") kappa = num(iarg), iarg += 2;
    else if (kw == "tau") tau = num(iarg), iarg += 2;
    else if (kw == "t0") t0 = num(iarg), iarg += 2;
    else if (kw == "model") {
      if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "compute hypdiff/error model", error);
      if (strcmp(arg[iarg + 1], "hyperbolic") == 0) parabolic = false;
      else if (strcmp(arg[iarg + 1], "parabolic") == 0) parabolic = true;
      else error->all(FLERR, "compute hypdiff/error model: unknown value '{}' (allowed: hyperbolic, parabolic)", arg[iarg + 1]);
      iarg += 2;
    } else if (problem == Problem::SLAB) {
      if (kw == "uL") uL = num(iarg), iarg += 2;
      else if (kw == "uR") uR = num(iarg), iarg += 2;
      else if (kw == "x0") x0 = num(iarg), iarg += 2;
      else if (kw == "axis") axis = parse_axis(iarg), iarg += 2;
      else ok = false;
    } else if (problem == Problem::RING) {
      if (kw == "ubg") u_bg = num(iarg), iarg += 2;
      else if (kw == "uhot") u_hot = num(iarg), iarg += 2;
      else if (kw == "r1") r1 = num(iarg), iarg += 2;
      else if (kw == "r2") r2 = num(iarg), iarg += 2;
      else if (kw == "dphi") dphi = num(iarg), iarg += 2;
      else if (kw == "phi0") phi0 = num(iarg), iarg += 2;
      else if (kw == "images") {
        // each image is one more term per atom and step: a few suffice (the patch spreads over
        // 2 pi sqrt(kappa t)/r per image); a huge count would hang the run
        const double v = num(iarg);
        if (!(v >= 0.0 && v <= 1000.0) || v != std::floor(v))
          error->all(FLERR, "compute hypdiff/error ring images must be an integer from 0 to 1000 (got {})",
                     arg[iarg + 1]);
        images = static_cast<int>(v), iarg += 2;
      }
      else if (kw == "center") {
        if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "compute hypdiff/error center", error);
        cx = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        cy = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        iarg += 3;
      } else ok = false;
    } else {
      if (kw == "u0") u0 = num(iarg), iarg += 2;
      else if (kw == "A") amp = num(iarg), iarg += 2;
      else if (kw == "sigma0") sigma0 = num(iarg), iarg += 2;
      else if (kw == "axis") axis = parse_axis(iarg), iarg += 2;
      else if (kw == "center") {
        if (iarg + 4 > narg) utils::missing_cmd_args(FLERR, "compute hypdiff/error center", error);
        for (int d = 0; d < 3; ++d) center[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
        iarg += 4;
      } else ok = false;
    }
    if (!ok)
      error->all(FLERR, "compute hypdiff/error {}: unknown keyword '{}' (allowed: {}, {})", arg[4], kw,
                 KEYWORDS_COMMON,
                 problem == Problem::SLAB ? KEYWORDS_SLAB : (problem == Problem::RING ? KEYWORDS_RING : KEYWORDS_PULSE));
  }
  if (!(kappa >= 0.0)) error->all(FLERR, "compute hypdiff/error: keyword kappa is required and must be >= 0");
  if (!(tau >= 0.0)) error->all(FLERR, "compute hypdiff/error tau must be >= 0");
  if (!parabolic && !(tau > 0.0))
    error->all(FLERR, "compute hypdiff/error: model hyperbolic needs tau > 0 (or use model parabolic)");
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
