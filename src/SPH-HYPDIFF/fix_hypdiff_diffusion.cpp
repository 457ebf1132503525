/* ----------------------------------------------------------------------
   SPH-HYPDIFF: fix hypdiff/diffusion (see the header and doc/fix_hypdiff_diffusion.rst).
------------------------------------------------------------------------- */

#include "fix_hypdiff_diffusion.h"

#include "hypdiff_keywords.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_hypdiff_fluid.h"
#include "force.h"
#include "group.h"
#include "hypdiff_limiter.h"
#include "hypdiff_lmp_util.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "output.h"
#include "pair_hypdiff.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace HypDiff;

/* ---------------------------------------------------------------------- */

FixHypDiffDiffusion::FixHypDiffDiffusion(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 9;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  comm_forward = 13;    // pairs fused: F~, grad u~, vdiss, D, tau
  comm_reverse = 7;
  bfield_name = "B";

  using namespace HypDiffKeywords;
  Parser p(lmp, "fix hypdiff/diffusion", narg, arg, 3);
  while (p.more()) {
    const char *kw = p.key();
    if (p.is("field")) {
      const char *given = p.value(1);
      field_name = p.field("d_");
      // the engine's own fields (recomputed from the positions every step) and the fluid's KDK
      // copies of u cannot be diffused
      for (const char *own : {"rho", "h", "upred", "ulast"})
        if (field_name == own)
          error->all(FLERR, "fix hypdiff/diffusion field {}: d_{} is {}, not a diffusible field (diffuse "
                     "u or a field of your own: fix property/atom d_NAME ghost yes)", given, own,
                     field_name == "rho" ? "the density computed by pair hypdiff"
                     : field_name == "h" ? "the smoothing length computed by pair hypdiff"
                                         : "a copy of u kept by fix hypdiff/fluid's integrator");
    } else if (p.is("kappa_par")) {
      parse_param(kpar_p, p.value(1), kw);
      p.skip(1);
    } else if (p.is("kappa_perp")) {
      parse_param(kperp_p, p.value(1), kw);
      p.skip(1);
    } else if (p.is("tau")) {
      parse_param(tau_p, p.value(1), kw);
      p.skip(1);
    } else if (p.is("speed")) {
      if (strcmp(p.value(1), "sound") == 0) {
        // the signal speed of the gas (Owens' ChaNGa choice, physics.md §4.3b): v_i = f c_s,i,
        // tau_i = kappa_i / v_i^2, so the diffusion never shortens the hydro's Courant step
        speed_p.given = speed_p.sound = true;
        speed_p.value = utils::numeric(FLERR, p.value(2), false, lmp);
        p.check("speed sound", p.value(2), speed_p.value, above(0.0));
        p.skip(2);
      } else {
        parse_param(speed_p, p.value(1), kw);
        p.skip(1);
      }
    } else if (p.is("mode")) {
      mode = p.choice() == 0 ? Mode::HYPERBOLIC : Mode::PARABOLIC;
    } else if (p.is("align")) {
      if (strcmp(p.value(1), "field") == 0) {
        align = Align::FIELD;
        bfield_name = HypDiffKeywords::field_name(p.value(2), "d2_");
        p.skip(2);
      } else if (strcmp(p.value(1), "fixed") == 0) {
        align = Align::FIXED;
        for (int d = 0; d < 3; ++d) fixed_dir(d) = utils::numeric(FLERR, p.value(2 + d), false, lmp);
        if (!(fixed_dir.norm() > 0.0))
          error->all(FLERR, "fix hypdiff/diffusion align fixed: the direction must be non-zero");
        fixed_dir.normalize();
        p.skip(4);
      } else {
        p.choice();    // isotropic, or the error naming the allowed values
        align = Align::ISOTROPIC;
      }
    } else if (p.is("bzero")) {
      zero_rule = p.choice() == 0 ? ZeroFieldRule::NONE : ZeroFieldRule::ISOTROPIC;
    } else if (p.is("bmin")) {
      bmin = p.number(at_least(0.0));
    } else if (p.is("every")) {
      every = p.integer(1, std::numeric_limits<int>::max());
    } else if (p.is("recon")) {
      recon = p.logical();
    } else if (p.is("recon_gradient")) {
      recon_lesph = p.choice() == 1;
    } else if (p.is("dtensor")) {
      const int c = p.choice();
      pair_tensor = c == 0 ? PairTensorRule::HARMONIC : (c == 1 ? PairTensorRule::MEAN : PairTensorRule::OWN);
    } else if (p.is("volume")) {
      volume_j = p.choice() == 0;
    } else if (p.is("pairs")) {
      const int c = p.choice();
      pair_store = c == 0 ? PairStore::AUTO
          : c == 1        ? PairStore::FULL
          : c == 2        ? PairStore::COMPACT
          : c == 3        ? PairStore::SHARED
                          : PairStore::FUSED;
    } else if (p.is("pair_density")) {
      harmonic_density = p.choice() == 0;
    } else if (p.is("divergence")) {
      divergence_sum = p.choice() == 0;
    } else if (p.is("diss_gradient")) {
      diss_kernel = p.choice() == 0;
    } else if (p.is("diss_alpha")) {
      alpha = p.number(at_least(0.0));
    } else if (p.is("diss_beta")) {
      beta = p.number(at_least(0.0));
    } else if (p.is("vdiss")) {
      const int c = p.choice();
      speed_rule = c == 0 ? SpeedRule::MIN : (c == 1 ? SpeedRule::SOUND : (c == 2 ? SpeedRule::SIGNAL : SpeedRule::KAPPA));
    } else if (p.is("diss_select")) {
      diss_extrema = p.choice() == 1;
    } else if (p.is("diss_aligned")) {
      diss_aligned = p.logical();
    } else if (p.is("gamma")) {
      gamma = p.number(above(1.0));
      gamma_given = true;
    } else if (p.is("epsilon")) {
      epsilon = p.number(above(0.0));
    } else if (p.is("courant")) {
      courant = p.number(above(0.0));
    } else if (p.is("courant_parabolic")) {
      courant_parabolic = p.number(above(0.0));
    } else if (p.is("dtreset")) {
      dtreset = p.logical();
    } else if (p.is("sts")) {
      sts_rkl2 = p.choice() == 1;
    } else if (p.is("sts_max")) {
      sts_max = p.integer(2, 10000);
    } else
      p.unknown();
  }

  if (!kpar_p.given) error->all(FLERR, "fix hypdiff/diffusion: keyword kappa_par is required");
  if (mode == Mode::HYPERBOLIC) {
    if (tau_p.given == speed_p.given)
      error->all(FLERR, "fix hypdiff/diffusion mode hyperbolic needs exactly one of tau or speed");
  } else if (tau_p.given || speed_p.given) {
    error->all(FLERR, "fix hypdiff/diffusion mode parabolic takes no tau or speed (tau = 0)");
  }
  if (mode == Mode::PARABOLIC && speed_rule == SpeedRule::SIGNAL && alpha > 0.0)
    error->all(FLERR, "fix hypdiff/diffusion vdiss signal needs mode hyperbolic (sqrt(kappa/tau) is "
               "infinite at tau = 0); use vdiss min or sound, or diss_alpha 0");
  if (diss_extrema && !recon)
    error->all(FLERR, "fix hypdiff/diffusion diss_select extrema needs recon yes (the pair's two slopes "
               "decide where the dissipation acts)");
  if (sts_rkl2 && mode != Mode::PARABOLIC)
    error->all(FLERR, "fix hypdiff/diffusion sts rkl2 needs mode parabolic (super-time-stepping of the "
               "parabolic baseline; the hyperbolic scheme has its own step)");
  // pairs fused: the step whose predicted flux d2_fpred_<field> holds survives a restart, so that
  // a restarted run continues as the uninterrupted one
  if (pair_store == PairStore::FUSED) restart_global = 1;
  if (pair_store == PairStore::FUSED && mode != Mode::HYPERBOLIC)
    error->all(FLERR, "fix hypdiff/diffusion pairs fused needs mode hyperbolic (the fused channel's u goes "
               "through the fluid's KDK; mode parabolic, with or without sts rkl2, runs its own update: use pairs "
               "auto)");
  if (pair_store == PairStore::FUSED && field_name != "u")
    error->all(FLERR, "fix hypdiff/diffusion pairs fused needs field u (the fluid integrates u with the "
               "hydro's du/dt; d_{} is not integrated by it: use pairs auto)", field_name);
  if (align == Align::ISOTROPIC && kperp_p.given)
    error->all(FLERR, "fix hypdiff/diffusion align isotropic: kappa_perp is not used (D = kappa_par I)");
}

