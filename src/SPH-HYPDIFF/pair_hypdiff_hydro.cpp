/* ----------------------------------------------------------------------
   SPH-HYPDIFF: pair_style hypdiff/hydro (see the header and doc/pair_hypdiff_hydro.rst).
------------------------------------------------------------------------- */

#include "pair_hypdiff_hydro.h"

#include "hypdiff_keywords.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_hypdiff_fluid.h"
#include "force.h"
#include "hypdiff_hydro.h"
#include "hypdiff_lmp_util.h"
#include "hypdiff_mhd.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace HypDiff;

PairHypDiffHydro::PairHypDiffHydro(LAMMPS *lmp) : PairHypDiff(lmp)
{
  comm_forward = 19;    // the largest stage: M_v, Balsara f, M_B (mhd yes, recon yes)
  // du/dt (and dB/dt, the resistive rate with mhd yes) of ghosts, and the module's sums
  comm_reverse = 5 + std::max(HypDiff::ShearViscosity::NACC, HypDiff::DiffusionChannel::NACC);
  // compute pair hypdiff/hydro: [1] thermal energy sum m u, [2] magnetic energy sum m B^2/(2 rho)
  nextra = 2;
  pvector = new double[nextra];
  pvector[0] = pvector[1] = 0.0;
}

PairHypDiffHydro::~PairHypDiffHydro()
{
  delete[] pvector;
  memory->destroy(vstate);
  memory->destroy(ustate);
  memory->destroy(vgrad);
  memory->destroy(bstate);
  memory->destroy(psistate);
  memory->destroy(bgrad);
  memory->destroy(dudt_hydro);
  memory->destroy(dBdt);
  memory->destroy(dpsidt);
  memory->destroy(divb);
}

void PairHypDiffHydro::settings(int narg, char **arg)
{
  reset_settings();
  // recon yes and density number, as in every hypdiff style (issue 23 §4: one keyword, one
  // default; the examples state the recon and density they were measured with)
  gamma = 5.0 / 3.0, av_alpha = 1.0, av_beta = 2.0, balsara = true, recon = true, courant = 0.4;
  av_switch = AVSwitch::BALSARA, av_alpha_max = 2.0, av_decay = 0.1, av_soft = 0.05;
  mhd = false, clean = true, clean_sigma = 1.0, resist_alpha = 1.0, resist_speed = ResistSpeed::CROSS;
  tensile = true, mhd_energy_exact = true;
  shear_viscosity = ShearViscosity();
  using namespace HypDiffKeywords;
  Parser p(lmp, "pair_style hypdiff/hydro", narg, arg, 0);
  while (p.more()) {
    if (p.is("gamma")) gamma = p.number(above(1.0));
    else if (p.is("av_alpha")) av_alpha = p.number(at_least(0.0));
    else if (p.is("av_beta")) av_beta = p.number(at_least(0.0));
    else if (p.is("av_switch")) {
      const int c = p.choice();
      av_switch = c == 0 ? AVSwitch::BALSARA : (c == 1 ? AVSwitch::NONE : AVSwitch::GASOLINE2);
    } else if (p.is("av_soft")) av_soft = p.number(at_least(0.0));
    else if (p.is("av_alpha_max")) av_alpha_max = p.number(above(0.0));
    else if (p.is("av_decay")) av_decay = p.number(above(0.0));
    else if (p.is("recon")) recon = p.logical();
    else if (p.is("courant")) courant = p.number(above(0.0));
    else if (p.is("mhd")) mhd = p.logical();
    else if (p.is("clean")) clean = p.logical();
    else if (p.is("clean_sigma")) clean_sigma = p.number(at_least(0.0));
    else if (p.is("resist_alpha")) resist_alpha = p.number(at_least(0.0));
    else if (p.is("resist_speed")) resist_speed = p.choice() == 0 ? ResistSpeed::CROSS : ResistSpeed::FAST;
    else if (p.is("mhd_energy")) mhd_energy_exact = p.choice() == 0;
    else if (p.is("tensile")) tensile = p.logical();
    else if (p.is("nu")) shear_viscosity.nu = p.number(at_least(0.0));    // module: hypdiff_viscosity_ns.h
    else parse_keyword(p);
  }
  finish_settings();
  balsara = av_switch == AVSwitch::BALSARA;
  module = shear_viscosity.nu > 0.0 ? Module::SHEAR_VISCOSITY : Module::NONE;
  hmax = 0;    // re-issued with other fields (mhd): the per-atom arrays are re-created
  if (av_switch == AVSwitch::GASOLINE2) {
    // alpha and the last shock indicator travel with the atoms (restart, dump, ranks): fields of
    // the fluid, declared now so that set, read_data or a restart find them
    auto fluids = modify->get_fix_by_style("^hypdiff/fluid$");
    if (fluids.empty())
      error->all(FLERR, "pair_style hypdiff/hydro av_switch gasoline2: define fix hypdiff/fluid before the "
                 "pair style (the fluid owns the per-particle viscosity d_alpha and d_shock)");
    auto *fl = dynamic_cast<FixHypDiffFluid *>(fluids[0]);
    fl->declare_field("alpha", 1);
    fl->declare_field("shock", 1);
  }
  if (mhd) {
    // the fields MHD evolves are declared now, before set, read_data or a restart needs them
    auto fluids = modify->get_fix_by_style("^hypdiff/fluid$");
    if (fluids.empty())
      error->all(FLERR, "pair_style hypdiff/hydro mhd yes: define fix hypdiff/fluid before the pair style "
                 "(the fluid owns the evolved fields d2_B and d_psi)");
    auto *fl = dynamic_cast<FixHypDiffFluid *>(fluids[0]);
    if (!fl->integrating())
      error->all(FLERR, "pair_style hypdiff/hydro mhd yes needs fix hypdiff/fluid integrate yes");
    fl->declare_field("B", 3);
    if (clean) fl->declare_field("psi", 1);
  }
}

void PairHypDiffHydro::init_style()
{
  PairHypDiff::init_style();
  if (fluid->static_particles)
    error->all(FLERR, "pair_style hypdiff/hydro needs moving particles: use fix hypdiff/fluid static no");
  // the pair computes du/dt, which only the fluid's own integrator applies (fix nve would move
  // the particles with u frozen, silently breaking energy conservation)
  if (!fluid->integrating())
    error->all(FLERR, "pair_style hypdiff/hydro needs fix hypdiff/fluid integrate yes (it integrates u "
               "with x and v)");
  // LESPH pair gradients need C_j of ghosts
  if (gradient == Gradient::LESPH) ghost_cmat_requested = true;
  // the force pass visits its pairs from the own-support lists (interacting_pairs)
  support_list_requested = true;
  // the kernel-sum density's rate (mhd_energy exact) takes its geometry from the density pass
  density_dh_requested = mhd && mhd_energy_exact;
  // the pair loop's instance for this scene, once (again when a channel attaches itself)
  channel = nullptr;
  module = shear_viscosity.nu > 0.0 ? Module::SHEAR_VISCOSITY : Module::NONE;
  select_loop();
  field_B = field_psi = -1;
  field_alpha = field_shock = -1;
  if (av_switch == AVSwitch::GASOLINE2) {
    field_alpha = fluid->field_index("alpha");
    field_shock = fluid->field_index("shock");
    if (field_alpha < 0 || field_shock < 0)
      error->all(FLERR, "pair_style hypdiff/hydro av_switch gasoline2: fix hypdiff/fluid {} has no field "
                 "alpha (it was defined after the pair style: re-issue the pair_style command)", fluid->id);
  }
  if (mhd) {
    field_B = fluid->field_index("B");
    field_psi = clean ? fluid->field_index("psi") : -1;
    if (field_B < 0 || (clean && field_psi < 0))
      error->all(FLERR, "pair_style hypdiff/hydro mhd yes: fix hypdiff/fluid {} has no field {} (it was "
                 "defined after the pair style: re-issue the pair_style command)", fluid->id,
                 field_B < 0 ? "B" : "psi");
  }
}

void PairHypDiffHydro::select_loop()
{
  if (gradient == Gradient::LESPH) {
    if (recon) pair_loop_fn = mhd ? select_module<true, true, true>() : select_module<true, true, false>();
    else pair_loop_fn = mhd ? select_module<true, false, true>() : select_module<true, false, false>();
  } else {
    if (recon) pair_loop_fn = mhd ? select_module<false, true, true>() : select_module<false, true, false>();
    else pair_loop_fn = mhd ? select_module<false, false, true>() : select_module<false, false, false>();
  }
}

// fix hypdiff/diffusion pairs fused: its channel becomes the loop's module
bool PairHypDiffHydro::attach_channel(HypDiff::FusedChannel *c, std::string &why)
{
  if (channel && channel != c) {
    why = "another fix hypdiff/diffusion runs in the hydro's pair loop already (one fused channel per loop)";
    return false;
  }
  channel = c;
  // with nu > 0 both modules run in the one visit (ModulePack)
  module = shear_viscosity.nu > 0.0 ? Module::VISCOSITY_AND_DIFFUSION : Module::DIFFUSION;
  select_loop();
  return true;
}

