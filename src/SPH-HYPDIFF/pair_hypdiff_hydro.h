/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: pair_style hypdiff/hydro, GDSPH / LESPH hydrodynamics (hypdiff_hydro.h) on the
   hypdiff engine: ideal gas, Monaghan viscosity with the Balsara switch, a constant coefficient
   or Gasoline2's time-dependent shock detector (av_switch), optionally with the
   velocities reconstructed to the pair midpoint (CRKSPH van Leer limiter); with mhd yes, ideal
   SPMHD (hypdiff_mhd.h): Maxwell stress, induction, constrained divergence cleaning, artificial
   resistivity. See doc/pair_hypdiff_hydro.rst.

   Per force evaluation, after the engine's density and geometry passes:
     1. prepare: ghosts of the predicted state (v, u; B, psi/c_h with MHD) of fix hypdiff/fluid;
     2. gradients: one engine pass over the declared fields (v; B with MHD) -> M_v (Balsara,
        reconstruction, div v), M_B (div B, reconstruction); ghosts of what the pair loop needs;
     3. the pair loop over r < max(H_i, H_j), each pair once from a half list (the ghosts' rates
        reverse-communicated), one template instance per variant (LESPH, recon, MHD), so that a
        scene without MHD runs a loop with no MHD code in it.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(hypdiff/hydro,PairHypDiffHydro);
// clang-format on
#else

#ifndef LMP_PAIR_HYPDIFF_HYDRO_H
#define LMP_PAIR_HYPDIFF_HYDRO_H

#include "hypdiff_diffusion_module.h"
#include "hypdiff_module.h"
#include "hypdiff_physics.h"
#include "hypdiff_viscosity_ns.h"
#include "pair_hypdiff.h"

#include <algorithm>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace LAMMPS_NS {

class PairHypDiffHydro : public PairHypDiff, public HypDiff::FluidPhysics {
 public:
  PairHypDiffHydro(class LAMMPS *);
  ~PairHypDiffHydro() override;
  void settings(int, char **) override;
  void init_style() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // ---- HypDiff::FluidPhysics: what fix hypdiff/fluid integrates ----
  const double *field_rate(const std::string &name) const override;
  double step_limit_local() const override { return std::min(dt_courant_local, dt_decay_local); }
  double gas_gamma() const override { return gamma; }

  double gamma = 5.0 / 3.0;
  double av_alpha = 1.0, av_beta = 2.0;
  // the viscosity's switch: Balsara's factor, none (constant av_alpha, av_beta), or Gasoline2's
  // shock detector (a per-particle alpha d_alpha in [0, av_alpha_max] multiplying av_alpha and
  // av_beta, evolved from the shock indicator of the last force evaluation d_shock)
  enum class AVSwitch { BALSARA, NONE, GASOLINE2 };
  AVSwitch av_switch = AVSwitch::BALSARA;
  bool balsara = true;             // av_switch balsara
  double av_alpha_max = 2.0;       // gasoline2: the largest per-particle alpha
  double av_decay = 0.1;           // gasoline2: decay on tau = h/(av_decay v_sig)
  double av_soft = 0.05;           // gasoline2: n = grad P/(|grad P| + av_soft P/h) (no direction in noise)
  bool recon = true;    // the default of every style with recon (issue 23 §4)
  double courant = 0.4;
  // ---- mhd yes (hypdiff_mhd.h); mu_0 = 1 ----
  bool mhd = false;
  bool clean = true;              // constrained hyperbolic/parabolic divergence cleaning
  double clean_sigma = 1.0;       // damping: tau_c = h / (sigma c_h)  (Tricco & Price 2012: 0.8-1.2 in 3D)
  double resist_alpha = 1.0;      // artificial resistivity alpha_B (Price et al. 2018)
  enum class ResistSpeed { CROSS, FAST };
  ResistSpeed resist_speed = ResistSpeed::CROSS;    // v_sig,B = |v_ij x rhat| or the mean fast speed
  bool tensile = true;            // Borve correction with the beta factor
  // mhd_energy exact: the energy sum m (v^2/2 + u + B^2/(2 rho)) with the kernel-sum rho is
  // conserved by the pair terms (but for the Borve correction): the induction and the magnetic
  // pressure work follow the GDSPH density rate rho sum_j V_j v_ij.gbar_ij, the magnetic energy
  // the kernel-sum density's own rate; their difference B^2/(2 rho^2) (drho/dt - drho^G/dt) goes
  // to u (issue 21). mhd_energy gdsph: without that term (as before)
  bool mhd_energy_exact = true;
  // ---- the scene's module of the pair loop (hypdiff_module.h); none unless declared ----
  // nu > 0: physical shear viscosity with a constant kinematic viscosity (hypdiff_viscosity_ns.h)
  HypDiff::ShearViscosity shear_viscosity;
  // a diffusion channel of u run in this loop (fix hypdiff/diffusion pairs fused attaches itself
  // in its init; hypdiff_diffusion_module.h): its module's inputs are the fix's
  HypDiff::DiffusionChannel diffusion_module;
  HypDiff::FusedChannel *channel = nullptr;
  bool attach_channel(HypDiff::FusedChannel *c, std::string &why) override;
  void detach_channel(HypDiff::FusedChannel *c) override;
  enum class Module { NONE, SHEAR_VISCOSITY, DIFFUSION, VISCOSITY_AND_DIFFUSION };
  using ViscousChannel = HypDiff::ModulePack<HypDiff::ShearViscosity, HypDiff::DiffusionChannel>;
  Module module = Module::NONE;
  double dt_module_local = std::numeric_limits<double>::infinity();    // its step limit (this rank)

