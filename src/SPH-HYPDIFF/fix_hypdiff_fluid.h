/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: fix hypdiff/fluid declares the SPH fluid and owns its per-atom state.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(hypdiff/fluid,FixHypDiffFluid);
// clang-format on
#else

#ifndef LMP_FIX_HYPDIFF_FLUID_H
#define LMP_FIX_HYPDIFF_FLUID_H

#include "fix.h"

namespace LAMMPS_NS {

class FixHypDiffFluid : public Fix {
 public:
  FixHypDiffFluid(class LAMMPS *, int, char **);
  ~FixHypDiffFluid() override;
  int setmask() override;
  void post_constructor() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void end_of_step() override;
  void pre_exchange() override;
  double compute_scalar() override;
  double compute_vector(int) override;

  // Per-atom fields live in custom properties (d_u, d_rho, d_h) owned by an internal
  // fix property/atom, so that set, dump custom, variables, read_data/write_data, migration,
  // ghosts and restart files all see them. Pointers move when atoms grow: use these accessors.
  double *u() const;
  double *rho() const;
  double *h() const;
  int index_u = -1, index_rho = -1, index_h = -1;

  bool static_particles = false;    // positions never change: geometry is recomputed only when
                                    // the neighbour list is rebuilt (run setup)
  // integrate yes: KDK leapfrog of x, v, u for the atoms of the fix group (the others are
  // frozen: they interact but neither move nor heat), with the predicted v, u of the force
  // pass in d2_vpred, d_upred (fix property/atom <ID>_KDK, created only then)
  bool integrating() const { return integrate; }
  double **vpred() const;
  double *upred() const;
  // integrate yes, dt auto: set the step from the current limits (collective); other styles
  // that add a limit call it from their setup
  void refresh_timestep()
  {
    if (integrate && dt_auto) reset_timestep(step_limit());
  }
  bool auto_timestep() const { return integrate && dt_auto; }

 private:
  bool integrate = false;
  bool dt_auto = true;         // integrate yes: step from the Courant and force limits (and diffusion)
  double courant_force = 0.25; // dt <= courant_force sqrt(h m / |f|)
  double dt_last = 0.0;        // the limit found at the last evaluation
  bool warned_dt = false;
  bool warned_grow = false;
  int index_vpred = -1, index_upred = -1, index_vlast = -1, index_ulast = -1;
  char *id_kdk = nullptr;
  double step_limit();         // collective
  void reset_timestep(double dt);
  char *id_state = nullptr;    // ID of the internal fix property/atom
  bool owns_state = false;     // false when the user defined it (before read_data)
  void check_masses();
};

}    // namespace LAMMPS_NS

#endif
#endif