void PairHypDiffHydro::detach_channel(HypDiff::FusedChannel *c)
{
  if (channel != c) return;
  channel = nullptr;
  module = shear_viscosity.nu > 0.0 ? Module::SHEAR_VISCOSITY : Module::NONE;
  select_loop();
}


const double *PairHypDiffHydro::field_rate(const std::string &name) const
{
  if (name == "u") return dudt_hydro;
  if (mhd && name == "B") return dBdt ? dBdt[0] : nullptr;
  if (mhd && clean && name == "psi") return dpsidt;
  return nullptr;
}

// per-atom results for computes (compute hypdiff/atom divb): Pair::extract, no cast needed
void *PairHypDiffHydro::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "hypdiff_divb") == 0) return mhd ? divb : nullptr;
  return nullptr;
}

void PairHypDiffHydro::grow_hydro()
{
  if (atom->nmax <= hmax) return;
  hmax = atom->nmax;
  memory->destroy(vstate);
  memory->destroy(ustate);
  memory->destroy(vgrad);
  memory->destroy(dudt_hydro);
  memory->create(vstate, hmax, 3, "hypdiff/hydro:vstate");
  memory->create(ustate, hmax, "hypdiff/hydro:ustate");
  memory->create(vgrad, hmax, 10, "hypdiff/hydro:vgrad");
  memory->create(dudt_hydro, hmax, "hypdiff/hydro:dudt");
  if (mhd) {
    memory->destroy(bstate);
    memory->destroy(psistate);
    memory->destroy(bgrad);
    memory->destroy(dBdt);
    memory->destroy(dpsidt);
    memory->destroy(divb);
    memory->create(bstate, hmax, 3, "hypdiff/hydro:bstate");
    memory->create(psistate, hmax, "hypdiff/hydro:psistate");
    memory->create(bgrad, hmax, 9, "hypdiff/hydro:bgrad");
    memory->create(dBdt, hmax, 3, "hypdiff/hydro:dBdt");
    memory->create(dpsidt, hmax, "hypdiff/hydro:dpsidt");
    memory->create(divb, hmax, "hypdiff/hydro:divb");
  }
}

/* ----------------------------------------------------------------------
   1. prepare: the predicted state of the step (fix hypdiff/fluid integrate yes) and its ghosts
------------------------------------------------------------------------- */

void PairHypDiffHydro::prepare_state()
{
  const int nlocal = atom->nlocal;
  double **v = fluid->vpred();
  const double *u = fluid->upred();
  for (int i = 0; i < nlocal; ++i) {
    vstate[i][0] = v[i][0], vstate[i][1] = v[i][1], vstate[i][2] = v[i][2];
    ustate[i] = u[i];
  }
  if (mhd) {
    const double *B = fluid->field_predicted(field_B);
    for (int i = 0; i < nlocal; ++i)
      bstate[i][0] = B[3 * i], bstate[i][1] = B[3 * i + 1], bstate[i][2] = B[3 * i + 2];
    if (clean) {
      const double *psi = fluid->field_predicted(field_psi);
      for (int i = 0; i < nlocal; ++i) psistate[i] = psi[i];
    }
  }
  check_inputs();
  hydro_stage = STAGE_STATE;
  comm->forward_comm(this, comm_state_size());
}

/* ----------------------------------------------------------------------
   the inputs of every pair term, per particle, before any pair term sees them: a bad value on
   one atom spreads to its neighbours in one pass and would be blamed on them. v, u, m, rho and
   h (and B, psi with MHD) finite, u and m positive, and the squares that the pair terms take
   (v^2 in the viscosity, B^2 in the stress, the cleaning energy psi^2) finite. Local atoms: a
   ghost is checked by its owner.
------------------------------------------------------------------------- */

void PairHypDiffHydro::check_inputs()
{
  const int nlocal = atom->nlocal;
  const double *h = fluid->h();
  const double *rho = fluid->rho();
  const auto finite3 = [](const double *a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); };
  const auto sq3 = [](const double *a) { return a[0] * a[0] + a[1] * a[1] + a[2] * a[2]; };
  tagint bad = 0;
  std::string text;
  for (int i = 0; i < nlocal && !bad; ++i) {
    const double *v = vstate[i];
    const double m = mass_of(i);
    if (!finite3(v))
      text = fmt::format("has a non-finite velocity v = ({}, {}, {})", v[0], v[1], v[2]);
    else if (!std::isfinite(sq3(v)))
      text = fmt::format("has a non-finite kinetic energy v^2/2 = inf: v = ({}, {}, {})", v[0], v[1], v[2]);
    else if (!(ustate[i] > 0.0))
      text = fmt::format("needs u > 0 (ideal gas), has u = {}", ustate[i]);
    else if (!std::isfinite(ustate[i]))
      text = fmt::format("has a non-finite thermal energy u = {}", ustate[i]);
    else if (!(m > 0.0) || !std::isfinite(m))
      text = fmt::format("needs a positive finite mass, has m = {}", m);
    else if (!(rho[i] > 0.0) || !std::isfinite(rho[i]))
      text = fmt::format("has a density d_rho = {} that is not positive and finite (mass m = {})", rho[i], m);
    else if (!(h[i] > 0.0) || !std::isfinite(h[i]))
      text = fmt::format("has a smoothing length d_h = {} that is not positive and finite", h[i]);
    else if (mhd && !finite3(bstate[i]))
      text = fmt::format("has a non-finite magnetic field d2_B = ({}, {}, {})", bstate[i][0], bstate[i][1], bstate[i][2]);
    else if (mhd && !std::isfinite(sq3(bstate[i])))
      text = fmt::format("has a non-finite magnetic energy density B^2/2 = inf: d2_B = ({}, {}, {})",
                         bstate[i][0], bstate[i][1], bstate[i][2]);
    else if (mhd && clean && !std::isfinite(psistate[i]))
      text = fmt::format("has a non-finite cleaning field d_psi = psi/c_h = {}", psistate[i]);
    else if (mhd && clean && !std::isfinite(psistate[i] * psistate[i]))
      text = fmt::format("has a non-finite cleaning energy density (psi/c_h)^2/2 = inf: d_psi = {}", psistate[i]);
    if (!text.empty()) bad = atom->tag[i];
  }
  HypDiffUtil::error_if_bad_atom_text(lmp, bad, text, "pair_style hypdiff/hydro");
}

/* ----------------------------------------------------------------------
   2. gradients: one engine pass over v (and B); Balsara f_i, div B, the cleaning rate; ghosts
------------------------------------------------------------------------- */

void PairHypDiffHydro::gradient_pass()
{
  const bool gasoline2 = av_switch == AVSwitch::GASOLINE2;
  const bool need_vgrad = av_switch != AVSwitch::NONE || recon || (mhd && clean);
  const bool moments = correction_requested && folds_correction();
  double *ugrad = channel ? channel->fused_gradient_target() : nullptr;    // grad u~ of a fused channel
  if (!need_vgrad && !mhd && !moments && !ugrad) return;
  const bool lesph = gradient == Gradient::LESPH;
  GradientField fields[5];
  int nf = 0;
  if (need_vgrad) fields[nf++] = {vstate[0], 3, vgrad[0], 10};
  if (mhd) fields[nf++] = {bstate[0], 3, bgrad[0], 9};
  if (moments) {
    xmoment.resize(static_cast<size_t>(atom->nlocal) * 9);
    fields[nf++] = {atom->x[0], 3, xmoment.data(), 9};
  }
  if (gasoline2) {
    // the shock indicator's direction: grad P (P of local and ghost atoms is set by now)
    pgrad.resize(static_cast<size_t>(atom->nlocal) * 3);
    fields[nf++] = {pres.data(), 1, pgrad.data(), 3};
  }
  if (ugrad) fields[nf++] = {ustate, 1, ugrad, 3};
  field_gradients(fields, nf, 0, lesph);
  if (moments) {
    // grad x = sum_j V_j (x_j - x_i) grad_i W_ij = -sum_j V_j w_ij r_ij r_ij^T = C_i^-1, the
    // geometry pass's sum (to round-off; symmetrised, as the eigen solver reads one triangle)
    for (int ii = 0; ii < list->inum; ++ii) {
      const int i = list->ilist[ii];
      const Mat3 G = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&xmoment[9 * static_cast<size_t>(i)]);
      store_correction(i, Mat3(0.5 * (G + G.transpose())));
    }
  }

  const double *h = fluid->h();
  const double *rho = fluid->rho();
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const double c = ideal_gas_sound_speed(ustate[i], gamma);
    double divv = 0.0;
    if (need_vgrad) {
      const Mat3 M = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(vgrad[i]);
      divv = divergence(M);
      vgrad[i][9] = balsara ? balsara_switch(divv, curl(M).norm(), c, h[i]) : 1.0;
    }
    if (mhd) {
      divb[i] = bgrad[i][0] + bgrad[i][4] + bgrad[i][8];
      if (clean) {
        const Vec3 Bi(bstate[i][0], bstate[i][1], bstate[i][2]);
        const double ch = fast_speed(c, Bi, rho[i]);
        dpsidt[i] = cleaning_rate(psistate[i], ch, divb[i], divv, h[i], clean_sigma);
        // the damping (and the expansion term) are explicit decay rates: in the step limit
        const double lambda = cleaning_decay_rate(clean_sigma, ch, h[i], divv);
        if (std::isfinite(lambda)) dt_clean_local = std::min(dt_clean_local, explicit_decay_dt(courant, lambda));
        else if (!bad_decay_atom && std::isfinite(ch) && std::isfinite(divv)) {
          bad_decay_atom = atom->tag[i];
          bad_decay_text = fmt::format("has a non-finite cleaning damping rate clean_sigma c_h/h = {} (clean_sigma "
                                       "= {} is too large; c_h = {}, h = {})", lambda, clean_sigma, ch, h[i]);
        }
      }
    }
  }
  if (mhd && mhd_energy_exact) {
    rho_rate.resize(atom->nlocal);
    for (int ii = 0; ii < list->inum; ++ii) rho_rate[list->ilist[ii]] = kernel_density_rate(list->ilist[ii]);
  }
  if (gasoline2) gasoline2_alpha_pass(h);
  if (need_vgrad || (mhd && recon)) {
    hydro_stage = STAGE_GRADIENTS;
    comm->forward_comm(this, comm_gradient_size());
  }
}