/* ---------------------------------------------------------------------- */

void FixHypDiffDiffusion::parse_param(Param &p, const char *arg, const char *keyword)
{
  p.given = true;
  if (utils::strmatch(arg, "^v_")) {
    p.var = arg + 2;
  } else {
    p.value = utils::numeric(FLERR, arg, false, lmp);
    const bool positive_needed = strcmp(keyword, "tau") == 0 || strcmp(keyword, "speed") == 0;
    if (positive_needed ? !(p.value > 0.0) : !(p.value >= 0.0))
      error->all(FLERR, "fix hypdiff/diffusion {} must be {} (got {})", keyword,
                 positive_needed ? "> 0" : ">= 0", p.value);
  }
}

/* ---------------------------------------------------------------------- */

FixHypDiffDiffusion::~FixHypDiffDiffusion()
{
  // pairs fused: the hydro's loop must not call a deleted fix (force is gone at LAMMPS' exit)
  if (fused() && force && force->pair)
    if (auto *engine = HypDiffUtil::engine(lmp)) engine->detach_channel(this);
  if (owns_flux && id_flux && modify->get_fix_by_id(id_flux)) modify->delete_fix(id_flux);
  delete[] id_flux;
  if (owns_fpred && id_fpred && modify->get_fix_by_id(id_fpred)) modify->delete_fix(id_fpred);
  delete[] id_fpred;
  memory->destroy(grad_u);
  memory->destroy(gflux);
  memory->destroy(dten);
  memory->destroy(vdiss);
  memory->destroy(kpar);
  memory->destroy(kperp);
  memory->destroy(tau);
  memory->destroy(dudt);
}

int FixHypDiffDiffusion::setmask()
{
  // pairs fused: the hydro's force pass runs the channel (no post_force)
  int mask = INITIAL_INTEGRATE | FINAL_INTEGRATE;
  if (pair_store != PairStore::FUSED) mask |= POST_FORCE;
  if (dtreset) mask |= END_OF_STEP;
  return mask;
}

/* ----------------------------------------------------------------------
   the flux array d2_flux_<field> lives in fix property/atom <ID>_FLUX, created here unless
   re-created by a restart (same ID: LAMMPS restores its values) or defined by the user
------------------------------------------------------------------------- */

void FixHypDiffDiffusion::post_constructor()
{
  int flag, cols;
  id_flux = utils::strdup(std::string(id) + "_FLUX");
  const std::string fluxname = "flux_" + field_name;
  const int found = atom->find_custom(fluxname.c_str(), flag, cols);
  auto *existing = modify->get_fix_by_id(id_flux);
  if (existing && found >= 0 && utils::strmatch(existing->style, "^property/atom$")) {
    owns_flux = false;
  } else if (found >= 0) {
    error->all(FLERR, "fix hypdiff/diffusion: custom property d2_{} already exists (two channels "
               "diffusing the same field?)", fluxname);
  } else {
    modify->add_fix(fmt::format("{} all property/atom d2_{} 3 ghost yes", id_flux, fluxname));
    owns_flux = true;
  }
  index_flux = atom->find_custom(fluxname.c_str(), flag, cols);
  if (index_flux < 0 || flag != 1 || cols != 3)
    error->all(FLERR, "fix hypdiff/diffusion: d2_{} must be a per-atom double array with 3 columns",
               fluxname);
  if (pair_store == PairStore::FUSED) {
    id_fpred = utils::strdup(std::string(id) + "_FPRED");
    const std::string name = "fpred_" + field_name;
    if (atom->find_custom(name.c_str(), flag, cols) < 0) {
      modify->add_fix(fmt::format("{} all property/atom d2_{} 3", id_fpred, name));
      owns_fpred = true;
    }
    index_fpred = atom->find_custom(name.c_str(), flag, cols);
    if (index_fpred < 0 || flag != 1 || cols != 3)
      error->all(FLERR, "fix hypdiff/diffusion: d2_{} must be a per-atom double array with 3 columns", name);
  }
}

double **FixHypDiffDiffusion::fpred() const { return atom->darray[index_fpred]; }

double *FixHypDiffDiffusion::field() const { return atom->dvector[index_field]; }
double **FixHypDiffDiffusion::flux() const { return atom->darray[index_flux]; }

double FixHypDiffDiffusion::effective_alpha() const
{
  if (alpha >= 0.0) return alpha;
  if (mode == Mode::PARABOLIC) return 0.0;
  return recon ? 1.0 : 0.5;
}

/* ---------------------------------------------------------------------- */

void FixHypDiffDiffusion::init()
{
  auto fluids = modify->get_fix_by_style("^hypdiff/fluid$");
  if (fluids.empty()) error->all(FLERR, "fix hypdiff/diffusion requires fix hypdiff/fluid");
  fluid = dynamic_cast<FixHypDiffFluid *>(fluids[0]);
  pair = HypDiffUtil::find_engine(lmp, "fix hypdiff/diffusion");
  if (group->count(igroup) == 0)
    error->all(FLERR, "fix hypdiff/diffusion {}: group {} has no atoms", id, group->names[igroup]);
  lesph = pair->gradient == PairHypDiff::Gradient::LESPH;
  if (!diss_kernel && !lesph)
    error->all(FLERR, "fix hypdiff/diffusion diss_gradient lesph needs pair_style {} gradient lesph (the "
               "correction matrices are computed there)", force->pair_style);
  // the sound speed of Eq. 12 is the gas's: take the gamma of the style that defines the gas
  // (pair hypdiff/hydro) unless given
  // one gamma per gas (issue 23 §4): where a pair style defines the gas, its gamma is the one
  if (gamma_given && fluid->gas_gamma() > 0.0)
    error->all(FLERR, "fix hypdiff/diffusion gamma: the gas's gamma is set by pair_style {} gamma ({}); "
               "remove gamma here", force->pair_style, fluid->gas_gamma());
  if (fluid->gas_gamma() > 0.0) gamma = fluid->gas_gamma();
  // LESPH pair gradients need C_j of ghosts; an SPH run with the linear-exact reconstruction
  // gradient needs C_i computed although the operators do not use it
  if (lesph) pair->ghost_cmat_requested = true;
  if (reconstructs() && recon_lesph) pair->correction_requested = true;
  if (pair_store == PairStore::SHARED && !pair->provides_shared_pairs())
    error->all(FLERR, "fix hypdiff/diffusion {} pairs shared: pair_style {} has no force pass whose "
               "pairs the fix could share (use pairs auto, full or compact; shared needs "
               "hypdiff/hydro)", id, force->pair_style);
  if (pair_store == PairStore::SHARED && fluid->static_particles)
    error->all(FLERR, "fix hypdiff/diffusion {} pairs shared: the particles are static (fix "
               "hypdiff/fluid static yes) and the hydro's pairs are not computed; use pairs auto, "
               "full or compact", id);
  if (want_shared_pairs()) pair->share_pairs_requested = true;
  if (pair_store == PairStore::FUSED) {
    if (fluid->static_particles)
      error->all(FLERR, "fix hypdiff/diffusion {} pairs fused: the particles are static (fix hypdiff/fluid "
                 "static yes): there is no hydro pair loop to run the channel in; use pairs auto", id);
    std::string why;
    if (!pair->attach_channel(this, why))
      error->all(FLERR, "fix hypdiff/diffusion {} pairs fused: pair_style {} cannot run the channel: {}", id,
                 force->pair_style, why);
    int flag, cols;
    index_fpred = atom->find_custom(("fpred_" + field_name).c_str(), flag, cols);
    if (index_fpred < 0)
      error->all(FLERR, "fix hypdiff/diffusion {} pairs fused: its d2_fpred_{} was deleted (unfix {})", id,
                 field_name, id_fpred);
  }
  // fix hypdiff/fluid hold <field> group: a reservoir keeps its value against the diffusion too
  // (it still conducts to its neighbours, whose du/dt is unchanged)
  held_bits = fluid->held_groupbits(field_name);
  // the pair list is rebuilt in setup (the engine evaluates the geometry again there): freed now,
  // so that the old list and the engine's new support list are never held at once
  release_pair_list();

  int flag, cols;
  // the flux's fix property/atom may have been deleted (unfix) since the last run
  const std::string fluxname = "flux_" + field_name;
  index_flux = atom->find_custom(fluxname.c_str(), flag, cols);
  if (index_flux < 0 || flag != 1 || cols != 3) {
    if (!modify->get_fix_by_id(id_flux))
      error->all(FLERR, "fix hypdiff/diffusion {}: its internal fix property/atom {} (holding d2_{}) "
                 "was deleted (unfix); the flux is lost: unfix {} and define the channel again", id,
                 id_flux, fluxname, id);
    error->all(FLERR, "fix hypdiff/diffusion {}: d2_{} is missing or is not a per-atom double array "
               "with 3 columns", id, fluxname);
  }
  index_field = atom->find_custom(field_name.c_str(), flag, cols);
  if (index_field < 0 || flag != 1 || cols != 0)
    error->all(FLERR, "fix hypdiff/diffusion field: d_{} is not a per-atom double vector (define it "
               "with fix property/atom d_{} ghost yes, or use the fluid's u)", field_name, field_name);
  if (align == Align::FIELD) {
    index_bfield = atom->find_custom(bfield_name.c_str(), flag, cols);
    if (index_bfield < 0 || flag != 1 || cols != 3)
      error->all(FLERR, "fix hypdiff/diffusion align field: d2_{} is not a per-atom double array "
                 "with 3 columns (define it with fix property/atom d2_{} 3 ghost yes, or use align "
                 "fixed or align isotropic)", bfield_name, bfield_name);
  }
  auto resolve = [&](Param &p, const char *kw) {
    if (p.var.empty()) return;
    p.ivar = input->variable->find(p.var.c_str());
    if (p.ivar < 0) error->all(FLERR, "fix hypdiff/diffusion {}: variable {} does not exist", kw, p.var);
    if (!input->variable->atomstyle(p.ivar))
      error->all(FLERR, "fix hypdiff/diffusion {}: variable {} is not atom-style", kw, p.var);
  };
  resolve(kpar_p, "kappa_par");
  resolve(kperp_p, "kappa_perp");
  resolve(tau_p, "tau");
  resolve(speed_p, "speed");
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix hypdiff/diffusion does not support run_style respa");
}