  // smallest pair Courant step of the last force evaluation (this rank; inf if none)
  double dt_courant_local = std::numeric_limits<double>::infinity();
  // smallest step of the explicit decay rates (mhd yes: the cleaning damping sigma c_h/h and the
  // artificial resistivity, hypdiff_mhd.h explicit_decay_dt; this rank; inf if none)
  double dt_decay_local = std::numeric_limits<double>::infinity();
  double dt_clean_local = std::numeric_limits<double>::infinity();     // its cleaning part
  double dt_resist_local = std::numeric_limits<double>::infinity();    // its resistivity part
  double *dudt_hydro = nullptr;    // du/dt of the last force evaluation (local atoms)
  double **dBdt = nullptr;         // dB/dt (mhd yes; local atoms)
  double *dpsidt = nullptr;        // d(psi/c_h)/dt (mhd yes, clean yes; local atoms)
  double *divb = nullptr;          // (div B)_i difference form (mhd yes; local atoms)
  void *extract(const char *, int &) override;
  bool provides_shared_pairs() const override { return true; }

 protected:
  void force_pass(int, int) override;

 private:
  // the force pass visits each pair once, from the engine's full list (interacting_pairs)
  int hmax = 0;
  double **vstate = nullptr;    // velocity used by the force pass (local + ghost)
  double *ustate = nullptr;     // u used by the force pass (local + ghost)
  double **vgrad = nullptr;     // M_v (9, row-major dv_a/dx_b) and Balsara f_i (local + ghost)
  double **bstate = nullptr;    // B used by the force pass (mhd; local + ghost)
  double *psistate = nullptr;   // psi/c_h used by the force pass (mhd, clean; local + ghost)
  double **bgrad = nullptr;     // M_B (9, row-major dB_a/dx_b) (mhd; local + ghost with recon)
  std::vector<double> pres, csnd;    // P and c_s (c_fast with MHD) of local + ghost atoms
  std::vector<double> inv_support;    // 1/H = 0.5/h of local + ghost atoms (the pair loop's kernel slopes)
  std::vector<double> vol, inv_rho, fbeta;    // MHD: m/rho, 1/rho, Borve f(beta) of local + ghost atoms
  std::vector<double> resist_rate;   // MHD, resist_alpha > 0: lambda_i = sum_j V_j rate_ij (local + ghost)
  std::vector<double> rho_rate;      // MHD, mhd_energy exact: d rho/dt of the kernel sum (local atoms)
  double kernel_density_rate(int i) const;
  std::vector<int> pair_j;           // the interacting neighbours of one atom (force pass)
  int field_B = -1, field_psi = -1;  // registry entries of fix hypdiff/fluid (mhd yes)
  int field_alpha = -1, field_shock = -1;    // registry entries (av_switch gasoline2)
  std::vector<double> pgrad;         // gasoline2: grad P of local atoms (3 per atom)
  std::vector<double> shock_ratio;   // gasoline2: D/S of local + ghost atoms (the limiter's mean)
  void gasoline2_alpha_pass(const double *h);
  enum HydroStage { STAGE_ENGINE, STAGE_STATE, STAGE_GRADIENTS, STAGE_SHOCK };
  HydroStage hydro_stage = STAGE_ENGINE;
  int comm_state_size() const { return mhd ? (clean ? 8 : 7) : 4; }
  int comm_gradient_size() const { return (mhd && recon) ? 19 : 10; }
  void grow_hydro();
  void prepare_state();
  void gradient_pass();
  // SPH operators with a module's request for C_i (a channel's linear-exact reconstruction):
  // C_i^-1 = grad x from the gradient pass, no geometry traversal of its own
  bool folds_correction() const override { return gradient == Gradient::SPH && !needs_ghost_cmat(); }
  std::vector<double> xmoment;    // grad x of local atoms (9 per atom, row-major): C_i^-1
  template <bool LESPH, bool RECON, bool MHD, class X> void pair_loop();
  // the loop instance of this scene (LESPH, recon, MHD, module), chosen once in init_style
  using PairLoop = void (PairHypDiffHydro::*)();
  PairLoop pair_loop_fn = nullptr;
  template <bool LESPH, bool RECON, bool MHD> PairLoop select_module() const;
  template <class X> X module_instance() const
  {
    if constexpr (std::is_same_v<X, HypDiff::ShearViscosity>) return shear_viscosity;
    else if constexpr (std::is_same_v<X, HypDiff::DiffusionChannel>) return diffusion_module;
    else if constexpr (std::is_same_v<X, ViscousChannel>) return ViscousChannel{shear_viscosity, diffusion_module};
    else return X{};
  }
  int module_nacc() const
  {
    return module == Module::SHEAR_VISCOSITY ? HypDiff::ShearViscosity::NACC
        : module == Module::DIFFUSION        ? HypDiff::DiffusionChannel::NACC
        : module == Module::VISCOSITY_AND_DIFFUSION ? ViscousChannel::NACC
                                             : 0;
  }
  void select_loop();    // pair_loop_fn for this scene's variant and module
  std::vector<double> module_acc;    // the module's per-atom sums (NACC per atom, local + ghost)
  template <class X> void module_step_limit(const double *h);
  // the per-atom inputs before the pair loop; the rates, signal speeds and step limits after it;
  // after a failure, each pair term on its own to name the atom and the quantity that overflow
  void check_inputs();
  void check_overflow();
  void warn_decay_limits();
  enum { RATE_FORCE, RATE_U, RATE_B, RATE_PSI };
  enum { TERM_GRADIENT, TERM_PRESSURE, TERM_VISCOSITY, TERM_STRESS, TERM_INDUCTION, TERM_TENSILE, TERM_CLEANING,
         TERM_RESISTIVITY };
  void diagnose(tagint target, int target_q);
  template <bool LESPH, bool RECON, bool MHD> void diagnose_pairs(tagint target, int target_q);
  bool visc_quadratic = false;    // diagnosis: the viscosity found is dominated by beta mu^2
  std::string describe_speed(int a) const;
  double visc_max = 0.0;    // largest viscous Pi_ij of the last pair loop (this rank)
  tagint bad_decay_atom = 0;    // first atom whose explicit decay rate overflows (this rank)
  std::string bad_decay_text;
};

}    // namespace LAMMPS_NS

#endif
#endif