/* ----------------------------------------------------------------------
   d rho_i/dt of the kernel-sum density at the force pass's velocities, with the smoothing
   length's own rate (hdef smooth: N_eff(h_i) = N held, so dh/dt = -(dN/dt at fixed h)/(dN/dh)):
     d rho/dt = sum_j mu_j W'_ij v_ij.rhat_ij + (d rho/d h) dh/dt,   d W/d h = -(3 W + r W')/h,
   mu_j = m_j (density mass) or m_i (density number). hdef count: h is piecewise constant in
   the positions, dh/dt = 0.
------------------------------------------------------------------------- */

double PairHypDiffHydro::kernel_density_rate(int i) const
{
  // the geometry (n_i and the h-derivatives of the kernel sums) is the density pass's
  // (density_dh_requested); here only the velocity sums
  const double hi = fluid->h()[i], H = 2.0 * hi;
  const double mi = mass_of(i);
  const Vec3 vi(vstate[i][0], vstate[i][1], vstate[i][2]);
  double s_mu = 0.0, s_n = 0.0;    // sum mu_j W' v.rhat, sum W' v.rhat
  for_each_in_own_support(i, [&](int j, const Vec3 &rij, double w_r) {
    const double vr = w_r * (vi - Vec3(vstate[j][0], vstate[j][1], vstate[j][2])).dot(rij);    // W' v_ij.rhat
    const double mu = density_number ? mi : mass_of(j);
    s_mu += mu * vr, s_n += vr;
  });
  if (hdef != HDef::SMOOTH) return s_mu;
  const double *d = density_dh.data() + 3 * static_cast<size_t>(i);
  const double n_sum = d[0], n_dh = d[1], rho_dh = d[2];
  // N_eff = (4 pi/3) H^3 n(h): dN/dh = (4 pi/3) (6 H^2 n + H^3 dn/dh), dN/dt|_h = (4 pi/3) H^3 s_n
  const double dhdt = -H * s_n / (6.0 * n_sum + H * n_dh);
  return s_mu + rho_dh * dhdt;
}

/* ----------------------------------------------------------------------
   av_switch gasoline2 (hypdiff_hydro.h): the shock indicator D and D/S of every atom, the
   neighbours' weighted mean R of D/S (ghosts' values by a forward comm), the signal speed, and
   alpha from D, the last evaluation's D (d_shock) and the time since (the step's dt; 0 in the
   set-up evaluation of a run, which keeps alpha). alpha goes to d_alpha (value and predicted
   value: the fluid only carries it) and to the pair loop's factor slot vgrad[i][9].
------------------------------------------------------------------------- */

void PairHypDiffHydro::gasoline2_alpha_pass(const double *h)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  std::vector<double> Dval(nlocal);
  shock_ratio.assign(nall, 0.0);
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const Mat3 M = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(vgrad[i]);
    const Vec3 gP(pgrad[3 * i], pgrad[3 * i + 1], pgrad[3 * i + 2]);
    const ShockIndicator si = gasoline2_shock_indicator(M, gP, av_soft * pres[i] / h[i]);
    Dval[i] = si.D;
    shock_ratio[i] = si.ratio();
  }
  hydro_stage = STAGE_SHOCK;
  comm->forward_comm(this, 1);
  double *alpha = fluid->field_values(field_alpha), *alpha_pred = fluid->field_predicted(field_alpha);
  double *shock = fluid->field_values(field_shock), *shock_pred = fluid->field_predicted(field_shock);
  // the time since the last force evaluation: the step's drift (none in a run's set-up)
  const double dt = update->setupflag ? 0.0 : update->dt;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const double mi = mass_of(i);
    double rsum = mi * shock_ratio[i], wsum = mi;
    double vsig = csnd[i];
    const Vec3 vi(vstate[i][0], vstate[i][1], vstate[i][2]);
    for_each_in_own_support(i, [&](int j, const Vec3 &rij, double) {
      const double r = rij.norm();
      const double w = mass_of(j) * gasoline2_limiter_weight(r, h[i]);
      rsum += w * shock_ratio[j], wsum += w;
      const double vr = (vi - Vec3(vstate[j][0], vstate[j][1], vstate[j][2])).dot(rij) / r;
      vsig = std::max(vsig, 0.5 * (csnd[i] + csnd[j]) - std::min(vr, 0.0));
    });
    const double xi = gasoline2_limiter(rsum / wsum);
    const double a = gasoline2_alpha(alpha[i], Dval[i], shock[i], dt, xi, h[i], vsig, av_alpha_max, av_decay);
    alpha[i] = alpha_pred[i] = a;
    shock[i] = shock_pred[i] = Dval[i];
    vgrad[i][9] = a;
  }
}

/* ----------------------------------------------------------------------
   3. the pair loop over the half list: each pair once, both sides at once (the force on a ghost
   returns with LAMMPS' reverse comm, its du/dt and dB/dt with ours). One instance per variant:
   LESPH (pair gradient with C_i, C_j), RECON (midpoint velocities in the viscosity, midpoint B in
   the resistivity), MHD (stress, induction, cleaning, resistivity, Borve): a scene pays only for
   the terms it declares, with no run-time branch on them inside the loop.
------------------------------------------------------------------------- */

// the modules' instance table: one line per module (hypdiff_module.h)
template <bool LESPH, bool RECON, bool MHD> PairHypDiffHydro::PairLoop PairHypDiffHydro::select_module() const
{
  switch (module) {
    case Module::SHEAR_VISCOSITY: return &PairHypDiffHydro::pair_loop<LESPH, RECON, MHD, ShearViscosity>;
    case Module::DIFFUSION: return &PairHypDiffHydro::pair_loop<LESPH, RECON, MHD, DiffusionChannel>;
    case Module::VISCOSITY_AND_DIFFUSION: return &PairHypDiffHydro::pair_loop<LESPH, RECON, MHD, ViscousChannel>;
    case Module::NONE: break;
  }
  return &PairHypDiffHydro::pair_loop<LESPH, RECON, MHD, NoModule>;
}

