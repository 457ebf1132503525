/* ----------------------------------------------------------------------
   SPH-HYPDIFF: pair_style hypdiff/hydro (see the header and doc/pair_hypdiff_hydro.rst).
------------------------------------------------------------------------- */

#include "pair_hypdiff_hydro.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_hypdiff_fluid.h"
#include "hypdiff_hydro.h"
#include "hypdiff_lmp_util.h"
#include "memory.h"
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
  comm_forward = 10;
  comm_reverse = 1;    // du/dt of ghosts
}

PairHypDiffHydro::~PairHypDiffHydro()
{
  memory->destroy(vstate);
  memory->destroy(ustate);
  memory->destroy(vgrad);
  memory->destroy(dudt_hydro);
}

void PairHypDiffHydro::settings(int narg, char **arg)
{
  reset_settings();
  gamma = 5.0 / 3.0, av_alpha = 1.0, av_beta = 2.0, balsara = true, recon = false, courant = 0.4;
  auto need = [&](int iarg, const char *kw) {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, std::string("pair_style hypdiff/hydro ") + kw, error);
  };
  int iarg = 0;
  while (iarg < narg) {
    const char *kw = arg[iarg];
    if (strcmp(kw, "gamma") == 0) {
      need(iarg, kw);
      gamma = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(gamma > 1.0)) error->all(FLERR, "pair_style hypdiff/hydro gamma must be > 1");
      iarg += 2;
    } else if (strcmp(kw, "av_alpha") == 0) {
      need(iarg, kw);
      av_alpha = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(av_alpha >= 0.0)) error->all(FLERR, "pair_style hypdiff/hydro av_alpha must be >= 0");
      iarg += 2;
    } else if (strcmp(kw, "av_beta") == 0) {
      need(iarg, kw);
      av_beta = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(av_beta >= 0.0)) error->all(FLERR, "pair_style hypdiff/hydro av_beta must be >= 0");
      iarg += 2;
    } else if (strcmp(kw, "balsara") == 0) {
      need(iarg, kw);
      balsara = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(kw, "recon") == 0) {
      need(iarg, kw);
      recon = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(kw, "courant") == 0) {
      need(iarg, kw);
      courant = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(courant > 0.0)) error->all(FLERR, "pair_style hypdiff/hydro courant must be > 0");
      iarg += 2;
    } else
      parse_keyword(narg, arg, iarg);
  }
  finish_settings();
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
}

// the engine's passes (h, rho, C_i, velocity gradients) need every neighbour of i: the full
// list (id 0); the force pass visits each pair once: a half list (id 1, newton on)
void PairHypDiffHydro::add_neighbor_requests()
{
  PairHypDiff::add_neighbor_requests();
  neighbor->add_request(this)->set_id(HALF_LIST_ID);
}

void PairHypDiffHydro::init_list(int id, NeighList *ptr)
{
  if (id == HALF_LIST_ID) half_list = ptr;
  else
    list = ptr;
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
}

/* ---------------------------------------------------------------------- */

