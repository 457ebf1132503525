/* ----------------------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/stats (see doc/compute_hypdiff_stats.rst).

   Global vector over the group:
     1 mean rho        2 std(rho)/mean(rho)   3 min nngb      4 max nngb     5 mean nngb
     6 std nngb        7 min h                8 max h         9 min count   10 max count
    11 # C fallbacks  12 max cond(C^-1)      13 max h-solve evaluations     14 # h bisections
   (nngb: achieved neighbour number of the h definition; count: neighbours inside H = 2h)
------------------------------------------------------------------------- */

#include "compute_hypdiff_stats.h"

#include "atom.h"
#include "error.h"
#include "fix_hypdiff_fluid.h"
#include "hypdiff_lmp_util.h"
#include "pair_hypdiff.h"
#include "update.h"

#include <cmath>
#include <cstdlib>

using namespace LAMMPS_NS;

ComputeHypDiffStats::ComputeHypDiffStats(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "compute hypdiff/stats takes no arguments (got {})", narg - 3);
  vector_flag = 1;
  size_vector = NVALUES;
  extvector = 0;
  vector = new double[NVALUES];
}

ComputeHypDiffStats::~ComputeHypDiffStats()
{
  delete[] vector;
}

void ComputeHypDiffStats::init()
{
  pair = HypDiffUtil::find_engine(lmp, "compute hypdiff/stats");
}

void ComputeHypDiffStats::compute_vector()
{
  invoked_vector = update->ntimestep;
  HypDiffUtil::require_current(lmp, pair, "compute hypdiff/stats");
  const double *rho = pair->fluid->rho();
  const double *h = pair->fluid->h();
  const int *mask = atom->mask;
  // sums: n, rho/rho_max, nngb, nngb^2, fallbacks, bisections; rho is summed scaled by the
  // group's largest rho and its spread taken about the mean in a second pass: the sums of rho
  // and rho^2 overflow (masses of 1e306, or 1e200 for rho^2) or underflow (1e-300), which made
  // an inf mean and a zero spread
  double sum[6] = {0, 0, 0, 0, 0, 0};
  // maxima (minima stored negated): -min nngb, max nngb, -min h, max h, -min count, max count,
  // max cond, max iterations, max rho
  double mx[9];
  for (double &v : mx) v = -INFINITY;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    sum[0] += 1.0;
    sum[2] += pair->nngb[i];
    sum[3] += pair->nngb[i] * pair->nngb[i];
    sum[4] += pair->fallback[i];
    sum[5] += pair->hiter[i] < 0 ? 1.0 : 0.0;
    mx[0] = std::fmax(mx[0], -pair->nngb[i]);
    mx[1] = std::fmax(mx[1], pair->nngb[i]);
    mx[2] = std::fmax(mx[2], -h[i]);
    mx[3] = std::fmax(mx[3], h[i]);
    mx[4] = std::fmax(mx[4], -double(pair->ncount[i]));
    mx[5] = std::fmax(mx[5], double(pair->ncount[i]));
    mx[6] = std::fmax(mx[6], pair->cond[i]);
    mx[7] = std::fmax(mx[7], double(std::abs(pair->hiter[i])));
    mx[8] = std::fmax(mx[8], rho[i]);
  }
  double gsum[6], gmx[9];
  MPI_Allreduce(mx, gmx, 9, MPI_DOUBLE, MPI_MAX, world);
  const double rmax = gmx[8] > 0.0 ? gmx[8] : 1.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (mask[i] & groupbit) sum[1] += rho[i] / rmax;
  MPI_Allreduce(sum, gsum, 6, MPI_DOUBLE, MPI_SUM, world);
  const double n = gsum[0];
  if (n == 0.0) {
    for (int k = 0; k < NVALUES; ++k) vector[k] = 0.0;
    return;
  }
  const double mrho_s = gsum[1] / n;
  double var = 0.0, gvar;
  for (int i = 0; i < atom->nlocal; ++i)
    if (mask[i] & groupbit) {
      const double d = rho[i] / rmax - mrho_s;
      var += d * d;
    }
  MPI_Allreduce(&var, &gvar, 1, MPI_DOUBLE, MPI_SUM, world);
  const double mngb = gsum[2] / n;
  vector[0] = mrho_s * rmax;
  vector[1] = std::sqrt(gvar / n) / mrho_s;
  vector[2] = -gmx[0];
  vector[3] = gmx[1];
  vector[4] = mngb;
  vector[5] = std::sqrt(std::fmax(gsum[3] / n - mngb * mngb, 0.0));
  vector[6] = -gmx[2];
  vector[7] = gmx[3];
  vector[8] = -gmx[4];
  vector[9] = gmx[5];
  vector[10] = gsum[4];
  vector[11] = gmx[6];
  vector[12] = gmx[7];
  vector[13] = gsum[5];
}