template <bool LESPH, bool RECON, bool MHD, class X> void PairHypDiffHydro::pair_loop()
{
  constexpr bool WITH_MODULE = !std::is_same_v<X, NoModule>;
  const X mod = module_instance<X>();
  double *acc = WITH_MODULE ? module_acc.data() : nullptr;
  const int nlocal = atom->nlocal;
  const double *h = fluid->h();
  const double *iH = inv_support.data();
  const double *rho = fluid->rho();
  double **x = atom->x;
  double **f = atom->f;
  const bool use_grad = av_switch != AVSwitch::NONE || recon || (MHD && clean);
  const bool scaled_step = av_switch == AVSwitch::GASOLINE2;    // the step sees the pair's own alpha
  const bool energy_exact = MHD && mhd_energy_exact;
  const bool cleaning = MHD && clean;
  const bool resist = MHD && resist_alpha > 0.0;
  double dtmin = std::numeric_limits<double>::infinity();
  double e_th = 0.0, e_mag = 0.0, vmax = 0.0;
  // u is a specific energy in velocity^2 units (B^2/rho too): the pair terms are in mass
  // velocity^2 (/length); LAMMPS wants energy (/length): mvv2e (1 in lj, si, cgs, micro, nano)
  const double fscale = force->mvv2e;
  // the pairs for a module that shares them (share_pairs_requested)
  const bool share = share_pairs_requested;
  SharedPairs &sp = shared_pairs;
  if (share) {
    sp.first.assign(nlocal, 0);
    sp.num.assign(nlocal, 0);
    sp.j.clear();
    sp.w.clear();
    sp.step = update->ntimestep;
  }
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const double Pi = pres[i], ci = csnd[i], hi = h[i], rhoi = rho[i], mi = mass_of(i), iHi = iH[i];
    const Vec3 vi(vstate[i][0], vstate[i][1], vstate[i][2]);
    Mat3 Mi;
    if constexpr (RECON)
      Mi = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(vgrad[i]);
    const double *Ci = cmat[i];    // packed C_i (LESPH)
    const double fi = use_grad ? vgrad[i][9] : 1.0;
    Vec3 force_i = Vec3::Zero();
    double du_i = 0.0, lambda_i = 0.0;
    // MHD state of i
    Vec3 Bi = Vec3::Zero(), dB_i = Vec3::Zero();
    Mat3 MBi;
    double psi_i = 0.0, Vi = 0.0;
    if constexpr (MHD) {
      Bi = Vec3(bstate[i][0], bstate[i][1], bstate[i][2]);
      if constexpr (RECON) MBi = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(bgrad[i]);
      psi_i = cleaning ? ci * psistate[i] : 0.0;    // psi = c_h psi/c_h, c_h = the fast speed
      Vi = vol[i];
    }
    // the module's sums of i in registers over its pairs (acc_j may be any atom but i)
    double acc_i[X::NACC > 0 ? X::NACC : 1] = {};
    const int npair = interacting_pairs(i, pair_j);
    if (share) {
      sp.first[i] = static_cast<int>(sp.j.size());
      sp.num[i] = npair;
    }
    for (int k = 0; k < npair; ++k) {
      const int j = pair_j[k];
      const Vec3 rij(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
      const double rsq = rij.squaredNorm();
      const double r = std::sqrt(rsq);
      const double wi = 0.5 * kernel.dw_dr_ih(r, iHi) / r, wj = 0.5 * kernel.dw_dr_ih(r, iH[j]) / r;
      if (share) {    // 2 wi = W'(r, h_i)/r to the bit (a power of 2)
        sp.j.push_back(j);
        sp.w.push_back(2.0 * wi);
        sp.w.push_back(2.0 * wj);
      }
      // the pair gradient; with MHD from its one-sided parts, which the cleaning needs apart
      PairGradientParts parts;
      Vec3 gbar;
      if constexpr (MHD || X::PARTS) {
        parts = pair_gradient_parts<LESPH>(Ci, cmat[j], rij);
        gbar = parts.gbar(wi, wj);
      } else {
        gbar = pair_gradient<LESPH>(wi, Ci, wj, cmat[j], rij);
      }
      const Vec3 vj(vstate[j][0], vstate[j][1], vstate[j][2]);
      const Vec3 vij = vi - vj;
      const double hbar = 0.5 * (hi + h[j]);
      double vr = vij.dot(rij);
      if constexpr (RECON) {
        if (vr < 0.0) {
          const Mat3 Mj = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(vgrad[j]);
          vr = reconstructed_velocity_difference(vi, vj, Mi, Mj, rij).dot(rij);
        }
      }
      const double mu = av_mu(hbar, vr, rsq);
      const double cj = csnd[j];
      double visc = 0.0, fbar = 1.0;
      if (mu < 0.0) {
        const double fj = use_grad ? vgrad[j][9] : 1.0;
        fbar = 0.5 * (fi + fj);
        visc = av_pi(mu, 0.5 * (ci + cj), 0.5 * (rhoi + rho[j]), av_alpha, av_beta, fbar);
      }
      vmax = std::max(vmax, visc);    // overflow check (check_overflow)
      const double mj = mass_of(j);
      const HydroPairBoth p = hydro_pair_both(mi, mj, rhoi, rho[j], Pi, pres[j], vij, gbar, visc);
      Vec3 fpair = p.f_i;
      du_i += p.du_i;
      dudt_hydro[j] += p.du_j;
      if constexpr (WITH_MODULE) {
        // the module sees the visit's geometry and state, computed once above
        const PairVisit visit{rij, r, wi, wj, gbar, hbar, vij, mi, mj, rhoi, rho[j], i, j, X::PARTS ? &parts : nullptr};
        PairTerms t;
        mod.pair(visit, t, acc_i, acc + static_cast<size_t>(j) * X::NACC);
        fpair += t.f_i;
        du_i += t.du_i;
        dudt_hydro[j] += t.du_j;
      }
      if constexpr (MHD) {
        const Vec3 Bj(bstate[j][0], bstate[j][1], bstate[j][2]);
        const double Vj = vol[j];
        const MHDPairBoth m = mhd_pair_both(Vi, Vj, Bi, Bj, vij, gbar);
        fpair += m.f_i;
        if (energy_exact) {
          // -B^2/(2 rho^2) times the GDSPH density rate rho sum_j V_j v_ij.gbar, of both sides
          const double vg = vij.dot(gbar);
          du_i -= 0.5 * Bi.squaredNorm() * inv_rho[i] * Vj * vg;
          dudt_hydro[j] -= 0.5 * Bj.squaredNorm() * inv_rho[j] * Vi * vg;
        }
        Vec3 dB_j = m.dB_j;
        dB_i += m.dB_i;
        if (tensile) {
          const TensilePair t = tensile_correction_both(Vi, Vj, Bi, Bj, gbar, fbeta[i], fbeta[j]);
          force_i += t.f_i;
          f[j][0] += fscale * t.f_j(0), f[j][1] += fscale * t.f_j(1), f[j][2] += fscale * t.f_j(2);
        }
        if (cleaning) {
          // the own gradients g_i = C_i grad_i W(h_i), g_j = C_j grad_i W(h_j): gbar = (g_i + g_j)/2
          const CleaningPair c = cleaning_pair_both(Vi, Vj, psi_i, cj * psistate[j], (2.0 * wi) * parts.Ci_r,
                                                    (2.0 * wj) * parts.Cj_r);
          dB_i += c.dB_i;
          dB_j += c.dB_j;
        }
        if (resist) {
          const double vsig = resist_speed == ResistSpeed::CROSS ? resistivity_speed_cross(vij, rij, r)
                                                                 : 0.5 * (ci + cj);
          const Vec3 dB = Bi - Bj;
          Vec3 dBs = dB;
          if constexpr (RECON) {
            const Mat3 MBj = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(bgrad[j]);
            dBs = reconstructed_field_jump(Bi, Bj, MBi, MBj, rij);
          }
          // rhat . [grad_i W(h_i) + grad_i W(h_j)]/2 = (w_i + w_j) r  (<= 0)
          const ResistivityPair rp =
              resistivity_pair_both(Vi, Vj, inv_rho[i], inv_rho[j], resist_alpha, vsig, (wi + wj) * r, dB, dBs);
          dB_i += rp.dB_i;
          dB_j += rp.dB_j;
          du_i += rp.du_i;
          dudt_hydro[j] += rp.du_j;
          lambda_i += Vj * rp.rate;
          resist_rate[j] += Vi * rp.rate;
        }
        dBdt[j][0] += dB_j(0), dBdt[j][1] += dB_j(1), dBdt[j][2] += dB_j(2);
      }
      force_i += fpair;
      f[j][0] -= fscale * fpair(0), f[j][1] -= fscale * fpair(1), f[j][2] -= fscale * fpair(2);
      // the pair's virial (thermo press, compute pressure, stress/atom); the force is not
      // central with LESPH gradients or the Maxwell stress (the Borve correction is not a pair
      // force and is left out of the virial)
      if (vflag_either)
        ev_tally_xyz(i, j, nlocal, 1, 0.0, 0.0, fscale * fpair(0), fscale * fpair(1), fscale * fpair(2),
                     rij(0), rij(1), rij(2));
      dtmin = std::min(dtmin, scaled_step ? pair_courant_dt(courant, hbar, ci, cj, mu, fbar * av_alpha, fbar * av_beta)
                                          : pair_courant_dt(courant, hbar, ci, cj, mu, av_alpha, av_beta));
    }
    f[i][0] += fscale * force_i(0), f[i][1] += fscale * force_i(1), f[i][2] += fscale * force_i(2);
    if constexpr (WITH_MODULE)
      for (int a = 0; a < X::NACC; ++a) acc[static_cast<size_t>(i) * X::NACC + a] += acc_i[a];
    if constexpr (MHD) {
      // ... and +B^2/(2 rho^2) times the kernel-sum density's own rate
      if (energy_exact) du_i += 0.5 * Bi.squaredNorm() * inv_rho[i] * inv_rho[i] * rho_rate[i];
    }
    dudt_hydro[i] += du_i;
    // the pair's energy is the thermal energy m_i u_i (+ the magnetic m_i B_i^2/(2 rho_i)) of the
    // force pass's state (the predicted values of fix hypdiff/fluid integrate yes), so that
    // thermo etotal = kinetic + thermal + magnetic
    double e_i = mi * ustate[i];
    e_th += e_i;
    if constexpr (MHD) {
      dBdt[i][0] += dB_i(0), dBdt[i][1] += dB_i(1), dBdt[i][2] += dB_i(2);
      if (resist) resist_rate[i] += lambda_i;
      const double em = mi * magnetic_energy_density(Bi) / rhoi;
      e_mag += em;
      e_i += em;
    }
    if (eflag_global) eng_vdwl += fscale * e_i;
    if (eflag_atom) eatom[i] += fscale * e_i;
  }
  pvector[0] = fscale * e_th;
  pvector[1] = fscale * e_mag;
  dt_courant_local = dtmin;
  visc_max = vmax;
}