/* ---------------------------------------------------------------------- */

void FixHypDiffDiffusion::grow_arrays()
{
  if (atom->nmax <= nmax) return;
  nmax = atom->nmax;
  memory->destroy(grad_u);
  memory->destroy(gflux);
  memory->destroy(dten);
  memory->destroy(vdiss);
  memory->destroy(kpar);
  memory->destroy(kperp);
  memory->destroy(tau);
  memory->destroy(dudt);
  memory->create(grad_u, nmax, 3, "hypdiff/diffusion:grad_u");
  memory->create(gflux, nmax, 3, "hypdiff/diffusion:gflux");
  memory->create(dten, nmax, 5, "hypdiff/diffusion:dten");
  memory->create(vdiss, nmax, "hypdiff/diffusion:vdiss");
  memory->create(kpar, nmax, "hypdiff/diffusion:kpar");
  memory->create(kperp, nmax, "hypdiff/diffusion:kperp");
  memory->create(tau, nmax, "hypdiff/diffusion:tau");
  memory->create(dudt, nmax, "hypdiff/diffusion:dudt");
  // a grown array invalidates the parameters of every atom
  pairs_step = -1;
}

/* ----------------------------------------------------------------------
   kappa_par, kappa_perp, tau per atom (constants or atom-style variables), checked, then
   sent to ghosts
------------------------------------------------------------------------- */

void FixHypDiffDiffusion::evaluate_parameters(bool send)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  auto fill = [&](const Param &p, double *out, double dflt) {
    if (p.ivar >= 0) {
      input->variable->compute_atom(p.ivar, 0, out, 1, 0);
    } else {
      const double v = p.given ? p.value : dflt;
      for (int i = 0; i < nall; ++i) out[i] = v;
    }
  };
  fill(kpar_p, kpar, 0.0);
  if (align == Align::ISOTROPIC)
    for (int i = 0; i < nall; ++i) kperp[i] = kpar[i];
  else
    fill(kperp_p, kperp, 0.0);
  if (mode == Mode::PARABOLIC) {
    for (int i = 0; i < nall; ++i) tau[i] = 0.0;
  } else if (tau_p.given) {
    fill(tau_p, tau, 0.0);
  } else {
    if (speed_p.sound) {
      // v_i = f c_s,i from the gas's u now (locals; ghosts come by comm below)
      const double *ugas = fluid->u();
      tagint badu_atom = 0;
      double badu = 0.0;
      for (int i = 0; i < nlocal; ++i) {
        tau[i] = speed_p.value * ideal_gas_sound_speed(ugas[i], gamma);
        if ((atom->mask[i] & groupbit) && !(ugas[i] > 0.0) && !badu_atom) badu_atom = atom->tag[i], badu = ugas[i];
      }
      // u <= 0 has no sound speed, so no tau: name the cause, not the infinite tau it gives
      HypDiffUtil::error_if_bad_atom(lmp, badu_atom, badu, "fix hypdiff/diffusion",
                                     "needs u > 0 for speed sound (tau = kappa/(f c_s)^2; with diss_alpha 0 "
                                     "nothing damps the undershoots of field-aligned conduction, see "
                                     "Known limitations in the doc), has u =");
    } else {
      fill(speed_p, tau, 0.0);
    }
    // tau = kappa_par / v^2
    const int n = (speed_p.ivar >= 0 || speed_p.sound) ? nlocal : nall;    // variable: ghosts by comm
    for (int i = 0; i < n; ++i) tau[i] = tau[i] > 0.0 ? kpar[i] / (tau[i] * tau[i]) : tau[i];
  }

  // every local atom of the group needs kappa >= 0 and (hyperbolic) tau > 0, all finite; with
  // speed, an atom with kappa = 0 gets tau = 0 (no diffusion there: the flux stays zero)
  auto speed_ok = [&](int i) { return tau[i] == 0.0; };
  const int *mask = atom->mask;
  tagint bad = 0;
  double badv = 0.0;
  std::string what;
  for (int i = 0; i < nlocal && !bad; ++i) {
    if (!(mask[i] & groupbit)) continue;
    if (!(kpar[i] >= 0.0) || !std::isfinite(kpar[i])) bad = atom->tag[i], badv = kpar[i], what = "kappa_par";
    else if (!(kperp[i] >= 0.0) || !std::isfinite(kperp[i])) bad = atom->tag[i], badv = kperp[i], what = "kappa_perp";
    else if (mode == Mode::HYPERBOLIC && (!(tau[i] > 0.0) || !std::isfinite(tau[i])) &&
             !(speed_p.given && kpar[i] == 0.0 && kperp[i] == 0.0 && speed_ok(i)))
      bad = atom->tag[i], badv = tau[i], what = tau_p.given ? "tau" : "speed (tau = kappa_par/speed^2)";
  }
  int anybad = bad ? 1 : 0, allbad;
  MPI_Allreduce(&anybad, &allbad, 1, MPI_INT, MPI_MAX, world);
  if (allbad) {
    // agree on the message: the name of the first bad parameter of the smallest bad atom
    HypDiffUtil::error_if_bad_atom(lmp, bad, badv, "fix hypdiff/diffusion",
                                   "has an invalid " + (what.empty() ? std::string("parameter") : what) +
                                       " (kappa must be >= 0, tau > 0):");
  }
  if (varying_parameters() && send) {
    comm_stage = COMM_PARAMS;
    comm->forward_comm(this, 3);
  }
}

/* ----------------------------------------------------------------------
   D_i of every local and ghost atom (Eq. 3) from the field, a fixed direction, or isotropic
------------------------------------------------------------------------- */

