/* ----------------------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/gradient (see doc/compute_hypdiff_gradient.rst).

     compute ID group hypdiff/gradient NAME|d_NAME [gradient sph|lesph]   -> gx gy gz
     compute ID group hypdiff/gradient v      [gradient sph|lesph]     -> div curlx curly curlz
------------------------------------------------------------------------- */

#include "compute_hypdiff_gradient.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "hypdiff_keywords.h"
#include "hypdiff_lmp_util.h"
#include "memory.h"
#include "pair_hypdiff.h"
#include "update.h"
#include "utils.h"

#include <cstring>

using namespace LAMMPS_NS;

ComputeHypDiffGradient::ComputeHypDiffGradient(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "compute hypdiff/gradient", error);
  // the field: v (the velocities) or a custom vector written NAME or d_NAME, as in every style
  if (strcmp(arg[3], "v") == 0) velocity = true;
  else name = HypDiffKeywords::field_name(arg[3], "d_");
  HypDiffKeywords::Parser p(lmp, "compute hypdiff/gradient", narg, arg, 4);
  while (p.more()) {
    // gradient: the operator, with the values of the pair styles' keyword; without it, theirs
    if (p.is("gradient")) op = p.choice() == 0 ? Op::SPH : Op::LESPH;
    else p.unknown();
  }
  peratom_flag = 1;
  size_peratom_cols = velocity ? 4 : 3;
  comm_forward = velocity ? 3 : 1;
}

ComputeHypDiffGradient::~ComputeHypDiffGradient()
{
  memory->destroy(out);
  memory->destroy(field);
}

void ComputeHypDiffGradient::init()
{
  pair = HypDiffUtil::find_engine(lmp, "compute hypdiff/gradient");
  pair->support_list_requested = true;    // its passes run over the own supports, between geometry passes
  if (!velocity) {
    int flag, cols;
    index = atom->find_custom(name.c_str(), flag, cols);
    if (index < 0 || flag != 1 || cols != 0)
      error->all(FLERR, "compute hypdiff/gradient: d_{} is not a custom per-atom double vector", name);
  }
  if (op == Op::LESPH && pair->gradient != PairHypDiff::Gradient::LESPH)
    error->all(FLERR, "compute hypdiff/gradient gradient lesph needs pair_style {} gradient lesph (the "
               "correction matrices are computed there)", force->pair_style);
}

void ComputeHypDiffGradient::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  HypDiffUtil::require_current(lmp, pair, "compute hypdiff/gradient");
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(out);
    memory->destroy(field);
    memory->create(out, nmax, size_peratom_cols, "hypdiff/gradient:out");
    memory->create(field, nmax, "hypdiff/gradient:field");
    array_atom = out;
  }
  for (int i = 0; i < atom->nlocal; ++i)
    for (int c = 0; c < size_peratom_cols; ++c) out[i][c] = 0.0;
  const bool corrected = op == Op::LESPH || (op == Op::PAIR && pair->gradient == PairHypDiff::Gradient::LESPH);
  // the field's ghost values must be those of this step, whatever changed it since the last
  // border exchange
  if (velocity) {
    comm->forward_comm(this);
    pair->velocity_derivatives(atom->v, groupbit, corrected, out);
  } else {
    const double *src = atom->dvector[index];
    for (int i = 0; i < atom->nlocal; ++i) field[i] = src[i];
    comm->forward_comm(this);
    pair->difference_gradient(field, groupbit, corrected, out ? out[0] : nullptr, size_peratom_cols);
  }
}

int ComputeHypDiffGradient::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  if (velocity) {
    double **v = atom->v;
    for (int k = 0; k < n; ++k) {
      buf[m++] = v[list[k]][0];
      buf[m++] = v[list[k]][1];
      buf[m++] = v[list[k]][2];
    }
  } else {
    for (int k = 0; k < n; ++k) buf[m++] = field[list[k]];
  }
  return m;
}

void ComputeHypDiffGradient::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  if (velocity) {
    double **v = atom->v;
    for (int i = first; i < first + n; ++i) {
      v[i][0] = buf[m++];
      v[i][1] = buf[m++];
      v[i][2] = buf[m++];
    }
  } else {
    for (int i = first; i < first + n; ++i) field[i] = buf[m++];
  }
}

double ComputeHypDiffGradient::memory_usage()
{
  return static_cast<double>(nmax) * (size_peratom_cols + 1) * sizeof(double);
}