/* ----------------------------------------------------------------------
   after the pair loop: a signal speed, rate or step limit that is not finite (a huge gamma,
   av_alpha, av_beta, clean_sigma, resist_alpha, or an absurd but finite value of one atom) would
   give a zero step limit, which leaves the step where it was, and end in a misleading cutoff
   error or lost atoms. Report the keyword, or the atom whose value overflows a pair term, the
   quantity and its value (diagnose_pairs), not the neighbour it spoiled.
------------------------------------------------------------------------- */

// the module's explicit step limit from its sums of local atoms; a rate that is not finite (nu
// too large for the state) is named on its atom
template <class X> void PairHypDiffHydro::module_step_limit(const double *h)
{
  const X mod = module_instance<X>();
  for (int i = 0; i < atom->nlocal; ++i) {
    const double *a = module_acc.data() + static_cast<size_t>(i) * X::NACC;
    const double dt = mod.step_limit(a, h[i], courant);
    if ((!std::isfinite(a[0]) || !(dt > 0.0)) && !bad_decay_atom) {
      bad_decay_atom = atom->tag[i];
      bad_decay_text = fmt::format("has a non-finite physical viscosity rate sum_j c_ij = {} (nu = {} is too "
                                   "large for the state)", a[0], shear_viscosity.nu);
    }
    dt_module_local = std::min(dt_module_local, dt);
  }
}

void PairHypDiffHydro::check_overflow()
{
  const int nlocal = atom->nlocal;
  double **f = atom->f;
  // an explicit decay rate that overflows (found where the step limit is made)
  HypDiffUtil::error_if_bad_atom_text(lmp, bad_decay_atom, bad_decay_text, "pair_style hypdiff/hydro");
  tagint bad = 0;
  int bad_q = -1;
  std::string text;
  for (int i = 0; i < nlocal && !bad; ++i) {
    const double fn = std::sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]);
    if (!std::isfinite(fn))
      bad_q = RATE_FORCE, text = fmt::format("gets a non-finite force f = ({}, {}, {})", f[i][0], f[i][1], f[i][2]);
    else if (!std::isfinite(dudt_hydro[i]))
      bad_q = RATE_U, text = fmt::format("gets a non-finite du/dt = {} (|f| = {})", dudt_hydro[i], fn);
    else if (mhd && !(std::isfinite(dBdt[i][0]) && std::isfinite(dBdt[i][1]) && std::isfinite(dBdt[i][2])))
      bad_q = RATE_B, text = fmt::format("gets a non-finite dB/dt = ({}, {}, {})", dBdt[i][0], dBdt[i][1], dBdt[i][2]);
    else if (mhd && clean && !std::isfinite(dpsidt[i]))
      bad_q = RATE_PSI, text = fmt::format("gets a non-finite d(psi/c_h)/dt = {} (div B = {}, c_h = {})",
                                           dpsidt[i], divb[i], csnd[i]);
    if (bad_q >= 0) bad = atom->tag[i];
  }
  int flags[3] = {bad ? 1 : 0, !(dt_courant_local > 0.0) ? 1 : 0, std::isfinite(visc_max) ? 0 : 1};
  int any[3];
  MPI_Allreduce(flags, any, 3, MPI_INT, MPI_MAX, world);
  if (!(any[0] || any[1] || any[2])) return;
  // the atom with the non-finite rate that the diagnosis explains when no single term overflows:
  // the smallest such id, and which rate
  const tagint none = MAXTAGINT;
  tagint mine = bad ? bad : none, target;
  MPI_Allreduce(&mine, &target, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  int q = (bad && bad == target) ? bad_q : -1, target_q;
  MPI_Allreduce(&q, &target_q, 1, MPI_INT, MPI_MAX, world);
  diagnose(target == none ? 0 : target, target_q);
  // nothing to blame on one pair term
  HypDiffUtil::error_if_bad_atom_text(lmp, bad, text + " (u, v" + std::string(mhd ? ", B or psi" : " or the masses") +
                                      " too large?)", "pair_style hypdiff/hydro");
  error->all(FLERR, "pair_style hypdiff/hydro: the Courant step limit is not > 0 (a signal speed or the "
             "viscosity overflows: gamma = {}, av_alpha = {}, av_beta = {})", gamma, av_alpha, av_beta);
}

/* ----------------------------------------------------------------------
   at the setup of a run: a clean_sigma or resist_alpha whose step limit is far below the pair
   Courant step makes the run crawl (every value is stable: the limit follows it); say so once
------------------------------------------------------------------------- */

void PairHypDiffHydro::warn_decay_limits()
{
  double loc[3] = {dt_courant_local, dt_clean_local, dt_resist_local}, all[3];
  MPI_Allreduce(loc, all, 3, MPI_DOUBLE, MPI_MIN, world);
  if (comm->me != 0 || !std::isfinite(all[0])) return;
  if (all[1] < 0.01 * all[0])
    error->warning(FLERR, "pair_style hypdiff/hydro: the cleaning damping clean_sigma = {} limits the step to {}, "
                   "{:.3g} times below the pair Courant step {}", clean_sigma, all[1], all[0] / all[1], all[0]);
  if (all[2] < 0.01 * all[0])
    error->warning(FLERR, "pair_style hypdiff/hydro: the artificial resistivity resist_alpha = {} limits the step "
                   "to {}, {:.3g} times below the pair Courant step {}", resist_alpha, all[2], all[0] / all[2], all[0]);
}

/* ----------------------------------------------------------------------
   the rare path after a failure: every pair term of the force pass again, each on its own. The
   first one that is not finite is explained; if none is (their sum over the neighbours
   overflows), the largest contribution to the non-finite rate of the target atom is. A term is
   blamed on a keyword when it is finite (or 1e3 times smaller) with the keyword's default
   (av_alpha, av_beta, resist_alpha), else on the atom of the pair with the larger value of the
   quantity the term overflows on (v, the signal speed from u or B, u and rho, B, psi), named
   with its value. Per atom first: div B and the velocity gradient (Balsara factor) of an atom
   overflow on the largest field of its neighbourhood, and so does a d(psi/c_h)/dt.
------------------------------------------------------------------------- */

std::string PairHypDiffHydro::describe_speed(int a) const
{
  const double *rho = fluid->rho();
  const double cs = ideal_gas_sound_speed(ustate[a], gamma);
  if (mhd) {
    const double va2 = alfven_speed_sq(Vec3(bstate[a][0], bstate[a][1], bstate[a][2]), rho[a]);
    if (!(va2 <= cs * cs))
      return fmt::format("has a fast magnetosonic speed c = {} from its magnetic field d2_B = ({}, {}, {}) and "
                         "density d_rho = {} (mass {})", csnd[a], bstate[a][0], bstate[a][1], bstate[a][2], rho[a],
                         mass_of(a));
  }
  return fmt::format("has a sound speed c_s = {} from u = {} (gamma = {}, d_rho = {})", cs, ustate[a], gamma, rho[a]);
}

void PairHypDiffHydro::diagnose(tagint target, int target_q)
{
  const bool lesph = gradient == Gradient::LESPH;
  if (lesph) {
    if (recon) mhd ? diagnose_pairs<true, true, true>(target, target_q) : diagnose_pairs<true, true, false>(target, target_q);
    else mhd ? diagnose_pairs<true, false, true>(target, target_q) : diagnose_pairs<true, false, false>(target, target_q);
  } else {
    if (recon) mhd ? diagnose_pairs<false, true, true>(target, target_q) : diagnose_pairs<false, true, false>(target, target_q);
    else mhd ? diagnose_pairs<false, false, true>(target, target_q) : diagnose_pairs<false, false, false>(target, target_q);
  }
}

namespace {
// the largest |component| (inf for NaN): no overflow in a norm of huge finite values
double magnitude(double a) { return std::isnan(a) ? std::numeric_limits<double>::infinity() : std::fabs(a); }
double magnitude(const Vec3 &a) { return std::max({magnitude(a(0)), magnitude(a(1)), magnitude(a(2))}); }
}    // namespace

