/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: fix hypdiff/diffusion, one hyperbolic (or parabolic) diffusion channel of a
   per-atom scalar, aligned with a per-atom field, a fixed direction, or isotropic
   (physics.md Eqs 3, 6-16; see doc/fix_hypdiff_diffusion.rst).

   One step n -> n+1 (KDK, physics.md §3), G = rho D.grad u:
     initial_integrate : F^{n+1/2} = kick(F^n, G^n, dt/2)                       (local)
     post_force        : ghosts of F^{n+1/2}, grad u^n, v^n;  pass B (Eqs 6, 11):
                         u^{n+1} = u^n + dt du/dt;  ghosts of u^{n+1};
                         pass A (Eq 8): G^{n+1}, grad u^{n+1} (Eqs 13-14), v^{n+1} (Eq 12)
     final_integrate   : F^{n+1} = kick(F^{n+1/2}, G^{n+1}, dt/2)               (local)
   The flux lives in a custom per-atom array d2_flux_<field> (3 columns, owned by an internal
   fix property/atom <fix-ID>_FLUX) so that it migrates, dumps, and survives restart; G, grad u
   and v are recomputed from u at setup and after every re-neighbouring.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(hypdiff/diffusion,FixHypDiffDiffusion);
// clang-format on
#else

#ifndef LMP_FIX_HYPDIFF_DIFFUSION_H
#define LMP_FIX_HYPDIFF_DIFFUSION_H

#include "fix.h"
#include "hypdiff_diffusion.h"
#include "hypdiff_diffusion_module.h"
#include "hypdiff_physics.h"