void FixHypDiffDiffusion::build_tensors(bool locals_only)
{
  const int nall = locals_only ? atom->nlocal : atom->nlocal + atom->nghost;
  double **B = align == Align::FIELD ? atom->darray[index_bfield] : nullptr;
  // pairs fused: b from the fluid's predicted field where the fluid evolves it (mhd yes)
  const int kb = (locals_only && align == Align::FIELD) ? fluid->field_index(bfield_name) : -1;
  const double *Bpred = kb >= 0 && fluid->field_ncomp(kb) == 3 ? fluid->field_predicted(kb) : nullptr;
  // a NaN or inf field would read as "no field" (|B| > bmin is false) and silently switch the
  // diffusion off there: stop, naming the local atom that carries it
  tagint badb = 0;
  double badval = 0.0;
  for (int i = 0; i < nall; ++i) {
    DiffusionTensor D;
    if (align == Align::FIELD) {
      const Vec3 Bi = Bpred ? Vec3(Bpred[3 * i], Bpred[3 * i + 1], Bpred[3 * i + 2]) : Vec3(B[i][0], B[i][1], B[i][2]);
      if (i < atom->nlocal && !badb && !std::isfinite(Bi.squaredNorm()))
        badb = atom->tag[i], badval = Bi.squaredNorm();
      D = aligned_tensor(Bi, kpar[i], kperp[i], bmin, zero_rule);
    }
    else if (align == Align::FIXED)
      D = aligned_tensor(fixed_dir, kpar[i], kperp[i], 0.0, zero_rule);
    else
      D = isotropic_tensor(kpar[i]);
    dten[i][0] = D.b(0), dten[i][1] = D.b(1), dten[i][2] = D.b(2);
    dten[i][3] = D.kpar, dten[i][4] = D.kperp;
  }
  if (align == Align::FIELD)
    HypDiffUtil::error_if_bad_atom(lmp, badb, badval, fmt::format("fix hypdiff/diffusion {} align field {}", id, bfield_name),
                                   fmt::format("has a non-finite field d2_{}: |B|^2 =", bfield_name));
}

/* ----------------------------------------------------------------------
   the half list of interacting pairs (r < max(H_i, H_j), both in the group; local j only when
   j > i) with their geometry: built once per geometry evaluation of the engine in static runs,
   every step otherwise
------------------------------------------------------------------------- */

bool FixHypDiffDiffusion::want_shared_pairs() const
{
  if (!pair || !fluid || !pair->provides_shared_pairs() || fluid->static_particles) return false;
  return pair_store == PairStore::SHARED || pair_store == PairStore::AUTO;
}

void FixHypDiffDiffusion::release_pair_list()
{
  std::vector<PairRecord>().swap(pairs);
  std::vector<int>().swap(pair_first);
  std::vector<int>().swap(pair_num);
  std::vector<int>().swap(pair_j);
  std::vector<double>().swap(pair_w);
  list_first = list_num = list_j = nullptr;
  list_w = nullptr;
  pairs_step = -1;
}

void FixHypDiffDiffusion::build_pair_list()
{
  shared_list = want_shared_pairs();
  if (shared_list) {
    const PairHypDiff::SharedPairs &sp = pair->shared_pairs;
    if (sp.step != update->ntimestep || static_cast<int>(sp.first.size()) != atom->nlocal)
      error->all(FLERR, "fix hypdiff/diffusion {}: the pair style's shared pairs are not of this step "
                 "(pairs shared; step {} vs {})", id, sp.step, update->ntimestep);
    full_pairs = false;
    list_first = sp.first.data(), list_num = sp.num.data(), list_j = sp.j.data(), list_w = sp.w.data();
    refresh_atom_data();
    return;
  }
  const double *h = fluid->h();
  const int *mask = atom->mask;
  NeighList *list = pair->neighbor_list();
  const Kernel &kernel = pair->kernel;
  const int nlocal = atom->nlocal;
  pair_first.assign(nlocal, 0);
  pair_num.assign(nlocal, 0);
  full_pairs = pair_store == PairStore::FULL ||
      (pair_store == PairStore::AUTO && fluid->static_particles);
  pair_j.clear();
  pair_w.clear();
  std::vector<PairRecord>().swap(pairs);    // the old records go first: never two lists at once
  double **x = atom->x;
  // the pairs of local i: every ghost j, local j > i (the local pair (j, i) is in j's list; j == i
  // is not a neighbour)
  auto half_pairs = [&](int i) {
    const int ncand = pair->interacting_neighbours(i, list, cand_j, groupbit);
    int n = 0;
    for (int k = 0; k < ncand; ++k) {
      cand_j[n] = cand_j[k];
      n += cand_j[k] > i;
    }
    return n;
  };
  if (full_pairs) {
    // counted first, then the records written in place at their exact size: growing them as
    // found would make the peak memory up to 3x the list's (a doubling vector and its copy)
    std::size_t total = 0;
    for (int ii = 0; ii < list->inum; ++ii) {
      const int i = list->ilist[ii];
      pair_first[i] = static_cast<int>(total);
      if (mask[i] & groupbit) pair_num[i] = half_pairs(i);
      total += pair_num[i];
    }
    pairs.resize(total);
    for (int ii = 0; ii < list->inum; ++ii) {
      const int i = list->ilist[ii];
      if (!(mask[i] & groupbit)) continue;
      const int n = half_pairs(i);
      const double *Ci = pair->cmat[i];
      for (int k = 0; k < n; ++k) {
        const int j = cand_j[k];
        const Vec3 rij(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
        const double r = std::sqrt(rij.squaredNorm());
        const double wri = kernel.dw_dr(r, h[i]) / r, wrj = kernel.dw_dr(r, h[j]) / r;
        PairRecord &p = pairs[pair_first[i] + k];
        p.j = j;
        const Vec3 gfi = eq8_gradient(wri, Ci, rij);
        const Vec3 gfj = eq8_gradient(wrj, pair->cmat[j], Vec3(-rij));
        const Vec3 gbar = eq6_gradient(wri, Ci, wrj, pair->cmat[j], rij);
        for (int d = 0; d < 3; ++d) {
          p.rij[d] = rij(d), p.gf_i[d] = gfi(d), p.gf_j[d] = gfj(d), p.gbar[d] = gbar(d);
        }
        p.w_i = wri;
        p.w_j = wrj;
        p.geom = eq11_geometry(rij, wri, wrj, gbar, 0.5 * (h[i] + h[j]));
      }
    }
  } else {
    // room for the half list at once (a doubling vector holds up to twice its data, and its
    // copy while it grows): about half the pairs inside the particles' own supports, plus a margin
    double own = 0.0;
    for (int i = 0; i < nlocal; ++i) own += pair->ncount[i];
    const size_t estimate = static_cast<size_t>(0.6 * own) + nlocal;
    if (pair_j.capacity() < estimate) {
      pair_j.reserve(estimate);
      pair_w.reserve(2 * estimate);
    }
    for (int ii = 0; ii < list->inum; ++ii) {
      const int i = list->ilist[ii];
      pair_first[i] = static_cast<int>(pair_j.size());
      if (!(mask[i] & groupbit)) continue;
      const int n = half_pairs(i);
      for (int k = 0; k < n; ++k) {
        const int j = cand_j[k];
        const double r = std::sqrt(Vec3(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]).squaredNorm());
        pair_j.push_back(j);
        pair_w.push_back(kernel.dw_dr(r, h[i]) / r);
        pair_w.push_back(kernel.dw_dr(r, h[j]) / r);
      }
      pair_num[i] = n;
    }
  }
  list_first = pair_first.data(), list_num = pair_num.data(), list_j = pair_j.data(), list_w = pair_w.data();
  refresh_atom_data();
}

// per-atom masses and 1/rho (local + ghost) with the pair list, so that the pair loops index one
// array and multiply: both change only where the list is rebuilt (a density pass: every step in
// a moving gas, at a re-neighbouring in a static one)
void FixHypDiffDiffusion::refresh_atom_data()
{
  const double *rho = fluid->rho();
  const int nall = atom->nlocal + atom->nghost;
  pmass.resize(nall);
  inv_rho_.resize(nall);
  for (int i = 0; i < nall; ++i) pmass[i] = pair->mass_of(i), inv_rho_[i] = 1.0 / rho[i];
  pairs_geometry = pair->geometry_evaluations;
  pairs_step = update->ntimestep;
}

