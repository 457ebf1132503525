/* ----------------------------------------------------------------------
   SPH-HYPDIFF: compute hypdiff/atom (see doc/compute_hypdiff_atom.rst).
------------------------------------------------------------------------- */

#include "compute_hypdiff_atom.h"

#include "atom.h"
#include "error.h"
#include "fix_hypdiff_fluid.h"
#include "hypdiff_lmp_util.h"
#include "memory.h"
#include "pair_hypdiff.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <map>

using namespace LAMMPS_NS;

static const std::map<std::string, ComputeHypDiffAtom::Field> &field_names()
{
  static const std::map<std::string, ComputeHypDiffAtom::Field> names = {
      {"nngb", ComputeHypDiffAtom::NNGB},     {"count", ComputeHypDiffAtom::COUNT},
      {"cond", ComputeHypDiffAtom::COND},     {"fallback", ComputeHypDiffAtom::FALLBACK},
      {"hiter", ComputeHypDiffAtom::HITER},   {"c11", ComputeHypDiffAtom::C11},
      {"c22", ComputeHypDiffAtom::C22},       {"c33", ComputeHypDiffAtom::C33},
      {"c12", ComputeHypDiffAtom::C12},       {"c13", ComputeHypDiffAtom::C13},
      {"c23", ComputeHypDiffAtom::C23},       {"divb", ComputeHypDiffAtom::DIVB},
      {"divb_raw", ComputeHypDiffAtom::DIVB_RAW}};
  return names;
}

ComputeHypDiffAtom::ComputeHypDiffAtom(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "compute hypdiff/atom", error);
  for (int iarg = 3; iarg < narg; ++iarg) {
    auto it = field_names().find(arg[iarg]);
    if (it == field_names().end())
      error->all(FLERR, "Unknown compute hypdiff/atom field '{}' (allowed: nngb, count, cond, "
                 "fallback, hiter, c11, c22, c33, c12, c13, c23, divb, divb_raw)", arg[iarg]);
    fields.push_back(it->second);
  }
  peratom_flag = 1;
  size_peratom_cols = fields.size() == 1 ? 0 : static_cast<int>(fields.size());
}

ComputeHypDiffAtom::~ComputeHypDiffAtom()
{
  memory->destroy(vec);
  memory->destroy(arr);
}

void ComputeHypDiffAtom::init()
{
  pair = HypDiffUtil::find_engine(lmp, "compute hypdiff/atom");
}

void ComputeHypDiffAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  HypDiffUtil::require_current(lmp, pair, "compute hypdiff/atom");
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(vec);
    memory->destroy(arr);
    if (size_peratom_cols == 0) {
      memory->create(vec, nmax, "hypdiff/atom:vec");
      vector_atom = vec;
    } else {
      memory->create(arr, nmax, size_peratom_cols, "hypdiff/atom:arr");
      array_atom = arr;
    }
  }
  // div B of the last force evaluation (pair_style hypdiff/hydro mhd yes), through Pair::extract
  const double *divb = nullptr, *B = nullptr, *h = nullptr;
  bool want_divb = false;
  for (auto fk : fields) want_divb |= fk == DIVB || fk == DIVB_RAW;
  if (want_divb) {
    int dim = 0;
    divb = static_cast<const double *>(pair->extract("hypdiff_divb", dim));
    int flag, cols;
    const int ib = atom->find_custom("B", flag, cols);
    if (!divb || ib < 0 || flag != 1 || cols != 3)
      error->all(FLERR, "compute hypdiff/atom divb, divb_raw: need pair_style hypdiff/hydro mhd yes");
    B = atom->darray[ib] ? atom->darray[ib][0] : nullptr;
    h = pair->fluid->h();
  }
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      double value = 0.0;
      if (mask[i] & groupbit) {
        switch (fields[k]) {
          case NNGB: value = pair->nngb[i]; break;
          case COUNT: value = pair->ncount[i]; break;
          case COND: value = pair->cond[i]; break;
          case FALLBACK: value = pair->fallback[i]; break;
          case HITER: value = pair->hiter[i]; break;
          case C11: value = pair->cmat[i][0]; break;
          case C22: value = pair->cmat[i][1]; break;
          case C33: value = pair->cmat[i][2]; break;
          case C12: value = pair->cmat[i][3]; break;
          case C13: value = pair->cmat[i][4]; break;
          case C23: value = pair->cmat[i][5]; break;
          case DIVB_RAW: value = divb[i]; break;
          case DIVB: {
            // h |div B| / |B|, the usual measure of the divergence error (0 where B = 0)
            const double Bn = std::sqrt(B[3 * i] * B[3 * i] + B[3 * i + 1] * B[3 * i + 1] + B[3 * i + 2] * B[3 * i + 2]);
            value = Bn > 0.0 ? h[i] * std::fabs(divb[i]) / Bn : 0.0;
            break;
          }
        }
      }
      if (size_peratom_cols == 0) vec[i] = value;
      else
        arr[i][k] = value;
    }
  }
}

double ComputeHypDiffAtom::memory_usage()
{
  return static_cast<double>(nmax) * fields.size() * sizeof(double);
}
