/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: pair_style hypdiff/hydro, GDSPH / LESPH hydrodynamics (hypdiff_hydro.h) on the
   hypdiff engine: ideal gas, Monaghan viscosity with the Balsara switch, optionally with the
   velocities reconstructed to the pair midpoint (CRKSPH van Leer limiter). See
   doc/pair_hypdiff_hydro.rst.

   Per force evaluation, after the engine's density and geometry passes:
     1. ghosts of the predicted velocity and u (fix hypdiff/fluid integrate yes), or of v, u;
     2. velocity-gradient tensor M_i (LESPH-corrected), div v, curl v, Balsara f_i; ghosts;
     3. pair forces and du/dt over r < max(H_i, H_j), each pair once from a half list (the
        ghosts' du/dt reverse-communicated); the pair Courant step.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(hypdiff/hydro,PairHypDiffHydro);
// clang-format on
#else

#ifndef LMP_PAIR_HYPDIFF_HYDRO_H
#define LMP_PAIR_HYPDIFF_HYDRO_H

#include "pair_hypdiff.h"

#include <limits>
#include <vector>

namespace LAMMPS_NS {

class PairHypDiffHydro : public PairHypDiff {
 public:
  PairHypDiffHydro(class LAMMPS *);
  ~PairHypDiffHydro() override;
  void settings(int, char **) override;
  void init_style() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void init_list(int, class NeighList *) override;
  double memory_usage() override;

  double gamma = 5.0 / 3.0;
  double av_alpha = 1.0, av_beta = 2.0;
  bool balsara = true;
  bool recon = false;
  double courant = 0.4;
  // smallest pair Courant step of the last force evaluation (this rank; inf if none)
  double dt_courant_local = std::numeric_limits<double>::infinity();
  double *dudt_hydro = nullptr;    // du/dt of the last force evaluation (local atoms)

 protected:
  void force_pass(int, int) override;
  void add_neighbor_requests() override;
  const char *extra_keywords() const override
  {
    return ", gamma, av_alpha, av_beta, balsara, recon, courant";
  }

 private:
  static constexpr int HALF_LIST_ID = 1;
  class NeighList *half_list = nullptr;    // the force pass's list; the engine's full list is 'list'
  int hmax = 0;
  double **vstate = nullptr;    // velocity used by the force pass (local + ghost)
  double *ustate = nullptr;     // u used by the force pass (local + ghost)
  double **vgrad = nullptr;     // M_i (9, row-major dv_a/dx_b) and Balsara f_i (local + ghost)
  std::vector<double> pres, csnd;    // P and c_s of local + ghost atoms
  std::vector<int> pair_j;           // the interacting neighbours of one atom (force pass)
  int hydro_stage = 0;          // 0: engine stages; 1: state; 2: gradients
  void grow_hydro();
};

}    // namespace LAMMPS_NS

#endif
#endif