void FixHypDiffDiffusion::ensure_pair_list()
{
  HypDiffUtil::require_current(lmp, pair, "fix hypdiff/diffusion");
  const bool current = fluid->static_particles && pairs_geometry == pair->geometry_evaluations &&
      pairs_step >= 0 && neighbor->ago != 0 && static_cast<int>(pair_first.size()) == atom->nlocal;
  if (!current) build_pair_list();
}

/* ----------------------------------------------------------------------
   pass A (Eq. 8): grad u for the reconstruction, Eq. 12 speed, step limit, and (optionally)
   the parabolic flux G_i = sum_j V_j (u_j - u_i) K_ij . g_ij (K_ij the pair conductivity)
------------------------------------------------------------------------- */

void FixHypDiffDiffusion::pass_a(bool with_flux_target, bool with_grad)
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool need_grad = with_grad && reconstructs();
  double *sg = grad_u[0], *gG = gflux[0];    // contiguous: row i at 3 i (the sums, local atoms)
  // side j goes to local j (the fix's own list) or to any j, ghosts too (the pair style's list,
  // newton on: reverse-communicated below)
  const bool ghost_sums = shared_list;
  const int nacc = ghost_sums ? nlocal + atom->nghost : nlocal;
  // only what this pass computes is reset (pass_a(false) keeps G)
  if (need_grad) std::fill(sg, sg + 3 * nacc, 0.0);
  if (with_flux_target) std::fill(gG, gG + 3 * nacc, 0.0);

  // the pair sums, compiled for the layout and for what this pass computes (fewer live values
  // in the pair loop)
  if (full_pairs) pass_a_sums_for<true>(need_grad, with_flux_target);
  else pass_a_sums_for<false>(need_grad, with_flux_target);
  if (ghost_sums) reverse_sums((need_grad ? 1 : 0) | (with_flux_target ? 2 : 0));

  // per particle: the reconstruction gradient, the Eq. 12 speed, the step limit
  if (need_grad && recon_lesph)
    for (int i = 0; i < nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      const Vec3 gu = unpack_symmetric(pair->cmat[i]) * Vec3(sg[3 * i], sg[3 * i + 1], sg[3 * i + 2]);
      sg[3 * i] = gu(0), sg[3 * i + 1] = gu(1), sg[3 * i + 2] = gu(2);
    }
  particle_limits(fluid->u());
}

void FixHypDiffDiffusion::particle_limits(const double *ugas)
{
  const double *h = fluid->h();
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double a = effective_alpha();
  const bool need_cs = a > 0.0 && speed_rule != SpeedRule::SIGNAL;
  tagint badcs = 0;
  double badu = 0.0;
  double dtmin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) {
      vdiss[i] = 0.0;
      continue;
    }
    double cs = 0.0;
    if (need_cs) {
      if (!(ugas[i] > 0.0) && !badcs) badcs = atom->tag[i], badu = ugas[i];
      cs = ideal_gas_sound_speed(ugas[i], gamma);
    }
    vdiss[i] = a > 0.0 ? dissipation_speed(kpar[i], tau[i], cs, beta, speed_rule, h[i]) : 0.0;
    const double kmax = std::max(kpar[i], kperp[i]);
    const double dti = mode == Mode::HYPERBOLIC
        ? hyperbolic_dt_limit(h[i], kmax, tau[i], a, vdiss[i], courant, courant_parabolic)
        : parabolic_dt_limit(h[i], kmax, a, vdiss[i], courant, courant_parabolic);
    dtmin = std::min(dtmin, dti);
  }
  HypDiffUtil::error_if_bad_atom(lmp, badcs, badu, "fix hypdiff/diffusion",
                                 "needs u > 0 for the sound speed of the Eq. 12 dissipation speed "
                                 "(vdiss min, sound or kappa), has u =",
                                 pair->density_number ? ""
                                     : " (if per-atom masses make a density contrast: pair_style "
                                       "density number keeps every particle's volume, see its doc)");
  dt_limit_local = dtmin;
}

HypDiff::ChannelPairRules FixHypDiffDiffusion::pair_rules() const
{
  ChannelPairRules r;
  r.divsum = divergence_sum, r.harmonic = harmonic_density, r.reconstruct = recon;
  r.extrema = diss_extrema, r.aligned = diss_aligned, r.alpha = effective_alpha();
  return r;
}

template <bool FULL> void FixHypDiffDiffusion::pass_a_sums_for(bool grad, bool flux)
{
  if (grad && flux) pass_a_sums<FULL, true, true>();
  else if (grad) pass_a_sums<FULL, true, false>();
  else if (flux) pass_a_sums<FULL, false, true>();
}

// the pair sums of pass A: side i of every pair, side j (the mirror) when j is local (or any j
// with the pair style's list, whose ghost sides are reverse-communicated)
template <bool FULL, bool GRAD, bool FLUX> void FixHypDiffDiffusion::pass_a_sums()
{
  const double *u = field();
  const double *rho = fluid->rho();
  const int *mask = atom->mask;
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  const double *mass = pmass.data();
  double *sg = grad_u[0], *gG = gflux[0];
  const double *inv_rho = inv_rho_.data();
  const bool volj = volume_j;
  const PairTensorRule rule = pair_tensor;
  const PairRecord *rec = pairs.data();
  const int *cj_list = list_j;
  const double *cw = list_w;
  const bool ghost_sums = shared_list;
  const int nacc = ghost_sums ? nlocal + atom->nghost : nlocal;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    Vec3 sum_grad = Vec3::Zero(), G = Vec3::Zero();
    const DiffusionTensor Di = tensor_at(i);
    const double *Ci = pair->cmat[i];
    const double ui = u[i], rhoi = rho[i], mi = mass[i], inv_rhoi = inv_rho[i];
    const double vol_i = mi * inv_rhoi;
    const int kend = list_first[i] + list_num[i];
    for (int k = list_first[i]; k < kend; ++k) {
      const int j = FULL ? rec[k].j : cj_list[k];
      if (ghost_sums && !(mask[j] & groupbit)) continue;    // the pair style's list has every atom
      const bool jlocal = j < nacc;
      const double du = u[j] - ui;
      const double wri = FULL ? rec[k].w_i : cw[2 * k];
      const double wrj = FULL ? rec[k].w_j : cw[2 * k + 1];
      Vec3 rij;
      if constexpr (FULL) rij = Vec3(rec[k].rij[0], rec[k].rij[1], rec[k].rij[2]);
      else rij = Vec3(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
      if constexpr (GRAD) {
        // side j: (m_i/rho_i) (u_i - u_j) w_j r_ji = (m_i/rho_i) du w_j r_ij
        sum_grad.noalias() += (mass[j] * inv_rho[j] * du * wri) * rij;
        if (jlocal) {
          const double c = vol_i * du * wrj;
          sg[3 * j] += c * rij(0), sg[3 * j + 1] += c * rij(1), sg[3 * j + 2] += c * rij(2);
        }
      }
      if constexpr (FLUX) {
        const DiffusionTensor Dj = tensor_at(j);
        Vec3 gfi;
        if constexpr (FULL) gfi = Vec3(rec[k].gf_i[0], rec[k].gf_i[1], rec[k].gf_i[2]);
        else gfi = eq8_gradient(wri, Ci, rij);
        const double Vj = mass[j] * (volj ? inv_rho[j] : inv_rhoi);
        if (!jlocal) {
          G.noalias() += (Vj * du) * pair_conductivity_apply(Di, Dj, rhoi, rho[j], gfi, rule);
          continue;
        }
        Vec3 gfj;
        if constexpr (FULL) gfj = Vec3(rec[k].gf_j[0], rec[k].gf_j[1], rec[k].gf_j[2]);
        else gfj = eq8_gradient(wrj, pair->cmat[j], Vec3(-rij));
        // side j: V_i (u_i - u_j) K_ji.g_ji
        const double Vi = volj ? vol_i : mi * inv_rho[j];
        Vec3 Gi, Gj;
        conduction_pair_both(Di, Dj, rhoi, rho[j], Vj, Vi, du, gfi, gfj, rule, Gi, Gj);
        G.noalias() += Gi;
        gG[3 * j] += Gj(0), gG[3 * j + 1] += Gj(1), gG[3 * j + 2] += Gj(2);
      }
    }
    for (int d = 0; d < 3; ++d) {
      if constexpr (GRAD) sg[3 * i + d] += sum_grad(d);
      if constexpr (FLUX) gG[3 * i + d] += G(d);
    }
  }
}