#include <limits>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixHypDiffDiffusion : public Fix, public HypDiff::FluidPhysics, public HypDiff::FusedChannel {
 public:
  FixHypDiffDiffusion(class LAMMPS *, int, char **);
  ~FixHypDiffDiffusion() override;
  int setmask() override;
  void post_constructor() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;
  void write_restart(FILE *) override;    // pairs fused: the step of the predicted flux
  void restart(char *) override;
  // HypDiff::FusedChannel (pairs fused): the channel as a module of the hydro's pair loop
  double *fused_gradient_target() override;
  void fused_prepare(HypDiff::DiffusionChannel &module, const double *u_state, bool corrected) override;
  void fused_finish(const double *acc, int stride) override;
  HypDiff::JumpCount fused_count;    // the fused module's clamp statistics of one evaluation
  bool fused() const { return pair_store == PairStore::FUSED; }

  // largest stable step of this channel (global), as set at the last pass A (inf before)
  double dt_limit() const;
  // HypDiff::FluidPhysics: the channel's step limit enters fix hypdiff/fluid's step (dt auto)
  double step_limit_local() const override { return dt_limit_local * sts_factor(); }
  bool dtreset = false;
  // the parsed logical keywords recon and diss_aligned (tests: one parse in every style)
  bool recon_on() const { return recon; }
  bool diss_aligned_on() const { return diss_aligned; }

  enum class Mode { HYPERBOLIC, PARABOLIC };
  enum class Align { FIELD, FIXED, ISOTROPIC };

 private:
  class FixHypDiffFluid *fluid = nullptr;
  class PairHypDiff *pair = nullptr;

  // ---- settings ----
  std::string field_name = "u";    // diffused quantity d_<field_name>
  std::string bfield_name;         // align field: d2_<bfield_name>, 3 columns
  Mode mode = Mode::HYPERBOLIC;
  Align align = Align::FIELD;
  HypDiff::Vec3 fixed_dir = HypDiff::Vec3::UnitX();
  HypDiff::ZeroFieldRule zero_rule = HypDiff::ZeroFieldRule::NONE;
  double bmin = 0.0;
  struct Param {    // a constant or an atom-style variable
    double value = 0.0;
    std::string var;
    int ivar = -1;
    bool given = false;
    bool sound = false;    // speed sound f: v_i = f c_s,i of the gas (value = f)
  };
  Param kpar_p, kperp_p, tau_p, speed_p;
  int every = 1;                   // re-evaluation interval of variable parameters
  bool recon = true;
  bool recon_lesph = true;         // reconstruction gradient C_i-corrected (else plain SPH)
  HypDiff::PairTensorRule pair_tensor = HypDiff::PairTensorRule::HARMONIC;    // Eq. 8 tensor
  bool volume_j = true;            // Eq. 8 volume m_j/rho_j, else m_j/rho_i
  bool divergence_sum = true;      // Eq. 6 (F_i + F_j).gbar (paper), else the conjugate form
  bool harmonic_density = true;    // Eq. 6 with the pair's harmonic density, else rho_i rho_j
  bool diss_kernel = true;         // Eq. 11 geometry from the plain kernel gradient average
                                   // (always dissipative), else from the pair gradient gbar
  double alpha = -1.0;             // < 0: default (1 with recon, 0.5 without, 0 parabolic)
  double beta = 1.0;
  HypDiff::SpeedRule speed_rule = HypDiff::SpeedRule::KAPPA;    // vdiss kappa (issue 21 §1)
  bool diss_aligned = false;       // Eq. 12 with the pair-direction diffusivity r.D.r (keyword diss_aligned)
  bool diss_extrema = false;       // Eq. 11 only where the pair's slopes disagree (diss_select extrema)
  double gamma = 5.0 / 3.0;
  bool gamma_given = false;
  double epsilon = 0.01;
  double courant = 0.3, courant_parabolic = 0.4;
  // sts rkl2 (mode parabolic): RKL2 super-time-stepping, up to sts_max stages per step; the
  // step limit is the explicit one times (s^2 + s - 2)/4 at s = sts_max
  bool sts_rkl2 = false;
  int sts_max = 40;
  int sts_stages_last = 1;    // stages of the last step (1: forward Euler)
  double sts_factor() const { return sts_rkl2 ? HypDiff::rkl2_max_ratio(sts_max) : 1.0; }
  std::vector<double> sts_y0, sts_l0, sts_ym1, sts_ym2;    // RKL2 stage values (local atoms)
  void rkl2_step();
  void evaluate_rate(bool refresh_field);

  // ---- per-atom state ----
  char *id_flux = nullptr;
  bool owns_flux = false;
  int index_field = -1, index_flux = -1, index_bfield = -1;
  int nmax = 0;
  double **grad_u = nullptr;    // reconstruction gradient (local + ghost)
  double **gflux = nullptr;     // G_i = (rho D.grad u)_i (local)
  double **dten = nullptr;      // b (3), kpar, kperp of D_i (local + ghost)
  // D_i as stored in dten (local or ghost atom i)
  HypDiff::DiffusionTensor tensor_at(int i) const
  {
    HypDiff::DiffusionTensor D;
    D.b = HypDiff::Vec3(dten[i][0], dten[i][1], dten[i][2]), D.kpar = dten[i][3], D.kperp = dten[i][4];
    return D;
  }
  double *vdiss = nullptr;      // Eq. 12 speed (local + ghost)
  double *kpar = nullptr, *kperp = nullptr, *tau = nullptr;    // parameters (local + ghost)
  double *dudt = nullptr;       // scratch (local)

  // ---- pair list: pairs with r < max(H_i, H_j), both in the group, each pair once ----
  // A half list: the pairs of local i with every ghost j and with the local j > i. A pass adds a
  // pair's term to i and, when j is local, its mirror (antisymmetric fluxes: the negative, so
  // that the sums conserve to round-off) to j; a pair with a ghost j is also on j's owning rank
  // (or, on one rank, as the pair of j with the image of i), which adds it to j there: no reverse
  // communication. Half the pair evaluations and half the records of a full list.
  // Two layouts (keyword pairs), the same numbers to the bit:
  //  full: one record per pair with its derived geometry (128 bytes: r_ij, the two kernel slopes,
  //    the Eq. 8 gradients of both sides, the Eq. 6 gradient, the Eq. 11 factor); read
  //    sequentially, the fastest for static runs, where the list is built once;
  //  compact: j and the two kernel slopes W'(r, h_i)/r, W'(r, h_j)/r (20 bytes); the passes
  //    recompute the rest from the positions and C_i, C_j by the same expressions (slower per
  //    static step; as fast as full where the list is rebuilt every step).
  struct PairRecord {
    int j;
    double rij[3];
    double w_i, w_j;    // W'(r, h_i)/r, W'(r, h_j)/r: plain grad_i W(h_i) = w_i r_ij
    double gf_i[3];     // Eq. 8 gradient of side i: C_i grad_i W(h_i) (LESPH) or grad_i W(h_i)
    double gf_j[3];     // the same of side j: C_j grad_j W(h_j), grad_j = -grad_i
    double gbar[3];     // Eq. 6 gradient (side i), antisymmetric in i <-> j
    double geom;        // Eq. 11 geometric factor (symmetric)
  };
  // the pair geometry, one expression each for both layouts (so they agree to the bit)
  HypDiff::Vec3 eq8_gradient(double wri, const double *Ci, const HypDiff::Vec3 &rij) const
  {    // Eq. 8: C_i grad_i W(h_i)
    return HypDiff::pair_gradient(lesph, wri, Ci, 0.0, Ci, rij);
  }
  HypDiff::Vec3 eq6_gradient(double wri, const double *Ci, double wrj, const double *Cj,
                             const HypDiff::Vec3 &rij) const
  {    // Eq. 6: the package's pair gradient (hydro and MHD use the same), antisymmetric
    return HypDiff::pair_gradient(lesph, 0.5 * wri, Ci, 0.5 * wrj, Cj, rij);
  }
  // Eq. 11 with the LESPH gbar is anti-diffusive for a pair where r_ij.gbar > 0, which strongly
  // distorted sets produce (random positions, density jumps: tools/stability); the plain kernel
  // average (diss_gradient kernel, the default) keeps every pair dissipative
  double eq11_geometry(const HypDiff::Vec3 &rij, double wri, double wrj, const HypDiff::Vec3 &gbar,
                       double hbar) const
  {
    return HypDiff::eq11_geometry(diss_kernel, rij, wri, wrj, gbar, hbar, epsilon);
  }
  //  shared: the pairs the force pass of pair_style hypdiff/hydro visits (its half list, newton
  //    on: side j of a pair with a ghost j goes to the ghost and is reverse-communicated), j and
  //    the two slopes as compact, recorded by the hydro as it goes: no list of the fix's own
  //    and no neighbour search; auto's choice where the hydro moves the particles.
  //  fused: the channel is a module of the hydro's pair loop (hypdiff_diffusion_module.h): one
  //    traversal per step, u integrated by fix hypdiff/fluid with the hydro's du/dt (a scheme of
  //    its own: the flux of the predicted state, see doc/fix_hypdiff_diffusion.rst)
  enum class PairStore { AUTO, FULL, COMPACT, SHARED, FUSED };
  PairStore pair_store = PairStore::AUTO;
  bool full_pairs = true;          // the layout of the current list (AUTO: full if static)
  bool shared_list = false;        // the current list is the pair style's (pairs shared)
  bool want_shared_pairs() const;
  void release_pair_list();        // frees the fix's own list (rebuilt at the next setup)  // the choice of pairs auto/shared for this pair style and fluid
  // the current list, whichever holds it: [list_first[i], + list_num[i]) in list_j / list_w
  const int *list_first = nullptr, *list_num = nullptr, *list_j = nullptr;
  const double *list_w = nullptr;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  int reverse_fields = 0;          // reverse comm: bit 1 grad u sums, bit 2 G, bit 4 du/dt
  int held_bits = 0;               // atoms whose field the fluid holds (its hold keyword): du/dt = 0
  std::vector<PairRecord> pairs;   // full
  std::vector<int> pair_j;         // compact
  std::vector<double> pair_w;      // compact: 2 per pair, W'(r, h_i)/r, W'(r, h_j)/r
  std::vector<int> cand_j;        // scratch: the interacting neighbours of one atom
  std::vector<int> pair_first, pair_num;
  std::vector<double> pmass;      // masses of local + ghost atoms, with the pair list
  std::vector<double> inv_rho_;   // 1/rho of local + ghost atoms, with the pair list
  void refresh_atom_data();       // pmass and inv_rho_ (and the list's stamps)
  bigint pairs_geometry = -1;     // pair->geometry_evaluations the list was built from
  bigint pairs_step = -1;
  bool lesph = true;

  // ---- diagnostics ----
  double dt_limit_local = std::numeric_limits<double>::infinity();
  double clamp_zeroed = 0.0, clamp_capped = 0.0, clamp_active = 0.0;
  bigint steps_done = 0;

  enum CommStage { COMM_PASS_B, COMM_FIELD, COMM_PARAMS, COMM_BFIELD, COMM_FUSED };
  // pairs fused: the predicted flux F~ = kick(F^{n+1/2}, G^n, dt/2) of the next force evaluation,
  // in d2_fpred_<field> (internal fix property/atom <fix-ID>_FPRED: it migrates with the atoms)
  char *id_fpred = nullptr;
  bool owns_fpred = false;
  int index_fpred = -1;
  bigint fused_step = -1;    // timestep of the last force evaluation that ran the channel
  double **fpred() const;
  std::vector<double> fused_rec;    // the module's per-atom records (HypDiff::ChannelRecord)
  HypDiff::ChannelPairRules pair_rules() const;
  // vdiss, the step limit (dt_limit_local) of local atoms from the parameters, h and u for c_s
  void particle_limits(const double *ugas);
  void reverse_sums(int fields);   // adds the ghosts' pair sums to their owners (pairs shared)
  CommStage comm_stage = COMM_PASS_B;

  void parse_param(Param &p, const char *arg, const char *keyword);
  void grow_arrays();
  void evaluate_parameters(bool send = true);    // send: ghosts of varying parameters
  // parameters that change during a run: atom-style variables, or speed sound (u changes)
  bool varying_parameters() const
  {
    return kpar_p.ivar >= 0 || kperp_p.ivar >= 0 || tau_p.ivar >= 0 || speed_p.ivar >= 0 || speed_p.sound;
  }
  void build_tensors(bool locals_only = false);    // locals_only: pairs fused (ghosts by its comm)
  void build_pair_list();
  void ensure_pair_list();
  void pass_a(bool with_flux_target, bool with_grad = true);
  void pass_b();
  template <bool FULL> void pass_a_sums_for(bool grad, bool flux);
  template <bool FULL, bool GRAD, bool FLUX> void pass_a_sums();
  template <bool FULL> void pass_b_pairs();
  void kick(double dt_kick);
  double *field() const;
  double **flux() const;
  double effective_alpha() const;
  // grad u (Eqs 13-14) is needed only when the Eq. 11 jumps are reconstructed
  bool reconstructs() const { return recon && effective_alpha() > 0.0; }
};

}    // namespace LAMMPS_NS

#endif
#endif
