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
  // sums: n, rho, rho^2, nngb, nngb^2, fallbacks, bisections
  double sum[7] = {0, 0, 0, 0, 0, 0, 0};
  // maxima (minima stored negated): -min nngb, max nngb, -min h, max h, -min count, max count,
  // max cond, max iterations
  double mx[8];
  for (double &v : mx) v = -INFINITY;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    sum[0] += 1.0;
    sum[1] += rho[i];
    sum[2] += rho[i] * rho[i];
    sum[3] += pair->nngb[i];
    sum[4] += pair->nngb[i] * pair->nngb[i];
    sum[5] += pair->fallback[i];
    sum[6] += pair->hiter[i] < 0 ? 1.0 : 0.0;
    mx[0] = std::fmax(mx[0], -pair->nngb[i]);
    mx[1] = std::fmax(mx[1], pair->nngb[i]);
    mx[2] = std::fmax(mx[2], -h[i]);
    mx[3] = std::fmax(mx[3], h[i]);
    mx[4] = std::fmax(mx[4], -double(pair->ncount[i]));
    mx[5] = std::fmax(mx[5], double(pair->ncount[i]));
    mx[6] = std::fmax(mx[6], pair->cond[i]);
    mx[7] = std::fmax(mx[7], double(std::abs(pair->hiter[i])));
  }
  double gsum[7], gmx[8];
  MPI_Allreduce(sum, gsum, 7, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(mx, gmx, 8, MPI_DOUBLE, MPI_MAX, world);
  const double n = gsum[0];
  if (n == 0.0) {
    for (int k = 0; k < NVALUES; ++k) vector[k] = 0.0;
    return;
  }
  const double mrho = gsum[1] / n, mngb = gsum[3] / n;
  vector[0] = mrho;
  vector[1] = std::sqrt(std::fmax(gsum[2] / n - mrho * mrho, 0.0)) / mrho;
  vector[2] = -gmx[0];
  vector[3] = gmx[1];
  vector[4] = mngb;
  vector[5] = std::sqrt(std::fmax(gsum[4] / n - mngb * mngb, 0.0));
  vector[6] = -gmx[2];
  vector[7] = gmx[3];
  vector[8] = -gmx[4];
  vector[9] = gmx[5];
  vector[10] = gsum[5];
  vector[11] = gmx[6];
  vector[12] = gmx[7];
  vector[13] = gsum[6];
}