/* ----------------------------------------------------------------------
   pass B (Eqs 6, 11): du_i/dt from the fluxes and the reconstructed dissipation. Every term is
   antisymmetric in i <-> j (the flux divergence through gbar_ji = -gbar_ij, the dissipation
   through the jump): side j gets the negative, with m_i for m_j.
------------------------------------------------------------------------- */

void FixHypDiffDiffusion::pass_b()
{
  if (full_pairs) pass_b_pairs<true>();
  else pass_b_pairs<false>();
}

template <bool FULL> void FixHypDiffDiffusion::pass_b_pairs()
{
  const double *u = field();
  const double *rho = fluid->rho();
  const double *h = fluid->h();
  double **x = atom->x;
  const int *mask = atom->mask;
  const double *F = flux()[0];    // contiguous: row i at 3 i
  const double *gu = grad_u[0];
  const double *vd = vdiss;
  const double *mass = pmass.data();
  const int nlocal = atom->nlocal;
  const bool ghost_sums = shared_list;    // as in pass A
  const int nacc = ghost_sums ? nlocal + atom->nghost : nlocal;
  std::fill(dudt, dudt + nacc, 0.0);
  const double *inv_rho = inv_rho_.data();
  const bool aligned = diss_aligned;
  const ChannelPairRules rules = pair_rules();
  JumpCount count;
  const PairRecord *rec = pairs.data();
  const int *cj_list = list_j;
  const double *cw = list_w;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const Vec3 Fi(F[3 * i], F[3 * i + 1], F[3 * i + 2]);
    const Vec3 gui(gu[3 * i], gu[3 * i + 1], gu[3 * i + 2]);
    const double ui = u[i], rhoi = rho[i], vi = vd[i], taui = tau[i], mi = mass[i], inv_rhoi = inv_rho[i];
    const DiffusionTensor Di = aligned ? tensor_at(i) : DiffusionTensor();
    const ChannelSide si{ui, Fi, gu + 3 * i, vi, taui};
    double sum = 0.0;
    const double *Ci = pair->cmat[i];
    const double hi = h[i];
    const int kend = list_first[i] + list_num[i];
    for (int k = list_first[i]; k < kend; ++k) {
      const int j = FULL ? rec[k].j : cj_list[k];
      if (ghost_sums && !(mask[j] & groupbit)) continue;
      const bool jlocal = j < nacc;
      // q: the pair's term per unit partner mass (side i: m_j q, side j: -m_i q)
      Vec3 rij, gbar;
      if constexpr (FULL) {
        rij = Vec3(rec[k].rij[0], rec[k].rij[1], rec[k].rij[2]);
        gbar = Vec3(rec[k].gbar[0], rec[k].gbar[1], rec[k].gbar[2]);
      } else {
        rij = Vec3(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
        gbar = eq6_gradient(cw[2 * k], Ci, cw[2 * k + 1], pair->cmat[j], rij);
      }
      const PairDensities dens = pair_densities(rhoi, rho[j], inv_rhoi, inv_rho[j]);
      const ChannelSide sj{u[j], Vec3(F[3 * j], F[3 * j + 1], F[3 * j + 2]), gu + 3 * j, vd[j], tau[j]};
      auto eq8_i = [&]() -> Vec3 {
        if constexpr (FULL) return Vec3(rec[k].gf_i[0], rec[k].gf_i[1], rec[k].gf_i[2]);
        else return eq8_gradient(cw[2 * k], Ci, rij);
      };
      auto geometry = [&]() {
        return FULL ? rec[k].geom : eq11_geometry(rij, cw[2 * k], cw[2 * k + 1], gbar, 0.5 * (hi + h[j]));
      };
      const double q = channel_pair_rate<true>(
          rules, dens, rij, gbar, si, sj, gui, eq8_i, geometry, [&]() -> const DiffusionTensor & { return Di; },
          [&]() { return tensor_at(j); }, jlocal ? 2.0 : 1.0, count);
      sum += mass[j] * q;
      if (jlocal) dudt[j] -= mi * q;
    }
    dudt[i] += sum;
  }
  if (ghost_sums) reverse_sums(4);
  if (held_bits)
    for (int i = 0; i < nlocal; ++i)
      if (mask[i] & held_bits) dudt[i] = 0.0;    // explicit and every RKL2 stage keep u^n
  clamp_active += count.active, clamp_zeroed += count.zeroed, clamp_capped += count.capped;
}

void FixHypDiffDiffusion::reverse_sums(int fields)
{
  if (!fields) return;
  reverse_fields = fields;
  comm->reverse_comm(this, ((fields & 1) ? 3 : 0) + ((fields & 2) ? 3 : 0) + ((fields & 4) ? 1 : 0));
}

int FixHypDiffDiffusion::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    if (reverse_fields & 1) buf[m++] = grad_u[i][0], buf[m++] = grad_u[i][1], buf[m++] = grad_u[i][2];
    if (reverse_fields & 2) buf[m++] = gflux[i][0], buf[m++] = gflux[i][1], buf[m++] = gflux[i][2];
    if (reverse_fields & 4) buf[m++] = dudt[i];
  }
  return m;
}

void FixHypDiffDiffusion::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const int i = list[k];
    if (reverse_fields & 1) grad_u[i][0] += buf[m++], grad_u[i][1] += buf[m++], grad_u[i][2] += buf[m++];
    if (reverse_fields & 2) gflux[i][0] += buf[m++], gflux[i][1] += buf[m++], gflux[i][2] += buf[m++];
    if (reverse_fields & 4) dudt[i] += buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

void FixHypDiffDiffusion::kick(double dt_kick)
{
  double **F = flux();
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; ++d) F[i][d] = flux_kick(F[i][d], gflux[i][d], dt_kick, tau[i]);
  }
}

/* ---------------------------------------------------------------------- */

void FixHypDiffDiffusion::setup(int)
{
  grow_arrays();
  if (fused()) {
    // the set-up force evaluation ran the channel (fused_prepare, fused_finish): G^0, the limit
    if (fused_step != update->ntimestep)
      error->all(FLERR, "fix hypdiff/diffusion {} pairs fused: the pair style did not run the channel", id);
  } else {
  // ghosts of the field and of B (in case their property/atom does not send them to ghosts)
  comm_stage = COMM_FIELD;
  comm->forward_comm(this, 1);
  if (align == Align::FIELD) {
    comm_stage = COMM_BFIELD;
    comm->forward_comm(this, 3);
  }
  evaluate_parameters();
  build_tensors();
  ensure_pair_list();
  pass_a(true);
  if (mode == Mode::PARABOLIC) kick(0.0);    // F = -G, consistent with what the step will use
  }
  // a channel set up after the one with dtreset yes must still lower the step
  bool any_reset = false;
  for (auto *f : modify->get_fix_by_style("^hypdiff/diffusion$"))
    any_reset |= dynamic_cast<FixHypDiffDiffusion *>(f)->dtreset;
  if (any_reset) end_of_step();
  if (fluid->auto_timestep()) fluid->refresh_timestep();    // the fluid's step includes ours
  if (!(update->dt > 0.0) || !std::isfinite(update->dt))
    error->all(FLERR, "fix hypdiff/diffusion {}: the timestep must be finite and > 0, is {} (a negative "
               "step runs the diffusion backwards)", id, update->dt);
  const double dtl = dt_limit();
  if (!any_reset && !fluid->auto_timestep() && comm->me == 0 && update->dt > dtl * (1.0 + 1e-12))
    error->warning(FLERR, "fix hypdiff/diffusion {}: timestep {} exceeds the stability limit {} "
                   "({}); use timestep <= f_{} or dtreset yes", id, update->dt, dtl,
                   mode == Mode::HYPERBOLIC ? fmt::format("courant {}", courant)
                                            : fmt::format("courant {}, courant_parabolic {}", courant, courant_parabolic),
                   id);
}

void FixHypDiffDiffusion::initial_integrate(int)
{
  kick(0.5 * update->dt);
  if (!fused()) return;
  // pairs fused: the flux of the next force evaluation, F~^{n+1} = kick(F^{n+1/2}, G^n, dt/2) (G^n
  // of the last one): before the atoms migrate, so that G^n and F^{n+1/2} are of the same atom
  double **F = flux(), **Fp = fpred();
  const int *mask = atom->mask;
  const double dth = 0.5 * update->dt;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; ++d) Fp[i][d] = flux_kick(F[i][d], gflux[i][d], dth, tau[i]);
  }
}