void PairHypDiffHydro::force_pass(int, int)
{
  // ev_init() ran in the engine's compute(): eflag_*/vflag_* and evflag are set
  grow_hydro();
  const int nlocal = atom->nlocal;
  const bool predicted = fluid->integrating();
  {
    double **v = predicted ? fluid->vpred() : atom->v;
    const double *u = predicted ? fluid->upred() : fluid->u();
    for (int i = 0; i < nlocal; ++i) {
      vstate[i][0] = v[i][0], vstate[i][1] = v[i][1], vstate[i][2] = v[i][2];
      ustate[i] = u[i];
    }
  }
  hydro_stage = 1;
  comm->forward_comm(this, 4);

  const double *h = fluid->h();
  const double *rho = fluid->rho();
  const bool lesph = gradient == Gradient::LESPH;
  tagint badu = 0;
  double badval = 0.0;

  // pass 2: velocity-gradient tensor and Balsara switch
  const bool need_grad = balsara || recon;
  if (need_grad) {
    for (int ii = 0; ii < list->inum; ++ii) {
      const int i = list->ilist[ii];
      Mat3 M = Mat3::Zero();
      const Vec3 vi(vstate[i][0], vstate[i][1], vstate[i][2]);
      for_each_in_own_support(i, [&](int j, const Vec3 &rij, double r) {
        const Vec3 dv = Vec3(vstate[j][0], vstate[j][1], vstate[j][2]) - vi;
        add_difference_gradient(M, mass_of(j) / rho[j], dv, kernel.dw_dr(r, h[i]) / r, rij);
      });
      if (lesph) M = M * unpack_symmetric(cmat[i]);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) vgrad[i][3 * a + b] = M(a, b);
      const double c = ideal_gas_sound_speed(ustate[i], gamma);
      vgrad[i][9] = balsara ? balsara_switch(divergence(M), curl(M).norm(), c, h[i]) : 1.0;
    }
    hydro_stage = 2;
    comm->forward_comm(this, 10);
  }

  // pass 3: forces, du/dt, Courant step over the half list: each pair once, both sides at once
  // (the force on a ghost returns with LAMMPS' reverse comm, its du/dt with ours). Pressures and
  // sound speeds once per atom (local and ghost); pairs are tested against max(H_i, H_j)^2
  // before any square root.
  const int nall = nlocal + atom->nghost;
  pres.resize(nall);
  csnd.resize(nall);
  for (int i = 0; i < nall; ++i) {
    pres[i] = ideal_gas_pressure(rho[i], ustate[i], gamma);
    csnd[i] = ideal_gas_sound_speed(ustate[i], gamma);
    dudt_hydro[i] = 0.0;
  }
  double **x = atom->x;
  double **f = atom->f;
  double dtmin = std::numeric_limits<double>::infinity();
  for (int ii = 0; ii < half_list->inum; ++ii) {
    const int i = half_list->ilist[ii];
    if (!(ustate[i] > 0.0) && !badu) badu = atom->tag[i], badval = ustate[i];
    const double Pi = pres[i], ci = csnd[i], hi = h[i], rhoi = rho[i], mi = mass_of(i);
    const Vec3 vi(vstate[i][0], vstate[i][1], vstate[i][2]);
    Mat3 Mi;
    if (recon)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) Mi(a, b) = vgrad[i][3 * a + b];
    const double *Ci = cmat[i];    // packed C_i (LESPH)
    const double fi = need_grad ? vgrad[i][9] : 1.0;
    Vec3 force_i = Vec3::Zero();
    double du_i = 0.0;
    const int npair = interacting_neighbours(i, half_list, pair_j);
    for (int k = 0; k < npair; ++k) {
      const int j = pair_j[k];
      const Vec3 rij(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
      const double rsq = rij.squaredNorm();
      const double r = std::sqrt(rsq);
      const double wi = 0.5 * kernel.dw_dr(r, hi) / r, wj = 0.5 * kernel.dw_dr(r, h[j]) / r;
      // gbar = [C_i grad_i W(h_i) + C_j grad_i W(h_j)] / 2 = (w_i C_i + w_j C_j) r_ij
      const Vec3 gbar = lesph ? symmetric_combination_times(wi, Ci, wj, cmat[j], rij) : Vec3((wi + wj) * rij);
      const Vec3 vj(vstate[j][0], vstate[j][1], vstate[j][2]);
      const Vec3 vij = vi - vj;
      const double hbar = 0.5 * (hi + h[j]);
      double vr = vij.dot(rij);
      if (recon && vr < 0.0) {
        Mat3 Mj;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) Mj(a, b) = vgrad[j][3 * a + b];
        vr = reconstructed_velocity_difference(vi, vj, Mi, Mj, rij).dot(rij);
      }
      const double mu = av_mu(hbar, vr, rsq);
      const double cj = csnd[j];
      double visc = 0.0;
      if (mu < 0.0) {
        const double fj = need_grad ? vgrad[j][9] : 1.0;
        visc = av_pi(mu, 0.5 * (ci + cj), 0.5 * (rhoi + rho[j]), av_alpha, av_beta, 0.5 * (fi + fj));
      }
      const HydroPairBoth p = hydro_pair_both(mi, mass_of(j), rhoi, rho[j], Pi, pres[j], vij, gbar, visc);
      force_i += p.f_i;
      f[j][0] -= p.f_i(0), f[j][1] -= p.f_i(1), f[j][2] -= p.f_i(2);
      du_i += p.du_i;
      dudt_hydro[j] += p.du_j;
      // the pair's virial (thermo press, compute pressure, stress/atom); the force is not
      // central with LESPH gradients
      if (vflag_either)
        ev_tally_xyz(i, j, nlocal, 1, 0.0, 0.0, p.f_i(0), p.f_i(1), p.f_i(2), rij(0), rij(1), rij(2));
      dtmin = std::min(dtmin, pair_courant_dt(courant, hbar, ci, cj, mu, av_alpha, av_beta));
    }
    f[i][0] += force_i(0), f[i][1] += force_i(1), f[i][2] += force_i(2);
    dudt_hydro[i] += du_i;
    // the pair's energy is the thermal energy m_i u_i (u of the force pass: the predicted
    // u^{n+1} with fix hypdiff/fluid integrate yes), so that thermo etotal = kinetic + thermal
    if (eflag_global) eng_vdwl += mi * ustate[i];
    if (eflag_atom) eatom[i] += mi * ustate[i];
  }
  comm->reverse_comm(this);
  HypDiffUtil::error_if_bad_atom(lmp, badu, badval, "pair_style hypdiff/hydro",
                                 "needs u > 0 (ideal gas), has u =");
  dt_courant_local = dtmin;
  hydro_stage = 0;    // the engine's own comm stages come first in the next evaluation
}

/* ---------------------------------------------------------------------- */

int PairHypDiffHydro::pack_forward_comm(int n, int *list_, double *buf, int pbc, int *pbc_flags)
{
  if (hydro_stage == 0) return PairHypDiff::pack_forward_comm(n, list_, buf, pbc, pbc_flags);
  int m = 0;
  if (hydro_stage == 1) {
    for (int k = 0; k < n; ++k) {
      const int i = list_[k];
      buf[m++] = vstate[i][0], buf[m++] = vstate[i][1], buf[m++] = vstate[i][2], buf[m++] = ustate[i];
    }
  } else {
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < 10; ++c) buf[m++] = vgrad[list_[k]][c];
  }
  return m;
}

void PairHypDiffHydro::unpack_forward_comm(int n, int first, double *buf)
{
  if (hydro_stage == 0) return PairHypDiff::unpack_forward_comm(n, first, buf);
  int m = 0;
  if (hydro_stage == 1) {
    for (int i = first; i < first + n; ++i)
      vstate[i][0] = buf[m++], vstate[i][1] = buf[m++], vstate[i][2] = buf[m++], ustate[i] = buf[m++];
  } else {
    for (int i = first; i < first + n; ++i)
      for (int c = 0; c < 10; ++c) vgrad[i][c] = buf[m++];
  }
}

int PairHypDiffHydro::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i) buf[m++] = dudt_hydro[i];
  return m;
}

void PairHypDiffHydro::unpack_reverse_comm(int n, int *list_, double *buf)
{
  for (int k = 0; k < n; ++k) dudt_hydro[list_[k]] += buf[k];
}

double PairHypDiffHydro::memory_usage()
{
  return PairHypDiff::memory_usage() + static_cast<double>(hmax) * 15 * sizeof(double);
}
