/* ----------------------------------------------------------------------
   SPH-HYPDIFF: pair_style hypdiff/glass.

   Isothermal pressure P = c^2 rho gives, per pair, the force
       f_i = - m_i sum_j m_j c^2 (1/rho_i + 1/rho_j) gradbar W_ij,
       gradbar W_ij = (grad_i W_ij(h_i) + grad_i W_ij(h_j)) / 2,
   which is the standard (P/rho^2) and the GDSPH ((P_i+P_j)/(rho_i rho_j)) form at once, and is
   antisymmetric in i,j (momentum conserving). It pushes particles towards uniform number density;
   with damping (fix viscous) the particles settle into a glass.
------------------------------------------------------------------------- */

#include "pair_hypdiff_glass.h"

#include "atom.h"
#include "error.h"
#include "fix_hypdiff_fluid.h"
#include "neigh_list.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

void PairHypDiffGlass::settings(int narg, char **arg)
{
  reset_settings();
  csound = 1.0;
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "csound") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style hypdiff/glass csound", error);
      csound = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(csound > 0.0)) error->all(FLERR, "pair_style hypdiff/glass csound must be > 0");
      iarg += 2;
    } else
      parse_keyword(narg, arg, iarg);
  }
  finish_settings();
}

void PairHypDiffGlass::force_pass(int, int)
{
  double **x = atom->x;
  double **f = atom->f;
  const double *h = fluid->h();
  const double *rho = fluid->rho();
  const double c2 = csound * csound;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    const double Hi = 2.0 * h[i];
    double fx = 0.0, fy = 0.0, fz = 0.0;
    for (int jj = 0; jj < jnum; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double Hj = 2.0 * h[j];
      const double Hmax = Hi > Hj ? Hi : Hj;
      if (rsq >= Hmax * Hmax || rsq == 0.0) continue;
      const double r = std::sqrt(rsq);
      const double dw = 0.5 * (kernel.dw_dr(r, h[i]) + kernel.dw_dr(r, h[j]));
      const double s = -mass_of(j) * c2 * (1.0 / rho[i] + 1.0 / rho[j]) * dw / r;
      fx += s * dx, fy += s * dy, fz += s * dz;
    }
    const double mi = mass_of(i);
    f[i][0] += mi * fx, f[i][1] += mi * fy, f[i][2] += mi * fz;
  }
}