/* ----------------------------------------------------------------------
   pairs fused (hypdiff_diffusion_module.h): the hydro's force pass asks for grad u~ in its
   gradient pass, then for the module's inputs, runs its pair loop and hands back G^{n+1}
------------------------------------------------------------------------- */

double *FixHypDiffDiffusion::fused_gradient_target()
{
  grow_arrays();
  return reconstructs() ? grad_u[0] : nullptr;
}

void FixHypDiffDiffusion::fused_prepare(DiffusionChannel &m, const double *u_state, bool corrected)
{
  grow_arrays();
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  refresh_atom_data();    // 1/rho of local and ghost atoms
  // the parameters, D_i (b of the predicted field) and the limits of local atoms; their ghosts below
  evaluate_parameters(false);
  build_tensors(true);
  if (reconstructs()) {
    double *sg = grad_u[0];
    if (recon_lesph && !corrected) {
      // the gradient pass's plain SPH sum times C_i (C_i computed for it: correction_requested)
      for (int i = 0; i < nlocal; ++i) {
        const Vec3 gu = unpack_symmetric(pair->cmat[i]) * Vec3(sg[3 * i], sg[3 * i + 1], sg[3 * i + 2]);
        sg[3 * i] = gu(0), sg[3 * i + 1] = gu(1), sg[3 * i + 2] = gu(2);
      }
    } else if (!recon_lesph && corrected) {
      // recon_gradient sph with a LESPH hydro: the plain sum, one more traversal
      const PairHypDiff::GradientField f{u_state, 1, sg, 3};
      pair->field_gradients(&f, 1, 0, false);
    }
  }
  particle_limits(u_state);    // c_s of the predicted u
  // the set-up evaluation of a run (no kick before it): F~ = F^n, unless the run continues the
  // last one's final step (then F~ of that step's evaluation is kept: the runs continue exactly)
  double **F = flux(), **Fp = fpred();
  if (update->setupflag && fused_step != update->ntimestep)
    for (int i = 0; i < nlocal; ++i) Fp[i][0] = F[i][0], Fp[i][1] = F[i][1], Fp[i][2] = F[i][2];
  // the records: of local atoms here, of ghosts by one forward comm (F~ .. D), the rest from
  // what every rank has (1/rho, u~, the group)
  using R = ChannelRecord;
  const int nall = nlocal + atom->nghost;
  fused_rec.resize(static_cast<size_t>(atom->nmax) * R::SIZE);
  const bool g = reconstructs();
  for (int i = 0; i < nlocal; ++i) {
    double *r = &fused_rec[static_cast<size_t>(i) * R::SIZE];
    for (int d = 0; d < 3; ++d) r[R::F + d] = Fp[i][d], r[R::GRAD + d] = g ? grad_u[i][d] : 0.0;
    r[R::VDISS] = vdiss[i], r[R::TAU] = tau[i];
    for (int c = 0; c < 5; ++c) r[R::B + c] = dten[i][c];
  }
  comm_stage = COMM_FUSED;
  comm->forward_comm(this, R::COMM);
  for (int i = 0; i < nall; ++i) {
    double *r = &fused_rec[static_cast<size_t>(i) * R::SIZE];
    r[R::INV_RHO] = inv_rho_[i], r[R::U] = u_state[i], r[R::IN_GROUP] = (mask[i] & groupbit) ? 1.0 : 0.0;
  }
  m.rec = fused_rec.data();
  fused_count = JumpCount();
  m.count = &fused_count;
  m.rules = pair_rules();
  m.tensor_rule = pair_tensor;
  m.isotropic_harmonic = align == Align::ISOTROPIC && pair_tensor == PairTensorRule::HARMONIC;
  m.volume_j = volume_j;
  m.diss_kernel = diss_kernel;
  m.epsilon = epsilon;
}

void FixHypDiffDiffusion::fused_finish(const double *acc, int stride)
{
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i)
    for (int d = 0; d < 3; ++d) gflux[i][d] = (mask[i] & groupbit) ? acc[static_cast<size_t>(stride) * i + d] : 0.0;
  clamp_active += fused_count.active, clamp_zeroed += fused_count.zeroed, clamp_capped += fused_count.capped;
  if (!update->setupflag) ++steps_done;
  fused_step = update->ntimestep;
}

void FixHypDiffDiffusion::post_force(int)
{
  grow_arrays();
  const bool reneighbored = neighbor->ago == 0;
  const bool reevaluate = varying_parameters() && update->ntimestep % every == 0;
  if (reneighbored || !fluid->static_particles) {
    // atoms were re-sorted or moved: parameters, tensors, pairs and grad u^n from scratch
    comm_stage = COMM_FIELD;
    comm->forward_comm(this, 1);
    if (align == Align::FIELD) {
      comm_stage = COMM_BFIELD;
      comm->forward_comm(this, 3);
    }
    evaluate_parameters();
    build_tensors();
    ensure_pair_list();
    pass_a(false);
  }
  comm_stage = COMM_PASS_B;
  comm->forward_comm(this, reconstructs() ? 7 : 4);
  pass_b();

  double *u = field();
  const int *mask = atom->mask;
  const double dt = update->dt;
  tagint bad = 0;
  double badu = 0.0;
  if (sts_rkl2) {
    rkl2_step();
  } else {
    for (int i = 0; i < atom->nlocal; ++i)
      if (mask[i] & groupbit) u[i] += dt * dudt[i];
  }
  for (int i = 0; i < atom->nlocal; ++i)
    if ((mask[i] & groupbit) && !std::isfinite(u[i]) && !bad) bad = atom->tag[i], badu = u[i];
  HypDiffUtil::error_if_bad_atom(lmp, bad, badu, "fix hypdiff/diffusion",
                                 "diffused field d_" + field_name + " is not finite:");
  comm_stage = COMM_FIELD;
  comm->forward_comm(this, 1);
  if (reevaluate && !reneighbored) {
    if (align == Align::FIELD) {
      comm_stage = COMM_BFIELD;
      comm->forward_comm(this, 3);
    }
    evaluate_parameters();
    build_tensors();
  }
  // G of u^{n+1} for the flux kicks; grad u only where the next pass B uses it: in a moving gas
  // (or after a re-neighbouring) the next post_force recomputes it at the new positions first
  pass_a(true, fluid->static_particles);
  ++steps_done;
}

void FixHypDiffDiffusion::final_integrate()
{
  kick(0.5 * update->dt);
}

/* ----------------------------------------------------------------------
   dtreset yes: the step becomes the smallest limit of all diffusion channels
------------------------------------------------------------------------- */

void FixHypDiffDiffusion::end_of_step()
{
  if (fluid && fluid->auto_timestep()) return;    // the fluid's step already includes this limit
  double dt = std::numeric_limits<double>::infinity();
  for (auto *f : modify->get_fix_by_style("^hypdiff/diffusion$"))
    dt = std::min(dt, dynamic_cast<FixHypDiffDiffusion *>(f)->dt_limit());
  HypDiffUtil::reset_timestep(lmp, dt);
}

