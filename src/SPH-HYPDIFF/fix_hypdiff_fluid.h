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

#include <string>
#include <vector>

namespace HypDiff {
class FluidPhysics;
}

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

  // ---- the registry of evolved per-atom fields (hypdiff_physics.h) ----
  // A physics style declares each field it evolves when it is defined (before read_data, set or
  // a restart's values are needed): d_<name> (ncomp 1) or d2_<name> (ncomp columns), created in
  // a fix property/atom <fix-ID>_<name> unless a user defined it already (then it is reused:
  // a data file can carry it), and, with integrate yes, its predicted and last values
  // d(2)_<name>pred, d(2)_<name>last in fix property/atom <fix-ID>_KDK_<name>. The KDK, the
  // continuation of runs and restarts, and migration then work on every declared field alike.
  // u is always the first entry (its copies live in <fix-ID>_KDK with the velocity's).
  // Returns the field's position in the registry.
  int declare_field(const std::string &name, int ncomp);
  int field_index(const std::string &name) const;    // -1 if not declared
  double *field_values(int k) const;    // flat, ncomp per atom (local + ghost)
  double *field_predicted(int k) const;
  double *field_last(int k) const;
  int field_ncomp(int k) const { return fields[k].ncomp; }
  // the OR of the group bits that hold the field NAME (hold NAME group-ID), 0 if none, the groups
  // found by name (error if one was deleted): a physics style that changes the field itself (fix
  // hypdiff/diffusion on u) leaves these atoms alone too
  int held_groupbits(const std::string &name) const;
  // the adiabatic index of the gas (from the physics style that defines it), 0 if none
  double gas_gamma() const;
  // Re-resolves the custom indices of d_u d_rho d_h, of the KDK copies and of every declared
  // field. A user may have deleted an internal fix property/atom (unfix) since they were found:
  // that is an error naming the deleted fix, never a stale index. The fluid's init and the
  // engine's init_style (which runs first) call it; so do the computes before reading the state.
  void resolve_state();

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
  struct EvolvedField {
    std::string name;
    int ncomp = 1;
    int index = -1, index_pred = -1, index_last = -1;    // atom custom indices
    std::string fix_value, fix_kdk;    // internal property/atom fixes ("" where not ours)
  };
  std::vector<EvolvedField> fields;
  // hold NAME group-ID: the field keeps its value on that group's atoms (they still move);
  // field and group names as given, resolved by name to per-field group bits at every init
  std::vector<std::pair<std::string, std::string>> holds;
  std::vector<int> hold_bits;    // per field: OR of the groupbits that hold it
  std::vector<HypDiff::FluidPhysics *> physics;    // found at init: the pair and fixes
  std::vector<const double *> rates;               // per field, from the physics (nullptr: none)
  void collect_physics();
  void gather_rates();
  double *flat(int index, int ncomp) const;
  char *id_state = nullptr;    // ID of the internal fix property/atom
  bool owns_state = false;     // false when the user defined it (before read_data)
  void check_masses();
};

}    // namespace LAMMPS_NS

#endif
#endif