template <bool LESPH, bool RECON, bool MHD> void PairHypDiffHydro::diagnose_pairs(tagint target, int target_q)
{
  constexpr double INF = std::numeric_limits<double>::infinity();
  const double *h = fluid->h();
  const double *rho = fluid->rho();
  double **x = atom->x;
  const tagint *tag = atom->tag;
  const bool use_grad = balsara || recon || (MHD && clean);
  const auto vstr = [](double **a, int i) { return fmt::format("({}, {}, {})", a[i][0], a[i][1], a[i][2]); };
  const auto vmag = [](double **a, int i) { return magnitude(Vec3(a[i][0], a[i][1], a[i][2])); };
  tagint bad = 0;
  std::string text;

  // ---- per atom: div B, the velocity gradient, d(psi/c_h)/dt ----
  const int tl = target ? atom->map(target) : -1;
  for (int ii = 0; ii < list->inum && !bad; ++ii) {
    const int i = list->ilist[ii];
    const bool bad_divb = MHD && !std::isfinite(divb[i]);
    const bool bad_vgrad = use_grad && !std::isfinite(vgrad[i][9]);
    const bool bad_psi = MHD && clean && i == tl && target_q == RATE_PSI;
    if (!bad_divb && !bad_vgrad && !bad_psi) continue;
    const bool field = bad_divb || bad_psi;
    int a = i;
    double qa = field ? vmag(bstate, i) : vmag(vstate, i);
    for (int k = 0; k < list->numneigh[i]; ++k) {
      const int j = list->firstneigh[i][k] & NEIGHMASK;
      const double qj = field ? vmag(bstate, j) : vmag(vstate, j);
      if (qj > qa) a = j, qa = qj;
    }
    bad = tag[a];
    if (bad_divb)
      text = fmt::format("has a magnetic field d2_B = {} for which div B of atom {} overflows (div B = {})",
                         vstr(bstate, a), tag[i], divb[i]);
    else if (bad_vgrad)
      text = fmt::format("has a velocity v = {} for which the velocity gradient of atom {} overflows (Balsara "
                         "factor {})", vstr(vstate, a), tag[i], vgrad[i][9]);
    else
      text = fmt::format("has a magnetic field d2_B = {} for which the cleaning rate c_h div B of atom {} overflows "
                         "(d(psi/c_h)/dt = {}, div B = {}, c_h = {})", vstr(bstate, a), tag[i], dpsidt[i], divb[i],
                         csnd[i]);
  }
  HypDiffUtil::error_if_bad_atom_text(lmp, bad, text, "pair_style hypdiff/hydro");

  // ---- the pair terms ----
  // for each pair: the terms' magnitudes; the first non-finite term (rank order), and the
  // largest contribution to the target atom's non-finite rate
  struct Found {
    int term = -1, i = -1, j = -1;
    bool param = false;    // the keyword, not a value
    double mag = -1.0;
  } first, largest;
  const double alpha1 = std::min(av_alpha, 1.0), beta1 = std::min(av_beta, 2.0);
  for (int ii = 0; ii < list->inum && first.term < 0; ++ii) {
    const int i = list->ilist[ii];
    const double hi = h[i], rhoi = rho[i], mi = mass_of(i), ci = csnd[i];
    const Vec3 vi(vstate[i][0], vstate[i][1], vstate[i][2]);
    const double fi = use_grad ? vgrad[i][9] : 1.0;
    const int npair = interacting_pairs(i, pair_j);
    for (int k = 0; k < npair && first.term < 0; ++k) {
      const int j = pair_j[k];
      const int side = (target && tag[i] == target) ? 0 : (target && tag[j] == target) ? 1 : -1;
      const Vec3 rij(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
      const double rsq = rij.squaredNorm(), r = std::sqrt(rsq);
      const double wi = 0.5 * kernel.dw_dr(r, hi) / r, wj = 0.5 * kernel.dw_dr(r, h[j]) / r;
      PairGradientParts parts;
      Vec3 gbar;
      if constexpr (MHD) {
        parts = pair_gradient_parts<LESPH>(cmat[i], cmat[j], rij);
        gbar = parts.gbar(wi, wj);
      } else {
        gbar = pair_gradient<LESPH>(wi, cmat[i], wj, cmat[j], rij);
      }
      const Vec3 vj(vstate[j][0], vstate[j][1], vstate[j][2]);
      const Vec3 vij = vi - vj;
      const double hbar = 0.5 * (hi + h[j]), mj = mass_of(j), cj = csnd[j];
      // term: magnitude of all its outputs (inf if one is not finite), its contribution to the
      // target's rate (side 0: i, 1: j), and whether the keyword's default makes it finite/small
      const auto note = [&](int term, double all, double contrib, double all_default) {
        const bool param = all_default < INF && (!(all < INF) || 1e3 * all_default < all);
        if (!(all < INF) && first.term < 0) first = {term, i, j, param, all};
        if (side >= 0 && contrib > largest.mag) largest = {term, i, j, param, contrib};
      };
      if (!(magnitude(gbar) < INF)) {
        note(TERM_GRADIENT, INF, INF, INF);
        break;
      }
      const HydroPairBoth p0 = hydro_pair_both(mi, mj, rhoi, rho[j], pres[i], pres[j], vij, gbar, 0.0);
      {
        const double all = std::max({magnitude(p0.f_i), magnitude(p0.du_i), magnitude(p0.du_j)});
        const double c = target_q == RATE_FORCE ? magnitude(p0.f_i) : target_q == RATE_U ? magnitude(side ? p0.du_j : p0.du_i) : -1.0;
        note(TERM_PRESSURE, all, c, INF);
      }
      double vr = vij.dot(rij);
      if constexpr (RECON) {
        if (vr < 0.0) {
          const Mat3 Mi = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(vgrad[i]);
          const Mat3 Mj = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(vgrad[j]);
          vr = reconstructed_velocity_difference(vi, vj, Mi, Mj, rij).dot(rij);
        }
      }
      const double mu = av_mu(hbar, vr, rsq);
      if (mu < 0.0 || !std::isfinite(mu)) {
        const double fbar = 0.5 * (fi + (use_grad ? vgrad[j][9] : 1.0));
        const double cbar = 0.5 * (ci + cj), rhobar = 0.5 * (rhoi + rho[j]);
        const auto visc_term = [&](double alpha, double beta, double &contrib) {
          const double visc = av_pi(mu, cbar, rhobar, alpha, beta, fbar);
          const HydroPairBoth p = hydro_pair_both(mi, mj, rhoi, rho[j], pres[i], pres[j], vij, gbar, visc);
          const Vec3 fv = p.f_i - p0.f_i;
          const double dui = p.du_i - p0.du_i, duj = p.du_j - p0.du_j;
          contrib = target_q == RATE_FORCE ? magnitude(fv) : target_q == RATE_U ? magnitude(side ? duj : dui) : -1.0;
          return std::max({magnitude(visc), magnitude(fv), magnitude(dui), magnitude(duj)});
        };
        double c, c1;
        const double all = visc_term(av_alpha, av_beta, c);
        const double all1 = (alpha1 < av_alpha || beta1 < av_beta) ? visc_term(alpha1, beta1, c1) : INF;
        note(TERM_VISCOSITY, all, c, all1);
        if (first.term == TERM_VISCOSITY || (largest.term == TERM_VISCOSITY && largest.i == i && largest.j == j))
          visc_quadratic = !(av_beta * mu * mu < av_alpha * cbar * std::fabs(mu));
      }
      if constexpr (MHD) {
        const Vec3 Bi(bstate[i][0], bstate[i][1], bstate[i][2]), Bj(bstate[j][0], bstate[j][1], bstate[j][2]);
        const double Vi = vol[i], Vj = vol[j];
        const MHDPairBoth m = mhd_pair_both(Vi, Vj, Bi, Bj, vij, gbar);
        note(TERM_STRESS, magnitude(m.f_i), target_q == RATE_FORCE ? magnitude(m.f_i) : -1.0, INF);
        note(TERM_INDUCTION, std::max(magnitude(m.dB_i), magnitude(m.dB_j)),
             target_q == RATE_B ? magnitude(side ? m.dB_j : m.dB_i) : -1.0, INF);
        if (tensile) {
          const TensilePair t = tensile_correction_both(Vi, Vj, Bi, Bj, gbar, fbeta[i], fbeta[j]);
          note(TERM_TENSILE, std::max(magnitude(t.f_i), magnitude(t.f_j)),
               target_q == RATE_FORCE ? magnitude(side ? t.f_j : t.f_i) : -1.0, INF);
        }
        if (clean) {
          const CleaningPair c = cleaning_pair_both(Vi, Vj, ci * psistate[i], cj * psistate[j],
                                                    (2.0 * wi) * parts.Ci_r, (2.0 * wj) * parts.Cj_r);
          note(TERM_CLEANING, std::max(magnitude(c.dB_i), magnitude(c.dB_j)),
               target_q == RATE_B ? magnitude(side ? c.dB_j : c.dB_i) : -1.0, INF);
        }
        if (resist_alpha > 0.0) {
          const double vsig = resist_speed == ResistSpeed::CROSS ? resistivity_speed_cross(vij, rij, r) : 0.5 * (ci + cj);
          const Vec3 dB = Bi - Bj;
          const auto res_term = [&](double alpha, double &contrib) {
            const ResistivityPair rp =
                resistivity_pair_both(Vi, Vj, inv_rho[i], inv_rho[j], alpha, vsig, (wi + wj) * r, dB, dB);
            contrib = target_q == RATE_B ? magnitude(side ? rp.dB_j : rp.dB_i)
                : target_q == RATE_U     ? magnitude(side ? rp.du_j : rp.du_i)
                                         : -1.0;
            return std::max({magnitude(rp.dB_i), magnitude(rp.dB_j), magnitude(rp.du_i), magnitude(rp.du_j),
                             magnitude(rp.rate)});
          };
          double c, c1;
          const double all = res_term(resist_alpha, c);
          note(TERM_RESISTIVITY, all, c, resist_alpha > 1.0 ? res_term(1.0, c1) : INF);
        }
      }
    }
  }

  // ---- the culprit of a term ----
  // The term's candidate quantities (its primary one first), each per atom as a magnitude with
  // a floor that keeps a legitimately small value (v = 0, B = 0) from looking extreme: the
  // quantity whose ratio between the two atoms is the largest names the culprit, the atom of the
  // pair whose value is not typical of its neighbourhood (within 1e3 of the median over i's
  // neighbours; i is local, its full list is at hand). Below a ratio 1e3 the pair is alike (a
  // uniform huge B): the primary quantity of atom i.
  enum { Q_V, Q_C, Q_U, Q_RHO, Q_M, Q_B, Q_PSI };
  const auto qval = [&](int qk, int a) {
    switch (qk) {
      case Q_V: return vmag(vstate, a);
      case Q_C: return csnd[a];
      case Q_U: return ustate[a];
      case Q_RHO: return 1.0 / rho[a];
      case Q_M: return mass_of(a);
      case Q_B: return vmag(bstate, a);
      default: return std::fabs(csnd[a] * psistate[a]);
    }
  };
  const auto ratio = [](double a, double b, double floor) {
    const double hi = std::max(magnitude(a), magnitude(b)), lo = std::max(std::min(magnitude(a), magnitude(b)), floor);
    return lo > 0.0 ? hi / lo : (hi > 0.0 ? INF : 1.0);
  };
  const auto describe = [&](int qk, int a) -> std::string {
    switch (qk) {
      case Q_V: return fmt::format("has a velocity v = {}", vstr(vstate, a));
      case Q_C: return describe_speed(a);
      case Q_U: return fmt::format("has u = {} (d_rho = {}, P/rho^2 = {})", ustate[a], rho[a], pres[a] / (rho[a] * rho[a]));
      case Q_RHO: return fmt::format("has a density d_rho = {} (mass {})", rho[a], mass_of(a));
      case Q_M: return fmt::format("has a mass m = {} (d_rho = {})", mass_of(a), rho[a]);
      case Q_B: return fmt::format("has a magnetic field d2_B = {} (d_rho = {})", vstr(bstate, a), rho[a]);
      default:
        return fmt::format("has a cleaning field psi = c_h d_psi = {} (d_psi = {}, c_h = {})", csnd[a] * psistate[a],
                           psistate[a], csnd[a]);
    }
  };
  const auto value_of = [&](int qk, int a) -> std::string {
    switch (qk) {
      case Q_V: return "v = " + vstr(vstate, a);
      case Q_C: return fmt::format("c = {}", csnd[a]);
      case Q_U: return fmt::format("u = {}", ustate[a]);
      case Q_RHO: return fmt::format("d_rho = {}", rho[a]);
      case Q_M: return fmt::format("m = {}", mass_of(a));
      case Q_B: return "d2_B = " + vstr(bstate, a);
      default: return fmt::format("psi = {}", csnd[a] * psistate[a]);
    }
  };
  const auto blame = [&](int i, int j, std::initializer_list<int> cands, const char *term, const std::string &how) {
    // the floors from the smaller sound speed and density of the pair (an outlier's own fast
    // speed or density would hide it)
    const double cbar = std::min(ideal_gas_sound_speed(ustate[i], gamma), ideal_gas_sound_speed(ustate[j], gamma));
    const double sr = std::sqrt(std::min(rho[i], rho[j]));
    const auto floor_of = [&](int qk) {
      return qk == Q_V ? cbar : qk == Q_B ? sr * cbar : qk == Q_PSI ? sr * cbar * cbar : 0.0;
    };
    int best = *cands.begin();
    double rbest = 0.0;
    for (int qk : cands) {
      const double rq = ratio(qval(qk, i), qval(qk, j), floor_of(qk));
      if (rq > rbest) best = qk, rbest = rq;
    }
    int a = i;
    if (rbest >= 1e3) {
      std::vector<double> qn;
      for (int k = 0; k < list->numneigh[i]; ++k) qn.push_back(qval(best, list->firstneigh[i][k] & NEIGHMASK));
      if (!qn.empty()) {
        std::nth_element(qn.begin(), qn.begin() + qn.size() / 2, qn.end());
        if (ratio(qval(best, i), qn[qn.size() / 2], floor_of(best)) < 1e3) a = j;
      }
    } else
      best = *cands.begin();
    const int b = a == i ? j : i;
    bad = tag[a];
    text = describe(best, a) + fmt::format(" for which the {} with atom {} ({}) {}", term, tag[b], value_of(best, b), how);
  };
  const auto explain = [&](const Found &fd, const std::string &how) {
    const int i = fd.i, j = fd.j;
    const Vec3 vij(vstate[i][0] - vstate[j][0], vstate[i][1] - vstate[j][1], vstate[i][2] - vstate[j][2]);
    double va = 0.0;
    if (MHD)
      va = std::sqrt(std::max(alfven_speed_sq(Vec3(bstate[i][0], bstate[i][1], bstate[i][2]), rho[i]),
                              alfven_speed_sq(Vec3(bstate[j][0], bstate[j][1], bstate[j][2]), rho[j])));
    switch (fd.term) {
      case TERM_GRADIENT:
        bad = tag[i];
        text = fmt::format("has a non-finite pair gradient with atom {} (h = {}, {})", tag[j], h[i], h[j]);
        break;
      case TERM_PRESSURE: blame(i, j, {Q_U, Q_RHO, Q_M}, "pressure force", how); break;
      case TERM_VISCOSITY:
        if (fd.param) {
          bad = tag[i];
          text = fmt::format("gets a non-finite rate (the artificial viscosity overflows: av_alpha = {} or av_beta "
                             "= {} is too large) in its pair with atom {}", av_alpha, av_beta, tag[j]);
        } else if (visc_quadratic)    // beta mu^2, |mu| ~ |v_ij|
          blame(i, j, {Q_V, Q_C, Q_RHO, Q_M}, "artificial viscosity", how);
        else
          blame(i, j, {Q_C, Q_V, Q_RHO, Q_M}, "artificial viscosity", how);
        break;
      case TERM_STRESS: blame(i, j, {Q_B, Q_RHO, Q_M}, "Maxwell stress", how); break;
      case TERM_TENSILE: blame(i, j, {Q_B, Q_RHO, Q_M}, "Borve correction", how); break;
      case TERM_INDUCTION:
        if (vij.norm() > va) blame(i, j, {Q_V, Q_B, Q_RHO, Q_M}, "induction", how);
        else blame(i, j, {Q_B, Q_V, Q_RHO, Q_M}, "induction", how);
        break;
      case TERM_CLEANING: blame(i, j, {Q_PSI, Q_RHO, Q_M}, "cleaning term", how); break;
      case TERM_RESISTIVITY:
        if (fd.param) {
          bad = tag[i];
          text = fmt::format("gets a non-finite rate (the artificial resistivity overflows: resist_alpha = {} is too "
                             "large) in its pair with atom {}", resist_alpha, tag[j]);
        } else if (resist_speed == ResistSpeed::CROSS && vij.norm() > va)
          blame(i, j, {Q_V, Q_B, Q_RHO, Q_M}, "artificial resistivity", how);
        else
          blame(i, j, {Q_B, resist_speed == ResistSpeed::CROSS ? Q_V : Q_C, Q_RHO, Q_M}, "artificial resistivity", how);
        break;
      default: break;
    }
  };
  if (first.term >= 0) explain(first, "overflows");
  HypDiffUtil::error_if_bad_atom_text(lmp, bad, text, "pair_style hypdiff/hydro");
  // no single term overflows: the largest contribution to the target's rate
  double all_mag;
  MPI_Allreduce(&largest.mag, &all_mag, 1, MPI_DOUBLE, MPI_MAX, world);
  if (!(all_mag > 0.0)) return;
  if (largest.term >= 0 && largest.mag == all_mag)
    explain(largest, fmt::format("is the largest term of the non-finite {} of atom {} (no single pair term "
                                 "overflows, their sum does: {})", target_q == RATE_FORCE ? "force" : target_q == RATE_U
                                 ? "du/dt" : "dB/dt", target, fmt::format("{:.3g}", largest.mag)));
  HypDiffUtil::error_if_bad_atom_text(lmp, bad, text, "pair_style hypdiff/hydro");
}

void PairHypDiffHydro::force_pass(int, int)
{
  // ev_init() ran in the engine's compute(): eflag_*/vflag_* and evflag are set
  grow_hydro();
  dt_clean_local = dt_resist_local = std::numeric_limits<double>::infinity();
  bad_decay_atom = 0;
  bad_decay_text.clear();
  prepare_state();

  // P and the signal speed (c_s; the fast magnetosonic speed with MHD) once per atom, local and
  // ghost; the rates start at zero for all of them (ghost parts return by reverse comm)
  const double *rho = fluid->rho();
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double *h = fluid->h();
  pres.resize(nall);
  csnd.resize(nall);
  inv_support.resize(nall);
  for (int i = 0; i < nall; ++i) {
    inv_support[i] = 0.5 / h[i];    // 1/H: the kernel slopes of the pair loop divide nothing
    pres[i] = ideal_gas_pressure(rho[i], ustate[i], gamma);
    csnd[i] = ideal_gas_sound_speed(ustate[i], gamma);
    dudt_hydro[i] = 0.0;
  }
  if (mhd) {
    // per atom once, so that the MHD pair terms have no division: V = m/rho, 1/rho, f(beta)
    vol.resize(nall);
    inv_rho.resize(nall);
    fbeta.resize(nall);
    for (int i = 0; i < nall; ++i) {
      const Vec3 B(bstate[i][0], bstate[i][1], bstate[i][2]);
      csnd[i] = fast_speed(csnd[i], B, rho[i]);
      inv_rho[i] = 1.0 / rho[i];
      vol[i] = mass_of(i) * inv_rho[i];
      fbeta[i] = tensile ? tensile_factor(pres[i], B.squaredNorm()) : 0.0;
      dBdt[i][0] = dBdt[i][1] = dBdt[i][2] = 0.0;
    }
    if (resist_alpha > 0.0) resist_rate.assign(nall, 0.0);
  }
  // a signal speed that overflows (gamma, u or B too large): every pair term of the atom would
  {
    tagint bad = 0;
    std::string text;
    for (int i = 0; i < nlocal && !bad; ++i) {
      if (std::isfinite(csnd[i])) continue;
      bad = atom->tag[i];
      if (!std::isfinite(ideal_gas_sound_speed(ustate[i], gamma)))
        text = fmt::format("has a non-finite signal speed (gamma = {}{}); gamma (or u) is too large: c_s = {} "
                           "(u = {})", gamma, mhd ? ", mhd yes" : "", csnd[i], ustate[i]);
      else
        text = fmt::format("has a non-finite fast magnetosonic speed sqrt(c_s^2 + B^2/rho) = {}: d2_B = ({}, {}, "
                           "{}), d_rho = {} (mass {})", csnd[i], bstate[i][0], bstate[i][1], bstate[i][2], rho[i],
                           mass_of(i));
    }
    HypDiffUtil::error_if_bad_atom_text(lmp, bad, text, "pair_style hypdiff/hydro");
  }
  gradient_pass();

  // a fused channel's per-atom inputs (its ghosts in one forward comm of the fix)
  if (channel) channel->fused_prepare(diffusion_module, ustate, gradient == Gradient::LESPH);
  if (module_nacc() > 0) module_acc.assign(static_cast<size_t>(nall) * module_nacc(), 0.0);
  (this->*pair_loop_fn)();
  comm->reverse_comm(this);
  // the channel's sums in each atom's record of the loop's module (behind the viscosity's in a pack)
  if (channel)
    channel->fused_finish(module_acc.data() + (module == Module::VISCOSITY_AND_DIFFUSION ? ViscousChannel::OFFSET_B : 0),
                          module_nacc());
  dt_module_local = std::numeric_limits<double>::infinity();
  if (module == Module::SHEAR_VISCOSITY) module_step_limit<ShearViscosity>(fluid->h());
  if (module == Module::VISCOSITY_AND_DIFFUSION) module_step_limit<ViscousChannel>(fluid->h());
  if (mhd && resist_alpha > 0.0) {
    // the resistive operator's eigenvalues lie in [-2 lambda_i, 0] (hypdiff_mhd.h): its step
    for (int i = 0; i < nlocal; ++i) {
      const double lambda = resist_rate[i];
      if (std::isfinite(lambda)) dt_resist_local = std::min(dt_resist_local, explicit_decay_dt(courant, lambda));
      else if (!bad_decay_atom) {
        bad_decay_atom = atom->tag[i];
        bad_decay_text = fmt::format("has a non-finite artificial resistivity rate sum_j V_j alpha_B v_sig,B "
                                     "|rhat.k_ij| = {} (resist_alpha = {} is too large, or v or c_f)", lambda,
                                     resist_alpha);
      }
    }
  }
  dt_decay_local = std::min({dt_clean_local, dt_resist_local, dt_module_local});
  check_overflow();
  if (update->setupflag && mhd) warn_decay_limits();
  hydro_stage = STAGE_ENGINE;    // the engine's own comm stages come first in the next evaluation
}

/* ---------------------------------------------------------------------- */

int PairHypDiffHydro::pack_forward_comm(int n, int *list_, double *buf, int pbc, int *pbc_flags)
{
  if (hydro_stage == STAGE_ENGINE) return PairHypDiff::pack_forward_comm(n, list_, buf, pbc, pbc_flags);
  int m = 0;
  if (hydro_stage == STAGE_SHOCK) {
    for (int k = 0; k < n; ++k) buf[m++] = shock_ratio[list_[k]];
    return m;
  }
  if (hydro_stage == STAGE_STATE) {
    for (int k = 0; k < n; ++k) {
      const int i = list_[k];
      buf[m++] = vstate[i][0], buf[m++] = vstate[i][1], buf[m++] = vstate[i][2], buf[m++] = ustate[i];
      if (mhd) {
        buf[m++] = bstate[i][0], buf[m++] = bstate[i][1], buf[m++] = bstate[i][2];
        if (clean) buf[m++] = psistate[i];
      }
    }
  } else {
    const bool with_b = mhd && recon;
    for (int k = 0; k < n; ++k) {
      for (int c = 0; c < 10; ++c) buf[m++] = vgrad[list_[k]][c];
      if (with_b)
        for (int c = 0; c < 9; ++c) buf[m++] = bgrad[list_[k]][c];
    }
  }
  return m;
}

void PairHypDiffHydro::unpack_forward_comm(int n, int first, double *buf)
{
  if (hydro_stage == STAGE_ENGINE) return PairHypDiff::unpack_forward_comm(n, first, buf);
  int m = 0;
  if (hydro_stage == STAGE_SHOCK) {
    for (int i = first; i < first + n; ++i) shock_ratio[i] = buf[m++];
    return;
  }
  if (hydro_stage == STAGE_STATE) {
    for (int i = first; i < first + n; ++i) {
      vstate[i][0] = buf[m++], vstate[i][1] = buf[m++], vstate[i][2] = buf[m++], ustate[i] = buf[m++];
      if (mhd) {
        bstate[i][0] = buf[m++], bstate[i][1] = buf[m++], bstate[i][2] = buf[m++];
        if (clean) psistate[i] = buf[m++];
      }
    }
  } else {
    const bool with_b = mhd && recon;
    for (int i = first; i < first + n; ++i) {
      for (int c = 0; c < 10; ++c) vgrad[i][c] = buf[m++];
      if (with_b)
        for (int c = 0; c < 9; ++c) bgrad[i][c] = buf[m++];
    }
  }
}

int PairHypDiffHydro::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int na = module_nacc();
  for (int i = first; i < first + n; ++i) {
    buf[m++] = dudt_hydro[i];
    if (mhd) buf[m++] = dBdt[i][0], buf[m++] = dBdt[i][1], buf[m++] = dBdt[i][2];
    if (mhd && resist_alpha > 0.0) buf[m++] = resist_rate[i];
    for (int a = 0; a < na; ++a) buf[m++] = module_acc[static_cast<size_t>(i) * na + a];
  }
  return m;
}

void PairHypDiffHydro::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  const int na = module_nacc();
  for (int k = 0; k < n; ++k) {
    const int j = list_[k];
    dudt_hydro[j] += buf[m++];
    if (mhd) dBdt[j][0] += buf[m++], dBdt[j][1] += buf[m++], dBdt[j][2] += buf[m++];
    if (mhd && resist_alpha > 0.0) resist_rate[j] += buf[m++];
    for (int a = 0; a < na; ++a) module_acc[static_cast<size_t>(j) * na + a] += buf[m++];
  }
}

double PairHypDiffHydro::memory_usage()
{
  return PairHypDiff::memory_usage() + static_cast<double>(hmax) * (mhd ? 35 : 15) * sizeof(double) +
      static_cast<double>(pgrad.capacity() + shock_ratio.capacity() + rho_rate.capacity() + module_acc.capacity()) *
      sizeof(double);
}