double FixHypDiffDiffusion::dt_limit() const
{
  double all;
  MPI_Allreduce(&dt_limit_local, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  return all * sts_factor();
}

/* ----------------------------------------------------------------------
   sts rkl2: one step dt of du/dt = L(u) in s RKL2 stages (hypdiff_diffusion.h), s the fewest
   that are stable for dt against the explicit limit of the last pass A. On entry dudt = L(u^n)
   (pass B of this step); each further stage is one evaluation of L: ghosts of the stage's u,
   pass A (G, reconstruction gradients, Eq. 12 speeds), the parabolic flux F = -G, ghosts of F,
   pass B. The weights of every stage sum to 1, so sum m u is conserved to round-off.
------------------------------------------------------------------------- */

void FixHypDiffDiffusion::evaluate_rate(bool refresh_field)
{
  if (refresh_field) {
    comm_stage = COMM_FIELD;
    comm->forward_comm(this, 1);
  }
  pass_a(true);
  kick(0.0);    // parabolic: F = -G
  comm_stage = COMM_PASS_B;
  comm->forward_comm(this, reconstructs() ? 7 : 4);
  pass_b();
}

void FixHypDiffDiffusion::rkl2_step()
{
  const double dt = update->dt;
  const double dt_expl = dt_limit() / sts_factor();
  const int nlocal = atom->nlocal;
  double *u = field();
  const int *mask = atom->mask;
  if (dt <= dt_expl) {
    // within the explicit limit one forward-Euler stage is stable and cheaper than RKL2's
    // minimum of two (the sts rkl2 run is then the explicit one, to the bit)
    for (int i = 0; i < nlocal; ++i)
      if (mask[i] & groupbit) u[i] += dt * dudt[i];
    sts_stages_last = 1;
    return;
  }
  const int s = rkl2_stages(dt / dt_expl, sts_max);
  if (s > sts_max)
    error->all(FLERR, "fix hypdiff/diffusion {} sts rkl2: the step {} needs {:.10g} stages, more than sts_max "
               "{} (explicit limit {}; raise sts_max or lower the step)", id, dt, rkl2_stages_needed(dt / dt_expl),
               sts_max, dt_expl);
  sts_stages_last = s;
  sts_y0.assign(u, u + nlocal);
  sts_l0.assign(dudt, dudt + nlocal);
  sts_ym2 = sts_y0;
  sts_ym1.resize(nlocal);
  const double mut1 = rkl2_stage(1, s).mut;
  for (int i = 0; i < nlocal; ++i) sts_ym1[i] = (mask[i] & groupbit) ? sts_y0[i] + mut1 * dt * sts_l0[i] : sts_y0[i];
  for (int j = 2; j <= s; ++j) {
    for (int i = 0; i < nlocal; ++i) u[i] = sts_ym1[i];
    evaluate_rate(true);    // dudt = L(Y_{j-1})
    const RKL2Stage c = rkl2_stage(j, s);
    for (int i = 0; i < nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      const double y = c.mu * sts_ym1[i] + c.nu * sts_ym2[i] + (1.0 - c.mu - c.nu) * sts_y0[i] +
          c.mut * dt * dudt[i] + c.gamt * dt * sts_l0[i];
      sts_ym2[i] = sts_ym1[i];
      sts_ym1[i] = y;
    }
  }
  for (int i = 0; i < nlocal; ++i) u[i] = sts_ym1[i];
}

/* ---------------------------------------------------------------------- */

double FixHypDiffDiffusion::compute_scalar()
{
  if (nmax == 0) return 0.0;    // before the first run
  return dt_limit();
}

// 1 step limit, 2 sum m u over the group, 3 min u, 4 max u, 5 max Eq. 12 speed,
// 6/7 fraction of reconstructed jumps zeroed / capped (pairs with u_i != u_j, cumulative),
// 8 steps done
double FixHypDiffDiffusion::compute_vector(int n)
{
  // before the first run (no init, no arrays): nothing to report yet
  // (or the field's fix property/atom deleted since: its slot is empty)
  if (index_field < 0 || nmax == 0 || !atom->dvector[index_field])
    return n == 7 ? static_cast<double>(steps_done) : (n == 8 ? sts_stages_last : 0.0);
  const double *u = field();
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  switch (n) {
    case 0: return dt_limit();
    case 1: {
      // Kahan-compensated so that conservation tests see the scheme's round-off, not the sum's
      double s = 0.0, c = 0.0, all;
      for (int i = 0; i < nlocal; ++i) {
        if (!(mask[i] & groupbit)) continue;
        const double y = pair->mass_of(i) * u[i] - c;
        const double t = s + y;
        c = (t - s) - y;
        s = t;
      }
      MPI_Allreduce(&s, &all, 1, MPI_DOUBLE, MPI_SUM, world);
      return all;
    }
    case 2:
    case 3: {
      double v = n == 2 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity(), all;
      for (int i = 0; i < nlocal; ++i)
        if (mask[i] & groupbit) v = n == 2 ? std::min(v, u[i]) : std::max(v, u[i]);
      MPI_Allreduce(&v, &all, 1, MPI_DOUBLE, n == 2 ? MPI_MIN : MPI_MAX, world);
      return all;
    }
    case 4: {
      double v = 0.0, all;
      for (int i = 0; i < nlocal; ++i)
        if (mask[i] & groupbit) v = std::max(v, vdiss[i]);
      MPI_Allreduce(&v, &all, 1, MPI_DOUBLE, MPI_MAX, world);
      return all;
    }
    case 5:
    case 6: {
      double loc[3] = {clamp_zeroed, clamp_capped, clamp_active}, all[3];
      MPI_Allreduce(loc, all, 3, MPI_DOUBLE, MPI_SUM, world);
      return all[2] > 0.0 ? all[n - 5] / all[2] : 0.0;
    }
    case 8: return sts_stages_last;
    default: return static_cast<double>(steps_done);
  }
}

/* ---------------------------------------------------------------------- */

int FixHypDiffDiffusion::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  if (comm_stage == COMM_PASS_B) {
    double **F = flux();
    for (int k = 0; k < n; ++k) {
      const int i = list[k];
      buf[m++] = F[i][0], buf[m++] = F[i][1], buf[m++] = F[i][2];
      if (reconstructs()) buf[m++] = grad_u[i][0], buf[m++] = grad_u[i][1], buf[m++] = grad_u[i][2];
      buf[m++] = vdiss[i];
    }
  } else if (comm_stage == COMM_FUSED) {
    for (int k = 0; k < n; ++k) {
      const double *r = &fused_rec[static_cast<size_t>(list[k]) * ChannelRecord::SIZE];
      for (int c = 0; c < ChannelRecord::COMM; ++c) buf[m++] = r[c];
    }
  } else if (comm_stage == COMM_FIELD) {
    const double *u = field();
    for (int k = 0; k < n; ++k) buf[m++] = u[list[k]];
  } else if (comm_stage == COMM_BFIELD) {
    double **B = atom->darray[index_bfield];
    for (int k = 0; k < n; ++k) buf[m++] = B[list[k]][0], buf[m++] = B[list[k]][1], buf[m++] = B[list[k]][2];
  } else {
    for (int k = 0; k < n; ++k) buf[m++] = kpar[list[k]], buf[m++] = kperp[list[k]], buf[m++] = tau[list[k]];
  }
  return m;
}

void FixHypDiffDiffusion::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  if (comm_stage == COMM_PASS_B) {
    double **F = flux();
    for (int i = first; i < last; ++i) {
      F[i][0] = buf[m++], F[i][1] = buf[m++], F[i][2] = buf[m++];
      if (reconstructs()) grad_u[i][0] = buf[m++], grad_u[i][1] = buf[m++], grad_u[i][2] = buf[m++];
      vdiss[i] = buf[m++];
    }
  } else if (comm_stage == COMM_FUSED) {
    for (int i = first; i < last; ++i) {
      double *r = &fused_rec[static_cast<size_t>(i) * ChannelRecord::SIZE];
      for (int c = 0; c < ChannelRecord::COMM; ++c) r[c] = buf[m++];
    }
  } else if (comm_stage == COMM_FIELD) {
    double *u = field();
    for (int i = first; i < last; ++i) u[i] = buf[m++];
  } else if (comm_stage == COMM_BFIELD) {
    double **B = atom->darray[index_bfield];
    for (int i = first; i < last; ++i) B[i][0] = buf[m++], B[i][1] = buf[m++], B[i][2] = buf[m++];
  } else {
    for (int i = first; i < last; ++i) kpar[i] = buf[m++], kperp[i] = buf[m++], tau[i] = buf[m++];
  }
}

void FixHypDiffDiffusion::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double list[1] = {static_cast<double>(fused_step)};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 1, fp);
}

void FixHypDiffDiffusion::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  fused_step = static_cast<bigint>(list[0]);
}

double FixHypDiffDiffusion::memory_usage()
{
  return static_cast<double>(nmax) * 16 * sizeof(double) +
      static_cast<double>(pairs.capacity()) * sizeof(PairRecord) +
      static_cast<double>(pair_j.capacity()) * sizeof(int) +
      static_cast<double>(pair_w.capacity()) * sizeof(double) +
      static_cast<double>(pair_first.capacity() + pair_num.capacity()) * sizeof(int) +
      static_cast<double>(fused_rec.capacity()) * sizeof(double);
}
