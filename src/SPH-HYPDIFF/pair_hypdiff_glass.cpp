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
#include "hypdiff_keywords.h"
#include "force.h"
#include "neigh_list.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

void PairHypDiffGlass::settings(int narg, char **arg)
{
  reset_settings();
  csound = 1.0;
  HypDiffKeywords::Parser p(lmp, "pair_style hypdiff/glass", narg, arg, 0);
  while (p.more()) {
    if (p.is("csound")) csound = p.number(HypDiffKeywords::above(0.0));
    else parse_keyword(p);
  }
  finish_settings();
}

void PairHypDiffGlass::force_pass(int, int)
{
  double **f = atom->f;
  const double *h = fluid->h();
  const double *rho = fluid->rho();
  const double c2 = csound * csound;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    double fx = 0.0, fy = 0.0, fz = 0.0;
    // a pair interacts while either support holds the other particle: r < max(H_i, H_j)
    for_each_in_support(i, cut_global, [&](int j, const HypDiff::Vec3 &rij, double r) {
      if (r >= 2.0 * std::max(h[i], h[j])) return;
      const double dw = 0.5 * (kernel.dw_dr(r, h[i]) + kernel.dw_dr(r, h[j]));
      const double s = -mass_of(j) * c2 * (1.0 / rho[i] + 1.0 / rho[j]) * dw / r;
      fx += s * rij(0), fy += s * rij(1), fz += s * rij(2);
    });
    // mass velocity^2 / length to LAMMPS force units (csound is a velocity)
    const double mi = force->mvv2e * mass_of(i);
    f[i][0] += mi * fx, f[i][1] += mi * fy, f[i][2] += mi * fz;
  }
}
